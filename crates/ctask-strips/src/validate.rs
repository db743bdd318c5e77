//! Plan validation on the lifted task, independent of grounding and search: states are
//! sets of ground atoms, formulas are evaluated directly with quantifiers ranging over the
//! typed objects, and effects follow PDDL semantics (conditions read the old state; deletes
//! first, then adds). Derived predicates are recomputed from the axioms after every step,
//! stratum by stratum, by trying every binding of each axiom until nothing new holds.

use crate::lifted::{Effect, Formula, GroundAtom, LiftedTask, ObjectId, PlanStep, Term, Var};
use rustc_hash::FxHashSet;
use std::fmt;

/// Why a plan is not valid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlanError {
    /// Step `step` (0-based) names an action or arguments that do not fit.
    BadStep { step: usize, reason: String },
    /// Step `step` is not applicable; `reason` names a precondition that fails.
    NotApplicable { step: usize, reason: String },
    /// After the last step the goal does not hold; `reason` names a failing part.
    GoalNotReached { reason: String },
    /// Applying step `step` (or checking the goal after it) took more than
    /// [`MAX_VALIDATION_STEPS`] quantifier bindings and effect atoms (universal effects
    /// over large types), or the replay up to it more than [`MAX_REPLAY_STEPS`].
    TooLarge { step: usize },
}

/// The most quantifier bindings and effect atoms one plan step (or the goal) goes through:
/// an action touching a million atoms at once is no plan step, and replaying it would take
/// seconds and gigabytes. A plan of many small steps is bounded by its file's size.
pub const MAX_VALIDATION_STEPS: u64 = 1_000_000;

/// The most of them a whole replay goes through (a few seconds): a plan of a million
/// steps of a few effects each fits.
pub const MAX_REPLAY_STEPS: u64 = 5_000_000;

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::BadStep { step, reason } => write!(f, "step {}: {reason}", step + 1),
            PlanError::NotApplicable { step, reason } => {
                write!(f, "step {} is not applicable: {reason}", step + 1)
            }
            PlanError::GoalNotReached { reason } => {
                write!(f, "the goal does not hold after the plan: {reason}")
            }
            PlanError::TooLarge { step } => write!(
                f,
                "replaying step {} takes more than {MAX_VALIDATION_STEPS} quantifier bindings and effect atoms (or the plan up to it more than {MAX_REPLAY_STEPS}); not validated",
                step + 1
            ),
        }
    }
}

impl std::error::Error for PlanError {}

struct Eval<'a> {
    task: &'a LiftedTask,
    by_type: Vec<Vec<ObjectId>>,
    /// Steps taken in the current plan step, against [`MAX_VALIDATION_STEPS`]; once over,
    /// every quantifier stops.
    steps: std::cell::Cell<u64>,
    /// Steps taken in the plan steps before, against [`MAX_REPLAY_STEPS`].
    before: std::cell::Cell<u64>,
}

impl Eval<'_> {
    /// Counts a step; false once the budget is spent.
    fn step(&self) -> bool {
        let n = self.steps.get() + 1;
        self.steps.set(n);
        n <= MAX_VALIDATION_STEPS && self.before.get() + n <= MAX_REPLAY_STEPS
    }

    fn over(&self) -> bool {
        let n = self.steps.get();
        n > MAX_VALIDATION_STEPS || self.before.get() + n > MAX_REPLAY_STEPS
    }

    /// Starts counting the next plan step (or the goal).
    fn next(&self) {
        self.before.set(self.before.get() + self.steps.get());
        self.steps.set(0);
    }
}

type State = FxHashSet<GroundAtom>;

