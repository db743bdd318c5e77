//! Monte Carlo tree search over the trajectory tree (thesis §5.1–5.2). Every state the
//! search extends carries a Beta distribution over the likelihood that sampling from it
//! leads to the end; the state chosen is the one maximizing Bayes-UCT2 (eq. 5.2),
//! μ + sqrt(2 ln N · σ²), with N the attempts made so far.
//!
//! A state with n attempts, whose reached children have the expectations E(c) (a failed
//! attempt counts as a child with expectation 0), has (eq. 5.3)
//! Beta(a + ΣE(c), (1 − a) + n − ΣE(c)), where a is its prior mean: the prior's
//! parameters sum to 1, as Jeffreys' Beta(½, ½) does. The prior comes from the state's
//! relatives at its own depth (§5.2): its siblings (the other states reached from its
//! parent), else its cousins (those reached from its grandparent), and so on; level k of
//! them has the mean (μ(k + 1) + Σ e(r)) / (1 + m) over its m members r, and the levels
//! stop, with Jeffreys' ½ in place of μ(k + 1), at the first level that the next one does
//! not widen, or at the root. Only reached states are relatives: a failed sample cannot
//! be sampled from, so its expectation says nothing about states that can.
//!
//! As the thesis writes it the prior is circular: a state's prior uses its siblings'
//! expectations, whose priors use its own. The cycle is broken by what a relative
//! contributes: its evidence under Jeffreys' prior, e(r) = (½ + ΣE(c)) / (1 + n), not its
//! full expectation. That depends only on states deeper than r, so the definition is a
//! recursion from the leaves upward with no cycle, and a state never counts itself.
//!
//! Updates are incremental. Each state stores its expectation, its evidence and, per depth
//! below it, the number and evidence sum of its descendants there (the relatives' sums).
//! An attempt refreshes the state it was made from, or the state it reached, and each of
//! their ancestors; each refresh moves the descendant sums of the ancestors above it, so
//! one attempt costs O(depth²) and never depends on the size of the tree. A state off
//! that path keeps the expectation of its last refresh; its prior is read afresh (O(depth))
//! whenever it is scored. A state no attempt has been reported for (a start state, or one
//! reached by an action that does not report) counts as a root of its own. Options that
//! are not states (which child of a sequence to step)
//! are chosen as `normalized` chooses them. Ties go to the first option, so the policy draws
//! no random numbers among states.

use super::{Attempt, Normalized, OptionKey, Policy};
use crate::graph::StateId;
use ctask_index::rng::SeededRng;

/// The entry of [`Mcts::index`] for a state without a node.
const NONE: u32 = u32::MAX;

/// Jeffreys' prior mean, and the evidence of a state not tried yet.
const JEFFREYS: f64 = 0.5;

#[derive(Clone, Debug)]
struct Node {
    parent: Option<usize>,
    attempts: u32,
    /// The sum of the stored expectations of the reached children.
    children_sum: f64,
    /// The expectation with the prior, and the prior, as of the last refresh.
    expectation: f64,
    prior: f64,
    /// The expectation under Jeffreys' prior: what the state contributes to its
    /// relatives' priors.
    evidence: f64,
    /// Entry j: the number and evidence sum of the descendants j + 1 levels below.
    below: Vec<(u32, f64)>,
    /// The reached children, in the order they were reached.
    children: Vec<usize>,
    /// The attempts made from this state or a state below it.
    subtree_attempts: u64,
    /// The attempts from this state that reached a state.
    reached: u32,
    state: StateId,
}

#[derive(Clone, Debug, Default)]
pub struct Mcts {
    nodes: Vec<Node>,
    /// The node of each state, by state index (`NONE` where the state has none): state
    /// ids are dense, and a choice looks up every state it is offered.
    index: Vec<u32>,
    /// The nodes without a parent, in the order they came.
    roots: Vec<usize>,
    attempts: u64,
    /// Nodes visited by updates, so tests can bound their cost.
    visited: u64,
    others: Normalized,
}

