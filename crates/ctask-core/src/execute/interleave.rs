//! The robot run alongside the planner (thesis §6.1), in planner-iteration time: during
//! every iteration of Alg. 1 the robot moves `rate` cost units over the tree found before
//! it, asking the traversal policy where to head each time it stands at a node. An edge
//! once started is finished; the robot decides only at nodes. When the plan is complete
//! the robot follows the tree path to its goal, and what that costs is the execution cost
//! after planning, the thesis' measure of how well a traversal guessed the plan.
//!
//! The robot reads the trajectory graph and nothing else: it draws no random numbers and
//! the search never sees it, so a search takes the same iterations with it as without.

use super::{ExecTree, Node, Traversal};
use crate::action::{Action, Cx, Domain};
use crate::graph::{Edge, EdgeId, StateId, TrajectoryGraph};
use crate::search::{SearchBudget, SearchOutcome, find_path_observed};

/// Where the robot is: at a node, or part-way along the edge above `edge_node`, forward
/// (away from the root) or back, with `done` cost units of it behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Place {
    At(Node),
    On {
        edge_node: Node,
        forward: bool,
        done: f64,
    },
}

/// One traversal of one edge, in the order the robot made them.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    pub edge: EdgeId,
    pub from: StateId,
    pub to: StateId,
    /// Whether the edge is traversed as planned (away from the root) rather than back.
    pub forward: bool,
    pub cost: f64,
    /// The planner iteration during which the robot started it, counted from 1; 0 for
    /// motion after planning.
    pub iteration: u64,
    /// Whether the robot started it after the plan was complete.
    pub after_plan: bool,
}

/// A robot that executes edges. The runtime calls `begin` when the robot starts an edge
/// and `end` when the simulated clock says it is done; a real robot blocks in `end` until
/// the motion has finished, so the planner waits on it.
pub trait Executor<D: Domain> {
    fn begin(&mut self, motion: &Motion, traj: &D::Traj);
    fn end(&mut self, motion: &Motion);
}

/// No robot: the executed motion is only recorded.
#[derive(Clone, Copy, Debug, Default)]
pub struct Simulated;

impl<D: Domain> Executor<D> for Simulated {
    fn begin(&mut self, _: &Motion, _: &D::Traj) {}
    fn end(&mut self, _: &Motion) {}
}

/// The robot, its tree and its policy during one search.
pub struct Interleaving<D: Domain> {
    tree: ExecTree,
    traversal: Box<dyn Traversal>,
    executor: Box<dyn Executor<D>>,
    rate: f64,
    place: Place,
    iteration: u64,
    motion: Vec<Motion>,
    travelled: f64,
    after_plan: Option<f64>,
    /// The last decision: the node, the tree's size then, and the target. A policy's
    /// answer depends on nothing else, so a robot waiting at a node while the planner
    /// finds nothing new does not ask again.
    decided: Option<(Node, usize, Node)>,
}

impl<D: Domain> std::fmt::Debug for Interleaving<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Interleaving")
            .field("traversal", &self.traversal.name())
            .field("rate", &self.rate)
            .field("place", &self.place)
            .field("motions", &self.motion.len())
            .finish()
    }
}

impl<D: Domain> Interleaving<D> {
    /// A robot at `start` that moves `rate` cost units per planner iteration (a rate that
    /// is not a positive number keeps it still until the plan is complete).
    pub fn new(
        start: StateId,
        traversal: Box<dyn Traversal>,
        rate: f64,
        executor: Box<dyn Executor<D>>,
    ) -> Self {
        Interleaving {
            tree: ExecTree::new(start),
            traversal,
            executor,
            rate: if rate > 0.0 { rate } else { 0.0 },
            place: Place::At(ExecTree::ROOT),
            iteration: 0,
            motion: Vec::new(),
            travelled: 0.0,
            after_plan: None,
            decided: None,
        }
    }

    /// One planner iteration passed: the robot moved up to `rate` cost units during it,
    /// deciding by the tree as it stood when the iteration began (what the iteration found
    /// is known only at its end), and then the tree takes in what the iteration found.
    pub fn advance(&mut self, domain: &D, graph: &TrajectoryGraph<D::State, D::Traj>) {
        self.iteration += 1;
        self.drive(graph);
        self.tree.update(domain, graph);
    }

