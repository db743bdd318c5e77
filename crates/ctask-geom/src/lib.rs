//! Geometry for ctask: shapes, poses and world frames, robots as kinematic trees, forward and
//! inverse kinematics, collision checking with a broad phase, Task Space Regions, and URDF
//! loading. The crate takes plain data and knows nothing of `.ctask` source text.
//!
//! Poses and linear algebra are nalgebra (`f64`); narrow-phase collision is parry3d-f64, whose
//! glam-based types appear only in [`convert`].

pub mod box_tree;
pub mod collision;
mod contained;
pub mod convert;
mod dae;
pub mod decompose;
pub mod fk;
pub mod ik;
pub mod mesh;
pub mod narrow;
pub mod pose;
pub mod robot;
pub mod segment;
pub mod shapes;
pub mod srdf;
mod sweep;
pub mod tsr;
pub mod urdf;
pub mod world;

pub use box_tree::BoxTree;
pub use collision::{
    Attachment, CollisionConfig, CollisionError, CollisionModel, CollisionWorkspace, Contact,
    ContactPart, MAX_ROBOT_LINKS, MAX_SHAPE_PAIRS,
};
pub use fk::{forward_kinematics, forward_kinematics_batch, tool_pose};
pub use ik::{IkConfig, IkError, IkSolution, project_to_tsr, solve_ik, tool_jacobian};
pub use mesh::{MeshError, MeshFormat, TriMesh, convex_hull_triangles};
pub use pose::{Point3, Pose, Vector3, pose_from_quaternion, pose_from_xyz_rpy, pose_is_finite};
pub use robot::{
    Geometry, Hand, HandId, Joint, JointGroup, JointId, JointKind, Link, LinkId, ModelError,
    PlanarChain, Robot, RobotBuilder, Tool, ToolId, VarLimit,
};
pub use shapes::{Shape, ShapeError};
pub use srdf::{Srdf, SrdfError};
pub use tsr::{Tsr, TsrError};
pub use urdf::{
    FileSource, MeshBudget, MeshFile, MeshProblem, MeshSource, PackagePath, Urdf, UrdfError,
    UrdfOptions, UrdfProblem, load_meshes, read_urdf, robot_from_urdf, sha256_hex,
};
pub use world::{FrameId, ObjectId, World, WorldObject};
