//! Monte Carlo tree search that descends from the root (`mcts-descent`): the trajectory
//! tree and its Beta distributions are [`Mcts`]'s (eq. 5.3 with the sibling and cousin
//! priors of §5.2), but the state to extend is found the way game-tree MCTS finds its
//! leaf, not by one argmax over every state. From the top of the tree the search steps,
//! at each state, to the arm with the highest Bayes-UCT2 score μ + sqrt(2 ln N · σ²),
//! N being the attempts made in that state's subtree: one arm per reached child (its
//! distribution) and one for sampling from the state itself, worth the chance that an
//! attempt from it reaches a state times the prior a new child would get there. The
//! descent stops at the first state whose own arm wins.
//!
//! Why it helps: a reached child is worth its prior, while one more sample from its
//! parent is worth the same prior only when the sample succeeds, so the descent follows
//! the newest reached states down as a depth-first search would, and backs off from a
//! state once its failures have pulled its expectation below its parent's sampling arm.
//! The flat argmax compares states of every depth on one scale, where a deep state's
//! value is not higher than a shallow one's until some sample has reached the end.
//!
//! The descent scores each state with the prior of its last refresh (an attempt refreshes
//! the states from the one it reached up to the root), so a step down costs O(branching)
//! and not a walk up the tree per child.
//!
//! The descent starts at the roots of the tree and may pass through states that are not
//! offered (a state of another action); only an offered state has its own arm. A caller
//! that can tell at once which option holds a state ([`Policy::choose_state_indexed`], as
//! a primitive action does) gets its choice in O(depth · branching) plus O(1) per option
//! added since its last choice, which is checked to be known to the tree. Otherwise, or
//! when the descent ends in a part of the tree where nothing is offered, every option is
//! read once: offered states the tree does not know become roots. A descent that ends
//! where nothing is offered takes the last offered state it passed, and one that passed
//! none falls back to the flat Bayes-UCT2 argmax of [`Mcts`] over the options.

use super::{Attempt, Mcts, OptionKey, Policy};
use crate::action::ActionId;
use crate::graph::StateId;
use ctask_index::rng::SeededRng;
use rustc_hash::FxHashMap;

#[derive(Clone, Debug, Default)]
pub struct MctsDescent {
    tree: Mcts,
    /// Per node: the choice that last offered it, and its position among the options.
    marks: Vec<(u32, usize)>,
    round: u32,
    /// Per action: how many options its last choice offered.
    offered_before: FxHashMap<ActionId, usize>,
}

impl MctsDescent {
    /// The tree the policy keeps.
    pub fn tree(&self) -> &Mcts {
        &self.tree
    }

    /// From the roots down, the offered state whose own arm wins (see the module docs).
    /// A descent that reaches a state with no arm at all takes the last offered state it
    /// passed, and `None` when it passed none.
    fn descend(&self, offered: &dyn Fn(usize) -> Option<usize>) -> Option<usize> {
        let log_total = (self.tree.total_attempts().max(1) as f64).ln();
        let mut best: Option<(usize, f64)> = None;
        for &r in self.tree.roots() {
            let s = score(self.tree.stored_distribution(r), log_total);
            if best.is_none_or(|(_, b)| s > b) {
                best = Some((r, s));
            }
        }
        let mut at = best?.0;
        let mut passed = None;
        loop {
            let log_n = (self.tree.subtree_attempts(at).max(1) as f64).ln();
            let own = offered(at);
            passed = own.or(passed);
            let mut pick: (Option<usize>, f64) = match own {
                Some(_) => (None, score(self.tree.sample_distribution(at), log_n)),
                None => (None, f64::NEG_INFINITY),
            };
            for &c in self.tree.children(at) {
                let s = score(self.tree.stored_distribution(c), log_n);
                if s > pick.1 {
                    pick = (Some(c), s);
                }
            }
            match (pick.0, own) {
                (Some(c), _) => at = c,
                (None, Some(i)) => return Some(i),
                (None, None) => return passed,
            }
        }
    }

    fn offered(&self, n: usize) -> Option<usize> {
        match self.marks.get(n) {
            Some(&(round, i)) if round == self.round => Some(i),
            _ => None,
        }
    }
}

/// Bayes-UCT2's score of an arm with mean and variance `(mean, var)` after `n` visits.
fn score((mean, var): (f64, f64), log_n: f64) -> f64 {
    mean + (2.0 * log_n * var).sqrt()
}

