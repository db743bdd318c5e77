//! Neighbouring items of one kind are parsed with one grammar call, and a long list inside
//! an item may be parsed in pieces (on different threads); the result must be what parsing
//! every item whole and alone gives, on good files and on damaged ones.

use ctask_syntax::FileId;
use ctask_syntax::ctask::{parse, parse_in_pieces, parse_one_by_one};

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

fn same(name: &str, text: &str) {
    let batched = parse(FileId(0), text);
    let alone = parse_one_by_one(FileId(0), text);
    assert!(
        batched == alone,
        "{name}: the batched parse differs:\n{text}"
    );
    // Places to cut every few bytes, and the work cut into several runs, so that lists of
    // any length are cut, at every kind of place.
    for (piece_bytes, runs) in [(1, 3), (40, 6)] {
        let pieces = parse_in_pieces(FileId(0), text, piece_bytes, runs);
        assert!(
            pieces == alone,
            "{name}: the parse in pieces ({piece_bytes} bytes, {runs} runs) differs:\n{text}"
        );
    }
}

#[test]
fn shipped_files_parse_the_same_batched_and_in_pieces() {
    for (name, text) in sources() {
        same(&name, &text);
    }
}

/// Runs of items of one kind, with syntax errors, stray tokens, comments and glued tokens
/// between them.
#[test]
fn runs_with_damage_parse_the_same_batched_and_in_pieces() {
    let items = [
        "task t in w = a()",
        "task t in w = a() goal p(x) and not q(y) < 3cm",
        "action a(x: glass) = sequence { b(x) move arm to home budget 2s }",
        "action b = c(",
        "task u in w = move arm to [1, 2",
        "fact f(x: glass)",
        "predicate p(x: glass) = resting_on(x, t)",
        "task t in w = traverse",
        "task v in w = plan d goal (and (on a b))",
        "extern predicate e(x: glass)",
    ];
    let between = [
        "\n", " ", "// c\n", "/* c */", " } ", " 5-", "-", "", " task", " ; ",
    ];
    let mut text = String::new();
    for i in 0..400usize {
        text.push_str(items[i * 7 % items.len()]);
        text.push_str(between[i * 3 % between.len()]);
        if i % 5 == 0 {
            // Several items of one kind in a row.
            for _ in 0..i % 4 {
                text.push_str(items[0]);
                text.push('\n');
            }
        }
    }
    same("runs", &text);
    // Every cut of the text into a shorter file.
    for end in (0..text.len()).step_by(97) {
        if text.is_char_boundary(end) {
            same("prefix", &text[..end]);
        }
    }
}

/// Each shipped file doubled (so items of one kind follow each other), then damaged by
/// deleting or inserting a token at many places.
#[test]
fn damaged_files_parse_the_same_batched_and_in_pieces() {
    let inserts = [
        "}", "{", "task", "-", "(", ")", "1", "\"", "//", "/*", "action x", "=", ",",
    ];
    for (name, text) in sources() {
        let doubled = format!("{text}\n{text}");
        same(&name, &doubled);
        let step = (doubled.len() / 40).max(1);
        for (k, at) in (0..doubled.len()).step_by(step).enumerate() {
            if !doubled.is_char_boundary(at) {
                continue;
            }
            let mut ins = doubled.clone();
            ins.insert_str(at, inserts[k % inserts.len()]);
            same(&name, &ins);
            let mut del = doubled.clone();
            if let Some(c) = del[at..].chars().next() {
                del.replace_range(at..at + c.len_utf8(), "");
                same(&name, &del);
            }
        }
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
    let expected = parse_one_by_one(FileId(0), &text);
    assert!(!expected.1.is_empty());
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|_| s.spawn(|| (0..40).all(|_| parse_one_by_one(FileId(0), &text) == expected)))
            .collect();
        for h in handles {
            assert!(h.join().expect("no panic"), "an explanation changed");
        }
    });
}
