//! The minimum-expected-traversal policy (thesis §6.1.3): head for the node s that
//! minimises C(s) = |c − s| + E[s → goal], the cost from the robot's node c to s plus the
//! expected cost from s to the goal.
//!
//! The rest of the plan will leave the tree at some node n (the root of its part T₂ still
//! to be found), so E[s → goal] = Σₙ p(n) (|s − n| + |T₂(n)|). The thesis assumes a fixed
//! number of levels, so |T₂(n)| depends on n alone and Σₙ p(n)|T₂(n)| is the same for every
//! s: the choice does not need the plan's length, only the tree distances weighed by p.
//!
//! For p the thesis writes p(T₂) ≈ (1/k)^(b^|T₂|) Πₜ (1 − (1/k)^(b^|T|)) and states its two
//! limits: b = 1 is the greedy choice, and a large b the conservative one. Read literally
//! that expression weighs every root alike at b = 1 and moves the weight onto the deepest
//! roots as b grows, the reverse of both limits. ctask keeps the model's assumptions —
//! equally long paths are equally likely prefixes of the plan, and the branching factor b
//! decides how fast that likelihood falls with length — in the form that meets the limits:
//! each state has b children in the finished tree, one of which continues the plan, so a
//! child continues it rather than one of its b − 1 siblings at odds 1 : (b − 1), and
//! p(n) ∝ (b − 1)^(−depth(n)), normalised over the tree. Then b = 1 puts all weight on the
//! deepest nodes (the greedy choice when one node is deepest; between equally deep ones
//! the robot stays where it reaches them all, which is §6.1.2's case against greedy), b = 2
//! weighs every node alike, and a large b puts the weight on the root, where the robot
//! then waits for the complete plan.
//!
//! A decision costs O(nodes): E for every node comes from its parent's by moving the
//! weight of the node's subtree one edge closer.

use super::{ExecTree, Node, Traversal};

#[derive(Clone, Copy, Debug)]
pub struct Expected {
    b: f64,
}

impl Expected {
    /// The policy for branching factor `b`; a value below 1 (or not a number) counts as 1.
    pub fn new(b: f64) -> Self {
        Expected {
            b: if b >= 1.0 { b } else { 1.0 },
        }
    }

    pub fn branching(&self) -> f64 {
        self.b
    }

    /// Each node's unnormalised weight as the node the rest of the plan leaves the tree
    /// from, by node index. The scale is chosen so that the largest weight is 1 and none
    /// overflows: relative to the root when b ≥ 2, to the deepest nodes otherwise.
    pub fn weights(&self, tree: &ExecTree) -> Vec<f64> {
        let odds = self.b - 1.0;
        let deepest = tree.node(tree.deepest()).depth;
        tree.nodes()
            .map(|(_, n)| {
                if odds >= 1.0 {
                    (1.0 / odds).powi(exponent(n.depth))
                } else {
                    odds.powi(exponent(deepest - n.depth))
                }
            })
            .collect()
    }

    /// E[s → goal] for every node s, less the part that is the same for all of them, and
    /// C(s) with the robot at `at`, by node index.
    pub fn costs(&self, tree: &ExecTree, at: Node) -> (Vec<f64>, Vec<f64>) {
        let w = self.weights(tree);
        let n = tree.len();
        // Parents come before their children, so a backward pass sums every subtree.
        let mut sub = w.clone();
        for i in (1..n).rev() {
            let p = tree
                .node(Node::from_idx(i))
                .parent
                .expect("only the root has none");
            sub[p.idx()] += sub[i];
        }
        let total = sub[0];
        let mut e = vec![0.0; n];
        e[0] = tree
            .nodes()
            .map(|(id, node)| w[id.idx()] * node.root_cost)
            .sum::<f64>()
            / total;
        for i in 1..n {
            let node = tree.node(Node::from_idx(i));
            let p = node.parent.expect("only the root has none");
            // One edge down, the subtree's weight is one edge closer and the rest farther.
            e[i] = e[p.idx()] + node.cost * (total - 2.0 * sub[i]) / total;
        }
        let d = tree.distances_from(at);
        let c = (0..n).map(|i| d[i] + e[i]).collect();
        (e, c)
    }
}

fn exponent(depth: u32) -> i32 {
    i32::try_from(depth).unwrap_or(i32::MAX)
}

impl Traversal for Expected {
    fn name(&self) -> String {
        format!("expected:{}", self.b)
    }

    /// The free node of least C; between equal costs the one nearer the expected goal
    /// (so that at b = 1 the robot heads for the deepest node itself, not for a node on
    /// the way), then the robot's own node, so that it does not move for nothing, then the
    /// first to join the tree.
    fn target(&mut self, tree: &ExecTree, at: Node) -> Node {
        let (e, c) = self.costs(tree, at);
        let mut best = at;
        for (id, node) in tree.nodes() {
            if !node.free {
                continue;
            }
            let (ci, cb) = (c[id.idx()], c[best.idx()]);
            let tol = 1e-9 * (1.0 + ci.abs().max(cb.abs()));
            if ci < cb - tol || (ci <= cb + tol && e[id.idx()] < e[best.idx()] - tol) {
                best = id;
            }
        }
        best
    }
}
