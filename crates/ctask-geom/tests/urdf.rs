//! Loads the test URDF in `tests/data/` (written for these tests) and checks the model,
//! forward kinematics, IK and collision on it.

use ctask_geom::fk::tool_pose;
use ctask_geom::{
    CollisionConfig, CollisionModel, IkConfig, JointKind, MeshFiles, NoMeshes, Pose, Shape,
    UrdfError, UrdfOptions, Vector3, World, forward_kinematics, robot_from_urdf, solve_ik,
};
use ctask_index::rng::SeededRng;
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn load(options: &UrdfOptions) -> ctask_geom::Robot {
    let text = std::fs::read_to_string(data().join("test_arm.urdf")).expect("test URDF exists");
    let mut meshes = MeshFiles { base_dir: data() };
    robot_from_urdf(&text, &mut meshes, options).expect("the test URDF loads")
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
        Some(Shape::ConvexMesh { points }) if points.len() == 9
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
    assert!(matches!(
        robot_from_urdf(&text, &mut NoMeshes, &UrdfOptions::default()),
        Err(UrdfError::Mesh { .. })
    ));
    let mut missing = MeshFiles {
        base_dir: data().join("nowhere"),
    };
    assert!(matches!(
        robot_from_urdf(&text, &mut missing, &UrdfOptions::default()),
        Err(UrdfError::Mesh { .. })
    ));
}
