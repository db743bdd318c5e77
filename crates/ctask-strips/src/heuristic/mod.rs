//! Heuristics: estimates of the distance from a state to a goal. One file per heuristic;
//! the relaxed ones share one exploration of the delete relaxation ([`relaxed`]), and h_add
//! and h_max, which differ only in how it combines costs, are one evaluator ([`relaxed_cost`]).

pub mod blind;
pub mod ff;
pub mod goal_count;
pub mod landmarks;
pub mod lm_count;
pub mod relaxed;
pub mod relaxed_cost;

pub use blind::Blind;
pub use ff::FF;
pub use goal_count::GoalCount;
pub use landmarks::{LandmarkGraph, find_landmarks};
pub use lm_count::LandmarkCount;
pub use relaxed_cost::RelaxedCost;

use crate::search::open::OutOfMemory;
use crate::task::{Goal, OpId, Operator};

/// How a heuristic counts the cost of an operator. Guidance by real costs alone goes astray
/// where operators cost nothing (a zero-cost step looks free however many are needed), so
/// searches for a first plan count every operator as one, and searches that improve a plan
/// count its cost plus one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CostModel {
    /// The operator's own cost.
    #[default]
    Real,
    /// Every operator costs one: the estimate counts steps.
    One,
    /// The operator's cost plus one.
    PlusOne,
}

impl CostModel {
    /// The cost of `op` under this model.
    pub fn of(self, op: &Operator) -> u32 {
        match self {
            CostModel::Real => op.cost,
            CostModel::One => 1,
            CostModel::PlusOne => op.cost.saturating_add(1),
        }
    }
}

/// A state evaluator. Search engines hold one and never name a concrete heuristic.
pub trait Heuristic {
    /// A short name for statistics, e.g. `"ff"`.
    fn name(&self) -> &'static str;

    /// The estimate for `state`, or `None` when the state is recognised as a dead end
    /// (no relaxed plan exists). When `preferred` is given, operators the heuristic
    /// considers useful in `state` are appended to it.
    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32>;

    /// True when the estimate never exceeds the true cost, so A* with it is optimal.
    fn admissible(&self) -> bool;

    /// Tells a path-dependent heuristic (landmark counting) of the initial state of a
    /// search, registered as `id`. Engines that support such heuristics call this once
    /// before anything else, then [`Heuristic::notify_transition`] for every transition and
    /// [`Heuristic::evaluate_at`] to evaluate; other heuristics ignore it. Fails when the
    /// heuristic's per-state records cannot grow.
    fn notify_initial(
        &mut self,
        _id: u32,
        _state: &[u64],
        _goal: &Goal,
    ) -> Result<(), OutOfMemory> {
        Ok(())
    }

    /// Tells a path-dependent heuristic that `op` led from the registered state `parent` to
    /// `child` (`state`), which is new when `child` is the next unused id. Fails when the
    /// heuristic's per-state records cannot grow.
    fn notify_transition(
        &mut self,
        _parent: u32,
        _op: OpId,
        _child: u32,
        _state: &[u64],
    ) -> Result<(), OutOfMemory> {
        Ok(())
    }

    /// Bytes the heuristic keeps per registered state, in all, for the search's memory
    /// bound.
    fn state_bytes(&self) -> usize {
        0
    }

    /// The estimate for the registered state `id`; the same as [`Heuristic::evaluate`] for
    /// heuristics that do not depend on the path.
    fn evaluate_at(
        &mut self,
        _id: u32,
        state: &[u64],
        goal: &Goal,
        preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        self.evaluate(state, goal, preferred)
    }
}
