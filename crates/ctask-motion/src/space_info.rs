//! A state space together with its validity checker, the motion validator, and the counters
//! every planner reports. The motion rule is the benchmark suite's: an edge `s1 → s2` is split
//! into `n = space.segments(s1, s2)` segments and the states `s(j/n)`, `j = 1..n`, are checked
//! (`s1` is already known valid), `s2` first and then the interior in bisection order, as
//! OMPL's `DiscreteMotionValidator` does, so that a blocked edge is usually refuted early.
//!
//! A deadline, when set, bounds the time of everything that runs on the space: past it every
//! state counts as invalid without being checked. Planners poll their termination once per
//! iteration, but one iteration (or one simplification pass) may hold hundreds of checks, and
//! on a robot of many links one check can take milliseconds; refusing states is the answer
//! that is always safe, as nothing unchecked ever joins a path.

use crate::space::StateSpace;
use crate::validity::ValidityChecker;
use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Checks between two reads of the clock, when a deadline is set.
const CHECKS_PER_CLOCK_READ: u32 = 8;

/// What a solve (or a simplification) cost.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    /// Calls of the validity checker.
    pub validity_checks: u64,
    /// Edges given to the motion validator.
    pub motion_checks: u64,
    /// States added to trees or roadmaps.
    pub nodes: u64,
    pub iterations: u64,
    /// Time on the termination's clock.
    pub time: Duration,
    /// Time inside the validity checker, when [`SpaceInfo::time_checks`] is on.
    pub check_time: Duration,
}

pub struct SpaceInfo<'a, S: StateSpace> {
    pub space: &'a S,
    checker: &'a mut dyn ValidityChecker,
    pub stats: Stats,
    /// Measure the time spent in the validity checker (two clock reads per check).
    pub time_checks: bool,
    scratch: Vec<f64>,
    queue: VecDeque<(usize, usize)>,
    deadline: Option<Instant>,
    /// Checks left before the clock is read again.
    until_clock: u32,
    expired: bool,
}

