//! Code actions: the fixes the checker attached to the diagnostics at a range of the
//! analysed file. The checker decides what a fix changes; this module only selects them.

use ctask_syntax::Edit;

use crate::analysis::{Analysis, MAIN};

/// One fix, offered for one diagnostic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeAction {
    pub title: String,
    /// The diagnostic it resolves: an index into [`Analysis::diagnostics`].
    pub diagnostic: usize,
    /// The edits, in any file of [`Analysis::sources`]; they never overlap.
    pub edits: Vec<Edit>,
    /// True when it is the only fix of its diagnostic, so an editor may apply it at once.
    pub preferred: bool,
}

/// The fixes of the diagnostics of the analysed file that touch the bytes `start..end`
/// (an empty range is the cursor), in the order of the diagnostics.
pub fn code_actions(a: &Analysis, start: usize, end: usize) -> Vec<CodeAction> {
    let (start, end) = (start.min(end), start.max(end));
    let mut out = Vec::new();
    for (i, d) in a.diagnostics.iter().enumerate() {
        let s = d.span;
        if s.file != MAIN || (s.end as usize) < start || (s.start as usize) > end {
            continue;
        }
        for f in &d.fixes {
            out.push(CodeAction {
                title: f.title.clone(),
                diagnostic: i,
                edits: f.edits.clone(),
                preferred: d.fixes.len() == 1,
            });
        }
    }
    out
}
