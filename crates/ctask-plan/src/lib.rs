//! The ctask plan document (`ctask-plan/1`): the self-contained [`Document`] types (the
//! runtime, ctask-compile, writes them), [`Document::to_json_pretty`] and
//! [`Document::from_json`] to move them to and from text, [`rebuild_robot`] for readers that
//! draw the robot, and [`validate`], which replays a document on a robot and world rebuilt
//! from it, trusting nothing in it. The crate knows only geometry and the document, never
//! the search that wrote it.

pub mod document;
pub mod edge_cost;
pub mod goal;
pub mod predicates;
pub mod rebuild;
pub mod source;
pub mod validate;

pub use document::{
    Cause, DocCollision, DocExecution, DocFile, DocFloor, DocGoal, DocJoint, DocJointKind,
    DocLimit, DocLink, DocMeshFile, DocObject, DocPose, DocRobot, DocRobotSource, DocSegment,
    DocShape, DocState, DocStats, DocTraversal, DocWorld, Document, FORMAT, Failure, ObjectKind,
};
pub use goal::{CompareOp, Comparison, GoalCall, GoalCheck, Truth};
pub use rebuild::robot as rebuild_robot;
pub use rebuild::{Body, Model, rebuild};
pub use validate::{Counts, Finding, Options, Report, validate, validate_with};
