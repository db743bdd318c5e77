//! Grounding: a lifted task becomes a [`GroundTask`] over reachable fluent facts.
//!
//! A straight pipeline of named, timed stages, each testable alone:
//! 1. [`normalize`]: precondition branches and flat effects per action;
//! 2. [`reachability`]: the semi-naive relaxed fixpoint over lifted schemas;
//! 3. [`build`]: simplification, DNF, exact relaxed pruning over ground operators;
//! 4. re-indexing of the surviving fluent atoms as [`FactId`]s.

pub mod atoms;
pub mod build;
pub mod formula;
pub mod normalize;
pub mod reachability;
pub mod work;

use crate::lifted::{
    Action, CostTerm, Effect, FuncId, GroundAtom, LiftedTask, ObjectId, PredId, Term,
};
use crate::state::StateBitsMut;
use crate::task::{
    CondEffect, FactId, Goal, GoalConj, GroundAxiom, GroundTask, Operator, StaticFacts,
};
use atoms::AtomTable;
use formula::{Ctx, instantiate};
use rustc_hash::FxHashMap;
use std::borrow::Cow;
use std::fmt;
use std::time::{Duration, Instant};

/// Which atoms reachability starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Reachability {
    /// From the problem's initial state: the smallest task, valid for that state.
    #[default]
    FromInit,
    /// From every type-consistent fluent atom (and the problem's static facts): a task
    /// that can be planned from any initial state over the same objects and statics.
    AllFluents,
}

/// Grounding configuration.
#[derive(Clone, Debug)]
pub struct GroundConfig {
    pub reachability: Reachability,
    /// Grounding gives up beyond this many operators (or atoms, for `AllFluents`).
    pub max_ops: usize,
    /// Grounding gives up after this many elementary steps (join candidates, bindings,
    /// quantifier and universal-effect expansions), whatever the operator count.
    pub max_work: u64,
    /// Grounding gives up once what it holds (formulas, operators, atoms) is estimated to
    /// take more than this many bytes.
    pub max_bytes: u64,
    pub deadline: Option<Instant>,
}

/// The default memory limit of grounding: 4 GiB, as much as the searches may use.
pub const MAX_GROUND_BYTES: u64 = 4 << 30;

impl Default for GroundConfig {
    fn default() -> Self {
        GroundConfig {
            reachability: Reachability::FromInit,
            max_ops: 4_000_000,
            max_work: 1_000_000_000,
            max_bytes: MAX_GROUND_BYTES,
            deadline: None,
        }
    }
}

/// Why grounding stopped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GroundError {
    TooLarge(String),
    Timeout,
}

impl fmt::Display for GroundError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GroundError::TooLarge(what) => write!(f, "the grounded task is too large: {what}"),
            GroundError::Timeout => write!(f, "the time limit ran out while grounding"),
        }
    }
}

impl std::error::Error for GroundError {}

/// Sizes and times of the grounding stages.
#[derive(Clone, Debug, Default)]
pub struct GroundStats {
    pub schemas: usize,
    pub reached_atoms: usize,
    pub proto_ops: usize,
    pub facts: usize,
    pub operators: usize,
    /// What grounding held at its largest, as its memory account estimates it.
    pub bytes: u64,
    pub time_normalize: Duration,
    pub time_reachability: Duration,
    pub time_build: Duration,
    pub total: Duration,
}

/// Which predicates no action ever changes and no axiom derives.
pub fn static_predicates(task: &LiftedTask) -> Vec<bool> {
    fn mark(e: &Effect, out: &mut [bool]) {
        match e {
            Effect::And(es) => es.iter().for_each(|x| mark(x, out)),
            Effect::Add(a) | Effect::Delete(a) => out[a.pred.idx()] = false,
            Effect::Forall(_, x) | Effect::When(_, x) => mark(x, out),
        }
    }
    let mut is_static = vec![true; task.predicates.len()];
    for a in &task.actions {
        mark(&a.effect, &mut is_static);
    }
    for ax in &task.axioms {
        is_static[ax.head.pred.idx()] = false;
    }
    is_static
}

/// The task with every axiom appended as an action that adds its head: reachability,
/// simplification and pruning then treat axioms exactly like actions, and the ground
/// "actions" past the real ones become the ground axioms.
fn with_axiom_actions(task: &LiftedTask) -> Cow<'_, LiftedTask> {
    if task.axioms.is_empty() {
        return Cow::Borrowed(task);
    }
    let mut t = task.clone();
    for ax in &task.axioms {
        t.actions.push(Action {
            name: format!("(derive {})", task.predicates[ax.head.pred.idx()].name),
            vars: ax.vars.clone(),
            num_params: ax.num_params,
            precondition: ax.body.clone(),
            effect: Effect::Add(ax.head.clone()),
            cost: Vec::new(),
        });
    }
    Cow::Owned(t)
}

