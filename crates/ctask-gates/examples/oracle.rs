//! What knowing the gates is worth: three figures no learning policy is expected to beat.
//!
//! - `bound`: a lower bound on every policy's expected iterations. A useful state (one from
//!   which the last wall can be reached) on a wall can only come from a useful state on
//!   the wall before, with at most the best chance any such state has, so the first
//!   useful state on the last wall costs at least a sum of geometric draws, one a wall.
//! - `cheapest to finish first`: a planner that knows the useful heights and the expected
//!   draws still needed from each (dynamic programming over a grid of heights), keeps every
//!   useful state it reaches and always draws from the one cheapest to finish from.
//! - `oracle`: a planner that knows the useful heights and always extends the newest state.
//!
//! `cargo run --release -p ctask-gates --example oracle -- WALLS WORLDS STEP SEED [BUDGET [RUNS]]`
//!
//! With RUNS, the cheapest-first planner runs that many times a world and its figures are
//! over each world's mean.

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

/// The chance that one draw from height `p` lands in `set`: U[p − c, p + c] clipped to
/// [0, 1], so the parts of the window below 0 and above 1 land on 0 and on 1.
fn chance(set: &[(f64, f64)], p: f64, c: f64) -> f64 {
    let mut v: Vec<(f64, f64)> = set.to_vec();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo, hi) = ((p - c).max(0.0), (p + c).min(1.0));
    let (mut covered, mut end) = (0.0, f64::NEG_INFINITY);
    for (a, b) in v {
        let (a, b) = (a.max(lo).max(end), b.min(hi));
        if a < b {
            covered += b - a;
            end = b;
        }
    }
    let has = |q: f64| set.iter().any(|&(a, b)| a <= q && q <= b);
    let mut mass = covered;
    if p - c < 0.0 && has(0.0) {
        mass += c - p;
    }
    if p + c > 1.0 && has(1.0) {
        mass += p + c - 1.0;
    }
    mass / (2.0 * c)
}

/// A lower bound on any policy's expected iterations in `world` with budget `budget`
/// (an unsolved trial counted as budget + 1). A state from which the last wall cannot be
/// reached has no successor from which it can, so until some useful state stands on wall
/// i, only draws from useful states on wall i − 1 can put one there, and each succeeds with
/// at most the best chance `m_i` any useful reachable height of wall i − 1 has (the start
/// for wall 1). The first iteration with a useful state on the last wall therefore comes
/// no sooner, in distribution, than a sum of independent geometric draws with chances
/// `m_1 … m_W`; the bound is that sum's expectation, capped at budget + 1.
fn bound(world: &World, alive: &[Vec<(f64, f64)>], budget: f64) -> f64 {
    let c = world.step;
    let reach = world.reachable();
    let mut best = vec![chance(&alive[0], world.start, c)];
    for w in 1..world.walls.len() {
        // The useful reachable heights of the wall before.
        let mut from = Vec::new();
        for &(a, b) in &reach[w - 1] {
            for &(x, y) in &alive[w - 1] {
                if a.max(x) <= b.min(y) {
                    from.push((a.max(x), b.min(y)));
                }
            }
        }
        // The chance is piecewise linear in the height, so its maximum over an interval
        // lies at an end or at a corner: where the window's edge meets a useful interval's
        // end or the edge of [0, 1].
        let mut at: Vec<f64> = from.iter().flat_map(|&(a, b)| [a, b]).collect();
        for &(a, b) in &alive[w] {
            at.extend([a - c, a + c, b - c, b + c]);
        }
        at.extend([c, 1.0 - c]);
        let m = at
            .into_iter()
            .filter(|&h| from.iter().any(|&(a, b)| a <= h && h <= b))
            .map(|h| chance(&alive[w], h, c))
            .fold(0.0, f64::max);
        best.push(m);
    }
    // P(S = n) for the sum S of the geometric draws so far, n = 0 … budget + 1.
    let top = budget as usize + 1;
    let mut pmf = vec![0.0; top + 1];
    pmf[0] = 1.0;
    for &m in &best {
        let mut next = vec![0.0; top + 1];
        for n in 1..=top {
            next[n] = (1.0 - m) * next[n - 1] + m * pmf[n - 1];
        }
        pmf = next;
    }
    // E[min(S, budget + 1)] = Σ over n below budget + 1 of P(S > n).
    let mut below = 0.0;
    let mut sum = 0.0;
    for &p in pmf.iter().take(top) {
        below += p;
        sum += 1.0 - below;
    }
    sum
}

/// Heights on a grid of `BINS` per wall, for the expected cost to go.
const BINS: usize = 2000;

