//! `textDocument/signatureHelp`: the signature of the call around the cursor, with the
//! parameter it is on.

use ctask_ide::Analysis;
use lsp_types as lsp;

use crate::convert;

pub fn signature_help(
    a: &Analysis,
    params: &lsp::SignatureHelpParams,
) -> Option<lsp::SignatureHelp> {
    let off = convert::offset(a, params.text_document_position_params.position);
    let h = ctask_ide::signature_help(a, off)?;
    // Parameter offsets count UTF-16 code units of the label, as positions do.
    let utf16 = |i: usize| h.label[..i].encode_utf16().count() as u32;
    let parameters = h
        .params
        .iter()
        .map(|&(s, e)| lsp::ParameterInformation {
            label: lsp::ParameterLabel::LabelOffsets([utf16(s), utf16(e)]),
            documentation: None,
        })
        .collect();
    let active = h.active.map(|i| i as u32);
    Some(lsp::SignatureHelp {
        signatures: vec![lsp::SignatureInformation {
            label: h.label.clone(),
            documentation: h.doc.map(lsp::Documentation::String),
            parameters: Some(parameters),
            active_parameter: active,
        }],
        active_signature: Some(0),
        active_parameter: active,
    })
}
