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

/// The largest plan document read: a long run of a large robot writes tens of megabytes.
const MAX_PLAN_BYTES: usize = 512 << 20;

/// Exit codes: 0 valid, 1 invalid, 2 unreadable.
pub fn run(args: ValidateArgs) -> ExitCode {
    let path = args.plan.display().to_string();
    let text = match ctask_syntax::read_bounded(&args.plan, MAX_PLAN_BYTES, false) {
        Ok(b) if b.len() > MAX_PLAN_BYTES => {
            eprintln!(
                "error: `{path}` is larger than {} MiB, more than a plan document holds",
                MAX_PLAN_BYTES >> 20
            );
            return ExitCode::from(2);
        }
        Ok(b) => match String::from_utf8(b) {
            Ok(t) => t,
            Err(e) => {
                eprintln!(
                    "error: `{path}` is not UTF-8 (byte {})",
                    e.utf8_error().valid_up_to()
                );
                return ExitCode::from(2);
            }
        },
        Err(e) => {
            eprintln!("error: cannot read `{path}`: {e}");
            return ExitCode::from(2);
        }
    };
    let doc = match ctask_plan::Document::from_json(&text) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: `{path}`: {e}");
            return ExitCode::from(2);
        }
    };
    let report = ctask_plan::validate(&doc);
    if report.ok {
        // A reader that stopped reading (a closed pipe) does not change the verdict.
        let _ = writeln!(std::io::stdout().lock(), "{path}: {report}");
        ExitCode::SUCCESS
    } else {
        let _ = writeln!(std::io::stderr().lock(), "{path}: invalid\n{report}");
        ExitCode::from(1)
    }
}
