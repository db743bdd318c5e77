//! `ctask experiment scaling-plot TSV --plot F.svg`: the plot of a scaling sweep's table
//! (`bench/run/scaling.py` writes it: one row per run, with the columns `n`, `solved` and
//! `planning_s`, and optionally `path_glasses`), drawn by ctask-render.

use ctask_render::plot::{Run, Scaling};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct ScalingArgs {
    /// The table: tab-separated, a header line, one row per run.
    #[arg(value_name = "TSV")]
    table: PathBuf,
    /// Where to write the plot (SVG).
    #[arg(long, value_name = "F.svg")]
    plot: PathBuf,
    /// The plot's title (default: names the table-clearing sweep and its seeds).
    #[arg(long)]
    title: Option<String>,
}

/// The most bytes of table read: a sweep of thousands of runs is a few hundred kilobytes.
const MAX_TABLE_BYTES: usize = 16 << 20;

pub fn run(args: ScalingArgs) -> ExitCode {
    match plot(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn plot(args: &ScalingArgs) -> Result<(), String> {
    let name = args.table.display();
    let bytes = ctask_syntax::read_bounded(&args.table, MAX_TABLE_BYTES, false)
        .map_err(|e| format!("cannot read `{name}`: {e}"))?;
    if bytes.len() > MAX_TABLE_BYTES {
        return Err(format!(
            "`{name}` is larger than {} MiB",
            MAX_TABLE_BYTES >> 20
        ));
    }
    let text = String::from_utf8(bytes).map_err(|_| format!("`{name}` is not UTF-8"))?;
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| format!("`{name}` is empty"))?
        .split('\t')
        .collect();
    let column = |c: &str| {
        header
            .iter()
            .position(|h| *h == c)
            .ok_or_else(|| format!("`{name}` has no column `{c}`"))
    };
    let (n_col, solved_col, time_col) = (column("n")?, column("solved")?, column("planning_s")?);
    let way_col = column("path_glasses").ok();
    let mut runs = Vec::new();
    let mut seeds = std::collections::BTreeSet::new();
    let mut in_way = std::collections::BTreeMap::new();
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split('\t').collect();
        let cell = |c: usize| cells.get(c).copied().unwrap_or("");
        let row = i + 2;
        let n: u64 = cell(n_col)
            .parse()
            .map_err(|_| format!("`{name}`, row {row}: `n` is `{}`, not a count", cell(n_col)))?;
        let seconds = match cell(solved_col) {
            "1" => Some(
                cell(time_col)
                    .parse::<f64>()
                    .ok()
                    .filter(|t| t.is_finite())
                    .ok_or_else(|| format!("`{name}`, row {row}: `planning_s` is not a number"))?,
            ),
            _ => None,
        };
        if let Some(c) = header.iter().position(|h| *h == "seed") {
            seeds.insert(cell(c).to_string());
        }
        if let Some(c) = way_col {
            in_way.entry(n).or_insert_with(|| cell(c).to_string());
        }
        runs.push(Run { n, seconds });
    }
    let mut x_note = "glasses on the table (n)".to_string();
    if !in_way.is_empty() && in_way.values().all(|v| !v.is_empty()) {
        let list: Vec<&str> = in_way.values().map(String::as_str).collect();
        x_note.push_str(&format!(
            "; of them in the plate's way: {}",
            list.join(", ")
        ));
    }
    let title = args.title.clone().unwrap_or_else(|| {
        format!(
            "Table clearing: ctask run planning time vs. glasses ({} seeds per n, one core)",
            seeds.len()
        )
    });
    let fig = Scaling {
        title,
        x_note,
        runs,
    };
    crate::picture::write_svg(&args.plot, ctask_render::plot::scaling(&fig))
}
