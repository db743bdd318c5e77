//! Constrained bidirectional RRT (CBiRRT, Berenson et al. 2009) for TSR actions (thesis
//! §3.2.4): RRT-Connect whose extensions move in small steps and project every step onto a
//! constraint (for example "the hand stays in this Task Space Region"), so the whole path
//! satisfies it. Without a constraint it is RRT-Connect with short, stepwise extensions.

use crate::grow::{Phase, bidirectional};
use crate::planner::{Planner, Problem, Solution, Status, or_fail, usable_endpoints};
use crate::space::StateSpace;
use crate::space_info::SpaceInfo;
use crate::termination::Termination;
use crate::tree::Tree;
use ctask_index::rng::SeededRng;

/// A constraint manifold in the planning space.
pub trait Constraint {
    /// How far `q` is from satisfying the constraint (0 when it does).
    fn distance(&mut self, q: &[f64]) -> f64;
    /// Moves `q` onto the constraint; false when the projection does not converge.
    fn project(&mut self, q: &mut [f64]) -> bool;
    /// Distances up to this count as satisfied.
    fn tolerance(&self) -> f64;
}

#[derive(Clone, Debug, Default)]
pub struct CBiRrtConfig {
    /// Length of one constrained step; `None` means 1/50 of the space's maximum extent.
    pub step: Option<f64>,
    /// Longest extension towards a random sample (the connect phase is unlimited); `None`
    /// means 0.2 × the maximum extent.
    pub range: Option<f64>,
}

pub struct CBiRrt<'c> {
    pub config: CBiRrtConfig,
    pub constraint: Option<&'c mut dyn Constraint>,
}

impl std::fmt::Debug for CBiRrt<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CBiRrt")
            .field("config", &self.config)
            .field("constrained", &self.constraint.is_some())
            .finish()
    }
}

impl<'c> CBiRrt<'c> {
    pub fn new(config: CBiRrtConfig, constraint: Option<&'c mut dyn Constraint>) -> Self {
        CBiRrt { config, constraint }
    }

    /// Extends `tree` from its node nearest to `target` in constrained steps, for at most
    /// `limit` total distance. Returns the last node added and whether `target` was reached.
    fn extend<S: StateSpace>(
        &mut self,
        si: &mut SpaceInfo<'_, S>,
        tree: &mut Tree,
        target: &[f64],
        step: f64,
        limit: f64,
        target_on_manifold: bool,
    ) -> (Option<u32>, bool) {
        let (mut cur, mut d) = tree.nearest(si.space, target);
        let mut last = None;
        let mut travelled = 0.0;
        let mut q = vec![0.0; si.space.dim()];
        loop {
            if d == 0.0 {
                return (last.or(Some(cur)), true);
            }
            if travelled >= limit {
                return (last, false);
            }
            // The last step lands on the target itself only when the target is known to
            // satisfy the constraint (a node of the other tree); a random sample is projected
            // like every intermediate step.
            let reach = d <= step;
            let exact = reach && target_on_manifold;
            if reach {
                q.copy_from_slice(target);
            } else {
                si.space
                    .interpolate(tree.state(cur), target, step / d, &mut q);
            }
            if !exact {
                if let Some(c) = self.constraint.as_deref_mut() {
                    if !c.project(&mut q) {
                        return (last, false);
                    }
                }
            }
            let nd = si.space.distance(&q, target);
            let moved = si.space.distance(tree.state(cur), &q);
            // Stop when projection pushed us back or threw us far: the manifold bends away.
            if !exact && (nd >= d || moved > 2.0 * step) {
                return (last, false);
            }
            if !si.space.satisfies_bounds(&q) || !si.check_motion(tree.state(cur), &q) {
                return (last, false);
            }
            let id = tree.add(&q, cur);
            si.stats.nodes += 1;
            travelled += moved;
            last = Some(id);
            cur = id;
            d = nd;
            if exact || (reach && self.constraint.is_none()) {
                return (last, true);
            }
        }
    }
}

impl<S: StateSpace> Planner<S> for CBiRrt<'_> {
    fn name(&self) -> &'static str {
        "cbirrt"
    }

    fn solve(
        &mut self,
        si: &mut SpaceInfo<'_, S>,
        problem: &Problem,
        term: &Termination,
        rng: &mut SeededRng,
    ) -> Solution {
        let mut stop = term.start();
        let (starts, goals) = or_fail!(si, usable_endpoints(si, problem));
        // Every endpoint must satisfy the constraint, or no path of the manifold joins them.
        let on = |c: &mut Option<&mut dyn Constraint>, s: &[f64]| match c.as_deref_mut() {
            Some(c) => {
                let t = c.tolerance();
                c.distance(s) <= t
            }
            None => true,
        };
        let starts: Vec<usize> = starts
            .into_iter()
            .filter(|&i| on(&mut self.constraint, &problem.starts[i]))
            .collect();
        if starts.is_empty() {
            return Solution::failed(Status::InvalidStart, si.stats);
        }
        let goals: Vec<usize> = goals
            .into_iter()
            .filter(|&i| on(&mut self.constraint, &problem.goals[i]))
            .collect();
        if goals.is_empty() {
            return Solution::failed(Status::InvalidGoal, si.stats);
        }
        let extent = si.space.max_extent();
        let step = self.config.step.unwrap_or(extent / 50.0);
        let range = self.config.range.unwrap_or(0.2 * extent);
        if !(step.is_finite() && step > 0.0 && range.is_finite() && range > 0.0) {
            return Solution::failed(Status::BadInput("bad step or range".into()), si.stats);
        }
        let ta = Tree::rooted(si.space, &problem.starts, &starts);
        let tb = Tree::rooted(si.space, &problem.goals, &goals);
        bidirectional(
            si,
            &mut stop,
            rng,
            ta,
            tb,
            |si, tree, target, phase| match phase {
                Phase::Explore => self.extend(si, tree, target, step, range, false).0,
                Phase::Connect => match self.extend(si, tree, target, step, f64::INFINITY, true) {
                    (Some(id), true) => Some(id),
                    _ => None,
                },
            },
        )
    }
}
