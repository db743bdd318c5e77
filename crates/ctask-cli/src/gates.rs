//! `ctask experiment gates`: the strategy comparison of thesis §5.3 in the gate world. Every
//! strategy runs on the same feasible worlds (world i drawn from the sweep seed and i), one
//! TSV row per trial; the summary (`sweep.rs`) gives per strategy the mean, σ, median and
//! p90 of the iterations (an unsolved trial counts as budget + 1) and a two-sample z-test
//! between every pair. Trials run in parallel and each trial's seeds depend on the sweep
//! seed and its index only, so the table is the same for any thread count, and
//! `--shard K/N` runs the worlds i with i mod N = K − 1 so that `merge` can join the parts.

use crate::experiment::fail;
use crate::sweep::{self, Kind, Row, Sweep};
use rayon::prelude::*;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct GatesArgs {
    #[arg(long, default_value_t = 3)]
    walls: usize,
    /// Worlds in the sweep.
    #[arg(long, default_value_t = 200)]
    worlds: u64,
    /// The half-width `c` of a transition.
    #[arg(long, default_value_t = 0.3)]
    step: f64,
    /// Iterations (sampled transitions) per trial at most.
    #[arg(long, default_value_t = 10_000)]
    budget: u64,
    /// Comma-separated policies, or `all` for every policy there is.
    #[arg(long, default_value = "all")]
    strategies: String,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Run the K-th of N parts of the sweep (1-based).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Where to write the rows (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Draw the success rate against the budget and the iterations per strategy (SVG) here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

pub fn gates(a: GatesArgs) -> ExitCode {
    let names = match sweep::strategies_arg(&a.strategies) {
        Ok(n) => n,
        Err(e) => return fail(e),
    };
    let (k, n) = match sweep::shard_arg(a.shard.as_deref()) {
        Ok(kn) => kn,
        Err(e) => return fail(e),
    };
    let spec = ctask_gates::Spec {
        walls: a.walls,
        step: a.step,
    };
    let indices: Vec<u64> = (0..a.worlds).filter(|i| i % n == k - 1).collect();
    let results: Vec<Result<(Vec<Row>, u32), String>> = indices
        .par_iter()
        .map(|&i| {
            let seed = ctask_gates::world_seed(a.seed, i);
            let g = spec.generate(seed)?;
            let search_seed = ctask_gates::world_seed(seed, 1);
            let rows = names
                .iter()
                .map(|name| {
                    let t0 = std::time::Instant::now();
                    let t = ctask_gates::run_trial(&g.world, name, a.budget, search_seed)?;
                    Ok(Row {
                        index: i,
                        strategy: name.clone(),
                        solved: t.solved,
                        iterations: t.iterations,
                        wall_s: t0.elapsed().as_secs_f64(),
                    })
                })
                .collect::<Result<Vec<Row>, String>>()?;
            Ok((rows, g.rejected))
        })
        .collect();
    let mut rows = Vec::new();
    let mut rejected = 0u64;
    for r in results {
        match r {
            Ok((r, rej)) => {
                rows.extend(r);
                rejected += u64::from(rej);
            }
            Err(e) => return fail(e),
        }
    }
    let settings = Sweep::new(
        Kind::Gates,
        &[
            ("walls", a.walls.to_string()),
            ("worlds", a.worlds.to_string()),
            ("step", a.step.to_string()),
            ("budget", a.budget.to_string()),
            ("strategies", names.join(",")),
            ("seed", a.seed.to_string()),
        ],
        (k, n),
    );
    if let Err(e) = sweep::write_rows(Kind::Gates, Some(&settings), &rows, a.out.as_ref()) {
        return fail(e);
    }
    eprintln!(
        "{} worlds ({} walls, c = {}, budget {}), {} infeasible draws rejected",
        indices.len(),
        a.walls,
        a.step,
        a.budget,
        rejected
    );
    match sweep::report(Kind::Gates, Some(&settings), &rows, a.plot.as_deref()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}
