//! Sampling-based motion planning for ctask, after OMPL's split: a [`StateSpace`] (distance,
//! interpolation, sampling, the edge resolution), a [`ValidityChecker`] (the only place
//! geometry enters), a motion validator, and planners behind one [`Planner`] trait with a
//! [`Termination`] condition. The planner core is generic over the checker;
//! [`robot_checker`] builds a checker on ctask-geom's kinematics and collision model.

pub mod cbirrt;
mod grow;
pub mod joint_space;
pub mod mbm;
pub mod nn;
pub mod planner;
pub mod prm;
pub mod robot_checker;
pub mod rrt;
pub mod rrt_connect;
pub mod se2_space;
pub mod simplify;
pub mod space;
pub mod space_info;
pub mod suite;
pub mod termination;
pub mod tree;
pub mod validity;

pub use cbirrt::{CBiRrt, CBiRrtConfig, Constraint};
pub use joint_space::JointSpace;
pub use planner::{Planner, Problem, Solution, Status};
pub use prm::{Prm, PrmConfig};
pub use robot_checker::{RobotChecker, TsrConstraint, group_space};
pub use rrt::{Rrt, RrtConfig};
pub use rrt_connect::{RrtConnect, RrtConnectConfig};
pub use se2_space::Se2Space;
pub use simplify::{SimplifyConfig, path_length, simplify};
pub use space::{AnySpace, StateSpace};
pub use space_info::{SpaceInfo, Stats};
pub use termination::{Clock, Termination};
pub use validity::{FnChecker, ValidityChecker};
