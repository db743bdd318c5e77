//! The PDDL syntax tree. Every node carries its span; names are lower-cased (PDDL is
//! case-insensitive) while spans still point at what the user wrote.
//!
//! The tree is what the parser could build: after a syntax error, parts may be missing or
//! replaced by `Error` nodes, and [`Domain::has_syntax_errors`] / [`Problem::has_syntax_errors`]
//! say so. Nesting depth is bounded by [`super::MAX_DEPTH`], so dropping and walking the
//! tree recursively is safe.

use std::sync::Arc;

use crate::span::Span;

/// The text of a name, shared between all occurrences of the same name in one parse: large
/// problems repeat a few names millions of times, and one allocation per distinct name keeps
/// the tree small.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym(Arc<str>);

impl Sym {
    pub fn new(text: &str) -> Self {
        Sym(Arc::from(text))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl std::ops::Deref for Sym {
    type Target = str;

    fn deref(&self) -> &str {
        &self.0
    }
}

impl std::fmt::Debug for Sym {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(&*self.0, f)
    }
}

impl std::fmt::Display for Sym {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl PartialEq<str> for Sym {
    fn eq(&self, other: &str) -> bool {
        &*self.0 == other
    }
}

impl PartialEq<&str> for Sym {
    fn eq(&self, other: &&str) -> bool {
        &*self.0 == *other
    }
}

/// A lower-cased name (or variable, including its `?`) and where it was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name {
    pub text: Sym,
    pub span: Span,
}

/// One `(define …)` form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PddlItem {
    Domain(Domain),
    Problem(Problem),
}

impl PddlItem {
    pub fn span(&self) -> Span {
        match self {
            PddlItem::Domain(d) => d.span,
            PddlItem::Problem(p) => p.span,
        }
    }
}

/// What a requirement keyword means to ctask.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum RequirementKind {
    Strips,
    Typing,
    NegativePreconditions,
    DisjunctivePreconditions,
    Equality,
    ExistentialPreconditions,
    UniversalPreconditions,
    QuantifiedPreconditions,
    ConditionalEffects,
    Adl,
    /// `:action-costs`: `total-cost`, `increase` by a number or a static function, and
    /// `(:metric minimize (total-cost))`.
    ActionCosts,
    /// `:derived-predicates`: `(:derived …)` axioms.
    DerivedPredicates,
    /// `:fluents` and `:numeric-fluents`: accepted for the action costs they are often
    /// declared for; numeric PDDL beyond costs is still reported where it is used.
    NumericFluents,
    /// Defined by some PDDL version but not supported (`:fluents`, `:durative-actions`, …).
    Unsupported,
    /// Not a PDDL requirement at all.
    Unknown,
}

impl RequirementKind {
    /// Classifies a lower-cased requirement keyword (with its leading `:`).
    pub fn of(keyword: &str) -> RequirementKind {
        use RequirementKind::*;
        match keyword {
            ":strips" => Strips,
            ":typing" => Typing,
            ":negative-preconditions" => NegativePreconditions,
            ":disjunctive-preconditions" => DisjunctivePreconditions,
            ":equality" => Equality,
            ":existential-preconditions" => ExistentialPreconditions,
            ":universal-preconditions" => UniversalPreconditions,
            ":quantified-preconditions" => QuantifiedPreconditions,
            ":conditional-effects" => ConditionalEffects,
            ":adl" => Adl,
            ":action-costs" => ActionCosts,
            ":derived-predicates" => DerivedPredicates,
            ":fluents" | ":numeric-fluents" => NumericFluents,
            k if UNSUPPORTED_REQUIREMENTS.contains(&k) => Unsupported,
            _ => Unknown,
        }
    }

