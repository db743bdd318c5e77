//! `ctask validate PLAN`: replay a plan document on its own (no `.ctask` file, none of the
//! planner's code paths) and report the first problems found, segment by segment. A robot
//! read from a URDF is also rebuilt from the files the document names, and the plan
//! replayed on the URDF's meshes as hulls.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
    /// The plan document (`ctask run … -o plan.json`).
    #[arg(value_name = "PLAN")]
    plan: PathBuf,
    /// Check the document alone: do not read the robot's URDF, SRDF and meshes again.
    #[arg(long)]
    no_rebuild: bool,
}

/// Exit codes: 0 valid and solved, 1 invalid, 2 unreadable, 3 a valid partial plan of a run
/// that was not solved (as `ctask run` exits on it).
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
    // `--package-path` and `ROS_PACKAGE_PATH` come before the folders the document recorded.
    let options = ctask::ValidateOptions {
        rebuild: !args.no_rebuild,
        package_path: ctask::PackagePath::from_env().folders,
    };
    let report = ctask::validate_with(&doc, &options);
    if report.ok {
        // A reader that stopped reading (a closed pipe) does not change the verdict.
        let _ = writeln!(std::io::stdout().lock(), "{path}: {report}");
        partial(path.as_str(), doc.solved)
    } else {
        let _ = writeln!(std::io::stderr().lock(), "{path}: invalid\n{report}");
        ExitCode::from(1)
    }
}

/// The exit of a valid document: success when its run was solved, 3 for a partial plan.
fn partial(path: &str, solved: bool) -> ExitCode {
    if solved {
        ExitCode::SUCCESS
    } else {
        let _ = writeln!(
            std::io::stderr().lock(),
            "{path}: a partial plan: the run that wrote it was not solved"
        );
        ExitCode::from(3)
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
        partial(path, doc.solved)
    } else {
        let mut e = std::io::stderr().lock();
        let _ = writeln!(e, "{path}: invalid");
        for p in problems {
            let _ = writeln!(e, "  {p}");
        }
        ExitCode::from(1)
    }
}
