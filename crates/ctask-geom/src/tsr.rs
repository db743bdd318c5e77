//! Task Space Regions (thesis §3.2.4, after Berenson et al.): a frame, an end-effector offset
//! and a box of tolerances on position and roll-pitch-yaw, in the frame. A TSR describes every
//! hand pose that does the job (any grasp around a cup's rim, any place on a shelf).
//!
//! A pose `T` is in the region when the coordinates of `frame⁻¹ · T · offset⁻¹` (translation,
//! then roll, pitch, yaw) lie in `bounds`.

use crate::pose::{Pose, Vector3, pose_is_finite};
use ctask_index::rng::SeededRng;
use nalgebra::{Translation3, UnitQuaternion};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

#[derive(Clone, Debug, PartialEq)]
pub struct Tsr {
    /// The region's frame in the world (`T0_w`).
    pub frame: Pose,
    /// The end-effector frame relative to a pose of the region (`Tw_e`).
    pub offset: Pose,
    /// `[lo, hi]` for x, y, z, roll, pitch, yaw in the region frame.
    pub bounds: [[f64; 2]; 6],
}

/// Why a TSR is malformed.
#[derive(Clone, Debug, PartialEq)]
pub enum TsrError {
    NonFinitePose,
    /// A bound is not finite or its lower end exceeds its upper end.
    BadBounds {
        coordinate: usize,
        lo: f64,
        hi: f64,
    },
    /// Pitch bounds beyond ±π/2 make roll-pitch-yaw ambiguous.
    PitchRange {
        lo: f64,
        hi: f64,
    },
}

impl std::fmt::Display for TsrError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const NAMES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
        match self {
            TsrError::NonFinitePose => write!(f, "the TSR frame or offset is not finite"),
            TsrError::BadBounds { coordinate, lo, hi } => write!(
                f,
                "TSR bound on {} is [{lo}, {hi}]: it must be finite with lower <= upper",
                NAMES[*coordinate]
            ),
            TsrError::PitchRange { lo, hi } => {
                write!(
                    f,
                    "TSR pitch bounds [{lo}, {hi}] must lie within [-pi/2, pi/2]"
                )
            }
        }
    }
}

impl std::error::Error for TsrError {}

/// `x - 2πk` in `[-π, π)`.
#[inline]
pub fn wrap_angle(x: f64) -> f64 {
    (x + PI).rem_euclid(TAU) - PI
}