    /// The requirements this one stands for, itself included (`:adl` and
    /// `:quantified-preconditions` are abbreviations).
    pub fn expand(self) -> &'static [RequirementKind] {
        use RequirementKind::*;
        match self {
            Adl => &[
                Adl,
                Strips,
                Typing,
                NegativePreconditions,
                DisjunctivePreconditions,
                Equality,
                ExistentialPreconditions,
                UniversalPreconditions,
                QuantifiedPreconditions,
                ConditionalEffects,
            ],
            QuantifiedPreconditions => &[
                QuantifiedPreconditions,
                ExistentialPreconditions,
                UniversalPreconditions,
            ],
            Strips => &[Strips],
            Typing => &[Typing],
            NegativePreconditions => &[NegativePreconditions],
            DisjunctivePreconditions => &[DisjunctivePreconditions],
            Equality => &[Equality],
            ExistentialPreconditions => &[ExistentialPreconditions],
            UniversalPreconditions => &[UniversalPreconditions],
            ConditionalEffects => &[ConditionalEffects],
            ActionCosts => &[ActionCosts],
            DerivedPredicates => &[DerivedPredicates],
            // Fast Downward reads costs under `:fluents` too.
            NumericFluents => &[NumericFluents, ActionCosts],
            Unsupported => &[],
            Unknown => &[],
        }
    }

    /// The keyword naming this requirement (for messages).
    pub fn keyword(self) -> &'static str {
        use RequirementKind::*;
        match self {
            Strips => ":strips",
            Typing => ":typing",
            NegativePreconditions => ":negative-preconditions",
            DisjunctivePreconditions => ":disjunctive-preconditions",
            Equality => ":equality",
            ExistentialPreconditions => ":existential-preconditions",
            UniversalPreconditions => ":universal-preconditions",
            QuantifiedPreconditions => ":quantified-preconditions",
            ConditionalEffects => ":conditional-effects",
            Adl => ":adl",
            ActionCosts => ":action-costs",
            DerivedPredicates => ":derived-predicates",
            NumericFluents => ":numeric-fluents",
            Unsupported => "(unsupported)",
            Unknown => "(unknown)",
        }
    }
}

/// Requirements of PDDL 1.2 – 3.1 that ctask recognises but does not support.
pub const UNSUPPORTED_REQUIREMENTS: &[&str] = &[
    ":object-fluents",
    ":durative-actions",
    ":duration-inequalities",
    ":continuous-effects",
    ":timed-initial-literals",
    ":preferences",
    ":constraints",
    ":open-world",
    ":true-negation",
    ":ucpop",
    ":domain-axioms",
    ":subgoals-through-axioms",
    ":safety-constraints",
    ":expression-evaluation",
    ":action-expansions",
    ":foreach-expansions",
    ":dag-expansions",
];

/// One keyword of a `(:requirements …)` section.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Requirement {
    /// Lower-cased, with the leading `:`.
    pub name: String,
    pub kind: RequirementKind,
    pub span: Span,
}

/// The type part of one entry of a typed list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TypeSpec {
    /// No `- type` was written: the entry is of type `object`.
    Implicit,
    /// `- t`.
    Name(Name),
    /// `- (either t1 t2 …)`; the span covers the parenthesised form.
    Either(Vec<Name>, Span),
}

impl TypeSpec {
    /// The span of the written type, if one was written.
    pub fn span(&self) -> Option<Span> {
        match self {
            TypeSpec::Implicit => None,
            TypeSpec::Name(n) => Some(n.span),
            TypeSpec::Either(_, s) => Some(*s),
        }
    }
}

/// One entry of a typed list `a b - t c - (either t1 t2)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Typed {
    pub name: Name,
    pub ty: TypeSpec,
}

/// A predicate declaration `(on ?x - block ?y - block)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PredicateDecl {
    pub name: Name,
    pub params: Vec<Typed>,
    pub span: Span,
}

/// An `(:action …)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActionDecl {
    pub name: Name,
    pub params: Vec<Typed>,
    pub precondition: Option<Gd>,
    pub effect: Option<Eff>,
    pub span: Span,
}

/// An argument of an atom: a name (object or constant) or a `?variable`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Term {
    Name(Name),
    Var(Name),
}

