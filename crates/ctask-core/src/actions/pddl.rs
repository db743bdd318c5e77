//! The PDDL action (thesis §3.3.1, Fig. 3.8): a parallel action whose children are
//! sequences made by a symbolic planner. For each start state, the bound predicates are
//! evaluated on that state to give the symbolic initial state, the embedded STRIPS planner
//! plans from it, and the state is
//! handed to the sequence of bound actions for that plan. Start states with the same plan
//! share one sequence, so different start configurations can yield different sequences.
//!
//! Bound predicates that no PDDL action changes (static ones, such as "graspable" read off
//! the geometry) shape the grounding itself, so the domain is ground once per distinct set
//! of static atoms (with every fluent possibly true, so that any evaluated state can be
//! planned from) and the groundings are kept, all of them together within one grounding's
//! memory limit (a grounding past what is left fails, and its states have no plan). Fluent
//! atoms the grounding pruned as irrelevant to the goal are left out of the initial state.
//!
//! When a plan's sequence runs out of work without having produced anything (its first
//! step cannot be carried out from any of the start states it was given — a glass that
//! cannot be grasped from anywhere the robot can stand), each of those start states is
//! planned for again with the failed first step ruled out: the shortest plan that begins
//! with another applicable step (one step of look-ahead, then the planner), so a different
//! order of the symbolic steps is tried before the start state is given up.
//!
//! Step costs may be read off the start state too ([`PddlAction::with_costs`]): each call
//! then weighs every ground operator by what it costs from there, in the domain's units
//! (thousandths are the planner's integer unit), and the planner keeps improving the plan's
//! cost (weighted A* restarted under the best cost) until it is proved cheapest or the
//! symbolic budget runs out. A cost that is not a finite, non-negative number below
//! [`MAX_STEP_COST`] fails the start state with a reason, before any search.

use super::choose_child;
use super::sequence::Sequence;
use crate::action::{Action, ActionId, Cx, Domain};
use crate::graph::StateId;
use ctask_strips::{
    Budget, GroundAtom, GroundConfig, GroundTask, LiftedTask, MAX_GROUND_BYTES, OpId, Outcome,
    PlanStep, PlannerConfig, Reachability, anytime_plan, ground, plan, static_predicates,
};
use std::time::Instant;

/// The atoms a failure report shows of a symbolic state; the rest are counted.
const MAX_SHOWN_ATOMS: usize = 24;

/// How many of the planner's integer cost units make one unit of a step cost: costs are
/// counted in thousandths (millimetres, for a cost in metres).
pub const COST_SCALE: f64 = 1000.0;

/// The largest cost one step may have, in the domain's units: the planner sums costs in
/// 32 bits, which holds thousands of steps of this cost.
pub const MAX_STEP_COST: f64 = 1000.0;

/// The cost of every operator of a grounding in a state, in the domain's units; `None`
/// for an operator whose action has no cost of its own there (it keeps the domain's).
pub type Costs<D> = Box<dyn Fn(&D, &<D as Domain>::State, &GroundTask) -> Vec<Option<f64>>>;

/// The true atoms of a state (the bound predicates evaluated on it).
pub type Evaluate<D> = Box<dyn Fn(&D, &<D as Domain>::State) -> Vec<GroundAtom>>;

/// Builds the ctask action bound to one symbolic step.
pub type Bind<D> = Box<dyn FnMut(&PlanStep) -> Option<Box<dyn Action<D>>>>;

/// Registers the sequence action made for a new plan and returns its id; the plan's cost
/// in the domain's units comes with it when step costs are read off states.
pub type SeqId = Box<dyn FnMut(&[PlanStep], Option<f64>) -> ActionId>;

