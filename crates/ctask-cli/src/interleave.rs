//! `ctask experiment interleave FILE`: the traversal comparison of thesis §6.2 (Fig. 6.3) on
//! any task of a `.ctask` file. Each trial plans the task once per traversal, through the
//! facade as `ctask run --execute` does, with a seed derived from the sweep seed and the
//! trial number alone: every traversal sees the same searches, which take the same
//! iterations with a robot as without, so the traversals differ only in where the robot
//! was when the plan was complete. The table is the same for any thread count; the
//! summary and the plot are `sweep.rs`'s.

use crate::experiment::fail;
use crate::sweep::{self, ExecRow, Kind};
use ctask::{DocumentOptions, Execution, Program, Registry, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct InterleaveArgs {
    #[command(flatten)]
    sweep: sweep::TaskSweepArgs,
    /// Comma-separated traversals (`conservative`, `greedy`, `expected:B` with B ≥ 1,
    /// `dynamic`), or `all` for conservative, greedy, expected:1.5 and dynamic. The table's
    /// `b` column holds B for `expected:B`, the tree's mean branching factor at the end of
    /// the run for `dynamic`, and `-` for the others.
    #[arg(long, default_value = "all")]
    traversals: String,
    /// Cost units (radians and metres of joint-space path) the robot moves per planner
    /// iteration.
    #[arg(long, default_value_t = ctask::DEFAULT_EXEC_RATE, value_name = "R")]
    exec_rate: f64,
    /// What an edge costs the robot: `length`, `length:GROUP=WEIGHT,…` or
    /// `duration:GROUP=SPEED,…` (as `ctask run --edge-cost`).
    #[arg(long, default_value = "length", value_name = "MODEL")]
    edge_cost: String,
    /// Draw the distribution of the execution cost after planning per traversal (SVG) here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// What `--traversals all` runs: every traversal, with the thesis' fixed branching factor.
const ALL: &[&str] = &["conservative", "greedy", "expected:1.5", "dynamic"];

/// The `--traversals` argument as the traversals' own names (`expected: 2` reads as
/// `expected:2`), each once.
fn traversals_arg(list: &str, rate: f64) -> Result<Vec<String>, String> {
    let given: Vec<&str> = if list == "all" {
        ALL.to_vec()
    } else {
        list.split(',').map(str::trim).collect()
    };
    let mut names: Vec<String> = Vec::new();
    for g in given {
        let name = Execution::simulated(g, rate)
            .map_err(|e| format!("--traversals: {e}"))?
            .traversal
            .name();
        if names.contains(&name) {
            return Err(format!("--traversals: `{name}` is listed twice"));
        }
        names.push(name);
    }
    Ok(names)
}

pub fn interleave(a: InterleaveArgs) -> ExitCode {
    if !(a.exec_rate.is_finite() && a.exec_rate >= 0.0) {
        return fail(format!(
            "--exec-rate is {}; it must be a non-negative number of cost units per planner iteration",
            a.exec_rate
        ));
    }
    let edge_cost = match ctask::EdgeCost::parse(&a.edge_cost) {
        Ok(m) => m,
        Err(e) => return fail(format!("--edge-cost: {e}")),
    };
    let names = match traversals_arg(&a.traversals, a.exec_rate) {
        Ok(n) => n,
        Err(e) => return fail(e),
    };
    let (k, n) = match a.sweep.check() {
        Ok(kn) => kn,
        Err(e) => return fail(e),
    };
    let (program, task) = match a.sweep.open() {
        Ok(pt) => pt,
        Err(code) => return code,
    };
    if program.is_gate_task(&task) {
        return fail(format!(
            "the task `{task}` runs in a gate world, which has no robot to execute its trajectories"
        ));
    }
    // A task that does not compile fails every trial alike: say so once, before the sweep.
    if let Err(e) = program.hierarchy(&task, Registry::with_builtins()) {
        crate::render_to_stderr(&program.sources, &[e.to_diagnostic()]);
        return ExitCode::from(1);
    }
    let rows = match a
        .sweep
        .run_trials((k, n), &names, &program, |i, seed, traversal| {
            let opts = RunOptions {
                seed,
                timeout_s: Some(a.sweep.time_limit),
                ..RunOptions::default()
            };
            trial(&program, &task, &opts, traversal, a.exec_rate, &edge_cost).map(|mut r| {
                r.index = i;
                r
            })
        }) {
        Ok(rows) => rows,
        Err(code) => return code,
    };
    let settings = a.sweep.settings(
        Kind::Interleave,
        task,
        &[("traversals", names.join(","))],
        &[
            ("exec-rate", a.exec_rate.to_string()),
            ("edge-cost", edge_cost.to_string()),
        ],
        (k, n),
    );
    if let Err(e) = sweep::write_rows(
        Kind::Interleave,
        Some(&settings),
        &rows,
        a.sweep.out.as_ref(),
    ) {
        return fail(e);
    }
    let unsolved = rows.iter().filter(|r| !r.solved).count();
    eprintln!(
        "{} trials × {} traversals at {} cost units per iteration; {unsolved} runs unsolved (iteration or time limit, or nothing left to try), left out of the cost after planning",
        rows.len() / names.len().max(1),
        names.len(),
        a.exec_rate
    );
    match sweep::report_execution(Some(&settings), &rows, a.plot.as_deref()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}

/// One run of `task` with a simulated robot under `traversal`; the row's trial number is
/// the caller's to set.
fn trial(
    program: &Program,
    task: &str,
    opts: &RunOptions,
    traversal: &str,
    rate: f64,
    edge_cost: &ctask::EdgeCost,
) -> Result<ExecRow, ctask::Diagnostic> {
    // `traversals_arg` read every name and wrote it as the traversal names itself.
    let execution = Execution {
        edge_cost: edge_cost.clone(),
        ..Execution::simulated(traversal, rate).expect("the traversal names were checked")
    };
    let plan = program
        .run_interleaved(
            task,
            Registry::with_builtins(),
            opts,
            execution,
            DocumentOptions::default(),
            &mut |_| {},
        )
        .map_err(|e| e.to_diagnostic())?;
    let report = plan.report;
    let executed = report
        .execution
        .expect("an interleaved run records its execution");
    let b = match traversal.strip_prefix("expected:") {
        Some(b) => b.parse().ok(),
        None if traversal == "dynamic" => Some(executed.mean_branching),
        None => None,
    };
    Ok(ExecRow {
        index: 0,
        traversal: traversal.to_string(),
        b,
        exec_cost: executed.cost,
        exec_after_plan: executed.cost_after_plan,
        planning_iterations: report.stats.iterations,
        solved: report.solved,
    })
}
