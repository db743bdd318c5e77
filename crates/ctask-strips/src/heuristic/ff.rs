//! h_FF: the cost of a relaxed plan extracted from h_add's best supporters. Its relaxed
//! plan operators applicable in the evaluated state are the preferred operators.

use super::relaxed::{Aggregate, Relaxed};
use super::{CostModel, Heuristic};
use crate::task::{Goal, GroundTask, OpId};

#[derive(Debug)]
pub struct FF {
    relaxed: Relaxed,
    marked_op: Vec<bool>,
    marked_fact: Vec<bool>,
    touched_ops: Vec<usize>,
    touched_facts: Vec<usize>,
    stack: Vec<u32>,
    num_ops: usize,
}

impl FF {
    /// h_FF with the operators' own costs.
    pub fn new(task: &GroundTask) -> Self {
        Self::with_costs(task, CostModel::Real)
    }

    /// h_FF with operator costs counted by `costs`, both for choosing supporters and for
    /// the relaxed plan's cost.
    pub fn with_costs(task: &GroundTask, costs: CostModel) -> Self {
        FF {
            relaxed: Relaxed::with_costs(task, costs),
            // Axioms count as relaxed operators numbered after the operators.
            marked_op: vec![false; task.ops.len() + task.axioms.len()],
            num_ops: task.ops.len(),
            marked_fact: vec![false; task.num_facts()],
            touched_ops: Vec::new(),
            touched_facts: Vec::new(),
            stack: Vec::new(),
        }
    }
}

impl Heuristic for FF {
    fn name(&self) -> &'static str {
        "ff"
    }

    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        mut preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        let (_, alt) = self.relaxed.explore(state, goal, Aggregate::Sum)?;
        let r = &self.relaxed;
        let mut h = 0u32;
        self.stack.clear();
        self.stack
            .extend(goal.alternatives[alt].pos.iter().map(|f| f.0));
        while let Some(f) = self.stack.pop() {
            let fi = f as usize;
            if self.marked_fact[fi] || r.fact_cost[fi] == 0 {
                continue;
            }
            self.marked_fact[fi] = true;
            self.touched_facts.push(fi);
            let u = r.supporter[fi];
            let base = r.base[u as usize];
            if !self.marked_op[base.idx()] {
                self.marked_op[base.idx()] = true;
                self.touched_ops.push(base.idx());
                h = h.saturating_add(r.op_cost(u));
            }
            if let Some(p) = preferred
                .as_deref_mut()
                .filter(|_| base.idx() < self.num_ops)
            {
                // A relaxed-plan operator whose relaxed preconditions all hold now is applicable
                // in the relaxation; the search re-checks real applicability.
                if r.preconditions(u)
                    .iter()
                    .all(|&q| r.fact_cost[q as usize] == 0)
                    && !p.contains(&base)
                {
                    p.push(base);
                }
            }
            self.stack.extend(r.preconditions(u).iter().copied());
        }
        for &i in &self.touched_ops {
            self.marked_op[i] = false;
        }
        for &i in &self.touched_facts {
            self.marked_fact[i] = false;
        }
        self.touched_ops.clear();
        self.touched_facts.clear();
        Some(h)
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
    fn known_values_and_preferred_operators() {
        let t = chain_task();
        let mut h = FF::new(&t);
        let mut pref = Vec::new();
        assert_eq!(h.evaluate(&t.init, &t.goal, Some(&mut pref)), Some(2));
        // The relaxed plan takes the shortcut a → c, applicable in the initial state.
        assert_eq!(pref, vec![OpId(3)]);
        // In the fork, b is achieved once: x, y, z.
        let t = fork_task();
        assert_eq!(FF::new(&t).evaluate(&t.init, &t.goal, None), Some(3));
    }
}
