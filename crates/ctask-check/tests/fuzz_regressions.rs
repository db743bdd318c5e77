//! The checks of the `pddl_parse` fuzz target (`fuzz/fuzz_targets/pddl_parse.rs`), run in
//! the normal test suite: over every input that ever made the target fail, and over the
//! fixtures, which are also the fuzzer's seed corpus.

use std::path::Path;

use ctask_check::pddl::{load_task, lower, parse_plan};
use ctask_syntax::pddl::{PddlItem, parse_pddl};
use ctask_syntax::{Diagnostic, SourceMap};

/// Inputs that crashed the fuzz target, each with what it exposed. The fuzzer has found
/// none so far (see `fuzz/README.md`); a new finding is added here after it is fixed.
const REGRESSIONS: &[(&str, &[u8])] = &[];

fn check_spans(sources: &SourceMap, diags: &[Diagnostic]) {
    for d in diags {
        let len = sources.get(d.span.file).text.len();
        assert!(
            d.span.start <= d.span.end && d.span.end as usize <= len,
            "span {:?} outside 0..{len}",
            d.span
        );
        for l in &d.labels {
            let len = sources.get(l.span.file).text.len();
            assert!(
                l.span.start <= l.span.end && l.span.end as usize <= len,
                "label {:?} outside 0..{len}",
                l.span
            );
        }
    }
}

/// The body of the fuzz target.
fn run_target(data: &[u8]) {
    let (domain, problem) = data.split_at(data.len() / 2);

    let mut sources = SourceMap::new();
    let (task, diags) = load_task(
        &mut sources,
        ("domain.pddl", domain),
        ("problem.pddl", problem),
    );
    check_spans(&sources, &diags);
    if let Some(task) = &task {
        let text = String::from_utf8_lossy(problem).into_owned();
        let file = sources.add("plan.txt", text.clone());
        let (_, diags) = parse_plan(file, &text, task);
        check_spans(&sources, &diags);
    }

    let mut sources = SourceMap::new();
    let d = sources.add("domain.pddl", String::from_utf8_lossy(domain).into_owned());
    let p = sources.add(
        "problem.pddl",
        String::from_utf8_lossy(problem).into_owned(),
    );
    let (mut items, mut diags) = {
        let text = &sources.get(d).text;
        parse_pddl(d, text, 0..text.len())
    };
    let (more, more_diags) = {
        let text = &sources.get(p).text;
        parse_pddl(p, text, text.len() / 7..text.len())
    };
    items.extend(more);
    diags.extend(more_diags);
    check_spans(&sources, &diags);
    let domain = items.iter().find_map(|i| match i {
        PddlItem::Domain(d) => Some(d),
        PddlItem::Problem(_) => None,
    });
    let problem = items.iter().find_map(|i| match i {
        PddlItem::Problem(p) => Some(p),
        PddlItem::Domain(_) => None,
    });
    if let (Some(domain), Some(problem)) = (domain, problem) {
        let (_, diags) = lower(domain, problem);
        check_spans(&sources, &diags);
    }
}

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
