//! The body of the `pddl_parse` fuzz target, which the test suite also runs
//! (`crates/ctask-check/tests/fuzz_regressions.rs`): the first half of the input is the
//! domain file and the second half the problem file. The loader refuses non-UTF-8 bytes, so
//! the same halves are also parsed as (lossily decoded) text, to reach the parser and
//! checker with every input. Any panic, stack overflow or span outside its file is a bug.

#[path = "spans.rs"]
mod spans;

use ctask_check::pddl::{load_task, lower, parse_plan};
use ctask_syntax::SourceMap;
use ctask_syntax::pddl::{PddlItem, parse_pddl};
use spans::check_spans;

pub fn run_target(data: &[u8]) {
    let (domain, problem) = data.split_at(data.len() / 2);

    let mut sources = SourceMap::new();
    let (task, diags) = load_task(
        &mut sources,
        ("domain.pddl", domain),
        ("problem.pddl", problem),
    );
    check_spans(&sources, &diags);
    if let Some(task) = &task {
        // The problem text doubles as a plan file: it exercises the plan reader's recovery.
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
        // An odd sub-range, to exercise parsing embedded PDDL.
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
