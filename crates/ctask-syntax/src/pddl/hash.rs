//! The hash maps of the front end's name tables.
//!
//! Keys are short names from the user's own files. SipHash, the standard library's default,
//! resists chosen collisions, which buys nothing here (a collision only slows down the
//! author's own input) and dominated the parsing and checking of large problems; FxHash
//! is several times faster on short keys.

/// A map keyed by names.
pub type FastMap<K, V> = rustc_hash::FxHashMap<K, V>;
/// A set of names.
pub type FastSet<T> = rustc_hash::FxHashSet<T>;
