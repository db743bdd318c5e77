//! Lazy greedy best-first search: successors enter the open list with their parent's
//! heuristic value and are evaluated only when removed from it, which saves most heuristic
//! evaluations. Successors reached by preferred operators also enter a second open list;
//! the lists alternate and the preferred one is boosted whenever the best h improves.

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
    pub preferred: bool,
}

/// (parent's h, insertion order, parent state, operator)
type Entry = Reverse<(u32, u64, u32, u32)>;

/// Runs a lazy greedy best-first search from `init` to `goal`.
pub fn lazy_search(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    h: &mut dyn Heuristic,
    cfg: LazyConfig,
    budget: &Budget,
) -> (Outcome, SearchStats) {
    let (outcome, mut stats) = timed(|stats| run(task, init, goal, h, cfg, budget, stats));
    stats.registered = stats.registered.max(1);
    (outcome, stats)
}

fn run(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    h: &mut dyn Heuristic,
    cfg: LazyConfig,
    budget: &Budget,
    stats: &mut SearchStats,
) -> Outcome {
    let succ = Successors::new(task);
    let mut reg = Registry::new(task.words());
    let mut space = Space::new();
    let mut open = OpenLists::<Entry>::new();
    let mut seq = 0u64;
    let mut applicable = Vec::new();
    let mut preferred: Vec<OpId> = Vec::new();
    let mut state = init.to_vec();
    let mut best_h = u32::MAX;

    let (root, _) = reg.insert(init);
    space.add(0, u32::MAX, u32::MAX);
    let mut current = root;
    loop {
        // `current` is a newly registered state: evaluate, test, expand.
        preferred.clear();
        stats.evaluated += 1;
        let pref = if cfg.preferred {
            Some(&mut preferred)
        } else {
            None
        };
        match h.evaluate(&state, goal, pref) {
            None => stats.dead_ends += 1,
            Some(hv) => {
                if goal.holds(&state) {
                    return Outcome::Solved(space.plan(current));
                }
                if hv < best_h {
                    if best_h != u32::MAX && cfg.preferred {
                        open.boost();
                    }
                    best_h = hv;
                }
                stats.expanded += 1;
                succ.applicable(task, &state, &mut applicable);
                for &o in &applicable {
                    seq += 1;
                    let is_pref = cfg.preferred && preferred.contains(&o);
                    open.push(Reverse((hv, seq, current.0, o.0)), is_pref);
                }
            }
        }
        // Find the next new state.
        loop {
            if let Some(e) = budget.exhausted(stats.expanded) {
                return Outcome::Exhausted(e);
            }
            let Some(Reverse((_, _, parent, o))) = open.pop() else {
                return Outcome::Unsolvable;
            };
            let op = task.op(OpId(o));
            let mut child = vec![0u64; task.words()];
            task.apply_into(op, reg.get(StateId(parent)), &mut child);
            stats.generated += 1;
            let (cid, new) = reg.insert(&child);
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
