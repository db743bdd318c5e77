//! The state registry: every state the search has seen, stored once in a flat arena and
//! identified by a dense [`StateId`].

use crate::lifted::index_type;
use hashbrown::HashTable;
use rustc_hash::FxHasher;
use std::hash::Hasher;

index_type!(
    /// A state registered in a [`Registry`].
    StateId
);

#[derive(Debug)]
pub struct Registry {
    words: usize,
    arena: Vec<u64>,
    table: HashTable<u32>,
}

fn hash(s: &[u64]) -> u64 {
    let mut h = FxHasher::default();
    for w in s {
        h.write_u64(*w);
    }
    h.finish()
}

impl Registry {
    pub fn new(words: usize) -> Self {
        Registry {
            words,
            arena: Vec::new(),
            table: HashTable::new(),
        }
    }

    pub fn len(&self) -> usize {
        self.arena.len() / self.words
    }

    pub fn is_empty(&self) -> bool {
        self.arena.is_empty()
    }

    pub fn get(&self, id: StateId) -> &[u64] {
        &self.arena[id.idx() * self.words..(id.idx() + 1) * self.words]
    }

    /// The id of `state`, and whether it was new.
    pub fn insert(&mut self, state: &[u64]) -> (StateId, bool) {
        let h = hash(state);
        let (arena, words) = (&self.arena, self.words);
        if let Some(&id) = self.table.find(h, |&id| {
            &arena[id as usize * words..(id as usize + 1) * words] == state
        }) {
            return (StateId(id), false);
        }
        let id = self.len() as u32;
        self.arena.extend_from_slice(state);
        let (arena, words) = (&self.arena, self.words);
        self.table.insert_unique(h, id, |&i| {
            hash(&arena[i as usize * words..(i as usize + 1) * words])
        });
        (StateId(id), true)
    }

    /// Bytes held, for memory accounting.
    pub fn bytes(&self) -> usize {
        self.arena.capacity() * 8 + self.table.capacity() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn states_are_registered_once() {
        let mut r = Registry::new(2);
        let (a, new_a) = r.insert(&[1, 2]);
        let (b, new_b) = r.insert(&[3, 4]);
        let (c, new_c) = r.insert(&[1, 2]);
        assert!(new_a && new_b && !new_c);
        assert_eq!(a, c);
        assert_ne!(a, b);
        assert_eq!(r.get(b), &[3, 4]);
        assert_eq!(r.len(), 2);
    }
}
