//! The delete relaxation, shared by h_add, h_max and h_FF.
//!
//! Every operator becomes a unary-effect "relaxed operator" (and one more per conditional
//! effect, whose precondition includes the effect condition). A generalized Dijkstra
//! exploration computes, per fact, its cost under additive or maximum aggregation and the
//! relaxed operator that achieved it (its best supporter).

use super::CostModel;
use crate::task::{FactId, Goal, GroundTask, OpId};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// How precondition costs combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aggregate {
    Sum,
    Max,
}

const UNREACHED: u32 = u32::MAX;

/// The relaxed task and the scratch space for explorations.
#[derive(Debug)]
pub struct Relaxed {
    /// For every relaxed operator, the range of its preconditions in `pre` and of its
    /// effects in `eff`, its base operator and its cost. A base past the task's operators
    /// is an axiom (`base - ops.len()`).
    pre_start: Vec<u32>,
    pre: Vec<u32>,
    eff_start: Vec<u32>,
    eff: Vec<u32>,
    pub base: Vec<OpId>,
    cost: Vec<u32>,
    /// For every fact, the relaxed operators it is a precondition of.
    watch_start: Vec<u32>,
    watch: Vec<u32>,
    /// Relaxed operators without preconditions.
    no_pre: Vec<u32>,
    // Scratch, reset per exploration.
    pub fact_cost: Vec<u32>,
    pub supporter: Vec<u32>,
    remaining: Vec<u32>,
    acc: Vec<u32>,
    heap: BinaryHeap<Reverse<u64>>,
}

impl Relaxed {
    /// The relaxation with the operators' own costs.
    pub fn new(task: &GroundTask) -> Self {
        Self::with_costs(task, CostModel::Real)
    }

