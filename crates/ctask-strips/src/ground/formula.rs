//! Ground formulas: lifted formulas instantiated under a binding, quantifiers expanded over
//! their finite domains, static atoms and equalities evaluated away.

use super::atoms::AtomTable;
use crate::lifted::{Formula, ObjectId, Term};

/// A ground formula over fluent atoms (by atom id).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GFormula {
    True,
    False,
    /// `Lit(true, a)` is the atom, `Lit(false, a)` its negation.
    Lit(bool, u32),
    And(Vec<GFormula>),
    Or(Vec<GFormula>),
}

/// A conjunction of fluent literals (atom ids), one disjunct of a DNF.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Conj {
    pub pos: Vec<u32>,
    pub neg: Vec<u32>,
}

/// What instantiation needs to know about the task.
#[derive(Debug)]
pub struct Ctx<'a> {
    pub is_static: &'a [bool],
    /// Every quantifier step is counted here; expansion stops once it says so.
    pub work: &'a super::work::Work,
    /// For every variable of the current table, the objects it ranges over.
    pub domains: &'a [Vec<ObjectId>],
}

/// Values of the variables of the current table; `None` where unbound.
pub type Binding = [Option<ObjectId>];

pub fn resolve(t: Term, b: &Binding) -> ObjectId {
    match t {
        Term::Object(o) => o,
        Term::Var(v) => b[v.idx()].expect("variable bound: the front end scopes every variable"),
    }
}

/// The bytes one part of a junction takes in its list, as the memory account counts them.
pub const PART_BYTES: usize = std::mem::size_of::<GFormula>();

/// Adds a part to a conjunction's (`conj`) or disjunction's list, a junction of the same
/// kind by its parts, counting it against the memory limit; false once that limit is
/// passed (the caller sees why from the work account). Parts moved from a junction of the
/// same kind were counted in its list, which is dropped.
fn keep(ctx: &Ctx<'_>, conj: bool, parts: &mut Vec<GFormula>, x: GFormula) -> bool {
    match x {
        GFormula::And(xs) if conj => parts.extend(xs),
        GFormula::Or(xs) if !conj => parts.extend(xs),
        x => {
            if !ctx.work.alloc(PART_BYTES) {
                return false;
            }
            parts.push(x)
        }
    }
    true
}

/// A junction of `parts`, the room its list holds beyond them counted too; false once that
/// passes the memory limit.
fn counted(ctx: &Ctx<'_>, conj: bool, parts: Vec<GFormula>) -> GFormula {
    if parts.len() >= 2
        && !ctx
            .work
            .alloc((parts.capacity() - parts.len()) * PART_BYTES)
    {
        return GFormula::False;
    }
    if conj { mk_and(parts) } else { mk_or(parts) }
}

fn mk_and(mut parts: Vec<GFormula>) -> GFormula {
    match parts.len() {
        0 => GFormula::True,
        1 => parts.pop().expect("one part"),
        _ => GFormula::And(parts),
    }
}

fn mk_or(mut parts: Vec<GFormula>) -> GFormula {
    match parts.len() {
        0 => GFormula::False,
        1 => parts.pop().expect("one part"),
        _ => GFormula::Or(parts),
    }
}

/// Instantiates `f` (negated when `neg`) under `b`. Quantified variables are bound in `b`
/// while their body is instantiated and unbound again afterwards.
pub fn instantiate(
    ctx: &Ctx<'_>,
    atoms: &mut AtomTable,
    f: &Formula,
    b: &mut Binding,
    neg: bool,
) -> GFormula {
    let mut args = Vec::new();
    inst(ctx, atoms, f, b, neg, &mut args)
}

fn inst(
    ctx: &Ctx<'_>,
    atoms: &mut AtomTable,
    f: &Formula,
    b: &mut Binding,
    neg: bool,
    args: &mut Vec<ObjectId>,
) -> GFormula {
    let truth = |v: bool| {
        if v != neg {
            GFormula::True
        } else {
            GFormula::False
        }
    };
    match f {
        Formula::True => truth(true),
        Formula::False => truth(false),
        Formula::Atom(a) => {
            args.clear();
            args.extend(a.args.iter().map(|t| resolve(*t, b)));
            if ctx.is_static[a.pred.idx()] {
                truth(atoms.holds_initially(a.pred, args))
            } else {
                GFormula::Lit(!neg, atoms.intern(a.pred, args))
            }
        }
        Formula::Equals(x, y) => truth(resolve(*x, b) == resolve(*y, b)),
        Formula::Not(g) => inst(ctx, atoms, g, b, !neg, args),
        Formula::And(fs) | Formula::Or(fs) => {
            let conj = matches!(f, Formula::And(_)) != neg;
            junction(conj, fs.iter().map(|g| (g, neg)), ctx, atoms, b, args)
        }
        Formula::Imply(x, y) => {
            // a → b is ¬a ∨ b; negated it is a ∧ ¬b.
            let parts = [(&**x, !neg), (&**y, neg)];
            junction(neg, parts.into_iter(), ctx, atoms, b, args)
        }
        Formula::Exists(vs, g) | Formula::Forall(vs, g) => {
            let conj = matches!(f, Formula::Forall(..)) != neg;
            let mut parts = Vec::new();
            let short = quantify(ctx, atoms, vs, g, b, neg, conj, &mut parts, args);
            if short {
                return if conj {
                    GFormula::False
                } else {
                    GFormula::True
                };
            }
            counted(ctx, conj, parts)
        }
    }
}

