//! Rendering diagnostics: ariadne reports on a terminal, JSON for tools. This module and the
//! editor server are the only places diagnostics become text.

use ariadne::{Color, Config, IndexType, Label, Report, ReportKind};
use ctask_syntax::{Diagnostic, FileId, Severity, SourceMap};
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

/// Writes every diagnostic as an ariadne report.
pub fn render(sources: &SourceMap, diags: &[Diagnostic], color: bool, out: &mut dyn Write) {
    render_at(sources, diags, &[], color, out);
}

/// Like [`render`], where `columns[i]`, when present, is the 1-based column (in characters)
/// that diagnostic `i` really starts at: its span points into an excerpt of a long line, and
/// the report's `file:line:column` header should name the column in the file, not the one
/// in the excerpt.
pub fn render_at(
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
