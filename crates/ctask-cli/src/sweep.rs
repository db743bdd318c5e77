//! The table the experiments write (`experiment gates`, `experiment strategies`,
//! `experiment interleave`), and what is read back from it: `experiment merge`, the summary
//! on stderr and the plot.
//!
//! A table starts with a comment line holding the sweep's settings, then the header and one
//! row per trial and strategy (or traversal). The comment lets `merge` tell the kinds apart,
//! refuse shards of different sweeps and redraw the plot with the sweep's title and budgets;
//! the header tells the kind of a table written without it. Every kind's first two columns
//! are the trial (or world) and the strategy, which is all `merge` needs to order rows. In
//! the strategy comparisons an unsolved trial costs the largest budget + 1 iterations, as
//! the thesis counts it; in the interleaving comparison an unsolved trial has no execution
//! cost after planning and the statistics are over the solved trials.

use crate::experiment::fail;
use ctask_render::plot;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Which experiment wrote a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Gates,
    Strategies,
    Interleave,
}

impl Kind {
    const ALL: [Kind; 3] = [Kind::Gates, Kind::Strategies, Kind::Interleave];

    fn name(self) -> &'static str {
        match self {
            Kind::Gates => "gates",
            Kind::Strategies => "strategies",
            Kind::Interleave => "interleave",
        }
    }

    /// The column header: the first column numbers the world or the trial.
    pub fn header(self) -> &'static str {
        match self {
            Kind::Gates => "world\tstrategy\tsolved\titerations\twall_s",
            Kind::Strategies => "trial\tstrategy\tsolved\titerations\twall_s",
            Kind::Interleave => {
                "trial\ttraversal\tb\texec_cost\texec_after_plan\tplanning_iterations\tsolved"
            }
        }
    }

    fn from_header(line: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.header() == line)
    }
}

/// A sweep's settings, as its table's comment line holds them.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    pub kind: Kind,
    /// `key=value` settings in the order they are written; the shard is kept apart so that
    /// the shards of one sweep have equal settings.
    pub settings: Vec<(String, String)>,
    /// This table's part of the sweep, `(k, n)` with 1 ≤ k ≤ n.
    pub shard: (u64, u64),
}

const COMMENT: &str = "# ctask experiment ";

