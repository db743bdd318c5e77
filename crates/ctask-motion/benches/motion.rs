//! Microbenchmarks of the planning hot path on the shared motion suite: one edge validation
//! (the suite's motion rule on a valid edge of planner length), one nearest-neighbour query in
//! a 10 000-node kd-tree, and a whole RRT-Connect solve of the smallest problem. Run with
//! `cargo bench -p ctask-motion`; without `../shared` beside the checkout it prints why it
//! skips (or fails, under `CTASK_REQUIRE_SHARED=1`).

use ctask_index::rng::SeededRng;
use ctask_motion::nn::KdTree;
use ctask_motion::suite::{SuiteProblem, parse_suite};
use ctask_motion::{
    Planner, Problem, RrtConnect, RrtConnectConfig, SpaceInfo, StateSpace, Termination,
};

fn suite() -> Option<Vec<SuiteProblem>> {
    let path =
        ctask_testenv::shared_or_skip("the motion benchmarks", "benchmarks/motion/problems.json")?;
    let text = std::fs::read_to_string(path).expect("the shared suite is readable");
    Some(parse_suite(&text).expect("the shared suite parses"))
}

fn main() {
    divan::main();
}

const PROBLEMS: [&str; 3] = ["arm7_shelves", "se2_bugtrap", "arm7_shelf"];

/// Valid edges of the planner's range from random valid states (what RRT-Connect checks).
fn valid_edges(p: &SuiteProblem, n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut c = p.checker();
    let mut si = SpaceInfo::new(&p.space, &mut c);
    let mut rng = SeededRng::new(3);
    let dim = p.space.dim();
    let (mut a, mut b, mut m) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    let mut out = Vec::new();
    for _ in 0..10_000_000 {
        if out.len() == n {
            break;
        }
        p.space.sample_uniform(&mut rng, &mut a);
        p.space.sample_uniform(&mut rng, &mut b);
        let d = p.space.distance(&a, &b);
        p.space.interpolate(&a, &b, (p.range / d).min(1.0), &mut m);
        if si.is_valid(&a) && si.check_motion(&a, &m) {
            out.push((a.clone(), m.clone()));
        }
    }
    assert_eq!(out.len(), n, "the suite problems have valid edges");
    out
}

#[divan::bench(args = PROBLEMS)]
fn edge_validation(bencher: divan::Bencher, id: &str) {
    let Some(s) = suite() else { return };
    let p = s.iter().find(|p| p.id == id).expect("suite problem");
    let edges = valid_edges(p, 32);
    let mut c = p.checker();
    let mut si = SpaceInfo::new(&p.space, &mut c);
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 1) % edges.len();
        si.check_motion(&edges[k].0, &edges[k].1)
    });
}

#[divan::bench(args = PROBLEMS)]
fn kd_nearest_10k(bencher: divan::Bencher, id: &str) {
    let Some(s) = suite() else { return };
    let p = s.iter().find(|p| p.id == id).expect("suite problem");
    let dim = p.space.dim();
    let mut rng = SeededRng::new(5);
    let mut states = vec![0.0; 10_000 * dim];
    let mut tree = KdTree::new(&p.space);
    for i in 0..10_000 {
        p.space
            .sample_uniform(&mut rng, &mut states[i * dim..(i + 1) * dim]);
        tree.insert(&states, i as u32);
    }
    let mut q = vec![0.0; dim];
    bencher.bench_local(|| {
        p.space.sample_uniform(&mut rng, &mut q);
        tree.nearest(&p.space, &states, &q)
    });
}

#[divan::bench(sample_count = 20)]
fn rrt_connect_arm3(bencher: divan::Bencher) {
    let Some(s) = suite() else { return };
    let p = s
        .iter()
        .find(|p| p.id == "arm3_shelves")
        .expect("suite problem");
    let mut seed = 0;
    bencher.bench_local(|| {
        seed += 1;
        let mut c = p.checker();
        let mut si = SpaceInfo::new(&p.space, &mut c);
        let mut planner = RrtConnect::new(RrtConnectConfig {
            range: Some(p.range),
        });
        let problem = Problem::single(p.start.clone(), p.goal.clone());
        planner
            .solve(
                &mut si,
                &problem,
                &Termination::seconds(10.0),
                &mut SeededRng::new(seed),
            )
            .solved()
    });
}
