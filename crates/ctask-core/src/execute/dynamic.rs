//! The dynamic traversal (thesis §6.2): `expected:B` with B, at each decision, the mean
//! branching factor of the tree found so far. An unbranched tree gives B = 1, the greedy
//! choice; the more the planner has had to branch, the longer the robot stays near the
//! branch points.

use super::{ExecTree, Expected, Node, Traversal};

#[derive(Clone, Copy, Debug, Default)]
pub struct Dynamic;

impl Traversal for Dynamic {
    fn name(&self) -> String {
        "dynamic".into()
    }

    fn target(&mut self, tree: &ExecTree, at: Node) -> Node {
        Expected::new(tree.mean_branching()).target(tree, at)
    }
}