impl<S: StateSpace + std::fmt::Debug> std::fmt::Debug for SpaceInfo<'_, S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpaceInfo")
            .field("space", self.space)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl<'a, S: StateSpace> SpaceInfo<'a, S> {
    pub fn new(space: &'a S, checker: &'a mut dyn ValidityChecker) -> Self {
        SpaceInfo {
            space,
            checker,
            stats: Stats::default(),
            time_checks: false,
            scratch: vec![0.0; space.dim()],
            queue: VecDeque::with_capacity(64),
            deadline: None,
            until_clock: 0,
            expired: false,
        }
    }

    /// From `deadline` on, every state counts as invalid without a check (see the module
    /// documentation). The clock is read every few checks.
    pub fn set_deadline(&mut self, deadline: Instant) {
        self.deadline = Some(deadline);
        self.until_clock = 0;
        self.expired = false;
    }

    /// Whether the deadline has passed (as last seen by a check).
    pub fn expired(&self) -> bool {
        self.expired
    }

    #[inline]
    fn out_of_time(&mut self) -> bool {
        if self.expired {
            return true;
        }
        let Some(deadline) = self.deadline else {
            return false;
        };
        if self.until_clock == 0 {
            self.until_clock = CHECKS_PER_CLOCK_READ;
            self.expired = Instant::now() >= deadline;
        }
        self.until_clock -= 1;
        self.expired
    }

    /// Counts and runs the validity checker.
    #[inline]
    pub fn is_valid(&mut self, s: &[f64]) -> bool {
        if self.out_of_time() {
            return false;
        }
        self.stats.validity_checks += 1;
        if !self.time_checks {
            return self.checker.is_valid(s);
        }
        let t0 = std::time::Instant::now();
        let ok = self.checker.is_valid(s);
        self.stats.check_time += t0.elapsed();
        ok
    }

    /// Whether the edge `a → b` is valid; `a` must be valid already.
    #[inline]
    pub fn check_motion(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.stats.motion_checks += 1;
        if !self.is_valid(b) {
            return false;
        }
        self.check_interior(a, b)
    }

    /// Like [`SpaceInfo::check_motion`] for an edge whose end `b` is known to be valid (an
    /// existing tree node): only the interior is checked.
    #[inline]
    pub fn check_motion_to_valid(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.stats.motion_checks += 1;
        self.check_interior(a, b)
    }

    fn check_interior(&mut self, a: &[f64], b: &[f64]) -> bool {
        let n = self.space.segments(a, b);
        if n < 2 {
            return true;
        }
        let mut scratch = std::mem::take(&mut self.scratch);
        self.queue.clear();
        self.queue.push_back((1, n - 1));
        let mut ok = true;
        while let Some((lo, hi)) = self.queue.pop_front() {
            let mid = (lo + hi) / 2;
            self.space
                .interpolate(a, b, mid as f64 / n as f64, &mut scratch);
            if !self.is_valid(&scratch) {
                ok = false;
                break;
            }
            if lo < mid {
                self.queue.push_back((lo, mid - 1));
            }
            if hi > mid {
                self.queue.push_back((mid + 1, hi));
            }
        }
        self.scratch = scratch;
        ok
    }

    /// Re-checks a whole path: every state and every edge (the benchmark's
    /// `final_path_valid`).
    pub fn path_valid(&mut self, path: &[Vec<f64>]) -> bool {
        if path.is_empty() || !path.iter().all(|s| self.space.satisfies_bounds(s)) {
            return false;
        }
        if !self.is_valid(&path[0]) {
            return false;
        }
        path.windows(2).all(|w| self.check_motion(&w[0], &w[1]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint_space::JointSpace;
    use crate::validity::FnChecker;

    #[test]
    fn bisection_order_and_counts() {
        let space = JointSpace::new(&[[0.0, 10.0]], 1.0).expect("valid");
        let mut seen = Vec::new();
        let mut c = FnChecker(|s: &[f64]| {
            seen.push(s[0]);
            true
        });
        let mut si = SpaceInfo::new(&space, &mut c);
        assert!(si.check_motion(&[0.0], &[8.0]));
        assert_eq!(si.stats.validity_checks, 8);
        assert_eq!(si.stats.motion_checks, 1);
        drop(si);
        // End first, then 4, then 2 and 6, then 1, 3, 5, 7 (OMPL's queue order).
        assert_eq!(seen, vec![8.0, 4.0, 2.0, 6.0, 1.0, 3.0, 5.0, 7.0]);
    }

    #[test]
    fn past_the_deadline_nothing_is_valid_and_nothing_is_checked() {
        let space = JointSpace::new(&[[0.0, 10.0]], 1.0).expect("valid");
        let mut calls = 0;
        let mut c = FnChecker(|_: &[f64]| {
            calls += 1;
            true
        });
        let mut si = SpaceInfo::new(&space, &mut c);
        si.set_deadline(Instant::now() + Duration::from_secs(3600));
        assert!(si.check_motion(&[0.0], &[8.0]));
        assert!(!si.expired());
        si.set_deadline(Instant::now());
        assert!(!si.is_valid(&[1.0]));
        assert!(!si.check_motion(&[0.0], &[8.0]));
        assert!(!si.path_valid(&[vec![0.0], vec![3.0]]));
        assert!(si.expired());
        assert_eq!(si.stats.validity_checks, 8);
        drop(si);
        assert_eq!(calls, 8);
    }

    #[test]
    fn blocked_edges_and_paths() {
        let space = JointSpace::new(&[[0.0, 10.0]], 1.0).expect("valid");
        let mut c = FnChecker(|s: &[f64]| s[0] < 5.5);
        let mut si = SpaceInfo::new(&space, &mut c);
        assert!(!si.check_motion(&[0.0], &[8.0]));
        assert!(si.check_motion(&[0.0], &[5.0]));
        assert!(!si.check_motion_to_valid(&[0.0], &[8.0]));
        assert!(si.path_valid(&[vec![0.0], vec![3.0], vec![5.0]]));
        assert!(!si.path_valid(&[vec![0.0], vec![6.0]]));
        assert!(!si.path_valid(&[vec![f64::NAN]]));
    }
}
