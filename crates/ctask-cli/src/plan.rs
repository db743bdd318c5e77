//! `ctask plan`: parse, check, ground and solve a PDDL domain and problem, or validate a plan.

use crate::Format;
use crate::render::diagnostics_json;
use ctask_strips::{
    Budget, CostModel, Exhausted, GroundConfig, GroundError, GroundTask, HeuristicKind, LiftedTask,
    OpId, Outcome, PlanStep, PlannerConfig, SearchKind,
};
use ctask_syntax::{Diagnostic, SourceMap, Span, has_errors};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// The PDDL domain file.
    domain: PathBuf,
    /// The PDDL problem file.
    problem: PathBuf,
    /// Search algorithm: lazy-gbfs, eager-gbfs, astar, wastar-W.
    #[arg(long, default_value = "lazy-gbfs")]
    search: SearchKind,
    /// Heuristic: ff, add, max, blind, goal-count, lm (landmark counting), ff+lm (both,
    /// alternated by lazy search as in LAMA's first search; the default).
    #[arg(long, default_value = "ff+lm")]
    heuristic: HeuristicKind,
    /// How the heuristic counts operator costs: real, one, plus-one (default: one for
    /// greedy searches, real for A* and weighted A*).
    #[arg(long, value_name = "MODEL")]
    costs: Option<CostModel>,
    /// After the first plan, keep searching for cheaper ones until the time limit (or until
    /// one is proved the cheapest), printing each.
    #[arg(long)]
    anytime: bool,
    /// Time limit in seconds for grounding and search together.
    #[arg(long, value_name = "S")]
    timeout: Option<f64>,
    /// Stop the search after this many expansions.
    #[arg(long, value_name = "N")]
    max_expansions: Option<u64>,
    /// Also write the plan, in IPC format, to this file.
    #[arg(long, value_name = "FILE")]
    plan_file: Option<PathBuf>,
    /// Check the plan in this file instead of planning.
    #[arg(long, value_name = "PLANFILE", conflicts_with = "plan_file")]
    validate: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Exit codes of `ctask plan`.
const SOLVED: u8 = 0;
const INPUT_ERROR: u8 = 1;
const UNSOLVABLE: u8 = 2;
const BUDGET: u8 = 3;

struct Report<'a> {
    args: &'a PlanArgs,
    sources: SourceMap,
    diags: Vec<Diagnostic>,
}

impl Report<'_> {
    fn emit_diagnostics(&self) {
        if self.args.format == Format::Text && !self.diags.is_empty() {
            crate::render_to_stderr(&self.sources, &self.diags);
        }
    }

    /// Ends the command with an input error (diagnostics already collected).
    fn input_error(&self) -> ExitCode {
        self.emit_diagnostics();
        if self.args.format == Format::Json {
            let v = json!({"status": "error", "diagnostics": diagnostics_json(&self.sources, &self.diags)});
            println!("{v}");
        }
        ExitCode::from(INPUT_ERROR)
    }
}

fn read(path: &PathBuf) -> Result<Vec<u8>, String> {
    ctask_syntax::read_source(path, false)
        .map_err(|e| format!("cannot read `{}`: {e}", path.display()))
}

