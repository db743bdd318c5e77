//! The whole path on the shared IPC set: every pair parses, lowers and grounds; every
//! problem is solved by the default planner and its plan validated; A* with h_max matches
//! the optimal lengths measured by the peers on the problems small enough for it. Skipped
//! with the reason printed where `../shared` is absent, failed then under
//! `CTASK_REQUIRE_SHARED=1`.

use ctask_check::pddl::load_task;
use ctask_strips::{
    Budget, GroundConfig, HeuristicKind, LiftedTask, Outcome, PlanStep, PlannerConfig, SearchKind,
    ground, plan, validate,
};
use ctask_syntax::{SourceMap, has_errors};
use std::path::{Path, PathBuf};

fn load(domain: &Path, problem: &Path) -> LiftedTask {
    let mut sources = SourceMap::new();
    let d = std::fs::read(domain).expect("read domain");
    let p = std::fs::read(problem).expect("read problem");
    let (task, diags) = load_task(
        &mut sources,
        (&domain.display().to_string(), &d),
        (&problem.display().to_string(), &p),
    );
    assert!(!has_errors(&diags), "{}: {diags:?}", problem.display());
    task.expect("a task when there are no errors")
}

fn pairs(root: &Path) -> Option<Vec<(String, PathBuf, PathBuf)>> {
    let mut out = Vec::new();
    let mut domains: Vec<PathBuf> = std::fs::read_dir(root)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    domains.sort();
    for d in domains {
        let mut probs: Vec<PathBuf> = std::fs::read_dir(&d)
            .ok()?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        probs.retain(|p| {
            p.extension().is_some_and(|e| e == "pddl")
                && p.file_name().is_some_and(|n| n != "domain.pddl")
        });
        probs.sort();
        let name = d
            .file_name()
            .expect("dir name")
            .to_string_lossy()
            .into_owned();
        for p in probs {
            out.push((name.clone(), d.join("domain.pddl"), p));
        }
    }
    Some(out)
}

fn solve(task: &LiftedTask, config: PlannerConfig, budget: &Budget) -> Option<Vec<PlanStep>> {
    let (g, _) = ground(task, &GroundConfig::default()).expect("grounds");
    match plan(&g, &g.init, &g.goal, config, budget).0 {
        Outcome::Solved(ops) => Some(ops.iter().map(|o| g.op(*o).step()).collect()),
        _ => None,
    }
}

#[test]
fn every_shared_problem_grounds_solves_and_validates() {
    let test = "every_shared_problem_grounds_solves_and_validates";
    let Some(root) = ctask_testenv::shared_or_skip(test, "benchmarks/pddl") else {
        return;
    };
    let pairs = pairs(&root).expect("the benchmark folders are readable");
    assert_eq!(
        pairs.len(),
        80,
        "the shared set has 10 domains × 8 problems"
    );
    for (domain, d, p) in &pairs {
        let task = load(d, p);
        let (g, stats) = ground(&task, &GroundConfig::default()).expect("grounds");
        assert!(
            stats.operators > 0 && g.num_facts() > 0,
            "{domain}/{}",
            p.display()
        );
        let steps = solve(&task, PlannerConfig::default(), &Budget::seconds(120.0))
            .unwrap_or_else(|| panic!("{domain}/{}: no plan", p.display()));
        validate(&task, &steps)
            .unwrap_or_else(|e| panic!("{domain}/{}: invalid plan: {e}", p.display()));
    }
}

/// Optimal plan lengths the peers measured (A* with LM-cut, or h_max where LM-cut does not
/// run), keyed by domain and problem file.
fn known_optima(table: &Path) -> Vec<(String, String, usize)> {
    let text = std::fs::read_to_string(table).expect("the peers table is readable");
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let c: Vec<&str> = l.split('\t').collect();
            let optimal = c
                .get(2)
                .is_some_and(|p| *p == "fd-astar-lmcut" || *p == "fd-astar-hmax");
            if !optimal || c.get(3) != Some(&"1") {
                return None;
            }
            Some((c[0].to_string(), c[1].to_string(), c.get(5)?.parse().ok()?))
        })
        .collect()
}

#[test]
fn astar_with_hmax_finds_the_known_optima() {
    let test = "astar_with_hmax_finds_the_known_optima";
    let (Some(root), Some(table)) = (
        ctask_testenv::shared_or_skip(test, "benchmarks/pddl"),
        ctask_testenv::shared_or_skip(test, "benchmarks/peers/classical.tsv"),
    ) else {
        return;
    };
    let optima = known_optima(&table);
    assert!(!optima.is_empty(), "the peers table lists optimal plans");
    let mut checked = 0;
    for (domain, problem, optimum) in optima {
        // h_max is weak: only the short tasks are in reach of a test-time budget.
        if optimum > 12 {
            continue;
        }
        let dir = root.join(&domain);
        let task = load(&dir.join("domain.pddl"), &dir.join(&problem));
        let config = PlannerConfig {
            search: SearchKind::AStar,
            heuristic: HeuristicKind::Max,
            costs: None,
        };
        let budget = Budget {
            max_expansions: Some(2_000_000),
            ..Budget::default()
        };
        let Some(steps) = solve(&task, config, &budget) else {
            panic!("{domain}/{problem}: A* with h_max found no plan within the budget");
        };
        validate(&task, &steps).expect("valid");
        assert_eq!(
            steps.len(),
            optimum,
            "{domain}/{problem}: A* with h_max is not optimal"
        );
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} problems checked");
}
