//! Hostile robot descriptions: each ends in a located problem (or, for a large well-formed
//! robot, a clean success), never a panic, a hang or a read outside the package folder.

use ctask_geom::urdf::{PackagePath, load_file};
use ctask_geom::{
    MeshBudget, MeshError, MeshProblem, UrdfOptions, UrdfProblem, read_urdf, robot_from_urdf,
};
use std::path::PathBuf;

/// A fresh folder for one test's files.
fn folder(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ctask-geom-hostile-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a temporary folder");
    d
}

fn one_mesh_urdf(uri: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a"><collision><geometry><mesh filename="{uri}"/></geometry></collision></link></robot>"#
    )
}

/// The mesh problems of loading `urdf` (written as `dir/r.urdf`).
fn mesh_problems(dir: &std::path::Path, urdf: &str, budget: &mut MeshBudget) -> Vec<UrdfProblem> {
    let path = dir.join("r.urdf");
    std::fs::write(&path, urdf).expect("written");
    let read = load_file(&path, &PackagePath::default(), budget).expect("the URDF is read");
    assert!(read.urdf.is_some());
    read.problems
}

#[test]
fn a_100_mb_mesh_is_refused_after_reading_past_the_limit_only() {
    let dir = folder("big");
    let big = std::fs::File::create(dir.join("big.stl")).expect("created");
    // Sparse: the test costs no disk.
    big.set_len(100 << 20).expect("sized");
    let problems = mesh_problems(
        &dir,
        &one_mesh_urdf("big.stl"),
        &mut MeshBudget::ONE_ROBOT.clone(),
    );
    assert!(
        matches!(
            &problems[..],
            [p @ UrdfProblem::Mesh { problem: MeshProblem::Mesh(MeshError::TooLarge { .. }), .. }]
                if p.element().as_deref() == Some("robot/link[@name='a']/collision[1]/geometry/mesh")
        ),
        "{problems:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_mesh_with_nan_vertices_is_a_problem_at_its_line() {
    let dir = folder("nan");
    std::fs::write(dir.join("m.obj"), "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\n").expect("written");
    let problems = mesh_problems(
        &dir,
        &one_mesh_urdf("m.obj"),
        &mut MeshBudget::ONE_ROBOT.clone(),
    );
    assert!(
        matches!(
            &problems[..],
            [p @ UrdfProblem::Mesh { problem: MeshProblem::Mesh(MeshError::NonFinite { .. }), .. }]
                if p.to_string().contains("line 3")
        ),
        "{problems:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_package_uri_escaping_its_folder_reads_nothing() {
    let dir = folder("escape");
    let pkg = dir.join("pkg");
    std::fs::create_dir_all(&pkg).expect("a package folder");
    // A readable mesh just outside the package: found, it would load.
    std::fs::write(
        dir.join("outside.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n",
    )
    .expect("written");
    for uri in [
        "package://pkg/../outside.obj",
        "package://pkg/meshes/../../outside.obj",
        "package://pkg/../../../../../../etc/passwd",
    ] {
        let mut budget = MeshBudget::ONE_ROBOT;
        let problems = mesh_problems(&pkg, &one_mesh_urdf(uri), &mut budget);
        assert!(
            matches!(
                &problems[..],
                [UrdfProblem::Mesh { problem: MeshProblem::OutsidePackage, uri: u, .. }] if u == uri
            ),
            "{uri}: {problems:?}"
        );
        assert_eq!(budget, MeshBudget::ONE_ROBOT, "{uri}: nothing was read");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn joint_cycles_leave_no_robot_or_leave_the_closing_joint_out() {
    let joint = |n: &str, p: &str, c: &str| {
        format!(r#"<joint name="{n}" type="fixed"><parent link="{p}"/><child link="{c}"/></joint>"#)
    };
    let links = r#"<link name="a"/><link name="b"/><link name="c"/>"#;
    // Every link a child: no root.
    let ring = format!(
        "<robot name=\"r\">{links}{}{}{}</robot>",
        joint("ab", "a", "b"),
        joint("bc", "b", "c"),
        joint("ca", "c", "a")
    );
    let read = read_urdf(&ring);
    assert!(read.urdf.is_none());
    assert_eq!(read.problems, [UrdfProblem::Roots(0)]);
    // A cycle below the root: the joint closing it is left out and named.
    let below = format!(
        "<robot name=\"r\">{links}{}{}{}</robot>",
        joint("ab", "a", "b"),
        joint("bc", "b", "c"),
        joint("cb", "c", "b")
    );
    let read = read_urdf(&below);
    assert!(matches!(
        &read.problems[..],
        [UrdfProblem::TwoParents { link, .. }] if link == "b"
    ));
    let u = read.urdf.expect("a tree without the closing joint");
    assert_eq!(u.joints.len(), 2);
}

#[test]
fn ten_thousand_well_formed_links_load() {
    let mut text = String::from("<robot name=\"r\"><link name=\"l0\"/>");
    for i in 1..10_000 {
        text.push_str(&format!(
            r#"<link name="l{i}"><collision><geometry><sphere radius="0.01"/></geometry></collision></link><joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/><origin xyz="0 0 0.01"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
            i - 1
        ));
    }
    text.push_str("</robot>");
    let read = read_urdf(&text);
    assert_eq!(read.problems, []);
    let u = read.urdf.expect("a tree");
    assert_eq!(u.links.len(), 10_000);
    let robot = robot_from_urdf(&u, &UrdfOptions::default()).expect("a robot");
    assert_eq!(robot.n_vars(), 9_999);
}
