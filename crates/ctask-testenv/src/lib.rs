//! What ctask's tests need from outside the repository: the shared benchmark data
//! (`../shared` beside the checkout) and third-party programs such as Neovim.
//!
//! A test that needs one asks for it here. Where it is missing, the test prints why it
//! skips and returns, so a checkout without the data still has a passing test suite. With
//! `CTASK_REQUIRE_SHARED=1` (as `.ci/run` sets it) the same absence fails the test, so a
//! run that skipped them cannot pass for one that ran them. `CTASK_SHARED_DIR` names
//! another folder to use instead of `../shared`.

use std::path::{Path, PathBuf};

/// The variable that turns a skip into a failure.
pub const REQUIRE_VAR: &str = "CTASK_REQUIRE_SHARED";

/// The variable that names the shared folder instead of `../shared`.
pub const DIR_VAR: &str = "CTASK_SHARED_DIR";

/// The shared folder: `CTASK_SHARED_DIR` if set, otherwise `shared` beside the checkout.
pub fn shared_dir() -> PathBuf {
    match std::env::var_os(DIR_VAR) {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared"),
    }
}

/// True when missing data or tools must fail the test rather than skip it.
pub fn required() -> bool {
    std::env::var(REQUIRE_VAR).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Skips `test` for `reason`: prints the reason, or panics with it when skips are not
/// allowed. Callers return after it.
pub fn skip(test: &str, reason: &str) {
    if required() {
        panic!("{test}: {reason}, and {REQUIRE_VAR} is set");
    }
    println!("skipped {test}: {reason}");
}

/// `relative` inside the shared folder (a file or a folder), if it is there; otherwise
/// the test skips (or fails, see [`skip`]).
pub fn shared_or_skip(test: &str, relative: &str) -> Option<PathBuf> {
    let path = shared_dir().join(relative);
    if path.exists() {
        return Some(path);
    }
    skip(test, &format!("{} is absent", path.display()));
    None
}

/// The full path of `program` on `PATH`, if it is there; otherwise the test skips (or
/// fails, see [`skip`]) and the message says how to install it.
pub fn program_or_skip(test: &str, program: &str, install: &str) -> Option<PathBuf> {
    let found = std::env::var_os("PATH").and_then(|path| {
        std::env::split_paths(&path)
            .map(|d| d.join(program))
            .find(|p| p.is_file())
    });
    if found.is_none() {
        skip(test, &format!("`{program}` is not on PATH ({install})"));
    }
    found
}

/// A binary STL file of `triangles` (an 80-byte header, the triangle count, then per
/// triangle a zero normal, its three vertices and a zero attribute word), for tests of
/// mesh reading.
pub fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
    for t in triangles {
        b.extend_from_slice(&[0u8; 12]);
        for v in t {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}
