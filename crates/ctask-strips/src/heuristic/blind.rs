//! The blind heuristic: 0 in goal states, the cheapest operator cost elsewhere.

use super::Heuristic;
use crate::task::{Goal, GroundTask, OpId};

#[derive(Debug)]
pub struct Blind {
    min_cost: u32,
}

impl Blind {
    pub fn new(task: &GroundTask) -> Self {
        Blind {
            min_cost: task.ops.iter().map(|o| o.cost).min().unwrap_or(0),
        }
    }
}

impl Heuristic for Blind {
    fn name(&self) -> &'static str {
        "blind"
    }

    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        _preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        Some(if goal.holds(state) { 0 } else { self.min_cost })
    }

    fn admissible(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::chain_task;

    #[test]
    fn zero_only_in_goal_states() {
        let t = chain_task();
        let mut h = Blind::new(&t);
        assert_eq!(h.evaluate(&t.init, &t.goal, None), Some(1));
        let mut goal_state = vec![0u64];
        crate::state::StateBitsMut::set(&mut goal_state, crate::task::FactId(3));
        assert_eq!(h.evaluate(&goal_state, &t.goal, None), Some(0));
    }
}
