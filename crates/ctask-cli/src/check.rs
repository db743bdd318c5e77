//! `ctask check FILE…`: parse and check `.ctask` files and report their diagnostics.

use crate::Format;
use crate::render::{diagnostics_json, render_at};
pub(crate) use ctask_check::ctask::FsLoader;
use ctask_check::ctask::{check, drop_in_background};
use ctask_syntax::{Diagnostic, FileId, SourceMap, Span, has_errors};
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The `.ctask` files to check; each is checked on its own, with what it imports.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Output format: `text` renders diagnostics for people on standard error, `json`
    /// prints them as one JSON object on standard output.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Exit codes of `ctask check`.
const CLEAN: u8 = 0;
const ERRORS: u8 = 1;
const IO_ERROR: u8 = 2;

pub fn run(args: CheckArgs) -> ExitCode {
    let mut sources = SourceMap::new();
    let mut diags = Vec::new();
    let mut io_error = false;
    for f in &args.files {
        let bytes = match std::fs::read(f) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("error: cannot read `{}`: {e}", f.display());
                io_error = true;
                continue;
            }
        };
        let checked = check(
            &mut sources,
            &f.display().to_string(),
            &bytes,
            &mut FsLoader,
        );
        diags.extend(checked.diagnostics);
        let items: usize = checked.modules.iter().map(|(_, m)| m.items.len()).sum();
        if items >= BACKGROUND_DROP_ITEMS || bytes.len() >= BACKGROUND_DROP_BYTES {
            drop_in_background((checked.model, checked.modules));
        }
    }
    // Checks run in passes; the reader wants the findings in source order.
    diags.sort_by_key(|d| (d.span.file, d.span.start));
    match args.format {
        Format::Text => {
            if !diags.is_empty() {
                let (shown, shown_diags, columns) = excerpts(&sources, &diags);
                render_at(
                    &shown,
                    &shown_diags,
                    &columns,
                    crate::stderr_color(),
                    &mut std::io::stderr().lock(),
                );
            }
        }
        Format::Json => {
            println!(
                "{}",
                json!({ "diagnostics": diagnostics_json(&sources, &diags) })
            );
        }
    }
    if io_error {
        ExitCode::from(IO_ERROR)
    } else if has_errors(&diags) {
        ExitCode::from(ERRORS)
    } else {
        ExitCode::from(CLEAN)
    }
}

/// Syntax trees and a model of at least this many items, or of a file of at least this many
/// bytes (a few large items hold as many allocations as many small ones), are freed off the
/// main thread.
const BACKGROUND_DROP_ITEMS: usize = 10_000;
const BACKGROUND_DROP_BYTES: usize = 256 << 10;

/// Lines longer than this are shown as an excerpt around the diagnostic.
const MAX_SHOWN_LINE: usize = 400;
/// How much of a line to show on each side of a span in an excerpt.
const CONTEXT: usize = 60;
/// How much of a long span to underline in an excerpt.
const MAX_SHOWN_SPAN: usize = 120;

/// Sources and diagnostics for rendering, where each diagnostic on a very long line (a
/// minified or generated file, or garbage) points into an excerpt of that line instead:
/// the renderer prints whole lines, and a multi-megabyte line would flood the terminal and
/// take seconds to lay out. The excerpt is preceded by as many newlines as the line has
/// predecessors, so that line numbers stay right; the third result is, for each excerpted
/// diagnostic, its true column (1-based, in characters) for the report's header.
fn excerpts(
    sources: &SourceMap,
    diags: &[Diagnostic],
) -> (SourceMap, Vec<Diagnostic>, Vec<Option<usize>>) {
    // Each diagnostic's line: its number and byte range.
    let lines: Vec<(usize, std::ops::Range<usize>)> = diags
        .iter()
        .map(|d| {
            let f = sources.get(d.span.file);
            let line = f.line_of((d.span.start as usize).min(f.text.len()));
            (line, f.line_range(line))
        })
        .collect();
    let long = |r: &std::ops::Range<usize>| r.end - r.start > MAX_SHOWN_LINE;
    // A file is shown whole only where a diagnostic on a short line (or its label) points
    // into it; the others keep their place with no text, so that a multi-megabyte line is
    // neither copied nor indexed again by the renderer.
    let mut whole = vec![false; sources.files().count()];
    for (d, _) in diags.iter().zip(&lines).filter(|(_, (_, r))| !long(r)) {
        whole[d.span.file.0 as usize] = true;
        for l in &d.labels {
            whole[l.span.file.0 as usize] = true;
        }
    }
    let mut shown = SourceMap::new();
    for (id, f) in sources.files() {
        let text = if whole[id.0 as usize] {
            f.text.clone()
        } else {
            String::new()
        };
        shown.add(f.path.clone(), text);
    }
    let mut out = Vec::with_capacity(diags.len());
    let mut columns = Vec::with_capacity(diags.len());
    for (d, (line, range)) in diags.iter().zip(lines) {
        let f = sources.get(d.span.file);
        let text = f.text.as_str();
        let at = (d.span.start as usize).min(text.len());
        if !long(&range) {
            out.push(d.clone());
            columns.push(None);
            continue;
        }
        let (line_start, line_end) = (range.start, range.end);
        let floor = |mut i: usize| {
            while !text.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let span_end = (d.span.end as usize).clamp(at, (at + MAX_SHOWN_SPAN).min(line_end));
        let from = floor(at.saturating_sub(CONTEXT).max(line_start));
        let to = floor((span_end + CONTEXT).min(line_end));
        let mut excerpt = "\n".repeat(line);
        let base = excerpt.len();
        if from > line_start {
            excerpt.push('…');
        }
        let shift = excerpt.len() - base;
        excerpt.push_str(&text[from..to]);
        if to < line_end {
            excerpt.push('…');
        }
        let id: FileId = shown.add(f.path.clone(), excerpt);
        let map = |s: Span| -> Option<Span> {
            let (a, b) = (s.start as usize, s.end as usize);
            (s.file == d.span.file && a >= from && a <= to).then(|| {
                Span::new(
                    id,
                    base + shift + a - from,
                    base + shift + b.min(span_end.max(a)).min(to) - from,
                )
            })
        };
        let mut e = d.clone();
        e.span = map(d.span).unwrap_or(Span::new(id, base, base));
        e.labels.retain(|l| map(l.span).is_some());
        for l in &mut e.labels {
            l.span = map(l.span).unwrap_or(l.span);
        }
        out.push(e);
        columns.push(Some(f.position(at).character as usize + 1));
    }
    (shown, out, columns)
}
