//! Hostile and broken input: every case must yield at least one error diagnostic with a span
//! inside the file, and nothing may panic or overflow the stack.

use ctask_check::pddl::{load_files, load_task};
use ctask_syntax::{Diagnostic, Severity, SourceMap};

const FIXTURE: &str = include_str!("../../../tests/fixtures/pddl/ok/untyped-strips.pddl");

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Checks that every span lies inside its file and that there is at least one error.
fn assert_errors_with_spans(sources: &SourceMap, diags: &[Diagnostic], what: &str) {
    assert!(
        diags.iter().any(|d| d.severity == Severity::Error),
        "{what}: no error among {diags:?}"
    );
    for d in diags {
        let len = sources.get(d.span.file).text.len();
        assert!(
            d.span.start <= d.span.end && d.span.end as usize <= len,
            "{what}: span {:?} outside 0..{len}",
            d.span
        );
        for l in &d.labels {
            let len = sources.get(l.span.file).text.len();
            assert!(
                l.span.start <= l.span.end && l.span.end as usize <= len,
                "{what}: label span {:?}",
                l.span
            );
        }
    }
}

fn load_one(bytes: &[u8]) -> (SourceMap, Vec<Diagnostic>) {
    let mut sources = SourceMap::new();
    let (task, diags) = load_files(&mut sources, &[("input.pddl", bytes)]);
    assert!(task.is_none(), "broken input produced a task");
    (sources, diags)
}

#[test]
fn random_binary_bytes() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for case in 0..200 {
        let len = rng.below(4096);
        let bytes: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        let (sources, diags) = load_one(&bytes);
        assert_errors_with_spans(&sources, &diags, &format!("random bytes #{case}"));
    }
}

#[test]
fn random_pddl_like_text() {
    // Tokens of PDDL, shuffled: this reaches deep into the parser and the checker.
    const WORDS: &[&str] = &[
        "(",
        ")",
        "(",
        ")",
        "define",
        "domain",
        "problem",
        ":requirements",
        ":strips",
        ":typing",
        ":types",
        ":predicates",
        ":action",
        ":parameters",
        ":precondition",
        ":effect",
        ":objects",
        ":init",
        ":goal",
        ":domain",
        "and",
        "or",
        "not",
        "forall",
        "exists",
        "when",
        "imply",
        "either",
        "=",
        "-",
        "?x",
        "?y",
        "p",
        "q",
        "a",
        "b",
        "object",
        "3",
        "@",
        ";c\n",
        "\n",
    ];
    let mut rng = Rng(42);
    for case in 0..300 {
        let n = rng.below(400);
        let mut text = String::new();
        for _ in 0..n {
            text.push_str(WORDS[rng.below(WORDS.len())]);
            text.push(' ');
        }
        let (sources, diags) = load_one(text.as_bytes());
        assert_errors_with_spans(&sources, &diags, &format!("token soup #{case}: {text}"));
    }
}

#[test]
fn a_real_domain_truncated_every_37_bytes() {
    let last_paren = FIXTURE.rfind(')').expect("the fixture ends with `)`");
    let mut cases = 0;
    for cut in (0..last_paren).step_by(37) {
        let mut cut = cut;
        while !FIXTURE.is_char_boundary(cut) {
            cut -= 1;
        }
        let (sources, diags) = load_one(&FIXTURE.as_bytes()[..cut]);
        assert_errors_with_spans(&sources, &diags, &format!("truncated at {cut}"));
        cases += 1;
    }
    assert!(cases > 10);
}

#[test]
fn a_domain_and_problem_truncated_as_separate_files() {
    let split = FIXTURE
        .find("(define (problem")
        .expect("the fixture holds a problem");
    let (domain, problem) = FIXTURE.split_at(split);
    for cut in (0..problem.trim_end().len() - 1).step_by(37) {
        let mut sources = SourceMap::new();
        let (task, diags) = load_task(
            &mut sources,
            ("domain.pddl", domain.as_bytes()),
            ("p.pddl", &problem.as_bytes()[..cut]),
        );
        assert!(task.is_none());
        assert_errors_with_spans(&sources, &diags, &format!("problem truncated at {cut}"));
    }
}

