//! The robot domain: configuration-space states of one robot among fixed obstacles and
//! movable objects, the trajectory segments between them, the primitive actions of thesis
//! §3.2 and §2.2 item 4 that plan them, and the geometry of entities
//! (extents, top faces) that predicates and samplers measure.

pub mod attach;
pub mod config_planning;
pub mod detach;
pub mod extent;
pub mod hand_movement;
pub mod reach;
pub mod scene;
pub mod set_fact;

pub use attach::AttachSolver;
pub use config_planning::{ConfigPlanning, MotionPlannerKind, MotionSettings};
pub use detach::DetachSolver;
pub use extent::{Face, Footprint, extent_along};
pub use hand_movement::HandMovement;
pub use reach::{FrameRef, PoseRegion, Reach, ReachConfig};
pub use scene::{EntityRef, GeoState, Held, Movable, Region, Scene, Segment};
pub use set_fact::SetFact;
