//! Go to definition.

use ctask_syntax::Span;

use crate::analysis::Analysis;

/// Where a definition is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// A span in one of the analysis' sources.
    Span(Span),
    /// The start of a file that the analysis names but did not load (or need not).
    File(String),
}

/// The definitions of the name (or file name) at byte `offset` of the analysed file.
pub fn definition(a: &Analysis, offset: usize) -> Vec<Target> {
    let ix = &a.names;
    if let Some(l) = ix
        .file_links
        .iter()
        .find(|l| l.span.start as usize <= offset && offset <= l.span.end as usize)
    {
        return vec![Target::File(l.target.clone())];
    }
    match ix.occurrence_at(crate::MAIN, offset) {
        Some(o) => vec![Target::Span(ix.def(o.def).name_span)],
        None => Vec::new(),
    }
}
