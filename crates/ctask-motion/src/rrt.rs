//! RRT (LaValle 1998): one tree from the start set, extended towards uniform samples, and
//! towards a random goal of the goal set with probability `goal_bias`. The path is found when
//! an extension lands exactly on a goal.

use crate::grow::{Grow, grow};
use crate::planner::{Planner, Problem, Solution, extension_range, or_fail, usable_endpoints};
use crate::space::StateSpace;
use crate::space_info::SpaceInfo;
use crate::termination::Termination;
use crate::tree::Tree;
use ctask_index::rng::SeededRng;

#[derive(Clone, Debug)]
pub struct RrtConfig {
    /// Longest extension step; `None` means 0.2 × the space's maximum extent.
    pub range: Option<f64>,
    pub goal_bias: f64,
}

impl Default for RrtConfig {
    fn default() -> Self {
        RrtConfig {
            range: None,
            goal_bias: 0.05,
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Rrt {
    pub config: RrtConfig,
}

impl Rrt {
    pub fn new(config: RrtConfig) -> Self {
        Rrt { config }
    }
}

impl<S: StateSpace> Planner<S> for Rrt {
    fn name(&self) -> &'static str {
        "rrt"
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
        let dim = si.space.dim();
        let mut tree = Tree::rooted(si.space, &problem.starts, &starts);
        si.stats.nodes += starts.len() as u64;
        let mut sample = vec![0.0; dim];
        let mut buf = vec![0.0; dim];
        while !stop.should_stop() {
            si.stats.iterations += 1;
            let goal =
                (rng.uniform() < self.config.goal_bias).then(|| goals[rng.below(goals.len())]);
            match goal {
                Some(g) => sample.copy_from_slice(&problem.goals[g]),
                None => si.space.sample_uniform(rng, &mut sample),
            }
            if let (Grow::Reached(id), Some(g)) =
                (grow(si, &mut tree, &sample, range, &mut buf), goal)
            {
                let mut path = tree.branch(id);
                path.reverse();
                let start_index = tree.root[id as usize] as usize;
                return Solution::found(si, &stop, path, Some(start_index), Some(g));
            }
        }
        Solution::out_of_budget(si, &stop)
    }
}
