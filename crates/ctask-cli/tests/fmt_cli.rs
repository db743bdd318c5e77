//! `ctask fmt`: `--check` on the examples, and formatting a file in place.

mod common;
use common::*;

#[test]
fn check_reports_unformatted_files_and_formatting_fixes_them() {
    let messy = "action a(o: object) = sequence {\n        hand close\n\n\n\n   attach o to g\n}";
    let file = tmp_file("a.ctask", messy);

    let out = ctask()
        .args(["fmt", "--check"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("a.ctask"));
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        messy,
        "--check changes nothing"
    );

    let out = ctask().arg("fmt").arg(&file).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "action a(o: object) = sequence {\n  hand close\n\n  attach o to g\n}\n"
    );
    let out = ctask()
        .args(["fmt", "--check"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));

    let out = ctask()
        .arg("fmt")
        .arg(tmp("missing.ctask"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(file.parent().expect("a folder"));
}
