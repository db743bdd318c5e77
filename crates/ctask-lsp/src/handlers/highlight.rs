//! `textDocument/documentHighlight`: the occurrences of the name under the cursor in the
//! document, its definition marked as a write.

use ctask_ide::{Analysis, MAIN};
use lsp_types as lsp;

use crate::convert;

pub fn highlights(
    a: &Analysis,
    params: &lsp::DocumentHighlightParams,
) -> Option<Vec<lsp::DocumentHighlight>> {
    let off = convert::offset(a, params.text_document_position_params.position);
    let file = a.sources.get(MAIN);
    let out: Vec<lsp::DocumentHighlight> = ctask_ide::highlights(a, off)
        .into_iter()
        .map(|r| lsp::DocumentHighlight {
            range: convert::range(file, r.span),
            kind: Some(if r.is_def {
                lsp::DocumentHighlightKind::WRITE
            } else {
                lsp::DocumentHighlightKind::READ
            }),
        })
        .collect();
    (!out.is_empty()).then_some(out)
}
