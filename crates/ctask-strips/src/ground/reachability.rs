//! Stage 2: relaxed reachability over the lifted schemas.
//!
//! A semi-naive fixpoint: in each round, a schema's positive atoms are joined against the
//! reached atoms such that at least one of them is matched against an atom reached in the
//! previous round, so every binding is found exactly once. Negative literals are ignored
//! (a relaxation), so the reached set over-approximates the atoms true in any reachable
//! state; instantiated operators are collected as proto-operators for the next stage.

use super::GroundError;
use super::atoms::AtomTable;
use super::formula::{Ctx, GFormula, instantiate, resolve};
use super::normalize::{FlatEffect, Lit, Schema};
use crate::lifted::{LiftedTask, ObjectId, Term};
use rustc_hash::FxHashMap;
use std::time::Instant;

/// An instantiated effect literal, its condition not yet simplified.
#[derive(Clone, Debug)]
pub struct ProtoEffect {
    pub cond: GFormula,
    pub add: bool,
    pub atom: u32,
}

/// An operator found by reachability, before final simplification.
#[derive(Clone, Debug)]
pub struct ProtoOp {
    pub action: usize,
    pub args: Vec<ObjectId>,
    pub pos: Vec<u32>,
    pub neg: Vec<u32>,
    pub rest: GFormula,
    pub effects: Vec<ProtoEffect>,
}

/// What the fixpoint produces.
#[derive(Debug)]
pub struct Reached {
    pub atoms: AtomTable,
    pub reached: Vec<bool>,
    pub ops: Vec<ProtoOp>,
}

/// Limits on the fixpoint.
#[derive(Clone, Debug)]
pub struct Limits {
    pub max_ops: usize,
    pub deadline: Option<Instant>,
}

struct Index {
    /// Rank of each atom in reaching order; `u32::MAX` when not reached.
    rank: Vec<u32>,
    by_pred: Vec<Vec<u32>>,
    by_arg: FxHashMap<(u32, u32, u32), Vec<u32>>,
    count: u32,
}

impl Index {
    fn reach(&mut self, atoms: &AtomTable, id: u32) -> bool {
        let i = id as usize;
        if self.rank.len() <= i {
            self.rank.resize(i + 1, u32::MAX);
        }
        if self.rank[i] != u32::MAX {
            return false;
        }
        self.rank[i] = self.count;
        self.count += 1;
        let a = &atoms.atoms[i];
        self.by_pred[a.pred.idx()].push(id);
        for (p, o) in a.args.iter().enumerate() {
            self.by_arg
                .entry((a.pred.0, p as u32, o.0))
                .or_default()
                .push(id);
        }
        true
    }

    fn rank_of(&self, id: u32) -> u32 {
        self.rank[id as usize]
    }
}

/// A schema prepared for joining.
struct Plan<'a> {
    schema: &'a Schema,
    pos: Vec<&'a crate::lifted::Atom>,
    /// For every variable of the action, which objects it may take (by object index).
    allowed: Vec<Vec<bool>>,
}

struct Fixpoint<'a> {
    task: &'a LiftedTask,
    is_static: &'a [bool],
    domains: &'a [Vec<Vec<ObjectId>>],
    effects: &'a [Vec<FlatEffect>],
    atoms: AtomTable,
    index: Index,
    ops: Vec<ProtoOp>,
    limits: &'a Limits,
    work: &'a super::work::Work,
}

