//! `ctask render PLAN -o OUT`: a picture of a plan document. The output's extension picks
//! the picture: `.svg` draws the plan from above and from the side (or, with `--tree`, the
//! trajectory tree; a gate-world document always draws its walls and transitions), `.html`
//! the 3-D viewer. The file appears whole or not at all: the picture is written to a
//! temporary file beside it and renamed into place.

use ctask_render::RenderError;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The plan document (`ctask run … -o plan.json`).
    #[arg(value_name = "PLAN")]
    plan: PathBuf,
    /// The file to write: `.svg` or `.html`.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Draw the trajectory tree of a document written by `ctask run --tree`.
    #[arg(long)]
    tree: bool,
}

/// Exit codes: 0 written, 1 the document cannot be read or drawn, or the output cannot be
/// written (nothing is left behind).
pub fn run(args: RenderArgs) -> ExitCode {
    match render(&args) {
        Ok(()) => {
            let _ = writeln!(std::io::stdout().lock(), "{}", args.output.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Output {
    Svg,
    Html,
}

fn output_kind(path: &Path) -> Result<Output, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => Ok(Output::Svg),
        Some("html" | "htm") => Ok(Output::Html),
        _ => Err(format!(
            "`{}`: the output's extension chooses the picture; use `.svg` or `.html`",
            path.display()
        )),
    }
}

fn render(args: &RenderArgs) -> Result<(), String> {
    let kind = output_kind(&args.output)?;
    let name = args.plan.display();
    // Checked before reading, so that a huge file is refused without being read.
    if let Ok(m) = std::fs::metadata(&args.plan)
        && m.len() > ctask_render::MAX_DOCUMENT_BYTES
    {
        return Err(format!(
            "`{name}` is {:.1} MB; `ctask render` draws documents of at most {} MiB",
            m.len() as f64 / 1e6,
            ctask_render::MAX_DOCUMENT_BYTES >> 20
        ));
    }
    let doc = ctask::read_any_document(&args.plan)?;
    let drawn = match (kind, doc) {
        (Output::Svg, ctask::AnyDocument::Gates(g)) => ctask_render::gates::render(&g),
        (Output::Svg, ctask::AnyDocument::Plan(d)) if args.tree => ctask_render::tree::render(&d),
        (Output::Svg, ctask::AnyDocument::Plan(d)) => ctask_render::plan_view::render(&d),
        (Output::Html, ctask::AnyDocument::Plan(d)) => html(&d),
        (Output::Html, ctask::AnyDocument::Gates(_)) => Err(RenderError::Input(
            "a gate-world document has no robot to show in 3-D; write `.svg`".to_string(),
        )),
    };
    let text = drawn.map_err(|e| format!("`{name}`: {e}"))?;
    ctask_render::write_atomic(&args.output, text.as_bytes())
}

/// The 3-D viewer of a plan.
fn html(doc: &ctask::Document) -> Result<String, RenderError> {
    ctask_render::html::render(doc).map_err(|e| RenderError::Input(e.to_string()))
}

/// Writes an SVG that a renderer drew, or says why there is none; for the experiments'
/// `--plot`.
pub fn write_svg(path: &Path, drawn: Result<String, RenderError>) -> Result<(), String> {
    let text = drawn.map_err(|e| format!("cannot draw `{}`: {e}", path.display()))?;
    ctask_render::write_atomic(path, text.as_bytes())
}
