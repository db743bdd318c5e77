//! Approximate convex decomposition of a collision mesh (parry's V-HACD): a concave mesh,
//! such as a gripper's palm between its fingers, becomes a few convex parts whose union
//! follows it, where its single convex hull would fill the gap between the fingers.
//!
//! The decomposition is bounded so that one mesh cannot take unbounded time or memory: the
//! mesh is voxelized at [`RESOLUTION`] cells along its longest side and split into at most
//! [`MAX_PARTS`] parts, none split further once it is within [`CONCAVITY`] of convex. It
//! is deterministic: the same mesh gives the same parts, so a plan made on them is
//! validated on them. A process keeps the parts of the meshes it has decomposed
//! ([`MAX_CACHED`] of them), so that an editor checking a file again on every edit pays
//! for each mesh once.

use crate::convert::point_to_parry;
use crate::mesh::{MeshError, TriMesh, convex_hull};
use crate::pose::Point3;
use parry3d_f64::transformation::vhacd::{VHACD, VHACDParameters};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Voxels along the longest side of a mesh's bounding box (parry's default; memory and
/// time grow with its cube). At 48 even a box is cut in two, at 64 it is not.
pub const RESOLUTION: u32 = 64;

/// The most convex parts one mesh becomes.
pub const MAX_PARTS: u32 = 16;

/// How far a part may stray from convex before it is split, as a share of the mesh's hull
/// volume. Below about 0.05 voxelization's own staircase counts as concavity, and even a
/// box is cut into several parts.
pub const CONCAVITY: f64 = 0.05;

/// The most meshes whose parts a process keeps; past it the cache starts again empty.
/// A robot has tens of meshes, so this holds several robots.
pub const MAX_CACHED: usize = 256;

type Parts = Arc<Result<Vec<Vec<Point3>>, MeshError>>;

/// The parts of the meshes decomposed so far, by the SHA-256 of their vertices and
/// triangles: the decomposition is a function of those alone.
static CACHE: Mutex<Option<HashMap<[u8; 32], Parts>>> = Mutex::new(None);

