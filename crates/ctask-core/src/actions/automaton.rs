//! The automaton action (thesis §3.3.2, Fig. 3.9): each automaton state has branches, each
//! a sub-action with its own transition rules. A configuration entering a state starts in
//! every branch of it; a goal state a branch's action produces is routed by that branch's
//! rules — the first whose guard holds sends the configuration on to another automaton
//! state or, for an accepting target, out of the action. It is a repetition over a parallel
//! of the branches' actions, with the routing in place of the repetition's single
//! condition.

use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;
use crate::policy::OptionKey;
use rustc_hash::FxHashMap;

/// A guard on a configuration (a bound predicate, or a combination of them).
pub type Guard<D> = Box<dyn Fn(&D, &<D as Domain>::State) -> bool>;

/// Where a transition goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    State(usize),
    Accept,
}

pub struct Transition<D: Domain> {
    pub guard: Option<Guard<D>>,
    pub target: Target,
}

impl<D: Domain> std::fmt::Debug for Transition<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Transition")
            .field("guarded", &self.guard.is_some())
            .field("target", &self.target)
            .finish()
    }
}

/// One branch of an automaton state: an action and the rules that route what it produces.
pub struct Branch<D: Domain> {
    pub action: Box<dyn Action<D>>,
    pub transitions: Vec<Transition<D>>,
}

impl<D: Domain> std::fmt::Debug for Branch<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Branch")
            .field("transitions", &self.transitions)
            .finish()
    }
}

pub struct AutomatonState<D: Domain> {
    pub name: String,
    /// Every branch receives each configuration that enters the state; a state without
    /// branches (an accepting state, usually) does nothing with them.
    pub branches: Vec<Branch<D>>,
}

impl<D: Domain> AutomatonState<D> {
    /// A state of one branch.
    pub fn single(
        name: impl Into<String>,
        action: Box<dyn Action<D>>,
        transitions: Vec<Transition<D>>,
    ) -> Self {
        AutomatonState {
            name: name.into(),
            branches: vec![Branch {
                action,
                transitions,
            }],
        }
    }
}

impl<D: Domain> std::fmt::Debug for AutomatonState<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AutomatonState")
            .field("name", &self.name)
            .field("branches", &self.branches)
            .finish()
    }
}

pub struct Automaton<D: Domain> {
    id: ActionId,
    states: Vec<AutomatonState<D>>,
    start: usize,
    max_visits: u32,
    /// How many automaton states each configuration has passed through.
    visits: FxHashMap<StateId, u32>,
}

impl<D: Domain> std::fmt::Debug for Automaton<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Automaton")
            .field("id", &self.id)
            .field("states", &self.states.len())
            .finish()
    }
}

impl<D: Domain> Automaton<D> {
    /// `max_visits` bounds how many automaton states one line of configurations passes
    /// through, so a cycle whose guards never let go cannot grow the graph forever.
    pub fn new(
        id: ActionId,
        states: Vec<AutomatonState<D>>,
        start: usize,
        max_visits: u32,
    ) -> Self {
        Automaton {
            id,
            states,
            start,
            max_visits,
            visits: FxHashMap::default(),
        }
    }

    fn branches(&self) -> impl Iterator<Item = &Branch<D>> {
        self.states.iter().flat_map(|s| s.branches.iter())
    }
}

