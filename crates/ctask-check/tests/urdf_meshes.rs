//! URDF collision meshes through the checker: each format becomes a hull shape of its link,
//! and a mesh that is missing, broken or hostile is a diagnostic on the robot's URDF path.

use ctask_check::ctask::{MemoryLoader, SourceLoader, check};
use ctask_check::model::{Model, Shape};
use ctask_syntax::{Diagnostic, SourceMap, has_errors};

use ctask_testenv::binary_stl;

/// A tetrahedron of 0.1 m edges along the axes, as triangles.
const TET: [[[f32; 3]; 3]; 4] = [
    [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]],
    [[0.0, 0.0, 0.0], [0.0, 0.0, 0.1], [0.1, 0.0, 0.0]],
    [[0.0, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
    [[0.1, 0.0, 0.0], [0.0, 0.0, 0.1], [0.0, 0.1, 0.0]],
];

fn ascii_stl() -> String {
    let mut s = String::from("solid tet\n");
    for t in TET {
        s += "facet normal 0 0 0\nouter loop\n";
        for v in t {
            s += &format!("vertex {} {} {}\n", v[0], v[1], v[2]);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid tet\n"
}

const OBJ: &str = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.01 0.01 0.01\nf 1 2 3\n";

/// A chain of links, one mesh each, under `robot/r.urdf`.
fn urdf(meshes: &[&str]) -> String {
    let mut u = String::from("<robot name=\"r\">\n<link name=\"root\"/>\n");
    for (i, m) in meshes.iter().enumerate() {
        u += &format!(
            "<link name=\"l{i}\"><collision><geometry><mesh filename=\"{m}\"/></geometry></collision></link>\n"
        );
        let parent = if i == 0 {
            "root".to_string()
        } else {
            format!("l{}", i - 1)
        };
        u += &format!(
            "<joint name=\"j{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"l{i}\"/></joint>\n"
        );
    }
    u + "</robot>\n"
}

const PROGRAM: &str = "robot r = urdf \"robot/r.urdf\"\nworld w { robot r at (0, 0) }\n";

fn check_with(loader: &mut dyn SourceLoader) -> (Model, Vec<Diagnostic>) {
    let mut sources = SourceMap::new();
    let c = check(&mut sources, "p.ctask", PROGRAM.as_bytes(), loader);
    let errors = c
        .diagnostics
        .into_iter()
        .filter(|d| d.severity == ctask_syntax::Severity::Error)
        .collect();
    (c.model, errors)
}

/// The hull points of each link after the root.
fn hulls(m: &Model) -> Vec<usize> {
    m.robots[0].links[1..]
        .iter()
        .map(|l| match &l.shapes[..] {
            [(Shape::Hull { points }, _)] => points.len(),
            other => panic!("`{}` has {other:?}", l.name),
        })
        .collect()
}

#[test]
fn binary_stl_ascii_stl_and_obj_become_hulls_with_their_scale() {
    let u = urdf(&[
        "package://meshes/a.stl",
        "meshes/b.STL",
        "file://meshes/c.obj",
    ])
    .replace(
        "filename=\"file://meshes/c.obj\"",
        "filename=\"file://meshes/c.obj\" scale=\"2 1 1\"",
    );
    let mut loader = MemoryLoader::new()
        .with("robot/r.urdf", u)
        .with("robot/meshes/a.stl", binary_stl(&TET))
        .with("robot/meshes/b.STL", ascii_stl())
        .with("robot/meshes/c.obj", OBJ);
    let (m, errors) = check_with(&mut loader);
    assert!(errors.is_empty(), "{errors:?}");
    // Four corners each; the OBJ's interior point is not on its hull.
    assert_eq!(hulls(&m), [4, 4, 4]);
    let Shape::Hull { points } = &m.robots[0].links[3].shapes[0].0 else {
        unreachable!("checked above")
    };
    let x = points.iter().map(|p| p[0]).fold(0.0, f64::max);
    assert!((x - 0.2).abs() < 1e-12, "scaled along x: {x}");
}

#[test]
fn a_package_is_found_above_the_urdf_and_on_the_package_path() {
    // `package://robot/…` from inside the package folder `robot/`.
    let mut loader = MemoryLoader::new()
        .with("robot/r.urdf", urdf(&["package://robot/meshes/a.stl"]))
        .with("robot/meshes/a.stl", binary_stl(&TET));
    let (m, errors) = check_with(&mut loader);
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(hulls(&m), [4]);

    /// A memory loader with a package path.
    struct WithPath(MemoryLoader);
    impl SourceLoader for WithPath {
        fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
            self.0.load(from, path)
        }
        fn package_path(&mut self) -> Vec<String> {
            vec!["/nowhere".into(), "/opt/share".into()]
        }
    }
    let mut loader = WithPath(
        MemoryLoader::new()
            .with("robot/r.urdf", urdf(&["package://desc/meshes/a.stl"]))
            .with("/opt/share/desc/meshes/a.stl", binary_stl(&TET)),
    );
    let (m, errors) = check_with(&mut loader);
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(hulls(&m), [4]);
}

#[test]
fn hostile_meshes_are_diagnostics_on_the_urdf_path() {
    let mut claim = vec![0u8; 80];
    claim.extend_from_slice(&u32::MAX.to_le_bytes());
    let full = binary_stl(&TET);
    let mut nan = TET;
    nan[2][1][1] = f32::NAN;
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("claim.stl", claim, "announces 4294967295 triangles"),
        (
            "cut.stl",
            full[..full.len() - 7].to_vec(),
            "announces 4 triangles",
        ),
        ("empty.stl", binary_stl(&[]), "has no triangles"),
        ("nan.stl", binary_stl(&nan), "not a finite number at byte"),
        (
            "nan.obj",
            b"v 0 0 0\nv nan 1 1\n".to_vec(),
            "not a finite number at line 2",
        ),
        ("short.obj", b"v 0 0\n".to_vec(), "is broken at line 1"),
        (
            "flat.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n".to_vec(),
            "is flat",
        ),
        (
            "mesh.ply",
            b"ply\n".to_vec(),
            "neither OBJ, STL nor COLLADA",
        ),
        (
            "cut.dae",
            b"<COLLADA><library_geometries>".to_vec(),
            "is not well-formed XML",
        ),
        ("header.stl", vec![0u8; 30], "84-byte header"),
    ];
    let names: Vec<String> = cases.iter().map(|c| format!("m/{}", c.0)).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut loader = MemoryLoader::new().with("robot/r.urdf", urdf(&refs));
    for (name, bytes, _) in &cases {
        loader = loader.with(&format!("robot/m/{name}"), bytes.clone());
    }
    let (m, errors) = check_with(&mut loader);
    assert_eq!(errors.len(), cases.len(), "{errors:?}");
    let at = PROGRAM.find("\"robot/r.urdf\"").expect("the path");
    for ((name, _, says), (i, d)) in cases.iter().zip(errors.iter().enumerate()) {
        assert_eq!(d.code, "C0902", "{d:?}");
        assert!(
            d.message
                .contains(&format!("`m/{name}` of the URDF link `l{i}`"))
                && d.message.contains(says),
            "{name}: {}",
            d.message
        );
        assert_eq!(d.span.start as usize, at, "on the robot's URDF path");
    }
    // The links keep no shape, and the rest of the robot is there.
    assert_eq!(m.robots[0].links.len(), cases.len() + 1);
    assert!(m.robots[0].links.iter().all(|l| l.shapes.is_empty()));
}

#[test]
fn mesh_bytes_past_the_check_budget_are_not_read() {
    // Each file is 15 MiB of comments (no vertices, so each is also an error of its own);
    // five of them pass the 64 MiB a check reads.
    let filler = vec![b'#'; 15 << 20];
    let mut loader = MemoryLoader::new();
    let mut program = String::new();
    for i in 0..5 {
        loader = loader
            .with(&format!("r{i}.urdf"), urdf(&[&format!("m{i}.obj")]))
            .with(&format!("m{i}.obj"), filler.clone());
        program += &format!("robot r{i} = urdf \"r{i}.urdf\"\n");
    }
    let mut sources = SourceMap::new();
    let c = check(&mut sources, "p.ctask", program.as_bytes(), &mut loader);
    assert!(has_errors(&c.diagnostics));
    let codes: Vec<&str> = c
        .diagnostics
        .iter()
        .filter(|d| d.message.contains("collision mesh"))
        .map(|d| d.code)
        .collect();
    assert_eq!(codes, ["C0902", "C0902", "C0902", "C0902", "C0906"]);
}
