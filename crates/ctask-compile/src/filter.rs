//! Conditions as filters on states. The task's goal filters its body's goal states: a state
//! the body reaches is a goal of the task only when the condition holds in it (the goal set
//! of Alg. 1); the others are dead ends of the search. An `any … where` filters the start
//! states of each of its alternatives.

use ctask_core::{Action, ActionId, Cx, Domain, StateId};

/// The condition a state must meet.
pub type Accept<D> = Box<dyn Fn(&D, &<D as Domain>::State) -> bool>;

/// A child whose goal states ([`Filter::goal`]) or start states ([`Filter::start`]) must
/// meet a condition.
pub struct Filter<D: Domain> {
    id: ActionId,
    child: Box<dyn Action<D>>,
    accept: Accept<D>,
    /// Whether the condition filters start states rather than goal states.
    on_start: bool,
    /// States the condition turned away.
    pub rejected: u64,
}

impl<D: Domain> std::fmt::Debug for Filter<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct(if self.on_start {
            "StartFilter"
        } else {
            "GoalFilter"
        })
        .field("id", &self.id)
        .field("rejected", &self.rejected)
        .finish()
    }
}

impl<D: Domain> Filter<D> {
    /// A task's goal: a goal state of the body that fails the condition is a dead end.
    pub fn goal(id: ActionId, child: Box<dyn Action<D>>, accept: Accept<D>) -> Self {
        Filter {
            id,
            child,
            accept,
            on_start: false,
            rejected: 0,
        }
    }

    /// `any KIND where COND`: one alternative of the `any`, given only the start states where
    /// the filter holds of its entity. The filter is read in each state it is offered, so a
    /// `repeat` or an automaton that comes back to the call does not redo finished work.
    pub fn start(id: ActionId, child: Box<dyn Action<D>>, accept: Accept<D>) -> Self {
        Filter {
            on_start: true,
            ..Self::goal(id, child, accept)
        }
    }
}

impl<D: Domain> Action<D> for Filter<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        if !self.on_start || (self.accept)(cx.domain, cx.graph.state(state)) {
            self.child.push_start(state, cx);
        } else {
            self.rejected += 1;
        }
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        if self.on_start {
            return self.child.step(cx, out);
        }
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

    fn seek(&self, what: ctask_core::policy::Seek) -> Option<ActionId> {
        what.here(self.id).or_else(|| self.child.seek(what))
    }
}
