//! A shared account of grounding work, so that no enumeration (parameter bindings,
//! quantifier expansion, universal effects) runs unbounded on a hostile or huge task.

use super::GroundError;
use std::cell::Cell;
use std::time::Instant;

#[derive(Debug)]
pub struct Work {
    done: Cell<u64>,
    limit: u64,
    deadline: Option<Instant>,
    /// 0 while work may go on, then why it stopped.
    state: Cell<u8>,
}

const GOING: u8 = 0;
const TOO_LARGE: u8 = 1;
const TIMEOUT: u8 = 2;

impl Work {
    pub fn new(limit: u64, deadline: Option<Instant>) -> Self {
        Work {
            done: Cell::new(0),
            limit,
            deadline,
            state: Cell::new(GOING),
        }
    }

    /// Counts one elementary step; false once the limit or the deadline is reached.
    #[inline]
    pub fn tick(&self) -> bool {
        let n = self.done.get() + 1;
        self.done.set(n);
        if self.state.get() != GOING {
            return false;
        }
        if n > self.limit {
            self.state.set(TOO_LARGE);
            return false;
        }
        if n % 1024 == 0 && self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.state.set(TIMEOUT);
            return false;
        }
        true
    }

    /// Marks the task as too large (a size limit other than the step count was hit).
    pub fn overflow(&self) {
        if self.state.get() == GOING {
            self.state.set(TOO_LARGE);
        }
    }

    pub fn stopped(&self) -> bool {
        self.state.get() != GOING
    }

    /// Why work stopped, if it did.
    pub fn check(&self, what: &str) -> Result<(), GroundError> {
        match self.state.get() {
            GOING => Ok(()),
            TIMEOUT => Err(GroundError::Timeout),
            _ => Err(GroundError::TooLarge(format!(
                "{what} exceeds the grounding limit of {} steps",
                self.limit
            ))),
        }
    }

    pub fn done(&self) -> u64 {
        self.done.get()
    }
}
