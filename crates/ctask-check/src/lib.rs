//! Checking and lowering: name resolution, type checking and requirement checks turn
//! syntax trees into plain-data models (the planner's `LiftedTask` for PDDL, the typed
//! [`model::Model`] for `.ctask` programs), with diagnostics as data.

pub mod ctask;
pub mod model;
pub mod pddl;
