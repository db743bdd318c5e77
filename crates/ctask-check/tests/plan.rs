//! Reading IPC plan files.

use ctask_check::pddl::{load_files, parse_plan};
use ctask_strips::{LiftedTask, PlanStep};
use ctask_syntax::{FileId, SourceMap};

fn blocks() -> LiftedTask {
    let text = "(define (domain b) (:requirements :typing) (:types block)
        (:predicates (on ?x ?y - block) (clear ?x - block) (held ?x - block))
        (:action pick :parameters (?x - block) :precondition (clear ?x) :effect (held ?x))
        (:action stack :parameters (?x ?y - block) :precondition (held ?x) :effect (on ?x ?y)))
      (define (problem p) (:domain b) (:objects a c - block) (:init (clear a)) (:goal (on a c)))";
    let mut sources = SourceMap::new();
    let (task, diags) = load_files(&mut sources, &[("b.pddl", text.as_bytes())]);
    assert!(diags.is_empty(), "{diags:?}");
    task.expect("a task")
}

#[test]
fn reads_steps_with_comments_blank_lines_and_any_case() {
    let task = blocks();
    let text =
        "; found by ctask\n\n(PICK A)\n  (stack a C) ; the last step\n; cost = 2 (unit cost)\n";
    let (steps, diags) = parse_plan(FileId(0), text, &task);
    assert!(diags.is_empty(), "{diags:?}");
    let steps = steps.expect("a valid plan");
    let shown: Vec<String> = steps
        .iter()
        .map(|s: &PlanStep| s.display(&task).to_string())
        .collect();
    assert_eq!(shown, ["(pick a)", "(stack a c)"]);
}

#[test]
fn reports_unknown_actions_arities_objects_and_types() {
    let task = blocks();
    let text = "(pik a)\n(stack a)\n(pick b)\n(stack a a)\n";
    let (steps, diags) = parse_plan(FileId(0), text, &task);
    assert!(steps.is_none());
    let found: Vec<(&str, &str)> = diags
        .iter()
        .map(|d| (d.code, &text[d.span.range()]))
        .collect();
    assert_eq!(
        found,
        [("P0601", "pik"), ("P0602", "stack"), ("P0603", "b")]
    );
    assert_eq!(diags[0].hint.as_deref(), Some("did you mean `pick`?"));
}

#[test]
fn reports_malformed_lines() {
    let task = blocks();
    let text = "oops (pick a)\n(pick a\n()\n";
    let (steps, diags) = parse_plan(FileId(0), text, &task);
    assert!(steps.is_none());
    let codes: Vec<&str> = diags.iter().map(|d| d.code).collect();
    assert_eq!(codes, ["P0605", "P0605", "P0605"], "{diags:?}");
}

#[test]
fn an_object_of_the_wrong_type_is_reported() {
    let text = "(define (domain b) (:requirements :typing) (:types block tool)
        (:predicates (held ?x - block))
        (:action pick :parameters (?x - block) :precondition () :effect (held ?x)))
      (define (problem p) (:domain b) (:objects a - block h - tool) (:init) (:goal (held a)))";
    let mut sources = SourceMap::new();
    let (task, _) = load_files(&mut sources, &[("b.pddl", text.as_bytes())]);
    let task = task.expect("a task");
    let (steps, diags) = parse_plan(FileId(1), "(pick h)", &task);
    assert!(steps.is_none());
    assert_eq!(diags.iter().map(|d| d.code).collect::<Vec<_>>(), ["P0604"]);
}

#[test]
fn reads_numbered_steps_with_durations_as_other_planners_write_them() {
    let task = blocks();
    let text = "0: (pick a) [1]\n1.000: (STACK a c)  [1.000] ; done\n";
    let (steps, diags) = parse_plan(FileId(0), text, &task);
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(steps.expect("a valid plan").len(), 2);
    // Spans still point into the original text.
    let (_, diags) = parse_plan(FileId(0), "3: (fly a)\n", &task);
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].span.start, 4);
    // A bracket that is not a number is not silently dropped.
    let (steps, diags) = parse_plan(FileId(0), "(pick a) [x]\n", &task);
    assert!(steps.is_none() && !diags.is_empty());
}

#[test]
fn a_plan_file_of_garbage_reports_at_most_the_diagnostic_cap() {
    let task = blocks();
    // Unclosed steps (two problems each) and unknown actions, thousands of them.
    for text in ["(".repeat(50_000), "(pik a)\n".repeat(20_000)] {
        let (steps, diags) = parse_plan(FileId(0), &text, &task);
        assert!(steps.is_none());
        assert!(
            diags.len() <= ctask_syntax::pddl::MAX_DIAGNOSTICS + 1,
            "{} diagnostics",
            diags.len()
        );
        assert!(
            diags
                .iter()
                .any(|d| d.message.starts_with("too many errors"))
        );
    }
}
