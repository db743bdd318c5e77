//! `textDocument/prepareRename` and `textDocument/rename`: one workspace edit over every
//! file that uses the name, the files importing the defining file that are open included.

use std::collections::HashMap;
use std::sync::Arc;

use ctask_ide::{Analysis, MAIN};
use lsp_types as lsp;

use crate::convert;
use crate::handlers::references::reads;

/// The range of the name to rename and its text, or why it cannot be renamed.
pub fn prepare(
    a: &Analysis,
    params: &lsp::TextDocumentPositionParams,
) -> Result<lsp::PrepareRenameResponse, String> {
    let off = convert::offset(a, params.position);
    let span = ctask_ide::prepare_rename(a, off)?;
    let file = a.sources.get(MAIN);
    Ok(lsp::PrepareRenameResponse::RangeWithPlaceholder {
        range: convert::range(file, span),
        placeholder: file.text[span.range()].to_string(),
    })
}

/// The edit renaming the name at the cursor, from the document's analysis and, for files
/// it does not read, from `others` (other open documents with their analyses); refused
/// when any of them finds a clash.
// `WorkspaceEdit::changes` is keyed by `Uri`, which clippy takes for mutable; it is not.
#[allow(clippy::mutable_key_type)]
pub fn rename(
    a: &Analysis,
    params: &lsp::RenameParams,
    others: &[(lsp::Uri, Arc<Analysis>)],
) -> Result<lsp::WorkspaceEdit, String> {
    let doc = &params.text_document_position.text_document.uri;
    let off = convert::offset(a, params.text_document_position.position);
    let new = params.new_name.as_str();
    let def =
        ctask_ide::def_at(a, off).ok_or("no name that this file defines or imports is here")?;
    let mut changes: HashMap<lsp::Uri, Vec<lsp::TextEdit>> = HashMap::new();
    let mut add = |b: &Analysis, uri: &lsp::Uri, span: ctask_syntax::Span| {
        if let Some(u) = convert::file_uri(&b.sources, uri, span.file) {
            let edit = lsp::TextEdit {
                range: convert::range(b.sources.get(span.file), span),
                new_text: new.to_string(),
            };
            let list = changes.entry(u).or_default();
            if !list.contains(&edit) {
                list.push(edit);
            }
        }
    };
    for span in ctask_ide::rename_def(a, def, new)? {
        add(a, doc, span);
    }
    let key = ctask_ide::def_key(a, def);
    for (uri, b) in others {
        let Some(d) = ctask_ide::find_def(b, &key) else {
            continue;
        };
        for span in ctask_ide::rename_def(b, d, new)? {
            if !reads(a, &b.sources.get(span.file).path) {
                add(b, uri, span);
            }
        }
    }
    Ok(lsp::WorkspaceEdit {
        changes: Some(changes),
        ..Default::default()
    })
}
