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
//! Only the states offered are arms: a child that is not an option of this choice is
//! not descended into, and a state whose parent is not offered starts a descent of its
//! own at the top. Choosing costs O(options) to mark the offered states plus
//! O(depth · branching) for the descent.

use super::{Attempt, Mcts, OptionKey, Policy};
use crate::graph::StateId;
use ctask_index::rng::SeededRng;

#[derive(Clone, Debug, Default)]
pub struct MctsDescent {
    tree: Mcts,
    /// Per node: the choice that last offered it, and its position among the options.
    marks: Vec<(u32, usize)>,
    round: u32,
}

impl MctsDescent {
    /// The tree the policy keeps.
    pub fn tree(&self) -> &Mcts {
        &self.tree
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

    fn choose_state(&mut self, _: &[OptionKey], states: &[StateId], _: &mut SeededRng) -> usize {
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
        // The tops: offered states whose parent is not offered.
        let log_total = (self.tree.total_attempts().max(1) as f64).ln();
        let mut best: Option<(usize, f64)> = None;
        for &n in &nodes {
            let top = self
                .tree
                .parent(n)
                .is_none_or(|p| self.offered(p).is_none());
            if top && self.offered(n).is_some() {
                let s = score(self.tree.node_distribution(n), log_total);
                if best.is_none_or(|(_, b)| s > b) {
                    best = Some((n, s));
                }
            }
        }
        let Some((mut at, _)) = best else {
            return 0;
        };
        loop {
            let log_n = (self.tree.subtree_attempts(at).max(1) as f64).ln();
            let mut pick = (None, score(self.tree.sample_distribution(at), log_n));
            for &c in self.tree.children(at) {
                if self.offered(c).is_some() {
                    let s = score(self.tree.node_distribution(c), log_n);
                    if s > pick.1 {
                        pick = (Some(c), s);
                    }
                }
            }
            match pick.0 {
                Some(c) => at = c,
                None => return self.offered(at).unwrap_or(0),
            }
        }
    }

    fn feedback(&mut self, key: OptionKey, attempt: Attempt) {
        self.tree.feedback(key, attempt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::ActionId;

    fn s(i: u32) -> StateId {
        StateId::new(i as usize)
    }

    fn attempt(p: &mut MctsDescent, from: u32, reached: Option<u32>) {
        let key = OptionKey {
            action: ActionId(0),
            item: u64::from(from),
        };
        p.feedback(
            key,
            Attempt {
                from: s(from),
                reached: reached.map(s),
            },
        );
    }

    fn pick(p: &mut MctsDescent, open: &[u32]) -> u32 {
        let states: Vec<StateId> = open.iter().map(|&i| s(i)).collect();
        let keys: Vec<OptionKey> = open
            .iter()
            .map(|&i| OptionKey {
                action: ActionId(0),
                item: u64::from(i),
            })
            .collect();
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
}
