//! A box of joint values: Euclidean distance, linear interpolation, uniform sampling.
//! Coordinates may wrap (continuous joints): those use the shortest arc.

use crate::space::{StateSpace, segment_count};
use ctask_geom::tsr::wrap_angle;
use ctask_index::rng::SeededRng;
use std::f64::consts::PI;

#[derive(Clone, Debug)]
pub struct JointSpace {
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    /// Per coordinate: on the circle `[-pi, pi)` instead of the interval.
    pub wraps: Vec<bool>,
    /// Largest joint-space step between checked states of an edge.
    pub max_step: f64,
}

/// Why a space cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum SpaceError {
    Empty,
    BadBounds { coordinate: usize, lo: f64, hi: f64 },
    BadResolution(f64),
}

impl std::fmt::Display for SpaceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SpaceError::Empty => write!(f, "a state space needs at least one coordinate"),
            SpaceError::BadBounds { coordinate, lo, hi } => write!(
                f,
                "bounds of coordinate {coordinate} are [{lo}, {hi}]: they must be finite with lower <= upper"
            ),
            SpaceError::BadResolution(r) => {
                write!(
                    f,
                    "the motion-check step must be a positive number, got {r}"
                )
            }
        }
    }
}

impl std::error::Error for SpaceError {}

impl JointSpace {
    pub fn new(bounds: &[[f64; 2]], max_step: f64) -> Result<Self, SpaceError> {
        Self::with_wraps(bounds, &vec![false; bounds.len()], max_step)
    }

    pub fn with_wraps(
        bounds: &[[f64; 2]],
        wraps: &[bool],
        max_step: f64,
    ) -> Result<Self, SpaceError> {
        if bounds.is_empty() {
            return Err(SpaceError::Empty);
        }
        for (k, &[lo, hi]) in bounds.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(SpaceError::BadBounds {
                    coordinate: k,
                    lo,
                    hi,
                });
            }
        }
        if !(max_step.is_finite() && max_step > 0.0) {
            return Err(SpaceError::BadResolution(max_step));
        }
        Ok(JointSpace {
            lo: bounds.iter().map(|b| b[0]).collect(),
            hi: bounds.iter().map(|b| b[1]).collect(),
            wraps: wraps.to_vec(),
            max_step,
        })
    }

    #[inline]
    fn diff(&self, k: usize, a: f64, b: f64) -> f64 {
        if self.wraps[k] {
            wrap_angle(b - a)
        } else {
            b - a
        }
    }
}

impl StateSpace for JointSpace {
    #[inline]
    fn dim(&self) -> usize {
        self.lo.len()
    }

    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut s = 0.0;
        for k in 0..a.len() {
            let d = self.diff(k, a[k], b[k]);
            s += d * d;
        }
        s.sqrt()
    }

    #[inline]
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for k in 0..a.len() {
            out[k] = if self.wraps[k] {
                wrap_angle(a[k] + t * wrap_angle(b[k] - a[k]))
            } else {
                a[k] + t * (b[k] - a[k])
            };
        }
    }

    fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]) {
        for k in 0..out.len() {
            out[k] = if self.wraps[k] {
                rng.range(-PI, PI)
            } else {
                rng.range(self.lo[k], self.hi[k])
            };
        }
    }

    fn satisfies_bounds(&self, s: &[f64]) -> bool {
        s.len() == self.dim()
            && s.iter().enumerate().all(|(k, &v)| {
                if self.wraps[k] {
                    v.is_finite()
                } else {
                    v >= self.lo[k] && v <= self.hi[k]
                }
            })
    }

    fn max_extent(&self) -> f64 {
        (0..self.dim())
            .map(|k| {
                let r = if self.wraps[k] {
                    PI
                } else {
                    self.hi[k] - self.lo[k]
                };
                r * r
            })
            .sum::<f64>()
            .sqrt()
    }

    #[inline]
    fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        segment_count(self.distance(a, b) / self.max_step)
    }

    #[inline]
    fn axis_weight(&self, k: usize) -> Option<f64> {
        (!self.wraps[k]).then_some(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn euclidean_distance_and_interpolation() {
        let s = JointSpace::new(&[[-1.0, 1.0], [-2.0, 2.0]], 0.01).expect("valid");
        assert!((s.distance(&[0.0, 0.0], &[0.3, 0.4]) - 0.5).abs() < 1e-15);
        let mut out = [0.0; 2];
        s.interpolate(&[0.0, 0.0], &[0.3, 0.4], 0.5, &mut out);
        assert_eq!(out, [0.15, 0.2]);
        assert_eq!(s.segments(&[0.0, 0.0], &[0.3, 0.4]), 50);
        assert_eq!(s.segments(&[0.0, 0.0], &[0.0, 0.0]), 1);
        assert!((s.max_extent() - (4.0f64 + 16.0).sqrt()).abs() < 1e-12);
        assert!(!s.satisfies_bounds(&[f64::NAN, 0.0]));
        assert!(!s.satisfies_bounds(&[1.5, 0.0]));
    }

    #[test]
    fn wrapping_coordinates_take_the_short_arc() {
        let s = JointSpace::with_wraps(&[[-PI, PI]], &[true], 0.01).expect("valid");
        assert!((s.distance(&[3.0], &[-3.0]) - (TAU - 6.0)).abs() < 1e-12);
        let mut out = [0.0];
        s.interpolate(&[3.0], &[-3.0], 0.5, &mut out);
        assert!((out[0].abs() - PI).abs() < 1e-12, "{}", out[0]);
    }

    #[test]
    fn bad_spaces_are_errors() {
        assert_eq!(JointSpace::new(&[], 0.1).err(), Some(SpaceError::Empty));
        assert!(matches!(
            JointSpace::new(&[[1.0, -1.0]], 0.1),
            Err(SpaceError::BadBounds { .. })
        ));
        assert!(matches!(
            JointSpace::new(&[[-1.0, 1.0]], 0.0),
            Err(SpaceError::BadResolution(_))
        ));
        assert!(matches!(
            JointSpace::new(&[[f64::NAN, 1.0]], 0.1),
            Err(SpaceError::BadBounds { .. })
        ));
    }
}
