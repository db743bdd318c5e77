//! Every search with every heuristic solves small tasks with valid plans; A* with an
//! admissible heuristic finds optimal plans; unsolvable tasks are proved unsolvable.

mod common;

use common::*;
use ctask_strips::*;

#[test]
fn every_configuration_solves_blocks_and_gripper_with_valid_plans() {
    let tasks = [
        blocks(4, &[&[0, 1, 2, 3]], &[&[3, 2, 1, 0]]),
        blocks(5, &[&[0, 1], &[2, 3, 4]], &[&[4, 0], &[1, 2, 3]]),
        gripper(3),
    ];
    for t in &tasks {
        for c in configs() {
            let plan = solve(t, c).unwrap_or_else(|| panic!("{c:?} found no plan"));
            validate(t, &plan).unwrap_or_else(|e| panic!("{c:?} gave an invalid plan: {e}"));
        }
    }
}

#[test]
fn astar_with_hmax_and_blind_search_find_known_optima() {
    // Reversing a tower of 3: unstack, put-down, unstack, stack, pick-up, stack = 6; of 4:
    // two steps more per block = 8. Gripper with 2 balls: pick, pick, move, drop, drop = 5;
    // with 4 balls 11 (IPC prob01's optimum).
    let cases: [(LiftedTask, usize); 4] = [
        (blocks(3, &[&[0, 1, 2]], &[&[2, 1, 0]]), 6),
        (blocks(4, &[&[0, 1, 2, 3]], &[&[3, 2, 1, 0]]), 8),
        (gripper(2), 5),
        (gripper(4), 11),
    ];
    for (t, optimum) in &cases {
        for h in [HeuristicKind::Max, HeuristicKind::Blind] {
            let plan = solve(
                t,
                PlannerConfig {
                    search: SearchKind::AStar,
                    heuristic: h,
                    costs: None,
                },
            )
            .expect("solvable");
            validate(t, &plan).expect("valid");
            assert_eq!(plan.len(), *optimum, "A* with {h} is not optimal");
        }
        // Greedy search is never shorter than the optimum.
        let gbfs = solve(t, PlannerConfig::default()).expect("solvable");
        assert!(gbfs.len() >= *optimum);
    }
}

#[test]
fn goal_already_true_gives_the_empty_plan() {
    let t = blocks(3, &[&[0, 1, 2]], &[&[0, 1, 2]]);
    for c in configs() {
        assert_eq!(solve(&t, c), Some(vec![]), "{c:?}");
    }
}

#[test]
fn unreachable_goal_is_proved_unsolvable() {
    // Gripper whose robot cannot move: `move` requires a fact nothing makes true.
    let t = stuck_gripper();
    let (g, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    assert!(
        g.goal.alternatives.is_empty(),
        "reachability already proves the goal unreachable"
    );
    for c in configs() {
        assert_eq!(solve(&t, c), None, "{c:?}");
    }
}

#[test]
fn unsolvable_with_reachable_goal_facts_exhausts_the_space() {
    // Blocks where the goal needs b0 on b1 and b1 on b0: each fact is reachable, not both.
    let mut t = blocks(2, &[&[0], &[1]], &[]);
    let on = t.predicate_named("on").expect("on");
    let (b0, b1) = (
        t.object_named("b0").expect("b0"),
        t.object_named("b1").expect("b1"),
    );
    t.goal = Formula::And(vec![
        Formula::Atom(Atom {
            pred: on,
            args: vec![Term::Object(b0), Term::Object(b1)],
        }),
        Formula::Atom(Atom {
            pred: on,
            args: vec![Term::Object(b1), Term::Object(b0)],
        }),
    ]);
    for search in [
        SearchKind::LazyGbfs,
        SearchKind::EagerGbfs,
        SearchKind::AStar,
    ] {
        assert_eq!(
            solve(
                &t,
                PlannerConfig {
                    search,
                    heuristic: HeuristicKind::Ff,
                    costs: None,
                }
            ),
            None
        );
    }
}

#[test]
fn expansion_budget_is_honoured() {
    let t = blocks(
        8,
        &[&[0, 1, 2, 3, 4, 5, 6, 7]],
        &[&[7, 6, 5, 4, 3, 2, 1, 0]],
    );
    let (g, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    let budget = Budget {
        max_expansions: Some(3),
        ..Budget::default()
    };
    let (outcome, stats) = plan(
        &g,
        &g.init,
        &g.goal,
        PlannerConfig {
            search: SearchKind::AStar,
            heuristic: HeuristicKind::Blind,
            costs: None,
        },
        &budget,
    );
    assert_eq!(outcome, Outcome::Exhausted(Exhausted::Expansions));
    assert!(stats.expanded <= 3);
    let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let budget = Budget {
        cancel: Some(cancel),
        ..Budget::default()
    };
    let (outcome, _) = plan(&g, &g.init, &g.goal, PlannerConfig::default(), &budget);
    assert_eq!(outcome, Outcome::Exhausted(Exhausted::Cancelled));
}

#[test]
fn one_grounding_plans_from_many_states_and_goals() {
    // Ground once over all fluent atoms, then plan between several tower configurations.
    let t = blocks(4, &[&[0], &[1], &[2], &[3]], &[&[0]]);
    let (g, _) = ground(
        &t,
        &GroundConfig {
            reachability: Reachability::AllFluents,
            ..GroundConfig::default()
        },
    )
    .expect("grounds");
    assert!(g.all_fluents);
    let configs: [(&[&[usize]], &[&[usize]]); 3] = [
        (&[&[0, 1, 2, 3]], &[&[3, 2, 1, 0]]),
        (&[&[3], &[2, 1], &[0]], &[&[0, 1, 2, 3]]),
        (&[&[1, 0, 3, 2]], &[&[2], &[3], &[1, 0]]),
    ];
    for (init, goal) in configs {
        let other = blocks(4, init, goal);
        let is_static = |_: &GroundAtom| false;
        let s = g
            .state_from_atoms(&other.init, is_static)
            .expect("every fluent atom is a fact");
        let Formula::And(parts) = &other.goal else {
            panic!("conjunctive goal")
        };
        let pos = parts
            .iter()
            .map(|f| match f {
                Formula::Atom(a) => g
                    .fact(&GroundAtom {
                        pred: a.pred,
                        args: a
                            .args
                            .iter()
                            .map(|t| match t {
                                Term::Object(o) => *o,
                                Term::Var(_) => unreachable!(),
                            })
                            .collect(),
                    })
                    .expect("fact"),
                _ => panic!("atom"),
            })
            .collect();
        let goal = Goal {
            alternatives: vec![GoalConj { pos, neg: vec![] }],
        };
        let Outcome::Solved(ops) = plan(
            &g,
            &s,
            &goal,
            PlannerConfig::default(),
            &Budget::seconds(30.0),
        )
        .0
        else {
            panic!("solvable")
        };
        let steps: Vec<PlanStep> = ops.iter().map(|o| g.op(*o).step()).collect();
        validate(&other, &steps).expect("valid from the new state");
    }
}

#[test]
fn same_input_gives_the_same_plan() {
    let t = gripper(6);
    let a = solve(&t, PlannerConfig::default());
    for _ in 0..3 {
        assert_eq!(solve(&t, PlannerConfig::default()), a);
    }
}
