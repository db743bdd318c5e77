//! `ctask experiment`: measurement runs. `gates` lives in `gates.rs`, `strategies` in
//! `strategies.rs`, `interleave` in `interleave.rs`, and `merge` with the table they share
//! in `sweep.rs`. `motion` solves
//! the shared motion benchmark suite (`../shared/benchmarks/motion/problems.json`) with one
//! of ctask's planners and writes one TSV row per (problem, seed), in the columns of the
//! OMPL runner beside the suite so that the two can be summarised side by side. With
//! `--check-states` it instead prints the validity (0/1) of the states in a file, one per
//! line, to compare checkers.

use ctask_index::rng::SeededRng;
use ctask_motion::suite::{SuiteProblem, parse_suite};
use ctask_motion::{
    AnySpace, CBiRrt, CBiRrtConfig, Clock, Planner, Prm, PrmConfig, Problem, Rrt, RrtConfig,
    RrtConnect, RrtConnectConfig, SimplifyConfig, Solution, SpaceInfo, StateSpace, Termination,
    path_length, simplify,
};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(clap::Args, Debug)]
pub struct ExperimentArgs {
    #[command(subcommand)]
    which: Which,
}

#[derive(clap::Subcommand, Debug)]
enum Which {
    /// Solve the motion benchmark suite and write one TSV row per run.
    Motion(MotionArgs),
    /// Compare edge-selection policies in gate worlds (thesis §5.3): one TSV row per trial.
    Gates(crate::gates::GatesArgs),
    /// Compare edge-selection policies on a task of a `.ctask` file (thesis §5.4): one TSV
    /// row per trial.
    Strategies(crate::strategies::StrategiesArgs),
    /// Compare traversals of the trajectory tree while planning on a task of a `.ctask`
    /// file (thesis §6.2): one TSV row per trial and traversal.
    Interleave(crate::interleave::InterleaveArgs),
    /// Join the tables of `gates`, `strategies` or `interleave` runs with `--shard` into the
    /// one a single run would write.
    Merge(crate::sweep::MergeArgs),
    /// Plot a scaling sweep's table (planning time against n, log-log) as SVG.
    ScalingPlot(crate::scaling::ScalingArgs),
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PlannerKind {
    RrtConnect,
    Rrt,
    Prm,
    Cbirrt,
}

#[derive(clap::Args, Debug)]
pub(crate) struct MotionArgs {
    /// The suite file (format motion-anchor-suite/1, or mbm-suite/1 for the
    /// MotionBenchMaker suite).
    pub(crate) problems: PathBuf,
    #[arg(long, value_enum, default_value = "rrt-connect")]
    pub(crate) planner: PlannerKind,
    /// Runs per problem, with seeds first-seed .. first-seed + N - 1.
    #[arg(long, default_value_t = 10)]
    pub(crate) seeds: u64,
    #[arg(long, default_value_t = 1)]
    pub(crate) first_seed: u64,
    /// Only these problems (repeatable); default all.
    #[arg(long = "problem", value_name = "ID")]
    pub(crate) only: Vec<String>,
    /// CPU-time limit per solve in seconds; default the suite's `time_limit_s` (10 s for
    /// mbm-suite/1, which has none).
    #[arg(long, value_name = "S")]
    pub(crate) time_limit: Option<f64>,
    /// Multiplies the suite's planner_range (RRT-Connect, RRT): a tuning knob; the default 1
    /// uses the suite's value, as the OMPL runner does.
    #[arg(long, default_value_t = 1.0, value_name = "F")]
    pub(crate) range_scale: f64,
    /// Write the rows here instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Print 0/1 validity for each state (one per line, space separated) of this file, for
    /// the single problem given with --problem, instead of planning.
    #[arg(long, value_name = "FILE")]
    pub(crate) check_states: Option<PathBuf>,
}

pub(crate) const HEADER: &str = "problem\tplanner\tseed\tsolved\ttime_s\tvalidity_checks\traw_len\tsimp_len\tfinal_path_valid\tmotion_checks\tnodes\traw_states\tsimp_states\tsimp_time_s\tsimp_checks\traw_xy_len\tsimp_xy_len\twall_s\tstatus";

/// Process CPU time: the suite's time limit and `time_s` are on this clock, as in the OMPL
/// runner, so that a busy machine does not distort the comparison.
pub(crate) fn cpu_now() -> Duration {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    match cpu_time::ProcessTime::try_now() {
        Ok(t) => t.as_duration(),
        // Without a CPU clock the wall clock still bounds the run.
        Err(_) => START.get_or_init(Instant::now).elapsed(),
    }
}

/// Reports a failed experiment on standard error; its exit code.
pub(crate) fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(1)
}

