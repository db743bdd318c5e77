//! Action expressions, conditions, automata, tasks, and the call-graph checks (cycles, per
//! task world requirements).

use ctask_index::cmp::CmpOp;
use ctask_syntax::pddl::hash::{FastMap, FastSet};

use ctask_syntax::ctask::ast;
use ctask_syntax::{Diagnostic, FileId, Span};

use super::builtins::{self, OptionKind};
use super::names::{DefId, Names};
use super::values::Quantity;
use super::{Checker, DefKind, Need, codes};
use crate::model::*;

/// The context of one body being lowered: its parameters, and what it reaches outside
/// itself.
pub(crate) struct Ctx {
    /// Shared, so that a condition inside the body (a guard, `until`) can take them while
    /// the context is borrowed, without a copy each time.
    pub params: std::rc::Rc<[Param]>,
    /// The definition of the first parameter in the table of names, whose parameters
    /// follow it in order: a use of a parameter is found by what the table resolved it to.
    first_param: Option<DefId>,
    /// True inside a binding, where kind mismatches are binding errors (C0404).
    pub binding: bool,
    pub in_guard: bool,
    /// True while a condition is lowered: an `any` there is an error.
    in_condition: bool,
    pub calls: Vec<(ActionId, Span)>,
    pub needs: Vec<(Need, Span)>,
    pub plans: Vec<PlanId>,
    pub traverses: Vec<Span>,
    /// The `predicate` definitions the body's conditions use.
    pub preds: Vec<PredicateId>,
    /// The names bound by the quantifiers and `any … where` filters around the condition
    /// being lowered, innermost last: each is the parameter after the definition's own
    /// (`params` holds them at its end while they are in scope).
    bound: Vec<DefId>,
}

impl Ctx {
    /// The context of a body with `params`; `names` is the check's table of names, where
    /// their definitions are.
    pub fn new(params: Vec<Param>, names: &Names) -> Self {
        let first_param = params.first().and_then(|p| names.def_at(p.span));
        Ctx {
            params: params.into(),
            first_param,
            binding: false,
            in_guard: false,
            in_condition: false,
            calls: Vec::new(),
            needs: Vec::new(),
            plans: Vec::new(),
            traverses: Vec::new(),
            preds: Vec::new(),
            bound: Vec::new(),
        }
    }

    /// Runs `f` with `param` bound to `def`, the name defined at its span (a quantifier's
    /// variable), as the parameter after those in scope; returns the parameter's index and
    /// what `f` returned.
    fn binding<T>(
        &mut self,
        param: Param,
        def: Option<DefId>,
        f: impl FnOnce(&mut Self) -> T,
    ) -> (usize, T) {
        let index = self.params.len();
        let saved = self.params.clone();
        let mut params = saved.to_vec();
        params.push(param);
        self.params = params.into();
        if let Some(d) = def {
            self.bound.push(d);
        }
        let out = f(self);
        if def.is_some() {
            self.bound.pop();
        }
        self.params = saved;
        (index, out)
    }

    /// The index of the parameter the name `name` refers to, as the table of names
    /// resolved its use (the first, if it is declared twice).
    pub fn param(&self, name: &ast::Ident, names: &Names) -> Option<usize> {
        let d = names.use_at(name.span)?;
        if let Some(k) = self.bound.iter().rposition(|b| *b == d) {
            return Some(self.params.len() - self.bound.len() + k);
        }
        let first = self.first_param?;
        let i = d.idx().checked_sub(first.idx())?;
        (self.params.get(i)?.span == names.def(d).name_span).then_some(i)
    }
}

const PRED_KINDS: &[DefKind] = &[DefKind::Predicate, DefKind::Fact, DefKind::ExternPredicate];

