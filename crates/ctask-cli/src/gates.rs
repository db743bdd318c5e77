//! `ctask experiment gates`: the strategy comparison of thesis §5.3 in the gate world. Every
//! strategy runs on the same feasible worlds (world i drawn from the sweep seed and i), one
//! TSV row per trial; the summary gives per strategy the mean, σ, median and p90 of the
//! iterations (an unsolved trial counts as budget + 1) and a two-sample z-test between
//! every pair. Trials run in parallel and each trial's seeds depend on the sweep seed and
//! its index only, so the table is the same for any thread count, and `--shard K/N` runs
//! the worlds i with i mod N = K − 1 so that `merge` can join the parts.

use crate::experiment::fail;
use rayon::prelude::*;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

pub const HEADER: &str = "world\tstrategy\tsolved\titerations\twall_s";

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
}

#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Shard tables written by `ctask experiment gates --shard`.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// One trial's row.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    world: u64,
    strategy: String,
    solved: bool,
    iterations: u64,
    wall_s: f64,
}

fn shard(s: &str) -> Option<(u64, u64)> {
    let (k, n) = s.split_once('/')?;
    let (k, n): (u64, u64) = (k.trim().parse().ok()?, n.trim().parse().ok()?);
    (n >= 1 && (1..=n).contains(&k)).then_some((k, n))
}

pub fn gates(a: GatesArgs) -> ExitCode {
    let names: Vec<String> = if a.strategies == "all" {
        ctask::POLICIES.iter().map(|s| s.to_string()).collect()
    } else {
        a.strategies
            .split(',')
            .map(|s| s.trim().to_string())
            .collect()
    };
    if let Some(bad) = names
        .iter()
        .find(|n| !ctask::POLICIES.contains(&n.as_str()))
    {
        return fail(format!(
            "no policy `{bad}` (known: {})",
            ctask::POLICIES.join(", ")
        ));
    }
    let (k, n) = match a.shard.as_deref().map(shard) {
        None => (1, 1),
        Some(Some(kn)) => kn,
        Some(None) => return fail("--shard takes K/N with 1 ≤ K ≤ N"),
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
                        world: i,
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
    if let Err(e) = write_rows(&rows, a.out.as_ref()) {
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
    summary(&rows);
    ExitCode::SUCCESS
}

pub fn merge(a: MergeArgs) -> ExitCode {
    let mut rows = Vec::new();
    for f in &a.files {
        let text = match std::fs::read_to_string(f) {
            Ok(t) => t,
            Err(e) => return fail(format!("cannot read `{}`: {e}", f.display())),
        };
        for (ln, line) in text.lines().enumerate() {
            if ln == 0 && line == HEADER || line.is_empty() {
                continue;
            }
            match parse_row(line) {
                Some(r) => rows.push(r),
                None => return fail(format!("{}:{}: not a row of {HEADER}", f.display(), ln + 1)),
            }
        }
    }
    // One machine writes world by world, each world's strategies in the sweep's order,
    // which is the order the first world of any shard shows them in.
    let mut order: Vec<String> = Vec::new();
    for r in &rows {
        if !order.contains(&r.strategy) {
            order.push(r.strategy.clone());
        }
    }
    let rank = |s: &str| order.iter().position(|o| o == s).unwrap_or(usize::MAX);
    rows.sort_by_key(|r| (r.world, rank(&r.strategy)));
    if let Err(e) = write_rows(&rows, a.out.as_ref()) {
        return fail(e);
    }
    summary(&rows);
    ExitCode::SUCCESS
}

fn parse_row(line: &str) -> Option<Row> {
    let c: Vec<&str> = line.split('\t').collect();
    let [world, strategy, solved, iterations, wall_s] = c.as_slice() else {
        return None;
    };
    Some(Row {
        world: world.parse().ok()?,
        strategy: strategy.to_string(),
        solved: match *solved {
            "1" => true,
            "0" => false,
            _ => return None,
        },
        iterations: iterations.parse().ok()?,
        wall_s: wall_s.parse().ok()?,
    })
}

fn write_rows(rows: &[Row], out: Option<&PathBuf>) -> Result<(), String> {
    let mut text = String::from(HEADER);
    text.push('\n');
    for r in rows {
        text.push_str(&format!(
            "{}\t{}\t{}\t{}\t{:.6}\n",
            r.world,
            r.strategy,
            u8::from(r.solved),
            r.iterations,
            r.wall_s
        ));
    }
    match out {
        Some(p) => {
            std::fs::write(p, text).map_err(|e| format!("cannot write `{}`: {e}", p.display()))
        }
        None => {
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            Ok(())
        }
    }
}

/// Mean, σ (sample), median and p90 of a strategy's costs, and how many trials solved.
struct Summary {
    name: String,
    n: usize,
    solved: usize,
    mean: f64,
    sigma: f64,
    median: f64,
    p90: f64,
}

fn summarize(name: &str, rows: &[&Row]) -> Summary {
    // An unsolved trial stopped at the budget; it counts as budget + 1, as the thesis has it.
    let mut cost: Vec<f64> = rows
        .iter()
        .map(|r| r.iterations as f64 + if r.solved { 0.0 } else { 1.0 })
        .collect();
    cost.sort_by(f64::total_cmp);
    let n = cost.len();
    let mean = cost.iter().sum::<f64>() / n.max(1) as f64;
    let var = if n > 1 {
        cost.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    // Nearest-rank quantiles.
    let q = |p: f64| {
        if n == 0 {
            0.0
        } else {
            cost[((p * n as f64).ceil() as usize).clamp(1, n) - 1]
        }
    };
    let median = if n == 0 {
        0.0
    } else if n % 2 == 1 {
        cost[n / 2]
    } else {
        (cost[n / 2 - 1] + cost[n / 2]) / 2.0
    };
    Summary {
        name: name.into(),
        n,
        solved: rows.iter().filter(|r| r.solved).count(),
        mean,
        sigma: var.sqrt(),
        median,
        p90: q(0.9),
    }
}

/// The complementary error function (Abramowitz and Stegun 7.1.26, error below 1.5e-7).
fn erfc(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))))
        * (-x * x).exp();
    if x >= 0.0 { y } else { 2.0 - y }
}

