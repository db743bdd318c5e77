//! ADL features handled by grounding: negative preconditions, disjunctions, existential and
//! universal preconditions, conditional and universal effects, disjunctive goals.

mod common;

use common::*;
use ctask_strips::*;

/// A lamp world: `toggle ?l` flips lamp ?l (conditional effects); `all-on` needs every lamp
/// on (universal precondition) and gives `done`; `any-off` needs some lamp off (existential)
/// and gives `seen-off`; `reset` switches every lamp off (universal conditional effect).
fn lamps(n: usize) -> (LiftedTask, Vec<ObjectId>, [PredId; 3]) {
    let mut b = B::new();
    let lamp = b.ty("lamp", OBJECT_TYPE);
    let on = b.pred("on", &[lamp]);
    let done = b.pred("done", &[]);
    let seen_off = b.pred("seen-off", &[]);
    b.action(
        "toggle",
        &[lamp],
        1,
        Formula::True,
        Effect::And(vec![
            Effect::When(at(on, &[v(0)]), Box::new(del(on, &[v(0)]))),
            Effect::When(not(at(on, &[v(0)])), Box::new(add(on, &[v(0)]))),
        ]),
    );
    b.action(
        "all-on",
        &[lamp],
        0,
        Formula::Forall(vec![VarId(0)], Box::new(at(on, &[v(0)]))),
        add(done, &[]),
    );
    b.action(
        "any-off",
        &[lamp],
        0,
        Formula::Exists(vec![VarId(0)], Box::new(not(at(on, &[v(0)])))),
        add(seen_off, &[]),
    );
    b.action(
        "reset",
        &[lamp],
        0,
        at(done, &[]),
        Effect::Forall(
            vec![VarId(0)],
            Box::new(Effect::When(at(on, &[v(0)]), Box::new(del(on, &[v(0)])))),
        ),
    );
    let ls: Vec<ObjectId> = (0..n).map(|i| b.obj(&format!("l{i}"), lamp)).collect();
    b.init(on, &[ls[0]]);
    (b.t, ls, [on, done, seen_off])
}

#[test]
fn conditional_effects_and_universal_preconditions() {
    let (mut t, ls, [on, done, _]) = lamps(4);
    // Goal: done, and afterwards l0 off (needs reset or toggle after all-on).
    t.goal = Formula::And(vec![at(done, &[]), not(at(on, &[o(ls[0])]))]);
    for c in configs() {
        let plan = solve(&t, c).unwrap_or_else(|| panic!("{c:?}: no plan"));
        validate(&t, &plan).unwrap_or_else(|e| panic!("{c:?}: {e}"));
    }
    let opt = solve(&t, ASTAR_MAX).expect("plan");
    // Toggle l1, l2, l3 on, all-on, toggle l0 off.
    assert_eq!(opt.len(), 5);
}

#[test]
fn existential_precondition_and_disjunctive_goal() {
    let (mut t, ls, [on, _, seen]) = lamps(3);
    // Some lamp is off initially, so any-off applies at once.
    t.goal = at(seen, &[]);
    assert_eq!(solve(&t, ASTAR_MAX).map(|p| p.len()), Some(1));
    let gbfs = solve(&t, PlannerConfig::default()).expect("plan");
    validate(&t, &gbfs).expect("valid");
    // Disjunctive goal: l1 on or l2 on: one toggle.
    t.goal = Formula::Or(vec![at(on, &[o(ls[1])]), at(on, &[o(ls[2])])]);
    for c in configs() {
        let plan = solve(&t, c).expect("plan");
        assert!(!plan.is_empty());
        validate(&t, &plan).expect("valid");
    }
    let opt = solve(&t, ASTAR_MAX).expect("plan");
    assert_eq!(opt.len(), 1);
}

#[test]
fn negative_preconditions_imply_and_universal_effects() {
    let (mut t, ls, [on, done, _]) = lamps(2);
    // Goal: every lamp off after having been all on (done): reset is a universal
    // conditional effect. (imply (on l0) (done)) is in the goal too.
    t.goal = Formula::And(vec![
        at(done, &[]),
        Formula::Forall(vec![VarId(0)], Box::new(not(at(on, &[v(0)])))),
        Formula::Imply(Box::new(at(on, &[o(ls[0])])), Box::new(at(done, &[]))),
    ]);
    t.goal_vars = vec![Var {
        name: "?l".into(),
        types: vec![TypeId(1)],
    }];
    for c in configs() {
        let plan = solve(&t, c).unwrap_or_else(|| panic!("{c:?}: no plan"));
        validate(&t, &plan).unwrap_or_else(|e| panic!("{c:?}: {e}"));
    }
    let opt = solve(
        &t,
        PlannerConfig {
            search: SearchKind::AStar,
            heuristic: HeuristicKind::Blind,
            costs: None,
        },
    )
    .expect("plan");
    // toggle l1, all-on, reset.
    assert_eq!(opt.len(), 3);
}