impl Checker<'_> {
    pub(super) fn finish_ctx(&mut self, mut ctx: Ctx, ai: usize) {
        // Each callee once, at its first call: what the call graph's walks (cycles,
        // reachability) need, and a generated body may call one action a million times.
        self.bodies_done += 1;
        let (marks, body) = (&mut self.call_marks, self.bodies_done);
        ctx.calls.retain(|(a, _)| {
            if marks.len() <= a.idx() {
                marks.resize(a.idx() + 1, 0);
            }
            std::mem::replace(&mut marks[a.idx()], body) != body
        });
        ctx.calls.shrink_to_fit();
        self.calls[ai] = ctx.calls;
        self.needs[ai] = ctx.needs;
        self.plans_in[ai] = ctx.plans;
        self.traverses[ai] = ctx.traverses;
        self.preds_in[ai] = ctx.preds;
    }

    fn type_error_code(ctx: &Ctx) -> &'static str {
        if ctx.binding {
            codes::BINDING_TYPE_MISMATCH
        } else {
            codes::WRONG_TYPE
        }
    }

    /// An entity argument: a parameter, a world entity, or `any CLASS`. `what_of` names the
    /// slot for a report; it is only called when there is one.
    fn term(
        &mut self,
        v: &ast::Value,
        want: &EntityType,
        ctx: &mut Ctx,
        what_of: &dyn Fn() -> String,
    ) -> Term {
        match v {
            ast::Value::Path(p) => self.term_path(p, want, ctx, what_of),
            ast::Value::Any(any, span) => {
                let sel = &any.kind;
                if ctx.in_condition {
                    self.error_with(|| {
                        Diagnostic::error(
                            codes::WRONG_VALUE,
                            format!(
                                "`any` chooses among an action's arguments; it cannot stand for {}",
                                what_of()
                            ),
                            *span,
                        )
                        .with_hint(format!(
                            "in a condition, say `exists x: {0} . …` or `forall x: {0} . …`",
                            sel.text
                        ))
                    });
                    return Term::Entity(String::new());
                }
                let Some((selector, ty)) = self.selector(sel) else {
                    return Term::Any(Selector::Names(Vec::new()));
                };
                if !self.type_fits(&ty, want) {
                    let code = Self::type_error_code(ctx);
                    self.error_with(|| {
                        Diagnostic::error(
                            code,
                            format!(
                                "`any {}` does not fit {}, which takes {}",
                                sel.text,
                                what_of(),
                                want.describe()
                            ),
                            *span,
                        )
                    });
                }
                let Some(filter) = &any.filter else {
                    return Term::Any(selector);
                };
                let param = Param {
                    name: sel.text.as_str().to_owned(),
                    ty,
                    span: sel.span,
                };
                let def = self.names.def_at(sel.span);
                let (var, cond) = ctx.binding(param, def, |ctx| self.cond_in(filter, ctx));
                Term::AnyWhere(Box::new(Filtered {
                    selector,
                    var: ParamId::from_idx(var),
                    cond,
                }))
            }
            other => {
                self.error_with(|| {
                    Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!(
                            "expected an entity for {}, found {}",
                            what_of(),
                            other.describe()
                        ),
                        other.span(),
                    )
                });
                Term::Entity(String::new())
            }
        }
    }

    /// [`Self::term`] of a name.
    fn term_path(
        &mut self,
        path: &ast::Path,
        want: &EntityType,
        ctx: &mut Ctx,
        what_of: &dyn Fn() -> String,
    ) -> Term {
        if path.parts().len() > 1 {
            self.error_with(|| {
                Diagnostic::error(
                    codes::WRONG_VALUE,
                    format!("expected an entity for {}, found a path", what_of()),
                    path.span(),
                )
                .with_hint("`.top` and the like name frames, which only `tsr` and `pose … in` take")
            });
        }
        let name = path.head();
        if let Some(i) = ctx.param(name, &self.names) {
            let param = &ctx.params[i];
            if !self.type_fits(&param.ty, want) {
                let pty = param.ty.clone();
                let pspan = param.span;
                let code = Self::type_error_code(ctx);
                let binding = ctx.binding;
                self.error_with(|| {
                    let d = Diagnostic::error(
                        code,
                        format!(
                            "`{}` is declared `{}`, but {} takes {}",
                            name.text,
                            pty.describe(),
                            what_of(),
                            want.describe()
                        ),
                        name.span,
                    )
                    .with_label(pspan, "the parameter is declared here");
                    if binding {
                        d.with_hint("the PDDL parameter's type is mapped to these kinds by the binding's `type` lines")
                    } else {
                        d
                    }
                });
            }
            return Term::Param(ParamId::from_idx(i));
        }
        if let Some((k, class)) = self.names.entity(&name.text) {
            if !want.admits_kind(k, class) {
                let class = class.map(str::to_owned);
                let code = Self::type_error_code(ctx);
                self.error_with(|| {
                    Diagnostic::error(
                        code,
                        format!(
                            "`{}` is {}, but {} takes {}",
                            name.text,
                            entity_phrase(k, class.as_deref()),
                            what_of(),
                            want.describe()
                        ),
                        name.span,
                    )
                });
            }
            ctx.needs.push((Need::Entity(name.text.clone()), name.span));
            return Term::Entity(name.text.as_str().to_owned());
        }
        if self.diags_full() {
            self.count_dropped_error();
            return Term::Entity(name.text.as_str().to_owned());
        }
        let similar = self
            .suggest(
                &name.text,
                ctx.params
                    .iter()
                    .map(|p| p.name.as_str())
                    .chain(self.names.entity_names()),
            )
            .map(str::to_string);
        self.unknown(
            codes::UNKNOWN_ENTITY,
            "entity or parameter",
            name,
            similar.as_deref(),
        );
        Term::Entity(name.text.as_str().to_owned())
    }

    fn frame(&mut self, p: &ast::Path, ctx: &mut Ctx) -> Frame {
        if p.parts().len() == 1 && p.head().text == "world" {
            return Frame::World;
        }
        let head = ast::Path::name(p.head().clone());
        let term = self.term_path(&head, &EntityType::any(), ctx, &|| "a frame".into());
        let anchor = match p.parts().get(1) {
            None => Anchor::Centre,
            Some(a) => match a.text.as_str() {
                "top" => Anchor::Top,
                "bottom" => Anchor::Bottom,
                "centre" | "center" => Anchor::Centre,
                _ => {
                    self.unknown(
                        codes::UNKNOWN_FIELD,
                        "frame anchor",
                        a,
                        ["top", "bottom", "centre"],
                    );
                    Anchor::Centre
                }
            },
        };
        if p.parts().len() > 2 {
            self.error(
                codes::WRONG_VALUE,
                "a frame is `ENTITY` or `ENTITY.ANCHOR`",
                p.span(),
            );
        }
        Frame::Entity(term, anchor)
    }

    fn need_group(&mut self, g: &ast::Ident, ctx: &mut Ctx) {
        if !self.names.is_group(&g.text) {
            if self.diags_full() {
                self.count_dropped_error();
                return;
            }
            let cands: Vec<String> = self.names.group_names().map(String::from).collect();
            self.unknown(
                codes::UNKNOWN_ROBOT_PART,
                "joint group",
                g,
                cands.iter().map(String::as_str),
            );
            return;
        }
        ctx.needs.push((Need::Group(g.text.clone()), g.span));
    }

    fn need_hand(&mut self, h: &ast::Ident, ctx: &mut Ctx) {
        if !self.names.is_hand(&h.text) {
            if self.diags_full() {
                self.count_dropped_error();
                return;
            }
            let cands: Vec<String> = self.names.hand_names().map(String::from).collect();
            self.unknown(
                codes::UNKNOWN_ROBOT_PART,
                "hand",
                h,
                cands.iter().map(String::as_str),
            );
            return;
        }
        ctx.needs.push((Need::Hand(h.text.clone()), h.span));
    }

    fn planning(
        &mut self,
        opts: &ast::Opts,
        default_planner: &str,
        takes_count: bool,
        constrained: bool,
        at: Span,
    ) -> Planning {
        let mut planner = default_planner.to_string();
        if let Some(v) = &opts.via {
            planner = v.text.as_str().to_owned();
            match builtins::planner(&v.text) {
                Some(b) => {
                    if constrained && !b.constrained {
                        self.push(
                            Diagnostic::warning(
                                codes::PLANNER_MISMATCH,
                                format!(
                                    "`{}` cannot keep the hand inside a task space region",
                                    v.text
                                ),
                                v.span,
                            )
                            .with_hint("use `via cbirrt` (or a constrained planner registered with `extern planner`)"),
                        );
                    }
                }
                None => {
                    let extra: Vec<&str> =
                        builtins::BUILTIN_PLANNERS.iter().map(|p| p.name).collect();
                    let _ = self.lookup(v, &[DefKind::ExternPlanner], "planner", &extra);
                }
            }
        }
        let budget = opts.budget.map(|n| {
            let s = self.quantity(&n, Quantity::Duration);
            if s <= 0.0 {
                self.error(codes::OUT_OF_RANGE, "a budget must be positive", n.span);
            }
            s
        });
        let mut count = builtins::DEFAULT_COUNT;
        if let Some(n) = &opts.count {
            if !takes_count {
                self.push(Diagnostic::warning(
                    codes::UNKNOWN_FIELD,
                    "`count` does not apply here and is ignored",
                    n.span,
                ));
            }
            let v = self.quantity(n, Quantity::Plain);
            if v < 1.0 || v.fract() != 0.0 || v > 1e6 {
                self.error(
                    codes::OUT_OF_RANGE,
                    "a count is a whole number from 1 to 1000000",
                    n.span,
                );
            } else {
                count = v as u32;
            }
        }
        let _ = at;
        Planning {
            planner,
            budget,
            count,
        }
    }

    fn seq(&mut self, body: &[ast::Expr], span: Span, ctx: &mut Ctx) -> Expr {
        if body.len() == 1 {
            return self.expr(&body[0], ctx);
        }
        let items = body.iter().map(|e| self.expr(e, ctx)).collect();
        Expr {
            kind: ExprKind::Sequence(items),
            span,
        }
    }

    pub(super) fn expr(&mut self, e: &ast::Expr, ctx: &mut Ctx) -> Expr {
        let span = e.span;
        let kind = match &e.kind {
            ast::ExprKind::Sequence(v) => {
                ExprKind::Sequence(v.iter().map(|x| self.expr(x, ctx)).collect())
            }
            ast::ExprKind::Parallel(v) => {
                if v.is_empty() {
                    self.error(
                        codes::MISSING,
                        "a parallel action needs at least one alternative",
                        span,
                    );
                }
                ExprKind::Parallel(v.iter().map(|x| self.expr(x, ctx)).collect())
            }
            ast::ExprKind::Checkpoint(v) => ExprKind::Checkpoint(Box::new(self.seq(v, span, ctx))),
            ast::ExprKind::Repeat(c, body) => {
                if body.is_empty() {
                    self.error(codes::MISSING, "`repeat` needs an action to repeat", span);
                }
                let until = self.cond(c, &ctx.params.clone(), Some(ctx));
                ExprKind::Repeat {
                    until: Box::new(until),
                    body: Box::new(self.seq(body, span, ctx)),
                }
            }
            ast::ExprKind::Move(m) => {
                let ast::MoveTo {
                    group: g,
                    target,
                    opts,
                } = &**m;
                self.need_group(g, ctx);
                let target = match target {
                    ast::MoveTarget::Named(c) => {
                        let known = self.names.is_config(&g.text, &c.text);
                        if !known && self.names.is_group(&g.text) && self.diags_full() {
                            self.count_dropped_error();
                        } else if !known && self.names.is_group(&g.text) {
                            let cands: Vec<String> = self
                                .model
                                .robots
                                .iter()
                                .flat_map(|r| {
                                    let gi = r.group(&g.text);
                                    r.configs
                                        .iter()
                                        .filter(move |c| Some(c.group) == gi)
                                        .map(|c| c.name.clone())
                                })
                                .collect();
                            self.unknown_in(
                                codes::UNKNOWN_ROBOT_PART,
                                &format!("`{}`", g.text),
                                "configuration",
                                c,
                                cands.iter().map(String::as_str),
                            );
                        } else {
                            ctx.needs
                                .push((Need::Config(g.text.clone(), c.text.clone()), c.span));
                        }
                        ConfigTarget::Named(c.text.as_str().to_owned())
                    }
                    ast::MoveTarget::Values(v) => {
                        // The count and limits depend on the robot, so each task checks them
                        // against its own; here units only become metres and radians.
                        ctx.needs
                            .push((Need::Values(g.text.clone(), v.clone()), v.span));
                        ConfigTarget::Values(
                            v.items.iter().map(super::values::base_units).collect(),
                        )
                    }
                };
                let planning = self.planning(opts, builtins::DEFAULT_PLANNER, false, false, span);
                ExprKind::Move(Box::new(MoveExpr {
                    group: g.text.as_str().to_owned(),
                    target,
                    planning,
                }))
            }
            ast::ExprKind::Pose(p) => {
                let ast::PoseAt {
                    group: g,
                    at,
                    frame,
                    opts,
                } = &**p;
                self.need_group(g, ctx);
                let pose = self.pose(at, &[3]);
                let frame = match frame {
                    Some(p) => self.frame(p, ctx),
                    None => Frame::World,
                };
                let planning = self.planning(opts, builtins::DEFAULT_PLANNER, true, false, span);
                ExprKind::Pose(Box::new(PoseExpr {
                    group: g.text.as_str().to_owned(),
                    pose,
                    frame,
                    planning,
                }))
            }
            ast::ExprKind::Poses(g, call, opts) => {
                self.need_group(g, ctx);
                let (builtin, args) = self.sampler_args(call, ctx);
                let planning = self.planning(opts, builtins::DEFAULT_PLANNER, true, false, span);
                ExprKind::Poses(Box::new(PosesExpr {
                    group: g.text.as_str().to_owned(),
                    sampler: call.name.text.as_str().to_owned(),
                    builtin,
                    args,
                    planning,
                }))
            }
            ast::ExprKind::Tsr(g, fields, opts) => {
                self.need_group(g, ctx);
                let tsr = self.tsr(fields, span, ctx);
                let hold = self.hold(&opts.hold, &tsr);
                let planning = self.planning(opts, builtins::DEFAULT_TSR_PLANNER, true, true, span);
                ExprKind::Tsr(Box::new(TsrExpr {
                    group: g.text.as_str().to_owned(),
                    tsr,
                    planning,
                    hold,
                }))
            }
            ast::ExprKind::Hand(h, setting) => {
                if let Some(h) = h {
                    self.need_hand(h, ctx);
                }
                ExprKind::Hand {
                    hand: h.as_ref().map(|h| h.text.as_str().to_owned()),
                    open: *setting == ast::HandSetting::Open,
                }
            }
            ast::ExprKind::Relative(r) => {
                self.need_group(&r.group, ctx);
                let distance = self.length(&r.distance);
                if !(distance > 0.0) {
                    self.push(Diagnostic::error(
                        codes::BAD_SIZE,
                        "a straight-line motion moves a positive distance",
                        r.distance.span,
                    ));
                }
                let mut direction = [0.0; 3];
                direction[r.axis as usize] = if r.negative { -1.0 } else { 1.0 };
                ExprKind::Relative(Box::new(RelativeExpr {
                    group: r.group.text.as_str().to_owned(),
                    direction,
                    distance,
                    in_tool: r.in_tool,
                    retreat: r.retreat,
                }))
            }
            ast::ExprKind::Attach(o, h) => {
                let want = EntityType::kind(EntityKind::Object);
                let object = self.term_path(o, &want, ctx, &|| "`attach`".into());
                self.need_hand(h, ctx);
                ExprKind::Attach {
                    object: Box::new(object),
                    hand: h.text.as_str().to_owned(),
                }
            }
            ast::ExprKind::Detach(o, onto) => {
                let want = EntityType::kind(EntityKind::Object);
                let object = self.term_path(o, &want, ctx, &|| "`detach`".into());
                let onto = onto.as_ref().map(|p| {
                    let want = EntityType {
                        kinds: vec![EntityKind::Object, EntityKind::Surface, EntityKind::Region],
                        classes: Classes::default(),
                    };
                    self.term_path(p, &want, ctx, &|| "`onto`".into())
                });
                ExprKind::Detach {
                    object: Box::new(object),
                    onto: onto.map(Box::new),
                }
            }
            ast::ExprKind::Set(neg, call) => {
                match self.lookup(&call.name, &[DefKind::Fact], "fact", &[]) {
                    Some(def) => {
                        // Taken for the call and put back: `args` reads no definition's
                        // parameters but these.
                        let params = std::mem::take(&mut self.model.facts[def.index].params);
                        let args = self.args(&call.args, &params, call.span, &call.name.text, ctx);
                        self.model.facts[def.index].params = params;
                        ExprKind::Set {
                            fact: FactId::from_idx(def.index),
                            args,
                            value: !*neg,
                        }
                    }
                    None => ExprKind::Sequence(Vec::new()),
                }
            }
            ast::ExprKind::Plan(d, goal) => match self.plan_expr(d, goal) {
                Some(id) => {
                    ctx.plans.push(id);
                    ExprKind::Plan(id)
                }
                None => ExprKind::Sequence(Vec::new()),
            },
            ast::ExprKind::Automaton(a) => {
                ExprKind::Automaton(Box::new(self.automaton(a, span, ctx)))
            }
            ast::ExprKind::Traverse => {
                ctx.traverses.push(span);
                ExprKind::Traverse
            }
            ast::ExprKind::Call(call) => {
                if let Some(form) = keyword_form(&call.name.text)
                    && self.names.item(&call.name.text).is_none()
                {
                    self.push(
                        Diagnostic::error(
                            codes::UNKNOWN_NAME,
                            format!(
                                "`{}` is an action keyword, not an action to call",
                                call.name.text
                            ),
                            call.name.span,
                        )
                        .with_hint(format!("the action is written `{form}`")),
                    );
                    return Expr {
                        kind: ExprKind::Sequence(Vec::new()),
                        span,
                    };
                }
                match self.lookup(&call.name, &[DefKind::Action], "action", &[]) {
                    Some(def) => {
                        let params = std::mem::take(&mut self.model.actions[def.index].params);
                        let args =
                            self.args(&call.args, &params, call.args_span, &call.name.text, ctx);
                        self.model.actions[def.index].params = params;
                        let id = ActionId::from_idx(def.index);
                        ctx.calls.push((id, call.name.span));
                        ExprKind::Call { action: id, args }
                    }
                    None => ExprKind::Sequence(Vec::new()),
                }
            }
        };
        Expr { kind, span }
    }

    /// Positional arguments against parameters: count and kinds.
    fn args(
        &mut self,
        args: &[ast::Arg],
        params: &[Param],
        span: Span,
        name: &str,
        ctx: &mut Ctx,
    ) -> Vec<Term> {
        if args.len() != params.len() {
            self.error_with(|| {
                Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "`{name}` takes {} argument{}, but {} {} given",
                        params.len(),
                        if params.len() == 1 { "" } else { "s" },
                        args.len(),
                        if args.len() == 1 { "is" } else { "are" }
                    ),
                    span,
                )
            });
        }
        // Sized exactly: a program's calls are most of its model.
        let mut out = Vec::with_capacity(args.len());
        for (i, a) in args.iter().enumerate() {
            if let Some(n) = &a.name {
                self.error_with(|| {
                    Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!(
                            "`{name}` takes positional arguments; `{}:` is not allowed",
                            n.text
                        ),
                        n.span,
                    )
                });
            }
            let any;
            let want = match params.get(i) {
                Some(p) => &p.ty,
                None => {
                    any = EntityType::any();
                    &any
                }
            };
            let what = || {
                params.get(i).map_or_else(
                    || "an extra argument".to_string(),
                    |p| format!("`{}`", p.name),
                )
            };
            out.push(self.term(&a.value, want, ctx, &what));
        }
        out
    }

    fn sampler_args(
        &mut self,
        call: &ast::Call,
        ctx: &mut Ctx,
    ) -> (bool, Vec<(Option<String>, SamplerValue)>) {
        let mut out = Vec::new();
        if let Some(s) = builtins::sampler(&call.name.text) {
            let positional: Vec<&ast::Arg> =
                call.args.iter().filter(|a| a.name.is_none()).collect();
            if positional.len() != s.params.len() {
                self.push(Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "`{}` takes {} positional argument{}, but {} {} given",
                        s.name,
                        s.params.len(),
                        if s.params.len() == 1 { "" } else { "s" },
                        positional.len(),
                        if positional.len() == 1 { "is" } else { "are" }
                    ),
                    call.args_span,
                ));
            }
            let mut seen: Vec<&str> = Vec::new();
            let mut next_positional = 0usize;
            for a in &call.args {
                match &a.name {
                    None => {
                        let i = next_positional;
                        next_positional += 1;
                        let (pname, kinds) = s.params.get(i).copied().unwrap_or(("extra", &[]));
                        let want = EntityType {
                            kinds: if kinds.is_empty() {
                                EntityKind::ALL.to_vec()
                            } else {
                                kinds.to_vec()
                            },
                            classes: Classes::default(),
                        };
                        let t = self.term(&a.value, &want, ctx, &|| {
                            format!("`{pname}` of `{}`", s.name)
                        });
                        out.push((None, SamplerValue::Term(t)));
                    }
                    Some(n) => {
                        let Some((_, kind, _)) = s.options.iter().find(|o| o.0 == n.text) else {
                            self.unknown(
                                codes::UNKNOWN_FIELD,
                                &format!("option of `{}`", s.name),
                                n,
                                s.options.iter().map(|o| o.0),
                            );
                            continue;
                        };
                        seen.push(s.options.iter().find(|o| o.0 == n.text).map_or("", |o| o.0));
                        let v = match (kind, &a.value) {
                            (OptionKind::Entity(k), v) => {
                                let want = EntityType {
                                    kinds: k.to_vec(),
                                    classes: Classes::default(),
                                };
                                SamplerValue::Term(
                                    self.term(v, &want, ctx, &|| format!("`{}`", n.text)),
                                )
                            }
                            (OptionKind::LengthRange, ast::Value::Range(r)) => {
                                let iv = self.interval(r, Quantity::Length, true);
                                if iv.lo < 0.0 {
                                    self.error(
                                        codes::BAD_SIZE,
                                        "a radius cannot be negative",
                                        r.span,
                                    );
                                }
                                SamplerValue::Range(iv)
                            }
                            (OptionKind::LengthRange, ast::Value::Number(x)) => {
                                let v = self.length(x);
                                SamplerValue::Range(Interval::point(v))
                            }
                            (OptionKind::Word(words), ast::Value::Path(p))
                                if p.parts().len() == 1
                                    && words.contains(&p.head().text.as_str()) =>
                            {
                                SamplerValue::Word(p.head().text.as_str().to_owned())
                            }
                            (OptionKind::Word(words), v) => {
                                let mut d = Diagnostic::error(
                                    codes::WRONG_VALUE,
                                    format!(
                                        "`{}` is one of {}",
                                        n.text,
                                        words
                                            .iter()
                                            .map(|w| format!("`{w}`"))
                                            .collect::<Vec<_>>()
                                            .join(", ")
                                    ),
                                    v.span(),
                                );
                                if let ast::Value::Path(p) = v
                                    && let Some(s) =
                                        self.suggest(&p.head().text, words.iter().copied())
                                {
                                    d = d.with_suggestion(p.head().span, s);
                                }
                                self.push(d);
                                continue;
                            }
                            (OptionKind::LengthRange, v) => {
                                self.push(Diagnostic::error(
                                    codes::WRONG_VALUE,
                                    format!("expected a range `lo..hi`, found {}", v.describe()),
                                    v.span(),
                                ));
                                continue;
                            }
                        };
                        out.push((Some(n.text.as_str().to_owned()), v));
                    }
                }
            }
            for (name, _, required) in s.options {
                if *required && !seen.contains(name) {
                    self.push(Diagnostic::error(
                        codes::MISSING,
                        format!("`{}` needs the option `{name}:`", s.name),
                        call.span,
                    ));
                }
            }
            return (true, out);
        }
        let extra: Vec<&str> = builtins::BUILTIN_SAMPLERS.iter().map(|s| s.name).collect();
        if let Some(def) = self.lookup(&call.name, &[DefKind::ExternSampler], "sampler", &extra) {
            let params = std::mem::take(&mut self.model.externs[def.index].params);
            let terms = self.args(&call.args, &params, call.args_span, &call.name.text, ctx);
            self.model.externs[def.index].params = params;
            out = terms
                .into_iter()
                .map(|t| (None, SamplerValue::Term(t)))
                .collect();
        }
        (false, out)
    }

    fn tsr(&mut self, fields: &[ast::Field], span: Span, ctx: &mut Ctx) -> Tsr {
        const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
        let mut frame = Frame::World;
        let mut bounds: [Option<Interval>; 6] = [Some(Interval::point(0.0)); 6];
        let mut has_frame = false;
        for f in fields {
            if f.name.text == "frame" {
                has_frame = true;
                match &f.value {
                    ast::Value::Path(p) => frame = self.frame(p, ctx),
                    v => self.push(Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!(
                            "expected a frame such as `table.top`, found {}",
                            v.describe()
                        ),
                        v.span(),
                    )),
                }
                continue;
            }
            let Some(i) = AXES.iter().position(|a| *a == f.name.text) else {
                let mut cands = vec!["frame"];
                cands.extend(AXES);
                self.unknown(codes::UNKNOWN_FIELD, "TSR field", &f.name, cands);
                continue;
            };
            let q = if i < 3 {
                Quantity::Length
            } else {
                Quantity::Angle
            };
            bounds[i] = match &f.value {
                ast::Value::Free(_) => None,
                ast::Value::Number(n) => Some(Interval::point(self.quantity(n, q))),
                ast::Value::Range(r) => Some(self.interval(r, q, true)),
                v => {
                    self.push(Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!(
                            "expected a number, a range or `free`, found {}",
                            v.describe()
                        ),
                        v.span(),
                    ));
                    None
                }
            };
        }
        if !has_frame {
            self.push(
                Diagnostic::warning(
                    codes::MISSING,
                    "this TSR has no `frame:`, so its bounds are in the world frame",
                    span,
                )
                .with_hint("write `frame: world` to say so"),
            );
        }
        Tsr { frame, bounds }
    }

    /// The coordinates a `tsr … hold` names: each an axis of the region, once, and not
    /// `free` (a free coordinate has nothing to keep).
    fn hold(&mut self, names: &[ast::Ident], tsr: &Tsr) -> [bool; 6] {
        const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
        let mut hold = [false; 6];
        for n in names {
            let Some(i) = AXES.iter().position(|a| *a == n.text) else {
                self.unknown(codes::UNKNOWN_FIELD, "TSR coordinate", n, AXES);
                continue;
            };
            if hold[i] {
                self.push(Diagnostic::warning(
                    codes::DUPLICATE,
                    format!("`{}` is held twice", n.text),
                    n.span,
                ));
            } else if tsr.bounds[i].is_none() {
                self.push(
                    Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!(
                            "`{}` is `free` in this region, so there is nothing to hold",
                            n.text
                        ),
                        n.span,
                    )
                    .with_hint(format!(
                        "give `{}` a value or a range, or leave it out of `hold`",
                        n.text
                    )),
                );
            }
            hold[i] = true;
        }
        hold
    }

    fn automaton(&mut self, a: &ast::Automaton, span: Span, ctx: &mut Ctx) -> Automaton {
        // The states in order. The table of names defines the states in a row, then the
        // names only accepted, and resolves each use to the first state of its name: `of_def`
        // is the state of each of those definitions, from the first (`None`: a repeat).
        let mut names: Vec<(String, Span)> = Vec::with_capacity(a.states.len());
        let mut of_def: Vec<Option<StateId>> = Vec::with_capacity(a.states.len());
        for s in &a.states {
            if let Some(first) = self.repeated_local(s.name.span) {
                self.defined_twice(
                    format!("the state `{}` is defined twice", s.name.text),
                    s.name.span,
                    first,
                );
                of_def.push(None);
                continue;
            }
            of_def.push(Some(StateId::from_idx(names.len())));
            names.push((s.name.text.as_str().to_owned(), s.name.span));
        }
        let with_body = names.len();
        for acc in &a.accepts {
            // A name only accepted is defined where it is first accepted.
            if self.names.def_at(acc.span).is_some() {
                of_def.push(Some(StateId::from_idx(names.len())));
                names.push((acc.text.as_str().to_owned(), acc.span));
            }
        }
        let first_def = a
            .states
            .first()
            .map(|s| s.name.span)
            .or_else(|| a.accepts.first().map(|n| n.span))
            .and_then(|span| self.names.def_at(span));
        let state_of = |c: &Self, id: &ast::Ident| -> Option<StateId> {
            let d = c
                .names
                .use_at(id.span)
                .or_else(|| c.names.def_at(id.span))?;
            *of_def.get(d.idx().checked_sub(first_def?.idx())?)?
        };
        let resolve = |c: &mut Self, id: &ast::Ident| -> Option<StateId> {
            match state_of(c, id) {
                Some(i) => Some(i),
                None => {
                    c.unknown(
                        codes::UNKNOWN_STATE,
                        "state",
                        id,
                        names.iter().map(|(n, _)| n.as_str()),
                    );
                    None
                }
            }
        };
        let start = match a.starts.as_slice() {
            [] => {
                self.push(
                    Diagnostic::error(
                        codes::AUTOMATON_START,
                        "this automaton has no start state",
                        span,
                    )
                    .with_hint("add `start STATE`"),
                );
                None
            }
            [s] => resolve(self, s),
            [s, rest @ ..] => {
                for r in rest {
                    self.push(
                        Diagnostic::error(
                            codes::AUTOMATON_START,
                            "an automaton has one start state",
                            r.span,
                        )
                        .with_label(s.span, "the first start state"),
                    );
                }
                resolve(self, s)
            }
        };
        let accepting: Vec<StateId> = a.accepts.iter().filter_map(|x| resolve(self, x)).collect();
        if a.accepts.is_empty() {
            self.push(
                Diagnostic::error(
                    codes::NO_ACCEPTING_STATE,
                    "this automaton has no accepting state",
                    span,
                )
                .with_hint("add `accept STATE`: configurations reaching it leave the automaton"),
            );
        }
        let mut states: Vec<State> = names
            .iter()
            .map(|(n, s)| State {
                name: n.clone(),
                branches: Vec::new(),
                span: *s,
            })
            .collect();
        let mut is_accepting = vec![false; names.len()];
        for s in &accepting {
            is_accepting[s.idx()] = true;
        }
        for (s, i) in a.states.iter().zip(&of_def) {
            let Some(i) = i.map(StateId::idx) else {
                continue;
            };
            if is_accepting[i] && !s.branches.is_empty() {
                self.push(Diagnostic::error(
                    codes::DUPLICATE,
                    format!("`{}` is accepting: its configurations leave the automaton, so it cannot run actions", s.name.text),
                    s.name.span,
                ));
            }
            if s.branches.is_empty() && !is_accepting[i] {
                self.push(Diagnostic::warning(
                    codes::EMPTY_STATE,
                    format!(
                        "the state `{}` has no actions and drops every configuration",
                        s.name.text
                    ),
                    s.name.span,
                ));
            }
            let mut branches = Vec::with_capacity(s.branches.len());
            for b in &s.branches {
                let action = self.expr(&b.action, ctx);
                let mut transitions = Vec::with_capacity(b.transitions.len());
                for t in &b.transitions {
                    let target = resolve(self, &t.target);
                    let guard = t.guard.as_ref().map(|g| {
                        let was = ctx.in_guard;
                        ctx.in_guard = true;
                        let c = self.cond(g, &ctx.params.clone(), Some(ctx));
                        ctx.in_guard = was;
                        c
                    });
                    if let Some(target) = target {
                        transitions.push(Transition {
                            target,
                            guard,
                            span: t.span,
                        });
                    }
                }
                branches.push(Branch {
                    action,
                    transitions,
                });
            }
            states[i].branches = branches;
        }
        let start = start.unwrap_or(StateId(0));
        // Reachability from the start over transitions.
        if !states.is_empty() && start.idx() < states.len() {
            let mut reach = vec![false; states.len()];
            let mut stack = vec![start.idx()];
            while let Some(i) = stack.pop() {
                if std::mem::replace(&mut reach[i], true) {
                    continue;
                }
                for b in &states[i].branches {
                    for t in &b.transitions {
                        stack.push(t.target.idx());
                    }
                }
            }
            for (i, r) in reach.iter().enumerate() {
                if !r && i < with_body {
                    self.push(Diagnostic::warning(
                        codes::UNREACHABLE_STATE,
                        format!(
                            "the state `{}` is unreachable from the start state",
                            states[i].name
                        ),
                        states[i].span,
                    ));
                }
            }
            if !a.accepts.is_empty()
                && a.starts.len() == 1
                && !accepting.iter().any(|s| reach[s.idx()])
            {
                let mut d = Diagnostic::error(
                    codes::NO_ACCEPTING_STATE,
                    "no accepting state is reachable from the start state",
                    a.starts[0].span,
                );
                for acc in a.accepts.iter().take(MAX_ACCEPTS_SHOWN) {
                    d = d.with_label(acc.span, "accepting, but unreachable");
                }
                if a.accepts.len() > MAX_ACCEPTS_SHOWN {
                    d = d.with_hint(format!(
                        "{} more accepting states are unreachable too",
                        a.accepts.len() - MAX_ACCEPTS_SHOWN
                    ));
                }
                self.push(d);
            }
        }
        Automaton {
            states,
            start,
            accepting,
        }
    }

    /// Lowers a condition; `params` are the enclosing definition's parameters.
    pub(super) fn cond(&mut self, c: &ast::Cond, params: &[Param], ctx: Option<&mut Ctx>) -> Cond {
        let mut own;
        let ctx = match ctx {
            Some(c) => c,
            None => {
                own = Ctx::new(params.to_vec(), &self.names);
                &mut own
            }
        };
        self.cond_in(c, ctx)
    }

    fn cond_in(&mut self, c: &ast::Cond, ctx: &mut Ctx) -> Cond {
        let outer = std::mem::replace(&mut ctx.in_condition, true);
        let out = self.cond_kind(c, ctx);
        ctx.in_condition = outer;
        out
    }

    fn cond_kind(&mut self, c: &ast::Cond, ctx: &mut Ctx) -> Cond {
        match &c.kind {
            ast::CondKind::True => Cond::True,
            ast::CondKind::False => Cond::False,
            ast::CondKind::Not(x) => Cond::Not(Box::new(self.cond_in(x, ctx))),
            ast::CondKind::And(v) => Cond::And(v.iter().map(|x| self.cond_in(x, ctx)).collect()),
            ast::CondKind::Or(v) => Cond::Or(v.iter().map(|x| self.cond_in(x, ctx)).collect()),
            ast::CondKind::Pred(p) => self.pred(p, None, ctx),
            ast::CondKind::Compare(p, op, n) => {
                let value = self.length(n);
                self.pred(p, Some((*op, value, n.span)), ctx)
            }
            ast::CondKind::Quant(q) => {
                let Some((over, ty)) = self.selector(&q.kind) else {
                    return Cond::True;
                };
                let param = Param {
                    name: q.var.text.as_str().to_owned(),
                    ty,
                    span: q.var.span,
                };
                let def = self.names.def_at(q.var.span);
                let (var, body) = ctx.binding(param, def, |ctx| self.cond_in(&q.body, ctx));
                Cond::Quant(Box::new(Quant {
                    all: q.all,
                    var: ParamId::from_idx(var),
                    over,
                    body,
                }))
            }
        }
    }

    /// The entities a kind or class name covers, and their type; an unknown name is
    /// reported.
    fn selector(&mut self, name: &ast::Ident) -> Option<(Selector, EntityType)> {
        if let Some(k) = EntityKind::of(&name.text) {
            Some((Selector::Kind(k), EntityType::kind(k)))
        } else if self.names.class_kinds(&name.text).is_some() {
            Some((
                Selector::Class(name.text.as_str().to_owned()),
                EntityType {
                    kinds: Vec::new(),
                    classes: Classes::one(&name.text),
                },
            ))
        } else {
            self.unknown_kind_or_class(name, &["object", "surface", "obstacle", "region"]);
            None
        }
    }

    fn guard_error(&mut self, ctx: &Ctx, span: Span, msg: String) -> bool {
        if ctx.in_guard {
            self.push(
                Diagnostic::error(codes::GUARD_NOT_BOUND, msg, span)
                    .with_hint("a guard is a bound predicate: a built-in, a `predicate`, a `fact`, an `extern predicate`, or `DOMAIN.pred` of a bound domain"),
            );
            return true;
        }
        false
    }

    fn pred(&mut self, p: &ast::PredCall, cmp: Option<(CmpOp, f64, Span)>, ctx: &mut Ctx) -> Cond {
        if p.name.parts().len() == 2 {
            return self.bound_pred(p, cmp, ctx);
        }
        if p.name.parts().len() > 2 {
            self.error(
                codes::WRONG_VALUE,
                "a predicate is `NAME` or `DOMAIN.NAME`",
                p.name.span(),
            );
            return Cond::True;
        }
        let name = p.name.head();
        if let Some(b) = builtins::predicate(&name.text) {
            let n = p.args.len();
            let max = b.params.len();
            let min = max - b.optional;
            if n < min || n > max {
                let want = if min == max {
                    super::values::count(max, "argument")
                } else {
                    format!("{min} or {max} arguments")
                };
                self.push(Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "`{}` takes {want}, but {n} {} given",
                        b.name,
                        super::values::is_are(n)
                    ),
                    p.args_span,
                ));
            }
            let mut args = Vec::with_capacity(p.args.len().min(b.params.len()));
            for (i, a) in p.args.iter().enumerate().take(b.params.len()) {
                let (pname, kinds) = b.params[i];
                if kinds.is_empty() {
                    // A hand name.
                    match &a.value {
                        ast::Value::Path(h) if h.parts().len() == 1 => {
                            self.need_hand(h.head(), ctx);
                            args.push(Term::Entity(h.head().text.as_str().to_owned()));
                        }
                        v => self.push(Diagnostic::error(
                            codes::WRONG_VALUE,
                            format!("expected a hand for `{pname}`, found {}", v.describe()),
                            v.span(),
                        )),
                    }
                    continue;
                }
                let want = EntityType {
                    kinds: kinds.to_vec(),
                    classes: Classes::default(),
                };
                args.push(self.term(&a.value, &want, ctx, &|| {
                    format!("`{pname}` of `{}`", b.name)
                }));
            }
            return match (b.measure, cmp) {
                (true, Some((op, value, _))) => Cond::Compare {
                    measure: b.name,
                    args,
                    op,
                    value,
                },
                (true, None) => {
                    self.push(
                        Diagnostic::error(
                            codes::WRONG_VALUE,
                            format!("`{}` is a measure, not a predicate", b.name),
                            p.span,
                        )
                        .with_hint(format!("compare it with a number: `{}(…) < 0.1`", b.name)),
                    );
                    Cond::True
                }
                (false, Some((_, _, span))) => {
                    self.push(Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!(
                            "`{}` is true or false and cannot be compared with a number",
                            b.name
                        ),
                        span,
                    ));
                    Cond::Builtin { name: b.name, args }
                }
                (false, None) => Cond::Builtin { name: b.name, args },
            };
        }
        if let Some((_, _, span)) = cmp {
            self.push(Diagnostic::error(
                codes::WRONG_VALUE,
                "only built-in measures such as `distance` can be compared with a number",
                span,
            ));
        }
        let def = match self.names.item(&name.text) {
            Some(d) if PRED_KINDS.contains(&d.kind) => {
                self.used.mark(d.kind, d.index);
                d
            }
            Some(d) => {
                let msg = format!(
                    "`{}` is {}, not a predicate",
                    name.text,
                    d.kind.with_article()
                );
                if !self.guard_error(ctx, name.span, msg.clone()) {
                    self.push(
                        Diagnostic::error(codes::WRONG_TYPE, msg, name.span)
                            .with_label(self.item_span(d), "defined here"),
                    );
                }
                return Cond::True;
            }
            None => {
                if self.diags_full() {
                    self.count_dropped_error();
                } else if !self.broken.contains(name.text.as_str()) {
                    let builtin: Vec<&str> = builtins::BUILTIN_PREDICATES
                        .iter()
                        .map(|b| b.name)
                        .collect();
                    let similar = self.similar_name(&name.text, PRED_KINDS, &builtin);
                    if ctx.in_guard {
                        let mut d = Diagnostic::error(
                            codes::GUARD_NOT_BOUND,
                            format!("the guard `{}` is not a bound predicate", name.text),
                            name.span,
                        );
                        if let Some(s) = similar {
                            d = d.with_suggestion(name.span, &s);
                        }
                        self.push(d);
                    } else {
                        self.unknown(codes::UNKNOWN_NAME, "predicate", name, similar.as_deref());
                    }
                }
                return Cond::True;
            }
        };
        // Borrowed out of the model while the arguments are checked against them (which
        // reads no definition's parameters), as an action call's are: a copy for each of a
        // long condition's calls would be two allocations each.
        fn slot(m: &mut Model, kind: DefKind, index: usize) -> &mut Vec<Param> {
            match kind {
                DefKind::Predicate => &mut m.predicates[index].params,
                DefKind::Fact => &mut m.facts[index].params,
                _ => &mut m.externs[index].params,
            }
        }
        let params = std::mem::take(slot(&mut self.model, def.kind, def.index));
        let args = self.args(&p.args, &params, p.args_span, &name.text, ctx);
        *slot(&mut self.model, def.kind, def.index) = params;
        match def.kind {
            DefKind::Predicate => {
                ctx.preds.push(PredicateId::from_idx(def.index));
                Cond::User {
                    pred: PredicateId::from_idx(def.index),
                    args,
                }
            }
            DefKind::Fact => Cond::Fact {
                fact: FactId::from_idx(def.index),
                args,
            },
            _ => Cond::Extern {
                ext: ExternId::from_idx(def.index),
                args,
            },
        }
    }

    /// `DOMAIN.pred(args)`: a PDDL predicate evaluated through the domain's binding.
    fn bound_pred(
        &mut self,
        p: &ast::PredCall,
        cmp: Option<(CmpOp, f64, Span)>,
        ctx: &mut Ctx,
    ) -> Cond {
        if let Some((_, _, span)) = cmp {
            self.error(
                codes::WRONG_VALUE,
                "a PDDL predicate cannot be compared with a number",
                span,
            );
        }
        let dname = &p.name.parts()[0];
        let pname = &p.name.parts()[1];
        let Some(def) = self.lookup(dname, &[DefKind::Domain], "domain", &[]) else {
            return Cond::True;
        };
        let lifted = &self.model.domains[def.index].lifted;
        let lower = pname.text.to_ascii_lowercase();
        let Some(&pi) = self.domain_info[def.index].pred_index.get(lower.as_str()) else {
            if self.diags_full() {
                if self.domain_info[def.index].ok {
                    self.count_dropped_error();
                }
                return Cond::True;
            }
            let cands: Vec<String> = lifted.predicates.iter().map(|x| x.name.clone()).collect();
            if self.domain_info[def.index].ok {
                let code = if ctx.in_guard {
                    codes::GUARD_NOT_BOUND
                } else {
                    codes::UNKNOWN_PDDL_NAME
                };
                self.unknown_in(
                    code,
                    &format!("the domain `{}`", dname.text),
                    "predicate",
                    pname,
                    cands.iter().map(String::as_str),
                );
            }
            return Cond::True;
        };
        let arity = lifted.predicates[pi].params.len();
        if p.args.len() != arity {
            self.push(Diagnostic::error(
                codes::WRONG_ARITY,
                format!(
                    "`{lower}` takes {}, but {} {} given",
                    super::values::count(arity, "argument"),
                    p.args.len(),
                    super::values::is_are(p.args.len())
                ),
                p.args_span,
            ));
        }
        let args = p
            .args
            .iter()
            .map(|a| self.term(&a.value, &EntityType::any(), ctx, &|| format!("`{lower}`")))
            .collect();
        // The kinds each argument may have are known once the binding is read.
        for (k, a) in p.args.iter().enumerate() {
            let ast::Value::Path(path) = &a.value else {
                continue;
            };
            if path.parts().len() != 1 {
                continue;
            }
            let name = path.head();
            let have = if let Some(q) = ctx.param(name, &self.names).map(|i| &ctx.params[i]) {
                ArgKind::Param(q.ty.clone(), q.span)
            } else if let Some((kind, class)) = self.names.entity(&name.text) {
                ArgKind::Entity(kind, class.map(str::to_owned))
            } else {
                continue;
            };
            self.bound_args.push(BoundArg {
                domain: DomainId::from_idx(def.index),
                pred: pi,
                index: k,
                name: name.text.as_str().to_owned(),
                span: name.span,
                have,
            });
        }
        self.bound_uses
            .push((DomainId::from_idx(def.index), pi, pname.span, ctx.in_guard));
        Cond::Bound {
            domain: DomainId::from_idx(def.index),
            pred: ctask_strips::PredId::from_idx(pi),
            args,
        }
    }

    /// Each argument of a `DOMAIN.pred(args)` use must be of a kind the binding maps the
    /// predicate's PDDL parameter type to; checked once all bindings are read.
    pub(super) fn check_bound_args(&mut self) {
        // What each predicate argument takes, once per domain, predicate and position: a
        // program may pass thousands of arguments to one predicate of a long `either`.
        let mut wants: FastMap<(usize, usize, usize), EntityType> = FastMap::default();
        for a in std::mem::take(&mut self.bound_args) {
            let d = a.domain.idx();
            if !self.domain_info[d].ok || self.model.domains[d].binding.is_none() {
                continue;
            }
            let key = (d, a.pred, a.index);
            let want = match wants.get(&key) {
                Some(w) => w.clone(),
                None => {
                    let Some(types) = self.model.domains[d].lifted.predicates[a.pred]
                        .params
                        .get(a.index)
                        .cloned()
                    else {
                        continue;
                    };
                    let w = self.pddl_param_type(d, &types);
                    wants.insert(key, w.clone());
                    w
                }
            };
            if want.is_empty() {
                // The type is unbound, which the binding check reports.
                continue;
            }
            let fits = match &a.have {
                ArgKind::Param(ty, _) => self.type_fits(ty, &want),
                ArgKind::Entity(kind, class) => want.admits_kind(*kind, class.as_deref()),
            };
            if fits {
                continue;
            }
            let lifted = &self.model.domains[d].lifted;
            let pred = &lifted.predicates[a.pred];
            let pname = &pred.name;
            let types = &pred.params[a.index];
            let ptype = shown_list(
                types.iter().map(|t| lifted.types[t.idx()].name.as_str()),
                types.len(),
                " or ",
            );
            let d = match &a.have {
                ArgKind::Param(ty, decl) => Diagnostic::error(
                    codes::WRONG_TYPE,
                    format!(
                        "`{}` is declared `{}`, but argument {} of `{pname}` has the PDDL type `{ptype}`, which the binding maps to {}",
                        a.name,
                        ty.describe(),
                        a.index + 1,
                        want.describe()
                    ),
                    a.span,
                )
                .with_label(*decl, "the parameter is declared here"),
                ArgKind::Entity(kind, class) => Diagnostic::error(
                    codes::WRONG_TYPE,
                    format!(
                        "`{}` is {}, but argument {} of `{pname}` has the PDDL type `{ptype}`, which the binding maps to {}",
                        a.name,
                        entity_phrase(*kind, class.as_deref()),
                        a.index + 1,
                        want.describe()
                    ),
                    a.span,
                ),
            };
            self.push(d.with_hint(
                "the binding's `type` lines say which entities each PDDL type stands for",
            ));
        }
    }

    /// `DOMAIN.pred` needs a binding of that predicate; checked once all bindings are read.
    pub(super) fn check_bound_uses(&mut self) {
        for (d, pi, span, guard) in std::mem::take(&mut self.bound_uses) {
            let bound = self.model.domains[d.idx()]
                .binding
                .as_ref()
                // In `PredId` order.
                .is_some_and(|b| {
                    b.predicates
                        .binary_search_by_key(&pi, |x| x.pred.idx())
                        .is_ok()
                });
            if !bound && self.domain_info[d.idx()].ok {
                let code = if guard {
                    codes::GUARD_NOT_BOUND
                } else {
                    codes::UNBOUND_PREDICATE
                };
                let name = self.model.domains[d.idx()].lifted.predicates[pi]
                    .name
                    .clone();
                self.push(
                    Diagnostic::error(
                        code,
                        format!("`{name}` has no binding, so it cannot be evaluated"),
                        span,
                    )
                    .with_hint(format!("bind it: `predicate {name}(…) = CONDITION`")),
                );
            }
        }
    }

    pub(super) fn predicate_cycles(&mut self, _items: &[(FileId, &ast::Item)]) {
        let n = self.model.predicates.len();
        // One edge per predicate a body uses, in the order of first use (the search meets
        // the same cycles in the same order): a long condition calls a few predicates
        // hundreds of thousands of times.
        let mut seen = vec![false; n];
        let mut out = Vec::new();
        let edges: Vec<Vec<(usize, Span)>> = (0..n)
            .map(|i| {
                collect_user_preds(&self.model.predicates[i].body, &mut out);
                let span = self.model.predicates[i].span;
                let edges: Vec<(usize, Span)> = out
                    .drain(..)
                    .filter(|&p| p < n && !std::mem::replace(&mut seen[p], true))
                    .map(|p| (p, span))
                    .collect();
                for &(p, _) in &edges {
                    seen[p] = false;
                }
                edges
            })
            .collect();
        let names: Vec<String> = self
            .model
            .predicates
            .iter()
            .map(|p| p.name.clone())
            .collect();
        let spans: Vec<Span> = self.model.predicates.iter().map(|p| p.span).collect();
        for cycle in find_cycles(&edges) {
            let first = cycle[0];
            let path: Vec<&str> = cycle.iter().map(|i| names[*i].as_str()).collect();
            let mut d = Diagnostic::error(
                codes::CYCLE,
                format!(
                    "the predicate `{}` depends on itself: {}",
                    names[first],
                    cycle_path(&path)
                ),
                spans[first],
            );
            for i in cycle.iter().skip(1).take(MAX_CYCLE_SHOWN) {
                d = d.with_label(spans[*i], "part of the cycle");
            }
            self.push(d);
        }
    }

    pub(super) fn action_cycles(&mut self) {
        let edges = &self.calls;
        let names: Vec<String> = self.model.actions.iter().map(|a| a.name.clone()).collect();
        let mut found = Vec::new();
        for cycle in find_cycles(edges) {
            // Report at the call that closes the cycle, in the first action of it.
            let first = cycle[0];
            let next = cycle.get(1).copied().unwrap_or(first);
            let call = edges[first]
                .iter()
                .find(|(t, _)| t.idx() == next)
                .map_or(self.model.actions[first].span, |(_, s)| *s);
            let path: Vec<&str> = cycle.iter().map(|i| names[*i].as_str()).collect();
            let mut d = Diagnostic::error(
                codes::CYCLE,
                format!(
                    "the action `{}` calls itself: {}",
                    names[first],
                    cycle_path(&path)
                ),
                call,
            )
            .with_hint(
                "an action that repeats is written with `repeat until …`, not by calling itself",
            );
            for w in cycle.windows(2).skip(1).take(MAX_CYCLE_SHOWN) {
                if let Some((_, s)) = edges[w[0]].iter().find(|(t, _)| t.idx() == w[1]) {
                    d = d.with_label(*s, "part of the cycle");
                }
            }
            found.push(d);
        }
        for d in found {
            self.push(d);
        }
    }

    pub(super) fn task(&mut self, _file: FileId, t: &ast::TaskDef, _span: Span) {
        let world = self.lookup(&t.world, &[DefKind::World], "world", &[]);
        let mut ctx = Ctx::new(Vec::new(), &self.names);
        let body = self.expr(&t.body, &mut ctx);
        let goal = t.goal.as_ref().map(|g| self.cond(g, &[], Some(&mut ctx)));
        let Some(wdef) = world else { return };
        let wid = WorldId::from_idx(wdef.index);
        // The world is lent out of the model while its task is checked (nothing below reads
        // it there) and put back at the end: a copy per task would make many tasks over a
        // large world quadratic.
        let placeholder = World {
            name: String::new(),
            span: t.world.span,
            kind: WorldKind::Scene(Scene::default()),
        };
        let w = std::mem::replace(&mut self.model.worlds[wdef.index], placeholder);
        let robot = w.scene().and_then(|s| s.robots.first()).map(|r| r.robot);
        // Everything the task reaches: its body, the actions it calls, the bindings of the
        // domains it plans with, and so on. World requirements of an action are checked once
        // per world (a second task in the same world would only repeat the diagnostics), so
        // many tasks over deep call graphs stay linear.
        let mut needs: Vec<(Need, Span)> = ctx.needs.clone();
        let mut traverses: Vec<Span> = ctx.traverses.clone();
        let mut preds: Vec<PredicateId> = ctx.preds.clone();
        let mut seen = self.world_actions.remove(&wdef.index).unwrap_or_default();
        let mut stack: Vec<usize> = ctx.calls.iter().map(|(a, _)| a.idx()).collect();
        let mut domains_done = FastSet::default();
        let mut plans: Vec<PlanId> = ctx.plans.clone();
        let mut roots_done = FastSet::default();
        let needy = self.reaches_needs();
        // Calls whose requirements are all names that hold in this world need no walk.
        if let WorldKind::Scene(_) = &w.kind {
            let summaries = self.need_summaries();
            let mut kept = Vec::with_capacity(stack.len());
            let mut decided = FastSet::default();
            for a in std::mem::take(&mut stack) {
                if !decided.insert(a) {
                    continue;
                }
                let holds = match summaries.get(a) {
                    Some(Some(keys)) => self.needs_hold(keys, wdef.def, robot),
                    _ => false,
                };
                if !holds {
                    kept.push(a);
                }
            }
            stack = kept;
        }
        loop {
            while let Some(a) = stack.pop() {
                if !needy.get(a).copied().unwrap_or(true) || !seen.insert(a) {
                    continue;
                }
                needs.extend(self.needs[a].iter().cloned());
                traverses.extend(self.traverses[a].iter().copied());
                preds.extend(self.preds_in[a].iter().copied());
                stack.extend(self.calls[a].iter().map(|(x, _)| x.idx()));
            }
            // Plans: every one the task can reach, through actions that reach any.
            // What each called action reaches is found once per check: many tasks may call
            // the head of one long chain of actions.
            let reach = self.reaches_plans();
            for &(root, _) in &ctx.calls {
                let root = root.idx();
                if !reach[root] || !roots_done.insert(root) {
                    continue;
                }
                if let Some(found) = self.plans_from.get(&root) {
                    plans.extend(found.iter().copied());
                    continue;
                }
                let mut found = Vec::new();
                let mut pstack = vec![root];
                let mut pseen = FastSet::default();
                while let Some(a) = pstack.pop() {
                    if !reach[a] || !pseen.insert(a) {
                        continue;
                    }
                    found.extend(self.plans_in[a].iter().copied());
                    pstack.extend(self.calls[a].iter().map(|(x, _)| x.idx()));
                }
                found.sort();
                found.dedup();
                plans.extend(found.iter().copied());
                self.plans_from.insert(root, found.into());
            }
            let mut more = false;
            let mut k = 0;
            while k < plans.len() {
                let d = self.model.plans[plans[k].idx()].domain.idx();
                k += 1;
                if domains_done.insert(d) {
                    let info = &self.domain_info[d];
                    if self.world_domains.insert((wdef.index, d)) {
                        needs.extend(info.needs.iter().cloned());
                    }
                    plans.extend(info.plans.iter().copied());
                    for (x, _) in &info.calls {
                        more = true;
                        stack.push(x.idx());
                        ctx.calls.push((*x, Span::default()));
                    }
                }
            }
            if !more {
                break;
            }
        }
        self.world_actions.insert(wdef.index, seen);
        // Named conditions reach into the world too, and may use each other.
        let mut pseen = FastSet::default();
        while let Some(p) = preds.pop() {
            if !pseen.insert(p) || !self.world_preds.insert((wdef.index, p.idx())) {
                continue;
            }
            if let Some(n) = self.pred_needs.get(p.idx()) {
                needs.extend(n.iter().cloned());
            }
            let mut inner = Vec::new();
            collect_user_preds(&self.model.predicates[p.idx()].body, &mut inner);
            preds.extend(inner.into_iter().map(PredicateId::from_idx));
        }
        plans.sort();
        plans.dedup();
        let mut instances = Vec::new();
        match &w.kind {
            WorldKind::Gates(_) => {
                if traverses.is_empty() {
                    self.push(
                        Diagnostic::error(
                            codes::WRONG_WORLD,
                            format!("`{}` is a gate world; its tasks are `traverse`", w.name),
                            t.body.span,
                        )
                        .with_label(w.span, "the world"),
                    );
                }
                if let Some((_, s)) = needs.first() {
                    self.push(
                        Diagnostic::error(
                            codes::WRONG_WORLD,
                            "a gate world has no robot or entities, but this task uses them",
                            *s,
                        )
                        .with_label(t.world.span, "the task's world"),
                    );
                }
            }
            WorldKind::Scene(scene) => {
                for s in &traverses {
                    self.push(
                        Diagnostic::error(
                            codes::WRONG_WORLD,
                            "`traverse` runs in a gate world (`world NAME = gate_traversal { … }`)",
                            *s,
                        )
                        .with_label(t.world.span, "the task's world"),
                    );
                }
                self.check_needs(&needs, wdef.def, robot, t, &w.name);
                let mut done = FastSet::default();
                let mut reported = std::mem::take(&mut self.reported);
                for p in &plans {
                    if done.insert(*p)
                        && let Some(inst) = self.plan_instance(*p, scene, &mut reported)
                    {
                        instances.push(inst);
                    }
                }
                self.reported = reported;
            }
        }
        self.model.worlds[wdef.index] = w;
        self.model.tasks.push(Task {
            name: t.name.text.as_str().to_owned(),
            span: t.name.span,
            world: wid,
            robot,
            body,
            goal,
            plans: instances,
        });
    }

    /// For each action: whether a `plan` is reachable from it through calls.
    fn reaches_plans(&mut self) -> std::rc::Rc<[bool]> {
        if let Some(r) = &self.reaches_plans {
            return r.clone();
        }
        let r = self.reaching(|c, a| !c.plans_in[a].is_empty());
        self.reaches_plans = Some(r.clone());
        r
    }

    /// For each action, whether it or an action it calls, directly or not, has world
    /// requirements: a task's walk over the actions it reaches, once per world, skips the
    /// calls that have none (a long chain of wrappers over thousands of worlds).
    fn reaches_needs(&mut self) -> std::rc::Rc<[bool]> {
        if let Some(r) = &self.reaches_needs {
            return r.clone();
        }
        let r = self.reaching(|c, a| {
            !c.needs[a].is_empty() || !c.traverses[a].is_empty() || !c.preds_in[a].is_empty()
        });
        self.reaches_needs = Some(r.clone());
        r
    }

    /// For each action, the distinct requirements it and everything it reaches have, when
    /// they are all names: `None` where something below reads literal configuration values,
    /// runs `traverse`, evaluates a named condition, or calls in a cycle, or once the lists
    /// built exceed [`SUMMARY_BUDGET`] entries. A task whose calls' requirements all hold in
    /// its world need not walk the actions below them: thousands of worlds over one long
    /// chain of actions check a few names each.
    fn need_summaries(&mut self) -> std::rc::Rc<[Option<NeedKeys>]> {
        if let Some(s) = &self.need_summaries {
            return s.clone();
        }
        let n = self.calls.len();
        let mut state = vec![0u8; n];
        let mut out: Vec<Option<NeedKeys>> = vec![None; n];
        let mut budget = SUMMARY_BUDGET;
        for start in 0..n {
            if state[start] != 0 {
                continue;
            }
            state[start] = 1;
            let mut stack = vec![(start, 0usize)];
            while let Some(top) = stack.last_mut() {
                let (a, i) = *top;
                if let Some(&(c, _)) = self.calls[a].get(i) {
                    top.1 += 1;
                    let c = c.idx();
                    if c < n && state[c] == 0 {
                        state[c] = 1;
                        stack.push((c, 0));
                    }
                    continue;
                }
                stack.pop();
                out[a] = self.summary_of(a, &out, &state, &mut budget);
                state[a] = 2;
            }
        }
        let out: std::rc::Rc<[Option<NeedKeys>]> = out.into();
        self.need_summaries = Some(out.clone());
        out
    }

    /// [`Self::need_summaries`] of action `a`, its callees done.
    fn summary_of(
        &self,
        a: usize,
        done: &[Option<NeedKeys>],
        state: &[u8],
        budget: &mut usize,
    ) -> Option<NeedKeys> {
        if !self.traverses[a].is_empty() || !self.preds_in[a].is_empty() {
            return None;
        }
        let mut own: Vec<NeedKey> = Vec::with_capacity(self.needs[a].len());
        for (need, _) in &self.needs[a] {
            own.push(need_key(need)?);
        }
        let mut lists: Vec<&NeedKeys> = Vec::new();
        for (c, _) in &self.calls[a] {
            let c = c.idx();
            // A callee still being walked is on a cycle.
            if state.get(c) != Some(&2) {
                return None;
            }
            lists.push(done[c].as_ref()?);
        }
        lists.sort_by_key(|l| std::cmp::Reverse(l.len()));
        lists.dedup_by(|x, y| std::rc::Rc::ptr_eq(x, y));
        let cost = own.len() + lists.iter().map(|l| l.len()).sum::<usize>();
        if cost > *budget {
            return None;
        }
        *budget -= cost;
        if own.is_empty() && lists.len() == 1 {
            return Some(lists[0].clone());
        }
        own.extend(lists.iter().flat_map(|l| l.iter().cloned()));
        own.sort_unstable();
        own.dedup();
        // All of it already in the largest callee's list: share that one.
        if let Some(first) = lists.first()
            && first.len() == own.len()
        {
            return Some((*first).clone());
        }
        Some(own.into())
    }

    /// True when every requirement of `keys` holds in the world defined at `world` (a
    /// scene) and its robot.
    fn needs_hold(&mut self, keys: &[NeedKey], world: DefId, robot: Option<RobotId>) -> bool {
        let has = |n: &str| self.names.world_entity(world, n).is_some();
        let r = robot.and_then(|id| Some((id, self.model.robots.get(id.idx())?)));
        keys.iter()
            .all(|k| need_failure(&key_need(k), &has, &self.names, r, "").is_none())
    }

    /// For each action, whether it or an action it reaches has `own`.
    fn reaching(&self, own: impl Fn(&Self, usize) -> bool) -> std::rc::Rc<[bool]> {
        let n = self.calls.len();
        let mut callers: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (a, cs) in self.calls.iter().enumerate() {
            for (b, _) in cs {
                if b.idx() < n {
                    callers[b.idx()].push(a);
                }
            }
        }
        let mut r = vec![false; n];
        let mut stack: Vec<usize> = (0..n).filter(|a| own(self, *a)).collect();
        while let Some(a) = stack.pop() {
            if std::mem::replace(&mut r[a], true) {
                continue;
            }
            stack.extend(callers[a].iter().copied());
        }
        r.into()
    }

    fn check_needs(
        &mut self,
        needs: &[(Need, Span)],
        world: DefId,
        robot: Option<RobotId>,
        t: &ast::TaskDef,
        wname: &str,
    ) {
        let mut reported = FastSet::default();
        // The robots are lent out of the model for the loop (nothing in it reads them
        // there): a copy per task would make many tasks with a large robot quadratic.
        let robots = std::mem::take(&mut self.model.robots);
        let r = robot.and_then(|id| Some((id, robots.get(id.idx())?)));
        // Names are looked up in the table of names, which keeps the world's entities and
        // the robot's parts by name: a scan of a world's entities or a robot's parts for
        // each use would make many uses over a large world or robot quadratic.
        for (need, span) in needs {
            if !reported.insert(*span) {
                continue;
            }
            let msg = match need {
                Need::Values(g, v) => {
                    if let Some((id, r)) = r
                        && let Some(gi) = self.names.robot_group(id, g)
                    {
                        self.config_values(r, gi, v);
                    }
                    continue;
                }
                _ => match need_failure(
                    need,
                    &|n| self.names.world_entity(world, n).is_some(),
                    &self.names,
                    r,
                    wname,
                ) {
                    Some(m) => m,
                    None => continue,
                },
            };
            self.push(
                Diagnostic::error(codes::WRONG_WORLD, msg, *span).with_label(
                    t.name.span,
                    format!("used by this task, which runs in `{wname}`"),
                ),
            );
        }
        self.model.robots = robots;
    }
}

