//! Planning on ctask-geom models: the geometric checker, joint-group spaces, a TSR-constrained
//! plan with CBiRRT, and the shared benchmark suite (skipped with the reason printed where
//! `../shared` is absent, failed then under `CTASK_REQUIRE_SHARED=1`).

use ctask_geom::{
    CollisionConfig, CollisionModel, IkConfig, JointKind, PlanarChain, Pose, RobotBuilder, Shape,
    Tsr, VarLimit, World, solve_ik,
};

use ctask_index::rng::SeededRng;
use ctask_motion::robot_checker::TsrConstraint;
use ctask_motion::suite::parse_suite;
use ctask_motion::{
    AnySpace, CBiRrt, CBiRrtConfig, Constraint, Planner, Problem, RobotChecker, RrtConnect,
    RrtConnectConfig, SimplifyConfig, SpaceInfo, StateSpace, Status, Termination, ValidityChecker,
    group_space, path_length, simplify,
};

/// A 3-link planar arm (unit links) with a tool at its tip and a post in front of it.
fn arm() -> (ctask_geom::Robot, World) {
    let mut b = RobotBuilder::new("arm3");
    b.link("base");
    let links = b.planar_chain(&PlanarChain {
        link: "l",
        joint: "j",
        parent: "base",
        origin: Pose::identity(),
        spacing: 1.0,
        limits: vec![VarLimit::new(-3.0, 3.0); 3],
    });
    for name in links {
        b.geometry(
            &name,
            Shape::cuboid(0.5, 0.02, 0.02),
            Pose::translation(0.5, 0.0, 0.0),
        );
    }
    b.tool("tip", "l2", Pose::translation(1.0, 0.0, 0.0));
    let robot = b.build().expect("valid arm");
    let mut w = World::new();
    w.add_object(
        "post",
        Shape::cuboid(0.1, 0.1, 0.5),
        World::WORLD,
        Pose::translation(0.0, 2.0, 0.0),
    )
    .expect("valid post");
    (robot, w)
}

#[test]
fn checker_rejects_collisions_nan_and_out_of_limits() {
    let (robot, world) = arm();
    let model = CollisionModel::new(&robot, &world, CollisionConfig::non_adjacent(&robot));
    let mut c = RobotChecker::new(&robot, &model, vec![0, 1, 2], robot.neutral()).expect("valid");
    assert!(c.is_valid(&[0.0, 0.0, 0.0]));
    // Pointing straight up through the post.
    assert!(!c.is_valid(&[std::f64::consts::FRAC_PI_2, 0.0, 0.0]));
    assert!(!c.is_valid(&[f64::NAN, 0.0, 0.0]));
    assert!(!c.is_valid(&[3.5, 0.0, 0.0]));
    assert!(!c.is_valid(&[0.0, 0.0]));
    assert!(RobotChecker::new(&robot, &model, vec![0, 7], robot.neutral()).is_err());
    assert!(RobotChecker::new(&robot, &model, vec![0], vec![0.0]).is_err());
}

#[test]
fn planar_base_groups_get_se2() {
    let mut b = RobotBuilder::new("base");
    b.link("world").link("body");
    b.joint(
        "base",
        JointKind::Planar,
        "world",
        "body",
        Pose::identity(),
        vec![
            VarLimit::new(0.0, 4.0),
            VarLimit::new(0.0, 3.0),
            VarLimit::angle(),
        ],
    );
    let r = b.build().expect("valid");
    assert!(matches!(
        group_space(&r, &[0, 1, 2], 0.01, 0.05),
        Ok(AnySpace::Se2(_))
    ));
    // Only part of the base: a plain box of joints, with the yaw wrapping.
    match group_space(&r, &[0, 2], 0.01, 0.05) {
        Ok(AnySpace::Joint(j)) => assert_eq!(j.wraps, vec![false, true]),
        other => panic!("expected a joint space, got {other:?}"),
    }
}

