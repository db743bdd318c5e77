//! Checkpoint (thesis §3.1.4): once the child reaches a goal state, the checkpoint locks
//! that part of the plan in and stops planning its child.

use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;

pub struct Checkpoint<D: Domain> {
    id: ActionId,
    child: Box<dyn Action<D>>,
    done: bool,
}

impl<D: Domain> std::fmt::Debug for Checkpoint<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Checkpoint")
            .field("id", &self.id)
            .field("done", &self.done)
            .finish()
    }
}

impl<D: Domain> Checkpoint<D> {
    pub fn new(id: ActionId, child: Box<dyn Action<D>>) -> Self {
        Checkpoint {
            id,
            child,
            done: false,
        }
    }
}

impl<D: Domain> Action<D> for Checkpoint<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        if !self.done {
            self.child.push_start(state, cx);
        }
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        if self.done {
            return false;
        }
        let mut produced = Vec::new();
        let worked = self.child.step(cx, &mut produced);
        if let Some(first) = produced.first() {
            out.push(*first);
            self.done = true;
        }
        worked
    }

    fn has_work(&self) -> bool {
        !self.done && self.child.has_work()
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        (!self.done)
            .then(|| self.child.deepest_work(graph))
            .flatten()
    }

    fn seek(&self, what: crate::policy::Seek) -> Option<ActionId> {
        if self.done && matches!(what, crate::policy::Seek::WorkAt(_)) {
            return None;
        }
        what.here(self.id).or_else(|| self.child.seek(what))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::testing::{Bench, Line, add};
    use crate::actions::{Primitive, Sequence};

    #[test]
    fn locks_in_the_first_goal_and_stops_planning() {
        let mut b = Bench::new(9);
        let inc = b.table.register("inc");
        let mut cp: Checkpoint<Line> = Checkpoint::new(
            b.table.register("cp"),
            Box::new(Primitive::new(inc, Box::new(add(1)))),
        );
        let goals = b.run(&mut cp, 0, 100);
        assert_eq!(goals, [1]);
        assert!(!cp.has_work());
        assert_eq!(b.stats.per_action[&inc].attempts, 1);
    }

    #[test]
    fn later_stages_build_on_the_locked_state_only() {
        let mut b = Bench::new(10);
        let (a, c) = (b.table.register("a"), b.table.register("c"));
        let cp: Checkpoint<Line> = Checkpoint::new(
            b.table.register("cp"),
            Box::new(Primitive::new(a, Box::new(add(1)))),
        );
        let mut seq = Sequence::new(
            b.table.register("seq"),
            vec![Box::new(cp), Box::new(Primitive::new(c, Box::new(add(10))))],
        );
        let goals = b.run(&mut seq, 0, 50);
        assert!(!goals.is_empty() && goals.iter().all(|g| *g == 11));
        assert_eq!(b.stats.per_action[&a].attempts, 1);
    }
}
