//! The greedy traversal (thesis §6.1.2): head for the node farthest from the root. It wins
//! when the deepest path so far is the prefix of the plan, and pays a trip back through
//! the branch point when it is not: with k other paths as deep, k/(k+1)(2n+1) + 1/(k+1)
//! expected traversals after planning instead of n + 1.

use super::{ExecTree, Node, Traversal};

#[derive(Clone, Copy, Debug, Default)]
pub struct Greedy;

impl Traversal for Greedy {
    fn name(&self) -> String {
        "greedy".into()
    }

    fn target(&mut self, tree: &ExecTree, _: Node) -> Node {
        tree.deepest()
    }
}
