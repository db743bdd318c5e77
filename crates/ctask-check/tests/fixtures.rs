//! Fixture tests: every file under `tests/fixtures/pddl/{ok,err}` is loaded as one input
//! holding a domain and a problem, and its diagnostics must be exactly the ones annotated in
//! the file. The annotation convention is described in `tests/fixtures/pddl/README.md`.

#[path = "support/annotated.rs"]
mod annotated;

use std::path::Path;

use annotated::{Markers, annotations, compare, run_all};
use ctask_check::pddl::load_files;
use ctask_syntax::SourceMap;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/pddl");
const MARKERS: Markers = Markers { starts: &[";~"] };

fn check_file(path: &Path, must_plan: bool) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    let text = String::from_utf8_lossy(&bytes);
    let expected = annotations(&text, MARKERS)?;
    let mut sources = SourceMap::new();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (task, diags) = load_files(&mut sources, &[(&name, &bytes)]);
    let mut problems = compare(&sources, &expected, &diags, MARKERS);
    if must_plan && task.is_none() {
        problems.push("an `ok` fixture must lower to a task".to_string());
    }
    if !must_plan && expected.is_empty() {
        problems.push("an `err` fixture needs at least one annotation".to_string());
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n  "))
    }
}

#[test]
fn ok_fixtures_lower_with_only_the_annotated_diagnostics() {
    run_all(&Path::new(FIXTURES).join("ok"), "pddl", |f| {
        check_file(f, true)
    });
}

#[test]
fn err_fixtures_report_exactly_the_annotated_diagnostics() {
    run_all(&Path::new(FIXTURES).join("err"), "pddl", |f| {
        check_file(f, false)
    });
}

#[test]
fn annotations_are_read_as_documented() {
    let text = "(define (domain d)\n;~        ^^^^^^ X0001 a message\n;~ @0..1 X0002\n  (p)\n  ;~^^^ X0003 three";
    let a = annotations(text, MARKERS).expect("well-formed");
    assert_eq!(a.len(), 3);
    assert_eq!(
        (a[0].code.as_str(), a[0].line, a[0].cols, a[0].text.as_str()),
        ("X0001", 0, (10, 16), "a message")
    );
    assert_eq!(
        (a[1].code.as_str(), a[1].line, a[1].cols),
        ("X0002", 0, (0, 1))
    );
    assert_eq!((a[2].line, a[2].cols), (3, (4, 7)));
    assert!(
        annotations(";~ ^ X", MARKERS).is_err(),
        "an annotation on the first line has no target"
    );
}
