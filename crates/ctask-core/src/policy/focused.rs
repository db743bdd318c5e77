//! Depth focus: a decorator that makes any policy prefer carrying configurations forward.
//! With probability `focus`, an action gives its step to the option that holds its deepest
//! state (the most trajectories from the start: the furthest along the task), the inner
//! policy choosing among equally deep ones; otherwise the inner policy chooses among all. Every option stays available, so a search that finds a
//! plan without focus still can with it; focus only orders the work.

use super::{Attempt, OptionKey, Policy, Seek};
use crate::action::ActionId;
use crate::graph::StateId;
use ctask_index::rng::SeededRng;

#[derive(Debug)]
pub struct Focused<P> {
    pub inner: P,
    focus: f64,
}

impl<P: Policy> Focused<P> {
    /// `focus` is clamped to `[0, 1]`; anything not a number means no focus.
    pub fn new(inner: P, focus: f64) -> Self {
        let focus = if focus.is_nan() {
            0.0
        } else {
            focus.clamp(0.0, 1.0)
        };
        Focused { inner, focus }
    }
}

impl<P: Policy> Policy for Focused<P> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    forward_choices!(|s| s.inner);
    forward_hearing!(|s| s.inner);

    fn focus(&self) -> f64 {
        self.focus
    }
}

impl Policy for Box<dyn Policy> {
    fn name(&self) -> &'static str {
        self.as_ref().name()
    }

    forward_choices!(|s| s.as_mut());
    forward_hearing!(|s| s.as_mut());

    fn focus(&self) -> f64 {
        self.as_ref().focus()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::testing::{Bench, add};
    use crate::actions::{Parallel, Primitive, Sequence};
    use crate::policy::Normalized;
    use crate::{Action, ActionId};

    /// Two starts at different depths in front of one primitive: with full focus, the
    /// deeper start is always extended first.
    #[test]
    fn full_focus_extends_the_deepest_start_first() {
        let mut b = Bench::new(4);
        b.policy = Box::new(Focused::new(Normalized::default(), 1.0));
        let id = b.table.register("inc");
        let mut a = Primitive::new(id, Box::new(add(1)));
        let root = b.graph.add_start(0);
        let deep = b.graph.add_reached(root, 5, ActionId(99), (0, 5));
        let shallow = b.graph.add_start(100);
        a.push_start(shallow, &mut b.cx());
        a.push_start(deep, &mut b.cx());
        let mut out = Vec::new();
        a.step(&mut b.cx(), &mut out);
        assert_eq!(
            out.iter().map(|s| *b.graph.state(*s)).collect::<Vec<_>>(),
            [6]
        );
    }

    /// A sequence of a two-way parallel and a final increment: after the first step
    /// extends one branch, full focus gives the second step to the final increment (its
    /// start is deeper than the other branch's), so the goal is reached in two steps.
    #[test]
    fn focus_carries_the_first_success_through_the_sequence() {
        let mut b = Bench::new(9);
        b.policy = Box::new(Focused::new(Normalized::default(), 1.0));
        let ids: Vec<ActionId> = (0..5).map(|i| b.table.register(format!("a{i}"))).collect();
        let mut seq = Sequence::new(
            ids[0],
            vec![
                Box::new(Parallel::new(
                    ids[1],
                    vec![
                        Box::new(Primitive::new(ids[2], Box::new(add(1)))),
                        Box::new(Primitive::new(ids[3], Box::new(add(2)))),
                    ],
                )) as Box<dyn Action<_>>,
                Box::new(Primitive::new(ids[4], Box::new(add(10)))),
            ],
        );
        let goals = b.run(&mut seq, 0, 2);
        assert_eq!(goals.len(), 1, "{goals:?}");
        assert!(goals[0] == 11 || goals[0] == 12, "{goals:?}");
    }

    /// Alternatives that hold the same (equally deep) configurations, as those of an `any`
    /// over several objects do: under full focus the policy shares the steps among them,
    /// instead of a fixed tie-break giving every step to one.
    #[test]
    fn equally_deep_alternatives_share_the_focused_steps() {
        let mut b = Bench::new(11);
        b.policy = Box::new(Focused::new(Normalized::default(), 1.0));
        let ids: Vec<ActionId> = (0..4).map(|i| b.table.register(format!("a{i}"))).collect();
        let never = || {
            Box::new(crate::actions::testing::Add {
                delta: 1,
                p: 0.0,
                limit: 100,
            })
        };
        let mut par = Parallel::new(
            ids[0],
            (1..4)
                .map(|i| {
                    let mut p = Primitive::new(ids[i], never());
                    p.max_tries = 100;
                    Box::new(p) as Box<dyn Action<_>>
                })
                .collect(),
        );
        assert!(b.run(&mut par, 0, 60).is_empty());
        for id in &ids[1..] {
            let tries = b.stats.per_action[id].attempts;
            assert!((10..=30).contains(&tries), "{id:?}: {tries} of 60 steps");
        }
    }
}
