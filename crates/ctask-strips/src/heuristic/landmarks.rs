//! Landmarks: facts, or disjunctions of facts, that every plan makes true at some point,
//! found by back-chaining from the goal through the delete relaxation, with the
//! greedy-necessary orderings between them (the method of Hoffmann, Porteous and Sebastia,
//! with the disjunctive landmarks of Richter, Helmert and Westphal).
//!
//! A landmark not true in the initial state is first achieved by one of its possible first
//! achievers: the operators that add it and are applicable in the relaxation once
//! everything reachable without the landmark is. A fact that every possible first achiever
//! needs is a landmark that must hold just before the first one does (a greedy-necessary
//! ordering); facts of one predicate among which every possible first achiever needs one
//! make a disjunctive landmark, ordered the same way.

use super::relaxed::Relaxed;
use crate::state::StateBits;
use crate::task::{FactId, Goal};
use rustc_hash::FxHashMap;
use std::collections::VecDeque;

/// The largest disjunctive landmark kept: a longer disjunction says little about a plan.
const MAX_DISJUNCTION: usize = 4;

/// The relaxed operator visits the generation may spend. Past them it stops looking for
/// more landmarks; the ones found by then are landmarks all the same.
const MAX_WORK: u64 = 50_000_000;

/// Landmarks and their greedy-necessary orderings, by dense landmark index.
#[derive(Clone, Debug, Default)]
pub struct LandmarkGraph {
    /// The facts of each landmark, sorted: one for a simple landmark, several for a
    /// disjunctive one, which any of them satisfies.
    pub facts: Vec<Vec<FactId>>,
    /// For each landmark, the landmarks ordered before it.
    pub parents: Vec<Vec<u32>>,
    /// For each landmark, the landmarks ordered after it.
    pub children: Vec<Vec<u32>>,
    /// Whether the landmark is a goal fact, which must still hold at the end.
    pub goal: Vec<bool>,
    /// The cost of the cheapest operator that achieves the landmark, as the relaxation
    /// counts costs.
    pub cost: Vec<u32>,
}

impl LandmarkGraph {
    pub fn len(&self) -> usize {
        self.facts.len()
    }

    pub fn is_empty(&self) -> bool {
        self.facts.is_empty()
    }

    /// True when landmark `l` holds in `state`.
    #[inline]
    pub fn holds(&self, l: usize, state: &[u64]) -> bool {
        self.facts[l].iter().any(|f| state.has(*f))
    }

    fn add(&mut self, facts: Vec<FactId>, goal: bool) -> u32 {
        self.facts.push(facts);
        self.parents.push(Vec::new());
        self.children.push(Vec::new());
        self.goal.push(goal);
        self.cost.push(0);
        (self.facts.len() - 1) as u32
    }

    fn order(&mut self, before: u32, after: u32) {
        if before != after && !self.parents[after as usize].contains(&before) {
            self.parents[after as usize].push(before);
            self.children[before as usize].push(after);
        }
    }
}

