//! `ctask run`, `ctask validate` and `ctask graph` as a user calls them.

mod common;
use common::*;
use std::ffi::OsStr;
use std::process::Command;

/// `ctask run` of `file` with `flags`.
fn run(file: impl AsRef<OsStr>, flags: &[&str]) -> Command {
    let mut c = ctask();
    c.arg("run").arg(file).args(flags);
    c
}

#[test]
fn run_writes_a_document_that_validate_accepts_and_the_same_seed_repeats() {
    let (a, b) = (tmp("a.json"), tmp("b.json"));
    for out in [&a, &b] {
        let o = run(
            example("pick_place.ctask"),
            &["--seed", "3", "--no-timing", "-o"],
        )
        .arg(out)
        .output()
        .expect("runs");
        assert_exit(&o, 0, "ctask");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("solved in"), "{err}");
        assert!(err.contains("collision checking"), "{err}");
    }
    let (ta, tb) = (std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
    assert_eq!(ta, tb, "same seed, same document");
    let doc: serde_json::Value = serde_json::from_slice(&ta).expect("JSON");
    assert_eq!(doc["format"], "ctask-plan/1");
    assert_eq!(doc["solved"], true);
    assert_eq!(doc["goal"]["satisfied"], true);
    let v = ctask().arg("validate").arg(&a).output().expect("runs");
    assert_exit(&v, 0, "ctask");
}

#[test]
fn view_writes_the_viewer_beside_the_plan_and_prints_its_path() {
    let plan = tmp("viewed.json");
    let o = run(
        example("pick_place.ctask"),
        &["--no-timing", "-q", "--view", "-o"],
    )
    .arg(&plan)
    .output()
    .expect("runs");
    assert_exit(&o, 0, "ctask");
    let page = plan.with_extension("html");
    let out = String::from_utf8_lossy(&o.stdout);
    let shown = std::fs::canonicalize(&page).expect("the page was written");
    assert_eq!(
        out.trim(),
        format!("view the plan: file://{}", shown.display())
    );
    let html = std::fs::read_to_string(&page).expect("the page");
    assert!(html.starts_with("<!DOCTYPE html>"), "{}", &html[..100]);
    assert!(html.contains("\"task\":\"move_glass\""));
    // The viewer needs the plan beside which it goes.
    let o = run(example("pick_place.ctask"), &["--view"])
        .output()
        .expect("runs");
    assert_exit(&o, 2, "ctask");
    assert!(String::from_utf8_lossy(&o.stderr).contains("--output"));
}

#[test]
fn validate_names_the_segment_a_corrupted_document_breaks() {
    let a = tmp("c.json");
    let o = run(example("blocks_rearrange.ctask"), &["-q", "-o"])
        .arg(&a)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(0));
    let mut doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&a).expect("doc")).expect("JSON");
    // Teleport the arm: the first waypoint of the first motion no longer continues the start.
    let w = &mut doc["segments"][0]["path"][0][0];
    *w = serde_json::json!(w.as_f64().expect("a number") + 0.5);
    std::fs::write(&a, serde_json::to_vec(&doc).expect("JSON")).expect("write");
    let v = ctask().arg("validate").arg(&a).output().expect("runs");
    assert_eq!(v.status.code(), Some(1));
    let err = String::from_utf8_lossy(&v.stderr);
    assert!(err.contains("segment 0"), "{err}");
    // Not JSON at all: exit 2 with a position.
    std::fs::write(&a, b"{\"format\": ").expect("write");
    let v = ctask().arg("validate").arg(&a).output().expect("runs");
    assert_eq!(v.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&v.stderr).contains("line 1"));
}

