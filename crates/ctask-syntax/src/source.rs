//! Source files: loading bytes safely and mapping byte offsets to lines and columns.

use crate::diagnostic::Diagnostic;
use crate::span::{FileId, Span};

/// The code of a file whose bytes are not UTF-8.
pub const NOT_UTF8: &str = "E0001";
/// The code of a file past [`SourceMap::MAX_FILE_BYTES`].
pub const TOO_LARGE: &str = "E0002";

/// One loaded file.
#[derive(Clone, Debug)]
pub struct SourceFile {
    pub path: String,
    pub text: String,
    line_starts: Vec<u32>,
    /// Empty for an all-ASCII text, where a column is a byte count. Otherwise, for every
    /// [`COLUMN_BLOCK`] bytes, what the text before that block holds beyond one byte per
    /// column: its UTF-8 continuation bytes, and its four-byte characters (each is two UTF-16
    /// units). A column is then counted from the nearest block, not from its line's start,
    /// which on a multi-megabyte line would make every position cost a scan of the line.
    wide: Vec<Wide>,
}

/// Bytes per entry of a file's column index.
const COLUMN_BLOCK: usize = 256;

/// Counts of the bytes before a place in a text: UTF-8 continuation bytes, and the first
/// bytes of four-byte characters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Wide {
    continuation: u32,
    four_byte: u32,
}

impl Wide {
    fn of(bytes: &[u8]) -> Wide {
        Wide {
            continuation: bytes.iter().filter(|&&b| b & 0xC0 == 0x80).count() as u32,
            four_byte: bytes.iter().filter(|&&b| b >= 0xF0).count() as u32,
        }
    }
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
        let mut wide = Vec::new();
        if !text.is_ascii() {
            let mut at = Wide::default();
            wide.reserve(text.len() / COLUMN_BLOCK + 1);
            wide.push(at);
            for block in text.as_bytes().chunks(COLUMN_BLOCK) {
                let w = Wide::of(block);
                at.continuation += w.continuation;
                at.four_byte += w.four_byte;
                wide.push(at);
            }
        }
        SourceFile {
            path: path.into(),
            text,
            line_starts,
            wide,
        }
    }

    /// The counts of [`Wide`] for the text before byte `offset` (at most the text's length).
    fn wide_before(&self, offset: usize) -> Wide {
        let Some(&at) = self.wide.get(offset / COLUMN_BLOCK) else {
            return Wide::default();
        };
        let rest = Wide::of(&self.text.as_bytes()[offset / COLUMN_BLOCK * COLUMN_BLOCK..offset]);
        Wide {
            continuation: at.continuation + rest.continuation,
            four_byte: at.four_byte + rest.four_byte,
        }
    }

    /// Characters and UTF-16 units of the text between char boundaries `from` and `to`.
    fn columns(&self, from: usize, to: usize) -> (u32, u32) {
        let (a, b) = (self.wide_before(from), self.wide_before(to));
        let chars = (to - from) as u32 - (b.continuation - a.continuation);
        (chars, chars + (b.four_byte - a.four_byte))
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
            character: self.columns(start, offset).0,
        }
    }

    /// Line and column (in UTF-16 code units, as LSP counts them) of a byte offset.
    pub fn position_utf16(&self, offset: usize) -> Position {
        let offset = self.clamp_to_char(offset);
        let line = self.line_of(offset);
        let start = self.line_starts[line] as usize;
        Position {
            line: line as u32,
            character: self.columns(start, offset).1,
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
        // Whole blocks are skipped: from the last block start on the line at or before the
        // position (moved back to a char boundary), the rest is a scan of one block.
        let first = start / COLUMN_BLOCK + 1;
        let (mut lo, mut hi) = (first, end.div_ceil(COLUMN_BLOCK).max(first));
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            let at = self.clamp_to_char(mid * COLUMN_BLOCK);
            if self.columns(start, at).1 <= pos.character {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        let from = if lo > first {
            self.clamp_to_char((lo - 1) * COLUMN_BLOCK)
        } else {
            start
        };
        let mut units = self.columns(start, from).1;
        for (i, ch) in self.text[from..end].char_indices() {
            if units >= pos.character || ch == '\n' {
                return from + i;
            }
            units += ch.len_utf16() as u32;
        }
        end
    }

    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }
}

