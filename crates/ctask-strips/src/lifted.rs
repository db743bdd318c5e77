//! The lifted task: a PDDL domain and problem as plain, index-based data.
//!
//! This is the only input the solver takes. The front end (`ctask-check`) resolves names,
//! types and arities and produces this structure; nothing here knows about source text.
//! All invariants a well-formed task satisfies are listed on [`LiftedTask`]; the grounder
//! relies on them and the front end guarantees them.

use std::fmt;

pub(crate) use ctask_index::index_type;

index_type!(
    /// A type in [`LiftedTask::types`]. `TypeId(0)` is always `object`.
    TypeId
);
index_type!(
    /// An object or constant in [`LiftedTask::objects`].
    ObjectId
);
index_type!(
    /// A predicate in [`LiftedTask::predicates`].
    PredId
);
index_type!(
    /// A lifted action in [`LiftedTask::actions`].
    ActionId
);
index_type!(
    /// A static numeric function in [`LiftedTask::functions`].
    FuncId
);
index_type!(
    /// A variable in the variable table of the enclosing action (or of the goal).
    VarId
);

/// The root type every other type descends from.
pub const OBJECT_TYPE: TypeId = TypeId(0);

/// A declared type and its direct supertypes (more than one only through `either` in the
/// declaration, which PDDL permits but rarely sees).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypeDef {
    pub name: String,
    pub parents: Vec<TypeId>,
}

/// An object (problem object or domain constant) and the types it was declared with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Object {
    pub name: String,
    /// Declared types; the object belongs to each of them and all their ancestors.
    pub types: Vec<TypeId>,
}

/// A typed variable: an action parameter or a quantified variable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Var {
    pub name: String,
    /// The variable ranges over objects belonging to any of these types (`either`).
    pub types: Vec<TypeId>,
}

/// A predicate declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Predicate {
    pub name: String,
    /// One entry per argument: the types the argument may take.
    pub params: Vec<Vec<TypeId>>,
}

/// A numeric function whose values the problem's `:init` fixes (`:action-costs`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Function {
    pub name: String,
    pub params: Vec<Vec<TypeId>>,
}

/// One summand of an action's cost: `(increase (total-cost) 3)` or
/// `(increase (total-cost) (road-length ?from ?to))`. Arguments name parameters or objects.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CostTerm {
    Const(u32),
    Function(FuncId, Vec<Term>),
}

/// The value of a function at some arguments, from the problem's `:init`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionValue {
    pub func: FuncId,
    pub args: Vec<ObjectId>,
    pub value: u32,
}

/// An argument of an atom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Term {
    Var(VarId),
    Object(ObjectId),
}

/// A predicate applied to terms.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Atom {
    pub pred: PredId,
    pub args: Vec<Term>,
}

/// A ground atom: a predicate applied to objects.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundAtom {
    pub pred: PredId,
    pub args: Vec<ObjectId>,
}

/// A goal description (precondition, effect condition or goal).
///
/// Quantifiers name variables of the enclosing variable table; a well-formed formula never
/// uses a quantified variable outside its quantifier.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Formula {
    True,
    False,
    Atom(Atom),
    Equals(Term, Term),
    Not(Box<Formula>),
    And(Vec<Formula>),
    Or(Vec<Formula>),
    Imply(Box<Formula>, Box<Formula>),
    Exists(Vec<VarId>, Box<Formula>),
    Forall(Vec<VarId>, Box<Formula>),
}

/// An action effect.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Effect {
    And(Vec<Effect>),
    Add(Atom),
    Delete(Atom),
    Forall(Vec<VarId>, Box<Effect>),
    When(Formula, Box<Effect>),
}

/// A lifted action schema.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Action {
    pub name: String,
    /// All variables of the schema: the first `num_params` are the parameters, the rest are
    /// introduced by quantifiers in the precondition or effect.
    pub vars: Vec<Var>,
    pub num_params: usize,
    pub precondition: Formula,
    pub effect: Effect,
    /// What one application costs, summed; empty costs nothing. Read only when the task
    /// has [`LiftedTask::metric`]; otherwise every action costs 1.
    pub cost: Vec<CostTerm>,
}

impl Action {
    /// The parameter variables, in declaration order.
    pub fn params(&self) -> &[Var] {
        &self.vars[..self.num_params]
    }
}

/// A derived-predicate rule `(:derived (head ?x …) body)`: the head holds in a state
/// exactly when some rule for it has a true body, the least fixpoint over the rules of
/// each stratum, strata evaluated in order (negation reads only lower strata).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Axiom {
    /// The head's variables first (`num_head` of them), then the body's free variables
    /// (which range existentially), then those its quantifiers introduce.
    pub vars: Vec<Var>,
    pub num_head: usize,
    /// The variables, the first `num_params` of `vars`, a ground rule binds.
    pub num_params: usize,
    pub head: Atom,
    pub body: Formula,
}