impl Sweep {
    pub fn new(kind: Kind, settings: &[(&str, String)], shard: (u64, u64)) -> Sweep {
        Sweep {
            kind,
            settings: settings
                .iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect(),
            shard,
        }
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.settings
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The comment line, tab-separated so that a file path with spaces survives.
    fn comment(&self) -> String {
        let mut line = format!("{COMMENT}{}", self.kind.name());
        for (k, v) in &self.settings {
            line.push_str(&format!("\t{k}={v}"));
        }
        line.push_str(&format!("\tshard={}/{}", self.shard.0, self.shard.1));
        line
    }

    fn parse(line: &str) -> Option<Sweep> {
        let mut fields = line.strip_prefix(COMMENT)?.split('\t');
        let name = fields.next()?;
        let kind = Kind::ALL.into_iter().find(|k| k.name() == name)?;
        let mut settings = Vec::new();
        let mut shard = None;
        for f in fields {
            let (k, v) = f.split_once('=')?;
            if k == "shard" {
                shard = Some(parse_shard(v)?);
            } else {
                settings.push((k.to_string(), v.to_string()));
            }
        }
        Some(Sweep {
            kind,
            settings,
            shard: shard?,
        })
    }

    /// The budgets at which the summary gives success rates, smallest first.
    pub fn budgets(&self) -> Vec<u64> {
        let list = self.get("budgets").or_else(|| self.get("budget"));
        list.map(|l| l.split(',').filter_map(|b| b.parse().ok()).collect())
            .unwrap_or_default()
    }

    /// The iteration limit of every trial: the largest budget.
    pub fn budget(&self) -> Option<u64> {
        self.budgets().into_iter().max()
    }

    /// The strategies (or traversals) in the sweep's order.
    fn strategies(&self) -> Vec<String> {
        self.get("strategies")
            .or_else(|| self.get("traversals"))
            .map(|l| l.split(',').map(String::from).collect())
            .unwrap_or_default()
    }

    /// The plot's title, naming what the sweep ran on.
    pub fn title(&self) -> String {
        let g = |k: &str| self.get(k).unwrap_or("?");
        match self.kind {
            Kind::Gates => format!(
                "Gate world: {} walls, {} worlds, c = {}, budget {}, seed {}",
                g("walls"),
                g("worlds"),
                g("step"),
                g("budget"),
                g("seed")
            ),
            Kind::Strategies => format!(
                "Task {} ({}): {} trials, focus {}, seed {}",
                g("task"),
                g("file"),
                g("trials"),
                g("focus"),
                g("seed")
            ),
            Kind::Interleave => format!(
                "Task {} ({}): {} trials, execution rate {} per iteration, seed {}",
                g("task"),
                g("file"),
                g("trials"),
                g("exec-rate"),
                g("seed")
            ),
        }
    }
}

/// Parses `K/N` with 1 ≤ K ≤ N.
pub fn parse_shard(s: &str) -> Option<(u64, u64)> {
    let (k, n) = s.split_once('/')?;
    let (k, n): (u64, u64) = (k.trim().parse().ok()?, n.trim().parse().ok()?);
    (n >= 1 && (1..=n).contains(&k)).then_some((k, n))
}

/// The `--shard` argument: the whole sweep when absent.
pub fn shard_arg(s: Option<&str>) -> Result<(u64, u64), String> {
    match s.map(parse_shard) {
        None => Ok((1, 1)),
        Some(Some(kn)) => Ok(kn),
        Some(None) => Err("--shard takes K/N with 1 ≤ K ≤ N".into()),
    }
}

/// The `--strategies` argument: a comma-separated list of policies, or `all` for every
/// policy there is.
pub fn strategies_arg(list: &str) -> Result<Vec<String>, String> {
    let names: Vec<String> = if list == "all" {
        ctask::POLICIES.iter().map(|s| s.to_string()).collect()
    } else {
        list.split(',').map(|s| s.trim().to_string()).collect()
    };
    if let Some(bad) = names
        .iter()
        .find(|n| !ctask::POLICIES.contains(&n.as_str()))
    {
        return Err(format!(
            "no policy `{bad}` (known: {})",
            ctask::POLICIES.join(", ")
        ));
    }
    Ok(names)
}

/// A row of a table: its trial (or world), its strategy (or traversal), and its text.
pub trait TableRow: Sized {
    fn index(&self) -> u64;
    fn strategy(&self) -> &str;
    /// The row as a line of the table, without the newline.
    fn line(&self) -> String;
    fn parse(line: &str) -> Option<Self>;
}

/// One trial of one strategy.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The world (gates) or trial (strategies) number.
    pub index: u64,
    pub strategy: String,
    pub solved: bool,
    pub iterations: u64,
    pub wall_s: f64,
}

fn parse_flag(s: &str) -> Option<bool> {
    match s {
        "1" => Some(true),
        "0" => Some(false),
        _ => None,
    }
}

impl TableRow for Row {
    fn index(&self) -> u64 {
        self.index
    }

    fn strategy(&self) -> &str {
        &self.strategy
    }

    fn line(&self) -> String {
        format!(
            "{}\t{}\t{}\t{}\t{:.6}",
            self.index,
            self.strategy,
            u8::from(self.solved),
            self.iterations,
            self.wall_s
        )
    }

    fn parse(line: &str) -> Option<Row> {
        let c: Vec<&str> = line.split('\t').collect();
        let [index, strategy, solved, iterations, wall_s] = c.as_slice() else {
            return None;
        };
        Some(Row {
            index: index.parse().ok()?,
            strategy: strategy.to_string(),
            solved: parse_flag(solved)?,
            iterations: iterations.parse().ok()?,
            wall_s: wall_s.parse().ok()?,
        })
    }
}

