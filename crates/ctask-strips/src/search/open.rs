//! The open lists of a best-first search with preferred operators (Fast Downward's
//! alternation): every entry enters the main list, and one reached by a preferred operator
//! also a second list; the two lists take turns, the preferred one boosted whenever the
//! best heuristic value improves.

use super::registry::Registry;
use std::collections::BinaryHeap;

/// Boost given to the preferred open list whenever the best heuristic value improves.
pub const PREFERRED_BOOST: i64 = 1000;

/// The search gives up before its states and open lists outgrow this many bytes.
pub const MAX_SEARCH_BYTES: usize = 4 << 30;

/// The main and the preferred open list, each a max-heap of `E`.
pub(crate) struct OpenLists<E> {
    lists: [BinaryHeap<E>; 2],
    /// How often each list was picked, less the boosts of the preferred one.
    priority: [i64; 2],
}

impl<E: Ord> OpenLists<E> {
    pub fn new() -> Self {
        OpenLists {
            lists: [BinaryHeap::new(), BinaryHeap::new()],
            priority: [0; 2],
        }
    }

    /// Adds `e` to the main list and, when it was reached by a preferred operator, to the
    /// preferred one.
    pub fn push(&mut self, e: E, preferred: bool)
    where
        E: Copy,
    {
        if preferred {
            self.lists[1].push(e);
        }
        self.lists[0].push(e);
    }

    /// The best entry of the non-empty list picked least often, or `None` when both are
    /// empty.
    pub fn pop(&mut self) -> Option<E> {
        let which = match (self.lists[0].is_empty(), self.lists[1].is_empty()) {
            (true, true) => return None,
            (false, true) => 0,
            (true, false) => 1,
            (false, false) => usize::from(self.priority[1] < self.priority[0]),
        };
        self.priority[which] += 1;
        self.lists[which].pop()
    }

    /// Favours the preferred list for the next [`PREFERRED_BOOST`] picks.
    pub fn boost(&mut self) {
        self.priority[1] -= PREFERRED_BOOST;
    }

    /// Whether the state arena `reg` and these lists hold more than [`MAX_SEARCH_BYTES`].
    pub fn out_of_memory(&self, reg: &Registry) -> bool {
        let open = (self.lists[0].len() + self.lists[1].len()) * size_of::<E>();
        reg.bytes() + open > MAX_SEARCH_BYTES
    }
}
