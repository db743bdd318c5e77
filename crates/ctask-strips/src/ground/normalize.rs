//! Stage 1: normalize lifted actions into grounding schemas.
//!
//! A precondition is split into disjunctive branches. Each branch holds the literals that
//! must hold together (positive atoms drive the reachability join; equalities filter
//! bindings; negative literals are checked after the fixpoint), the existential variables
//! it binds, and the subformulas that are kept whole because splitting them would not
//! help the join (universal quantifiers, or disjunctions whose expansion would be too large).
//! Effects are flattened into a list of conditional literal effects under `forall`s.

use crate::lifted::{Action, Atom, Effect, Formula, Term, VarId};

/// A lifted literal of a branch.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Lit {
    Pos(Atom),
    Neg(Atom),
    Eq(Term, Term),
    Neq(Term, Term),
}

/// A subformula kept whole, with the polarity it occurs in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Opaque {
    pub formula: Formula,
    pub negated: bool,
}

/// One disjunct of a precondition.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Branch {
    pub evars: Vec<VarId>,
    pub lits: Vec<Lit>,
    pub opaque: Vec<Opaque>,
}

/// A flattened literal effect: under `forall fvars`, when all `cond` hold, add or delete `atom`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FlatEffect {
    pub fvars: Vec<VarId>,
    pub cond: Vec<Formula>,
    pub add: bool,
    pub atom: Atom,
}

/// The most branches a precondition may split into before the rest is kept whole.
pub const MAX_BRANCHES: usize = 256;

/// Splits `f` (negated when `neg`) into branches. Never fails: when splitting would exceed
/// [`MAX_BRANCHES`], the formula is kept whole in one branch.
pub fn branches(f: &Formula, neg: bool) -> Vec<Branch> {
    match split(f, neg) {
        Some(b) => b,
        None => vec![Branch {
            opaque: vec![Opaque {
                formula: f.clone(),
                negated: neg,
            }],
            ..Default::default()
        }],
    }
}

fn single(b: Branch) -> Option<Vec<Branch>> {
    Some(vec![b])
}

fn split(f: &Formula, neg: bool) -> Option<Vec<Branch>> {
    match (f, neg) {
        (Formula::True, false) | (Formula::False, true) => single(Branch::default()),
        (Formula::True, true) | (Formula::False, false) => Some(Vec::new()),
        (Formula::Atom(a), false) => single(Branch {
            lits: vec![Lit::Pos(a.clone())],
            ..Default::default()
        }),
        (Formula::Atom(a), true) => single(Branch {
            lits: vec![Lit::Neg(a.clone())],
            ..Default::default()
        }),
        (Formula::Equals(x, y), false) => single(Branch {
            lits: vec![Lit::Eq(*x, *y)],
            ..Default::default()
        }),
        (Formula::Equals(x, y), true) => single(Branch {
            lits: vec![Lit::Neq(*x, *y)],
            ..Default::default()
        }),
        (Formula::Not(g), _) => split(g, !neg),
        (Formula::And(fs), false) | (Formula::Or(fs), true) => conjoin(fs.iter().map(|g| (g, neg))),
        (Formula::Or(fs), false) | (Formula::And(fs), true) => disjoin(fs.iter().map(|g| (g, neg))),
        (Formula::Imply(a, b), false) => disjoin([(&**a, true), (&**b, false)].into_iter()),
        (Formula::Imply(a, b), true) => conjoin([(&**a, false), (&**b, true)].into_iter()),
        (Formula::Exists(vs, g), false) | (Formula::Forall(vs, g), true) => {
            let mut bs = split(g, neg)?;
            for b in &mut bs {
                b.evars.splice(0..0, vs.iter().copied());
            }
            Some(bs)
        }
        (Formula::Forall(..), false) | (Formula::Exists(..), true) => single(Branch {
            opaque: vec![Opaque {
                formula: f.clone(),
                negated: neg,
            }],
            ..Default::default()
        }),
    }
}

fn conjoin<'a>(parts: impl Iterator<Item = (&'a Formula, bool)>) -> Option<Vec<Branch>> {
    let mut acc = vec![Branch::default()];
    for (g, neg) in parts {
        let bs = match split(g, neg) {
            Some(bs) if bs.len() * acc.len() <= MAX_BRANCHES => bs,
            _ => vec![Branch {
                opaque: vec![Opaque {
                    formula: g.clone(),
                    negated: neg,
                }],
                ..Default::default()
            }],
        };
        if let [b] = bs.as_slice() {
            // One branch: every branch so far grows in place, so a long conjunction costs
            // its length, not its length times the branches copied at each part.
            for a in &mut acc {
                a.evars.extend(b.evars.iter().copied());
                a.lits.extend(b.lits.iter().cloned());
                a.opaque.extend(b.opaque.iter().cloned());
            }
            continue;
        }
        let mut next = Vec::with_capacity(acc.len() * bs.len());
        for a in &acc {
            for b in &bs {
                let mut c = a.clone();
                c.evars.extend(b.evars.iter().copied());
                c.lits.extend(b.lits.iter().cloned());
                c.opaque.extend(b.opaque.iter().cloned());
                next.push(c);
            }
        }
        acc = next;
        if acc.is_empty() {
            break;
        }
    }
    Some(acc)
}

