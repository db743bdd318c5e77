//! The checks of the `pddl_parse` fuzz target (its body, `fuzz/checks/pddl_parse.rs`, is
//! shared with the target), run in the normal test suite: over every input that ever made the target fail, and over the
//! fixtures, which are also the fuzzer's seed corpus.

use std::path::Path;

#[path = "../../../fuzz/checks/pddl_parse.rs"]
mod target;

use target::run_target;

/// Inputs that crashed the fuzz target, each with what it exposed. The fuzzer has found
/// none so far (see `fuzz/README.md`); a new finding is added here after it is fixed.
const REGRESSIONS: &[(&str, &[u8])] = &[];

#[test]
fn inputs_that_crashed_the_fuzzer() {
    for (what, input) in REGRESSIONS {
        eprintln!("regression: {what}");
        run_target(input);
    }
}

#[test]
fn the_fuzz_target_on_its_seed_corpus() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/pddl");
    let mut n = 0;
    for kind in ["ok", "err"] {
        let dir =
            std::fs::read_dir(root.join(kind)).expect("the fixtures are part of the repository");
        for f in dir.flatten() {
            let bytes = std::fs::read(f.path()).expect("readable");
            run_target(&bytes);
            // The whole file as the domain and as the problem, too: the halves rarely parse.
            let mut doubled = bytes.clone();
            doubled.extend_from_slice(&bytes);
            run_target(&doubled);
            n += 1;
        }
    }
    assert!(n > 0);
}
