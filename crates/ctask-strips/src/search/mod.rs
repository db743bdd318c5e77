//! Search algorithms over a [`GroundTask`]. One file per algorithm; every engine takes a
//! [`Heuristic`] trait object and a [`Budget`], and never names a concrete heuristic.

pub mod eager;
pub mod lazy;
pub mod open;
pub mod registry;
pub mod successors;

pub use eager::{EagerConfig, eager_search};
pub use lazy::{LazyConfig, lazy_search};

use crate::task::OpId;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// When a search must stop, whatever it has found.
#[derive(Clone, Debug, Default)]
pub struct Budget {
    pub deadline: Option<Instant>,
    pub max_expansions: Option<u64>,
    /// Set from another thread (or a signal handler) to stop the search.
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Budget {
    pub fn unlimited() -> Self {
        Self::default()
    }

    /// A budget of `seconds` from now.
    pub fn seconds(seconds: f64) -> Self {
        Budget {
            deadline: Instant::now().checked_add(Duration::from_secs_f64(seconds.max(0.0))),
            ..Self::default()
        }
    }

    /// Why the search must stop now, if it must. The clock is read at every call: one
    /// expansion of a task with many operators may evaluate thousands of successors.
    pub fn exhausted(&self, expanded: u64) -> Option<Exhausted> {
        if self.max_expansions.is_some_and(|m| expanded >= m) {
            return Some(Exhausted::Expansions);
        }
        self.interrupted()
    }

    /// Whether the search was cancelled or is out of time, without counting expansions:
    /// for the work inside one expansion.
    pub fn interrupted(&self) -> Option<Exhausted> {
        if self
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            return Some(Exhausted::Cancelled);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(Exhausted::Time);
        }
        None
    }
}

/// Runs `search` on fresh counters and records its time in them.
fn timed(search: impl FnOnce(&mut SearchStats) -> Outcome) -> (Outcome, SearchStats) {
    let t0 = Instant::now();
    let mut stats = SearchStats::default();
    let outcome = search(&mut stats);
    stats.time = t0.elapsed();
    (outcome, stats)
}

/// Which budget ran out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exhausted {
    Time,
    Expansions,
    Cancelled,
    Memory,
}

/// What a search ended with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// A plan, as operators of the ground task.
    Solved(Vec<OpId>),
    /// The search space was exhausted without reaching the goal. Complete searches prove
    /// the task unsolvable this way (dead ends are only pruned when the heuristic proves them).
    Unsolvable,
    /// A budget ran out first.
    Exhausted(Exhausted),
}

/// Counters every engine fills in.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SearchStats {
    pub expanded: u64,
    pub evaluated: u64,
    pub generated: u64,
    pub reopened: u64,
    pub dead_ends: u64,
    pub registered: u64,
    pub time: Duration,
}
