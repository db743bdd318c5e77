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
    let (shown, bases, shown_diags, columns) = excerpts(sources, diags);
    render_at(&shown, &bases, &shown_diags, &columns, color, out);
}

/// The lines of the files one report shows, as ariadne sources: for each file, from the
/// first line a span of the report is on to the last. Laying a report out from its lines
/// alone keeps the renderer's line tables (some 30 bytes a line) off the rest of a file of
/// millions of lines.
struct Windows {
    /// Per file: its key, the window, where it starts (byte) and its first line's number
    /// in the shown file, and its last line's.
    files: Vec<(Key, ariadne::Source<String>, usize, usize, usize)>,
}

/// `text` with every ASCII control character but tab and line ends shown as `?`: source
/// text and messages go to a terminal, where an escape sequence from a hostile file would
/// act. Byte offsets and columns stay as they are.
fn printable(text: &str) -> std::borrow::Cow<'_, str> {
    let bad = |c: char| c.is_ascii_control() && !matches!(c, '\t' | '\n' | '\r');
    if text.contains(bad) {
        text.replace(bad, "?").into()
    } else {
        text.into()
    }
}

impl Windows {
    /// The windows around `spans` (clamped to their files) and the spans moved into them.
    fn new(
        sources: &SourceMap,
        bases: &[usize],
        spans: &[Span],
    ) -> (Self, Vec<(Key, std::ops::Range<usize>)>) {
        let clamped: Vec<(FileId, usize, usize)> = spans
            .iter()
            .map(|s| {
                let len = sources.get(s.file).text.len();
                let start = (s.start as usize).min(len);
                (s.file, start, (s.end as usize).clamp(start, len))
            })
            .collect();
        // Per file: its first and last line.
        let mut lines: Vec<(FileId, usize, usize)> = Vec::new();
        for &(file, a, b) in &clamped {
            let f = sources.get(file);
            let (lo, hi) = (f.line_of(a), f.line_of(b));
            match lines.iter_mut().find(|w| w.0 == file) {
                Some(w) => {
                    w.1 = w.1.min(lo);
                    w.2 = w.2.max(hi);
                }
                None => lines.push((file, lo, hi)),
            }
        }
        let files: Vec<_> = lines
            .iter()
            .map(|&(file, lo, hi)| {
                let f = sources.get(file);
                let from = f.line_range(lo).start;
                let to = if hi + 1 < f.line_count() {
                    f.line_range(hi).end + 1
                } else {
                    f.text.len()
                };
                // An excerpt's file holds its line alone: its lines count from the line's.
                let base = bases.get(file.0 as usize).copied().unwrap_or(0);
                let source = ariadne::Source::from(printable(&f.text[from..to]).into_owned())
                    .with_display_line_offset(base + lo);
                (key(sources, file), source, from, base + lo, base + hi)
            })
            .collect();
        let moved = clamped
            .iter()
            .map(|&(file, a, b)| {
                let k = lines.iter().position(|w| w.0 == file).unwrap_or(0);
                let from = files[k].2;
                (files[k].0.clone(), a - from..b - from)
            })
            .collect();
        (Windows { files }, moved)
    }

    /// The report ariadne wrote from these windows, with the line numbers of its gutter
    /// those of the file (ariadne numbers a source's gutter from 1 whatever its display
    /// offset) and the gutter widened to fit them. Each file's section starts with a
    /// `[ path:line:column ]` header, whose line is already right and tells the section's
    /// window.
    fn renumber(&self, report: &str) -> String {
        let digits = |n: usize| n.max(1).to_string().len();
        let width = self
            .files
            .iter()
            .map(|f| digits(f.4 - f.3 + 1))
            .max()
            .unwrap_or(1);
        let wide = self
            .files
            .iter()
            .map(|f| digits(f.4 + 1))
            .max()
            .unwrap_or(1);
        let extra = wide.saturating_sub(width);
        let mut offset = 0usize;
        let mut out = String::with_capacity(report.len() + 64);
        for (i, line) in report.split_inclusive('\n').enumerate() {
            if i == 0 {
                out.push_str(line);
                continue;
            }
            // A gutter is blanks, then (in colour) colour codes, then a number, a rule or a
            // corner.
            let lead = line.len() - line.trim_start_matches(' ').len();
            let after = &line[lead..];
            let mut cut = 0;
            while after[cut..].starts_with("\x1b[") {
                match after[cut..].find('m') {
                    Some(m) => cut += m + 1,
                    None => break,
                }
            }
            let (codes, rest) = after.split_at(cut);
            if lead == 0 && rest.starts_with('─') {
                out.push_str(codes);
                out.extend(std::iter::repeat_n('─', extra));
                out.push_str(rest);
                continue;
            }
            // In colour the number's own padding follows the codes.
            let inner = rest.len() - rest.trim_start_matches(' ').len();
            let number = &rest[inner..];
            let number_len = number.bytes().take_while(u8::is_ascii_digit).count();
            if number_len > 0 && number[number_len..].starts_with(" │") {
                let local: usize = number[..number_len].parse().unwrap_or(0);
                let real = (local + offset).to_string();
                // The number stays right-aligned in the widened gutter.
                let pad = (lead + inner + number_len + extra).saturating_sub(real.len());
                let before = pad.min(lead);
                out.extend(std::iter::repeat_n(' ', before));
                out.push_str(codes);
                out.extend(std::iter::repeat_n(' ', pad - before));
                out.push_str(&real);
                out.push_str(&number[number_len..]);
                continue;
            }
            if let Some(section) = self.section(without_codes(rest).trim_start()) {
                offset = self.files[section].3;
            }
            out.extend(std::iter::repeat_n(' ', lead + extra));
            out.push_str(codes);
            out.push_str(rest);
        }
        out
    }