    fn drive(&mut self, graph: &TrajectoryGraph<D::State, D::Traj>) {
        let mut budget = self.rate;
        // Zero-cost edges take no budget; a policy that keeps turning over them still
        // makes at most this many decisions in one iteration.
        let mut decisions = 2 * self.tree.len() + 2;
        while budget > 0.0 {
            match self.place {
                Place::On { .. } => budget = self.travel(budget),
                Place::At(at) => {
                    if decisions == 0 {
                        break;
                    }
                    decisions -= 1;
                    let target = match self.decided {
                        Some((node, len, target)) if node == at && len == self.tree.len() => target,
                        _ => {
                            let target = self.traversal.target(&self.tree, at);
                            self.decided = Some((at, self.tree.len(), target));
                            target
                        }
                    };
                    let Some((edge_node, forward)) = self.tree.step_toward(at, target) else {
                        break;
                    };
                    // The plan is incomplete while the search runs: an irreversible edge
                    // waits for it.
                    if forward && !self.tree.node(edge_node).reversible {
                        break;
                    }
                    self.start(graph, edge_node, forward, false);
                }
            }
        }
    }

    /// The plan to `goal` is complete: the robot finishes the edge it is on and follows
    /// the tree path to the goal. Returns the cost of that, which is also kept as
    /// [`Interleaving::cost_after_plan`]; `None` when `goal` is not below the robot's root.
    pub fn finish(
        &mut self,
        domain: &D,
        graph: &TrajectoryGraph<D::State, D::Traj>,
        goal: StateId,
    ) -> Option<f64> {
        self.tree.update(domain, graph);
        let goal = self.tree.node_of(goal)?;
        let before = self.travelled;
        if let Place::On { .. } = self.place {
            self.travel(f64::INFINITY);
        }
        while let Place::At(at) = self.place {
            let Some((edge_node, forward)) = self.tree.step_toward(at, goal) else {
                break;
            };
            self.start(graph, edge_node, forward, true);
            self.travel(f64::INFINITY);
        }
        let cost = self.travelled - before;
        self.after_plan = Some(cost);
        Some(cost)
    }

    fn start(
        &mut self,
        graph: &TrajectoryGraph<D::State, D::Traj>,
        edge_node: Node,
        forward: bool,
        after_plan: bool,
    ) {
        let node = self.tree.node(edge_node);
        let edge = node.edge.expect("an edge node has an edge");
        let parent = node.parent.expect("an edge node has a parent");
        let (a, b) = (self.tree.node(parent).state, node.state);
        let (from, to) = if forward { (a, b) } else { (b, a) };
        let motion = Motion {
            edge,
            from,
            to,
            forward,
            cost: node.cost,
            iteration: if after_plan { 0 } else { self.iteration },
            after_plan,
        };
        let Edge::Trajectory { traj, .. } = graph.edge(edge) else {
            unreachable!("tree edges are trajectories");
        };
        self.executor.begin(&motion, traj);
        self.motion.push(motion);
        self.place = Place::On {
            edge_node,
            forward,
            done: 0.0,
        };
    }

    /// Moves along the current edge by up to `budget`; returns what is left of it.
    fn travel(&mut self, budget: f64) -> f64 {
        let Place::On {
            edge_node,
            forward,
            done,
        } = self.place
        else {
            return budget;
        };
        let left = self.tree.node(edge_node).cost - done;
        if budget < left {
            self.travelled += budget;
            self.place = Place::On {
                edge_node,
                forward,
                done: done + budget,
            };
            return 0.0;
        }
        self.travelled += left.max(0.0);
        let motion = self.motion.last().expect("an edge in progress was started");
        self.executor.end(motion);
        self.place = Place::At(self.tree.destination(edge_node, forward));
        budget - left.max(0.0)
    }

    pub fn tree(&self) -> &ExecTree {
        &self.tree
    }

    pub fn place(&self) -> Place {
        self.place
    }

    /// Every edge the robot started, reversals included, in order.
    pub fn motion(&self) -> &[Motion] {
        &self.motion
    }

    /// The cost the robot has moved in all.
    pub fn travelled(&self) -> f64 {
        self.travelled
    }

    /// What following the plan cost once it was complete; `None` before [`Self::finish`].
    pub fn cost_after_plan(&self) -> Option<f64> {
        self.after_plan
    }

    /// The cost units the robot moves per planner iteration.
    pub fn rate(&self) -> f64 {
        self.rate
    }

    pub fn traversal(&self) -> &dyn Traversal {
        self.traversal.as_ref()
    }
}

/// Alg. 1 with a robot moving alongside: [`find_path_observed`] with the robot advanced
/// after every iteration (before `observe`), and sent to the goal when the search solves.
pub fn find_path_interleaved<D: Domain>(
    root: &mut dyn Action<D>,
    start: StateId,
    cx: &mut Cx<'_, D>,
    budget: &SearchBudget,
    robot: &mut Interleaving<D>,
    observe: &mut dyn FnMut(&Cx<'_, D>),
) -> SearchOutcome {
    let out = find_path_observed(root, start, cx, budget, &mut |cx| {
        robot.advance(cx.domain, cx.graph);
        observe(cx);
    });
    if let SearchOutcome::Solved(goal) = out {
        robot.finish(cx.domain, cx.graph, goal);
    }
    out
}
