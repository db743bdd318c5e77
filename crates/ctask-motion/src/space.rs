//! The state space of a joint group: distance, interpolation, uniform sampling, bounds, and
//! the number of segments an edge is checked at (the benchmark suite's resolution rule).

use crate::joint_space::JointSpace;
use crate::se2_space::Se2Space;
use ctask_index::rng::SeededRng;

/// A space of states stored as `&[f64]` slices of length [`StateSpace::dim`].
pub trait StateSpace {
    fn dim(&self) -> usize;
    fn distance(&self, a: &[f64], b: &[f64]) -> f64;
    /// The state a fraction `t` of the way from `a` to `b`, into `out`.
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]);
    fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]);
    /// Whether the state is inside the bounds (false for NaN).
    fn satisfies_bounds(&self, s: &[f64]) -> bool;
    /// The largest distance between two states of the space.
    fn max_extent(&self) -> f64;
    /// How many segments the motion `a → b` is split into for checking; at least 1.
    fn segments(&self, a: &[f64], b: &[f64]) -> usize;
    /// For nearest-neighbour pruning: a weight `w` with `distance(a, b) >= w |a_k - b_k|` for
    /// all states, or `None` when coordinate `k` wraps (no such bound on a circle).
    fn axis_weight(&self, k: usize) -> Option<f64>;
}

/// The spaces ctask plans in, as one type: planners are generic over the space, and an enum
/// keeps dispatch a cheap, inlinable match.
#[derive(Clone, Debug)]
pub enum AnySpace {
    Joint(JointSpace),
    Se2(Se2Space),
}

macro_rules! dispatch {
    ($self:ident, $s:ident => $e:expr) => {
        match $self {
            AnySpace::Joint($s) => $e,
            AnySpace::Se2($s) => $e,
        }
    };
}

impl StateSpace for AnySpace {
    #[inline]
    fn dim(&self) -> usize {
        dispatch!(self, s => s.dim())
    }
    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        dispatch!(self, s => s.distance(a, b))
    }
    #[inline]
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        dispatch!(self, s => s.interpolate(a, b, t, out))
    }
    #[inline]
    fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]) {
        dispatch!(self, s => s.sample_uniform(rng, out))
    }
    #[inline]
    fn satisfies_bounds(&self, st: &[f64]) -> bool {
        dispatch!(self, s => s.satisfies_bounds(st))
    }
    #[inline]
    fn max_extent(&self) -> f64 {
        dispatch!(self, s => s.max_extent())
    }
    #[inline]
    fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        dispatch!(self, s => s.segments(a, b))
    }
    #[inline]
    fn axis_weight(&self, k: usize) -> Option<f64> {
        dispatch!(self, s => s.axis_weight(k))
    }
}

/// `ceil(x)` as a segment count, at least 1, safe for NaN and huge values.
#[inline]
pub(crate) fn segment_count(x: f64) -> usize {
    if x.is_finite() && x > 1.0 {
        // A motion split into more than a billion checks is never wanted; the cap keeps the
        // conversion defined for absurd inputs.
        x.ceil().min(1e9) as usize
    } else {
        1
    }
}
