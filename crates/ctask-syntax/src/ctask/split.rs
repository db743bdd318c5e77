//! The `.ctask` lexer and the item splitter.
//!
//! The lexer is a logos state machine; it serves two purposes. It splits a file into
//! top-level items before the pest grammar sees any of them, so that each item is parsed on
//! its own and a syntax error in one item never hides errors in the others. And it bounds the
//! nesting depth of each item (pest and every later pass recurse over nesting), so that deep
//! input becomes a diagnostic instead of a stack overflow. Editors can use [`tokenize`] for
//! highlighting.

use logos::Logos;

use super::codes;
use crate::diagnostic::Diagnostic;
use crate::pddl::Diags;
use crate::span::{FileId, Span};

/// The deepest nesting of `{`, `(` and `[` an item may have. Real files stay far below it;
/// embedded PDDL blocks are not counted here because the PDDL parser bounds its own depth.
pub const MAX_NESTING: usize = 128;

/// The largest item the grammar is given. Hand-written items are a few kilobytes, and a
/// bound keeps the work per item (and the time to report a broken one) bounded.
pub const MAX_ITEM_BYTES: usize = 1 << 20;

/// The kinds of `.ctask` tokens. Whitespace and comments are skipped.
#[derive(Logos, Clone, Copy, PartialEq, Eq, Hash, Debug)]
#[logos(skip r"[ \t\r\n\x0B\x0C\u{feff}]+")]
// Line comments: `//`, and `;`, which only means something inside embedded PDDL but, skipped
// everywhere, keeps the brace count of a goal such as `(and (on a b) ; {` right.
#[logos(skip(r"(//|;)[^\n]*", allow_greedy = true))]
// Where a block comment without its `*/` starts (see `block_comment`).
#[logos(extras = Option<usize>)]
pub enum TokenKind {
    #[token("/*", block_comment)]
    BlockComment,
    /// A name: letters, digits, `_`, and `-` between them (`next-to`).
    #[regex(r"[A-Za-z_]([A-Za-z0-9_]|-[A-Za-z0-9_])*")]
    Ident,
    /// A number with an optional unit suffix (`0.5`, `90deg`, `2s`).
    #[regex(r"[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?([A-Za-z]+)?")]
    Number,
    /// A string literal; one that runs to the end of its line unclosed is still one token,
    /// and the grammar reports it.
    #[regex(r#""([^"\\\n]|\\[^\n])*"?"#)]
    String,
    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    /// Any other punctuation: `, : = -> .. . | < <= > >= - ?`.
    #[regex(r"->|\.\.|<=|>=|[,:=.|<>\-?+*/!]")]
    Punct,
    /// PDDL text between `pddl {` and `}` (produced by the splitter, never by logos).
    Pddl,
    /// A run of characters no token starts with (produced by the splitter, never by logos).
    Unknown,
}

/// Skips a block comment; an unclosed one runs to the end of the input, and where it
/// starts is kept in the lexer's extras for the splitter to report.
fn block_comment(lex: &mut logos::Lexer<TokenKind>) -> logos::Skip {
    let rest = lex.remainder();
    let n = match rest.find("*/") {
        Some(i) => i + 2,
        None => {
            lex.extras = Some(lex.span().start);
            rest.len()
        }
    };
    lex.bump(n);
    logos::Skip
}

/// A token and where it is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Token {
    pub kind: TokenKind,
    pub span: Span,
}

/// The item keywords, which start top-level items and are reserved as names.
pub const ITEM_KEYWORDS: &[&str] = &[
    "import",
    "robot",
    "world",
    "domain",
    "bind",
    "predicate",
    "fact",
    "extern",
    "action",
    "task",
];

/// The item keyword `word` is, if any: [`ITEM_KEYWORDS`] as one `match`, which tests the
/// length before comparing bytes (the splitter asks this of every name in the file).
fn item_keyword(word: &str) -> Option<&'static str> {
    Some(match word {
        "import" => "import",
        "robot" => "robot",
        "world" => "world",
        "domain" => "domain",
        "bind" => "bind",
        "predicate" => "predicate",
        "fact" => "fact",
        "extern" => "extern",
        "action" => "action",
        "task" => "task",
        _ => return None,
    })
}

/// Item keywords that also appear inside other items (`robot` in a world, `action` and
/// `predicate` in a binding). Inside braces they start a new item only at the start of a
/// line (column 0), which recovers from a forgotten `}` without splitting well-indented items.
const NESTABLE: &[&str] = &["robot", "action", "predicate"];

