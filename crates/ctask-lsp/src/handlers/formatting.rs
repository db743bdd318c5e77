//! `textDocument/formatting`: one edit replacing the whole text, or none when it is
//! already formatted.

use ctask_ide::{Analysis, MAIN};
use ctask_syntax::Span;
use lsp_types as lsp;

use crate::convert;

pub fn formatting(a: &Analysis) -> Vec<lsp::TextEdit> {
    let file = a.sources.get(MAIN);
    let new = ctask_ide::format(&file.text);
    if new == file.text {
        return Vec::new();
    }
    vec![lsp::TextEdit {
        range: convert::range(file, Span::new(MAIN, 0, file.text.len())),
        new_text: new,
    }]
}
