//! The checks of the `ctask_check` fuzz target (its body, `fuzz/checks/ctask_check.rs`, is
//! shared with the target), run in the normal test suite over the inputs that ever made it fail and over its seed corpus
//! (the examples and the fixtures).

use std::path::Path;

#[path = "../../../fuzz/checks/ctask_check.rs"]
mod target;

use target::run_target;

/// Inputs that made the fuzz target fail, each with what it exposed (the findings of
/// earlier runs, see `fuzz/README.md`, were found by the bad-input tests first).
const REGRESSIONS: &[(&str, &[u8])] = &[(
    "a comment opened inside an unclosed goal, after a stray `}`: the goal's text once ran \
     into the comment",
    b"}task t in l = plan e goal (//)\n\ntask t2 in l=p()\n",
)];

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
