//! `textDocument/formatting`: one edit replacing the whole text, or none when it is
//! already formatted (or nests too deep to format).

use ctask_ide::{Analysis, MAIN};
use ctask_syntax::Span;
use lsp_types as lsp;

use crate::convert;

pub fn formatting(a: &Analysis) -> Vec<lsp::TextEdit> {
    let file = a.sources.get(MAIN);
    let Some(new) = ctask_ide::format(&file.text).filter(|new| *new != file.text) else {
        return Vec::new();
    };
    vec![lsp::TextEdit {
        range: convert::range(file, Span::new(MAIN, 0, file.text.len())),
        new_text: new,
    }]
}