pub fn run(args: PlanArgs) -> ExitCode {
    let start = Instant::now();
    let deadline = args.timeout.and_then(|s| {
        if s.is_finite() && s >= 0.0 {
            start.checked_add(Duration::from_secs_f64(s.min(1e9)))
        } else {
            None
        }
    });
    if args.timeout.is_some_and(|s| !s.is_finite() || s < 0.0) {
        eprintln!("error: --timeout must be a non-negative number of seconds");
        return ExitCode::from(INPUT_ERROR);
    }
    let mut rep = Report {
        args: &args,
        sources: SourceMap::new(),
        diags: Vec::new(),
    };
    let (domain, problem) = match (read(&args.domain), read(&args.problem)) {
        (Ok(d), Ok(p)) => (d, p),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {e}");
            if args.format == Format::Json {
                println!(
                    "{}",
                    json!({"status": "error", "message": e, "diagnostics": []})
                );
            }
            return ExitCode::from(INPUT_ERROR);
        }
    };
    let dpath = args.domain.display().to_string();
    let ppath = args.problem.display().to_string();
    let (task, diags) =
        ctask_check::pddl::load_task(&mut rep.sources, (&dpath, &domain), (&ppath, &problem));
    rep.diags = diags;
    // Checks run in passes; the reader wants the findings in source order.
    rep.diags.sort_by_key(|d| (d.span.file, d.span.start));
    let Some(task) = task.filter(|_| !has_errors(&rep.diags)) else {
        return rep.input_error();
    };
    if let Some(plan_path) = &args.validate {
        return validate_file(rep, &task, plan_path);
    }
    rep.emit_diagnostics();
    let parse_time = start.elapsed();
    solve(&args, &rep, &task, deadline, parse_time)
}

fn validate_file(mut rep: Report<'_>, task: &LiftedTask, plan_path: &PathBuf) -> ExitCode {
    let bytes = match read(plan_path) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(INPUT_ERROR);
        }
    };
    let (file, bad) = rep
        .sources
        .add_bytes(plan_path.display().to_string(), &bytes);
    if let Some(d) = bad {
        rep.diags.push(d);
        return rep.input_error();
    }
    let text = rep.sources.get(file).text.clone();
    let (steps, diags) = ctask_check::pddl::parse_plan(file, &text, task);
    rep.diags.extend(diags);
    let Some(steps) = steps.filter(|_| !has_errors(&rep.diags)) else {
        return rep.input_error();
    };
    let spans = step_spans(file, &text);
    match ctask_strips::validate(task, &steps) {
        Ok(_) => {
            rep.emit_diagnostics();
            // A valid plan's steps all have a defined cost.
            let cost = ctask_strips::plan_cost(task, &steps).unwrap_or(0);
            if rep.args.format == Format::Json {
                println!(
                    "{}",
                    json!({"status": "valid", "steps": steps.len(), "cost": cost, "diagnostics": diagnostics_json(&rep.sources, &rep.diags)})
                );
            } else {
                println!(
                    "plan valid: {} steps, cost {cost}, goal reached",
                    steps.len()
                );
            }
            ExitCode::from(SOLVED)
        }
        Err(e) => {
            let span = match &e {
                ctask_strips::PlanError::BadStep { step, .. }
                | ctask_strips::PlanError::NotApplicable { step, .. }
                | ctask_strips::PlanError::TooLarge { step } => {
                    spans.get(*step).copied().unwrap_or(Span::new(file, 0, 0))
                }
                ctask_strips::PlanError::GoalNotReached { .. } => {
                    spans.last().map_or(Span::new(file, 0, 0), |s| {
                        Span::new(file, s.end as usize, s.end as usize)
                    })
                }
            };
            rep.diags.push(Diagnostic::error(
                "V0001",
                format!("invalid plan: {e}"),
                span,
            ));
            rep.input_error()
        }
    }
}

/// Reports a plan an anytime search found, cheaper than all before it: in text, the plan
/// and its cost on standard output at once; in the plan file, which always holds the best
/// plan so far. Returns its record for the JSON report. A plan that does not validate is
/// reported as such and not written (it is a bug; the final plan is checked again).
fn improved_plan(
    args: &PlanArgs,
    task: &LiftedTask,
    ground: &GroundTask,
    ops: &[OpId],
    cost: u64,
    at: Duration,
) -> serde_json::Value {
    let steps: Vec<PlanStep> = ops.iter().map(|o| ground.op(*o).step()).collect();
    let valid = !matches!(
        ctask_strips::validate(task, &steps),
        Err(e) if !matches!(e, ctask_strips::PlanError::TooLarge { .. })
    );
    let lines: Vec<String> = steps.iter().map(|s| s.display(task).to_string()).collect();
    if valid {
        if args.format == Format::Text {
            let mut out = std::io::stdout().lock();
            for l in &lines {
                let _ = writeln!(out, "{l}");
            }
            let _ = writeln!(out, "; cost = {cost}");
            let _ = out.flush();
            eprintln!(
                "ctask plan: plan of cost {cost}, {} steps, after {:.4} s",
                lines.len(),
                at.as_secs_f64()
            );
        }
        if let Some(path) = &args.plan_file {
            let _ = std::fs::write(path, format!("{}\n; cost = {cost}\n", lines.join("\n")));
        }
    } else {
        eprintln!("ctask plan: internal error: a plan of cost {cost} found does not validate");
    }
    json!({"cost": cost, "steps": lines.len(), "time_s": at.as_secs_f64(), "valid": valid})
}

