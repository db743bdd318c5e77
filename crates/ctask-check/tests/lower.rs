//! The shape of lowered tasks: indices, variable tables, quantifiers, equality, types.

use ctask_check::pddl::{load_files, lower_with_spans};
use ctask_strips::{Effect, Formula, LiftedTask, OBJECT_TYPE, Term, TypeId};
use ctask_syntax::pddl::{PddlItem, parse_pddl};
use ctask_syntax::{Diagnostic, FileId, SourceMap};

fn load(text: &str) -> (Option<LiftedTask>, Vec<Diagnostic>) {
    let mut sources = SourceMap::new();
    load_files(&mut sources, &[("t.pddl", text.as_bytes())])
}

fn task(text: &str) -> LiftedTask {
    let (task, diags) = load(text);
    assert!(diags.is_empty(), "{diags:?}");
    task.expect("no diagnostics means a task")
}

const ADL: &str = "
(define (domain lift) (:requirements :adl)
  (:types passenger floor - object vip - passenger)
  (:constants lobby - floor)
  (:predicates (at ?p - passenger ?f - floor) (lift-at ?f - floor) (served ?p - passenger))
  (:action stop :parameters (?f - floor)
    :precondition (and (lift-at ?f) (not (= ?f lobby)) (exists (?p - passenger) (at ?p ?f)))
    :effect (forall (?p - passenger) (when (at ?p ?f) (served ?p)))))
(define (problem l1) (:domain lift) (:objects p1 - vip f1 - floor)
  (:init (lift-at f1) (at p1 f1) (at p1 f1))
  (:goal (forall (?p - passenger) (served ?p))))";

#[test]
fn types_objects_and_constants() {
    let t = task(ADL);
    let names: Vec<&str> = t.types.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["object", "passenger", "floor", "vip"]);
    assert_eq!(t.types[3].parents, [TypeId(1)]);
    assert_eq!(t.types[1].parents, [OBJECT_TYPE]);
    let objects: Vec<&str> = t.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(objects, ["lobby", "p1", "f1"], "constants come first");
    let by_type = t.objects_by_type();
    assert_eq!(by_type[1].len(), 1, "p1 is a passenger through vip");
    assert_eq!(t.init.len(), 2, "the repeated fact is kept once");
}

#[test]
fn quantified_variables_follow_the_parameters() {
    let t = task(ADL);
    let a = &t.actions[0];
    assert_eq!(a.num_params, 1);
    let vars: Vec<&str> = a.vars.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(
        vars,
        ["?f", "?p", "?p"],
        "each quantifier gets its own variable"
    );
    let Formula::And(parts) = &a.precondition else {
        panic!("an and: {:?}", a.precondition)
    };
    let Formula::Not(eq) = &parts[1] else {
        panic!("a negation")
    };
    assert_eq!(
        **eq,
        Formula::Equals(
            Term::Var(ctask_strips::VarId(0)),
            Term::Object(ctask_strips::ObjectId(0))
        )
    );
    assert!(matches!(&parts[2], Formula::Exists(v, _) if v == &[ctask_strips::VarId(1)]));
    assert!(
        matches!(&a.effect, Effect::Forall(v, e) if v == &[ctask_strips::VarId(2)] && matches!(**e, Effect::When(..)))
    );
}

#[test]
fn goal_quantifiers_use_goal_vars() {
    let t = task(ADL);
    assert_eq!(t.goal_vars.len(), 1);
    assert_eq!(t.goal_vars[0].types, [TypeId(1)]);
    assert!(matches!(&t.goal, Formula::Forall(v, _) if v.len() == 1));
}

#[test]
fn every_index_is_in_range() {
    let t = task(ADL);
    let check = |f: &Formula, nvars: usize| {
        let mut stack = vec![f];
        while let Some(f) = stack.pop() {
            match f {
                Formula::Atom(a) => {
                    assert!(a.pred.idx() < t.predicates.len());
                    assert_eq!(a.args.len(), t.predicates[a.pred.idx()].params.len());
                    for arg in &a.args {
                        match arg {
                            Term::Var(v) => assert!(v.idx() < nvars),
                            Term::Object(o) => assert!(o.idx() < t.objects.len()),
                        }
                    }
                }
                Formula::Not(g) => stack.push(g),
                Formula::And(v) | Formula::Or(v) => stack.extend(v),
                Formula::Imply(a, b) => stack.extend([&**a, &**b]),
                Formula::Exists(_, g) | Formula::Forall(_, g) => stack.push(g),
                Formula::Equals(..) | Formula::True | Formula::False => {}
            }
        }
    };
    for a in &t.actions {
        check(&a.precondition, a.vars.len());
    }
    check(&t.goal, t.goal_vars.len());
    for g in &t.init {
        assert_eq!(g.args.len(), t.predicates[g.pred.idx()].params.len());
    }
}

