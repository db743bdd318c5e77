//! The PDDL lexer: a logos state machine wrapped in a cursor that reports unknown
//! characters as diagnostics and keeps going.

use std::ops::Range;

use logos::Logos;

use super::codes;
use super::diags::Diags;
use crate::diagnostic::Diagnostic;
use crate::span::{FileId, Span};

/// The kinds of PDDL tokens. Whitespace and `;` line comments never reach the parser.
#[derive(Logos, Clone, Copy, PartialEq, Eq, Hash, Debug)]
#[logos(skip r"[ \t\r\n\x0B\x0C]+")]
// A comment runs to the end of its line, which is exactly what the greedy class does.
#[logos(skip(r";[^\n]*", allow_greedy = true))]
pub enum TokenKind {
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    /// A name such as `on-table` (letters, digits, `-` and `_`, starting with a letter or `_`).
    #[regex(r"[A-Za-z_][A-Za-z0-9_\-]*")]
    Name,
    /// A variable such as `?x`.
    #[regex(r"\?[A-Za-z_][A-Za-z0-9_\-]*")]
    Var,
    /// A keyword such as `:action`.
    #[regex(r":[A-Za-z_][A-Za-z0-9_\-]*")]
    Keyword,
    #[regex(r"[0-9]+(\.[0-9]+)?")]
    Number,
    /// The type separator in typed lists (and binary minus in numeric PDDL).
    #[token("-")]
    Dash,
    #[token("=")]
    Eq,
    /// Comparison and arithmetic operators; they only occur in numeric PDDL, which ctask
    /// reports as unsupported, so the lexer recognises them to give that message instead
    /// of "unexpected character".
    #[regex(r"<=|>=|<|>|\+|\*|/")]
    Op,
    /// The end of the input range (never produced by logos itself).
    Eof,
}

/// A token and where it is in the enclosing text.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Token {
    pub kind: TokenKind,
    pub span: Span,
}

/// Lexes `text[range]` into tokens (without the final `Eof`), with a diagnostic for every run
/// of unknown characters. Intended for tests and tools; the parser lexes lazily.
pub fn tokenize(file: FileId, text: &str, range: Range<usize>) -> (Vec<Token>, Vec<Diagnostic>) {
    let mut diags = Diags::new();
    let mut lexer = Lexer::new(file, text, range);
    let mut out = Vec::new();
    loop {
        let t = lexer.next(&mut diags);
        if t.kind == TokenKind::Eof {
            break;
        }
        out.push(t);
    }
    (out, diags.into_vec())
}

/// Clamps a byte range to the text and to character boundaries, so that no caller-provided
/// range can make slicing panic.
pub(crate) fn clamp_range(text: &str, range: Range<usize>) -> Range<usize> {
    let mut end = range.end.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let mut start = range.start.min(end);
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    start..end
}

/// A pull lexer over a sub-range of a text. Spans are offsets into the whole text.
pub(crate) struct Lexer<'a> {
    inner: logos::Lexer<'a, TokenKind>,
    text: &'a str,
    file: FileId,
    base: usize,
    end: usize,
}

impl<'a> Lexer<'a> {
    pub(crate) fn new(file: FileId, text: &'a str, range: Range<usize>) -> Self {
        let range = clamp_range(text, range);
        Lexer {
            inner: TokenKind::lexer(&text[range.clone()]),
            text,
            file,
            base: range.start,
            end: range.end,
        }
    }

