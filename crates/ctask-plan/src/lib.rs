//! The ctask plan document (`ctask-plan/1`): [`record`] writes a search's result as a
//! self-contained [`Document`], [`Document::to_json_pretty`] and [`Document::from_json`]
//! move it to and from text, and [`validate`] replays it on a rebuilt robot and world,
//! trusting nothing in it.

pub mod document;
pub mod goal;
pub mod predicates;
mod rebuild;
pub mod record;
pub mod validate;

pub use document::{
    DocGoal, DocJoint, DocJointKind, DocLimit, DocLink, DocObject, DocPose, DocRobot, DocSegment,
    DocShape, DocState, DocStats, DocWorld, Document, FORMAT, Failure, ObjectKind,
};
pub use goal::{CompareOp, Comparison, GoalCall, GoalCheck, Truth};
pub use record::{RecordInput, record};
pub use validate::{Counts, Finding, Report, validate};
