//! A conservative formatter: it normalises indentation and blank lines and never changes a
//! token. Lines get two spaces per open `{`; a line that continues the previous one (after
//! `=`, before `->`, `via`, `goal`, …) or sits inside `(…)`/`[…]` keeps its own indentation
//! when that is deeper, so hand-aligned continuations survive. Embedded PDDL and the inside
//! of block comments are left exactly as written (only trailing blanks go), since their
//! layout is the author's.

use ctask_syntax::FileId;
use ctask_syntax::ctask::{MAX_NESTING, Token, TokenKind, tokenize};

/// Tokens that, ending a line, make the next line a continuation.
const CONTINUE_AFTER: &[&str] = &[
    "=", "->", "|", "..", ":", "and", "or", "not", "when", "where", "goal", "in", "from", "to",
    "onto", "via", "budget", "count", "at",
];
/// Tokens that, starting a line, make it a continuation of the previous one.
const CONTINUE_BEFORE: &[&str] = &[
    "->", "|", "=", ".", "..", "count", "via", "budget", "goal", "and", "or", "when", "at", "yaw",
    "rpy", "quat", "as", "axis", "limit", "link", "onto", "to", "from", "in", "hold",
];

/// Returns `text` formatted; formatting the result again returns it unchanged. `None` when
/// brackets nest deeper than the parser reads ([`MAX_NESTING`]): such a text cannot be
/// checked, and indenting it would grow with the square of its lines.
pub fn format(text: &str) -> Option<String> {
    let tokens = tokenize(FileId(0), text);
    let comments = block_comments(text, &tokens);
    let pddl: Vec<&Token> = tokens
        .iter()
        .filter(|t| t.kind == TokenKind::Pddl)
        .collect();
    // The PDDL blocks and comments that may hold the current line, found by walking each
    // list along with the lines (both are in source order and do not overlap).
    let (mut next_pddl, mut next_comment) = (0usize, 0usize);

    let mut out = String::with_capacity(text.len() + 64);
    // Open brackets with the (new) indentation of the line that opened them.
    let mut stack: Vec<(TokenKind, usize)> = Vec::new();
    let mut ti = 0usize;
    let mut prev_last: Option<&str> = None;
    let mut blank_run = 0usize;
    let mut pos = 0usize;
    for line in text.split_inclusive('\n') {
        let start = pos;
        pos += line.len();
        let content = line.trim_end();
        let body = content.trim_start();
        let first = start + (content.len() - body.len());
        while next_pddl < pddl.len() && (pddl[next_pddl].span.end as usize) <= first {
            next_pddl += 1;
        }
        while next_comment < comments.len() && comments[next_comment].1 <= start {
            next_comment += 1;
        }
        let verbatim = pddl
            .get(next_pddl)
            .is_some_and(|p| (p.span.start as usize) < start && first < p.span.end as usize)
            || comments
                .get(next_comment)
                .is_some_and(|c| c.0 < start && start < c.1);
        if verbatim {
            // Tokens never start inside these lines except the PDDL block's own.
            while ti < tokens.len() && (tokens[ti].span.start as usize) < start + content.len() {
                ti += 1;
            }
            out.push_str(content);
            out.push('\n');
            blank_run = 0;
            continue;
        }
        if body.is_empty() {
            blank_run += 1;
            continue;
        }
        if !out.is_empty() && blank_run > 0 {
            out.push('\n');
        }
        blank_run = 0;

        let line_end = start + content.len();
        let line_tokens_start = ti;
        while ti < tokens.len() && (tokens[ti].span.start as usize) < line_end {
            ti += 1;
        }
        let line_tokens = &tokens[line_tokens_start..ti];
        let word = |t: &Token| text.get(t.span.range()).unwrap_or("");
        let first_tok = line_tokens
            .first()
            .filter(|t| t.span.start as usize == first);
        let current = indent_width(&content[..content.len() - body.len()]);
        let top = stack.last().copied();
        let base = top.map_or(0, |(_, ind)| ind + 2);
        let closes = first_tok.is_some_and(|t| {
            matches!(
                t.kind,
                TokenKind::RBrace | TokenKind::RParen | TokenKind::RBracket
            )
        });
        let in_parens = top.is_some_and(|(k, _)| k != TokenKind::LBrace);
        let continues = prev_last.is_some_and(|w| CONTINUE_AFTER.contains(&w))
            || first_tok.is_some_and(|t| CONTINUE_BEFORE.contains(&word(t)));
        let indent = if closes {
            top.map_or(0, |(_, ind)| ind)
        } else if in_parens {
            current.max(base)
        } else if continues {
            current.max(base + 2)
        } else {
            base
        };
        out.extend(std::iter::repeat_n(' ', indent));
        out.push_str(body);
        out.push('\n');

        for (i, t) in line_tokens.iter().enumerate() {
            match t.kind {
                TokenKind::LBrace | TokenKind::LParen | TokenKind::LBracket => {
                    if stack.len() == MAX_NESTING {
                        return None;
                    }
                    stack.push((t.kind, indent));
                }
                TokenKind::RBrace | TokenKind::RParen | TokenKind::RBracket => {
                    stack.pop();
                }
                TokenKind::Pddl => {
                    // A PDDL block without its `}` ends the brace that opened it.
                    let closed = tokens
                        .get(line_tokens_start + i + 1)
                        .is_some_and(|n| n.kind == TokenKind::RBrace);
                    if !closed && stack.last().is_some_and(|s| s.0 == TokenKind::LBrace) {
                        stack.pop();
                    }
                }
                _ => {}
            }
        }
        if let Some(t) = line_tokens.last() {
            prev_last = Some(word(t));
        }
    }
    Some(out)
}

