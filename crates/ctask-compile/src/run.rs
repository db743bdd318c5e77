//! Runs a compiled task: Alg. 1 from the world's start state through the task's hierarchy,
//! with the search's budgets, then the path to the goal (or the deepest partial path) as a
//! list of named segments.

use crate::build::{BuildSettings, Builder, CompileError};
use crate::index::NameIndex;
use crate::nodes::Nodes;
use crate::registry::Registry;
use crate::scene::{TaskWorld, task_world};
use ctask_check::model::{Model, Task};
use ctask_core::policy;
use ctask_core::{
    ActionStats, Cx, Edge, SearchBudget, SearchOutcome, Stats, StopReason, TrajectoryGraph,
    deepest_state, find_path_observed,
};
use ctask_index::rng::SeededRng;
use ctask_robot::{ExternPredicates, GeoCond, GeoState, Scene, Segment};
use ctask_syntax::Span;
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

/// The depth focus `ctask run` uses unless told otherwise.
pub const DEFAULT_FOCUS: f64 = 0.5;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub seed: u64,
    pub max_iterations: Option<u64>,
    pub timeout_s: Option<f64>,
    /// An edge-selection policy by name, one of `ctask_core::policy::NAMES`.
    pub policy: String,
    /// Depth focus on top of the policy (`ctask_core::policy::Focused`); 0 leaves the
    /// policy alone.
    pub focus: f64,
    pub cancel: Option<Arc<AtomicBool>>,
    pub build: BuildSettings,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            seed: 1,
            max_iterations: Some(20_000),
            timeout_s: Some(60.0),
            policy: "normalized".into(),
            focus: DEFAULT_FOCUS,
            cancel: None,
            build: BuildSettings::default(),
        }
    }
}

/// A progress report, after each iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    pub iterations: u64,
    pub states: usize,
    /// The most trajectories from the start to any reached state.
    pub best_depth: u32,
    pub elapsed: Duration,
}

/// The action that failed most often, for an unsolved run.
#[derive(Clone, Debug, PartialEq)]
pub struct Failing {
    pub action: String,
    pub span: Span,
    pub stats: ActionStats,
}

/// What a run produced.
#[derive(Debug)]
pub struct RunReport {
    pub world: TaskWorld,
    pub solved: bool,
    /// Why an unsolved search stopped.
    pub stopped: Option<StopReason>,
    /// The path from the start to the goal (or to the deepest state reached), each segment
    /// named by the action that made it.
    pub segments: Vec<(String, Segment)>,
    pub final_state: GeoState,
    pub goal: Option<GeoCond>,
    pub goal_satisfied: bool,
    pub stats: Stats,
    pub states: usize,
    pub elapsed: Duration,
    pub failing: Option<Failing>,
    pub nodes: Nodes,
    /// Every edge of the trajectory graph as (from, to, action, solved), for `--tree`.
    pub tree: Vec<(usize, usize, String, bool)>,
}

/// The task of `model` named `task` and its world, or why there is none.
fn task_and_world<'m>(model: &'m Model, task: &str) -> Result<(&'m Task, TaskWorld), CompileError> {
    let task_def = model.task(task).ok_or_else(|| CompileError {
        message: format!("no task `{task}`"),
        span: Span::default(),
    })?;
    let world = task_world(model, task_def).map_err(|m| CompileError {
        message: m,
        span: task_def.span,
    })?;
    Ok((task_def, world))
}

/// Compiles `task` of `model` without running it: the hierarchy as instantiated before the
/// search (a PDDL action's sequences appear only once a start state is planned).
pub fn hierarchy(model: &Model, task: &str, registry: Registry) -> Result<Nodes, CompileError> {
    let (task_def, world) = task_and_world(model, task)?;
    let nodes = Rc::new(RefCell::new(Nodes::default()));
    let builder = Builder {
        index: Rc::new(NameIndex::new(model, task_def, &world.scene)),
        model: Rc::new(model.clone()),
        task: Rc::new(task_def.clone()),
        scene: Rc::new(world.scene.clone()),
        layout: Rc::new(world.layout.clone()),
        registry: Rc::new(registry),
        nodes: nodes.clone(),
        settings: BuildSettings::default(),
    };
    let root = builder.root()?;
    drop(root);
    let n = nodes.borrow().clone();
    Ok(n)
}

