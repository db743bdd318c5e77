//! Feeds arbitrary bytes to the collision-mesh readers (the first byte picks STL, OBJ or
//! COLLADA) and decomposes what they accept when it is small: a reader either gives a mesh
//! within its limits or a located error, and the decomposition never panics.

#![no_main]

use ctask_geom::decompose::convex_parts;
use ctask_geom::mesh::{MeshFormat, read_mesh};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let format = match pick % 3 {
        0 => MeshFormat::Stl,
        1 => MeshFormat::Obj,
        _ => MeshFormat::Dae,
    };
    if let Ok(mesh) = read_mesh(format, bytes, 4096) {
        assert!(mesh.vertices.len() <= 4096, "the vertex limit was passed");
        let n = mesh.vertices.len();
        assert!(
            mesh.triangles.iter().flatten().all(|&i| (i as usize) < n),
            "a triangle names a vertex the mesh lacks"
        );
        if mesh.triangles.len() <= 64 {
            let _ = convex_parts(&mesh);
        }
    }
});