impl Eval<'_> {
    /// Replaces the derived atoms of `s` with those the axioms derive from the rest of it.
    fn derive(&self, s: &mut State) {
        let task = self.task;
        if task.axioms.is_empty() {
            return;
        }
        s.retain(|a| !task.is_derived(a.pred));
        let mut strata: Vec<u32> = task
            .axioms
            .iter()
            .map(|a| task.stratum_of(a.head.pred))
            .collect();
        strata.sort_unstable();
        strata.dedup();
        for layer in strata {
            loop {
                let mut new = Vec::new();
                for ax in task
                    .axioms
                    .iter()
                    .filter(|a| task.stratum_of(a.head.pred) == layer)
                {
                    let mut b = vec![None; ax.vars.len()];
                    self.fire(ax, 0, s, &mut b, &mut new);
                }
                if new.is_empty() || self.over() {
                    break;
                }
                s.extend(new);
            }
        }
    }

    /// Binds the axiom's variables from `k` on and collects the heads of true bodies that
    /// `s` lacks.
    fn fire(
        &self,
        ax: &crate::lifted::Axiom,
        k: usize,
        s: &State,
        b: &mut Vec<Option<ObjectId>>,
        new: &mut Vec<GroundAtom>,
    ) {
        if k == ax.num_params {
            let head = self.atom(&ax.head, b);
            if !s.contains(&head) && self.holds(&ax.body, s, &ax.vars, b).is_ok() {
                new.push(head);
            }
            return;
        }
        for o in self.task.domain_of(&self.by_type, &ax.vars[k].types) {
            if !self.step() {
                break;
            }
            b[k] = Some(o);
            self.fire(ax, k + 1, s, b, new);
        }
        b[k] = None;
    }

    fn term(&self, t: Term, b: &[Option<ObjectId>]) -> ObjectId {
        match t {
            Term::Object(o) => o,
            Term::Var(v) => {
                b[v.idx()].expect("variable bound: the front end scopes every variable")
            }
        }
    }

    fn atom(&self, a: &crate::lifted::Atom, b: &[Option<ObjectId>]) -> GroundAtom {
        GroundAtom {
            pred: a.pred,
            args: a.args.iter().map(|t| self.term(*t, b)).collect(),
        }
    }

    fn domain(&self, vars: &[Var], v: crate::lifted::VarId) -> Vec<ObjectId> {
        self.task.domain_of(&self.by_type, &vars[v.idx()].types)
    }

    /// Evaluates `f`; on failure returns a description of a part that fails.
    fn holds(
        &self,
        f: &Formula,
        s: &State,
        vars: &[Var],
        b: &mut Vec<Option<ObjectId>>,
    ) -> Result<(), String> {
        match f {
            Formula::True => Ok(()),
            Formula::False => Err("the formula is false".into()),
            Formula::Atom(a) => {
                let g = self.atom(a, b);
                if s.contains(&g) {
                    Ok(())
                } else {
                    Err(format!("{} does not hold", self.task.fmt_atom(&g)))
                }
            }
            Formula::Equals(x, y) => {
                let (x, y) = (self.term(*x, b), self.term(*y, b));
                if x == y {
                    Ok(())
                } else {
                    let n = |o: ObjectId| &self.task.objects[o.idx()].name;
                    Err(format!("{} and {} are different", n(x), n(y)))
                }
            }
            Formula::Not(g) => match self.holds(g, s, vars, b) {
                Ok(()) => Err(format!("{} holds but must not", self.describe(g, vars, b))),
                Err(_) => Ok(()),
            },
            Formula::And(fs) => fs.iter().try_for_each(|g| self.holds(g, s, vars, b)),
            Formula::Or(fs) => {
                let mut reasons = Vec::new();
                for g in fs {
                    match self.holds(g, s, vars, b) {
                        Ok(()) => return Ok(()),
                        Err(r) => reasons.push(r),
                    }
                }
                Err(format!("no alternative holds ({})", reasons.join("; ")))
            }
            Formula::Imply(x, y) => match self.holds(x, s, vars, b) {
                Ok(()) => self.holds(y, s, vars, b),
                Err(_) => Ok(()),
            },
            Formula::Exists(vs, g) => {
                if self.exists(vs, g, s, vars, b) {
                    Ok(())
                } else {
                    Err(format!(
                        "no binding satisfies {}",
                        self.describe(f, vars, b)
                    ))
                }
            }
            Formula::Forall(vs, g) => self.forall(vs, g, s, vars, b),
        }
    }

    fn exists(
        &self,
        vs: &[crate::lifted::VarId],
        g: &Formula,
        s: &State,
        vars: &[Var],
        b: &mut Vec<Option<ObjectId>>,
    ) -> bool {
        let Some((v, rest)) = vs.split_first() else {
            return self.holds(g, s, vars, b).is_ok();
        };
        for o in self.domain(vars, *v) {
            if !self.step() {
                break;
            }
            b[v.idx()] = Some(o);
            if self.exists(rest, g, s, vars, b) {
                b[v.idx()] = None;
                return true;
            }
        }
        b[v.idx()] = None;
        false
    }

    fn forall(
        &self,
        vs: &[crate::lifted::VarId],
        g: &Formula,
        s: &State,
        vars: &[Var],
        b: &mut Vec<Option<ObjectId>>,
    ) -> Result<(), String> {
        let Some((v, rest)) = vs.split_first() else {
            return self.holds(g, s, vars, b);
        };
        for o in self.domain(vars, *v) {
            if !self.step() {
                b[v.idx()] = None;
                return Err("the replay's step budget ran out".into());
            }
            b[v.idx()] = Some(o);
            if let Err(r) = self.forall(rest, g, s, vars, b) {
                let name = &vars[v.idx()].name;
                let obj = &self.task.objects[o.idx()].name;
                b[v.idx()] = None;
                return Err(format!("for {name} = {obj}: {r}"));
            }
        }
        b[v.idx()] = None;
        Ok(())
    }

    fn describe(&self, f: &Formula, _vars: &[Var], b: &[Option<ObjectId>]) -> String {
        match f {
            Formula::Atom(a) => self.task.fmt_atom(&self.atom(a, b)),
            Formula::Equals(x, y) => {
                let n = |o: ObjectId| self.task.objects[o.idx()].name.clone();
                format!("(= {} {})", n(self.term(*x, b)), n(self.term(*y, b)))
            }
            _ => "a subformula".into(),
        }
    }

    fn effects(
        &self,
        e: &Effect,
        s: &State,
        vars: &[Var],
        b: &mut Vec<Option<ObjectId>>,
        add: &mut Vec<GroundAtom>,
        del: &mut Vec<GroundAtom>,
    ) {
        match e {
            Effect::And(es) => es
                .iter()
                .for_each(|x| self.effects(x, s, vars, b, add, del)),
            Effect::Add(a) if self.step() => add.push(self.atom(a, b)),
            Effect::Delete(a) if self.step() => del.push(self.atom(a, b)),
            Effect::Add(_) | Effect::Delete(_) => {}
            Effect::When(c, x) => {
                if self.holds(c, s, vars, b).is_ok() {
                    self.effects(x, s, vars, b, add, del);
                }
            }
            Effect::Forall(vs, x) => self.forall_effects(vs, x, s, vars, b, add, del),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn forall_effects(
        &self,
        vs: &[crate::lifted::VarId],
        x: &Effect,
        s: &State,
        vars: &[Var],
        b: &mut Vec<Option<ObjectId>>,
        add: &mut Vec<GroundAtom>,
        del: &mut Vec<GroundAtom>,
    ) {
        let Some((v, rest)) = vs.split_first() else {
            return self.effects(x, s, vars, b, add, del);
        };
        for o in self.domain(vars, *v) {
            if !self.step() {
                break;
            }
            b[v.idx()] = Some(o);
            self.forall_effects(rest, x, s, vars, b, add, del);
        }
        b[v.idx()] = None;
    }
}

/// What a plan costs on the lifted task: the sum of its steps' costs (1 each without a
/// metric); `None` when a step's cost reads an undefined function value.
pub fn plan_cost(task: &LiftedTask, plan: &[PlanStep]) -> Option<u64> {
    plan.iter().try_fold(0u64, |acc, step| {
        Some(acc + u64::from(task.step_cost(step)?))
    })
}

/// The state after each step, for callers that replay a plan.
pub fn validate(task: &LiftedTask, plan: &[PlanStep]) -> Result<Vec<GroundAtom>, PlanError> {
    validate_from(task, &task.init, &task.goal, &task.goal_vars, plan)
}

/// Validates `plan` from `init` against `goal`. On success returns the final state, sorted.
pub fn validate_from(
    task: &LiftedTask,
    init: &[GroundAtom],
    goal: &Formula,
    goal_vars: &[Var],
    plan: &[PlanStep],
) -> Result<Vec<GroundAtom>, PlanError> {
    let ev = Eval {
        task,
        by_type: task.objects_by_type(),
        steps: std::cell::Cell::new(0),
        before: std::cell::Cell::new(0),
    };
    let mut s: State = init.iter().cloned().collect();
    ev.derive(&mut s);
    if ev.over() {
        return Err(PlanError::TooLarge { step: 0 });
    }
    for (i, step) in plan.iter().enumerate() {
        let Some(action) = task.actions.get(step.action.idx()) else {
            return Err(PlanError::BadStep {
                step: i,
                reason: "unknown action".into(),
            });
        };
        if step.args.len() != action.num_params {
            return Err(PlanError::BadStep {
                step: i,
                reason: format!(
                    "`{}` takes {} arguments, the step gives {}",
                    action.name,
                    action.num_params,
                    step.args.len()
                ),
            });
        }
        let mut b = vec![None; action.vars.len()];
        for (k, (p, o)) in action.params().iter().zip(&step.args).enumerate() {
            let Some(obj) = task.objects.get(o.idx()) else {
                return Err(PlanError::BadStep {
                    step: i,
                    reason: format!("argument {} is not an object", k + 1),
                });
            };
            if !task.domain_of(&ev.by_type, &p.types).contains(o) {
                let tn: Vec<&str> = p
                    .types
                    .iter()
                    .map(|t| task.types[t.idx()].name.as_str())
                    .collect();
                return Err(PlanError::BadStep {
                    step: i,
                    reason: format!(
                        "`{}` is not of type {} required for parameter {} of `{}`",
                        obj.name,
                        tn.join(" or "),
                        p.name,
                        action.name
                    ),
                });
            }
            b[k] = Some(*o);
        }
        ev.next();
        let applicable = ev.holds(&action.precondition, &s, &action.vars, &mut b);
        if ev.over() {
            return Err(PlanError::TooLarge { step: i });
        }
        if let Err(reason) = applicable {
            return Err(PlanError::NotApplicable { step: i, reason });
        }
        if task.step_cost(step).is_none() {
            return Err(PlanError::NotApplicable {
                step: i,
                reason: "its cost reads a function value the problem does not define".into(),
            });
        }
        let (mut add, mut del) = (Vec::new(), Vec::new());
        ev.effects(&action.effect, &s, &action.vars, &mut b, &mut add, &mut del);
        if ev.over() {
            return Err(PlanError::TooLarge { step: i });
        }
        for a in &del {
            s.remove(a);
        }
        s.extend(add);
        ev.derive(&mut s);
        if ev.over() {
            return Err(PlanError::TooLarge { step: i });
        }
    }
    let mut b = vec![None; goal_vars.len()];
    ev.next();
    let reached = ev.holds(goal, &s, goal_vars, &mut b);
    if ev.over() {
        return Err(PlanError::TooLarge {
            step: plan.len().saturating_sub(1),
        });
    }
    if let Err(reason) = reached {
        return Err(PlanError::GoalNotReached { reason });
    }
    let mut out: Vec<GroundAtom> = s.into_iter().collect();
    out.sort();
    Ok(out)
}
