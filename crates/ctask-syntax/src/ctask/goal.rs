//! PDDL goals written inside `.ctask` items (`plan DOMAIN goal (and (on a b) …)`): read with
//! the PDDL lexer into the PDDL syntax tree, with spans into the `.ctask` file, so that the
//! PDDL checker in `ctask-check` lowers them exactly like the `:goal` of a problem file.

use crate::diagnostic::Diagnostic;
use crate::pddl::ast::{AtomAst, Gd, GdKind, Name, Term, TypeSpec, Typed};
use crate::pddl::codes;
use crate::pddl::intern::Symbols;
use crate::pddl::{Token, TokenKind, tokenize};
use crate::span::Span;

/// Parses the goal description in `span` of `text`. The caller guarantees balanced
/// parentheses (the grammar's `sexpr`) and bounded depth (the item splitter); this function
/// still reports anything it cannot read instead of panicking.
pub fn parse_goal(text: &str, span: Span) -> (Gd, Vec<Diagnostic>) {
    let (tokens, diags) = tokenize(span.file, text, span.range());
    let mut p = GoalParser {
        text,
        tokens,
        pos: 0,
        diags,
        end: span,
        symbols: Symbols::default(),
        parts: Vec::new(),
    };
    let gd = p.gd();
    if let Some(t) = p.tokens.get(p.pos).copied() {
        p.error(t.span, "expected the end of the goal");
    }
    (gd, p.diags)
}

/// The words that start a goal description other than an atom.
const CONNECTIVES: [&str; 6] = ["and", "or", "not", "imply", "exists", "forall"];

struct GoalParser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    pos: usize,
    diags: Vec<Diagnostic>,
    end: Span,
    symbols: Symbols,
    /// The parts of the conjunctions and disjunctions being read, innermost last: each list
    /// is moved out at its `)` into a vector of its exact length, where one grown by
    /// doubling would hold (and copy) up to twice a long goal's parts.
    parts: Vec<Gd>,
}