impl Mcts {
    /// The prior mean of a state the policy knows.
    pub fn prior(&self, state: StateId) -> Option<f64> {
        self.lookup(state).map(|n| self.prior_of(n))
    }

    /// The mean and variance of a state's distribution (Jeffreys' for one not seen).
    pub fn distribution(&self, state: StateId) -> (f64, f64) {
        match self.lookup(state) {
            Some(n) => self.node_distribution(n),
            None => beta(JEFFREYS, 0.0, 0),
        }
    }

    /// The distribution of node `n` (see [`Mcts::distribution`]).
    pub(super) fn node_distribution(&self, n: usize) -> (f64, f64) {
        let node = &self.nodes[n];
        beta(self.prior_of(n), node.children_sum, node.attempts)
    }

    /// [`Mcts::node_distribution`] with the prior of node `n`'s last refresh: O(1), where
    /// reading the prior afresh walks up the tree.
    pub(super) fn stored_distribution(&self, n: usize) -> (f64, f64) {
        let node = &self.nodes[n];
        beta(node.prior, node.children_sum, node.attempts)
    }

    /// The mean and variance of what one more attempt from node `n` is worth: the chance
    /// that it reaches a state (Beta over the attempts that did, from Jeffreys' prior)
    /// times the prior mean a new child would get from the children there are.
    pub(super) fn sample_distribution(&self, n: usize) -> (f64, f64) {
        let node = &self.nodes[n];
        let reached = f64::from(node.reached);
        let tried = f64::from(node.attempts);
        let (alpha, beta) = (JEFFREYS + reached, JEFFREYS + (tried - reached).max(0.0));
        let total = alpha + beta;
        let (m, sum) = node.below.first().copied().unwrap_or((0, 0.0));
        let child_prior = (JEFFREYS + sum) / (1.0 + f64::from(m));
        let mean = alpha / total;
        let var = alpha * beta / (total * total * (total + 1.0));
        (mean * child_prior, var * child_prior * child_prior)
    }

    pub(super) fn state(&self, n: usize) -> StateId {
        self.nodes[n].state
    }

    pub(super) fn roots(&self) -> &[usize] {
        &self.roots
    }

    pub(super) fn children(&self, n: usize) -> &[usize] {
        &self.nodes[n].children
    }

    pub(super) fn subtree_attempts(&self, n: usize) -> u64 {
        self.nodes[n].subtree_attempts
    }

    pub(super) fn total_attempts(&self) -> u64 {
        self.attempts
    }

    pub(super) fn len(&self) -> usize {
        self.nodes.len()
    }

    pub(super) fn others(&mut self) -> &mut Normalized {
        &mut self.others
    }

    /// Nodes visited by the updates so far.
    pub fn visited(&self) -> u64 {
        self.visited
    }

    pub(super) fn lookup(&self, state: StateId) -> Option<usize> {
        match self.index.get(state.index()) {
            Some(&n) if n != NONE => Some(n as usize),
            _ => None,
        }
    }

    pub(super) fn node(&mut self, state: StateId) -> usize {
        if let Some(n) = self.lookup(state) {
            return n;
        }
        self.push(state, None)
    }

    fn push(&mut self, state: StateId, parent: Option<usize>) -> usize {
        let n = self.nodes.len();
        self.nodes.push(Node {
            parent,
            attempts: 0,
            children_sum: 0.0,
            expectation: 0.0,
            prior: JEFFREYS,
            evidence: JEFFREYS,
            below: Vec::new(),
            children: Vec::new(),
            subtree_attempts: 0,
            reached: 0,
            state,
        });
        if parent.is_none() {
            self.roots.push(n);
        }
        let i = state.index();
        if self.index.len() <= i {
            self.index.resize(i + 1, NONE);
        }
        self.index[i] = n as u32;
        n
    }

    /// Adds `delta` members and `sum` evidence to the descendant sums of every ancestor of
    /// `n`, at `n`'s depth.
    fn add_to_ancestors(&mut self, n: usize, members: u32, sum: f64) {
        let mut at = self.nodes[n].parent;
        let mut j = 0;
        while let Some(a) = at {
            self.visited += 1;
            let below = &mut self.nodes[a].below;
            if below.len() <= j {
                below.resize(j + 1, (0, 0.0));
            }
            below[j].0 += members;
            below[j].1 += sum;
            at = self.nodes[a].parent;
            j += 1;
        }
    }