/// One trial of one traversal in the interleaving comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecRow {
    pub index: u64,
    pub traversal: String,
    /// The branching factor the traversal used: B for `expected:B`, the tree's final mean
    /// branching factor for `dynamic`, none for the others.
    pub b: Option<f64>,
    /// All the robot moved, during planning and after.
    pub exec_cost: f64,
    /// What following the plan cost once it was complete; none for an unsolved trial.
    pub exec_after_plan: Option<f64>,
    pub planning_iterations: u64,
    pub solved: bool,
}

/// A number that may be absent, written `-` then.
fn optional(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.6}"))
}

fn parse_optional(s: &str) -> Option<Option<f64>> {
    if s == "-" {
        return Some(None);
    }
    s.parse::<f64>().ok().filter(|v| v.is_finite()).map(Some)
}

impl TableRow for ExecRow {
    fn index(&self) -> u64 {
        self.index
    }

    fn strategy(&self) -> &str {
        &self.traversal
    }

    fn line(&self) -> String {
        format!(
            "{}\t{}\t{}\t{:.6}\t{}\t{}\t{}",
            self.index,
            self.traversal,
            optional(self.b),
            self.exec_cost,
            optional(self.exec_after_plan),
            self.planning_iterations,
            u8::from(self.solved)
        )
    }

    fn parse(line: &str) -> Option<ExecRow> {
        let c: Vec<&str> = line.split('\t').collect();
        let [index, traversal, b, cost, after, iterations, solved] = c.as_slice() else {
            return None;
        };
        Some(ExecRow {
            index: index.parse().ok()?,
            traversal: traversal.to_string(),
            b: parse_optional(b)?,
            exec_cost: parse_optional(cost)??,
            exec_after_plan: parse_optional(after)?,
            planning_iterations: iterations.parse().ok()?,
            solved: parse_flag(solved)?,
        })
    }
}

