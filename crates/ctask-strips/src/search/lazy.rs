//! Lazy greedy best-first search: successors enter the open lists with their parent's
//! heuristic values and are evaluated only when removed, which saves most heuristic
//! evaluations. Every heuristic has its own open list, ordered by its value (LAMA
//! alternates h_FF and landmark counting this way); successors reached by preferred
//! operators also enter each heuristic's preferred list. The lists take turns, and the
//! preferred ones are boosted whenever some heuristic's best value improves.

use super::eager::Space;
use super::open::OpenLists;
use super::registry::{Registry, StateId};
use super::successors::Successors;
use super::{Budget, Exhausted, Outcome, SearchStats, timed};
use crate::heuristic::Heuristic;
use crate::task::{Goal, GroundTask, OpId};
use std::cmp::Reverse;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LazyConfig {
    /// Use the heuristics' preferred operators with boosted preferred open lists.
    pub preferred: bool,
}

/// An open-list entry, 16 bytes: the open lists hold every successor once per heuristic
/// and often once more, so their size bounds the search. Ordered as the tuple (parent's h,
/// insertion order, parent state, operator), packed as h (32 bits) and the insertion order
/// (40 bits) then the parent (32 bits) and the operator (24 bits); see [`entry`].
type Entry = Reverse<(u64, u64)>;

/// Bits of the insertion order, and of the operator, in an [`Entry`].
const SEQ_BITS: u32 = 40;
const OP_BITS: u32 = 24;

/// The entry of operator `op` from state `parent`, whose h is `h`, pushed `seq`-th.
/// Insertion orders wrap after 2^40 pushes and only order ties.
fn entry(h: u32, seq: u64, parent: u32, op: u32) -> Entry {
    let seq = seq & ((1 << SEQ_BITS) - 1);
    let hi = (u64::from(h) << 32) | (seq >> (SEQ_BITS - 32));
    let lo = (seq << (64 - (SEQ_BITS - 32))) | (u64::from(parent) << OP_BITS) | u64::from(op);
    Reverse((hi, lo))
}

/// The parent state and operator of an entry.
fn edge(e: &Entry) -> (u32, u32) {
    let lo = e.0.1;
    ((lo >> OP_BITS) as u32, (lo & ((1 << OP_BITS) - 1)) as u32)
}

/// Runs a lazy greedy best-first search from `init` to `goal`, alternating between the
/// heuristics `hs` (at least one). A state is a dead end when one of them says so.
pub fn lazy_search(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    hs: &mut [&mut dyn Heuristic],
    cfg: LazyConfig,
    budget: &Budget,
) -> (Outcome, SearchStats) {
    let (outcome, mut stats) = timed(|stats| run(task, init, goal, hs, cfg, budget, stats));
    stats.registered = stats.registered.max(1);
    (outcome, stats)
}

fn run(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    hs: &mut [&mut dyn Heuristic],
    cfg: LazyConfig,
    budget: &Budget,
    stats: &mut SearchStats,
) -> Outcome {
    if task.ops.len() > 1 << OP_BITS {
        // Far past grounding's own operator limit: an entry could not name the operator.
        return Outcome::Exhausted(Exhausted::Memory);
    }
    let succ = Successors::new(task);
    let mut reg = Registry::new(task.words());
    let mut space = Space::new();
    let mut open = OpenLists::<Entry>::new(hs.len());
    let mut seq = 0u64;
    let mut applicable = Vec::new();
    let mut preferred: Vec<OpId> = Vec::new();
    let mut state = init.to_vec();
    let mut best_h = vec![u32::MAX; hs.len()];
    let mut hv = vec![0u32; hs.len()];

    let (root, _) = reg.insert(init);
    space.add(0, u32::MAX, u32::MAX);
    for h in hs.iter_mut() {
        h.notify_initial(root.0, init, goal);
    }
    let mut current = root;
    loop {
        // `current` is a newly registered state: evaluate, test, expand.
        preferred.clear();
        stats.evaluated += 1;
        let mut dead = false;
        for (i, h) in hs.iter_mut().enumerate() {
            let pref = if cfg.preferred {
                Some(&mut preferred)
            } else {
                None
            };
            match h.evaluate_at(current.0, &state, goal, pref) {
                Some(v) => hv[i] = v,
                None => {
                    dead = true;
                    break;
                }
            }
        }
        if dead {
            stats.dead_ends += 1;
        } else {
            if goal.holds(&state) {
                return Outcome::Solved(space.plan(current));
            }
            let mut progress = false;
            for (best, &v) in best_h.iter_mut().zip(&hv) {
                if v < *best {
                    progress |= *best != u32::MAX;
                    *best = v;
                }
            }
            if progress && cfg.preferred {
                open.boost();
            }
            stats.expanded += 1;
            succ.applicable(task, &state, &mut applicable);
            for &o in &applicable {
                seq += 1;
                let is_pref = cfg.preferred && preferred.contains(&o);
                for (i, &v) in hv.iter().enumerate() {
                    if open
                        .push(i, entry(v, seq, current.0, o.0), is_pref)
                        .is_err()
                    {
                        return Outcome::Exhausted(Exhausted::Memory);
                    }
                }
            }
        }
        // Find the next new state.
        loop {
            if let Some(e) = budget.exhausted(stats.expanded) {
                return Outcome::Exhausted(e);
            }
            let Some(e) = open.pop() else {
                return Outcome::Unsolvable;
            };
            let (parent, o) = edge(&e);
            let op = task.op(OpId(o));
            let mut child = vec![0u64; task.words()];
            task.apply_into(op, reg.get(StateId(parent)), &mut child);
            stats.generated += 1;
            let (cid, new) = reg.insert(&child);
            for h in hs.iter_mut() {
                h.notify_transition(parent, OpId(o), cid.0, &child);
            }
            if !new {
                continue;
            }
            if open.out_of_memory(&reg) {
                return Outcome::Exhausted(Exhausted::Memory);
            }
            space.add(space.g[parent as usize] + op.cost, parent, o);
            stats.registered = reg.len() as u64;
            current = cid;
            state = child;
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_order_by_h_then_insertion_and_keep_their_edge() {
        let a = entry(3, 7, u32::MAX, (1 << OP_BITS) - 1);
        let b = entry(3, 8, 0, 0);
        let c = entry(2, 1 << 39, 5, 6);
        // Reverse: the greatest entry is the one with the least (h, insertion order).
        assert!(a > b && c > a);
        assert_eq!(edge(&a), (u32::MAX, (1 << OP_BITS) - 1));
        assert_eq!(edge(&b), (0, 0));
        assert_eq!(edge(&c), (5, 6));
        assert!(entry(u32::MAX, 0, 0, 0) < entry(u32::MAX - 1, (1 << SEQ_BITS) - 1, 0, 0));
    }
}
