//! The conservative traversal (thesis §6.1.1): what a robot does that cannot back up. It
//! stays at the root until the plan is complete and then follows the plan.

use super::{ExecTree, Node, Traversal};

#[derive(Clone, Copy, Debug, Default)]
pub struct Conservative;

impl Traversal for Conservative {
    fn name(&self) -> String {
        "conservative".into()
    }

    fn target(&mut self, _: &ExecTree, at: Node) -> Node {
        at
    }
}
