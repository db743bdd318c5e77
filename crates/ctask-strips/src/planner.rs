//! One call from a ground task, a start state and a goal to a plan: the configuration
//! names a search and a heuristic, and the default is what works best on the benchmarks.

use crate::heuristic::{Blind, CostModel, FF, GoalCount, Heuristic, LandmarkCount, RelaxedCost};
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
    /// Landmark counting (path-dependent; lazy search follows its paths, eager search
    /// evaluates every state as a start).
    Landmarks,
    /// h_FF and landmark counting, each with its own open lists, as in LAMA's first
    /// search; only lazy search alternates them, the others use h_FF alone.
    FfLandmarks,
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
            "lm" | "lm-count" => HeuristicKind::Landmarks,
            "ff+lm" | "lama" => HeuristicKind::FfLandmarks,
            _ => {
                return Err(format!(
                    "unknown heuristic `{s}`: expected ff, add, max, blind, goal-count, lm or ff+lm"
                ));
            }
        })
    }
}

impl FromStr for CostModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Ok(match s {
            "real" | "normal" => CostModel::Real,
            "one" | "unit" => CostModel::One,
            "plus-one" | "plusone" => CostModel::PlusOne,
            _ => {
                return Err(format!(
                    "unknown cost model `{s}`: expected real, one or plus-one"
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
            HeuristicKind::Landmarks => "lm",
            HeuristicKind::FfLandmarks => "ff+lm",
        })
    }
}

/// A search, a heuristic, and how the heuristic counts operator costs (`None`: the
/// search's own choice, see [`PlannerConfig::cost_model`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct PlannerConfig {
    pub search: SearchKind,
    pub heuristic: HeuristicKind,
    pub costs: Option<CostModel>,
}

impl PlannerConfig {
    /// The cost model of the heuristic. Greedy searches look for any plan quickly, and
    /// counting steps guides them best where some operators cost nothing (as in LAMA's
    /// first search); A* and weighted A* minimise cost, so their heuristics count it.
    pub fn cost_model(&self) -> CostModel {
        self.costs.unwrap_or(match self.search {
            SearchKind::LazyGbfs | SearchKind::EagerGbfs => CostModel::One,
            SearchKind::AStar | SearchKind::WeightedAStar(_) => CostModel::Real,
        })
    }
}

/// Builds the heuristics of a configuration for a task: one, or for
/// [`HeuristicKind::FfLandmarks`] under lazy search, h_FF and landmark counting.
pub fn make_heuristics(config: PlannerConfig, task: &GroundTask) -> Vec<Box<dyn Heuristic>> {
    let costs = config.cost_model();
    let ff = || Box::new(FF::with_costs(task, costs)) as Box<dyn Heuristic>;
    match config.heuristic {
        HeuristicKind::FfLandmarks if config.search == SearchKind::LazyGbfs => {
            vec![ff(), Box::new(LandmarkCount::new(task, costs))]
        }
        HeuristicKind::Ff | HeuristicKind::FfLandmarks => vec![ff()],
        HeuristicKind::Add => vec![Box::new(RelaxedCost::add_with_costs(task, costs))],
        HeuristicKind::Max => vec![Box::new(RelaxedCost::max_with_costs(task, costs))],
        HeuristicKind::Blind => vec![Box::new(Blind::new(task))],
        HeuristicKind::GoalCount => vec![Box::new(GoalCount::new(task))],
        HeuristicKind::Landmarks => vec![Box::new(LandmarkCount::new(task, costs))],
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
    let mut hs = make_heuristics(config, task);
    let mut refs: Vec<&mut dyn Heuristic> = hs
        .iter_mut()
        .map(|h| -> &mut dyn Heuristic { h.as_mut() })
        .collect();
    plan_with_all(task, init, goal, &mut refs, config.search, budget)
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
    plan_with_all(task, init, goal, &mut [h], search, budget)
}

/// Like [`plan_with`], with several heuristics: lazy search alternates between them, the
/// other searches use the first.
pub fn plan_with_all(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    hs: &mut [&mut dyn Heuristic],
    search: SearchKind,
    budget: &Budget,
) -> (Outcome, SearchStats) {
    if goal.alternatives.is_empty() {
        // Grounding proved the goal unreachable.
        return (Outcome::Unsolvable, SearchStats::default());
    }
    assert!(!hs.is_empty(), "a search needs a heuristic");
    let eager = match search {
        SearchKind::LazyGbfs => {
            return lazy_search(task, init, goal, hs, LazyConfig { preferred: true }, budget);
        }
        SearchKind::EagerGbfs => EagerConfig::gbfs(true),
        SearchKind::AStar => EagerConfig::astar(),
        SearchKind::WeightedAStar(w) => EagerConfig::wastar(w),
    };
    eager_search(task, init, goal, &mut *hs[0], eager, budget)
}
