//! Conditions as filters on states. The task's goal filters its body's goal states: a state
//! the body reaches is a goal of the task only when the condition holds in it (the goal set
//! of Alg. 1); the others are dead ends of the search. An `any … where` filters the start
//! states of each of its alternatives.

use ctask_core::{Action, ActionId, Cx, Domain, StateId};

/// The condition a goal state must meet.
pub type Accept<D> = Box<dyn Fn(&D, &<D as Domain>::State) -> bool>;

pub struct GoalFilter<D: Domain> {
    id: ActionId,
    child: Box<dyn Action<D>>,
    accept: Accept<D>,
    /// Goal states of the body that failed the condition.
    pub rejected: u64,
}

impl<D: Domain> std::fmt::Debug for GoalFilter<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GoalFilter")
            .field("id", &self.id)
            .field("rejected", &self.rejected)
            .finish()
    }
}

impl<D: Domain> GoalFilter<D> {
    pub fn new(id: ActionId, child: Box<dyn Action<D>>, accept: Accept<D>) -> Self {
        GoalFilter {
            id,
            child,
            accept,
            rejected: 0,
        }
    }
}

impl<D: Domain> Action<D> for GoalFilter<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        self.child.push_start(state, cx);
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        let mut reached = Vec::new();
        let worked = self.child.step(cx, &mut reached);
        for s in reached {
            if (self.accept)(cx.domain, cx.graph.state(s)) {
                out.push(s);
            } else {
                self.rejected += 1;
                cx.stats.attempt(self.id, false);
            }
        }
        worked
    }

    fn has_work(&self) -> bool {
        self.child.has_work()
    }

    fn deepest_work(&self, graph: &ctask_core::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        self.child.deepest_work(graph)
    }
}

/// `any KIND where COND`: one alternative of the `any`, given only the start states where
/// the filter holds of its entity. The filter is read in each state it is offered, so a
/// `repeat` or an automaton that comes back to the call no longer redoes finished work.
pub struct StartFilter<D: Domain> {
    id: ActionId,
    child: Box<dyn Action<D>>,
    accept: Accept<D>,
    /// Start states the filter turned away.
    pub rejected: u64,
}

impl<D: Domain> std::fmt::Debug for StartFilter<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StartFilter")
            .field("id", &self.id)
            .field("rejected", &self.rejected)
            .finish()
    }
}

impl<D: Domain> StartFilter<D> {
    pub fn new(id: ActionId, child: Box<dyn Action<D>>, accept: Accept<D>) -> Self {
        StartFilter {
            id,
            child,
            accept,
            rejected: 0,
        }
    }
}

impl<D: Domain> Action<D> for StartFilter<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        if (self.accept)(cx.domain, cx.graph.state(state)) {
            self.child.push_start(state, cx);
        } else {
            self.rejected += 1;
        }
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        self.child.step(cx, out)
    }

    fn has_work(&self) -> bool {
        self.child.has_work()
    }

    fn deepest_work(&self, graph: &ctask_core::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        self.child.deepest_work(graph)
    }
}
