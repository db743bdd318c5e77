//! RRT-Connect (Kuffner and LaValle 2000), the BiRRT of the thesis: one tree from the start
//! set, one from the goal set; each iteration extends one tree a step towards a random state
//! and then greedily extends the other towards the new node until it is reached or blocked.
//! The trees swap roles every iteration.

use crate::grow::{Grow, Phase, bidirectional, grow};
use crate::planner::{Planner, Problem, Solution, extension_range, or_fail, usable_endpoints};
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
        let (starts, goals) = or_fail!(si, usable_endpoints(si, problem));
        let range = or_fail!(si, extension_range(self.config.range, si));
        let ta = Tree::rooted(si.space, &problem.starts, &starts);
        let tb = Tree::rooted(si.space, &problem.goals, &goals);
        si.stats.nodes += (starts.len() + goals.len()) as u64;
        let mut buf = vec![0.0; si.space.dim()];
        bidirectional(si, &mut stop, rng, ta, tb, |si, tree, target, phase| {
            match phase {
                Phase::Explore => match grow(si, tree, target, range, &mut buf) {
                    Grow::Trapped => None,
                    Grow::Advanced(id) | Grow::Reached(id) => Some(id),
                },
                // Greedily, until the target is reached or the way is blocked.
                Phase::Connect => loop {
                    match grow(si, tree, target, range, &mut buf) {
                        Grow::Advanced(_) => {}
                        Grow::Reached(id) => break Some(id),
                        Grow::Trapped => break None,
                    }
                },
            }
        })
    }
}
