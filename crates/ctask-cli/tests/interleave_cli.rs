//! `ctask experiment interleave`: its columns, the same table for any thread count, shards
//! that merge into the unsharded table, the plot, and bad arguments.

use std::path::Path;
use std::process::Output;

mod common;
use common::*;

const HEADER: &str = "trial\ttraversal\tb\texec_cost\texec_after_plan\tplanning_iterations\tsolved";

/// Three trials of every traversal on the pick-and-place example, with `threads` rayon
/// threads; the summary on stderr.
fn sweep(extra: &[&str], out: &Path, threads: &str) -> String {
    let o = ctask()
        .env("RAYON_NUM_THREADS", threads)
        .args(["experiment", "interleave"])
        .arg(example("pick_place.ctask"))
        .args([
            "--trials",
            "3",
            "--traversals",
            "all",
            "--seed",
            "5",
            "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).expect("written")
}

#[test]
fn writes_one_row_per_trial_and_traversal_the_same_for_any_thread_count() {
    let (one, two) = (tmp("one.tsv"), tmp("two.tsv"));
    let err = sweep(&[], &one, "1");
    sweep(&[], &two, "2");
    // No column is measured on the clock, so the tables are equal byte for byte.
    assert_eq!(read(&one), read(&two));
    let text = read(&one);
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("# ctask experiment interleave\t"),
        "{}",
        lines[0]
    );
    assert!(
        lines[0].contains("\ttraversals=conservative,greedy,expected:1.5,dynamic\t"),
        "{}",
        lines[0]
    );
    assert_eq!(lines[1], HEADER);
    assert_eq!(lines.len(), 2 + 3 * 4, "{text}");
    let rows: Vec<Vec<&str>> = lines[2..].iter().map(|l| l.split('\t').collect()).collect();
    for (i, trial) in rows.chunks(4).enumerate() {
        let names: Vec<&str> = trial.iter().map(|r| r[1]).collect();
        assert_eq!(names, ["conservative", "greedy", "expected:1.5", "dynamic"]);
        for r in trial {
            assert_eq!(r.len(), 7, "{r:?}");
            assert_eq!(r[0], i.to_string());
            assert_eq!(r[6], "1", "solved: {r:?}");
            // The robot never changes the search.
            assert_eq!(r[5], trial[0][5], "iterations: {trial:?}");
            let (cost, after): (f64, f64) = (r[3].parse().unwrap(), r[4].parse().unwrap());
            assert!(after <= cost + 1e-9, "{r:?}");
        }
        assert_eq!(trial[0][2], "-");
        assert_eq!(trial[1][2], "-");
        assert_eq!(trial[2][2], "1.500000");
        let b: f64 = trial[3][2].parse().expect("dynamic's b is a number");
        assert!(b >= 1.0, "{b}");
        // The conservative robot waits for the plan, so it moves only after planning.
        assert_eq!(trial[0][3], trial[0][4]);
    }
    for name in ["conservative", "greedy", "expected:1.5", "dynamic"] {
        assert!(
            err.lines().any(|l| l.starts_with(name)),
            "no summary line for {name}: {err}"
        );
    }
    assert!(
        err.contains("z-test conservative vs dynamic: z = "),
        "{err}"
    );
}

#[test]
fn an_edge_cost_model_changes_what_the_robot_pays_and_nothing_else() {
    let (length, duration) = (tmp("length.tsv"), tmp("duration.tsv"));
    sweep(&[], &length, "1");
    sweep(&["--edge-cost", "duration:base=0.5"], &duration, "1");
    let (a, b) = (read(&length), read(&duration));
    assert!(
        b.lines()
            .next()
            .is_some_and(|l| l.contains("\tedge-cost=duration:base=0.5")),
        "{b}"
    );
    let rows = |t: &str| -> Vec<Vec<String>> {
        t.lines()
            .skip(2)
            .map(|l| l.split('\t').map(String::from).collect())
            .collect()
    };
    let (ra, rb) = (rows(&a), rows(&b));
    assert_eq!(ra.len(), rb.len());
    let mut differ = 0;
    for (x, y) in ra.iter().zip(&rb) {
        // The same trial, traversal, iterations and outcome; only the costs are measured
        // differently.
        assert_eq!((&x[0], &x[1], &x[5], &x[6]), (&y[0], &y[1], &y[5], &y[6]));
        differ += usize::from(x[3] != y[3]);
    }
    assert!(differ > 0, "a duration is not a length: {a}\n{b}");
}

#[test]
fn shards_merge_into_the_unsharded_table_and_plot() {
    let whole = tmp("whole.tsv");
    let err = sweep(&[], &whole, "2");
    let (a, b) = (tmp("s1.tsv"), tmp("s2.tsv"));
    sweep(&["--shard", "1/2"], &a, "2");
    sweep(&["--shard", "2/2"], &b, "2");
    assert!(read(&a).lines().next().unwrap().ends_with("\tshard=1/2"));
    let (merged, svg) = (tmp("merged.tsv"), tmp("merged.svg"));
    let o = merge(&[&b, &a], Some(&merged), Some(&svg));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read(&merged), read(&whole));
    // The summary is the unsharded run's, less the line counting the runs.
    let summary = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| !l.contains("cost units per iteration"))
            .map(String::from)
            .collect()
    };
    assert_eq!(summary(&String::from_utf8_lossy(&o.stderr)), summary(&err));
    let texts = svg_texts(&read(&svg));
    for name in ["conservative", "greedy", "expected:1.5", "dynamic"] {
        assert!(texts.iter().any(|t| t == name), "{name}: {texts:?}");
    }
    // A shard missing is refused, as is a shard of a strategy sweep.
    let o = merge(&[&a], None, None);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("shard 2/2 is missing"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let strategies = tmp("strategies.tsv");
    std::fs::write(
        &strategies,
        "trial\tstrategy\tsolved\titerations\twall_s\n0\trandom\t1\t10\t0.1\n",
    )
    .expect("write");
    let o = merge(&[&a, &strategies], None, None);
    assert_eq!(o.status.code(), Some(1));
    // A row that is not one of the table's is named by its line.
    let broken = tmp("broken.tsv");
    std::fs::write(&broken, format!("{HEADER}\n0\tgreedy\t-\tlots\t-\t10\t1\n")).expect("write");
    let o = merge(&[&broken], None, None);
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("broken.tsv:2: not a row of"), "{e}");
}

