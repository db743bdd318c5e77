//! The planner conformance test: every planner solves, re-solves and honestly gives up on
//! the same small problems, and rejects bad input the same way (after OMPL's PlannerTest).

use ctask_index::rng::SeededRng;
use ctask_motion::{
    CBiRrt, CBiRrtConfig, FnChecker, JointSpace, Planner, Prm, PrmConfig, Problem, Rrt, RrtConfig,
    RrtConnect, RrtConnectConfig, SpaceInfo, Status, Termination,
};

/// The unit square with a wall at x in [0.45, 0.55] that has a gap at y in [0.45, 0.55],
/// and a closed box around (0.85, 0.85) whose inside is free but unreachable.
fn valid(s: &[f64]) -> bool {
    let (x, y) = (s[0], s[1]);
    let wall = (0.45..=0.55).contains(&x) && !(0.45..=0.55).contains(&y);
    let ring = (0.75..=0.95).contains(&x) && (0.75..=0.95).contains(&y);
    let inside = (0.8..=0.9).contains(&x) && (0.8..=0.9).contains(&y);
    !wall && (!ring || inside)
}

fn space() -> JointSpace {
    JointSpace::new(&[[0.0, 1.0], [0.0, 1.0]], 0.005).expect("valid space")
}

type Make = fn() -> Box<dyn Planner<JointSpace>>;

fn planners() -> Vec<(&'static str, Make)> {
    vec![
        ("rrt-connect", || {
            Box::new(RrtConnect::new(RrtConnectConfig::default()))
        }),
        ("rrt", || Box::new(Rrt::new(RrtConfig::default()))),
        ("prm", || Box::new(Prm::new(PrmConfig::default()))),
        ("cbirrt", || {
            Box::new(CBiRrt::new(CBiRrtConfig::default(), None))
        }),
    ]
}

fn budget() -> Termination {
    // An iteration cap keeps the test independent of machine speed.
    Termination {
        max_iterations: Some(20_000),
        ..Termination::seconds(30.0)
    }
}

fn check_path(si: &mut SpaceInfo<'_, JointSpace>, problem: &Problem, sol: &ctask_motion::Solution) {
    assert!(sol.solved(), "{:?}", sol.status);
    let (s, g) = (
        sol.start_index.expect("solved"),
        sol.goal_index.expect("solved"),
    );
    assert_eq!(sol.path.first(), Some(&problem.starts[s]));
    assert_eq!(sol.path.last(), Some(&problem.goals[g]));
    assert!(
        si.path_valid(&sol.path),
        "the returned path is valid at the space's resolution"
    );
}

#[test]
fn every_planner_solves_and_re_solves() {
    for (name, make) in planners() {
        let space = space();
        let mut c = FnChecker(valid);
        let mut si = SpaceInfo::new(&space, &mut c);
        let mut planner = make();
        assert_eq!(planner.name(), name);
        let mut rng = SeededRng::new(1);
        let p1 = Problem::single(vec![0.1, 0.1], vec![0.9, 0.1]);
        let sol = planner.solve(&mut si, &p1, &budget(), &mut rng);
        check_path(&mut si, &p1, &sol);
        assert!(
            sol.stats.validity_checks > 0 && sol.stats.motion_checks > 0,
            "{name}: {:?}",
            sol.stats
        );
        // A second query in the same world, from the other side.
        let p2 = Problem::single(vec![0.9, 0.6], vec![0.1, 0.9]);
        let sol = planner.solve(&mut si, &p2, &budget(), &mut rng);
        check_path(&mut si, &p2, &sol);
    }
}

#[test]
fn every_planner_gives_up_within_budget_on_an_unreachable_goal() {
    for (name, make) in planners() {
        let space = space();
        let mut c = FnChecker(valid);
        let mut si = SpaceInfo::new(&space, &mut c);
        let mut planner = make();
        let p = Problem::single(vec![0.1, 0.1], vec![0.85, 0.85]);
        let term = Termination::iterations(2_000);
        let sol = planner.solve(&mut si, &p, &term, &mut SeededRng::new(2));
        assert_eq!(sol.status, Status::NoSolutionWithinBudget, "{name}");
        assert!(sol.path.is_empty());
    }
}

