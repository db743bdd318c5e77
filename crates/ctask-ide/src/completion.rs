//! Completion that knows where it is: the tokens before the cursor say what kind of name
//! fits there (an entity where an entity goes, a group after `move`, a sampler after
//! `from`, a planner after `via`, …), and only names of that kind are offered, the most
//! relevant first: names local to the cursor, the keywords of the forms that fit there,
//! the file's own names, imported ones, built-ins, and other keywords.

use rustc_hash::FxHashSet;

use crate::analysis::{Analysis, MAIN};
use crate::keywords::{ITEM_KEYWORDS, KEYWORDS, PDDL_KEYWORDS, PDDL_WORDS};
use ctask_check::ctask::builtins::{BUILTIN_PLANNERS, BUILTIN_PREDICATES, BUILTIN_SAMPLERS};
use ctask_check::ctask::names::{DefId, DefKind};
use ctask_syntax::ctask::ast::{DomainSource, ItemKind};
use ctask_syntax::ctask::{Token, TokenKind};

/// The most items one answer holds. A longer list is cut (after keeping only the names
/// that start with the word typed so far) and marked incomplete, so that the editor asks
/// again as the word grows.
pub const MAX_COMPLETIONS: usize = 200;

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
    /// Lower is more relevant: 0 for names local to the cursor, 1 for the keywords of the
    /// forms that fit the position (`sequence` where an action starts), 2 for the file's
    /// own definitions, 3 for imported ones, 4 for built-ins, 5 for other keywords.
    pub relevance: u8,
}

/// The completions at one position, most relevant first.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Completions {
    pub items: Vec<Completion>,
    /// True when the list was cut at [`MAX_COMPLETIONS`].
    pub incomplete: bool,
}

/// The kinds of name that fit at a position.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Want {
    /// Nothing is known: every name in scope, built-ins and keywords.
    Anything,
    /// The start of an action: actions and the keywords of action forms.
    Action,
    /// A condition: predicates, facts, domains (for `domain.pred`) and `not`, `true`, ….
    Condition,
    /// An argument or a world entity: parameters, placeholders and entities.
    Entity,
    /// A group of joints: a `group`, a chain or the base.
    Group,
    Config,
    Hand,
    Sampler,
    Planner,
    Domain,
    World,
    Fact,
    Class,
    /// A parameter's kind: the entity kinds and the classes.
    Kind,
    State,
    Chain,
}

/// The keywords that start an action.
const ACTION_KEYWORDS: &[&str] = &[
    "sequence",
    "parallel",
    "repeat",
    "checkpoint",
    "move",
    "poses",
    "pose",
    "tsr",
    "hand",
    "attach",
    "detach",
    "set",
    "plan",
    "automaton",
    "traverse",
];

/// The kinds a parameter may be declared with, besides classes.
const ENTITY_KINDS: &[&str] = &["object", "surface", "obstacle", "region", "entity"];

/// The completions at byte `offset` of the analysed file. The editor filters them by the
/// word typed so far; this function decides what fits the position.
pub fn completions(a: &Analysis, offset: usize) -> Completions {
    let text = &a.sources.get(MAIN).text;
    let offset = clamp(text, offset);
    let before = &text[..offset];
    let start = word_start(before);
    let typed = &before[start..];
    let mut out = Out {
        a,
        items: Vec::new(),
        seen: FxHashSet::default(),
    };
    collect(a, offset, start, &mut out);
    let mut items = out.items;
    let mut incomplete = false;
    if items.len() > MAX_COMPLETIONS {
        let typed = typed.to_ascii_lowercase();
        items.retain(|c| c.label.to_ascii_lowercase().starts_with(&typed));
        incomplete = true;
    }
    items.sort_by(|x, y| (x.relevance, &x.label).cmp(&(y.relevance, &y.label)));
    if items.len() > MAX_COMPLETIONS {
        items.truncate(MAX_COMPLETIONS);
        incomplete = true;
    }
    Completions { items, incomplete }
}

struct Out<'a> {
    a: &'a Analysis,
    items: Vec<Completion>,
    seen: FxHashSet<(String, CompletionKind)>,
}

