//! Folding ranges from the structure of the analysed file: its items, the definitions
//! inside them (robot parts, entities, PDDL actions of an inline domain), its `{ … }`
//! blocks, runs of imports and comment blocks.

use ctask_syntax::Span;
use ctask_syntax::ctask::{TokenKind, tokenize};

use crate::analysis::{Analysis, MAIN};
use crate::symbols::{Symbol, document_symbols};
use ctask_syntax::ctask::ast::ItemKind;

/// What a folding range holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FoldKind {
    Region,
    Imports,
    Comment,
}

/// Lines `start_line..=end_line` (0-based) fold into the first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Fold {
    pub start_line: u32,
    pub end_line: u32,
    pub kind: FoldKind,
}

/// The folding ranges of the analysed file, sorted by start line, each range once.
pub fn folding_ranges(a: &Analysis) -> Vec<Fold> {
    let file = a.sources.get(MAIN);
    let line = |offset: u32| file.line_of(offset as usize) as u32;
    let mut out = Vec::new();
    let mut push = |span: Span, kind: FoldKind| {
        let (s, e) = (line(span.start), line(span.end.max(span.start + 1) - 1));
        if e > s {
            out.push(Fold {
                start_line: s,
                end_line: e,
                kind,
            });
        }
    };
    let mut imports: Option<Span> = None;
    for item in &a.module.items {
        if let ItemKind::Import(_) = item.kind {
            imports = Some(imports.map_or(item.span, |s| s.join(item.span)));
            continue;
        }
        if let Some(s) = imports.take() {
            push(s, FoldKind::Imports);
        }
        push(item.span, FoldKind::Region);
    }
    if let Some(s) = imports {
        push(s, FoldKind::Imports);
    }
    fn symbols(s: &[Symbol], push: &mut dyn FnMut(Span, FoldKind)) {
        for x in s {
            push(x.span, FoldKind::Region);
            symbols(&x.children, push);
        }
    }
    for s in document_symbols(a) {
        // Items themselves are folded above; what they contain is folded here.
        symbols(&s.children, &mut push);
    }
    let tokens = tokenize(MAIN, &file.text);
    let mut open = Vec::new();
    for t in &tokens {
        match t.kind {
            TokenKind::LBrace => open.push(t.span),
            TokenKind::RBrace => {
                if let Some(o) = open.pop() {
                    push(o.join(t.span), FoldKind::Region);
                }
            }
            TokenKind::BlockComment => push(t.span, FoldKind::Comment),
            _ => {}
        }
    }
    // Runs of `//` lines outside every token (a `//` inside a string or PDDL is not one).
    let mut pos = 0usize;
    let mut run: Option<Span> = None;
    let mut next = 0usize;
    for text_line in file.text.split_inclusive('\n') {
        let start = pos;
        pos += text_line.len();
        let body = text_line.trim_start();
        let at = start + (text_line.len() - body.len());
        while next < tokens.len() && (tokens[next].span.end as usize) <= at {
            next += 1;
        }
        let inside = tokens
            .get(next)
            .is_some_and(|t| (t.span.start as usize) <= at);
        if body.starts_with("//") && !inside {
            let s = Span::new(MAIN, at, pos);
            run = Some(run.map_or(s, |r| r.join(s)));
        } else if let Some(r) = run.take() {
            push(r, FoldKind::Comment);
        }
    }
    if let Some(r) = run {
        push(r, FoldKind::Comment);
    }
    out.sort();
    out.dedup_by_key(|f| (f.start_line, f.end_line));
    out
}
