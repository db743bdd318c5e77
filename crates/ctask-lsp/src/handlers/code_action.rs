//! `textDocument/codeAction`: the checker's fixes of the diagnostics in the requested
//! range, as quick fixes with workspace edits.

use std::collections::HashMap;

use ctask_ide::{Analysis, MAIN};
use lsp_types as lsp;

use crate::convert;

pub fn code_actions(a: &Analysis, params: &lsp::CodeActionParams) -> lsp::CodeActionResponse {
    // Every action here is a quick fix: a client asking only for other kinds gets none.
    if let Some(only) = &params.context.only
        && !only.iter().any(|k| {
            lsp::CodeActionKind::QUICKFIX
                .as_str()
                .starts_with(k.as_str())
        })
    {
        return Vec::new();
    }
    let doc = &params.text_document.uri;
    let start = convert::offset(a, params.range.start);
    let end = convert::offset(a, params.range.end);
    ctask_ide::code_actions(a, start, end)
        .into_iter()
        .filter_map(|c| {
            // lsp-types keys `changes` by `Uri`, which hashes its text only: the cell inside
            // it never changes the hash.
            #[allow(clippy::mutable_key_type)]
            let mut changes: HashMap<lsp::Uri, Vec<lsp::TextEdit>> = HashMap::new();
            for e in &c.edits {
                let uri = convert::file_uri(&a.sources, doc, e.span.file)?;
                changes.entry(uri).or_default().push(lsp::TextEdit {
                    range: convert::range(a.sources.get(e.span.file), e.span),
                    new_text: e.text.clone(),
                });
            }
            let d = &a.diagnostics[c.diagnostic];
            debug_assert_eq!(d.span.file, MAIN);
            Some(lsp::CodeActionOrCommand::CodeAction(lsp::CodeAction {
                title: c.title,
                kind: Some(lsp::CodeActionKind::QUICKFIX),
                diagnostics: Some(vec![convert::diagnostic(&a.sources, doc, d)]),
                edit: Some(lsp::WorkspaceEdit {
                    changes: Some(changes),
                    ..Default::default()
                }),
                is_preferred: Some(c.preferred),
                ..Default::default()
            }))
        })
        .collect()
}