pub struct PddlAction<D: Domain> {
    id: ActionId,
    lifted: LiftedTask,
    static_preds: Vec<bool>,
    /// One grounding per set of static atoms met so far (`None`: grounding failed).
    groundings: Vec<(Vec<GroundAtom>, Option<GroundTask>)>,
    /// What the groundings kept hold, as the grounder counts it: together they stay within
    /// one grounding's memory limit.
    ground_bytes: u64,
    evaluate: Evaluate<D>,
    /// Step costs read off each start state, and per grounding the operators' costs as
    /// the domain gives them (those without a cost of their own keep them).
    costs: Option<Costs<D>>,
    domain_costs: Vec<Vec<u32>>,
    bind: Bind<D>,
    seq_id: SeqId,
    /// One sequence per distinct plan, in the order plans were first found.
    plans: Vec<Vec<PlanStep>>,
    children: Vec<Box<dyn Action<D>>>,
    /// Per child: whether it has produced a goal state yet, and the start states it was
    /// given that may be planned for again if it runs dry without producing one.
    produced: Vec<bool>,
    waiting: Vec<Vec<Start>>,
    pub planner: PlannerConfig,
    pub budget_s: f64,
    /// The search's deadline: a symbolic plan never runs past it, whatever `budget_s` is,
    /// and a state evaluated after it is not planned from (an `evaluate` may stop early
    /// there).
    pub deadline: Option<Instant>,
}

/// A start state handed to a plan's sequence, kept for planning again.
#[derive(Clone, Debug)]
struct Start {
    state: StateId,
    /// Index into `groundings`, and the symbolic initial state in that grounding.
    grounding: usize,
    init: Vec<u64>,
    /// First steps ruled out for this start state, the current plan's first step last.
    banned: Vec<OpId>,
    /// The operators' costs from this start state, when costs are read off states.
    costs: Option<Vec<u32>>,
}

impl<D: Domain> std::fmt::Debug for PddlAction<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PddlAction")
            .field("id", &self.id)
            .field("plans", &self.plans.len())
            .finish()
    }
}

impl<D: Domain> PddlAction<D> {
    /// `lifted` is the domain with the task's objects and goal; its `init` is ignored (each
    /// start state supplies its own). `seq_id` registers the sequence made for a new plan.
    pub fn new(
        id: ActionId,
        lifted: LiftedTask,
        evaluate: Evaluate<D>,
        bind: Bind<D>,
        seq_id: SeqId,
    ) -> Self {
        PddlAction {
            id,
            static_preds: static_predicates(&lifted),
            lifted,
            groundings: Vec::new(),
            ground_bytes: 0,
            evaluate,
            costs: None,
            domain_costs: Vec::new(),
            bind,
            seq_id,
            plans: Vec::new(),
            children: Vec::new(),
            produced: Vec::new(),
            waiting: Vec::new(),
            planner: PlannerConfig::default(),
            budget_s: 5.0,
            deadline: None,
        }
    }

    /// Reads step costs off each start state (see the module's documentation).
    pub fn with_costs(mut self, costs: Costs<D>) -> Self {
        self.costs = Some(costs);
        self
    }

    /// The operators' costs, in the planner's units, from a start state: the bound ones
    /// scaled, the others the domain's scaled the same way; or why a bound one is no cost.
    fn start_costs(&self, gi: usize, bound: &[Option<f64>]) -> Result<Vec<u32>, String> {
        let Some(g) = self.groundings[gi].1.as_ref() else {
            return Ok(Vec::new());
        };
        let domain = &self.domain_costs[gi];
        let mut out = Vec::with_capacity(g.ops.len());
        for (k, op) in g.ops.iter().enumerate() {
            let units = match bound.get(k).copied().flatten() {
                Some(c) if c.is_finite() && (0.0..=MAX_STEP_COST).contains(&c) => {
                    (c * COST_SCALE).round() as u32
                }
                Some(c) => {
                    let why = if c.is_nan() {
                        "is not a number".to_string()
                    } else if c.is_infinite() {
                        "is infinite".to_string()
                    } else if c < 0.0 {
                        format!("is negative ({c})")
                    } else {
                        format!("is more than {MAX_STEP_COST} ({c})")
                    };
                    let step = op.step();
                    let args: Vec<&str> = step
                        .args
                        .iter()
                        .map(|o| self.lifted.objects[o.idx()].name.as_str())
                        .collect();
                    return Err(format!(
                        "the cost of the symbolic step ({} {}) {why} in this start state",
                        self.lifted.actions[step.action.idx()].name,
                        args.join(" ")
                    ));
                }
                None => {
                    let d = domain.get(k).copied().unwrap_or(1);
                    (f64::from(d) * COST_SCALE).min(MAX_STEP_COST * COST_SCALE) as u32
                }
            };
            out.push(units);
        }
        Ok(out)
    }

