//! Loads the test URDF in `tests/data/` (written for these tests) and checks the model,
//! forward kinematics, IK and collision on it.

use ctask_geom::fk::tool_pose;
use ctask_geom::urdf::Geometry;
use ctask_geom::{
    CollisionConfig, CollisionModel, IkConfig, JointKind, MeshBudget, MeshProblem, MeshSource,
    Pose, Shape, Urdf, UrdfError, UrdfOptions, UrdfProblem, Vector3, World, forward_kinematics,
    load_meshes, read_urdf, robot_from_urdf, solve_ik,
};
use ctask_index::rng::SeededRng;
use std::path::{Path, PathBuf};

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

/// Mesh files on disk, relative to a URDF's folder.
struct Files(PathBuf);

impl MeshSource for Files {
    fn read(&mut self, path: &str) -> Result<Vec<u8>, String> {
        std::fs::read(self.0.join(path)).map_err(|e| e.to_string())
    }
}

const BUDGET: MeshBudget = MeshBudget {
    bytes: 64 << 20,
    vertices: 4 << 20,
    reads: 1000,
};

/// Reads a URDF file and its meshes; the problems of both.
fn read_file(path: &Path) -> (Urdf, Vec<UrdfProblem>) {
    let text = std::fs::read_to_string(path).expect("the URDF exists");
    let read = read_urdf(&text);
    let mut urdf = read.urdf.expect("the URDF has a tree");
    let name = path.file_name().expect("a file").to_string_lossy();
    let dir = path.parent().expect("a folder").to_path_buf();
    let mut problems = read.problems;
    problems.extend(load_meshes(
        &mut urdf,
        &name,
        &[],
        &mut Files(dir),
        &mut BUDGET.clone(),
    ));
    (urdf, problems)
}

fn load(options: &UrdfOptions) -> ctask_geom::Robot {
    let (urdf, problems) = read_file(&data().join("test_arm.urdf"));
    assert_eq!(problems, []);
    robot_from_urdf(&urdf, options).expect("the test URDF loads")
}

/// The shared robot descriptions, or `None` when they are absent (see `ctask-testenv`).
fn shared_robots() -> Option<PathBuf> {
    ctask_testenv::shared_or_skip(module_path!(), "robots")
}

#[test]
fn model_has_every_link_joint_and_shape() {
    let r = load(&UrdfOptions::default());
    assert_eq!(r.links().len(), 8);
    assert_eq!(r.joints().len(), 7);
    // yaw, pitch, slide, two fingers.
    assert_eq!(r.n_vars(), 5);
    let yaw = r.joint(r.joint_by_name("yaw").expect("exists"));
    assert!(yaw.limits[0].wraps, "continuous joints wrap");
    let shapes: Vec<&Shape> = r
        .links()
        .iter()
        .flat_map(|l| l.geometry.iter().map(|g| &g.shape))
        .collect();
    assert!(shapes.iter().any(|s| matches!(s, Shape::Cylinder { .. })));
    assert!(shapes.iter().any(|s| matches!(s, Shape::Capsule { .. })));
    assert!(shapes.iter().any(|s| matches!(s, Shape::Box { .. })));
    assert!(shapes.iter().any(|s| matches!(s, Shape::Sphere { .. })));
    assert!(matches!(
        shapes.iter().find(|s| matches!(s, Shape::ConvexMesh { .. })),
        // The palm's box corners; its interior point is not on the hull.
        Some(Shape::ConvexMesh { points }) if points.len() == 8
    ));
    assert!(matches!(
        r.joint(r.joint_by_name("slide").expect("exists")).kind,
        JointKind::Prismatic { .. }
    ));
}

