//! The open lists of a best-first search with preferred operators (Fast Downward's
//! alternation): for every heuristic, every entry enters its main list, and one reached by
//! a preferred operator also its preferred list; the lists take turns, the preferred ones
//! boosted whenever a best heuristic value improves.

use super::registry::Registry;
use std::collections::BinaryHeap;

/// Boost given to the preferred open list whenever the best heuristic value improves.
pub const PREFERRED_BOOST: i64 = 1000;

/// The search gives up before its states and open lists outgrow this many bytes.
pub const MAX_SEARCH_BYTES: usize = 4 << 30;

/// For each heuristic a main and a preferred open list (at `2 i` and `2 i + 1`), each a
/// max-heap of `E`.
pub(crate) struct OpenLists<E> {
    lists: Vec<BinaryHeap<E>>,
    /// How often each list was picked, less the boosts of the preferred ones.
    priority: Vec<i64>,
}

impl<E: Ord> OpenLists<E> {
    /// The lists of a search with `heuristics` heuristics (at least one).
    pub fn new(heuristics: usize) -> Self {
        let n = 2 * heuristics.max(1);
        OpenLists {
            lists: (0..n).map(|_| BinaryHeap::new()).collect(),
            priority: vec![0; n],
        }
    }

    /// Adds `e` to the main list of heuristic `h` and, when it was reached by a preferred
    /// operator, to its preferred one.
    pub fn push(&mut self, h: usize, e: E, preferred: bool)
    where
        E: Copy,
    {
        if preferred {
            self.lists[2 * h + 1].push(e);
        }
        self.lists[2 * h].push(e);
    }

    /// The best entry of the non-empty list picked least often (the first such list on a
    /// tie), or `None` when all are empty.
    pub fn pop(&mut self) -> Option<E> {
        let which = (0..self.lists.len())
            .filter(|&i| !self.lists[i].is_empty())
            .min_by_key(|&i| self.priority[i])?;
        self.priority[which] += 1;
        self.lists[which].pop()
    }

    /// Favours the preferred lists for the next [`PREFERRED_BOOST`] picks.
    pub fn boost(&mut self) {
        for p in self.priority.iter_mut().skip(1).step_by(2) {
            *p -= PREFERRED_BOOST;
        }
    }

    /// Whether the state arena `reg` and these lists hold more than [`MAX_SEARCH_BYTES`].
    pub fn out_of_memory(&self, reg: &Registry) -> bool {
        let open = self.lists.iter().map(BinaryHeap::len).sum::<usize>() * size_of::<E>();
        reg.bytes() + open > MAX_SEARCH_BYTES
    }
}
