//! The PDDL parser: recursive descent over a lazily lexed token stream.
//!
//! Parsing never fails. Errors are reported as diagnostics and the parser recovers by
//! skipping to the next `)` of the construct it is in; inside formulas, a keyword (such as
//! `:effect`) or a `(` followed by a keyword (such as `(:action`) closes the open lists
//! "virtually", because it almost always means a `)` was forgotten. Nesting is limited to
//! [`MAX_DEPTH`] parentheses: deeper groups are skipped by a loop that counts parentheses,
//! so neither parsing nor dropping the tree can overflow the stack.

use std::collections::VecDeque;
use std::ops::Range;

use super::ast::*;
use super::codes;
use super::diags::Diags;
use super::intern::Symbols;
use super::lexer::{Lexer, Token, TokenKind};
use super::suggest::did_you_mean;
use crate::diagnostic::Diagnostic;
use crate::span::{FileId, Span};

/// The deepest parenthesis nesting the parser accepts. Real PDDL stays far below it.
pub const MAX_DEPTH: usize = 256;

const DOMAIN_SECTIONS: &[&str] = &[
    ":requirements",
    ":types",
    ":constants",
    ":predicates",
    ":action",
    ":functions",
    ":durative-action",
    ":derived",
    ":constraints",
];
const PROBLEM_SECTIONS: &[&str] = &[
    ":domain",
    ":requirements",
    ":objects",
    ":init",
    ":goal",
    ":metric",
    ":constraints",
    ":length",
];

/// Parses the PDDL in `text[range]`: any number of `(define (domain …) …)` and
/// `(define (problem …) …)` forms. Spans are byte ranges into the whole `text`, so PDDL
/// embedded in a larger file reports positions in that file. A range that is out of bounds
/// or not on character boundaries is clamped.
pub fn parse_pddl(
    file: FileId,
    text: &str,
    range: Range<usize>,
) -> (Vec<PddlItem>, Vec<Diagnostic>) {
    let mut p = Parser::new(file, text, range);
    let items = p.file();
    (items, p.diags.into_vec())
}

/// Parses the goal description in `text[range]` as the `:goal` of a problem is read: the
/// goal of a `plan` in a `.ctask` item, which the checker then lowers like a problem's
/// goal. Anything after the goal is reported.
pub fn parse_goal(file: FileId, text: &str, range: Range<usize>) -> (Gd, Vec<Diagnostic>) {
    let mut p = Parser::new(file, text, range);
    let gd = p.gd_operand("a goal description");
    let t = p.peek();
    if t.kind != TokenKind::Eof {
        p.expected("the end of the goal", t);
    }
    (gd, p.diags.into_vec())
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    file: FileId,
    diags: Diags,
    buf: VecDeque<Token>,
    /// Spans of the `(` currently open, innermost last; never longer than `MAX_DEPTH`.
    open: Vec<Span>,
    prev_end: usize,
    eof_reported: bool,
    /// Every distinct name seen so far, so that repeated names share one allocation.
    symbols: Symbols,
    /// Where the last "expected …" error was reported, so that recovery in enclosing
    /// constructs does not report the same token again.
    last_error_at: Option<u32>,
}

enum Open {
    /// Entered a list; the span is its `(`.
    Entered(Span),
    /// The list was nested too deep and has been skipped (and reported).
    Skipped(Span),
}

impl<'a> Parser<'a> {
    fn new(file: FileId, text: &'a str, range: Range<usize>) -> Self {
        let lexer = Lexer::new(file, text, range.clone());
        Parser {
            lexer,
            file,
            diags: Diags::new(),
            buf: VecDeque::with_capacity(2),
            open: Vec::new(),
            prev_end: range.start.min(text.len()),
            eof_reported: false,
            last_error_at: None,
            symbols: Symbols::default(),
        }
    }

    // ----- tokens -----

    fn peek(&mut self) -> Token {
        if self.buf.is_empty() {
            let t = self.lexer.next(&mut self.diags);
            self.buf.push_back(t);
        }
        self.buf[0]
    }

    fn peek2(&mut self) -> Token {
        self.peek();
        if self.buf.len() < 2 {
            let t = if self.buf[0].kind == TokenKind::Eof {
                self.buf[0]
            } else {
                self.lexer.next(&mut self.diags)
            };
            self.buf.push_back(t);
        }
        self.buf[1]
    }

    fn bump(&mut self) -> Token {
        let t = self.peek();
        if t.kind != TokenKind::Eof {
            self.buf.pop_front();
            self.prev_end = t.span.end as usize;
        }
        t
    }

