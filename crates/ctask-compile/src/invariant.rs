//! Which conditions an action cannot change: a transition guard that no run of its branch's
//! action can make true or false is decided in the configuration the branch starts from,
//! and a branch none of whose guards can hold there is not started at all.
//!
//! An action changes a condition only through what it writes: the objects it attaches or
//! detaches (and so moves), the facts it sets, and, through any motion, the objects the
//! robot already holds where it starts. A PDDL plan, a traversal or an extern predicate
//! may touch anything, so their guards are always evaluated on the result.

use ctask_check::model::{Expr, ExprKind, Model, Term};
use ctask_robot::{BuiltinPred, EntityRef, GeoCond, GeoState};
use std::collections::BTreeSet;

/// How many expressions one branch's analysis may visit before it gives up (and the
/// guard is evaluated on the result, as always): a generated program may call one action a
/// million times.
const MAX_VISITS: usize = 100_000;

/// What an action may write.
#[derive(Debug, Default)]
pub struct Writes {
    /// The objects it attaches or detaches, by name.
    objects: BTreeSet<String>,
    /// The facts it sets, by name (without arguments).
    facts: BTreeSet<String>,
    /// True when it moves the robot (and so whatever the robot holds).
    motion: bool,
    /// True when anything may change.
    all: bool,
}

impl Writes {
    /// What `e` may write, with `env` the names bound to the enclosing definition's
    /// parameters (`None`: not known until the search picks one).
    pub fn of(model: &Model, e: &Expr, env: &[Option<String>]) -> Writes {
        let mut w = Writes::default();
        let mut visits = 0;
        w.expr(model, e, env, 0, &mut visits);
        w
    }

    fn object(&mut self, t: &Term, env: &[Option<String>]) {
        match t {
            Term::Entity(n) => {
                self.objects.insert(n.clone());
            }
            Term::Param(p) => match env.get(p.idx()).cloned().flatten() {
                Some(n) => {
                    self.objects.insert(n);
                }
                None => self.all = true,
            },
            Term::Any(_) | Term::AnyWhere(_) => self.all = true,
        }
    }

    fn expr(
        &mut self,
        model: &Model,
        e: &Expr,
        env: &[Option<String>],
        depth: u32,
        visits: &mut usize,
    ) {
        *visits += 1;
        if self.all || *visits > MAX_VISITS || depth > 64 {
            self.all = true;
            return;
        }
        match &e.kind {
            ExprKind::Sequence(es) | ExprKind::Parallel(es) => {
                for x in es {
                    self.expr(model, x, env, depth + 1, visits);
                }
            }
            ExprKind::Repeat { body, .. } | ExprKind::Checkpoint(body) => {
                self.expr(model, body, env, depth + 1, visits)
            }
            ExprKind::Move(_)
            | ExprKind::Pose(_)
            | ExprKind::Poses(_)
            | ExprKind::Tsr(_)
            | ExprKind::Relative(_)
            | ExprKind::Hand { .. } => self.motion = true,
            ExprKind::Attach { object, .. } => {
                self.object(object, env);
                self.motion = true;
            }
            ExprKind::Detach { object, .. } => {
                self.object(object, env);
                self.motion = true;
            }
            ExprKind::Set { fact, .. } => {
                self.facts.insert(model.facts[fact.idx()].name.clone());
            }
            ExprKind::Plan(_) | ExprKind::Traverse => self.all = true,
            ExprKind::Automaton(a) => {
                for s in &a.states {
                    for b in &s.branches {
                        self.expr(model, &b.action, env, depth + 1, visits);
                    }
                }
            }
            ExprKind::Call { action, args } => {
                let inner: Vec<Option<String>> = args
                    .iter()
                    .map(|a| match a {
                        Term::Entity(n) => Some(n.clone()),
                        Term::Param(p) => env.get(p.idx()).cloned().flatten(),
                        Term::Any(_) | Term::AnyWhere(_) => None,
                    })
                    .collect();
                let def = &model.actions[action.idx()];
                self.expr(model, &def.body, &inner, depth + 1, visits);
            }
        }
    }
}

/// What a condition reads.
#[derive(Debug, Default)]
pub struct Reads {
    entities: Vec<EntityRef>,
    /// Fact names (without arguments).
    facts: BTreeSet<String>,
    /// True when it reads every object (`clear_above`, `hand_empty`).
    every_object: bool,
    /// True when it reads what ctask cannot see (an extern predicate).
    unknown: bool,
}

impl Reads {
    pub fn of(c: &GeoCond) -> Reads {
        let mut r = Reads::default();
        r.cond(c);
        r
    }

    fn cond(&mut self, c: &GeoCond) {
        match c {
            GeoCond::True | GeoCond::False => {}
            GeoCond::Pred { name, args, .. } => {
                if matches!(name, BuiltinPred::ClearAbove | BuiltinPred::HandEmpty) {
                    self.every_object = true;
                }
                self.entities.extend(args.iter().copied());
            }
            GeoCond::Compare { a, b, .. } => self.entities.extend([*a, *b]),
            GeoCond::Fact(f) => {
                let name = f.split('(').next().unwrap_or(f);
                self.facts.insert(name.to_string());
            }
            GeoCond::Extern { .. } => self.unknown = true,
            GeoCond::Not(c) => self.cond(c),
            GeoCond::And(cs) | GeoCond::Or(cs) => {
                for c in cs {
                    self.cond(c);
                }
            }
        }
    }
}

/// Whether no run of an action that writes `w` can change a condition that reads `r`,
/// from a configuration where `held(i)` tells whether movable `i` is in the robot's hand;
/// `name_of` gives a movable's name.
pub fn unchanged<'n>(
    r: &Reads,
    w: &Writes,
    held: &dyn Fn(usize) -> bool,
    movables: usize,
    name_of: &dyn Fn(usize) -> Option<&'n str>,
) -> bool {
    if w.all || r.unknown || r.facts.iter().any(|f| w.facts.contains(f)) {
        return false;
    }
    let held_moves = |i: usize| w.motion && held(i);
    if r.every_object {
        return w.objects.is_empty() && !(0..movables).any(held_moves);
    }
    !r.entities.iter().any(|e| match e {
        EntityRef::Movable(i) => {
            name_of(*i).is_none_or(|n| w.objects.contains(n)) || held_moves(*i)
        }
        EntityRef::Fixed(_) | EntityRef::Region(_) => false,
    })
}

/// [`unchanged`] from `start`.
pub fn unchanged_from<'n>(
    r: &Reads,
    w: &Writes,
    start: &GeoState,
    name_of: &dyn Fn(usize) -> Option<&'n str>,
) -> bool {
    let held = |i: usize| start.held.get(i).is_some_and(Option::is_some);
    unchanged(r, w, &held, start.held.len(), name_of)
}

/// The names bound to a definition's parameters, as the analysis takes them.
pub fn known(env: &[String]) -> Vec<Option<String>> {
    env.iter().cloned().map(Some).collect()
}
