//! Instantiates a task's action expression as the hierarchy of ctask-core actions (thesis
//! ch. 3): sequences, parallels, repetitions, checkpoints, automata, the PDDL action, and
//! at the leaves configuration planning, reach actions with their goal samplers, hand
//! movements and the virtual actions. Every action gets a path-like name and its source
//! span in the [`Nodes`] side table.

use crate::cond::{Names, fact_text};
use crate::filter::Filter;
use crate::index::NameIndex;
use crate::invariant;
use crate::nodes::Nodes;
use crate::registry::{Registry, SamplerArg, SamplerRequest};
use crate::scene::RobotLayout;
use ctask_check::model::{
    self, Anchor, ConfigTarget, Expr, ExprKind, Frame, Model, MoveExpr, Planning, PoseExpr,
    PosesExpr, SamplerValue, Task, Term, TsrExpr,
};
use ctask_core::actions::{
    Automaton, AutomatonState, Branch, Checkpoint, Parallel, PddlAction, Primitive, Repetition,
    Sequence, Tagged, Target, Transition,
};
use ctask_core::{Action, ActionId};
use ctask_geom::{Pose, ToolId};
use ctask_robot::{
    AttachSolver, ConfigPlanning, DetachSolver, EntityRef, FrameRef, GeoCond, HandMovement,
    Measure, MotionSettings, PoseRegion, Reach, ReachConfig, Scene, SetFact, StraightLine,
    TsrSampler,
};
use ctask_strips::{GroundAtom, ObjectId, PlanStep};
use ctask_syntax::Span;
use std::cell::RefCell;
use std::f64::consts::{FRAC_PI_2, PI};
use std::rc::Rc;

pub type BoxAction = Box<dyn Action<Scene>>;

/// The most argument combinations one call's `any` arguments may give.
const MAX_COMBINATIONS: usize = 10_000;

/// The most ground atoms one bound predicate may have.
const MAX_ATOMS: usize = 100_000;

/// The most ground atoms the bound predicates of one plan may have in all: each start
/// state evaluates every one of them.
const MAX_PLAN_ATOMS: usize = 1_000_000;

/// The most actions one task compiles into, and bytes of their names.
const MAX_NODES: usize = 500_000;
const MAX_NAME_BYTES: usize = 64 << 20;

/// A compile error at a source span.
#[derive(Clone, Debug, PartialEq)]
pub struct CompileError {
    pub message: String,
    pub span: Span,
}

impl CompileError {
    /// The error as a located diagnostic (`R0001`), for the same rendering as the checker's.
    pub fn to_diagnostic(&self) -> ctask_syntax::Diagnostic {
        ctask_syntax::Diagnostic::error("R0001", self.message.clone(), self.span)
    }
}

/// Settings of the instantiated hierarchy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildSettings {
    /// Rounds of a repetition (and automaton states passed through) along one line of
    /// configurations; `None` derives it from the number of objects.
    pub max_rounds: Option<u32>,
    /// The default time budget of one motion-planner call.
    pub motion_budget_s: f64,
    /// The time budget of one symbolic plan.
    pub symbolic_budget_s: f64,
    /// The search's deadline, which every motion-planner call respects.
    pub deadline: Option<std::time::Instant>,
}

impl Default for BuildSettings {
    fn default() -> Self {
        BuildSettings {
            max_rounds: None,
            motion_budget_s: 1.0,
            symbolic_budget_s: 5.0,
            deadline: None,
        }
    }
}

/// Everything action construction needs; cheap to clone into the PDDL action's binder.
#[derive(Clone)]
pub struct Builder {
    pub model: Rc<Model>,
    pub task: Rc<Task>,
    pub scene: Rc<Scene>,
    pub layout: Rc<RobotLayout>,
    pub registry: Rc<Registry>,
    pub nodes: Rc<RefCell<Nodes>>,
    pub settings: BuildSettings,
    /// The task's names, indexed once ([`NameIndex::new`] of the model, task and scene).
    pub index: Rc<NameIndex>,
}

impl std::fmt::Debug for Builder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Builder")
            .field("task", &self.task.name)
            .finish()
    }
}

fn err(message: impl Into<String>, span: Span) -> CompileError {
    CompileError {
        message: message.into(),
        span,
    }
}

