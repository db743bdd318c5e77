//! Feeds arbitrary bytes through the whole `.ctask` front end: `check_with_names` (the
//! check and its table of names, whose occurrences must lie in their files) with a loader that
//! serves the same bytes as any imported `.ctask`, URDF or PDDL file (so imports, the URDF
//! reader and embedded PDDL see fuzzed input too), then the lossily decoded text through
//! the parser (batched, in pieces, with its work divided among runs, and item by item, which
//! must agree) and the lexer. Any
//! panic, stack overflow, span outside its file, or difference between the parses is a bug.

#![no_main]

use ctask_check::ctask::{SourceLoader, check_with_names};
use ctask_syntax::{Diagnostic, FileId, SourceMap};
use libfuzzer_sys::fuzz_target;

struct Echo<'a>(&'a [u8]);

impl SourceLoader for Echo<'_> {
    fn load(&mut self, _from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        if path.len() % 5 == 0 {
            return Err("not found".into());
        }
        Ok((path.to_string(), self.0.to_vec()))
    }
}

fn check_spans(sources: &SourceMap, diags: &[Diagnostic]) {
    for d in diags {
        let len = sources.get(d.span.file).text.len();
        assert!(d.span.start <= d.span.end && d.span.end as usize <= len, "span {:?} outside 0..{len}: {}", d.span, d.message);
        for l in &d.labels {
            let len = sources.get(l.span.file).text.len();
            assert!(l.span.start <= l.span.end && l.span.end as usize <= len, "label {:?} outside 0..{len}", l.span);
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut sources = SourceMap::new();
    let checked = check_with_names(&mut sources, "fuzz.ctask", data, &mut Echo(data), &|| false)
        .expect("never cancelled");
    check_spans(&sources, &checked.diagnostics);
    for o in &checked.names.occurrences {
        let len = sources.get(o.span.file).text.len();
        assert!(o.span.start <= o.span.end && o.span.end as usize <= len, "name {:?} outside 0..{len}", o.span);
    }

    let text = String::from_utf8_lossy(data);
    let (module, diags) = ctask_syntax::ctask::parse(FileId(0), &text);
    // Items of one kind are parsed in runs with one grammar call; that must change nothing.
    let alone = ctask_syntax::ctask::parse_one_by_one(FileId(0), &text);
    assert!(alone.0 == module && alone.1 == diags, "the batched parse differs");
    // Long lists may be parsed in pieces; with places to cut every few bytes, any list is.
    let cut = (data.len() % 7 + 1) * 3;
    let pieces = ctask_syntax::ctask::parse_in_pieces(FileId(0), &text, cut, 2 + data.len() % 3);
    assert!(pieces == alone, "the parse in pieces differs");
    // Threads that take work from each other may divide it anywhere.
    let a = data.iter().fold(0usize, |h, &b| h.wrapping_mul(31).wrapping_add(b as usize));
    let cuts = [a % 16, a % 16 + 1 + (a >> 8) % 16];
    let divided = ctask_syntax::ctask::parse_divided(FileId(0), &text, cut, &cuts);
    assert!(divided == alone, "the divided parse differs");
    let mut sources = SourceMap::new();
    sources.add("fuzz.ctask", text.clone().into_owned());
    check_spans(&sources, &diags);
    for t in ctask_syntax::ctask::tokenize(FileId(0), &text) {
        assert!(t.span.start <= t.span.end && t.span.end as usize <= text.len());
    }
});
