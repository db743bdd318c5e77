//! `ctask experiment`: exit codes, the TSVs it writes, the checker mode of `motion`, the
//! determinism, sharding and plots of `gates` and `strategies`.

mod common;
use common::*;

/// A tiny SE(2) problem: a square around a wall with a gap.
const SUITE: &str = r#"{"format": "motion-anchor-suite/1", "problems": [{"id": "gap", "kind": "se2_rigid",
  "robot": {"half_extents": [0.05, 0.05]}, "limits": [[0, 2], [0, 2], [-3.141592653589793, 3.141592653589793]],
  "start": [0.5, 1.0, 0.0], "goal": [1.5, 1.0, 0.0],
  "obstacles": [{"min": [0.9, 0.0], "max": [1.1, 0.8]}, {"min": [0.9, 1.2], "max": [1.1, 2.0]}],
  "motion_check": {"max_step_xy": 0.01, "max_step_theta": 0.05}, "planner_range": 0.5, "time_limit_s": 5}]}"#;

#[test]
fn solves_and_writes_one_row_per_seed() {
    let suite = tmp_file("suite.json", SUITE);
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
    let bad = tmp_file(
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
    let suite = tmp_file("suite2.json", SUITE);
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
    let suite = tmp_file("suite3.json", SUITE);
    let states = tmp_file(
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
    let short = tmp_file("short.txt", "0.5 1.0\n");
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

/// A summary's lines with the last column of its strategy table (the measured
/// iterations per second, which differ from run to run) cut off.
fn without_rates(s: &str) -> Vec<String> {
    let mut in_table = false;
    s.lines()
        .map(|l| {
            if l.starts_with("strategy ") {
                in_table = true;
            } else if l.starts_with("z-test") || l.starts_with("success") {
                in_table = false;
            }
            if in_table {
                let l = l.trim_end();
                l.rsplit_once(' ')
                    .map_or(l, |(a, _)| a)
                    .trim_end()
                    .to_string()
            } else {
                l.to_string()
            }
        })
        .collect()
}

/// The table without the measured times, which differ from run to run, and without the
/// settings' comment line.
fn untimed(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .expect("written")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.rsplit_once('\t').map_or(l, |(a, _)| a).to_string())
        .collect()
}

#[test]
fn gates_writes_a_row_per_trial_and_shards_merge_into_the_same_table() {
    let whole = tmp_file("gates-whole.tsv", "");
    let err = gates_sweep(&[], &whole);
    let rows = untimed(&whole);
    assert_eq!(rows[0], "world\tstrategy\tsolved\titerations");
    let comment = std::fs::read_to_string(&whole).expect("written");
    assert!(
        comment.starts_with("# ctask experiment gates\twalls=3\tworlds=6\tstep=0.3\tbudget=2000\t"),
        "{comment}"
    );
    assert_eq!(rows.len(), 1 + 6 * ctask::POLICIES.len());
    for name in ctask::POLICIES {
        assert!(err.contains(name), "{err}");
        assert!(
            err.contains(&format!("vs {name}")) || name == "random",
            "{err}"
        );
    }
    assert!(
        err.contains("median") && err.contains("p90") && err.contains("iterations/s"),
        "{err}"
    );
    let (a, b) = (tmp_file("gates-1.tsv", ""), tmp_file("gates-2.tsv", ""));
    gates_sweep(&["--shard", "1/2"], &a);
    gates_sweep(&["--shard", "2/2"], &b);
    let merged = tmp_file("gates-merged.tsv", "");
    let o = merge(&[&b, &a], Some(&merged), None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(untimed(&merged), rows);
    // The summary depends on the iterations only (besides the measured rates), so the
    // merge prints the same one.
    let merged_err = String::from_utf8_lossy(&o.stderr);
    let table = |s: &str| -> Vec<String> {
        without_rates(s)
            .into_iter()
            .filter(|l| !l.contains("worlds ("))
            .collect()
    };
    assert_eq!(table(&merged_err), table(&err));
}

#[test]
fn gates_refuses_an_unknown_strategy_and_a_bad_shard() {
    let out = tmp_file("gates-bad.tsv", "");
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

#[test]
fn gates_draws_a_plot_naming_every_strategy_and_the_sweep() {
    let out = tmp_file("gates-plot.tsv", "");
    let svg = out.with_file_name("gates-plot.svg");
    gates_sweep(&["--plot", svg.to_str().expect("a UTF-8 path")], &out);
    let text = std::fs::read_to_string(&svg).expect("plot written");
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    assert!(
        svg_texts(&text)
            .contains(&"Gate world: 3 walls, 6 worlds, c = 0.3, budget 2000, seed 4".to_string()),
        "title"
    );
    let texts = svg_texts(&text);
    for name in strategies_of(&out) {
        assert!(texts.contains(&name), "{name}: {texts:?}");
    }
    // `merge` draws the same figure from the shards.
    let (a, b) = (
        tmp_file("gates-plot-1.tsv", ""),
        tmp_file("gates-plot-2.tsv", ""),
    );
    gates_sweep(&["--shard", "1/2"], &a);
    gates_sweep(&["--shard", "2/2"], &b);
    let merged_svg = out.with_file_name("gates-plot-merged.svg");
    let o = merge(
        &[&a, &b],
        Some(&out.with_file_name("gates-plot-merged.tsv")),
        Some(&merged_svg),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(&merged_svg).expect("plot written"),
        text
    );
}

/// The strategies a table's settings line names.
fn strategies_of(table: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(table).expect("written");
    let first = text.lines().next().unwrap_or_default();
    let list = first
        .split('\t')
        .find_map(|f| f.strip_prefix("strategies="))
        .unwrap_or_else(|| panic!("no strategies in {first}"));
    list.split(',').map(String::from).collect()
}

/// `experiment strategies` on the pick-and-place example, with `threads` rayon threads.
fn strategies_sweep(extra: &[&str], out: &std::path::Path, threads: &str) -> String {
    let o = ctask()
        .env("RAYON_NUM_THREADS", threads)
        .args(["experiment", "strategies"])
        .arg(example("pick_place.ctask"))
        .args([
            "--trials",
            "3",
            "--strategies",
            "all",
            "--budgets",
            "50,200,5000",
        ])
        .args(["--seed", "7", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn strategies_writes_a_row_per_trial_the_same_for_any_thread_count() {
    let one = tmp_file("strategies-1.tsv", "");
    let svg = one.with_file_name("strategies.svg");
    let err = strategies_sweep(&["--plot", svg.to_str().expect("a UTF-8 path")], &one, "1");
    let text = std::fs::read_to_string(&one).expect("written");
    let settings = text.lines().next().unwrap_or_default();
    assert!(
        settings.starts_with("# ctask experiment strategies\tfile=")
            && settings.contains("\ttask=move_glass\ttrials=3\t")
            && settings.contains("\tbudgets=50,200,5000\tseed=7\tfocus=0\t"),
        "{settings}"
    );
    let names = strategies_of(&one);
    assert!(names.len() >= 4, "{names:?}");
    let rows = untimed(&one);
    assert_eq!(rows[0], "trial\tstrategy\tsolved\titerations");
    assert_eq!(rows.len(), 1 + 3 * names.len());
    for (n, row) in rows[1..].iter().enumerate() {
        let cols: Vec<&str> = row.split('\t').collect();
        assert_eq!(cols[0], (n / names.len()).to_string(), "{row}");
        assert_eq!(cols[1], names[n % names.len()], "{row}");
        assert!(cols[2] == "0" || cols[2] == "1", "{row}");
        let iterations: u64 = cols[3].parse().expect("iterations");
        assert!(iterations <= 5000, "{row}");
    }
    // The summary gives the success rate per budget and the statistics per strategy.
    assert!(
        err.contains("success within") && err.contains("5000"),
        "{err}"
    );
    assert!(err.contains("median") && err.contains("z-test"), "{err}");
    for name in &names {
        assert!(err.contains(name.as_str()), "{err}");
    }
    let plot = std::fs::read_to_string(&svg).expect("plot written");
    assert!(plot.starts_with("<svg"), "{}", &plot[..plot.len().min(80)]);
    let texts = svg_texts(&plot);
    assert!(
        texts.iter().any(|t| t.starts_with("Task move_glass (")),
        "title: {texts:?}"
    );
    for name in &names {
        assert!(texts.contains(name), "{name}: {texts:?}");
    }
    let two = tmp_file("strategies-2.tsv", "");
    strategies_sweep(&[], &two, "2");
    assert_eq!(untimed(&two), rows);
}

#[test]
fn strategies_shards_merge_into_the_unsharded_table() {
    let whole = tmp_file("strategies-whole.tsv", "");
    let err = strategies_sweep(&[], &whole, "2");
    let (a, b) = (
        tmp_file("strategies-s1.tsv", ""),
        tmp_file("strategies-s2.tsv", ""),
    );
    strategies_sweep(&["--shard", "1/2"], &a, "2");
    strategies_sweep(&["--shard", "2/2"], &b, "2");
    let merged = tmp_file("strategies-merged.tsv", "");
    let o = merge(&[&b, &a], Some(&merged), None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(untimed(&merged), untimed(&whole));
    // The merged table's settings are the unsharded run's.
    let first = |p: &std::path::Path| {
        std::fs::read_to_string(p)
            .expect("written")
            .lines()
            .next()
            .map(String::from)
    };
    assert_eq!(first(&merged), first(&whole));
    let summary = |s: &str| -> Vec<String> {
        without_rates(s)
            .into_iter()
            .filter(|l| !l.contains("iteration limit"))
            .collect()
    };
    assert_eq!(summary(&String::from_utf8_lossy(&o.stderr)), summary(&err));
    // A shard missing, or one of another sweep, is refused.
    let o = merge(&[&a], None, None);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("shard 2/2 is missing"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let gates = tmp_file("strategies-gates.tsv", "");
    gates_sweep(&["--shard", "2/2"], &gates);
    let o = merge(&[&a, &gates], None, None);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn strategies_refuses_bad_arguments_with_a_diagnostic() {
    let out = tmp_file("strategies-bad.tsv", "");
    let pick = example("pick_place.ctask");
    // One trial of ten iterations, unless `extra` says otherwise.
    let run = |file: &std::path::Path, extra: &[&str]| {
        let mut c = ctask();
        c.args(["experiment", "strategies"]).arg(file);
        for (flag, value) in [("--trials", "1"), ("--budgets", "10")] {
            if !extra.contains(&flag) {
                c.args([flag, value]);
            }
        }
        let o = c.arg("--out").arg(&out).args(extra).output().expect("runs");
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, err) = run(&pick, &["--task", "no_such_task"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("has no task `no_such_task`"), "{err}");
    let (code, err) = run(&pick, &["--strategies", "greedy"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("no policy `greedy`"), "{err}");
    let (code, err) = run(&pick, &["--budgets", "10,zero"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("--budgets"), "{err}");
    for extra in [
        ["--shard", "3/2"],
        ["--time-limit", "0"],
        ["--focus", "2"],
        ["--trials", "0"],
    ] {
        let (code, err) = run(&pick, &extra);
        assert_eq!(code, Some(1), "{extra:?}");
        assert!(err.contains("error:"), "{err}");
    }
    let (code, err) = run(std::path::Path::new("/nonexistent/a.ctask"), &[]);
    assert_eq!(code, Some(1));
    assert!(err.contains("/nonexistent/a.ctask"), "{err}");
    // A file with errors is rendered with its location, as `ctask check` shows it.
    let bad = tmp_file("bad.ctask", "task t {\n  nonsense here\n}\n");
    let (code, err) = run(&bad, &[]);
    assert_eq!(code, Some(1));
    assert!(err.contains("bad.ctask:"), "{err}");
}

#[test]
fn strategies_runs_a_gate_world_task_too() {
    let out = tmp_file("strategies-gates-task.tsv", "");
    let o = ctask()
        .args(["experiment", "strategies"])
        .arg(example("gates.ctask"))
        .args(["--trials", "4", "--strategies", "normalized,mcts"])
        .args(["--budgets", "10,10000", "--seed", "2", "--out"])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = untimed(&out);
    assert_eq!(rows.len(), 1 + 4 * 2, "{rows:?}");
    for row in &rows[1..] {
        let cols: Vec<&str> = row.split('\t').collect();
        assert!(cols[2] == "0" || cols[2] == "1", "{row}");
        let iterations: u64 = cols[3].parse().expect("iterations");
        assert!(iterations <= 10_000, "{row}");
    }
}