/// Writes the table, with the comment line when the settings are known.
pub fn write_rows<R: TableRow>(
    kind: Kind,
    sweep: Option<&Sweep>,
    rows: &[R],
    out: Option<&PathBuf>,
) -> Result<(), String> {
    let mut text = String::new();
    if let Some(s) = sweep {
        text.push_str(&s.comment());
        text.push('\n');
    }
    text.push_str(kind.header());
    text.push('\n');
    for r in rows {
        text.push_str(&r.line());
        text.push('\n');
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

#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Shard tables written by `ctask experiment gates`, `strategies` or `interleave` with
    /// `--shard`.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Draw the merged sweep's plot (SVG) here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// One table read back: its rows as lines, each with where it stands in the file, checked
/// against the kind's columns only when they are merged.
struct Table {
    kind: Kind,
    sweep: Option<Sweep>,
    rows: Vec<(String, String)>,
}

fn read_table(path: &Path) -> Result<Table, String> {
    let name = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read `{name}`: {e}"))?;
    let mut sweep = None;
    let mut kind = None;
    let mut rows = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let at = || format!("{name}:{}", ln + 1);
        if line.is_empty() {
            continue;
        }
        if line.starts_with('#') {
            if sweep.is_some() || kind.is_some() {
                return Err(format!("{}: a second comment line", at()));
            }
            let s = Sweep::parse(line)
                .ok_or_else(|| format!("{}: not the settings of a ctask sweep", at()))?;
            sweep = Some(s);
            continue;
        }
        if kind.is_none() {
            let k = Kind::from_header(line).ok_or_else(|| {
                let headers: Vec<String> = Kind::ALL
                    .iter()
                    .map(|k| format!("`{}`", k.header()))
                    .collect();
                format!("{}: expected the header {}", at(), headers.join(" or "))
            })?;
            if sweep.as_ref().is_some_and(|s| s.kind != k) {
                return Err(format!(
                    "{}: the header does not match the settings' kind",
                    at()
                ));
            }
            kind = Some(k);
            continue;
        }
        rows.push((at(), line.to_string()));
    }
    let kind = kind.ok_or_else(|| format!("`{name}` holds no table header"))?;
    Ok(Table { kind, sweep, rows })
}

/// Joins shard tables into the table, summary and plot one machine would have written.
pub fn merge(a: MergeArgs) -> ExitCode {
    match merge_files(&a) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}

fn merge_files(a: &MergeArgs) -> Result<(), String> {
    let tables = a
        .files
        .iter()
        .map(|f| read_table(f))
        .collect::<Result<Vec<Table>, String>>()?;
    let kind = tables[0].kind;
    let first = tables[0].sweep.clone();
    let mut shards = Vec::new();
    for (t, f) in tables.iter().zip(&a.files) {
        let name = f.display();
        if t.kind != kind {
            return Err(format!(
                "`{name}` is a {} table, `{}` a {} table",
                t.kind.name(),
                a.files[0].display(),
                kind.name()
            ));
        }
        match (&t.sweep, &first) {
            (Some(s), Some(f0)) if s.settings == f0.settings && s.shard.1 == f0.shard.1 => {
                shards.push(s.shard.0);
            }
            (None, None) => {}
            _ => {
                return Err(format!(
                    "`{name}` is not a shard of the sweep `{}` is a shard of (their settings differ)",
                    a.files[0].display()
                ));
            }
        }
    }
    let whole = match first {
        Some(s) => {
            let n = s.shard.1;
            shards.sort_unstable();
            if let Some(w) = shards.windows(2).find(|w| w[0] == w[1]) {
                return Err(format!("shard {}/{n} is given twice", w[0]));
            }
            if let Some(k) = (1..=n).find(|k| !shards.contains(k)) {
                return Err(format!("shard {k}/{n} is missing"));
            }
            Some(Sweep { shard: (1, 1), ..s })
        }
        None => None,
    };
    let lines: Vec<(String, String)> = tables.into_iter().flat_map(|t| t.rows).collect();
    match kind {
        Kind::Gates | Kind::Strategies => {
            let rows = merged::<Row>(kind, whole.as_ref(), lines, a)?;
            report(kind, whole.as_ref(), &rows, a.plot.as_deref())
        }
        Kind::Interleave => {
            let rows = merged::<ExecRow>(kind, whole.as_ref(), lines, a)?;
            report_execution(whole.as_ref(), &rows, a.plot.as_deref())
        }
    }
}

/// The shards' rows read as `kind`'s, in the order one machine writes them, and written.
fn merged<R: TableRow>(
    kind: Kind,
    whole: Option<&Sweep>,
    lines: Vec<(String, String)>,
    a: &MergeArgs,
) -> Result<Vec<R>, String> {
    let mut rows = lines
        .iter()
        .map(|(at, line)| {
            R::parse(line).ok_or_else(|| format!("{at}: not a row of {}", kind.header()))
        })
        .collect::<Result<Vec<R>, String>>()?;
    // One machine writes trial by trial, each trial's strategies in the sweep's order,
    // which is the order the settings list, or else the order any shard's first trial
    // shows them in.
    let mut order = whole.map(Sweep::strategies).unwrap_or_default();
    for r in &rows {
        if !order.iter().any(|o| o == r.strategy()) {
            order.push(r.strategy().to_string());
        }
    }
    let rank = |s: &str| order.iter().position(|o| o == s).unwrap_or(usize::MAX);
    rows.sort_by_key(|r| (r.index(), rank(r.strategy())));
    write_rows(kind, whole, &rows, a.out.as_ref())?;
    Ok(rows)
}

/// The summary on stderr and, when asked for, the plot.
pub fn report(
    kind: Kind,
    sweep: Option<&Sweep>,
    rows: &[Row],
    plot_to: Option<&Path>,
) -> Result<(), String> {
    let budget = sweep.and_then(Sweep::budget);
    let sums = summaries(rows, budget);
    summary(&sums);
    if kind == Kind::Strategies
        && let Some(s) = sweep
    {
        success_table(&sums, &s.budgets());
    }
    if let Some(path) = plot_to {
        // Without the settings, the longest trial bounds the budget axis.
        let budget = budget.unwrap_or_else(|| rows.iter().map(|r| r.iterations).max().unwrap_or(1));
        let title = sweep.map_or_else(|| format!("ctask experiment {}", kind.name()), Sweep::title);
        let figure = plot::Figure {
            title,
            budget,
            series: sums
                .iter()
                .map(|s| plot::Series {
                    name: s.name.clone(),
                    success: s.success_curve(budget),
                    mean: s.mean,
                    sigma: s.sigma,
                })
                .collect(),
        };
        crate::picture::write_svg(path, plot::strategies(&figure))?;
    }
    Ok(())
}

/// What every sweep over one task of a `.ctask` file takes.
#[derive(clap::Args, Debug)]
pub struct TaskSweepArgs {
    /// The `.ctask` file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The task to run (default: the first task of FILE itself, not of its imports).
    #[arg(long)]
    pub task: Option<String>,
    /// Trials per strategy or traversal.
    #[arg(long, default_value_t = 30)]
    pub trials: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Seconds of wall-clock time a trial may take before it stops unsolved, so that one
    /// stuck trial cannot hold up the sweep. A run it stops is the one result that depends
    /// on the machine; the summary counts such runs.
    #[arg(long, default_value_t = 120.0, value_name = "S")]
    pub time_limit: f64,
    /// Run the K-th of N parts of the sweep (1-based): the trials i with i mod N = K − 1.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Where to write the rows (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

impl TaskSweepArgs {
    /// The shard `(k, n)` once the counts and limits are checked, or what is wrong.
    pub fn check(&self) -> Result<(u64, u64), String> {
        let kn = shard_arg(self.shard.as_deref())?;
        if self.trials == 0 {
            return Err("--trials must be at least 1".into());
        }
        if !(self.time_limit.is_finite() && self.time_limit > 0.0) {
            return Err("--time-limit must be a positive number of seconds".into());
        }
        Ok(kn)
    }

    /// Runs `run(trial, seed, name)` for every trial of the shard `(k, n)` and every name,
    /// on rayon's threads, trial i's seed derived from the sweep seed and i alone (as the
    /// gate sweep derives its worlds'), so every name sees the same seeds and the rows,
    /// in trial then name order, do not depend on the thread count. The first failure is
    /// rendered and becomes the exit.
    pub fn run_trials<R: Send>(
        &self,
        (k, n): (u64, u64),
        names: &[String],
        program: &ctask::Program,
        run: impl Fn(u64, u64, &String) -> Result<R, ctask::Diagnostic> + Sync,
    ) -> Result<Vec<R>, ExitCode> {
        use rayon::prelude::*;
        let pairs: Vec<(u64, &String)> = (0..self.trials)
            .filter(|i| i % n == k - 1)
            .flat_map(|i| names.iter().map(move |s| (i, s)))
            .collect();
        let results: Vec<Result<R, ctask::Diagnostic>> = pairs
            .par_iter()
            .map(|&(i, name)| run(i, ctask_gates::world_seed(self.seed, i), name))
            .collect();
        results
            .into_iter()
            .collect::<Result<Vec<R>, _>>()
            .map_err(|d| {
                crate::render_to_stderr(&program.sources, &[d]);
                ExitCode::from(1)
            })
    }

    /// The settings line of a sweep of `kind` over `task`: the file, the task and the
    /// trials, then `names` (what the sweep compares), the seed, `options`, and the time
    /// limit.
    pub fn settings(
        &self,
        kind: Kind,
        task: String,
        names: &[(&str, String)],
        options: &[(&str, String)],
        shard: (u64, u64),
    ) -> Sweep {
        let mut s = vec![
            ("file", self.file.display().to_string()),
            ("task", task),
            ("trials", self.trials.to_string()),
        ];
        s.extend(names.iter().cloned());
        s.push(("seed", self.seed.to_string()));
        s.extend(options.iter().cloned());
        s.push(("time-limit", self.time_limit.to_string()));
        Sweep::new(kind, &s, shard)
    }

    /// The checked program and the name of the task to sweep, or the exit already
    /// reported.
    pub fn open(&self) -> Result<(ctask::Program, String), ExitCode> {
        let path = self.file.display().to_string();
        let program = crate::open_program(&self.file, 1)?;
        match crate::resolve_task(&program, &path, self.task.as_deref()) {
            Ok(t) => Ok((program, t)),
            Err(e) => Err(fail(e)),
        }
    }
}

/// A strategy's results: the solved trials' iterations and the cost statistics.
struct Summary {
    name: String,
    n: usize,
    /// Iterations of the solved trials, smallest first.
    solved_at: Vec<u64>,
    mean: f64,
    sigma: f64,
    median: f64,
    p90: f64,
    /// Iterations per second of wall-clock time over all the strategy's trials.
    rate: f64,
}

impl Summary {
    /// The share of trials solved within `b` iterations.
    fn success_rate(&self, b: u64) -> f64 {
        let within = self.solved_at.partition_point(|&i| i <= b);
        within as f64 / self.n.max(1) as f64
    }

    /// The success rate against the budget from 1 to `budget`, as the corners of a step
    /// function.
    fn success_curve(&self, budget: u64) -> Vec<(f64, f64)> {
        let mut pts = vec![(1.0, self.success_rate(1))];
        for &i in self.solved_at.iter().filter(|&&i| i > 1 && i <= budget) {
            let x = i as f64;
            pts.push((x, self.success_rate(i - 1)));
            pts.push((x, self.success_rate(i)));
        }
        pts.push((budget.max(1) as f64, self.success_rate(budget)));
        pts.dedup();
        pts
    }
}

/// The strategies in the order their first rows show them.
fn summaries(rows: &[Row], budget: Option<u64>) -> Vec<Summary> {
    let mut order: Vec<&str> = Vec::new();
    for r in rows {
        if !order.contains(&r.strategy.as_str()) {
            order.push(&r.strategy);
        }
    }
    order
        .iter()
        .map(|name| {
            let mine: Vec<&Row> = rows.iter().filter(|r| r.strategy == *name).collect();
            summarize(name, &mine, budget)
        })
        .collect()
}

fn summarize(name: &str, rows: &[&Row], budget: Option<u64>) -> Summary {
    // An unsolved trial counts as budget + 1, as the thesis has it; a table without its
    // settings does not say the budget, and a trial that stopped there ran budget iterations.
    let mut cost: Vec<f64> = rows
        .iter()
        .map(|r| match (r.solved, budget) {
            (true, _) => r.iterations as f64,
            (false, Some(b)) => b as f64 + 1.0,
            (false, None) => r.iterations as f64 + 1.0,
        })
        .collect();
    let stats = Stats::of(&mut cost);
    let mut solved_at: Vec<u64> = rows
        .iter()
        .filter(|r| r.solved)
        .map(|r| r.iterations)
        .collect();
    solved_at.sort_unstable();
    let (iterations, seconds) = rows
        .iter()
        .fold((0u64, 0.0), |(i, s), r| (i + r.iterations, s + r.wall_s));
    Summary {
        rate: if seconds > 0.0 {
            iterations as f64 / seconds
        } else {
            0.0
        },
        name: name.into(),
        n: stats.n,
        solved_at,
        mean: stats.mean,
        sigma: stats.sigma,
        median: stats.median,
        p90: stats.p90,
    }
}

/// The sample statistics the summaries give.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Stats {
    n: usize,
    mean: f64,
    /// The sample standard deviation (n − 1 in the denominator).
    sigma: f64,
    median: f64,
    p90: f64,
}

impl Stats {
    /// The statistics of `values`, which it sorts; all zero for none.
    fn of(values: &mut [f64]) -> Stats {
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n.max(1) as f64;
        let var = if n > 1 {
            values.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        // Nearest-rank quantiles.
        let q = |p: f64| {
            if n == 0 {
                0.0
            } else {
                values[((p * n as f64).ceil() as usize).clamp(1, n) - 1]
            }
        };
        let median = if n == 0 {
            0.0
        } else if n % 2 == 1 {
            values[n / 2]
        } else {
            (values[n / 2 - 1] + values[n / 2]) / 2.0
        };
        Stats {
            n,
            mean,
            sigma: var.sqrt(),
            median,
            p90: q(0.9),
        }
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

/// Mean, σ, median and p90 per strategy and a two-sample z-test between every pair.
fn summary(sums: &[Summary]) {
    let mut e = std::io::stderr().lock();
    let _ = writeln!(
        e,
        "{:<14} {:>6} {:>7} {:>10} {:>10} {:>8} {:>8} {:>14}",
        "strategy", "trials", "solved", "mean", "sigma", "median", "p90", "iterations/s"
    );
    for s in sums {
        let _ = writeln!(
            e,
            "{:<14} {:>6} {:>7} {:>10.1} {:>10.1} {:>8.1} {:>8.1} {:>14.0}",
            s.name,
            s.n,
            s.solved_at.len(),
            s.mean,
            s.sigma,
            s.median,
            s.p90,
            s.rate
        );
    }
    let tested: Vec<(&str, Stats)> = sums
        .iter()
        .map(|s| {
            let st = Stats {
                n: s.n,
                mean: s.mean,
                sigma: s.sigma,
                median: s.median,
                p90: s.p90,
            };
            (s.name.as_str(), st)
        })
        .collect();
    z_tests(&mut e, &tested);
}

/// A two-sample z-test of the means between every pair.
fn z_tests(e: &mut impl Write, sums: &[(&str, Stats)]) {
    for (i, (an, a)) in sums.iter().enumerate() {
        for (bn, b) in &sums[i + 1..] {
            let se =
                (a.sigma.powi(2) / a.n.max(1) as f64 + b.sigma.powi(2) / b.n.max(1) as f64).sqrt();
            let z = if se > 0.0 {
                (a.mean - b.mean) / se
            } else {
                0.0
            };
            let p = erfc(z.abs() / std::f64::consts::SQRT_2);
            let _ = writeln!(e, "z-test {an} vs {bn}: z = {z:.2}, p = {p:.2e}");
        }
    }
}

/// The traversals in the order their first rows show them, each with its rows.
fn by_traversal(rows: &[ExecRow]) -> Vec<(&str, Vec<&ExecRow>)> {
    let mut groups: Vec<(&str, Vec<&ExecRow>)> = Vec::new();
    for r in rows {
        match groups.iter_mut().find(|(n, _)| *n == r.traversal) {
            Some((_, g)) => g.push(r),
            None => groups.push((&r.traversal, vec![r])),
        }
    }
    groups
}

/// The interleaving comparison's summary on stderr and, when asked for, its plot: per
/// traversal the execution cost after planning over the solved trials (mean, σ, median),
/// the whole cost moved, the planning iterations and the mean branching factor, then a
/// z-test of the cost after planning between every pair.
pub fn report_execution(
    sweep: Option<&Sweep>,
    rows: &[ExecRow],
    plot_to: Option<&Path>,
) -> Result<(), String> {
    let groups = by_traversal(rows);
    let mut e = std::io::stderr().lock();
    let _ = writeln!(
        e,
        "{:<14} {:>6} {:>7} {:>10} {:>8} {:>8} {:>10} {:>10} {:>7}",
        "traversal",
        "trials",
        "solved",
        "after mean",
        "sigma",
        "median",
        "exec mean",
        "iter mean",
        "b mean"
    );
    let mut tested = Vec::new();
    let mut series = Vec::new();
    for (name, g) in &groups {
        let mut after: Vec<f64> = g.iter().filter_map(|r| r.exec_after_plan).collect();
        let st = Stats::of(&mut after);
        let mean = |v: &mut dyn Iterator<Item = f64>| {
            let (sum, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
            (n > 0).then(|| sum / n as f64)
        };
        let cost = mean(&mut g.iter().map(|r| r.exec_cost)).unwrap_or(0.0);
        let iterations = mean(&mut g.iter().map(|r| r.planning_iterations as f64)).unwrap_or(0.0);
        let b = mean(&mut g.iter().filter_map(|r| r.b))
            .map_or_else(|| "-".to_string(), |b| format!("{b:.3}"));
        let _ = writeln!(
            e,
            "{:<14} {:>6} {:>7} {:>10.2} {:>8.2} {:>8.2} {:>10.2} {:>10.1} {:>7}",
            name,
            g.len(),
            g.iter().filter(|r| r.solved).count(),
            st.mean,
            st.sigma,
            st.median,
            cost,
            iterations,
            b
        );
        tested.push((*name, st));
        series.push(plot::Sample {
            name: name.to_string(),
            values: after,
        });
    }
    z_tests(&mut e, &tested);
    drop(e);
    if let Some(path) = plot_to {
        let title = sweep.map_or_else(|| "ctask experiment interleave".to_string(), Sweep::title);
        crate::picture::write_svg(
            path,
            plot::distributions(&plot::Distributions { title, series }),
        )?;
    }
    Ok(())
}

/// The success rate per budget and strategy.
fn success_table(sums: &[Summary], budgets: &[u64]) {
    let mut e = std::io::stderr().lock();
    let mut head = format!("{:<14}", "success within");
    for b in budgets {
        head.push_str(&format!(" {:>8}", b));
    }
    let _ = writeln!(e, "{head}");
    for s in sums {
        let mut line = format!("{:<14}", s.name);
        for &b in budgets {
            line.push_str(&format!(" {:>8.2}", s.success_rate(b)));
        }
        let _ = writeln!(e, "{line}");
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
        assert_eq!(parse_shard("2/3"), Some((2, 3)));
        assert_eq!(parse_shard("0/3"), None);
        assert_eq!(parse_shard("4/3"), None);
        assert_eq!(parse_shard("x"), None);
    }

    #[test]
    fn settings_survive_the_comment_line() {
        let s = Sweep::new(
            Kind::Strategies,
            &[
                ("file", "my tasks/a.ctask".into()),
                ("budgets", "10,100".into()),
            ],
            (2, 3),
        );
        assert_eq!(Sweep::parse(&s.comment()), Some(s.clone()));
        assert_eq!(s.budgets(), vec![10, 100]);
        assert_eq!(s.budget(), Some(100));
    }

    fn row(strategy: &str, solved: bool, iterations: u64) -> Row {
        Row {
            index: 0,
            strategy: strategy.into(),
            solved,
            iterations,
            wall_s: 0.0,
        }
    }

    #[test]
    fn success_counts_trials_solved_within_the_budget() {
        let rows = [row("a", true, 5), row("a", true, 50), row("a", false, 80)];
        let refs: Vec<&Row> = rows.iter().collect();
        let s = summarize("a", &refs, Some(100));
        assert_eq!(s.success_rate(4), 0.0);
        assert!((s.success_rate(5) - 1.0 / 3.0).abs() < 1e-12);
        assert!((s.success_rate(100) - 2.0 / 3.0).abs() < 1e-12);
        // The unsolved trial stopped early (a time limit) and still costs budget + 1.
        assert!((s.mean - (5.0 + 50.0 + 101.0) / 3.0).abs() < 1e-9);
        assert_eq!(
            s.success_curve(100),
            vec![
                (1.0, 0.0),
                (5.0, 0.0),
                (5.0, 1.0 / 3.0),
                (50.0, 1.0 / 3.0),
                (50.0, 2.0 / 3.0),
                (100.0, 2.0 / 3.0)
            ]
        );
    }
}