/// The cost of each ground action: 1 without a metric, else the sum of its cost terms,
/// `None` when one reads a function value the problem leaves undefined (which makes the
/// action inapplicable, as in PDDL 2.1).
struct Costs<'a> {
    task: &'a LiftedTask,
    values: FxHashMap<(FuncId, &'a [ObjectId]), u32>,
}

impl<'a> Costs<'a> {
    fn new(task: &'a LiftedTask) -> Self {
        let mut values = FxHashMap::default();
        if task.metric {
            for v in &task.function_values {
                values.insert((v.func, v.args.as_slice()), v.value);
            }
        }
        Costs { task, values }
    }

    fn of(&self, action: usize, args: &[ObjectId]) -> Option<u32> {
        let Some(a) = self.task.actions.get(action) else {
            return Some(0);
        };
        if !self.task.metric {
            return Some(1);
        }
        let mut total = 0u32;
        let mut bound = Vec::new();
        for t in &a.cost {
            let c = match t {
                CostTerm::Const(c) => *c,
                CostTerm::Function(f, fargs) => {
                    bound.clear();
                    for t in fargs {
                        bound.push(match *t {
                            Term::Object(o) => o,
                            Term::Var(v) => *args.get(v.idx())?,
                        });
                    }
                    *self.values.get(&(*f, bound.as_slice()))?
                }
            };
            total = total.saturating_add(c);
        }
        Some(total)
    }
}