fn collect_user_preds(c: &Cond, out: &mut Vec<usize>) {
    match c {
        Cond::User { pred, .. } => out.push(pred.idx()),
        Cond::Not(x) => collect_user_preds(x, out),
        Cond::And(v) | Cond::Or(v) => v.iter().for_each(|x| collect_user_preds(x, out)),
        _ => {}
    }
}

/// A node of a graph given as edge lists: its index among them.
trait Node: Copy {
    fn node(self) -> usize;
}

impl Node for usize {
    fn node(self) -> usize {
        self
    }
}

impl Node for ActionId {
    fn node(self) -> usize {
        self.idx()
    }
}

/// The elementary cycles of a graph, one per strongly connected component that has one,
/// each listed from its smallest node. Iterative, so deep call chains cannot overflow, and
/// linear in the graph: each node on the stack knows its place in it, and the stack keeps a
/// running count of the nodes already in a reported cycle, so a back edge is judged in
/// constant time however deep the stack is.
fn find_cycles<T: Node>(edges: &[Vec<(T, Span)>]) -> Vec<Vec<usize>> {
    let n = edges.len();
    // Colours: 0 unvisited, 1 on the stack, 2 done.
    let mut colour = vec![0u8; n];
    let mut cycles = Vec::new();
    let mut in_cycle = vec![false; n];
    let mut place = vec![0usize; n];
    for root in 0..n {
        if colour[root] != 0 {
            continue;
        }
        // (node, next edge, nodes of reported cycles among the stack up to this one).
        let mut stack: Vec<(usize, usize, usize)> = vec![(root, 0, usize::from(in_cycle[root]))];
        colour[root] = 1;
        place[root] = 0;
        while let Some((node, next, _)) = stack.last_mut() {
            let node = *node;
            if let Some(&(t, _)) = edges[node].get(*next) {
                let t = t.node();
                *next += 1;
                if t >= n {
                    continue;
                }
                match colour[t] {
                    0 => {
                        colour[t] = 1;
                        place[t] = stack.len();
                        let below = stack.last().map_or(0, |e| e.2);
                        stack.push((t, 0, below + usize::from(in_cycle[t])));
                    }
                    1 => {
                        let pos = place[t];
                        let before = if pos == 0 { 0 } else { stack[pos - 1].2 };
                        let top = stack.last().map_or(0, |e| e.2);
                        if top == before {
                            // No node from `t` up is in a reported cycle: report this one.
                            let cycle: Vec<usize> = stack[pos..].iter().map(|e| e.0).collect();
                            for (k, e) in stack.iter_mut().enumerate().skip(pos) {
                                in_cycle[e.0] = true;
                                e.2 = before + (k - pos + 1);
                            }
                            cycles.push(cycle);
                        }
                    }
                    _ => {}
                }
            } else {
                colour[node] = 2;
                stack.pop();
            }
        }
    }
    cycles
}

