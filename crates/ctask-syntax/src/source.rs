//! Source files: loading bytes safely and mapping byte offsets to lines and columns.

use crate::diagnostic::Diagnostic;
use crate::span::{FileId, Span};

/// One loaded file.
#[derive(Clone, Debug)]
pub struct SourceFile {
    pub path: String,
    pub text: String,
    line_starts: Vec<u32>,
}

/// A zero-based line and column. `character` counts UTF-16 code units when produced by
/// [`SourceFile::position_utf16`] and Unicode scalar values by [`SourceFile::position`].
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub struct Position {
    pub line: u32,
    pub character: u32,
}

impl SourceFile {
    pub fn new(path: impl Into<String>, text: impl Into<String>) -> Self {
        let text = text.into();
        let mut line_starts = vec![0u32];
        line_starts.extend(
            text.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i as u32 + 1),
        );
        SourceFile {
            path: path.into(),
            text,
            line_starts,
        }
    }

    /// The zero-based line containing byte `offset` (clamped to the text).
    pub fn line_of(&self, offset: usize) -> usize {
        let offset = offset.min(self.text.len()) as u32;
        self.line_starts.partition_point(|&s| s <= offset) - 1
    }

    /// The byte range of zero-based line `line`, without its line break (empty past the
    /// end of the file).
    pub fn line_range(&self, line: usize) -> std::ops::Range<usize> {
        let Some(&start) = self.line_starts.get(line) else {
            return self.text.len()..self.text.len();
        };
        let end = self
            .line_starts
            .get(line + 1)
            .map_or(self.text.len(), |&e| e as usize - 1);
        start as usize..end
    }

    fn clamp_to_char(&self, offset: usize) -> usize {
        let mut o = offset.min(self.text.len());
        while !self.text.is_char_boundary(o) {
            o -= 1;
        }
        o
    }

    /// Line and column (in characters) of a byte offset.
    pub fn position(&self, offset: usize) -> Position {
        let offset = self.clamp_to_char(offset);
        let line = self.line_of(offset);
        let start = self.line_starts[line] as usize;
        Position {
            line: line as u32,
            character: self.text[start..offset].chars().count() as u32,
        }
    }

    /// Line and column (in UTF-16 code units, as LSP counts them) of a byte offset.
    pub fn position_utf16(&self, offset: usize) -> Position {
        let offset = self.clamp_to_char(offset);
        let line = self.line_of(offset);
        let start = self.line_starts[line] as usize;
        Position {
            line: line as u32,
            character: self.text[start..offset].encode_utf16().count() as u32,
        }
    }

    /// The byte offset of a UTF-16 position; positions past a line's end or the file's end
    /// clamp to that end.
    pub fn offset_utf16(&self, pos: Position) -> usize {
        let Some(&start) = self.line_starts.get(pos.line as usize) else {
            return self.text.len();
        };
        let start = start as usize;
        let end = self
            .line_starts
            .get(pos.line as usize + 1)
            .map_or(self.text.len(), |&e| e as usize);
        let mut units = 0u32;
        for (i, ch) in self.text[start..end].char_indices() {
            if units >= pos.character || ch == '\n' {
                return start + i;
            }
            units += ch.len_utf16() as u32;
        }
        end
    }

    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }
}

/// All files of one compilation. Diagnostics refer to files by [`FileId`].
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// Files larger than this are refused with a diagnostic instead of being parsed: no PDDL
    /// or `.ctask` file a person writes comes near it, and refusing keeps memory bounded.
    pub const MAX_FILE_BYTES: usize = 64 << 20;

    pub fn new() -> Self {
        Self::default()
    }

    pub fn add(&mut self, path: impl Into<String>, text: impl Into<String>) -> FileId {
        self.files.push(SourceFile::new(path, text));
        FileId(self.files.len() as u32 - 1)
    }

    /// Adds a file from raw bytes. Bytes that are not UTF-8, or too many of them, produce a
    /// diagnostic pointing at the first bad byte; the file is then added with the valid
    /// prefix only (so positions still resolve) and the caller should stop there.
    pub fn add_bytes(
        &mut self,
        path: impl Into<String>,
        bytes: &[u8],
    ) -> (FileId, Option<Diagnostic>) {
        let path = path.into();
        if bytes.len() > Self::MAX_FILE_BYTES {
            let id = self.add(path, String::new());
            let d = Diagnostic::error(
                "E0002",
                format!(
                    "file is too large: {} bytes (the limit is {} MiB)",
                    bytes.len(),
                    Self::MAX_FILE_BYTES >> 20
                ),
                Span::new(id, 0, 0),
            );
            return (id, Some(d));
        }
        match std::str::from_utf8(bytes) {
            Ok(text) => (self.add(path, text), None),
            Err(e) => {
                let valid = e.valid_up_to();
                // Safe by construction: `valid_up_to` is a char boundary of valid UTF-8.
                let prefix = String::from_utf8_lossy(&bytes[..valid]).into_owned();
                let id = self.add(path, prefix);
                let d = Diagnostic::error(
                    "E0001",
                    format!(
                        "file is not valid UTF-8: invalid byte 0x{:02x} at offset {valid}",
                        bytes[valid]
                    ),
                    Span::new(id, valid, valid),
                )
                .with_hint("ctask reads source files as UTF-8 text; is this a binary file?");
                (id, Some(d))
            }
        }
    }

    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    pub fn files(&self) -> impl Iterator<Item = (FileId, &SourceFile)> {
        self.files
            .iter()
            .enumerate()
            .map(|(i, f)| (FileId(i as u32), f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_ranges_leave_out_the_line_break() {
        let f = SourceFile::new("f", "ab\n\ncd");
        assert_eq!(f.line_range(0), 0..2);
        assert_eq!(f.line_range(1), 3..3);
        assert_eq!(f.line_range(2), 4..6);
        assert_eq!(f.line_range(3), 6..6);
        assert_eq!(f.line_range(usize::MAX), 6..6);
        let f = SourceFile::new("f", "x\n");
        assert_eq!(f.line_range(1), 2..2);
    }
}
