//! Classical planning for ctask: a lifted PDDL task goes in, a grounded task and plans come
//! out. The crate takes plain data ([`lifted::LiftedTask`]) and knows nothing of source text.
//!
//! Pipeline: [`ground()`] (relaxed reachability, static folding) → [`planner::plan`] (a
//! [`search`] engine with a [`heuristic`]), or [`anytime::anytime_plan`] to keep improving
//! the plan's cost → [`validate()`] (an independent check on the lifted task).

pub mod anytime;
pub mod ground;
pub mod heuristic;
pub mod lifted;
pub mod planner;
pub mod search;
pub mod state;
pub mod task;
pub mod validate;

pub use anytime::{Anytime, anytime_plan};
pub use ground::{
    GroundConfig, GroundError, GroundStats, MAX_GROUND_BYTES, Reachability, ground,
    static_predicates,
};
pub use heuristic::CostModel;
pub use lifted::*;
pub use planner::{HeuristicKind, PlannerConfig, SearchKind, plan};
pub use search::{Budget, Exhausted, Outcome, SearchStats};
pub use state::{StateBits, StateBitsMut};
pub use task::{CondEffect, FactId, Goal, GoalConj, GroundAxiom, GroundTask, OpId, Operator};
pub use validate::{PlanError, plan_cost, validate, validate_from};
