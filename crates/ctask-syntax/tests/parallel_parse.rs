//! A large file's items are parsed on several threads; the result must not depend on how
//! many there are, on good files and on damaged ones.

use ctask_syntax::FileId;
use ctask_syntax::ctask::{PARALLEL_BYTES, parse};

fn sources() -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut out = Vec::new();
    let mut dirs = vec![root.join("examples"), root.join("tests/fixtures/ctask")];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).expect("a shipped directory") {
            let p = e.expect("a directory entry").path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "ctask") {
                let text = std::fs::read_to_string(&p).expect("UTF-8 source");
                out.push((p.display().to_string(), text));
            }
        }
    }
    out.sort();
    assert!(
        out.len() >= 20,
        "examples and fixtures found: {}",
        out.len()
    );
    out
}

/// `text` parses the same with one thread and with four.
fn same(name: &str, text: &str) {
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
            .install(|| parse(FileId(0), text))
    };
    assert!(on(1) == on(4), "{name}: the parse depends on the threads");
}

/// Every shipped file, repeated until it is large enough to be parsed on several threads.
fn large(text: &str) -> String {
    let mut out = String::new();
    while out.len() < 3 * PARALLEL_BYTES {
        out.push_str(text);
        out.push('\n');
    }
    out
}

#[test]
fn shipped_files_parse_the_same_on_any_number_of_threads() {
    for (name, text) in sources() {
        same(&name, &large(&text));
    }
}

/// Each shipped file made large, then damaged by deleting or inserting a token at many
/// places: more errors than the diagnostic cap, spread over the threads' blocks.
#[test]
fn damaged_files_parse_the_same_on_any_number_of_threads() {
    let inserts = [
        "}", "{", "task", "-", "(", ")", "1", "\"", "//", "/*", "action x", "=", ",",
    ];
    for (name, text) in sources() {
        let large = large(&text);
        let mut damaged = String::with_capacity(large.len() + 1000);
        let step = (large.len() / 300).max(1);
        let mut from = 0;
        for (k, at) in (0..large.len()).step_by(step).enumerate().skip(1) {
            if !large.is_char_boundary(at) {
                continue;
            }
            damaged.push_str(&large[from..at]);
            damaged.push_str(inserts[k % inserts.len()]);
            from = at;
        }
        damaged.push_str(&large[from..]);
        same(&name, &damaged);
    }
}

/// A syntax error is explained by parsing the item again with pest's process-wide error
/// detail on: parses on other threads (of the same file or of other files) must not change
/// what the explanation says.
#[test]
fn syntax_errors_read_the_same_when_parsed_concurrently() {
    let text = "world w { robot r at (0, 0) object g: box(1, 1, 1) on t at (0, 0) yaw }\n\
                task t in w = move arm to [1, 2\n\
                action a = sequence { b( }\n"
        .repeat(20);
    let expected = parse(FileId(0), &text);
    assert!(!expected.1.is_empty());
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|_| s.spawn(|| (0..40).all(|_| parse(FileId(0), &text) == expected)))
            .collect();
        for h in handles {
            assert!(h.join().expect("no panic"), "an explanation changed");
        }
    });
}
