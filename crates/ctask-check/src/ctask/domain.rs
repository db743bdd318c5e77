//! Embedded PDDL domains, their bindings to the world, and `plan` instances per task.

use std::sync::Arc;

use ctask_syntax::pddl::hash::{FastMap, FastSet};

use ctask_strips::{OBJECT_TYPE, PredId, TypeId};
use ctask_syntax::ctask::ast;
use ctask_syntax::pddl::ast::{self as pddl, Gd, GdKind, Name, Sym, TypeSpec, Typed};
use ctask_syntax::pddl::{PddlItem, parse_pddl};
use ctask_syntax::{Diagnostic, FileId, Span};

use super::expr::Ctx;
use super::{Checker, DefKind, PLAN_BUDGET, codes};

/// Bytes of PDDL text (a domain's, a goal's) that count as one unit of [`PLAN_BUDGET`]:
/// about one atom.
pub const FORMULA_BYTES: usize = 16;
use crate::model::*;
use crate::pddl::{TaskSpans, lower_with_goal};

/// What the checker keeps about a domain beyond the model: its syntax tree (to lower plan
/// instances against), declaration spans, and whether it lowered cleanly.
pub(crate) struct DomainInfo {
    pub ast: Option<pddl::Domain>,
    pub spans: TaskSpans,
    pub ok: bool,
    /// For each PDDL type: the entity kinds and classes the binding maps into it (its
    /// subtypes included).
    pub types: Vec<EntityType>,
    /// Calls and world needs of the binding's action bodies.
    pub calls: Vec<(ActionId, Span)>,
    pub needs: Vec<(super::Need, Span)>,
    pub plans: Vec<PlanId>,
    pub bind_span: Option<Span>,
    /// Each PDDL type, predicate and action name's index in the lifted domain: bindings and
    /// conditions look names up once per use, and a domain may declare thousands.
    pub type_index: FastMap<String, usize>,
    pub pred_index: FastMap<String, usize>,
    pub action_index: FastMap<String, usize>,
    /// What parameters of several `either` types accept, by their types.
    pub unions: FastMap<Vec<TypeId>, EntityType>,
}

/// A PDDL text read into a domain and lowered: what each domain item naming it gets.
#[derive(Debug)]
pub(crate) struct ReadDomain {
    /// `None` when the text holds no domain.
    ast: Option<pddl::Domain>,
    spans: TaskSpans,
    ok: bool,
    lifted: Option<ctask_strips::LiftedTask>,
    /// The PDDL problems of the text, which the check ignores, kept only for the table of
    /// names.
    problems: Vec<pddl::Problem>,
}

/// Which PDDL type a binding maps each entity into: the first type (in declaration order)
/// whose selections take the entity by its kind, class or name. Looked up by each of the
/// three, so that an entity costs three lookups however many types the domain has.
#[derive(Debug, Default)]
pub(crate) struct TypeSelections {
    by_kind: FastMap<EntityKind, usize>,
    by_class: FastMap<String, usize>,
    by_name: FastMap<String, usize>,
}

impl TypeSelections {
    fn of(types: &[Vec<Selector>]) -> TypeSelections {
        let mut t = TypeSelections::default();
        for (ti, sels) in types.iter().enumerate() {
            for s in sels {
                match s {
                    Selector::Kind(k) => {
                        t.by_kind.entry(*k).or_insert(ti);
                    }
                    Selector::Class(c) => {
                        t.by_class.entry(c.clone()).or_insert(ti);
                    }
                    Selector::Names(ns) => {
                        for n in ns {
                            t.by_name.entry(n.clone()).or_insert(ti);
                        }
                    }
                }
            }
        }
        t
    }

    fn type_of(&self, e: &Entity) -> Option<usize> {
        let kind = self.by_kind.get(&e.kind).copied();
        let class = e
            .class
            .as_deref()
            .and_then(|c| self.by_class.get(c).copied());
        let name = self.by_name.get(e.name.as_str()).copied();
        [kind, class, name].into_iter().flatten().min()
    }
}

/// Each name's first index.
fn index_of<'n>(names: impl Iterator<Item = &'n str>) -> FastMap<String, usize> {
    let mut m = FastMap::default();
    for (i, n) in names.enumerate() {
        m.entry(n.to_string()).or_insert(i);
    }
    m
}

fn synthetic_problem(domain: &pddl::Domain, objects: Vec<Typed>) -> pddl::Problem {
    pddl::Problem {
        name: Name {
            text: Sym::new("ctask"),
            span: domain.name.span,
        },
        span: domain.span,
        domain: Some(domain.name.clone()),
        requirements: None,
        objects,
        init: Vec::new(),
        init_values: Vec::new(),
        goal: None,
        metric: None,
        has_syntax_errors: false,
    }
}

