//! Runs a compiled task: Alg. 1 from the world's start state through the task's hierarchy,
//! with the search's budgets, then the path to the goal (or the deepest partial path) as a
//! list of named segments.

use crate::build::{BuildSettings, Builder, CompileError};
use crate::index::NameIndex;
use crate::nodes::Nodes;
use crate::registry::Registry;
use crate::scene::{TaskWorld, task_world};
use ctask_check::model::{Model, Task};
use ctask_core::execute::{
    Executor, Interleaving, Motion, Place, Simulated, Traversal, find_path_interleaved,
};
use ctask_core::policy;
use ctask_core::{
    ActionStats, Cx, Edge, SearchBudget, SearchOutcome, Stats, StopReason, TrajectoryGraph,
    deepest_state, find_path_observed,
};
use ctask_index::rng::SeededRng;
use ctask_robot::{EdgeCost, ExternPredicates, GeoCond, GeoState, Scene, Segment};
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

/// The execution rate `ctask run --execute` uses unless told otherwise: cost units (radians
/// and metres of joint-space path) the robot moves per planner iteration. The shipped tasks
/// plan in some tens to a few hundred iterations and their plans are some ten to sixty
/// units long, so at 0.25 a robot executes a plan in about as many iterations as the search
/// takes to find it, the regime where what the robot does meanwhile matters.
pub const DEFAULT_EXEC_RATE: f64 = 0.25;

/// A robot moved over the trajectory tree while the search runs (thesis ch. 6).
pub struct Execution {
    pub traversal: Box<dyn Traversal>,
    /// Cost units per planner iteration.
    pub rate: f64,
    pub executor: Box<dyn Executor<Scene>>,
    /// What an edge costs the robot; its group names are checked against the task's robot
    /// when the run starts.
    pub edge_cost: EdgeCost,
}

impl std::fmt::Debug for Execution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Execution")
            .field("traversal", &self.traversal.name())
            .field("rate", &self.rate)
            .field("edge_cost", &self.edge_cost.to_string())
            .finish()
    }
}

impl Execution {
    /// A simulated robot under the traversal named `traversal` (see
    /// `ctask_core::execute::by_name`, whose error this returns).
    pub fn simulated(traversal: &str, rate: f64) -> Result<Execution, String> {
        Ok(Execution {
            traversal: ctask_core::execute::by_name(traversal)?,
            rate,
            executor: Box::new(Simulated),
            edge_cost: EdgeCost::default(),
        })
    }
}

/// What the robot did during a run: every edge it traversed to its end, in order, with the
/// trajectory as planned (a reversal runs it backwards), and what it cost.
#[derive(Debug)]
pub struct Executed {
    pub traversal: String,
    pub rate: f64,
    /// The edge cost model the costs are measured in.
    pub edge_cost: EdgeCost,
    /// Each traversal with the name of the action that made the edge.
    pub motions: Vec<(Motion, String, Segment)>,
    /// The cost of all the motions.
    pub cost: f64,
    /// What following the plan cost once it was complete; `None` for an unsolved run.
    pub cost_after_plan: Option<f64>,
    /// The mean branching factor of the tree the robot saw last, the B `dynamic` would
    /// choose by next.
    pub mean_branching: f64,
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
    /// Why its attempts failed, most frequent first, with how often.
    pub reasons: Vec<(String, u64)>,
    /// The reason of its last failure, when it gave one.
    pub last: Option<String>,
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
    /// The executed motion, for a run with a robot moving alongside.
    pub execution: Option<Executed>,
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
    let builder = builder(
        model,
        task_def,
        &world,
        Rc::new(registry),
        BuildSettings::default(),
    );
    builder.root()?;
    let n = builder.nodes.borrow().clone();
    Ok(n)
}

/// The builder of `task_def` of `model` in `world`, with no nodes built yet.
fn builder(
    model: &Model,
    task_def: &Task,
    world: &TaskWorld,
    registry: Rc<Registry>,
    settings: BuildSettings,
) -> Builder {
    Builder {
        index: Rc::new(NameIndex::new(model, task_def, &world.scene)),
        model: Rc::new(model.clone()),
        task: Rc::new(task_def.clone()),
        scene: Rc::new(world.scene.clone()),
        layout: Rc::new(world.layout.clone()),
        registry,
        nodes: Rc::new(RefCell::new(Nodes::default())),
        settings,
    }
}

