//! Stage 3: turn proto-operators into ground operators over fluent facts.
//!
//! Literals over atoms reachability never reached are simplified away (such atoms are false
//! in every reachable state), remaining formulas are put in disjunctive normal form (one
//! operator per disjunct of the precondition, one conditional effect per disjunct of an
//! effect condition), and then an exact relaxed exploration over the ground operators,
//! which respects effect conditions, prunes what is still unreachable.

use super::GroundError;
use super::formula::{Conj, GFormula, dnf, simplify_unreached};
use super::reachability::{ProtoOp, Reached};
use crate::lifted::{ActionId, ObjectId};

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

/// Builds the operators of one proto-operator.
pub fn build_op(
    p: &ProtoOp,
    reached: &[bool],
    action_name: &str,
    out: &mut Vec<AtomOp>,
) -> Result<(), GroundError> {
    let rest = simplify_unreached(&p.rest, reached);
    let Some(alternatives) = dnf(&rest, MAX_DNF) else {
        return Err(GroundError::TooLarge(format!(
            "the precondition of `{action_name}` expands into more than {MAX_DNF} alternatives"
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
                        "an effect condition of `{action_name}` expands into more than {MAX_DNF} alternatives"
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
        out.push(AtomOp {
            action: ActionId::from_idx(p.action),
            args: p.args.clone(),
            pos,
            neg,
            add: add.clone(),
            del: del.clone(),
            cond,
        });
    }
    Ok(())
}

/// Builds all operators, then prunes with exact relaxed reachability from `init`.
/// Returns the operators and, per atom, whether it is reachable.
pub fn build_all(
    r: &Reached,
    init: &[u32],
    names: &[String],
) -> Result<(Vec<AtomOp>, Vec<bool>), GroundError> {
    let mut ops = Vec::new();
    for p in &r.ops {
        build_op(p, &r.reached, &names[p.action], &mut ops)?;
    }
    let reached = relaxed_reach(&ops, init, r.atoms.len());
    let mut kept = Vec::with_capacity(ops.len());
    let mut seen = rustc_hash::FxHashSet::default();
    for mut op in ops {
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
        if seen.insert(op.clone()) {
            kept.push(op);
        }
    }
    Ok((kept, reached))
}

/// Relaxed reachability over ground operators (negative literals ignored, effect conditions
/// respected): a counter-based fixpoint, linear in the size of the operators.
pub fn relaxed_reach(ops: &[AtomOp], init: &[u32], natoms: usize) -> Vec<bool> {
    // Each operator and each conditional effect is a "trigger" with a precondition count.
    let mut trig_pre: Vec<Vec<u32>> = Vec::new();
    let mut trig_add: Vec<Vec<u32>> = Vec::new();
    for op in ops {
        trig_pre.push(op.pos.clone());
        trig_add.push(op.add.clone());
        for c in &op.cond {
            trig_pre.push(op.pos.iter().chain(&c.pos).copied().collect());
            trig_add.push(c.add.clone());
        }
    }
    let mut watchers: Vec<Vec<u32>> = vec![Vec::new(); natoms];
    let mut missing: Vec<u32> = Vec::with_capacity(trig_pre.len());
    for (t, pre) in trig_pre.iter_mut().enumerate() {
        pre.sort_unstable();
        pre.dedup();
        missing.push(pre.len() as u32);
        for a in pre.iter() {
            watchers[*a as usize].push(t as u32);
        }
    }
    let mut reached = vec![false; natoms];
    let mut queue: Vec<u32> = Vec::new();
    for &a in init {
        if !reached[a as usize] {
            reached[a as usize] = true;
            queue.push(a);
        }
    }
    let fire = |t: usize, reached: &mut Vec<bool>, queue: &mut Vec<u32>| {
        for &a in &trig_add[t] {
            if !reached[a as usize] {
                reached[a as usize] = true;
                queue.push(a);
            }
        }
    };
    for t in 0..trig_pre.len() {
        if missing[t] == 0 {
            fire(t, &mut reached, &mut queue);
        }
    }
    while let Some(a) = queue.pop() {
        for &t in &watchers[a as usize] {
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
            "the goal expands into more than {MAX_DNF} alternatives"
        ))
    })
}