#[test]
fn validator_says_which_step_fails_and_why() {
    let t = blocks(3, &[&[0, 1, 2]], &[&[2, 1, 0]]);
    let pick = t.action_named("pick-up").expect("pick-up");
    let b0 = t.object_named("b0").expect("b0");
    let err = validate(
        &t,
        &[PlanStep {
            action: pick,
            args: vec![b0],
        }],
    )
    .expect_err("b0 is under b1");
    match err {
        PlanError::NotApplicable { step: 0, reason } => {
            assert!(reason.contains("(clear b0) does not hold"), "{reason}")
        }
        other => panic!("unexpected {other:?}"),
    }
    let err = validate(&t, &[]).expect_err("goal not reached");
    assert!(matches!(err, PlanError::GoalNotReached { .. }));
    let err = validate(
        &t,
        &[PlanStep {
            action: pick,
            args: vec![],
        }],
    )
    .expect_err("arity");
    assert!(matches!(err, PlanError::BadStep { step: 0, .. }));
}

#[test]
fn static_facts_are_folded_away() {
    // In gripper, nothing is static except types; make `move` need a static `connected`.
    let mut t = gripper(2);
    let room = TypeId(1);
    let conn = PredId::from_idx(t.predicates.len());
    t.predicates.push(Predicate {
        name: "connected".into(),
        params: vec![vec![room], vec![room]],
    });
    if let Formula::And(fs) = &mut t.actions[0].precondition {
        fs.push(Formula::Atom(Atom {
            pred: conn,
            args: vec![v(0), v(1)],
        }));
    }
    let (ra, rb) = (
        t.object_named("rooma").expect("a"),
        t.object_named("roomb").expect("b"),
    );
    t.init.push(GroundAtom {
        pred: conn,
        args: vec![ra, rb],
    });
    let (g, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    // Only a → b can be moved along, and no fact of `connected` is a fluent fact.
    let moves: Vec<&Operator> = g.ops.iter().filter(|o| o.action == ActionId(0)).collect();
    assert_eq!(moves.len(), 1);
    assert!(g.facts.iter().all(|f| f.pred != conn));
    let plan = solve(&t, PlannerConfig::default()).expect("plan");
    validate(&t, &plan).expect("valid");
}

#[test]
fn a_replay_past_its_step_budget_says_so_instead_of_running_on() {
    // One action whose effect adds (r ?a ?b ?c) for every triple of 400 objects: 64 M atoms.
    let mut b = B::new();
    let obj = b.ty("obj", OBJECT_TYPE);
    for i in 0..400 {
        b.obj(&format!("o{i}"), obj);
    }
    let r = b.pred("r", &[obj, obj, obj]);
    let eff = Effect::Forall(
        vec![VarId::from_idx(0), VarId::from_idx(1), VarId::from_idx(2)],
        Box::new(add(r, &[v(0), v(1), v(2)])),
    );
    let a = b.action("fill", &[obj, obj, obj], 0, Formula::True, eff);
    let t = b.t;
    let err = validate(
        &t,
        &[PlanStep {
            action: a,
            args: vec![],
        }],
    )
    .expect_err("too large");
    assert_eq!(err, PlanError::TooLarge { step: 0 });
    assert!(err.to_string().contains("more than 1000000"), "{err}");
    // Within the bound for one step, past it for the plan: the replay stops at the step
    // that crosses it.
    let mut b = B::new();
    let obj = b.ty("obj", OBJECT_TYPE);
    for i in 0..400 {
        b.obj(&format!("o{i}"), obj);
    }
    let r = b.pred("r", &[obj, obj]);
    let eff = Effect::Forall(
        vec![VarId::from_idx(0), VarId::from_idx(1)],
        Box::new(add(r, &[v(0), v(1)])),
    );
    let a = b.action("fill", &[obj, obj], 0, Formula::True, eff);
    let t = b.t;
    let step = PlanStep {
        action: a,
        args: vec![],
    };
    let err = validate(&t, &vec![step; 100]).expect_err("too large in all");
    // Each step is 160 400 bindings and 160 000 atoms: the 5 M of the whole replay run out
    // in the sixteenth.
    assert_eq!(err, PlanError::TooLarge { step: 15 });
}