/// Finds the landmarks of planning from `init` to `goal` in the relaxation `relaxed`, whose
/// facts have the predicates `fact_pred` (facts of one predicate make disjunctive
/// landmarks). With several goal alternatives only the facts all of them share are goals.
pub fn find_landmarks(
    relaxed: &Relaxed,
    fact_pred: &[u32],
    init: &[u64],
    goal: &Goal,
) -> LandmarkGraph {
    let nfacts = fact_pred.len();
    let achievers = achievers(relaxed, nfacts);
    let mut explorer = Explorer::new(relaxed, nfacts);
    let mut graph = LandmarkGraph::default();
    // Every fact belongs to at most one landmark, so that a disjunction never overlaps
    // another landmark.
    let mut of_fact: FxHashMap<u32, u32> = FxHashMap::default();
    let mut queue = VecDeque::new();
    for f in goal_facts(goal) {
        if let std::collections::hash_map::Entry::Vacant(e) = of_fact.entry(f.0) {
            let l = graph.add(vec![f], true);
            e.insert(l);
            queue.push_back(l);
        }
    }
    let mut first = Vec::new();
    while let Some(l) = queue.pop_front() {
        let facts = graph.facts[l as usize].clone();
        if facts.iter().any(|f| init.has(*f)) || explorer.work > MAX_WORK {
            continue;
        }
        explorer.reach(relaxed, init, &facts);
        first.clear();
        for f in &facts {
            for &u in achievers.of(f.0) {
                if relaxed
                    .preconditions(u)
                    .iter()
                    .all(|&p| explorer.reached[p as usize])
                    && !first.contains(&u)
                {
                    first.push(u);
                }
            }
        }
        if first.is_empty() {
            // Unreachable: no plan exists, which the relaxed heuristics report themselves.
            continue;
        }
        let mut shared: Vec<u32> = relaxed.preconditions(first[0]).to_vec();
        for &u in &first[1..] {
            let pre = relaxed.preconditions(u);
            shared.retain(|p| pre.binary_search(p).is_ok());
        }
        for &p in &shared {
            let pl = match of_fact.get(&p) {
                Some(&pl) if graph.facts[pl as usize].len() == 1 => pl,
                _ => {
                    let pl = graph.add(vec![FactId(p)], false);
                    of_fact.insert(p, pl);
                    queue.push_back(pl);
                    pl
                }
            };
            graph.order(pl, l);
        }
        for d in disjunctions(relaxed, fact_pred, &first, &shared) {
            if d.iter().any(|f| init.has(*f)) {
                continue;
            }
            let known = of_fact.get(&d[0].0).copied();
            let dl = match known {
                Some(k) if graph.facts[k as usize] == d => k,
                Some(_) => continue,
                None if d.iter().any(|f| of_fact.contains_key(&f.0)) => continue,
                None => {
                    let dl = graph.add(d.clone(), false);
                    for f in &d {
                        of_fact.insert(f.0, dl);
                    }
                    queue.push_back(dl);
                    dl
                }
            };
            graph.order(dl, l);
        }
    }
    for l in 0..graph.len() {
        graph.cost[l] = graph.facts[l]
            .iter()
            .flat_map(|f| achievers.of(f.0))
            .map(|&u| relaxed.op_cost(u))
            .min()
            .unwrap_or(0);
    }
    graph
}

/// The positive goal facts every goal alternative has.
fn goal_facts(goal: &Goal) -> Vec<FactId> {
    let Some((head, rest)) = goal.alternatives.split_first() else {
        return Vec::new();
    };
    let mut facts = head.pos.clone();
    facts.retain(|f| rest.iter().all(|a| a.pos.contains(f)));
    facts.dedup();
    facts
}

/// For each predicate of which every first achiever needs a fact (other than the shared
/// ones), the sorted set of those facts, when it is small enough to be a useful landmark.
fn disjunctions(
    relaxed: &Relaxed,
    fact_pred: &[u32],
    first: &[u32],
    shared: &[u32],
) -> Vec<Vec<FactId>> {
    let mut by_pred: FxHashMap<u32, (usize, Vec<FactId>)> = FxHashMap::default();
    for (i, &u) in first.iter().enumerate() {
        for &p in relaxed.preconditions(u) {
            if shared.contains(&p) {
                continue;
            }
            let entry = by_pred
                .entry(fact_pred[p as usize])
                .or_insert_with(|| (0, Vec::new()));
            // Count each achiever once per predicate: `entry.0` is the number of achievers
            // seen so far that need a fact of it.
            if entry.0 == i {
                entry.0 += 1;
            } else if entry.0 < i {
                // An earlier achiever lacked this predicate; it can never be shared.
                entry.0 = usize::MAX;
            }
            if entry.0 != usize::MAX && !entry.1.contains(&FactId(p)) {
                entry.1.push(FactId(p));
            }
        }
    }
    let mut out: Vec<Vec<FactId>> = by_pred
        .into_values()
        .filter(|(n, facts)| *n == first.len() && (2..=MAX_DISJUNCTION).contains(&facts.len()))
        .map(|(_, mut facts)| {
            facts.sort_unstable();
            facts
        })
        .collect();
    // Hash map order is not the order of the task; sort for a deterministic result.
    out.sort_unstable();
    out
}

/// The relaxed operators adding each fact, as ranges of one array.
struct Achievers {
    start: Vec<u32>,
    ops: Vec<u32>,
}

