//! Diagnostics of the files the analysed file reads, where the editor shows them in the
//! analysed file: `ctask check` reports an imported file's errors in that file, which the
//! editor may not have open, so each string of the analysed file that names a file
//! (`import`, `urdf`, `pddl file`) also gets one diagnostic summing up the diagnostics of
//! the files it leads to, itself and through their own imports.

use ctask_syntax::ctask::{TokenKind, tokenize};
use ctask_syntax::pddl::hash::FastMap;
use ctask_syntax::{Diagnostic, FileId, Severity, SourceMap};

use crate::analysis::MAIN;
use ctask_check::ctask::names::Names;

/// The code of a diagnostic on a string naming a file whose diagnostics are elsewhere.
/// The checker never reports it; its own codes are `C00xx`–`C09xx`.
pub const IN_READ_FILE: &str = "E0001";

/// How many of a file's diagnostics one summary lists as related information.
const LISTED: usize = 20;

/// One diagnostic per string of the analysed file that leads to files with diagnostics:
/// an error when any of them is an error, else a warning (notes alone give none), with the
/// first message and every diagnostic (up to [`LISTED`]) as a label at its place.
pub fn import_diagnostics(
    sources: &SourceMap,
    names: &Names,
    diagnostics: &[Diagnostic],
) -> Vec<Diagnostic> {
    if diagnostics.iter().all(|d| d.span.file == MAIN) {
        return Vec::new();
    }
    let by_path: FastMap<&str, FileId> = sources
        .files()
        .map(|(id, f)| (f.path.as_str(), id))
        .collect();
    // The strings of the analysed file, by the file each names.
    let mut link: FastMap<FileId, usize> = FastMap::default();
    for (i, l) in names.file_links.iter().enumerate() {
        if let Some(&f) = by_path.get(l.target.as_str())
            && f != MAIN
        {
            link.entry(f).or_insert(i);
        }
    }
    // The file that first names each other file (strings of files the check read, joined
    // to their directory as the loader joins them).
    let mut parent: FastMap<FileId, FileId> = FastMap::default();
    for (g, file) in sources.files() {
        if g == MAIN || !file.path.ends_with(".ctask") {
            continue;
        }
        for t in tokenize(g, &file.text) {
            if t.kind != TokenKind::String {
                continue;
            }
            let lit = file.text.get(t.span.range()).unwrap_or("");
            let value = lit.trim_matches('"');
            let path = ctask_check::ctask::join_relative(&file.path, value);
            if let Some(&f) = by_path.get(path.as_str())
                && f != g
                && f != MAIN
            {
                parent.entry(f).or_insert(g);
            }
        }
    }
    let files = sources.files().count();
    let lead = |mut f: FileId| -> Option<usize> {
        for _ in 0..files {
            if let Some(&i) = link.get(&f) {
                return Some(i);
            }
            f = *parent.get(&f)?;
        }
        None
    };
    // The diagnostics behind each string, in the checker's order.
    let mut behind: Vec<Vec<&Diagnostic>> = vec![Vec::new(); names.file_links.len()];
    for d in diagnostics {
        if d.span.file != MAIN
            && let Some(i) = lead(d.span.file)
        {
            behind[i].push(d);
        }
    }
    let mut out = Vec::new();
    for (l, ds) in names.file_links.iter().zip(&behind) {
        let errors = ds.iter().filter(|d| d.severity == Severity::Error).count();
        let warnings = ds
            .iter()
            .filter(|d| d.severity == Severity::Warning)
            .count();
        let Some(first) = ds
            .iter()
            .find(|d| d.severity == Severity::Error)
            .or_else(|| ds.iter().find(|d| d.severity == Severity::Warning))
        else {
            continue;
        };
        let count = |n: usize, what: &str| match n {
            0 => None,
            1 => Some(format!("1 {what}")),
            n => Some(format!("{n} {what}s")),
        };
        let counts: Vec<String> = [count(errors, "error"), count(warnings, "warning")]
            .into_iter()
            .flatten()
            .collect();
        let f = sources.get(first.span.file);
        let message = format!(
            "{} in {}, the first at line {}: {}",
            counts.join(" and "),
            f.path,
            f.position(first.span.start as usize).line + 1,
            first.message
        );
        let mut d = if errors > 0 {
            Diagnostic::error(IN_READ_FILE, message, l.span)
        } else {
            Diagnostic::warning(IN_READ_FILE, message, l.span)
        };
        for x in ds.iter().take(LISTED) {
            d = d.with_label(x.span, format!("{}: {}", x.code, x.message));
        }
        out.push(d);
    }
    out
}
