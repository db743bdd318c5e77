//! Parsing one long list of an item in pieces, so that a large item is parsed on several
//! threads instead of one.
//!
//! The splitter finds the list (an action block's actions, a world's parts, the operands of
//! a condition joined by `and`, a state's branches, the fields of a planar base's or a gate
//! world's block) and where its pieces likely start
//! ([`List`]). The item is
//! parsed once with the list's text blanked out (same length, so every span stays right;
//! a condition becomes `true`), each piece with the rule for the list's
//! elements, and the elements near each piece's end once more with the text after the piece:
//! an element's parse may look past its end (for an option or a rotation that could
//! follow), so a piece's last elements are kept only where the text after the piece changes
//! nothing. The list's elements are then put into the blanked item's empty list.
//!
//! Any doubt — a syntax error, a diagnostic, a name spelled like an item keyword, a piece
//! whose end parses differently, a list that is not where the splitter said — returns
//! `None`, and the caller parses the item whole. The result is therefore always the whole
//! item's parse, only sooner (the tests and the fuzz target compare the two with pieces of
//! a few bytes).

use pest::Parser as _;
use pest::iterators::Pairs;

use super::ast::*;
use super::parse::{
    Conv, Grammar, P, Rule, drop_duplicate_fields, is_expr, item_rules, reserved_name,
    syntax_error_of,
};
use super::split::{Chunk, List, ListKind};
use crate::diagnostic::Diagnostic;
use crate::pddl::Diags;
use crate::span::{FileId, Span};

/// What one piece of a list parsed to.
pub(crate) enum Parts {
    Actions(Vec<Expr>),
    WorldParts(Vec<WorldPart>),
    /// A condition's operands, and where the first starts and the last ends in the file (as
    /// the grammar's rules span them: with the blanks after an operand).
    Conds(Vec<Cond>, usize, usize),
    /// A state's branches as their actions and transitions, in order.
    Branches(Vec<BranchPart>),
    /// A block's fields, with those whose name an earlier one has (the whole list drops
    /// them once put together).
    Fields(Vec<Field>),
}

/// An action that starts a branch of a state, or a transition of the branch before it.
pub(crate) enum BranchPart {
    Action(Expr),
    Transition(Transition),
}

/// Elements that start this close to their piece's end are checked against the text after
/// the piece, besides the last one: what an element's parse reads past its end is a few
/// tokens (a keyword, a name or number after it), so one that ends just before a short last
/// element might read past the piece.
const CHECKED_TAIL: usize = 256;

