//! `ctask run FILE`: check a `.ctask` file, compile a task into the hierarchical action
//! graph, search configuration space through it, and write the plan document.

use ctask::{DocumentOptions, Registry, RunOptions, RunReport, SourceMap, stop_text};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The `.ctask` file.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// The task to run (default: the first task of FILE itself, not of its imports).
    #[arg(long)]
    task: Option<String>,
    /// Seed of the search's random numbers: the same seed gives the same plan.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Stop after this many iterations of Alg. 1.
    #[arg(long, default_value_t = 20_000)]
    max_iterations: u64,
    /// Stop after this many seconds.
    #[arg(long, default_value_t = 120.0)]
    timeout: f64,
    /// Edge-selection policy: `normalized` (an option's weight is 1 / (1 + the times it was
    /// chosen), whether or not the work on it succeeded), `random` (uniform),
    /// `backtracking` (extend the newest state; after a failure back off one step further
    /// each time), `mcts` (Bayes-UCT2 over Beta estimates of each state's chance to lead
    /// to the end, the best state of all), `mcts-descent` (the same estimates, searched
    /// from the root down as game-tree MCTS does) or `directed` (`normalized`, except that
    /// a failure blamed on an object, "the held plate touches glass6", sends the search to
    /// the action called on that object and then back to what failed). With `--focus 0`,
    /// `normalized` and `mcts` are the thesis' strategies exactly.
    #[arg(long, default_value = "normalized",
          value_parser = clap::builder::PossibleValuesParser::new(ctask::POLICIES))]
    policy: String,
    /// Depth focus, a decorator on top of any policy rather than a policy of its own: the
    /// probability that an action works on its deepest configuration instead of the one
    /// the policy picks. 0 leaves the policy alone, as the thesis has it.
    #[arg(long, default_value_t = ctask::DEFAULT_FOCUS)]
    focus: f64,
    /// Where to write the plan document (JSON, ctask-plan/1).
    #[arg(short = 'o', long = "output", value_name = "PLAN")]
    output: Option<PathBuf>,
    /// Also write the plan viewer (one self-contained HTML page) next to the document, with
    /// the extension `.html`, and print its path.
    #[arg(long, requires = "output")]
    view: bool,
    /// Include the trajectory graph's edges in the document.
    #[arg(long)]
    tree: bool,
    /// Leave measured times out of the document, so that runs with the same seed write
    /// byte-identical documents.
    #[arg(long)]
    no_timing: bool,
    /// No progress bar or summary.
    #[arg(long, short)]
    quiet: bool,
    /// After the summary, the attempts and successes of every action that tried something.
    #[arg(long)]
    stats: bool,
    /// After the summary, every action that tried something: its attempts, successes and
    /// why its attempts failed, in words.
    #[arg(long)]
    explain: bool,
    /// Move a simulated robot over the trajectory tree while the search runs (thesis
    /// ch. 6) and record every edge it traversed in the document.
    #[arg(long)]
    execute: bool,
    /// Where the robot heads while the plan is incomplete: `conservative` (stay at the
    /// start), `greedy` (toward the deepest state), `expected:B` (the least expected cost to
    /// the goal with branching factor B ≥ 1) or `dynamic` (B the tree's mean branching
    /// factor). Needs `--execute`.
    #[arg(long, value_name = "T")]
    traversal: Option<String>,
    /// The robot's speed with `--execute`: cost units (radians and metres of joint-space
    /// path) per planner iteration.
    #[arg(long, value_name = "R")]
    exec_rate: Option<f64>,
    /// What an edge costs the robot with `--execute`: `length` (joint-space path length, the
    /// default), `length:GROUP=WEIGHT,…` (a group's length counts WEIGHT times; groups not
    /// listed once) or `duration:GROUP=SPEED,…` (seconds: each step takes its largest joint
    /// change over the group's speed, 1 unit per second when not listed). `--exec-rate` is
    /// then in the same unit per planner iteration.
    #[arg(long, value_name = "MODEL")]
    edge_cost: Option<String>,
}

/// The traversal `--execute` uses unless told otherwise, the thesis' best.
const DEFAULT_TRAVERSAL: &str = "dynamic";

