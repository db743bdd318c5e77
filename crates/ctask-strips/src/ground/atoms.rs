//! Interning of ground atoms during grounding.

use crate::lifted::{GroundAtom, ObjectId, PredId};
use rustc_hash::FxHashMap;

/// Every ground atom grounding has mentioned, with whether it holds initially and whether
/// relaxed reachability has reached it. Atom ids are dense and assigned in first-mention
/// order, which is deterministic.
#[derive(Debug, Default)]
pub struct AtomTable {
    map: FxHashMap<Box<[u32]>, u32>,
    pub atoms: Vec<GroundAtom>,
    pub in_init: Vec<bool>,
    scratch: Vec<u32>,
}

/// The bytes an atom of `arity` arguments takes once mentioned and reached, as the memory
/// account of grounding counts them: the atom, its key in the table, its initial flag and
/// its entries in the reachability index (one list per argument).
pub fn atom_bytes(arity: usize) -> usize {
    let atom = std::mem::size_of::<GroundAtom>() + 4 * arity;
    let key = std::mem::size_of::<(Box<[u32]>, u32)>() * 2 + 4 * (arity + 1);
    let index = 8 + arity * (4 + 48);
    atom + key + 1 + index
}

impl AtomTable {
    /// The bytes the atoms from `from` on take, by [`atom_bytes`].
    pub fn bytes_since(&self, from: usize) -> usize {
        self.atoms[from.min(self.atoms.len())..]
            .iter()
            .map(|a| atom_bytes(a.args.len()))
            .sum()
    }

    fn key(&mut self, pred: PredId, args: &[ObjectId]) {
        self.scratch.clear();
        self.scratch.push(pred.0);
        self.scratch.extend(args.iter().map(|o| o.0));
    }

    /// The id of an atom already mentioned.
    pub fn lookup(&mut self, pred: PredId, args: &[ObjectId]) -> Option<u32> {
        self.key(pred, args);
        self.map.get(self.scratch.as_slice()).copied()
    }

    /// The id of an atom, mentioning it if new.
    pub fn intern(&mut self, pred: PredId, args: &[ObjectId]) -> u32 {
        self.key(pred, args);
        if let Some(&id) = self.map.get(self.scratch.as_slice()) {
            return id;
        }
        let id = self.atoms.len() as u32;
        self.map.insert(self.scratch.clone().into_boxed_slice(), id);
        self.atoms.push(GroundAtom {
            pred,
            args: args.to_vec(),
        });
        self.in_init.push(false);
        id
    }

    /// True when the atom holds in the initial state.
    pub fn holds_initially(&mut self, pred: PredId, args: &[ObjectId]) -> bool {
        self.lookup(pred, args)
            .is_some_and(|id| self.in_init[id as usize])
    }

    pub fn len(&self) -> usize {
        self.atoms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.atoms.is_empty()
    }
}