/// Parses the piece `range` of `list` in `chunk`. With `into`, the parts of an earlier piece
/// of the same list (the first of the pieces a thread parsed one after another), the
/// elements are appended to those and the result holds none: each element is written once,
/// where the whole list goes, unless another thread parsed part of the list. After a
/// `None`, `into` is not to be used.
pub(crate) fn parse_piece(
    file: FileId,
    text: &str,
    chunk: &Chunk,
    list: &List,
    range: std::ops::Range<usize>,
    into: Option<&mut Parts>,
) -> Option<Parts> {
    let kind = list.kind;
    let (rule, one) = match kind {
        ListKind::Actions => (Rule::piece_actions, Rule::one_action),
        ListKind::WorldParts => (Rule::piece_world_parts, Rule::one_world_part),
        ListKind::Conds => (Rule::piece_conds, Rule::one_cond),
        ListKind::Branches => (Rule::piece_branches, Rule::one_branch_part),
        ListKind::Fields => (Rule::piece_fields, Rule::one_field),
    };
    let src = text.get(range.clone())?;
    let pairs = Grammar::parse(rule, src).ok()?;
    if chunk.keywords_inside && reserved_name(file, range.start, &pairs, &mut Diags::new()) {
        return None;
    }
    let first = range.start == list.body().start;
    // A condition's first piece starts with an operand, every other one with an `and`.
    if kind == ListKind::Conds && pairs.peek().is_some_and(|p| p.as_rule() == Rule::k_and) == first
    {
        return None;
    }
    let elements: Vec<P> = pairs
        .filter(|p| !matches!(p.as_rule(), Rule::EOI | Rule::k_and))
        .collect();
    let tail = src.len().saturating_sub(CHECKED_TAIL);
    let first_checked = elements
        .iter()
        .position(|e| e.as_span().start() >= tail)
        .unwrap_or(elements.len())
        .min(elements.len().saturating_sub(1));
    for e in &elements[first_checked..] {
        let at = range.start + e.as_span().start();
        let alone = Grammar::parse(one, text.get(at..chunk.end)?).ok()?;
        if !same_tree(e, range.start, alone, at) {
            return None;
        }
    }
    // Sized once, as a whole item's lists are: a vector grown by doubling copies itself.
    // A piece's vector that is to take the following pieces' elements has room for as many
    // as the rest of the list would hold at this piece's density (room never written costs
    // no memory).
    let n = if into.is_none() {
        let rest = list.body().end.saturating_sub(range.start);
        let all = elements.len().saturating_mul(rest) / range.len().max(1);
        all + all / 8
    } else {
        0
    };
    quietly(file, text, range.start, chunk.end, |c| {
        Some(match kind {
            ListKind::Actions => {
                let into = into.and_then(|p| match p {
                    Parts::Actions(v) => Some(v),
                    _ => None,
                });
                let elements = elements
                    .into_iter()
                    .filter(|p| is_expr(p.as_rule()))
                    .map(|p| c.expr(p));
                Parts::Actions(fill(into, n, elements))
            }
            ListKind::WorldParts => {
                let into = into.and_then(|p| match p {
                    Parts::WorldParts(v) => Some(v),
                    _ => None,
                });
                let elements = elements.into_iter().filter_map(|p| c.world_part(p));
                Parts::WorldParts(fill(into, n, elements))
            }
            ListKind::Conds => {
                let start = range.start + elements.first()?.as_span().start();
                let end = range.start + elements.last()?.as_span().end();
                let into = into.and_then(|p| match p {
                    Parts::Conds(v, ..) => Some(v),
                    _ => None,
                });
                let elements = elements.into_iter().map(|p| c.cond(p));
                Parts::Conds(fill(into, n, elements), start, end)
            }
            ListKind::Branches => {
                let into = into.and_then(|p| match p {
                    Parts::Branches(v) => Some(v),
                    _ => None,
                });
                let elements = elements.into_iter().filter_map(|p| match p.as_rule() {
                    Rule::transition => c.transition(p).map(BranchPart::Transition),
                    r if is_expr(r) => Some(BranchPart::Action(c.expr(p))),
                    _ => None,
                });
                Parts::Branches(fill(into, n, elements))
            }
            ListKind::Fields => {
                let into = into.and_then(|p| match p {
                    Parts::Fields(v) => Some(v),
                    _ => None,
                });
                let elements = elements.into_iter().filter_map(|p| c.field(p).map(|f| f.1));
                Parts::Fields(fill(into, n, elements))
            }
        })
    })
}

/// `elements` appended to `into` (and an empty vector), or in a vector of their own with
/// room for `n`.
fn fill<T>(into: Option<&mut Vec<T>>, n: usize, elements: impl Iterator<Item = T>) -> Vec<T> {
    match into {
        Some(v) => {
            v.extend(elements);
            Vec::new()
        }
        None => {
            let mut v = Vec::with_capacity(n);
            v.extend(elements);
            v
        }
    }
}

/// What `f` makes with a tree converter for text that starts at `base` in the file `text`,
/// when the conversion reports nothing (a diagnostic makes the caller parse the item whole,
/// which reports it where a whole parse does).
fn quietly<T>(
    file: FileId,
    text: &str,
    base: usize,
    end: usize,
    f: impl FnOnce(&mut Conv) -> Option<T>,
) -> Option<T> {
    let mut diags = Diags::new();
    let out = f(&mut Conv {
        file,
        text,
        base,
        end,
        diags: &mut diags,
    });
    out.filter(|_| diags.as_slice().is_empty())
}