/// The file of `--out` (standard output without it), with `header` written to it.
pub(crate) fn table_out(a: &MotionArgs, header: &str) -> Result<Box<dyn Write>, ExitCode> {
    let mut out: Box<dyn Write> = match &a.out {
        Some(p) => match std::fs::File::create(p) {
            Ok(f) => Box::new(std::io::BufWriter::new(f)),
            Err(e) => return Err(fail(format!("{}: {e}", p.display()))),
        },
        None => Box::new(std::io::stdout().lock()),
    };
    if writeln!(out, "{header}").is_err() {
        return Err(fail("cannot write the results"));
    }
    Ok(out)
}

pub fn run(args: ExperimentArgs) -> ExitCode {
    match args.which {
        Which::Motion(a) => motion(a),
        Which::Gates(a) => crate::gates::gates(a),
        Which::Strategies(a) => crate::strategies::strategies(a),
        Which::Interleave(a) => crate::interleave::interleave(a),
        Which::Merge(a) => crate::sweep::merge(a),
        Which::ScalingPlot(a) => crate::scaling::run(a),
    }
}

fn motion(a: MotionArgs) -> ExitCode {
    let text = match std::fs::read_to_string(&a.problems) {
        Ok(t) => t,
        Err(e) => return fail(format!("{}: {e}", a.problems.display())),
    };
    if ctask_motion::mbm::is_mbm_suite(&text) {
        return crate::mbm::motion(&a, &text);
    }
    let suite = match parse_suite(&text) {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", a.problems.display())),
    };
    if let Some(id) = a.only.iter().find(|id| !suite.iter().any(|p| &p.id == *id)) {
        return fail(format!("no problem `{id}` in {}", a.problems.display()));
    }
    let chosen: Vec<&SuiteProblem> = suite
        .iter()
        .filter(|p| a.only.is_empty() || a.only.contains(&p.id))
        .collect();
    if let Some(path) = &a.check_states {
        let [p] = chosen.as_slice() else {
            return fail("--check-states needs exactly one --problem");
        };
        return check_states(p, path);
    }
    if !(a.range_scale.is_finite() && a.range_scale > 0.0) {
        return fail(format!(
            "--range-scale must be positive, got {}",
            a.range_scale
        ));
    }
    if let Some(t) = a.time_limit {
        if !(t.is_finite() && t > 0.0) {
            return fail(format!(
                "--time-limit must be a positive number of seconds, got {t}"
            ));
        }
    }
    let mut out = match table_out(&a, HEADER) {
        Ok(out) => out,
        Err(code) => return code,
    };
    let planner_name = planner_name(a.planner);
    for p in &chosen {
        let mut solved = 0;
        let mut times = Vec::new();
        for seed in a.first_seed..a.first_seed.saturating_add(a.seeds) {
            let row = run_one(
                p,
                a.planner,
                planner_name,
                seed,
                a.time_limit.unwrap_or(p.time_limit_s),
                a.range_scale,
            );
            if row.solved {
                solved += 1;
            }
            times.push(if row.solved {
                row.time_s
            } else {
                f64::INFINITY
            });
            if writeln!(out, "{}", row.tsv()).is_err() {
                return fail("cannot write the results");
            }
        }
        times.sort_by(|x, y| x.total_cmp(y));
        let median = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
        eprintln!(
            "{}: {planner_name} solved {solved}/{} runs, median CPU {:.2} ms",
            p.id,
            times.len(),
            median * 1e3
        );
    }
    if out.flush().is_err() {
        return fail("cannot write the results");
    }
    ExitCode::SUCCESS
}

