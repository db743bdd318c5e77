//! The ctask plan document (`ctask-plan/1`): [`record`] writes a search's result as a
//! self-contained [`Document`], and [`Document::to_json_pretty`] and [`Document::from_json`]
//! move it to and from text.

pub mod document;
pub mod goal;
pub mod record;

pub use document::{
    DocGoal, DocJoint, DocJointKind, DocLimit, DocLink, DocObject, DocPose, DocRobot,
    DocSegment, DocShape, DocState, DocStats, DocWorld, Document, FORMAT, Failure, ObjectKind,
};
pub use goal::{CompareOp, Comparison, GoalCall, GoalCheck, Truth};
pub use record::{RecordInput, record};
