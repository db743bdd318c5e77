//! Stage 3: turn proto-operators into ground operators over fluent facts.
//!
//! Literals over atoms reachability never reached are simplified away (such atoms are false
//! in every reachable state), remaining formulas are put in disjunctive normal form (one
//! operator per disjunct of the precondition, one conditional effect per disjunct of an
//! effect condition), and then an exact relaxed exploration over the ground operators,
//! which respects effect conditions, prunes what is still unreachable.

use super::GroundError;
use super::formula::{Conj, GFormula, MAX_DNF_LITERALS, dnf, simplify_unreached};
use super::reachability::{ProtoOp, Reached};
use super::work::Work;
use crate::lifted::{ActionId, ObjectId};
use rustc_hash::{FxBuildHasher, FxHashMap};
use std::collections::hash_map::Entry;
use std::hash::BuildHasher;

/// The most disjuncts one precondition, effect condition or goal may expand into.
pub const MAX_DNF: usize = 4096;

/// A ground operator over atom ids, before re-indexing to facts.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct AtomOp {
    pub action: ActionId,
    pub args: Vec<ObjectId>,
    pub pos: Vec<u32>,
    pub neg: Vec<u32>,
    pub add: Vec<u32>,
    pub del: Vec<u32>,
    pub cond: Vec<AtomCond>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct AtomCond {
    pub pos: Vec<u32>,
    pub neg: Vec<u32>,
    pub add: Vec<u32>,
    pub del: Vec<u32>,
}

fn sorted(mut v: Vec<u32>) -> Vec<u32> {
    v.sort_unstable();
    v.dedup();
    v
}

/// The bytes a ground operator takes, as the memory account of grounding counts them.
pub fn op_bytes(op: &AtomOp) -> usize {
    let lists = op.args.len() + op.pos.len() + op.neg.len() + op.add.len() + op.del.len();
    let cond: usize = op
        .cond
        .iter()
        .map(|c| {
            std::mem::size_of::<AtomCond>()
                + 4 * (c.pos.len() + c.neg.len() + c.add.len() + c.del.len())
        })
        .sum();
    std::mem::size_of::<AtomOp>() + 4 * lists + cond
}

/// How many operators grounding may build, and the account their work and memory go to.
#[derive(Clone, Copy, Debug)]
pub struct BuildLimits<'a> {
    pub max_ops: usize,
    pub work: &'a Work,
}