pub(crate) struct Row {
    pub(crate) problem: String,
    pub(crate) planner: &'static str,
    pub(crate) seed: u64,
    pub(crate) solved: bool,
    pub(crate) time_s: f64,
    pub(crate) checks: u64,
    pub(crate) raw_len: f64,
    pub(crate) simp_len: f64,
    pub(crate) final_valid: i32,
    pub(crate) motions: u64,
    pub(crate) nodes: u64,
    pub(crate) raw_states: usize,
    pub(crate) simp_states: usize,
    pub(crate) simp_time_s: f64,
    pub(crate) simp_checks: u64,
    pub(crate) raw_xy: f64,
    pub(crate) simp_xy: f64,
    pub(crate) wall_s: f64,
    pub(crate) status: String,
}

impl Row {
    /// The row of one planner call, before its path (if any) is measured and simplified:
    /// what the planner itself reports, the rest unknown.
    pub(crate) fn planned(
        problem: &str,
        planner: &'static str,
        seed: u64,
        sol: &Solution,
        time_s: f64,
        wall_s: f64,
    ) -> Row {
        Row {
            problem: problem.to_string(),
            planner,
            seed,
            solved: sol.solved(),
            time_s,
            checks: sol.stats.validity_checks,
            raw_len: f64::NAN,
            simp_len: f64::NAN,
            final_valid: -1,
            motions: sol.stats.motion_checks,
            nodes: sol.stats.nodes,
            raw_states: 0,
            simp_states: 0,
            simp_time_s: f64::NAN,
            simp_checks: 0,
            raw_xy: f64::NAN,
            simp_xy: f64::NAN,
            wall_s,
            status: format!("{:?}", sol.status),
        }
    }

    pub(crate) fn tsv(&self) -> String {
        let f = |v: f64| {
            if v.is_finite() {
                format!("{v:.6}")
            } else {
                "nan".into()
            }
        };
        format!(
            "{}\t{}\t{}\t{}\t{:.6}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.6}\t{}\t{}\t{}\t{:.6}\t{}",
            self.problem,
            self.planner,
            self.seed,
            u8::from(self.solved),
            self.time_s,
            self.checks,
            f(self.raw_len),
            f(self.simp_len),
            self.final_valid,
            self.motions,
            self.nodes,
            self.raw_states,
            self.simp_states,
            self.simp_time_s,
            self.simp_checks,
            f(self.raw_xy),
            f(self.simp_xy),
            self.wall_s,
            self.status
        )
    }
}

/// The xy length of an SE(2) path (NaN for other spaces), as the OMPL runner reports it.
fn xy_length(space: &AnySpace, path: &[Vec<f64>]) -> f64 {
    match space {
        AnySpace::Se2(_) => path
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum(),
        AnySpace::Joint(_) => f64::NAN,
    }
}

/// The name of `kind`, as the rows give it.
pub(crate) fn planner_name(kind: PlannerKind) -> &'static str {
    match kind {
        PlannerKind::RrtConnect => "rrt-connect",
        PlannerKind::Rrt => "rrt",
        PlannerKind::Prm => "prm",
        PlannerKind::Cbirrt => "cbirrt",
    }
}

/// The planner of `kind`, with `range` for the RRTs.
pub(crate) fn planner_of(kind: PlannerKind, range: f64) -> Box<dyn Planner<AnySpace>> {
    match kind {
        PlannerKind::RrtConnect => {
            Box::new(RrtConnect::new(RrtConnectConfig { range: Some(range) }))
        }
        PlannerKind::Rrt => Box::new(Rrt::new(RrtConfig {
            range: Some(range),
            ..RrtConfig::default()
        })),
        PlannerKind::Prm => Box::new(Prm::new(PrmConfig::default())),
        PlannerKind::Cbirrt => Box::new(CBiRrt::new(CBiRrtConfig::default(), None)),
    }
}

