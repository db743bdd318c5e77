//! Runs every policy on the same gate worlds and prints the iterations per trial (unsolved
//! trials counted as budget + 1, as the thesis counts them).
//!
//! For each policy it also prints the iterations per second and the share of the run spent
//! inside the policy (choosing and taking feedback): the cost of its bookkeeping.
//!
//! `cargo run --release -p ctask-gates --example sweep -- WALLS WORLDS STEP BUDGET SEED`

use ctask_core::ActionId;
use ctask_core::graph::StateId;
use ctask_core::policy::{Attempt, NAMES, OptionKey, Policy, Seek, by_name};
use ctask_gates::{Spec, run_trial_with, world_seed};
use ctask_index::rng::SeededRng;
use std::cell::Cell;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// A policy that adds the time spent in each call to `spent`, and counts the calls.
struct Timed {
    inner: Box<dyn Policy>,
    spent: Rc<Cell<(Duration, u64)>>,
}

impl Timed {
    fn time<T>(&mut self, f: impl FnOnce(&mut dyn Policy) -> T) -> T {
        let t = Instant::now();
        let out = f(self.inner.as_mut());
        let (d, n) = self.spent.get();
        self.spent.set((d + t.elapsed(), n + 1));
        out
    }
}

/// What timing one call costs by itself, to take out of the time spent in the policy.
fn timer_cost() -> Duration {
    let spent = Cell::new(Duration::ZERO);
    let n = 1_000_000u32;
    for i in 0..n {
        let t = Instant::now();
        std::hint::black_box(i);
        spent.set(spent.get() + t.elapsed());
    }
    spent.get() / n
}

impl Policy for Timed {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
        self.time(|p| p.choose(options, rng))
    }
    fn choose_state(
        &mut self,
        options: &[OptionKey],
        states: &[StateId],
        rng: &mut SeededRng,
    ) -> usize {
        self.time(|p| p.choose_state(options, states, rng))
    }
    fn choose_state_indexed(
        &mut self,
        options: &[OptionKey],
        states: &[StateId],
        option_of: &dyn Fn(StateId) -> Option<usize>,
        rng: &mut SeededRng,
    ) -> usize {
        self.time(|p| p.choose_state_indexed(options, states, option_of, rng))
    }
    fn feedback(&mut self, key: OptionKey, attempt: Attempt) {
        if std::env::var_os("SWEEP_NO_FEEDBACK_TIMING").is_some() {
            return self.inner.feedback(key, attempt);
        }
        self.time(|p| p.feedback(key, attempt))
    }
    fn direct(
        &mut self,
        options: &[OptionKey],
        seek: &dyn Fn(usize, Seek) -> Option<ActionId>,
        rng: &mut SeededRng,
    ) -> Option<usize> {
        self.time(|p| p.direct(options, seek, rng))
    }
    fn steer(
        &mut self,
        options: &[OptionKey],
        states: &[StateId],
        rng: &mut SeededRng,
    ) -> Option<usize> {
        self.time(|p| p.steer(options, states, rng))
    }
    fn finished(&mut self, action: ActionId, reached: StateId) {
        self.time(|p| p.finished(action, reached))
    }
    fn focus(&self) -> f64 {
        self.inner.focus()
    }
}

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
    let per_call = timer_cost();
    let policy_s = |(d, calls): (Duration, u64)| {
        (d.as_secs_f64() - per_call.as_secs_f64() * calls as f64).max(0.0)
    };
    println!(
        "policy        solved   mean      sigma     median  p90     seconds  iterations/s  in policy"
    );
    for name in NAMES {
        let started = Instant::now();
        let spent = Rc::new(Cell::new((Duration::ZERO, 0u64)));
        let mut iterations = 0u64;
        let mut its: Vec<f64> = Vec::new();
        let mut solved = 0;
        let mut by_wall = vec![(0u64, 0u64); spec.walls];
        for (i, w) in generated.iter().enumerate() {
            let policy = Timed {
                inner: by_name(name).expect("a listed policy"),
                spent: Rc::clone(&spent),
            };
            let t = run_trial_with(
                w,
                Box::new(policy),
                budget,
                world_seed(seed ^ 0x5EED, i as u64),
            );
            iterations += t.iterations;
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
        let seconds = started.elapsed().as_secs_f64();
        println!(
            "{name:<13} {solved:>4}/{worlds:<4} {mean:<9.1} {sigma:<9.1} {:<7} {:<7} {seconds:<8.2} {:<13.0} {:.0}%",
            at(0.5),
            at(0.9),
            iterations as f64 / seconds,
            100.0 * policy_s(spent.get()) / seconds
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