/// How many requirement entries the summaries of one check build in all.
const SUMMARY_BUDGET: usize = 1 << 22;

/// A world requirement as a name (or a group's configuration name): `Need` without
/// literal values, ordered so that a set of them can be sorted.
pub(crate) type NeedKey = (u8, ast::Name, ast::Name);

/// The distinct requirements an action and everything it reaches have, sorted; shared
/// between an action and the one it calls when it adds none of its own.
pub(crate) type NeedKeys = std::rc::Rc<[NeedKey]>;

/// `need` as a key; `None` for literal configuration values, which are checked by reading
/// the values, use by use.
fn need_key(need: &Need) -> Option<NeedKey> {
    let none = ast::Name::default();
    Some(match need {
        Need::Entity(n) => (0, n.clone(), none),
        Need::Group(g) => (1, g.clone(), none),
        Need::Hand(h) => (2, h.clone(), none),
        Need::Config(g, c) => (3, g.clone(), c.clone()),
        Need::Values(..) => return None,
    })
}

/// The requirement a key stands for.
fn key_need(k: &NeedKey) -> Need {
    match k.0 {
        0 => Need::Entity(k.1.clone()),
        1 => Need::Group(k.1.clone()),
        2 => Need::Hand(k.1.clone()),
        _ => Need::Config(k.1.clone(), k.2.clone()),
    }
}