/// One top-level item as the splitter found it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chunk {
    /// The item keyword.
    pub keyword: &'static str,
    /// Where the name after the keyword is, when there is one (for `extern`, the name after
    /// the kind).
    pub name: Option<Span>,
    /// Byte range of the item in the file.
    pub start: usize,
    pub end: usize,
    /// True when the item was already reported (nested too deep) and must not be parsed.
    pub skip: bool,
    /// True when an item keyword occurs inside the item (as a word, or glued to a number):
    /// only then can the parse contain a name spelled like one, which the parser rejects.
    pub keywords_inside: bool,
}

/// Lexes the whole text into tokens (embedded PDDL blocks are one [`TokenKind::Pddl`] token
/// each; a character no token starts with is an [`TokenKind::Unknown`] token). For editors
/// and tests.
pub fn tokenize(file: FileId, text: &str) -> Vec<Token> {
    let mut out = Vec::new();
    let mut lex = Lexer::new(file, text);
    while let Some(t) = lex.next() {
        out.push(t);
    }
    out
}

struct Lexer<'a> {
    inner: logos::Lexer<'a, TokenKind>,
    text: &'a str,
    file: FileId,
    /// True right after the word `pddl`, so that the next `{` opens a PDDL block.
    prev_was_pddl_word: bool,
    /// The PDDL block token to return after its `{`.
    pending: Option<Token>,
    /// Set when the last PDDL block ended without its `}`.
    pddl_unclosed: bool,
}

impl<'a> Lexer<'a> {
    fn new(file: FileId, text: &'a str) -> Self {
        Lexer {
            inner: TokenKind::lexer(text),
            text,
            file,
            prev_was_pddl_word: false,
            pending: None,
            pddl_unclosed: false,
        }
    }

    fn span(&self, r: std::ops::Range<usize>) -> Span {
        Span::new(self.file, r.start, r.end)
    }

    fn next(&mut self) -> Option<Token> {
        if let Some(t) = self.pending.take() {
            return Some(t);
        }
        let item = self.inner.next()?;
        let r = self.inner.span();
        let kind = item.unwrap_or(TokenKind::Unknown);
        let tok = Token {
            kind,
            span: self.span(r.clone()),
        };
        if self.prev_was_pddl_word && kind == TokenKind::LBrace {
            self.pending = Some(self.pddl());
        }
        self.prev_was_pddl_word = kind == TokenKind::Ident && &self.text[r] == "pddl";
        Some(tok)
    }

    /// After `pddl {`: consumes the PDDL text up to (not including) its `}` and returns it
    /// as one token. PDDL has no braces, so the first `}` outside a `;` comment ends it. An
    /// item keyword at parenthesis depth 0 at the start of a line also ends it, with
    /// `pddl_unclosed` set, so that a forgotten `}` does not swallow the rest of the file.
    fn pddl(&mut self) -> Token {
        let start = self.inner.span().end;
        let rest = self.inner.remainder();
        let bytes = rest.as_bytes();
        let mut i = 0;
        let mut parens = 0usize;
        let mut line_start = true;
        self.pddl_unclosed = true;
        let mut end = bytes.len();
        while i < bytes.len() {
            match bytes[i] {
                b'}' => {
                    self.pddl_unclosed = false;
                    end = i;
                    break;
                }
                b';' => {
                    while i < bytes.len() && bytes[i] != b'\n' {
                        i += 1;
                    }
                    continue;
                }
                b'(' => parens += 1,
                b')' => parens = parens.saturating_sub(1),
                b'\n' => {
                    line_start = true;
                    i += 1;
                    continue;
                }
                b' ' | b'\t' | b'\r' => {
                    i += 1;
                    continue;
                }
                c if line_start && parens == 0 && c.is_ascii_alphabetic() => {
                    let word_end = bytes[i..]
                        .iter()
                        .position(|b| !(b.is_ascii_alphanumeric() || *b == b'_'))
                        .map_or(bytes.len(), |p| i + p);
                    if item_keyword(&rest[i..word_end]).is_some() {
                        end = i;
                        break;
                    }
                }
                _ => {}
            }
            line_start = false;
            i += 1;
        }
        self.inner.bump(end);
        self.prev_was_pddl_word = false;
        Token {
            kind: TokenKind::Pddl,
            span: self.span(start..start + end),
        }
    }
}

