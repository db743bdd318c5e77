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
    /// Open start states and their attempts so far.
    starts: Starts,
    /// Attempts a start state gets before it is given up.
    pub max_tries: u32,
    /// Whether a start state stays open after it was extended, so that it can be extended
    /// again to another successor.
    pub keep_open: bool,
}

/// The open start states in the order they came, kept as the lists a choice is offered
/// (so a step copies nothing), with the attempts of each and the first option of each
/// state by state index (so a policy can ask about one state at once).
#[derive(Default)]
struct Starts {
    states: Vec<StateId>,
    keys: Vec<OptionKey>,
    tries: Vec<u32>,
    /// Per state index: the first option holding the state, or `NONE`.
    first: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Starts {
    fn len(&self) -> usize {
        self.states.len()
    }

    fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    fn push(&mut self, state: StateId, action: ActionId) {
        let i = state.index();
        if self.first.len() <= i {
            self.first.resize(i + 1, NONE);
        }
        if self.first[i] == NONE {
            self.first[i] = self.len() as u32;
        }
        self.states.push(state);
        self.keys.push(OptionKey {
            action,
            item: i as u64,
        });
        self.tries.push(0);
    }

    /// Removes option `pick`, keeping the others in order: the options after it move down
    /// one place, and so do their first places.
    fn remove(&mut self, pick: usize) {
        let gone = self.states.remove(pick);
        self.keys.remove(pick);
        self.tries.remove(pick);
        if self.first[gone.index()] == pick as u32 {
            self.first[gone.index()] = NONE;
        }
        for (j, s) in self.states.iter().enumerate().skip(pick) {
            let f = &mut self.first[s.index()];
            if *f == NONE || *f as usize > j {
                *f = j as u32;
            }
        }
    }

    fn option_of(&self, state: StateId) -> Option<usize> {
        match self.first.get(state.index()) {
            Some(&f) if f != NONE => Some(f as usize),
            _ => None,
        }
    }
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
            starts: Starts::default(),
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
        self.starts.push(state, self.id);
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        if self.starts.is_empty() {
            return false;
        }
        let starts = &self.starts;
        let depths = starts.states.iter().map(|s| Some(cx.graph.node(*s).depth));
        let pick = crate::policy::choose_focused(
            &mut *cx.policy,
            &starts.keys,
            Some((&starts.states, &|s| starts.option_of(s))),
            depths,
            cx.rng,
        );
        let from = self.starts.states[pick];
        let key = self.starts.keys[pick];
        let state = cx.graph.state(from).clone();
        let result = self.solver.solve(cx.domain, &state, cx.rng, cx.stats);
        let blame = cx.stats.attempt(self.id, result.is_some());
        self.starts.tries[pick] += 1;
        let tries = if self.solver.deterministic() {
            1
        } else {
            self.max_tries.max(1)
        };
        let extended = result.is_some();
        if (extended && !self.keep_open) || self.starts.tries[pick] >= tries {
            self.starts.remove(pick);
        }
        let reached = result.map(|(to, traj)| cx.graph.add_reached(from, to, self.id, traj));
        cx.policy.feedback(
            key,
            Attempt {
                from,
                reached,
                blame,
            },
        );
        out.extend(reached);
        true
    }

    fn has_work(&self) -> bool {
        !self.starts.is_empty()
    }

    fn seek(&self, what: crate::policy::Seek) -> Option<ActionId> {
        match what {
            crate::policy::Seek::WorkAt(s) => self.starts.option_of(s).map(|_| self.id),
            _ => what.here(self.id),
        }
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        self.starts
            .states
            .iter()
            .map(|s| graph.node(*s).depth)
            .max()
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
