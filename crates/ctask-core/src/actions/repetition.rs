//! Repetition (thesis §3.1.3): the child's goal states that satisfy the condition are goal
//! states; the others re-enter the child's start set, so the child runs again from them.
//! A bound on the rounds keeps a condition that is never met from growing the graph forever.

use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;
use rustc_hash::FxHashMap;

/// The condition a repetition ends on.
pub type Until<D> = Box<dyn Fn(&D, &<D as Domain>::State) -> bool>;

pub struct Repetition<D: Domain> {
    id: ActionId,
    child: Box<dyn Action<D>>,
    until: Until<D>,
    max_rounds: u32,
    /// The round in which each state entered the child.
    round: FxHashMap<StateId, u32>,
}

impl<D: Domain> std::fmt::Debug for Repetition<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Repetition")
            .field("id", &self.id)
            .field("max_rounds", &self.max_rounds)
            .finish()
    }
}

impl<D: Domain> Repetition<D> {
    pub fn new(id: ActionId, child: Box<dyn Action<D>>, until: Until<D>, max_rounds: u32) -> Self {
        Repetition {
            id,
            child,
            until,
            max_rounds,
            round: FxHashMap::default(),
        }
    }
}

impl<D: Domain> Action<D> for Repetition<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        // The child always runs at least once (the output is a trajectory the child
        // produced), even from a state that already satisfies the condition.
        self.round.insert(state, 0);
        self.child.push_start(state, cx);
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        let mut produced = Vec::new();
        if !self.child.step(cx, &mut produced) {
            return false;
        }
        for s in produced {
            if (self.until)(cx.domain, cx.graph.state(s)) {
                out.push(s);
            } else {
                // One more than the round of the nearest ancestor of `s` that entered the child.
                let r = super::nearest_count(&self.round, cx, s) + 1;
                if r < self.max_rounds {
                    self.round.insert(s, r);
                    self.child.push_start(s, cx);
                }
            }
        }
        true
    }

    fn has_work(&self) -> bool {
        self.child.has_work()
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        self.child.deepest_work(graph)
    }

    fn seek(&self, what: crate::policy::Seek) -> Option<ActionId> {
        what.here(self.id).or_else(|| self.child.seek(what))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::testing::{Bench, Line, add};
    use crate::actions::{Parallel, Primitive};

    #[test]
    fn repeats_until_the_condition_holds() {
        let mut b = Bench::new(6);
        let step = b.table.register("inc");
        let mut rep: Repetition<Line> = Repetition::new(
            b.table.register("rep"),
            Box::new(Primitive::new(step, Box::new(add(2)))),
            Box::new(|_, s| *s >= 10),
            100,
        );
        let goals = b.run(&mut rep, 0, 200);
        assert!(!goals.is_empty());
        assert!(goals.iter().all(|g| *g == 10), "{goals:?}");
    }

    #[test]
    fn alternatives_inside_a_repetition_mix_freely() {
        // Reach exactly 7 from 0 with +3 and +2 steps in any order (like picking glasses
        // and sliding a plate in any interleaving).
        let mut b = Bench::new(7);
        let (x, y) = (b.table.register("+3"), b.table.register("+2"));
        let par: Parallel<Line> = Parallel::new(
            b.table.register("par"),
            vec![
                Box::new(Primitive::new(x, Box::new(add(3)))),
                Box::new(Primitive::new(y, Box::new(add(2)))),
            ],
        );
        let mut rep = Repetition::new(
            b.table.register("rep"),
            Box::new(par),
            Box::new(|_, s: &i64| *s == 7),
            10,
        );
        let goals = b.run(&mut rep, 0, 500);
        assert!(goals.contains(&7));
    }

    #[test]
    fn rounds_are_bounded() {
        let mut b = Bench::new(8);
        let step = b.table.register("inc");
        let mut rep: Repetition<Line> = Repetition::new(
            b.table.register("rep"),
            Box::new(Primitive::new(step, Box::new(add(1)))),
            Box::new(|_, _| false),
            5,
        );
        let goals = b.run(&mut rep, 0, 10_000);
        assert!(goals.is_empty());
        // No state beyond five rounds was ever generated.
        assert!(b.graph.states().all(|(_, n)| n.state <= 5));
    }
}
