//! The state registry: every state the search has seen, stored once in a flat arena and
//! identified by a dense [`StateId`].

use super::open::OutOfMemory;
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

    /// The id of `state`, and whether it was new. The arena and the table grow by
    /// doubling, and under an address-space limit a doubling can fail long before the
    /// search's own byte count says stop: then the state is not registered and the
    /// search ends with memory exhausted instead of aborting.
    pub fn insert(&mut self, state: &[u64]) -> Result<(StateId, bool), OutOfMemory> {
        let h = hash(state);
        let (arena, words) = (&self.arena, self.words);
        if let Some(&id) = self.table.find(h, |&id| {
            &arena[id as usize * words..(id as usize + 1) * words] == state
        }) {
            return Ok((StateId(id), false));
        }
        self.arena
            .try_reserve(self.words)
            .map_err(|_| OutOfMemory)?;
        let (arena, words) = (&self.arena, self.words);
        self.table
            .try_reserve(1, |&i| {
                hash(&arena[i as usize * words..(i as usize + 1) * words])
            })
            .map_err(|_| OutOfMemory)?;
        let id = self.len() as u32;
        self.arena.extend_from_slice(state);
        let (arena, words) = (&self.arena, self.words);
        self.table.insert_unique(h, id, |&i| {
            hash(&arena[i as usize * words..(i as usize + 1) * words])
        });
        Ok((StateId(id), true))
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
        let (a, new_a) = r.insert(&[1, 2]).unwrap();
        let (b, new_b) = r.insert(&[3, 4]).unwrap();
        let (c, new_c) = r.insert(&[1, 2]).unwrap();
        assert!(new_a && new_b && !new_c);
        assert_eq!(a, c);
        assert_ne!(a, b);
        assert_eq!(r.get(b), &[3, 4]);
        assert_eq!(r.len(), 2);
    }
}
