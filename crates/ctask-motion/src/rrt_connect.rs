//! RRT-Connect (Kuffner and LaValle 2000), the BiRRT of the thesis: one tree from the start
//! set, one from the goal set; each iteration extends one tree a step towards a random state
//! and then greedily extends the other towards the new node until it is reached or blocked.
//! The trees swap roles every iteration.

use crate::planner::{Planner, Problem, Solution, Status, extension_range, usable_endpoints};
use crate::space::StateSpace;
use crate::space_info::SpaceInfo;
use crate::termination::Termination;
use crate::tree::Tree;
use ctask_index::rng::SeededRng;

#[derive(Clone, Debug, Default)]
pub struct RrtConnectConfig {
    /// Longest extension step; `None` means 0.2 × the space's maximum extent (OMPL's
    /// default).
    pub range: Option<f64>,
}

#[derive(Clone, Debug, Default)]
pub struct RrtConnect {
    pub config: RrtConnectConfig,
}

impl RrtConnect {
    pub fn new(config: RrtConnectConfig) -> Self {
        RrtConnect { config }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Grow {
    Trapped,
    Advanced(u32),
    Reached(u32),
}

/// Extends `tree` from its nearest node one step (at most `range`) towards `target`.
/// `buf` receives the new state.
pub(crate) fn grow<S: StateSpace>(
    si: &mut SpaceInfo<'_, S>,
    tree: &mut Tree,
    target: &[f64],
    range: f64,
    buf: &mut [f64],
) -> Grow {
    let (near, d) = tree.nearest(si.space, target);
    if d == 0.0 {
        // The target is already a node of this tree.
        return Grow::Reached(near);
    }
    let reach = d <= range;
    if reach {
        buf.copy_from_slice(target);
    } else {
        si.space
            .interpolate(tree.state(near), target, range / d, buf);
    }
    if !si.check_motion(tree.state(near), buf) {
        return Grow::Trapped;
    }
    let id = tree.add(buf, near);
    si.stats.nodes += 1;
    if reach {
        Grow::Reached(id)
    } else {
        Grow::Advanced(id)
    }
}

impl<S: StateSpace> Planner<S> for RrtConnect {
    fn name(&self) -> &'static str {
        "rrt-connect"
    }

    fn solve(
        &mut self,
        si: &mut SpaceInfo<'_, S>,
        problem: &Problem,
        term: &Termination,
        rng: &mut SeededRng,
    ) -> Solution {
        let mut stop = term.start();
        let (starts, goals) = match usable_endpoints(si, problem) {
            Ok(e) => e,
            Err(status) => return Solution::failed(status, si.stats),
        };
        let range = match extension_range(self.config.range, si) {
            Ok(r) => r,
            Err(status) => return Solution::failed(status, si.stats),
        };
        let dim = si.space.dim();
        let mut ta = Tree::new(si.space);
        let mut tb = Tree::new(si.space);
        for &i in &starts {
            ta.add_root(&problem.starts[i], i);
        }
        for &i in &goals {
            tb.add_root(&problem.goals[i], i);
        }
        si.stats.nodes += (starts.len() + goals.len()) as u64;
        let mut sample = vec![0.0; dim];
        let mut buf = vec![0.0; dim];
        let mut target = vec![0.0; dim];
        let mut start_turn = true;
        while !stop.should_stop() {
            si.stats.iterations += 1;
            si.space.sample_uniform(rng, &mut sample);
            let (t1, t2) = if start_turn {
                (&mut ta, &mut tb)
            } else {
                (&mut tb, &mut ta)
            };
            let added = match grow(si, t1, &sample, range, &mut buf) {
                Grow::Trapped => None,
                Grow::Advanced(id) | Grow::Reached(id) => Some(id),
            };
            if let Some(a) = added {
                target.copy_from_slice(t1.state(a));
                let mut g = Grow::Advanced(0);
                while let Grow::Advanced(_) = g {
                    g = grow(si, t2, &target, range, &mut buf);
                }
                if let Grow::Reached(b) = g {
                    let (sa, sb) = if start_turn { (a, b) } else { (b, a) };
                    let mut path = ta.branch(sa);
                    path.reverse();
                    // The connection state is in both trees; keep it once.
                    let mut tail = tb.branch(sb);
                    if tail.first().is_some_and(|s| {
                        si.space.distance(s, path.last().expect("non-empty")) == 0.0
                    }) {
                        tail.remove(0);
                    }
                    path.extend(tail);
                    let start_index = ta.root[sa as usize] as usize;
                    let goal_index = tb.root[sb as usize] as usize;
                    si.stats.time = stop.elapsed();
                    return Solution {
                        status: Status::Solved,
                        path,
                        start_index: Some(start_index),
                        goal_index: Some(goal_index),
                        stats: si.stats,
                    };
                }
            }
            start_turn = !start_turn;
        }
        si.stats.time = stop.elapsed();
        Solution::failed(Status::NoSolutionWithinBudget, si.stats)
    }
}