#[test]
fn forward_kinematics_on_known_configurations() {
    let r = load(&UrdfOptions::default());
    let tool_link = r.link_by_name("tool").expect("exists");
    let mut lp = vec![Pose::identity(); r.links().len()];
    // Variables in topological order: yaw, pitch, slide, finger_left, finger_right.
    let var = |name: &str| r.joint(r.joint_by_name(name).expect("exists")).first_var;
    let mut q = vec![0.0; r.n_vars()];
    forward_kinematics(&r, &q, &mut lp);
    // Stretched along x at shoulder height 0.4: 0.4 + 0.2 + 0.07.
    let t = lp[tool_link.idx()].translation.vector;
    assert!((t - Vector3::new(0.67, 0.0, 0.4)).norm() < 1e-12, "{t}");
    // Yaw a quarter turn, pitch up a quarter turn (axis -y), slide out 0.1.
    q[var("yaw")] = std::f64::consts::FRAC_PI_2;
    q[var("pitch")] = std::f64::consts::FRAC_PI_2;
    q[var("slide")] = 0.1;
    forward_kinematics(&r, &q, &mut lp);
    let t = lp[tool_link.idx()].translation.vector;
    assert!(
        (t - Vector3::new(0.0, 0.0, 0.4 + 0.77)).norm() < 1e-12,
        "{t}"
    );
}

#[test]
fn ik_and_collision_on_the_loaded_robot() {
    let mut robot = load(&UrdfOptions::default());
    // URDF has no tool frames: the `tool` link becomes the hand's tool.
    let tool_link = robot.link_by_name("tool").expect("exists");
    let tool = robot
        .add_tool("tcp", tool_link, Pose::identity())
        .expect("valid tool");
    let fingers = ["finger_left_joint", "finger_right_joint"]
        .map(|n| robot.joint_by_name(n).expect("exists"));
    robot
        .add_hand("gripper", fingers.to_vec(), tool)
        .expect("valid hand");
    assert_eq!(robot.hands()[0].fingers.len(), 2);

    let mut lp = vec![Pose::identity(); robot.links().len()];
    forward_kinematics(&robot, &[0.4, 0.3, 0.05, 0.0, 0.0], &mut lp);
    let target = tool_pose(&robot, &lp, tool);
    // Yaw, pitch and slide reach a 3-D family of poses, and this target is one of them.
    let sol = solve_ik(
        &robot,
        tool,
        &[0, 1, 2],
        &target,
        &[0.0; 5],
        &IkConfig::default(),
        &mut SeededRng::new(3),
    )
    .expect("reachable");
    forward_kinematics(&robot, &sol.q, &mut lp);
    let got = tool_pose(&robot, &lp, tool);
    assert!((got.translation.vector - target.translation.vector).norm() < 1e-4);
    assert!(got.rotation.angle_to(&target.rotation) < 1e-3);

    // A table top in front of the base; pitched down and slid out, the palm sinks into it.
    let mut w = World::new();
    w.add_object(
        "table",
        Shape::cuboid(0.5, 0.5, 0.05),
        World::WORLD,
        Pose::translation(0.7, 0.0, 0.1),
    )
    .expect("valid");
    let m = CollisionModel::new(&robot, &w, CollisionConfig::non_adjacent(&robot));
    let mut ws = m.workspace();
    assert!(!m.config_in_collision(&robot, &[0.0, 0.0, 0.0, 0.0, 0.0], &mut ws));
    assert!(m.config_in_collision(&robot, &[0.0, -0.6, 0.2, 0.0, 0.0], &mut ws));
}

#[test]
fn mobile_base_and_missing_meshes() {
    let r = load(&UrdfOptions { mobile_base: true });
    assert_eq!(r.n_vars(), 8);
    assert_eq!(r.link(r.root()).name, "world");
    let text = std::fs::read_to_string(data().join("test_arm.urdf")).expect("exists");
    let unloaded = read_urdf(&text).urdf.expect("a tree");
    assert!(matches!(
        robot_from_urdf(&unloaded, &UrdfOptions::default()),
        Err(UrdfError::NoHull { .. })
    ));
    let mut missing = unloaded.clone();
    let problems = load_meshes(
        &mut missing,
        "test_arm.urdf",
        &[],
        &mut Files(data().join("nowhere")),
        &mut BUDGET.clone(),
    );
    assert!(matches!(
        &problems[..],
        [UrdfProblem::Mesh { link, problem: MeshProblem::Unread { .. }, .. }] if link == "palm"
    ));
}

#[test]
fn package_path_finds_a_package_elsewhere() {
    let text = std::fs::read_to_string(data().join("test_arm.urdf")).expect("exists");
    let mut urdf = read_urdf(&text).urdf.expect("a tree");
    // From a folder without the package, only the package path reaches `meshes/`.
    let elsewhere = std::env::temp_dir();
    let path = [data().display().to_string()];
    let problems = load_meshes(
        &mut urdf,
        "test_arm.urdf",
        &path,
        &mut Files(elsewhere),
        &mut BUDGET.clone(),
    );
    assert_eq!(problems, []);
}

