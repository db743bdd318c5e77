//! Eager best-first search: successors are evaluated when generated. With `f = h` it is
//! greedy best-first search, with `f = g + h` A*, with `f = g + w·h` weighted A*. With
//! preferred operators, successors reached by one also enter a second open list, and the
//! two lists alternate (the preferred one boosted whenever the best h improves).

use super::open::{OpenLists, OutOfMemory};
use super::registry::{Registry, StateId};
use super::successors::Successors;
use super::{Budget, Exhausted, Outcome, SearchStats, timed};
use crate::heuristic::Heuristic;
use crate::task::{Goal, GroundTask, OpId};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// How an eager search orders its open list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EagerConfig {
    /// Weight of g in f (0 for greedy search, 1 for A* and weighted A*).
    pub g_weight: u32,
    /// Weight of h in f.
    pub h_weight: u32,
    /// Re-open closed states reached again with a lower g (needed for optimality with
    /// inconsistent heuristics; harmless with consistent ones).
    pub reopen: bool,
    /// Use the heuristic's preferred operators with a second, boosted open list.
    pub preferred: bool,
    /// Prune every path that costs this much or more: a search for a plan cheaper than
    /// one already known.
    pub bound: Option<u32>,
}

impl EagerConfig {
    pub fn gbfs(preferred: bool) -> Self {
        EagerConfig {
            g_weight: 0,
            h_weight: 1,
            reopen: false,
            preferred,
            bound: None,
        }
    }

    pub fn astar() -> Self {
        EagerConfig {
            g_weight: 1,
            h_weight: 1,
            reopen: true,
            preferred: false,
            bound: None,
        }
    }

    pub fn wastar(w: u32) -> Self {
        EagerConfig {
            g_weight: 1,
            h_weight: w,
            reopen: true,
            preferred: false,
            bound: None,
        }
    }
}

pub(crate) struct Space {
    pub g: Vec<u32>,
    pub parent: Vec<u32>,
    pub op: Vec<u32>,
}

impl Space {
    pub fn new() -> Self {
        Space {
            g: Vec::new(),
            parent: Vec::new(),
            op: Vec::new(),
        }
    }

    /// Records a new state; fails, leaving the records as they were, when they cannot grow.
    pub fn add(&mut self, g: u32, parent: u32, op: u32) -> Result<(), OutOfMemory> {
        for v in [&mut self.g, &mut self.parent, &mut self.op] {
            v.try_reserve(1).map_err(|_| OutOfMemory)?;
        }
        self.g.push(g);
        self.parent.push(parent);
        self.op.push(op);
        Ok(())
    }

    /// Bytes held, for memory accounting.
    pub fn bytes(&self) -> usize {
        (self.g.capacity() + self.parent.capacity() + self.op.capacity()) * 4
    }

    /// The operators on the path from the root to `id`.
    pub fn plan(&self, mut id: StateId) -> Vec<OpId> {
        let mut ops = Vec::new();
        while self.parent[id.idx()] != u32::MAX {
            ops.push(OpId(self.op[id.idx()]));
            id = StateId(self.parent[id.idx()]);
        }
        ops.reverse();
        ops
    }
}

type Entry = Reverse<(u64, u32, u64, u32)>;

/// Runs an eager best-first search from `init` to `goal`.
pub fn eager_search(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    h: &mut dyn Heuristic,
    cfg: EagerConfig,
    budget: &Budget,
) -> (Outcome, SearchStats) {
    timed(|stats| run(task, init, goal, h, cfg, budget, stats))
}