    /// The text of a token.
    pub(crate) fn slice(&self, span: Span) -> &'a str {
        &self.text[span.range()]
    }

    /// The next token; unknown characters are reported (one diagnostic per contiguous run)
    /// and skipped.
    pub(crate) fn next(&mut self, diags: &mut Diags) -> Token {
        let mut bad: Option<Span> = None;
        loop {
            let item = self.inner.next();
            let r = self.inner.span();
            let span = Span::new(self.file, self.base + r.start, self.base + r.end);
            match item {
                Some(Err(())) => {
                    bad = Some(match bad {
                        Some(b) if b.end == span.start => b.join(span),
                        Some(b) => {
                            self.report_bad(b, diags);
                            span
                        }
                        None => span,
                    });
                }
                Some(Ok(kind)) => {
                    if let Some(b) = bad {
                        self.report_bad(b, diags);
                    }
                    return Token { kind, span };
                }
                None => {
                    if let Some(b) = bad {
                        self.report_bad(b, diags);
                    }
                    return Token {
                        kind: TokenKind::Eof,
                        span: Span::new(self.file, self.end, self.end),
                    };
                }
            }
        }
    }

    fn report_bad(&self, span: Span, diags: &mut Diags) {
        let s = self.slice(span);
        let shown: String = s.chars().take(20).collect();
        let what = if s.chars().count() == 1 {
            "character"
        } else {
            "characters"
        };
        let mut d = Diagnostic::error(
            codes::UNEXPECTED_CHAR,
            format!("unexpected {what} `{}`", shown.escape_default()),
            span,
        );
        if s.starts_with('?') || s.starts_with(':') {
            d = d.with_hint(
                "`?` and `:` must be followed directly by a name, as in `?x` or `:action`",
            );
        } else if s.starts_with('"') {
            d = d.with_hint("PDDL has no string literals");
        }
        diags.push(d);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<TokenKind> {
        let (toks, diags) = tokenize(FileId(0), text, 0..text.len());
        assert!(diags.is_empty(), "{diags:?}");
        toks.into_iter().map(|t| t.kind).collect()
    }

    #[test]
    fn lexes_the_token_kinds() {
        use TokenKind::*;
        assert_eq!(
            kinds("(define (domain On-Table) ?x - obj :action 12 3.5 = <= ; a comment\n)"),
            vec![
                LParen, Name, LParen, Name, Name, RParen, Var, Dash, Name, Keyword, Number, Number,
                Eq, Op, RParen
            ]
        );
    }

    #[test]
    fn names_keep_inner_dashes_and_underscores() {
        let text = "loc-from at_lander ?loc-to";
        let (toks, _) = tokenize(FileId(0), text, 0..text.len());
        let slices: Vec<&str> = toks.iter().map(|t| &text[t.span.range()]).collect();
        assert_eq!(slices, ["loc-from", "at_lander", "?loc-to"]);
    }

    #[test]
    fn unknown_characters_are_reported_and_skipped() {
        let text = "(a @@ b ] c)";
        let (toks, diags) = tokenize(FileId(0), text, 0..text.len());
        assert_eq!(toks.len(), 5);
        assert_eq!(diags.len(), 2);
        assert_eq!(diags[0].span.range(), 3..5);
        assert!(diags[0].message.contains("`@@`"), "{}", diags[0].message);
        assert_eq!(diags[1].span.range(), 8..9);
    }

    #[test]
    fn a_lone_question_mark_is_an_error() {
        let text = "(p ? x)";
        let (_, diags) = tokenize(FileId(0), text, 0..text.len());
        assert_eq!(diags.len(), 1);
        assert!(diags[0].hint.is_some());
    }

    #[test]
    fn spans_are_offsets_into_the_enclosing_text() {
        let text = "ignored (p ?x) ignored";
        let (toks, _) = tokenize(FileId(3), text, 8..14);
        assert_eq!(toks.len(), 4);
        assert_eq!(toks[0].span, Span::new(FileId(3), 8, 9));
        assert_eq!(toks[3].span, Span::new(FileId(3), 13, 14));
    }

    #[test]
    fn ranges_off_char_boundaries_are_clamped() {
        let text = "(é)";
        let (_, diags) = tokenize(FileId(0), text, 2..100);
        assert_eq!(diags.len(), 1);
    }

    #[test]
    fn non_ascii_characters_are_single_errors() {
        let text = "(päl)";
        let (toks, diags) = tokenize(FileId(0), text, 0..text.len());
        assert_eq!(toks.len(), 4);
        assert_eq!(diags.len(), 1);
        assert_eq!(diags[0].span.range(), 2..4);
    }
}
