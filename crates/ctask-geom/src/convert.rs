//! The only place nalgebra meets parry's glam types (parry3d-f64 0.31 is built on glamx).
//! Everything else in the crate speaks nalgebra; conversions go through glamx's `nalgebra`
//! feature so that the two libraries agree on one nalgebra version.

use crate::pose::{Point3, Pose, Vector3};
use parry3d_f64::math::{Pose as PPose, Vector as PVector};

#[inline]
pub fn pose_to_parry(p: &Pose) -> PPose {
    PPose::from(*p)
}

#[inline]
pub fn pose_from_parry(p: &PPose) -> Pose {
    Pose::from(*p)
}

#[inline]
pub fn point_to_parry(p: &Point3) -> PVector {
    PVector::new(p.x, p.y, p.z)
}

#[inline]
pub fn vector_from_parry(v: PVector) -> Vector3 {
    Vector3::new(v.x, v.y, v.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::pose_from_xyz_rpy;

    #[test]
    fn pose_round_trip() {
        let p = pose_from_xyz_rpy([1.0, -2.0, 0.5], [0.3, -0.2, 1.1]);
        let q = pose_from_parry(&pose_to_parry(&p));
        assert!((p.translation.vector - q.translation.vector).norm() < 1e-15);
        assert!(p.rotation.angle_to(&q.rotation) < 1e-12);
        // The converted pose must move points the same way.
        let x = Point3::new(0.2, 0.7, -1.0);
        let a = p * x;
        let b = pose_to_parry(&p) * point_to_parry(&x);
        assert!((a.coords - vector_from_parry(b)).norm() < 1e-12);
    }
}