impl Builder {
    fn names(&self) -> Names<'_> {
        Names {
            model: &self.model,
            scene: &self.scene,
            robot: self.task.robot.map(|r| &self.model.robots[r.idx()]),
            index: &self.index,
            world: &self.model.worlds[self.task.world.idx()],
        }
    }

    fn robot(&self, span: Span) -> Result<&model::Robot, CompileError> {
        self.task
            .robot
            .map(|r| &self.model.robots[r.idx()])
            .ok_or_else(|| err("this world has no robot", span))
    }

    fn max_rounds(&self) -> u32 {
        self.settings
            .max_rounds
            .unwrap_or(2 * self.scene.movables.len() as u32 + 4)
    }

    /// Registers an action of the hierarchy; past [`MAX_NODES`] actions, or
    /// [`MAX_NAME_BYTES`] of their names, the task is refused: a call graph that doubles at
    /// every level, or names that repeat a long call path, would otherwise compile into
    /// gigabytes before the search starts.
    fn node(
        &self,
        name: String,
        kind: &'static str,
        span: Span,
        parent: Option<ActionId>,
    ) -> Result<ActionId, CompileError> {
        let mut nodes = self.nodes.borrow_mut();
        if nodes.nodes.len() >= MAX_NODES || nodes.name_bytes() + name.len() > MAX_NAME_BYTES {
            return Err(err(
                format!(
                    "the task compiles into more than {MAX_NODES} actions, or {} MiB of their names",
                    MAX_NAME_BYTES >> 20
                ),
                span,
            ));
        }
        Ok(nodes.add(name, kind, span, parent))
    }

    /// The task's root: its body, whose goal states must satisfy the task's goal.
    pub fn root(&self) -> Result<(BoxAction, Option<GeoCond>), CompileError> {
        let goal = match &self.task.goal {
            Some(g) => Some(
                self.names()
                    .cond(g, &[])
                    .map_err(|m| err(m, self.task.span))?,
            ),
            None => None,
        };
        let name = self.task.name.clone();
        match &goal {
            Some(g) => {
                let id = self.node(name.clone(), "goal", self.task.span, None)?;
                let body = self.expr(&self.task.body, &[], &name, Some(id))?;
                let cond = g.clone();
                let reg = self.registry.clone();
                Ok((
                    Box::new(Filter::goal(
                        id,
                        body,
                        Box::new(move |scene: &Scene, s: &_| cond.eval(scene, s, reg.as_ref())),
                    )),
                    goal,
                ))
            }
            None => Ok((self.expr(&self.task.body, &[], &name, None)?, None)),
        }
    }

    fn group(&self, name: &str, span: Span) -> Result<(Vec<usize>, Option<ToolId>), CompileError> {
        let r = self.robot(span)?;
        let g = *self
            .index
            .groups
            .get(name)
            .ok_or_else(|| err(format!("the robot has no group `{name}`"), span))?;
        let vars = self.layout.group_vars[g.idx()].clone();
        let hand = self
            .index
            .group_hand
            .get(&g)
            .copied()
            .or_else(|| (!r.hands.is_empty()).then_some(0));
        Ok((vars, hand.map(|h| self.layout.hands[h].1)))
    }

    fn motion(&self, p: &Planning, span: Span) -> Result<MotionSettings, CompileError> {
        let planner = self.registry.get_planner(&p.planner).ok_or_else(|| {
            err(
                format!("no primitive planner `{}` is registered", p.planner),
                span,
            )
        })?;
        Ok(MotionSettings {
            planner,
            budget_s: p.budget.unwrap_or(self.settings.motion_budget_s),
            simplify: true,
            deadline: self.settings.deadline,
            custom: self.registry.get_custom_planner(&p.planner).cloned(),
        })
    }

    fn reach(&self, p: &Planning, span: Span) -> Result<ReachConfig, CompileError> {
        Ok(ReachConfig {
            goals_per_start: p.count.max(1) as usize,
            motion: self.motion(p, span)?,
            ..ReachConfig::default()
        })
    }

    fn entity(
        &self,
        t: &Term,
        env: &[String],
        span: Span,
    ) -> Result<(String, EntityRef), CompileError> {
        let n = self.names();
        let name = n.term(t, env).map_err(|m| err(m, span))?;
        let e = n.entity(&name).map_err(|m| err(m, span))?;
        Ok((name, e))
    }

    fn movable(
        &self,
        t: &Term,
        env: &[String],
        span: Span,
    ) -> Result<(String, usize), CompileError> {
        match self.entity(t, env, span)? {
            (n, EntityRef::Movable(i)) => Ok((n, i)),
            (n, _) => Err(err(format!("`{n}` is not a movable object"), span)),
        }
    }

    /// The half height of an entity's shape, from the model.
    fn half_height(&self, name: &str) -> f64 {
        self.model.worlds[self.task.world.idx()]
            .scene()
            .and_then(|s| {
                self.index
                    .model_entities
                    .get(name)
                    .map(|e| s.entities[e.idx()].shape.half_height())
            })
            .unwrap_or(0.0)
    }

    fn frame(
        &self,
        f: &Frame,
        env: &[String],
        span: Span,
    ) -> Result<(FrameRef, Pose), CompileError> {
        match f {
            Frame::World => Ok((FrameRef::World(Pose::identity()), Pose::identity())),
            Frame::Entity(t, anchor) => {
                let (name, e) = self.entity(t, env, span)?;
                let h = self.half_height(&name);
                let dz = match anchor {
                    Anchor::Centre => 0.0,
                    Anchor::Top => h,
                    Anchor::Bottom => -h,
                };
                let anchor = Pose::translation(0.0, 0.0, dz);
                Ok(match e {
                    EntityRef::Movable(i) => (FrameRef::Object(i), anchor),
                    other => {
                        let (_, pose) = self.scene.entity_geometry(&self.start_state(), other);
                        (FrameRef::World(pose * anchor), Pose::identity())
                    }
                })
            }
        }
    }

    /// Fixed entities do not move, so any state gives their pose; the scene's start
    /// layout is used.
    fn start_state(&self) -> ctask_robot::GeoState {
        ctask_robot::GeoState {
            q: self.scene.robot.neutral(),
            objects: vec![Pose::identity(); self.scene.movables.len()],
            held: vec![None; self.scene.movables.len()],
            facts: Default::default(),
        }
    }

    /// Builds `e` with parameters bound to `env`; `path` names the enclosing action.
    pub fn expr(
        &self,
        e: &Expr,
        env: &[String],
        path: &str,
        parent: Option<ActionId>,
    ) -> Result<BoxAction, CompileError> {
        let span = e.span;
        match &e.kind {
            ExprKind::Sequence(items) | ExprKind::Parallel(items) => {
                let seq = matches!(e.kind, ExprKind::Sequence(_));
                let kind = if seq { "sequence" } else { "parallel" };
                // Sequences and parallels structure the hierarchy but do not name a step
                // of the plan: their children are named under the enclosing action.
                let id = self.node(format!("{path}/{kind}"), kind, span, parent)?;
                let children = items
                    .iter()
                    .map(|c| self.expr(c, env, path, Some(id)))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(if seq {
                    Box::new(Sequence::new(id, children))
                } else {
                    Box::new(Parallel::new(id, children))
                })
            }
            ExprKind::Repeat { until, body } => {
                let here = format!("{path}/repeat");
                let id = self.node(here.clone(), "repeat", span, parent)?;
                let child = self.expr(body, env, &here, Some(id))?;
                let cond = self.names().cond(until, env).map_err(|m| err(m, span))?;
                let reg = self.registry.clone();
                Ok(Box::new(Repetition::new(
                    id,
                    child,
                    Box::new(move |scene: &Scene, s: &_| cond.eval(scene, s, reg.as_ref())),
                    self.max_rounds(),
                )))
            }
            ExprKind::Checkpoint(body) => {
                let here = format!("{path}/checkpoint");
                let id = self.node(here.clone(), "checkpoint", span, parent)?;
                Ok(Box::new(Checkpoint::new(
                    id,
                    self.expr(body, env, &here, Some(id))?,
                )))
            }
            ExprKind::Move(m) => {
                let MoveExpr {
                    group,
                    target,
                    planning,
                } = &**m;
                let (vars, _) = self.group(group, span)?;
                let r = self.robot(span)?;
                let values = match target {
                    ConfigTarget::Values(v) => v.clone(),
                    ConfigTarget::Named(n) => {
                        let g = *self
                            .index
                            .groups
                            .get(group.as_str())
                            .ok_or_else(|| err("unknown group", span))?;
                        let c = self.index.configs.get(&(g, n.clone())).ok_or_else(|| {
                            err(format!("no configuration `{n}` of `{group}`"), span)
                        })?;
                        r.configs[*c].values.clone()
                    }
                };
                if values.len() != vars.len() {
                    return Err(err(
                        format!(
                            "`{group}` has {} variables but the target lists {}",
                            vars.len(),
                            values.len()
                        ),
                        span,
                    ));
                }
                let label = match target {
                    ConfigTarget::Named(n) => n.clone(),
                    ConfigTarget::Values(_) => "config".into(),
                };
                let id = self.node(
                    format!("{path}/move {group} to {label}"),
                    "move",
                    span,
                    parent,
                )?;
                Ok(Box::new(Primitive::new(
                    id,
                    Box::new(ConfigPlanning {
                        group: group.clone(),
                        vars,
                        target: values,
                        settings: self.motion(planning, span)?,
                    }),
                )))
            }
            ExprKind::Pose(p) => {
                let PoseExpr {
                    group,
                    pose,
                    frame,
                    planning,
                } = &**p;
                let (vars, tool) = self.group(group, span)?;
                let tool = tool.ok_or_else(|| err(format!("`{group}` moves no hand"), span))?;
                let (frame, anchor) = self.frame(frame, env, span)?;
                let region = PoseRegion {
                    frame,
                    offset: anchor * pose.geometry(),
                    bounds: [[0.0; 2]; 6],
                };
                let id = self.node(format!("{path}/pose {group}"), "pose", span, parent)?;
                self.region_action(id, group, vars, tool, region, [false; 6], planning, span)
            }
            ExprKind::Tsr(t) => {
                let TsrExpr {
                    group,
                    tsr,
                    planning,
                    hold,
                } = &**t;
                let (vars, tool) = self.group(group, span)?;
                let tool = tool.ok_or_else(|| err(format!("`{group}` moves no hand"), span))?;
                let (frame, anchor) = self.frame(&tsr.frame, env, span)?;
                let free = [
                    [-5.0, 5.0],
                    [-5.0, 5.0],
                    [-5.0, 5.0],
                    [-PI, PI],
                    [-FRAC_PI_2, FRAC_PI_2],
                    [-PI, PI],
                ];
                let mut bounds = [[0.0; 2]; 6];
                for k in 0..6 {
                    bounds[k] = match tsr.bounds[k] {
                        Some(iv) => [iv.lo, iv.hi],
                        None => free[k],
                    };
                }
                // The anchor is a shift along the frame's z axis; the region's bounds are
                // taken about the anchored point.
                for k in 0..3 {
                    let shift = [
                        anchor.translation.x,
                        anchor.translation.y,
                        anchor.translation.z,
                    ][k];
                    bounds[k] = [bounds[k][0] + shift, bounds[k][1] + shift];
                }
                let region = PoseRegion {
                    frame,
                    offset: Pose::identity(),
                    bounds,
                };
                let id = self.node(format!("{path}/tsr {group}"), "tsr", span, parent)?;
                self.region_action(id, group, vars, tool, region, *hold, planning, span)
            }
            ExprKind::Poses(p) => {
                let PosesExpr {
                    group,
                    sampler,
                    builtin: _,
                    args,
                    planning,
                } = &**p;
                let (vars, tool) = self.group(group, span)?;
                let factory = self
                    .registry
                    .get_sampler(sampler)
                    .ok_or_else(|| err(format!("no sampler `{sampler}` is registered"), span))?
                    .clone();
                let mut entities = Vec::new();
                let mut options = Vec::new();
                let mut labels = Vec::new();
                for (name, v) in args {
                    let value = match v {
                        SamplerValue::Term(t) => {
                            let (n, e) = self.entity(t, env, span)?;
                            labels.push(n);
                            SamplerArg::Entity(e)
                        }
                        SamplerValue::Number(x) => SamplerArg::Number(*x),
                        SamplerValue::Range(iv) => SamplerArg::Range(iv.lo, iv.hi),
                        SamplerValue::Word(w) => SamplerArg::Word(w.clone()),
                    };
                    match name {
                        None => match value {
                            SamplerArg::Entity(e) => entities.push(e),
                            other => options.push((String::new(), other)),
                        },
                        Some(n) => options.push((n.clone(), value)),
                    }
                }
                let request = SamplerRequest {
                    scene: &self.scene,
                    vars: &vars,
                    tool,
                    entities,
                    options,
                };
                let s = factory(&request).map_err(|m| err(m, span))?;
                let config = self.reach(planning, span)?;
                let id = self.node(
                    format!("{path}/poses {group} from {sampler}({})", labels.join(", ")),
                    "poses",
                    span,
                    parent,
                )?;
                Ok(Box::new(Reach::new(id, group.clone(), vars, s, config)))
            }
            ExprKind::Relative(r) => {
                let (vars, tool) = self.group(&r.group, span)?;
                let tool = tool.ok_or_else(|| {
                    err(
                        format!("the group `{}` moves no hand's tool frame", r.group),
                        span,
                    )
                })?;
                let word = if r.retreat { "retreat" } else { "approach" };
                let id = self.node(
                    format!("{path}/{word} {} {:.3} m", r.group, r.distance),
                    word,
                    span,
                    parent,
                )?;
                let [x, y, z] = r.direction;
                Ok(Box::new(Primitive::new(
                    id,
                    Box::new(StraightLine {
                        group: r.group.clone(),
                        vars,
                        tool,
                        direction: ctask_geom::Vector3::new(x, y, z),
                        distance: r.distance,
                        in_tool: r.in_tool,
                    }),
                )))
            }
            ExprKind::Hand { hand, open } => {
                let r = self.robot(span)?;
                let h = match hand {
                    Some(n) => *self
                        .index
                        .hands
                        .get(n.as_str())
                        .ok_or_else(|| err(format!("no hand `{n}`"), span))?,
                    None => {
                        if r.hands.is_empty() {
                            return Err(err("the robot has no hand", span));
                        }
                        model::HandId(0)
                    }
                };
                let mh = &r.hands[h.idx()];
                let vars = self.layout.hands[h.idx()].0.clone();
                let width = if *open { mh.open } else { mh.closed };
                let word = if *open { "open" } else { "close" };
                let id = self.node(format!("{path}/hand {word}"), "hand", span, parent)?;
                Ok(Box::new(Primitive::new(
                    id,
                    Box::new(HandMovement {
                        group: mh.name.clone(),
                        vars,
                        target: self.layout.finger_values(h.idx(), width),
                        // Finger links of the robot's own close on an object and stop
                        // there; a hand's own finger joint has no shape to stop it.
                        stop_at_contact: !*open && !mh.fingers.is_empty(),
                    }),
                )))
            }
            ExprKind::Attach { object, hand } => {
                let (name, i) = self.movable(object, env, span)?;
                self.robot(span)?;
                let h = *self
                    .index
                    .hands
                    .get(hand.as_str())
                    .ok_or_else(|| err(format!("no hand `{hand}`"), span))?;
                let (_, tool) = self.layout.hands[h.idx()];
                let shape = &self.scene.movables[i].shape;
                let id = self.node(format!("{path}/attach {name}"), "attach", span, parent)?;
                Ok(Box::new(Primitive::new(
                    id,
                    Box::new(AttachSolver {
                        object: i,
                        tool,
                        reach: crate::scene::bounding_radius(shape) + 0.02,
                    }),
                )))
            }
            ExprKind::Detach { object, onto } => {
                let (name, i) = self.movable(object, env, span)?;
                let onto = match onto {
                    Some(t) => Some(self.entity(t, env, span)?.1),
                    None => None,
                };
                let id = self.node(format!("{path}/detach {name}"), "detach", span, parent)?;
                Ok(Box::new(Primitive::new(
                    id,
                    Box::new(DetachSolver {
                        object: i,
                        onto,
                        max_drop: 0.05,
                    }),
                )))
            }
            ExprKind::Set { fact, args, value } => {
                let n = self.names();
                let args = args
                    .iter()
                    .map(|a| n.term(a, env))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|m| err(m, span))?;
                let text = fact_text(&self.model.facts[fact.idx()].name, &args);
                let id = self.node(format!("{path}/set {text}"), "set", span, parent)?;
                Ok(Box::new(Primitive::new(
                    id,
                    Box::new(SetFact {
                        fact: text,
                        value: *value,
                    }),
                )))
            }
            ExprKind::Plan(p) => self.plan(*p, span, path, parent),
            ExprKind::Automaton(a) => self.automaton(a, env, span, path, parent),
            ExprKind::Traverse => Err(err(
                "`traverse` runs in the gate world, which `ctask run` does not plan in",
                span,
            )),
            ExprKind::Call { action, args } => self.call(*action, args, env, span, path, parent),
        }
    }

    /// A reach action to a pose region of the tool (a `pose` or a `tsr`).
    #[allow(clippy::too_many_arguments)]
    fn region_action(
        &self,
        id: ActionId,
        group: &str,
        vars: Vec<usize>,
        tool: ToolId,
        region: PoseRegion,
        hold: [bool; 6],
        planning: &Planning,
        span: Span,
    ) -> Result<BoxAction, CompileError> {
        let sampler = TsrSampler {
            tool,
            region,
            ik: ctask_robot::sampler_ik(),
            hold,
        };
        Ok(Box::new(Reach::new(
            id,
            group.to_string(),
            vars,
            Box::new(sampler),
            self.reach(planning, span)?,
        )))
    }

    fn call(
        &self,
        action: model::ActionId,
        args: &[Term],
        env: &[String],
        span: Span,
        path: &str,
        parent: Option<ActionId>,
    ) -> Result<BoxAction, CompileError> {
        let def = &self.model.actions[action.idx()];
        // Each argument's alternatives; `any` gives several.
        let n = self.names();
        let mut choices: Vec<Vec<String>> = Vec::new();
        for a in args {
            choices.push(match a {
                Term::Any(s) => n.select(s),
                Term::AnyWhere(f) => n.select(&f.selector),
                t => vec![n.term(t, env).map_err(|m| err(m, span))?],
            });
        }
        // The filters of `any … where`, by argument, each with the enclosing definition's
        // parameters followed by the entity chosen for it.
        let filters: Vec<Option<&model::Filtered>> = args
            .iter()
            .map(|a| match a {
                Term::AnyWhere(f) => Some(&**f),
                _ => None,
            })
            .collect();
        // The count is known before the combinations are built: a product of thousands of
        // entities is refused without building it.
        let count = choices
            .iter()
            .try_fold(1usize, |n, c| n.checked_mul(c.len()))
            .filter(|&n| n <= MAX_COMBINATIONS);
        if count.is_none() {
            return Err(err(
                "`any` arguments give more than 10 000 combinations",
                span,
            ));
        }
        let mut combos: Vec<Vec<String>> = vec![Vec::new()];
        for c in &choices {
            let mut next = Vec::new();
            for prefix in &combos {
                for v in c {
                    let mut p = prefix.clone();
                    p.push(v.clone());
                    next.push(p);
                }
            }
            combos = next;
        }
        if path.matches('/').count() > 64 {
            return Err(err("action calls nest more than 64 deep", span));
        }
        let one = |combo: &[String], parent: Option<ActionId>| -> Result<BoxAction, CompileError> {
            let here = format!("{path}/{}({})", def.name, combo.join(", "));
            let id = self.node(here.clone(), "call", span, parent)?;
            let body = self.expr(&def.body, combo, &here, Some(id))?;
            // A call works on the movable objects it is called on, so that a policy that
            // reads blamed failures can send the search to it (`--policy directed`).
            let tags: Vec<_> = combo
                .iter()
                .filter_map(|a| self.scene.movable(a))
                .map(ctask_robot::object_tag)
                .collect();
            let call: BoxAction = Box::new(Sequence::new(id, vec![body]));
            let call: BoxAction = if tags.is_empty() {
                call
            } else {
                Box::new(Tagged::new(id, tags, call))
            };
            let mut conds = Vec::new();
            for (f, entity) in filters.iter().zip(combo) {
                let Some(f) = f else { continue };
                if f.var.idx() != env.len() {
                    return Err(err("an `any … where` variable out of order", span));
                }
                let mut inner = env.to_vec();
                inner.push(entity.clone());
                conds.push(n.cond(&f.cond, &inner).map_err(|m| err(m, span))?);
            }
            if conds.is_empty() {
                return Ok(call);
            }
            let cond = if conds.len() == 1 {
                conds.pop().expect("one condition: checked by the length")
            } else {
                GeoCond::And(conds)
            };
            let fid = self.node(format!("{here}/where"), "filter", span, Some(id))?;
            let reg = self.registry.clone();
            Ok(Box::new(Filter::start(
                fid,
                call,
                Box::new(move |scene: &Scene, s: &_| cond.eval(scene, s, reg.as_ref())),
            )))
        };
        if combos.len() == 1
            && !args
                .iter()
                .any(|a| matches!(a, Term::Any(_) | Term::AnyWhere(_)))
        {
            return one(&combos[0], parent);
        }
        if combos.is_empty() {
            return Err(err("`any` selects no entity in this world", span));
        }
        let id = self.node(format!("{path}/any {}", def.name), "parallel", span, parent)?;
        let children = combos
            .iter()
            .map(|c| one(c, Some(id)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Box::new(Parallel::new(id, children)))
    }

    /// A branch whose every transition has a guard, started only from configurations
    /// where some guard may hold after its action: one that the action cannot change
    /// ([`invariant`]) is read where the branch starts, so a branch none of whose guards
    /// can hold is skipped instead of run to be dropped.
    fn guarded(
        &self,
        action: BoxAction,
        expr: &Expr,
        guards: Vec<GeoCond>,
        env: &[String],
        path: &str,
        parent: ActionId,
    ) -> Result<BoxAction, CompileError> {
        let writes = invariant::Writes::of(&self.model, expr, &invariant::known(env));
        let reads: Vec<invariant::Reads> = guards.iter().map(invariant::Reads::of).collect();
        // Only when every guard can be unchanged somewhere (with nothing in the hand): the
        // others never skip a branch, and the hierarchy stays as written.
        let names = |i: usize| self.scene.movables.get(i).map(|m| m.name.as_str());
        let n = self.scene.movables.len();
        if !reads
            .iter()
            .all(|r| invariant::unchanged(r, &writes, &|_| false, n, &names))
        {
            return Ok(action);
        }
        let id = self.node(format!("{path}/guards"), "filter", expr.span, Some(parent))?;
        let reg = self.registry.clone();
        Ok(Box::new(Filter::start(
            id,
            action,
            Box::new(move |scene: &Scene, st: &_| {
                let name_of = |i: usize| scene.movables.get(i).map(|m| m.name.as_str());
                guards.iter().zip(&reads).any(|(g, r)| {
                    !invariant::unchanged_from(r, &writes, st, &name_of)
                        || g.eval(scene, st, reg.as_ref())
                })
            }),
        )))
    }

    fn automaton(
        &self,
        a: &model::Automaton,
        env: &[String],
        span: Span,
        path: &str,
        parent: Option<ActionId>,
    ) -> Result<BoxAction, CompileError> {
        let here = format!("{path}/automaton");
        let id = self.node(here.clone(), "automaton", span, parent)?;
        let mut states = Vec::new();
        for s in &a.states {
            let sid = self.node(format!("{here}/{}", s.name), "state", s.span, Some(id))?;
            // A state without branches (an accepting state is usually one) does nothing
            // with the configurations it receives.
            let mut branches = Vec::new();
            for (k, branch) in s.branches.iter().enumerate() {
                let (bpath, bid) = if s.branches.len() == 1 {
                    (format!("{here}/{}", s.name), sid)
                } else {
                    let bpath = format!("{here}/{}/branch {}", s.name, k + 1);
                    let bid = self.node(bpath.clone(), "branch", branch.action.span, Some(sid))?;
                    (bpath, bid)
                };
                let action = self.expr(&branch.action, env, &bpath, Some(bid))?;
                let mut transitions = Vec::new();
                // The guards, when every transition has one: those the action cannot change
                // are decided where the branch starts.
                let mut guards: Option<Vec<GeoCond>> = Some(Vec::new());
                for t in &branch.transitions {
                    let guard = match &t.guard {
                        Some(g) => {
                            let c = self.names().cond(g, env).map_err(|m| err(m, t.span))?;
                            if let Some(v) = &mut guards {
                                v.push(c.clone());
                            }
                            let reg = self.registry.clone();
                            Some(Box::new(move |scene: &Scene, st: &_| {
                                c.eval(scene, st, reg.as_ref())
                            })
                                as ctask_core::actions::automaton::Guard<Scene>)
                        }
                        None => {
                            guards = None;
                            None
                        }
                    };
                    let target = if a.accepting.contains(&t.target) {
                        Target::Accept
                    } else {
                        Target::State(t.target.idx())
                    };
                    transitions.push(Transition { guard, target });
                }
                let mut action: BoxAction = Box::new(Sequence::new(bid, vec![action]));
                if let Some(guards) = guards.filter(|g| !g.is_empty()) {
                    action = self.guarded(action, &branch.action, guards, env, &bpath, bid)?;
                }
                branches.push(Branch {
                    action,
                    transitions,
                });
            }
            states.push(AutomatonState {
                name: s.name.clone(),
                branches,
            });
        }
        Ok(Box::new(Automaton::new(
            id,
            states,
            a.start.idx(),
            self.max_rounds(),
        )))
    }

    fn plan(
        &self,
        p: model::PlanId,
        span: Span,
        path: &str,
        parent: Option<ActionId>,
    ) -> Result<BoxAction, CompileError> {
        let inst = self
            .task
            .plans
            .iter()
            .find(|i| i.plan == p)
            .ok_or_else(|| err("this plan has no instance in the task's world", span))?
            .clone();
        let plan = &self.model.plans[p.idx()];
        let domain = &self.model.domains[plan.domain.idx()];
        let binding = domain.binding.clone().ok_or_else(|| {
            err(
                format!("the domain `{}` has no `bind` block", domain.name),
                span,
            )
        })?;
        let lifted = inst.task.clone();
        // Every atom the bound predicates can make true, with its condition.
        let by_type = lifted.objects_by_type();
        let names = self.names();
        let mut atoms: Vec<(GroundAtom, GeoCond)> = Vec::new();
        for pb in &binding.predicates {
            let pred = &lifted.predicates[pb.pred.idx()];
            let mut tuples: Vec<Vec<ObjectId>> = vec![Vec::new()];
            for types in &pred.params {
                let mut objs: Vec<ObjectId> = types
                    .iter()
                    .flat_map(|t| by_type[t.idx()].iter().copied())
                    .collect();
                objs.sort();
                objs.dedup();
                let more = tuples.len().saturating_mul(objs.len());
                if atoms.len().saturating_add(more) > MAX_PLAN_ATOMS {
                    return Err(err(
                        format!(
                            "the bound predicates of this plan have more than {MAX_PLAN_ATOMS} ground atoms to evaluate"
                        ),
                        span,
                    ));
                }
                if more > MAX_ATOMS {
                    return Err(err(
                        format!(
                            "the predicate `{}` has too many ground atoms to evaluate",
                            pred.name
                        ),
                        span,
                    ));
                }
                let mut next = Vec::new();
                for t in &tuples {
                    for o in &objs {
                        let mut v = t.clone();
                        v.push(*o);
                        next.push(v);
                    }
                }
                tuples = next;
            }
            for args in tuples {
                let ents: Option<Vec<String>> = args
                    .iter()
                    .map(|o| inst.entity(*o).map(|e| self.entity_name(e)))
                    .collect();
                let Some(ents) = ents else { continue };
                let c = names.cond(&pb.cond, &ents).map_err(|m| err(m, pb.span))?;
                atoms.push((
                    GroundAtom {
                        pred: pb.pred,
                        args,
                    },
                    c,
                ));
            }
        }
        // Each PDDL action's bound cost, by action index.
        let mut lifted_costs: Vec<Option<model::CostExpr>> = vec![None; lifted.actions.len()];
        for ab in &binding.actions {
            if let (Some(c), Some(slot)) = (&ab.cost, lifted_costs.get_mut(ab.action.idx())) {
                *slot = Some(c.clone());
            }
        }
        let reg = self.registry.clone();
        // Thousands of atoms may take seconds to evaluate: past the search's deadline the
        // evaluation stops, and the PDDL action, seeing the deadline passed, does not plan
        // from the partial state.
        let deadline = self.settings.deadline;
        let evaluate = Box::new(move |scene: &Scene, s: &_| {
            let mut v: Vec<GroundAtom> = Vec::new();
            for (k, (a, c)) in atoms.iter().enumerate() {
                if k % 64 == 63 && deadline.is_some_and(|d| std::time::Instant::now() >= d) {
                    break;
                }
                if c.eval(scene, s, reg.as_ref()) {
                    v.push(a.clone());
                }
            }
            v
        });
        let here = format!("{path}/plan {}", domain.name);
        let id = self.node(here.clone(), "plan", span, parent)?;
        let b = self.clone();
        let inst_b = inst.clone();
        let lifted_b = lifted.clone();
        let here_b = here.clone();
        let bind = Box::new(move |step: &PlanStep| -> Option<BoxAction> {
            let ab = binding.actions.iter().find(|a| a.action == step.action)?;
            let args: Option<Vec<String>> = step
                .args
                .iter()
                .map(|o| inst_b.entity(*o).map(|e| b.entity_name(e)))
                .collect();
            let args = args?;
            let label = format!(
                "{here_b}/{}({})",
                lifted_b.actions[step.action.idx()].name,
                args.join(", ")
            );
            let sid = b.node(label.clone(), "step", ab.span, Some(id)).ok()?;
            let body = b.expr(&ab.body, &args, &label, Some(sid)).ok()?;
            Some(Box::new(Sequence::new(sid, vec![body])) as BoxAction)
        });
        let nodes = self.nodes.clone();
        let here_s = here.clone();
        let seq_id = Box::new(move |steps: &[PlanStep], cost: Option<f64>| {
            let label = match cost {
                Some(c) => format!("{here_s}/plan of {} steps, cost {c:.3}", steps.len()),
                None => format!("{here_s}/plan of {} steps", steps.len()),
            };
            nodes.borrow_mut().add(label, "sequence", span, Some(id))
        });
        let mut act = PddlAction::new(id, lifted.clone(), evaluate, bind, seq_id);
        if let Some(costs) = self.step_costs(&lifted_costs, &inst, &lifted, span)? {
            act = act.with_costs(costs);
        }
        act.budget_s = self.settings.symbolic_budget_s;
        act.deadline = self.settings.deadline;
        Ok(Box::new(act))
    }

    /// The step costs a binding gives, as the PDDL action reads them off each start state:
    /// every measure of a ground operator's arguments on that state's geometry (the poses
    /// of the entities where the call starts). `None` when no action has a bound cost.
    fn step_costs(
        &self,
        costs: &[Option<model::CostExpr>],
        inst: &model::PlanInstance,
        lifted: &ctask_strips::LiftedTask,
        span: Span,
    ) -> Result<Option<ctask_core::actions::pddl::Costs<Scene>>, CompileError> {
        if costs.iter().all(Option::is_none) {
            return Ok(None);
        }
        let names = self.names();
        let mut refs: Vec<Option<EntityRef>> = Vec::with_capacity(lifted.objects.len());
        for k in 0..lifted.objects.len() {
            let e = inst.entity(ObjectId::from_idx(k));
            refs.push(match e {
                Some(e) => Some(
                    names
                        .entity(&self.entity_name(e))
                        .map_err(|m| err(m, span))?,
                ),
                None => None,
            });
        }
        let costs = costs.to_vec();
        Ok(Some(Box::new(
            move |scene: &Scene, s: &ctask_robot::GeoState, g: &ctask_strips::GroundTask| {
                // A measure of the same entities is read once per state.
                let mut seen: Vec<((Measure, EntityRef, EntityRef), f64)> = Vec::new();
                g.ops
                    .iter()
                    .map(|op| {
                        let e = costs.get(op.action.idx())?.as_ref()?;
                        Some(e.eval(&mut |m, params| {
                            let arg = |i: usize| {
                                params
                                    .get(i)
                                    .and_then(|p| op.args.get(p.idx()))
                                    .and_then(|o| refs.get(o.idx()).copied().flatten())
                            };
                            let (Some(m), Some(a), Some(b)) = (Measure::by_name(m), arg(0), arg(1))
                            else {
                                return f64::NAN;
                            };
                            if let Some((_, v)) = seen.iter().find(|(k, _)| *k == (m, a, b)) {
                                return *v;
                            }
                            let v = match m {
                                Measure::Distance => ctask_robot::distance(scene, s, a, b),
                                Measure::HeightAbove => ctask_robot::height_above(scene, s, a, b),
                            };
                            seen.push(((m, a, b), v));
                            v
                        }))
                    })
                    .collect()
            },
        )))
    }

    fn entity_name(&self, e: model::EntityId) -> String {
        self.model.worlds[self.task.world.idx()]
            .scene()
            .map(|s| s.entities[e.idx()].name.clone())
            .unwrap_or_default()
    }
}