/// Compiles `task` of `model` and runs it. `observe` sees every iteration.
pub fn run(
    model: &Model,
    task: &str,
    registry: Registry,
    opts: &RunOptions,
    observe: &mut dyn FnMut(Progress),
) -> Result<RunReport, CompileError> {
    run_with(model, task, registry, opts, None, observe)
}

/// [`run`] with a robot moving over the trajectory tree while the search runs; the report's
/// `execution` says what it did. The robot draws no random numbers, so the search takes the
/// same iterations as without it.
pub fn run_interleaved(
    model: &Model,
    task: &str,
    registry: Registry,
    opts: &RunOptions,
    execution: Execution,
    observe: &mut dyn FnMut(Progress),
) -> Result<RunReport, CompileError> {
    run_with(model, task, registry, opts, Some(execution), observe)
}

fn run_with(
    model: &Model,
    task: &str,
    registry: Registry,
    opts: &RunOptions,
    execution: Option<Execution>,
    observe: &mut dyn FnMut(Progress),
) -> Result<RunReport, CompileError> {
    let t0 = Instant::now();
    let (task_def, mut world) = task_and_world(model, task)?;
    if let Some(e) = &execution {
        e.edge_cost
            .check_groups(&world.scene.robot)
            .map_err(|message| CompileError {
                message,
                span: task_def.span,
            })?;
        world.scene.edge_cost = e.edge_cost.clone();
    }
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
    let settings = BuildSettings {
        deadline,
        ..opts.build
    };
    let builder = builder(model, task_def, &world, registry.clone(), settings);
    let nodes = builder.nodes.clone();
    let (mut root, goal) = builder.root()?;
    let scene: &Scene = &world.scene;
    let mut graph: TrajectoryGraph<GeoState, Segment> = TrajectoryGraph::new();
    let start = graph.add_start(world.start.clone());
    let mut robot = execution.map(|e| Interleaving::new(start, e.traversal, e.rate, e.executor));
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
        match robot.as_mut() {
            Some(r) => {
                find_path_interleaved(root.as_mut(), start, &mut cx, &budget, r, &mut on_iter)
            }
            None => find_path_observed(root.as_mut(), start, &mut cx, &budget, &mut on_iter),
        }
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
        .then(|| stats.blocking())
        .flatten()
        .map(|(id, s)| {
            let why = stats.reasons.get(&id);
            Failing {
                action: nodes.name(id).to_string(),
                span: nodes.get(id).map(|n| n.span).unwrap_or_default(),
                stats: s,
                reasons: why
                    .map(|r| {
                        r.by_count()
                            .into_iter()
                            .map(|(t, n)| (t.to_string(), n))
                            .collect()
                    })
                    .unwrap_or_default(),
                last: why.and_then(|r| r.last.map(|i| r.counts[i].0.clone())),
            }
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
    let execution = robot.map(|r| executed(scene, &r, &graph, &nodes));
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
        execution,
    })
}

/// The robot's record in the report's terms. An edge the robot is still on when an
/// unsolved search stops is left out: the record holds whole edges only.
fn executed(
    scene: &Scene,
    robot: &Interleaving<Scene>,
    graph: &TrajectoryGraph<GeoState, Segment>,
    nodes: &Nodes,
) -> Executed {
    let mut done = robot.motion();
    if let Place::On { .. } = robot.place() {
        done = &done[..done.len().saturating_sub(1)];
    }
    let motions: Vec<(Motion, String, Segment)> = done
        .iter()
        .filter_map(|m| match graph.edge(m.edge) {
            Edge::Trajectory { action, traj } => {
                Some((m.clone(), nodes.name(*action).to_string(), traj.clone()))
            }
            Edge::Potential { .. } => None,
        })
        .collect();
    Executed {
        traversal: robot.traversal().name(),
        rate: robot.rate(),
        edge_cost: scene.edge_cost.clone(),
        cost: motions.iter().map(|(m, _, _)| m.cost).sum(),
        motions,
        cost_after_plan: robot.cost_after_plan(),
        mean_branching: robot.tree().mean_branching(),
    }
}

/// What the robot touches in the start state, if anything.
pub fn start_collision(world: &TaskWorld) -> Option<String> {
    world.scene.collision_text(&world.start)
}
