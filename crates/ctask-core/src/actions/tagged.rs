//! A tagged action: its child, marked as working on some tags (the robot domain tags each
//! action call with the objects it is called on, `move_glass(glass6, table)` with
//! `glass6`). It plans exactly as its child does. What the tags add is a way for a policy
//! to act on a blamed failure ([`crate::policy::Directed`]): [`Action::seek`] finds the
//! tagged action for a blamed tag, and a goal state it reaches is reported to the policy
//! ([`crate::Policy::finished`]).

use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;
use crate::policy::{Seek, Tag};

pub struct Tagged<D: Domain> {
    id: ActionId,
    tags: Vec<Tag>,
    child: Box<dyn Action<D>>,
}

impl<D: Domain> std::fmt::Debug for Tagged<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tagged")
            .field("id", &self.id)
            .field("tags", &self.tags)
            .finish()
    }
}

impl<D: Domain> Tagged<D> {
    /// `id` is the tagged action's own id: the child's, when the tag marks an existing
    /// action rather than a new level of the hierarchy.
    pub fn new(id: ActionId, tags: Vec<Tag>, child: Box<dyn Action<D>>) -> Self {
        Tagged { id, tags, child }
    }
}

impl<D: Domain> Action<D> for Tagged<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        self.child.push_start(state, cx);
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        let before = out.len();
        let worked = self.child.step(cx, out);
        for s in &out[before..] {
            cx.policy.finished(self.id, *s);
        }
        worked
    }

    fn has_work(&self) -> bool {
        self.child.has_work()
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        self.child.deepest_work(graph)
    }

    fn seek(&self, what: Seek) -> Option<ActionId> {
        match what {
            Seek::Tag(t) if self.tags.contains(&t) => Some(self.id),
            _ => what.here(self.id).or_else(|| self.child.seek(what)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::testing::{Bench, add};
    use crate::actions::{Parallel, Primitive};

    /// A tag changes nothing of what the child plans, and is found through the containers
    /// above it.
    #[test]
    fn plans_as_its_child_and_is_found_by_its_tag() {
        let mut b = Bench::new(3);
        let (p, x, y) = (
            b.table.register("par"),
            b.table.register("x"),
            b.table.register("y"),
        );
        let tagged = Tagged::new(
            x,
            vec![Tag(7)],
            Box::new(Primitive::new(x, Box::new(add(2)))),
        );
        let mut par = Parallel::new(
            p,
            vec![
                Box::new(tagged) as Box<dyn Action<_>>,
                Box::new(Primitive::new(y, Box::new(add(5)))),
            ],
        );
        assert_eq!(par.seek(Seek::Tag(Tag(7))), Some(x));
        assert_eq!(par.seek(Seek::Tag(Tag(8))), None);
        assert_eq!(par.seek(Seek::Action(y)), Some(y));
        assert_eq!(par.seek(Seek::Action(p)), Some(p));
        let mut goals = b.run(&mut par, 0, 10);
        goals.sort();
        assert_eq!(goals, [2, 5]);
    }
}