impl Tsr {
    pub fn new(frame: Pose, offset: Pose, bounds: [[f64; 2]; 6]) -> Result<Self, TsrError> {
        if !pose_is_finite(&frame) || !pose_is_finite(&offset) {
            return Err(TsrError::NonFinitePose);
        }
        for (k, [lo, hi]) in bounds.iter().copied().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(TsrError::BadBounds {
                    coordinate: k,
                    lo,
                    hi,
                });
            }
        }
        let [plo, phi] = bounds[4];
        if plo < -FRAC_PI_2 || phi > FRAC_PI_2 {
            return Err(TsrError::PitchRange { lo: plo, hi: phi });
        }
        Ok(Tsr {
            frame,
            offset,
            bounds,
        })
    }

    /// A region of exactly one pose.
    pub fn point(pose: Pose) -> Self {
        Tsr {
            frame: pose,
            offset: Pose::identity(),
            bounds: [[0.0; 2]; 6],
        }
    }

    fn pose_of(&self, c: &[f64; 6]) -> Pose {
        self.frame
            * Pose::from_parts(
                Translation3::new(c[0], c[1], c[2]),
                UnitQuaternion::from_euler_angles(c[3], c[4], c[5]),
            )
            * self.offset
    }

    /// Coordinates (x, y, z, roll, pitch, yaw) of an end-effector pose in the region frame.
    pub fn coordinates(&self, pose: &Pose) -> [f64; 6] {
        let w = self.frame.inverse() * pose * self.offset.inverse();
        let t = w.translation.vector;
        let (r, p, y) = w.rotation.euler_angles();
        [t.x, t.y, t.z, r, p, y]
    }

    /// Per coordinate, how far the pose lies outside the bounds (0 inside), with angles
    /// compared on the circle.
    pub fn displacement(&self, pose: &Pose) -> [f64; 6] {
        let c = self.coordinates(pose);
        let mut d = [0.0; 6];
        for k in 0..6 {
            let [lo, hi] = self.bounds[k];
            let v = if k >= 3 {
                if hi - lo >= TAU {
                    continue;
                }
                // The representative of the angle nearest the interval's middle.
                let mid = 0.5 * (lo + hi);
                mid + wrap_angle(c[k] - mid)
            } else {
                c[k]
            };
            d[k] = if v < lo {
                v - lo
            } else if v > hi {
                v - hi
            } else {
                0.0
            };
        }
        d
    }

    /// Distance from a pose to the region: the norm of [`Tsr::displacement`] (metres and
    /// radians mixed, as in CBiRRT).
    pub fn distance(&self, pose: &Pose) -> f64 {
        self.displacement(pose)
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt()
    }

    pub fn contains(&self, pose: &Pose, tolerance: f64) -> bool {
        self.distance(pose) <= tolerance
    }

    /// The pose of the region nearest to `pose` coordinate by coordinate (the target a
    /// projection step moves towards).
    pub fn nearest_pose(&self, pose: &Pose) -> Pose {
        let c = self.coordinates(pose);
        let d = self.displacement(pose);
        let mut n = [0.0; 6];
        for k in 0..6 {
            n[k] = c[k] - d[k];
        }
        self.pose_of(&n)
    }

    /// A pose drawn uniformly in the region's coordinates.
    pub fn sample(&self, rng: &mut SeededRng) -> Pose {
        let mut c = [0.0; 6];
        for k in 0..6 {
            let [lo, hi] = self.bounds[k];
            c[k] = rng.range(lo, hi);
        }
        self.pose_of(&c)
    }

    /// The world position of the region frame's origin (for pictures and heuristics).
    pub fn origin(&self) -> Vector3 {
        self.frame.translation.vector
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::pose_from_xyz_rpy;

    fn cup_tsr() -> Tsr {
        // Grasp anywhere around a vertical axis, 0.1 above the frame, within 2 cm of height.
        Tsr::new(
            pose_from_xyz_rpy([1.0, 0.5, 0.8], [0.0, 0.0, 0.3]),
            Pose::translation(0.0, 0.0, -0.05),
            [
                [0.0, 0.0],
                [0.0, 0.0],
                [0.08, 0.12],
                [0.0, 0.0],
                [-0.2, 0.2],
                [-PI, PI],
            ],
        )
        .expect("valid TSR")
    }

    #[test]
    fn samples_lie_in_the_region() {
        let tsr = cup_tsr();
        let mut rng = SeededRng::new(11);
        for _ in 0..1000 {
            let p = tsr.sample(&mut rng);
            assert!(tsr.distance(&p) < 1e-9, "{:?}", tsr.displacement(&p));
            assert!(tsr.contains(&p, 1e-9));
        }
    }

    #[test]
    fn distance_outside_and_nearest_pose() {
        let tsr = cup_tsr();
        let inside = tsr.sample(&mut SeededRng::new(2));
        // Lift the end effector 0.5 along the region's z: 0.5 - (0.12 - z) outside.
        let lifted = Pose::translation(0.0, 0.0, 0.0) * {
            let mut p = inside;
            p.translation.vector += tsr.frame.rotation * Vector3::new(0.0, 0.0, 0.5);
            p
        };
        let c = tsr.coordinates(&lifted);
        let expect = c[2] - 0.12;
        assert!((tsr.distance(&lifted) - expect).abs() < 1e-9);
        let n = tsr.nearest_pose(&lifted);
        assert!(tsr.distance(&n) < 1e-9);
        // Yaw bounds that span the circle never contribute.
        let d = tsr.displacement(&lifted);
        assert_eq!(d[5], 0.0);
    }

    #[test]
    fn angles_compare_on_the_circle() {
        let tsr = Tsr::new(
            Pose::identity(),
            Pose::identity(),
            [[0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [3.0, PI]],
        )
        .expect("valid");
        // Yaw -3.1 is 0.0416 past pi on the circle, not 6.1 below 3.0.
        let p = pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, -3.1]);
        let d = tsr.displacement(&p);
        assert!((d[5] - (TAU - 3.1 - PI)).abs() < 1e-9, "{d:?}");
    }

    #[test]
    fn malformed_regions_are_errors() {
        let mut b = [[0.0; 2]; 6];
        b[0] = [1.0, -1.0];
        assert!(matches!(
            Tsr::new(Pose::identity(), Pose::identity(), b),
            Err(TsrError::BadBounds { coordinate: 0, .. })
        ));
        let mut b = [[0.0; 2]; 6];
        b[4] = [-2.0, 0.0];
        assert!(matches!(
            Tsr::new(Pose::identity(), Pose::identity(), b),
            Err(TsrError::PitchRange { .. })
        ));
        let nan = Pose::translation(f64::NAN, 0.0, 0.0);
        assert!(Tsr::new(nan, Pose::identity(), [[0.0; 2]; 6]).is_err());
    }
}
