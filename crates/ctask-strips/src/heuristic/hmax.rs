//! h_max: the largest relaxed cost among the goal facts. Admissible, so A* with it finds
//! optimal plans.

use super::Heuristic;
use super::relaxed::{Aggregate, Relaxed};
use crate::task::{Goal, GroundTask, OpId};

#[derive(Debug)]
pub struct HMax {
    relaxed: Relaxed,
}

impl HMax {
    pub fn new(task: &GroundTask) -> Self {
        HMax {
            relaxed: Relaxed::new(task),
        }
    }
}

impl Heuristic for HMax {
    fn name(&self) -> &'static str {
        "max"
    }

    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        _preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        self.relaxed
            .explore(state, goal, Aggregate::Max)
            .map(|(h, _)| h)
    }

    fn admissible(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::{chain_task, fork_task};
    use crate::task::{FactId, GoalConj};

    #[test]
    fn known_values() {
        let t = chain_task();
        assert_eq!(HMax::new(&t).evaluate(&t.init, &t.goal, None), Some(2));
        let t = fork_task();
        assert_eq!(HMax::new(&t).evaluate(&t.init, &t.goal, None), Some(2));
    }

    #[test]
    fn goal_in_state_is_zero_and_unreachable_goal_is_a_dead_end() {
        let t = chain_task();
        let mut h = HMax::new(&t);
        let g = Goal {
            alternatives: vec![GoalConj {
                pos: vec![FactId(0)],
                neg: vec![],
            }],
        };
        assert_eq!(h.evaluate(&t.init, &g, None), Some(0));
        let dead = vec![0u64];
        assert_eq!(h.evaluate(&dead, &t.goal, None), None);
    }
}