/// Builds the operators of one proto-operator: one per alternative of its precondition,
/// each a step of the work account and counted against its memory.
pub fn build_op(
    p: &ProtoOp,
    reached: &[bool],
    action_name: &str,
    out: &mut Vec<AtomOp>,
    limits: BuildLimits<'_>,
) -> Result<(), GroundError> {
    let rest = simplify_unreached(&p.rest, reached);
    let Some(alternatives) = dnf(&rest, MAX_DNF) else {
        return Err(GroundError::TooLarge(format!(
            "the precondition of `{action_name}` expands into more than {MAX_DNF} alternatives or {MAX_DNF_LITERALS} literals"
        )));
    };
    if alternatives.is_empty() {
        return Ok(());
    }
    let mut add = Vec::new();
    let mut del = Vec::new();
    let mut cond: Vec<AtomCond> = Vec::new();
    for e in &p.effects {
        if !e.add && !reached[e.atom as usize] {
            continue;
        }
        match simplify_unreached(&e.cond, reached) {
            GFormula::True => {
                if e.add {
                    add.push(e.atom)
                } else {
                    del.push(e.atom)
                }
            }
            GFormula::False => {}
            c => {
                let Some(ds) = dnf(&c, MAX_DNF) else {
                    return Err(GroundError::TooLarge(format!(
                        "an effect condition of `{action_name}` expands into more than {MAX_DNF} alternatives or {MAX_DNF_LITERALS} literals"
                    )));
                };
                for d in ds {
                    let (add, del) = if e.add {
                        (vec![e.atom], Vec::new())
                    } else {
                        (Vec::new(), vec![e.atom])
                    };
                    // Effects under the same condition share one conditional effect.
                    if let Some(c) = cond.iter_mut().find(|c| c.pos == d.pos && c.neg == d.neg) {
                        c.add.extend(add);
                        c.del.extend(del);
                    } else {
                        cond.push(AtomCond {
                            pos: d.pos,
                            neg: d.neg,
                            add,
                            del,
                        });
                    }
                }
            }
        }
    }
    let add = sorted(add);
    let del = sorted(del);
    for alt in alternatives {
        let pos = sorted(
            p.pos
                .iter()
                .copied()
                .chain(alt.pos.iter().copied())
                .collect(),
        );
        let neg: Vec<u32> = sorted(
            p.neg
                .iter()
                .copied()
                .filter(|a| reached[*a as usize])
                .chain(alt.neg.iter().copied())
                .collect(),
        );
        if pos.iter().any(|a| neg.binary_search(a).is_ok()) {
            continue;
        }
        let cond = cond
            .iter()
            .map(|c| AtomCond {
                pos: sorted(c.pos.clone()),
                neg: sorted(c.neg.clone()),
                add: sorted(c.add.clone()),
                del: sorted(c.del.clone()),
            })
            .collect();
        if out.len() >= limits.max_ops {
            return Err(GroundError::TooLarge(format!(
                "more than {} ground operators once preconditions are split into alternatives",
                limits.max_ops
            )));
        }
        let op = AtomOp {
            action: ActionId::from_idx(p.action),
            args: p.args.clone(),
            pos,
            neg,
            add: add.clone(),
            del: del.clone(),
            cond,
        };
        let held = limits.work.tick() && limits.work.alloc(op_bytes(&op));
        if !held {
            limits.work.check("building operators")?;
        }
        out.push(op);
    }
    Ok(())
}

/// Builds all operators, then prunes with exact relaxed reachability from `init`.
/// Returns the operators and, per atom, whether it is reachable. The proto-operators are
/// consumed as they are built, so that what is freed is freed inside the counted loops.
pub fn build_all(
    protos: Vec<ProtoOp>,
    r: &Reached,
    init: &[u32],
    names: &[String],
    limits: BuildLimits<'_>,
) -> Result<(Vec<AtomOp>, Vec<bool>), GroundError> {
    let mut ops = Vec::new();
    for p in protos {
        build_op(&p, &r.reached, &names[p.action], &mut ops, limits)?;
    }
    let reached = relaxed_reach(&ops, init, r.atoms.len(), limits.work);
    limits.work.check("pruning operators")?;
    let mut kept: Vec<AtomOp> = Vec::with_capacity(ops.len());
    // Duplicates are found by hash, each hash naming the first operator kept with it and
    // any later ones whose hash collides with it.
    let mut first: FxHashMap<u64, u32> = FxHashMap::default();
    let mut colliding: FxHashMap<u64, Vec<u32>> = FxHashMap::default();
    for mut op in ops {
        if !limits.work.tick() {
            break;
        }
        if !op.pos.iter().all(|a| reached[*a as usize]) {
            continue;
        }
        op.neg.retain(|a| reached[*a as usize]);
        op.del.retain(|a| reached[*a as usize]);
        op.cond.retain_mut(|c| {
            c.neg.retain(|a| reached[*a as usize]);
            c.del.retain(|a| reached[*a as usize]);
            c.pos.iter().all(|a| reached[*a as usize]) && !(c.add.is_empty() && c.del.is_empty())
        });
        if op.add.is_empty() && op.del.is_empty() && op.cond.is_empty() {
            continue;
        }
        let h = FxBuildHasher.hash_one(&op);
        let index = kept.len() as u32;
        match first.entry(h) {
            Entry::Vacant(e) => {
                e.insert(index);
            }
            Entry::Occupied(e) => {
                let same = |i: &u32| kept[*i as usize] == op;
                let others = colliding.entry(h).or_default();
                if same(e.get()) || others.iter().any(same) {
                    continue;
                }
                others.push(index);
            }
        }
        kept.push(op);
    }
    limits.work.check("removing duplicate operators")?;
    Ok((kept, reached))
}

