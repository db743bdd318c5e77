//! Poses and vectors: nalgebra types in `f64`, shared by every module of the crate.

pub type Pose = nalgebra::Isometry3<f64>;
pub type Vector3 = nalgebra::Vector3<f64>;
pub type Point3 = nalgebra::Point3<f64>;

/// A pose from a translation and roll-pitch-yaw angles (URDF convention: fixed axes x, y, z,
/// so the rotation is `Rz(yaw) * Ry(pitch) * Rx(roll)`).
pub fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_parts(
        nalgebra::Translation3::new(xyz[0], xyz[1], xyz[2]),
        nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Whether every number in the pose is finite. NaN poses would make every comparison in the
/// collision tests false, i.e. look collision-free, so they are rejected at the boundary.
pub fn pose_is_finite(p: &Pose) -> bool {
    p.translation.vector.iter().all(|v| v.is_finite())
        && p.rotation.coords.iter().all(|v| v.is_finite())
}