/// The width of leading whitespace, a tab counting four columns.
/// Formatting of the lines that bytes `start..end` of `text` touch: the byte range of
/// `text` to replace and its formatted text, or `None` when those lines are already
/// formatted (or the text cannot be formatted). Lines are formatted as in the whole file, so
/// their indentation follows the blocks around them.
pub fn format_range(
    text: &str,
    start: usize,
    end: usize,
) -> Option<(std::ops::Range<usize>, String)> {
    let new = format(text)?;
    // Formatting changes indentation, trailing blanks and blank lines only, so the lines
    // with content correspond one to one, in order.
    let lines = |t: &str| -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut pos = 0;
        for l in t.split_inclusive('\n') {
            if !l.trim().is_empty() {
                out.push((pos, pos + l.len()));
            }
            pos += l.len();
        }
        out
    };
    let (old_lines, new_lines) = (lines(text), lines(&new));
    if old_lines.len() != new_lines.len() {
        return None;
    }
    let (start, end) = (start.min(end), start.max(end).min(text.len()));
    // The content lines that overlap the range (a range within blank lines has none).
    let first = old_lines.partition_point(|l| l.1 <= start);
    let last = old_lines.partition_point(|l| l.0 < end.max(start + 1));
    if first >= last {
        return None;
    }
    let old = old_lines[first].0..old_lines[last - 1].1;
    let formatted = new[new_lines[first].0..new_lines[last - 1].1].to_string();
    (text[old.clone()] != formatted).then_some((old, formatted))
}

fn indent_width(ws: &str) -> usize {
    ws.chars().map(|c| if c == '\t' { 4 } else { 1 }).sum()
}

/// Byte ranges of the `/* … */` comments: the lexer skips comments, so they are found in
/// the gaps between tokens (which hold only blanks and comments).
fn block_comments(text: &str, tokens: &[Token]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut gap_start = 0usize;
    let ends = tokens
        .iter()
        .map(|t| (t.span.start as usize, t.span.end as usize))
        .chain(std::iter::once((text.len(), text.len())));
    for (s, e) in ends {
        let gap = text.get(gap_start..s).unwrap_or("");
        let b = gap.as_bytes();
        let mut i = 0;
        while i < b.len() {
            if b[i] == b'/' && b.get(i + 1) == Some(&b'/') || b[i] == b';' {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                let end = gap[i + 2..].find("*/").map_or(b.len(), |j| i + 2 + j + 2);
                out.push((gap_start + i, gap_start + end));
                i = end;
            } else {
                i += 1;
            }
        }
        gap_start = e.max(gap_start);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::format;

    #[test]
    fn reindents_by_braces_and_keeps_continuations() {
        let src = "action a(o: object) = sequence {\n      hand close\n attach o to g\n}\n\n\n\ntask t in w =\n  a(x)\n      goal p(x)\n";
        let want = "action a(o: object) = sequence {\n  hand close\n  attach o to g\n}\n\ntask t in w =\n  a(x)\n      goal p(x)\n";
        assert_eq!(format(src).as_deref(), Some(want));
        assert_eq!(format(want).as_deref(), Some(want));
    }

    #[test]
    fn leaves_pddl_blocks_and_block_comments_alone() {
        let src = "domain d = pddl {\n(define (domain d)\n      (:predicates (p)))\n    }\n/* a\n      b */\n";
        let want = "domain d = pddl {\n(define (domain d)\n      (:predicates (p)))\n}\n/* a\n      b */\n";
        assert_eq!(format(src).as_deref(), Some(want));
    }

    #[test]
    fn brackets_deeper_than_the_parser_reads_are_left_alone() {
        let deep = |n: usize| format!("action a() = sequence\n{}", "{\n".repeat(n));
        let at_limit = format(&deep(super::MAX_NESTING)).expect("formats");
        assert!(at_limit.ends_with(&format!("{}{{\n", " ".repeat(2 * (super::MAX_NESTING - 1)))));
        assert_eq!(format(&deep(super::MAX_NESTING + 1)), None);
        assert_eq!(format(&"f(\n".repeat(super::MAX_NESTING + 1)), None);
    }

    #[test]
    fn lines_after_many_comments_and_pddl_blocks_are_formatted() {
        let mut src = String::new();
        for i in 0..50 {
            src += &format!(
                "/* c{i}\n   kept */\ndomain d{i} = pddl {{\n(define (domain d{i})\n   (:predicates (p)))\n}}\n"
            );
        }
        src += "action a() = sequence {\n      hand open\n}\n";
        let out = format(&src).expect("formats");
        assert!(
            out.ends_with("action a() = sequence {\n  hand open\n}\n"),
            "{out}"
        );
        assert!(out.contains("/* c49\n   kept */\n"));
        assert!(out.contains("(define (domain d49)\n   (:predicates (p)))\n"));
    }
}