/// Grounds `task`.
pub fn ground(
    task: &LiftedTask,
    config: &GroundConfig,
) -> Result<(GroundTask, GroundStats), GroundError> {
    let t0 = Instant::now();
    let mut stats = GroundStats::default();
    let original = task;
    let num_actions = task.actions.len();
    let extended = with_axiom_actions(task);
    let task: &LiftedTask = &extended;
    let is_static = static_predicates(task);
    let by_type = task.objects_by_type();
    let domains: Vec<Vec<Vec<ObjectId>>> = task
        .actions
        .iter()
        .map(|a| {
            a.vars
                .iter()
                .map(|v| task.domain_of(&by_type, &v.types))
                .collect()
        })
        .collect();
    let schemas: Vec<normalize::Schema> = task
        .actions
        .iter()
        .enumerate()
        .flat_map(|(i, a)| normalize::schemas(i, a))
        .collect();
    let effects: Vec<Vec<normalize::FlatEffect>> = task
        .actions
        .iter()
        .map(|a| normalize::flatten_effect(&a.effect))
        .collect();
    stats.schemas = schemas.len();
    stats.time_normalize = t0.elapsed();

    // Initial atoms: the problem's init, or every fluent atom plus the static init atoms.
    let mut atoms = AtomTable::default();
    let mut initial = Vec::new();
    for a in &task.init {
        if config.reachability == Reachability::AllFluents && !is_static[a.pred.idx()] {
            continue;
        }
        let id = atoms.intern(a.pred, &a.args);
        if !atoms.in_init[id as usize] {
            atoms.in_init[id as usize] = true;
            initial.push(id);
        }
    }
    if config.reachability == Reachability::AllFluents {
        for (p, pred) in task.predicates.iter().enumerate() {
            if is_static[p] {
                continue;
            }
            let doms: Vec<Vec<ObjectId>> = pred
                .params
                .iter()
                .map(|ts| task.domain_of(&by_type, ts))
                .collect();
            let count = doms
                .iter()
                .try_fold(1usize, |acc, d| acc.checked_mul(d.len()));
            if count.is_none_or(|c| c + atoms.len() > config.max_ops) {
                return Err(GroundError::TooLarge(format!(
                    "predicate `{}` has too many ground atoms",
                    pred.name
                )));
            }
            let mut args = vec![ObjectId(0); doms.len()];
            all_tuples(&doms, 0, &mut args, &mut |args| {
                let id = atoms.intern(PredId::from_idx(p), args);
                if !atoms.in_init[id as usize] {
                    atoms.in_init[id as usize] = true;
                    initial.push(id);
                }
            });
        }
    }
    let t1 = Instant::now();
    let limits = reachability::Limits {
        max_ops: config.max_ops,
        deadline: config.deadline,
    };
    let work = work::Work::new(
        config.max_work,
        config.max_bytes,
        config.max_ops,
        config.deadline,
    );
    let mut reached = reachability::reach(
        task, &schemas, &effects, &is_static, &domains, atoms, &initial, &limits, &work,
    )?;
    stats.reached_atoms = reached.reached.iter().filter(|r| **r).count();
    stats.proto_ops = reached.ops.len();
    stats.time_reachability = t1.elapsed();

    let t2 = Instant::now();
    // The goal is instantiated before building so that its atoms exist in the table.
    let goal_domains: Vec<Vec<ObjectId>> = task
        .goal_vars
        .iter()
        .map(|v| task.domain_of(&by_type, &v.types))
        .collect();
    let ctx = Ctx {
        is_static: &is_static,
        work: &work,
        domains: &goal_domains,
    };
    let mut b = vec![None; task.goal_vars.len()];
    let goal_formula = instantiate(&ctx, &mut reached.atoms, &task.goal, &mut b, false);
    work.check("instantiating the goal")?;
    reached.reached.resize(reached.atoms.len(), false);
    let names: Vec<String> = task.actions.iter().map(|a| a.name.clone()).collect();
    // In `FromInit` mode the relaxed pruning starts from the problem's fluent init atoms;
    // in `AllFluents` mode from every fluent atom, so nothing reachable from some state is lost.
    let fluent_init: Vec<u32> = initial
        .iter()
        .copied()
        .filter(|&a| !is_static[reached.atoms.atoms[a as usize].pred.idx()])
        .collect();
    let build_limits = build::BuildLimits {
        max_ops: config.max_ops,
        work: &work,
    };
    let protos = std::mem::take(&mut reached.ops);
    let (ops, live) = build::build_all(protos, &reached, &fluent_init, &names, build_limits)?;
    let goal_alts = build::build_goal(&goal_formula, &live)?;

    // Re-index the live fluent atoms as facts, in atom order (deterministic).
    let mut fact_of = vec![u32::MAX; reached.atoms.len()];
    let mut facts = Vec::new();
    let mut fact_index = FxHashMap::default();
    for (i, a) in reached.atoms.atoms.iter().enumerate() {
        if live[i] && !is_static[a.pred.idx()] {
            fact_of[i] = facts.len() as u32;
            fact_index.insert(a.clone(), FactId::from_idx(facts.len()));
            facts.push(a.clone());
        }
    }
    let map =
        |v: &[u32]| -> Vec<FactId> { v.iter().map(|a| FactId(fact_of[*a as usize])).collect() };
    let costs = Costs::new(original);
    let mut converted = Vec::with_capacity(ops.len());
    let mut axioms = Vec::new();
    for o in ops {
        if !work.tick() {
            break;
        }
        if o.action.idx() >= num_actions {
            let ax = &original.axioms[o.action.idx() - num_actions];
            for head in map(&o.add) {
                axioms.push(GroundAxiom {
                    head,
                    pre: map(&o.pos),
                    neg_pre: map(&o.neg),
                    stratum: original.stratum_of(ax.head.pred),
                });
            }
            continue;
        }
        let Some(cost) = costs.of(o.action.idx(), &o.args) else {
            continue;
        };
        converted.push(Operator {
            action: o.action,
            args: o.args,
            pre: map(&o.pos),
            neg_pre: map(&o.neg),
            add: map(&o.add),
            del: map(&o.del),
            cond: o
                .cond
                .iter()
                .map(|c| CondEffect {
                    pre: map(&c.pos),
                    neg_pre: map(&c.neg),
                    add: map(&c.add),
                    del: map(&c.del),
                })
                .collect(),
            cost,
        });
    }
    // Strata in order; within one, the order of grounding (deterministic).
    axioms.sort_by_key(|a| a.stratum);
    work.check("indexing operators")?;
    let ops = converted;
    let goal = Goal {
        alternatives: goal_alts
            .iter()
            .map(|c| GoalConj {
                pos: map(&c.pos),
                neg: c
                    .neg
                    .iter()
                    .filter(|a| fact_of[**a as usize] != u32::MAX)
                    .map(|a| FactId(fact_of[*a as usize]))
                    .collect(),
            })
            .collect(),
    };
    let words = facts.len().div_ceil(64).max(1);
    let mut init = vec![0u64; words];
    for a in &task.init {
        if let Some(f) = fact_index.get(a) {
            init.set(*f);
        }
    }
    let mut derived_facts: Vec<FactId> = axioms.iter().map(|a| a.head).collect();
    derived_facts.sort_unstable();
    derived_facts.dedup();
    let statics = StaticFacts {
        atoms: task
            .init
            .iter()
            .filter(|a| is_static[a.pred.idx()])
            .cloned()
            .collect::<Vec<GroundAtom>>(),
    };
    stats.facts = facts.len();
    stats.operators = ops.len();
    stats.bytes = work.bytes();
    stats.time_build = t2.elapsed();
    stats.total = t0.elapsed();
    let all_fluents = config.reachability == Reachability::AllFluents;
    let mut ground = GroundTask {
        facts,
        fact_index,
        ops,
        init,
        goal,
        statics,
        all_fluents,
        axioms,
        derived_facts,
    };
    let mut init = std::mem::take(&mut ground.init);
    ground.derive(&mut init);
    ground.init = init;
    Ok((ground, stats))
}

fn all_tuples(
    doms: &[Vec<ObjectId>],
    k: usize,
    args: &mut Vec<ObjectId>,
    f: &mut impl FnMut(&[ObjectId]),
) {
    if k == doms.len() {
        f(args);
        return;
    }
    for &o in &doms[k] {
        args[k] = o;
        all_tuples(doms, k + 1, args, f);
    }
}