impl Achievers {
    fn of(&self, f: u32) -> &[u32] {
        &self.ops[self.start[f as usize] as usize..self.start[f as usize + 1] as usize]
    }
}

fn achievers(relaxed: &Relaxed, nfacts: usize) -> Achievers {
    let mut start = vec![0u32; nfacts + 1];
    for u in 0..relaxed.num_relaxed_ops() as u32 {
        for &f in relaxed.effects(u) {
            start[f as usize + 1] += 1;
        }
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut fill = start.clone();
    let mut ops = vec![0u32; start[nfacts] as usize];
    for u in 0..relaxed.num_relaxed_ops() as u32 {
        for &f in relaxed.effects(u) {
            ops[fill[f as usize] as usize] = u;
            fill[f as usize] += 1;
        }
    }
    Achievers { start, ops }
}

/// Relaxed reachability with some facts held false, and the work it has done in all.
struct Explorer {
    reached: Vec<bool>,
    remaining: Vec<u32>,
    queue: Vec<u32>,
    work: u64,
}

impl Explorer {
    fn new(relaxed: &Relaxed, nfacts: usize) -> Self {
        Explorer {
            reached: vec![false; nfacts],
            remaining: vec![0; relaxed.num_relaxed_ops()],
            queue: Vec::new(),
            work: 0,
        }
    }

    /// Marks in `reached` every fact reachable from `init` in the relaxation without ever
    /// making a fact of `blocked` true.
    fn reach(&mut self, relaxed: &Relaxed, init: &[u64], blocked: &[FactId]) {
        let is_blocked = |f: u32| blocked.iter().any(|b| b.0 == f);
        self.reached.fill(false);
        self.queue.clear();
        for (u, r) in self.remaining.iter_mut().enumerate() {
            *r = relaxed.preconditions(u as u32).len() as u32;
        }
        self.work += self.remaining.len() as u64;
        for f in 0..self.reached.len() as u32 {
            if init.has(FactId(f)) && !is_blocked(f) {
                self.reached[f as usize] = true;
                self.queue.push(f);
            }
        }
        let fire = |u: u32, reached: &mut Vec<bool>, queue: &mut Vec<u32>| {
            for &e in relaxed.effects(u) {
                if !reached[e as usize] && !is_blocked(e) {
                    reached[e as usize] = true;
                    queue.push(e);
                }
            }
        };
        for &u in relaxed.without_preconditions() {
            fire(u, &mut self.reached, &mut self.queue);
        }
        while let Some(f) = self.queue.pop() {
            let watchers = relaxed.watchers(f);
            self.work += watchers.len() as u64;
            for &u in watchers {
                self.remaining[u as usize] -= 1;
                if self.remaining[u as usize] == 0 {
                    fire(u, &mut self.reached, &mut self.queue);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::{chain_task, fork_task};

    fn preds(t: &crate::task::GroundTask) -> Vec<u32> {
        t.facts.iter().map(|a| a.pred.0).collect()
    }

    #[test]
    fn the_fork_point_is_a_landmark_before_both_goals() {
        // a →x b, b →y c, b →z d, goal {c, d}: b is needed by both goals.
        let t = fork_task();
        let g = find_landmarks(&Relaxed::new(&t), &preds(&t), &t.init, &t.goal);
        let simple: Vec<u32> = g.facts.iter().map(|f| f[0].0).collect();
        assert_eq!(simple, vec![2, 3, 1, 0]);
        assert_eq!(g.parents[0], vec![2]);
        assert_eq!(g.parents[1], vec![2]);
        assert_eq!(g.parents[2], vec![3]);
        assert_eq!(g.goal, vec![true, true, false, false]);
    }

    #[test]
    fn a_shortcut_makes_a_fact_no_landmark() {
        // a → b → c → d and a → c: c is a landmark, b is not, and neither is a, as the
        // two achievers of c share no precondition.
        let t = chain_task();
        let g = find_landmarks(&Relaxed::new(&t), &preds(&t), &t.init, &t.goal);
        let simple: Vec<u32> = g.facts.iter().map(|f| f[0].0).collect();
        assert_eq!(simple, vec![3, 2]);
        assert_eq!(g.parents, vec![vec![1], vec![]]);
        assert_eq!(g.cost, vec![1, 1]);
    }
}
