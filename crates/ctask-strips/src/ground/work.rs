//! A shared account of grounding work, so that no enumeration (parameter bindings,
//! quantifier expansion, universal effects) runs unbounded on a hostile or huge task, and
//! of the memory the structures it keeps take, so that none grows unbounded either.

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
    /// Estimated bytes of what grounding holds (formulas, operators, atoms).
    bytes: Cell<u64>,
    max_bytes: u64,
    /// The operator limit, for the message when it is reached.
    max_ops: usize,
}

const GOING: u8 = 0;
const TOO_LARGE: u8 = 1;
const TIMEOUT: u8 = 2;
const MEMORY: u8 = 3;
const OPERATORS: u8 = 4;

impl Work {
    pub fn new(limit: u64, max_bytes: u64, max_ops: usize, deadline: Option<Instant>) -> Self {
        Work {
            done: Cell::new(0),
            limit,
            deadline,
            state: Cell::new(GOING),
            bytes: Cell::new(0),
            max_bytes,
            max_ops,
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

    /// Counts `n` more bytes held; false once the memory limit is passed.
    #[inline]
    pub fn alloc(&self, n: usize) -> bool {
        let total = self.bytes.get().saturating_add(n as u64);
        self.bytes.set(total);
        if total > self.max_bytes && self.state.get() == GOING {
            self.state.set(MEMORY);
        }
        self.state.get() == GOING
    }

    /// The bytes counted so far: a mark to go back to with [`Work::release_to`].
    pub fn bytes(&self) -> u64 {
        self.bytes.get()
    }

    /// Forgets what was counted since `mark`, once it has been dropped.
    pub fn release_to(&self, mark: u64) {
        self.bytes.set(mark.min(self.bytes.get()));
    }

    /// Marks the task as too large: more bindings than the operator limit.
    pub fn overflow(&self) {
        if self.state.get() == GOING {
            self.state.set(OPERATORS);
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
            OPERATORS => Err(GroundError::TooLarge(format!(
                "{what} makes more than {} ground operators",
                self.max_ops
            ))),
            MEMORY => Err(GroundError::TooLarge(format!(
                "{what} needs more than the grounding memory limit of {} MiB",
                self.max_bytes >> 20
            ))),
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
