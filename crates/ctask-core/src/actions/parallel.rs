//! Parallel (thesis §3.1.2): alternatives. Every start state goes to every child; the goal
//! states of any child are the parallel's goal states.

use super::choose_child;
use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;

pub struct Parallel<D: Domain> {
    id: ActionId,
    children: Vec<Box<dyn Action<D>>>,
}

impl<D: Domain> std::fmt::Debug for Parallel<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Parallel")
            .field("id", &self.id)
            .field("children", &self.children.len())
            .finish()
    }
}

impl<D: Domain> Parallel<D> {
    pub fn new(id: ActionId, children: Vec<Box<dyn Action<D>>>) -> Self {
        Parallel { id, children }
    }
}

impl<D: Domain> Action<D> for Parallel<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        for c in &mut self.children {
            c.push_start(state, cx);
        }
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        let Some(i) = choose_child(self.id, &self.children, cx) else {
            return false;
        };
        self.children[i].step(cx, out);
        true
    }

    fn has_work(&self) -> bool {
        self.children.iter().any(|c| c.has_work())
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        super::deepest_of(&self.children, graph)
    }

    fn seek(&self, what: crate::policy::Seek) -> Option<ActionId> {
        what.here(self.id)
            .or_else(|| self.children.iter().find_map(|c| c.seek(what)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::Primitive;
    use crate::actions::testing::{Add, Bench, add};

    #[test]
    fn goals_of_any_alternative_are_goals() {
        let mut b = Bench::new(5);
        let (x, y, z) = (
            b.table.register("x"),
            b.table.register("y"),
            b.table.register("z"),
        );
        let mut par = Parallel::new(
            b.table.register("par"),
            vec![
                Box::new(Primitive::new(x, Box::new(add(-1)))),
                Box::new(Primitive::new(y, Box::new(add(1)))),
                Box::new(Primitive::new(
                    z,
                    Box::new(Add {
                        delta: 5,
                        p: 0.0,
                        limit: 100,
                    }),
                )),
            ],
        );
        let mut goals = b.run(&mut par, 0, 60);
        goals.sort();
        goals.dedup();
        // Both working alternatives contribute; the failing one never does.
        assert_eq!(goals, [-1, 1]);
    }
}
