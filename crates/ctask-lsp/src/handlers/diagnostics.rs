//! `textDocument/publishDiagnostics`: the diagnostics of `ctask check` on the document, and
//! those of the files it reads.

use std::collections::BTreeMap;

use ctask_ide::{Checked, MAIN};
use ctask_syntax::FileId;
use lsp_types as lsp;

use crate::convert;

/// The notification for one checked version of a document: its own diagnostics, and on
/// each string naming a file one that sums up the diagnostics of the files it leads to.
pub fn publish(c: &Checked, uri: &lsp::Uri, version: i32) -> lsp::PublishDiagnosticsParams {
    let summaries = ctask_ide::import_diagnostics(&c.sources, &c.names, &c.diagnostics);
    let mut own: Vec<&ctask_syntax::Diagnostic> = c
        .diagnostics
        .iter()
        .filter(|d| d.span.file == MAIN)
        .chain(&summaries)
        .collect();
    own.sort_by_key(|d| d.span.start);
    let diagnostics = own
        .into_iter()
        .map(|d| convert::diagnostic(&c.sources, uri, d))
        .collect();
    lsp::PublishDiagnosticsParams {
        uri: uri.clone(),
        diagnostics,
        version: Some(version),
    }
}

/// The diagnostics located in each other file of the check, for that file's URI (the
/// editor shows them when the file is not open itself).
pub fn imported(c: &Checked, uri: &lsp::Uri) -> Vec<(lsp::Uri, Vec<lsp::Diagnostic>)> {
    let mut by_file: BTreeMap<FileId, Vec<lsp::Diagnostic>> = BTreeMap::new();
    for d in c.diagnostics.iter().filter(|d| d.span.file != MAIN) {
        by_file
            .entry(d.span.file)
            .or_default()
            .push(convert::diagnostic(&c.sources, uri, d));
    }
    by_file
        .into_iter()
        .filter_map(|(f, ds)| Some((convert::path_to_uri(&c.sources.get(f).path)?, ds)))
        .collect()
}