    /// Seconds one symbolic plan may take now: `budget_s`, or what is left before the
    /// deadline when that is less.
    fn symbolic_budget(&self) -> f64 {
        match self.deadline {
            Some(d) => self
                .budget_s
                .min(d.saturating_duration_since(Instant::now()).as_secs_f64()),
            None => self.budget_s,
        }
    }

    /// The index of the grounding for these static atoms, made on first use.
    fn grounding(&mut self, statics: Vec<GroundAtom>) -> usize {
        match self.groundings.iter().position(|(s, _)| *s == statics) {
            Some(i) => i,
            None => {
                let mut task = self.lifted.clone();
                task.init = statics.clone();
                let g = ground(
                    &task,
                    &GroundConfig {
                        reachability: Reachability::AllFluents,
                        // A grounding cut short by the search's deadline is none: the
                        // search ends there anyway.
                        deadline: self.deadline,
                        max_bytes: MAX_GROUND_BYTES.saturating_sub(self.ground_bytes),
                        ..GroundConfig::default()
                    },
                )
                .ok()
                .map(|(g, stats)| {
                    self.ground_bytes += stats.bytes;
                    g
                });
                self.domain_costs.push(match (&g, &self.costs) {
                    (Some(g), Some(_)) => g.ops.iter().map(|o| o.cost).collect(),
                    _ => Vec::new(),
                });
                self.groundings.push((statics, g));
                self.groundings.len() - 1
            }
        }
    }
}

impl<D: Domain + 'static> PddlAction<D> {
    /// Hands `start` to the sequence of the plan `ops` (made on first use); false when a
    /// step has no binding.
    fn route(&mut self, start: Start, ops: &[OpId], cx: &mut Cx<'_, D>) -> bool {
        let Some(g) = self.groundings[start.grounding].1.as_ref() else {
            return false;
        };
        let steps: Vec<PlanStep> = ops.iter().map(|o| g.op(*o).step()).collect();
        let child = match self.plans.iter().position(|p| *p == steps) {
            Some(i) => i,
            None => {
                let mut actions = Vec::with_capacity(steps.len());
                for s in &steps {
                    match (self.bind)(s) {
                        Some(a) => actions.push(a),
                        // A step without a binding cannot be executed; the checker rules this
                        // out for checked files, so only embedding code can get here.
                        None => return false,
                    }
                }
                // What the plan costs from the start state it is first made for.
                let cost = start.costs.as_ref().map(|c| {
                    let units: u64 = ops
                        .iter()
                        .map(|o| u64::from(c.get(o.idx()).copied().unwrap_or(0)))
                        .sum();
                    units as f64 / COST_SCALE
                });
                let sid = (self.seq_id)(&steps, cost);
                self.plans.push(steps);
                self.children.push(Box::new(Sequence::new(sid, actions)));
                self.produced.push(false);
                self.waiting.push(Vec::new());
                self.children.len() - 1
            }
        };
        let state = start.state;
        let mut start = start;
        if let Some(first) = ops.first() {
            start.banned.push(*first);
        }
        if !self.produced[child] {
            self.waiting[child].push(start);
        }
        self.children[child].push_start(state, cx);
        true
    }

    /// Plans again for the start states of every sequence that ran dry without producing
    /// a goal state, ruling out the first steps already tried from each.
    fn retry_dry_plans(&mut self, cx: &mut Cx<'_, D>) {
        for i in 0..self.children.len() {
            if self.produced[i] || self.waiting[i].is_empty() || self.children[i].has_work() {
                continue;
            }
            for start in std::mem::take(&mut self.waiting[i]) {
                let t0 = Instant::now();
                let budget = self.symbolic_budget();
                let alternative = self.groundings[start.grounding].1.as_mut().and_then(|g| {
                    set_costs(g, start.costs.as_deref());
                    other_first_step(g, &start, self.planner, budget)
                });
                cx.stats.count("symbolic_plans", 1);
                cx.stats.add_time("symbolic", t0.elapsed());
                cx.stats.attempt(self.id, alternative.is_some());
                if let Some(ops) = alternative {
                    self.route(start, &ops, cx);
                }
            }
        }
    }

    /// How many groundings were made (one per distinct set of static atoms).
    pub fn groundings(&self) -> usize {
        self.groundings.len()
    }

    /// The symbolic plans found so far, one per child sequence.
    pub fn plans(&self) -> &[Vec<PlanStep>] {
        &self.plans
    }

    pub fn lifted(&self) -> &LiftedTask {
        &self.lifted
    }
}

