//! Open documents: text and version by URI, with full and incremental changes applied in
//! UTF-16 positions as LSP counts them.

use std::collections::HashMap;

use lsp_types::{Position, TextDocumentContentChangeEvent, Uri};

/// One open document.
#[derive(Clone, Debug)]
pub struct Document {
    pub uri: Uri,
    pub version: i32,
    pub text: String,
    /// The file-system path for `file:` URIs (imports resolve relative to it), else the URI.
    pub path: String,
    /// The edits since the version the server last analysed, each with the version it
    /// made, in order: what maps an older analysis onto the current text.
    pub edits: Vec<(i32, Edit)>,
    /// `edits` holds every edit made after this version (an analysis of an older one
    /// cannot be mapped onto the text).
    pub edits_from: i32,
}

impl Document {
    /// The edits made after `version`, in order.
    pub fn edits_after(&self, version: i32) -> Vec<Edit> {
        self.edits
            .iter()
            .filter(|(v, _)| *v > version)
            .map(|(_, e)| *e)
            .collect()
    }
}

/// The open documents.
#[derive(Debug, Default)]
pub struct Documents {
    docs: HashMap<String, Document>,
}

impl Documents {
    pub fn open(&mut self, uri: Uri, version: i32, text: String) -> &Document {
        let key = uri.as_str().to_string();
        let path = crate::convert::uri_to_path(&uri);
        self.docs.insert(
            key.clone(),
            Document {
                uri,
                version,
                text,
                path,
                edits: Vec::new(),
                edits_from: version,
            },
        );
        &self.docs[&key]
    }

    /// Applies changes in order. A change without a range replaces the text; a range past
    /// the end of a line or of the file is clamped there, and a reversed range is taken in
    /// order, so no change can fail.
    pub fn change(
        &mut self,
        uri: &Uri,
        version: i32,
        changes: Vec<TextDocumentContentChangeEvent>,
    ) -> Option<&Document> {
        let doc = self.docs.get_mut(uri.as_str())?;
        for c in changes {
            let (a, b) = match c.range {
                None => (0, doc.text.len()),
                Some(r) => {
                    let a = offset(&doc.text, r.start);
                    let b = offset(&doc.text, r.end);
                    (a.min(b), a.max(b))
                }
            };
            doc.text.replace_range(a..b, &c.text);
            doc.edits.push((
                version,
                Edit {
                    start: a,
                    end: b,
                    len: c.text.len(),
                },
            ));
        }
        doc.version = version;
        Some(doc)
    }

    pub fn close(&mut self, uri: &Uri) -> Option<Document> {
        self.docs.remove(uri.as_str())
    }

    pub fn get(&self, uri: &Uri) -> Option<&Document> {
        self.docs.get(uri.as_str())
    }

    /// Every open document, in no particular order.
    pub fn docs(&self) -> impl Iterator<Item = &Document> + '_ {
        self.docs.values()
    }

    /// Forgets the edits up to `version`, which the server has now analysed.
    pub fn analysed(&mut self, uri: &Uri, version: i32) {
        if let Some(d) = self.docs.get_mut(uri.as_str()) {
            d.edits.retain(|(v, _)| *v > version);
            d.edits_from = d.edits_from.max(version);
        }
    }

    /// Forgets every edit: no older analysis is to be mapped onto the text any more.
    pub fn forget_edits(&mut self, uri: &Uri) {
        if let Some(d) = self.docs.get_mut(uri.as_str()) {
            d.edits.clear();
            d.edits_from = d.version;
        }
    }
}

/// One change of a text: bytes `start..end` were replaced by `len` bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edit {
    pub start: usize,
    pub end: usize,
    pub len: usize,
}

/// Which side of an edit a position at its boundary keeps to: a span's start moves with
/// the text after it, its end stays with the text before it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Start,
    End,
}

/// Where byte `offset` of the text before `edits` is after them; `None` when the edits
/// replaced the text there.
pub fn forward(edits: &[Edit], mut offset: usize, side: Side) -> Option<usize> {
    for e in edits {
        let after = offset - offset.min(e.end) + e.start + e.len;
        offset = match side {
            Side::Start if offset < e.start => offset,
            Side::Start if offset >= e.end => after,
            Side::End if offset <= e.start => offset,
            Side::End if offset > e.end => after,
            _ => return None,
        };
    }
    Some(offset)
}

/// Where byte `offset` of the text after `edits` was before them; `None` inside text they
/// inserted. A position at an edit's boundary keeps to the text that did not change.
pub fn backward(edits: &[Edit], mut offset: usize) -> Option<usize> {
    for e in edits.iter().rev() {
        offset = if offset <= e.start {
            offset
        } else if offset >= e.start + e.len {
            offset - e.start - e.len + e.end
        } else {
            return None;
        };
    }
    Some(offset)
}

/// The byte offset of a UTF-16 position in `text`: a line past the end is the end of the
/// text, a character past the end of its line is the end of that line (before its line
/// break), and a position inside a surrogate pair moves past the pair.
pub fn offset(text: &str, pos: Position) -> usize {
    let mut start = 0usize;
    for _ in 0..pos.line {
        match text[start..].find('\n') {
            Some(i) => start += i + 1,
            None => return text.len(),
        }
    }
    let mut units = 0u32;
    for (i, ch) in text[start..].char_indices() {
        if units >= pos.character
            || ch == '\n'
            || ch == '\r' && text[start + i..].starts_with("\r\n")
        {
            return start + i;
        }
        units += ch.len_utf16() as u32;
    }
    text.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pos(line: u32, character: u32) -> Position {
        Position { line, character }
    }

    #[test]
    fn offsets_count_utf16_and_clamp() {
        let t = "aé😀b\nxy\r\nz";
        assert_eq!(offset(t, pos(0, 0)), 0);
        assert_eq!(offset(t, pos(0, 2)), 3);
        // Inside the surrogate pair of 😀: after it.
        assert_eq!(offset(t, pos(0, 3)), 7);
        assert_eq!(offset(t, pos(0, 4)), 7);
        assert_eq!(offset(t, pos(0, 99)), 8);
        assert_eq!(offset(t, pos(1, 99)), 11);
        assert_eq!(offset(t, pos(2, 1)), 14);
        assert_eq!(offset(t, pos(40, 0)), t.len());
    }

    #[test]
    fn offsets_map_across_edits_except_where_text_was_replaced() {
        // "abc def" → "abc XYZ def" (insert at 4) → "abc XYZ df" (delete the `e`).
        let edits = [
            Edit {
                start: 4,
                end: 4,
                len: 4,
            },
            Edit {
                start: 9,
                end: 10,
                len: 0,
            },
        ];
        // `abc` keeps its place; the start of `def` moves past the insertion.
        assert_eq!(forward(&edits, 0, Side::Start), Some(0));
        assert_eq!(forward(&edits, 3, Side::End), Some(3));
        assert_eq!(forward(&edits, 4, Side::Start), Some(8));
        assert_eq!(forward(&edits, 4, Side::End), Some(4));
        // The deleted `e` starts nothing any more; what ends at it ends after the `d`.
        assert_eq!(forward(&edits, 5, Side::Start), None);
        assert_eq!(forward(&edits, 5, Side::End), Some(9));
        assert_eq!(forward(&edits, 6, Side::Start), Some(9));
        assert_eq!(forward(&edits, 7, Side::End), Some(10));
        assert_eq!(backward(&edits, 2), Some(2));
        assert_eq!(backward(&edits, 6), None);
        assert_eq!(backward(&edits, 8), Some(4));
        assert_eq!(backward(&edits, 10), Some(7));
    }
}