/// True when `alone` (parsed at `alone_base`) starts with a pair of the same rules and spans
/// as `e` (parsed at `base`), all the way down.
fn same_tree(e: &P, base: usize, alone: Pairs<Rule>, alone_base: usize) -> bool {
    let Some(a) = alone.into_iter().next() else {
        return false;
    };
    let key = |p: &P, base: usize| {
        let s = p.as_span();
        (p.as_rule(), base + s.start(), base + s.end())
    };
    key(e, base) == key(&a, alone_base)
        && e.clone()
            .into_inner()
            .flatten()
            .map(|p| key(&p, base))
            .eq(a.into_inner().flatten().map(|p| key(&p, alone_base)))
}

/// Parses `chunk` with the text of `list` blanked out (a comment of the same length, after
/// `true` for a condition): the item with an empty list, or with `true` for the condition.
pub(crate) fn parse_blanked(file: FileId, text: &str, chunk: &Chunk, list: &List) -> Option<Item> {
    let (rule, _) = item_rules(chunk.keyword)?;
    let mut bytes = text.get(chunk.start..chunk.end)?.as_bytes().to_vec();
    let body = list.body();
    let mut inside = bytes.get_mut(body.start - chunk.start..body.end - chunk.start)?;
    if list.kind == ListKind::Conds {
        let (head, rest) = inside.split_at_mut_checked(4)?;
        head.copy_from_slice(b"true");
        inside = rest;
    }
    blank_out(inside);
    // The list lies between two braces, or starts and ends at a token, so the blanked text
    // holds whole characters only.
    let blanked = String::from_utf8(bytes).ok()?;
    let pairs = Grammar::parse(rule, &blanked).ok()?;
    if chunk.keywords_inside && reserved_name(file, chunk.start, &pairs, &mut Diags::new()) {
        return None;
    }
    quietly(file, text, chunk.start, chunk.end, |c| {
        pairs.into_iter().next().and_then(|p| c.item(p))
    })
}

/// The syntax error of `chunk` when the pieces of `list` before `keep` parsed and the one
/// from `failed` (after `keep`) does not: the item is parsed with the list's text before
/// `keep` blanked out (a comment, passed with one search), so that the parse and pest's
/// second parse that explains the error read the list from `keep` only. `None` when there
/// is too little to blank, or the error is not in the piece that does not parse.
///
/// The error is the whole item's: `keep` is where a piece starts (for a condition, its first
/// operand), every element before it parsed alone and ends where the whole item's parse ends
/// it, so the whole parse reaches `keep` between two elements, as the blanked one does
/// after the list's start; from there the two read the same text. What the whole parse
/// tries inside the blanked elements, or just after them (an option that might follow the
/// last), lies before `failed`, and pest reports only the farthest place it tried.
pub(crate) fn syntax_error_after(
    file: FileId,
    text: &str,
    chunk: &Chunk,
    list: &List,
    keep: usize,
    failed: usize,
) -> Option<Diagnostic> {
    let body = list.body();
    // A piece of branches may start inside a branch, where the list cannot start.
    if keep < body.start + 4 || keep > failed || list.kind == ListKind::Branches {
        return None;
    }
    let mut bytes = text.get(chunk.start..chunk.end)?.as_bytes().to_vec();
    blank_out(bytes.get_mut(body.start - chunk.start..keep - chunk.start)?);
    let src = String::from_utf8(bytes).ok()?;
    let (at, diag) = syntax_error_of(file, text, chunk.start, &src, chunk.keyword)?;
    (chunk.start + at >= failed).then_some(diag)
}

/// Turns `text` into a comment of the same length, which the grammar skips with one search
/// for its end (spaces are skipped one at a time).
fn blank_out(text: &mut [u8]) {
    text.fill(b' ');
    if let [a, b, .., y, z] = text {
        (*a, *b, *y, *z) = (b'/', b'*', b'*', b'/');
    }
}