#[test]
fn an_exhausted_budget_exits_3_and_still_writes_the_document() {
    let a = tmp("d.json");
    let o = run(
        example("three_glasses_bin.ctask"),
        &["--max-iterations", "5", "-o"],
    )
    .arg(&a)
    .output()
    .expect("runs");
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("iteration budget"), "{err}");
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&a).expect("doc")).expect("JSON");
    assert_eq!(doc["solved"], false);
    assert_eq!(doc["stats"]["iterations"], 5);
    // The partial plan is valid, but validating it does not report success.
    let v = ctask().arg("validate").arg(&a).output().expect("runs");
    assert_exit(&v, 3, "validate of a partial plan");
    assert!(String::from_utf8_lossy(&v.stdout).contains("valid"));
    assert!(String::from_utf8_lossy(&v.stderr).contains("not solved"));
}

#[test]
fn without_task_the_file_runs_its_own_task_and_not_an_imported_one() {
    let dir = tmp("imports");
    std::fs::create_dir_all(&dir).expect("a folder");
    std::fs::copy(example("pick_place.ctask"), dir.join("lib.ctask")).expect("copy");
    let main = dir.join("main.ctask");
    std::fs::write(
        &main,
        "import \"lib.ctask\"\n\ntask mine in kitchen = pick_place(glass, table_b) goal resting_on(glass, table_b)\n",
    )
    .expect("write");
    let o = run(&main, &["--seed", "2", "-o"])
        .arg(dir.join("plan.json"))
        .output()
        .expect("runs");
    assert_exit(&o, 0, "run");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("task `mine`: solved"), "{err}");
    // A file with no task of its own names the imported ones rather than running one.
    let only = dir.join("only_imports.ctask");
    std::fs::write(&only, "import \"lib.ctask\"\n").expect("write");
    let o = run(&only, &[]).output().expect("runs");
    assert_exit(&o, 1, "run without a task of its own");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no task of its own") && err.contains("move_glass"),
        "{err}"
    );
}

#[test]
fn input_errors_exit_1_with_a_located_diagnostic() {
    let bad = tmp("bad.ctask");
    std::fs::write(&bad, "task t in nowhere = hand open\n").expect("write");
    let o = run(&bad, &[]).output().expect("runs");
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.ctask"));
    let o = run(example("pick_place.ctask"), &["--task", "nope"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("move_glass"));
}

#[test]
fn gates_plans_in_the_gate_world_and_validate_rechecks_it() {
    let (a, b) = (tmp("g1.json"), tmp("g2.json"));
    for out in [&a, &b] {
        let o = run(
            example("gates.ctask"),
            &["--focus", "0", "--policy", "mcts", "-o"],
        )
        .arg(out)
        .output()
        .expect("runs");
        assert_exit(&o, 0, "ctask");
    }
    let text = std::fs::read(&a).expect("written");
    assert_eq!(
        text,
        std::fs::read(&b).expect("written"),
        "same seed, same plan"
    );
    let doc: serde_json::Value = serde_json::from_slice(&text).expect("JSON");
    assert_eq!(doc["format"], "ctask-gates/1");
    assert_eq!(doc["solved"], true);
    assert_eq!(doc["walls"].as_array().map(Vec::len), Some(8));
    assert_eq!(doc["crossings"].as_array().map(Vec::len), Some(8));
    assert_eq!(
        doc["transitions"].as_array().map(|t| t.len() as u64),
        doc["iterations"].as_u64()
    );
    let v = ctask().arg("validate").arg(&a).output().expect("runs");
    assert_exit(&v, 0, "ctask");
    // A crossing moved out of its gate is caught.
    let mut bad = doc.clone();
    bad["crossings"][3] = serde_json::json!(1.5);
    let c = tmp("g-bad.json");
    std::fs::write(&c, bad.to_string()).expect("write");
    let v = ctask().arg("validate").arg(&c).output().expect("runs");
    assert_eq!(v.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&v.stderr).contains("crossing 4"));
}

#[test]
fn errors_on_a_long_line_are_shown_as_excerpts() {
    // A 1 MB line with an unknown name near its end, in `run` and `graph` as in `check`.
    let long = tmp("long.ctask");
    let calls = "f(nothing) ".repeat(90_000);
    std::fs::write(
        &long,
        format!("action f(x: object) = sequence {{ }}\ntask t in w = sequence {{ {calls}}}\n"),
    )
    .expect("write");
    for cmd in ["run", "graph"] {
        let o = ctask().arg(cmd).arg(&long).output().expect("runs");
        assert_eq!(o.status.code(), Some(1), "{cmd}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("long.ctask:2:"),
            "{cmd}: {}",
            &err[..err.len().min(2000)]
        );
        assert!(
            o.stderr.len() < 100_000,
            "{cmd}: the line is shown as an excerpt, not printed whole ({} bytes)",
            o.stderr.len()
        );
    }
}

