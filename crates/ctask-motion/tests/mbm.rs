//! The MotionBenchMaker suite of `../shared/benchmarks/mbm/` loads, its starts are free
//! under the spheres, and RRT-Connect solves a problem with a path that the re-check passes.

use ctask_geom::{ContactPart, Pose, forward_kinematics};
use ctask_index::rng::SeededRng;
use ctask_motion::mbm::{MbmSuite, Model, load_suite};
use ctask_motion::{
    Planner, Problem, RrtConnect, RrtConnectConfig, SpaceInfo, Termination, ValidityChecker,
};

fn suite() -> Option<MbmSuite> {
    let dir = ctask_testenv::shared_or_skip(module_path!(), "benchmarks/mbm")?;
    let text = std::fs::read_to_string(dir.join("problems.json")).expect("the suite file");
    Some(load_suite(&text, &dir).expect("the suite loads"))
}

/// What touches what at configuration `q` of problem `p`, by name.
fn contact(s: &MbmSuite, p: usize, which: Model, q: &[f64]) -> Option<String> {
    let p = &s.problems[p];
    let r = &s.robots[p.robot];
    let robot = r.robot(which);
    let model = s.model(p, which);
    let mut full = robot.neutral();
    for (&v, &x) in r.vars.iter().zip(q) {
        full[v] = x;
    }
    let mut lp = vec![Pose::identity(); robot.links().len()];
    forward_kinematics(robot, &full, &mut lp);
    let mut ws = model.workspace();
    let c = model.first_contact(&lp, &mut ws)?;
    let name = |part: ContactPart| match part {
        ContactPart::Link { link, .. } => robot.link(link).name.clone(),
        ContactPart::World(o) => p.world.objects()[o.idx()].name.clone(),
        ContactPart::Attached(i) => format!("attached {i}"),
        ContactPart::Floor => "the floor".to_string(),
    };
    Some(format!("{} – {}", name(c.a), name(c.b)))
}

#[test]
fn every_start_is_free_under_the_spheres() {
    let Some(s) = suite() else { return };
    assert_eq!(s.robots.len(), 2);
    assert_eq!(s.problems.len(), 209);
    let blocked: Vec<String> = (0..s.problems.len())
        .filter_map(|i| {
            let p = &s.problems[i];
            contact(&s, i, Model::Spheres, &p.start).map(|c| format!("{}: {c}", p.id))
        })
        .collect();
    assert_eq!(blocked, Vec::<String>::new());
}

#[test]
fn rrt_connect_solves_a_table_problem_of_each_robot_with_a_path_free_under_the_spheres() {
    let Some(s) = suite() else { return };
    for id in ["panda/table_pick/1", "ur5/table_pick/1"] {
        let p = s
            .problems
            .iter()
            .find(|p| p.id == id)
            .expect("in the suite");
        let r = &s.robots[p.robot];
        let model = s.model(p, Model::Spheres);
        let mut checker = s.checker(p, Model::Spheres, &model);
        assert!(checker.is_valid(&p.start), "{id}");
        let mut si = SpaceInfo::new(&r.space, &mut checker);
        let problem = Problem {
            starts: vec![p.start.clone()],
            goals: p.goals.clone(),
        };
        let mut planner = RrtConnect::new(RrtConnectConfig {
            range: Some(r.range),
        });
        let sol = planner.solve(
            &mut si,
            &problem,
            &Termination::iterations(100_000),
            &mut SeededRng::new(1),
        );
        assert!(sol.solved(), "{id}: {:?}", sol.status);
        assert_eq!(sol.path.first(), Some(&p.start));
        assert!(p.goals.contains(sol.path.last().expect("a path")));
        let mut fresh = s.checker(p, Model::Spheres, &model);
        assert!(
            SpaceInfo::new(&r.space, &mut fresh).path_valid(&sol.path),
            "{id}"
        );
    }
}
