//! `ctask experiment motion` on a MotionBenchMaker suite file (`mbm-suite/1`): RRT-Connect
//! (or another planner) on the spherized robots, then path simplification, one TSV row per
//! (problem, seed) in the columns of the other suite, and one more: whether the simplified
//! path also passes under the robot's mesh hulls (checked at the same resolution).

use crate::experiment::{
    HEADER, MotionArgs, Row, fail, plan_and_simplify, planner_name, planner_of, table_out,
};
use ctask_index::rng::SeededRng;
use ctask_motion::mbm::{MbmProblem, MbmSuite, Model, load_suite};
use ctask_motion::{Problem, SpaceInfo};
use std::io::Write;
use std::process::ExitCode;

/// The CPU-time limit per solve when none is given: the suite has none, and VAMP solves
/// every problem in milliseconds.
const DEFAULT_LIMIT_S: f64 = 10.0;

pub fn motion(a: &MotionArgs, text: &str) -> ExitCode {
    let dir = a
        .problems
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default();
    let suite = match load_suite(text, &dir) {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", a.problems.display())),
    };
    if let Some(id) = a
        .only
        .iter()
        .find(|id| !suite.problems.iter().any(|p| &p.id == *id))
    {
        return fail(format!("no problem `{id}` in {}", a.problems.display()));
    }
    if a.check_states.is_some() {
        return fail("--check-states reads motion-anchor-suite/1 files only");
    }
    if !(a.range_scale.is_finite() && a.range_scale > 0.0) {
        return fail(format!(
            "--range-scale must be positive, got {}",
            a.range_scale
        ));
    }
    let limit = a.time_limit.unwrap_or(DEFAULT_LIMIT_S);
    if !(limit.is_finite() && limit > 0.0) {
        return fail(format!(
            "--time-limit must be a positive number of seconds, got {limit}"
        ));
    }
    let mut out = match table_out(a, &format!("{HEADER}\thull_valid")) {
        Ok(out) => out,
        Err(code) => return code,
    };
    let name = planner_name(a.planner);
    let (mut runs, mut solved, mut valid, mut hull_valid) = (0, 0, 0, 0);
    for p in suite
        .problems
        .iter()
        .filter(|p| a.only.is_empty() || a.only.contains(&p.id))
    {
        for seed in a.first_seed..a.first_seed.saturating_add(a.seeds) {
            let (row, hull) = run_one(&suite, p, a, name, seed, limit);
            runs += 1;
            solved += u32::from(row.solved);
            valid += u32::from(row.final_valid == 1);
            hull_valid += u32::from(hull == 1);
            if writeln!(out, "{}\t{hull}", row.tsv()).is_err() {
                return fail("cannot write the results");
            }
        }
    }
    if out.flush().is_err() {
        return fail("cannot write the results");
    }
    eprintln!(
        "{name}: solved {solved}/{runs} runs; {valid} paths valid under the spheres, {hull_valid} under the mesh hulls too"
    );
    ExitCode::SUCCESS
}

/// One solve; its row and whether the simplified path passes under the hulls (1, 0, or -1
/// when there is no path).
fn run_one(
    suite: &MbmSuite,
    p: &MbmProblem,
    a: &MotionArgs,
    name: &'static str,
    seed: u64,
    limit: f64,
) -> (Row, i32) {
    let robot = &suite.robots[p.robot];
    let space = &robot.space;
    let model = suite.model(p, Model::Spheres);
    let mut checker = suite.checker(p, Model::Spheres, &model);
    let mut si = SpaceInfo::new(space, &mut checker);
    let mut rng = SeededRng::new(seed);
    let mut planner = planner_of(a.planner, robot.range * a.range_scale);
    let problem = Problem {
        starts: vec![p.start.clone()],
        goals: p.goals.clone(),
    };
    let run = (p.id.as_str(), name, seed);
    let (mut row, path) =
        plan_and_simplify(&mut si, planner.as_mut(), &problem, limit, &mut rng, run);
    let Some(path) = path else {
        return (row, -1);
    };
    // Independent re-checks of the final path at the suite's resolution with fresh
    // checkers, on the spheres and on the hulls.
    let ends_right =
        path.first() == Some(&p.start) && path.last().is_some_and(|g| p.goals.contains(g));
    let mut fresh = suite.checker(p, Model::Spheres, &model);
    row.final_valid = i32::from(ends_right && SpaceInfo::new(space, &mut fresh).path_valid(&path));
    let hulls = suite.model(p, Model::Hulls);
    let mut on_hulls = suite.checker(p, Model::Hulls, &hulls);
    let hull = i32::from(ends_right && SpaceInfo::new(space, &mut on_hulls).path_valid(&path));
    (row, hull)
}
