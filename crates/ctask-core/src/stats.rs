//! Counters of one search, per action and in total.

use crate::action::ActionId;
use crate::policy::Tag;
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
    /// Why each action's attempts failed, in words, with how often (see [`Reasons`]).
    pub reasons: FxHashMap<ActionId, Reasons>,
    /// The reason a solver gave for the attempt being recorded next.
    pending: Option<String>,
    /// What a solver blamed the attempt being recorded next on.
    pending_blame: Option<Tag>,
}

/// The distinct reasons of one action's failures, each with its count, in the order they
/// first came; past [`Reasons::MAX`] distinct ones the rest count as `other`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Reasons {
    pub counts: Vec<(String, u64)>,
    pub other: u64,
    /// The index in `counts` of the last failure's reason (`None`: it was `other`).
    pub last: Option<usize>,
}

impl Reasons {
    pub const MAX: usize = 8;

    fn add(&mut self, reason: String) {
        if let Some(i) = self.counts.iter().position(|(r, _)| *r == reason) {
            self.counts[i].1 += 1;
            self.last = Some(i);
        } else if self.counts.len() < Self::MAX {
            self.counts.push((reason, 1));
            self.last = Some(self.counts.len() - 1);
        } else {
            self.other += 1;
            self.last = None;
        }
    }

    /// The reasons, most frequent first (ties in the order they came).
    pub fn by_count(&self) -> Vec<(&str, u64)> {
        let mut v: Vec<(&str, u64)> = self.counts.iter().map(|(r, n)| (r.as_str(), *n)).collect();
        v.sort_by_key(|(_, n)| std::cmp::Reverse(*n));
        v
    }
}

impl Stats {
    /// Records one attempt of an edge by `action` and whether it succeeded. A failure takes
    /// the reason its solver gave ([`Stats::failure`]), if any.
    /// Gives what the solver blamed a failure on ([`Stats::blame`]), for the action to
    /// pass on to the policy ([`crate::policy::Attempt::blame`]).
    pub fn attempt(&mut self, action: ActionId, success: bool) -> Option<Tag> {
        let s = self.per_action.entry(action).or_default();
        s.attempts += 1;
        s.successes += u64::from(success);
        let reason = self.pending.take();
        if !success && let Some(r) = reason {
            self.reasons.entry(action).or_default().add(r);
        }
        let blame = self.pending_blame.take();
        if success { None } else { blame }
    }

    /// Says what the attempt about to be recorded failed on (the thing that was in the
    /// way), as the domain names it.
    pub fn blame(&mut self, tag: Tag) {
        self.pending_blame = Some(tag);
    }

    /// Says why the attempt about to be recorded failed, in words a user reads ("IK found
    /// no solution"): solvers call it, and the action that records the attempt files it.
    pub fn failure(&mut self, reason: impl Into<String>) {
        self.pending = Some(reason.into());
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

    /// The action that blocked the search: of those that never succeeded, the one with
    /// the most attempts (a sampler that failed often but also succeeded did not block
    /// anything); when every action succeeded sometimes, [`Stats::most_failing`].
    pub fn blocking(&self) -> Option<(ActionId, ActionStats)> {
        self.per_action
            .iter()
            .filter(|(_, s)| s.attempts > 0 && s.successes == 0)
            .map(|(a, s)| (*a, *s))
            .max_by_key(|(a, s)| (s.attempts, std::cmp::Reverse(*a)))
            .or_else(|| self.most_failing())
    }
}