impl Term {
    pub fn name(&self) -> &Name {
        match self {
            Term::Name(n) | Term::Var(n) => n,
        }
    }

    pub fn span(&self) -> Span {
        self.name().span
    }
}

/// A predicate applied to terms: `(on ?x b)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AtomAst {
    pub pred: Name,
    pub args: Vec<Term>,
    pub span: Span,
}

/// A goal description (precondition, goal, `when` condition).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Gd {
    pub kind: GdKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GdKind {
    Atom(AtomAst),
    Equals(Term, Term),
    /// `(and …)`, and also `()`, the empty precondition.
    And(Vec<Gd>),
    Or(Vec<Gd>),
    Not(Box<Gd>),
    Imply(Box<Gd>, Box<Gd>),
    Exists(Vec<Typed>, Box<Gd>),
    Forall(Vec<Typed>, Box<Gd>),
    /// Something the parser reported and skipped.
    Error,
}

/// A numeric expression of `:action-costs`: a number or a function term.
#[derive(Clone, Debug, PartialEq)]
pub enum NumExpr {
    /// A number as written; the span covers it.
    Number(f64, Span),
    /// A function applied to terms, such as `(road-length ?from ?to)` or `(total-cost)`.
    Fluent(AtomAst),
}

impl Eq for NumExpr {}

impl NumExpr {
    pub fn span(&self) -> Span {
        match self {
            NumExpr::Number(_, s) => *s,
            NumExpr::Fluent(a) => a.span,
        }
    }
}

/// An effect.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Eff {
    pub kind: EffKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EffKind {
    /// `(and …)`, and also `()`.
    And(Vec<Eff>),
    Add(AtomAst),
    /// `(not atom)`.
    Delete(AtomAst),
    Forall(Vec<Typed>, Box<Eff>),
    When(Gd, Box<Eff>),
    /// `(increase (f …) expr)`; only the total cost may be increased.
    Increase(AtomAst, NumExpr),
    /// Something the parser reported and skipped.
    Error,
}

/// A `(:derived (p ?x - t …) condition)` axiom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DerivedDecl {
    /// The derived predicate and the variables of the head.
    pub head: PredicateDecl,
    pub body: Gd,
    pub span: Span,
}

/// A numeric initial value `(= (f a b) 3)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InitValue {
    pub fluent: AtomAst,
    pub value: NumExpr,
    pub span: Span,
}

/// `(:metric minimize expr)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Metric {
    /// `minimize` or `maximize`, lower-cased.
    pub direction: Name,
    pub expr: NumExpr,
    pub span: Span,
}

/// A `(define (domain …) …)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Domain {
    pub name: Name,
    /// The whole `(define …)` form.
    pub span: Span,
    /// `None` when there is no `(:requirements …)` section (which means `:strips`).
    pub requirements: Option<Vec<Requirement>>,
    /// Entries of `(:types …)`; the type of an entry is its declared supertype.
    pub types: Vec<Typed>,
    pub constants: Vec<Typed>,
    pub predicates: Vec<PredicateDecl>,
    /// Entries of `(:functions …)`; their `- number` is implied.
    pub functions: Vec<PredicateDecl>,
    pub derived: Vec<DerivedDecl>,
    pub actions: Vec<ActionDecl>,
    /// True when the parser reported an error inside this form: the tree is then partial,
    /// and lowering it checks what it can but produces no task.
    pub has_syntax_errors: bool,
}

/// A `(define (problem …) …)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    pub name: Name,
    pub span: Span,
    /// The `(:domain …)` name.
    pub domain: Option<Name>,
    pub requirements: Option<Vec<Requirement>>,
    pub objects: Vec<Typed>,
    pub init: Vec<AtomAst>,
    /// The `(= (f …) n)` entries of `:init`.
    pub init_values: Vec<InitValue>,
    pub goal: Option<Gd>,
    pub metric: Option<Metric>,
    pub has_syntax_errors: bool,
}
