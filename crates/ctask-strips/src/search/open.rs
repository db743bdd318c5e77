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

/// An open list could not grow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct OutOfMemory;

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
    /// operator, to its preferred one. Fails, adding nothing, when the memory for it cannot
    /// be had: a list grows by doubling, and under an address-space limit the doubling can
    /// fail long before the search's own byte count reaches [`MAX_SEARCH_BYTES`].
    pub fn push(&mut self, h: usize, e: E, preferred: bool) -> Result<(), OutOfMemory>
    where
        E: Copy,
    {
        let main = 2 * h;
        let lists = if preferred {
            main..main + 2
        } else {
            main..main + 1
        };
        for i in lists.clone() {
            self.lists[i].try_reserve(1).map_err(|_| OutOfMemory)?;
        }
        for i in lists {
            self.lists[i].push(e);
        }
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preferred_lists_take_turns_and_are_boosted() {
        let mut o = OpenLists::<std::cmp::Reverse<u32>>::new(1);
        for (v, pref) in [(5, false), (3, true), (1, false), (4, true)] {
            o.push(0, std::cmp::Reverse(v), pref).unwrap();
        }
        // Main list first (picked least often, first on a tie), then the preferred one.
        assert_eq!(o.pop(), Some(std::cmp::Reverse(1)));
        assert_eq!(o.pop(), Some(std::cmp::Reverse(3)));
        o.boost();
        // Boosted, the preferred list is picked until it is empty.
        assert_eq!(o.pop(), Some(std::cmp::Reverse(4)));
        assert_eq!(o.pop(), Some(std::cmp::Reverse(3)));
        assert_eq!(o.pop(), Some(std::cmp::Reverse(4)));
        assert_eq!(o.pop(), Some(std::cmp::Reverse(5)));
        assert_eq!(o.pop(), None);
    }
}