fn summary(rows: &[Row]) {
    let mut order: Vec<&str> = Vec::new();
    for r in rows {
        if !order.contains(&r.strategy.as_str()) {
            order.push(&r.strategy);
        }
    }
    let sums: Vec<Summary> = order
        .iter()
        .map(|name| {
            let mine: Vec<&Row> = rows.iter().filter(|r| r.strategy == *name).collect();
            summarize(name, &mine)
        })
        .collect();
    let mut e = std::io::stderr().lock();
    let _ = writeln!(
        e,
        "{:<14} {:>6} {:>7} {:>10} {:>10} {:>8} {:>8}",
        "strategy", "trials", "solved", "mean", "sigma", "median", "p90"
    );
    for s in &sums {
        let _ = writeln!(
            e,
            "{:<14} {:>6} {:>7} {:>10.1} {:>10.1} {:>8.1} {:>8.1}",
            s.name, s.n, s.solved, s.mean, s.sigma, s.median, s.p90
        );
    }
    for (i, a) in sums.iter().enumerate() {
        for b in &sums[i + 1..] {
            let se =
                (a.sigma.powi(2) / a.n.max(1) as f64 + b.sigma.powi(2) / b.n.max(1) as f64).sqrt();
            let z = if se > 0.0 {
                (a.mean - b.mean) / se
            } else {
                0.0
            };
            let p = erfc(z.abs() / std::f64::consts::SQRT_2);
            let _ = writeln!(
                e,
                "z-test {} vs {}: z = {z:.2}, p = {p:.2e}",
                a.name, b.name
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erfc_matches_known_values() {
        assert!((erfc(0.0) - 1.0).abs() < 1e-6);
        assert!((erfc(1.0) - 0.157_299_2).abs() < 1e-6);
        assert!((erfc(-1.0) - 1.842_700_8).abs() < 1e-6);
    }

    #[test]
    fn shards_are_k_of_n() {
        assert_eq!(shard("2/3"), Some((2, 3)));
        assert_eq!(shard("0/3"), None);
        assert_eq!(shard("4/3"), None);
        assert_eq!(shard("x"), None);
    }
}
