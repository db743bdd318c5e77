//! `textDocument/formatting` and `textDocument/rangeFormatting`, on the document's current
//! text (formatting needs no analysis): one edit, or none when the text is already
//! formatted (or nests too deep to format).

use ctask_syntax::{FileId, SourceFile, Span};
use lsp_types as lsp;

use crate::convert;

pub fn formatting(path: &str, text: &str) -> Vec<lsp::TextEdit> {
    let Some(new) = ctask_ide::format(text).filter(|new| new != text) else {
        return Vec::new();
    };
    let file = SourceFile::new(path, text);
    vec![lsp::TextEdit {
        range: convert::range(&file, Span::new(FileId(0), 0, text.len())),
        new_text: new,
    }]
}

/// The edit formatting the lines the range touches.
pub fn range_formatting(path: &str, text: &str, range: lsp::Range) -> Vec<lsp::TextEdit> {
    let start = crate::documents::offset(text, range.start);
    let end = crate::documents::offset(text, range.end);
    let Some((old, new)) = ctask_ide::format_range(text, start, end) else {
        return Vec::new();
    };
    let file = SourceFile::new(path, text);
    vec![lsp::TextEdit {
        range: convert::range(&file, Span::new(FileId(0), old.start, old.end)),
        new_text: new,
    }]
}