    fn text(&self, t: Token) -> &'a str {
        self.lexer.slice(t.span)
    }

    fn lower(&self, t: Token) -> String {
        self.text(t).to_ascii_lowercase()
    }

    /// The lower-cased, interned name of a token.
    fn name_of(&mut self, t: Token) -> Name {
        let text = self.symbols.intern(self.lexer.slice(t.span));
        Name { text, span: t.span }
    }

    /// True when the token after the next is the name `word`.
    fn peek2_is_word(&mut self, word: &str) -> bool {
        let t = self.peek2();
        t.kind == TokenKind::Name && self.text(t).eq_ignore_ascii_case(word)
    }

    /// True at an action part keyword (`:effect`, …) or at `(` followed by a keyword: inside
    /// a formula or a list this means the list was left unclosed and the next part of the
    /// enclosing form begins. Other keywords are just misplaced and get skipped.
    fn at_recovery_point(&mut self) -> bool {
        let t = self.peek();
        match t.kind {
            TokenKind::Keyword => ACTION_PARTS
                .iter()
                .any(|k| self.text(t).eq_ignore_ascii_case(k)),
            TokenKind::LParen => self.peek2().kind == TokenKind::Keyword,
            _ => false,
        }
    }

    fn span_from(&self, open: Span) -> Span {
        Span::new(
            self.file,
            open.start as usize,
            self.prev_end.max(open.end as usize),
        )
    }

    // ----- diagnostics -----

    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// What to show for a token in "found …", and the span to report it at.
    fn describe(&mut self, t: Token) -> (String, Span) {
        match t.kind {
            TokenKind::Eof => ("end of file".to_string(), t.span),
            TokenKind::LParen
                if self.buf.front() == Some(&t) && self.peek2().kind == TokenKind::Keyword =>
            {
                let k = self.peek2();
                (format!("`({}`", clip(self.text(k))), t.span.join(k.span))
            }
            _ => (format!("`{}`", clip(self.text(t))), t.span),
        }
    }

    /// Reports "expected {what}, found {t}" unless an error was already reported at `t`.
    fn expected(&mut self, what: &str, t: Token) {
        if self.last_error_at == Some(t.span.start) {
            return;
        }
        self.last_error_at = Some(t.span.start);
        if t.kind == TokenKind::Eof {
            // Running out of input is reported once, as an unclosed parenthesis.
            return;
        }
        let (found, span) = self.describe(t);
        let mut d = Diagnostic::error(
            codes::UNEXPECTED_TOKEN,
            format!("expected {what}, found {found}"),
            span,
        );
        if let Some(&open) = self.open.last()
            && t.kind != TokenKind::RParen
            && (t.kind == TokenKind::Keyword || t.kind == TokenKind::LParen)
        {
            d = d.with_label(open, "this `(` may be missing its `)`");
        }
        self.push(d);
    }

    fn unsupported(&mut self, code: &'static str, message: String, span: Span) {
        self.push(Diagnostic::error(code, message, span));
    }

    /// Reports the innermost unclosed `(` (once per parse) and forgets it.
    fn unclosed(&mut self) {
        let Some(inner) = self.open.pop() else { return };
        if std::mem::replace(&mut self.eof_reported, true) {
            return;
        }
        let mut d = Diagnostic::error(
            codes::UNCLOSED_PAREN,
            "unclosed `(`: the input ends before its `)`",
            inner,
        );
        if let Some(&outer) = self.open.first() {
            d = d.with_label(outer, "the outermost unclosed `(` is here");
        }
        self.push(d);
    }

    // ----- parentheses -----

    /// Enters the list at the next token (which must be `(`), or skips it when it would
    /// nest deeper than `MAX_DEPTH`.
    fn enter(&mut self) -> Open {
        let t = self.peek();
        debug_assert_eq!(t.kind, TokenKind::LParen, "enter is only called at `(`");
        if self.open.len() >= MAX_DEPTH {
            self.push(Diagnostic::error(
                codes::NESTING_TOO_DEEP,
                format!("nesting deeper than {MAX_DEPTH} levels"),
                t.span,
            ));
            self.skip_group();
            return Open::Skipped(t.span);
        }
        self.bump();
        self.open.push(t.span);
        Open::Entered(t.span)
    }

    /// Skips a balanced group starting at the next `(` without recursion.
    fn skip_group(&mut self) {
        let start = self.bump();
        let mut depth = 1usize;
        loop {
            let t = self.bump();
            match t.kind {
                TokenKind::LParen => depth += 1,
                TokenKind::RParen => {
                    depth -= 1;
                    if depth == 0 {
                        return;
                    }
                }
                TokenKind::Eof => {
                    // Report the skipped group's opener as the unclosed one.
                    self.open.push(start.span);
                    self.unclosed();
                    return;
                }
                _ => {}
            }
        }
    }

    /// Skips one token, or one balanced group; never a `)`, which belongs to the caller.
    fn skip_item(&mut self) {
        match self.peek().kind {
            TokenKind::LParen => self.skip_group(),
            TokenKind::RParen | TokenKind::Eof => {}
            _ => {
                self.bump();
            }
        }
    }

    /// Finishes the innermost open list: consumes its `)`, skipping (and reporting, with
    /// `expected` describing what would have been valid) anything before it. With `recover`,
    /// a recovery point closes the list without consuming anything.
    fn close(&mut self, expected: Option<&str>, recover: bool) {
        let mut reported = false;
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::RParen => {
                    self.bump();
                    self.open.pop();
                    return;
                }
                TokenKind::Eof => {
                    self.unclosed();
                    return;
                }
                _ => {
                    if !reported {
                        if let Some(what) = expected {
                            self.expected(what, t);
                        }
                        reported = true;
                    }
                    if recover && self.at_recovery_point() {
                        self.open.pop();
                        return;
                    }
                    self.skip_item();
                }
            }
        }
    }

    fn expect_name(&mut self, what: &str) -> Option<Name> {
        let t = self.peek();
        if t.kind == TokenKind::Name {
            self.bump();
            Some(self.name_of(t))
        } else {
            self.expected(what, t);
            None
        }
    }

    // ----- files and forms -----

    fn file(&mut self) -> Vec<PddlItem> {
        let mut items = Vec::new();
        let mut in_garbage = false;
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::Eof => break,
                TokenKind::LParen => {
                    in_garbage = false;
                    let t2 = self.peek2();
                    if t2.kind == TokenKind::Name && self.text(t2).eq_ignore_ascii_case("define") {
                        if let Some(item) = self.define() {
                            items.push(item);
                        }
                    } else {
                        self.expected("`define`", t2);
                        self.skip_group();
                    }
                }
                TokenKind::RParen => {
                    self.bump();
                    self.push(Diagnostic::error(
                        codes::UNMATCHED_PAREN,
                        "unmatched `)`",
                        t.span,
                    ));
                }
                _ => {
                    if !in_garbage {
                        self.expected("`(define`", t);
                        in_garbage = true;
                    }
                    self.bump();
                }
            }
        }
        items
    }

    fn define(&mut self) -> Option<PddlItem> {
        let errors_before = self.diags.error_count();
        let Open::Entered(open) = self.enter() else {
            return None;
        };
        self.bump(); // `define`
        let t = self.peek();
        let header_what = "`(domain NAME)` or `(problem NAME)`";
        if t.kind != TokenKind::LParen || self.peek2().kind != TokenKind::Name {
            self.expected(header_what, t);
            self.close(None, false);
            return None;
        }
        let Open::Entered(_) = self.enter() else {
            return None;
        };
        let kw = self.bump();
        let kind = self.lower(kw);
        if kind != "domain" && kind != "problem" {
            self.expected("`domain` or `problem`", kw);
            self.close(None, false);
            self.close(None, false);
            return None;
        }
        let name = self
            .expect_name(&format!("the {kind} name"))
            .unwrap_or(Name {
                text: Sym::new(""),
                span: kw.span,
            });
        let after = self.peek();
        let after_header = if after.kind == TokenKind::RParen {
            Span::new(
                after.span.file,
                after.span.end as usize,
                after.span.end as usize,
            )
        } else {
            Span::new(
                name.span.file,
                name.span.end as usize,
                name.span.end as usize,
            )
        };
        self.close(Some("`)` after the name"), false);
        let mut item = if kind == "domain" {
            PddlItem::Domain(self.domain_body(open, name, after_header))
        } else {
            PddlItem::Problem(self.problem_body(open, name))
        };
        let had_errors = self.diags.error_count() > errors_before;
        match &mut item {
            PddlItem::Domain(d) => d.has_syntax_errors = had_errors,
            PddlItem::Problem(p) => p.has_syntax_errors = had_errors,
        }
        Some(item)
    }

    /// Reads the keyword of a section `(:kw …)` at the next two tokens, or reports what was
    /// found instead and skips the group.
    fn section_keyword(&mut self, what: &str) -> Option<(Token, String)> {
        let t2 = self.peek2();
        if t2.kind != TokenKind::Keyword {
            self.expected(what, t2);
            self.skip_group();
            return None;
        }
        Some((t2, self.lower(t2)))
    }

    /// Skips a whole section and reports it as belonging to an unsupported requirement.
    fn unsupported_section(&mut self, kw: Token, requirement: &str) {
        let name = self.lower(kw);
        self.unsupported(
            codes::UNSUPPORTED_SECTION,
            format!(
                "`({name} …)` needs the requirement {requirement}, which ctask does not support"
            ),
            kw.span,
        );
        self.skip_group();
    }

    fn unknown_section(&mut self, kw: Token, known: &[&str], place: &str) {
        let name = self.lower(kw);
        let mut d = Diagnostic::error(
            codes::UNKNOWN_SECTION,
            format!("unknown {place} section `{name}`"),
            kw.span,
        );
        let other: &[&str] = if place == "domain" {
            PROBLEM_SECTIONS
        } else {
            DOMAIN_SECTIONS
        };
        if other.contains(&name.as_str()) && !known.contains(&name.as_str()) {
            let there = if place == "domain" {
                "problem"
            } else {
                "domain"
            };
            d.message = format!("`({name} …)` belongs in a {there}, not in a {place}");
        } else if let Some(s) = did_you_mean(&name, known.iter().copied()) {
            d = d.with_suggestion(kw.span, s);
        }
        self.push(d);
        self.skip_group();
    }

    /// The sections of a domain or problem up to and including its `)`: each `(:keyword …)`
    /// is handed to `section` with its keyword in lower case; a run of anything else is
    /// reported once, as not being `garbage_what`.
    fn sections(
        &mut self,
        keyword_what: &str,
        garbage_what: &str,
        mut section: impl FnMut(&mut Self, Token, &str),
    ) {
        let mut in_garbage = false;
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::RParen => {
                    self.bump();
                    self.open.pop();
                    break;
                }
                TokenKind::Eof => {
                    self.unclosed();
                    break;
                }
                TokenKind::LParen => {
                    in_garbage = false;
                    if let Some((kw, name)) = self.section_keyword(keyword_what) {
                        section(self, kw, &name);
                    }
                }
                _ => {
                    if !in_garbage {
                        self.expected(garbage_what, t);
                        in_garbage = true;
                    }
                    self.skip_item();
                }
            }
        }
    }

    fn domain_body(&mut self, open: Span, name: Name, after_header: Span) -> Domain {
        let mut d = Domain {
            name,
            span: open,
            after_header,
            requirements: None,
            types: Vec::new(),
            constants: Vec::new(),
            predicates: Vec::new(),
            functions: Vec::new(),
            derived: Vec::new(),
            actions: Vec::new(),
            has_syntax_errors: false,
        };
        self.sections(
            "a domain section keyword such as `:action`",
            "a `(` starting a domain section, or `)`",
            |parser, kw, name| match name {
                ":requirements" => {
                    let reqs = parser.requirements();
                    d.requirements.get_or_insert_with(Vec::new).extend(reqs);
                }
                ":types" => {
                    let list = parser.typed_section(false, "a type name");
                    d.types.extend(list);
                }
                ":constants" => {
                    let list = parser.typed_section(false, "a constant name");
                    d.constants.extend(list);
                }
                ":predicates" => parser.predicates(&mut d.predicates),
                ":action" => {
                    if let Some(a) = parser.action() {
                        d.actions.push(a);
                    }
                }
                ":functions" => parser.functions(&mut d.functions),
                ":durative-action" => parser.unsupported_section(kw, "`:durative-actions`"),
                ":derived" => {
                    if let Some(a) = parser.derived() {
                        d.derived.push(a);
                    }
                }
                ":constraints" => parser.unsupported_section(kw, "`:constraints`"),
                _ => parser.unknown_section(kw, DOMAIN_SECTIONS, "domain"),
            },
        );
        d.span = self.span_from(open);
        d
    }

    fn problem_body(&mut self, open: Span, name: Name) -> Problem {
        let mut p = Problem {
            name,
            span: open,
            domain: None,
            requirements: None,
            objects: Vec::new(),
            init: Vec::new(),
            init_values: Vec::new(),
            goal: None,
            metric: None,
            has_syntax_errors: false,
        };
        self.sections(
            "a problem section keyword such as `:init`",
            "a `(` starting a problem section, or `)`",
            |parser, kw, name| match name {
                ":domain" => {
                    let Open::Entered(_) = parser.enter() else {
                        return;
                    };
                    parser.bump();
                    let n = parser.expect_name("the domain name");
                    parser.close(Some("`)` after the domain name"), true);
                    if let Some(n) = n {
                        if let Some(first) = &p.domain {
                            parser.push(
                                Diagnostic::error(
                                    codes::DUPLICATE_SECTION,
                                    "the problem names its domain twice",
                                    n.span,
                                )
                                .with_label(first.span, "first named here"),
                            );
                        } else {
                            p.domain = Some(n);
                        }
                    }
                }
                ":requirements" => {
                    let reqs = parser.requirements();
                    p.requirements.get_or_insert_with(Vec::new).extend(reqs);
                }
                ":objects" => {
                    let list = parser.typed_section(false, "an object name");
                    p.objects.extend(list);
                }
                ":init" => parser.init(&mut p.init, &mut p.init_values),
                ":goal" => {
                    let Open::Entered(_) = parser.enter() else {
                        return;
                    };
                    parser.bump();
                    let g = parser.gd_operand("a goal description");
                    parser.close(Some("`)` after the goal"), true);
                    if p.goal.is_some() {
                        parser.push(Diagnostic::error(
                            codes::DUPLICATE_SECTION,
                            "the problem has more than one `(:goal …)`",
                            kw.span,
                        ));
                    } else {
                        p.goal = Some(g);
                    }
                }
                ":metric" => {
                    if let Some(m) = parser.metric() {
                        if p.metric.is_some() {
                            parser.push(Diagnostic::error(
                                codes::DUPLICATE_SECTION,
                                "the problem has more than one `(:metric …)`",
                                kw.span,
                            ));
                        } else {
                            p.metric = Some(m);
                        }
                    }
                }
                ":constraints" => parser.unsupported_section(kw, "`:constraints`"),
                ":length" => {
                    parser.push(Diagnostic::warning(
                        codes::IGNORED,
                        "the `(:length …)` section is ignored",
                        kw.span,
                    ));
                    parser.skip_group();
                }
                _ => parser.unknown_section(kw, PROBLEM_SECTIONS, "problem"),
            },
        );
        p.span = self.span_from(open);
        p
    }

    // ----- sections -----

    /// `(:requirements :a :b …)`, at its `(`.
    fn requirements(&mut self) -> Vec<Requirement> {
        let mut out = Vec::new();
        let Open::Entered(_) = self.enter() else {
            return out;
        };
        self.bump();
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::Keyword => {
                    self.bump();
                    let name = self.lower(t);
                    let kind = RequirementKind::of(&name);
                    match kind {
                        RequirementKind::Unsupported => self.unsupported(
                            codes::UNSUPPORTED_REQUIREMENT,
                            format!("requirement `{name}` is not supported by ctask"),
                            t.span,
                        ),
                        RequirementKind::Unknown => {
                            let mut d = Diagnostic::error(
                                codes::UNKNOWN_REQUIREMENT,
                                format!("unknown requirement `{name}`"),
                                t.span,
                            );
                            let known = SUPPORTED_REQUIREMENTS
                                .iter()
                                .chain(UNSUPPORTED_REQUIREMENTS)
                                .copied();
                            if let Some(s) = did_you_mean(&name, known) {
                                d = d.with_suggestion(t.span, s);
                            }
                            self.push(d);
                        }
                        _ => {}
                    }
                    out.push(Requirement {
                        name,
                        kind,
                        span: t.span,
                    });
                }
                TokenKind::RParen | TokenKind::Eof => break,
                TokenKind::Name => {
                    self.push(
                        Diagnostic::error(
                            codes::UNEXPECTED_TOKEN,
                            format!(
                                "expected a requirement keyword, found `{}`",
                                clip(self.text(t))
                            ),
                            t.span,
                        )
                        .with_hint(format!(
                            "requirements start with `:`, as in `:{}`",
                            clip(&self.lower(t))
                        )),
                    );
                    self.bump();
                }
                _ => {
                    self.expected("a requirement keyword such as `:strips`, or `)`", t);
                    self.skip_item();
                }
            }
        }
        self.close(Some("`)`"), false);
        out
    }

    /// `(:types …)`, `(:constants …)` or `(:objects …)`, at its `(`.
    fn typed_section(&mut self, vars: bool, what: &str) -> Vec<Typed> {
        let Open::Entered(_) = self.enter() else {
            return Vec::new();
        };
        self.bump();
        let list = self.typed_list(vars, what);
        self.close(Some(&format!("{what}, `-` or `)`")), true);
        list
    }

    /// The entries of a typed list up to (not including) its `)`.
    fn typed_list(&mut self, vars: bool, what: &str) -> Vec<Typed> {
        let mut out = Vec::new();
        let mut pending: Vec<Name> = Vec::new();
        let mut in_garbage = false;
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::Name | TokenKind::Var if (t.kind == TokenKind::Var) == vars => {
                    self.bump();
                    pending.push(self.name_of(t));
                    in_garbage = false;
                }
                TokenKind::Dash => {
                    self.bump();
                    let ty = self.type_spec();
                    if pending.is_empty() {
                        self.push(Diagnostic::error(
                            codes::UNEXPECTED_TOKEN,
                            format!("expected {what} before `-`"),
                            t.span,
                        ));
                    }
                    out.extend(pending.drain(..).map(|name| Typed {
                        name,
                        ty: ty.clone(),
                    }));
                    in_garbage = false;
                }
                TokenKind::RParen | TokenKind::Eof => break,
                _ if self.at_recovery_point() => break,
                _ => {
                    if !in_garbage {
                        self.expected(&format!("{what}, `-` or `)`"), t);
                        in_garbage = true;
                    }
                    self.skip_item();
                }
            }
        }
        out.extend(pending.into_iter().map(|name| Typed {
            name,
            ty: TypeSpec::Implicit,
        }));
        out
    }

    /// The type after a `-`: a name or `(either …)`.
    fn type_spec(&mut self) -> TypeSpec {
        let t = self.peek();
        match t.kind {
            TokenKind::Name => {
                self.bump();
                TypeSpec::Name(self.name_of(t))
            }
            TokenKind::LParen if self.peek2_is_word("either") => {
                let Open::Entered(open) = self.enter() else {
                    return TypeSpec::Implicit;
                };
                self.bump();
                let mut names = Vec::new();
                loop {
                    let t = self.peek();
                    match t.kind {
                        TokenKind::Name => {
                            self.bump();
                            names.push(self.name_of(t));
                        }
                        TokenKind::RParen | TokenKind::Eof => break,
                        _ if self.at_recovery_point() => break,
                        _ => {
                            self.expected("a type name or `)`", t);
                            self.skip_item();
                        }
                    }
                }
                self.close(Some("a type name or `)`"), true);
                if names.is_empty() {
                    self.push(Diagnostic::error(
                        codes::UNEXPECTED_TOKEN,
                        "`(either)` names no type",
                        open,
                    ));
                }
                TypeSpec::Either(names, self.span_from(open))
            }
            _ => {
                self.expected("a type name or `(either …)` after `-`", t);
                TypeSpec::Implicit
            }
        }
    }

    /// A declaration `(p ?x - t …)` of a predicate or function after its `(` was entered,
    /// up to and including its `)`; `None` without a name (`what`, reported).
    fn declaration(&mut self, open: Span, what: &str) -> Option<PredicateDecl> {
        let name = self.expect_name(what);
        let params = if name.is_some() {
            self.typed_list(true, "a variable")
        } else {
            Vec::new()
        };
        self.close(Some("a variable, `-` or `)`"), true);
        Some(PredicateDecl {
            name: name?,
            params,
            span: self.span_from(open),
        })
    }

    /// `(:predicates (p ?x - t) …)`, at its `(`.
    fn predicates(&mut self, out: &mut Vec<PredicateDecl>) {
        self.entries(
            "a `(` starting a predicate declaration, or `)`",
            "a predicate declaration or `)`",
            |parser, open| out.extend(parser.declaration(open, "a predicate name")),
        );
    }

    /// `(:functions (f ?x - t) - number …)`, at its `(`. The `- number` after an entry may
    /// be left out (PDDL 3.1); object-valued functions are not supported.
    fn functions(&mut self, out: &mut Vec<PredicateDecl>) {
        let Open::Entered(_) = self.enter() else {
            return;
        };
        self.bump();
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::LParen if self.peek2().kind != TokenKind::Keyword => {
                    let Open::Entered(open) = self.enter() else {
                        continue;
                    };
                    out.extend(self.declaration(open, "a function name"));
                }
                TokenKind::Dash => {
                    self.bump();
                    let t = self.peek();
                    if t.kind == TokenKind::Name && self.text(t).eq_ignore_ascii_case("number") {
                        self.bump();
                    } else {
                        self.unsupported(
                            codes::UNSUPPORTED_EXPRESSION,
                            "a function of a type other than `number` needs the requirement `:object-fluents`, which ctask does not support".into(),
                            t.span,
                        );
                        self.skip_item();
                    }
                }
                TokenKind::RParen | TokenKind::Eof | TokenKind::LParen => break,
                _ => {
                    self.expected("a function declaration, `- number` or `)`", t);
                    self.skip_item();
                }
            }
        }
        self.close(Some("a function declaration or `)`"), true);
    }

    /// `(:derived (p ?x - t …) condition)`, at its `(`.
    fn derived(&mut self) -> Option<DerivedDecl> {
        let Open::Entered(open) = self.enter() else {
            return None;
        };
        self.bump();
        let t = self.peek();
        let head = if t.kind == TokenKind::LParen && self.peek2().kind == TokenKind::Name {
            match self.enter() {
                Open::Entered(hopen) => {
                    let name = self.expect_name("a predicate name");
                    let params = self.typed_list(true, "a variable");
                    self.close(Some("a variable, `-` or `)`"), true);
                    name.map(|name| PredicateDecl {
                        name,
                        params,
                        span: self.span_from(hopen),
                    })
                }
                Open::Skipped(_) => None,
            }
        } else {
            self.expected("`(` and the derived predicate with its variables", t);
            None
        };
        let body = self.gd_operand("a goal description (the condition of the axiom)");
        self.close(Some("`)` after the condition of the axiom"), true);
        Some(DerivedDecl {
            head: head?,
            body,
            span: self.span_from(open),
        })
    }

    /// `(:metric minimize expr)`, at its `(`.
    fn metric(&mut self) -> Option<Metric> {
        let Open::Entered(open) = self.enter() else {
            return None;
        };
        self.bump();
        let direction = self.expect_name("`minimize` or `maximize`");
        let expr = direction.as_ref().and_then(|_| self.num_expr());
        self.close(Some("`)` after the metric"), true);
        Some(Metric {
            direction: direction?,
            expr: expr?,
            span: self.span_from(open),
        })
    }

    /// A numeric expression of `:action-costs`: a number or a function term. Arithmetic
    /// needs `:numeric-fluents` and is reported.
    fn num_expr(&mut self) -> Option<NumExpr> {
        let t = self.peek();
        match t.kind {
            TokenKind::Number => {
                self.bump();
                // The lexer's numbers are digits with an optional fraction, so they parse.
                let v = self.text(t).parse::<f64>().unwrap_or(0.0);
                Some(NumExpr::Number(v, t.span))
            }
            TokenKind::LParen if self.peek2().kind == TokenKind::Name => {
                self.atom().map(NumExpr::Fluent)
            }
            TokenKind::LParen if matches!(self.peek2().kind, TokenKind::Op | TokenKind::Dash) => {
                self.unsupported(
                    codes::UNSUPPORTED_EXPRESSION,
                    "arithmetic needs the requirement `:numeric-fluents`, which ctask does not support".into(),
                    t.span,
                );
                self.skip_group();
                None
            }
            _ => {
                self.expected("a number or a function term such as `(total-cost)`", t);
                None
            }
        }
    }

    /// A section of parenthesized entries such as `(:init …)`, at its `(`: each entry's `(`
    /// is entered and handed to `entry`; a run of anything else is reported once, as not
    /// being `garbage_what`.
    fn entries(
        &mut self,
        garbage_what: &str,
        close_what: &str,
        mut entry: impl FnMut(&mut Self, Span),
    ) {
        let Open::Entered(_) = self.enter() else {
            return;
        };
        self.bump();
        let mut in_garbage = false;
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::LParen if self.peek2().kind != TokenKind::Keyword => {
                    in_garbage = false;
                    if let Open::Entered(open) = self.enter() {
                        entry(self, open);
                    }
                }
                TokenKind::RParen | TokenKind::Eof | TokenKind::LParen => break,
                _ if self.at_recovery_point() => break,
                _ => {
                    if !in_garbage {
                        self.expected(garbage_what, t);
                        in_garbage = true;
                    }
                    self.skip_item();
                }
            }
        }
        self.close(Some(close_what), true);
    }

    /// `(:action name :parameters (…) :precondition … :effect …)`, at its `(`.
    fn action(&mut self) -> Option<ActionDecl> {
        let Open::Entered(open) = self.enter() else {
            return None;
        };
        let kw = self.bump();
        let name = self.expect_name("an action name");
        let mut params: Option<Vec<Typed>> = None;
        let mut precondition: Option<Gd> = None;
        let mut effect: Option<Eff> = None;
        let parts = "`:parameters`, `:precondition`, `:effect` or `)`";
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::RParen => {
                    self.bump();
                    self.open.pop();
                    break;
                }
                TokenKind::Eof => {
                    self.unclosed();
                    break;
                }
                TokenKind::Keyword => {
                    self.bump();
                    let part = self.lower(t);
                    let seen = match part.as_str() {
                        ":parameters" => {
                            let v = self.parameters();
                            params.replace(v).is_some()
                        }
                        ":precondition" => {
                            let g = self.gd_operand("a goal description after `:precondition`");
                            precondition.replace(g).is_some()
                        }
                        ":effect" => {
                            let e = self.eff_operand("an effect after `:effect`");
                            effect.replace(e).is_some()
                        }
                        _ => {
                            let mut d = Diagnostic::error(
                                codes::UNEXPECTED_TOKEN,
                                format!("unknown action part `{part}`; expected {parts}"),
                                t.span,
                            );
                            if let Some(s) =
                                did_you_mean(&part, [":parameters", ":precondition", ":effect"])
                            {
                                d = d.with_suggestion(t.span, s);
                            }
                            self.push(d);
                            if self.peek().kind != TokenKind::Keyword {
                                self.skip_item();
                            }
                            false
                        }
                    };
                    if seen {
                        self.push(Diagnostic::error(
                            codes::DUPLICATE_SECTION,
                            format!("the action gives `{part}` twice"),
                            t.span,
                        ));
                    }
                }
                TokenKind::LParen if self.peek2().kind == TokenKind::Keyword => {
                    // The next section starts: this action lacks its `)`.
                    self.expected(parts, t);
                    self.open.pop();
                    break;
                }
                _ => {
                    self.expected(parts, t);
                    self.skip_item();
                }
            }
        }
        let name = name.unwrap_or(Name {
            text: Sym::new(""),
            span: kw.span,
        });
        Some(ActionDecl {
            name,
            params: params.unwrap_or_default(),
            precondition,
            effect,
            span: self.span_from(open),
        })
    }

    /// The `(?x - t …)` after `:parameters` or a quantifier.
    fn parameters(&mut self) -> Vec<Typed> {
        let t = self.peek();
        if t.kind != TokenKind::LParen || self.peek2().kind == TokenKind::Keyword {
            self.expected("`(` starting a variable list", t);
            return Vec::new();
        }
        let Open::Entered(_) = self.enter() else {
            return Vec::new();
        };
        let list = self.typed_list(true, "a variable");
        self.close(Some("a variable, `-` or `)`"), true);
        list
    }

    /// `(:init …)`, at its `(`.
    fn init(&mut self, out: &mut Vec<AtomAst>, values: &mut Vec<InitValue>) {
        self.entries(
            "a `(` starting an initial fact, or `)`",
            "an initial fact or `)`",
            |parser, open| {
                let h = parser.peek();
                match h.kind {
                    TokenKind::Name if parser.text(h).eq_ignore_ascii_case("not") => {
                        parser.push(Diagnostic::warning(
                            codes::IGNORED,
                            "a negative literal in `:init` is ignored: facts not listed are false",
                            h.span,
                        ));
                        parser.close(None, true);
                    }
                    TokenKind::Name
                        if parser.text(h).eq_ignore_ascii_case("at")
                            && parser.peek2().kind == TokenKind::Number =>
                    {
                        parser.unsupported(
                            codes::UNSUPPORTED_EXPRESSION,
                            "a timed initial literal needs the requirement `:timed-initial-literals`, which ctask does not support".into(),
                            h.span,
                        );
                        parser.close(None, true);
                    }
                    TokenKind::Name => {
                        out.push(parser.atom_rest(open));
                    }
                    TokenKind::Eq => {
                        parser.bump();
                        let fluent =
                            parser.function_term("a function term such as `(road-length a b)`");
                        let value = fluent.as_ref().and_then(|_| parser.num_expr());
                        let expected = value.as_ref().map(|_| "`)` after the value");
                        parser.close(expected, true);
                        if let (Some(fluent), Some(value)) = (fluent, value) {
                            values.push(InitValue {
                                fluent,
                                value,
                                span: parser.span_from(open),
                            });
                        }
                    }
                    _ => {
                        parser.expected("a predicate name", h);
                        parser.close(None, true);
                    }
                }
            },
        );
    }

    // ----- formulas -----

    /// An atom at its `(`; `None` when it nests too deep (and was skipped).
    fn atom(&mut self) -> Option<AtomAst> {
        match self.enter() {
            Open::Entered(open) => Some(self.atom_rest(open)),
            Open::Skipped(_) => None,
        }
    }

    /// A function term `(f …)` where one is required; where none starts, reports `what` as
    /// expected.
    fn function_term(&mut self, what: &str) -> Option<AtomAst> {
        let t = self.peek();
        if t.kind == TokenKind::LParen && self.peek2().kind == TokenKind::Name {
            self.atom()
        } else {
            self.expected(what, t);
            None
        }
    }

    /// An atom after its `(` was entered and with its predicate name next.
    fn atom_rest(&mut self, open: Span) -> AtomAst {
        let pred = self.bump();
        let pred = self.name_of(pred);
        let args = self.terms();
        self.close(Some("a name, a `?variable` or `)`"), true);
        AtomAst {
            pred,
            args,
            span: self.span_from(open),
        }
    }

    /// Terms up to (not including) the `)` of an atom.
    fn terms(&mut self) -> Vec<Term> {
        let mut args = Vec::new();
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::Name | TokenKind::Var => args.extend(self.plain_term(t)),
                TokenKind::RParen | TokenKind::Eof => break,
                _ if self.at_recovery_point() => break,
                TokenKind::LParen => {
                    self.unsupported(
                        codes::UNSUPPORTED_EXPRESSION,
                        "a function term needs the requirement `:object-fluents` or `:numeric-fluents`, which ctask does not support".into(),
                        t.span,
                    );
                    self.skip_group();
                }
                _ => {
                    self.expected("a name, a `?variable` or `)`", t);
                    self.skip_item();
                }
            }
        }
        args
    }

    /// The name or `?variable` `t`, the next token, as a term, consumed; `None` (consuming
    /// nothing) for any other token.
    fn plain_term(&mut self, t: Token) -> Option<Term> {
        let term = match t.kind {
            TokenKind::Name => Term::Name,
            TokenKind::Var => Term::Var,
            _ => return None,
        };
        self.bump();
        Some(term(self.name_of(t)))
    }

    /// A single term, as in `(= a b)`.
    fn term(&mut self) -> Option<Term> {
        let t = self.peek();
        match t.kind {
            TokenKind::Name | TokenKind::Var => self.plain_term(t),
            TokenKind::LParen if self.peek2().kind != TokenKind::Keyword => {
                self.unsupported(
                    codes::UNSUPPORTED_EXPRESSION,
                    "comparing numeric expressions needs the requirement `:numeric-fluents`, which ctask does not support".into(),
                    t.span,
                );
                self.skip_group();
                None
            }
            _ => {
                self.expected("a name or a `?variable`", t);
                None
            }
        }
    }

    /// The operands of `and` or `or` up to and including its `)`, each read by `formula` at
    /// its `(`; anything else is reported as not being `what` and skipped.
    fn formulas<T>(&mut self, what: &str, formula: fn(&mut Self) -> T) -> Vec<T> {
        let mut out = Vec::new();
        loop {
            let t = self.peek();
            match t.kind {
                TokenKind::RParen | TokenKind::Eof => break,
                _ if self.at_recovery_point() => break,
                TokenKind::LParen => out.push(formula(self)),
                _ => {
                    self.expected(what, t);
                    self.skip_item();
                }
            }
        }
        self.close(Some(what), true);
        out
    }

    /// A formula where one is required, read by `formula` at its `(`; where none starts,
    /// reports `what` as expected and returns `error` at the token found instead.
    fn operand<T>(&mut self, what: &str, formula: fn(&mut Self) -> T, error: fn(Span) -> T) -> T {
        let t = self.peek();
        if t.kind == TokenKind::LParen && self.peek2().kind != TokenKind::Keyword {
            formula(self)
        } else {
            self.expected(what, t);
            error(t.span)
        }
    }

    /// A goal description where one is required; reports and returns an error node if
    /// there is none.
    fn gd_operand(&mut self, what: &str) -> Gd {
        self.operand(what, Self::gd, gd_error)
    }

    /// A goal description at its `(`.
    fn gd(&mut self) -> Gd {
        let open = match self.enter() {
            Open::Entered(s) => s,
            Open::Skipped(s) => return gd_error(s),
        };
        let head = self.peek();
        let kind = match head.kind {
            TokenKind::RParen => {
                self.bump();
                self.open.pop();
                GdKind::And(Vec::new())
            }
            TokenKind::Name => {
                let word = self.lower(head);
                match word.as_str() {
                    "and" | "or" => {
                        self.bump();
                        let children = self.formulas("`)` or a goal description", Self::gd);
                        if word == "and" {
                            GdKind::And(children)
                        } else {
                            GdKind::Or(children)
                        }
                    }
                    "not" => {
                        self.bump();
                        let inner = self.gd_operand("a goal description after `not`");
                        self.close(Some("`)` after the negated formula"), true);
                        GdKind::Not(Box::new(inner))
                    }
                    "imply" => {
                        self.bump();
                        let a = self.gd_operand("a goal description (the condition of `imply`)");
                        let b = self.gd_operand("a goal description (the consequence of `imply`)");
                        self.close(Some("`)` after the consequence of `imply`"), true);
                        GdKind::Imply(Box::new(a), Box::new(b))
                    }
                    "exists" | "forall" => {
                        self.bump();
                        let vars = self.parameters();
                        let body =
                            self.gd_operand(&format!("a goal description (the body of `{word}`)"));
                        self.close(Some(&format!("`)` after the body of `{word}`")), true);
                        if word == "exists" {
                            GdKind::Exists(vars, Box::new(body))
                        } else {
                            GdKind::Forall(vars, Box::new(body))
                        }
                    }
                    "preference" => {
                        self.unsupported(
                            codes::UNSUPPORTED_EXPRESSION,
                            "`preference` needs the requirement `:preferences`, which ctask does not support".into(),
                            head.span,
                        );
                        self.close(None, true);
                        GdKind::Error
                    }
                    _ => GdKind::Atom(self.atom_rest(open)),
                }
            }
            TokenKind::Eq => {
                self.bump();
                let a = self.term();
                let b = if a.is_some() { self.term() } else { None };
                match (a, b) {
                    (Some(a), Some(b)) => {
                        self.close(Some("`)` after the two terms of `=`"), true);
                        GdKind::Equals(a, b)
                    }
                    _ => {
                        self.close(None, true);
                        GdKind::Error
                    }
                }
            }
            TokenKind::Op => {
                self.unsupported(
                    codes::UNSUPPORTED_EXPRESSION,
                    format!(
                        "the numeric comparison `{}` needs the requirement `:numeric-fluents`, which ctask does not support",
                        self.text(head)
                    ),
                    head.span,
                );
                self.close(None, true);
                GdKind::Error
            }
            TokenKind::Eof => {
                self.unclosed();
                GdKind::Error
            }
            _ => {
                self.expected(
                    "a predicate name or a connective such as `and`, `or`, `not`",
                    head,
                );
                self.close(None, true);
                GdKind::Error
            }
        };
        Gd {
            kind,
            span: self.span_from(open),
        }
    }

    /// An effect where one is required; reports and returns an error node if there is none.
    fn eff_operand(&mut self, what: &str) -> Eff {
        self.operand(what, Self::eff, eff_error)
    }

    /// An effect at its `(`.
    fn eff(&mut self) -> Eff {
        let open = match self.enter() {
            Open::Entered(s) => s,
            Open::Skipped(s) => return eff_error(s),
        };
        let head = self.peek();
        let kind = match head.kind {
            TokenKind::RParen => {
                self.bump();
                self.open.pop();
                EffKind::And(Vec::new())
            }
            TokenKind::Name => {
                let word = self.lower(head);
                match word.as_str() {
                    "and" => {
                        self.bump();
                        let children = self.formulas("`)` or an effect", Self::eff);
                        EffKind::And(children)
                    }
                    "not" => {
                        self.bump();
                        let t = self.peek();
                        let is_atom = t.kind == TokenKind::LParen
                            && self.peek2().kind == TokenKind::Name
                            && !CONNECTIVES.iter().any(|c| self.peek2_is_word(c));
                        let atom = if is_atom {
                            self.atom()
                        } else {
                            let t = if t.kind == TokenKind::LParen {
                                self.peek2()
                            } else {
                                t
                            };
                            self.expected("an atom after `not` in an effect", t);
                            None
                        };
                        let expected = if atom.is_some() {
                            Some("`)` after the deleted atom")
                        } else {
                            None
                        };
                        self.close(expected, true);
                        match atom {
                            Some(a) => EffKind::Delete(a),
                            None => EffKind::Error,
                        }
                    }
                    "forall" => {
                        self.bump();
                        let vars = self.parameters();
                        let body = self.eff_operand("an effect (the body of `forall`)");
                        self.close(Some("`)` after the body of `forall`"), true);
                        EffKind::Forall(vars, Box::new(body))
                    }
                    "when" => {
                        self.bump();
                        let cond = self.gd_operand("a goal description (the condition of `when`)");
                        let body = self.eff_operand("an effect (the body of `when`)");
                        self.close(Some("`)` after the body of `when`"), true);
                        EffKind::When(cond, Box::new(body))
                    }
                    "increase" => {
                        self.bump();
                        let target =
                            self.function_term("the increased function, such as `(total-cost)`");
                        let by = target.as_ref().and_then(|_| self.num_expr());
                        let expected = by.as_ref().map(|_| "`)` after the increment");
                        self.close(expected, true);
                        match (target, by) {
                            (Some(t), Some(b)) => EffKind::Increase(t, b),
                            _ => EffKind::Error,
                        }
                    }
                    "decrease" | "assign" | "scale-up" | "scale-down" => {
                        self.unsupported(
                            codes::UNSUPPORTED_EXPRESSION,
                            format!(
                                "the numeric effect `{word}` needs the requirement `:numeric-fluents`, which ctask supports only for `(increase (total-cost) …)`"
                            ),
                            head.span,
                        );
                        self.close(None, true);
                        EffKind::Error
                    }
                    "or" | "imply" | "exists" => {
                        self.push(Diagnostic::error(
                            codes::UNEXPECTED_TOKEN,
                            format!("`{word}` is not allowed in an effect"),
                            head.span,
                        ));
                        self.close(None, true);
                        EffKind::Error
                    }
                    _ => EffKind::Add(self.atom_rest(open)),
                }
            }
            TokenKind::Eof => {
                self.unclosed();
                EffKind::Error
            }
            _ => {
                self.expected("a predicate name, `and`, `not`, `forall` or `when`", head);
                self.close(None, true);
                EffKind::Error
            }
        };
        Eff {
            kind,
            span: self.span_from(open),
        }
    }
}