impl Policy for MctsDescent {
    fn name(&self) -> &'static str {
        "mcts-descent"
    }

    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
        self.tree.others().choose(options, rng)
    }

    fn choose_state(
        &mut self,
        options: &[OptionKey],
        states: &[StateId],
        rng: &mut SeededRng,
    ) -> usize {
        self.round = self.round.wrapping_add(1);
        if self.round == 0 {
            self.marks.clear();
            self.round = 1;
        }
        let nodes: Vec<usize> = states.iter().map(|s| self.tree.node(*s)).collect();
        self.marks.resize(self.tree.len(), (0, 0));
        for (i, &n) in nodes.iter().enumerate() {
            // The first option of a state is the one chosen for it.
            if self.offered(n).is_none() {
                self.marks[n] = (self.round, i);
            }
        }
        if let Some(i) = self.descend(&|n| self.offered(n)) {
            return i;
        }
        // Nothing offered on the way down: the flat argmax over the options.
        self.tree.choose_state(options, states, rng)
    }

    fn choose_state_indexed(
        &mut self,
        options: &[OptionKey],
        states: &[StateId],
        option_of: &dyn Fn(StateId) -> Option<usize>,
        rng: &mut SeededRng,
    ) -> usize {
        let action = options.first().map_or(ActionId(u32::MAX), |k| k.action);
        let before = self.offered_before.insert(action, states.len());
        // The options added since the last choice are the last ones; each must be a state
        // the tree knows, or the descent could never reach it.
        let known = before.is_some_and(|b| {
            b <= states.len() && states[b..].iter().all(|s| self.tree.lookup(*s).is_some())
        });
        if known && let Some(i) = self.descend(&|n| option_of(self.tree.state(n))) {
            return i;
        }
        self.choose_state(options, states, rng)
    }

    fn feedback(&mut self, key: OptionKey, attempt: Attempt) {
        self.tree.feedback(key, attempt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::testing::{attempt, key, s};

    /// The options of action 0 for the states `open`.
    fn keys(open: &[u32]) -> Vec<OptionKey> {
        open.iter().map(|&i| key(s(i))).collect()
    }

    fn pick(p: &mut MctsDescent, open: &[u32]) -> u32 {
        let states: Vec<StateId> = open.iter().map(|&i| s(i)).collect();
        let keys = keys(open);
        open[p.choose_state(&keys, &states, &mut SeededRng::new(1))]
    }

    /// A chain 0 → 1 → 2 reached without a failure: the descent follows it to its end.
    #[test]
    fn follows_the_newest_reached_state_down() {
        let mut p = MctsDescent::default();
        assert_eq!(pick(&mut p, &[0]), 0);
        attempt(&mut p, 0, None);
        attempt(&mut p, 0, Some(1));
        attempt(&mut p, 1, Some(2));
        assert_eq!(pick(&mut p, &[0, 1, 2]), 2);
        // Offered in another order, the same state is chosen.
        assert_eq!(pick(&mut p, &[2, 1, 0]), 2);
    }

    /// A leaf whose attempts keep failing is given up for its parent's own sampling, and a
    /// parent whose children all fail for the root's.
    #[test]
    fn backs_off_from_failing_states() {
        let mut p = MctsDescent::default();
        attempt(&mut p, 0, Some(1));
        attempt(&mut p, 1, Some(2));
        let mut chosen = Vec::new();
        for _ in 0..200 {
            let at = pick(&mut p, &[0, 1, 2]);
            chosen.push(at);
            attempt(&mut p, at, None);
        }
        assert_eq!(chosen[0], 2);
        assert!(chosen.contains(&1), "{chosen:?}");
        assert!(chosen.contains(&0), "{chosen:?}");
        // Failing everywhere, the search still spreads over the tree rather than stays.
        let leaf = chosen.iter().filter(|&&c| c == 2).count();
        assert!(leaf < 150, "{leaf} of 200 attempts at the failing leaf");
    }

    /// A child that is not offered is not descended into: its parent is chosen instead.
    #[test]
    fn only_offered_states_are_chosen() {
        let mut p = MctsDescent::default();
        attempt(&mut p, 0, Some(1));
        attempt(&mut p, 1, Some(2));
        assert_eq!(pick(&mut p, &[0, 1]), 1);
        assert_eq!(pick(&mut p, &[2, 0]), 2);
        // A state the policy never heard of is a top of its own.
        assert_eq!(pick(&mut p, &[7]), 7);
    }

    /// A caller that says which option holds a state gets the choices of one that does
    /// not, and is asked about no more states than the descent passes.
    #[test]
    fn the_indexed_choice_agrees_and_reads_only_the_path() {
        let (mut full, mut indexed) = (MctsDescent::default(), MctsDescent::default());
        let mut open: Vec<u32> = vec![0];
        let mut depth: Vec<usize> = vec![0; 400];
        let mut next = 1;
        let mut rng = SeededRng::new(9);
        for round in 0..300u32 {
            let states: Vec<StateId> = open.iter().map(|&i| s(i)).collect();
            let keys = keys(&open);
            let asked = std::cell::Cell::new(0usize);
            let option_of = |x: StateId| {
                asked.set(asked.get() + 1);
                states.iter().position(|y| *y == x)
            };
            let a = full.choose_state(&keys, &states, &mut rng);
            let b = indexed.choose_state_indexed(&keys, &states, &option_of, &mut rng);
            assert_eq!(a, b, "round {round}");
            // The descent asks about each state on its path once: at most the depth.
            let deepest = open.iter().map(|&i| depth[i as usize]).max().unwrap_or(0);
            if round > 0 {
                assert!(
                    asked.get() <= deepest + 1,
                    "round {round}: asked {}",
                    asked.get()
                );
            }
            // Every third attempt reaches a new state, which is offered from then on.
            let reached = (round % 3 == 0).then(|| {
                next += 1;
                open.push(next);
                depth[next as usize] = depth[open[a] as usize] + 1;
                next
            });
            attempt(&mut full, open[a], reached);
            attempt(&mut indexed, open[a], reached);
        }
    }
}
