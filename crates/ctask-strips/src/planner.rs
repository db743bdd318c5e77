//! One call from a ground task, a start state and a goal to a plan: the configuration
//! names a search and a heuristic, and the default is what works best on the benchmarks.

use crate::heuristic::{Blind, FF, GoalCount, Heuristic, RelaxedCost};
use crate::search::{
    Budget, EagerConfig, LazyConfig, Outcome, SearchStats, eager_search, lazy_search,
};
use crate::task::{Goal, GroundTask};
use std::fmt;
use std::str::FromStr;

/// The search algorithms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SearchKind {
    /// Lazy greedy best-first search with preferred operators.
    #[default]
    LazyGbfs,
    /// Eager greedy best-first search with preferred operators.
    EagerGbfs,
    /// A* (optimal with an admissible heuristic).
    AStar,
    /// Weighted A* with the given weight on h.
    WeightedAStar(u32),
}

/// The heuristics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HeuristicKind {
    #[default]
    Ff,
    Add,
    Max,
    Blind,
    GoalCount,
}

impl FromStr for SearchKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Ok(match s {
            "lazy-gbfs" | "lazy" | "gbfs" => SearchKind::LazyGbfs,
            "eager-gbfs" | "eager" => SearchKind::EagerGbfs,
            "astar" | "a*" => SearchKind::AStar,
            _ => {
                if let Some(w) = s.strip_prefix("wastar") {
                    let w = w.trim_start_matches(['-', ':', '=']);
                    let w = if w.is_empty() {
                        Ok(5)
                    } else {
                        w.parse::<u32>()
                    };
                    match w {
                        Ok(w) if w >= 1 => SearchKind::WeightedAStar(w),
                        _ => return Err(format!("bad weight in `{s}`: expected e.g. `wastar-5`")),
                    }
                } else {
                    return Err(format!(
                        "unknown search `{s}`: expected lazy-gbfs, eager-gbfs, astar or wastar-W"
                    ));
                }
            }
        })
    }
}

impl FromStr for HeuristicKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Ok(match s {
            "ff" | "hff" => HeuristicKind::Ff,
            "add" | "hadd" => HeuristicKind::Add,
            "max" | "hmax" => HeuristicKind::Max,
            "blind" => HeuristicKind::Blind,
            "goal-count" | "gc" => HeuristicKind::GoalCount,
            _ => {
                return Err(format!(
                    "unknown heuristic `{s}`: expected ff, add, max, blind or goal-count"
                ));
            }
        })
    }
}

impl fmt::Display for SearchKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SearchKind::LazyGbfs => write!(f, "lazy-gbfs"),
            SearchKind::EagerGbfs => write!(f, "eager-gbfs"),
            SearchKind::AStar => write!(f, "astar"),
            SearchKind::WeightedAStar(w) => write!(f, "wastar-{w}"),
        }
    }
}

impl fmt::Display for HeuristicKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            HeuristicKind::Ff => "ff",
            HeuristicKind::Add => "add",
            HeuristicKind::Max => "max",
            HeuristicKind::Blind => "blind",
            HeuristicKind::GoalCount => "goal-count",
        })
    }
}

/// A search and a heuristic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct PlannerConfig {
    pub search: SearchKind,
    pub heuristic: HeuristicKind,
}

/// Builds the heuristic for a task.
pub fn make_heuristic(kind: HeuristicKind, task: &GroundTask) -> Box<dyn Heuristic> {
    match kind {
        HeuristicKind::Ff => Box::new(FF::new(task)),
        HeuristicKind::Add => Box::new(RelaxedCost::add(task)),
        HeuristicKind::Max => Box::new(RelaxedCost::max(task)),
        HeuristicKind::Blind => Box::new(Blind::new(task)),
        HeuristicKind::GoalCount => Box::new(GoalCount::new(task)),
    }
}

/// Plans from `init` to `goal` in a ground task. The task is not changed, so one grounding
/// serves any number of calls with different start states and goals.
pub fn plan(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    config: PlannerConfig,
    budget: &Budget,
) -> (Outcome, SearchStats) {
    let mut h = make_heuristic(config.heuristic, task);
    plan_with(task, init, goal, h.as_mut(), config.search, budget)
}

/// Like [`plan`], with a heuristic the caller keeps (to reuse its tables across calls).
pub fn plan_with(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    h: &mut dyn Heuristic,
    search: SearchKind,
    budget: &Budget,
) -> (Outcome, SearchStats) {
    if goal.alternatives.is_empty() {
        // Grounding proved the goal unreachable.
        return (Outcome::Unsolvable, SearchStats::default());
    }
    match search {
        SearchKind::LazyGbfs => {
            lazy_search(task, init, goal, h, LazyConfig { preferred: true }, budget)
        }
        SearchKind::EagerGbfs => eager_search(task, init, goal, h, EagerConfig::gbfs(true), budget),
        SearchKind::AStar => eager_search(task, init, goal, h, EagerConfig::astar(), budget),
        SearchKind::WeightedAStar(w) => {
            eager_search(task, init, goal, h, EagerConfig::wastar(w), budget)
        }
    }
}
