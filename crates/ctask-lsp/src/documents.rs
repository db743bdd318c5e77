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
            match c.range {
                None => doc.text = c.text,
                Some(r) => {
                    let a = offset(&doc.text, r.start);
                    let b = offset(&doc.text, r.end);
                    let (a, b) = (a.min(b), a.max(b));
                    doc.text.replace_range(a..b, &c.text);
                }
            }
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
}