#[test]
fn one_hundred_thousand_nested_parens() {
    let text = "(".repeat(100_000);
    let (sources, diags) = load_one(text.as_bytes());
    assert_errors_with_spans(&sources, &diags, "nested parens");
    let inside = format!(
        "(define (domain d) (:action a :precondition {}{}))",
        "(and ".repeat(100_000),
        ")".repeat(100_000)
    );
    let (sources, diags) = load_one(inside.as_bytes());
    assert_errors_with_spans(&sources, &diags, "nested formula");
    assert!(diags.iter().any(|d| d.code == "P0005"), "{diags:?}");
}

/// A problem of roughly `bytes` bytes: many objects and facts, valid except for one
/// misspelt predicate at the very end, which must be found.
fn big_problem(bytes: usize) -> String {
    let mut s = String::with_capacity(bytes + 4096);
    s.push_str("(define (domain big) (:predicates (at ?x ?y) (link ?x ?y) (free ?x))\n");
    s.push_str("  (:action go :parameters (?x ?a ?b) :precondition (and (at ?x ?a) (link ?a ?b)) :effect (and (at ?x ?b) (not (at ?x ?a)))))\n");
    s.push_str("(define (problem big-1) (:domain big)\n  (:objects");
    let n = bytes / 60;
    for i in 0..n {
        s.push_str(&format!(" o{i}"));
    }
    s.push_str(")\n  (:init\n");
    let mut i = 0;
    while s.len() < bytes {
        s.push_str(&format!(
            "   (link o{} o{}) (free o{})\n",
            i % n,
            (i * 7 + 1) % n,
            i % n
        ));
        i += 1;
    }
    s.push_str("   (fre o0))\n  (:goal (at o0 o1)))\n");
    s
}

#[test]
fn a_twenty_megabyte_file() {
    let text = big_problem(20 << 20);
    let (sources, diags) = load_one(text.as_bytes());
    assert_errors_with_spans(&sources, &diags, "20 MB problem");
    let codes: Vec<&str> = diags.iter().map(|d| d.code).collect();
    assert_eq!(codes, ["P0201"], "exactly the misspelt predicate");
    assert_eq!(diags[0].hint.as_deref(), Some("did you mean `free`?"));
}

#[test]
fn a_file_over_the_size_limit_is_refused() {
    let bytes = vec![b' '; SourceMap::MAX_FILE_BYTES + 1];
    let (sources, diags) = load_one(&bytes);
    assert_errors_with_spans(&sources, &diags, "oversized file");
    assert_eq!(diags[0].code, "E0002");
}

#[test]
fn non_utf8_bytes_in_a_valid_file() {
    let mut bytes = FIXTURE.as_bytes().to_vec();
    let at = FIXTURE.find("(:action").expect("the fixture has actions");
    bytes.insert(at, 0xff);
    let (sources, diags) = load_one(&bytes);
    assert_errors_with_spans(&sources, &diags, "non-UTF-8");
    assert_eq!(diags.len(), 1, "the file is refused as a whole: {diags:?}");
    assert_eq!(diags[0].code, "E0001");
    assert_eq!(diags[0].span.start as usize, at);
}

#[test]
fn an_unknown_requirement() {
    let text = FIXTURE.replace(
        "(:predicates",
        "(:requirements :strips :teleportation)\n  (:predicates",
    );
    let (sources, diags) = load_one(text.as_bytes());
    assert_errors_with_spans(&sources, &diags, "unknown requirement");
    let d = diags.iter().find(|d| d.code == "P0102").expect("reported");
    assert_eq!(
        &sources.get(d.span.file).text[d.span.range()],
        ":teleportation"
    );
}

#[test]
fn every_single_byte_deletion_of_a_small_file_is_handled() {
    // Dropping any one byte (a paren, a letter, a space) must never panic.
    let text = "(define (domain d) (:requirements :adl) (:types t) (:predicates (p ?x - t))
      (:action a :parameters (?x - t) :precondition (forall (?y - t) (p ?y)) :effect (when (p ?x) (not (p ?x)))))
      (define (problem q) (:domain d) (:objects o - t) (:init (p o)) (:goal (exists (?z - t) (p ?z))))";
    for i in 0..text.len() {
        let mut bytes = text.as_bytes().to_vec();
        bytes.remove(i);
        let mut sources = SourceMap::new();
        let (_, diags) = load_files(&mut sources, &[("x.pddl", &bytes)]);
        for d in &diags {
            assert!(d.span.end as usize <= sources.get(d.span.file).text.len());
        }
    }
}