impl Out<'_> {
    fn push(&mut self, c: Completion) {
        if self.seen.insert((c.label.clone(), c.kind)) {
            self.items.push(c);
        }
    }

    fn def(&mut self, d: DefId) {
        let c = def_item(self.a, d);
        self.push(c);
    }

    /// A keyword that may stand anywhere in the item.
    fn keyword(&mut self, k: &str) {
        self.keyword_ranked(k, 5);
    }

    /// A keyword of a form that fits the position.
    fn form(&mut self, k: &str) {
        self.keyword_ranked(k, 1);
    }

    fn keyword_ranked(&mut self, k: &str, relevance: u8) {
        self.push(Completion {
            label: k.to_string(),
            kind: CompletionKind::Keyword,
            detail: "keyword".to_string(),
            relevance,
        });
    }

    fn builtin(&mut self, name: &str) {
        if let Some(b) = crate::builtins::find(name) {
            self.push(Completion {
                label: b.name.to_string(),
                kind: CompletionKind::Builtin,
                detail: format!("{}: {}", b.kind, b.signature),
                relevance: 4,
            });
        }
    }

    /// The globals for which `keep` holds.
    fn globals(&mut self, keep: impl Fn(&ctask_check::ctask::names::Def) -> bool) {
        let ix = &self.a.names;
        let ids: Vec<DefId> = ix.all_globals().filter(|g| keep(ix.def(*g))).collect();
        for g in ids {
            self.def(g);
        }
    }

    fn locals(&mut self, offset: usize, keep: impl Fn(DefKind) -> bool) {
        let ix = &self.a.names;
        let ids: Vec<DefId> = ix
            .locals_at(MAIN, offset)
            .into_iter()
            .filter(|l| keep(ix.def(*l).kind))
            .collect();
        for l in ids {
            self.def(l);
        }
    }
}

fn collect(a: &Analysis, offset: usize, start: usize, out: &mut Out<'_>) {
    let text = &a.sources.get(MAIN).text;
    let before = &text[..offset];
    let ix = &a.names;

    // `domain.` completes the domain's predicates.
    if before[..start].ends_with('.') {
        let qual = &before[..start - 1];
        let qual = &qual[word_start(qual)..];
        if let Some(d) = ix.global(qual, DefKind::Domain) {
            let ids: Vec<DefId> = ix
                .domain_members(d)
                .filter(|m| ix.def(*m).kind == DefKind::PddlPredicate)
                .collect();
            for m in ids {
                out.def(m);
            }
        }
        return;
    }

    if let Some(region) = ix.pddl_region_at(MAIN, offset) {
        let in_goal = a.module.items.iter().all(|i| match &i.kind {
            ItemKind::Domain(d) => match d.source {
                DomainSource::Inline(s) => s != region.span,
                _ => true,
            },
            _ => true,
        });
        if let Some(d) = region.domain {
            let ids: Vec<DefId> = ix.domain_members(d).collect();
            for m in ids {
                out.def(m);
            }
        }
        out.locals(offset, |k| k == DefKind::PddlVariable);
        if in_goal {
            out.globals(|d| is_entity(d.kind));
        } else {
            for k in PDDL_KEYWORDS {
                out.keyword(k);
            }
        }
        for k in PDDL_WORDS {
            out.keyword(k);
        }
        return;
    }

    // Items start in column 0, so a word there outside every item (up to its last
    // token) and outside braces starts a new item.
    let item = a.module.items.iter().find(|i| {
        let s = i.span.start as usize;
        let body = text.get(s..i.span.end as usize).unwrap_or("").trim_end();
        s < offset && offset <= s + body.len()
    });
    let at_line_start = start == 0 || text[..start].ends_with('\n');
    if item.is_none() && at_line_start && brace_depth_at(text, offset) == 0 {
        for k in ITEM_KEYWORDS {
            out.keyword(k);
        }
        return;
    }
    // An item that does not parse yet starts at its keyword in column 0.
    let item_start = item.map_or_else(
        || line_item_start(&before[..start]),
        |i| i.span.start as usize,
    );
    let toks = tokens(text, item_start, start);
    let item_word = toks.first().map_or("", |t| tok(text, t));
    let want = want(text, &toks, item_word, start);
    offer(want, offset, out);
}

/// The start of the last line of `before` that starts with a word in column 0 (an item
/// keyword, for an item the parser did not recognise).
fn line_item_start(before: &str) -> usize {
    let mut end = before.len();
    loop {
        let line = before[..end].rfind('\n').map_or(0, |i| i + 1);
        if before[line..].starts_with(|c: char| c.is_ascii_alphabetic()) || line == 0 {
            return line;
        }
        end = line - 1;
    }
}

/// How many `{` are open at `offset`, by the `.ctask` lexer (PDDL blocks count as closed).
fn brace_depth_at(text: &str, offset: usize) -> i32 {
    brace_depth(&tokens(text, 0, offset))
}