impl GoalParser<'_> {
    fn peek(&self) -> Option<Token> {
        self.tokens.get(self.pos).copied()
    }

    fn bump(&mut self) -> Option<Token> {
        let t = self.peek();
        if t.is_some() {
            self.pos += 1;
        }
        t
    }

    fn here(&self) -> Span {
        self.peek().map_or(
            Span::new(self.end.file, self.end.end as usize, self.end.end as usize),
            |t| t.span,
        )
    }

    fn error(&mut self, span: Span, message: &str) {
        if self.diags.len() < 50 {
            self.diags
                .push(Diagnostic::error(codes::UNEXPECTED_TOKEN, message, span));
        }
    }

    /// The lower-cased, interned name of a token.
    fn name(&mut self, t: Token) -> Name {
        let text = self.symbols.intern(&self.text[t.span.range()]);
        Name { text, span: t.span }
    }

    /// Skips to the `)` closing the list whose `(` was already consumed, and past it.
    fn skip_rest(&mut self) {
        let mut depth = 1usize;
        while let Some(t) = self.bump() {
            match t.kind {
                TokenKind::LParen => depth += 1,
                TokenKind::RParen => {
                    depth -= 1;
                    if depth == 0 {
                        return;
                    }
                }
                _ => {}
            }
        }
    }

    /// Consumes the `)` of the current list, reporting anything before it.
    fn close(&mut self, open: Span) -> Span {
        match self.peek() {
            Some(t) if t.kind == TokenKind::RParen => {
                self.bump();
                open.join(t.span)
            }
            _ => {
                let here = self.here();
                self.error(here, "expected `)`");
                self.skip_rest();
                open.join(here)
            }
        }
    }

    fn term(&mut self) -> Option<Term> {
        let t = self.peek()?;
        match t.kind {
            TokenKind::Name => {
                self.bump();
                Some(Term::Name(self.name(t)))
            }
            TokenKind::Var => {
                self.bump();
                Some(Term::Var(self.name(t)))
            }
            _ => None,
        }
    }

    fn gd(&mut self) -> Gd {
        let Some(open) = self.peek() else {
            let here = self.here();
            self.error(here, "expected a goal description");
            return Gd {
                kind: GdKind::Error,
                span: here,
            };
        };
        if open.kind != TokenKind::LParen {
            self.bump();
            self.error(open.span, "expected `(` to start a goal description");
            return Gd {
                kind: GdKind::Error,
                span: open.span,
            };
        }
        self.bump();
        let head = self.peek();
        // A connective, in any case, or "" for another name.
        let text = self.text;
        let word = |t: &Token| {
            let w = &text[t.span.range()];
            CONNECTIVES
                .into_iter()
                .find(|c| w.eq_ignore_ascii_case(c))
                .unwrap_or("")
        };
        let kind = match head.map(|h| (h.kind, word(&h))) {
            Some((TokenKind::RParen, _)) => GdKind::And(Vec::new()),
            Some((TokenKind::Name, w)) if w == "and" || w == "or" => {
                self.bump();
                let base = self.parts.len();
                while self.peek().is_some_and(|t| t.kind == TokenKind::LParen) {
                    let part = self.gd();
                    self.parts.push(part);
                }
                let parts: Vec<Gd> = self.parts.drain(base..).collect();
                if w == "and" {
                    GdKind::And(parts)
                } else {
                    GdKind::Or(parts)
                }
            }
            Some((TokenKind::Name, w)) if w == "not" => {
                self.bump();
                GdKind::Not(Box::new(self.gd()))
            }
            Some((TokenKind::Name, w)) if w == "imply" => {
                self.bump();
                let a = self.gd();
                let b = self.gd();
                GdKind::Imply(Box::new(a), Box::new(b))
            }
            Some((TokenKind::Name, w)) if w == "exists" || w == "forall" => {
                self.bump();
                let vars = self.variables();
                let body = Box::new(self.gd());
                if w == "exists" {
                    GdKind::Exists(vars, body)
                } else {
                    GdKind::Forall(vars, body)
                }
            }
            Some((TokenKind::Eq, _)) => {
                self.bump();
                match (self.term(), self.term()) {
                    (Some(a), Some(b)) => GdKind::Equals(a, b),
                    _ => {
                        let here = self.here();
                        self.error(here, "expected two terms after `=`");
                        GdKind::Error
                    }
                }
            }
            Some((TokenKind::Name, _)) => {
                let pred_tok = self.bump().expect("peeked a name above");
                let pred = self.name(pred_tok);
                let mut args = Vec::new();
                while let Some(t) = self.term() {
                    args.push(t);
                }
                let span = open.span.join(self.here());
                GdKind::Atom(AtomAst {
                    pred,
                    args,
                    span: Span::new(span.file, span.start as usize, span.end as usize),
                })
            }
            _ => {
                let here = self.here();
                self.error(
                    here,
                    "expected a predicate name or a connective such as `and`, `or`, `not`",
                );
                self.skip_rest();
                return Gd {
                    kind: GdKind::Error,
                    span: open.span.join(here),
                };
            }
        };
        let span = self.close(open.span);
        let kind = match kind {
            GdKind::Atom(mut a) => {
                a.span = span;
                GdKind::Atom(a)
            }
            k => k,
        };
        Gd { kind, span }
    }

    /// `(?x ?y - block ?t)` after a quantifier.
    fn variables(&mut self) -> Vec<Typed> {
        let mut out = Vec::new();
        match self.peek() {
            Some(t) if t.kind == TokenKind::LParen => {
                self.bump();
            }
            _ => {
                let here = self.here();
                self.error(here, "expected `(` and the quantified variables");
                return out;
            }
        }
        let mut pending: Vec<Name> = Vec::new();
        loop {
            let Some(t) = self.peek() else { break };
            match t.kind {
                TokenKind::Var => {
                    self.bump();
                    let n = self.name(t);
                    pending.push(n);
                }
                TokenKind::Dash => {
                    self.bump();
                    let ty = match self.peek() {
                        Some(n) if n.kind == TokenKind::Name => {
                            self.bump();
                            TypeSpec::Name(self.name(n))
                        }
                        _ => {
                            let here = self.here();
                            self.error(here, "expected a type name after `-`");
                            TypeSpec::Implicit
                        }
                    };
                    out.extend(pending.drain(..).map(|name| Typed {
                        name,
                        ty: ty.clone(),
                    }));
                }
                TokenKind::RParen => {
                    self.bump();
                    break;
                }
                _ => {
                    self.error(t.span, "expected a variable such as `?x`");
                    self.skip_rest();
                    break;
                }
            }
        }
        out.extend(pending.into_iter().map(|name| Typed {
            name,
            ty: TypeSpec::Implicit,
        }));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::span::FileId;

    #[test]
    fn reads_a_conjunction_with_spans_into_the_text() {
        let text = "task t in w = plan d goal (and (on A T) (not (next-to c a)))";
        let start = text.find("(and").expect("present");
        let (gd, d) = parse_goal(text, Span::new(FileId(0), start, text.len()));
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
    }

    #[test]
    fn quantifiers_and_equality() {
        let text = "(forall (?x - block) (or (= ?x a) (clear ?x)))";
        let (gd, d) = parse_goal(text, Span::new(FileId(0), 0, text.len()));
        assert!(d.is_empty(), "{d:?}");
        assert!(matches!(gd.kind, GdKind::Forall(ref v, _) if v.len() == 1));
    }

    #[test]
    fn connectives_and_names_are_read_in_any_case() {
        let text = "(AND (On A b) (OR (on a B) (NOT (Clear C))) (and))";
        let (gd, d) = parse_goal(text, Span::new(FileId(0), 0, text.len()));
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
        let names = |a: &AtomAst| {
            a.args
                .iter()
                .map(|t| t.name().text.to_string())
                .collect::<Vec<_>>()
        };
        assert_eq!(names(first), ["a", "b"]);
        assert_eq!(names(second), ["a", "b"]);
        let GdKind::Not(negated) = &alts[1].kind else {
            panic!("expected a negation")
        };
        assert!(matches!(&negated.kind, GdKind::Atom(c) if c.pred.text == "clear"));
        assert!(matches!(&parts[2].kind, GdKind::And(v) if v.is_empty()));
        // A nested list's parts stay its own.
        assert_eq!(alts.len(), 2);
    }

    #[test]
    fn bad_parts_are_reported() {
        let text = "(and x (on a))";
        let (_, d) = parse_goal(text, Span::new(FileId(0), 0, text.len()));
        assert_eq!(d.len(), 1);
    }
}