#[test]
fn hints_and_labels() {
    let (task, diags) = load(
        "(define (domain d) (:predicates (on-table ?x) (clear ?x))
           (:action a :parameters (?x) :precondition (ontable ?x) :effect (clear ?x ?x)))
         (define (problem p) (:domain d) (:objects o) (:init (clear o)) (:goal (clear o)))",
    );
    assert!(task.is_none());
    assert_eq!(diags.len(), 2, "{diags:?}");
    assert_eq!(diags[0].hint.as_deref(), Some("did you mean `on-table`?"));
    assert_eq!(diags[1].code, "P0401");
    assert_eq!(diags[1].labels[0].message, "declared here");
}

#[test]
fn types_used_as_predicates_get_a_hint() {
    let (_, diags) = load(
        "(define (domain d) (:requirements :typing) (:types truck) (:predicates (at ?x - truck))
           (:action a :parameters (?x) :precondition (truck ?x) :effect (at ?x)))
         (define (problem p) (:domain d) (:objects t - truck) (:init (at t)) (:goal (at t)))",
    );
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert!(
        diags[0]
            .hint
            .as_deref()
            .is_some_and(|h| h.contains("is a type")),
        "{diags:?}"
    );
}

#[test]
fn side_tables_point_at_declarations() {
    let text =
        "(define (domain d) (:predicates (p ?x)) (:action flip :parameters (?x) :effect (p ?x)))
                (define (problem q) (:domain d) (:objects o) (:init) (:goal (p o)))";
    let (items, diags) = parse_pddl(FileId(0), text, 0..text.len());
    assert!(diags.is_empty());
    let (PddlItem::Domain(d), PddlItem::Problem(p)) = (&items[0], &items[1]) else {
        panic!("domain then problem")
    };
    let l = lower_with_spans(d, p);
    assert!(l.task.is_some(), "{:?}", l.diagnostics);
    assert_eq!(&text[l.spans.actions[0].range()], "flip");
    assert_eq!(&text[l.spans.predicates[0].range()], "p");
    assert_eq!(&text[l.spans.objects[0].range()], "o");
    assert_eq!(l.spans.types, [None]);
}

#[test]
fn a_tree_with_syntax_errors_is_checked_but_not_lowered() {
    let (task, diags) = load(
        "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (p ?x) junk :effect (p ?x)))
         (define (problem q) (:domain d) (:objects o) (:init (p o)) (:goal (p o)))",
    );
    assert!(task.is_none());
    assert_eq!(diags.iter().map(|d| d.code).collect::<Vec<_>>(), ["P0002"]);
}

#[test]
fn a_variable_of_a_supertype_is_accepted_where_a_subtype_is_declared() {
    // PDDL planners accept this; the atom is simply false for objects of other subtypes.
    let t = task(
        "(define (domain d) (:requirements :typing) (:types truck - vehicle)
           (:predicates (fast ?t - truck) (at ?v - vehicle))
           (:action a :parameters (?v - vehicle) :precondition (fast ?v) :effect (at ?v)))
         (define (problem q) (:domain d) (:objects t - truck) (:init (fast t)) (:goal (at t)))",
    );
    assert_eq!(t.actions.len(), 1);
}

#[test]
fn separate_domain_and_problem_files() {
    let mut sources = SourceMap::new();
    let (task, diags) = ctask_check::pddl::load_task(
        &mut sources,
        (
            "d.pddl",
            b"(define (domain d) (:predicates (p)) (:action a :effect (p)))",
        ),
        (
            "p.pddl",
            b"(define (problem q) (:domain d) (:init) (:goal (p)))",
        ),
    );
    assert!(diags.is_empty(), "{diags:?}");
    let t = task.expect("a task");
    assert_eq!(
        (t.domain_name.as_str(), t.problem_name.as_str()),
        ("d", "q")
    );
    let (_, diags) =
        ctask_check::pddl::load_task(&mut sources, ("d.pddl", b""), ("p.pddl", b"; nothing"));
    assert_eq!(
        diags.iter().map(|d| d.code).collect::<Vec<_>>(),
        ["P0207", "P0207"]
    );
}
