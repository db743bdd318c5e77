//! `ctask check` end to end: the real binary on real files, its exit codes, its JSON, and
//! snapshots of the rendered diagnostics. Snapshots live in `tests/snapshots/`; run with
//! `UPDATE_SNAPSHOTS=1` to rewrite them after an intended change, and review the diff.

use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::*;

/// Runs `ctask check` from the repository root, so that paths in the output are relative.
fn check(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ctask"))
        .arg("check")
        .args(args)
        .current_dir(root())
        .env_remove("NO_COLOR")
        .output()
        .expect("the ctask binary runs")
}

#[test]
fn every_example_checks_clean() {
    let mut examples: Vec<String> = std::fs::read_dir(root().join("examples"))
        .expect("examples/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ctask"))
        .map(|p| {
            format!(
                "examples/{}",
                p.file_name().expect("a file").to_string_lossy()
            )
        })
        .collect();
    examples.sort();
    assert!(examples.len() >= 5, "{examples:?}");
    let args: Vec<&str> = examples.iter().map(String::as_str).collect();
    let out = check(&args);
    assert_eq!(code(&out), 0, "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn errors_exit_1_and_render_without_colour_off_a_terminal() {
    let out = check(&["tests/fixtures/ctask/err/unknown-names.ctask"]);
    assert_eq!(code(&out), 1);
    let stderr = String::from_utf8(out.stderr).expect("utf-8");
    assert!(
        stderr.contains("[C0101] Error: unknown action `pik`"),
        "{stderr}"
    );
    assert!(
        !stderr.contains('\u{1b}'),
        "no escape codes when stderr is a pipe"
    );
}

#[test]
fn warnings_alone_exit_0() {
    let out = check(&["tests/fixtures/ctask/ok/unused.ctask"]);
    assert_eq!(code(&out), 0);
    assert!(String::from_utf8_lossy(&out.stderr).contains("C0801"));
}

#[test]
fn unreadable_files_and_usage_errors_exit_2() {
    let out = check(&["no/such/file.ctask"]);
    assert_eq!(code(&out), 2);
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read"));
    let out = check(&[]);
    assert_eq!(code(&out), 2, "a missing FILE is a usage error");
    let out = check(&["--format", "yaml", "examples/gates.ctask"]);
    assert_eq!(code(&out), 2);
    // One unreadable file among readable ones still checks the others.
    let out = check(&[
        "examples/gates.ctask",
        "no/such/file.ctask",
        "--format",
        "json",
    ]);
    assert_eq!(code(&out), 2);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert!(v["diagnostics"].is_array());
}

