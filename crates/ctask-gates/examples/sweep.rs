//! Runs every policy on the same gate worlds and prints the iterations per trial (unsolved
//! trials counted as budget + 1, as the thesis counts them).
//!
//! `cargo run --release -p ctask-gates --example sweep -- WALLS WORLDS STEP BUDGET SEED`

use ctask_core::policy::NAMES;
use ctask_gates::{Spec, run_trial, world_seed};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: f64| {
        args.get(i)
            .map_or(Some(default), |a| a.parse::<f64>().ok())
            .unwrap_or_else(|| {
                eprintln!("usage: sweep WALLS WORLDS STEP BUDGET SEED (numbers)");
                std::process::exit(2)
            })
    };
    let spec = Spec {
        walls: arg(0, 3.0) as usize,
        step: arg(2, 0.3),
    };
    let (worlds, budget, seed) = (
        arg(1, 200.0) as u64,
        arg(3, 10_000.0) as u64,
        arg(4, 1.0) as u64,
    );
    let mut generated = Vec::new();
    let mut rejected = 0u64;
    for i in 0..worlds {
        match spec.generate(world_seed(seed, i)) {
            Ok(g) => {
                rejected += u64::from(g.rejected);
                generated.push(g.world);
            }
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1)
            }
        }
    }
    println!(
        "walls {} step {} worlds {worlds} budget {budget} seed {seed}: {rejected} infeasible draws ({:.1} % of all)",
        spec.walls,
        spec.step,
        100.0 * rejected as f64 / (rejected + worlds) as f64
    );
    println!("policy        solved   mean      sigma     median  p90     seconds");
    for name in NAMES {
        let started = std::time::Instant::now();
        let mut its: Vec<f64> = Vec::new();
        let mut solved = 0;
        let mut by_wall = vec![(0u64, 0u64); spec.walls];
        for (i, w) in generated.iter().enumerate() {
            let t = run_trial(w, name, budget, world_seed(seed ^ 0x5EED, i as u64))
                .expect("a listed policy");
            solved += usize::from(t.solved);
            for (acc, a) in by_wall.iter_mut().zip(&t.attempts) {
                acc.0 += a.tried;
                acc.1 += a.valid;
            }
            its.push(if t.solved { t.iterations } else { budget + 1 } as f64);
        }
        let n = its.len() as f64;
        let mean = its.iter().sum::<f64>() / n;
        let sigma =
            (its.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        its.sort_by(f64::total_cmp);
        let at = |q: f64| its[((q * (n - 1.0)).round() as usize).min(its.len() - 1)];
        println!(
            "{name:<13} {solved:>4}/{worlds:<4} {mean:<9.1} {sigma:<9.1} {:<7} {:<7} {:.2}",
            at(0.5),
            at(0.9),
            started.elapsed().as_secs_f64()
        );
        let total: u64 = by_wall.iter().map(|w| w.0).sum();
        let shares: Vec<String> = by_wall
            .iter()
            .map(|(tried, valid)| {
                format!(
                    "{:.0}% ({:.0}% valid)",
                    100.0 * *tried as f64 / total.max(1) as f64,
                    100.0 * *valid as f64 / (*tried).max(1) as f64
                )
            })
            .collect();
        println!(
            "  tried from the start and each wall: {}",
            shares.join(", ")
        );
    }
}