#[test]
fn cbirrt_keeps_the_tool_in_a_tsr() {
    let (robot, world) = arm();
    let model = CollisionModel::new(&robot, &world, CollisionConfig::non_adjacent(&robot));
    let tool = robot.tool_by_name("tip").expect("exists");
    // The tip must stay on the horizontal line y = 1 (x free, any heading in the plane).
    let tsr = Tsr::new(
        Pose::identity(),
        Pose::identity(),
        [
            [-3.0, 3.0],
            [1.0, 1.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [-3.2, 3.2],
        ],
    )
    .expect("valid TSR");
    let vars = vec![0, 1, 2];
    let mut rng = SeededRng::new(3);
    let ik = |x: f64, seed: &[f64], rng: &mut SeededRng| {
        let target = Pose::translation(x, 1.0, 0.0);
        solve_ik(
            &robot,
            tool,
            &vars,
            &target,
            seed,
            &IkConfig::default(),
            rng,
        )
        .expect("reachable")
        .q
    };
    let start = ik(1.5, &[0.3, 0.3, 0.3], &mut rng);
    let goal = ik(2.2, &[0.2, 0.2, 0.2], &mut rng);
    let space = group_space(&robot, &vars, 0.01, 0.01).expect("valid space");
    let mut checker =
        RobotChecker::new(&robot, &model, vars.clone(), robot.neutral()).expect("valid");
    let mut constraint = TsrConstraint::new(&robot, tool, vars.clone(), tsr, robot.neutral(), 1e-4);
    let mut si = SpaceInfo::new(&space, &mut checker);
    let mut planner = CBiRrt::new(
        CBiRrtConfig {
            step: Some(0.05),
            range: None,
        },
        Some(&mut constraint),
    );
    let sol = planner.solve(
        &mut si,
        &Problem::single(start, goal),
        &Termination::seconds(20.0),
        &mut rng,
    );
    assert_eq!(sol.status, Status::Solved);
    assert!(si.path_valid(&sol.path));
    for q in &sol.path {
        assert!(
            constraint.distance(q) <= 1e-4,
            "every node satisfies the TSR"
        );
    }
    // A start off the constraint is refused.
    let mut planner = CBiRrt::new(CBiRrtConfig::default(), Some(&mut constraint));
    let off = Problem::single(vec![0.0, 0.0, 0.0], sol.path[0].clone());
    assert_eq!(
        planner
            .solve(&mut si, &off, &Termination::iterations(10), &mut rng)
            .status,
        Status::InvalidStart
    );
}

#[test]
fn start_in_collision_is_reported_not_planned() {
    let (robot, world) = arm();
    let model = CollisionModel::new(&robot, &world, CollisionConfig::non_adjacent(&robot));
    let space = group_space(&robot, &[0, 1, 2], 0.01, 0.01).expect("valid");
    let mut checker =
        RobotChecker::new(&robot, &model, vec![0, 1, 2], robot.neutral()).expect("valid");
    let mut si = SpaceInfo::new(&space, &mut checker);
    let p = Problem::single(
        vec![std::f64::consts::FRAC_PI_2, 0.0, 0.0],
        vec![0.0, 0.0, 0.0],
    );
    let sol = RrtConnect::default().solve(
        &mut si,
        &p,
        &Termination::iterations(100),
        &mut SeededRng::new(1),
    );
    assert_eq!(sol.status, Status::InvalidStart);
}

fn shared_suite(test: &str) -> Option<String> {
    let path = ctask_testenv::shared_or_skip(test, "benchmarks/motion/problems.json")?;
    Some(std::fs::read_to_string(path).expect("the shared motion suite is readable"))
}

#[test]
fn shared_suite_builds_and_its_endpoints_are_valid() {
    let Some(text) = shared_suite("shared_suite_builds_and_its_endpoints_are_valid") else {
        return;
    };
    let suite = parse_suite(&text).expect("the shared suite parses");
    assert_eq!(suite.len(), 6);
    for p in &suite {
        let mut c = p.checker();
        assert!(
            p.space.satisfies_bounds(&p.start) && c.is_valid(&p.start),
            "{}: start",
            p.id
        );
        assert!(
            p.space.satisfies_bounds(&p.goal) && c.is_valid(&p.goal),
            "{}: goal",
            p.id
        );
        // The straight line is blocked in every problem of the suite.
        let mut si = SpaceInfo::new(&p.space, &mut c);
        assert!(!si.check_motion(&p.start, &p.goal), "{}", p.id);
    }
}

#[test]
fn shared_suite_problems_solve_and_simplify() {
    let Some(text) = shared_suite("shared_suite_problems_solve_and_simplify") else {
        return;
    };
    let suite = parse_suite(&text).expect("the shared suite parses");
    for id in ["arm3_shelves", "se2_bugtrap"] {
        let p = suite.iter().find(|p| p.id == id).expect("in the suite");
        let mut c = p.checker();
        let mut si = SpaceInfo::new(&p.space, &mut c);
        let mut rng = SeededRng::new(1);
        let mut planner = RrtConnect::new(RrtConnectConfig {
            range: Some(p.range),
        });
        let sol = planner.solve(
            &mut si,
            &Problem::single(p.start.clone(), p.goal.clone()),
            &Termination::seconds(60.0),
            &mut rng,
        );
        assert!(sol.solved(), "{id}: {:?}", sol.status);
        let mut path = sol.path;
        let raw = path_length(&p.space, &path);
        simplify(&mut si, &mut path, &SimplifyConfig::default(), &mut rng);
        assert!(path_length(&p.space, &path) <= raw);
        let mut fresh = p.checker();
        let mut check = SpaceInfo::new(&p.space, &mut fresh);
        assert!(
            check.path_valid(&path),
            "{id}: the simplified path is valid"
        );
        assert_eq!(path.first(), Some(&p.start));
        assert_eq!(path.last(), Some(&p.goal));
    }
}

#[test]
fn malformed_suites_are_errors_with_locations() {
    match parse_suite("{\"format\": \"motion-anchor-suite/1\", \"problems\": [\n  {\"id\": 3}\n]}")
    {
        Err(e) => assert!(e.to_string().contains("line 2"), "{e}"),
        Ok(_) => panic!("a problem without fields must not parse"),
    }
    assert!(parse_suite("{\"format\": \"other\", \"problems\": []}").is_err());
    let bad_box = r#"{"format": "motion-anchor-suite/1", "problems": [{"id": "p", "kind": "se2_rigid",
        "robot": {"half_extents": [0.1, 0.1]}, "limits": [[0, 1], [0, 1], [-3.14, 3.14]],
        "start": [0.5, 0.5, 0], "goal": [0.6, 0.5, 0], "obstacles": [{"min": [0.2, 0.2], "max": [0.1, 0.3]}],
        "motion_check": {"max_step_xy": 0.01, "max_step_theta": 0.05}, "planner_range": 0.3, "time_limit_s": 1}]}"#;
    match parse_suite(bad_box) {
        Err(e) => assert!(e.to_string().contains("positive"), "{e}"),
        Ok(_) => panic!("an inverted box must be refused"),
    }
    let inverted = bad_box
        .replace(r#"[{"min": [0.2, 0.2], "max": [0.1, 0.3]}]"#, "[]")
        .replace("[[0, 1], [0, 1]", "[[1, 0], [0, 1]");
    assert!(parse_suite(&inverted).is_err(), "inverted limits");
}