/// Plans `problem` with `planner` within `limit` seconds of CPU time, then simplifies the
/// path found: the row of `(problem id, planner name, seed)` without the final path's
/// checks, and the simplified path (none when unsolved).
pub(crate) fn plan_and_simplify(
    si: &mut SpaceInfo<'_, AnySpace>,
    planner: &mut dyn Planner<AnySpace>,
    problem: &Problem,
    limit: f64,
    rng: &mut SeededRng,
    (id, name, seed): (&str, &'static str, u64),
) -> (Row, Option<Vec<Vec<f64>>>) {
    let term = Termination {
        time_limit: Some(Duration::from_secs_f64(limit)),
        clock: Clock::Custom(cpu_now),
        ..Termination::default()
    };
    let wall = Instant::now();
    let c0 = cpu_now();
    let sol = planner.solve(si, problem, &term, rng);
    let time_s = (cpu_now() - c0).as_secs_f64();
    let wall_s = wall.elapsed().as_secs_f64();
    let mut row = Row::planned(id, name, seed, &sol, time_s, wall_s);
    if !sol.solved() {
        return (row, None);
    }
    let space = si.space;
    let mut path = sol.path;
    row.raw_len = path_length(space, &path);
    row.raw_states = path.len();
    row.raw_xy = xy_length(space, &path);
    si.stats = Default::default();
    let s0 = cpu_now();
    simplify(si, &mut path, &SimplifyConfig::default(), rng);
    row.simp_time_s = (cpu_now() - s0).as_secs_f64();
    row.simp_checks = si.stats.validity_checks;
    row.simp_len = path_length(space, &path);
    row.simp_states = path.len();
    row.simp_xy = xy_length(space, &path);
    (row, Some(path))
}

fn run_one(
    p: &SuiteProblem,
    kind: PlannerKind,
    name: &'static str,
    seed: u64,
    limit: f64,
    range_scale: f64,
) -> Row {
    let range = p.range * range_scale;
    let mut checker = p.checker();
    let mut si = SpaceInfo::new(&p.space, &mut checker);
    let mut rng = SeededRng::new(seed);
    let mut planner = planner_of(kind, range);
    let problem = Problem::single(p.start.clone(), p.goal.clone());
    let run = (p.id.as_str(), name, seed);
    let (mut row, path) =
        plan_and_simplify(&mut si, planner.as_mut(), &problem, limit, &mut rng, run);
    let Some(path) = path else {
        return row;
    };
    // An independent re-check of the final path at the suite's resolution, with a fresh
    // checker so no state of the planning run can leak into it.
    let mut fresh = p.checker();
    let mut check = SpaceInfo::new(&p.space, &mut fresh);
    let ends_right = path.first() == Some(&p.start) && path.last() == Some(&p.goal);
    row.final_valid = i32::from(ends_right && check.path_valid(&path));
    row
}

fn check_states(p: &SuiteProblem, path: &PathBuf) -> ExitCode {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => return fail(format!("{}: {e}", path.display())),
    };
    let mut checker = p.checker();
    let si = SpaceInfo::new(&p.space, &mut checker);
    let dim = si.space.dim();
    drop(si);
    let mut out = std::io::stdout().lock();
    let mut ok = true;
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let s: Result<Vec<f64>, _> = line.split_whitespace().map(str::parse::<f64>).collect();
        let s = match s {
            Ok(s) if s.len() == dim => s,
            _ => {
                return fail(format!(
                    "{}:{}: expected {dim} numbers",
                    path.display(),
                    n + 1
                ));
            }
        };
        use ctask_motion::ValidityChecker;
        ok &= writeln!(out, "{}", u8::from(checker.is_valid(&s))).is_ok();
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        fail("cannot write the results")
    }
}
