//! SE(2) for a mobile base or a planar rigid body: states `(x, y, theta)`, x and y in a box,
//! theta on the circle `[-pi, pi)`. Distance `||dxy|| + 0.5 |dtheta|` (OMPL's SE2 weights),
//! interpolation linear in xy and along the shorter arc in theta.

use crate::joint_space::SpaceError;
use crate::space::{StateSpace, segment_count};
use ctask_index::rng::SeededRng;
use std::f64::consts::{PI, TAU};

#[derive(Clone, Debug)]
pub struct Se2Space {
    pub x: [f64; 2],
    pub y: [f64; 2],
    /// Weight of the angular part of the distance.
    pub theta_weight: f64,
    /// Largest xy step between checked states of an edge.
    pub max_step_xy: f64,
    /// Largest heading step between checked states of an edge.
    pub max_step_theta: f64,
}

/// The absolute angle between two headings, at most pi.
#[inline]
pub fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).abs();
    if d > PI { TAU - d } else { d }
}

impl Se2Space {
    pub fn new(
        x: [f64; 2],
        y: [f64; 2],
        max_step_xy: f64,
        max_step_theta: f64,
    ) -> Result<Self, SpaceError> {
        for (k, [lo, hi]) in [x, y].into_iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(SpaceError::BadBounds {
                    coordinate: k,
                    lo,
                    hi,
                });
            }
        }
        for r in [max_step_xy, max_step_theta] {
            if !(r.is_finite() && r > 0.0) {
                return Err(SpaceError::BadResolution(r));
            }
        }
        Ok(Se2Space {
            x,
            y,
            theta_weight: 0.5,
            max_step_xy,
            max_step_theta,
        })
    }
}

impl StateSpace for Se2Space {
    #[inline]
    fn dim(&self) -> usize {
        3
    }

    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let dx = a[0] - b[0];
        let dy = a[1] - b[1];
        (dx * dx + dy * dy).sqrt() + self.theta_weight * angle_between(a[2], b[2])
    }

    #[inline]
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        out[0] = a[0] + t * (b[0] - a[0]);
        out[1] = a[1] + t * (b[1] - a[1]);
        let diff = b[2] - a[2];
        out[2] = if diff.abs() <= PI {
            a[2] + diff * t
        } else {
            // Go the other way round and wrap back into [-pi, pi].
            let short = if diff > 0.0 { TAU - diff } else { -TAU - diff };
            let v = a[2] - short * t;
            if v > PI {
                v - TAU
            } else if v < -PI {
                v + TAU
            } else {
                v
            }
        };
    }

    fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]) {
        out[0] = rng.range(self.x[0], self.x[1]);
        out[1] = rng.range(self.y[0], self.y[1]);
        out[2] = rng.range(-PI, PI);
    }

    fn satisfies_bounds(&self, s: &[f64]) -> bool {
        s.len() == 3
            && s[0] >= self.x[0]
            && s[0] <= self.x[1]
            && s[1] >= self.y[0]
            && s[1] <= self.y[1]
            && (-PI..=PI).contains(&s[2])
    }

    fn max_extent(&self) -> f64 {
        let dx = self.x[1] - self.x[0];
        let dy = self.y[1] - self.y[0];
        (dx * dx + dy * dy).sqrt() + self.theta_weight * PI
    }

    #[inline]
    fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        let dxy = (a[0] - b[0]).hypot(a[1] - b[1]);
        let dth = angle_between(a[2], b[2]);
        segment_count(
            (dxy / self.max_step_xy)
                .ceil()
                .max((dth / self.max_step_theta).ceil()),
        )
    }

    #[inline]
    fn axis_weight(&self, k: usize) -> Option<f64> {
        (k < 2).then_some(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space() -> Se2Space {
        Se2Space::new([0.0, 4.0], [0.0, 4.0], 0.01, 0.05).expect("valid")
    }

    #[test]
    fn wrap_around_distance() {
        let s = space();
        // 3.0 and -3.0 are 2 pi - 6 apart on the circle, not 6.
        let d = s.distance(&[0.0, 0.0, 3.0], &[0.0, 0.0, -3.0]);
        assert!((d - 0.5 * (TAU - 6.0)).abs() < 1e-12);
        let d = s.distance(&[0.0, 0.0, 0.0], &[3.0, 4.0, 1.0]);
        assert!((d - 5.5).abs() < 1e-12);
    }

    #[test]
    fn wrap_around_interpolation() {
        let s = space();
        let mut out = [0.0; 3];
        s.interpolate(&[0.0, 0.0, 3.0], &[2.0, 2.0, -3.0], 0.5, &mut out);
        assert_eq!(&out[..2], &[1.0, 1.0]);
        // Halfway along the short arc through pi.
        assert!((out[2].abs() - PI).abs() < 1e-12, "{}", out[2]);
        s.interpolate(&[0.0, 0.0, 3.0], &[2.0, 2.0, -3.0], 0.25, &mut out);
        assert!(
            (out[2] - (3.0 + 0.25 * (TAU - 6.0))).abs() < 1e-12,
            "{}",
            out[2]
        );
        s.interpolate(&[0.0, 0.0, 3.0], &[2.0, 2.0, -3.0], 0.75, &mut out);
        assert!(
            (out[2] - (-3.0 - 0.25 * (TAU - 6.0))).abs() < 1e-12,
            "{}",
            out[2]
        );
        assert!((-PI..=PI).contains(&out[2]));
    }

    #[test]
    fn segment_rule() {
        let s = space();
        // xy needs 100 steps of 0.01, theta 1.0 / 0.05 = 20: the larger wins.
        assert_eq!(s.segments(&[0.0, 0.0, 0.0], &[1.0, 0.0, 1.0]), 100);
        assert_eq!(s.segments(&[0.0, 0.0, 0.0], &[0.1, 0.0, 2.0]), 40);
        // Across the wrap the angle is the short one.
        assert_eq!(s.segments(&[0.0, 0.0, 3.1], &[0.0, 0.0, -3.1]), 2);
        assert!((s.max_extent() - (32.0f64.sqrt() + 0.5 * PI)).abs() < 1e-12);
    }
}
