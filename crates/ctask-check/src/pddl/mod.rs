//! PDDL checking: from syntax trees to the planner's [`ctask_strips::LiftedTask`].
//!
//! - [`lower`] checks one domain and one problem and lowers them;
//! - [`load_task`] and [`load_files`] go from file bytes to a task (reading, parsing, lowering);
//! - [`parse_plan`] reads an IPC plan file against a task, for validation.

pub mod codes;
mod load;
mod lower;
mod plan;

pub use load::{load_files, load_task};
pub use lower::{Lowered, TaskSpans, lower, lower_with_goal, lower_with_spans};
pub use plan::parse_plan;
