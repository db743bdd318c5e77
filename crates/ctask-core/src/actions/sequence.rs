//! Sequence (thesis §3.1.1): children in order; the goal states of child i are start states
//! of child i + 1, and the goal states of the last child are the sequence's goal states.
//! Each step chooses, through the policy, one child that has work.

use super::choose_child;
use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;

over_children!(Sequence);

impl<D: Domain> Action<D> for Sequence<D> {
    children_answers!();

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        // An empty sequence reaches its goal at once; the parent sees it on the next step.
        if let Some(first) = self.children.first_mut() {
            first.push_start(state, cx);
        }
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        let Some(i) = choose_child(self.id, &self.children, cx) else {
            return false;
        };
        let mut produced = Vec::new();
        self.children[i].step(cx, &mut produced);
        if i + 1 == self.children.len() {
            out.extend(produced);
        } else {
            for s in produced {
                self.children[i + 1].push_start(s, cx);
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::Primitive;
    use crate::actions::testing::{Add, Bench, add};

    #[test]
    fn goals_flow_from_child_to_child() {
        let mut b = Bench::new(3);
        let ids: Vec<ActionId> = (0..3).map(|i| b.table.register(format!("c{i}"))).collect();
        let mut seq = Sequence::new(
            b.table.register("seq"),
            vec![
                Box::new(Primitive::new(ids[0], Box::new(add(1)))),
                Box::new(Primitive::new(ids[1], Box::new(add(10)))),
                Box::new(Primitive::new(ids[2], Box::new(add(100)))),
            ],
        );
        let goals = b.run(&mut seq, 0, 30);
        assert!(!goals.is_empty());
        // Every goal went through all three children in order.
        assert!(goals.iter().all(|g| *g == 111), "{goals:?}");
        // The path of a goal has exactly three trajectories, in child order.
        let s = b
            .graph
            .states()
            .find(|(_, n)| n.state == 111)
            .map(|(i, _)| i)
            .expect("goal");
        let steps: Vec<(i64, i64)> = b
            .graph
            .path_to(s)
            .iter()
            .map(|e| match b.graph.edge(*e) {
                crate::graph::Edge::Trajectory { traj, .. } => *traj,
                crate::graph::Edge::Potential { .. } => panic!("paths are trajectories"),
            })
            .collect();
        assert_eq!(steps, [(0, 1), (1, 11), (11, 111)]);
    }

    #[test]
    fn a_child_that_always_fails_blocks_the_sequence() {
        let mut b = Bench::new(4);
        let a = b.table.register("ok");
        let f = b.table.register("fails");
        let mut seq = Sequence::new(
            b.table.register("seq"),
            vec![
                Box::new(Primitive::new(a, Box::new(add(1)))),
                Box::new(Primitive::new(
                    f,
                    Box::new(Add {
                        delta: 1,
                        p: 0.0,
                        limit: 9,
                    }),
                )),
            ],
        );
        assert!(b.run(&mut seq, 0, 100).is_empty());
        assert_eq!(b.stats.most_failing().map(|(x, _)| x), Some(f));
    }
}