fn junction<'f>(
    conj: bool,
    parts: impl Iterator<Item = (&'f Formula, bool)>,
    ctx: &Ctx<'_>,
    atoms: &mut AtomTable,
    b: &mut Binding,
    args: &mut Vec<ObjectId>,
) -> GFormula {
    let mut out = Vec::new();
    for (g, n) in parts {
        // Each part is a step: a formula kept whole (a long disjunction) is instantiated
        // once per operator, and its parts must count against the work limit and the
        // deadline. Once they say stop, the formula is false and the caller sees why.
        if !ctx.work.tick() {
            return GFormula::False;
        }
        match inst(ctx, atoms, g, b, n, args) {
            GFormula::True if conj => {}
            GFormula::False if !conj => {}
            GFormula::False if conj => return GFormula::False,
            GFormula::True if !conj => return GFormula::True,
            x => {
                if !keep(ctx, conj, &mut out, x) {
                    return GFormula::False;
                }
            }
        }
    }
    counted(ctx, conj, out)
}

/// Expands a quantifier over the cartesian product of its variables' domains. Returns true
/// when the expansion short-circuits (a false conjunct or a true disjunct).
#[allow(clippy::too_many_arguments)]
fn quantify(
    ctx: &Ctx<'_>,
    atoms: &mut AtomTable,
    vs: &[crate::lifted::VarId],
    g: &Formula,
    b: &mut Binding,
    neg: bool,
    conj: bool,
    parts: &mut Vec<GFormula>,
    args: &mut Vec<ObjectId>,
) -> bool {
    let Some((v, rest)) = vs.split_first() else {
        match inst(ctx, atoms, g, b, neg, args) {
            GFormula::True if conj => {}
            GFormula::False if !conj => {}
            GFormula::False | GFormula::True => return true,
            // Past the memory limit the expansion stops; the caller reports it.
            x => return !keep(ctx, conj, parts, x),
        }
        return false;
    };
    let saved = b[v.idx()];
    for &o in &ctx.domains[v.idx()] {
        if !ctx.work.tick() {
            // The caller reports the overflow; the value returned no longer matters.
            b[v.idx()] = saved;
            return true;
        }
        b[v.idx()] = Some(o);
        if quantify(ctx, atoms, rest, g, b, neg, conj, parts, args) {
            b[v.idx()] = saved;
            return true;
        }
    }
    b[v.idx()] = saved;
    false
}

/// Replaces literals over atoms relaxed reachability never reached: such an atom is false
/// in every reachable state.
pub fn simplify_unreached(f: &GFormula, reached: &[bool]) -> GFormula {
    match f {
        GFormula::True | GFormula::False => f.clone(),
        GFormula::Lit(pos, a) => {
            if reached[*a as usize] {
                f.clone()
            } else if *pos {
                GFormula::False
            } else {
                GFormula::True
            }
        }
        GFormula::And(xs) | GFormula::Or(xs) => {
            let conj = matches!(f, GFormula::And(_));
            let mut out = Vec::new();
            for x in xs {
                match simplify_unreached(x, reached) {
                    GFormula::True if conj => {}
                    GFormula::False if !conj => {}
                    GFormula::False if conj => return GFormula::False,
                    GFormula::True if !conj => return GFormula::True,
                    y => out.push(y),
                }
            }
            if conj { mk_and(out) } else { mk_or(out) }
        }
    }
}

/// The most literals a disjunctive normal form may hold over all its disjuncts: a few
/// alternatives times a long conjunction is as large as many alternatives.
pub const MAX_DNF_LITERALS: usize = 1 << 24;

fn literals(v: &[Conj]) -> usize {
    v.iter().map(|c| c.pos.len() + c.neg.len()).sum()
}

/// Converts to disjunctive normal form, dropping contradictory disjuncts. Returns `None`
/// when the result would have more than `cap` disjuncts or more than [`MAX_DNF_LITERALS`]
/// literals.
pub fn dnf(f: &GFormula, cap: usize) -> Option<Vec<Conj>> {
    let mut out = match f {
        GFormula::True => vec![Conj::default()],
        GFormula::False => Vec::new(),
        GFormula::Lit(true, a) => vec![Conj {
            pos: vec![*a],
            neg: Vec::new(),
        }],
        GFormula::Lit(false, a) => vec![Conj {
            pos: Vec::new(),
            neg: vec![*a],
        }],
        GFormula::Or(xs) => {
            let mut acc = Vec::new();
            let mut lits = 0;
            for x in xs {
                let d = dnf(x, cap)?;
                lits += literals(&d);
                acc.extend(d);
                if acc.len() > cap || lits > MAX_DNF_LITERALS {
                    return None;
                }
            }
            acc
        }
        GFormula::And(xs) => {
            let mut acc = vec![Conj::default()];
            for x in xs {
                let d = dnf(x, cap)?;
                if d.len() * acc.len() > cap {
                    return None;
                }
                // Every disjunct so far is joined with every new one.
                let grown = d.len() * literals(&acc) + acc.len() * literals(&d);
                if grown > MAX_DNF_LITERALS {
                    return None;
                }
                if let [c] = d.as_slice() {
                    // One conjunction: every one so far grows in place (a long conjunction
                    // costs its length, not its length times the copies at each part).
                    for a in &mut acc {
                        a.pos.extend_from_slice(&c.pos);
                        a.neg.extend_from_slice(&c.neg);
                    }
                    continue;
                }
                let mut next = Vec::with_capacity(d.len() * acc.len());
                for a in &acc {
                    for c in &d {
                        let mut n = a.clone();
                        n.pos.extend_from_slice(&c.pos);
                        n.neg.extend_from_slice(&c.neg);
                        next.push(n);
                    }
                }
                acc = next;
            }
            acc
        }
    };
    for c in &mut out {
        c.pos.sort_unstable();
        c.pos.dedup();
        c.neg.sort_unstable();
        c.neg.dedup();
    }
    out.retain(|c| !c.pos.iter().any(|a| c.neg.binary_search(a).is_ok()));
    Some(out)
}
