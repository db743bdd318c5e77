//! `ctask validate PLAN`: replay a plan document on its own (no `.ctask` file, none of the
//! planner's code paths) and report the first problems found, segment by segment.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
    /// The plan document (`ctask run … -o plan.json`).
    #[arg(value_name = "PLAN")]
    plan: PathBuf,
}

/// Exit codes: 0 valid, 1 invalid, 2 unreadable.
pub fn run(args: ValidateArgs) -> ExitCode {
    let path = args.plan.display().to_string();
    let doc = match ctask::read_document(&args.plan) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let report = ctask::validate(&doc);
    if report.ok {
        // A reader that stopped reading (a closed pipe) does not change the verdict.
        let _ = writeln!(std::io::stdout().lock(), "{path}: {report}");
        ExitCode::SUCCESS
    } else {
        let _ = writeln!(std::io::stderr().lock(), "{path}: invalid\n{report}");
        ExitCode::from(1)
    }
}