fn disjoin<'a>(parts: impl Iterator<Item = (&'a Formula, bool)>) -> Option<Vec<Branch>> {
    let mut acc = Vec::new();
    for (g, neg) in parts {
        acc.extend(split(g, neg)?);
        if acc.len() > MAX_BRANCHES {
            return None;
        }
    }
    Some(acc)
}

/// Flattens an action's effect.
pub fn flatten_effect(e: &Effect) -> Vec<FlatEffect> {
    let mut out = Vec::new();
    flatten(e, &mut Vec::new(), &mut Vec::new(), &mut out);
    out
}

fn flatten(e: &Effect, fvars: &mut Vec<VarId>, cond: &mut Vec<Formula>, out: &mut Vec<FlatEffect>) {
    match e {
        Effect::And(es) => {
            for x in es {
                flatten(x, fvars, cond, out);
            }
        }
        Effect::Add(a) | Effect::Delete(a) => out.push(FlatEffect {
            fvars: fvars.clone(),
            cond: cond.clone(),
            add: matches!(e, Effect::Add(_)),
            atom: a.clone(),
        }),
        Effect::Forall(vs, x) => {
            let n = fvars.len();
            fvars.extend(vs.iter().copied());
            flatten(x, fvars, cond, out);
            fvars.truncate(n);
        }
        Effect::When(c, x) => {
            cond.push(c.clone());
            flatten(x, fvars, cond, out);
            cond.pop();
        }
    }
}

/// An action's grounding schemas: one per precondition branch, sharing the effects.
#[derive(Clone, Debug)]
pub struct Schema {
    pub action: usize,
    pub branch: Branch,
    /// The variables the reachability join binds: parameters, then existential variables.
    pub join_vars: Vec<VarId>,
}

/// Builds the schemas of one action.
pub fn schemas(action_index: usize, action: &Action) -> Vec<Schema> {
    branches(&action.precondition, false)
        .into_iter()
        .map(|mut branch| {
            // A literal written twice is one condition: joining it again per copy would
            // make a precondition repeating an atom thousands of times cost its square.
            let mut seen = std::collections::HashSet::with_capacity(branch.lits.len());
            branch.lits.retain(|l| seen.insert(l.clone()));
            let mut join_vars: Vec<VarId> = (0..action.num_params).map(VarId::from_idx).collect();
            join_vars.extend(branch.evars.iter().copied());
            Schema {
                action: action_index,
                branch,
                join_vars,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lifted::PredId;

    fn atom(p: u32, v: u32) -> Formula {
        Formula::Atom(Atom {
            pred: PredId(p),
            args: vec![Term::Var(VarId(v))],
        })
    }

    #[test]
    fn disjunction_splits_into_branches() {
        let f = Formula::And(vec![atom(0, 0), Formula::Or(vec![atom(1, 0), atom(2, 0)])]);
        let bs = branches(&f, false);
        assert_eq!(bs.len(), 2);
        assert_eq!(bs[0].lits.len(), 2);
        assert!(bs.iter().all(|b| b.opaque.is_empty()));
    }

    #[test]
    fn negated_conjunction_is_a_disjunction_of_negations() {
        let f = Formula::Not(Box::new(Formula::And(vec![atom(0, 0), atom(1, 0)])));
        let bs = branches(&f, false);
        assert_eq!(bs.len(), 2);
        assert!(matches!(bs[0].lits[0], Lit::Neg(_)));
    }

    #[test]
    fn existential_variables_join_and_universals_stay_whole() {
        let f = Formula::And(vec![
            Formula::Exists(vec![VarId(1)], Box::new(atom(0, 1))),
            Formula::Forall(vec![VarId(2)], Box::new(atom(1, 2))),
        ]);
        let bs = branches(&f, false);
        assert_eq!(bs.len(), 1);
        assert_eq!(bs[0].evars, vec![VarId(1)]);
        assert_eq!(bs[0].opaque.len(), 1);
        // not-forall is an existential and joins.
        let g = Formula::Not(Box::new(Formula::Forall(
            vec![VarId(3)],
            Box::new(atom(0, 3)),
        )));
        let bs = branches(&g, false);
        assert_eq!(bs[0].evars, vec![VarId(3)]);
        assert!(matches!(bs[0].lits[0], Lit::Neg(_)));
    }

    #[test]
    fn false_precondition_has_no_branch_and_huge_disjunctions_stay_whole() {
        assert!(branches(&Formula::False, false).is_empty());
        let wide = Formula::And(
            (0..20)
                .map(|i| Formula::Or(vec![atom(i, 0), atom(i + 100, 0)]))
                .collect(),
        );
        let bs = branches(&wide, false);
        assert!(bs.len() <= MAX_BRANCHES);
        assert!(bs.iter().any(|b| !b.opaque.is_empty()));
    }

    #[test]
    fn effects_flatten_under_forall_and_when() {
        let a = Atom {
            pred: PredId(0),
            args: vec![Term::Var(VarId(1))],
        };
        let e = Effect::Forall(
            vec![VarId(1)],
            Box::new(Effect::When(
                atom(1, 1),
                Box::new(Effect::And(vec![Effect::Add(a.clone()), Effect::Delete(a)])),
            )),
        );
        let flat = flatten_effect(&e);
        assert_eq!(flat.len(), 2);
        assert_eq!(flat[0].fvars, vec![VarId(1)]);
        assert_eq!(flat[1].cond.len(), 1);
        assert!(flat[0].add && !flat[1].add);
    }
}