/// The expected draws still needed from a state at height `h` on wall `w` when every draw
/// is made from the newest useful state: 1 / chance of landing on a useful height of the
/// next wall, plus the mean cost to go from where it lands (dynamic programming over a
/// grid, from the last wall back): `cost[w][bin]` for a state on wall `w`, 0 on the last.
fn cost_to_go(world: &World, alive: &[Vec<(f64, f64)>]) -> Vec<Vec<f64>> {
    let n = world.walls.len();
    let c = world.step;
    let at = |i: usize| (i as f64 + 0.5) / BINS as f64;
    let mut cost = vec![vec![f64::INFINITY; BINS]; n];
    cost[n - 1] = vec![0.0; BINS];
    for w in (0..n - 1).rev() {
        for i in 0..BINS {
            cost[w][i] = landing_cost(&alive[w + 1], &cost[w + 1], at(i), c);
        }
    }
    cost
}

/// The expected draws to finish from height `h` whose draws land on the wall with useful
/// heights `next` and cost to go `next_cost`.
fn landing_cost(next: &[(f64, f64)], next_cost: &[f64], h: f64, c: f64) -> f64 {
    let at = |i: usize| (i as f64 + 0.5) / BINS as f64;
    let inside = |q: f64| next.iter().any(|&(a, b)| a <= q && q <= b);
    let p = chance(next, h, c);
    if p <= 0.0 {
        return f64::INFINITY;
    }
    let (lo, hi) = ((h - c).max(0.0), (h + c).min(1.0));
    let (b0, b1) = (
        (lo * BINS as f64) as usize,
        ((hi * BINS as f64) as usize).min(BINS - 1),
    );
    let (mut sum, mut k) = (0.0, 0usize);
    for (j, &cj) in next_cost.iter().enumerate().take(b1 + 1).skip(b0) {
        if inside(at(j)) && cj.is_finite() {
            sum += cj;
            k += 1;
        }
    }
    if k > 0 {
        1.0 / p + sum / k as f64
    } else {
        1.0 / p
    }
}

/// A planner that knows the useful heights and their cost to go, and always draws from the
/// reached state that is cheapest to finish from.
fn cheapest_first(
    world: &World,
    alive: &[Vec<(f64, f64)>],
    cost: &[Vec<f64>],
    rng: &mut SeededRng,
    budget: u64,
) -> u64 {
    let bin = |q: f64| ((q * BINS as f64) as usize).min(BINS - 1);
    let n = world.walls.len();
    let c = world.step;
    // (wall of the state + 1, height, cost to go); the start is wall 0.
    let start_cost = landing_cost(&alive[0], &cost[0], world.start, c);
    let mut states = vec![(0usize, world.start, start_cost)];
    let mut its = 0u64;
    while its < budget {
        let &(w, h, _) = states
            .iter()
            .min_by(|a, b| a.2.total_cmp(&b.2))
            .expect("the start");
        its += 1;
        let q = rng.range(h - c, h + c).clamp(0.0, 1.0);
        if alive[w].iter().any(|&(a, b)| a <= q && q <= b) {
            if w + 1 == n {
                return its;
            }
            let cq = cost[w][bin(q)];
            states.push((w + 1, q, if cq.is_finite() { cq } else { 1e12 }));
        }
    }
    budget + 1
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
    let budget = arg(4, 10_000.0);
    let reps = arg(5, 1.0) as u64;
    let (mut its, mut bounds, mut cheap) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..worlds {
        let world = spec.generate(world_seed(seed, i)).expect("feasible").world;
        let alive = alive(&world);
        bounds.push(bound(&world, &alive, budget));
        let cost = cost_to_go(&world, &alive);
        let mut sum = 0.0;
        for r in 0..reps {
            let mut rng = SeededRng::new(world_seed(seed ^ 0xC0575 ^ (r << 32), i));
            sum += cheapest_first(&world, &alive, &cost, &mut rng, budget as u64) as f64;
        }
        cheap.push(sum / reps as f64);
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
        "bound for any policy (budget {budget}): mean {:.1}",
        bounds.iter().sum::<f64>() / bounds.len() as f64
    );
    let cheap_mean = cheap.iter().sum::<f64>() / cheap.len() as f64;
    let cheap_var =
        cheap.iter().map(|x| (x - cheap_mean).powi(2)).sum::<f64>() / cheap.len() as f64;
    cheap.sort_by(f64::total_cmp);
    println!(
        "cheapest to finish first: mean {cheap_mean:.1} sigma {:.1} median {}",
        cheap_var.sqrt(),
        cheap[cheap.len() / 2]
    );
    println!(
        "oracle: walls {} worlds {worlds} step {}: mean {mean:.1} sigma {:.1} median {}",
        spec.walls,
        spec.step,
        var.sqrt(),
        its[its.len() / 2]
    );
}
