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

impl AtomTable {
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
