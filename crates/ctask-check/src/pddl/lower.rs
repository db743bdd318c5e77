//! Lowering a PDDL domain and problem to a [`LiftedTask`]: resolves names, checks arities,
//! types and requirements, and builds the index-based model the planner takes.

use ctask_syntax::pddl::hash::{FastMap as HashMap, FastSet as HashSet};

use ctask_strips::{
    Action, ActionId, Atom, Axiom, CostTerm, Effect, Formula, FuncId, Function, FunctionValue,
    GroundAtom, LiftedTask, OBJECT_TYPE, Object, ObjectId, PredId, Predicate, Term, TypeDef,
    TypeId, Var, VarId,
};
use ctask_syntax::pddl::Diags;
use ctask_syntax::pddl::ast::{self, EffKind, GdKind, NumExpr, RequirementKind, TypeSpec, Typed};
use ctask_syntax::pddl::suggest::did_you_mean;
use ctask_syntax::{Diagnostic, Edit, Severity, Span};

use super::codes;

/// Where each entity of a lowered task was declared, indexed like the task's tables; for
/// editor hovers and for messages of later stages.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TaskSpans {
    /// The declaring name of each type; `None` for `object` and for supertypes that are
    /// only mentioned after a `-`.
    pub types: Vec<Option<Span>>,
    pub objects: Vec<Span>,
    pub predicates: Vec<Span>,
    pub actions: Vec<Span>,
}

/// Everything [`lower_with_spans`] produces.
#[derive(Clone, Debug)]
pub struct Lowered {
    /// The task, present only when neither the syntax trees nor the checks had errors.
    pub task: Option<LiftedTask>,
    /// Declaration spans; filled even when `task` is `None`, as far as checking got.
    pub spans: TaskSpans,
    pub diagnostics: Vec<Diagnostic>,
}

/// Checks a domain and a problem and lowers them to a [`LiftedTask`]. The task is returned
/// only when there are no errors, and then satisfies every invariant documented on
/// [`LiftedTask`]. Trees that came from a parse with errors are checked, but never lowered.
pub fn lower(
    domain: &ast::Domain,
    problem: &ast::Problem,
) -> (Option<LiftedTask>, Vec<Diagnostic>) {
    let l = lower_with_spans(domain, problem);
    (l.task, l.diagnostics)
}

/// Like [`lower`], and also returns where everything was declared.
pub fn lower_with_spans(domain: &ast::Domain, problem: &ast::Problem) -> Lowered {
    lower_with_goal(domain, problem, problem.goal.as_ref())
}

/// Like [`lower_with_spans`], with the goal given apart from the problem (which then has
/// none of its own): a goal written outside a problem file, read once and lowered for each
/// of its instances without a copy.
pub fn lower_with_goal(
    domain: &ast::Domain,
    problem: &ast::Problem,
    goal: Option<&ast::Gd>,
) -> Lowered {
    let mut l = Lowerer::new(domain, problem);
    l.domain_declarations(domain);
    // Problem objects are declared before actions are checked, only so that an action naming
    // one gets the precise message ("an object of the problem, not a constant").
    for o in &problem.objects {
        l.declare_object(o, false);
    }
    for a in &domain.actions {
        l.action(a);
    }
    l.axioms(domain);
    l.problem(domain, problem, goal);
    let ok = l.diags.error_count() == 0 && !domain.has_syntax_errors && !problem.has_syntax_errors;
    Lowered {
        task: ok.then_some(l.task),
        spans: l.spans,
        diagnostics: l.diags.into_vec(),
    }
}

/// The requirements in force: the declared ones with abbreviations expanded.
fn requirement_set(lists: &[Option<&Vec<ast::Requirement>>]) -> HashSet<RequirementKind> {
    let mut set = HashSet::default();
    let mut any_section = false;
    for list in lists.iter().flatten() {
        any_section = true;
        for r in list.iter() {
            set.extend(r.kind.expand().iter().copied());
        }
    }
    if !any_section {
        // A domain without `(:requirements …)` is a STRIPS domain.
        set.insert(RequirementKind::Strips);
    }
    set
}

/// The subtype relation, with constant-time queries when every type has one parent.
#[derive(Default)]
struct Hierarchy {
    parents: Vec<Vec<TypeId>>,
    /// Entry and exit times of a depth-first walk from `object` over the child relation;
    /// present when the hierarchy is a tree, where `a <= b` iff `b`'s interval holds `a`'s.
    intervals: Option<Vec<(u32, u32)>>,
    /// True when some type has several parents (through `either` in `:types`).
    multi: bool,
    /// Without intervals: the answers given so far, since atoms ask the same questions
    /// about the same few types again and again.
    sub_memo: std::cell::RefCell<HashMap<(TypeId, TypeId), bool>>,
    /// Each type's subtypes, when some type has several parents.
    children: Vec<Vec<TypeId>>,
    overlap_memo: std::cell::RefCell<HashMap<(TypeId, TypeId), bool>>,
}

impl Hierarchy {
    fn new(parents: Vec<Vec<TypeId>>) -> Self {
        let multi = parents.iter().skip(1).any(|p| p.len() != 1);
        let intervals = (!multi).then(|| {
            let mut children = vec![Vec::new(); parents.len()];
            for (t, ps) in parents.iter().enumerate().skip(1) {
                children[ps[0].idx()].push(t);
            }
            let mut iv = vec![(0u32, 0u32); parents.len()];
            let mut clock = 0u32;
            let mut stack = vec![(OBJECT_TYPE.idx(), 0usize)];
            iv[0].0 = 0;
            while let Some((node, next)) = stack.last_mut() {
                if let Some(&c) = children[*node].get(*next) {
                    *next += 1;
                    clock += 1;
                    iv[c].0 = clock;
                    stack.push((c, 0));
                } else {
                    iv[*node].1 = clock;
                    stack.pop();
                }
            }
            iv
        });
        let mut children = Vec::new();
        if multi {
            children = vec![Vec::new(); parents.len()];
            for (t, ps) in parents.iter().enumerate() {
                for p in ps {
                    children[p.idx()].push(TypeId::from_idx(t));
                }
            }
        }
        Hierarchy {
            parents,
            intervals,
            multi,
            children,
            ..Default::default()
        }
    }

    /// True when every object of type `a` is also of type `b`.
    fn is_sub(&self, a: TypeId, b: TypeId) -> bool {
        if b == OBJECT_TYPE || a == b {
            return true;
        }
        if let Some(iv) = &self.intervals {
            let (ia, ib) = (iv[a.idx()], iv[b.idx()]);
            return ib.0 <= ia.0 && ia.1 <= ib.1;
        }
        if let Some(&r) = self.sub_memo.borrow().get(&(a, b)) {
            return r;
        }
        let mut seen = HashSet::default();
        let mut stack = vec![a];
        let mut found = false;
        while let Some(t) = stack.pop() {
            if t == b {
                found = true;
                break;
            }
            if seen.insert(t) {
                stack.extend(self.parents[t.idx()].iter().copied());
            }
        }
        self.sub_memo.borrow_mut().insert((a, b), found);
        found
    }

