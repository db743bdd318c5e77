//! Heuristics: estimates of the distance from a state to a goal. One file per heuristic;
//! the relaxed ones share one exploration of the delete relaxation ([`relaxed`]), and h_add
//! and h_max, which differ only in how it combines costs, are one evaluator ([`relaxed_cost`]).

pub mod blind;
pub mod ff;
pub mod goal_count;
pub mod relaxed;
pub mod relaxed_cost;

pub use blind::Blind;
pub use ff::FF;
pub use goal_count::GoalCount;
pub use relaxed_cost::RelaxedCost;

use crate::task::{Goal, OpId};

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
}
