//! The hierarchical configuration-space search of ctask (thesis ch. 2–3): a trajectory
//! graph of states and trajectories, the action interface, the action library, Alg. 1 and
//! the edge-selection policies. The general-purpose actions are generic over a [`Domain`],
//! so the same search runs on robot configuration spaces and on toy worlds.

pub mod action;
pub mod actions;
pub mod geo;
pub mod graph;
pub mod policy;
pub mod search;
pub mod stats;

pub use action::{Action, ActionId, ActionTable, Cx, Domain};
pub use geo::{EntityRef, ExternPredicates, GeoCond, GeoState, GoalSampler, NoExterns, Scene};
pub use graph::{Edge, EdgeId, StateId, StateNode, TrajectoryGraph};
pub use policy::{OptionKey, Policy};
pub use search::{
    SearchBudget, SearchOutcome, StopReason, deepest_state, find_path, find_path_observed,
};
pub use stats::{ActionStats, Stats};
