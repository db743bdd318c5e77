//! The open lists of a best-first search with preferred operators (Fast Downward's
//! alternation): for every heuristic, every entry enters its main list, and one reached by
//! a preferred operator also its preferred list; the lists take turns, the preferred ones
//! boosted whenever a best heuristic value improves.

use super::registry::Registry;
use std::collections::{BTreeMap, BinaryHeap, VecDeque};

/// Boost given to the preferred open list whenever the best heuristic value improves.
pub const PREFERRED_BOOST: i64 = 1000;

/// The search gives up before its states and open lists outgrow this many bytes.
pub const MAX_SEARCH_BYTES: usize = 4 << 30;

/// A search structure (an open list, the state registry, the per-state records) could not
/// grow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutOfMemory;

/// One open list: entries out, best first.
pub(crate) trait OpenList: Default {
    type Item: Copy;
    /// Adds `e`, or fails, adding nothing, when the memory for it cannot be had.
    fn try_push(&mut self, e: Self::Item) -> Result<(), OutOfMemory>;
    fn pop(&mut self) -> Option<Self::Item>;
    fn is_empty(&self) -> bool;
    /// Bytes the entries take.
    fn bytes(&self) -> usize;
}

/// A max-heap: the greatest entry first.
impl<E: Ord + Copy> OpenList for BinaryHeap<E> {
    type Item = E;
    fn try_push(&mut self, e: E) -> Result<(), OutOfMemory> {
        // A heap grows by doubling, and under an address-space limit the doubling can
        // fail long before the search's own byte count reaches `MAX_SEARCH_BYTES`.
        self.try_reserve(1).map_err(|_| OutOfMemory)?;
        self.push(e);
        Ok(())
    }
    fn pop(&mut self) -> Option<E> {
        BinaryHeap::pop(self)
    }
    fn is_empty(&self) -> bool {
        BinaryHeap::is_empty(self)
    }
    fn bytes(&self) -> usize {
        self.len() * size_of::<E>()
    }
}

/// Entries `(key, value)` by key, least first, and first in, first out among equal keys:
/// what a heap ordered by (key, insertion order) gives, without storing either with every
/// entry. Lazy search keeps one entry per successor and heuristic, so this halves its
/// memory and makes pushing and popping constant time.
#[derive(Debug)]
pub(crate) struct Buckets<T> {
    map: BTreeMap<u32, VecDeque<T>>,
    len: usize,
}

impl<T> Default for Buckets<T> {
    fn default() -> Self {
        Buckets {
            map: BTreeMap::new(),
            len: 0,
        }
    }
}

impl<T: Copy> OpenList for Buckets<T> {
    type Item = (u32, T);
    fn try_push(&mut self, (key, v): (u32, T)) -> Result<(), OutOfMemory> {
        let b = self.map.entry(key).or_default();
        b.try_reserve(1).map_err(|_| OutOfMemory)?;
        b.push_back(v);
        self.len += 1;
        Ok(())
    }
    fn pop(&mut self) -> Option<(u32, T)> {
        let mut first = self.map.first_entry()?;
        let key = *first.key();
        let v = first.get_mut().pop_front();
        if first.get().is_empty() {
            first.remove();
        }
        self.len -= 1;
        v.map(|v| (key, v))
    }
    fn is_empty(&self) -> bool {
        self.len == 0
    }
    fn bytes(&self) -> usize {
        self.len * size_of::<T>()
    }
}

/// For each heuristic a main and a preferred open list (at `2 i` and `2 i + 1`).
pub(crate) struct OpenLists<L> {
    lists: Vec<L>,
    /// How often each list was picked, less the boosts of the preferred ones.
    priority: Vec<i64>,
}

impl<L: OpenList> OpenLists<L> {
    /// The lists of a search with `heuristics` heuristics (at least one).
    pub fn new(heuristics: usize) -> Self {
        let n = 2 * heuristics.max(1);
        OpenLists {
            lists: (0..n).map(|_| L::default()).collect(),
            priority: vec![0; n],
        }
    }

    /// Adds `e` to the main list of heuristic `h` and, when it was reached by a preferred
    /// operator, to its preferred one. Fails when a list cannot grow.
    pub fn push(&mut self, h: usize, e: L::Item, preferred: bool) -> Result<(), OutOfMemory> {
        if preferred {
            self.lists[2 * h + 1].try_push(e)?;
        }
        self.lists[2 * h].try_push(e)
    }

    /// The best entry of the non-empty list picked least often (the first such list on a
    /// tie), or `None` when all are empty.
    pub fn pop(&mut self) -> Option<L::Item> {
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

    /// Whether the registry, these lists and `others` bytes of per-state records together
    /// pass [`MAX_SEARCH_BYTES`].
    pub fn out_of_memory(&self, reg: &Registry, others: usize) -> bool {
        let open = self.lists.iter().map(L::bytes).sum::<usize>();
        reg.bytes() + open + others > MAX_SEARCH_BYTES
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_give_the_least_key_first_and_ties_in_insertion_order() {
        let mut b = Buckets::<u32>::default();
        for e in [(5, 1), (2, 2), (5, 3), (2, 4), (9, 5)] {
            b.try_push(e).unwrap();
        }
        assert_eq!(b.bytes(), 5 * 4);
        let mut out = Vec::new();
        while let Some(e) = b.pop() {
            out.push(e);
            if e == (2, 2) {
                // Pushed after the others of its key, so popped after them.
                b.try_push((2, 6)).unwrap();
            }
        }
        assert_eq!(out, [(2, 2), (2, 4), (2, 6), (5, 1), (5, 3), (9, 5)]);
        assert!(b.is_empty());
    }

    #[test]
    fn preferred_lists_take_turns_and_are_boosted() {
        let mut o = OpenLists::<BinaryHeap<std::cmp::Reverse<u32>>>::new(1);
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