#[test]
fn the_plot_names_the_sweep_and_every_traversal() {
    let (out, svg) = (tmp("plot.tsv"), tmp("plot.svg"));
    let o = ctask()
        .args(["experiment", "interleave"])
        .arg(example("pick_place.ctask"))
        .args([
            "--trials",
            "2",
            "--traversals",
            "greedy, expected:2,dynamic",
        ])
        .args(["--seed", "3", "--out"])
        .arg(&out)
        .arg("--plot")
        .arg(&svg)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let texts = svg_texts(&read(&svg));
    for name in ["greedy", "expected:2", "dynamic"] {
        assert!(texts.iter().any(|t| t == name), "{name}: {texts:?}");
    }
    assert!(!texts.iter().any(|t| t == "conservative"), "{texts:?}");
    assert!(
        texts.iter().any(|t| t.contains("move_glass")),
        "the title names the task: {texts:?}"
    );
}

fn run(file: &Path, extra: &[&str]) -> Output {
    let mut c = ctask();
    c.args(["experiment", "interleave"]).arg(file);
    if !extra.contains(&"--trials") {
        c.args(["--trials", "1"]);
    }
    c.arg("--out")
        .arg(tmp("bad.tsv"))
        .args(extra)
        .output()
        .expect("runs")
}

#[test]
fn bad_arguments_exit_1_with_a_clear_message() {
    let pick = example("pick_place.ctask");
    for (extra, says) in [
        (
            &["--traversals", "sideways"][..],
            "unknown traversal `sideways`",
        ),
        (
            &["--traversals", "expected:0.5"],
            "must be a finite number of at least 1",
        ),
        (
            &["--traversals", "greedy,greedy"],
            "`greedy` is listed twice",
        ),
        (&["--exec-rate=-1"], "--exec-rate is -1"),
        (&["--exec-rate", "NaN"], "--exec-rate is NaN"),
        (&["--shard", "0/2"], "--shard takes K/N"),
        (&["--trials", "0"], "--trials must be at least 1"),
        (&["--time-limit", "0"], "--time-limit must be"),
        (&["--task", "nope"], "has no task `nope`"),
        (
            &["--edge-cost", "fast"],
            "--edge-cost: unknown edge cost `fast`",
        ),
        (&["--edge-cost", "length:wheels=2"], "names group `wheels`"),
    ] {
        let o = run(&pick, extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        assert!(err.contains(says), "{extra:?}: {err}");
    }
    let o = run(&example("gates.ctask"), &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("gate world"), "{err}");
    let o = run(Path::new("/nonexistent/a.ctask"), &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("/nonexistent/a.ctask"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