/// Why `need` does not hold in world `wname` (where `has_entity` tells its entity names,
/// with the robot `r` of part index `parts`), or `None` when it holds. Literal values
/// always hold here: they are checked by reading them.
fn need_failure(
    need: &Need,
    has_entity: &dyn Fn(&str) -> bool,
    names: &super::names::Names,
    r: Option<(RobotId, &Robot)>,
    wname: &str,
) -> Option<String> {
    let group = |g: &str| r.and_then(|(id, _)| names.robot_group(id, g));
    match need {
        Need::Entity(n) if !has_entity(n) => {
            Some(format!("the world `{wname}` has no entity `{n}`"))
        }
        Need::Entity(_) | Need::Values(..) => None,
        Need::Group(g) => match r {
            None => Some(format!(
                "the world `{wname}` has no robot to move the group `{g}`"
            )),
            Some((_, r)) if group(g).is_none() => Some(format!(
                "the robot `{}` of world `{wname}` has no group `{g}`",
                r.name
            )),
            _ => None,
        },
        Need::Hand(h) => match r {
            None => Some(format!(
                "the world `{wname}` has no robot with the hand `{h}`"
            )),
            Some((id, r)) if !names.robot_has_hand(id, h) => Some(format!(
                "the robot `{}` of world `{wname}` has no hand `{h}`",
                r.name
            )),
            _ => None,
        },
        Need::Config(g, c) => match r {
            Some((id, r)) if group(g).is_some_and(|gi| !names.robot_has_config(id, gi, c)) => Some(
                format!("the robot `{}` has no configuration `{c}` of `{g}`", r.name),
            ),
            _ => None,
        },
    }
}

