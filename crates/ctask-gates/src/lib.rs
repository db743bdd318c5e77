//! The gate traversal world (thesis §5.3), a second domain of ctask's search beside the
//! robot: a point crosses walls of the unit interval through gates it never sees, each
//! sampled transition observed only as valid or not. [`world`] generates the worlds of the
//! shared specification (feasible ones only, decided exactly); [`domain`] plans in one with
//! ctask-core's actions and any policy, one search iteration per sampled transition;
//! [`document`] writes a run as a plan document and [`check`] re-checks one on its own.

pub mod check;
pub mod document;
pub mod domain;
pub mod world;

pub use check::check;
pub use document::{GateDocument, RunInfo, document};
pub use domain::{Attempts, Gates, Point, Sample, Trial, run_logged, run_trial, run_trial_with};
pub use world::{Generated, Interval, Spec, Wall, World, world_seed};
