//! `ctask experiment motion`: exit codes, the TSV it writes, and the checker mode.

use std::process::Command;

fn ctask() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ctask"))
}

fn tmp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("ctask-experiment-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write temp file");
    p
}

/// A tiny SE(2) problem: a square around a wall with a gap.
const SUITE: &str = r#"{"format": "motion-anchor-suite/1", "problems": [{"id": "gap", "kind": "se2_rigid",
  "robot": {"half_extents": [0.05, 0.05]}, "limits": [[0, 2], [0, 2], [-3.141592653589793, 3.141592653589793]],
  "start": [0.5, 1.0, 0.0], "goal": [1.5, 1.0, 0.0],
  "obstacles": [{"min": [0.9, 0.0], "max": [1.1, 0.8]}, {"min": [0.9, 1.2], "max": [1.1, 2.0]}],
  "motion_check": {"max_step_xy": 0.01, "max_step_theta": 0.05}, "planner_range": 0.5, "time_limit_s": 5}]}"#;

#[test]
fn solves_and_writes_one_row_per_seed() {
    let suite = tmp("suite.json", SUITE);
    let out = suite.with_file_name("out.tsv");
    for planner in ["rrt-connect", "rrt", "prm", "cbirrt"] {
        let st = ctask()
            .args(["experiment", "motion"])
            .arg(&suite)
            .args(["--planner", planner, "--seeds", "3", "--out"])
            .arg(&out)
            .status()
            .expect("runs");
        assert!(st.success(), "{planner}");
        let text = std::fs::read_to_string(&out).expect("written");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert!(lines[0].starts_with("problem\tplanner\tseed\tsolved\ttime_s\tvalidity_checks\traw_len\tsimp_len\tfinal_path_valid"));
        for row in &lines[1..] {
            let cols: Vec<&str> = row.split('\t').collect();
            assert_eq!(cols[0], "gap");
            assert_eq!(cols[1], planner);
            assert_eq!(cols[3], "1", "solved: {row}");
            assert_eq!(cols[8], "1", "final path valid: {row}");
        }
    }
}

#[test]
fn bad_input_is_exit_code_one_with_a_location() {
    let bad = tmp(
        "bad.json",
        "{\"format\": \"motion-anchor-suite/1\",\n \"problems\": [ {\"id\": } ]}",
    );
    let o = ctask()
        .args(["experiment", "motion"])
        .arg(&bad)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("line 2"), "{err}");
    let o = ctask()
        .args(["experiment", "motion", "/nonexistent/suite.json"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
    let suite = tmp("suite2.json", SUITE);
    let o = ctask()
        .args(["experiment", "motion"])
        .arg(&suite)
        .args(["--problem", "nope"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
    let o = ctask()
        .args(["experiment", "motion"])
        .arg(&suite)
        .arg("--time-limit=-1")
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn check_states_prints_validity_per_line() {
    let suite = tmp("suite3.json", SUITE);
    let states = tmp(
        "states.txt",
        "0.5 1.0 0.0\n1.0 0.5 0.0\n1.0 1.0 0.0\n1.0 1.0 1.5707963267948966\n",
    );
    let o = ctask()
        .args(["experiment", "motion"])
        .arg(&suite)
        .args(["--problem", "gap", "--check-states"])
        .arg(&states)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Free, inside the wall, in the gap, in the gap turned (a square: still fits).
    assert_eq!(String::from_utf8_lossy(&o.stdout), "1\n0\n1\n1\n");
    let short = tmp("short.txt", "0.5 1.0\n");
    let o = ctask()
        .args(["experiment", "motion"])
        .arg(&suite)
        .args(["--problem", "gap", "--check-states"])
        .arg(&short)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
}

fn gates_sweep(extra: &[&str], out: &std::path::Path) -> String {
    let o = ctask()
        .args([
            "experiment",
            "gates",
            "--walls",
            "3",
            "--worlds",
            "6",
            "--step",
            "0.3",
        ])
        .args([
            "--budget",
            "2000",
            "--strategies",
            "all",
            "--seed",
            "4",
            "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The table without the measured times, which differ from run to run.
fn untimed(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .expect("written")
        .lines()
        .map(|l| l.rsplit_once('\t').map_or(l, |(a, _)| a).to_string())
        .collect()
}

#[test]
fn gates_writes_a_row_per_trial_and_shards_merge_into_the_same_table() {
    let whole = tmp("gates-whole.tsv", "");
    let err = gates_sweep(&[], &whole);
    let rows = untimed(&whole);
    assert_eq!(rows[0], "world\tstrategy\tsolved\titerations");
    assert_eq!(rows.len(), 1 + 6 * ctask::POLICIES.len());
    for name in ctask::POLICIES {
        assert!(err.contains(name), "{err}");
        assert!(
            err.contains(&format!("vs {name}")) || name == "random",
            "{err}"
        );
    }
    assert!(err.contains("median") && err.contains("p90"), "{err}");
    let (a, b) = (tmp("gates-1.tsv", ""), tmp("gates-2.tsv", ""));
    gates_sweep(&["--shard", "1/2"], &a);
    gates_sweep(&["--shard", "2/2"], &b);
    let merged = tmp("gates-merged.tsv", "");
    let o = ctask()
        .args(["experiment", "merge"])
        .arg(&b)
        .arg(&a)
        .arg("--out")
        .arg(&merged)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(untimed(&merged), rows);
    // The summary depends on the iterations only, so the merge prints the same one.
    let merged_err = String::from_utf8_lossy(&o.stderr);
    let table = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| !l.contains("worlds ("))
            .map(String::from)
            .collect()
    };
    assert_eq!(table(&merged_err), table(&err));
}

#[test]
fn gates_refuses_an_unknown_strategy_and_a_bad_shard() {
    let out = tmp("gates-bad.tsv", "");
    for extra in [["--strategies", "greedy"], ["--shard", "3/2"]] {
        let o = ctask()
            .args(["experiment", "gates", "--worlds", "2"])
            .args(extra)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("runs");
        assert_eq!(o.status.code(), Some(1), "{extra:?}");
    }
}
