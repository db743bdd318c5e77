//! A diagnostic list with a cap, so that garbage input cannot produce millions of messages.

use super::codes;
use crate::diagnostic::{Diagnostic, Severity};

/// How many diagnostics one parse (or one lowering) reports before it stops listing them.
pub const MAX_DIAGNOSTICS: usize = 100;

/// Collects diagnostics up to [`MAX_DIAGNOSTICS`], then adds a single "too many errors"
/// diagnostic and drops the rest. Errors are counted even when dropped, so callers can still
/// tell whether a region of the input had errors.
#[derive(Debug, Default)]
pub struct Diags {
    list: Vec<Diagnostic>,
    errors: usize,
    full: bool,
    /// The code of the "too many errors" diagnostic; `None` means the PDDL parser's.
    overflow_code: Option<&'static str>,
}

impl Diags {
    pub fn new() -> Self {
        Self::default()
    }

    /// A list whose "too many errors" diagnostic has `code`, for front ends other than PDDL.
    pub fn with_overflow_code(code: &'static str) -> Self {
        Diags {
            overflow_code: Some(code),
            ..Self::default()
        }
    }

    pub fn push(&mut self, d: Diagnostic) {
        if d.severity == Severity::Error {
            self.errors += 1;
        }
        if self.full {
            return;
        }
        if self.list.len() == MAX_DIAGNOSTICS {
            self.full = true;
            self.list.push(Diagnostic::error(
                self.overflow_code.unwrap_or(codes::TOO_MANY_ERRORS),
                format!("too many errors; only the first {MAX_DIAGNOSTICS} diagnostics are shown"),
                d.span,
            ));
            return;
        }
        self.list.push(d.clipped());
    }

    /// Counts an error that is not built because the list is full (see [`Diags::is_full`]):
    /// building one can cost a search for similar names, and nobody would see it.
    pub fn count_dropped_error(&mut self) {
        debug_assert!(self.full, "only a full list drops errors");
        self.errors += 1;
    }

    /// The number of errors pushed so far, including dropped ones.
    pub fn error_count(&self) -> usize {
        self.errors
    }

    /// True once the cap is reached.
    pub fn is_full(&self) -> bool {
        self.full
    }

    /// Appends the diagnostics of `other` (collected separately, e.g. on another thread) as
    /// if they had been pushed here one by one, keeping the cap and the error count.
    pub fn append(&mut self, other: Diags) {
        let mut list = other.list;
        let overflow = if other.full { list.pop() } else { None };
        let counted = list
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count();
        for d in list {
            self.push(d);
        }
        self.errors += other.errors - counted;
        if let Some(note) = overflow
            && !self.full
        {
            self.full = true;
            self.list.push(note);
        }
    }

    pub fn as_slice(&self) -> &[Diagnostic] {
        &self.list
    }

    pub fn into_vec(self) -> Vec<Diagnostic> {
        self.list
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::span::{FileId, Span};

    #[test]
    fn caps_the_list_and_keeps_counting() {
        let mut d = Diags::new();
        for i in 0..(MAX_DIAGNOSTICS + 50) {
            d.push(Diagnostic::error("X", "e", Span::new(FileId(0), i, i)));
        }
        assert_eq!(d.error_count(), MAX_DIAGNOSTICS + 50);
        let v = d.into_vec();
        assert_eq!(v.len(), MAX_DIAGNOSTICS + 1);
        assert_eq!(v.last().map(|d| d.code), Some(codes::TOO_MANY_ERRORS));
    }

    #[test]
    fn appending_matches_pushing_one_by_one() {
        let mk = |i: usize| Diagnostic::error("X", "e", Span::new(FileId(0), i, i));
        for (a, b) in [
            (0, 0),
            (3, 4),
            (0, MAX_DIAGNOSTICS),
            (60, 60),
            (0, 500),
            (500, 7),
        ] {
            let mut one = Diags::new();
            let mut left = Diags::new();
            let mut right = Diags::new();
            for i in 0..a {
                one.push(mk(i));
                left.push(mk(i));
            }
            for i in a..a + b {
                one.push(mk(i));
                right.push(mk(i));
            }
            left.append(right);
            assert_eq!(left.error_count(), one.error_count(), "{a} {b}");
            assert_eq!(left.is_full(), one.is_full(), "{a} {b}");
            let spans = |d: Diags| -> Vec<(u32, &str)> {
                d.into_vec()
                    .iter()
                    .map(|d| (d.span.start, d.code))
                    .collect()
            };
            let (l, o) = (spans(left), spans(one));
            assert_eq!(l.len(), o.len(), "{a} {b}");
            // The overflow note may point at a different dropped diagnostic; the rest match.
            let n = l.len().min(MAX_DIAGNOSTICS);
            assert_eq!(l[..n], o[..n], "{a} {b}");
        }
    }
}