impl<D: Domain> Action<D> for Automaton<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        if let Some(s) = self.states.get_mut(self.start) {
            self.visits.insert(state, 1);
            for b in &mut s.branches {
                b.action.push_start(state, cx);
            }
        }
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        // Every (state, branch) with work is an option, numbered in order.
        let mut ready: Vec<(usize, usize, u64)> = Vec::new();
        let mut number = 0u64;
        for (i, st) in self.states.iter().enumerate() {
            for (k, b) in st.branches.iter().enumerate() {
                if b.action.has_work() {
                    ready.push((i, k, number));
                }
                number += 1;
            }
        }
        if ready.is_empty() {
            return false;
        }
        let depths = ready.iter().map(|&(i, k, _)| {
            self.states[i].branches[k]
                .action
                .deepest_work(cx.graph)
                .or(Some(0))
        });
        let keys: Vec<OptionKey> = ready
            .iter()
            .map(|&(_, _, n)| OptionKey {
                action: self.id,
                item: n,
            })
            .collect();
        let seek = |o: usize, what| {
            let (i, k, _) = ready[o];
            self.states[i].branches[k].action.seek(what)
        };
        let (i, k, _) =
            ready[crate::policy::choose_action(&mut *cx.policy, &keys, &seek, depths, cx.rng)];
        let mut produced = Vec::new();
        self.states[i].branches[k].action.step(cx, &mut produced);
        for s in produced {
            let target = self.states[i].branches[k]
                .transitions
                .iter()
                .find(|t| {
                    t.guard
                        .as_ref()
                        .is_none_or(|g| g(cx.domain, cx.graph.state(s)))
                })
                .map(|t| t.target);
            match target {
                Some(Target::Accept) => out.push(s),
                Some(Target::State(j)) => {
                    let v = super::nearest_count(&self.visits, cx, s) + 1;
                    if v <= self.max_visits && j < self.states.len() {
                        self.visits.insert(s, v);
                        for b in &mut self.states[j].branches {
                            b.action.push_start(s, cx);
                        }
                    }
                }
                // No rule applies: the configuration is a dead end of the automaton.
                None => {}
            }
        }
        true
    }

    fn has_work(&self) -> bool {
        self.branches().any(|b| b.action.has_work())
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        self.branches()
            .filter(|b| b.action.has_work())
            .map(|b| b.action.deepest_work(graph).unwrap_or(0))
            .max()
    }

    fn seek(&self, what: crate::policy::Seek) -> Option<ActionId> {
        what.here(self.id)
            .or_else(|| self.branches().find_map(|b| b.action.seek(what)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::Primitive;
    use crate::actions::testing::{Bench, Line, add};

    /// A two-state automaton: `up` adds 3 and loops while below 6; at 6 or more it goes to
    /// `down`, which subtracts 1 and accepts on an even number.
    fn machine(b: &mut Bench) -> Automaton<Line> {
        let (u, d) = (b.table.register("up"), b.table.register("down"));
        let up = AutomatonState::single(
            "up",
            Box::new(Primitive::new(u, Box::new(add(3)))),
            vec![
                Transition {
                    guard: Some(Box::new(|_, s: &i64| *s < 6)),
                    target: Target::State(0),
                },
                Transition {
                    guard: None,
                    target: Target::State(1),
                },
            ],
        );
        let down = AutomatonState::single(
            "down",
            Box::new(Primitive::new(d, Box::new(add(-1)))),
            vec![
                Transition {
                    guard: Some(Box::new(|_, s: &i64| s % 2 == 0)),
                    target: Target::Accept,
                },
                Transition {
                    guard: None,
                    target: Target::State(1),
                },
            ],
        );
        Automaton::new(b.table.register("automaton"), vec![up, down], 0, 20)
    }

    #[test]
    fn configurations_follow_the_transition_rules() {
        let mut b = Bench::new(31);
        let mut a = machine(&mut b);
        // From 0: 3, 6 (up twice), then down: 5 (odd, stays), 4 (even, accepted).
        let goals = b.run(&mut a, 0, 200);
        assert!(!goals.is_empty());
        assert!(goals.iter().all(|g| *g == 4), "{goals:?}");
        // From 1: 4, 7, then 6 accepted.
        let mut b = Bench::new(32);
        let mut a = machine(&mut b);
        let goals = b.run(&mut a, 1, 200);
        assert!(
            goals.iter().all(|g| *g == 6) && !goals.is_empty(),
            "{goals:?}"
        );
    }

    #[test]
    fn cycles_are_bounded() {
        let mut b = Bench::new(33);
        let x = b.table.register("x");
        let looping = AutomatonState::single(
            "loop",
            Box::new(Primitive::new(x, Box::new(add(1)))),
            vec![Transition {
                guard: None,
                target: Target::State(0),
            }],
        );
        let mut a: Automaton<Line> = Automaton::new(b.table.register("a"), vec![looping], 0, 5);
        assert!(b.run(&mut a, 0, 2_000).is_empty());
        assert!(b.graph.states().all(|(_, n)| n.state <= 5));
    }

    #[test]
    fn a_configuration_entering_a_state_starts_in_every_branch() {
        // One state with two branches: +10 accepts only above 10, +1 accepts only at 1 or
        // below. From 0 each branch reaches its own accepted goal, and nothing else leaves.
        let mut b = Bench::new(34);
        let (p, q) = (b.table.register("plus10"), b.table.register("plus1"));
        let state = AutomatonState {
            name: "both".into(),
            branches: vec![
                Branch {
                    action: Box::new(Primitive::new(p, Box::new(add(10)))),
                    transitions: vec![Transition {
                        guard: Some(Box::new(|_, s: &i64| *s >= 10)),
                        target: Target::Accept,
                    }],
                },
                Branch {
                    action: Box::new(Primitive::new(q, Box::new(add(1)))),
                    transitions: vec![Transition {
                        guard: Some(Box::new(|_, s: &i64| *s <= 1)),
                        target: Target::Accept,
                    }],
                },
            ],
        };
        let mut a: Automaton<Line> = Automaton::new(b.table.register("a"), vec![state], 0, 5);
        let mut goals = b.run(&mut a, 0, 200);
        goals.sort();
        goals.dedup();
        assert_eq!(goals, vec![1, 10]);
    }
}