    /// The prior mean of node `n` (see the module docs), from its relatives' sums, in one
    /// walk up without allocating: the levels' recursion μ(k) = (μ(k + 1) + s(k)) / (1 + m(k))
    /// unrolls to Σ s(k) / P(k) + ½ / P(top), with P(k) the product of (1 + m(j)) for j ≤ k.
    fn prior_of(&self, n: usize) -> f64 {
        let own = self.nodes[n].evidence;
        // Level k of the relatives: the descendants of the k-th ancestor at n's depth,
        // without n itself.
        let level = |a: usize, k: usize| {
            let (m, sum) = self.nodes[a].below.get(k - 1).copied().unwrap_or((1, own));
            (m.saturating_sub(1), sum - own)
        };
        let (mut product, mut total) = (1.0, 0.0);
        let mut at = self.nodes[n].parent;
        let mut k = 1;
        while let Some(a) = at {
            let (m, sum) = level(a, k);
            product *= 1.0 + f64::from(m);
            total += sum / product;
            at = self.nodes[a].parent;
            // The next level stops the recursion when it does not widen this one.
            if at.is_none_or(|next| level(next, k + 1).0 == m) {
                break;
            }
            k += 1;
        }
        total + JEFFREYS / product
    }

    /// Recomputes the expectation and evidence of `n` and of each of its ancestors.
    fn refresh_from(&mut self, mut n: usize) {
        loop {
            self.visited += 1;
            let node = &self.nodes[n];
            let (attempts, sum) = (f64::from(node.attempts), node.children_sum);
            let evidence = (JEFFREYS + sum) / (1.0 + attempts);
            let delta = evidence - node.evidence;
            self.nodes[n].evidence = evidence;
            self.add_to_ancestors(n, 0, delta);
            let prior = self.prior_of(n);
            self.nodes[n].prior = prior;
            let expectation = (prior + sum) / (1.0 + attempts);
            let change = expectation - self.nodes[n].expectation;
            self.nodes[n].expectation = expectation;
            match self.nodes[n].parent {
                Some(p) => {
                    self.nodes[p].children_sum += change;
                    n = p;
                }
                None => break,
            }
        }
    }
}

/// The mean and variance of Beta(a + s, (1 − a) + n − s).
fn beta(prior: f64, s: f64, n: u32) -> (f64, f64) {
    let total = 1.0 + f64::from(n);
    let alpha = (prior + s).max(0.0);
    let beta = (total - alpha).max(0.0);
    let mean = alpha / total;
    (mean, alpha * beta / (total * total * (total + 1.0)))
}

