//! The invariant every fuzz target holds the front end to: a span lies inside its file.

use ctask_syntax::{Diagnostic, SourceMap};

/// Panics when a diagnostic's span, or one of its labels', lies outside its file.
pub fn check_spans(sources: &SourceMap, diags: &[Diagnostic]) {
    for d in diags {
        for s in std::iter::once(d.span).chain(d.labels.iter().map(|l| l.span)) {
            let len = sources.get(s.file).text.len();
            assert!(
                s.start <= s.end && s.end as usize <= len,
                "span {s:?} outside 0..{len}: {} {}",
                d.code,
                d.message
            );
        }
    }
}
