//! The trajectory graph: every configuration-space state the search has generated, and the
//! trajectories (solved edges) and potential trajectories (edges still to be planned)
//! between them. States are only ever added, so ids stay valid for the whole search.

use crate::ActionId;
use petgraph::graph::{DiGraph, EdgeIndex, NodeIndex};

/// A state in the [`TrajectoryGraph`].
pub type StateId = NodeIndex<u32>;
/// An edge in the [`TrajectoryGraph`].
pub type EdgeId = EdgeIndex<u32>;

/// A state and how the search reached it.
#[derive(Clone, Debug)]
pub struct StateNode<S> {
    pub state: S,
    /// The trajectory that first reached this state; `None` for start states and for
    /// generated intermediate states not reached yet.
    pub reached_by: Option<EdgeId>,
    /// Whether a trajectory from a start state reaches this state.
    pub reached: bool,
    /// Number of trajectories from the start to this state.
    pub depth: u32,
}

/// An edge: a solved trajectory, or a potential one an action may still plan.
#[derive(Clone, Debug)]
pub enum Edge<T> {
    Trajectory { action: ActionId, traj: T },
    Potential { action: ActionId },
}

/// The graph of states and trajectories of one search.
#[derive(Clone, Debug)]
pub struct TrajectoryGraph<S, T> {
    g: DiGraph<StateNode<S>, Edge<T>, u32>,
}

impl<S, T> Default for TrajectoryGraph<S, T> {
    fn default() -> Self {
        TrajectoryGraph {
            g: DiGraph::default(),
        }
    }
}

impl<S, T> TrajectoryGraph<S, T> {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a start state (reached by definition).
    pub fn add_start(&mut self, state: S) -> StateId {
        self.g.add_node(StateNode {
            state,
            reached_by: None,
            reached: true,
            depth: 0,
        })
    }

    /// Adds a generated intermediate state, not reached yet, with a potential edge from
    /// `source` (the state it was generated from).
    pub fn add_intermediate(
        &mut self,
        source: StateId,
        state: S,
        action: ActionId,
    ) -> (StateId, EdgeId) {
        let id = self.g.add_node(StateNode {
            state,
            reached_by: None,
            reached: false,
            depth: 0,
        });
        let e = self.g.add_edge(source, id, Edge::Potential { action });
        (id, e)
    }

    /// Records a trajectory from the reached state `from` to `to`; `to` becomes reached
    /// (if it was not already) with `from` as its predecessor.
    pub fn add_trajectory(
        &mut self,
        from: StateId,
        to: StateId,
        action: ActionId,
        traj: T,
    ) -> EdgeId {
        debug_assert!(self.g[from].reached, "trajectories start at reached states");
        let depth = self.g[from].depth + 1;
        let e = self.g.add_edge(from, to, Edge::Trajectory { action, traj });
        let node = &mut self.g[to];
        if !node.reached {
            node.reached = true;
            node.reached_by = Some(e);
            node.depth = depth;
        }
        e
    }

    /// Adds a new state reached from `from` by `traj` in one step.
    pub fn add_reached(&mut self, from: StateId, state: S, action: ActionId, traj: T) -> StateId {
        let id = self.g.add_node(StateNode {
            state,
            reached_by: None,
            reached: false,
            depth: 0,
        });
        self.add_trajectory(from, id, action, traj);
        id
    }

    pub fn node(&self, id: StateId) -> &StateNode<S> {
        &self.g[id]
    }

    pub fn state(&self, id: StateId) -> &S {
        &self.g[id].state
    }

    pub fn edge(&self, id: EdgeId) -> &Edge<T> {
        &self.g[id]
    }

    /// The source and target of an edge.
    pub fn endpoints(&self, id: EdgeId) -> (StateId, StateId) {
        self.g
            .edge_endpoints(id)
            .expect("edge ids come from this graph")
    }

    pub fn num_states(&self) -> usize {
        self.g.node_count()
    }

    pub fn num_edges(&self) -> usize {
        self.g.edge_count()
    }

    /// The trajectories from a start state to `goal`, first to last.
    pub fn path_to(&self, goal: StateId) -> Vec<EdgeId> {
        let mut out = Vec::new();
        let mut at = goal;
        while let Some(e) = self.g[at].reached_by {
            out.push(e);
            at = self.endpoints(e).0;
        }
        out.reverse();
        out
    }

    /// Every state with its id, in insertion order.
    pub fn states(&self) -> impl Iterator<Item = (StateId, &StateNode<S>)> {
        self.g.node_indices().map(|i| (i, &self.g[i]))
    }

    /// Every edge with its endpoints, in insertion order.
    pub fn edges(&self) -> impl Iterator<Item = (EdgeId, StateId, StateId, &Edge<T>)> {
        self.g.edge_indices().map(|e| {
            let (a, b) = self.endpoints(e);
            (e, a, b, &self.g[e])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_follow_the_first_trajectory_to_each_state() {
        let mut g: TrajectoryGraph<i32, &str> = TrajectoryGraph::new();
        let a = ActionId(0);
        let s = g.add_start(0);
        let x = g.add_reached(s, 1, a, "s→x");
        let (y, _) = g.add_intermediate(x, 2, a);
        assert!(!g.node(y).reached);
        g.add_trajectory(x, y, a, "x→y");
        // A second, later trajectory to y does not change how y was reached.
        g.add_trajectory(s, y, a, "s→y");
        let path: Vec<&str> = g
            .path_to(y)
            .iter()
            .map(|e| match g.edge(*e) {
                Edge::Trajectory { traj, .. } => *traj,
                Edge::Potential { .. } => "potential",
            })
            .collect();
        assert_eq!(path, ["s→x", "x→y"]);
        assert_eq!(g.node(y).depth, 2);
        assert_eq!(g.num_states(), 3);
    }
}
