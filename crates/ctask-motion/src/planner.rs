//! The planner interface: a [`Problem`] (start and goal sets), a [`Solution`], and the
//! [`Planner`] trait every algorithm implements, so that callers (and the conformance test)
//! never name a concrete planner.

use crate::space::StateSpace;
use crate::space_info::{SpaceInfo, Stats};
use crate::termination::{Stopper, Termination};
use ctask_index::rng::SeededRng;

/// Plan from any of `starts` to any of `goals` (thesis §3.2.1: a configuration planning
/// action plans from a start set to a goal set).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Problem {
    pub starts: Vec<Vec<f64>>,
    pub goals: Vec<Vec<f64>>,
}

impl Problem {
    pub fn single(start: Vec<f64>, goal: Vec<f64>) -> Self {
        Problem {
            starts: vec![start],
            goals: vec![goal],
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    Solved,
    /// The termination condition ended the search without a path: no solution within
    /// budget (not a proof that none exists).
    NoSolutionWithinBudget,
    /// No start state is inside the bounds and valid.
    InvalidStart,
    /// No goal state is inside the bounds and valid.
    InvalidGoal,
    /// The problem is malformed (wrong state length, empty sets).
    BadInput(String),
}

#[derive(Clone, Debug)]
pub struct Solution {
    pub status: Status,
    /// From a start to a goal when solved, else empty.
    pub path: Vec<Vec<f64>>,
    /// Which start and goal the path joins.
    pub start_index: Option<usize>,
    pub goal_index: Option<usize>,
    pub stats: Stats,
}

impl Solution {
    pub fn solved(&self) -> bool {
        self.status == Status::Solved
    }

    /// The path found, with the counters of `si` and the time `stop` has run.
    pub(crate) fn found<S: StateSpace>(
        si: &mut SpaceInfo<'_, S>,
        stop: &Stopper<'_>,
        path: Vec<Vec<f64>>,
        start_index: Option<usize>,
        goal_index: Option<usize>,
    ) -> Self {
        si.stats.time = stop.elapsed();
        Solution {
            status: Status::Solved,
            path,
            start_index,
            goal_index,
            stats: si.stats,
        }
    }

    /// No path when `stop` ended the search, with the counters of `si` and its time.
    pub(crate) fn out_of_budget<S: StateSpace>(
        si: &mut SpaceInfo<'_, S>,
        stop: &Stopper<'_>,
    ) -> Self {
        si.stats.time = stop.elapsed();
        Solution::failed(Status::NoSolutionWithinBudget, si.stats)
    }

    pub(crate) fn failed(status: Status, stats: Stats) -> Self {
        Solution {
            status,
            path: Vec::new(),
            start_index: None,
            goal_index: None,
            stats,
        }
    }
}

/// A motion planner. `solve` may be called repeatedly; planners that keep a roadmap reuse it
/// across calls until [`Planner::clear`].
pub trait Planner<S: StateSpace> {
    fn name(&self) -> &'static str;

    fn solve(
        &mut self,
        si: &mut SpaceInfo<'_, S>,
        problem: &Problem,
        term: &Termination,
        rng: &mut SeededRng,
    ) -> Solution;

    /// Forgets everything learnt about the space (call when the world changes).
    fn clear(&mut self) {}
}

/// The value of a `Result<_, Status>`, or else a return from the enclosing `solve` with a
/// failed solution of that status and the counters of `si`.
macro_rules! or_fail {
    ($si:expr, $result:expr) => {
        match $result {
            Ok(value) => value,
            Err(status) => return $crate::planner::Solution::failed(status, $si.stats),
        }
    };
}
pub(crate) use or_fail;

/// The extension range of a tree planner: the configured one, or a fifth of the space's
/// largest extent; anything not a positive number is bad input.
pub(crate) fn extension_range<S: StateSpace>(
    configured: Option<f64>,
    si: &SpaceInfo<'_, S>,
) -> Result<f64, Status> {
    let range = configured.unwrap_or(0.2 * si.space.max_extent());
    if range.is_finite() && range > 0.0 {
        Ok(range)
    } else {
        Err(Status::BadInput(format!("bad range {range}")))
    }
}

/// Checks a problem against the space and the validity checker; returns the indices of the
/// usable starts and goals, or the status to report.
pub(crate) fn usable_endpoints<S: StateSpace>(
    si: &mut SpaceInfo<'_, S>,
    problem: &Problem,
) -> Result<(Vec<usize>, Vec<usize>), Status> {
    let dim = si.space.dim();
    if problem.starts.is_empty() || problem.goals.is_empty() {
        return Err(Status::BadInput(
            "a problem needs at least one start and one goal".into(),
        ));
    }
    if let Some(s) = problem
        .starts
        .iter()
        .chain(&problem.goals)
        .find(|s| s.len() != dim)
    {
        return Err(Status::BadInput(format!(
            "a state has {} values but the space has {dim} dimensions",
            s.len()
        )));
    }
    let mut pick = |set: &[Vec<f64>]| -> Vec<usize> {
        (0..set.len())
            .filter(|&i| si.space.satisfies_bounds(&set[i]) && si.is_valid(&set[i]))
            .collect()
    };
    let starts = pick(&problem.starts);
    if starts.is_empty() {
        return Err(Status::InvalidStart);
    }
    let goals = pick(&problem.goals);
    if goals.is_empty() {
        return Err(Status::InvalidGoal);
    }
    Ok((starts, goals))
}
