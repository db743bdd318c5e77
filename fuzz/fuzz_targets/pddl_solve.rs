//! Plans every PDDL task the front end accepts, with small budgets, and holds the planner to
//! two oracles: a plan it finds must pass the independent validator (which replays it on
//! the lifted task), and no configuration may prove unsolvable a task another solves. The
//! first half of the input is the domain file and the second half the problem file. Any
//! panic, overrun budget or disagreement is a bug.

#![no_main]

use ctask_check::pddl::load_task;
use ctask_strips::{
    Budget, GroundConfig, HeuristicKind, Outcome, PlanError, PlanStep, PlannerConfig, SearchKind,
    ground, plan, validate,
};
use ctask_syntax::SourceMap;
use libfuzzer_sys::fuzz_target;
use std::time::{Duration, Instant};

fuzz_target!(|data: &[u8]| {
    let (domain, problem) = data.split_at(data.len() / 2);
    let mut sources = SourceMap::new();
    let (Some(task), _) = load_task(&mut sources, ("domain.pddl", domain), ("problem.pddl", problem))
    else {
        return;
    };
    let limit = Duration::from_millis(200);
    let start = Instant::now();
    let config = GroundConfig {
        max_ops: 100_000,
        max_work: 10_000_000,
        max_bytes: 256 << 20,
        deadline: Some(start + limit),
        ..GroundConfig::default()
    };
    let Ok((g, _)) = ground(&task, &config) else {
        return;
    };
    // Grounding stops within its deadline (and a generous margin for a slow machine).
    assert!(start.elapsed() < limit * 10, "grounding overran its deadline: {:?}", start.elapsed());
    let configs = [
        PlannerConfig { search: SearchKind::LazyGbfs, heuristic: HeuristicKind::Ff, costs: None },
        PlannerConfig { search: SearchKind::EagerGbfs, heuristic: HeuristicKind::Add, costs: None },
        PlannerConfig { search: SearchKind::AStar, heuristic: HeuristicKind::Max, costs: None },
        PlannerConfig { search: SearchKind::AStar, heuristic: HeuristicKind::Blind, costs: None },
    ];
    let mut solved = None;
    let mut unsolvable = None;
    for c in configs {
        let budget = Budget {
            deadline: Some(Instant::now() + limit),
            max_expansions: Some(5_000),
            cancel: None,
        };
        let (outcome, _) = plan(&g, &g.init, &g.goal, c, &budget);
        match outcome {
            Outcome::Solved(ops) => {
                let steps: Vec<PlanStep> = ops.iter().map(|o| g.op(*o).step()).collect();
                match validate(&task, &steps) {
                    Ok(_) | Err(PlanError::TooLarge { .. }) => {}
                    Err(e) => panic!("{c:?} found a plan that does not validate: {e}"),
                }
                solved = Some(c);
            }
            Outcome::Unsolvable => unsolvable = Some(c),
            Outcome::Exhausted(_) => {}
        }
    }
    if let (Some(s), Some(u)) = (solved, unsolvable) {
        panic!("{s:?} solves a task {u:?} proves unsolvable");
    }
});
