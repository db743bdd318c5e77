//! Rendering diagnostics: ariadne reports on a terminal, JSON for tools. This module and the
//! editor server are the only places diagnostics become text.

use ariadne::{Color, Config, IndexType, Label, Report, ReportKind};
use ctask_syntax::{Diagnostic, FileId, Severity, SourceMap, Span};
use serde_json::{Value, json};
use std::fmt;
use std::io::Write;

/// A file as ariadne sees it: compared by id, displayed by path.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
struct Key(u32, String);

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.1)
    }
}

fn key(sources: &SourceMap, id: FileId) -> Key {
    Key(id.0, sources.get(id).path.clone())
}

/// Writes every diagnostic as an ariadne report; one on a very long line shows an excerpt
/// of it (see [`excerpts`]).
pub fn render(sources: &SourceMap, diags: &[Diagnostic], color: bool, out: &mut dyn Write) {
    let (shown, shown_diags, columns) = excerpts(sources, diags);
    render_at(&shown, &shown_diags, &columns, color, out);
}

/// Like [`render`], where `columns[i]`, when present, is the 1-based column (in characters)
/// that diagnostic `i` really starts at: its span points into an excerpt of a long line, and
/// the report's `file:line:column` header should name the column in the file, not the one
/// in the excerpt.
fn render_at(
    sources: &SourceMap,
    diags: &[Diagnostic],
    columns: &[Option<usize>],
    color: bool,
    out: &mut dyn Write,
) {
    // The renderer writes a report in many small pieces; unbuffered standard error would
    // make each one a system call.
    let mut out = std::io::BufWriter::new(out);
    let mut cache = ariadne::sources(
        sources
            .files()
            .map(|(id, f)| (key(sources, id), f.text.clone())),
    );
    for (i, d) in diags.iter().enumerate() {
        let kind = match d.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
            Severity::Note => ReportKind::Advice,
        };
        let clamp = |s: ctask_syntax::Span| {
            let len = sources.get(s.file).text.len();
            let start = (s.start as usize).min(len);
            start..(s.end as usize).clamp(start, len)
        };
        let primary = (key(sources, d.span.file), clamp(d.span));
        let mut r = Report::build(kind, primary.clone())
            .with_config(
                Config::default()
                    .with_color(color)
                    .with_index_type(IndexType::Byte),
            )
            .with_code(d.code)
            .with_message(&d.message)
            .with_label(
                Label::new(primary)
                    .with_message(&d.message)
                    .with_color(Color::Red),
            );
        for l in &d.labels {
            r = r.with_label(
                Label::new((key(sources, l.span.file), clamp(l.span)))
                    .with_message(&l.message)
                    .with_color(Color::Blue),
            );
        }
        if let Some(h) = &d.hint {
            r = r.with_help(h);
        }
        // A failed write to the terminal is not worth a second error.
        match columns.get(i).copied().flatten() {
            None => {
                let _ = r.finish().write(&mut cache, &mut out);
            }
            Some(column) => {
                let mut buf = Vec::new();
                let _ = r.finish().write(&mut cache, &mut buf);
                let text = String::from_utf8_lossy(&buf);
                let f = sources.get(d.span.file);
                let at = clamp(d.span).start;
                let p = f.position(at);
                let line = p.line + 1;
                let header = format!(":{line}:{} ]", p.character + 1);
                let fixed = text.replacen(&header, &format!(":{line}:{column} ]"), 1);
                let _ = out.write_all(fixed.as_bytes());
            }
        }
    }
    let _ = out.flush();
}

fn range_json(sources: &SourceMap, s: ctask_syntax::Span) -> Value {
    let f = sources.get(s.file);
    let a = f.position_utf16(s.start as usize);
    let b = f.position_utf16(s.end as usize);
    json!({"start": {"line": a.line, "character": a.character}, "end": {"line": b.line, "character": b.character}})
}

/// The JSON form of one diagnostic: the same data the editor server publishes.
pub fn diagnostic_json(sources: &SourceMap, d: &Diagnostic) -> Value {
    json!({
        "code": d.code,
        "severity": d.severity.as_str(),
        "message": d.message,
        "file": sources.get(d.span.file).path,
        "span": {"start": d.span.start, "end": d.span.end},
        "range": range_json(sources, d.span),
        "labels": d.labels.iter().map(|l| json!({
            "message": l.message,
            "file": sources.get(l.span.file).path,
            "span": {"start": l.span.start, "end": l.span.end},
            "range": range_json(sources, l.span),
        })).collect::<Vec<_>>(),
        "hint": d.hint,
    })
}

