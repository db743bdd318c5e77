//! One analysed file: sources, syntax tree, diagnostics and the checker's table of names,
//! computed together from a snapshot of the text. Every editor query is a function of an
//! [`Analysis`].

use ctask_check::ctask::SourceLoader;
use ctask_check::ctask::names::Names;
use ctask_check::model::Model;
use ctask_syntax::ctask::ast::Module;
use ctask_syntax::{Diagnostic, FileId, SourceMap};

/// The analysed file is always the first file of [`Analysis::sources`].
pub const MAIN: FileId = FileId(0);

/// Everything the editor knows about one version of one file.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The analysed file ([`MAIN`]) and the files it reaches.
    pub sources: SourceMap,
    pub module: Module,
    /// The diagnostics of `ctask check` on this file (in the analysed file and in the files
    /// it reaches), in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// The checked model (complete only when `diagnostics` has no error).
    pub model: Model,
    /// The checker's definitions and uses of every name, in every file it read.
    pub names: Names,
}

/// The result of `ctask check` on one text, with the table of names the check recorded.
#[derive(Debug)]
pub struct Checked {
    /// The checked file ([`MAIN`]) and the files it reaches.
    pub sources: SourceMap,
    /// In the order `ctask check` reports them.
    pub diagnostics: Vec<Diagnostic>,
    pub model: Model,
    /// The checked file's syntax tree, as the checker parsed it.
    pub module: Module,
    pub names: Names,
}

/// Checks `text` as the `.ctask` file at `path`: exactly the diagnostics of `ctask check`.
pub fn check(path: &str, text: &str, loader: &mut dyn SourceLoader) -> Checked {
    check_cancellable(path, text, loader, &|| false)
        .expect("a check that is never cancelled has a result")
}

/// Like [`check`], but gives up (`None`) once `cancel` says so: it is polled as the check
/// goes, from several threads while parsing.
pub fn check_cancellable(
    path: &str,
    text: &str,
    loader: &mut dyn SourceLoader,
    cancel: ctask_syntax::ctask::Cancel<'_>,
) -> Option<Checked> {
    let mut sources = SourceMap::new();
    let checked =
        ctask_check::ctask::check_with_names(&mut sources, path, text.as_bytes(), loader, cancel)?;
    let mut diagnostics = checked.diagnostics;
    // `ctask check` reports in this order too.
    diagnostics.sort_by_key(|d| (d.span.file, d.span.start));
    // The checker parsed the file (unless it refused it, e.g. as too large, when there is
    // nothing to query).
    let module = checked
        .modules
        .into_iter()
        .find(|(f, _)| *f == MAIN)
        .map(|(_, m)| m)
        .unwrap_or_default();
    Some(Checked {
        sources,
        diagnostics,
        model: checked.model,
        module,
        names: checked.names,
    })
}

/// Analyses `text` as the `.ctask` file at `path`.
pub fn analyze(path: &str, text: &str, loader: &mut dyn SourceLoader) -> Analysis {
    analysis(check(path, text, loader))
}

/// The analysis of a check's result, for the queries.
pub fn analysis(checked: Checked) -> Analysis {
    let Checked {
        sources,
        diagnostics,
        model,
        module,
        names,
    } = checked;
    Analysis {
        sources,
        module,
        diagnostics,
        model,
        names,
    }
}
