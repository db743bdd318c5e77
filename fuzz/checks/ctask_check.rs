//! The body of the `ctask_check` fuzz target, which the test suite also runs
//! (`crates/ctask-check/tests/ctask_fuzz_regressions.rs`): `check_with_names` (the check and
//! its table of names, whose occurrences must lie in their files) with a loader that serves
//! the same bytes as any imported `.ctask`, URDF or PDDL file (so imports, the URDF reader
//! and embedded PDDL see fuzzed input too), then the lossily decoded text through the
//! parser and the lexer. Any panic, stack overflow or span outside its file is a bug.

#[path = "spans.rs"]
mod spans;

use ctask_check::ctask::{SourceLoader, check_with_names};
use ctask_syntax::{FileId, SourceMap};
use spans::check_spans;

/// Serves the input itself as every file it names.
struct Echo<'a>(&'a [u8]);

impl SourceLoader for Echo<'_> {
    fn load(&mut self, _from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        if path.len().is_multiple_of(5) {
            return Err("not found".into());
        }
        Ok((path.to_string(), self.0.to_vec()))
    }
}

pub fn run_target(data: &[u8]) {
    let mut sources = SourceMap::new();
    let checked = check_with_names(&mut sources, "fuzz.ctask", data, &mut Echo(data), &|| false)
        .expect("never cancelled");
    check_spans(&sources, &checked.diagnostics);
    for o in &checked.names.occurrences {
        let len = sources.get(o.span.file).text.len();
        assert!(
            o.span.start <= o.span.end && o.span.end as usize <= len,
            "name {:?} outside 0..{len}",
            o.span
        );
    }
    let text = String::from_utf8_lossy(data);
    let (_, diags) = ctask_syntax::ctask::parse(FileId(0), &text);
    let mut sources = SourceMap::new();
    sources.add("fuzz.ctask", text.clone().into_owned());
    check_spans(&sources, &diags);
    for t in ctask_syntax::ctask::tokenize(FileId(0), &text) {
        assert!(t.span.start <= t.span.end && t.span.end as usize <= text.len());
    }
}