pub fn diagnostics_json(sources: &SourceMap, diags: &[Diagnostic]) -> Value {
    Value::Array(diags.iter().map(|d| diagnostic_json(sources, d)).collect())
}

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
    // A span's line: its number and byte range.
    let line_of = |s: Span| {
        let f = sources.get(s.file);
        let line = f.line_of((s.start as usize).min(f.text.len()));
        (line, f.line_range(line))
    };
    let long = |r: &std::ops::Range<usize>| r.end - r.start > MAX_SHOWN_LINE;
    // A file is shown whole only where a span on a short line points into it; the others
    // keep their place with no text, so that a multi-megabyte line is neither copied nor
    // indexed again by the renderer.
    let mut whole = vec![false; sources.files().count()];
    for d in diags {
        for s in std::iter::once(d.span).chain(d.labels.iter().map(|l| l.span)) {
            if !long(&line_of(s).1) {
                whole[s.file.0 as usize] = true;
            }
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
    for d in diags {
        let (line, range) = line_of(d.span);
        let primary = long(&range).then(|| Excerpt::new(sources, &mut shown, d.span, line, range));
        let mut e = d.clone();
        e.labels.clear();
        for l in &d.labels {
            let (ll, lr) = line_of(l.span);
            let mut l = l.clone();
            match &primary {
                // On the primary span's line: in its excerpt, or left out.
                Some(x) if l.span.file == d.span.file && ll == line => match x.map(l.span) {
                    Some(m) => l.span = m,
                    None => continue,
                },
                // On another long line: an excerpt of its own.
                _ if long(&lr) => {
                    let x = Excerpt::new(sources, &mut shown, l.span, ll, lr);
                    l.span = x.map(l.span).unwrap_or(Span::new(x.id, x.base, x.base));
                }
                _ => {}
            }
            e.labels.push(l);
        }
        match &primary {
            None => columns.push(None),
            Some(x) => {
                e.span = x.map(d.span).unwrap_or(Span::new(x.id, x.base, x.base));
                let f = sources.get(d.span.file);
                let at = (d.span.start as usize).min(f.text.len());
                columns.push(Some(f.position(at).character as usize + 1));
            }
        }
        out.push(e);
    }
    (shown, out, columns)
}

/// A cut of one long line around a span, added to the shown sources as a file of its own
/// (with the original path, and as many newlines before it as the line has predecessors,
/// so that line numbers stay right).
struct Excerpt {
    /// The file the line is in, and the excerpt's file among the shown sources.
    file: FileId,
    id: FileId,
    /// Where the line's text starts in the excerpt, and the byte range of the line shown.
    base: usize,
    shift: usize,
    from: usize,
    to: usize,
    /// The end of the span as underlined (a long span is cut short).
    span_end: usize,
}

impl Excerpt {
    fn new(
        sources: &SourceMap,
        shown: &mut SourceMap,
        span: Span,
        line: usize,
        range: std::ops::Range<usize>,
    ) -> Excerpt {
        let f = sources.get(span.file);
        let text = f.text.as_str();
        let at = (span.start as usize).min(text.len());
        let (line_start, line_end) = (range.start, range.end);
        let floor = |mut i: usize| {
            while !text.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let span_end = (span.end as usize).clamp(at, (at + MAX_SHOWN_SPAN).min(line_end));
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
        let id = shown.add(f.path.clone(), excerpt);
        Excerpt {
            file: span.file,
            id,
            base,
            shift,
            from,
            to,
            span_end,
        }
    }

    /// `s` in the excerpt, when it starts in the part of the line shown.
    fn map(&self, s: Span) -> Option<Span> {
        let (a, b) = (s.start as usize, s.end as usize);
        (s.file == self.file && a >= self.from && a <= self.to).then(|| {
            let end = b.min(self.span_end.max(a)).min(self.to);
            Span::new(
                self.id,
                self.base + self.shift + a - self.from,
                self.base + self.shift + end - self.from,
            )
        })
    }
}