impl Checker<'_> {
    pub(super) fn domain(&mut self, file: FileId, d: &ast::Domain, _span: Span) {
        let read = match &d.source {
            ast::DomainSource::Inline(s) => self.read_domain(file, s.range()),
            ast::DomainSource::File(lit) => match self.load_file(file, lit, "PDDL file") {
                // A file is read and lowered once, however many domains name it; what is
                // wrong in it is reported once, where it is.
                Some(id) => match self.pddl_files.get(&id) {
                    Some(r) => r.clone(),
                    None => {
                        let r = self.read_domain(id, 0..self.sources.get(id).text.len());
                        self.pddl_files.insert(id, r.clone());
                        r
                    }
                },
                None => {
                    self.push_domain(d, None, TaskSpans::default(), false, None);
                    return;
                }
            },
        };
        if !read.problems.is_empty() {
            self.name_problems
                .insert(d.name.span, read.problems.clone());
        }
        if read.ast.is_none() {
            self.push(
                Diagnostic::error(
                    crate::pddl::codes::MISSING_DOMAIN_OR_PROBLEM,
                    "no PDDL domain found",
                    d.name.span,
                )
                .with_hint("the block needs a `(define (domain NAME) …)` form"),
            );
        }
        self.push_domain(
            d,
            read.ast.clone(),
            read.spans.clone(),
            read.ok,
            read.lifted.clone(),
        );
    }

    /// Reads the PDDL text `range` of `pfile` into a domain and lowers it, reporting what
    /// is wrong with it (except a missing domain, which each domain item naming the text
    /// reports).
    fn read_domain(&mut self, pfile: FileId, range: std::ops::Range<usize>) -> Arc<ReadDomain> {
        let (items, ds) = {
            let text = &self.sources.get(pfile).text;
            parse_pddl(pfile, text, range)
        };
        for x in ds {
            self.push(x);
        }
        let mut domain = None;
        let mut problems = Vec::new();
        for it in items {
            match it {
                PddlItem::Domain(x) if domain.is_none() => domain = Some(x),
                PddlItem::Domain(x) => self.push(Diagnostic::warning(
                    crate::pddl::codes::EXTRA_DEFINITION,
                    "a further PDDL domain in this block is ignored: one `domain` item holds one PDDL domain",
                    x.name.span,
                )),
                PddlItem::Problem(x) => {
                    self.push(
                        Diagnostic::warning(
                            crate::pddl::codes::EXTRA_DEFINITION,
                            "a PDDL problem here is ignored: problems come from the world and the `plan … goal …` of a task",
                            x.name.span,
                        ),
                    );
                    if self.record_names {
                        problems.push(x);
                    }
                }
            }
        }
        let Some(domain) = domain else {
            return Arc::new(ReadDomain {
                ast: None,
                spans: TaskSpans::default(),
                ok: false,
                lifted: None,
                problems,
            });
        };
        let empty = Gd {
            kind: GdKind::And(Vec::new()),
            span: domain.name.span,
        };
        let problem = synthetic_problem(&domain, Vec::new());
        let lowered = lower_with_goal(&domain, &problem, Some(&empty));
        for x in lowered.diagnostics {
            self.push(x);
        }
        Arc::new(ReadDomain {
            ast: Some(domain),
            spans: lowered.spans,
            ok: lowered.task.is_some(),
            lifted: lowered.task,
            problems,
        })
    }

    fn push_domain(
        &mut self,
        d: &ast::Domain,
        ast: Option<pddl::Domain>,
        spans: TaskSpans,
        ok: bool,
        lifted: Option<ctask_strips::LiftedTask>,
    ) {
        let lifted =
            lifted.unwrap_or_else(|| ctask_strips::LiftedTask::new(d.name.text.as_str(), ""));
        let ntypes = lifted.types.len();
        let type_index = index_of(lifted.types.iter().map(|x| x.name.as_str()));
        let pred_index = index_of(lifted.predicates.iter().map(|x| x.name.as_str()));
        let action_index = index_of(lifted.actions.iter().map(|x| x.name.as_str()));
        self.model.domains.push(Domain {
            name: d.name.text.to_string(),
            span: d.name.span,
            lifted,
            binding: None,
        });
        self.domain_info.push(DomainInfo {
            ast,
            spans,
            ok,
            types: vec![EntityType::default(); ntypes],
            calls: Vec::new(),
            needs: Vec::new(),
            plans: Vec::new(),
            bind_span: None,
            type_index,
            pred_index,
            action_index,
            unions: FastMap::default(),
        });
    }

    pub(super) fn bind(&mut self, _file: FileId, b: &ast::Bind, span: Span) {
        let Some(def) = self.names.item(&b.domain.text) else {
            if self.diags_full() {
                self.count_dropped_error();
            } else if !self.broken.contains(b.domain.text.as_str()) {
                let similar = self.similar_name(&b.domain.text, &[DefKind::Domain], &[]);
                self.unknown(codes::UNKNOWN_NAME, "domain", &b.domain, similar.as_deref());
            }
            return;
        };
        if def.kind != DefKind::Domain {
            self.push(
                Diagnostic::error(
                    codes::WRONG_TYPE,
                    format!(
                        "`{}` is {}, not a domain",
                        b.domain.text,
                        def.kind.with_article()
                    ),
                    b.domain.span,
                )
                .with_label(self.item_span(def), "defined here"),
            );
            return;
        }
        let di = def.index;
        if let Some(first) = self.domain_info[di].bind_span {
            self.push(
                Diagnostic::error(
                    codes::DUPLICATE_BINDING,
                    format!("the domain `{}` is bound twice", b.domain.text),
                    b.domain.span,
                )
                .with_label(first, "first bound here"),
            );
            return;
        }
        self.domain_info[di].bind_span = Some(b.domain.span);
        if !self.domain_info[di].ok {
            // The domain has errors of its own; checking its binding would only echo them.
            return;
        }
        let lifted = self.model.domains[di].lifted.clone();
        let pspans = self.domain_info[di].spans.clone();
        let dname = b.domain.text.to_string();

        // Types: each PDDL type to selections of entities.
        let mut direct: Vec<Vec<Selector>> = vec![Vec::new(); lifted.types.len()];
        let mut direct_kinds: Vec<Vec<EntityKind>> = vec![Vec::new(); lifted.types.len()];
        let mut direct_classes: Vec<Vec<Arc<str>>> = vec![Vec::new(); lifted.types.len()];
        let mut type_span: Vec<Option<Span>> = vec![None; lifted.types.len()];
        for t in &b.types {
            let lower = t.pddl_type.text.to_ascii_lowercase();
            let found = self.domain_info[di].type_index.get(lower.as_str()).copied();
            let known = lifted.types.iter().map(|x| x.name.as_str());
            let Some(ti) =
                self.bound_slot(found, &t.pddl_type, "type", &dname, known, &mut type_span)
            else {
                continue;
            };
            for s in &t.selectors {
                match s {
                    ast::Selector::Name(n) => {
                        if let Some(k) = EntityKind::of(&n.text) {
                            direct[ti].push(Selector::Kind(k));
                            direct_kinds[ti].push(k);
                        } else if n.text == "entity" {
                            for k in EntityKind::ALL {
                                direct[ti].push(Selector::Kind(k));
                                direct_kinds[ti].push(k);
                            }
                        } else if self.names.class_kinds(&n.text).is_some() {
                            direct[ti].push(Selector::Class(n.text.to_string()));
                            direct_classes[ti].push(Arc::from(n.text.as_str()));
                        } else {
                            self.unknown_kind_or_class(
                                n,
                                &["object", "surface", "obstacle", "region", "entity"],
                            );
                        }
                    }
                    ast::Selector::Set(names, _) => {
                        let mut v = Vec::new();
                        for n in names {
                            match self.names.entity(&n.text) {
                                Some((k, _)) => {
                                    direct_kinds[ti].push(k);
                                    v.push(n.text.to_string());
                                }
                                None if self.diags_full() => self.count_dropped_error(),
                                None => {
                                    let similar = self
                                        .suggest(&n.text, self.names.entity_names())
                                        .map(str::to_string);
                                    self.unknown(
                                        codes::UNKNOWN_ENTITY,
                                        "entity",
                                        n,
                                        similar.as_deref(),
                                    );
                                }
                            }
                        }
                        direct[ti].push(Selector::Names(v));
                    }
                }
            }
        }
        // A type covers what is mapped into it and into its subtypes.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); lifted.types.len()];
        for (i, t) in lifted.types.iter().enumerate() {
            for p in &t.parents {
                children[p.idx()].push(i);
            }
        }
        let direct_ty: Vec<EntityType> = direct_kinds
            .into_iter()
            .zip(direct_classes)
            .map(|(mut kinds, classes)| {
                kinds.sort_by_key(|k| *k as u8);
                kinds.dedup();
                EntityType {
                    kinds,
                    classes: Classes::new(classes),
                }
            })
            .collect();
        let Some(covered) =
            super::cover::covered_types(&children, &direct_ty, &mut self.cover_budget)
        else {
            self.cover_budget_out(Some(b.domain.span));
            self.domain_info[di].ok = false;
            return;
        };
        for (i, t) in lifted.types.iter().enumerate() {
            let is_leaf = children[i].is_empty();
            let object_only = i == OBJECT_TYPE.idx() && lifted.types.len() > 1;
            if is_leaf && !object_only && direct[i].is_empty() {
                let mut d = Diagnostic::error(
                    codes::UNBOUND_TYPE,
                    format!(
                        "the binding of `{dname}` maps no entities to the PDDL type `{}`",
                        t.name
                    ),
                    b.domain.span,
                )
                .with_hint(format!(
                    "add `type {} = object` (or a class, or `{{a, b}}`) to the binding",
                    t.name
                ));
                // A class or kind of the type's name is most likely what it means.
                let selector = if self.names.class_names().any(|c| c == t.name)
                    || ["surface", "obstacle", "region"].contains(&t.name.as_str())
                {
                    t.name.as_str()
                } else {
                    "object"
                };
                let line = format!("type {} = {selector}", t.name);
                if let Some(fix) = self.binding_lines(span, &[line]) {
                    d.fixes.push(fix);
                }
                if let Some(Some(s)) = pspans.types.get(i) {
                    d = d.with_label(*s, "declared here");
                }
                self.push(d);
            }
        }
        self.domain_info[di].types = covered;

        // Predicates.
        let mut preds: Vec<Option<PredicateBinding>> = vec![None; lifted.predicates.len()];
        let mut pred_span: Vec<Option<Span>> = vec![None; lifted.predicates.len()];
        for p in &b.predicates {
            let lower = p.name.text.to_ascii_lowercase();
            let found = self.domain_info[di].pred_index.get(lower.as_str()).copied();
            let known = lifted.predicates.iter().map(|x| x.name.as_str());
            let Some(pi) =
                self.bound_slot(found, &p.name, "predicate", &dname, known, &mut pred_span)
            else {
                continue;
            };
            let decl = &lifted.predicates[pi];
            let params = self.placeholders(
                &p.params,
                p.params_span,
                &decl.params,
                di,
                &lower,
                pspans.predicates.get(pi).copied(),
            );
            let mut ctx = Ctx::new(params.clone(), &self.names);
            ctx.binding = true;
            let cond = self.cond(&p.body, &params, Some(&mut ctx));
            preds[pi] = Some(PredicateBinding {
                pred: PredId::from_idx(pi),
                params,
                cond,
                span: p.span,
            });
        }
        // Actions.
        let mut acts: Vec<Option<ActionBinding>> = vec![None; lifted.actions.len()];
        let mut act_span: Vec<Option<Span>> = vec![None; lifted.actions.len()];
        let mut calls = Vec::new();
        let mut needs = Vec::new();
        let mut plans = Vec::new();
        for a in &b.actions {
            let lower = a.name.text.to_ascii_lowercase();
            let found = self.domain_info[di]
                .action_index
                .get(lower.as_str())
                .copied();
            let known = lifted.actions.iter().map(|x| x.name.as_str());
            let Some(ai) = self.bound_slot(found, &a.name, "action", &dname, known, &mut act_span)
            else {
                continue;
            };
            let decl = &lifted.actions[ai];
            let ptypes: Vec<Vec<TypeId>> = decl.params().iter().map(|v| v.types.clone()).collect();
            let params = self.placeholders(
                &a.params,
                a.params_span,
                &ptypes,
                di,
                &lower,
                pspans.actions.get(ai).copied(),
            );
            let mut ctx = Ctx::new(params.clone(), &self.names);
            ctx.binding = true;
            let body = self.expr(&a.body, &mut ctx);
            calls.extend(ctx.calls);
            needs.extend(ctx.needs);
            plans.extend(ctx.plans);
            let cost = a.cost.as_ref().and_then(|c| {
                let e = self.cost_expr(c, &params, &lower);
                if !decl.cost.is_empty() {
                    self.push(
                        Diagnostic::warning(
                            codes::COST_OVERRIDDEN,
                            format!(
                                "this cost replaces the `increase (total-cost) …` of the PDDL action `{lower}`"
                            ),
                            c.span(),
                        )
                        .with_hint("the binding's cost is the one the planner counts; remove one of the two"),
                    );
                }
                e
            });
            acts[ai] = Some(ActionBinding {
                action: ctask_strips::ActionId::from_idx(ai),
                params,
                body,
                cost,
                span: a.span,
            });
        }
        let unbound_preds: Vec<usize> = (0..preds.len()).filter(|i| preds[*i].is_none()).collect();
        let unbound_acts: Vec<usize> = (0..acts.len()).filter(|i| acts[*i].is_none()).collect();
        for (list, what, code, names, decl_spans) in [
            (
                &unbound_preds,
                "predicate",
                codes::UNBOUND_PREDICATE,
                lifted
                    .predicates
                    .iter()
                    .map(|p| p.name.clone())
                    .collect::<Vec<_>>(),
                &pspans.predicates,
            ),
            (
                &unbound_acts,
                "action",
                codes::UNBOUND_ACTION,
                lifted
                    .actions
                    .iter()
                    .map(|p| p.name.clone())
                    .collect::<Vec<_>>(),
                &pspans.actions,
            ),
        ] {
            if list.is_empty() {
                continue;
            }
            let shown: Vec<String> = list.iter().map(|i| format!("`{}`", names[*i])).collect();
            let mut d = Diagnostic::error(
                code,
                format!(
                    "the binding of `{dname}` leaves the {what}{} {} unbound",
                    if list.len() > 1 { "s" } else { "" },
                    shown.join(", ")
                ),
                b.domain.span,
            )
            .with_hint(if what == "predicate" {
                format!("add `predicate {}(…) = CONDITION`", names[list[0]])
            } else {
                format!("add `action {}(…) -> ACTION`", names[list[0]])
            });
            // The fix binds each name to a placeholder that checks (`true`, an empty
            // sequence), for the author to replace.
            let lines: Option<Vec<String>> = list
                .iter()
                .map(|&i| {
                    let name = &names[i];
                    let pddl_params: Vec<String> = if what == "predicate" {
                        self.domain_info[di]
                            .ast
                            .as_ref()
                            .and_then(|a| {
                                a.predicates.iter().find(|p| p.name.text.as_str() == name)
                            })
                            .map(|p| p.params.iter().map(|t| t.name.text.to_string()).collect())
                            .unwrap_or_else(|| {
                                vec![String::new(); lifted.predicates[i].params.len()]
                            })
                    } else {
                        lifted.actions[i]
                            .params()
                            .iter()
                            .map(|v| v.name.clone())
                            .collect()
                    };
                    let params = placeholder_names(&pddl_params).join(", ");
                    is_binding_name(name).then(|| {
                        if what == "predicate" {
                            format!("predicate {name}({params}) = true")
                        } else {
                            format!("action {name}({params}) -> sequence {{}}")
                        }
                    })
                })
                .collect();
            if let Some(fix) = lines.and_then(|l| self.binding_lines(span, &l)) {
                d.fixes.push(fix);
            }
            for i in list.iter().take(4) {
                if let Some(s) = decl_spans.get(*i) {
                    d = d.with_label(*s, "declared here");
                }
            }
            self.push(d);
        }
        let binding = Binding {
            span,
            types: direct,
            predicates: preds.into_iter().flatten().collect(),
            actions: acts.into_iter().flatten().collect(),
        };
        self.model.domains[di].binding = Some(binding);
        let info = &mut self.domain_info[di];
        info.calls = calls;
        info.needs = needs;
        info.plans = plans;
    }

    /// The `cost` of a bound action: numbers and built-in measures of the placeholders,
    /// with `+ - * /`. Every error is reported; `None` when there was one.
    fn cost_expr(&mut self, c: &ast::CostExpr, params: &[Param], action: &str) -> Option<CostExpr> {
        Some(match c {
            ast::CostExpr::Number(n) => CostExpr::Const(self.length(n)),
            ast::CostExpr::Binary { op, lhs, rhs, .. } => {
                let (l, r) = (
                    self.cost_expr(lhs, params, action),
                    self.cost_expr(rhs, params, action),
                );
                CostExpr::Binary {
                    op: *op,
                    lhs: Box::new(l?),
                    rhs: Box::new(r?),
                }
            }
            ast::CostExpr::Name(n) => {
                let what = if params.iter().any(|p| p.name == n.text.as_str()) {
                    "a placeholder of the action, an entity"
                } else {
                    "a name"
                };
                self.push(
                    Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!("a cost is a number, but `{}` is {what}", n.text),
                        n.span,
                    )
                    .with_hint("measure it: `distance(a, b)`, `height_above(a, b)`"),
                );
                return None;
            }
            ast::CostExpr::Call {
                name,
                args,
                args_span,
                span,
            } => {
                let measures = super::builtins::BUILTIN_PREDICATES
                    .iter()
                    .filter(|b| b.measure);
                let Some(b) = super::builtins::predicate(&name.text) else {
                    self.unknown_in(
                        codes::UNKNOWN_NAME,
                        "a cost",
                        "measure",
                        name,
                        measures.map(|b| b.name),
                    );
                    return None;
                };
                if !b.measure {
                    self.push(
                        Diagnostic::error(
                            codes::WRONG_VALUE,
                            format!(
                                "`{}` is true or false, not a number, so it cannot be a cost",
                                b.name
                            ),
                            *span,
                        )
                        .with_hint("a cost uses measures such as `distance(a, b)`"),
                    );
                    return None;
                }
                if args.len() != b.params.len() {
                    self.push(Diagnostic::error(
                        codes::WRONG_ARITY,
                        format!(
                            "`{}` takes {}, but {} {} given",
                            b.name,
                            super::values::count(b.params.len(), "argument"),
                            args.len(),
                            super::values::is_are(args.len())
                        ),
                        *args_span,
                    ));
                    return None;
                }
                let mut ids = Vec::with_capacity(args.len());
                for a in args {
                    let found = match a {
                        ast::CostExpr::Name(n) => params
                            .iter()
                            .position(|p| p.name == n.text.as_str())
                            .ok_or(n),
                        _ => {
                            self.push(Diagnostic::error(
                                codes::WRONG_VALUE,
                                format!(
                                    "an argument of `{}` in a cost is a placeholder of `{action}`",
                                    b.name
                                ),
                                a.span(),
                            ));
                            return None;
                        }
                    };
                    match found {
                        Ok(i) => ids.push(ParamId::from_idx(i)),
                        Err(n) => {
                            let names: Vec<String> =
                                params.iter().map(|p| format!("`{}`", p.name)).collect();
                            let mut d = Diagnostic::error(
                                codes::UNKNOWN_NAME,
                                format!(
                                    "`{}` is not a placeholder of the action `{action}`",
                                    n.text
                                ),
                                n.span,
                            )
                            .with_hint(if names.is_empty() {
                                format!("`{action}` has no placeholders to measure")
                            } else {
                                format!("a cost measures the placeholders {}", names.join(", "))
                            });
                            if let Some(s) =
                                self.suggest(&n.text, params.iter().map(|p| p.name.as_str()))
                            {
                                d = d.with_suggestion(n.span, s);
                            }
                            self.push(d);
                            return None;
                        }
                    }
                }
                CostExpr::Measure {
                    measure: b.name,
                    args: ids,
                }
            }
        })
    }

    /// The slot of a bound PDDL name (a type, predicate or action of the domain `dname`),
    /// where `found` says the domain has it. A name the domain lacks, or one bound twice, is
    /// reported and has none.
    fn bound_slot<'c>(
        &mut self,
        found: Option<usize>,
        name: &ast::Ident,
        what: &str,
        dname: &str,
        known: impl IntoIterator<Item = &'c str>,
        bound: &mut [Option<Span>],
    ) -> Option<usize> {
        let Some(i) = found else {
            let container = format!("the domain `{dname}`");
            self.unknown_in(codes::UNKNOWN_PDDL_NAME, &container, what, name, known);
            return None;
        };
        if let Some(first) = bound[i] {
            let lower = name.text.to_ascii_lowercase();
            self.push(
                Diagnostic::error(
                    codes::DUPLICATE,
                    format!("the {what} `{lower}` is bound twice"),
                    name.span,
                )
                .with_label(first, "first bound here"),
            );
            return None;
        }
        bound[i] = Some(name.span);
        Some(i)
    }

    /// The parameters of a bound predicate or action: one placeholder per PDDL parameter,
    /// typed by what the binding maps into the parameter's types.
    #[allow(clippy::too_many_arguments)]
    fn placeholders(
        &mut self,
        names: &[ast::Ident],
        span: Span,
        types: &[Vec<TypeId>],
        di: usize,
        pddl_name: &str,
        decl: Option<Span>,
    ) -> Vec<Param> {
        if names.len() != types.len() {
            let mut d = Diagnostic::error(
                codes::WRONG_ARITY,
                format!(
                    "`{pddl_name}` has {} parameter{} in the domain, but {} {} written here",
                    types.len(),
                    if types.len() == 1 { "" } else { "s" },
                    names.len(),
                    if names.len() == 1 { "is" } else { "are" }
                ),
                span,
            );
            if let Some(s) = decl {
                d = d.with_label(s, "declared here");
            }
            self.push(d);
        }
        let mut out: Vec<Param> = Vec::new();
        for (i, n) in names.iter().enumerate() {
            if self.repeated_local(n.span).is_some() {
                self.push(Diagnostic::error(
                    codes::DUPLICATE,
                    format!("the placeholder `{}` is written twice", n.text),
                    n.span,
                ));
            }
            let ty = types
                .get(i)
                .map(|t| self.pddl_param_type(di, t))
                .unwrap_or_else(EntityType::any);
            out.push(Param {
                name: n.text.to_string(),
                ty,
                span: n.span,
            });
        }
        out
    }

    /// What a PDDL parameter of the `either` types `types` of domain `di` accepts: what
    /// its binding maps into any of them. A union of several is built once per domain and
    /// list, from [`super::cover::COVER_BUDGET`]; past that it is reported (C0907, once)
    /// and the first type's stands in.
    pub(super) fn pddl_param_type(&mut self, di: usize, types: &[TypeId]) -> EntityType {
        let info = &self.domain_info[di];
        let of = |t: &TypeId| info.types.get(t.idx()).cloned().unwrap_or_default();
        match types {
            [] => return EntityType::default(),
            [t] => return of(t),
            _ => {}
        }
        if let Some(u) = info.unions.get(types) {
            return u.clone();
        }
        let parts: Vec<EntityType> = types.iter().map(of).collect();
        let mut kinds: Vec<EntityKind> =
            parts.iter().flat_map(|p| p.kinds.iter().copied()).collect();
        kinds.sort_by_key(|k| *k as u8);
        kinds.dedup();
        let merged = super::cover::merge(
            parts.iter().map(|p| &p.classes).collect(),
            &mut self.cover_budget,
        );
        let u = match merged {
            Some(classes) => EntityType { kinds, classes },
            None => {
                self.cover_budget_out(self.domain_info[di].bind_span);
                parts[0].clone()
            }
        };
        self.domain_info[di]
            .unions
            .insert(types.to_vec(), u.clone());
        u
    }

    /// Reports, once per check, that the covered sets of PDDL types ran out of budget.
    pub(super) fn cover_budget_out(&mut self, at: Option<Span>) {
        if std::mem::replace(&mut self.cover_budget_reported, true) {
            return;
        }
        let Some(at) = at else { return };
        self.push(
            Diagnostic::error(
                codes::TOO_MANY_COVERED,
                format!(
                    "the PDDL types of the bindings cover more entity classes than one check holds ({} in all, each type counting every class of its subtypes)",
                    super::cover::COVER_BUDGET
                ),
                at,
            )
            .with_hint("a type covers the classes its `type` line names and those of all its subtypes; a long chain of subtypes that each name classes of their own covers many"),
        );
    }

    /// Reports what reading the goal of a `plan` expression found, and records the plan.
    pub(super) fn plan_expr(
        &mut self,
        domain: &ast::Ident,
        goal: &Arc<ast::PlanGoal>,
    ) -> Option<PlanId> {
        let def = self.lookup(domain, &[DefKind::Domain], "domain", &[])?;
        for d in &goal.diags {
            self.push(d.clone());
        }
        let id = PlanId::from_idx(self.model.plans.len());
        self.model.plans.push(Plan {
            domain: DomainId::from_idx(def.index),
            goal_span: goal.span,
        });
        self.plan_goals
            .push(goal.diags.is_empty().then(|| Arc::clone(goal)));
        self.plan_refs.push(domain.span);
        Some(id)
    }

    /// Every plan must name a bound domain.
    pub(super) fn check_plans_bound(&mut self) {
        for (i, p) in self.model.plans.iter().enumerate() {
            let di = p.domain.idx();
            if self.domain_info[di].bind_span.is_none() {
                let name = self.model.domains[di].name.clone();
                let d = Diagnostic::error(
                    codes::DOMAIN_NOT_BOUND,
                    format!("the domain `{name}` has no binding, so it cannot plan"),
                    self.plan_refs[i],
                )
                .with_label(self.model.domains[di].span, "the domain")
                .with_hint(format!(
                    "add `bind {name} {{ type … predicate … action … }}`"
                ));
                self.diags.push(d);
            }
        }
    }

    /// Which type the binding of domain `di` maps each entity into, built at its first plan
    /// instance (bindings are complete by then): each instance looks up every entity of
    /// its world, and a domain may have thousands of types, a selection thousands of names.
    fn type_selections(&mut self, di: usize) -> Option<Arc<TypeSelections>> {
        if let Some(s) = self.type_selections.get(&di) {
            return Some(s.clone());
        }
        let binding = self.model.domains[di].binding.as_ref()?;
        let s = Arc::new(TypeSelections::of(&binding.types));
        self.type_selections.insert(di, s.clone());
        Some(s)
    }

    /// Lowers a plan against one world: the world's entities become the problem's objects.
    /// An instance counts against [`PLAN_BUDGET`] its domain's types, actions and
    /// predicates, its objects, and one unit per [`FORMULA_BYTES`] of the domain's and the
    /// goal's text.
    pub(super) fn plan_instance(
        &mut self,
        plan: PlanId,
        scene: &Scene,
        reported: &mut FastSet<(&'static str, Span)>,
    ) -> Option<PlanInstance> {
        let di = self.model.plans[plan.idx()].domain.idx();
        let selects = self.type_selections(di)?;
        let info = &self.domain_info[di];
        if !info.ok || info.bind_span.is_none() {
            return None;
        }
        // A goal that did not read cleanly has no instance, and spends none of the budget.
        self.plan_goals[plan.idx()].as_ref()?;
        let ast = info.ast.as_ref()?;
        let binding_span = self.model.domains[di].binding.as_ref()?.span;
        // Each instance holds its domain lowered anew: many tasks planning over a large
        // domain would otherwise build gigabytes.
        let size = {
            let l = &self.model.domains[di].lifted;
            let objects: usize = scene.entities.iter().map(|e| 1 + e.name.len() / 64).sum();
            // The formulas, by their text: lowering them again is most of an instance of a
            // domain with long preconditions, or of a long goal.
            let text = ast.span.len()
                + self.plan_goals[plan.idx()]
                    .as_ref()
                    .map_or(0, |g| g.span.len());
            l.types.len() + l.actions.len() + l.predicates.len() + objects + text / FORMULA_BYTES
        };
        if size > self.plan_budget {
            if !std::mem::replace(&mut self.plan_budget_reported, true) {
                self.diags.push(
                    Diagnostic::error(
                        codes::TOO_MANY_PLANS,
                        format!(
                            "the `plan`s of this check's tasks exceed {PLAN_BUDGET} units in all (PDDL types, actions, predicates, objects, and formula text); this one and the later ones are not instantiated"
                        ),
                        self.model.plans[plan.idx()].goal_span,
                    )
                    .with_hint("share one task (or an action calling `plan`) among the goals"),
                );
            }
            return None;
        }
        self.plan_budget -= size;
        let lifted = &self.model.domains[di].lifted;
        let mut objects = Vec::new();
        let mut seen: FastMap<String, Span> = FastMap::default();
        // Each entity's first index by its name in lower case, as PDDL reads names.
        let mut by_name: FastMap<String, usize> = FastMap::default();
        for (i, e) in scene.entities.iter().enumerate() {
            let lower = e.name.to_ascii_lowercase();
            by_name.entry(lower.clone()).or_insert(i);
            // The first PDDL type (in declaration order) whose binding selects the entity.
            let Some(ti) = selects.type_of(e) else {
                continue;
            };
            if let Some(first) = seen.get(&lower) {
                let key = (codes::DUPLICATE, e.span);
                if reported.insert(key) {
                    self.diags.push(
                        Diagnostic::error(
                            codes::DUPLICATE,
                            format!(
                                "`{}` names the same PDDL object as another entity (PDDL ignores case)",
                                e.name
                            ),
                            e.span,
                        )
                        .with_label(*first, "the other entity"),
                    );
                }
                continue;
            }
            seen.insert(lower.clone(), e.span);
            objects.push(Typed {
                name: Name {
                    text: Sym::new(&lower),
                    span: e.span,
                },
                ty: TypeSpec::Name(Name {
                    text: Sym::new(&lifted.types[ti].name),
                    span: binding_span,
                }),
            });
        }
        // The goal is read where it is, not copied into the problem: a long goal is most of
        // an instance, and several tasks may share the plan.
        let goal = self.plan_goals[plan.idx()].clone()?;
        let problem = synthetic_problem(ast, objects);
        let lowered = lower_with_goal(ast, &problem, Some(&goal.gd));
        for d in lowered.diagnostics {
            // Domain diagnostics were reported when the domain was checked; report the
            // goal's once even when several tasks share the plan.
            if d.span.file == ast.span.file
                && d.span.start >= ast.span.start
                && d.span.end <= ast.span.end
            {
                continue;
            }
            if reported.insert((d.code, d.span)) {
                self.diags.push(d);
            }
        }
        let task = lowered.task?;
        let entities = task
            .objects
            .iter()
            .map(|o| {
                by_name
                    .get(o.name.to_ascii_lowercase().as_str())
                    .map(|&i| EntityId::from_idx(i))
            })
            .collect();
        Some(PlanInstance {
            plan,
            task,
            entities,
        })
    }
}