    /// True when some object could be of both types.
    fn overlaps(&self, a: TypeId, b: TypeId) -> bool {
        if self.is_sub(a, b) || self.is_sub(b, a) {
            return true;
        }
        if !self.multi {
            return false;
        }
        let key = (a.min(b), a.max(b));
        if let Some(&r) = self.overlap_memo.borrow().get(&key) {
            return r;
        }
        // Some type below both: the types under `a`, then a walk down from `b` until one
        // of them is met.
        let below = |from: TypeId, seen: &mut Vec<bool>, stop: &dyn Fn(TypeId) -> bool| {
            let mut stack = vec![from];
            while let Some(x) = stack.pop() {
                if stop(x) {
                    return true;
                }
                if !std::mem::replace(&mut seen[x.idx()], true) {
                    stack.extend(self.children[x.idx()].iter().copied());
                }
            }
            false
        };
        let n = self.parents.len();
        let mut under_a = vec![false; n];
        below(a, &mut under_a, &|_| false);
        let found = below(b, &mut vec![false; n], &|x| under_a[x.idx()]);
        self.overlap_memo.borrow_mut().insert(key, found);
        found
    }
}

/// Which formula is being lowered, for requirement checks, visibility and messages.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Place {
    Precondition,
    Condition,
    Goal,
}

impl Place {
    fn in_problem(self) -> bool {
        self == Place::Goal
    }

    fn describe(self) -> &'static str {
        match self {
            Place::Precondition => "a precondition",
            Place::Condition => "an effect condition",
            Place::Goal => "the goal",
        }
    }
}

/// The variables of one action (or of the goal) and those visible at the current point.
#[derive(Default)]
struct Scope {
    vars: Vec<Var>,
    /// A stack: a quantifier pushes its variables and truncates them after its body.
    visible: Vec<(String, VarId)>,
    /// Each visible name's places in `visible`; the last shadows the others. An action of
    /// thousands of parameters looks each use up here rather than scanning them.
    by_name: HashMap<String, Vec<usize>>,
}

impl Scope {
    fn lookup(&self, name: &str) -> Option<VarId> {
        let at = *self.by_name.get(name)?.last()?;
        Some(self.visible[at].1)
    }

    fn push(&mut self, name: String, id: VarId) {
        self.by_name
            .entry(name.clone())
            .or_default()
            .push(self.visible.len());
        self.visible.push((name, id));
    }

    fn truncate(&mut self, mark: usize) {
        while self.visible.len() > mark {
            let Some((name, _)) = self.visible.pop() else {
                break;
            };
            if let Some(places) = self.by_name.get_mut(&name) {
                places.pop();
                if places.is_empty() {
                    self.by_name.remove(&name);
                }
            }
        }
    }
}

struct Lowerer {
    diags: Diags,
    task: LiftedTask,
    spans: TaskSpans,
    type_ids: HashMap<String, TypeId>,
    object_ids: HashMap<String, ObjectId>,
    num_constants: usize,
    pred_ids: HashMap<String, PredId>,
    pred_param_spans: Vec<Vec<Span>>,
    action_ids: HashMap<String, ActionId>,
    func_ids: HashMap<String, FuncId>,
    /// Where `total-cost` was declared, if it was.
    total_cost: Option<Span>,
    /// The cost terms of the action being lowered.
    cost: Vec<CostTerm>,
    /// How many `forall` and `when` effects enclose the effect being lowered.
    effect_depth: usize,
    hier: Hierarchy,
    domain_reqs: HashSet<RequirementKind>,
    problem_reqs: HashSet<RequirementKind>,
    warned: HashSet<(RequirementKind, bool)>,
    /// Where a missing requirement is added to the domain, and whether there it goes into an
    /// existing `(:requirements …)` list (else it is a new section); `None` for an empty
    /// list, which has no place to point at.
    requirement_at: Option<(Span, bool)>,
    /// Candidates "did you mean" may still compare, over the whole lowering.
    suggest_budget: std::cell::Cell<usize>,
}

/// How many candidate names the suggestions of one lowering compare in all: a domain of a
/// hundred thousand names with as many misspellings gets suggestions for the first ones.
const SUGGEST_BUDGET: usize = 200_000;

