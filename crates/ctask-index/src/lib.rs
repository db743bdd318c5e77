//! The vocabulary shared by ctask's crates. Typed indices: `index_type!(Name)` declares
//! `pub struct Name(pub u32)` with `idx()` to index the owning vector and `from_idx()` to
//! wrap a position, so ids of different tables cannot be mixed up. The seeded generator
//! lives in [`rng`], the comparison operators in [`cmp`].

pub mod cmp;
pub mod rng;

/// Declares a typed index over `u32`. Doc comments and attributes before the name are kept.
#[macro_export]
macro_rules! index_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
        pub struct $name(pub u32);

        impl $name {
            /// The index as a `usize`, for indexing the owning vector.
            #[inline]
            pub fn idx(self) -> usize {
                self.0 as usize
            }

            /// Wraps a vector position. Tables beyond `u32::MAX` entries are refused by the
            /// limits of the code that builds them, so the conversion cannot fail there.
            #[inline]
            pub fn from_idx(i: usize) -> Self {
                Self(u32::try_from(i).expect("index fits in u32: table sizes are bounded by their builders"))
            }
        }
    };
}

#[cfg(test)]
mod tests {
    index_type!(
        /// A test id.
        Thing
    );

    #[test]
    fn round_trips_positions() {
        let t = Thing::from_idx(41);
        assert_eq!(t.idx(), 41);
        assert_eq!(t, Thing(41));
        assert!(Thing(1) < Thing(2));
    }
}