/// Puts the pieces' elements, in order, into the empty list of the blanked item. False when
/// the item has no empty list where `list` is.
pub(crate) fn splice(item: &mut Item, list: &List, parts: Vec<Parts>, diags: &mut Diags) -> bool {
    match list.kind {
        ListKind::Conds => return splice_cond(item, list, parts),
        ListKind::Branches => return splice_branches(item, list, parts),
        ListKind::Fields => return splice_fields(item, list, parts, diags),
        ListKind::Actions | ListKind::WorldParts => {}
    }
    let slot = match (&mut item.kind, list.kind) {
        (ItemKind::World(w), ListKind::WorldParts) => match &mut w.kind {
            WorldKind::Scene(v) if v.is_empty() => Slot::WorldParts(v),
            _ => return false,
        },
        (ItemKind::Action(d), ListKind::Actions) => block_at(&mut d.body, list),
        (ItemKind::Task(d), ListKind::Actions) => block_at(&mut d.body, list),
        (ItemKind::Bind(b), ListKind::Actions) => b
            .actions
            .iter_mut()
            .map(|a| block_at(&mut a.body, list))
            .find(|s| !matches!(s, Slot::None))
            .unwrap_or(Slot::None),
        _ => Slot::None,
    };
    match slot {
        Slot::Actions(v) => gather(v, parts, |p| match p {
            Parts::Actions(x) => Some(x),
            _ => None,
        }),
        Slot::WorldParts(v) => gather(v, parts, |p| match p {
            Parts::WorldParts(x) => Some(x),
            _ => None,
        }),
        Slot::None => false,
    }
}

/// Appends the pieces' elements, in order, to the empty `v`: the first piece's vector
/// becomes `v` and takes the others' (it has room for them, see `parse_piece`), so only the
/// rest are copied. False when `take` finds a piece of another kind.
fn gather<T>(
    v: &mut Vec<T>,
    parts: Vec<Parts>,
    mut take: impl FnMut(Parts) -> Option<Vec<T>>,
) -> bool {
    let total: usize = parts.iter().map(Parts::len).sum();
    for p in parts {
        let Some(x) = take(p) else { return false };
        if v.is_empty() {
            *v = x;
            v.reserve(total - v.len());
        } else {
            v.extend(x);
        }
    }
    true
}

/// Puts a condition's operands in place of the `true` that stands for them in the blanked
/// item: the condition as the whole item's parse reads it, one operand alone or their `and`.
fn splice_cond(item: &mut Item, list: &List, parts: Vec<Parts>) -> bool {
    let slot = match &mut item.kind {
        ItemKind::Predicate(d) => &mut d.body,
        ItemKind::Task(d) => match d.goal.as_deref_mut() {
            Some(goal) => goal,
            None => return false,
        },
        _ => return false,
    };
    if slot.kind != CondKind::True || slot.span.start as usize != list.open {
        return false;
    }
    let (mut all, mut start, mut end) = (Vec::new(), usize::MAX, 0);
    let gathered = gather(&mut all, parts, |p| match p {
        Parts::Conds(x, from, to) => {
            start = start.min(from);
            end = end.max(to);
            Some(x)
        }
        _ => None,
    });
    if !gathered {
        return false;
    }
    *slot = match all.len() {
        0 => return false,
        1 => all.pop().expect("one operand: checked by the length"),
        _ => Cond {
            kind: CondKind::And(all),
            span: Span::new(slot.span.file, start, end),
        },
    };
    true
}

