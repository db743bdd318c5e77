//! Counters of one search, per action and in total.

use crate::action::ActionId;
use rustc_hash::FxHashMap;
use std::time::Duration;

/// Attempts and successes of one action's edges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ActionStats {
    pub attempts: u64,
    pub successes: u64,
}

/// What a search counted. Components add their own time under a name
/// (`"motion"`, `"collision"`, `"symbolic"`).
#[derive(Clone, Debug, Default)]
pub struct Stats {
    pub iterations: u64,
    pub per_action: FxHashMap<ActionId, ActionStats>,
    pub time: FxHashMap<&'static str, Duration>,
    pub counters: FxHashMap<&'static str, u64>,
}

impl Stats {
    /// Records one attempt of an edge by `action` and whether it succeeded.
    pub fn attempt(&mut self, action: ActionId, success: bool) {
        let s = self.per_action.entry(action).or_default();
        s.attempts += 1;
        s.successes += u64::from(success);
    }

    pub fn add_time(&mut self, component: &'static str, d: Duration) {
        *self.time.entry(component).or_default() += d;
    }

    pub fn count(&mut self, counter: &'static str, n: u64) {
        *self.counters.entry(counter).or_default() += n;
    }

    /// The action with the most failed attempts, for "which action kept failing".
    pub fn most_failing(&self) -> Option<(ActionId, ActionStats)> {
        let mut v: Vec<(ActionId, ActionStats)> =
            self.per_action.iter().map(|(a, s)| (*a, *s)).collect();
        v.sort_by_key(|(a, s)| (std::cmp::Reverse(s.attempts - s.successes), *a));
        v.into_iter().find(|(_, s)| s.attempts > s.successes)
    }
}
