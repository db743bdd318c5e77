//! Annotated fixtures, shared by the PDDL and the `.ctask` fixture tests: a fixture's
//! expected diagnostics are comment lines under the line they concern, carets or an
//! explicit `@start..end` marking the columns, then the code and a part of the message
//! (the conventions are in `tests/fixtures/{pddl,ctask}/README.md`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use ctask_syntax::{Diagnostic, SourceMap};

/// Where a diagnostic's primary span starts: code, zero-based line, and the character
/// columns on that line (a span running past the line end is cut at the line end).
pub type Key = (&'static str, usize, usize, usize);

#[derive(Debug)]
pub struct Expected {
    pub code: String,
    pub line: usize,
    pub cols: (usize, usize),
    pub text: String,
    /// The 1-based line of the annotation itself, for messages.
    pub at: usize,
}

/// How annotation lines start (all of one width), and the one the failures suggest.
#[derive(Clone, Copy)]
pub struct Markers {
    pub starts: &'static [&'static str],
}

impl Markers {
    fn width(self) -> usize {
        self.starts[0].chars().count()
    }
}

/// Reads the annotations of a fixture. Each annotates the nearest preceding line that is
/// not an annotation.
pub fn annotations(text: &str, m: Markers) -> Result<Vec<Expected>, String> {
    let mut out = Vec::new();
    let mut target: Option<usize> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if !m.starts.iter().any(|s| trimmed.starts_with(s)) {
            target = Some(i);
            continue;
        }
        let target =
            target.ok_or_else(|| format!("line {}: an annotation needs a line above it", i + 1))?;
        let chars: Vec<char> = line.chars().collect();
        let prefix = chars.len() - trimmed.chars().count() + m.width();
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

pub fn key(sources: &SourceMap, d: &Diagnostic) -> Key {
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
pub fn as_annotation(k: &Key, d: &Diagnostic, m: Markers) -> String {
    let (code, line, a, b) = *k;
    let w = m.width();
    let marker = if b > a && a >= w {
        format!("{}{}", " ".repeat(a - w), "^".repeat(b - a))
    } else {
        format!(" @{a}..{b}")
    };
    format!(
        "after line {}: {}{marker} {code} {}",
        line + 1,
        m.starts[0],
        d.message
    )
}

/// What differs between the annotations and the diagnostics reported, one line each.
pub fn compare<'d>(
    sources: &SourceMap,
    expected: &[Expected],
    diagnostics: impl IntoIterator<Item = &'d Diagnostic>,
    m: Markers,
) -> Vec<String> {
    let mut problems = Vec::new();
    let mut actual: BTreeMap<Key, &Diagnostic> = BTreeMap::new();
    for d in diagnostics {
        let k = key(sources, d);
        if actual.insert(k, d).is_some() {
            problems.push(format!(
                "two diagnostics at the same place: {}",
                as_annotation(&k, d, m)
            ));
        }
    }
    let mut matched = BTreeSet::new();
    for e in expected {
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
            problems.push(format!("unexpected diagnostic {}", as_annotation(k, d, m)));
        }
    }
    problems
}

/// Checks every file with extension `ext` in `dir` by `check`, and fails with every
/// fixture's problems at once.
pub fn run_all(dir: &Path, ext: &str, check: impl Fn(&Path) -> Result<(), String>) {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{} is part of the repository: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no fixtures in {}", dir.display());
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| check(f).err().map(|e| format!("{}:\n  {e}", f.display())))
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} fixtures failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
    eprintln!("{} fixtures in {} passed", files.len(), dir.display());
}