/// Where a string literal of `src` that is not closed on its line starts (the lexer reads
/// such a string to its line's end), when one starts on the line of byte `upto`, at or
/// before it.
///
/// For a syntax error at `upto`: no rule reads past a string's line, so a string that causes
/// the error starts on the error's line, and a line without a quote needs no lexing of the
/// text before it (an item may be a megabyte).
pub(crate) fn unclosed_string(src: &str, upto: usize) -> Option<usize> {
    let mut upto = upto.min(src.len());
    while !src.is_char_boundary(upto) {
        upto -= 1;
    }
    let line = src[..upto].rfind('\n').map_or(0, |i| i + 1);
    if !src.as_bytes()[line..(upto + 1).min(src.len())].contains(&b'"') {
        return None;
    }
    let mut lex = Lexer::new(FileId(0), src);
    while let Some(t) = lex.next() {
        let r = t.span.range();
        if r.start > upto {
            break;
        }
        if t.kind == TokenKind::String && r.start >= line {
            let mut body = src.as_bytes()[r.start + 1..r.end].iter();
            let mut closed = false;
            while let Some(&b) = body.next() {
                match b {
                    b'\\' => {
                        body.next();
                    }
                    b'"' => closed = true,
                    _ => {}
                }
            }
            if !closed {
                return Some(r.start);
            }
        }
    }
    None
}

/// True when `offset` is in column 0.
fn at_line_start(text: &str, offset: usize) -> bool {
    offset == 0 || text.as_bytes()[offset - 1] == b'\n'
}

