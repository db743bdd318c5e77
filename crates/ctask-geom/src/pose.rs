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

/// A pose from a translation and a unit quaternion `[w, x, y, z]` (normalized here).
pub fn pose_from_quaternion(xyz: [f64; 3], [w, x, y, z]: [f64; 4]) -> Pose {
    Pose::from_parts(
        nalgebra::Translation3::new(xyz[0], xyz[1], xyz[2]),
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
    )
}

/// Whether every number in the pose is finite. NaN poses would make every comparison in the
/// collision tests false, i.e. look collision-free, so they are rejected at the boundary.
pub fn pose_is_finite(p: &Pose) -> bool {
    p.translation.vector.iter().all(|v| v.is_finite())
        && p.rotation.coords.iter().all(|v| v.is_finite())
}

pub type Matrix3 = nalgebra::Matrix3<f64>;

/// A rigid transform as a rotation matrix and a translation: the form the hot path uses
/// (forward kinematics for collision checks, boxes, separating axes), because composing and
/// bounding need the matrix anyway and a joint about a principal axis then costs a few
/// multiplications.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub rot: Matrix3,
    pub pos: Vector3,
}

impl Default for Frame {
    fn default() -> Self {
        Frame::identity()
    }
}

impl Frame {
    #[inline]
    pub fn identity() -> Self {
        Frame {
            rot: Matrix3::identity(),
            pos: Vector3::zeros(),
        }
    }

    #[inline]
    pub fn from_pose(p: &Pose) -> Self {
        Frame {
            rot: p.rotation.to_rotation_matrix().into_inner(),
            pos: p.translation.vector,
        }
    }

    pub fn to_pose(&self) -> Pose {
        let r = nalgebra::Rotation3::from_matrix_unchecked(self.rot);
        Pose::from_parts(
            nalgebra::Translation3::from(self.pos),
            nalgebra::UnitQuaternion::from_rotation_matrix(&r),
        )
    }

    /// `self * other`.
    #[inline]
    pub fn mul(&self, other: &Frame) -> Frame {
        Frame {
            rot: self.rot * other.rot,
            pos: self.pos + self.rot * other.pos,
        }
    }

    /// `self * Translation(t)`.
    #[inline]
    pub fn translated(&self, t: &Vector3) -> Frame {
        Frame {
            rot: self.rot,
            pos: self.pos + self.rot * t,
        }
    }

    #[inline]
    pub fn point(&self, p: &Point3) -> Point3 {
        Point3::from(self.pos + self.rot * p.coords)
    }

    /// The point `p` (world coordinates) in this frame's coordinates.
    #[inline]
    pub fn inverse_point(&self, p: &Vector3) -> Vector3 {
        self.rot.tr_mul(&(p - self.pos))
    }
}
