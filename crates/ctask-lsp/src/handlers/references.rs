//! `textDocument/references`: the occurrences of a name in every file the document reads,
//! and in the other open documents that read the file defining it (the files importing it).

use std::sync::Arc;

use ctask_ide::Analysis;
use lsp_types as lsp;

use crate::convert;

/// The references, from the document's analysis and from `others` (other open documents
/// with their analyses) for the files the document does not read itself.
pub fn references(
    a: &Analysis,
    params: &lsp::ReferenceParams,
    others: &[(lsp::Uri, Arc<Analysis>)],
) -> Option<Vec<lsp::Location>> {
    let doc = &params.text_document_position.text_document.uri;
    let off = convert::offset(a, params.text_document_position.position);
    let def = ctask_ide::def_at(a, off)?;
    let include = params.context.include_declaration;
    let mut out = Vec::new();
    for r in ctask_ide::occurrences_of(a, def) {
        if include || !r.is_def {
            out.extend(convert::location(&a.sources, doc, r.span));
        }
    }
    let key = ctask_ide::def_key(a, def);
    for (uri, b) in others {
        let Some(d) = ctask_ide::find_def(b, &key) else {
            continue;
        };
        for r in ctask_ide::occurrences_of(b, d) {
            if (include || !r.is_def) && !reads(a, &b.sources.get(r.span.file).path) {
                out.extend(convert::location(&b.sources, uri, r.span));
            }
        }
    }
    Some(out)
}

/// Whether the analysis read the file at `path` (its occurrences there are its own).
pub fn reads(a: &Analysis, path: &str) -> bool {
    a.sources.files().any(|(_, f)| f.path == path)
}
