//! Completion: keywords, names in scope, and PDDL predicates with their arity.

use rustc_hash::FxHashSet;

use crate::analysis::{Analysis, MAIN};
use crate::keywords::{ITEM_KEYWORDS, KEYWORDS, PDDL_KEYWORDS, PDDL_WORDS};
use ctask_check::ctask::names::{DefId, DefKind};

/// What a completion inserts.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum CompletionKind {
    Keyword,
    Def(DefKind),
    /// A built-in predicate, sampler or planner.
    Builtin,
}

/// One completion item.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    pub label: String,
    pub kind: CompletionKind,
    /// A signature, or "arity N" for PDDL predicates.
    pub detail: String,
}

/// The completions at byte `offset` of the analysed file. The editor filters them by the
/// word typed so far; this function decides what fits the position.
pub fn completions(a: &Analysis, offset: usize) -> Vec<Completion> {
    let text = &a.sources.get(MAIN).text;
    let offset = clamp(text, offset);
    let ix = &a.names;
    let mut out = Vec::new();
    let mut seen = FxHashSet::default();
    let mut push = |c: Completion, out: &mut Vec<Completion>| {
        if seen.insert((c.label.clone(), c.kind)) {
            out.push(c);
        }
    };

    // `domain.` completes the domain's predicates.
    let before = &text[..offset];
    let start = word_start(before);
    if before[..start].ends_with('.') {
        let qual = &before[..start - 1];
        let qual = &qual[word_start(qual)..];
        if let Some(d) = ix.global(qual, DefKind::Domain) {
            for m in ix.domain_members(d) {
                if ix.def(m).kind == DefKind::PddlPredicate {
                    push(def_item(a, m), &mut out);
                }
            }
        }
        return out;
    }

    if let Some(region) = ix.pddl_region_at(MAIN, offset) {
        let in_goal = a.module.items.iter().all(|i| match &i.kind {
            ctask_syntax::ctask::ast::ItemKind::Domain(d) => match d.source {
                ctask_syntax::ctask::ast::DomainSource::Inline(s) => s != region.span,
                _ => true,
            },
            _ => true,
        });
        if let Some(d) = region.domain {
            for m in ix.domain_members(d) {
                push(def_item(a, m), &mut out);
            }
        }
        for l in ix.locals_at(MAIN, offset) {
            if ix.def(l).kind == DefKind::PddlVariable {
                push(def_item(a, l), &mut out);
            }
        }
        if in_goal {
            for g in ix.all_globals() {
                if matches!(
                    ix.def(g).kind,
                    DefKind::Object | DefKind::Surface | DefKind::Region | DefKind::Obstacle
                ) {
                    push(def_item(a, g), &mut out);
                }
            }
        } else {
            for k in PDDL_KEYWORDS {
                push(keyword(k), &mut out);
            }
        }
        for k in PDDL_WORDS {
            push(keyword(k), &mut out);
        }
        return out;
    }

    // Items start in column 0, so a word there outside every item (up to its last
    // token) and outside braces starts a new item.
    let in_item = a.module.items.iter().any(|i| {
        let s = i.span.start as usize;
        let body = text.get(s..i.span.end as usize).unwrap_or("").trim_end();
        s < offset && offset <= s + body.len()
    }) || brace_depth(text, offset) > 0
        || !text[..start].ends_with('\n') && start > 0;
    if !in_item {
        for k in ITEM_KEYWORDS {
            push(keyword(k), &mut out);
        }
        return out;
    }
    for l in ix.locals_at(MAIN, offset) {
        push(def_item(a, l), &mut out);
    }
    for g in ix.all_globals() {
        push(def_item(a, g), &mut out);
    }
    for b in crate::builtins::all() {
        push(
            Completion {
                label: b.name.to_string(),
                kind: CompletionKind::Builtin,
                detail: format!("{}: {}", b.kind, b.signature),
            },
            &mut out,
        );
    }
    for k in KEYWORDS {
        push(keyword(k), &mut out);
    }
    out
}

/// Where the name that ends `text` starts (after the last character that is not part of a
/// name, which may be several bytes long).
fn word_start(text: &str) -> usize {
    text.char_indices()
        .rev()
        .find(|(_, c)| !(c.is_ascii_alphanumeric() || *c == '_' || *c == '-'))
        .map_or(0, |(i, c)| i + c.len_utf8())
}

fn clamp(text: &str, offset: usize) -> usize {
    let mut o = offset.min(text.len());
    while !text.is_char_boundary(o) {
        o -= 1;
    }
    o
}

/// How many `{` are open at `offset`, by the `.ctask` lexer (PDDL blocks count as closed).
fn brace_depth(text: &str, offset: usize) -> usize {
    use ctask_syntax::ctask::TokenKind;
    let mut depth = 0usize;
    for t in ctask_syntax::ctask::tokenize(MAIN, text) {
        if t.span.start as usize >= offset {
            break;
        }
        match t.kind {
            TokenKind::LBrace => depth += 1,
            TokenKind::RBrace => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    depth
}

fn keyword(k: &str) -> Completion {
    Completion {
        label: k.to_string(),
        kind: CompletionKind::Keyword,
        detail: "keyword".to_string(),
    }
}

fn def_item(a: &Analysis, d: DefId) -> Completion {
    let def = a.names.def(d);
    let detail = match (def.kind, def.arity) {
        (DefKind::PddlPredicate, Some(n)) => format!("arity {n}: {}", def.signature),
        _ => def.signature.clone(),
    };
    Completion {
        label: def.name.clone(),
        kind: CompletionKind::Def(def.kind),
        detail,
    }
}