/// How many names of a cycle a diagnostic spells out (and labels): a generated cycle may
/// run through thousands of definitions.
const MAX_CYCLE_SHOWN: usize = 8;

/// How many unreachable accepting states a diagnostic labels; the rest are counted.
const MAX_ACCEPTS_SHOWN: usize = 8;

/// `a → b → c → a`, or for a long cycle its first names, `…` and the count.
fn cycle_path(names: &[&str]) -> String {
    let Some(first) = names.first() else {
        return String::new();
    };
    if names.len() <= MAX_CYCLE_SHOWN {
        return format!("{} → {first}", names.join(" → "));
    }
    format!(
        "{} → … → {first} ({} definitions)",
        names[..MAX_CYCLE_SHOWN].join(" → "),
        names.len()
    )
}

/// An entity's kind and class for messages: "an object (glass)", "a surface".
fn entity_phrase(kind: EntityKind, class: Option<&str>) -> String {
    let article = if matches!(kind, EntityKind::Object | EntityKind::Obstacle) {
        "an"
    } else {
        "a"
    };
    match class {
        Some(c) => format!("{article} {} ({c})", kind.as_str()),
        None => format!("{article} {}", kind.as_str()),
    }
}

/// What an argument of a `DOMAIN.pred(args)` use is, for the check against the binding.
pub(crate) enum ArgKind {
    /// A parameter of the enclosing definition: its declared type and declaration.
    Param(EntityType, Span),
    /// A world entity: its kind and class.
    Entity(EntityKind, Option<String>),
}