impl Lowerer {
    fn new(domain: &ast::Domain, problem: &ast::Problem) -> Self {
        let domain_reqs = requirement_set(&[domain.requirements.as_ref()]);
        let problem_reqs =
            requirement_set(&[domain.requirements.as_ref(), problem.requirements.as_ref()]);
        let mut type_ids = HashMap::default();
        type_ids.insert("object".to_string(), OBJECT_TYPE);
        Lowerer {
            diags: Diags::new(),
            task: LiftedTask::new(domain.name.text.to_string(), problem.name.text.to_string()),
            spans: TaskSpans {
                types: vec![None],
                ..Default::default()
            },
            type_ids,
            object_ids: HashMap::default(),
            num_constants: 0,
            pred_ids: HashMap::default(),
            pred_param_spans: Vec::new(),
            action_ids: HashMap::default(),
            func_ids: HashMap::default(),
            total_cost: None,
            cost: Vec::new(),
            effect_depth: 0,
            hier: Hierarchy::default(),
            domain_reqs,
            problem_reqs,
            warned: HashSet::default(),
            requirement_at: match &domain.requirements {
                None => Some((domain.after_header, false)),
                Some(list) => list.last().map(|r| {
                    let end = r.span.end as usize;
                    (Span::new(r.span.file, end, end), true)
                }),
            },
            suggest_budget: std::cell::Cell::new(SUGGEST_BUDGET),
        }
    }

    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// "Did you mean" for `name` among `candidates`; none once the diagnostics are full
    /// (nobody would see it) or the candidates exceed what is left of [`SUGGEST_BUDGET`].
    fn suggest<'a>(
        &self,
        name: &str,
        candidates: impl IntoIterator<Item = &'a str>,
    ) -> Option<&'a str> {
        if self.diags.is_full() {
            return None;
        }
        let budget = self.suggest_budget.get();
        let candidates: Vec<&'a str> = candidates.into_iter().take(budget + 1).collect();
        if candidates.len() > budget {
            self.suggest_budget.set(0);
            return None;
        }
        self.suggest_budget.set(budget - candidates.len());
        did_you_mean(name, candidates)
    }

    /// Warns (once per requirement and per domain or problem) when `what` is used without
    /// its requirement. A warning, not an error: many published domains omit requirements
    /// and plan fine.
    fn require(&mut self, kind: RequirementKind, in_problem: bool, span: Span, what: &str) {
        let set = if in_problem {
            &self.problem_reqs
        } else {
            &self.domain_reqs
        };
        if set.contains(&kind) || !self.warned.insert((kind, in_problem)) {
            return;
        }
        let kw = kind.keyword();
        let whose = if in_problem {
            "the problem and its domain do not"
        } else {
            "the domain does not"
        };
        let mut d = Diagnostic::warning(
            codes::UNDECLARED_REQUIREMENT,
            format!("{what} needs the requirement `{kw}`, which {whose} declare"),
            span,
        )
        .with_hint(format!("add `{kw}` to `(:requirements …)`"));
        // The domain's requirements hold for its problems too, so the fix is always there.
        if let Some((at, in_list)) = self.requirement_at {
            let text = if in_list {
                format!(" {kw}")
            } else {
                format!(" (:requirements {kw})")
            };
            d = d.with_fix(
                format!("Add `{kw}` to the domain's requirements"),
                vec![Edit { span: at, text }],
            );
        }
        self.push(d);
    }

    fn type_name(&self, t: TypeId) -> &str {
        &self.task.types[t.idx()].name
    }

    fn types_text(&self, types: &[TypeId]) -> String {
        match types {
            [t] => format!("`{}`", self.type_name(*t)),
            _ => {
                let names: Vec<&str> = types.iter().map(|t| self.type_name(*t)).collect();
                format!("`(either {})`", names.join(" "))
            }
        }
    }

    // ----- types -----

    fn add_type(&mut self, name: &str) -> TypeId {
        if let Some(&id) = self.type_ids.get(name) {
            return id;
        }
        let id = TypeId::from_idx(self.task.types.len());
        self.task.types.push(TypeDef {
            name: name.to_string(),
            parents: Vec::new(),
        });
        self.spans.types.push(None);
        self.type_ids.insert(name.to_string(), id);
        id
    }

    fn types(&mut self, d: &ast::Domain) {
        if let Some(first) = d.types.first() {
            self.require(
                RequirementKind::Typing,
                false,
                first.name.span,
                "declaring types",
            );
        }
        for entry in &d.types {
            let name = entry.name.text.as_str();
            if name == "object" {
                let to_object = match &entry.ty {
                    TypeSpec::Implicit => true,
                    TypeSpec::Name(n) => n.text == "object",
                    TypeSpec::Either(..) => false,
                };
                if !to_object {
                    self.push(Diagnostic::error(
                        codes::OBJECT_SUPERTYPE,
                        "the type `object` is the root of every hierarchy and cannot have a supertype",
                        entry.name.span,
                    ));
                }
                continue;
            }
            let id = self.add_type(name);
            let parents: Vec<TypeId> = match &entry.ty {
                TypeSpec::Implicit => vec![OBJECT_TYPE],
                TypeSpec::Name(n) => vec![self.add_type(&n.text)],
                TypeSpec::Either(ns, _) => ns.iter().map(|n| self.add_type(&n.text)).collect(),
            };
            let mut parents = parents;
            if let Some(first) = self.spans.types[id.idx()] {
                // IPC storage declares a type under two supertypes; like Fast Downward, the
                // type gets both.
                self.push(
                    Diagnostic::warning(
                        codes::DUPLICATE_TYPE,
                        format!(
                            "the type `{name}` is declared twice; it descends from every supertype given"
                        ),
                        entry.name.span,
                    )
                    .with_label(first, "first declared here"),
                );
                parents.extend(self.task.types[id.idx()].parents.iter().copied());
                if parents.len() > 1 {
                    parents.retain(|&p| p != OBJECT_TYPE);
                }
            } else {
                self.spans.types[id.idx()] = Some(entry.name.span);
            }
            parents.sort_unstable();
            parents.dedup();
            self.task.types[id.idx()].parents = parents;
        }
        // Supertypes that are only mentioned after a `-` descend from `object`.
        for t in self.task.types.iter_mut().skip(1) {
            if t.parents.is_empty() {
                t.parents.push(OBJECT_TYPE);
            }
        }
        self.break_cycles(d);
        let parents = self.task.types.iter().map(|t| t.parents.clone()).collect();
        self.hier = Hierarchy::new(parents);
    }

    /// Reports every cycle of the supertype relation and removes the edge that closes it, so
    /// that the hierarchy is acyclic afterwards.
    fn break_cycles(&mut self, d: &ast::Domain) {
        // A removed edge is marked in place while its type is being searched, and the marks
        // are dropped when the search leaves the type: a type with thousands of parents
        // that close cycles is not rescanned for each.
        let removed = TypeId::from_idx(u32::MAX as usize);
        let n = self.task.types.len();
        let mut color = vec![0u8; n];
        // Where each type being searched is on the stack.
        let mut place = vec![0usize; n];
        for start in 1..n {
            if color[start] != 0 {
                continue;
            }
            color[start] = 1;
            let mut stack = vec![(start, 0usize)];
            while let Some(&(node, i)) = stack.last() {
                let Some(&p) = self.task.types[node].parents.get(i) else {
                    color[node] = 2;
                    stack.pop();
                    let ps = &mut self.task.types[node].parents;
                    if ps.contains(&removed) {
                        ps.retain(|&x| x != removed);
                        if ps.is_empty() {
                            ps.push(OBJECT_TYPE);
                        }
                    }
                    continue;
                };
                if let Some(top) = stack.last_mut() {
                    top.1 += 1;
                }
                match color[p.idx()] {
                    0 => {
                        color[p.idx()] = 1;
                        place[p.idx()] = stack.len();
                        stack.push((p.idx(), 0));
                    }
                    1 => {
                        if !self.diags.is_full() {
                            let cycle = &stack[place[p.idx()]..];
                            let names = cycle
                                .iter()
                                .map(|&(t, _)| self.task.types[t].name.as_str())
                                .chain(std::iter::once(self.task.types[p.idx()].name.as_str()));
                            let message = format!(
                                "the type hierarchy has a cycle: {}",
                                cycle_text(names, cycle.len() + 1)
                            );
                            let span = cycle
                                .iter()
                                .rev()
                                .find_map(|&(t, _)| self.spans.types[t])
                                .unwrap_or(d.name.span);
                            self.push(
                                Diagnostic::error(codes::TYPE_CYCLE, message, span)
                                    .with_hint("in `a - b`, `b` is the supertype of `a`; a type cannot be its own ancestor"),
                            );
                        } else {
                            self.diags.count_dropped_error();
                        }
                        self.task.types[node].parents[i] = removed;
                    }
                    _ => {}
                }
            }
        }
    }

    /// The types a typed-list entry names; unknown ones are reported and replaced by `object`.
    fn resolve_types(&mut self, spec: &TypeSpec, in_problem: bool) -> Vec<TypeId> {
        let names: Vec<&ast::Name> = match spec {
            TypeSpec::Implicit => return vec![OBJECT_TYPE],
            TypeSpec::Name(n) => vec![n],
            TypeSpec::Either(ns, _) => ns.iter().collect(),
        };
        if let Some(span) = spec.span() {
            self.require(RequirementKind::Typing, in_problem, span, "a typed list");
        }
        let mut out = Vec::new();
        for n in names {
            match self.type_ids.get(n.text.as_str()) {
                Some(&t) => out.push(t),
                None => {
                    let mut d = Diagnostic::error(
                        codes::UNKNOWN_TYPE,
                        format!("unknown type `{}`", n.text),
                        n.span,
                    );
                    if let Some(s) =
                        self.suggest(&n.text, self.task.types.iter().map(|t| t.name.as_str()))
                    {
                        d = d.with_suggestion(n.span, s);
                    } else if self.task.types.len() == 1 {
                        d = d.with_hint("declare it in the domain's `(:types …)`");
                    }
                    self.push(d);
                }
            }
        }
        // An entry whose types are all unknown keeps no type: that was reported, and the
        // type checks skip such entries instead of piling up follow-on errors.
        out.sort_unstable();
        out.dedup();
        out
    }

    // ----- objects -----

    fn declare_object(&mut self, entry: &Typed, is_constant: bool) {
        let types = self.resolve_types(&entry.ty, !is_constant);
        let name = entry.name.text.as_str();
        if let Some(&id) = self.object_ids.get(name) {
            let first = self.spans.objects[id.idx()];
            let what = if is_constant { "constant" } else { "object" };
            // Fast Downward accepts a name declared twice (problems repeat the domain's
            // constants, sometimes under another type): the object gets every type given.
            let (code, message) = if !is_constant && id.idx() < self.num_constants {
                (
                    codes::OBJECT_REPEATS_CONSTANT,
                    format!("the object `{name}` repeats a constant of the domain"),
                )
            } else {
                (
                    codes::DUPLICATE_OBJECT,
                    format!("the {what} `{name}` is declared twice"),
                )
            };
            self.push(
                Diagnostic::warning(code, message, entry.name.span)
                    .with_label(first, "first declared here"),
            );
            let obj = &mut self.task.objects[id.idx()];
            for t in types {
                if !obj.types.contains(&t) {
                    obj.types.push(t);
                }
            }
            if obj.types.len() > 1 {
                obj.types.retain(|&t| t != OBJECT_TYPE);
            }
            obj.types.sort_unstable();
            return;
        }
        let id = ObjectId::from_idx(self.task.objects.len());
        self.task.objects.push(Object {
            name: name.to_string(),
            types,
        });
        self.spans.objects.push(entry.name.span);
        self.object_ids.insert(name.to_string(), id);
    }

    // ----- domain -----

    fn domain_declarations(&mut self, d: &ast::Domain) {
        self.types(d);
        for c in &d.constants {
            self.declare_object(c, true);
        }
        self.num_constants = self.task.objects.len();
        for p in &d.predicates {
            self.predicate(p);
        }
        for f in &d.functions {
            self.function(f);
        }
    }

    /// A `(:functions …)` entry. `total-cost` is the metric's accumulator, not a function
    /// of the task; the others are static and read from the problem's `:init`.
    fn function(&mut self, f: &ast::PredicateDecl) {
        self.require(
            RequirementKind::ActionCosts,
            false,
            f.name.span,
            "declaring functions",
        );
        let params = self.declared_params(&f.params);
        if f.name.text == "total-cost" {
            if !params.is_empty() {
                self.push(Diagnostic::error(
                    codes::WRONG_ARITY,
                    "`total-cost` takes no arguments",
                    f.span,
                ));
            }
            self.total_cost = Some(f.name.span);
            return;
        }
        if self.func_ids.contains_key(f.name.text.as_str()) {
            self.push(Diagnostic::error(
                codes::DUPLICATE_PREDICATE,
                format!("the function `{}` is declared twice", f.name.text),
                f.name.span,
            ));
            return;
        }
        let id = FuncId::from_idx(self.task.functions.len());
        self.task.functions.push(Function {
            name: f.name.text.to_string(),
            params,
        });
        self.func_ids.insert(f.name.text.to_string(), id);
    }

    /// The types of the parameters of a predicate or function declaration, with repeated
    /// names reported.
    fn declared_params(&mut self, params: &[Typed]) -> Vec<Vec<TypeId>> {
        self.check_unique_vars(params, "parameter", Severity::Warning);
        params
            .iter()
            .map(|v| self.resolve_types(&v.ty, false))
            .collect()
    }

    /// Reports a repeated name in one variable list (parameters or a quantifier).
    /// In a predicate declaration the names are mere placeholders, so a repeat is only a
    /// warning there (the IPC logistics domain declares `(in ?obj ?obj)`).
    fn check_unique_vars(&mut self, list: &[Typed], what: &str, severity: Severity) {
        let mut seen: HashMap<&str, Span> = HashMap::default();
        for v in list {
            if let Some(first) = seen.get(v.name.text.as_str()) {
                self.push(
                    Diagnostic::new(
                        severity,
                        codes::DUPLICATE_VARIABLE,
                        format!("the {what} `{}` is declared twice", v.name.text),
                        v.name.span,
                    )
                    .with_label(*first, "first declared here"),
                );
            } else {
                seen.insert(&v.name.text, v.name.span);
            }
        }
    }

    fn predicate(&mut self, p: &ast::PredicateDecl) {
        let params = self.declared_params(&p.params);
        if let Some(&id) = self.pred_ids.get(p.name.text.as_str()) {
            let first = self.spans.predicates[id.idx()];
            self.push(
                Diagnostic::error(
                    codes::DUPLICATE_PREDICATE,
                    format!("the predicate `{}` is declared twice", p.name.text),
                    p.name.span,
                )
                .with_label(first, "first declared here"),
            );
            return;
        }
        let id = PredId::from_idx(self.task.predicates.len());
        self.task.predicates.push(Predicate {
            name: p.name.text.to_string(),
            params,
        });
        self.spans.predicates.push(p.name.span);
        self.pred_param_spans
            .push(p.params.iter().map(|v| v.name.span).collect());
        self.pred_ids.insert(p.name.text.to_string(), id);
    }

    /// Adds the variables of a list to the scope and makes them visible.
    fn bind(
        &mut self,
        scope: &mut Scope,
        list: &[Typed],
        in_problem: bool,
        what: &str,
    ) -> Vec<VarId> {
        self.check_unique_vars(list, what, Severity::Error);
        list.iter()
            .map(|v| {
                let types = self.resolve_types(&v.ty, in_problem);
                let id = VarId::from_idx(scope.vars.len());
                scope.vars.push(Var {
                    name: v.name.text.to_string(),
                    types,
                });
                scope.push(v.name.text.to_string(), id);
                id
            })
            .collect()
    }

    fn action(&mut self, a: &ast::ActionDecl) {
        let mut scope = Scope::default();
        self.bind(&mut scope, &a.params, false, "parameter");
        let num_params = scope.vars.len();
        let precondition = match &a.precondition {
            Some(g) => self.gd(g, &mut scope, Place::Precondition),
            None => Formula::True,
        };
        self.cost.clear();
        self.effect_depth = 0;
        let effect = match &a.effect {
            Some(e) => self.eff(e, &mut scope),
            None => Effect::And(Vec::new()),
        };
        let cost = std::mem::take(&mut self.cost);
        if let Some(&id) = self.action_ids.get(a.name.text.as_str()) {
            let first = self.spans.actions[id.idx()];
            self.push(
                Diagnostic::error(
                    codes::DUPLICATE_ACTION,
                    format!("the action `{}` is declared twice", a.name.text),
                    a.name.span,
                )
                .with_label(first, "first declared here"),
            );
            return;
        }
        let id = ActionId::from_idx(self.task.actions.len());
        self.task.actions.push(Action {
            name: a.name.text.to_string(),
            vars: scope.vars,
            num_params,
            precondition,
            effect,
            cost,
        });
        self.spans.actions.push(a.name.span);
        self.action_ids.insert(a.name.text.to_string(), id);
    }

    // ----- formulas -----

    fn gd(&mut self, gd: &ast::Gd, scope: &mut Scope, place: Place) -> Formula {
        let in_problem = place.in_problem();
        let at = place.describe();
        match &gd.kind {
            GdKind::Atom(a) => self
                .atom(a, scope, place)
                .map_or(Formula::False, Formula::Atom),
            GdKind::Equals(x, y) => {
                self.require(
                    RequirementKind::Equality,
                    in_problem,
                    gd.span,
                    &format!("`=` in {at}"),
                );
                match (
                    self.term(x, scope, in_problem),
                    self.term(y, scope, in_problem),
                ) {
                    (Some(x), Some(y)) => Formula::Equals(x, y),
                    _ => Formula::False,
                }
            }
            GdKind::And(v) if v.is_empty() => Formula::True,
            GdKind::And(v) => Formula::And(v.iter().map(|g| self.gd(g, scope, place)).collect()),
            GdKind::Or(v) => {
                self.require(
                    RequirementKind::DisjunctivePreconditions,
                    in_problem,
                    gd.span,
                    &format!("`or` in {at}"),
                );
                if v.is_empty() {
                    Formula::False
                } else {
                    Formula::Or(v.iter().map(|g| self.gd(g, scope, place)).collect())
                }
            }
            GdKind::Not(g) => {
                // `(not (= …))` is written by many domains that declare only `:equality`.
                if !matches!(g.kind, GdKind::Equals(..)) {
                    self.require(
                        RequirementKind::NegativePreconditions,
                        in_problem,
                        gd.span,
                        &format!("`not` in {at}"),
                    );
                }
                Formula::Not(Box::new(self.gd(g, scope, place)))
            }
            GdKind::Imply(a, b) => {
                self.require(
                    RequirementKind::DisjunctivePreconditions,
                    in_problem,
                    gd.span,
                    &format!("`imply` in {at}"),
                );
                let a = self.gd(a, scope, place);
                let b = self.gd(b, scope, place);
                Formula::Imply(Box::new(a), Box::new(b))
            }
            GdKind::Exists(vars, body) | GdKind::Forall(vars, body) => {
                let exists = matches!(gd.kind, GdKind::Exists(..));
                let (kind, word) = if exists {
                    (RequirementKind::ExistentialPreconditions, "exists")
                } else {
                    (RequirementKind::UniversalPreconditions, "forall")
                };
                self.require(kind, in_problem, gd.span, &format!("`{word}` in {at}"));
                let mark = scope.visible.len();
                let ids = self.bind(scope, vars, in_problem, "quantified variable");
                let body = Box::new(self.gd(body, scope, place));
                scope.truncate(mark);
                if exists {
                    Formula::Exists(ids, body)
                } else {
                    Formula::Forall(ids, body)
                }
            }
            GdKind::Error => Formula::False,
        }
    }

    fn eff(&mut self, e: &ast::Eff, scope: &mut Scope) -> Effect {
        match &e.kind {
            EffKind::And(v) => Effect::And(v.iter().map(|x| self.eff(x, scope)).collect()),
            EffKind::Add(a) => self
                .atom(a, scope, Place::Precondition)
                .map_or(Effect::And(Vec::new()), Effect::Add),
            EffKind::Delete(a) => self
                .atom(a, scope, Place::Precondition)
                .map_or(Effect::And(Vec::new()), Effect::Delete),
            EffKind::Forall(vars, body) => {
                self.require(
                    RequirementKind::ConditionalEffects,
                    false,
                    e.span,
                    "`forall` in an effect",
                );
                let mark = scope.visible.len();
                let ids = self.bind(scope, vars, false, "quantified variable");
                self.effect_depth += 1;
                let body = Box::new(self.eff(body, scope));
                self.effect_depth -= 1;
                scope.truncate(mark);
                Effect::Forall(ids, body)
            }
            EffKind::When(cond, body) => {
                self.require(RequirementKind::ConditionalEffects, false, e.span, "`when`");
                let cond = self.gd(cond, scope, Place::Condition);
                self.effect_depth += 1;
                let body = Box::new(self.eff(body, scope));
                self.effect_depth -= 1;
                Effect::When(cond, body)
            }
            EffKind::Increase(target, by) => {
                self.increase(e.span, target, by, scope);
                Effect::And(Vec::new())
            }
            EffKind::Error => Effect::And(Vec::new()),
        }
    }

    /// `(increase (total-cost) n)` or `(increase (total-cost) (f …))`: a cost term of the
    /// action being lowered.
    fn increase(&mut self, span: Span, target: &ast::AtomAst, by: &NumExpr, scope: &Scope) {
        self.require(
            RequirementKind::ActionCosts,
            false,
            span,
            "`increase` in an effect",
        );
        if target.pred.text != "total-cost" || !target.args.is_empty() {
            self.push(Diagnostic::error(
                codes::UNSUPPORTED_NUMERIC,
                format!(
                    "only `(total-cost)` can be increased; `{}` needs the requirement `:numeric-fluents`, which ctask supports only for action costs",
                    target.pred.text
                ),
                target.span,
            ));
            return;
        }
        if self.effect_depth > 0 {
            self.push(Diagnostic::error(
                codes::UNSUPPORTED_NUMERIC,
                "a cost inside `forall` or `when` is not supported; increase `(total-cost)` at the top of the effect",
                span,
            ));
            return;
        }
        if let Some(term) = self.cost_value(by, scope, false) {
            self.cost.push(term);
        }
    }

    /// A number or a static function term, as a cost term (in the problem: objects only).
    fn cost_value(&mut self, e: &NumExpr, scope: &Scope, in_problem: bool) -> Option<CostTerm> {
        match e {
            NumExpr::Number(v, span) => match whole(*v) {
                Some(c) => Some(CostTerm::Const(c)),
                None => {
                    self.push(Diagnostic::error(
                        codes::UNSUPPORTED_NUMERIC,
                        format!("a cost must be a whole number from 0 to {}", u32::MAX),
                        *span,
                    ));
                    None
                }
            },
            NumExpr::Fluent(a) => {
                let (f, args) = self.function_term(a, scope, in_problem)?;
                Some(CostTerm::Function(f, args))
            }
        }
    }

    /// Resolves `(f t1 …)` against the declared functions, checking arity and types.
    fn function_term(
        &mut self,
        a: &ast::AtomAst,
        scope: &Scope,
        in_problem: bool,
    ) -> Option<(FuncId, Vec<Term>)> {
        let Some(&f) = self.func_ids.get(a.pred.text.as_str()) else {
            let mut d = Diagnostic::error(
                codes::UNKNOWN_FUNCTION,
                format!("unknown function `{}`", a.pred.text),
                a.pred.span,
            );
            if a.pred.text == "total-cost" {
                d.message = "`total-cost` cannot be read, only increased".into();
            } else if let Some(s) = self.suggest(
                &a.pred.text,
                self.task.functions.iter().map(|f| f.name.as_str()),
            ) {
                d = d.with_hint(format!("did you mean `{s}`?"));
            }
            self.push(d);
            return None;
        };
        let arity = self.task.functions[f.idx()].params.len();
        if arity != a.args.len() {
            self.push(Diagnostic::error(
                codes::WRONG_ARITY,
                format!(
                    "the function `{}` takes {arity} arguments, but {} are given",
                    a.pred.text,
                    a.args.len()
                ),
                a.pred.span,
            ));
            return None;
        }
        let mut out = Vec::with_capacity(arity);
        for (i, t) in a.args.iter().enumerate() {
            let term = self.term(t, scope, in_problem)?;
            let want = &self.task.functions[f.idx()].params[i];
            let fits = match term {
                _ if want.is_empty() => true,
                Term::Object(o) => {
                    let ts = &self.task.objects[o.idx()].types;
                    ts.is_empty()
                        || ts
                            .iter()
                            .any(|&t| want.iter().any(|&w| self.hier.is_sub(t, w)))
                }
                Term::Var(v) => {
                    let ts = &scope.vars[v.idx()].types;
                    ts.is_empty()
                        || ts
                            .iter()
                            .any(|&t| want.iter().any(|&w| self.hier.overlaps(t, w)))
                }
            };
            if !fits {
                self.push(Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!(
                        "`{}` cannot be of type {}, which argument {} of `{}` requires",
                        t.name().text,
                        self.types_text(want),
                        i + 1,
                        a.pred.text
                    ),
                    t.span(),
                ));
                return None;
            }
            out.push(term);
        }
        Some((f, out))
    }

    // ----- derived predicates -----

    /// The `(:derived …)` axioms, then their strata.
    fn axioms(&mut self, d: &ast::Domain) {
        let mut first_span: HashMap<PredId, Span> = HashMap::default();
        for ax in &d.derived {
            self.require(
                RequirementKind::DerivedPredicates,
                false,
                ax.span,
                "`(:derived …)`",
            );
            let head = &ax.head;
            let Some(&pred) = self.pred_ids.get(head.name.text.as_str()) else {
                self.push(
                    Diagnostic::error(
                        codes::UNKNOWN_PREDICATE,
                        format!("unknown predicate `{}`", head.name.text),
                        head.name.span,
                    )
                    .with_hint("declare the derived predicate in `(:predicates …)`"),
                );
                continue;
            };
            let declared = self.task.predicates[pred.idx()].params.clone();
            if declared.len() != head.params.len() {
                self.push(
                    Diagnostic::error(
                        codes::WRONG_ARITY,
                        format!(
                            "the predicate `{}` takes {} arguments, but the axiom's head has {}",
                            head.name.text,
                            declared.len(),
                            head.params.len()
                        ),
                        head.name.span,
                    )
                    .with_label(self.spans.predicates[pred.idx()], "declared here"),
                );
                continue;
            }
            let mut scope = Scope::default();
            let ids = self.bind(&mut scope, &head.params, false, "parameter");
            // An untyped head variable ranges over the predicate's declared types.
            for (i, (v, entry)) in ids.iter().zip(&head.params).enumerate() {
                if matches!(entry.ty, TypeSpec::Implicit) {
                    scope.vars[v.idx()].types = declared[i].clone();
                }
            }
            let num_head = scope.vars.len();
            let body = self.gd(&ax.body, &mut scope, Place::Condition);
            first_span.entry(pred).or_insert(head.name.span);
            self.task.axioms.push(Axiom {
                vars: scope.vars,
                num_head,
                num_params: num_head,
                head: Atom {
                    pred,
                    args: ids.into_iter().map(Term::Var).collect(),
                },
                body,
            });
        }
        if let Err(p) = self.task.stratify() {
            let span = first_span.get(&p).copied().unwrap_or(d.name.span);
            self.push(Diagnostic::error(
                codes::NOT_STRATIFIED,
                format!(
                    "the derived predicate `{}` depends on its own negation, so the axioms have no stratification",
                    self.task.predicates[p.idx()].name
                ),
                span,
            ));
        }
        if self.task.axioms.is_empty() {
            return;
        }
        // Actions may read derived predicates but never change them.
        for (i, a) in self.task.actions.iter().enumerate() {
            let mut changed = None;
            effect_preds(&a.effect, &mut |p| {
                if self.task.derived[p.idx()] {
                    changed.get_or_insert(p);
                }
            });
            if let Some(p) = changed {
                let message = format!(
                    "the action `{}` changes the derived predicate `{}`; only axioms may make it true",
                    a.name,
                    self.task.predicates[p.idx()].name
                );
                let span = self.spans.actions[i];
                self.diags
                    .push(Diagnostic::error(codes::DERIVED_IN_EFFECT, message, span));
            }
        }
    }

    /// Resolves a term. In the domain only constants are visible; in the problem every object.
    fn term(&mut self, t: &ast::Term, scope: &Scope, in_problem: bool) -> Option<Term> {
        match t {
            ast::Term::Var(n) => {
                if let Some(v) = scope.lookup(&n.text) {
                    return Some(Term::Var(v));
                }
                let mut d = Diagnostic::error(
                    codes::UNKNOWN_VARIABLE,
                    format!("unknown variable `{}`", n.text),
                    n.span,
                );
                if let Some(s) =
                    self.suggest(&n.text, scope.visible.iter().map(|(n, _)| n.as_str()))
                {
                    d = d.with_suggestion(n.span, s);
                } else if scope.visible.is_empty() {
                    let hint = if in_problem {
                        "the goal can only use variables of an enclosing `exists` or `forall`"
                    } else {
                        "declare it in `:parameters` or in an enclosing `exists` or `forall`"
                    };
                    d = d.with_hint(hint);
                }
                self.push(d);
                None
            }
            ast::Term::Name(n) => {
                let visible = if in_problem {
                    self.task.objects.len()
                } else {
                    self.num_constants
                };
                match self.object_ids.get(n.text.as_str()) {
                    Some(&o) if o.idx() < visible => Some(Term::Object(o)),
                    Some(&o) => {
                        self.push(
                            Diagnostic::error(
                                codes::UNKNOWN_OBJECT,
                                format!("unknown constant `{}`: it is an object of the problem, not of the domain", n.text),
                                n.span,
                            )
                            .with_label(self.spans.objects[o.idx()], "declared in the problem here")
                            .with_hint("actions can only name the domain's `(:constants …)`"),
                        );
                        None
                    }
                    None => {
                        let what = if in_problem { "object" } else { "constant" };
                        let mut d = Diagnostic::error(
                            codes::UNKNOWN_OBJECT,
                            format!("unknown {what} `{}`", n.text),
                            n.span,
                        );
                        let cands = self.task.objects[..visible].iter().map(|o| o.name.as_str());
                        if let Some(s) = self.suggest(&n.text, cands) {
                            d = d.with_suggestion(n.span, s);
                        } else if !in_problem {
                            d = d.with_hint("a name in an action must be a constant declared in `(:constants …)`; variables start with `?`");
                        }
                        self.push(d);
                        None
                    }
                }
            }
        }
    }

    /// Resolves and checks an atom: its predicate, its arity and the types of its arguments.
    fn atom(&mut self, a: &ast::AtomAst, scope: &Scope, place: Place) -> Option<Atom> {
        let in_problem = place.in_problem();
        let args: Vec<Option<Term>> = a
            .args
            .iter()
            .map(|t| self.term(t, scope, in_problem))
            .collect();
        let Some(&pred) = self.pred_ids.get(a.pred.text.as_str()) else {
            let mut d = Diagnostic::error(
                codes::UNKNOWN_PREDICATE,
                format!("unknown predicate `{}`", a.pred.text),
                a.pred.span,
            );
            if let Some(s) = self.suggest(
                &a.pred.text,
                self.task.predicates.iter().map(|p| p.name.as_str()),
            ) {
                d = d.with_suggestion(a.pred.span, s);
            } else if self.type_ids.contains_key(a.pred.text.as_str()) {
                d = d.with_hint(format!(
                    "`{}` is a type; with `:typing`, write `?x - {}` instead",
                    a.pred.text, a.pred.text
                ));
            }
            self.push(d);
            return None;
        };
        let arity = self.task.predicates[pred.idx()].params.len();
        if arity != a.args.len() {
            let s = |n: usize| if n == 1 { "" } else { "s" };
            self.push(
                Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "the predicate `{}` takes {arity} argument{}, but {} {} given",
                        a.pred.text,
                        s(arity),
                        a.args.len(),
                        if a.args.len() == 1 { "is" } else { "are" }
                    ),
                    a.pred.span,
                )
                .with_label(self.spans.predicates[pred.idx()], "declared here"),
            );
            return None;
        }
        let mut ok = true;
        let mut out = Vec::with_capacity(args.len());
        for (i, (arg, ast_arg)) in args.into_iter().zip(&a.args).enumerate() {
            let Some(arg) = arg else {
                ok = false;
                continue;
            };
            let want = &self.task.predicates[pred.idx()].params[i];
            let fits = match arg {
                _ if want.is_empty() => true,
                Term::Object(o) if self.task.objects[o.idx()].types.is_empty() => true,
                Term::Var(v) if scope.vars[v.idx()].types.is_empty() => true,
                Term::Object(o) => self.task.objects[o.idx()]
                    .types
                    .iter()
                    .any(|&t| want.iter().any(|&w| self.hier.is_sub(t, w))),
                Term::Var(v) => scope.vars[v.idx()]
                    .types
                    .iter()
                    .any(|&t| want.iter().any(|&w| self.hier.overlaps(t, w))),
            };
            if !fits {
                ok = false;
                let want = self.types_text(want);
                let (has, never) = match arg {
                    Term::Object(o) => {
                        (self.types_text(&self.task.objects[o.idx()].types), "is not")
                    }
                    Term::Var(v) => (self.types_text(&scope.vars[v.idx()].types), "can never be"),
                };
                let name = &ast_arg.name().text;
                self.push(
                    Diagnostic::error(
                        codes::TYPE_MISMATCH,
                        format!(
                            "`{name}` has type {has} and {never} of type {want}, which argument {} of `{}` requires",
                            i + 1,
                            a.pred.text
                        ),
                        ast_arg.span(),
                    )
                    .with_label(self.pred_param_spans[pred.idx()][i], "the parameter is declared here"),
                );
            }
            out.push(arg);
        }
        ok.then_some(Atom { pred, args: out })
    }

    // ----- problem -----

    fn problem(&mut self, d: &ast::Domain, p: &ast::Problem, goal: Option<&ast::Gd>) {
        match &p.domain {
            Some(n) if n.text != d.name.text => self.push(
                Diagnostic::error(
                    codes::DOMAIN_NAME_MISMATCH,
                    format!(
                        "the problem is for domain `{}`, but the domain is `{}`",
                        n.text, d.name.text
                    ),
                    n.span,
                )
                .with_label(d.name.span, "the domain is named here"),
            ),
            Some(_) => {}
            None => self.push(Diagnostic::warning(
                codes::NO_DOMAIN_NAMED,
                "the problem does not name its domain with `(:domain …)`",
                p.name.span,
            )),
        }
        let empty = Scope::default();
        for a in &p.init {
            let mut ground = true;
            for t in &a.args {
                if let ast::Term::Var(v) = t {
                    ground = false;
                    self.push(Diagnostic::error(
                        codes::VARIABLE_IN_INIT,
                        format!(
                            "the initial state lists facts, so it cannot use the variable `{}`",
                            v.text
                        ),
                        v.span,
                    ));
                }
            }
            if !ground {
                continue;
            }
            if let Some(atom) = self.atom(a, &empty, Place::Goal) {
                if self.task.is_derived(atom.pred) {
                    self.push(Diagnostic::error(
                        codes::DERIVED_IN_EFFECT,
                        format!(
                            "the initial state lists the derived predicate `{}`; only axioms make it true",
                            a.pred.text
                        ),
                        a.span,
                    ));
                    continue;
                }
                let args = atom
                    .args
                    .iter()
                    .filter_map(|t| match t {
                        Term::Object(o) => Some(*o),
                        Term::Var(_) => None,
                    })
                    .collect();
                self.task.init.push(GroundAtom {
                    pred: atom.pred,
                    args,
                });
            }
        }
        dedup_keep_first(&mut self.task.init);
        self.init_values(p);
        self.metric(p);
        let mut scope = Scope::default();
        self.task.goal = match goal {
            Some(g) => self.gd(g, &mut scope, Place::Goal),
            None => {
                // A parse with errors may have lost the goal; that is reported already.
                if !p.has_syntax_errors {
                    self.push(Diagnostic::error(
                        codes::MISSING_GOAL,
                        "the problem has no `(:goal …)`",
                        p.name.span,
                    ));
                }
                Formula::True
            }
        };
        self.task.goal_vars = scope.vars;
    }
}

