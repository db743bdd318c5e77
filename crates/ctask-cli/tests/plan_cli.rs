//! `ctask plan` end to end: the real binary, real files, exit codes and output formats.

use std::ffi::OsStr;
use std::path::PathBuf;
use std::process::Command;

mod common;
use common::*;

/// `ctask plan` of the example domain and `problem`.
fn ctask_plan(problem: impl AsRef<OsStr>) -> Command {
    let mut c = ctask();
    c.arg("plan")
        .arg(root().join("examples/pddl/tabletop-domain.pddl"))
        .arg(problem);
    c
}

/// The example problem of the tabletop domain.
fn problem() -> PathBuf {
    root().join("examples/pddl/tabletop-problem.pddl")
}

#[test]
fn solves_the_shipped_example_and_prints_an_ipc_plan() {
    let p = problem();
    let out = ctask_plan(&p).output().expect("runs");
    assert_eq!(
        code(&out),
        0,
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    let lines: Vec<&str> = stdout.lines().collect();
    let last = lines.last().expect("output");
    assert!(
        last.starts_with("; cost = ") && last.ends_with(" (unit cost)"),
        "{last}"
    );
    let n: usize = last["; cost = ".len()..last.len() - " (unit cost)".len()]
        .parse()
        .expect("cost");
    assert_eq!(n, lines.len() - 1);
    assert!(
        lines[..n]
            .iter()
            .all(|l| l.starts_with('(') && l.ends_with(')'))
    );
    let stderr = String::from_utf8(out.stderr).expect("utf-8");
    for word in [
        "facts",
        "operators",
        "expanded",
        "evaluated",
        "ground",
        "search",
    ] {
        assert!(stderr.contains(word), "statistics name {word}: {stderr}");
    }
}

#[test]
fn plan_file_round_trips_through_validate() {
    let p = problem();
    let plan = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("ctask-plan-{}.txt", std::process::id()));
    let out = ctask_plan(&p)
        .arg("--plan-file")
        .arg(&plan)
        .output()
        .expect("runs");
    assert_eq!(code(&out), 0);
    let out = ctask_plan(&p)
        .arg("--validate")
        .arg(&plan)
        .output()
        .expect("runs");
    assert_eq!(code(&out), 0, "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("plan valid"));
    // Placing the tray without picking it up: the message names the step, the failing
    // precondition, and points at the step's line in the plan file.
    let bad = tmp_file(
        "broken.plan",
        b"; comment\n(drive counter shelf)\n(PLACE tray1 shelf)\n",
    );
    let out = ctask_plan(&p)
        .arg("--validate")
        .arg(&bad)
        .output()
        .expect("runs");
    assert_eq!(code(&out), 1);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("step 2 is not applicable: (holding tray1) does not hold"),
        "{err}"
    );
    assert!(err.contains("broken.plan:3:1"), "{err}");
    // An empty plan does not reach the goal.
    let empty = tmp_file("empty.plan", b"; nothing\n");
    let out = ctask_plan(&p)
        .arg("--validate")
        .arg(&empty)
        .output()
        .expect("runs");
    assert_eq!(code(&out), 1);
    assert!(String::from_utf8_lossy(&out.stderr).contains("goal does not hold"));
}

#[test]
fn json_output_has_status_plan_and_statistics() {
    let p = problem();
    let out = ctask_plan(&p)
        .args([
            "--format",
            "json",
            "--search",
            "astar",
            "--heuristic",
            "max",
        ])
        .output()
        .expect("runs");
    assert_eq!(code(&out), 0);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["status"], "solved");
    let plan = v["plan"].as_array().expect("plan array");
    assert_eq!(v["cost"].as_u64(), Some(plan.len() as u64));
    for k in [
        "facts",
        "operators",
        "expanded",
        "evaluated",
        "generated",
        "ground_time_s",
        "search_time_s",
        "total_time_s",
    ] {
        assert!(v["stats"][k].is_number(), "stats.{k}");
    }
}

#[test]
fn exit_codes_distinguish_unsolvable_budget_and_input_errors() {
    // The tray cannot be on two tables at once: unsolvable, proved by exhausting the space.
    let unsolvable = tmp_file(
        "unsolvable.pddl",
        b"(define (problem two-places) (:domain tabletop)
           (:objects a b - table t - tray)
           (:init (robot-at a) (hand-empty) (on t a))
           (:goal (and (on t a) (on t b))))",
    );
    let out = ctask_plan(&unsolvable).output().expect("runs");
    assert_eq!(code(&out), 2, "{}", String::from_utf8_lossy(&out.stderr));
    // One expansion is not enough for the example.
    let p = problem();
    let out = ctask_plan(&p)
        .args(["--max-expansions", "1"])
        .output()
        .expect("runs");
    assert_eq!(code(&out), 3);
    let out = ctask_plan(&p)
        .args(["--timeout", "0"])
        .output()
        .expect("runs");
    assert_eq!(code(&out), 3);
    // Input errors: a missing file, a broken problem, a bad flag.
    let out = ctask_plan("/nonexistent/problem.pddl")
        .output()
        .expect("runs");
    assert_eq!(code(&out), 1);
    let broken = tmp_file("broken.pddl", b"(define (problem p) (:domain tabletop) (:objects a - table) (:init (robot-at a)) (:goal (robot-at nowhere)))");
    let out = ctask_plan(&broken).output().expect("runs");
    assert_eq!(code(&out), 1);
    assert!(String::from_utf8_lossy(&out.stderr).contains("nowhere"));
    let out = ctask_plan(&p)
        .args(["--search", "nonsense"])
        .output()
        .expect("runs");
    assert_eq!(code(&out), 1);
}

#[test]
fn hostile_inputs_end_in_diagnostics_with_exit_1() {
    let nested = format!(
        "(define (problem p) (:domain tabletop) (:goal {}{}))",
        "(".repeat(100_000),
        ")".repeat(100_000)
    );
    let mut binary = vec![0u8; 4096];
    for (i, b) in binary.iter_mut().enumerate() {
        *b = (i * 7919 % 251) as u8;
    }
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("nested.pddl", nested.into_bytes()),
        ("binary.pddl", binary),
        ("truncated.pddl", b"(define (problem p) (:domain tabletop) (:objects a b".to_vec()),
        ("latin1.pddl", b"(define (problem caf\xe9) (:domain tabletop))".to_vec()),
        ("durative.pddl", b"(define (problem p) (:domain tabletop) (:requirements :durative-actions) (:init) (:goal (and)))".to_vec()),
    ];
    for (name, bytes) in cases {
        let f = tmp_file(name, &bytes);
        let out = ctask_plan(&f).output().expect("runs");
        assert_eq!(
            code(&out),
            1,
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("Error") || err.contains("error"),
            "{name} gives a diagnostic: {err}"
        );
        assert!(
            err.contains(name),
            "{name}: the diagnostic names the file: {err}"
        );
    }
}

#[test]
fn a_100_mb_file_is_refused_with_a_diagnostic() {
    let mut big = b"(define (problem p) (:domain tabletop) (:objects ".to_vec();
    big.resize(100 << 20, b'a');
    let f = tmp_file("huge.pddl", &big);
    let out = ctask_plan(&f).output().expect("runs");
    std::fs::remove_file(&f).ok();
    assert_eq!(code(&out), 1);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("E0002") && err.contains("too large") && err.contains("huge.pddl"),
        "{err}"
    );
}
