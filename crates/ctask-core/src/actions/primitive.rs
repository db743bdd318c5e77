//! A primitive action: it solves edges directly with an [`EdgeSolver`] (a motion planner,
//! a hand movement, a virtual change of state). Each step chooses one of its start states
//! through the policy and tries to reach a new state from it. A start state leaves the
//! start set once it has been extended, or after [`Primitive::max_tries`] failed attempts
//! (one, for a deterministic solver): solving the same edge again would only give another
//! way to the same place, and alternatives come from the actions above. A primitive whose
//! every attempt samples a different successor (a transition drawn at random) keeps its
//! extended states open instead ([`Primitive::keep_open`]). Every attempt is reported to
//! the policy ([`crate::Policy::feedback`]).

use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;
use crate::policy::{Attempt, OptionKey};
use crate::stats::Stats;
use ctask_index::rng::SeededRng;

/// Plans one edge from a state: `Some((reached state, trajectory))` on success.
pub trait EdgeSolver<D: Domain> {
    fn solve(
        &mut self,
        domain: &D,
        from: &D::State,
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<(D::State, D::Traj)>;

    /// True when solving again from the same state cannot give anything new (a
    /// deterministic solver), so the state leaves the start set after one attempt.
    fn deterministic(&self) -> bool {
        false
    }
}

pub struct Primitive<D: Domain> {
    id: ActionId,
    solver: Box<dyn EdgeSolver<D>>,
    /// Open start states and their failed attempts so far.
    starts: Vec<(StateId, u32)>,
    /// Attempts a start state gets before it is given up.
    pub max_tries: u32,
    /// Whether a start state stays open after it was extended, so that it can be extended
    /// again to another successor.
    pub keep_open: bool,
}

impl<D: Domain> std::fmt::Debug for Primitive<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Primitive")
            .field("id", &self.id)
            .field("starts", &self.starts.len())
            .finish()
    }
}

impl<D: Domain> Primitive<D> {
    pub fn new(id: ActionId, solver: Box<dyn EdgeSolver<D>>) -> Self {
        Primitive {
            id,
            solver,
            starts: Vec::new(),
            max_tries: 3,
            keep_open: false,
        }
    }
}

impl<D: Domain> Action<D> for Primitive<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, _cx: &mut Cx<'_, D>) {
        self.starts.push((state, 0));
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        if self.starts.is_empty() {
            return false;
        }
        let keys: Vec<OptionKey> = self
            .starts
            .iter()
            .map(|(s, _)| OptionKey {
                action: self.id,
                item: s.index() as u64,
            })
            .collect();
        let states: Vec<StateId> = self.starts.iter().map(|(s, _)| *s).collect();
        let depths = states.iter().map(|s| Some(cx.graph.node(*s).depth));
        let pick =
            crate::policy::choose_focused(&mut *cx.policy, &keys, Some(&states), depths, cx.rng);
        let from = self.starts[pick].0;
        let state = cx.graph.state(from).clone();
        let result = self.solver.solve(cx.domain, &state, cx.rng, cx.stats);
        cx.stats.attempt(self.id, result.is_some());
        self.starts[pick].1 += 1;
        let tries = if self.solver.deterministic() {
            1
        } else {
            self.max_tries.max(1)
        };
        let extended = result.is_some();
        if (extended && !self.keep_open) || self.starts[pick].1 >= tries {
            self.starts.remove(pick);
        }
        let reached = result.map(|(to, traj)| cx.graph.add_reached(from, to, self.id, traj));
        cx.policy.feedback(keys[pick], Attempt { from, reached });
        out.extend(reached);
        true
    }

    fn has_work(&self) -> bool {
        !self.starts.is_empty()
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        self.starts.iter().map(|(s, _)| graph.node(*s).depth).max()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::testing::{Add, Bench, add};

    #[test]
    fn a_success_adds_a_reached_state_and_closes_the_start() {
        let mut b = Bench::new(1);
        let id = b.table.register("add");
        let mut a = Primitive::new(id, Box::new(add(3)));
        let goals = b.run(&mut a, 10, 3);
        // The start state is extended once; then the action has nothing left to do.
        assert_eq!(goals, [13]);
        assert!(!a.has_work());
        assert_eq!(b.stats.per_action[&id].attempts, 1);
        assert_eq!(b.graph.num_states(), 2);
    }

    #[test]
    fn failures_are_counted_and_a_start_is_given_up_after_its_tries() {
        let mut b = Bench::new(2);
        let id = b.table.register("never");
        let mut a = Primitive::new(
            id,
            Box::new(Add {
                delta: 1,
                p: 0.0,
                limit: 100,
            }),
        );
        a.max_tries = 5;
        assert!(b.run(&mut a, 0, 50).is_empty());
        assert_eq!(b.stats.per_action[&id].attempts, 5);
        assert!(!a.has_work());
        assert_eq!(b.stats.most_failing().map(|(a, _)| a), Some(id));
    }
}
