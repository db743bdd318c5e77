//! `ctask run --execute`: the robot moved over the trajectory tree while the search runs,
//! its trace in the plan document, and `ctask validate` replaying that trace.

use std::path::Path;
use std::process::Output;

mod common;
use common::*;

/// Runs pick_place with `extra` flags and returns the document.
fn run_pick_place(seed: &str, extra: &[&str], out: &Path) -> serde_json::Value {
    let o = ctask()
        .arg("run")
        .arg(example("pick_place.ctask"))
        .args(["--seed", seed, "--no-timing", "-q", "-o"])
        .arg(out)
        .args(extra)
        .output()
        .expect("runs");
    assert_exit(&o, 0, "ctask run");
    serde_json::from_slice(&std::fs::read(out).expect("the document")).expect("JSON")
}

fn validate(path: &Path) -> Output {
    ctask().arg("validate").arg(path).output().expect("runs")
}

#[test]
fn the_executed_trace_validates_and_the_same_seed_repeats_it() {
    // Seed 3 at this rate sends the greedy robot down a branch it has to back out of.
    let flags = ["--execute", "--traversal", "greedy", "--exec-rate", "0.5"];
    let (a, b) = (tmp("a.json"), tmp("b.json"));
    let doc = run_pick_place("3", &flags, &a);
    run_pick_place("3", &flags, &b);
    assert_eq!(
        std::fs::read(&a).expect("a"),
        std::fs::read(&b).expect("b"),
        "same seed, same trace"
    );
    let x = &doc["execution"];
    assert_eq!(x["traversal"], "greedy");
    let trace = x["trace"].as_array().expect("a trace");
    assert!(
        trace.iter().any(|t| t["forward"] == false),
        "a reversal: {trace:?}"
    );
    assert!(trace.iter().any(|t| t["after_plan"] == false));
    assert!(trace.last().is_some_and(|t| t["after_plan"] == true));
    let after = x["cost_after_plan"].as_f64().expect("a solved run's cost");
    assert!(after > 0.0 && after <= x["cost"].as_f64().expect("the cost"));
    let v = validate(&a);
    assert_exit(&v, 0, "ctask validate");
    let out = String::from_utf8_lossy(&v.stdout);
    assert!(
        out.contains(&format!("{} executed edges", trace.len())),
        "{out}"
    );
}

#[test]
fn a_jump_in_the_executed_trace_is_refused() {
    let a = tmp("jump.json");
    let mut doc = run_pick_place("1", &["--execute", "--traversal", "conservative"], &a);
    let trace = doc["execution"]["trace"].as_array_mut().expect("a trace");
    let k = trace
        .iter()
        .rposition(|t| t["segment"]["group"] == "base")
        .expect("the robot drove its base");
    assert!(k > 0, "the base moves again after the grasp");
    // Teleport the base: the edge no longer starts where the one before it ended.
    let w = &mut trace[k]["segment"]["path"][0][0];
    *w = serde_json::json!(w.as_f64().expect("a number") + 0.3);
    std::fs::write(&a, serde_json::to_vec(&doc).expect("JSON")).expect("write");
    let v = validate(&a);
    assert_exit(&v, 1, "ctask validate");
    let err = String::from_utf8_lossy(&v.stderr);
    assert!(err.contains(&format!("executed edge {k}")), "{err}");
    assert!(err.contains("waypoint 0 puts"), "{err}");
}

#[test]
fn the_robot_leaves_the_search_alone() {
    let plain = run_pick_place("2", &[], &tmp("plain.json"));
    assert!(plain.get("execution").is_none());
    for traversal in ["dynamic", "greedy", "expected:1.5", "conservative"] {
        let name = format!("exec-{}.json", traversal.replace(':', "-"));
        let flags = ["--execute", "--traversal", traversal, "--exec-rate", "0.5"];
        let doc = run_pick_place("2", &flags, &tmp(&name));
        assert_eq!(
            doc["stats"]["iterations"], plain["stats"]["iterations"],
            "{traversal}"
        );
        assert_eq!(doc["segments"], plain["segments"], "{traversal}");
        assert_eq!(doc["execution"]["traversal"], traversal);
    }
}

#[test]
fn bad_execution_flags_exit_1_and_say_why() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["--execute", "--traversal", "fastest"],
            "unknown traversal `fastest`",
        ),
        (&["--execute", "--traversal", "expected:0.5"], "at least 1"),
        (&["--traversal", "greedy"], "need `--execute`"),
        (&["--execute", "--exec-rate=-1"], "--exec-rate"),
        (&["--edge-cost", "duration"], "need `--execute`"),
        (
            &["--execute", "--edge-cost", "fast"],
            "unknown edge cost `fast`",
        ),
        (
            &["--execute", "--edge-cost", "length:wheels=2"],
            "names group `wheels`, but the robot's groups are",
        ),
    ];
    for (flags, expect) in cases {
        let o = ctask()
            .arg("run")
            .arg(example("pick_place.ctask"))
            .args(["-q"])
            .args(flags)
            .output()
            .expect("runs");
        assert_exit(&o, 1, &format!("{flags:?}"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expect), "{flags:?}: {err}");
    }
}

#[test]
fn an_edge_cost_model_is_recorded_and_the_validator_measures_by_it() {
    let plain = run_pick_place("2", &["--execute"], &tmp("length.json"));
    let path = tmp("duration.json");
    let flags = ["--execute", "--edge-cost", "duration:base=0.5,arm=2"];
    let doc = run_pick_place("2", &flags, &path);
    assert!(
        plain["execution"].get("edge_cost").is_none(),
        "length is the default"
    );
    assert_eq!(doc["execution"]["edge_cost"], "duration:arm=2,base=0.5");
    // The model changes what the robot pays, never what the search finds.
    assert_eq!(doc["segments"], plain["segments"]);
    assert_ne!(doc["execution"]["cost"], plain["execution"]["cost"]);
    assert_exit(&validate(&path), 0, "the duration trace validates");
    // Claiming the default model for costs measured in seconds is found.
    let mut text = std::fs::read_to_string(&path).expect("the document");
    text = text.replace("\"edge_cost\": \"duration:arm=2,base=0.5\",", "");
    let claimed = tmp("claimed.json");
    std::fs::write(&claimed, text).expect("written");
    let v = validate(&claimed);
    assert_exit(&v, 1, "costs not measured as the document says");
    let out = format!(
        "{}{}",
        String::from_utf8_lossy(&v.stdout),
        String::from_utf8_lossy(&v.stderr)
    );
    assert!(out.contains("its path measures"), "{out}");
}
