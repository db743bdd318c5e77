//! Anytime planning: a first plan from the configured search, then weighted A* restarted
//! with decreasing weights (5, 3, 2, then 1 for as long as it keeps finding plans, as LAMA
//! does), each search pruning every path that costs as much as the best plan so far. It
//! ends when a search exhausts its pruned space, which proves that no cheaper plan exists,
//! or when the budget runs out.

use crate::heuristic::{CostModel, FF};
use crate::planner::{PlannerConfig, plan};
use crate::search::{Budget, EagerConfig, Outcome, SearchStats, eager_search};
use crate::task::{Goal, GroundTask, OpId};

/// The weights on h of the searches after the first plan; the last one repeats.
pub const WEIGHTS: [u32; 4] = [5, 3, 2, 1];

/// The cost of a plan: the sum of its operators' costs.
pub fn plan_cost(task: &GroundTask, plan: &[OpId]) -> u64 {
    plan.iter().map(|&o| u64::from(task.op(o).cost)).sum()
}

/// How an anytime search ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Anytime {
    /// The cheapest plan found, or why there is none.
    pub outcome: Outcome,
    /// True when a search proved that no plan is cheaper than the one in `outcome`.
    pub optimal: bool,
}

/// Plans from `init` to `goal` with `first`, then keeps looking for cheaper plans until
/// the budget runs out or the last plan is proved the cheapest. `on_plan` is called with
/// every plan cheaper than all before it, and its cost. The counters add up all searches.
pub fn anytime_plan(
    task: &GroundTask,
    init: &[u64],
    goal: &Goal,
    first: PlannerConfig,
    budget: &Budget,
    on_plan: &mut dyn FnMut(&[OpId], u64),
) -> (Anytime, SearchStats) {
    let (outcome, mut stats) = plan(task, init, goal, first, budget);
    let Outcome::Solved(mut best) = outcome else {
        return (
            Anytime {
                outcome,
                optimal: false,
            },
            stats,
        );
    };
    let mut best_cost = plan_cost(task, &best);
    on_plan(&best, best_cost);
    // The guidance counts every operator as its cost plus one, so that operators of cost
    // zero do not look free; g and the bound count real costs.
    let mut h = FF::with_costs(task, CostModel::PlusOne);
    let mut optimal = best_cost == 0;
    let mut round = 0;
    while !optimal && budget.interrupted().is_none() {
        let w = WEIGHTS[round.min(WEIGHTS.len() - 1)];
        round += 1;
        let cfg = EagerConfig {
            bound: Some(u32::try_from(best_cost).unwrap_or(u32::MAX)),
            ..EagerConfig::wastar(w)
        };
        let (outcome, s) = eager_search(task, init, goal, &mut h, cfg, budget);
        add(&mut stats, &s);
        match outcome {
            Outcome::Solved(ops) => {
                let cost = plan_cost(task, &ops);
                // Pruning by the bound makes every plan found cheaper than the last.
                if cost < best_cost {
                    best_cost = cost;
                    best = ops;
                    on_plan(&best, best_cost);
                }
            }
            Outcome::Unsolvable => optimal = true,
            Outcome::Exhausted(_) => break,
        }
    }
    (
        Anytime {
            outcome: Outcome::Solved(best),
            optimal,
        },
        stats,
    )
}

fn add(total: &mut SearchStats, s: &SearchStats) {
    total.expanded += s.expanded;
    total.evaluated += s.evaluated;
    total.generated += s.generated;
    total.reopened += s.reopened;
    total.dead_ends += s.dead_ends;
    total.registered = total.registered.max(s.registered);
    total.time += s.time;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::relaxed::tests::chain_task;
    use crate::planner::{HeuristicKind, SearchKind};

    #[test]
    fn improves_a_costly_first_plan_to_the_cheapest() {
        // The shortcut a → c costs 10: greedy search counting steps takes it (cost 11),
        // the later searches find a → b → c → d (cost 3) and prove it the cheapest.
        let mut t = chain_task();
        t.ops[3].cost = 10;
        let first = PlannerConfig {
            search: SearchKind::LazyGbfs,
            heuristic: HeuristicKind::Ff,
            costs: None,
        };
        let mut costs = Vec::new();
        let (done, _) = anytime_plan(
            &t,
            &t.init,
            &t.goal,
            first,
            &Budget::unlimited(),
            &mut |_, c| costs.push(c),
        );
        assert_eq!(costs, vec![11, 3]);
        assert!(done.optimal);
        assert_eq!(
            done.outcome,
            Outcome::Solved(vec![OpId(0), OpId(1), OpId(2)])
        );
    }

    #[test]
    fn no_first_plan_is_the_outcome() {
        let t = chain_task();
        let goal = Goal::default();
        let (done, _) = anytime_plan(
            &t,
            &t.init,
            &goal,
            PlannerConfig::default(),
            &Budget::unlimited(),
            &mut |_, _| panic!("no plan exists"),
        );
        assert_eq!(done.outcome, Outcome::Unsolvable);
        assert!(!done.optimal);
    }
}
