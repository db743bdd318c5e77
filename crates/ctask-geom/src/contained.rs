//! Runs a third-party routine whose own assertions may fail on hostile input (V-HACD on a
//! broken mesh, the COLLADA reader on a malformed file) and turns a failed assertion into
//! `None`, without the panic message the standard hook would print: the caller reports
//! the input as unreadable with its own located diagnostic, and a "thread panicked" line
//! beside it would read as a crash of ctask.
//!
//! The panic hook is replaced once per process by one that stays silent only for a thread
//! inside [`contained`] and hands every other panic to the hook it replaced, so panics
//! anywhere else are reported as before.

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    static INSIDE: Cell<u32> = const { Cell::new(0) };
}

static HOOK: Once = Once::new();

/// `f()`, or `None` when it panics.
pub fn contained<T>(f: impl FnOnce() -> T) -> Option<T> {
    HOOK.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if INSIDE.with(|c| c.get()) == 0 {
                previous(info);
            }
        }));
    });
    INSIDE.with(|c| c.set(c.get() + 1));
    let out = panic::catch_unwind(AssertUnwindSafe(f)).ok();
    INSIDE.with(|c| c.set(c.get() - 1));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_inside_becomes_none_and_a_value_passes_through() {
        assert_eq!(contained(|| 7), Some(7));
        let r: Option<()> = contained(|| panic!("an assertion of the routine"));
        assert_eq!(r, None);
        // Nested calls restore the count.
        assert_eq!(contained(|| contained(|| 1).unwrap_or(0) + 1), Some(2));
        assert_eq!(INSIDE.with(|c| c.get()), 0);
    }
}
