//! `ctask fmt FILE…`: normalise indentation and blank lines of `.ctask` files in place.
//! The formatter (in `ctask-ide`) never changes a token, so a formatted file means what it
//! meant before.

use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct FmtArgs {
    /// The `.ctask` files to format.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Change nothing; list the files that are not formatted and exit 1 if there are any.
    #[arg(long)]
    check: bool,
}

pub fn run(args: FmtArgs) -> ExitCode {
    let mut unformatted = false;
    let mut failed = false;
    for f in &args.files {
        let text = match ctask_syntax::read_source(f, false).map(String::from_utf8) {
            Ok(Ok(t)) if t.len() > ctask_syntax::SourceMap::MAX_FILE_BYTES => {
                eprintln!(
                    "error: `{}` is larger than {} MiB",
                    f.display(),
                    ctask_syntax::SourceMap::MAX_FILE_BYTES >> 20
                );
                failed = true;
                continue;
            }
            Ok(Ok(t)) => t,
            Ok(Err(_)) => {
                eprintln!("error: `{}` is not UTF-8 text", f.display());
                failed = true;
                continue;
            }
            Err(e) => {
                eprintln!("error: cannot read `{}`: {e}", f.display());
                failed = true;
                continue;
            }
        };
        let Some(out) = ctask_ide::format(&text) else {
            eprintln!(
                "error: `{}`: brackets nest deeper than {} levels; not formatted",
                f.display(),
                ctask_syntax::ctask::MAX_NESTING
            );
            failed = true;
            continue;
        };
        if out == text {
            continue;
        }
        if args.check {
            println!("{}", f.display());
            unformatted = true;
        } else if let Err(e) = std::fs::write(f, out) {
            eprintln!("error: cannot write `{}`: {e}", f.display());
            failed = true;
        }
    }
    if failed {
        ExitCode::from(2)
    } else if unformatted {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
