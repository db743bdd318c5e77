//! The hierarchical configuration-space search of ctask (thesis ch. 2–3): a trajectory
//! graph of states and trajectories, the action interface, the action library, Alg. 1 and
//! the edge-selection policies, and a robot moving over the trajectory tree while the search
//! plans (ch. 6). Everything here is generic over a [`Domain`] (its state and
//! trajectory types) and knows no geometry: the robot domain is a crate of its own
//! (ctask-robot), and the tests run the search on a number line.

pub mod action;
pub mod actions;
pub mod execute;
pub mod graph;
pub mod policy;
pub mod search;
pub mod stats;

pub use action::{Action, ActionId, ActionTable, Cx, Domain};
pub use graph::{Edge, EdgeId, StateId, StateNode, TrajectoryGraph};
pub use policy::{OptionKey, Policy};
pub use search::{
    SearchBudget, SearchOutcome, StopReason, deepest_state, find_path, find_path_observed,
};
pub use stats::{ActionStats, Reasons, Stats};