#[test]
fn graph_prints_the_hierarchy_as_dot_and_json() {
    let o = ctask()
        .arg("graph")
        .arg(example("pick_place.ctask"))
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(0));
    let dot = String::from_utf8_lossy(&o.stdout);
    assert!(dot.starts_with("digraph ctask {"), "{dot}");
    assert!(dot.contains("attach glass"), "{dot}");
    let o = ctask()
        .arg("graph")
        .arg(example("blocks_rearrange.ctask"))
        .args(["--format", "json"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let actions = v["actions"].as_array().expect("actions");
    let plan = actions
        .iter()
        .find(|a| a["kind"] == "plan")
        .expect("the PDDL action");
    assert_eq!(plan["line"], 92);
    assert!(actions.iter().all(|a| a["line"].as_u64().is_some()));
}

/// Ctrl-C (SIGINT) stops a run cleanly: exit 3, the summary says so, and the document of
/// the partial plan is written.
#[cfg(unix)]
#[test]
fn ctrl_c_stops_the_run_and_writes_what_it_has() {
    // The pick-and-place task with the target table fenced in: the base fits inside the
    // pen but can never drive in, so the search would go on for as long as it is allowed.
    let src = std::fs::read_to_string(example("pick_place.ctask")).expect("the example");
    let wall = "  obstacle wall:   box(0.1, 3.0, 1.0)  at (0.6, -0.9, 0.5)\n";
    assert!(src.contains(wall), "the example still has its wall");
    let pen = concat!(
        "  obstacle pen_n:  box(3.2, 0.1, 1.0)  at (-2.0, 3.1, 0.5)\n",
        "  obstacle pen_s:  box(3.2, 0.1, 1.0)  at (-2.0, -0.1, 0.5)\n",
        "  obstacle pen_e:  box(0.1, 3.2, 1.0)  at (-0.4, 1.5, 0.5)\n",
        "  obstacle pen_w:  box(0.1, 3.2, 1.0)  at (-3.6, 1.5, 0.5)\n",
    );
    let input = tmp("pen.ctask");
    std::fs::write(&input, src.replace(wall, &format!("{wall}{pen}"))).expect("write");
    let out = tmp("pen.json");
    let mut child = run(
        &input,
        &["--max-iterations", "1000000000", "--timeout", "600", "-o"],
    )
    .arg(&out)
    .stdout(std::process::Stdio::piped())
    .stderr(std::process::Stdio::piped())
    .spawn()
    .expect("starts");
    // Let the search get going, then interrupt it as a terminal's Ctrl-C would.
    std::thread::sleep(std::time::Duration::from_secs(2));
    let sent = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(sent.success());
    // A run that ignored the signal would go on for ten minutes; give up long before.
    let mut waited = 0;
    while child.try_wait().expect("wait").is_none() {
        if waited == 600 {
            let _ = child.kill();
            panic!("ctask run did not stop within a minute of SIGINT");
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        waited += 1;
    }
    let o = child.wait_with_output().expect("output");
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("interrupted"), "{err}");
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&out).expect("the document is written"))
            .expect("JSON");
    assert_eq!(doc["solved"], false);
}

#[test]
fn every_policy_is_accepted_and_help_names_the_thesis_strategies() {
    for policy in ["random", "normalized", "backtracking", "mcts"] {
        let o = run(
            example("three_glasses_bin.ctask"),
            &["--max-iterations", "5", "--focus", "0", "--policy", policy],
        )
        .output()
        .expect("runs");
        assert_exit(&o, 3, policy);
    }
    let o = run(example("three_glasses_bin.ctask"), &["--policy", "greedy"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("mcts") && err.contains("backtracking"),
        "{err}"
    );
    let o = ctask().args(["run", "--help"]).output().expect("runs");
    // Help may be wrapped to a width, so words are compared without their line breaks.
    let help = String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        help.contains("With `--focus 0`, `normalized` and `mcts` are the thesis'"),
        "{help}"
    );
    assert!(help.contains("thesis"), "{help}");
}