/// A PDDL domain together with one problem's objects, initial state and goal.
///
/// Invariants (established by the front end):
/// - `types[0]` is `object`; the parent relation is acyclic.
/// - every `TypeId`, `ObjectId`, `PredId` and `VarId` indexes its table;
/// - atoms have exactly as many arguments as their predicate has parameters;
/// - `init` and `goal` contain no variables except those quantified inside `goal`, whose
///   variables index `goal_vars`.
/// - derived predicates (`derived[p]`) are the heads of axioms only: no action changes
///   them and `init` lists none; `stratum` orders them so that every axiom reads a
///   derived predicate negatively only from a lower stratum, positively from its own or
///   a lower one.
/// - cost terms name only action parameters; every function a ground action's cost reads
///   has a value in `function_values`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LiftedTask {
    pub domain_name: String,
    pub problem_name: String,
    pub types: Vec<TypeDef>,
    pub objects: Vec<Object>,
    pub predicates: Vec<Predicate>,
    pub actions: Vec<Action>,
    pub init: Vec<GroundAtom>,
    pub goal: Formula,
    pub goal_vars: Vec<Var>,
    /// `(:metric minimize (total-cost))`: actions cost what their cost terms say.
    /// Without it every action costs 1, as in Fast Downward.
    pub metric: bool,
    pub functions: Vec<Function>,
    pub function_values: Vec<FunctionValue>,
    pub axioms: Vec<Axiom>,
    /// For each predicate, whether axioms derive it.
    pub derived: Vec<bool>,
    /// For each predicate, its stratum (0 for those that are not derived).
    pub stratum: Vec<u32>,
}

impl Default for Formula {
    fn default() -> Self {
        Formula::True
    }
}

impl LiftedTask {
    /// A task with only the `object` type, ready to be filled in.
    pub fn new(domain_name: impl Into<String>, problem_name: impl Into<String>) -> Self {
        LiftedTask {
            domain_name: domain_name.into(),
            problem_name: problem_name.into(),
            types: vec![TypeDef {
                name: "object".into(),
                parents: Vec::new(),
            }],
            ..Default::default()
        }
    }

    /// For every type, the objects that belong to it (directly or through a subtype),
    /// in object order. Each object walks up from its own types once, so the work is what
    /// the lists hold (a chain of thousands of types costs nothing for the types no object
    /// is under).
    pub fn objects_by_type(&self) -> Vec<Vec<ObjectId>> {
        let n = self.types.len();
        let mut by_type = vec![Vec::new(); n];
        // The last object that reached each type.
        let mut reached = vec![usize::MAX; n];
        let mut stack = Vec::new();
        for (i, obj) in self.objects.iter().enumerate() {
            stack.clear();
            stack.push(OBJECT_TYPE);
            stack.extend(obj.types.iter().copied());
            while let Some(t) = stack.pop() {
                if std::mem::replace(&mut reached[t.idx()], i) == i {
                    continue;
                }
                by_type[t.idx()].push(ObjectId::from_idx(i));
                stack.extend(self.types[t.idx()].parents.iter().copied());
            }
        }
        by_type
    }

    /// The type itself and all its ancestors (each once).
    pub fn ancestors_of(&self, t: TypeId) -> Vec<TypeId> {
        let mut seen = std::collections::HashSet::new();
        let mut stack = vec![t];
        let mut out = Vec::new();
        while let Some(x) = stack.pop() {
            if !seen.insert(x) {
                continue;
            }
            out.push(x);
            stack.extend(self.types[x.idx()].parents.iter().copied());
        }
        out
    }

