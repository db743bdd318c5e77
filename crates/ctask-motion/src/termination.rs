//! When a planner must stop: a time limit on a chosen clock, an iteration cap, or a cancel
//! flag set from elsewhere. Planners poll [`Stopper::should_stop`] once per iteration; the
//! clock is read only every 16th poll, and once the limit has passed the answer stays yes.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Which clock the time limit is measured on.
#[derive(Clone, Copy, Debug, Default)]
pub enum Clock {
    /// Wall-clock time since the solve began.
    #[default]
    Wall,
    /// A caller's clock (for example process CPU time, so that a loaded machine does not
    /// shorten the budget); it must be monotonic.
    Custom(fn() -> Duration),
}

impl Clock {
    fn now(&self, origin: Instant) -> Duration {
        match self {
            Clock::Wall => origin.elapsed(),
            Clock::Custom(f) => f(),
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Termination {
    pub time_limit: Option<Duration>,
    pub clock: Clock,
    pub max_iterations: Option<u64>,
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Termination {
    pub fn seconds(s: f64) -> Self {
        Termination {
            time_limit: Some(Duration::from_secs_f64(s.clamp(0.0, 1e9))),
            ..Default::default()
        }
    }

    pub fn iterations(n: u64) -> Self {
        Termination {
            max_iterations: Some(n),
            ..Default::default()
        }
    }

    /// Starts the clock for one solve.
    pub fn start(&self) -> Stopper<'_> {
        let origin = Instant::now();
        Stopper {
            term: self,
            origin,
            start: self.clock.now(origin),
            polls: 0,
            stopped: false,
        }
    }
}

/// A running [`Termination`].
#[derive(Debug)]
pub struct Stopper<'a> {
    term: &'a Termination,
    origin: Instant,
    start: Duration,
    polls: u64,
    stopped: bool,
}

impl Stopper<'_> {
    #[inline]
    pub fn should_stop(&mut self) -> bool {
        if self.stopped {
            return true;
        }
        self.polls += 1;
        let out_of_iterations = self.term.max_iterations.is_some_and(|m| self.polls > m);
        let cancelled = self
            .term
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed));
        let out_of_time = self.polls % 16 == 1
            && self.term.time_limit.is_some_and(|limit| {
                self.term.clock.now(self.origin).saturating_sub(self.start) >= limit
            });
        self.stopped = out_of_iterations || cancelled || out_of_time;
        self.stopped
    }

    /// Time spent on the termination's clock since the start.
    pub fn elapsed(&self) -> Duration {
        self.term.clock.now(self.origin).saturating_sub(self.start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iteration_cap_and_cancel() {
        let t = Termination::iterations(3);
        let mut s = t.start();
        assert!(!s.should_stop());
        assert!(!s.should_stop());
        assert!(!s.should_stop());
        assert!(s.should_stop());
        assert!(s.should_stop(), "stays stopped");
        let flag = Arc::new(AtomicBool::new(false));
        let t = Termination {
            cancel: Some(flag.clone()),
            ..Default::default()
        };
        let mut s = t.start();
        assert!(!s.should_stop());
        flag.store(true, Ordering::Relaxed);
        assert!(s.should_stop());
    }

    #[test]
    fn zero_time_limit_stops_at_once() {
        let t = Termination::seconds(0.0);
        assert!(t.start().should_stop());
    }
}
