//! Landmark counting, LAMA's landmark heuristic: the cost of the landmarks a path has not
//! accepted yet, plus that of the accepted ones it needs again.
//!
//! A landmark is accepted in a state when it holds there and the state's predecessor on the
//! path had accepted every landmark ordered before it; an accepted landmark is needed again
//! when it is false now and is a goal or ordered before a landmark not yet accepted.
//! Acceptance depends on the path, so the heuristic keeps the accepted set of every state
//! the search registers, and a state reached again by another path keeps only the
//! landmarks both paths accepted. Evaluated without a path, a state counts as a start: the
//! landmarks true in it are the accepted ones.

use super::landmarks::{LandmarkGraph, find_landmarks};
use super::relaxed::Relaxed;
use super::{CostModel, Heuristic};
use crate::search::open::OutOfMemory;
use crate::task::{Goal, GroundTask, OpId};

#[derive(Debug)]
pub struct LandmarkCount {
    relaxed: Relaxed,
    fact_pred: Vec<u32>,
    graph: LandmarkGraph,
    /// The start state and goal the landmarks were found for.
    built_for: Option<(Vec<u64>, Goal)>,
    /// Words of one accepted set.
    words: usize,
    /// The accepted set of every registered state, `words` words each, by state id.
    accepted: Vec<u64>,
    scratch: Vec<u64>,
}

impl LandmarkCount {
    /// Grows the accepted sets to `len` words (zeros), failing instead of aborting when
    /// they cannot grow.
    fn grow_to(&mut self, len: usize) -> Result<(), OutOfMemory> {
        if self.accepted.len() < len {
            self.accepted
                .try_reserve(len - self.accepted.len())
                .map_err(|_| OutOfMemory)?;
            self.accepted.resize(len, 0);
        }
        Ok(())
    }

