//! `ctask check FILE…`: parse and check `.ctask` files and report their diagnostics.

use crate::Format;
use crate::render::{diagnostics_json, render};
pub(crate) use ctask_check::ctask::FsLoader;
use ctask_check::ctask::{check, drop_in_background};
use ctask_syntax::{SourceMap, has_errors};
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
    let mut sources = SourceMap::new();
    let mut diags = Vec::new();
    let mut io_error = false;
    for f in &args.files {
        let bytes = match ctask_syntax::read_source(f, false) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("error: cannot read `{}`: {e}", f.display());
                io_error = true;
                continue;
            }
        };
        let checked = check(
            &mut sources,
            &f.display().to_string(),
            &bytes,
            &mut FsLoader,
        );
        diags.extend(checked.diagnostics);
        let items: usize = checked.modules.iter().map(|(_, m)| m.items.len()).sum();
        if items >= BACKGROUND_DROP_ITEMS || bytes.len() >= BACKGROUND_DROP_BYTES {
            drop_in_background((checked.model, checked.modules));
        }
    }
    // Checks run in passes; the reader wants the findings in source order.
    diags.sort_by_key(|d| (d.span.file, d.span.start));
    match args.format {
        Format::Text => {
            if !diags.is_empty() {
                render(
                    &sources,
                    &diags,
                    crate::stderr_color(),
                    &mut std::io::stderr().lock(),
                );
            }
        }
        Format::Json => {
            println!(
                "{}",
                json!({ "diagnostics": diagnostics_json(&sources, &diags) })
            );
        }
    }
    if io_error {
        ExitCode::from(IO_ERROR)
    } else if has_errors(&diags) {
        ExitCode::from(ERRORS)
    } else {
        ExitCode::from(CLEAN)
    }
}

/// Syntax trees and a model of at least this many items, or of a file of at least this many
/// bytes (a few large items hold as many allocations as many small ones), are freed off the
/// main thread.
const BACKGROUND_DROP_ITEMS: usize = 10_000;
const BACKGROUND_DROP_BYTES: usize = 256 << 10;
