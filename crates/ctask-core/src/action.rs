//! The action interface of thesis §2.2 and Fig. 3.1.
//!
//! An action has a start set (states pushed into it) and produces goal states. Each call of
//! [`Action::step`] is one SEARCHCONFIGURATIONSPACE of Alg. 1 at this level: the action
//! generates intermediate states from the states it has, chooses which start/goal pair to
//! work on (through the [`Policy`]), and either solves that edge with a primitive planner or
//! delegates it to a sub-action by stepping the sub-action.

use crate::graph::{StateId, TrajectoryGraph};
use crate::policy::{Policy, Seek};
use crate::stats::Stats;
use ctask_index::rng::SeededRng;
use std::fmt;

/// An action instance in one search.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
pub struct ActionId(pub u32);

/// What the search runs on: the state type of its configuration space, the trajectory
/// type of its edges, and whatever services the primitive actions need.
pub trait Domain {
    type State: Clone + fmt::Debug;
    type Traj: Clone + fmt::Debug;

    /// What traversing a trajectory costs the executor (thesis §6.1); reversing it costs
    /// the same. Every trajectory costs one unless the domain says otherwise, so that cost
    /// counts edge traversals as the thesis does.
    fn cost(&self, _traj: &Self::Traj) -> f64 {
        1.0
    }

    /// Whether the robot can traverse a trajectory back. An irreversible one (an attach,
    /// a detach, a set fact) is never started before the plan below it is complete.
    fn reversible(&self, _traj: &Self::Traj) -> bool {
        true
    }
}

/// Everything an action may use while it steps.
pub struct Cx<'a, D: Domain> {
    pub domain: &'a D,
    pub graph: &'a mut TrajectoryGraph<D::State, D::Traj>,
    pub rng: &'a mut SeededRng,
    pub policy: &'a mut dyn Policy,
    pub stats: &'a mut Stats,
}

impl<D: Domain> fmt::Debug for Cx<'_, D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Cx")
            .field("states", &self.graph.num_states())
            .field("policy", &self.policy.name())
            .finish()
    }
}

/// One level of the hierarchy.
pub trait Action<D: Domain> {
    fn id(&self) -> ActionId;

    /// A reached state entered this action's start set.
    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>);

    /// One search step. Goal states reached by it are appended to `out`. Returns false when
    /// the action had nothing to do.
    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool;

    /// Whether a step could make progress (some start state can still be worked on).
    fn has_work(&self) -> bool;

    /// The depth (trajectories from the start) of the deepest state this action could
    /// still work on, for policies that focus the search on carrying configurations
    /// forward; `None` when it has no work or does not say.
    fn deepest_work(&self, _graph: &TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        None
    }

    /// The outermost action in this subtree that is what `what` seeks: one that works on a
    /// tag ([`crate::actions::Tagged`]), or a given action. Where a policy sends the search
    /// when a failure blamed a tag, and back to the action that failed once it is moved.
    /// Containers ask themselves and then their children.
    fn seek(&self, what: Seek) -> Option<ActionId> {
        what.here(self.id())
    }
}

/// Hands out action ids while a hierarchy is instantiated, and remembers each action's
/// name for reports.
#[derive(Clone, Debug, Default)]
pub struct ActionTable {
    names: Vec<String>,
}

impl ActionTable {
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers an action under a path-like name (`pick_place/grasp(glass)/attach`).
    pub fn register(&mut self, name: impl Into<String>) -> ActionId {
        self.names.push(name.into());
        ActionId(self.names.len() as u32 - 1)
    }

    pub fn name(&self, id: ActionId) -> &str {
        self.names.get(id.0 as usize).map_or("?", String::as_str)
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}