    /// The objects a variable with the given `either` types ranges over, sorted and unique.
    pub fn domain_of(&self, by_type: &[Vec<ObjectId>], types: &[TypeId]) -> Vec<ObjectId> {
        let mut out: Vec<ObjectId> = types
            .iter()
            .flat_map(|t| by_type[t.idx()].iter().copied())
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Writes a ground atom as `(pred a b)`.
    pub fn fmt_atom(&self, atom: &GroundAtom) -> String {
        let mut s = format!("({}", self.predicates[atom.pred.idx()].name);
        for a in &atom.args {
            s.push(' ');
            s.push_str(&self.objects[a.idx()].name);
        }
        s.push(')');
        s
    }

    /// True when a predicate is derived by axioms.
    pub fn is_derived(&self, p: PredId) -> bool {
        self.derived.get(p.idx()).copied().unwrap_or(false)
    }

    /// The stratum of a predicate (0 unless it is derived).
    pub fn stratum_of(&self, p: PredId) -> u32 {
        self.stratum.get(p.idx()).copied().unwrap_or(0)
    }

    /// Fills [`LiftedTask::derived`] and [`LiftedTask::stratum`] from the axioms: a head's
    /// stratum is at least that of every derived predicate its body reads, and above that
    /// of one it reads under a negation. Fails with a predicate that would have to be
    /// above itself (it depends negatively on itself), when no stratification exists.
    pub fn stratify(&mut self) -> Result<(), PredId> {
        let n = self.predicates.len();
        self.derived = vec![false; n];
        self.stratum = vec![0; n];
        for ax in &self.axioms {
            self.derived[ax.head.pred.idx()] = true;
        }
        // (head, read, negatively) for every derived predicate an axiom body reads.
        let mut deps = Vec::new();
        fn walk(f: &Formula, neg: bool, derived: &[bool], out: &mut Vec<(PredId, bool)>) {
            match f {
                Formula::Atom(a) if derived[a.pred.idx()] => out.push((a.pred, neg)),
                Formula::Not(g) => walk(g, !neg, derived, out),
                Formula::And(fs) | Formula::Or(fs) => {
                    fs.iter().for_each(|g| walk(g, neg, derived, out))
                }
                Formula::Imply(a, b) => {
                    walk(a, !neg, derived, out);
                    walk(b, neg, derived, out);
                }
                Formula::Exists(_, g) | Formula::Forall(_, g) => walk(g, neg, derived, out),
                _ => {}
            }
        }
        for ax in &self.axioms {
            let mut reads = Vec::new();
            walk(&ax.body, false, &self.derived, &mut reads);
            deps.extend(reads.into_iter().map(|(p, neg)| (ax.head.pred, p, neg)));
        }
        let derived_count = self.derived.iter().filter(|d| **d).count() as u32;
        loop {
            let mut changed = false;
            for &(head, read, neg) in &deps {
                let need = self.stratum[read.idx()] + u32::from(neg);
                if self.stratum[head.idx()] < need {
                    if need > derived_count {
                        return Err(head);
                    }
                    self.stratum[head.idx()] = need;
                    changed = true;
                }
            }
            if !changed {
                return Ok(());
            }
        }
    }

    /// What one application of `step` costs: 1 without a metric, else the sum of the
    /// action's cost terms (`None` when a function value is missing).
    pub fn step_cost(&self, step: &PlanStep) -> Option<u32> {
        if !self.metric {
            return Some(1);
        }
        let action = &self.actions[step.action.idx()];
        let mut total = 0u32;
        for t in &action.cost {
            let c = match t {
                CostTerm::Const(c) => *c,
                CostTerm::Function(f, args) => {
                    let args: Vec<ObjectId> = args
                        .iter()
                        .map(|t| match *t {
                            Term::Object(o) => Some(o),
                            Term::Var(v) => step.args.get(v.idx()).copied(),
                        })
                        .collect::<Option<_>>()?;
                    self.function_values
                        .iter()
                        .find(|fv| fv.func == *f && fv.args == args)?
                        .value
                }
            };
            total = total.saturating_add(c);
        }
        Some(total)
    }

    /// Looks up an object by name (case-sensitive; the front end lower-cases PDDL names).
    pub fn object_named(&self, name: &str) -> Option<ObjectId> {
        self.objects
            .iter()
            .position(|o| o.name == name)
            .map(ObjectId::from_idx)
    }

    /// Looks up a predicate by name.
    pub fn predicate_named(&self, name: &str) -> Option<PredId> {
        self.predicates
            .iter()
            .position(|p| p.name == name)
            .map(PredId::from_idx)
    }

    /// Looks up an action by name.
    pub fn action_named(&self, name: &str) -> Option<ActionId> {
        self.actions
            .iter()
            .position(|a| a.name == name)
            .map(ActionId::from_idx)
    }
}

/// One step of a plan: a lifted action and the objects bound to its parameters.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct PlanStep {
    pub action: ActionId,
    pub args: Vec<ObjectId>,
}

impl PlanStep {
    /// Writes the step in IPC format, `(name a b)`.
    pub fn display<'a>(&'a self, task: &'a LiftedTask) -> impl fmt::Display + 'a {
        StepDisplay { step: self, task }
    }
}

struct StepDisplay<'a> {
    step: &'a PlanStep,
    task: &'a LiftedTask,
}

impl fmt::Display for StepDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.task.actions[self.step.action.idx()].name)?;
        for a in &self.step.args {
            write!(f, " {}", self.task.objects[a.idx()].name)?;
        }
        write!(f, ")")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_belong_to_their_types_and_every_ancestor() {
        // object > a > b > … (a chain of 3 000 types), and c with parents a and the last.
        let mut t = LiftedTask::new("d", "p");
        let n = 3000;
        for i in 1..=n {
            t.types.push(TypeDef {
                name: format!("t{i}"),
                parents: vec![TypeId::from_idx(i - 1)],
            });
        }
        t.types.push(TypeDef {
            name: "c".into(),
            parents: vec![TypeId::from_idx(1), TypeId::from_idx(n)],
        });
        let c = TypeId::from_idx(n + 1);
        for (name, types) in [
            ("x", vec![TypeId::from_idx(n)]),
            ("y", vec![c]),
            ("z", vec![]),
        ] {
            t.objects.push(Object {
                name: name.into(),
                types,
            });
        }
        let by = t.objects_by_type();
        let ids = |v: &[usize]| v.iter().map(|&i| ObjectId::from_idx(i)).collect::<Vec<_>>();
        assert_eq!(by[0], ids(&[0, 1, 2]), "everything is an object");
        assert_eq!(by[1], ids(&[0, 1]));
        assert_eq!(by[n], ids(&[0, 1]));
        assert_eq!(by[n + 1], ids(&[1]));
        assert_eq!(t.ancestors_of(c).len(), n + 2);
    }
}