    /// The relaxation with operator costs counted by `costs`.
    pub fn with_costs(task: &GroundTask, costs: CostModel) -> Self {
        let mut r = Relaxed {
            pre_start: vec![0],
            pre: Vec::new(),
            eff_start: vec![0],
            eff: Vec::new(),
            base: Vec::new(),
            cost: Vec::new(),
            watch_start: Vec::new(),
            watch: Vec::new(),
            no_pre: Vec::new(),
            fact_cost: vec![UNREACHED; task.num_facts()],
            supporter: vec![u32::MAX; task.num_facts()],
            remaining: Vec::new(),
            acc: Vec::new(),
            heap: BinaryHeap::new(),
        };
        let push = |r: &mut Relaxed, op: usize, pre: &mut Vec<u32>, eff: &[FactId], cost: u32| {
            if eff.is_empty() {
                return;
            }
            pre.sort_unstable();
            pre.dedup();
            r.pre.extend_from_slice(pre);
            r.pre_start.push(r.pre.len() as u32);
            r.eff.extend(eff.iter().map(|f| f.0));
            r.eff_start.push(r.eff.len() as u32);
            r.base.push(OpId::from_idx(op));
            r.cost.push(cost);
        };
        for (i, op) in task.ops.iter().enumerate() {
            let mut pre: Vec<u32> = op.pre.iter().map(|f| f.0).collect();
            let cost = costs.of(op);
            push(&mut r, i, &mut pre, &op.add, cost);
            for c in &op.cond {
                let mut pre: Vec<u32> = op.pre.iter().chain(&c.pre).map(|f| f.0).collect();
                push(&mut r, i, &mut pre, &c.add, cost);
            }
        }
        // Axioms are relaxed operators of cost 0, numbered after the operators: derived
        // facts cost what their bodies' positive facts cost (negations are relaxed away).
        for (j, ax) in task.axioms.iter().enumerate() {
            let mut pre: Vec<u32> = ax.pre.iter().map(|f| f.0).collect();
            push(&mut r, task.ops.len() + j, &mut pre, &[ax.head], 0);
        }
        let n = r.base.len();
        let mut counts = vec![0u32; task.num_facts() + 1];
        for u in 0..n {
            let pre = &r.pre[r.pre_start[u] as usize..r.pre_start[u + 1] as usize];
            if pre.is_empty() {
                r.no_pre.push(u as u32);
            }
            for &f in pre {
                counts[f as usize + 1] += 1;
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        r.watch_start = counts.clone();
        r.watch = vec![0; r.pre.len()];
        let mut fill = counts;
        for u in 0..n {
            for &f in &r.pre[r.pre_start[u] as usize..r.pre_start[u + 1] as usize] {
                r.watch[fill[f as usize] as usize] = u as u32;
                fill[f as usize] += 1;
            }
        }
        r.remaining = vec![0; n];
        r.acc = vec![0; n];
        r
    }

    pub fn num_relaxed_ops(&self) -> usize {
        self.base.len()
    }

    pub fn preconditions(&self, u: u32) -> &[u32] {
        &self.pre[self.pre_start[u as usize] as usize..self.pre_start[u as usize + 1] as usize]
    }

    /// The facts relaxed operator `u` adds.
    pub fn effects(&self, u: u32) -> &[u32] {
        &self.eff[self.eff_start[u as usize] as usize..self.eff_start[u as usize + 1] as usize]
    }

    /// The relaxed operators fact `f` is a precondition of.
    pub fn watchers(&self, f: u32) -> &[u32] {
        &self.watch
            [self.watch_start[f as usize] as usize..self.watch_start[f as usize + 1] as usize]
    }

    /// The relaxed operators without preconditions.
    pub fn without_preconditions(&self) -> &[u32] {
        &self.no_pre
    }

    pub fn op_cost(&self, u: u32) -> u32 {
        self.cost[u as usize]
    }

    #[inline]
    fn enqueue(&mut self, f: u32, c: u32, u: u32) {
        let slot = &mut self.fact_cost[f as usize];
        if c < *slot {
            *slot = c;
            self.supporter[f as usize] = u;
            self.heap.push(Reverse(((c as u64) << 32) | f as u64));
        }
    }

    fn fire(&mut self, u: u32, c: u32) {
        let (s, e) = (
            self.eff_start[u as usize] as usize,
            self.eff_start[u as usize + 1] as usize,
        );
        for i in s..e {
            let f = self.eff[i];
            self.enqueue(f, c, u);
        }
    }

    /// Explores from `state`; afterwards `fact_cost` holds each fact's cost (`u32::MAX` when
    /// unreachable) for every fact popped before the exploration stopped. Returns the goal
    /// cost of the cheapest goal alternative (by the same aggregation) and its index.
    pub fn explore(&mut self, state: &[u64], goal: &Goal, agg: Aggregate) -> Option<(u32, usize)> {
        self.fact_cost.fill(UNREACHED);
        self.heap.clear();
        for u in 0..self.base.len() {
            self.remaining[u] = self.pre_start[u + 1] - self.pre_start[u];
            self.acc[u] = 0;
        }
        for (w, &word) in state.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let f = (w * 64 + bits.trailing_zeros() as usize) as u32;
                bits &= bits - 1;
                if (f as usize) < self.fact_cost.len() {
                    self.enqueue(f, 0, u32::MAX);
                }
            }
        }
        for i in 0..self.no_pre.len() {
            let u = self.no_pre[i];
            let c = self.cost[u as usize];
            self.fire(u, c);
        }
        // With a single goal alternative the exploration stops once all its facts are final.
        let mut goals_left = match goal.alternatives.as_slice() {
            [only] => only.pos.len(),
            _ => usize::MAX,
        };
        let single = goal.alternatives.len() == 1;
        let mut is_goal = Vec::new();
        if single {
            is_goal = goal.alternatives[0].pos.iter().map(|f| f.0).collect();
            is_goal.sort_unstable();
            is_goal.dedup();
            goals_left = is_goal.len();
        }
        while goals_left > 0 {
            let Some(Reverse(key)) = self.heap.pop() else {
                break;
            };
            let (c, f) = ((key >> 32) as u32, key as u32);
            if c > self.fact_cost[f as usize] {
                continue;
            }
            if single && is_goal.binary_search(&f).is_ok() {
                goals_left -= 1;
            }
            let (ws, we) = (
                self.watch_start[f as usize] as usize,
                self.watch_start[f as usize + 1] as usize,
            );
            for i in ws..we {
                let u = self.watch[i] as usize;
                self.acc[u] = match agg {
                    Aggregate::Sum => self.acc[u].saturating_add(c),
                    Aggregate::Max => self.acc[u].max(c),
                };
                self.remaining[u] -= 1;
                if self.remaining[u] == 0 {
                    let total = self.acc[u].saturating_add(self.cost[u]);
                    self.fire(u as u32, total);
                }
            }
        }
        let mut best: Option<(u32, usize)> = None;
        for (i, alt) in goal.alternatives.iter().enumerate() {
            let mut total = 0u32;
            let mut ok = true;
            for f in &alt.pos {
                let c = self.fact_cost[f.idx()];
                if c == UNREACHED {
                    ok = false;
                    break;
                }
                total = match agg {
                    Aggregate::Sum => total.saturating_add(c),
                    Aggregate::Max => total.max(c),
                };
            }
            if ok && best.is_none_or(|(b, _)| total < b) {
                best = Some((total, i));
            }
        }
        best
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use crate::lifted::{ActionId, GroundAtom, PredId};
    use crate::state::StateBitsMut;
    use crate::task::{FactId, Goal, GoalConj, GroundTask, Operator, StaticFacts};

    /// A chain task a → b → c → d with a shortcut a → c and a goal {d}, plus a
    /// useless fact e reachable from a.
    pub fn chain_task() -> GroundTask {
        let facts: Vec<GroundAtom> = (0..5)
            .map(|i| GroundAtom {
                pred: PredId(i),
                args: vec![],
            })
            .collect();
        let op = |pre: u32, add: u32| Operator {
            action: ActionId(add),
            args: vec![],
            pre: vec![FactId(pre)],
            neg_pre: vec![],
            add: vec![FactId(add)],
            del: vec![FactId(pre)],
            cond: vec![],
            cost: 1,
        };
        let ops = vec![op(0, 1), op(1, 2), op(2, 3), op(0, 2), op(0, 4)];
        let mut init = vec![0u64];
        init.set(FactId(0));
        GroundTask {
            fact_index: facts
                .iter()
                .enumerate()
                .map(|(i, a)| (a.clone(), FactId::from_idx(i)))
                .collect(),
            facts,
            ops,
            init,
            goal: Goal {
                alternatives: vec![GoalConj {
                    pos: vec![FactId(3)],
                    neg: vec![],
                }],
            },
            statics: StaticFacts::default(),
            all_fluents: false,
            axioms: vec![],
            derived_facts: vec![],
        }
    }

    /// Two goal facts that share a sub-path: from a, op x gives b; from b, op y gives c and
    /// op z gives d; the goal is {c, d}.
    pub fn fork_task() -> GroundTask {
        let mut t = chain_task();
        let op = |pre: u32, add: u32| Operator {
            action: ActionId(add),
            args: vec![],
            pre: vec![FactId(pre)],
            neg_pre: vec![],
            add: vec![FactId(add)],
            del: vec![],
            cond: vec![],
            cost: 1,
        };
        t.ops = vec![op(0, 1), op(1, 2), op(1, 3)];
        t.goal = Goal {
            alternatives: vec![GoalConj {
                pos: vec![FactId(2), FactId(3)],
                neg: vec![],
            }],
        };
        t
    }
}