impl Lowerer {
    /// The `(= (f …) n)` entries of `:init`: values of the static functions that costs read.
    fn init_values(&mut self, p: &ast::Problem) {
        let empty = Scope::default();
        let mut seen: HashMap<(FuncId, Vec<ObjectId>), Span> = HashMap::default();
        for iv in &p.init_values {
            self.require(
                RequirementKind::ActionCosts,
                true,
                iv.span,
                "a numeric initial value",
            );
            let NumExpr::Number(v, vspan) = iv.value else {
                self.push(Diagnostic::error(
                    codes::UNSUPPORTED_NUMERIC,
                    "an initial value must be a number",
                    iv.value.span(),
                ));
                continue;
            };
            if iv.fluent.pred.text == "total-cost" && iv.fluent.args.is_empty() {
                if v != 0.0 {
                    self.push(Diagnostic::warning(
                        codes::UNSUPPORTED_NUMERIC,
                        "the total cost starts at 0; the initial value given is ignored",
                        vspan,
                    ));
                }
                continue;
            }
            let Some((f, args)) = self.function_term(&iv.fluent, &empty, true) else {
                continue;
            };
            let Some(value) = whole(v) else {
                self.push(Diagnostic::error(
                    codes::UNSUPPORTED_NUMERIC,
                    format!("a cost must be a whole number from 0 to {}", u32::MAX),
                    vspan,
                ));
                continue;
            };
            let args: Vec<ObjectId> = args
                .into_iter()
                .filter_map(|t| match t {
                    Term::Object(o) => Some(o),
                    Term::Var(_) => None,
                })
                .collect();
            if let Some(first) = seen.get(&(f, args.clone())) {
                self.push(
                    Diagnostic::warning(
                        codes::DUPLICATE_VALUE,
                        "this function value is given twice; the first one counts",
                        iv.span,
                    )
                    .with_label(*first, "first given here"),
                );
                continue;
            }
            seen.insert((f, args.clone()), iv.span);
            self.task.function_values.push(FunctionValue {
                func: f,
                args,
                value,
            });
        }
    }