    /// The window whose section a `╭─[ path:line:column ]` (or `├─[`) header opens.
    fn section(&self, body: &str) -> Option<usize> {
        let inner = body
            .strip_prefix("╭─[ ")
            .or_else(|| body.strip_prefix("├─[ "))?;
        let inner = &inner[..inner.rfind(" ]")?];
        let mut parts = inner.rsplitn(3, ':');
        let (_column, line, path) = (parts.next()?, parts.next()?, parts.next()?);
        let line: usize = line.parse().ok()?;
        self.files
            .iter()
            .position(|f| f.0.1 == path && (f.3 + 1..=f.4 + 1).contains(&line))
    }
}

/// `line` without its colour codes (`ESC [ … m`).
fn without_codes(line: &str) -> std::borrow::Cow<'_, str> {
    if !line.contains('\u{1b}') {
        return line.into();
    }
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(at) = rest.find("\u{1b}[") {
        out.push_str(&rest[..at]);
        rest = &rest[at..];
        rest = &rest[rest.find('m').map_or(rest.len(), |m| m + 1)..];
    }
    out.push_str(rest);
    out.into()
}

impl ariadne::Cache<Key> for Windows {
    type Storage = String;

    fn fetch(&mut self, id: &Key) -> Result<&ariadne::Source<String>, impl fmt::Debug> {
        self.files
            .iter()
            .find(|f| f.0 == *id)
            .map(|f| &f.1)
            .ok_or("a file no span of the report is in")
    }

    fn display<'b>(&self, id: &'b Key) -> Option<impl fmt::Display + 'b> {
        Some(id.clone())
    }
}