/// The span of every `( … )` step in a plan file, skipping `;` comments.
fn step_spans(file: ctask_syntax::FileId, text: &str) -> Vec<Span> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split(';').next().unwrap_or("");
        let mut rest = code;
        let mut base = offset;
        while let Some(open) = rest.find('(') {
            let close = rest[open..].find(')').map_or(rest.len(), |c| open + c + 1);
            out.push(Span::new(file, base + open, base + close));
            base += close;
            rest = &rest[close..];
        }
        offset += line.len();
    }
    out
}

fn solve(
    args: &PlanArgs,
    rep: &Report<'_>,
    task: &LiftedTask,
    deadline: Option<Instant>,
    parse_time: Duration,
) -> ExitCode {
    let gconfig = GroundConfig {
        deadline,
        ..GroundConfig::default()
    };
    let (ground, gstats) = match ctask_strips::ground(task, &gconfig) {
        Ok(g) => g,
        Err(e) => {
            let why = match e {
                GroundError::Timeout => "time",
                GroundError::TooLarge(_) => "memory",
            };
            eprintln!("ctask plan: budget exhausted while grounding: {e}");
            if args.format == Format::Json {
                println!(
                    "{}",
                    json!({"status": "budget_exhausted", "reason": why, "message": e.to_string(), "plan": [], "diagnostics": diagnostics_json(&rep.sources, &rep.diags)})
                );
            }
            return ExitCode::from(BUDGET);
        }
    };
    let budget = Budget {
        deadline,
        max_expansions: args.max_expansions,
        cancel: None,
    };
    let config = PlannerConfig {
        search: args.search,
        heuristic: args.heuristic,
        costs: args.costs,
    };
    let mut improvements = Vec::new();
    let search_start = Instant::now();
    let (outcome, sstats) = if args.anytime {
        let mut report = |ops: &[OpId], cost: u64| {
            let at = parse_time + gstats.total + search_start.elapsed();
            improvements.push(improved_plan(args, task, &ground, ops, cost, at));
        };
        let (done, stats) = ctask_strips::anytime_plan(
            &ground,
            &ground.init,
            &ground.goal,
            config,
            &budget,
            &mut report,
        );
        (done.outcome, stats)
    } else {
        ctask_strips::plan(&ground, &ground.init, &ground.goal, config, &budget)
    };
    let total = parse_time + gstats.total + sstats.time;
    let steps: Vec<PlanStep> = match &outcome {
        Outcome::Solved(ops) => ops.iter().map(|o| ground.op(*o).step()).collect(),
        _ => Vec::new(),
    };
    let cost: u64 = match &outcome {
        Outcome::Solved(ops) => ops.iter().map(|o| u64::from(ground.op(*o).cost)).sum(),
        _ => 0,
    };
    if let Outcome::Solved(_) = outcome {
        // The plan is re-checked on the lifted task by the independent validator, unless
        // replaying it is past the validator's budget (a plan that does not validate is a
        // bug; one too large to replay is not).
        match ctask_strips::validate(task, &steps) {
            Ok(_) => {}
            Err(e @ ctask_strips::PlanError::TooLarge { .. }) => {
                eprintln!("note: the plan found is not re-checked: {e}");
            }
            Err(e) => {
                eprintln!("ctask plan: internal error: the plan found does not validate: {e}");
                return ExitCode::from(70);
            }
        }
        // The cost the search summed over ground operators, against the lifted task's.
        if ctask_strips::plan_cost(task, &steps) != Some(cost) {
            eprintln!(
                "ctask plan: internal error: the plan's cost {cost} is not what the task gives its steps"
            );
            return ExitCode::from(70);
        }
    }
    let cost_kind = if task.metric {
        "general cost"
    } else {
        "unit cost"
    };
    let lines: Vec<String> = steps.iter().map(|s| s.display(task).to_string()).collect();
    let printed = args.anytime && args.format == Format::Text;
    let (status, code) = match outcome {
        Outcome::Solved(_) => ("solved", SOLVED),
        Outcome::Unsolvable => ("unsolvable", UNSOLVABLE),
        Outcome::Exhausted(_) => ("budget_exhausted", BUDGET),
    };
    if let (Some(path), Outcome::Solved(_)) = (&args.plan_file, &outcome) {
        let mut text = lines.join("\n");
        text.push_str(&format!("\n; cost = {cost} ({cost_kind})\n"));
        if let Err(e) = std::fs::write(path, text) {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            return ExitCode::from(INPUT_ERROR);
        }
    }
    let reason = match outcome {
        Outcome::Exhausted(Exhausted::Time) => Some("time"),
        Outcome::Exhausted(Exhausted::Expansions) => Some("expansions"),
        Outcome::Exhausted(Exhausted::Cancelled) => Some("cancelled"),
        Outcome::Exhausted(Exhausted::Memory) => Some("memory"),
        _ => None,
    };
    let secs = |d: Duration| (d.as_secs_f64() * 1e6).round() / 1e6;
    match args.format {
        Format::Json => {
            let v = json!({
                "status": status,
                "reason": reason,
                "search": args.search.to_string(),
                "heuristic": args.heuristic.to_string(),
                "plan": lines,
                "cost": if status == "solved" { Some(cost) } else { None },
                "improvements": if args.anytime { Some(&improvements) } else { None },
                "stats": {
                    "facts": gstats.facts,
                    "operators": gstats.operators,
                    "ground_bytes": gstats.bytes,
                    "expanded": sstats.expanded,
                    "evaluated": sstats.evaluated,
                    "generated": sstats.generated,
                    "dead_ends": sstats.dead_ends,
                    "parse_time_s": secs(parse_time),
                    "ground_time_s": secs(gstats.total),
                    "search_time_s": secs(sstats.time),
                    "total_time_s": secs(total),
                },
                "diagnostics": diagnostics_json(&rep.sources, &rep.diags),
            });
            println!("{v}");
        }
        Format::Text => {
            let mut out = std::io::stdout().lock();
            // An anytime search printed every plan as it found it.
            for l in lines.iter().filter(|_| !printed) {
                let _ = writeln!(out, "{l}");
            }
            if status == "solved" && !printed {
                let _ = writeln!(out, "; cost = {cost} ({cost_kind})");
            }
            let mut err = std::io::stderr().lock();
            let what = match (status, reason) {
                ("solved", _) => format!("solved, {} steps, cost {cost}", lines.len()),
                ("unsolvable", _) => {
                    "proved unsolvable: the search space holds no path to the goal".to_string()
                }
                (_, Some(r)) => format!("budget exhausted ({r})"),
                _ => status.to_string(),
            };
            let _ = writeln!(
                err,
                "ctask plan: {what} [{} + {}]",
                args.search, args.heuristic
            );
            let _ = writeln!(
                err,
                "  facts {:>9}   operators {:>9}",
                gstats.facts, gstats.operators
            );
            let _ = writeln!(
                err,
                "  expanded {:>6}   evaluated {:>9}   generated {:>9}",
                sstats.expanded, sstats.evaluated, sstats.generated
            );
            let _ = writeln!(
                err,
                "  parse {:.4} s   ground {:.4} s   search {:.4} s   total {:.4} s",
                parse_time.as_secs_f64(),
                gstats.total.as_secs_f64(),
                sstats.time.as_secs_f64(),
                total.as_secs_f64()
            );
        }
    }
    ExitCode::from(code)
}