    /// `(:metric minimize (total-cost))`, the only metric ctask optimises.
    fn metric(&mut self, p: &ast::Problem) {
        let Some(m) = &p.metric else {
            return;
        };
        self.require(RequirementKind::ActionCosts, true, m.span, "`(:metric …)`");
        let total = matches!(&m.expr, NumExpr::Fluent(a) if a.pred.text == "total-cost" && a.args.is_empty());
        if m.direction.text != "minimize" || !total {
            self.push(Diagnostic::error(
                codes::UNSUPPORTED_NUMERIC,
                "the only metric ctask supports is `(:metric minimize (total-cost))`",
                m.span,
            ));
            return;
        }
        if self.total_cost.is_none() {
            self.push(
                Diagnostic::warning(
                    codes::UNSUPPORTED_NUMERIC,
                    "the metric reads `(total-cost)`, which the domain does not declare",
                    m.span,
                )
                .with_hint("add `(:functions (total-cost) - number)` to the domain"),
            );
        }
        self.task.metric = true;
    }
}

/// A whole, non-negative number that fits a cost.
fn whole(v: f64) -> Option<u32> {
    (v >= 0.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX)).then_some(v as u32)
}

/// Calls `f` with the predicate of every atom an effect adds or deletes.
fn effect_preds(e: &Effect, f: &mut impl FnMut(PredId)) {
    match e {
        Effect::And(es) => es.iter().for_each(|x| effect_preds(x, f)),
        Effect::Add(a) | Effect::Delete(a) => f(a.pred),
        Effect::Forall(_, x) | Effect::When(_, x) => effect_preds(x, f),
    }
}

/// Removes repeated facts, keeping the first occurrence of each in place. The set holds
/// references, so no fact is copied.
fn dedup_keep_first(facts: &mut Vec<GroundAtom>) {
    let keep: Vec<bool> = {
        let mut seen: HashSet<&GroundAtom> = HashSet::default();
        seen.reserve(facts.len());
        facts.iter().map(|f| seen.insert(f)).collect()
    };
    if keep.iter().all(|&k| k) {
        return;
    }
    let mut i = 0;
    facts.retain(|_| {
        i += 1;
        keep[i - 1]
    });
}

/// How many names of a type cycle a message spells out.
const CYCLE_NAMES_SHOWN: usize = 12;

/// `a - b - c - a`, or for a long cycle its first names, `…`, the last name and the count.
fn cycle_text<'a>(names: impl Iterator<Item = &'a str>, len: usize) -> String {
    if len <= CYCLE_NAMES_SHOWN {
        return names.collect::<Vec<_>>().join(" - ");
    }
    let mut names = names;
    let first: Vec<&str> = names.by_ref().take(CYCLE_NAMES_SHOWN - 1).collect();
    let last = names.last().unwrap_or("");
    format!("{} - … - {last} ({len} types)", first.join(" - "))
}