fn run(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    h: &mut dyn Heuristic,
    cfg: EagerConfig,
    budget: &Budget,
    stats: &mut SearchStats,
) -> Outcome {
    let succ = Successors::new(task);
    let mut reg = Registry::new(task.words());
    let mut space = Space::new();
    let mut closed: Vec<bool> = Vec::new();
    let mut hval: Vec<u32> = Vec::new();
    let mut open = OpenLists::<BinaryHeap<Entry>>::new(1);
    let mut seq = 0u64;
    let f = |g: u32, hv: u32| g as u64 * cfg.g_weight as u64 + hv as u64 * cfg.h_weight as u64;

    let Ok((root, _)) = reg.insert(init) else {
        return Outcome::Exhausted(Exhausted::Memory);
    };
    stats.evaluated += 1;
    let Some(h0) = h.evaluate(init, goal, None) else {
        stats.dead_ends += 1;
        return Outcome::Unsolvable;
    };
    if space.add(0, u32::MAX, u32::MAX).is_err() {
        return Outcome::Exhausted(Exhausted::Memory);
    }
    closed.push(false);
    hval.push(h0);
    if open
        .push(0, Reverse((f(0, h0), h0, seq, root.0)), false)
        .is_err()
    {
        return Outcome::Exhausted(Exhausted::Memory);
    }
    let mut best_h = h0;
    let mut applicable = Vec::new();
    let mut preferred = Vec::new();
    let mut child = vec![0u64; task.words()];
    loop {
        let Some(Reverse((_, _, _, id))) = open.pop() else {
            return Outcome::Unsolvable;
        };
        let id = StateId(id);
        if closed[id.idx()] {
            continue;
        }
        let state = reg.get(id).to_vec();
        if goal.holds(&state) {
            return Outcome::Solved(space.plan(id));
        }
        if let Some(e) = budget.exhausted(stats.expanded) {
            return Outcome::Exhausted(e);
        }
        let records = space.bytes() + closed.capacity() + hval.capacity() * 4 + h.state_bytes();
        if open.out_of_memory(&reg, records) {
            return Outcome::Exhausted(Exhausted::Memory);
        }
        closed[id.idx()] = true;
        stats.expanded += 1;
        preferred.clear();
        if cfg.preferred {
            stats.evaluated += 1;
            h.evaluate(&state, goal, Some(&mut preferred));
        }
        succ.applicable(task, &state, &mut applicable);
        let g = space.g[id.idx()];
        for &o in &applicable {
            // Each new successor is evaluated, and a heuristic evaluation may cost as much
            // as all the operators together.
            if let Some(e) = budget.interrupted() {
                return Outcome::Exhausted(e);
            }
            let op = task.op(o);
            task.apply_into(op, &state, &mut child);
            stats.generated += 1;
            let cg = g.saturating_add(op.cost);
            if cfg.bound.is_some_and(|b| cg >= b) {
                continue;
            }
            let Ok((cid, new)) = reg.insert(&child) else {
                return Outcome::Exhausted(Exhausted::Memory);
            };
            let is_pref = cfg.preferred && preferred.contains(&o);
            if new {
                if space.add(cg, id.0, o.0).is_err()
                    || closed.try_reserve(1).is_err()
                    || hval.try_reserve(1).is_err()
                {
                    return Outcome::Exhausted(Exhausted::Memory);
                }
                closed.push(false);
                stats.evaluated += 1;
                match h.evaluate(&child, goal, None) {
                    None => {
                        stats.dead_ends += 1;
                        hval.push(u32::MAX);
                        closed[cid.idx()] = true;
                        continue;
                    }
                    Some(hv) => {
                        hval.push(hv);
                        if hv < best_h {
                            best_h = hv;
                            if cfg.preferred {
                                open.boost();
                            }
                        }
                    }
                }
            } else if cfg.reopen && cg < space.g[cid.idx()] && hval[cid.idx()] != u32::MAX {
                space.g[cid.idx()] = cg;
                space.parent[cid.idx()] = id.0;
                space.op[cid.idx()] = o.0;
                if closed[cid.idx()] {
                    closed[cid.idx()] = false;
                    stats.reopened += 1;
                }
            } else {
                continue;
            }
            let hv = hval[cid.idx()];
            seq += 1;
            if open
                .push(0, Reverse((f(cg, hv), hv, seq, cid.0)), is_pref)
                .is_err()
            {
                return Outcome::Exhausted(Exhausted::Memory);
            }
        }
        stats.registered = reg.len() as u64;
    }
}