    /// Landmark counting with landmark costs taken from the cheapest achiever under
    /// `costs` (with [`CostModel::One`], the number of landmarks).
    pub fn new(task: &GroundTask, costs: CostModel) -> Self {
        LandmarkCount {
            relaxed: Relaxed::with_costs(task, costs),
            fact_pred: task.facts.iter().map(|a| a.pred.0).collect(),
            graph: LandmarkGraph::default(),
            built_for: None,
            words: 1,
            accepted: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// The landmarks of the last start state and goal.
    pub fn graph(&self) -> &LandmarkGraph {
        &self.graph
    }

    /// Finds the landmarks for `init` and `goal` unless they are the ones already found.
    fn prepare(&mut self, init: &[u64], goal: &Goal) {
        if self
            .built_for
            .as_ref()
            .is_some_and(|(s, g)| s == init && g == goal)
        {
            return;
        }
        self.graph = find_landmarks(&self.relaxed, &self.fact_pred, init, goal);
        self.built_for = Some((init.to_vec(), goal.clone()));
        self.words = self.graph.len().div_ceil(64).max(1);
        self.accepted.clear();
    }

    /// Writes into `out` the landmarks that hold in `state`.
    fn true_in(&self, state: &[u64], out: &mut Vec<u64>) {
        out.clear();
        out.resize(self.words, 0);
        for l in 0..self.graph.len() {
            if self.graph.holds(l, state) {
                out[l >> 6] |= 1 << (l & 63);
            }
        }
    }

    fn value(&self, acc: &[u64], state: &[u64]) -> u32 {
        let has = |l: usize| acc[l >> 6] >> (l & 63) & 1 == 1;
        let g = &self.graph;
        let mut h = 0u32;
        for l in 0..g.len() {
            let needed = if !has(l) {
                true
            } else {
                !g.holds(l, state) && (g.goal[l] || g.children[l].iter().any(|&c| !has(c as usize)))
            };
            if needed {
                h = h.saturating_add(g.cost[l]);
            }
        }
        h
    }
}

impl Heuristic for LandmarkCount {
    fn name(&self) -> &'static str {
        "lm-count"
    }

    fn evaluate(
        &mut self,
        state: &[u64],
        goal: &Goal,
        _preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        if goal.holds(state) {
            return Some(0);
        }
        if self.built_for.is_none() {
            self.prepare(state, goal);
        }
        let mut acc = std::mem::take(&mut self.scratch);
        self.true_in(state, &mut acc);
        let h = self.value(&acc, state);
        self.scratch = acc;
        Some(h)
    }

    fn admissible(&self) -> bool {
        false
    }

    fn notify_initial(&mut self, id: u32, state: &[u64], goal: &Goal) -> Result<(), OutOfMemory> {
        self.prepare(state, goal);
        let w = self.words;
        let mut acc = std::mem::take(&mut self.scratch);
        self.true_in(state, &mut acc);
        let at = id as usize * w;
        let grown = self.grow_to(at + w);
        if grown.is_ok() {
            self.accepted[at..at + w].copy_from_slice(&acc);
        }
        self.scratch = acc;
        grown
    }

    fn state_bytes(&self) -> usize {
        self.accepted.capacity() * 8
    }

    fn notify_transition(
        &mut self,
        parent: u32,
        _op: OpId,
        child: u32,
        state: &[u64],
    ) -> Result<(), OutOfMemory> {
        let w = self.words;
        let (p, c) = (parent as usize * w, child as usize * w);
        if self.accepted.len() < p + w {
            // The parent was never registered with this heuristic: nothing to carry.
            return Ok(());
        }
        let mut acc = std::mem::take(&mut self.scratch);
        acc.clear();
        acc.extend_from_slice(&self.accepted[p..p + w]);
        {
            let before = &self.accepted[p..p + w];
            let has = |l: usize| before[l >> 6] >> (l & 63) & 1 == 1;
            for l in 0..self.graph.len() {
                if !has(l)
                    && self.graph.holds(l, state)
                    && self.graph.parents[l].iter().all(|&q| has(q as usize))
                {
                    acc[l >> 6] |= 1 << (l & 63);
                }
            }
        }
        if self.accepted.len() <= c {
            if let Err(e) = self.grow_to(c + w) {
                self.scratch = acc;
                return Err(e);
            }
            self.accepted[c..c + w].copy_from_slice(&acc);
        } else {
            for (a, b) in self.accepted[c..c + w].iter_mut().zip(&acc) {
                *a &= *b;
            }
        }
        self.scratch = acc;
        Ok(())
    }

    fn evaluate_at(
        &mut self,
        id: u32,
        state: &[u64],
        goal: &Goal,
        preferred: Option<&mut Vec<OpId>>,
    ) -> Option<u32> {
        let w = self.words;
        let at = id as usize * w;
        if goal.holds(state) {
            return Some(0);
        }
        if self.accepted.len() < at + w {
            return self.evaluate(state, goal, preferred);
        }
        let acc = std::mem::take(&mut self.accepted);
        let h = self.value(&acc[at..at + w], state);
        self.accepted = acc;
        Some(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::fork_task;
    use crate::state::StateBitsMut;
    use crate::task::FactId;

    #[test]
    fn counts_landmarks_not_accepted_along_the_path() {
        // Landmarks of the fork: c, d (goals), b, a (true at the start).
        let t = fork_task();
        let mut h = LandmarkCount::new(&t, CostModel::One);
        h.notify_initial(0, &t.init, &t.goal).unwrap();
        assert_eq!(h.evaluate_at(0, &t.init, &t.goal, None), Some(3));
        let mut b = t.init.clone();
        b.set(FactId(1));
        h.notify_transition(0, OpId(0), 1, &b).unwrap();
        assert_eq!(h.evaluate_at(1, &b, &t.goal, None), Some(2));
        let mut bc = b.clone();
        bc.set(FactId(2));
        h.notify_transition(1, OpId(1), 2, &bc).unwrap();
        assert_eq!(h.evaluate_at(2, &bc, &t.goal, None), Some(1));
    }

    #[test]
    fn a_landmark_reached_before_its_parent_is_not_accepted() {
        let t = fork_task();
        let mut h = LandmarkCount::new(&t, CostModel::One);
        h.notify_initial(0, &t.init, &t.goal).unwrap();
        // c appears together with b: b was not accepted in the predecessor, so c is not
        // accepted yet, but b is.
        let mut bc = t.init.clone();
        bc.set(FactId(1));
        bc.set(FactId(2));
        h.notify_transition(0, OpId(0), 1, &bc).unwrap();
        assert_eq!(h.evaluate_at(1, &bc, &t.goal, None), Some(2));
        // A second path to the same state that accepted nothing keeps the intersection.
        h.notify_transition(0, OpId(1), 1, &t.init).unwrap();
        assert_eq!(h.evaluate_at(1, &bc, &t.goal, None), Some(3));
    }

    #[test]
    fn an_accepted_goal_that_is_false_again_counts() {
        let t = fork_task();
        let mut h = LandmarkCount::new(&t, CostModel::One);
        let mut bcd = t.init.clone();
        for f in [1, 2, 3] {
            bcd.set(FactId(f));
        }
        h.notify_initial(0, &bcd, &t.goal).unwrap();
        let mut bd = bcd.clone();
        crate::state::StateBitsMut::clear(&mut bd, FactId(2));
        h.notify_transition(0, OpId(0), 1, &bd).unwrap();
        assert_eq!(h.evaluate_at(1, &bd, &t.goal, None), Some(1));
        assert_eq!(h.evaluate_at(0, &bcd, &t.goal, None), Some(0));
    }
}
