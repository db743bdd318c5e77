//! The trajectory tree as the executor sees it (thesis §6.1): the states reached from the
//! root as nodes, and as edges the trajectory that first reached each of them, with what
//! traversing it costs and whether it can be traversed back. A state the search reaches
//! a second time keeps its first trajectory, so the executor's view is always a tree.

use crate::action::Domain;
use crate::graph::{Edge, EdgeId, StateId, TrajectoryGraph};

ctask_index::index_type!(
    /// A node of an [`ExecTree`], in the order the nodes joined it; the root is `Node(0)`.
    Node
);

/// One node and the edge above it.
#[derive(Clone, Debug)]
pub struct TreeNode {
    pub state: StateId,
    /// The node above; `None` at the root.
    pub parent: Option<Node>,
    /// The trajectory from the parent; `None` at the root.
    pub edge: Option<EdgeId>,
    /// What traversing the edge from the parent costs, either way.
    pub cost: f64,
    /// Whether the edge from the parent can be traversed back.
    pub reversible: bool,
    /// Edges from the root.
    pub depth: u32,
    /// The cost of the path from the root.
    pub root_cost: f64,
    /// Whether the path from the root crosses reversible edges only: the robot can reach
    /// such a node, and come back, before the plan is complete.
    pub free: bool,
    pub children: Vec<Node>,
}

/// The tree below one start state, kept up to date with the trajectory graph.
#[derive(Clone, Debug)]
pub struct ExecTree {
    nodes: Vec<TreeNode>,
    /// The node of each graph state, by state index.
    of_state: Vec<Option<Node>>,
    /// Graph edges already looked at: edges are only added, so each is read once.
    scanned: usize,
    /// Nodes with at least one child.
    internal: usize,
    deepest: Node,
}

impl ExecTree {
    pub fn new(root: StateId) -> Self {
        let mut of_state = vec![None; root.index() + 1];
        of_state[root.index()] = Some(Node(0));
        ExecTree {
            nodes: vec![TreeNode {
                state: root,
                parent: None,
                edge: None,
                cost: 0.0,
                reversible: true,
                depth: 0,
                root_cost: 0.0,
                free: true,
                children: Vec::new(),
            }],
            of_state,
            scanned: 0,
            internal: 0,
            deepest: Node(0),
        }
    }

    /// Adds the trajectories the graph gained since the last update. A trajectory joins
    /// the tree when it is the one that first reached its target and its source is in the
    /// tree; the source was reached before the trajectory was added, so reading edges in
    /// id order never misses a node. Costs O(new edges).
    pub fn update<D: Domain>(&mut self, domain: &D, graph: &TrajectoryGraph<D::State, D::Traj>) {
        for i in self.scanned..graph.num_edges() {
            let e = EdgeId::new(i);
            let Edge::Trajectory { traj, .. } = graph.edge(e) else {
                continue;
            };
            let (from, to) = graph.endpoints(e);
            if graph.node(to).reached_by != Some(e) {
                continue;
            }
            let Some(parent) = self.node_of(from) else {
                continue;
            };
            self.push(parent, to, e, domain.cost(traj), domain.reversible(traj));
        }
        self.scanned = graph.num_edges();
    }

    fn push(&mut self, parent: Node, state: StateId, edge: EdgeId, cost: f64, reversible: bool) {
        let id = Node::from_idx(self.nodes.len());
        let p = &mut self.nodes[parent.idx()];
        if p.children.is_empty() {
            self.internal += 1;
        }
        p.children.push(id);
        let (depth, root_cost, free) = (p.depth + 1, p.root_cost + cost, p.free && reversible);
        self.nodes.push(TreeNode {
            state,
            parent: Some(parent),
            edge: Some(edge),
            cost,
            reversible,
            depth,
            root_cost,
            free,
            children: Vec::new(),
        });
        if self.of_state.len() <= state.index() {
            self.of_state.resize(state.index() + 1, None);
        }
        self.of_state[state.index()] = Some(id);
        if depth > self.nodes[self.deepest.idx()].depth {
            self.deepest = id;
        }
    }

    pub const ROOT: Node = Node(0);

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// A tree always holds its root.
    pub fn is_empty(&self) -> bool {
        false
    }

    pub fn node(&self, n: Node) -> &TreeNode {
        &self.nodes[n.idx()]
    }

    /// Every node, parents before their children.
    pub fn nodes(&self) -> impl Iterator<Item = (Node, &TreeNode)> {
        self.nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (Node::from_idx(i), n))
    }

    /// The node of a graph state, if the state is in the tree.
    pub fn node_of(&self, state: StateId) -> Option<Node> {
        self.of_state.get(state.index()).copied().flatten()
    }

    /// The node farthest from the root in edges; of equally deep nodes, the first to join.
    pub fn deepest(&self) -> Node {
        self.deepest
    }

    /// The mean number of children of the nodes that have any; 1 for a lone root, so a
    /// chain and an empty tree both count as unbranched.
    pub fn mean_branching(&self) -> f64 {
        if self.internal == 0 {
            1.0
        } else {
            (self.nodes.len() - 1) as f64 / self.internal as f64
        }
    }

    /// Whether `a` is `b` or above it.
    pub fn is_ancestor(&self, a: Node, b: Node) -> bool {
        let da = self.node(a).depth;
        let mut at = b;
        while self.node(at).depth > da {
            at = self.node(at).parent.expect("only the root has depth 0");
        }
        at == a
    }

    /// The first edge of the tree path from `from` to `to`: the node whose parent edge it
    /// is, and whether it is traversed forward (away from the root); `None` when the two
    /// are the same node.
    pub fn step_toward(&self, from: Node, to: Node) -> Option<(Node, bool)> {
        if from == to {
            return None;
        }
        if !self.is_ancestor(from, to) {
            return Some((from, false));
        }
        let mut at = to;
        loop {
            let parent = self.node(at).parent.expect("`from` is above `to`");
            if parent == from {
                return Some((at, true));
            }
            at = parent;
        }
    }

    /// The node an edge leads to when traversed forward or back.
    pub fn destination(&self, edge_node: Node, forward: bool) -> Node {
        if forward {
            edge_node
        } else {
            self.node(edge_node)
                .parent
                .expect("an edge node has a parent")
        }
    }

    /// The tree distance (cost) from `c` to every node, by node index. O(nodes).
    pub fn distances_from(&self, c: Node) -> Vec<f64> {
        let mut dist = vec![f64::NAN; self.nodes.len()];
        dist[c.idx()] = 0.0;
        let mut stack = vec![c];
        while let Some(n) = stack.pop() {
            let node = self.node(n);
            let d = dist[n.idx()];
            let up = node.parent.map(|p| (p, node.cost));
            let down = node.children.iter().map(|&ch| (ch, self.node(ch).cost));
            for (m, cost) in up.into_iter().chain(down) {
                if dist[m.idx()].is_nan() {
                    dist[m.idx()] = d + cost;
                    stack.push(m);
                }
            }
        }
        dist
    }
}