const SOLVED: u8 = 0;
const INPUT_ERROR: u8 = 1;
const EXHAUSTED: u8 = 3;

pub fn run_cmd(args: RunArgs) -> ExitCode {
    let path = args.file.display().to_string();
    let program = match crate::open_program(&args.file, INPUT_ERROR) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let task = match crate::resolve_task(&program, &path, args.task.as_deref()) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(INPUT_ERROR);
        }
    };
    if !(args.timeout.is_finite() && args.timeout >= 0.0) {
        eprintln!("error: --timeout must be a non-negative number of seconds");
        return ExitCode::from(INPUT_ERROR);
    }
    let execution = match execution(&args) {
        Ok(e) => e,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(INPUT_ERROR);
        }
    };
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        // A second Ctrl-C while the document is written ends the process the usual way.
        let _ = ctrlc::set_handler(move || {
            if c.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
    }
    let opts = RunOptions {
        seed: args.seed,
        max_iterations: Some(args.max_iterations),
        timeout_s: Some(args.timeout),
        policy: args.policy.clone(),
        focus: args.focus,
        cancel: Some(cancel.clone()),
        ..RunOptions::default()
    };
    if program.is_gate_task(&task) {
        if args.view {
            eprintln!(
                "error: `--view` draws a robot's plan; the task `{task}` runs in a gate world"
            );
            return ExitCode::from(INPUT_ERROR);
        }
        if execution.is_some() {
            eprintln!(
                "error: `--execute` moves a robot over its trajectories; the task `{task}` runs in a gate world"
            );
            return ExitCode::from(INPUT_ERROR);
        }
        return run_gates(&program, &task, &opts, &args);
    }
    let show = !args.quiet && std::io::stderr().is_terminal();
    let bar = if show {
        let b = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        b.set_style(
            ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        b.enable_steady_tick(Duration::from_millis(120));
        Some(b)
    } else {
        None
    };
    let mut observe = |p: ctask::Progress| {
        if let Some(b) = bar.as_ref().filter(|_| p.iterations % 8 == 1) {
            b.set_message(format!(
                "iterations {}  states {}  best depth {}",
                p.iterations, p.states, p.best_depth
            ));
        }
    };
    let documented = DocumentOptions {
        tree: args.tree,
        timing: !args.no_timing,
    };
    let registry = Registry::with_builtins();
    let plan = match execution {
        Some(e) => program.run_interleaved(&task, registry, &opts, e, documented, &mut observe),
        None => program.run_documented(&task, registry, &opts, documented, &mut observe),
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let (report, doc) = match plan {
        Ok(p) => (p.report, p.document),
        Err(e) => {
            crate::render_to_stderr(&program.sources, &[e.to_diagnostic()]);
            return ExitCode::from(INPUT_ERROR);
        }
    };
    if let Err(code) = write_document(args.output.as_deref(), &doc.to_json_pretty()) {
        return code;
    }
    if let Some(out) = args.output.as_deref().filter(|_| args.view)
        && let Err(code) = write_view(out, &doc)
    {
        return code;
    }
    if !args.quiet {
        summary(&task, &report, &program.sources);
        if args.stats || args.explain {
            action_table(&report, args.explain);
        }
    }
    ExitCode::from(if report.solved { SOLVED } else { EXHAUSTED })
}

/// The robot `--execute` asks for, or what is wrong with the flags.
fn execution(args: &RunArgs) -> Result<Option<ctask::Execution>, String> {
    if !args.execute {
        if args.traversal.is_some() || args.exec_rate.is_some() || args.edge_cost.is_some() {
            return Err("`--traversal`, `--exec-rate` and `--edge-cost` need `--execute`".into());
        }
        return Ok(None);
    }
    let rate = args.exec_rate.unwrap_or(ctask::DEFAULT_EXEC_RATE);
    if !(rate.is_finite() && rate >= 0.0) {
        return Err(format!(
            "--exec-rate is {rate}; it must be a non-negative number of cost units per planner iteration"
        ));
    }
    let traversal = args.traversal.as_deref().unwrap_or(DEFAULT_TRAVERSAL);
    let mut execution =
        ctask::Execution::simulated(traversal, rate).map_err(|e| format!("--traversal: {e}"))?;
    if let Some(m) = &args.edge_cost {
        execution.edge_cost = ctask::EdgeCost::parse(m).map_err(|e| format!("--edge-cost: {e}"))?;
    }
    Ok(Some(execution))
}

/// A task in a gate world: planned by ctask-gates, written as a `ctask-gates/1` document.
fn run_gates(program: &ctask::Program, task: &str, opts: &RunOptions, args: &RunArgs) -> ExitCode {
    let t0 = std::time::Instant::now();
    let doc = match program.run_gates(task, opts) {
        Ok(d) => d,
        Err(d) => {
            crate::render_to_stderr(&program.sources, &[d]);
            return ExitCode::from(INPUT_ERROR);
        }
    };
    if let Err(code) = write_document(args.output.as_deref(), &doc.to_json_pretty()) {
        return code;
    }
    if !args.quiet {
        let mut e = std::io::stderr().lock();
        let walls = doc.walls.len();
        if doc.solved {
            let _ = writeln!(
                e,
                "task `{task}`: solved in {:.3} s: {walls} walls crossed",
                t0.elapsed().as_secs_f64()
            );
        } else {
            let _ = writeln!(
                e,
                "task `{task}`: not solved: the iteration budget ran out after {:.3} s",
                t0.elapsed().as_secs_f64()
            );
        }
        let _ = writeln!(
            e,
            "  iterations {}  policy {}  focus {}",
            doc.iterations, doc.policy, doc.focus
        );
    }
    ExitCode::from(if doc.solved { SOLVED } else { EXHAUSTED })
}

fn summary(task: &str, r: &RunReport, sources: &SourceMap) {
    // A reader that has gone away (a closed pipe) is no reason to fail the run.
    let mut e = std::io::stderr().lock();
    let c = |k: &str| r.stats.counters.get(k).copied().unwrap_or(0);
    let t = |k: &str| r.stats.time.get(k).map_or(0.0, |d| d.as_secs_f64());
    let total = r.elapsed.as_secs_f64();
    let (motion, symbolic) = (t("motion"), t("symbolic"));
    if r.solved {
        let _ = writeln!(
            e,
            "task `{task}`: solved in {total:.3} s: {} segments, {} states",
            r.segments.len(),
            r.states
        );
    } else {
        let why = r.stopped.map_or("the search stopped", stop_text);
        let _ = writeln!(e, "task `{task}`: not solved: {why} after {total:.3} s");
    }
    let _ = writeln!(
        e,
        "  iterations {}  states {}  motion-planner calls {}  collision checks {}  symbolic plans {}",
        r.stats.iterations,
        r.states,
        c("motion_calls"),
        c("collision_checks"),
        c("symbolic_plans")
    );
    let (collision, sampling) = (t("collision"), t("sampling"));
    let framework = (total - motion - symbolic - sampling).max(0.0);
    let _ = writeln!(
        e,
        "  time: collision checking {collision:.3} s, rest of motion planning {:.3} s, goal sampling (IK) {sampling:.3} s, symbolic planning {symbolic:.3} s, framework {framework:.3} s",
        (motion - collision).max(0.0)
    );
    let (draws_failed, draws_hit) = (c("goal_draws_failed"), c("goal_draws_in_collision"));
    if draws_failed + draws_hit > 0 {
        let _ = writeln!(
            e,
            "  goal draws: {draws_failed} found no configuration (IK), {draws_hit} were in collision"
        );
    }
    if c("motion_failures") > 0 {
        let _ = writeln!(
            e,
            "  {} motion-planner calls found no path ({:.3} s of the motion planning time)",
            c("motion_failures"),
            t("motion_failed")
        );
    }
    if c("constrained_motion_calls") > 0 {
        let _ = writeln!(
            e,
            "  {} motion-planner calls held a TSR's fixed coordinates along the path",
            c("constrained_motion_calls")
        );
    }
    if c("motion_start_in_collision") > 0 {
        let _ = writeln!(
            e,
            "  {} motion-planner calls started in collision",
            c("motion_start_in_collision")
        );
    }
    if let Some(x) = &r.execution {
        let back = x.motions.iter().filter(|(m, _, _)| !m.forward).count();
        let after = x
            .cost_after_plan
            .map_or_else(String::new, |c| format!(", {c:.3} after planning"));
        let _ = writeln!(
            e,
            "  executed ({}, rate {}): {} edges ({back} back), cost {:.3}{after}",
            x.traversal,
            x.rate,
            x.motions.len(),
            x.cost
        );
    }
    if let Some(f) = &r.failing {
        let at = sources
            .files()
            .find(|(id, _)| *id == f.span.file)
            .map(|(_, file)| {
                let p = file.position(f.span.start as usize);
                format!(" ({}:{}:{})", file.path, p.line + 1, p.character + 1)
            })
            .unwrap_or_default();
        let what = if f.stats.successes == 0 {
            "never succeeded"
        } else {
            "kept failing"
        };
        let _ = writeln!(
            e,
            "  {what}: {}{at}: {} of {} attempts failed",
            f.action,
            f.stats.attempts - f.stats.successes,
            f.stats.attempts
        );
        if let Some(last) = &f.last {
            let _ = writeln!(e, "  its last failure: {last}");
        }
        if f.reasons.len() > 1
            || f.reasons
                .first()
                .is_some_and(|(r, _)| Some(r) != f.last.as_ref())
        {
            for (reason, n) in &f.reasons {
                let _ = writeln!(e, "    {n:>6} × {reason}");
            }
        }
    }
    if r.goal.is_some() && !r.goal_satisfied {
        let _ = writeln!(
            e,
            "  the task's goal does not hold at the end of the partial plan"
        );
    }
}

/// Per-action attempts, most attempted first; with `reasons`, why each one's attempts
/// failed below it.
fn action_table(r: &RunReport, reasons: bool) {
    let mut e = std::io::stderr().lock();
    let mut rows: Vec<_> = r
        .stats
        .per_action
        .iter()
        .map(|(id, s)| {
            (
                s.attempts,
                s.successes,
                r.nodes.name(*id),
                r.stats.reasons.get(id),
            )
        })
        .collect();
    rows.sort_by(|a, b| b.0.cmp(&a.0).then(a.2.cmp(b.2)));
    let _ = writeln!(e, "  {:>9} {:>9}  action", "attempts", "successes");
    for (a, s, name, why) in rows {
        let _ = writeln!(e, "  {a:>9} {s:>9}  {name}");
        let Some(why) = why.filter(|_| reasons) else {
            continue;
        };
        for (reason, n) in why.by_count() {
            let _ = writeln!(e, "  {:>9} {n:>9} × {reason}", "");
        }
        if why.other > 0 {
            let _ = writeln!(e, "  {:>9} {:>9} × other reasons", "", why.other);
        }
    }
}

/// Writes a document to `out`, when one was asked for; the exit code when it cannot.
fn write_document(out: Option<&std::path::Path>, json: &str) -> Result<(), ExitCode> {
    if let Some(out) = out
        && let Err(e) = std::fs::write(out, format!("{json}\n"))
    {
        eprintln!("error: cannot write `{}`: {e}", out.display());
        return Err(ExitCode::from(INPUT_ERROR));
    }
    Ok(())
}

/// Writes the plan viewer beside the document at `plan` (`plan.json` → `plan.html`, or
/// `plan.view.html` when the document itself ends in `.html`) and prints where, as a URL a
/// terminal can open.
fn write_view(plan: &std::path::Path, doc: &ctask::Document) -> Result<(), ExitCode> {
    let mut page = plan.with_extension("html");
    if page == plan {
        page = plan.with_extension("view.html");
    }
    if let Err(e) = ctask_render::html::write(doc, &page) {
        eprintln!("error: the plan viewer: {e}");
        return Err(ExitCode::from(INPUT_ERROR));
    }
    let shown = std::fs::canonicalize(&page).unwrap_or(page);
    let _ = writeln!(
        std::io::stdout().lock(),
        "view the plan: file://{}",
        shown.display()
    );
    Ok(())
}