fn mesh_key(mesh: &TriMesh) -> [u8; 32] {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    h.update((mesh.vertices.len() as u64).to_le_bytes());
    for v in &mesh.vertices {
        for c in [v.x, v.y, v.z] {
            h.update(c.to_bits().to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        for i in t {
            h.update(i.to_le_bytes());
        }
    }
    h.finalize().into()
}

/// The convex parts of `mesh`, each as the vertices of its hull (in [`convex_hull`]'s
/// order). A mesh that cannot be decomposed (fewer than four proper triangles, or
/// triangles that enclose nothing V-HACD can voxelize) is its own hull as its one part;
/// a mesh with no hull at all (flat, or fewer than four distinct points) is an error.
pub fn convex_parts(mesh: &TriMesh) -> Result<Vec<Vec<Point3>>, MeshError> {
    let key = mesh_key(mesh);
    let cached = CACHE
        .lock()
        .ok()
        .and_then(|c| c.as_ref().and_then(|m| m.get(&key).cloned()));
    if let Some(parts) = cached {
        return (*parts).clone();
    }
    // Decomposed outside the lock: two threads may decompose one mesh at once, and both
    // get the same parts.
    let parts = decompose(mesh);
    if let Ok(mut c) = CACHE.lock() {
        let map = c.get_or_insert_with(HashMap::new);
        if map.len() >= MAX_CACHED {
            map.clear();
        }
        map.insert(key, Arc::new(parts.clone()));
    }
    parts
}

fn decompose(mesh: &TriMesh) -> Result<Vec<Vec<Point3>>, MeshError> {
    let whole = || convex_hull(mesh.vertices.clone()).map(|h| vec![h]);
    let n = mesh.vertices.len();
    // A triangle that names one vertex twice encloses nothing; one naming a vertex the mesh
    // lacks cannot come from the reader, and is dropped rather than trusted.
    let triangles: Vec<[u32; 3]> = mesh
        .triangles
        .iter()
        .copied()
        .filter(|t| {
            t.iter().all(|&i| (i as usize) < n) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2]
        })
        .collect();
    let hull = whole()?;
    if triangles.len() < 4 {
        return Ok(hull);
    }
    let points: Vec<_> = mesh.vertices.iter().map(point_to_parry).collect();
    let params = VHACDParameters {
        resolution: RESOLUTION,
        max_convex_hulls: MAX_PARTS,
        concavity: CONCAVITY,
        ..VHACDParameters::default()
    };
    // V-HACD asserts its own invariants; a mesh that breaks one (open, self-intersecting,
    // inside out) is a mesh it cannot decompose, and keeps its hull.
    let decomposed = crate::contained::contained(|| {
        VHACD::decompose(&params, &points, &triangles, true)
            .compute_exact_convex_hulls(&points, &triangles)
    });
    let Some(hulls) = decomposed else {
        return Ok(hull);
    };
    let parts: Vec<Vec<Point3>> = hulls
        .into_iter()
        .filter_map(|(vertices, _)| {
            convex_hull(
                vertices
                    .into_iter()
                    .map(|v| Point3::new(v.x, v.y, v.z))
                    .collect(),
            )
            .ok()
        })
        .collect();
    if parts.is_empty() {
        return Ok(hull);
    }
    Ok(parts)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The six faces of a box whose corner i has bit 0, 1, 2 of i set for its high x, y, z,
    /// each as four corners counter-clockwise seen from outside.
    pub(crate) const BOX_FACES: [[u32; 4]; 6] = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];

    /// A closed box mesh from `lo` to `hi`: 8 vertices (offset by `base`), 12 triangles
    /// facing outwards.
    fn cuboid(lo: [f64; 3], hi: [f64; 3], base: u32, m: &mut TriMesh) {
        for i in 0..8 {
            let c = |bit: u32, k: usize| if i & bit == 0 { lo[k] } else { hi[k] };
            m.vertices.push(Point3::new(c(1, 0), c(2, 1), c(4, 2)));
        }
        for f in BOX_FACES {
            m.triangles.push([base + f[0], base + f[1], base + f[2]]);
            m.triangles.push([base + f[0], base + f[2], base + f[3]]);
        }
    }

    /// An L made of two boxes, a 1 m square foot and a 1 m tall upright, as one closed mesh
    /// (the two boxes share a face, which voxelization fills through).
    fn l_shape() -> TriMesh {
        let mut m = TriMesh::default();
        cuboid([0.0, 0.0, 0.0], [1.0, 0.2, 0.2], 0, &mut m);
        cuboid([0.0, 0.0, 0.2], [0.2, 0.2, 1.0], 8, &mut m);
        m
    }

    #[test]
    fn a_concave_mesh_becomes_several_parts_inside_its_box() {
        let m = l_shape();
        let parts = convex_parts(&m).expect("parts");
        assert!(parts.len() > 1, "{} part(s)", parts.len());
        let eps = 1e-9;
        for p in parts.iter().flatten() {
            assert!(
                (-eps..=1.0 + eps).contains(&p.x)
                    && (-eps..=0.2 + eps).contains(&p.y)
                    && (-eps..=1.0 + eps).contains(&p.z),
                "{p} lies outside the mesh's bounding box"
            );
        }
        // None of the parts reaches the empty corner of the L, which the hull fills.
        let corner = Point3::new(0.9, 0.1, 0.9);
        for part in &parts {
            use parry3d_f64::query::PointQuery;
            let pts: Vec<_> = part.iter().map(point_to_parry).collect();
            let solid =
                parry3d_f64::shape::ConvexPolyhedron::from_convex_hull(&pts).expect("a part");
            assert!(
                !solid.contains_local_point(point_to_parry(&corner)),
                "a part fills the L's corner"
            );
        }
        // The same mesh gives the same parts.
        assert_eq!(convex_parts(&m).expect("parts"), parts);
    }

    #[test]
    fn a_convex_or_tiny_mesh_keeps_its_hull() {
        let mut cube = TriMesh::default();
        cuboid([0.0; 3], [1.0; 3], 0, &mut cube);
        let parts = convex_parts(&cube).expect("parts");
        assert_eq!(parts.len(), 1);
        // Vertices only: the hull is the one part.
        let cloud = TriMesh {
            vertices: cube.vertices.clone(),
            triangles: Vec::new(),
        };
        assert_eq!(
            convex_parts(&cloud),
            Ok(vec![convex_hull(cube.vertices.clone()).expect("hull")])
        );
    }

    #[test]
    fn degenerate_meshes_do_not_panic() {
        // Flat: a square of two triangles, and the same with its triangles repeated.
        let mut flat = TriMesh {
            vertices: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(1.0, 1.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        };
        assert!(matches!(
            convex_parts(&flat),
            Err(MeshError::Degenerate { .. })
        ));
        flat.triangles = flat.triangles.repeat(4);
        assert!(convex_parts(&flat).is_err());
        // Triangles naming one vertex twice or a vertex that is not there.
        let mut broken = l_shape();
        broken.triangles.push([0, 0, 1]);
        broken.triangles.push([0, 1, 99]);
        assert!(convex_parts(&broken).is_ok());
        // An open mesh: one box without two of its faces.
        let mut open = TriMesh::default();
        cuboid([0.0; 3], [1.0, 2.0, 3.0], 0, &mut open);
        open.triangles.truncate(8);
        assert!(convex_parts(&open).is_ok());
        // A sliver: every vertex within 1e-12 of a plane.
        let mut sliver = TriMesh::default();
        cuboid([0.0; 3], [1.0, 1.0, 1e-12], 0, &mut sliver);
        let _ = convex_parts(&sliver);
    }
}
