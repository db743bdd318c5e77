//! h_add and h_max: the relaxed cost of the goal, with fact costs combined by sum (h_add,
//! not admissible) or by maximum (h_max, admissible, so A* with it finds optimal plans).
//! The two differ only in how [`Relaxed::explore`] combines costs, so they are one
//! evaluator over the shared exploration, named by its [`Aggregate`].

use super::relaxed::{Aggregate, Relaxed};
use super::{CostModel, Heuristic};
use crate::task::{Goal, GroundTask, OpId};

/// The relaxed cost of the goal under one way of combining fact costs.
#[derive(Debug)]
pub struct RelaxedCost {
    relaxed: Relaxed,
    aggregate: Aggregate,
}

impl RelaxedCost {
    /// h_add: precondition and goal costs are summed.
    pub fn add(task: &GroundTask) -> Self {
        Self::add_with_costs(task, CostModel::Real)
    }

    /// h_max: the largest precondition or goal cost counts.
    pub fn max(task: &GroundTask) -> Self {
        Self::max_with_costs(task, CostModel::Real)
    }

    /// h_add with operator costs counted by `costs`.
    pub fn add_with_costs(task: &GroundTask, costs: CostModel) -> Self {
        Self::new(task, Aggregate::Sum, costs)
    }

    /// h_max with operator costs counted by `costs`.
    pub fn max_with_costs(task: &GroundTask, costs: CostModel) -> Self {
        Self::new(task, Aggregate::Max, costs)
    }

    fn new(task: &GroundTask, aggregate: Aggregate, costs: CostModel) -> Self {
        RelaxedCost {
            relaxed: Relaxed::with_costs(task, costs),
            aggregate,
        }
    }
}

impl Heuristic for RelaxedCost {
    fn name(&self) -> &'static str {
        match self.aggregate {
            Aggregate::Sum => "add",
            Aggregate::Max => "max",
        }
    }

    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        _preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        self.relaxed
            .explore(state, goal, self.aggregate)
            .map(|(h, _)| h)
    }

    fn admissible(&self) -> bool {
        // A sum counts a fact shared by two goals twice; a maximum never overestimates.
        self.aggregate == Aggregate::Max
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::{chain_task, fork_task};
    use crate::task::{FactId, GoalConj};

    #[test]
    fn known_values_of_h_add() {
        let t = chain_task();
        assert_eq!(
            RelaxedCost::add(&t).evaluate(&t.init, &t.goal, None),
            Some(2)
        );
        // In the fork, b is counted twice: (1 + 1) + (1 + 1).
        let t = fork_task();
        assert_eq!(
            RelaxedCost::add(&t).evaluate(&t.init, &t.goal, None),
            Some(4)
        );
    }

    #[test]
    fn known_values_of_h_max() {
        let t = chain_task();
        assert_eq!(
            RelaxedCost::max(&t).evaluate(&t.init, &t.goal, None),
            Some(2)
        );
        let t = fork_task();
        assert_eq!(
            RelaxedCost::max(&t).evaluate(&t.init, &t.goal, None),
            Some(2)
        );
    }

    #[test]
    fn names_and_admissibility() {
        let t = chain_task();
        assert_eq!(RelaxedCost::add(&t).name(), "add");
        assert!(!RelaxedCost::add(&t).admissible());
        assert_eq!(RelaxedCost::max(&t).name(), "max");
        assert!(RelaxedCost::max(&t).admissible());
    }

    #[test]
    fn goal_in_state_is_zero_and_unreachable_goal_is_a_dead_end() {
        let t = chain_task();
        let mut h = RelaxedCost::max(&t);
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