#[test]
fn json_has_the_editor_shape() {
    let p = tmp_file(
        "shape.ctask",
        "world w {\n  object o: box(1, 1, 1) at (0, 0, 0.5)\n}\ntask t in w = grasp(o)\n"
            .as_bytes(),
    );
    let out = check(&["--format", "json", p.to_str().expect("utf-8 path")]);
    assert_eq!(code(&out), 1);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let diags = v["diagnostics"].as_array().expect("an array");
    assert_eq!(diags.len(), 1, "{v}");
    let d = &diags[0];
    assert_eq!(d["code"], "C0101");
    assert_eq!(d["severity"], "error");
    assert_eq!(d["message"], "unknown action `grasp`");
    assert!(d["file"].as_str().expect("a path").ends_with("shape.ctask"));
    let text = std::fs::read_to_string(&p).expect("written");
    let start = text.find("grasp").expect("present") as u64;
    assert_eq!(d["span"]["start"], start);
    assert_eq!(d["span"]["end"], start + 5);
    assert_eq!(d["range"]["start"]["line"], 3);
    assert_eq!(d["range"]["start"]["character"], 14);
    assert_eq!(d["range"]["end"]["character"], 19);
    assert!(d["labels"].is_array());
    assert!(d["hint"].is_null());
    // Labels carry the same fields.
    let p = tmp_file(
        "labels.ctask",
        b"action a = hand open\naction a = hand close\n",
    );
    let out = check(&["--format", "json", p.to_str().expect("utf-8 path")]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let dup = v["diagnostics"]
        .as_array()
        .expect("an array")
        .iter()
        .find(|d| d["code"] == "C0201")
        .expect("the duplicate is reported");
    let l = &dup["labels"][0];
    assert_eq!(l["message"], "first defined here");
    assert!(
        l["span"]["start"].is_u64() && l["range"]["end"]["line"].is_u64(),
        "{v}"
    );
}

#[test]
fn bad_bytes_are_a_diagnostic_not_a_crash() {
    let p = tmp_file("binary.ctask", [0x00, 0xff, 0xfe, 0x41, 0x80]);
    let out = check(&["--format", "json", p.to_str().expect("utf-8 path")]);
    assert_eq!(code(&out), 1);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(v["diagnostics"][0]["code"], "E0001");
    let long = format!("{}\n", "x".repeat(3 << 20));
    let p = tmp_file("long.ctask", long.as_bytes());
    let out = check(&[p.to_str().expect("utf-8 path")]);
    assert_eq!(code(&out), 1);
    assert!(
        out.stderr.len() < 10_000,
        "a long line is shown as an excerpt, not printed whole"
    );
}

#[test]
fn an_excerpt_of_a_long_line_names_the_true_column() {
    // 1000 spaces, then an item with an unknown name: the report shows an excerpt of the
    // line, and its header the column in the file.
    let src = format!("{}task t in w = a()\n", " ".repeat(1000));
    let p = tmp_file("wide.ctask", src.as_bytes());
    let out = check(&[p.to_str().expect("utf-8 path")]);
    assert_eq!(code(&out), 1);
    let err = String::from_utf8_lossy(&out.stderr);
    let header = err
        .lines()
        .find(|l| l.contains("wide.ctask:"))
        .unwrap_or_else(|| panic!("a report header in {err}"));
    // `w` is at byte 1010 of the line, column 1011.
    assert!(header.contains("wide.ctask:1:1011 ]"), "{header}\n{err}");
    assert!(err.contains('…'), "the line is shown as an excerpt: {err}");
}

#[test]
fn labels_on_a_long_line_are_shown_as_excerpts() {
    // A 1 MB first line of definitions, then short lines that define some of them again:
    // each report's "first defined here" points into the long line.
    let defs: String = (0..40_000).map(|i| format!("fact f{i}() ")).collect();
    let again: String = (0..100).map(|i| format!("fact f{}()\n", i * 300)).collect();
    let p = tmp_file("long_labels.ctask", format!("{defs}\n{again}").as_bytes());
    let out = check(&[p.to_str().expect("utf-8 path")]);
    assert_eq!(code(&out), 1);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("first defined here"),
        "{}",
        &err[..err.len().min(3000)]
    );
    assert!(
        err.contains("fact f29700()"),
        "the label's excerpt shows its definition"
    );
    assert!(
        out.stderr.len() < 200_000,
        "the long line is shown as excerpts, not printed whole ({} bytes)",
        out.stderr.len()
    );
}

/// Compares rendered output with a checked-in snapshot, or rewrites it.
fn snapshot(name: &str, actual: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(format!("{name}.txt"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&path, actual).expect("write snapshot");
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "no snapshot {} ({e}); run with UPDATE_SNAPSHOTS=1 to create it",
            path.display()
        )
    });
    if expected != actual {
        let first = expected
            .lines()
            .zip(actual.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(expected.lines().count().min(actual.lines().count()));
        panic!(
            "{name}: rendered output differs from {} from line {}:\n--- expected\n{}\n--- actual\n{}\n(run with UPDATE_SNAPSHOTS=1 to accept)",
            path.display(),
            first + 1,
            expected
                .lines()
                .skip(first)
                .take(8)
                .collect::<Vec<_>>()
                .join("\n"),
            actual
                .lines()
                .skip(first)
                .take(8)
                .collect::<Vec<_>>()
                .join("\n"),
        );
    }
}

#[test]
fn rendered_diagnostics_match_their_snapshots() {
    for name in [
        "syntax",
        "binding-unbound",
        "automata",
        "kinds",
        "pddl-errors",
        "cycles",
    ] {
        let out = check(&[&format!("tests/fixtures/ctask/err/{name}.ctask")]);
        assert_eq!(code(&out), 1, "{name}");
        snapshot(
            &format!("check_{name}"),
            &String::from_utf8(out.stderr).expect("utf-8"),
        );
    }
}
