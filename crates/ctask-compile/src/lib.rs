//! Compiles a checked `.ctask` model into the hierarchical action graph of ctask-core and
//! runs it: the task's world becomes a geometric scene (robot, fixed geometry, movable
//! objects, regions), its action expression becomes actions with a side table from each
//! action to its source span, and [`run`] searches configuration space through them;
//! [`record`] writes what a run found as a plan document of ctask-plan.

pub mod build;
pub mod builtins;
pub mod cond;
pub mod document;
pub mod filter;
pub mod index;
pub mod invariant;
pub mod nodes;
pub mod record;
pub mod registry;
pub mod run;
pub mod scene;

pub use build::{BuildSettings, Builder, CompileError};
pub use nodes::{Node, Nodes};
pub use record::{RecordInput, record};
pub use registry::{Registry, SamplerArg, SamplerRequest};
pub use run::{
    DEFAULT_EXEC_RATE, Executed, Execution, Failing, Progress, RunOptions, RunReport, hierarchy,
    run, run_interleaved,
};
pub use scene::{TaskWorld, task_world};
