//! `ctask render` and `ctask graph --format svg` as a user calls them: a picture is written
//! whole, and a document that cannot be drawn (too large, an unknown shape, a missing field,
//! not JSON) ends with a clear error, exit 1 and no file left behind.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::*;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../ctask-render/tests/data")
        .join(name)
}

fn render(plan: &Path, out: &Path, tree: bool) -> Output {
    let mut c = ctask();
    c.arg("render");
    if tree {
        c.arg("--tree");
    }
    c.arg(plan).arg("-o").arg(out).output().expect("runs")
}

/// Nothing but `keep` in the directory of `out`: no picture, no temporary file.
fn nothing_left(out: &Path) {
    assert!(!out.exists(), "{} was written", out.display());
    let dir = out.parent().expect("a directory");
    let stray: Vec<String> = std::fs::read_dir(dir)
        .expect("readable")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(stray.is_empty(), "temporary files left: {stray:?}");
}

fn fails_with(o: &Output, words: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(words), "expected `{words}` in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn render_writes_the_plan_and_the_tree_as_svg() {
    let (plan, tree) = (tmp("plan.svg"), tmp("tree.svg"));
    let o = render(&data("pick_place_tree.json"), &plan, false);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let svg = std::fs::read_to_string(&plan).expect("written");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("From the side"));
    let o = render(&data("pick_place_tree.json"), &tree, true);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        std::fs::read_to_string(&tree)
            .expect("written")
            .contains("Trajectory tree")
    );
}

#[test]
fn an_unknown_output_kind_is_refused() {
    let out = tmp("plan.png");
    fails_with(
        &render(&data("pick_place_tree.json"), &out, false),
        "`.svg` or `.html`",
    );
    nothing_left(&out);
}

#[test]
fn a_document_past_the_size_limit_is_refused_without_being_read() {
    let big = tmp("big.json");
    // A sparse file: 100 MB long, nothing written.
    std::fs::File::create(&big)
        .and_then(|f| f.set_len(100_000_000))
        .expect("a large file");
    let out = tmp("big.svg");
    fails_with(&render(&big, &out, false), "at most 64 MiB");
    nothing_left(&out);
    let _ = std::fs::remove_file(&big);
}

/// The test document, changed by `edit` and written to `name`.
fn edited(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> PathBuf {
    let text = std::fs::read_to_string(data("pick_place_tree.json")).expect("readable");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    edit(&mut v);
    let path = tmp(name);
    std::fs::write(&path, v.to_string()).expect("written");
    path
}

#[test]
fn an_unknown_shape_kind_is_an_error() {
    let doc = edited("torus.json", |v| {
        v["world"]["objects"][0]["shape"] = serde_json::json!({"torus": {"r": 1.0}});
    });
    let out = tmp("torus.svg");
    fails_with(&render(&doc, &out, false), "unknown variant `torus`");
    nothing_left(&out);
}

#[test]
fn a_missing_field_is_an_error() {
    let doc = edited("nofinal.json", |v| {
        v.as_object_mut().expect("an object").remove("final");
    });
    let out = tmp("nofinal.svg");
    fails_with(&render(&doc, &out, false), "missing field `final`");
    nothing_left(&out);
}

#[test]
fn a_pose_that_is_not_a_number_is_an_error() {
    // JSON has no NaN; a writer that had one writes `null`.
    let doc = edited("nan.json", |v| {
        v["world"]["objects"][0]["pose"][0] = serde_json::Value::Null;
    });
    let out = tmp("nan.svg");
    fails_with(
        &render(&doc, &out, false),
        "does not match the ctask-plan/1 format",
    );
    nothing_left(&out);
}

#[test]
fn a_tree_picture_of_a_document_without_a_tree_says_how_to_get_one() {
    let doc = edited("notree.json", |v| {
        v.as_object_mut().expect("an object").remove("tree");
    });
    let out = tmp("notree.svg");
    fails_with(&render(&doc, &out, true), "ctask run --tree");
    nothing_left(&out);
}

#[test]
fn an_existing_picture_survives_a_failed_render() {
    let out = tmp("kept.svg");
    std::fs::write(&out, "<svg/>").expect("written");
    let doc = edited("broken.json", |v| {
        v["segments"][0]["group"] = serde_json::json!("nowhere");
    });
    fails_with(&render(&doc, &out, false), "no group `nowhere`");
    assert_eq!(
        std::fs::read_to_string(&out).expect("still there"),
        "<svg/>"
    );
}

#[test]
fn graph_draws_the_hierarchy_as_svg() {
    let example = example("pick_place.ctask");
    let o = ctask()
        .arg("graph")
        .arg(example)
        .args(["--format", "svg"])
        .output()
        .expect("runs");
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let svg = String::from_utf8(o.stdout).expect("UTF-8");
    assert!(svg.starts_with("<svg"));
    for text in [
        "drive_near(glass)",
        "[sequence] pick_place.ctask:",
        "detach glass",
    ] {
        assert!(svg.contains(text), "{text}");
    }
}
