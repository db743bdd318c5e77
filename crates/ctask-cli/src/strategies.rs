//! `ctask experiment strategies FILE`: the strategy comparison of thesis §5.4 on any task of
//! a `.ctask` file. Each trial runs the task once per strategy, through the facade as
//! `ctask run` does, with the largest budget as its iteration limit and a seed derived from
//! the sweep seed and the trial number alone, so that every strategy sees the same seeds
//! and the table is the same for any thread count. The success rate at a budget b is the
//! share of trials solved within b iterations; the summary and the plot are `sweep.rs`'s.

use crate::experiment::fail;
use crate::sweep::{self, Kind, Row};
use ctask::{Program, Registry, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct StrategiesArgs {
    #[command(flatten)]
    sweep: sweep::TaskSweepArgs,
    /// Comma-separated policies, or `all` for every policy there is.
    #[arg(long, default_value = "all")]
    strategies: String,
    /// Comma-separated iteration budgets at which the success rate is reported; the largest
    /// is every trial's iteration limit.
    #[arg(long, value_name = "LIST")]
    budgets: String,
    /// Depth focus on top of each policy; 0 runs the policies alone, as the thesis does.
    #[arg(long, default_value_t = 0.0)]
    focus: f64,
    /// Draw the success rate against the budget and the iterations per strategy (SVG) here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// The budgets, smallest first, each a positive number of iterations.
fn budgets_arg(list: &str) -> Result<Vec<u64>, String> {
    let mut budgets = list
        .split(',')
        .map(|b| match b.trim().parse::<u64>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(format!(
                "--budgets takes positive iteration counts separated by commas, not `{}`",
                b.trim()
            )),
        })
        .collect::<Result<Vec<u64>, String>>()?;
    budgets.sort_unstable();
    budgets.dedup();
    Ok(budgets)
}

pub fn strategies(a: StrategiesArgs) -> ExitCode {
    let names = match sweep::strategies_arg(&a.strategies) {
        Ok(n) => n,
        Err(e) => return fail(e),
    };
    let budgets = match budgets_arg(&a.budgets) {
        Ok(b) => b,
        Err(e) => return fail(e),
    };
    let (k, n) = match a.sweep.check() {
        Ok(kn) => kn,
        Err(e) => return fail(e),
    };
    if !(0.0..=1.0).contains(&a.focus) {
        return fail("--focus must be between 0 and 1");
    }
    let (program, task) = match a.sweep.open() {
        Ok(pt) => pt,
        Err(code) => return code,
    };
    let budget = budgets.last().copied().unwrap_or(1);
    let options = |strategy: &str, seed: u64| RunOptions {
        seed,
        max_iterations: Some(budget),
        timeout_s: Some(a.sweep.time_limit),
        policy: strategy.into(),
        focus: a.focus,
        ..RunOptions::default()
    };
    // A task that does not compile fails every trial alike: say so once, before the sweep.
    if let Err(d) = runnable(&program, &task, &options(&names[0], a.sweep.seed)) {
        crate::render_to_stderr(&program.sources, &[d]);
        return ExitCode::from(1);
    }
    let rows = match a
        .sweep
        .run_trials((k, n), &names, &program, |i, seed, strategy| {
            let t0 = Instant::now();
            let (solved, iterations) = trial(&program, &task, &options(strategy, seed))?;
            Ok(Row {
                index: i,
                strategy: strategy.clone(),
                solved,
                iterations,
                wall_s: t0.elapsed().as_secs_f64(),
            })
        }) {
        Ok(rows) => rows,
        Err(code) => return code,
    };
    let list = |v: &[u64]| {
        v.iter()
            .map(u64::to_string)
            .collect::<Vec<String>>()
            .join(",")
    };
    let settings = a.sweep.settings(
        Kind::Strategies,
        task,
        &[("strategies", names.join(",")), ("budgets", list(&budgets))],
        &[("focus", a.focus.to_string())],
        (k, n),
    );
    if let Err(e) = sweep::write_rows(
        Kind::Strategies,
        Some(&settings),
        &rows,
        a.sweep.out.as_ref(),
    ) {
        return fail(e);
    }
    let timed_out = rows
        .iter()
        .filter(|r| !r.solved && r.iterations < budget)
        .count();
    eprintln!(
        "{} trials × {} strategies, iteration limit {budget}; {timed_out} runs stopped unsolved before it (time limit or nothing left to try)",
        rows.len() / names.len().max(1),
        names.len()
    );
    match sweep::report(Kind::Strategies, Some(&settings), &rows, a.plot.as_deref()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}

/// Whether `task` can run at all: it compiles, or its gate world is one ctask plans in.
fn runnable(program: &Program, task: &str, opts: &RunOptions) -> Result<(), ctask::Diagnostic> {
    if program.is_gate_task(task) {
        let none = RunOptions {
            max_iterations: Some(0),
            ..opts.clone()
        };
        return program.run_gates(task, &none).map(|_| ());
    }
    program
        .hierarchy(task, Registry::with_builtins())
        .map(|_| ())
        .map_err(|e| e.to_diagnostic())
}

/// One run of `task`: whether it was solved, and in how many iterations.
fn trial(
    program: &Program,
    task: &str,
    opts: &RunOptions,
) -> Result<(bool, u64), ctask::Diagnostic> {
    if program.is_gate_task(task) {
        let doc = program.run_gates(task, opts)?;
        return Ok((doc.solved, doc.iterations));
    }
    let plan = program
        .run(task, Registry::with_builtins(), opts)
        .map_err(|e| e.to_diagnostic())?;
    Ok((plan.report.solved, plan.report.stats.iterations))
}
