//! States as packed bit sets over fluent facts.

use crate::task::FactId;

/// Bit operations on a state stored as `u64` words.
pub trait StateBits {
    fn has(&self, f: FactId) -> bool;
}

/// Mutating bit operations on a state.
pub trait StateBitsMut {
    fn set(&mut self, f: FactId);
    fn clear(&mut self, f: FactId);
}

impl StateBits for [u64] {
    #[inline]
    fn has(&self, f: FactId) -> bool {
        let i = f.idx();
        self[i >> 6] >> (i & 63) & 1 == 1
    }
}

impl StateBitsMut for [u64] {
    #[inline]
    fn set(&mut self, f: FactId) {
        let i = f.idx();
        self[i >> 6] |= 1 << (i & 63);
    }

    #[inline]
    fn clear(&mut self, f: FactId) {
        let i = f.idx();
        self[i >> 6] &= !(1 << (i & 63));
    }
}

impl StateBits for Vec<u64> {
    #[inline]
    fn has(&self, f: FactId) -> bool {
        self.as_slice().has(f)
    }
}

impl StateBitsMut for Vec<u64> {
    #[inline]
    fn set(&mut self, f: FactId) {
        self.as_mut_slice().set(f)
    }

    #[inline]
    fn clear(&mut self, f: FactId) {
        self.as_mut_slice().clear(f)
    }
}