/// Relaxed reachability over ground operators (negative literals ignored, effect conditions
/// respected): a counter-based fixpoint, linear in the size of the operators. Each operator
/// and each atom reached is a step of `work`; once it says stop, what is reached so far is
/// returned and the caller sees why.
pub fn relaxed_reach(ops: &[AtomOp], init: &[u32], natoms: usize, work: &Work) -> Vec<bool> {
    // Each operator and each conditional effect is a trigger: its preconditions, in one flat
    // list, and the operator and condition whose adds it fires.
    const OWN: u32 = u32::MAX;
    let mut pre: Vec<u32> = Vec::new();
    let mut start: Vec<usize> = vec![0];
    let mut fires: Vec<(u32, u32)> = Vec::new();
    let mut reached = vec![false; natoms];
    let mut scratch = Vec::new();
    for (i, op) in ops.iter().enumerate() {
        if !work.tick() {
            return reached;
        }
        // Operators' preconditions are sorted and free of repeats (see `build_op`).
        pre.extend_from_slice(&op.pos);
        start.push(pre.len());
        fires.push((i as u32, OWN));
        for (j, c) in op.cond.iter().enumerate() {
            scratch.clear();
            scratch.extend(op.pos.iter().chain(&c.pos).copied());
            scratch.sort_unstable();
            scratch.dedup();
            pre.extend_from_slice(&scratch);
            start.push(pre.len());
            fires.push((i as u32, j as u32));
        }
    }
    let triggers = fires.len();
    // Which triggers wait for each atom, as one list cut at `watch_start`.
    let mut watch_start = vec![0usize; natoms + 1];
    for &a in &pre {
        watch_start[a as usize + 1] += 1;
    }
    for a in 0..natoms {
        watch_start[a + 1] += watch_start[a];
    }
    let mut fill = watch_start.clone();
    let mut watchers = vec![0u32; pre.len()];
    let mut missing: Vec<u32> = Vec::with_capacity(triggers);
    for t in 0..triggers {
        let lits = &pre[start[t]..start[t + 1]];
        missing.push(lits.len() as u32);
        for &a in lits {
            watchers[fill[a as usize]] = t as u32;
            fill[a as usize] += 1;
        }
    }
    let mut queue: Vec<u32> = Vec::new();
    for &a in init {
        if !reached[a as usize] {
            reached[a as usize] = true;
            queue.push(a);
        }
    }
    let fire = |t: usize, reached: &mut Vec<bool>, queue: &mut Vec<u32>| {
        let (op, cond) = fires[t];
        let op = &ops[op as usize];
        let adds = if cond == OWN {
            &op.add
        } else {
            &op.cond[cond as usize].add
        };
        for &a in adds {
            if !reached[a as usize] {
                reached[a as usize] = true;
                queue.push(a);
            }
        }
    };
    for (t, m) in missing.iter().enumerate() {
        if *m == 0 {
            fire(t, &mut reached, &mut queue);
        }
    }
    while let Some(a) = queue.pop() {
        if !work.tick() {
            break;
        }
        for &t in &watchers[watch_start[a as usize]..watch_start[a as usize + 1]] {
            let m = &mut missing[t as usize];
            *m -= 1;
            if *m == 0 {
                fire(t as usize, &mut reached, &mut queue);
            }
        }
    }
    reached
}

/// The goal's alternatives over reachable atoms.
pub fn build_goal(goal: &GFormula, reached: &[bool]) -> Result<Vec<Conj>, GroundError> {
    let g = simplify_unreached(goal, reached);
    dnf(&g, MAX_DNF).ok_or_else(|| {
        GroundError::TooLarge(format!(
            "the goal expands into more than {MAX_DNF} alternatives or {MAX_DNF_LITERALS} literals"
        ))
    })
}