/// Runs the fixpoint from the atoms in `initial` (already interned and marked in init).
pub fn reach(
    task: &LiftedTask,
    schemas: &[Schema],
    effects: &[Vec<FlatEffect>],
    is_static: &[bool],
    domains: &[Vec<Vec<ObjectId>>],
    atoms: AtomTable,
    initial: &[u32],
    limits: &Limits,
    work: &super::work::Work,
) -> Result<Reached, GroundError> {
    let nobj = task.objects.len();
    let plans: Vec<Plan<'_>> = schemas
        .iter()
        .map(|s| {
            let pos = s
                .branch
                .lits
                .iter()
                .filter_map(|l| if let Lit::Pos(a) = l { Some(a) } else { None })
                .collect();
            let allowed = domains[s.action]
                .iter()
                .map(|d| {
                    let mut m = vec![false; nobj];
                    for o in d {
                        m[o.idx()] = true;
                    }
                    m
                })
                .collect();
            Plan {
                schema: s,
                pos,
                allowed,
            }
        })
        .collect();
    let mut fp = Fixpoint {
        task,
        is_static,
        domains,
        effects,
        atoms,
        index: Index {
            rank: Vec::new(),
            by_pred: vec![Vec::new(); task.predicates.len()],
            by_arg: FxHashMap::default(),
            count: 0,
        },
        ops: Vec::new(),
        limits,
        work,
    };
    for &id in initial {
        fp.index.reach(&fp.atoms, id);
    }
    let mut found: Vec<Vec<ObjectId>> = Vec::new();
    // Schemas without positive atoms are enumerated once, from their domains alone.
    for (si, p) in plans.iter().enumerate() {
        if p.pos.is_empty() {
            found.clear();
            let mut b = vec![None; task.actions[p.schema.action].vars.len()];
            fp.finish(p, &mut b, &mut found);
            work.check("enumerating parameter bindings")?;
            fp.process(si, p, &found)?;
        }
    }
    let mut old_end = 0u32;
    loop {
        let cur_end = fp.index.count;
        if old_end == cur_end {
            break;
        }
        if limits.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(GroundError::Timeout);
        }
        for (si, p) in plans.iter().enumerate() {
            found.clear();
            for delta in 0..p.pos.len() {
                let mut b = vec![None; task.actions[p.schema.action].vars.len()];
                let mut done = vec![false; p.pos.len()];
                let ranges: Vec<(u32, u32)> = (0..p.pos.len())
                    .map(|j| match j.cmp(&delta) {
                        std::cmp::Ordering::Less => (0, old_end),
                        std::cmp::Ordering::Equal => (old_end, cur_end),
                        std::cmp::Ordering::Greater => (0, cur_end),
                    })
                    .collect();
                fp.join(p, delta, &ranges, &mut done, &mut b, &mut found);
            }
            work.check("joining preconditions")?;
            fp.process(si, p, &found)?;
        }
        old_end = cur_end;
    }
    let mut reached = vec![false; fp.atoms.len()];
    for (i, r) in fp.index.rank.iter().enumerate() {
        reached[i] = *r != u32::MAX;
    }
    Ok(Reached {
        atoms: fp.atoms,
        reached,
        ops: fp.ops,
    })
}