/// Puts a state's branches into the blanked item's state without any: an action starts a
/// branch and the transitions after it are its own. False when the state is not there, or
/// a branch would have no action or no transition (which the whole parse reports).
fn splice_branches(item: &mut Item, list: &List, parts: Vec<Parts>) -> bool {
    let slot = match &mut item.kind {
        ItemKind::Action(d) => state_at(&mut d.body, list),
        ItemKind::Task(d) => state_at(&mut d.body, list),
        ItemKind::Bind(b) => b
            .actions
            .iter_mut()
            .find_map(|a| state_at(&mut a.body, list)),
        _ => None,
    };
    let Some(branches) = slot else {
        return false;
    };
    // Each branch's transitions, counted first: its vector is then built at its length, as
    // a whole parse builds it, rather than grown by doubling into fresh memory.
    let mut counts: Vec<usize> = Vec::new();
    for p in &parts {
        let Parts::Branches(x) = p else { return false };
        for e in x {
            match e {
                BranchPart::Action(_) => counts.push(0),
                BranchPart::Transition(_) => match counts.last_mut() {
                    Some(n) => *n += 1,
                    None => return false,
                },
            }
        }
    }
    branches.reserve_exact(counts.len());
    let mut counts = counts.into_iter();
    for p in parts {
        let Parts::Branches(x) = p else { return false };
        for e in x {
            match e {
                BranchPart::Action(action) => branches.push(Branch {
                    action,
                    transitions: Vec::with_capacity(counts.next().unwrap_or(0)),
                }),
                BranchPart::Transition(t) => match branches.last_mut() {
                    Some(b) => b.transitions.push(t),
                    None => return false,
                },
            }
        }
    }
    !branches.is_empty() && branches.iter().all(|b| !b.transitions.is_empty())
}

/// Puts a block's fields into the blanked item's empty block (a planar base's, a gate
/// world's), and drops and reports those whose name an earlier one has, as the whole
/// block's conversion does.
fn splice_fields(item: &mut Item, list: &List, parts: Vec<Parts>, diags: &mut Diags) -> bool {
    let holds = |span: &Span| span.start as usize <= list.node && list.close < span.end as usize;
    let slot = match &mut item.kind {
        ItemKind::Robot(r) => r.parts.iter_mut().find_map(|p| match p {
            RobotPart::Base(v, span) if holds(span) => Some(v),
            _ => None,
        }),
        ItemKind::World(w) => match &mut w.kind {
            WorldKind::Gates(v, span) if holds(span) => Some(v),
            _ => None,
        },
        _ => None,
    };
    let Some(fields) = slot.filter(|v| v.is_empty()) else {
        return false;
    };
    let gathered = gather(fields, parts, |p| match p {
        Parts::Fields(x) => Some(x),
        _ => None,
    });
    if gathered {
        drop_duplicate_fields(fields, diags);
    }
    gathered
}

/// The branches of the state without any in `e` whose keyword starts at `list.node` and
/// whose `}` is `list.close`.
fn state_at<'a>(e: &'a mut Expr, list: &List) -> Option<&'a mut Vec<Branch>> {
    let (start, end) = (e.span.start as usize, e.span.end as usize);
    if !(start <= list.node && list.close < end) {
        return None;
    }
    match &mut e.kind {
        ExprKind::Sequence(v)
        | ExprKind::Parallel(v)
        | ExprKind::Checkpoint(v)
        | ExprKind::Repeat(_, v) => v.iter_mut().find_map(|x| state_at(x, list)),
        ExprKind::Automaton(a) => a.states.iter_mut().find_map(|s| {
            let here = s.span.start as usize == list.node && s.span.end as usize == list.close + 1;
            if here {
                s.branches.is_empty().then_some(&mut s.branches)
            } else {
                s.branches
                    .iter_mut()
                    .find_map(|b| state_at(&mut b.action, list))
            }
        }),
        _ => None,
    }
}