/// An argument of a `DOMAIN.pred(args)` use, checked once the bindings are read.
pub(crate) struct BoundArg {
    pub domain: DomainId,
    pub pred: usize,
    pub index: usize,
    pub name: String,
    pub span: Span,
    pub have: ArgKind,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph(n: usize, edges: &[(usize, usize)]) -> Vec<Vec<(usize, Span)>> {
        let mut g = vec![Vec::new(); n];
        for &(a, b) in edges {
            g[a].push((b, Span::new(FileId(0), 0, 0)));
        }
        g
    }

    #[test]
    fn one_cycle_per_strongly_connected_component() {
        // 0 → 1 → 0 and 1 → 2 → 1 share node 1: one component, one cycle; 3 → 3 alone.
        let g = graph(5, &[(0, 1), (1, 0), (1, 2), (2, 1), (3, 3), (4, 0)]);
        assert_eq!(find_cycles(&g), vec![vec![0, 1], vec![3]]);
        assert!(find_cycles(&graph(3, &[(0, 1), (1, 2)])).is_empty());
    }

    #[test]
    fn long_cycles_and_many_back_edges() {
        let n = 200_000;
        let ring: Vec<(usize, usize)> = (0..n).map(|i| (i, (i + 1) % n)).collect();
        let cycles = find_cycles(&graph(n, &ring));
        assert_eq!(cycles.len(), 1);
        assert_eq!(cycles[0].len(), n);
        assert!(cycles[0].iter().enumerate().all(|(i, x)| i == *x));
        // A chain whose every node also leads back to the first: the first back edge closes
        // the whole chain, every later one falls inside it.
        let mut edges: Vec<(usize, usize)> = (0..n - 1).map(|i| (i, i + 1)).collect();
        edges.extend((0..n).map(|i| (i, 0)));
        let cycles = find_cycles(&graph(n, &edges));
        assert_eq!(cycles.len(), 1);
        assert_eq!(cycles[0].len(), n);
    }

