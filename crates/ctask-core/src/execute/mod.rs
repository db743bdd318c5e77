//! Interleaving planning and execution (thesis ch. 6). While Alg. 1 plans, a robot moves
//! over the trajectory tree found so far ([`ExecTree`]), every trajectory of which it can
//! traverse back at the cost of traversing it, except the irreversible ones, which it
//! never starts before the plan below them is complete. At each node a traversal policy
//! decides where to head; the policies know nothing of the planner, and the planner nothing
//! of the robot. [`Interleaving`] runs the robot alongside the search in planner-iteration
//! time and hands each edge to an [`Executor`], a real robot or none.

pub mod conservative;
pub mod dynamic;
pub mod expected;
pub mod greedy;
pub mod interleave;
pub mod tree;

pub use conservative::Conservative;
pub use dynamic::Dynamic;
pub use expected::Expected;
pub use greedy::Greedy;
pub use interleave::{Executor, Interleaving, Motion, Place, Simulated, find_path_interleaved};
pub use tree::{ExecTree, Node, TreeNode};

use std::fmt;

/// Decides, each time the robot stands at a node while the plan is incomplete, which node
/// of the tree to head for. The robot takes the first edge of the tree path there and asks
/// again at the next node; answering `at` waits. The answer depends on the tree and `at`
/// alone (the robot asks again only when one of them changed), so the same tree gives the
/// same motion.
pub trait Traversal: fmt::Debug {
    /// The name `by_name` reads, with its parameter (`expected:1.5`).
    fn name(&self) -> String;

    fn target(&mut self, tree: &ExecTree, at: Node) -> Node;
}

/// The traversal names `by_name` accepts; `B` stands for a branching factor of at least 1.
pub const NAMES: &[&str] = &["conservative", "greedy", "expected:B", "dynamic"];

/// A traversal policy by name: `conservative`, `greedy`, `expected:B` (B a number of at
/// least 1) or `dynamic`. The error says what was wrong and what is accepted.
pub fn by_name(name: &str) -> Result<Box<dyn Traversal>, String> {
    match name {
        "conservative" => return Ok(Box::new(Conservative)),
        "greedy" => return Ok(Box::new(Greedy)),
        "dynamic" => return Ok(Box::new(Dynamic)),
        _ => {}
    }
    if let Some(b) = name.strip_prefix("expected:") {
        return match b.trim().parse::<f64>() {
            Ok(b) if b.is_finite() && b >= 1.0 => Ok(Box::new(Expected::new(b))),
            _ => Err(format!(
                "`{name}`: the branching factor B of `expected:B` must be a finite number of at least 1, such as `expected:1.5`"
            )),
        };
    }
    Err(format!(
        "unknown traversal `{name}`; expected one of {}",
        NAMES.join(", ")
    ))
}

#[cfg(test)]
mod tests;
