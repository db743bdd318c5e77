//! The backtracking policy (thesis §2.2 item 2): extend the newest state until an attempt
//! fails, then back off one step further each time. After `k` failures in a row it
//! extends the `k`-th ancestor of the newest state (the root when the path is shorter); a
//! success makes the reached state the newest and starts counting again.
//!
//! The tree comes from the attempts reported through [`Policy::feedback`]. When the state
//! to extend is not among the options (another action holds it, or it was given up), the
//! nearest of its ancestors that is an option is extended, else the newest option. Options
//! that are not states (which child of a sequence to step) are chosen as `normalized`
//! chooses them. Backtracking draws no random numbers among states.

use super::{Attempt, Normalized, OptionKey, Policy};
use crate::graph::StateId;
use ctask_index::rng::SeededRng;
use rustc_hash::FxHashMap;

#[derive(Clone, Debug, Default)]
pub struct Backtracking {
    /// The state each reached state was reached from.
    parent: FxHashMap<StateId, StateId>,
    /// The state reached last.
    newest: Option<StateId>,
    /// Failed attempts since the last success.
    failures: u32,
    others: Normalized,
}

impl Backtracking {
    /// The state the policy wants to extend next, if it has seen one.
    pub fn target(&self) -> Option<StateId> {
        let mut at = self.newest?;
        for _ in 0..self.failures {
            match self.parent.get(&at) {
                Some(p) => at = *p,
                None => break,
            }
        }
        Some(at)
    }
}

impl Policy for Backtracking {
    fn name(&self) -> &'static str {
        "backtracking"
    }

    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
        self.others.choose(options, rng)
    }

    fn choose_state(&mut self, _: &[OptionKey], states: &[StateId], _: &mut SeededRng) -> usize {
        let mut at = self.target();
        while let Some(s) = at {
            if let Some(i) = states.iter().position(|o| *o == s) {
                return i;
            }
            at = self.parent.get(&s).copied();
        }
        // The newest option: states are numbered in the order they were added.
        (0..states.len()).max_by_key(|&i| states[i]).unwrap_or(0)
    }

    fn feedback(&mut self, _: OptionKey, attempt: Attempt) {
        match attempt.reached {
            Some(to) => {
                self.parent.insert(to, attempt.from);
                self.newest = Some(to);
                self.failures = 0;
            }
            None => {
                // The first attempt of a search may fail from a start state never reached.
                self.newest.get_or_insert(attempt.from);
                self.failures = self.failures.saturating_add(1);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::testing::{attempt, key, s};

    fn pick(p: &mut Backtracking, open: &[StateId]) -> StateId {
        let keys: Vec<OptionKey> = open.iter().map(|s| key(*s)).collect();
        open[p.choose_state(&keys, open, &mut SeededRng::new(0))]
    }

    /// A chain 0 → 1 → 2 → 3: the newest state is extended; each further failure backs off
    /// one more step, down to the root, and a success starts again from the state reached.
    #[test]
    fn extends_the_newest_and_backs_off_one_step_further_per_failure() {
        let mut p = Backtracking::default();
        let open: Vec<StateId> = (0..4).map(s).collect();
        for i in 0..3 {
            attempt(&mut p, i, Some(i + 1));
        }
        assert_eq!(pick(&mut p, &open), s(3));
        let mut backed = Vec::new();
        for _ in 0..5 {
            let from = pick(&mut p, &open);
            attempt(&mut p, from.index() as u32, None);
            backed.push(pick(&mut p, &open));
        }
        assert_eq!(backed, [s(2), s(1), s(0), s(0), s(0)]);
        let mut open = open;
        open.push(s(4));
        attempt(&mut p, 0, Some(4));
        assert_eq!(pick(&mut p, &open), s(4));
    }

    /// A state that is not an option gives way to its nearest ancestor that is one.
    #[test]
    fn a_closed_target_gives_way_to_its_nearest_open_ancestor() {
        let mut p = Backtracking::default();
        for i in 0..3 {
            attempt(&mut p, i, Some(i + 1));
        }
        assert_eq!(pick(&mut p, &[s(0), s(1)]), s(1));
        assert_eq!(pick(&mut p, &[s(7), s(5)]), s(7));
    }
}
