//! What the command-line tests share: the binary, the repository's files, a scratch folder
//! per test binary, and assertions on how a run ended.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `ctask` binary under test.
pub fn ctask() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ctask"))
}

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file or folder of `examples/`.
pub fn example(name: &str) -> PathBuf {
    root().join("examples").join(name)
}

/// `name` in a folder of this test binary's own, which exists.
pub fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
        "ctask-{}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    dir.join(name)
}

/// [`tmp`] holding `text`.
pub fn tmp_file(name: &str, text: impl AsRef<[u8]>) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, text).expect("write temp file");
    p
}

/// The exit code of a run that was not killed.
pub fn code(o: &Output) -> i32 {
    o.status.code().expect("exited normally")
}

/// What a run printed, standard output then standard error.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Asserts that a run exited with `code`, showing what it printed when it did not.
pub fn assert_exit(o: &Output, code: i32, what: &str) {
    assert_eq!(o.status.code(), Some(code), "{what}: {}", text(o));
}

/// The texts of an SVG's `<text>` elements, trimmed.
pub fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1;
            Some(body.split_once("</text>")?.0.trim().to_string())
        })
        .collect()
}

/// `ctask experiment merge` of `shards`, with `--out` and `--plot` when given.
pub fn merge(shards: &[&Path], out: Option<&Path>, plot: Option<&Path>) -> Output {
    let mut c = ctask();
    c.args(["experiment", "merge"]).args(shards);
    if let Some(out) = out {
        c.arg("--out").arg(out);
    }
    if let Some(plot) = plot {
        c.arg("--plot").arg(plot);
    }
    c.output().expect("runs")
}
