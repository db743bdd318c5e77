//! Classical planning for ctask: a lifted PDDL task goes in, a grounded task and plans come
//! out. The crate takes plain data ([`lifted::LiftedTask`]) and knows nothing of source text.
//!
//! Pipeline: [`ground`] (relaxed reachability, static folding) → [`search`] with a
//! [`heuristic`] → [`validate`] (an independent check on the lifted task).

pub mod lifted;

pub use lifted::*;
