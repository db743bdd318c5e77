//! `textDocument/publishDiagnostics`: the diagnostics of `ctask check` on the document.

use ctask_ide::{Checked, MAIN};
use lsp_types as lsp;

use crate::convert;

/// The notification for one checked version of a document. Diagnostics located in other
/// files (an imported file's own errors) belong to those files and are not shown here.
pub fn publish(c: &Checked, uri: &lsp::Uri, version: i32) -> lsp::PublishDiagnosticsParams {
    let diagnostics = c
        .diagnostics
        .iter()
        .filter(|d| d.span.file == MAIN)
        .map(|d| convert::diagnostic(&c.sources, uri, d))
        .collect();
    lsp::PublishDiagnosticsParams {
        uri: uri.clone(),
        diagnostics,
        version: Some(version),
    }
}
