//! What the query tests share: examples read and analysed as the editor server does.

#![allow(dead_code)]

use ctask_ide::{Analysis, SourceLoader, analyze};

/// Reads files relative to the file naming them, as the editor server does.
pub struct Fs;

impl SourceLoader for Fs {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        let full = ctask_check::ctask::join_relative(from, path);
        std::fs::read(&full)
            .map(|b| (full, b))
            .map_err(|e| e.to_string())
    }
}

/// The text of a shipped example and its analysis.
pub fn example(name: &str) -> (String, Analysis) {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("the example exists");
    let a = analyze(&path, &text, &mut Fs);
    (text, a)
}

/// The byte offset of the `nth` occurrence of `needle`, plus `inside` bytes.
pub fn at(text: &str, needle: &str, nth: usize, inside: usize) -> usize {
    text.match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("{needle:?} occurs {nth} times"))
        .0
        + inside
}