/// Compiles `task` of `model` and runs it. `observe` sees every iteration.
pub fn run(
    model: &Model,
    task: &str,
    registry: Registry,
    opts: &RunOptions,
    observe: &mut dyn FnMut(Progress),
) -> Result<RunReport, CompileError> {
    let t0 = Instant::now();
    let (task_def, world) = task_and_world(model, task)?;
    if let Some(why) = start_collision(&world) {
        return Err(CompileError {
            message: format!("the start configuration is in collision: {why}"),
            span: task_def.span,
        });
    }
    let deadline = opts
        .timeout_s
        .filter(|s| s.is_finite() && *s >= 0.0)
        .map(|s| t0 + Duration::from_secs_f64(s.min(1e9)));
    let policy_box = policy::by_name(&opts.policy).ok_or_else(|| CompileError {
        message: format!("no policy `{}` ({})", opts.policy, policy::NAMES.join(", ")),
        span: Span::default(),
    })?;
    let registry = Rc::new(registry);
    let nodes = Rc::new(RefCell::new(Nodes::default()));
    let builder = Builder {
        index: Rc::new(NameIndex::new(model, task_def, &world.scene)),
        model: Rc::new(model.clone()),
        task: Rc::new(task_def.clone()),
        scene: Rc::new(world.scene.clone()),
        layout: Rc::new(world.layout.clone()),
        registry: registry.clone(),
        nodes: nodes.clone(),
        settings: BuildSettings {
            deadline,
            ..opts.build
        },
    };
    let (mut root, goal) = builder.root()?;
    let scene: &Scene = &world.scene;
    let mut graph: TrajectoryGraph<GeoState, Segment> = TrajectoryGraph::new();
    let start = graph.add_start(world.start.clone());
    let mut rng = SeededRng::new(opts.seed);
    let mut policy: Box<dyn policy::Policy> =
        Box::new(policy::Focused::new(policy_box, opts.focus));
    let mut stats = Stats::default();
    let budget = SearchBudget {
        max_iterations: opts.max_iterations,
        deadline,
        cancel: opts.cancel.clone(),
    };
    let outcome = {
        let mut cx = Cx {
            domain: scene,
            graph: &mut graph,
            rng: &mut rng,
            policy: policy.as_mut(),
            stats: &mut stats,
        };
        let mut best = 0u32;
        let mut on_iter = |cx: &Cx<'_, Scene>| {
            // A full scan is cheap next to a planner call, but not free: every 32 steps.
            if cx.stats.iterations % 32 == 1 {
                best = cx
                    .graph
                    .states()
                    .filter(|(_, n)| n.reached)
                    .map(|(_, n)| n.depth)
                    .max()
                    .unwrap_or(0);
            }
            observe(Progress {
                iterations: cx.stats.iterations,
                states: cx.graph.num_states(),
                best_depth: best,
                elapsed: t0.elapsed(),
            });
        };
        find_path_observed(root.as_mut(), start, &mut cx, &budget, &mut on_iter)
    };
    let (solved, stopped, end) = match outcome {
        SearchOutcome::Solved(g) => (true, None, g),
        SearchOutcome::Stopped(r) => (false, Some(r), deepest_state(&graph).unwrap_or(start)),
    };
    let nodes = nodes.borrow().clone();
    let mut segments = Vec::new();
    for e in graph.path_to(end) {
        if let Edge::Trajectory { action, traj } = graph.edge(e) {
            segments.push((nodes.name(*action).to_string(), traj.clone()));
        }
    }
    let final_state = graph.state(end).clone();
    let goal_satisfied = match &goal {
        Some(g) => g.eval(
            scene,
            &final_state,
            registry.as_ref() as &dyn ExternPredicates,
        ),
        None => solved,
    };
    let failing = (!solved)
        .then(|| stats.most_failing())
        .flatten()
        .map(|(id, s)| Failing {
            action: nodes.name(id).to_string(),
            span: nodes.get(id).map(|n| n.span).unwrap_or_default(),
            stats: s,
        });
    let tree = graph
        .edges()
        .map(|(_, a, b, e)| match e {
            Edge::Trajectory { action, .. } => {
                (a.index(), b.index(), nodes.name(*action).to_string(), true)
            }
            Edge::Potential { action } => {
                (a.index(), b.index(), nodes.name(*action).to_string(), false)
            }
        })
        .collect();
    let states = graph.num_states();
    drop(root);
    Ok(RunReport {
        world,
        solved,
        stopped,
        segments,
        final_state,
        goal,
        goal_satisfied,
        stats,
        states,
        elapsed: t0.elapsed(),
        failing,
        nodes,
        tree,
    })
}

/// What the robot touches in the start state, if anything.
pub fn start_collision(world: &TaskWorld) -> Option<String> {
    let scene = &world.scene;
    let model = match scene.collision_model(&world.start) {
        Ok(m) => m,
        Err(e) => return Some(e),
    };
    let mut links = vec![ctask_geom::Pose::identity(); scene.robot.links().len()];
    ctask_geom::forward_kinematics(&scene.robot, &world.start.q, &mut links);
    let mut ws = model.workspace();
    let c = model.first_contact(&links, &mut ws)?;
    let part = |p: ctask_geom::ContactPart| match p {
        ctask_geom::ContactPart::Link { link, .. } => {
            format!("link `{}`", scene.robot.link(link).name)
        }
        ctask_geom::ContactPart::Attached(i) => format!("the held object {i}"),
        ctask_geom::ContactPart::World(o) => {
            // The collision world lists the fixed geometry, then the objects not held.
            let fixed = scene.fixed.objects().len();
            let name = if o.idx() < fixed {
                scene.fixed.objects()[o.idx()].name.clone()
            } else {
                scene
                    .movables
                    .iter()
                    .zip(&world.start.held)
                    .filter(|(_, h)| h.is_none())
                    .nth(o.idx() - fixed)
                    .map_or_else(|| "?".to_string(), |(m, _)| m.name.clone())
            };
            format!("`{name}`")
        }
    };
    Some(format!("{} touches {}", part(c.a), part(c.b)))
}