impl Fixpoint<'_> {
    /// Matches atom `next` and recursively the rest, choosing at each level the remaining
    /// atom with the most bound arguments.
    fn join(
        &self,
        p: &Plan<'_>,
        next: usize,
        ranges: &[(u32, u32)],
        done: &mut [bool],
        b: &mut Vec<Option<ObjectId>>,
        found: &mut Vec<Vec<ObjectId>>,
    ) {
        let atom = p.pos[next];
        let (lo, hi) = ranges[next];
        // Pick the most selective index list among the bound arguments.
        let mut list: &[u32] = &self.index.by_pred[atom.pred.idx()];
        for (pos, t) in atom.args.iter().enumerate() {
            let o = match t {
                Term::Object(o) => Some(*o),
                Term::Var(v) => b[v.idx()],
            };
            if let Some(o) = o {
                let l = self
                    .index
                    .by_arg
                    .get(&(atom.pred.0, pos as u32, o.0))
                    .map_or(&[][..], |v| v.as_slice());
                if l.len() < list.len() {
                    list = l;
                }
            }
        }
        let start = list.partition_point(|&id| self.index.rank_of(id) < lo);
        let end = list.partition_point(|&id| self.index.rank_of(id) < hi);
        done[next] = true;
        let mut newly = Vec::with_capacity(atom.args.len());
        'cand: for &id in &list[start..end] {
            if !self.work.tick() {
                break;
            }
            let fact = &self.atoms.atoms[id as usize];
            newly.clear();
            for (t, &o) in atom.args.iter().zip(&fact.args) {
                match t {
                    Term::Object(c) => {
                        if *c != o {
                            undo(b, &newly);
                            continue 'cand;
                        }
                    }
                    Term::Var(v) => match b[v.idx()] {
                        Some(x) if x == o => {}
                        Some(_) => {
                            undo(b, &newly);
                            continue 'cand;
                        }
                        None => {
                            if !p.allowed[v.idx()][o.idx()] {
                                undo(b, &newly);
                                continue 'cand;
                            }
                            b[v.idx()] = Some(o);
                            newly.push(v.idx());
                        }
                    },
                }
            }
            match self.pick(p, done, b) {
                Some(n) => self.join(p, n, ranges, done, b, found),
                None => self.finish(p, b, found),
            }
            undo(b, &newly);
        }
        done[next] = false;
    }

    fn pick(&self, p: &Plan<'_>, done: &[bool], b: &[Option<ObjectId>]) -> Option<usize> {
        let mut best: Option<(usize, usize)> = None;
        for (i, a) in p.pos.iter().enumerate() {
            if done[i] {
                continue;
            }
            let bound = a
                .args
                .iter()
                .filter(|t| {
                    matches!(t, Term::Object(_))
                        || matches!(t, Term::Var(v) if b[v.idx()].is_some())
                })
                .count();
            if best.is_none_or(|(_, s)| bound > s) {
                best = Some((i, bound));
            }
        }
        best.map(|(i, _)| i)
    }

    /// Binds the join variables no positive atom bound, from their domains, and records
    /// every binding that passes the equality filters.
    fn finish(&self, p: &Plan<'_>, b: &mut Vec<Option<ObjectId>>, found: &mut Vec<Vec<ObjectId>>) {
        let free: Vec<usize> = p
            .schema
            .join_vars
            .iter()
            .map(|v| v.idx())
            .filter(|&v| b[v].is_none())
            .collect();
        self.enumerate(p, &free, b, found);
    }

    fn enumerate(
        &self,
        p: &Plan<'_>,
        free: &[usize],
        b: &mut Vec<Option<ObjectId>>,
        found: &mut Vec<Vec<ObjectId>>,
    ) {
        if let Some((&v, rest)) = free.split_first() {
            for &o in &self.domains[p.schema.action][v] {
                if !self.work.tick() {
                    break;
                }
                b[v] = Some(o);
                self.enumerate(p, rest, b, found);
            }
            b[v] = None;
            return;
        }
        for l in &p.schema.branch.lits {
            match l {
                Lit::Eq(x, y) if resolve(*x, b) != resolve(*y, b) => return,
                Lit::Neq(x, y) if resolve(*x, b) == resolve(*y, b) => return,
                _ => {}
            }
        }
        if found.len() + self.ops.len() >= self.limits.max_ops {
            self.work.overflow();
            return;
        }
        found.push(
            p.schema
                .join_vars
                .iter()
                .map(|v| b[v.idx()].expect("join variable bound at a leaf"))
                .collect(),
        );
    }

    /// Instantiates the operators for the bindings found and reaches their add effects.
    fn process(
        &mut self,
        _si: usize,
        p: &Plan<'_>,
        found: &[Vec<ObjectId>],
    ) -> Result<(), GroundError> {
        let (task, all_domains, all_effects) = (self.task, self.domains, self.effects);
        let action = &task.actions[p.schema.action];
        let ctx_domains = &all_domains[p.schema.action];
        let ctx = Ctx {
            is_static: self.is_static,
            work: self.work,
            domains: ctx_domains,
        };
        let mut args = Vec::new();
        for values in found {
            if self.ops.len() >= self.limits.max_ops {
                return Err(GroundError::TooLarge(format!(
                    "more than {} ground operators",
                    self.limits.max_ops
                )));
            }
            // Every binding is a step, whether or not it makes an operator: bindings whose
            // preconditions fail add none, and the deadline must be seen all the same.
            self.work.tick();
            self.work.check("instantiating operators")?;
            // What this binding's formulas take is forgotten again if it makes no operator;
            // the atoms it mentions stay in the table and are counted all the same.
            let mark = self.work.bytes();
            let atoms_before = self.atoms.len();
            let mut b: Vec<Option<ObjectId>> = vec![None; action.vars.len()];
            for (v, o) in p.schema.join_vars.iter().zip(values) {
                b[v.idx()] = Some(*o);
            }
            let mut op = ProtoOp {
                action: p.schema.action,
                args: values[..action.num_params].to_vec(),
                pos: Vec::new(),
                neg: Vec::new(),
                rest: GFormula::True,
                effects: Vec::new(),
            };
            let mut dead = false;
            for l in &p.schema.branch.lits {
                match l {
                    Lit::Pos(a) | Lit::Neg(a) => {
                        args.clear();
                        args.extend(a.args.iter().map(|t| resolve(*t, &b)));
                        let positive = matches!(l, Lit::Pos(_));
                        if self.is_static[a.pred.idx()] {
                            // Positive static atoms were matched by the join.
                            if !positive && self.atoms.holds_initially(a.pred, &args) {
                                dead = true;
                                break;
                            }
                        } else {
                            let id = self.atoms.intern(a.pred, &args);
                            if positive {
                                op.pos.push(id)
                            } else {
                                op.neg.push(id)
                            }
                        }
                    }
                    Lit::Eq(..) | Lit::Neq(..) => {}
                }
            }
            if dead {
                self.work.alloc(self.atoms.bytes_since(atoms_before));
                continue;
            }
            let mut rest = Vec::new();
            for o in &p.schema.branch.opaque {
                match instantiate(&ctx, &mut self.atoms, &o.formula, &mut b, o.negated) {
                    GFormula::True => {}
                    GFormula::False => {
                        dead = true;
                        break;
                    }
                    g => rest.push(g),
                }
            }
            if dead {
                self.work.release_to(mark);
                self.work.alloc(self.atoms.bytes_since(atoms_before));
                continue;
            }
            op.rest = match rest.len() {
                0 => GFormula::True,
                1 => rest.pop().expect("one part"),
                _ => GFormula::And(rest),
            };
            for e in &all_effects[p.schema.action] {
                self.ground_effect(&ctx, e, 0, &mut b, &mut op.effects);
            }
            for e in &op.effects {
                if e.add {
                    self.index.reach(&self.atoms, e.atom);
                }
            }
            self.work
                .alloc(proto_bytes(&op) + self.atoms.bytes_since(atoms_before));
            // An expansion cut short by the work limit must not become an operator.
            self.work.check("instantiating operators")?;
            self.ops.push(op);
        }
        // A binding cut short without making an operator leaves the reason in the account.
        self.work.check("instantiating operators")?;
        Ok(())
    }

    fn ground_effect(
        &mut self,
        ctx: &Ctx<'_>,
        e: &FlatEffect,
        k: usize,
        b: &mut [Option<ObjectId>],
        out: &mut Vec<ProtoEffect>,
    ) {
        if let Some(v) = e.fvars.get(k) {
            let saved = b[v.idx()];
            for &o in &ctx.domains[v.idx()] {
                if !ctx.work.tick() {
                    break;
                }
                b[v.idx()] = Some(o);
                self.ground_effect(ctx, e, k + 1, b, out);
            }
            b[v.idx()] = saved;
            return;
        }
        let mut parts = Vec::new();
        for c in &e.cond {
            match instantiate(ctx, &mut self.atoms, c, b, false) {
                GFormula::True => {}
                GFormula::False => return,
                g => parts.push(g),
            }
        }
        let cond = match parts.len() {
            0 => GFormula::True,
            1 => parts.pop().expect("one part"),
            _ => GFormula::And(parts),
        };
        let args: Vec<ObjectId> = e.atom.args.iter().map(|t| resolve(*t, b)).collect();
        let atom = self.atoms.intern(e.atom.pred, &args);
        // A universal effect makes one effect per binding: each is counted as it is made.
        if !ctx.work.alloc(std::mem::size_of::<ProtoEffect>()) {
            return;
        }
        out.push(ProtoEffect {
            cond,
            add: e.add,
            atom,
        });
    }
}

/// The bytes a proto-operator takes besides its formulas and effects (counted as they were
/// made).
fn proto_bytes(op: &ProtoOp) -> usize {
    std::mem::size_of::<ProtoOp>() + 4 * (op.args.len() + op.pos.len() + op.neg.len())
}

fn undo(b: &mut [Option<ObjectId>], newly: &[usize]) {
    for &v in newly {
        b[v] = None;
    }
}