/// The `.ctask` tokens of `text[from..to]`, with spans into `text`.
fn tokens(text: &str, from: usize, to: usize) -> Vec<Token> {
    if from >= to {
        return Vec::new();
    }
    let mut toks = ctask_syntax::ctask::tokenize(MAIN, &text[from..to]);
    for t in &mut toks {
        t.span.start += from as u32;
        t.span.end += from as u32;
    }
    toks
}

fn tok<'t>(text: &'t str, t: &Token) -> &'t str {
    &text[t.span.start as usize..t.span.end as usize]
}

/// What fits after the tokens `toks` of an item that starts with `item_word`, for a word
/// at `start`.
fn want(text: &str, toks: &[Token], item_word: &str, start: usize) -> Want {
    let n = toks.len();
    let Some(last) = toks.last() else {
        return Want::Anything;
    };
    let word = |i: usize| n.checked_sub(i + 1).map_or("", |j| tok(text, &toks[j]));
    let (w1, w2, w3) = (word(0), word(1), word(2));
    let in_body = matches!(item_word, "action" | "task");
    let line = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_text = text[line..start].trim_start();
    if in_body && line_text.starts_with("accept") && matches!(w1, "accept" | ",") {
        return Want::State;
    }
    let recent = |w: &str| toks.iter().rev().take(4).any(|t| tok(text, t) == w);
    match w1 {
        "move" | "poses" | "pose" | "tsr" if in_body => return Want::Group,
        "to" if w3 == "move" => return Want::Config,
        "to" if recent("attach") => return Want::Hand,
        "hand" if in_body => return Want::Hand,
        "from" if in_body => return Want::Sampler,
        "from" if item_word == "robot" => return Want::Chain,
        "via" => return Want::Planner,
        "attach" | "detach" | "onto" => return Want::Entity,
        "plan" | "bind" => return Want::Domain,
        "in" if w3 == "task" => return Want::World,
        "in" => return Want::Entity,
        "set" => return Want::Fact,
        "not" if w2 == "set" => return Want::Fact,
        "as" => return Want::Class,
        "on" if item_word == "world" => return Want::Entity,
        "on" if item_word == "robot" => return Want::Chain,
        "start" if in_body => return Want::State,
        "until" | "when" | "and" | "or" | "not" => return Want::Condition,
        "goal" if item_word == "task" => return Want::Condition,
        _ => {}
    }
    // Inside the parentheses of the item's own parameters: kinds after `:` and `|`.
    if matches!(item_word, "action" | "predicate" | "fact" | "extern")
        && matches!(w1, ":" | "|")
        && paren_depth(toks) == 1
        && !toks.iter().any(|t| tok(text, t) == "=")
    {
        return Want::Kind;
    }
    if item_word == "bind" {
        return match w1 {
            "=" if bind_line_word(text, toks) == Some("predicate") => Want::Condition,
            "=" | "|" if bind_line_word(text, toks) == Some("type") => Want::Kind,
            "->" => Want::Action,
            "(" | "," if paren_depth(toks) > 0 => Want::Entity,
            _ => Want::Anything,
        };
    }
    if item_word == "predicate" && w1 == "=" {
        return Want::Condition;
    }
    if w1 == "->" && in_body {
        return Want::State;
    }
    // Arguments of a call.
    if matches!(w1, "(" | ",") && paren_depth(toks) > 0 && in_body {
        return Want::Entity;
    }
    if in_body {
        // `action a(…) =`, `task t in w =`, right after the `{` of a block, or at the start
        // of a line in one: an action starts here.
        if w1 == "=" {
            return Want::Action;
        }
        let starts_line = line_text.is_empty();
        if (last.kind == TokenKind::LBrace || starts_line)
            && paren_depth(toks) == 0
            && innermost_block(text, toks)
        {
            return Want::Action;
        }
    }
    Want::Anything
}

/// True when the innermost open `{` of `toks` opens a block of actions (not the fields of
/// a `tsr` or the body of an `automaton`).
fn innermost_block(text: &str, toks: &[Token]) -> bool {
    let mut open: Vec<usize> = Vec::new();
    for (i, t) in toks.iter().enumerate() {
        match t.kind {
            TokenKind::LBrace => open.push(i),
            TokenKind::RBrace => {
                open.pop();
            }
            _ => {}
        }
    }
    let Some(&i) = open.last() else {
        return false;
    };
    let before = |k: usize| i.checked_sub(k).map_or("", |j| tok(text, &toks[j]));
    before(1) != "automaton" && before(2) != "tsr"
}

