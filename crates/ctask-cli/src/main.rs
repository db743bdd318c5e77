//! The `ctask` command-line tool.

mod check;
mod experiment;
mod fmt;
mod gates;
mod graph;
mod interleave;
mod lsp;
mod mbm;
mod picture;
mod plan;
mod render;
mod run;
mod scaling;
mod strategies;
mod sweep;
mod validate;

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::process::ExitCode;

/// Checking a large file builds hundreds of thousands of small nodes on several threads.
/// glibc's allocator grows a thread's heap a page at a time, one `mprotect` call each, which
/// made up a fifth of the time to check a 5 MB file; mimalloc takes memory from the system in
/// large steps and keeps a free list per thread.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[derive(Parser, Debug)]
#[command(
    name = "ctask",
    version,
    about = "Hierarchical configuration-space task planning"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// A folder holding ROS packages for URDF `package://` mesh URIs, searched before
    /// `ROS_PACKAGE_PATH` and the URDF's own folder (repeatable).
    #[arg(long = "package-path", value_name = "DIR", global = true)]
    package_path: Vec<std::path::PathBuf>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check .ctask files and report their diagnostics.
    Check(check::CheckArgs),
    /// Compile a task of a .ctask file and plan it: writes the plan document.
    Run(run::RunArgs),
    /// Print the hierarchy of actions a task compiles to (Graphviz dot or JSON).
    Graph(graph::GraphArgs),
    /// Replay a plan document and check it: continuity, collisions, attachments, goal.
    Validate(validate::ValidateArgs),
    /// Solve a PDDL domain and problem with the embedded classical planner.
    Plan(plan::PlanArgs),
    /// Serve the Language Server Protocol on standard input and output (for editors).
    Lsp(lsp::LspArgs),
    /// Normalise the indentation and blank lines of .ctask files.
    Fmt(fmt::FmtArgs),
    /// Measurement runs: the motion benchmark suite and the strategy comparisons.
    Experiment(experiment::ExperimentArgs),
    /// Draw a plan document (or, with --tree, its trajectory tree) as SVG or HTML.
    Render(picture::RenderArgs),
}

/// Output format of commands that report to tools as well as people.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    #[default]
    Text,
    Json,
}

/// Whether to colour output written to standard error.
pub fn stderr_color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Opens the program at `path` through the facade, or reports why not: an unreadable file
/// exits with `read_error`, a program with errors renders them and exits with 1.
pub fn open_program(path: &std::path::Path, read_error: u8) -> Result<ctask::Program, ExitCode> {
    match ctask::Program::open(path) {
        Ok(p) => Ok(p),
        Err(ctask::OpenError::Read(message)) => {
            eprintln!("error: {message}");
            Err(ExitCode::from(read_error))
        }
        Err(ctask::OpenError::Check {
            sources,
            diagnostics,
        }) => {
            let errors: Vec<ctask::Diagnostic> =
                diagnostics.into_iter().filter(|d| d.is_error()).collect();
            render_to_stderr(&sources, &errors);
            Err(ExitCode::from(1))
        }
    }
}

/// The task `name` of `program`, or its default task when none is named; the error says
/// why there is none.
pub fn resolve_task(
    program: &ctask::Program,
    path: &str,
    name: Option<&str>,
) -> Result<String, String> {
    let task = match name {
        Some(t) => t.to_string(),
        None => match program.default_task() {
            Some(t) => t.to_string(),
            None if program.tasks().is_empty() => {
                return Err(format!("`{path}` defines no task"));
            }
            None => {
                return Err(format!(
                    "`{path}` defines no task of its own; name one of its imports' with `--task` ({})",
                    program.tasks().join(", ")
                ));
            }
        },
    };
    if program.model.task(&task).is_none() {
        return Err(format!(
            "`{path}` has no task `{task}` (its tasks: {})",
            program.tasks().join(", ")
        ));
    }
    Ok(task)
}

/// Renders diagnostics on standard error, in colour on a terminal.
pub fn render_to_stderr(sources: &ctask::SourceMap, diagnostics: &[ctask::Diagnostic]) {
    render::render(
        sources,
        diagnostics,
        stderr_color(),
        &mut std::io::stderr().lock(),
    );
}

fn main() -> ExitCode {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(c) => c,
        Err(e) => {
            let code = match e.kind() {
                clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion => 0,
                // `ctask plan` reserves 2 for "proved unsolvable": a usage error is an input error.
                _ if args.get(1).is_some_and(|a| a == "plan") => 1,
                _ => 2,
            };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    ctask::PackagePath::set_given(
        cli.package_path
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
    );
    match cli.command {
        Command::Check(a) => check::run(a),
        Command::Run(a) => run::run_cmd(a),
        Command::Validate(a) => validate::run(a),
        Command::Graph(a) => graph::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Lsp(a) => lsp::run(a),
        Command::Fmt(a) => fmt::run(a),
        Command::Experiment(a) => experiment::run(a),
        Command::Render(a) => picture::run(a),
    }
}
