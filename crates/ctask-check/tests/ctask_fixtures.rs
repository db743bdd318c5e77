//! Fixture tests for the `.ctask` checker: every file under `tests/fixtures/ctask/{ok,err}`
//! is checked, and its diagnostics must be exactly the ones annotated in the file with
//! `//~` comments (the convention is in `tests/fixtures/ctask/README.md`). Files the
//! fixtures import or name (URDF, PDDL) are served from the fixture folder by a
//! `MemoryLoader`, so the checker itself does no IO.

#[path = "support/annotated.rs"]
mod annotated;

use std::path::{Path, PathBuf};

use annotated::{Markers, annotations, compare, run_all};
use ctask_check::ctask::{MemoryLoader, check};
use ctask_syntax::{SourceMap, has_errors};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/ctask");
/// Inside embedded PDDL, an annotation is a PDDL comment: `;;~`, as wide as `//~`.
const MARKERS: Markers = Markers {
    starts: &["//~", ";;~"],
};

/// Every file of the fixture folder, keyed by its path relative to it.
fn loader() -> MemoryLoader {
    let mut l = MemoryLoader::new();
    let mut stack = vec![PathBuf::from(FIXTURES)];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).expect("the fixture folder is part of the repository") {
            let p = e.expect("readable entry").path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p
                    .strip_prefix(FIXTURES)
                    .expect("under the fixture folder")
                    .to_string_lossy()
                    .into_owned();
                l.files
                    .insert(rel, std::fs::read(&p).expect("readable fixture"));
            }
        }
    }
    l
}

fn check_fixture(path: &Path, ok: bool, loader: &MemoryLoader) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    let text = String::from_utf8_lossy(&bytes);
    let expected = annotations(&text, MARKERS)?;
    let rel = path
        .strip_prefix(FIXTURES)
        .map_err(|_| "outside the fixture folder".to_string())?
        .to_string_lossy()
        .into_owned();
    let mut sources = SourceMap::new();
    let mut loader = loader.clone();
    let checked = check(&mut sources, &rel, &bytes, &mut loader);
    let (own, other): (Vec<_>, Vec<_>) = checked
        .diagnostics
        .iter()
        .partition(|d| d.span.file == ctask_syntax::FileId(0));
    let mut problems: Vec<String> = other
        .iter()
        .map(|d| {
            format!(
                "a diagnostic in another file ({}): {} {}",
                sources.get(d.span.file).path,
                d.code,
                d.message
            )
        })
        .collect();
    problems.extend(compare(&sources, &expected, own, MARKERS));
    if ok && has_errors(&checked.diagnostics) {
        problems.push("an `ok` fixture must check without errors".into());
    }
    if !ok && expected.is_empty() {
        problems.push("an `err` fixture needs at least one annotation".into());
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n  "))
    }
}

fn run(kind: &str) {
    let l = loader();
    run_all(&Path::new(FIXTURES).join(kind), "ctask", |f| {
        check_fixture(f, kind == "ok", &l)
    });
}

#[test]
fn ok_fixtures_check_with_only_the_annotated_warnings() {
    run("ok");
}

#[test]
fn err_fixtures_report_exactly_the_annotated_diagnostics() {
    run("err");
}

#[test]
fn annotations_are_read_as_documented() {
    let text = "task t in w = a()\n//~            ^^^ C0101 unknown\n//~ @0..4 C0801";
    let a = annotations(text, MARKERS).expect("well-formed");
    assert_eq!(a.len(), 2);
    assert_eq!(
        (a[0].line, a[0].cols, a[0].code.as_str()),
        (0, (15, 18), "C0101")
    );
    assert_eq!((a[1].line, a[1].cols), (0, (0, 4)));
    assert!(annotations("//~ ^ X", MARKERS).is_err());
}
