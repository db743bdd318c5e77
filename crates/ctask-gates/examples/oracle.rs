//! A lower bound for every policy in the gate world: a planner that knows, on each wall,
//! the heights from which the last wall can still be reached, and always extends the
//! newest state, keeping only samples that land there. It wastes no sample on a dead end,
//! so its iterations per trial are what the luck of sampling alone costs.
//!
//! `cargo run --release -p ctask-gates --example oracle -- WALLS WORLDS STEP SEED`

use ctask_gates::{Spec, World, world_seed};
use ctask_index::rng::SeededRng;

/// The heights on each wall from which the last wall can be reached (sorted intervals).
fn alive(world: &World) -> Vec<Vec<(f64, f64)>> {
    let c = world.step;
    let n = world.walls.len();
    let mut out = vec![Vec::new(); n];
    for i in (0..n).rev() {
        let gates: Vec<(f64, f64)> = world.walls[i].gates().map(|g| (g.lo, g.hi)).collect();
        out[i] = if i + 1 == n {
            gates
        } else {
            let mut v = Vec::new();
            for &(lo, hi) in &out[i + 1] {
                let (lo, hi) = (lo - c, hi + c);
                for &(g0, g1) in &gates {
                    let (a, b) = (lo.max(g0), hi.min(g1));
                    if a <= b {
                        v.push((a, b));
                    }
                }
            }
            v
        };
    }
    out
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("numbers"))
        .collect();
    let arg = |i: usize, d: f64| args.get(i).copied().unwrap_or(d);
    let spec = Spec {
        walls: arg(0, 3.0) as usize,
        step: arg(2, 0.3),
    };
    let (worlds, seed) = (arg(1, 200.0) as u64, arg(3, 1.0) as u64);
    let mut its = Vec::new();
    for i in 0..worlds {
        let world = spec.generate(world_seed(seed, i)).expect("feasible").world;
        let alive = alive(&world);
        let inside = |w: usize, q: f64| alive[w].iter().any(|&(a, b)| a <= q && q <= b);
        let mut rng = SeededRng::new(world_seed(seed ^ 0x5EED, i));
        let (mut h, mut n) = (world.start, 0u64);
        for w in 0..world.walls.len() {
            loop {
                n += 1;
                let q = rng.range(h - world.step, h + world.step).clamp(0.0, 1.0);
                if inside(w, q) {
                    h = q;
                    break;
                }
            }
        }
        its.push(n as f64);
    }
    let mean = its.iter().sum::<f64>() / its.len() as f64;
    let var = its.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / its.len() as f64;
    its.sort_by(f64::total_cmp);
    println!(
        "oracle: walls {} worlds {worlds} step {}: mean {mean:.1} sigma {:.1} median {}",
        spec.walls,
        spec.step,
        var.sqrt(),
        its[its.len() / 2]
    );
}
