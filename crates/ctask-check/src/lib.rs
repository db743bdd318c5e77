//! Checking and lowering: name resolution, type checking and requirement checks turn
//! syntax trees into the solver's plain-data models, with diagnostics as data.

pub mod pddl;