impl<D: Domain + 'static> Action<D> for PddlAction<D> {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, cx: &mut Cx<'_, D>) {
        let t0 = Instant::now();
        let atoms = (self.evaluate)(cx.domain, cx.graph.state(state));
        // An evaluation cut short by the deadline is not a state to plan from.
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            cx.stats.add_time("symbolic", t0.elapsed());
            cx.stats.attempt(self.id, false);
            return;
        }
        let (mut statics, fluents): (Vec<GroundAtom>, Vec<GroundAtom>) = atoms
            .into_iter()
            .partition(|a| self.static_preds.get(a.pred.idx()).copied().unwrap_or(true));
        statics.sort();
        statics.dedup();
        let budget = self.symbolic_budget();
        let planner = self.planner;
        let gi = self.grounding(statics);
        // The step costs from this state, before any search: a cost that is none is the
        // reason the state fails.
        let costs = match (&self.costs, self.groundings[gi].1.as_ref()) {
            (Some(f), Some(g)) => {
                let bound = f(cx.domain, cx.graph.state(state), g);
                match self.start_costs(gi, &bound) {
                    Ok(c) => Some(c),
                    Err(why) => {
                        cx.stats.add_time("symbolic", t0.elapsed());
                        cx.stats.failure(why);
                        cx.stats.attempt(self.id, false);
                        return;
                    }
                }
            }
            _ => None,
        };
        let found = self.groundings[gi].1.as_mut().and_then(|g| {
            set_costs(g, costs.as_deref());
            let present: Vec<&GroundAtom> =
                fluents.iter().filter(|a| g.fact(a).is_some()).collect();
            let init = g.state_from_atoms(present, |_| false).ok()?;
            let ops = search(g, &init, planner, budget, costs.is_some())?;
            Some((init, ops))
        });
        cx.stats.count("symbolic_plans", 1);
        cx.stats.add_time("symbolic", t0.elapsed());
        let Some((init, ops)) = found else {
            // The symbolic state the bound predicates gave, as a user reads it: the reason
            // is the goal, unreachable from there (or not found within the budget).
            let mut shown: Vec<String> = fluents.iter().map(|a| self.lifted.fmt_atom(a)).collect();
            shown.sort();
            shown.dedup();
            let more = shown.len().saturating_sub(MAX_SHOWN_ATOMS);
            shown.truncate(MAX_SHOWN_ATOMS);
            let mut state = shown.join(" ");
            if more > 0 {
                state.push_str(&format!(" … and {more} more"));
            }
            cx.stats.failure(format!(
                "no symbolic plan reaches the goal from the state the bound predicates give: {}",
                if state.is_empty() {
                    "(no true atom)".to_string()
                } else {
                    state
                }
            ));
            cx.stats.attempt(self.id, false);
            return;
        };
        cx.stats.attempt(self.id, true);
        let start = Start {
            state,
            grounding: gi,
            init,
            banned: Vec::new(),
            costs,
        };
        self.route(start, &ops, cx);
    }

    fn step(&mut self, cx: &mut Cx<'_, D>, out: &mut Vec<StateId>) -> bool {
        self.retry_dry_plans(cx);
        let Some(i) = choose_child(self.id, &self.children, cx) else {
            return false;
        };
        let before = out.len();
        self.children[i].step(cx, out);
        if out.len() > before {
            self.produced[i] = true;
            self.waiting[i].clear();
        }
        true
    }

    fn has_work(&self) -> bool {
        // A sequence that ran dry with start states to plan for again is work too.
        self.children.iter().any(|c| c.has_work())
            || (0..self.children.len()).any(|i| !self.produced[i] && !self.waiting[i].is_empty())
    }

    fn deepest_work(&self, graph: &crate::TrajectoryGraph<D::State, D::Traj>) -> Option<u32> {
        super::deepest_of(&self.children, graph)
    }

    fn seek(&self, what: crate::policy::Seek) -> Option<ActionId> {
        what.here(self.id)
            .or_else(|| self.children.iter().find_map(|c| c.seek(what)))
    }
}