impl Policy for Mcts {
    fn name(&self) -> &'static str {
        "mcts"
    }

    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
        self.others.choose(options, rng)
    }

    fn choose_state(&mut self, _: &[OptionKey], states: &[StateId], _: &mut SeededRng) -> usize {
        let log_n = (self.attempts.max(1) as f64).ln();
        let mut best = (0, f64::NEG_INFINITY);
        for (i, s) in states.iter().enumerate() {
            let (mean, var) = self.distribution(*s);
            let score = mean + (2.0 * log_n * var).sqrt();
            if score > best.1 {
                best = (i, score);
            }
        }
        best.0
    }

    fn feedback(&mut self, _: OptionKey, attempt: Attempt) {
        self.attempts += 1;
        let from = self.node(attempt.from);
        self.nodes[from].attempts += 1;
        let mut at = Some(from);
        while let Some(a) = at {
            self.nodes[a].subtree_attempts += 1;
            at = self.nodes[a].parent;
        }
        self.nodes[from].reached += u32::from(attempt.success());
        let start = match attempt.reached {
            Some(to) if self.lookup(to).is_none() => {
                let c = self.push(to, Some(from));
                self.nodes[from].children.push(c);
                self.add_to_ancestors(c, 1, JEFFREYS);
                c
            }
            _ => from,
        };
        self.refresh_from(start);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::testing::{attempt, key, s};

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    /// Two subtrees under the root: sampling under 1 succeeds, under 2 it fails. The policy
    /// then extends subtree 1, and a state just reached there scores above state 2.
    #[test]
    fn prefers_the_subtree_whose_samples_succeed() {
        let mut p = Mcts::default();
        attempt(&mut p, 0, Some(1));
        attempt(&mut p, 0, Some(2));
        attempt(&mut p, 1, Some(3));
        attempt(&mut p, 1, Some(4));
        for _ in 0..4 {
            attempt(&mut p, 2, None);
        }
        let open = [s(2), s(1)];
        let keys: Vec<OptionKey> = open.iter().map(|x| key(*x)).collect();
        let mut rng = SeededRng::new(1);
        assert_eq!(open[p.choose_state(&keys, &open, &mut rng)], s(1));
        assert!(p.distribution(s(1)).0 > p.distribution(s(2)).0);
        let open = [s(2), s(3)];
        assert_eq!(open[p.choose_state(&keys, &open, &mut rng)], s(3));
    }

    /// A lone child has Jeffreys' prior; a second child's prior comes from its sibling's
    /// evidence; a child without siblings takes its cousins'.
    #[test]
    fn the_prior_falls_back_from_siblings_to_cousins_to_jeffreys() {
        let mut p = Mcts::default();
        attempt(&mut p, 0, Some(1));
        assert_eq!(p.prior(s(1)), Some(JEFFREYS));
        assert_eq!(p.prior(s(0)), Some(JEFFREYS));
        attempt(&mut p, 0, Some(2));
        for _ in 0..3 {
            attempt(&mut p, 1, None);
        }
        // State 1's evidence is ½ / 4; state 2 averages it with Jeffreys' ½.
        let sibling = (0.5 + 0.125) / 2.0;
        assert!(close(p.prior(s(2)).unwrap_or(0.0), sibling));
        // 3 under 1 and 4 under 2 are cousins; 4 fails once, so 3 has no sibling and its
        // prior is its cousin's evidence averaged with Jeffreys'.
        attempt(&mut p, 1, Some(3));
        attempt(&mut p, 2, Some(4));
        attempt(&mut p, 4, None);
        let cousin = (0.5 + 0.25) / 2.0;
        assert!(close(p.prior(s(3)).unwrap_or(0.0), cousin));
        // A sibling of 3 comes first: 5 beside 3 has one sibling (3) and one cousin (4).
        attempt(&mut p, 1, Some(5));
        let (e3, e4) = (0.5, 0.25);
        let level2 = (0.5 + e3 + e4) / 3.0;
        let level1 = (level2 + e3) / 2.0;
        assert!(close(p.prior(s(5)).unwrap_or(0.0), level1));
    }

    /// The nodes an attempt visits depend on the depth of the tree, not its size.
    #[test]
    fn an_update_costs_the_same_in_a_small_and_a_large_tree() {
        let cost = |width: u32| {
            let mut p = Mcts::default();
            // A chain 0 → 1 → 2 → 3 and `width` more children of the root.
            for i in 0..3 {
                attempt(&mut p, i, Some(i + 1));
            }
            for i in 0..width {
                attempt(&mut p, 0, Some(100 + i));
                attempt(&mut p, 100 + i, None);
            }
            let before = p.visited();
            attempt(&mut p, 3, Some(4));
            attempt(&mut p, 4, None);
            p.visited() - before
        };
        assert_eq!(cost(2), cost(2000));
    }

    /// Choices among options that are not states follow `normalized`, draw for draw.
    #[test]
    fn other_options_are_chosen_as_normalized_chooses_them() {
        let keys: Vec<OptionKey> = (0..3).map(|i| key(s(i))).collect();
        let (mut a, mut b) = (Mcts::default(), Normalized::default());
        let (mut ra, mut rb) = (SeededRng::new(3), SeededRng::new(3));
        for _ in 0..30 {
            assert_eq!(a.choose(&keys, &mut ra), b.choose(&keys, &mut rb));
        }
    }
}
