//! The action library. General-purpose actions (thesis §3.1) are generic over the domain;
//! each lives in its own file with tests of its semantics.

/// Declares an action over a list of children, `$name { id, children }`, with its `Debug`
/// and `new`.
macro_rules! over_children {
    ($name:ident) => {
        pub struct $name<D: Domain> {
            id: ActionId,
            children: Vec<Box<dyn Action<D>>>,
        }

        impl<D: Domain> std::fmt::Debug for $name<D> {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($name))
                    .field("id", &self.id)
                    .field("children", &self.children.len())
                    .finish()
            }
        }

        impl<D: Domain> $name<D> {
            pub fn new(id: ActionId, children: Vec<Box<dyn Action<D>>>) -> Self {
                $name { id, children }
            }
        }
    };
}

/// The [`Action`] methods of an action declared by `over_children!` that are answered from
/// its children alone: `id`, `has_work`, `deepest_work` and `seek`.
macro_rules! children_answers {
    () => {
        fn id(&self) -> ActionId {
            self.id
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
    };
}

pub mod automaton;
pub mod checkpoint;
pub mod parallel;
pub mod pddl;
pub mod primitive;
pub mod repetition;
pub mod sequence;
pub mod tagged;

pub use automaton::{Automaton, AutomatonState, Branch, Target, Transition};
pub use checkpoint::Checkpoint;
pub use parallel::Parallel;
pub use pddl::PddlAction;
pub use primitive::{EdgeSolver, Primitive};
pub use repetition::Repetition;
pub use sequence::Sequence;
pub use tagged::Tagged;

use crate::action::{Action, Cx, Domain};
use crate::policy::OptionKey;

/// What `counts` holds for `s` or for its nearest ancestor in the graph that has an entry;
/// 0 when none has.
pub(crate) fn nearest_count<D: Domain>(
    counts: &rustc_hash::FxHashMap<crate::graph::StateId, u32>,
    cx: &Cx<'_, D>,
    s: crate::graph::StateId,
) -> u32 {
    let mut at = s;
    loop {
        if let Some(v) = counts.get(&at) {
            return *v;
        }
        match cx.graph.node(at).reached_by {
            Some(e) => at = cx.graph.endpoints(e).0,
            None => return 0,
        }
    }
}

/// The deepest work of any of `children`.
pub(crate) fn deepest_of<D: Domain>(
    children: &[Box<dyn Action<D>>],
    graph: &crate::TrajectoryGraph<D::State, D::Traj>,
) -> Option<u32> {
    children
        .iter()
        .filter(|c| c.has_work())
        .map(|c| c.deepest_work(graph).unwrap_or(0))
        .max()
}

/// Chooses, through the policy, one of the children that has work; `None` when none has.
pub(crate) fn choose_child<D: Domain>(
    id: crate::ActionId,
    children: &[Box<dyn Action<D>>],
    cx: &mut Cx<'_, D>,
) -> Option<usize> {
    let ready: Vec<usize> = (0..children.len())
        .filter(|i| children[*i].has_work())
        .collect();
    if ready.is_empty() {
        return None;
    }
    let depths = ready
        .iter()
        .map(|i| children[*i].deepest_work(cx.graph).or(Some(0)));
    let keys: Vec<OptionKey> = ready
        .iter()
        .map(|i| OptionKey {
            action: id,
            item: *i as u64,
        })
        .collect();
    let seek = |i: usize, what| children[ready[i]].seek(what);
    Some(ready[crate::policy::choose_action(&mut *cx.policy, &keys, &seek, depths, cx.rng)])
}

#[cfg(test)]
pub(crate) mod testing {
    //! A number-line domain for testing action semantics without geometry: a state is an
    //! integer, a primitive action adds a constant and may fail with some probability.

    use super::primitive::EdgeSolver;
    use crate::action::{ActionTable, Cx, Domain};
    use crate::graph::{StateId, TrajectoryGraph};
    use crate::policy::{Normalized, Policy};
    use crate::stats::Stats;
    use ctask_index::rng::SeededRng;

    #[derive(Debug, Default)]
    pub struct Line;

    impl Domain for Line {
        type State = i64;
        type Traj = (i64, i64);
    }

    /// Adds `delta`; succeeds with probability `p`; refuses to go past `limit`.
    #[derive(Debug)]
    pub struct Add {
        pub delta: i64,
        pub p: f64,
        pub limit: i64,
    }

    impl EdgeSolver<Line> for Add {
        fn solve(
            &mut self,
            _: &Line,
            from: &i64,
            rng: &mut SeededRng,
            _: &mut Stats,
        ) -> Option<(i64, (i64, i64))> {
            let to = from + self.delta;
            (rng.uniform() < self.p && to.abs() <= self.limit).then_some((to, (*from, to)))
        }
    }

    pub fn add(delta: i64) -> Add {
        Add {
            delta,
            p: 1.0,
            limit: i64::MAX,
        }
    }

    /// A search budget of `n` iterations.
    pub fn iteration_budget(n: u64) -> crate::search::SearchBudget {
        crate::search::SearchBudget {
            max_iterations: Some(n),
            ..Default::default()
        }
    }

    /// Everything a test needs to step actions.
    pub struct Bench {
        pub domain: Line,
        pub graph: TrajectoryGraph<i64, (i64, i64)>,
        pub rng: SeededRng,
        pub policy: Box<dyn Policy>,
        pub stats: Stats,
        pub table: ActionTable,
    }

    impl Bench {
        pub fn new(seed: u64) -> Self {
            Bench {
                domain: Line,
                graph: TrajectoryGraph::new(),
                rng: SeededRng::new(seed),
                policy: Box::new(Normalized::default()),
                stats: Stats::default(),
                table: ActionTable::new(),
            }
        }

        pub fn cx(&mut self) -> Cx<'_, Line> {
            Cx {
                domain: &self.domain,
                graph: &mut self.graph,
                rng: &mut self.rng,
                policy: self.policy.as_mut(),
                stats: &mut self.stats,
            }
        }

        /// Steps `a` up to `n` times from a start state `start`; returns the goal states.
        pub fn run(&mut self, a: &mut dyn crate::Action<Line>, start: i64, n: usize) -> Vec<i64> {
            let s = self.graph.add_start(start);
            let mut out: Vec<StateId> = Vec::new();
            a.push_start(s, &mut self.cx());
            for _ in 0..n {
                if !a.has_work() {
                    break;
                }
                let mut cx = self.cx();
                a.step(&mut cx, &mut out);
            }
            out.iter().map(|s| *self.graph.state(*s)).collect()
        }
    }
}
