//! Alg. 1: FINDCONFIGURATIONSPACEPATH repeats SEARCHCONFIGURATIONSPACE on the root action
//! until a path joins the start set to the goal set, or a budget runs out, or no action has
//! anything left to try.

use crate::action::{Action, Cx, Domain};
use crate::graph::StateId;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// When the search must stop.
#[derive(Clone, Debug, Default)]
pub struct SearchBudget {
    pub max_iterations: Option<u64>,
    pub deadline: Option<Instant>,
    pub cancel: Option<Arc<AtomicBool>>,
}

/// Why a search without a solution stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    Iterations,
    Time,
    Cancelled,
    /// Every action ran out of states to work on: the hierarchy cannot reach the goal
    /// from what it generated.
    NoWork,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SearchOutcome {
    /// A goal state of the root action, reached from the start.
    Solved(StateId),
    Stopped(StopReason),
}

/// Runs Alg. 1 from `start` on `root`. Each iteration is one root step.
pub fn find_path<D: Domain>(
    root: &mut dyn Action<D>,
    start: StateId,
    cx: &mut Cx<'_, D>,
    budget: &SearchBudget,
) -> SearchOutcome {
    find_path_observed(root, start, cx, budget, &mut |_| {})
}

/// [`find_path`], calling `observe` after every iteration (for progress reports).
pub fn find_path_observed<D: Domain>(
    root: &mut dyn Action<D>,
    start: StateId,
    cx: &mut Cx<'_, D>,
    budget: &SearchBudget,
    observe: &mut dyn FnMut(&Cx<'_, D>),
) -> SearchOutcome {
    root.push_start(start, cx);
    let mut out = Vec::new();
    loop {
        if budget
            .max_iterations
            .is_some_and(|m| cx.stats.iterations >= m)
        {
            return SearchOutcome::Stopped(StopReason::Iterations);
        }
        if budget
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            return SearchOutcome::Stopped(StopReason::Cancelled);
        }
        if budget.deadline.is_some_and(|d| Instant::now() >= d) {
            return SearchOutcome::Stopped(StopReason::Time);
        }
        if !root.has_work() {
            return SearchOutcome::Stopped(StopReason::NoWork);
        }
        cx.stats.iterations += 1;
        root.step(cx, &mut out);
        observe(cx);
        if let Some(goal) = out.first() {
            return SearchOutcome::Solved(*goal);
        }
    }
}

/// The reached state deepest in the graph (most trajectories from the start), for
/// reporting the best partial plan of an unsolved search. Ties go to the earliest state.
pub fn deepest_state<S, T>(graph: &crate::graph::TrajectoryGraph<S, T>) -> Option<StateId> {
    graph
        .states()
        .filter(|(_, n)| n.reached)
        .max_by_key(|(id, n)| (n.depth, std::cmp::Reverse(*id)))
        .map(|(id, _)| id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::testing::{Add, Bench, Line, add, iteration_budget};
    use crate::actions::{Primitive, Repetition, Sequence};
    use crate::policy::Random;

    fn task(b: &mut Bench) -> Sequence<Line> {
        let (a, c) = (b.table.register("a"), b.table.register("c"));
        Sequence::new(
            b.table.register("root"),
            vec![
                Box::new(Primitive::new(
                    a,
                    Box::new(Add {
                        delta: 1,
                        p: 0.3,
                        limit: 100,
                    }),
                )),
                Box::new(Primitive::new(c, Box::new(add(2)))),
            ],
        )
    }

    #[test]
    fn solves_and_the_path_reaches_the_goal() {
        let mut b = Bench::new(11);
        let mut root = task(&mut b);
        let s = b.graph.add_start(0);
        let out = find_path(&mut root, s, &mut b.cx(), &iteration_budget(1000));
        let SearchOutcome::Solved(g) = out else {
            panic!("{out:?}")
        };
        assert_eq!(*b.graph.state(g), 3);
        assert_eq!(b.graph.path_to(g).len(), 2);
    }

    #[test]
    fn same_seed_same_search() {
        let run = |seed| {
            let mut b = Bench::new(seed);
            b.policy = Box::new(Random);
            let mut root = task(&mut b);
            let s = b.graph.add_start(0);
            let out = find_path(&mut root, s, &mut b.cx(), &iteration_budget(1000));
            (out, b.stats.iterations, b.graph.num_states())
        };
        assert_eq!(run(5), run(5));
        assert_ne!(run(5).1, 0);
    }

    #[test]
    fn budgets_hold_and_exhaustion_is_reported() {
        let mut b = Bench::new(12);
        let f = b.table.register("never");
        let mut root: Primitive<Line> = Primitive::new(
            f,
            Box::new(Add {
                delta: 1,
                p: 0.0,
                limit: 1,
            }),
        );
        // It keeps trying its start long enough for the iteration budget to bind.
        root.max_tries = u32::MAX;
        let s = b.graph.add_start(0);
        let out = find_path(&mut root, s, &mut b.cx(), &iteration_budget(25));
        assert_eq!(out, SearchOutcome::Stopped(StopReason::Iterations));
        assert_eq!(b.stats.iterations, 25);
        let past = SearchBudget {
            deadline: Some(Instant::now()),
            ..Default::default()
        };
        let s = b.graph.add_start(0);
        assert_eq!(
            find_path(&mut root, s, &mut b.cx(), &past),
            SearchOutcome::Stopped(StopReason::Time)
        );
    }

    #[test]
    fn a_hierarchy_with_nothing_left_to_try_stops() {
        // A bounded repetition that never meets its condition runs out of states.
        let mut b = Bench::new(13);
        let inc = b.table.register("inc");
        let mut root: Repetition<Line> = Repetition::new(
            b.table.register("rep"),
            Box::new(Primitive::new(inc, Box::new(DetAdd))),
            Box::new(|_, _| false),
            4,
        );
        let s = b.graph.add_start(0);
        let out = find_path(&mut root, s, &mut b.cx(), &SearchBudget::default());
        assert_eq!(out, SearchOutcome::Stopped(StopReason::NoWork));
        assert_eq!(deepest_state(&b.graph).map(|d| *b.graph.state(d)), Some(4));
    }

    /// +1, deterministic: each state is tried once.
    #[derive(Debug)]
    struct DetAdd;

    impl crate::actions::EdgeSolver<Line> for DetAdd {
        fn solve(
            &mut self,
            _: &Line,
            from: &i64,
            _: &mut ctask_index::rng::SeededRng,
            _: &mut crate::Stats,
        ) -> Option<(i64, (i64, i64))> {
            Some((from + 1, (*from, from + 1)))
        }

        fn deterministic(&self) -> bool {
            true
        }
    }
}
