//! Bad input never panics, overflows the stack or hangs the `.ctask` front end: each case
//! ends in diagnostics (or a clean result). Timing is measured in docs/benchmarks.md, not
//! asserted here.

use ctask_check::ctask::{MemoryLoader, check};
use ctask_syntax::{Diagnostic, SourceMap};

fn run(bytes: &[u8]) -> Vec<Diagnostic> {
    let mut sources = SourceMap::new();
    let checked = check(&mut sources, "input.ctask", bytes, &mut MemoryLoader::new());
    for d in &checked.diagnostics {
        let len = sources.get(d.span.file).text.len();
        assert!(
            d.span.start <= d.span.end && d.span.end as usize <= len,
            "span {:?} outside 0..{len}: {} {}",
            d.span,
            d.code,
            d.message
        );
    }
    checked.diagnostics
}

fn codes(d: &[Diagnostic]) -> Vec<&'static str> {
    d.iter().map(|d| d.code).collect()
}

const EXAMPLE: &str = include_str!("../../../examples/pick_place.ctask");

#[test]
fn an_empty_file_is_clean() {
    assert!(run(b"").is_empty());
    assert!(run(b"   \n\t// only a comment\n/* and a block */").is_empty());
}

#[test]
fn binary_input_is_one_diagnostic() {
    let bytes: Vec<u8> = (0..4096u32)
        .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
        .collect();
    let d = run(&bytes);
    assert!(!d.is_empty());
    let nul = run(&[0u8; 1000]);
    assert!(
        !nul.is_empty(),
        "NUL bytes are text that no item starts with"
    );
}

#[test]
fn invalid_utf8_points_at_the_first_bad_byte() {
    let mut bytes = b"world w { }\n".to_vec();
    bytes.extend([0xff, 0xfe, b'x']);
    let d = run(&bytes);
    assert_eq!(codes(&d), ["E0001"]);
    assert_eq!(d[0].span.start as usize, 12);
}

#[test]
fn every_truncation_of_an_example_ends_in_diagnostics() {
    // Every 7th prefix keeps the test fast while cutting inside every kind of construct.
    for cut in (0..EXAMPLE.len()).step_by(7) {
        if EXAMPLE.is_char_boundary(cut) {
            run(EXAMPLE[..cut].as_bytes());
        }
    }
}

#[test]
fn bit_flips_of_an_example_end_in_diagnostics() {
    let bytes = EXAMPLE.as_bytes();
    let mut state = 0x9e3779b97f4a7c15u64;
    for _ in 0..400 {
        let mut b = bytes.to_vec();
        for _ in 0..3 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let i = (state % b.len() as u64) as usize;
            b[i] ^= 1 << (state % 8);
        }
        run(&b);
    }
}

#[test]
fn deep_nesting_is_one_diagnostic_per_item() {
    let braces = format!("action a = sequence {}", "{".repeat(200_000));
    let d = run(braces.as_bytes());
    assert!(codes(&d).contains(&"C0003"), "{:?}", codes(&d));
    let parens = format!("task t in w = plan d goal {}", "(".repeat(200_000));
    assert!(codes(&run(parens.as_bytes())).contains(&"C0003"));
    let closed = format!(
        "task t in w = plan d goal {}{}",
        "(".repeat(100_000),
        ")".repeat(100_000)
    );
    assert!(codes(&run(closed.as_bytes())).contains(&"C0003"));
    let conds = format!(
        "task t in w = a() goal {}x(){}",
        "(".repeat(5_000),
        ")".repeat(5_000)
    );
    assert!(codes(&run(conds.as_bytes())).contains(&"C0003"));
    let nots = format!("task t in w = a() goal {}x()", "not ".repeat(50_000));
    assert!(codes(&run(nots.as_bytes())).contains(&"C0003"));
    let pddl = format!("domain d = pddl {{ {} }}", "(".repeat(200_000));
    assert!(!run(pddl.as_bytes()).is_empty());
    let define = format!(
        "domain d = pddl {{ (define (domain d) (:action a :precondition {} }}",
        "(and ".repeat(200_000)
    );
    assert!(codes(&run(define.as_bytes())).contains(&"P0005"));
}

#[test]
fn nesting_just_below_the_limit_parses() {
    let depth = ctask_syntax::ctask::MAX_NESTING - 2;
    let text = format!(
        "task t in w = plan d goal {}{}",
        "(".repeat(depth),
        ")".repeat(depth)
    );
    assert!(!codes(&run(text.as_bytes())).contains(&"C0003"));
}

#[test]
fn a_five_megabyte_line_ends_in_diagnostics() {
    let long_name = "a".repeat(5 << 20);
    run(long_name.as_bytes());
    let long_item = format!("action a = sequence {{ {} }}", "b() ".repeat((5 << 20) / 4));
    assert_eq!(codes(&run(long_item.as_bytes())), ["C0008"]);
    // A line of many small items costs what as many lines would; 1 MB of them keeps the
    // suite quick in debug builds (the 5 MB case is measured in docs/benchmarks.md).
    let items = "task t in w = a() ".repeat((1 << 20) / 18);
    assert!(codes(&run(items.as_bytes())).contains(&"C0004"));
    let long_string = format!("import \"{}\"", "x".repeat(5 << 20));
    assert_eq!(codes(&run(long_string.as_bytes())), ["C0008"]);
    let path = format!("import \"{}\"", "x".repeat(100_000));
    let d = run(path.as_bytes());
    assert_eq!(codes(&d), ["C0901"]);
    assert!(
        d[0].message.len() < 400,
        "a long path is clipped in the message"
    );
    let garbage = "@#$%^&*".repeat((5 << 20) / 7);
    run(garbage.as_bytes());
    let unclosed = format!("action a = sequence {{ \"{}", "y".repeat(5 << 20));
    run(unclosed.as_bytes());
}

#[test]
fn diagnostics_are_capped() {
    let text = "task t in w = nothing()\n".repeat(5000);
    let d = run(text.as_bytes());
    assert!(
        d.len() <= ctask_check::ctask::MAX_DIAGNOSTICS + 1,
        "{}",
        d.len()
    );
    assert_eq!(d.last().map(|d| d.code), Some("C0004"));
}

#[test]
fn many_items_each_with_an_error() {
    let text = "action a(\n".repeat(20_000);
    let d = run(text.as_bytes());
    assert!(!d.is_empty());
}

#[test]
fn many_definitions_with_unknown_names_stay_linear() {
    // Each of 20 000 actions calls an unknown name: "did you mean" looks at names of about
    // the same length only, within a budget, and stops once the list is full.
    let text: String = (0..20_000)
        .map(|i| format!("action a{i}() = a{i}x()\n"))
        .collect();
    let d = run(text.as_bytes());
    assert!(
        d.len() <= ctask_check::ctask::MAX_DIAGNOSTICS + 1,
        "{}",
        d.len()
    );
    let first = d
        .iter()
        .find(|d| d.code == "C0101")
        .expect("an unknown name is reported");
    assert_eq!(first.message, "unknown action `a0x`");
    assert_eq!(first.hint.as_deref(), Some("did you mean `a0`?"));
}
