//! `textDocument/definition`.

use ctask_ide::{Analysis, Target};
use lsp_types as lsp;

use crate::convert;

pub fn definition(
    a: &Analysis,
    params: &lsp::GotoDefinitionParams,
) -> Option<lsp::GotoDefinitionResponse> {
    let doc = &params.text_document_position_params.text_document.uri;
    let off = convert::offset(a, params.text_document_position_params.position);
    let locations: Vec<lsp::Location> = ctask_ide::definition(a, off)
        .into_iter()
        .filter_map(|t| match t {
            Target::Span(s) => convert::location(&a.sources, doc, s),
            Target::File(path) => Some(lsp::Location {
                uri: convert::path_to_uri(&path)?,
                range: lsp::Range::default(),
            }),
        })
        .collect();
    (!locations.is_empty()).then_some(lsp::GotoDefinitionResponse::Array(locations))
}