/// Like [`render`], where `columns[i]`, when present, is the 1-based column (in characters)
/// that diagnostic `i` really starts at: its span points into an excerpt of a long line, and
/// the report's `file:line:column` header should name the column in the file, not the one
/// in the excerpt.
fn render_at(
    sources: &SourceMap,
    bases: &[usize],
    diags: &[Diagnostic],
    columns: &[Option<usize>],
    color: bool,
    out: &mut dyn Write,
) {
    // The renderer writes a report in many small pieces; unbuffered standard error would
    // make each one a system call.
    let mut out = std::io::BufWriter::new(out);
    for (i, d) in diags.iter().enumerate() {
        let kind = match d.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
            Severity::Note => ReportKind::Advice,
        };
        let spans: Vec<Span> = std::iter::once(d.span)
            .chain(d.labels.iter().map(|l| l.span))
            .collect();
        let (mut cache, moved) = Windows::new(sources, bases, &spans);
        let primary = moved[0].clone();
        let mut r = Report::build(kind, primary.clone())
            .with_config(
                Config::default()
                    .with_color(color)
                    .with_index_type(IndexType::Byte),
            )
            .with_code(d.code)
            .with_message(printable(&d.message))
            .with_label(
                Label::new(primary)
                    .with_message(printable(&d.message))
                    .with_color(Color::Red),
            );
        for (l, at) in d.labels.iter().zip(&moved[1..]) {
            r = r.with_label(
                Label::new(at.clone())
                    .with_message(printable(&l.message))
                    .with_color(Color::Blue),
            );
        }
        if let Some(h) = &d.hint {
            r = r.with_help(printable(h));
        }
        let mut buf = Vec::new();
        let _ = r.finish().write(&mut cache, &mut buf);
        let text = cache.renumber(&String::from_utf8_lossy(&buf));
        let text = match columns.get(i).copied().flatten() {
            None => text,
            Some(column) => {
                let f = sources.get(d.span.file);
                let at = (d.span.start as usize).min(f.text.len());
                let p = f.position(at);
                let base = bases.get(d.span.file.0 as usize).copied().unwrap_or(0);
                let line = base + p.line as usize + 1;
                let header = format!(":{line}:{} ]", p.character + 1);
                text.replacen(&header, &format!(":{line}:{column} ]"), 1)
            }
        };
        // A failed write to the terminal is not worth a second error.
        let _ = out.write_all(text.as_bytes());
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
/// take seconds to lay out. The second result is, for each shown file, the number of the
/// line its first line is (an excerpt's file holds the excerpt alone); the fourth, for
/// each excerpted diagnostic, its true column (1-based, in characters) for the report's
/// header.
#[allow(clippy::type_complexity)]
fn excerpts(
    sources: &SourceMap,
    diags: &[Diagnostic],
) -> (SourceMap, Vec<usize>, Vec<Diagnostic>, Vec<Option<usize>>) {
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
    let mut bases = Vec::new();
    for (id, f) in sources.files() {
        bases.push(0);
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
        let primary = long(&range)
            .then(|| Excerpt::new(sources, &mut shown, &mut bases, d.span, line, range));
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
                    let x = Excerpt::new(sources, &mut shown, &mut bases, l.span, ll, lr);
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
    (shown, bases, out, columns)
}

/// A cut of one long line around a span, added to the shown sources as a file of its own
/// (with the original path; its one line is numbered as the line it is cut from).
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
        bases: &mut Vec<usize>,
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
        let mut excerpt = String::new();
        let base = 0;
        if from > line_start {
            excerpt.push('…');
        }
        let shift = excerpt.len() - base;
        excerpt.push_str(&text[from..to]);
        if to < line_end {
            excerpt.push('…');
        }
        let id = shown.add(f.path.clone(), excerpt);
        bases.push(line);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn text(sources: &SourceMap, diags: &[Diagnostic]) -> String {
        let mut out = Vec::new();
        render(sources, diags, false, &mut out);
        String::from_utf8(out).expect("UTF-8")
    }

    /// The column of the gutter's rule on every line after the first: one column for all.
    fn rule_columns(report: &str) -> Vec<usize> {
        report
            .lines()
            .skip(1)
            .filter_map(|l| l.chars().position(|c| "│╭├╯┆·".contains(c)))
            .collect()
    }

    #[test]
    fn lines_far_into_a_file_keep_their_numbers_and_the_gutter_widens_to_fit() {
        let mut sources = SourceMap::new();
        let n = 1_000_000;
        let body = "x\n".repeat(n - 1) + "bad\n";
        let a = sources.add("far.ctask", body.clone());
        let b = sources.add("near.ctask", "one\ntwo\nthree\n");
        let at = body.len() - 4;
        let d = Diagnostic::error("C0001", "far away", Span::new(a, at, at + 3))
            .with_label(Span::new(a, 4, 5), "the third line")
            .with_label(Span::new(b, 8, 13), "in another file");
        let out = text(&sources, std::slice::from_ref(&d));
        assert!(out.contains("far.ctask:1000000:1 ]"), "{out}");
        assert!(out.contains(" 1000000 │ bad"), "{out}");
        assert!(out.contains("       3 │ x"), "{out}");
        assert!(out.contains("near.ctask:3:1 ]"), "{out}");
        assert!(out.contains("       3 │ three"), "{out}");
        let cols = rule_columns(&out);
        assert!(
            cols.len() > 6 && cols.iter().all(|&c| c == cols[0]),
            "{cols:?}\n{out}"
        );
        // In colour the same report, once the colour codes are taken out.
        let mut coloured = Vec::new();
        render(&sources, std::slice::from_ref(&d), true, &mut coloured);
        let coloured = String::from_utf8(coloured).expect("UTF-8");
        assert!(coloured.contains('\u{1b}'));
        assert_eq!(without_codes(&coloured), out);
        // Near the top of a small file nothing changes: the same report as a whole file.
        let d = Diagnostic::error("C0001", "near", Span::new(b, 4, 7));
        let out = text(&sources, &[d]);
        assert!(
            out.contains("near.ctask:2:1 ]") && out.contains(" 2 │ two"),
            "{out}"
        );
        assert!(!out.contains("one") && !out.contains("three"), "{out}");
    }

    #[test]
    fn control_characters_of_the_source_and_messages_are_not_written() {
        let mut sources = SourceMap::new();
        let a = sources.add(
            "esc.ctask",
            "// \u{1b}[31mred\u{7}\nbad \u{1b}]0;title\u{7}\n",
        );
        let d = Diagnostic::error("C0001", "named \u{1b}[2J", Span::new(a, 16, 19))
            .with_hint("hint \u{1b}[0m");
        let out = text(&sources, &[d]);
        assert!(!out.contains('\u{1b}') && !out.contains('\u{7}'), "{out:?}");
        assert!(out.contains("2 │ bad ?]0;title?"), "{out}");
        assert!(
            out.contains("named ?[2J") && out.contains("hint ?[0m"),
            "{out}"
        );
    }

    #[test]
    fn an_excerpt_of_a_long_line_far_into_a_file_is_numbered_as_that_line() {
        let mut sources = SourceMap::new();
        let long = "y ".repeat(2000);
        let body = "x\n".repeat(99_999) + &long + "\n";
        let a = sources.add("long.ctask", body.clone());
        let at = body.len() - 1000;
        let d = Diagnostic::error("C0001", "deep in a long line", Span::new(a, at, at + 1));
        let out = text(&sources, &[d]);
        let column = at - (body.len() - long.len() - 1) + 1;
        assert!(
            out.contains(&format!("long.ctask:100000:{column} ]")),
            "{out}"
        );
        assert!(out.contains(" 100000 │ … y y"), "{out}");
        assert!(
            out.len() < 2_000,
            "an excerpt, not the line: {} bytes",
            out.len()
        );
    }
}