#[test]
fn panda_links_with_collision_elements_all_get_hulls() {
    let Some(dir) = shared_robots() else { return };
    for urdf in ["panda/panda.urdf", "ur5/ur5.urdf"] {
        let (u, problems) = read_file(&dir.join(urdf));
        assert_eq!(problems, [], "{urdf}");
        let mut meshes = 0;
        for l in &u.links {
            for c in &l.collisions {
                if let Geometry::Mesh { hull, .. } = &c.geometry {
                    meshes += 1;
                    let hull = hull.as_ref().expect("every mesh loaded");
                    assert!(hull.len() >= 4, "{urdf}: `{}` has a hull", l.name);
                }
            }
        }
        assert!(meshes >= 7, "{urdf}: {meshes} collision meshes");
        let robot = robot_from_urdf(&u, &UrdfOptions::default()).expect("a robot");
        for (l, ul) in robot.links().iter().zip(&u.links) {
            assert_eq!(
                l.geometry.len(),
                ul.collisions.len(),
                "{urdf}: `{}` keeps every collision shape",
                l.name
            );
        }
    }
    // Every Panda link that declares collision geometry has it; the two frames without
    // (the flange and the grasp target) are the only shape-less links.
    let (u, _) = read_file(&dir.join("panda/panda.urdf"));
    let bare: Vec<&str> = u
        .links
        .iter()
        .filter(|l| l.collisions.is_empty())
        .map(|l| l.name.as_str())
        .collect();
    assert_eq!(bare, ["panda_link8", "panda_grasptarget"]);
}

#[test]
fn the_shared_srdfs_name_parts_of_their_urdfs() {
    use ctask_geom::srdf::Srdf;
    use ctask_geom::urdf::{PackagePath, load_file};
    let Some(dir) = shared_robots() else { return };
    for (robot, arm, joints) in [
        ("panda/panda", "panda_arm", 7),
        ("ur5/ur5", "manipulator", 6),
    ] {
        let read = load_file(
            &dir.join(format!("{robot}.urdf")),
            &PackagePath::default(),
            &mut MeshBudget::ONE_ROBOT.clone(),
        )
        .expect("the URDF is there");
        assert_eq!(read.problems, [], "{robot}");
        let urdf = read.urdf.expect("a tree");
        let text = std::fs::read_to_string(dir.join(format!("{robot}.srdf"))).expect("exists");
        let srdf = Srdf::read(&text).expect("the SRDF reads");
        assert_eq!(srdf.check(&urdf), [], "{robot}");
        let parts = srdf.group_parts(arm, &urdf).expect("the arm group");
        let moving = parts
            .joints
            .iter()
            .filter(|&&j| urdf.joints[j].kind != ctask_geom::urdf::UrdfJointKind::Fixed)
            .count();
        assert_eq!(moving, joints, "{robot}");
        assert!(!srdf.disabled_collisions.is_empty());
    }
}

#[test]
fn the_example_pandas_meshes_decompose_into_parts_within_their_hulls() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/robots/panda/panda.urdf");
    let (u, problems) = read_file(&path);
    assert_eq!(problems, []);
    let mut split = 0;
    for c in u.links.iter().flat_map(|l| &l.collisions) {
        let Geometry::Mesh {
            hull: Some(hull), ..
        } = &c.geometry
        else {
            continue;
        };
        let parts = c.geometry.decomposed();
        assert!(!parts.is_empty() && parts.len() <= 16, "{}", parts.len());
        split += usize::from(parts.len() > 1);
        // Each part lies within the hull's box, up to a hair.
        let (lo, hi) = hull.iter().fold(
            (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN)),
            |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
        );
        for s in &parts {
            let Shape::ConvexMesh { points } = s else {
                panic!("a part is a convex mesh: {s:?}")
            };
            for p in points {
                assert!(
                    (p.coords - lo).min() >= -1e-6 && (hi - p.coords).min() >= -1e-6,
                    "{p} outside the hull's box"
                );
            }
        }
        // The same mesh gives the same parts.
        assert_eq!(c.geometry.decomposed(), parts);
    }
    assert!(split >= 5, "{split} meshes split");
}
