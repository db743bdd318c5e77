//! The checks of the `ctask_check` fuzz target (`fuzz/fuzz_targets/ctask_check.rs`), run in
//! the normal test suite over the inputs that ever made it fail and over its seed corpus
//! (the examples and the fixtures).

use std::path::Path;

use ctask_check::ctask::{SourceLoader, check_with_names};
use ctask_syntax::{Diagnostic, FileId, SourceMap};

/// Inputs that made the fuzz target fail, each with what it exposed (the findings of
/// earlier runs, see `fuzz/README.md`, were found by the bad-input tests first).
const REGRESSIONS: &[(&str, &[u8])] = &[(
    "a comment opened inside an unclosed goal, after a stray `}`: the goal's text once ran \
     into the comment",
    b"}task t in l = plan e goal (//)\n\ntask t2 in l=p()\n",
)];

/// Serves the input itself as every file it names, as the fuzz target does.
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
        for s in std::iter::once(d.span).chain(d.labels.iter().map(|l| l.span)) {
            let len = sources.get(s.file).text.len();
            assert!(
                s.start <= s.end && s.end as usize <= len,
                "span {s:?} outside 0..{len}: {} {}",
                d.code,
                d.message
            );
        }
    }
}

/// The body of the fuzz target.
fn run_target(data: &[u8]) {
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

#[test]
fn past_fuzz_findings_stay_fixed() {
    for (what, input) in REGRESSIONS {
        eprintln!("{what}");
        run_target(input);
    }
}

#[test]
fn the_seed_corpus_passes_the_target() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut n = 0;
    for dir in [
        "examples",
        "tests/fixtures/ctask/ok",
        "tests/fixtures/ctask/err",
        "tests/fixtures/ctask/support",
    ] {
        for e in std::fs::read_dir(root.join(dir)).expect("part of the repository") {
            let p = e.expect("a readable entry").path();
            if p.is_file() {
                run_target(&std::fs::read(&p).expect("readable"));
                n += 1;
            }
        }
    }
    assert!(n > 20, "{n} seed files");
}