impl Checker<'_> {
    /// A fix that adds `lines` at the end of the binding whose item is `span` (which ends
    /// with its `}`), indented like the binding's first line.
    fn binding_lines(&self, span: Span, lines: &[String]) -> Option<ctask_syntax::Fix> {
        let text = &self.sources.get(span.file).text;
        let close = (span.end as usize).checked_sub(1)?;
        if text.as_bytes().get(close) != Some(&b'}') {
            return None;
        }
        let open = span.start as usize + text.get(span.start as usize..close)?.find('{')?;
        let inner = &text[open + 1..close];
        let indent = inner
            .lines()
            .skip(1)
            .find(|l| !l.trim().is_empty())
            .map(|l| &l[..l.len() - l.trim_start().len()])
            .unwrap_or("  ");
        let line_start = text[..close].rfind('\n').map_or(0, |i| i + 1);
        let body: String = lines.iter().map(|l| format!("{indent}{l}\n")).collect();
        // When the `}` starts its line the lines go before it; otherwise the `}` moves to a
        // line of its own after them.
        let (at, new) = if text[line_start..close].trim().is_empty() {
            (line_start, body)
        } else {
            let at = text[..close].trim_end().len();
            (at, format!("\n{body}"))
        };
        let title = match lines {
            [one] => format!("Add `{one}` to the binding"),
            _ => format!("Add {} lines to the binding", lines.len()),
        };
        Some(ctask_syntax::Fix {
            title,
            edits: vec![ctask_syntax::Edit {
                span: Span::new(span.file, at, at),
                text: new,
            }],
        })
    }
}

/// Whether `name` can be written as a name in a binding (`.ctask` names, item keywords
/// excluded).
fn is_binding_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        && !name.ends_with('-')
        && !name.contains("--")
        && !ctask_syntax::ctask::ITEM_KEYWORDS.contains(&name)
}

/// Placeholder names for the PDDL parameters `pddl` (`?x` or empty when unknown): the PDDL
/// name without its `?` where a binding can use it and it is not taken, else `x1`, `x2`, ….
fn placeholder_names(pddl: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(pddl.len());
    for (i, p) in pddl.iter().enumerate() {
        let bare = p.trim_start_matches('?');
        let name = if is_binding_name(bare) && !out.iter().any(|o| o == bare) {
            bare.to_string()
        } else {
            format!("x{}", i + 1)
        };
        out.push(name);
    }
    out
}
