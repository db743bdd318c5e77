//! The ctask plan document (`ctask-plan/1`): the serde types of the document and its goal
//! check, and the conversions to and from text.

pub mod document;
pub mod goal;

pub use document::{
    DocGoal, DocJoint, DocJointKind, DocLimit, DocLink, DocObject, DocPose, DocRobot,
    DocSegment, DocShape, DocState, DocStats, DocWorld, Document, FORMAT, Failure, ObjectKind,
};
pub use goal::{CompareOp, Comparison, GoalCall, GoalCheck, Truth};
