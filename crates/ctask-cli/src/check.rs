//! `ctask check FILE…`: parse and check `.ctask` files and report their diagnostics.

use crate::Format;
use crate::render::diagnostics_json;
use ctask_syntax::has_errors;
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The `.ctask` files to check; each is checked on its own, with what it imports.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Output format: `text` renders diagnostics for people on standard error, `json`
    /// prints them as one JSON object on standard output.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Exit codes of `ctask check`.
const CLEAN: u8 = 0;
const ERRORS: u8 = 1;
const IO_ERROR: u8 = 2;

pub fn run(args: CheckArgs) -> ExitCode {
    let checked = ctask::check_files(&args.files);
    for message in &checked.unreadable {
        eprintln!("error: {message}");
    }
    let (sources, diags) = (&checked.sources, &checked.diagnostics);
    match args.format {
        Format::Text => {
            if !diags.is_empty() {
                crate::render_to_stderr(sources, diags);
            }
        }
        Format::Json => {
            println!(
                "{}",
                json!({ "diagnostics": diagnostics_json(sources, diags) })
            );
        }
    }
    if !checked.unreadable.is_empty() {
        ExitCode::from(IO_ERROR)
    } else if has_errors(diags) {
        ExitCode::from(ERRORS)
    } else {
        ExitCode::from(CLEAN)
    }
}