/// Splits `text` into top-level items. Text outside any item is reported (once per run), an
/// item nested deeper than [`MAX_NESTING`] is reported and marked `skip`.
pub fn split(file: FileId, text: &str, diags: &mut Diags) -> Vec<Chunk> {
    let mut lex = Lexer::new(file, text);
    // Room for an item every 16 bytes, far more than any program has: pages never written
    // cost nothing, and a vector grown by doubling would copy a huge file's chunks again
    // and again.
    let mut chunks: Vec<Chunk> = Vec::with_capacity(text.len() / 16 + 1);
    let mut depth = 0usize;
    let mut in_garbage = false;
    let mut expect_name = false;
    let mut last_end = 0usize;
    let mut prev_word: Option<&str> = None;
    // `not not not …` nests in the grammar without brackets; a run of them counts as depth.
    let mut nots = 0usize;
    // A quantifier's condition runs to the end of the enclosing one, so each `forall` or
    // `exists` of an item may nest in the ones before it: they count as depth until the
    // item ends.
    let mut quants = 0usize;
    while let Some(t) = lex.next() {
        let s = t.span.range();
        // Brackets and punctuation inside an item (most tokens of a dense file) only move
        // the depth; the rest of the loop concerns words. Once an item has started, one is
        // always open: only an item keyword closes it, and opens the next.
        if let Some(chunk) = chunks.last_mut() {
            let opens = matches!(
                t.kind,
                TokenKind::LBrace | TokenKind::LParen | TokenKind::LBracket
            );
            let closes = matches!(
                t.kind,
                TokenKind::RBrace | TokenKind::RParen | TokenKind::RBracket
            );
            if opens || closes || t.kind == TokenKind::Punct {
                prev_word = None;
                expect_name = false;
                nots = 0;
                if opens {
                    depth += 1;
                    if depth > MAX_NESTING && !chunk.skip {
                        chunk.skip = true;
                        diags.push(Diagnostic::error(
                            codes::NESTING_TOO_DEEP,
                            format!(
                                "nesting deeper than {MAX_NESTING} levels; this item is skipped"
                            ),
                            t.span,
                        ));
                    }
                } else if closes {
                    depth = depth.saturating_sub(1);
                }
                last_end = s.end;
                continue;
            }
        }
        let word = &text[s.clone()];
        let item_kw = if t.kind == TokenKind::Ident {
            item_keyword(word)
        } else {
            None
        };
        let is_item_kw = item_kw.is_some();
        // `extern predicate NAME` is one item: the kind after `extern` starts nothing.
        let after_extern = prev_word == Some("extern");
        prev_word = (t.kind == TokenKind::Ident).then_some(word);
        let starts_item = is_item_kw
            && !after_extern
            && (depth == 0 || (!NESTABLE.contains(&word) || at_line_start(text, s.start)));
        if starts_item {
            if let Some(c) = chunks.last_mut()
                && c.end == usize::MAX
            {
                c.end = last_end;
                if depth > 0 && !c.skip {
                    // The grammar will report the missing closer of the previous item.
                    diags.push(
                        Diagnostic::error(
                            codes::MISPLACED_ITEM,
                            format!(
                                "`{word}` starts a new item, but the item before it is still open"
                            ),
                            t.span,
                        )
                        .with_hint("is a `}` or `)` missing above?"),
                    );
                }
            }
            let keyword = item_kw.unwrap_or("item");
            chunks.push(Chunk {
                keyword,
                name: None,
                start: s.start,
                end: usize::MAX,
                skip: false,
                keywords_inside: false,
            });
            depth = 0;
            quants = 0;
            in_garbage = false;
            expect_name = true;
            last_end = s.end;
            continue;
        }
        let open = chunks.last().is_some_and(|c| c.end == usize::MAX);
        if !open {
            if !in_garbage {
                in_garbage = true;
                diags.push(
                    Diagnostic::error(
                        codes::EXPECTED_ITEM,
                        format!(
                            "expected an item (`{}`), found `{}`",
                            ITEM_KEYWORDS.join("`, `"),
                            clip(word)
                        ),
                        t.span,
                    )
                    .with_hint("every top-level definition starts with one of these keywords"),
                );
            }
            last_end = s.end;
            continue;
        }
        let chunk = chunks
            .last_mut()
            .expect("an open chunk exists: checked above");
        if is_item_kw
            || (t.kind == TokenKind::Number
                && word.bytes().any(|b| b.is_ascii_alphabetic())
                && ITEM_KEYWORDS.iter().any(|k| word.contains(k)))
        {
            chunk.keywords_inside = true;
        }
        if expect_name && t.kind == TokenKind::Ident {
            // `extern predicate NAME`: the name comes after the kind.
            let is_kind =
                chunk.keyword == "extern" && matches!(word, "predicate" | "sampler" | "planner");
            if !is_kind {
                chunk.name = Some(t.span);
                expect_name = false;
            }
        } else {
            expect_name = false;
        }
        if t.kind == TokenKind::Ident && word == "not" {
            nots += 1;
            if depth + nots > MAX_NESTING && !chunk.skip {
                chunk.skip = true;
                diags.push(Diagnostic::error(
                    codes::NESTING_TOO_DEEP,
                    format!("`not` nested deeper than {MAX_NESTING} levels; this item is skipped"),
                    t.span,
                ));
            }
        } else {
            nots = 0;
        }
        if t.kind == TokenKind::Ident && matches!(word, "forall" | "exists") {
            quants += 1;
            if depth + quants > MAX_NESTING && !chunk.skip {
                chunk.skip = true;
                diags.push(Diagnostic::error(
                    codes::NESTING_TOO_DEEP,
                    format!(
                        "quantifiers nested deeper than {MAX_NESTING} levels; this item is skipped"
                    ),
                    t.span,
                ));
            }
        }
        // (Brackets never get here: the first branch of the loop took them.)
        if t.kind == TokenKind::Pddl && lex.pddl_unclosed {
            // The block has no `}`: close it here so that the next item splits.
            depth = depth.saturating_sub(1);
        }
        last_end = s.end;
    }
    if let Some(at) = lex.inner.extras {
        diags.push(
            Diagnostic::error(
                codes::UNCLOSED_COMMENT,
                "this block comment is not closed, so the rest of the file is part of it",
                Span::new(file, at, at + 2),
            )
            .with_hint("a block comment ends with `*/`"),
        );
    }
    if let Some(c) = chunks.last_mut()
        && c.end == usize::MAX
    {
        // Trailing comments and blanks are not part of the item.
        c.end = last_end.max(c.start);
    }
    for i in 0..chunks.len().saturating_sub(1) {
        let next = chunks[i + 1].start;
        chunks[i].end = chunks[i].end.max(chunks[i].start).min(next);
    }
    for c in &mut chunks {
        if c.end - c.start > MAX_ITEM_BYTES && !c.skip {
            c.skip = true;
            let head = c.start + c.keyword.len();
            diags.push(
                Diagnostic::error(
                    codes::ITEM_TOO_LARGE,
                    format!(
                        "this item is {} bytes long; items are limited to {} KiB and this one is skipped",
                        c.end - c.start,
                        MAX_ITEM_BYTES >> 10
                    ),
                    Span::new(file, c.start, head),
                )
                .with_hint("split it into several items"),
            );
        }
    }
    chunks
}

