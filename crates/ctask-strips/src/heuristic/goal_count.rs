//! Goal count: the number of goal literals the closest goal alternative still misses.

use super::Heuristic;
use crate::state::StateBits;
use crate::task::{Goal, GroundTask, OpId};

#[derive(Debug, Default)]
pub struct GoalCount;

impl GoalCount {
    pub fn new(_task: &GroundTask) -> Self {
        GoalCount
    }
}

impl Heuristic for GoalCount {
    fn name(&self) -> &'static str {
        "goal-count"
    }

    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        _preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        goal.alternatives
            .iter()
            .map(|c| {
                (c.pos.iter().filter(|f| !state.has(**f)).count()
                    + c.neg.iter().filter(|f| state.has(**f)).count()) as u32
            })
            .min()
    }

    fn admissible(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::fork_task;

    #[test]
    fn counts_missing_goal_facts() {
        let t = fork_task();
        assert_eq!(GoalCount::new(&t).evaluate(&t.init, &t.goal, None), Some(2));
    }
}
