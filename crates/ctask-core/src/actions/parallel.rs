//! Parallel (thesis §3.1.2): alternatives. Every start state goes to every child; the goal
//! states of any child are the parallel's goal states.

use super::choose_child;
use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;

over_children!(Parallel);

impl<D: Domain> Action<D> for Parallel<D> {
    children_answers!();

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