/// Reads at most [`SourceMap::MAX_FILE_BYTES`] + 1 bytes of the file at `path`: enough for
/// [`SourceMap::add_bytes`] to refuse a larger file by its size, without memory growing with
/// a file that never ends (`/dev/zero`). With `regular_only`, anything but a regular file
/// (after symbolic links) is refused before it is opened: opening a FIFO waits for a writer,
/// and a device may never end. Files named inside other files are read that way; a file
/// given on the command line may be a pipe.
pub fn read_source(path: &std::path::Path, regular_only: bool) -> std::io::Result<Vec<u8>> {
    read_bounded(path, SourceMap::MAX_FILE_BYTES, regular_only)
}

/// [`read_source`] with another limit: at most `limit` + 1 bytes are read, and a result
/// longer than `limit` means the file is larger.
pub fn read_bounded(
    path: &std::path::Path,
    limit: usize,
    regular_only: bool,
) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    if regular_only && !std::fs::metadata(path)?.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    let file = std::fs::File::open(path)?;
    let mut out = Vec::new();
    file.take(limit as u64 + 1).read_to_end(&mut out)?;
    Ok(out)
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
                TOO_LARGE,
                format!(
                    "file is too large: more than {} MiB",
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
                    NOT_UTF8,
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

    /// Texts of many lines, short and long, of ASCII and of one- to four-byte characters.
    fn texts() -> Vec<String> {
        let pieces = ["a", "é", "€", "😀", "\n", "\r\n", " ", "𝄞x", "ß\n"];
        let mut state = 0x2545_f491_u32;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state
        };
        let mut out = vec![String::new(), "abc".into(), "a\nb\n".into()];
        for len in [1, 7, 300, 1_000, 5_000] {
            for _ in 0..6 {
                // Runs of one piece, so that lines are long and blocks change kind.
                let mut t = String::new();
                while t.len() < len {
                    let p = pieces[next() as usize % pieces.len()];
                    for _ in 0..next() % 200 {
                        t.push_str(p);
                    }
                }
                out.push(t);
            }
        }
        out
    }

    #[test]
    fn positions_count_characters_and_utf16_units_from_the_line_start() {
        for text in texts() {
            let f = SourceFile::new("f", text.clone());
            for offset in 0..=text.len() + 2 {
                let at = f.clamp_to_char(offset);
                let line = f.line_of(at);
                let start = f.line_starts[line] as usize;
                let expect = |character| Position {
                    line: line as u32,
                    character,
                };
                let chars = text[start..at].chars().count() as u32;
                let units = text[start..at].encode_utf16().count() as u32;
                assert_eq!(f.position(offset), expect(chars), "{text:?} at {offset}");
                assert_eq!(
                    f.position_utf16(offset),
                    expect(units),
                    "{text:?} at {offset}"
                );
            }
        }
    }

    #[test]
    fn utf16_positions_map_back_to_offsets() {
        // What a scan of the line gives: the first char boundary at or past the position,
        // and the line's end (before its `\n`) for a position past it.
        let scan = |f: &SourceFile, pos: Position| -> usize {
            let Some(&start) = f.line_starts.get(pos.line as usize) else {
                return f.text.len();
            };
            let start = start as usize;
            let mut units = 0;
            for (i, ch) in f.text[start..].char_indices() {
                if units >= pos.character || ch == '\n' {
                    return start + i;
                }
                units += ch.len_utf16() as u32;
            }
            f.text.len()
        };
        for text in texts() {
            let f = SourceFile::new("f", text.clone());
            for line in 0..f.line_count() as u32 + 1 {
                let len = f.line_range(line as usize).len() as u32;
                for character in (0..len + 3).chain([u32::MAX]) {
                    let pos = Position { line, character };
                    assert_eq!(f.offset_utf16(pos), scan(&f, pos), "{text:?} at {pos:?}");
                }
            }
            for offset in 0..=text.len() {
                if text.is_char_boundary(offset) {
                    assert_eq!(f.offset_utf16(f.position_utf16(offset)), offset);
                }
            }
        }
    }
}