    #[test]
    fn a_long_cycle_is_shortened_in_messages() {
        assert_eq!(cycle_path(&["a", "b"]), "a → b → a");
        let names: Vec<String> = (0..20).map(|i| format!("a{i}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        assert_eq!(
            cycle_path(&refs),
            "a0 → a1 → a2 → a3 → a4 → a5 → a6 → a7 → … → a0 (20 definitions)"
        );
    }
}

/// How the action that starts with keyword `word` is written, for a call spelled like one
/// (`sequence()`, `traverse(x)`); `None` for any other name.
fn keyword_form(word: &str) -> Option<&'static str> {
    Some(match word {
        "sequence" => "sequence { … }",
        "parallel" => "parallel { … }",
        "repeat" => "repeat until CONDITION { … }",
        "checkpoint" => "checkpoint { … }",
        "move" => "move GROUP to CONFIG",
        "pose" => "pose GROUP at (x, y, z) …",
        "poses" => "poses GROUP from SAMPLER(…)",
        "tsr" => "tsr GROUP { … }",
        "hand" => "hand [HAND] open|close",
        "attach" => "attach OBJECT to HAND",
        "detach" => "detach OBJECT [onto SURFACE]",
        "set" => "set [not] FACT(…)",
        "plan" => "plan DOMAIN goal (…)",
        "automaton" => "automaton { … }",
        "traverse" => "traverse",
        _ => return None,
    })
}
