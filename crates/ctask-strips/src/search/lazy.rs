//! Lazy greedy best-first search: successors enter the open lists with their parent's
//! heuristic values and are evaluated only when removed, which saves most heuristic
//! evaluations. Every heuristic has its own open list, ordered by its value (LAMA
//! alternates h_FF and landmark counting this way); successors reached by preferred
//! operators also enter each heuristic's preferred list. The lists take turns, and the
//! preferred ones are boosted whenever some heuristic's best value improves.

use super::eager::Space;
use super::open::{Buckets, OpenLists};
use super::registry::{Registry, StateId};
use super::successors::Successors;
use super::{Budget, Exhausted, Outcome, SearchStats, timed};
use crate::heuristic::Heuristic;
use crate::task::{Goal, GroundTask, OpId};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LazyConfig {
    /// Use the heuristics' preferred operators with boosted preferred open lists.
    pub preferred: bool,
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
    let succ = Successors::new(task);
    let mut reg = Registry::new(task.words());
    let mut space = Space::new();
    let mut open = OpenLists::<Buckets<u64>>::new(hs.len());
    let mut applicable = Vec::new();
    let mut preferred: Vec<OpId> = Vec::new();
    let mut state = init.to_vec();
    let mut best_h = vec![u32::MAX; hs.len()];
    let mut hv = vec![0u32; hs.len()];

    let Ok((root, _)) = reg.insert(init) else {
        return Outcome::Exhausted(Exhausted::Memory);
    };
    if space.add(0, u32::MAX, u32::MAX).is_err() {
        return Outcome::Exhausted(Exhausted::Memory);
    }
    for h in hs.iter_mut() {
        if h.notify_initial(root.0, init, goal).is_err() {
            return Outcome::Exhausted(Exhausted::Memory);
        }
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
                let is_pref = cfg.preferred && preferred.contains(&o);
                // The edge to the successor, entered with the parent's h: ties go to the
                // oldest entry.
                let edge = (u64::from(current.0) << 32) | u64::from(o.0);
                for (i, &v) in hv.iter().enumerate() {
                    if open.push(i, (v, edge), is_pref).is_err() {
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
            let Some((_, edge)) = open.pop() else {
                return Outcome::Unsolvable;
            };
            let (parent, o) = ((edge >> 32) as u32, edge as u32);
            let op = task.op(OpId(o));
            let mut child = vec![0u64; task.words()];
            task.apply_into(op, reg.get(StateId(parent)), &mut child);
            stats.generated += 1;
            let Ok((cid, new)) = reg.insert(&child) else {
                return Outcome::Exhausted(Exhausted::Memory);
            };
            for h in hs.iter_mut() {
                if h.notify_transition(parent, OpId(o), cid.0, &child).is_err() {
                    return Outcome::Exhausted(Exhausted::Memory);
                }
            }
            if !new {
                continue;
            }
            let records = space.bytes() + hs.iter().map(|h| h.state_bytes()).sum::<usize>();
            if open.out_of_memory(&reg, records) {
                return Outcome::Exhausted(Exhausted::Memory);
            }
            if space
                .add(space.g[parent as usize].saturating_add(op.cost), parent, o)
                .is_err()
            {
                return Outcome::Exhausted(Exhausted::Memory);
            }
            stats.registered = reg.len() as u64;
            current = cid;
            state = child;
            break;
        }
    }
}