#[test]
fn a_gate_world_off_the_specification_is_refused_on_its_world() {
    let text = std::fs::read_to_string(example("gates.ctask"))
        .expect("the example")
        .replace("gates: 3,", "gates: 4,");
    let path = tmp("gates4.ctask");
    std::fs::write(&path, text).expect("written");
    let o = run(&path, &[]).output().expect("runs");
    assert_exit(&o, 1, "gates: 4");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("R0001") && err.contains("3 gates"), "{err}");
    assert!(
        err.contains("gates4.ctask:4:"),
        "located on the world: {err}"
    );
}

#[test]
fn an_unsolved_run_names_the_action_that_never_succeeded_and_explain_lists_the_reasons() {
    let file = tmp("blocked.ctask");
    std::fs::write(
        &file,
        r#"
robot arm {
  chain arm from base at (0, 0, 0.75) {
    joint j1 revolute axis z limit -2.9..2.9 link capsule(r: 0.05, len: 0.3)
    joint j2 revolute axis y limit -1.7..1.7 link capsule(r: 0.05, len: 0.3)
  }
  hand gripper on arm { open 0.08 closed 0.0 tcp (0, 0, 0.1) }
  config bent: arm = [0, 1.5]
}
world lab {
  robot arm at (0, 0)
  obstacle left:  box(0.3, 0.3, 0.3) at (0.45, 0, 0.9)
  obstacle right: box(0.3, 0.3, 0.3) at (-0.45, 0, 0.9)
}
task bend in lab = move arm to bent via birrt
"#,
    )
    .expect("written");
    let o = run(&file, &["--explain", "--no-timing"])
        .output()
        .expect("runs");
    assert_exit(&o, 3, "ctask");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("never succeeded: bend/move arm"), "{err}");
    assert!(
        err.contains("its last failure: the target configuration is in collision: link `"),
        "{err}"
    );
    // The table lists the move with its attempts and, below it, the reason and its count.
    let table = err.split("successes  action").nth(1).expect("the table");
    assert!(
        table.contains("× the target configuration is in collision"),
        "{err}"
    );
}

/// `--policy directed` on table clearing: the slide's failures name the glass in the way,
/// the plan moves glasses only before it slides the plate, it validates, and the same seed
/// repeats it byte for byte.
#[test]
fn the_directed_policy_clears_the_table_with_a_valid_repeatable_plan() {
    let (a, b) = (tmp("directed-a.json"), tmp("directed-b.json"));
    for out in [&a, &b] {
        let o = run(
            example("table_clearing.ctask"),
            &[
                "--task",
                "clear_table",
                "--policy",
                "directed",
                "--seed",
                "3",
            ],
        )
        .args(["--no-timing", "-q", "-o"])
        .arg(out)
        .output()
        .expect("runs");
        assert_exit(&o, 0, "ctask");
    }
    let (ta, tb) = (std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
    assert_eq!(ta, tb, "same seed, same document");
    let doc: serde_json::Value = serde_json::from_slice(&ta).expect("JSON");
    assert_eq!(doc["solved"], true);
    let attached: Vec<&str> = doc["segments"]
        .as_array()
        .expect("segments")
        .iter()
        .filter(|s| s["kind"] == "attach")
        .filter_map(|s| s["object"].as_str())
        .collect();
    let first_plate = attached
        .iter()
        .position(|o| *o == "plate")
        .expect("the plate is held");
    assert!(
        attached[..first_plate]
            .iter()
            .all(|o| o.starts_with("glass")),
        "{attached:?}"
    );
    let v = ctask().arg("validate").arg(&a).output().expect("runs");
    assert_exit(&v, 0, "ctask");
}