#[test]
fn every_planner_reports_bad_endpoints() {
    for (name, make) in planners() {
        let space = space();
        let mut c = FnChecker(valid);
        let mut si = SpaceInfo::new(&space, &mut c);
        let mut planner = make();
        let mut rng = SeededRng::new(3);
        let t = budget();
        let in_wall = vec![0.5, 0.9];
        let cases = [
            (
                Problem::single(in_wall.clone(), vec![0.9, 0.1]),
                Status::InvalidStart,
            ),
            (
                Problem::single(vec![0.1, 0.1], in_wall.clone()),
                Status::InvalidGoal,
            ),
            (
                Problem::single(vec![f64::NAN, 0.1], vec![0.9, 0.1]),
                Status::InvalidStart,
            ),
            (
                Problem::single(vec![0.1, 0.1], vec![2.0, 0.1]),
                Status::InvalidGoal,
            ),
        ];
        for (p, want) in cases {
            assert_eq!(
                planner.solve(&mut si, &p, &t, &mut rng).status,
                want,
                "{name}: {p:?}"
            );
        }
        let wrong_dim = Problem::single(vec![0.1], vec![0.9, 0.1]);
        assert!(matches!(
            planner.solve(&mut si, &wrong_dim, &t, &mut rng).status,
            Status::BadInput(_)
        ));
        let empty = Problem {
            starts: vec![],
            goals: vec![vec![0.9, 0.1]],
        };
        assert!(matches!(
            planner.solve(&mut si, &empty, &t, &mut rng).status,
            Status::BadInput(_)
        ));
    }
}

#[test]
fn goal_sets_use_any_valid_goal() {
    for (name, make) in planners() {
        let space = space();
        let mut c = FnChecker(valid);
        let mut si = SpaceInfo::new(&space, &mut c);
        let mut planner = make();
        // One goal in the wall, one unreachable, one reachable.
        let p = Problem {
            starts: vec![vec![0.5, 0.1], vec![0.1, 0.1]],
            goals: vec![vec![0.5, 0.9], vec![0.85, 0.85], vec![0.9, 0.3]],
        };
        let sol = planner.solve(&mut si, &p, &budget(), &mut SeededRng::new(4));
        check_path(&mut si, &p, &sol);
        assert_eq!(sol.goal_index, Some(2), "{name}");
        assert_eq!(
            sol.start_index,
            Some(1),
            "{name}: the start in the wall is skipped"
        );
    }
}

#[test]
fn same_seed_same_path() {
    for (name, make) in planners() {
        let run = |seed| {
            let space = space();
            let mut c = FnChecker(valid);
            let mut si = SpaceInfo::new(&space, &mut c);
            let p = Problem::single(vec![0.1, 0.1], vec![0.9, 0.1]);
            make()
                .solve(&mut si, &p, &budget(), &mut SeededRng::new(seed))
                .path
        };
        assert_eq!(run(7), run(7), "{name}");
    }
}

#[test]
fn prm_reuses_its_roadmap() {
    let space = space();
    let mut c = FnChecker(valid);
    let mut si = SpaceInfo::new(&space, &mut c);
    let mut prm = Prm::new(PrmConfig::default());
    let mut rng = SeededRng::new(5);
    let p = Problem::single(vec![0.1, 0.1], vec![0.9, 0.1]);
    assert!(prm.solve(&mut si, &p, &budget(), &mut rng).solved());
    let after_first = prm.roadmap_len();
    // The same query again: the roadmap already joins the two sides, so only the two
    // endpoints are added and no sampling is needed.
    let sol = prm.solve(&mut si, &p, &budget(), &mut rng);
    assert!(sol.solved());
    assert_eq!(prm.roadmap_len(), after_first + 2);
    <Prm as Planner<JointSpace>>::clear(&mut prm);
    assert_eq!(prm.roadmap_len(), 0);
}
