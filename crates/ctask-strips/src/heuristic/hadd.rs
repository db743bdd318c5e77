//! h_add: the sum of the relaxed costs of the goal facts (not admissible).

use super::Heuristic;
use super::relaxed::{Aggregate, Relaxed};
use crate::task::{Goal, GroundTask, OpId};

#[derive(Debug)]
pub struct HAdd {
    relaxed: Relaxed,
}

impl HAdd {
    pub fn new(task: &GroundTask) -> Self {
        HAdd {
            relaxed: Relaxed::new(task),
        }
    }
}

impl Heuristic for HAdd {
    fn name(&self) -> &'static str {
        "add"
    }

    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        _preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        self.relaxed
            .explore(state, goal, Aggregate::Sum)
            .map(|(h, _)| h)
    }

    fn admissible(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::{chain_task, fork_task};

    #[test]
    fn known_values() {
        let t = chain_task();
        assert_eq!(HAdd::new(&t).evaluate(&t.init, &t.goal, None), Some(2));
        // In the fork, b is counted twice: (1 + 1) + (1 + 1).
        let t = fork_task();
        assert_eq!(HAdd::new(&t).evaluate(&t.init, &t.goal, None), Some(4));
    }
}
