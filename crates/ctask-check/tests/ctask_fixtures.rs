//! Fixture tests for the `.ctask` checker: every file under `tests/fixtures/ctask/{ok,err}`
//! is checked, and its diagnostics must be exactly the ones annotated in the file with
//! `//~` comments (the convention is in `tests/fixtures/ctask/README.md`). Files the
//! fixtures import or name (URDF, PDDL) are served from the fixture folder by a
//! `MemoryLoader`, so the checker itself does no IO.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use ctask_check::ctask::{MemoryLoader, check};
use ctask_syntax::{Diagnostic, SourceMap, has_errors};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/ctask");

/// Where a diagnostic's primary span starts: code, zero-based line, character columns.
type Key = (&'static str, usize, usize, usize);

#[derive(Debug)]
struct Expected {
    code: String,
    line: usize,
    cols: (usize, usize),
    text: String,
    at: usize,
}

/// Reads the `//~` annotations of a fixture; each annotates the nearest line above it that
/// is not an annotation.
fn annotations(text: &str) -> Result<Vec<Expected>, String> {
    let mut out = Vec::new();
    let mut target: Option<usize> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        // Inside embedded PDDL, an annotation is a PDDL comment: `;;~`, as wide as `//~`.
        if !(trimmed.starts_with("//~") || trimmed.starts_with(";;~")) {
            target = Some(i);
            continue;
        }
        let target =
            target.ok_or_else(|| format!("line {}: an annotation needs a line above it", i + 1))?;
        let chars: Vec<char> = line.chars().collect();
        let prefix = chars.len() - trimmed.chars().count() + 3;
        let body: String = chars[prefix..].iter().collect();
        let body_trim = body.trim_start();
        let body_col = prefix + (body.chars().count() - body_trim.chars().count());
        let (cols, after) = if let Some(explicit) = body_trim.strip_prefix('@') {
            let (range, after) = explicit.split_once(' ').unwrap_or((explicit, ""));
            let (a, b) = range
                .split_once("..")
                .ok_or_else(|| format!("line {}: `@` needs `start..end`", i + 1))?;
            let a: usize = a
                .parse()
                .map_err(|_| format!("line {}: bad column", i + 1))?;
            let b: usize = b
                .parse()
                .map_err(|_| format!("line {}: bad column", i + 1))?;
            ((a, b), after)
        } else if body_trim.starts_with('^') {
            let n = body_trim.chars().take_while(|&c| c == '^').count();
            ((body_col, body_col + n), &body_trim[n..])
        } else {
            return Err(format!(
                "line {}: an annotation starts with `^` carets or `@start..end`",
                i + 1
            ));
        };
        let after = after.trim();
        let (code, text) = after.split_once(' ').unwrap_or((after, ""));
        if code.is_empty() {
            return Err(format!("line {}: the annotation names no code", i + 1));
        }
        out.push(Expected {
            code: code.to_string(),
            line: target,
            cols,
            text: text.trim().to_string(),
            at: i + 1,
        });
    }
    Ok(out)
}

fn key(sources: &SourceMap, d: &Diagnostic) -> Key {
    let f = sources.get(d.span.file);
    let start = f.position(d.span.start as usize);
    let end = f.position(d.span.end as usize);
    let end_col = if end.line == start.line {
        end.character as usize
    } else {
        let line_start = f.text[..d.span.start as usize]
            .rfind('\n')
            .map_or(0, |p| p + 1);
        let line_end = f.text[line_start..]
            .find('\n')
            .map_or(f.text.len(), |p| line_start + p);
        f.text[line_start..line_end].chars().count()
    };
    (
        d.code,
        start.line as usize,
        start.character as usize,
        end_col,
    )
}

fn as_annotation(k: &Key, d: &Diagnostic) -> String {
    let (code, line, a, b) = *k;
    let marker = if b > a && a >= 3 {
        format!("{}{}", " ".repeat(a - 3), "^".repeat(b - a))
    } else {
        format!(" @{a}..{b}")
    };
    format!("after line {}: //~{marker} {code} {}", line + 1, d.message)
}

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
    let expected = annotations(&text)?;
    let rel = path
        .strip_prefix(FIXTURES)
        .map_err(|_| "outside the fixture folder".to_string())?
        .to_string_lossy()
        .into_owned();
    let mut sources = SourceMap::new();
    let mut loader = loader.clone();
    let checked = check(&mut sources, &rel, &bytes, &mut loader);
    let mut problems = Vec::new();
    let mut actual: BTreeMap<Key, &Diagnostic> = BTreeMap::new();
    for d in &checked.diagnostics {
        if d.span.file != ctask_syntax::FileId(0) {
            problems.push(format!(
                "a diagnostic in another file ({}): {} {}",
                sources.get(d.span.file).path,
                d.code,
                d.message
            ));
            continue;
        }
        let k = key(&sources, d);
        if actual.insert(k, d).is_some() {
            problems.push(format!(
                "two diagnostics at the same place: {}",
                as_annotation(&k, d)
            ));
        }
    }
    let mut matched = BTreeSet::new();
    for e in &expected {
        let k = actual
            .keys()
            .find(|(c, l, a, b)| *c == e.code && *l == e.line && (*a, *b) == e.cols)
            .copied();
        match k {
            Some(k) => {
                matched.insert(k);
                let d = actual[&k];
                if !d.message.contains(&e.text) {
                    problems.push(format!(
                        "line {}: the {} message `{}` does not contain `{}`",
                        e.at, e.code, d.message, e.text
                    ));
                }
            }
            None => problems.push(format!(
                "line {}: expected {} at line {} columns {}..{} (`{}`), but it was not reported",
                e.at,
                e.code,
                e.line + 1,
                e.cols.0,
                e.cols.1,
                e.text
            )),
        }
    }
    for (k, d) in &actual {
        if !matched.contains(k) {
            problems.push(format!("unexpected diagnostic {}", as_annotation(k, d)));
        }
    }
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
    let dir = Path::new(FIXTURES).join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{} is part of the repository: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ctask"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no fixtures in {kind}/");
    let l = loader();
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| {
            check_fixture(f, kind == "ok", &l)
                .err()
                .map(|e| format!("{}:\n  {e}", f.display()))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} fixtures failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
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
    let a = annotations(text).expect("well-formed");
    assert_eq!(a.len(), 2);
    assert_eq!(
        (a[0].line, a[0].cols, a[0].code.as_str()),
        (0, (15, 18), "C0101")
    );
    assert_eq!((a[1].line, a[1].cols), (0, (0, 4)));
    assert!(annotations("//~ ^ X").is_err());
}
