//! Fixture tests: every file under `tests/fixtures/pddl/{ok,err}` is loaded as one input
//! holding a domain and a problem, and its diagnostics must be exactly the ones annotated in
//! the file. The annotation convention is described in `tests/fixtures/pddl/README.md`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ctask_check::pddl::load_files;
use ctask_syntax::{Diagnostic, SourceMap};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/pddl");

/// Where a diagnostic's primary span starts, as a zero-based line and a character-column
/// range on that line (a span running past the line end is cut at the line end).
type Key = (&'static str, usize, usize, usize);

#[derive(Debug)]
struct Expected {
    code: String,
    line: usize,
    cols: (usize, usize),
    text: String,
    /// The 1-based line of the annotation itself, for messages.
    at: usize,
}

/// Reads the annotations of a fixture. Each `;~` line annotates the nearest preceding line
/// that is not an annotation.
fn annotations(text: &str) -> Result<Vec<Expected>, String> {
    let mut out = Vec::new();
    let mut target: Option<usize> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let Some(_) = trimmed.strip_prefix(";~") else {
            target = Some(i);
            continue;
        };
        let target =
            target.ok_or_else(|| format!("line {}: an annotation needs a line above it", i + 1))?;
        let chars: Vec<char> = line.chars().collect();
        let prefix = chars.len() - trimmed.chars().count() + 2;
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
                .map_err(|_| format!("line {}: bad column `{a}`", i + 1))?;
            let b: usize = b
                .parse()
                .map_err(|_| format!("line {}: bad column `{b}`", i + 1))?;
            ((a, b), after)
        } else if body_trim.starts_with('^') {
            let n = body_trim.chars().take_while(|&c| c == '^').count();
            let after: &str = &body_trim[n..];
            ((body_col, body_col + n), after)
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

/// Writes a diagnostic as the annotation that would expect it, to make failures easy to fix.
fn as_annotation(k: &Key, d: &Diagnostic) -> String {
    let (code, line, a, b) = *k;
    let marker = if b > a && a >= 2 {
        format!("{}{}", " ".repeat(a - 2), "^".repeat(b - a))
    } else {
        format!(" @{a}..{b}")
    };
    format!("after line {}: ;~{marker} {code} {}", line + 1, d.message)
}

fn check_file(path: &Path, must_plan: bool) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    let text = String::from_utf8_lossy(&bytes);
    let expected = annotations(&text)?;
    let mut sources = SourceMap::new();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (task, diags) = load_files(&mut sources, &[(&name, &bytes)]);
    let mut actual: BTreeMap<Key, &Diagnostic> = BTreeMap::new();
    let mut problems = Vec::new();
    for d in &diags {
        if actual.insert(key(&sources, d), d).is_some() {
            problems.push(format!(
                "two diagnostics at the same place: {}",
                as_annotation(&key(&sources, d), d)
            ));
        }
    }
    let mut matched = std::collections::BTreeSet::new();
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

fn fixtures(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(FIXTURES).join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| {
            panic!(
                "the fixture folder {} is part of the repository: {e}",
                dir.display()
            )
        })
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "pddl"))
        .collect();
    files.sort();
    files
}

fn run(kind: &str, must_plan: bool) {
    let files = fixtures(kind);
    assert!(!files.is_empty(), "no fixtures in {kind}/");
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| {
            check_file(f, must_plan)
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
    eprintln!("{} {kind} fixtures passed", files.len());
}

#[test]
fn ok_fixtures_lower_with_only_the_annotated_diagnostics() {
    run("ok", true);
}

#[test]
fn err_fixtures_report_exactly_the_annotated_diagnostics() {
    run("err", false);
}

#[test]
fn annotations_are_read_as_documented() {
    let text = "(define (domain d)\n;~        ^^^^^^ X0001 a message\n;~ @0..1 X0002\n  (p)\n  ;~^^^ X0003 three";
    let a = annotations(text).expect("well-formed");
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
        annotations(";~ ^ X").is_err(),
        "an annotation on the first line has no target"
    );
}
