//! The robot domain of ctask's search, a [`ctask_core::Domain`] over ctask-geom and
//! ctask-motion: configuration-space states of one robot among fixed obstacles and
//! movable objects, the trajectory segments between them, the primitive actions of thesis
//! §3.2 and §2.2 item 4 that plan them, the built-in geometric predicates and conditions,
//! and the goal samplers of the reach meta-action.

pub mod attach;
pub mod cond;
pub mod config_planning;
pub mod detach;
pub mod edge_cost;
pub mod extent;
pub mod hand_movement;
pub mod predicates;
pub mod reach;
pub mod sampler;
pub mod samplers;
pub mod scene;
pub mod set_fact;
pub mod settle;
pub mod straight_line;

pub use attach::AttachSolver;
pub use cond::{BuiltinPred, ExternPredicates, GeoCond, Measure, NoExterns};
pub use config_planning::{ConfigPlanning, MotionPlannerKind, MotionSettings, PathConstraint};
pub use detach::DetachSolver;
pub use edge_cost::EdgeCost;
pub use extent::{Face, Footprint, extent_along};
pub use hand_movement::HandMovement;
pub use predicates::{
    at_edge, attached, clear_above, distance, hand_empty, height_above, inside, resting_on,
    touching,
};
pub use reach::{FrameRef, PoseRegion, Reach, ReachConfig};
pub use sampler::{GoalSampler, sampler_ik};
pub use samplers::{
    Approach, GraspSampler, PLACE_CLEARANCE, PlacementSampler, RingSampler, TsrSampler,
};
pub use scene::{
    EntityRef, GeoState, Held, HullCheck, Movable, Region, Scene, Segment, object_tag,
};
pub use set_fact::SetFact;
pub use settle::settle;
pub use straight_line::StraightLine;
