//! `textDocument/hover`.

use ctask_ide::{Analysis, MAIN};
use lsp_types as lsp;

use crate::convert;

pub fn hover(a: &Analysis, params: &lsp::HoverParams) -> Option<lsp::Hover> {
    let off = convert::offset(a, params.text_document_position_params.position);
    let h = ctask_ide::hover(a, off)?;
    let mut value = format!("```ctask\n{}\n```\n\n{}", h.signature, h.kind);
    if let Some(doc) = &h.doc {
        value.push_str("\n\n");
        value.push_str(doc);
    }
    for n in &h.notes {
        value.push_str("\n\n");
        value.push_str(n);
    }
    Some(lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value,
        }),
        range: Some(convert::range(a.sources.get(MAIN), h.span)),
    })
}
