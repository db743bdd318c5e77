//! Successor generation: which operators are applicable in a state.
//!
//! Every operator is watched by one of its positive preconditions (the one whose predicate
//! has the most facts, as such facts are the least likely to hold); only operators watched
//! by a true fact are tested in full.

use crate::state::StateBits;
use crate::task::{GroundTask, OpId};

#[derive(Debug)]
pub struct Successors {
    watch_start: Vec<u32>,
    watch: Vec<u32>,
    unwatched: Vec<u32>,
}

impl Successors {
    pub fn new(task: &GroundTask) -> Self {
        let mut per_pred = rustc_hash::FxHashMap::<u32, u32>::default();
        for f in &task.facts {
            *per_pred.entry(f.pred.0).or_default() += 1;
        }
        let weight = |f: crate::task::FactId| {
            per_pred
                .get(&task.facts[f.idx()].pred.0)
                .copied()
                .unwrap_or(0)
        };
        let mut chosen = Vec::with_capacity(task.ops.len());
        let mut counts = vec![0u32; task.num_facts() + 1];
        let mut unwatched = Vec::new();
        for (i, op) in task.ops.iter().enumerate() {
            // Ties go to the last precondition, usually the most specific one.
            let w = op.pre.iter().copied().max_by_key(|f| (weight(*f), f.0));
            match w {
                Some(f) => {
                    counts[f.idx() + 1] += 1;
                    chosen.push(f.0);
                }
                None => {
                    unwatched.push(i as u32);
                    chosen.push(u32::MAX);
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let watch_start = counts.clone();
        let mut fill = counts;
        let mut watch = vec![0u32; task.ops.len() - unwatched.len()];
        for (i, f) in chosen.iter().enumerate() {
            if *f != u32::MAX {
                watch[fill[*f as usize] as usize] = i as u32;
                fill[*f as usize] += 1;
            }
        }
        Successors {
            watch_start,
            watch,
            unwatched,
        }
    }

    /// Appends the operators applicable in `state`, in operator order within each watch
    /// list (deterministic).
    pub fn applicable(&self, task: &GroundTask, state: &[u64], out: &mut Vec<OpId>) {
        out.clear();
        for &o in &self.unwatched {
            if task.applicable(&task.ops[o as usize], state) {
                out.push(OpId(o));
            }
        }
        let nfacts = task.num_facts();
        for (w, &word) in state.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let f = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                if f >= nfacts {
                    break;
                }
                for &o in
                    &self.watch[self.watch_start[f] as usize..self.watch_start[f + 1] as usize]
                {
                    if task.applicable(&task.ops[o as usize], state) {
                        out.push(OpId(o));
                    }
                }
            }
        }
    }
}

/// True when `state` has fact `f`; re-exported for engines that test preferred operators.
pub fn holds(state: &[u64], f: crate::task::FactId) -> bool {
    state.has(f)
}