/// The first word of the binding line the last token is on (`type`, `predicate`, `action`).
fn bind_line_word<'t>(text: &'t str, toks: &[Token]) -> Option<&'t str> {
    toks.iter()
        .rev()
        .map(|t| tok(text, t))
        .find(|w| matches!(*w, "type" | "predicate" | "action"))
}

fn paren_depth(toks: &[Token]) -> i32 {
    toks.iter().fold(0, |d, t| match t.kind {
        TokenKind::LParen => d + 1,
        TokenKind::RParen => (d - 1).max(0),
        _ => d,
    })
}

fn brace_depth(toks: &[Token]) -> i32 {
    toks.iter().fold(0, |d, t| match t.kind {
        TokenKind::LBrace => d + 1,
        TokenKind::RBrace => (d - 1).max(0),
        _ => d,
    })
}

fn is_entity(k: DefKind) -> bool {
    matches!(
        k,
        DefKind::Object | DefKind::Surface | DefKind::Region | DefKind::Obstacle
    )
}

/// Whether an `extern` definition is of the given kind (`sampler`, `planner`, `predicate`),
/// from its signature.
fn extern_is(d: &ctask_check::ctask::names::Def, what: &str) -> bool {
    d.kind == DefKind::Extern
        && d.signature
            .strip_prefix("extern ")
            .is_some_and(|s| s.starts_with(what))
}

fn offer(want: Want, offset: usize, out: &mut Out<'_>) {
    match want {
        Want::Anything => {
            out.locals(offset, |_| true);
            out.globals(|_| true);
            for b in crate::builtins::all() {
                out.builtin(b.name);
            }
            for k in KEYWORDS {
                out.keyword(k);
            }
        }
        Want::Action => {
            out.globals(|d| d.kind == DefKind::Action);
            for k in ACTION_KEYWORDS {
                out.form(k);
            }
        }
        Want::Condition => {
            out.locals(offset, |k| k == DefKind::Param || k == DefKind::Placeholder);
            out.globals(|d| {
                matches!(d.kind, DefKind::Predicate | DefKind::Fact | DefKind::Domain)
                    || extern_is(d, "predicate")
            });
            for p in BUILTIN_PREDICATES {
                out.builtin(p.name);
            }
            for k in ["not", "true", "false"] {
                out.form(k);
            }
        }
        Want::Entity => {
            out.locals(offset, |k| k == DefKind::Param || k == DefKind::Placeholder);
            out.globals(|d| is_entity(d.kind));
        }
        Want::Group => {
            out.globals(|d| matches!(d.kind, DefKind::Group | DefKind::Chain | DefKind::Base))
        }
        Want::Config => out.globals(|d| d.kind == DefKind::Config),
        Want::Hand => {
            out.globals(|d| d.kind == DefKind::Hand);
            for k in ["open", "close"] {
                out.form(k);
            }
        }
        Want::Sampler => {
            out.globals(|d| extern_is(d, "sampler"));
            for s in BUILTIN_SAMPLERS {
                out.builtin(s.name);
            }
        }
        Want::Planner => {
            out.globals(|d| extern_is(d, "planner"));
            for p in BUILTIN_PLANNERS {
                out.builtin(p.name);
            }
        }
        Want::Domain => out.globals(|d| d.kind == DefKind::Domain),
        Want::World => out.globals(|d| d.kind == DefKind::World),
        Want::Fact => out.globals(|d| d.kind == DefKind::Fact),
        Want::Class => out.globals(|d| d.kind == DefKind::Class),
        Want::Kind => {
            out.globals(|d| d.kind == DefKind::Class);
            for k in ENTITY_KINDS {
                out.form(k);
            }
        }
        Want::State => out.locals(offset, |k| k == DefKind::State),
        Want::Chain => out.globals(|d| matches!(d.kind, DefKind::Chain | DefKind::Base)),
    }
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

fn def_item(a: &Analysis, d: DefId) -> Completion {
    let def = a.names.def(d);
    let detail = match (def.kind, def.arity) {
        (DefKind::PddlPredicate, Some(n)) => format!("arity {n}: {}", def.signature),
        _ => def.signature.clone(),
    };
    let relevance = if def.kind.is_local() {
        0
    } else if def.name_span.file == MAIN {
        2
    } else {
        3
    };
    Completion {
        label: def.name.clone(),
        kind: CompletionKind::Def(def.kind),
        detail,
        relevance,
    }
}