/// Where a list's elements go.
enum Slot<'a> {
    Actions(&'a mut Vec<Expr>),
    WorldParts(&'a mut Vec<WorldPart>),
    None,
}

impl Parts {
    /// Where the elements of a piece that starts at `piece_start` begin: at the piece's
    /// start, or for a condition at its first operand (after the `and`).
    pub(crate) fn elements_start(&self, piece_start: usize) -> usize {
        match self {
            Parts::Conds(_, start, _) => *start,
            Parts::Actions(_) | Parts::WorldParts(_) | Parts::Branches(_) | Parts::Fields(_) => {
                piece_start
            }
        }
    }

    fn len(&self) -> usize {
        match self {
            Parts::Actions(v) => v.len(),
            Parts::WorldParts(v) => v.len(),
            Parts::Conds(v, ..) => v.len(),
            Parts::Branches(v) => v.len(),
            Parts::Fields(v) => v.len(),
        }
    }
}

/// The empty block in `e` whose keyword starts at `list.node` and whose `}` is `list.close`.
fn block_at<'a>(e: &'a mut Expr, list: &List) -> Slot<'a> {
    let (start, end) = (e.span.start as usize, e.span.end as usize);
    if !(start <= list.node && list.close < end) {
        return Slot::None;
    }
    let here = start == list.node && end == list.close + 1;
    let inner: &'a mut [Expr] = match &mut e.kind {
        ExprKind::Sequence(v) | ExprKind::Parallel(v) | ExprKind::Checkpoint(v) => {
            if here {
                return if v.is_empty() {
                    Slot::Actions(v)
                } else {
                    Slot::None
                };
            }
            v
        }
        ExprKind::Repeat(_, v) => v,
        ExprKind::Automaton(a) => {
            return a
                .states
                .iter_mut()
                .flat_map(|s| s.branches.iter_mut())
                .map(|b| block_at(&mut b.action, list))
                .find(|s| !matches!(s, Slot::None))
                .unwrap_or(Slot::None);
        }
        _ => return Slot::None,
    };
    inner
        .iter_mut()
        .map(|x| block_at(x, list))
        .find(|s| !matches!(s, Slot::None))
        .unwrap_or(Slot::None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ctask::split::split_with;

    fn chunk(text: &str) -> Chunk {
        let mut d = Diags::new();
        let mut chunks = split_with(FileId(0), text, &mut d, 1);
        assert!(d.as_slice().is_empty(), "{:?}", d.as_slice());
        chunks.remove(0)
    }

    #[test]
    fn a_piece_that_ends_inside_an_element_is_refused() {
        let text = "action a = sequence { f() pose arm at (0, 0, 0) rpy (0, 0, 1) g() }";
        let c = chunk(text);
        let list = c.list.as_deref().expect("the block has places to cut");
        assert_eq!(list.kind, ListKind::Actions);
        let open = list.open + 1;
        // `rpy` after `at (…)` belongs to the pose: it is no place to cut, and a piece that
        // ends before it would end the pose too early.
        let rpy = text.find("rpy").expect("in the text");
        assert!(!list.cuts.contains(&rpy), "{:?}", list.cuts);
        assert!(parse_piece(FileId(0), text, &c, list, open..rpy, None).is_none());
        // A piece that ends where an element ends is kept.
        let g = text.find("g()").expect("in the text");
        assert!(list.cuts.contains(&g));
        let Some(Parts::Actions(v)) = parse_piece(FileId(0), text, &c, list, open..g, None) else {
            panic!("the piece before `g()` parses");
        };
        assert_eq!(v.len(), 2);
    }

    #[test]
    fn the_blanked_item_takes_the_pieces() {
        let text = "task t in w = parallel { a() sequence { b() c() } d() }";
        let c = chunk(text);
        let list = c.list.as_deref().expect("the block has places to cut");
        let mut item = parse_blanked(FileId(0), text, &c, list).expect("parses");
        let cut = list.cuts[0];
        let parts: Vec<Parts> = [list.open + 1..cut, cut..list.close]
            .into_iter()
            .map(|r| parse_piece(FileId(0), text, &c, list, r, None).expect("parses"))
            .collect();
        assert!(splice(&mut item, list, parts, &mut Diags::new()));
        let whole = super::super::parse::parse_item(
            FileId(0),
            text,
            0,
            text.len(),
            "task",
            false,
            &mut Diags::new(),
        );
        assert_eq!(Some(item), whole);
    }
}