/// The keywords of an action's body.
const ACTION_PARTS: &[&str] = &[":parameters", ":precondition", ":effect"];

/// Words that start a formula or effect rather than an atom.
const CONNECTIVES: &[&str] = &["and", "or", "not", "imply", "exists", "forall", "when"];

/// Requirement keywords ctask supports (for "did you mean" hints).
const SUPPORTED_REQUIREMENTS: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":equality",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":conditional-effects",
    ":adl",
    ":action-costs",
    ":derived-predicates",
    ":fluents",
    ":numeric-fluents",
];

/// The goal description that stands in at `span` for one that could not be read.
fn gd_error(span: Span) -> Gd {
    Gd {
        kind: GdKind::Error,
        span,
    }
}

/// The effect that stands in at `span` for one that could not be read.
fn eff_error(span: Span) -> Eff {
    Eff {
        kind: EffKind::Error,
        span,
    }
}

/// Shortens long token text for messages.
fn clip(s: &str) -> String {
    if s.chars().count() > 32 {
        let mut out: String = s.chars().take(30).collect();
        out.push('…');
        out
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::MAX_DIAGNOSTICS;

    fn parse(text: &str) -> (Vec<PddlItem>, Vec<Diagnostic>) {
        parse_pddl(FileId(0), text, 0..text.len())
    }

    fn messages(diags: &[Diagnostic]) -> Vec<String> {
        diags
            .iter()
            .map(|d| format!("{} {}", d.code, d.message))
            .collect()
    }

    fn domain(text: &str) -> (Domain, Vec<Diagnostic>) {
        let (mut items, diags) = parse(text);
        match items.pop() {
            Some(PddlItem::Domain(d)) => (d, diags),
            other => panic!("expected a domain, got {other:?} with {diags:?}"),
        }
    }

    const BLOCKS: &str = "
        (define (domain BLOCKS)
          (:requirements :strips)
          (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
          (:action pick-up
             :parameters (?x)
             :precondition (and (clear ?x) (ontable ?x) (handempty))
             :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x))))
        (define (problem b1) (:domain blocks) (:objects A B)
          (:init (clear a) (ontable A) (handempty)) (:goal (and (on a b))))";

    #[test]
    fn parses_a_domain_and_its_problem() {
        let (items, diags) = parse(BLOCKS);
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(items.len(), 2);
        let PddlItem::Domain(d) = &items[0] else {
            panic!("first item is the domain")
        };
        assert_eq!(d.name.text, "blocks");
        assert_eq!(d.predicates.len(), 5);
        assert_eq!(d.actions.len(), 1);
        let a = &d.actions[0];
        assert_eq!(a.name.text, "pick-up");
        assert_eq!(a.params.len(), 1);
        assert!(matches!(&a.precondition, Some(Gd { kind: GdKind::And(c), .. }) if c.len() == 3));
        assert!(matches!(&a.effect, Some(Eff { kind: EffKind::And(c), .. }) if c.len() == 4));
        assert!(!d.has_syntax_errors);
        let PddlItem::Problem(p) = &items[1] else {
            panic!("second item is the problem")
        };
        assert_eq!(p.domain.as_ref().map(|n| n.text.as_str()), Some("blocks"));
        assert_eq!(
            p.objects
                .iter()
                .map(|o| o.name.text.as_str())
                .collect::<Vec<_>>(),
            ["a", "b"]
        );
        assert_eq!(p.init.len(), 3);
        assert!(p.goal.is_some());
    }

    #[test]
    fn names_are_lower_cased_and_spans_point_at_the_source() {
        let text = "(define (domain D) (:predicates (On-Table ?X)))";
        let (d, _) = domain(text);
        let p = &d.predicates[0];
        assert_eq!(p.name.text, "on-table");
        assert_eq!(&text[p.name.span.range()], "On-Table");
        assert_eq!(p.params[0].name.text, "?x");
        assert_eq!(&text[p.span.range()], "(On-Table ?X)");
        assert_eq!(d.span.range(), 0..text.len());
    }

    #[test]
    fn typed_lists_with_either_and_defaults() {
        let (d, diags) = domain(
            "(define (domain d) (:requirements :typing)
               (:types truck plane - vehicle vehicle thing - object place)
               (:predicates (at ?v - (either truck plane) ?p - place ?q)))",
        );
        assert!(diags.is_empty(), "{diags:?}");
        let ty: Vec<(String, Option<String>)> = d
            .types
            .iter()
            .map(|t| {
                let parent = match &t.ty {
                    TypeSpec::Name(n) => Some(n.text.to_string()),
                    _ => None,
                };
                (t.name.text.to_string(), parent)
            })
            .collect();
        assert_eq!(
            ty,
            [
                ("truck".into(), Some("vehicle".into())),
                ("plane".into(), Some("vehicle".into())),
                ("vehicle".into(), Some("object".into())),
                ("thing".into(), Some("object".into())),
                ("place".into(), None),
            ]
        );
        let params = &d.predicates[0].params;
        assert!(matches!(&params[0].ty, TypeSpec::Either(v, _) if v.len() == 2));
        assert!(matches!(&params[1].ty, TypeSpec::Name(n) if n.text == "place"));
        assert_eq!(params[2].ty, TypeSpec::Implicit);
    }

    #[test]
    fn several_requirements_and_their_kinds() {
        let (d, diags) = domain(
            "(define (domain d) (:requirements :STRIPS :adl :durative-actions :frobnicate :typnig))",
        );
        let reqs = d.requirements.expect("the section is there");
        assert_eq!(reqs.len(), 5);
        assert_eq!(reqs[0].kind, RequirementKind::Strips);
        assert_eq!(reqs[1].kind, RequirementKind::Adl);
        assert_eq!(reqs[2].kind, RequirementKind::Unsupported);
        assert_eq!(reqs[3].kind, RequirementKind::Unknown);
        let m = messages(&diags);
        assert_eq!(m.len(), 3, "{m:?}");
        assert!(m[0].starts_with("P0101") && m[0].contains(":durative-actions"));
        assert!(m[1].starts_with("P0102") && m[1].contains(":frobnicate"));
        assert_eq!(diags[2].hint.as_deref(), Some("did you mean `:typing`?"));
        assert!(d.has_syntax_errors);
    }

    #[test]
    fn quantifiers_conditional_effects_and_equality() {
        let (d, diags) = domain(
            "(define (domain d) (:requirements :adl) (:predicates (p ?x) (q ?x ?y))
               (:action a :parameters (?x ?y)
                 :precondition (and (not (= ?x ?y)) (or (p ?x) (imply (p ?y) (q ?x ?y)))
                                    (exists (?z) (q ?x ?z)) (forall (?z - object) (p ?z)))
                 :effect (and (forall (?z) (when (q ?z ?x) (not (p ?z)))) (p ?y))))",
        );
        assert!(diags.is_empty(), "{diags:?}");
        let a = &d.actions[0];
        let Some(Gd {
            kind: GdKind::And(c),
            ..
        }) = &a.precondition
        else {
            panic!("an and")
        };
        assert!(matches!(&c[0].kind, GdKind::Not(g) if matches!(g.kind, GdKind::Equals(..))));
        assert!(matches!(&c[1].kind, GdKind::Or(v) if matches!(v[1].kind, GdKind::Imply(..))));
        assert!(matches!(&c[2].kind, GdKind::Exists(v, _) if v.len() == 1));
        assert!(matches!(&c[3].kind, GdKind::Forall(..)));
        let Some(Eff {
            kind: EffKind::And(e),
            ..
        }) = &a.effect
        else {
            panic!("an and")
        };
        assert!(matches!(&e[0].kind, EffKind::Forall(_, b) if matches!(b.kind, EffKind::When(..))));
    }

    #[test]
    fn empty_precondition_and_effect() {
        let (d, diags) =
            domain("(define (domain d) (:action a :parameters () :precondition () :effect ()))");
        assert!(diags.is_empty(), "{diags:?}");
        assert!(
            matches!(&d.actions[0].precondition, Some(Gd { kind: GdKind::And(v), .. }) if v.is_empty())
        );
    }

    #[test]
    fn a_missing_paren_before_a_keyword_is_reported_and_recovered() {
        let text = "(define (domain d) (:predicates (p ?x) (q ?x))
            (:action a :parameters (?x) :precondition (and (p ?x) :effect (q ?x))
            (:action b :parameters (?x) :precondition (q ?x) :effect (p ?x)))";
        let (d, diags) = domain(text);
        let m = messages(&diags);
        assert_eq!(
            m,
            ["P0002 expected `)` or a goal description, found `:effect`"]
        );
        assert_eq!(&text[diags[0].span.range()], ":effect");
        assert_eq!(diags[0].labels.len(), 1);
        assert_eq!(d.actions.len(), 2, "the second action is still parsed");
        assert!(d.actions[0].effect.is_some());
    }

    #[test]
    fn an_unclosed_action_before_the_next_one_is_recovered() {
        let text = "(define (domain d) (:predicates (p ?x))
            (:action a :parameters (?x) :precondition (p ?x) :effect (and (p ?x))
            (:action b :parameters (?x) :precondition (p ?x) :effect (p ?x)))";
        let (d, diags) = domain(text);
        assert_eq!(diags.len(), 1, "{diags:?}");
        assert!(
            diags[0].message.contains("found `(:action`"),
            "{}",
            diags[0].message
        );
        assert_eq!(d.actions.len(), 2);
    }

    #[test]
    fn truncated_input_reports_the_unclosed_paren() {
        let text = "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x";
        let (items, diags) = parse(text);
        assert_eq!(items.len(), 1);
        let m = messages(&diags);
        assert_eq!(m.len(), 1, "{m:?}");
        assert!(m[0].starts_with("P0003 unclosed `(`"));
        assert_eq!(diags[0].span.range(), 63..64, "the innermost opener");
        assert_eq!(diags[0].labels[0].span.range(), 0..1, "and the outermost");
    }

    #[test]
    fn deep_nesting_is_a_diagnostic_not_a_stack_overflow() {
        let n = 100_000;
        let mut text = String::from("(define (domain d) (:action a :precondition ");
        text.push_str(&"(and ".repeat(n));
        text.push_str(&")".repeat(n));
        text.push_str("))");
        let (items, diags) = parse(&text);
        assert_eq!(items.len(), 1);
        let m = messages(&diags);
        assert_eq!(m, [format!("P0005 nesting deeper than {MAX_DEPTH} levels")]);
        let only_parens = "(".repeat(n);
        let (_, diags) = parse(&only_parens);
        assert!(diags.iter().any(|d| d.code == codes::UNCLOSED_PAREN));
    }

    #[test]
    fn nesting_up_to_the_limit_is_accepted() {
        // `(define` and `(:action` use two levels, `:precondition` the rest.
        let depth = MAX_DEPTH - 2;
        let mut text =
            String::from("(define (domain d) (:predicates (p)) (:action a :precondition ");
        text.push_str(&"(not ".repeat(depth - 1));
        text.push_str("(p)");
        text.push_str(&")".repeat(depth - 1));
        text.push_str("))");
        let (_, diags) = parse(&text);
        assert!(diags.is_empty(), "{diags:?}");
    }

    #[test]
    fn unsupported_sections_are_reported_and_skipped() {
        let (d, diags) = domain(
            "(define (domain d) (:functions (total-cost) - number (f ?x) - object)
               (:predicates (p)) (:durative-action x :parameters ())
               (:action a :effect (and (p) (increase (total-cost) 1) (decrease (total-cost) 1))))",
        );
        let m = messages(&diags);
        assert_eq!(m.len(), 3, "{m:?}");
        assert!(m[0].starts_with("P0104") && m[0].contains(":object-fluents"));
        assert!(m[1].contains(":durative-actions"));
        assert!(m[2].starts_with("P0104") && m[2].contains("decrease"));
        assert_eq!(d.predicates.len(), 1);
        assert_eq!(d.functions.len(), 2);
        assert_eq!(d.actions.len(), 1);
    }

    #[test]
    fn action_costs_and_derived_predicates_are_read() {
        let (d, diags) = domain(
            "(define (domain d) (:requirements :action-costs :derived-predicates)
               (:functions (total-cost) (len ?a ?b) - number) (:predicates (p ?x) (q ?x))
               (:derived (q ?x) (not (p ?x)))
               (:action a :parameters (?x ?y)
                 :effect (and (p ?x) (increase (total-cost) (len ?x ?y)) (increase (total-cost) 2))))",
        );
        assert!(diags.is_empty(), "{diags:?}");
        let names: Vec<&str> = d.functions.iter().map(|f| f.name.text.as_str()).collect();
        assert_eq!(names, ["total-cost", "len"]);
        assert_eq!(d.derived.len(), 1);
        assert_eq!(d.derived[0].head.name.text, "q");
        assert!(matches!(d.derived[0].body.kind, GdKind::Not(_)));
        let Some(Eff {
            kind: EffKind::And(effs),
            ..
        }) = &d.actions[0].effect
        else {
            panic!("an `and` effect")
        };
        assert!(matches!(&effs[1].kind,
            EffKind::Increase(t, NumExpr::Fluent(f)) if t.pred.text == "total-cost" && f.args.len() == 2));
        assert!(matches!(&effs[2].kind, EffKind::Increase(_, NumExpr::Number(v, _)) if *v == 2.0));
    }

    #[test]
    fn numeric_init_and_metric_are_read() {
        let (items, diags) = parse(
            "(define (problem p) (:domain d) (:init (= (total-cost) 0) (= (len a b) 3.5) (p) (not (q)))
               (:goal (and (p) (< (f) 3))) (:metric minimize (total-cost)))",
        );
        let PddlItem::Problem(p) = &items[0] else {
            panic!("a problem")
        };
        assert_eq!(p.init.len(), 1);
        assert_eq!(p.init_values.len(), 2);
        assert!(matches!(p.init_values[1].value, NumExpr::Number(v, _) if v == 3.5));
        let m = p.metric.as_ref().expect("the metric");
        assert_eq!(m.direction.text, "minimize");
        assert!(matches!(&m.expr, NumExpr::Fluent(f) if f.pred.text == "total-cost"));
        let codes: Vec<&str> = diags.iter().map(|d| d.code).collect();
        assert_eq!(codes, ["P0009", "P0104"], "{diags:?}");
    }

    #[test]
    fn garbage_between_forms_is_reported_once_per_run() {
        let (items, diags) = parse("junk more junk (define (domain d)) ) 42");
        assert_eq!(items.len(), 1);
        let m = messages(&diags);
        assert_eq!(
            m,
            [
                "P0002 expected `(define`, found `junk`",
                "P0004 unmatched `)`",
                "P0002 expected `(define`, found `42`"
            ]
        );
    }

    #[test]
    fn wrong_token_kinds_in_lists() {
        let (d, diags) =
            domain("(define (domain d) (:predicates (p x ?y)) (:action a :parameters (?x y)))");
        let m = messages(&diags);
        assert_eq!(
            m,
            [
                "P0002 expected a variable, `-` or `)`, found `x`",
                "P0002 expected a variable, `-` or `)`, found `y`"
            ]
        );
        assert_eq!(d.predicates[0].params.len(), 1);
    }

    #[test]
    fn unknown_sections_suggest_close_ones() {
        let (_, diags) = parse("(define (domain d) (:predicate (p)) (:init (p)))");
        assert_eq!(diags.len(), 2, "{diags:?}");
        assert_eq!(diags[0].code, codes::UNKNOWN_SECTION);
        assert_eq!(
            diags[0].hint.as_deref(),
            Some("did you mean `:predicates`?")
        );
        assert!(
            diags[1].message.contains("belongs in a problem"),
            "{}",
            diags[1].message
        );
    }

    #[test]
    fn parses_a_sub_range_of_a_larger_text() {
        let text = "task t { pddl: (define (domain d) (:predicates (p))) }";
        let start = text.find("(define").expect("present");
        let end = text.rfind(')').expect("present") + 1;
        let (items, diags) = parse_pddl(FileId(7), text, start..end);
        assert!(diags.is_empty(), "{diags:?}");
        let PddlItem::Domain(d) = &items[0] else {
            panic!("a domain")
        };
        assert_eq!(d.span, Span::new(FileId(7), start, end));
        assert_eq!(&text[d.predicates[0].span.range()], "(p)");
    }

    #[test]
    fn the_diagnostic_count_is_capped() {
        let text = "(define (domain d) ".to_string() + &"@ x ".repeat(10_000) + ")";
        let (_, diags) = parse(&text);
        assert_eq!(diags.len(), MAX_DIAGNOSTICS + 1);
        assert_eq!(diags.last().map(|d| d.code), Some(codes::TOO_MANY_ERRORS));
    }

    #[test]
    fn effects_reject_disjunction_and_non_atoms_under_not() {
        let (_, diags) = domain(
            "(define (domain d) (:predicates (p)) (:action a :effect (and (or (p)) (not (and (p))))))",
        );
        let m = messages(&diags);
        assert_eq!(
            m,
            [
                "P0002 `or` is not allowed in an effect",
                "P0002 expected an atom after `not` in an effect, found `and`"
            ]
        );
    }
    fn goal(text: &str) -> (Gd, Vec<Diagnostic>) {
        parse_goal(FileId(0), text, 0..text.len())
    }

    #[test]
    fn reads_a_goal_with_spans_into_the_text() {
        let text = "task t in w = plan d goal (and (on A T) (not (next-to c a)))";
        let start = text.find("(and").expect("present");
        let (gd, d) = parse_goal(FileId(0), text, start..text.len());
        assert!(d.is_empty(), "{d:?}");
        let GdKind::And(parts) = gd.kind else {
            panic!("expected a conjunction")
        };
        assert_eq!(parts.len(), 2);
        let GdKind::Atom(a) = &parts[0].kind else {
            panic!("expected an atom")
        };
        assert_eq!(a.pred.text, "on");
        assert_eq!(&text[a.args[0].span().range()], "A");
        assert_eq!(&text[a.span.range()], "(on A T)");
        assert_eq!(gd.span, Span::new(FileId(0), start, text.len()));
    }

    #[test]
    fn a_goal_reads_quantifiers_equality_and_any_case() {
        let (gd, d) = goal("(forall (?x - block) (or (= ?x a) (clear ?x)))");
        assert!(d.is_empty(), "{d:?}");
        assert!(matches!(gd.kind, GdKind::Forall(ref v, _) if v.len() == 1));
        let (gd, d) = goal("(AND (On A b) (OR (on a B) (NOT (Clear C))) (and))");
        assert!(d.is_empty(), "{d:?}");
        let GdKind::And(parts) = gd.kind else {
            panic!("expected a conjunction")
        };
        assert_eq!(parts.len(), 3);
        let (GdKind::Atom(first), GdKind::Or(alts)) = (&parts[0].kind, &parts[1].kind) else {
            panic!("expected an atom and a disjunction")
        };
        let GdKind::Atom(second) = &alts[0].kind else {
            panic!("expected an atom")
        };
        // Folded to lower case and interned: one symbol for every spelling.
        assert_eq!(first.pred.text, "on");
        assert_eq!(first.pred.text, second.pred.text);
        assert!(matches!(&parts[2].kind, GdKind::And(v) if v.is_empty()));
    }

    #[test]
    fn a_goal_reports_bad_parts_and_text_after_it() {
        let (_, d) = goal("(and (held cup) x)");
        assert_eq!(
            messages(&d),
            ["P0002 expected `)` or a goal description, found `x`"]
        );
        assert_eq!(d[0].span.range(), 16..17);
        let (_, d) = goal("(on a) (on b)");
        assert_eq!(
            messages(&d),
            ["P0002 expected the end of the goal, found `(`"]
        );
        let (gd, d) = goal("(:goal (on a))");
        assert!(matches!(gd.kind, GdKind::Error));
        assert_eq!(d.len(), 1, "{d:?}");
    }
}