fn clip(s: &str) -> String {
    let mut out: String = s.chars().take(24).collect();
    if out.len() < s.len() {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chunks(text: &str) -> (Vec<(&'static str, Option<String>, String)>, Vec<Diagnostic>) {
        let mut d = Diags::new();
        let c = split(FileId(0), text, &mut d);
        (
            c.into_iter()
                .map(|c| {
                    (
                        c.keyword,
                        c.name.map(|n| text[n.range()].to_string()),
                        text[c.start..c.end].trim().to_string(),
                    )
                })
                .collect(),
            d.into_vec(),
        )
    }

    #[test]
    fn item_keyword_knows_exactly_the_item_keywords() {
        for k in ITEM_KEYWORDS {
            assert_eq!(item_keyword(k), Some(*k));
        }
        for w in ["", "tasks", "Task", "ask", "act", "worlds", "not", "in"] {
            assert_eq!(item_keyword(w), None, "{w}");
        }
    }

    #[test]
    fn splits_at_item_keywords_at_depth_zero() {
        let (c, d) = chunks("robot r { }\nworld w { robot r at (0, 0) }\ntask t in w = a()\n");
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(c.len(), 3);
        assert_eq!(c[1].0, "world");
        assert_eq!(c[1].1.as_deref(), Some("w"));
        assert_eq!(c[1].2, "world w { robot r at (0, 0) }");
    }

    #[test]
    fn a_block_comment_without_its_end_is_reported_at_its_start() {
        let text = "action a = b() /* c */ /*/ d */\ntask t in w = a() /* e /* f\naction x = y()";
        let (c, d) = chunks(text);
        assert_eq!(c.len(), 2, "the rest of the file is the comment: {c:?}");
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].code, codes::UNCLOSED_COMMENT);
        let at = text.find("/* e").expect("the unclosed comment");
        assert_eq!(d[0].span.range(), at..at + 2);
        for closed in ["/* a */", "/**/", "action a = b() /* b */", "/* /* */"] {
            assert!(chunks(closed).1.is_empty(), "{closed}");
        }
    }

    #[test]
    fn a_string_without_its_closing_quote_is_found_where_it_starts() {
        let src = "import \"a\\\\\" // \"b\n/* \" */ f(\"c\\\" d)\n";
        // `"a\\"` is closed, the quotes in comments are no strings, `"c\" d)` is not closed.
        let at = src.find("\"c").expect("the open string");
        let line_end = at + src[at..].find('\n').expect("a line end");
        assert_eq!(unclosed_string(src, line_end), Some(at));
        assert_eq!(
            unclosed_string(src, src.len()),
            None,
            "an error on a later line"
        );
        assert_eq!(
            unclosed_string(src, at),
            Some(at),
            "a string at the error's place"
        );
        assert_eq!(
            unclosed_string(src, at - 1),
            None,
            "only strings before the error"
        );
        assert_eq!(unclosed_string("import \"a\"", 100), None);
        assert_eq!(unclosed_string("import \"", 100), Some(7));
    }

    #[test]
    fn pddl_blocks_may_hold_braces_in_comments_and_item_words() {
        let text =
            "domain d = pddl { (define (domain d) ; a } brace\n (:action task)) }\naction a = b()";
        let (c, d) = chunks(text);
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(c.len(), 2, "{c:?}");
        assert_eq!(c[1].0, "action");
    }

    #[test]
    fn an_unclosed_item_is_cut_at_the_next_reserved_keyword() {
        let (c, d) = chunks("world w {\n  object o: box(1,1,1) at (0,0,0)\ntask t in w = a()\n");
        assert_eq!(c.len(), 2);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code, codes::MISPLACED_ITEM);
    }

    #[test]
    fn deep_nesting_marks_the_item_skipped() {
        let text = format!("action a = {}", "(".repeat(MAX_NESTING + 5));
        let mut d = Diags::new();
        let c = split(FileId(0), &text, &mut d);
        assert!(c[0].skip);
        assert_eq!(d.into_vec()[0].code, codes::NESTING_TOO_DEEP);
    }

    #[test]
    fn garbage_between_items_is_one_diagnostic() {
        let (c, d) = chunks("1 2 3 ) ( import \"x\"");
        assert_eq!(c.len(), 1);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code, codes::EXPECTED_ITEM);
    }
}