/// Gives the operators of `g` the costs of one start state (none: they keep theirs).
fn set_costs(g: &mut GroundTask, costs: Option<&[u32]>) {
    if let Some(costs) = costs {
        for (op, c) in g.ops.iter_mut().zip(costs) {
            op.cost = *c;
        }
    }
}

/// A plan from `init` to the goal of `g`: the configured planner's, or with `costed` the
/// cheapest the anytime search finds within the budget.
fn search(
    g: &GroundTask,
    init: &[u64],
    planner: PlannerConfig,
    budget_s: f64,
    costed: bool,
) -> Option<Vec<OpId>> {
    let budget = Budget::seconds(budget_s);
    let outcome = if costed {
        anytime_plan(g, init, &g.goal, planner, &budget, &mut |_, _| {})
            .0
            .outcome
    } else {
        plan(g, init, &g.goal, planner, &budget).0
    };
    match outcome {
        Outcome::Solved(ops) => Some(ops),
        _ => None,
    }
}

/// The shortest plan from `start` whose first step is none of `start.banned` (the
/// cheapest, when costs are read off states): each other applicable operator, then the
/// planner from the state it leads to. All the calls share one budget of `budget_s`
/// seconds.
fn other_first_step(
    g: &GroundTask,
    start: &Start,
    planner: PlannerConfig,
    budget_s: f64,
) -> Option<Vec<OpId>> {
    let t0 = Instant::now();
    let mut best: Option<Vec<OpId>> = None;
    for (k, op) in g.ops.iter().enumerate() {
        let id = OpId::from_idx(k);
        if start.banned.contains(&id) || !g.applicable(op, &start.init) {
            continue;
        }
        let left = budget_s - t0.elapsed().as_secs_f64();
        if left <= 0.0 {
            break;
        }
        let next = g.apply(op, &start.init);
        let costed = start.costs.is_some();
        let rest = if g.goal.holds(&next) {
            Some(Vec::new())
        } else {
            search(g, &next, planner, left, costed)
        };
        let measure = |first: OpId, rest: &[OpId]| -> u64 {
            if costed {
                u64::from(g.op(first).cost) + ctask_strips::anytime::plan_cost(g, rest)
            } else {
                rest.len() as u64 + 1
            }
        };
        if let Some(rest) = rest
            && best
                .as_ref()
                .is_none_or(|b| measure(id, &rest) < measure(b[0], &b[1..]))
        {
            let mut ops = Vec::with_capacity(rest.len() + 1);
            ops.push(id);
            ops.extend(rest);
            best = Some(ops);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::Primitive;
    use crate::actions::testing::{Add, Bench, Line, add};
    use ctask_strips::ObjectId;
    use std::cell::RefCell;
    use std::rc::Rc;

    /// A domain and problem in one PDDL text, checked clean and lowered.
    fn load(name: &str, text: &str) -> LiftedTask {
        let mut sources = ctask_syntax::SourceMap::new();
        let (task, diags) = ctask_check::pddl::load_files(&mut sources, &[(name, text.as_bytes())]);
        assert!(diags.is_empty(), "{diags:?}");
        task.expect("a task")
    }

    const DOMAIN: &str = "(define (domain line) (:requirements :strips)
        (:predicates (at ?n) (succ ?a ?b) (succ2 ?a ?b))
        (:action step :parameters (?a ?b) :precondition (and (at ?a) (succ ?a ?b))
          :effect (and (at ?b) (not (at ?a))))
        (:action jump :parameters (?a ?b) :precondition (and (at ?a) (succ2 ?a ?b))
          :effect (and (at ?b) (not (at ?a)))))
      (define (problem p) (:domain line) (:objects n0 n1 n2 n3 n4 n5)
        (:init (at n0) (succ n0 n1) (succ n1 n2) (succ n2 n3) (succ n3 n4) (succ n4 n5)
               (succ2 n0 n2) (succ2 n1 n3) (succ2 n2 n4) (succ2 n3 n5))
        (:goal (at n4)))";

    #[test]
    fn each_start_state_gets_the_sequence_its_symbolic_state_calls_for() {
        let lifted = load("line.pddl", DOMAIN);
        let at = lifted.predicate_named("at").expect("at");
        let statics: Vec<GroundAtom> = lifted
            .init
            .iter()
            .filter(|a| a.pred != at)
            .cloned()
            .collect();
        // The bound predicate `at` reads the number line; the others are static.
        let evaluate: Evaluate<Line> = Box::new(move |_, s: &i64| {
            let mut v = statics.clone();
            if (0..6).contains(s) {
                v.push(GroundAtom {
                    pred: at,
                    args: vec![ObjectId(*s as u32)],
                });
            }
            v
        });
        let mut b = Bench::new(21);
        let table = Rc::new(RefCell::new(std::mem::take(&mut b.table)));
        let (t1, t2, t3) = (table.clone(), table.clone(), table.clone());
        let step = lifted.action_named("step").expect("step");
        let bind: Bind<Line> = Box::new(move |s: &PlanStep| {
            let delta = if s.action == step { 1 } else { 2 };
            let id = t1.borrow_mut().register(format!("bound{delta}"));
            Some(Box::new(Primitive::new(id, Box::new(add(delta)))) as Box<dyn Action<Line>>)
        });
        let seq_id = Box::new(move |steps: &[PlanStep], _| {
            t2.borrow_mut()
                .register(format!("plan of {} steps", steps.len()))
        });
        let id = t3.borrow_mut().register("pddl");
        let mut act = PddlAction::new(id, lifted, evaluate, bind, seq_id);
        // Two start states: 0 and 3.
        let s0 = b.graph.add_start(0);
        let s3 = b.graph.add_start(3);
        act.push_start(s0, &mut b.cx());
        act.push_start(s3, &mut b.cx());
        // A start state the bound predicates say nothing of gets no plan (and no sequence).
        let sx = b.graph.add_start(40);
        act.push_start(sx, &mut b.cx());
        assert_eq!(act.plans().len(), 2, "{:?}", act.plans());
        let mut out = Vec::new();
        for _ in 0..50 {
            act.step(&mut b.cx(), &mut out);
        }
        let reached: std::collections::BTreeSet<i64> =
            out.iter().map(|s| *b.graph.state(*s)).collect();
        assert_eq!(reached.into_iter().collect::<Vec<_>>(), [4]);
        // From 0 the planner jumps twice or mixes steps; from 3 a single step suffices.
        let lens: Vec<usize> = act.plans().iter().map(Vec::len).collect();
        assert!(lens.contains(&1), "{lens:?}");
        assert_eq!(b.stats.counters["symbolic_plans"], 3);
        assert_eq!(b.stats.per_action[&id].attempts, 3);
        assert_eq!(b.stats.per_action[&id].successes, 2);
        // All three start states share the static atoms: one grounding served them.
        assert_eq!(act.groundings(), 1);
    }

    /// The PDDL action of the line domain (goal `at n4`), planning from the number a state
    /// holds, with every `step` costing `step_cost` and every `jump` costing `jump_cost`.
    fn line_with_costs(
        seed: u64,
        step_cost: f64,
        jump_cost: f64,
    ) -> (Bench, ActionId, PddlAction<Line>) {
        let lifted = load("line.pddl", DOMAIN);
        let at = lifted.predicate_named("at").expect("at");
        let jump = lifted.action_named("jump").expect("jump");
        let init = lifted.init.clone();
        let evaluate: Evaluate<Line> = Box::new(move |_, s: &i64| {
            let mut v: Vec<GroundAtom> = init.iter().filter(|a| a.pred != at).cloned().collect();
            v.push(GroundAtom {
                pred: at,
                args: vec![ObjectId(*s as u32)],
            });
            v
        });
        let (b, id, act) = entering(seed, lifted, evaluate);
        let costs: Costs<Line> = Box::new(move |_, _, g: &GroundTask| {
            g.ops
                .iter()
                .map(|o| {
                    Some(if o.action == jump {
                        jump_cost
                    } else {
                        step_cost
                    })
                })
                .collect()
        });
        (b, id, act.with_costs(costs))
    }

    #[test]
    fn step_costs_read_off_the_state_choose_the_cheaper_plan() {
        // Steps count one each: jumping twice is the shortest plan. With a jump costing ten
        // steps, four steps are the cheapest.
        let (mut b, _, mut act) = line_with_costs(25, 1.0, 10.0);
        let s0 = b.graph.add_start(0);
        act.push_start(s0, &mut b.cx());
        let jump = act.lifted().action_named("jump").expect("jump");
        assert_eq!(act.plans().len(), 1);
        assert_eq!(act.plans()[0].len(), 4, "{:?}", act.plans());
        assert!(act.plans()[0].iter().all(|s| s.action != jump));
        // Jumps cheap, steps dear: two jumps.
        let (mut b, _, mut act) = line_with_costs(25, 10.0, 1.0);
        let s0 = b.graph.add_start(0);
        act.push_start(s0, &mut b.cx());
        assert_eq!(act.plans()[0].len(), 2, "{:?}", act.plans());
        assert!(act.plans()[0].iter().all(|s| s.action == jump));
    }

    #[test]
    fn a_cost_that_is_no_number_fails_the_start_state_with_a_reason() {
        for (bad, why) in [
            (f64::NAN, "is not a number"),
            (-1.0, "is negative"),
            (f64::INFINITY, "is infinite"),
            (5000.0, "is more than"),
        ] {
            let (mut b, id, mut act) = line_with_costs(26, 1.0, bad);
            let s0 = b.graph.add_start(0);
            act.push_start(s0, &mut b.cx());
            assert!(act.plans().is_empty());
            assert_eq!(b.stats.per_action[&id].successes, 0);
            let reasons = format!("{:?}", b.stats.reasons[&id]);
            assert!(
                reasons.contains("the cost of the symbolic step (jump n0 n2)"),
                "{reasons}"
            );
            assert!(reasons.contains(why), "{reasons}");
        }
    }

    /// A bench and a PDDL action over `lifted` whose every step is bound to adding 10.
    fn entering(
        seed: u64,
        lifted: LiftedTask,
        evaluate: Evaluate<Line>,
    ) -> (Bench, ActionId, PddlAction<Line>) {
        let mut b = Bench::new(seed);
        let table = Rc::new(RefCell::new(std::mem::take(&mut b.table)));
        let (t1, t2, t3) = (table.clone(), table.clone(), table.clone());
        let bind: Bind<Line> = Box::new(move |_: &PlanStep| {
            let id = t1.borrow_mut().register("enter");
            Some(Box::new(Primitive::new(id, Box::new(add(10)))) as Box<dyn Action<Line>>)
        });
        let seq_id = Box::new(move |_: &[PlanStep], _| t2.borrow_mut().register("plan"));
        let id = t3.borrow_mut().register("pddl");
        (b, id, PddlAction::new(id, lifted, evaluate, bind, seq_id))
    }

    #[test]
    fn static_atoms_read_off_the_state_shape_the_grounding() {
        // `open` is static (no action changes it), yet it differs between start states:
        // each set of static atoms gets its own grounding, and a start state whose door is
        // closed has no plan.
        const DOOR: &str = "(define (domain door) (:requirements :strips)
            (:predicates (open) (inside))
            (:action enter :parameters () :precondition (open) :effect (inside)))
          (define (problem p) (:domain door) (:goal (inside)))";
        let lifted = load("door.pddl", DOOR);
        let open = lifted.predicate_named("open").expect("open");
        let evaluate: Evaluate<Line> = Box::new(move |_, s: &i64| {
            if *s > 0 {
                vec![GroundAtom {
                    pred: open,
                    args: vec![],
                }]
            } else {
                vec![]
            }
        });
        let (mut b, id, mut act) = entering(22, lifted, evaluate);
        for s in [1, 0, 2] {
            let s = b.graph.add_start(s);
            act.push_start(s, &mut b.cx());
        }
        assert_eq!(act.groundings(), 2);
        assert_eq!(b.stats.per_action[&id].attempts, 3);
        assert_eq!(b.stats.per_action[&id].successes, 2);
        assert_eq!(act.plans().len(), 1);
    }

    #[test]
    fn the_groundings_of_an_action_share_one_memory_limit() {
        // Two doors, one open in each start state: a grounding per door. Once the
        // groundings kept hold the whole limit, the grounding for the other door fails and
        // its start state gets no plan; the first door's grounding still serves.
        const DOORS: &str = "(define (domain doors) (:requirements :strips)
            (:predicates (open ?d) (inside))
            (:action enter :parameters (?d) :precondition (open ?d) :effect (inside)))
          (define (problem p) (:domain doors) (:objects d1 d2) (:goal (inside)))";
        let lifted = load("doors.pddl", DOORS);
        let open = lifted.predicate_named("open").expect("open");
        let evaluate: Evaluate<Line> = Box::new(move |_, s: &i64| {
            let door = if *s == 2 { 1 } else { 0 };
            vec![GroundAtom {
                pred: open,
                args: vec![ObjectId(door)],
            }]
        });
        let (mut b, id, mut act) = entering(24, lifted, evaluate);
        let s = b.graph.add_start(1);
        act.push_start(s, &mut b.cx());
        assert!(act.ground_bytes > 0, "the first grounding is counted");
        assert_eq!(b.stats.per_action[&id].successes, 1);
        act.ground_bytes = MAX_GROUND_BYTES;
        let s = b.graph.add_start(2);
        act.push_start(s, &mut b.cx());
        assert_eq!(act.groundings(), 2);
        assert!(
            act.groundings[1].1.is_none(),
            "no memory left for a second grounding"
        );
        let s = b.graph.add_start(3);
        act.push_start(s, &mut b.cx());
        assert_eq!(act.groundings(), 2);
        assert_eq!(b.stats.per_action[&id].attempts, 3);
        assert_eq!(b.stats.per_action[&id].successes, 2);
    }

    #[test]
    fn a_plan_whose_first_step_fails_everywhere_gives_way_to_another_order() {
        // Fetch `a` and `b`, in either order. Geometrically `a` can only be fetched after
        // `b` (the bound action for `a` refuses from 0): the first plan, `a` first, runs
        // dry, and the start state is planned for again without that first step.
        const FETCH: &str = "(define (domain fetch) (:requirements :strips :negative-preconditions)
            (:predicates (done ?x))
            (:action fetch :parameters (?x) :precondition (not (done ?x)) :effect (done ?x)))
          (define (problem p) (:domain fetch) (:objects a b) (:goal (and (done a) (done b))))";
        let lifted = load("fetch.pddl", FETCH);
        let done = lifted.predicate_named("done").expect("done");
        let (a, b) = (ObjectId(0), ObjectId(1));
        assert_eq!(lifted.objects[0].name, "a");
        // The state: 0 nothing fetched, 10 `b` fetched, -20 `a` only, -10 both.
        let evaluate: Evaluate<Line> = Box::new(move |_, s: &i64| {
            let mut v = Vec::new();
            if *s < 0 {
                v.push(GroundAtom {
                    pred: done,
                    args: vec![a],
                });
            }
            if *s >= 10 || *s == -10 {
                v.push(GroundAtom {
                    pred: done,
                    args: vec![b],
                });
            }
            v
        });
        let mut bench = Bench::new(23);
        let table = Rc::new(RefCell::new(std::mem::take(&mut bench.table)));
        let (t1, t2, t3) = (table.clone(), table.clone(), table.clone());
        let bind: Bind<Line> = Box::new(move |s: &PlanStep| {
            let id = t1.borrow_mut().register(format!("fetch {:?}", s.args));
            // `a`: from 0 to -20 is refused (past the limit), from 10 to -10 allowed.
            let solver = if s.args == [a] {
                Add {
                    delta: -20,
                    p: 1.0,
                    limit: 15,
                }
            } else {
                add(10)
            };
            Some(Box::new(Primitive::new(id, Box::new(solver))) as Box<dyn Action<Line>>)
        });
        let seq_id = Box::new(move |_: &[PlanStep], _| t2.borrow_mut().register("plan"));
        let id = t3.borrow_mut().register("pddl");
        let mut act = PddlAction::new(id, lifted, evaluate, bind, seq_id);
        let s0 = bench.graph.add_start(0);
        act.push_start(s0, &mut bench.cx());
        assert_eq!(act.plans().len(), 1);
        assert_eq!(act.plans()[0][0].args, [a], "the planner tries `a` first");
        let mut out = Vec::new();
        for _ in 0..100 {
            if !act.has_work() {
                break;
            }
            act.step(&mut bench.cx(), &mut out);
        }
        let reached: Vec<i64> = out.iter().map(|s| *bench.graph.state(*s)).collect();
        assert!(
            !reached.is_empty() && reached.iter().all(|s| *s == -10),
            "{reached:?}"
        );
        assert_eq!(act.plans().len(), 2);
        assert_eq!(
            act.plans()[1][0].args,
            [b],
            "the second plan fetches `b` first"
        );
        assert_eq!(bench.stats.counters["symbolic_plans"], 2);
    }
}
