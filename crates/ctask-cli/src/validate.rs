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
    let doc = match ctask::read_any_document(&args.plan) {
        Ok(ctask::AnyDocument::Plan(d)) => d,
        Ok(ctask::AnyDocument::Gates(g)) => return gates(&path, &g),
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

/// A gate plan document: re-checked by ctask-gates' own checker.
fn gates(path: &str, doc: &ctask::GateDocument) -> ExitCode {
    let problems = ctask::check_gates(doc);
    if problems.is_empty() {
        let _ = writeln!(
            std::io::stdout().lock(),
            "{path}: valid ({} walls, {} transitions{})",
            doc.walls.len(),
            doc.transitions.len(),
            if doc.solved {
                ", solved"
            } else {
                ", not solved"
            }
        );
        ExitCode::SUCCESS
    } else {
        let mut e = std::io::stderr().lock();
        let _ = writeln!(e, "{path}: invalid");
        for p in problems {
            let _ = writeln!(e, "  {p}");
        }
        ExitCode::from(1)
    }
}
