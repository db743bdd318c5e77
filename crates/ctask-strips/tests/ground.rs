//! The grounding stages on small tasks whose ground sizes are known by hand.

mod common;

use common::*;
use ctask_strips::ground::{normalize, static_predicates};
use ctask_strips::*;

/// Asserts that grounding refused the task as too large, saying `why`.
fn assert_too_large(result: Result<(GroundTask, GroundStats), GroundError>, why: &str) {
    match result {
        Err(GroundError::TooLarge(msg)) => assert!(msg.contains(why), "{msg}"),
        other => panic!("expected TooLarge, got {:?}", other.map(|(_, s)| s)),
    }
}

#[test]
fn gripper_grounds_to_exactly_the_reachable_atoms_and_operators() {
    let t = gripper(2);
    let (g, stats) = ground(&t, &GroundConfig::default()).expect("grounds");
    // at-robby ×2, at ×(2 balls × 2 rooms), free ×2, carry ×(2 balls × 2 grippers).
    assert_eq!(g.num_facts(), 12);
    // move a→b, b→a (the inequality removes a→a); pick and drop: 2 balls × 2 rooms × 2 grippers.
    assert_eq!(g.ops.len(), 2 + 8 + 8);
    assert_eq!(stats.facts, 12);
    assert!(
        g.ops
            .iter()
            .all(|o| o.neg_pre.is_empty() && o.cond.is_empty())
    );
}

#[test]
fn blocks_grounds_relaxed_reachable_operators() {
    let t = blocks(3, &[&[0, 1, 2]], &[&[2, 1, 0]]);
    let (g, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    // pick-up, put-down ×3; stack, unstack ×9 (the relaxation also reaches (on b b)).
    assert_eq!(g.ops.len(), 3 + 3 + 9 + 9);
    // on ×9, ontable ×3, clear ×3, handempty, holding ×3.
    assert_eq!(g.num_facts(), 19);
}

#[test]
fn reachability_from_init_is_smaller_than_from_all_fluents() {
    // With one ball the gripper `right` is never used if it starts... both are free here,
    // so instead compare on a task where some atoms are unreachable from init: a robot in
    // room a that cannot move.
    let t = stuck_gripper();
    let (from_init, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    let all = GroundConfig {
        reachability: Reachability::AllFluents,
        ..GroundConfig::default()
    };
    let (from_all, _) = ground(&t, &all).expect("grounds");
    // From init: at-robby a, at ball a, free ×2, carry ×2; pick/drop in room a only.
    assert_eq!(from_init.num_facts(), 6);
    assert_eq!(from_init.ops.len(), 4);
    // From all fluents the robot may be anywhere: every pick and drop exists (no move:
    // can-move is static and false).
    assert_eq!(from_all.ops.len(), 8);
    assert!(from_all.num_facts() > from_init.num_facts());
}

#[test]
fn static_predicates_are_those_no_effect_mentions() {
    let t = gripper(1);
    assert!(
        static_predicates(&t).iter().all(|s| !s),
        "every gripper predicate changes"
    );
    let mut t2 = t.clone();
    t2.predicates.push(Predicate {
        name: "adjacent".into(),
        params: vec![],
    });
    assert_eq!(static_predicates(&t2).last(), Some(&true));
}

#[test]
fn normalize_makes_one_schema_per_disjunct() {
    let mut t = gripper(1);
    let a = &mut t.actions[0];
    a.precondition = Formula::Or(vec![a.precondition.clone(), Formula::False, Formula::True]);
    let schemas = normalize::schemas(0, &t.actions[0]);
    // The `false` disjunct vanishes, `true` is a branch with no literals.
    assert_eq!(schemas.len(), 2);
    assert!(schemas[1].branch.lits.is_empty());
}

#[test]
fn grounding_limits_are_honoured() {
    let t = gripper(30);
    let tight = GroundConfig {
        max_ops: 50,
        ..GroundConfig::default()
    };
    assert!(matches!(ground(&t, &tight), Err(GroundError::TooLarge(_))));
    let past = GroundConfig {
        deadline: Some(std::time::Instant::now()),
        ..GroundConfig::default()
    };
    assert_eq!(ground(&t, &past).err(), Some(GroundError::Timeout));
}

/// A task built to blow up grounding: `n` objects, an action with `params` unconstrained
/// parameters, and an effect under `forall` over `fvars` variables.
fn explosive(n: usize, params: usize, fvars: usize) -> LiftedTask {
    let mut b = B::new();
    let p = b.pred("p", &[OBJECT_TYPE]);
    let q = b.pred("q", &vec![OBJECT_TYPE; fvars.max(1)]);
    for i in 0..n {
        b.obj(&format!("o{i}"), OBJECT_TYPE);
    }
    let vars = vec![OBJECT_TYPE; params + fvars];
    let fv: Vec<VarId> = (params..params + fvars).map(|i| VarId(i as u32)).collect();
    let args: Vec<Term> = fv.iter().map(|v| Term::Var(*v)).collect();
    let eff = if fvars == 0 {
        add(p, &[v(0)])
    } else {
        Effect::Forall(fv, Box::new(add(q, &args)))
    };
    b.action("boom", &vars, params, Formula::True, eff);
    b.t.goal = at(p, &[o(ObjectId(0))]);
    b.t
}

#[test]
fn unconstrained_parameters_hit_the_operator_limit_not_memory() {
    // 50^8 bindings: stopped at the operator cap without building them all.
    let t = explosive(50, 8, 0);
    let config = GroundConfig {
        max_ops: 100_000,
        ..GroundConfig::default()
    };
    assert!(matches!(ground(&t, &config), Err(GroundError::TooLarge(_))));
}

#[test]
fn universal_effects_and_quantified_goals_hit_the_work_limit() {
    // One operator whose forall effect ranges over 100^5 tuples.
    let t = explosive(100, 1, 5);
    let config = GroundConfig {
        max_work: 1_000_000,
        ..GroundConfig::default()
    };
    assert_too_large(ground(&t, &config), "grounding limit");
    // A goal quantified over 60^5 tuples.
    let mut t = explosive(60, 1, 0);
    let vars: Vec<VarId> = (0..5).map(VarId).collect();
    t.goal_vars = vec![
        Var {
            name: "?x".into(),
            types: vec![OBJECT_TYPE]
        };
        5
    ];
    let p = t.predicate_named("p").expect("p");
    t.goal = Formula::Forall(
        vars,
        Box::new(Formula::Or(vec![at(p, &[v(0)]), at(p, &[v(4)])])),
    );
    assert!(matches!(ground(&t, &config), Err(GroundError::TooLarge(_))));
    // The same limits are generous for real tasks.
    assert!(ground(&gripper(10), &config).is_ok());
}

#[test]
fn a_deadline_stops_an_explosive_grounding() {
    let t = explosive(100, 1, 5);
    let deadline = std::time::Instant::now() + std::time::Duration::from_millis(50);
    let config = GroundConfig {
        max_work: u64::MAX,
        deadline: Some(deadline),
        ..GroundConfig::default()
    };
    assert_eq!(ground(&t, &config).err(), Some(GroundError::Timeout));
}

#[test]
fn preconditions_and_goals_written_many_times_over_ground_as_written_once() {
    let t = gripper(2);
    let (want, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    let mut long = t.clone();
    for a in &mut long.actions {
        a.precondition = Formula::And(vec![a.precondition.clone(); 20_000]);
    }
    long.goal = Formula::And(vec![long.goal.clone(); 50_000]);
    let (g, _) = ground(&long, &GroundConfig::default()).expect("grounds");
    assert_eq!(g.ops.len(), want.ops.len());
    assert_eq!(g.num_facts(), want.num_facts());
    for (a, b) in g.ops.iter().zip(&want.ops) {
        assert_eq!(a.pre, b.pre);
    }
}

/// `n` objects, `boom ?x` making `(p ?x)` true, and `go` whose precondition is a universal
/// over `k` variables of `(or (and (p ?y1) … (p ?yk)) (never))`: fluent, so it is
/// instantiated whole, and `never` is never reached, so it is one conjunction in the end.
fn universal_precondition(n: usize, k: usize) -> LiftedTask {
    let t = explosive(n, 1, 0);
    let p = t.predicate_named("p").expect("p");
    let mut b = B { t };
    let done = b.pred("done", &[]);
    let never = b.pred("never", &[]);
    b.action("nv", &[], 0, at(never, &[]), add(never, &[]));
    let vars: Vec<VarId> = (0..k as u32).map(VarId).collect();
    let all = Formula::And(vars.iter().map(|x| at(p, &[Term::Var(*x)])).collect());
    let body = Formula::Or(vec![all, at(never, &[])]);
    b.action(
        "go",
        &vec![OBJECT_TYPE; k],
        0,
        Formula::Forall(vars, Box::new(body)),
        add(done, &[]),
    );
    b.t.goal = at(done, &[]);
    b.t
}

#[test]
fn formulas_kept_whole_count_against_the_memory_limit() {
    // 40^3 disjunctions of three atoms: a few MB of formula for one operator.
    let t = universal_precondition(40, 3);
    let (g, stats) = ground(&t, &GroundConfig::default()).expect("grounds");
    assert!(
        stats.bytes > 64_000 * 3 * 32,
        "counted {} bytes",
        stats.bytes
    );
    assert!(g.ops.iter().any(|o| t.actions[o.action.idx()].name == "go"));
    let tight = GroundConfig {
        max_bytes: 1 << 20,
        ..GroundConfig::default()
    };
    assert_too_large(ground(&t, &tight), "memory limit");
}

#[test]
fn operators_count_against_the_memory_limit() {
    let t = gripper(30);
    let (_, stats) = ground(&t, &GroundConfig::default()).expect("grounds");
    let tight = GroundConfig {
        max_bytes: stats.bytes / 2,
        ..GroundConfig::default()
    };
    assert_too_large(ground(&t, &tight), "memory limit");
}

#[test]
fn preconditions_split_into_alternatives_count_against_the_operator_limit() {
    // Each of 100 bindings has 17 × 17 alternatives, more than normalisation splits into
    // schemas: 100 proto-operators whose preconditions become 28 900 operators.
    let mut b = B::new();
    let ps: Vec<PredId> = (0..34)
        .map(|i| b.pred(&format!("p{i}"), &[OBJECT_TYPE]))
        .collect();
    let done = b.pred("done", &[OBJECT_TYPE]);
    for i in 0..100 {
        b.obj(&format!("o{i}"), OBJECT_TYPE);
    }
    let all: Vec<Effect> = ps.iter().map(|p| add(*p, &[v(0)])).collect();
    b.action("mk", &[OBJECT_TYPE], 1, Formula::True, Effect::And(all));
    let or = |ps: &[PredId]| Formula::Or(ps.iter().map(|p| at(*p, &[v(0)])).collect());
    b.action(
        "go",
        &[OBJECT_TYPE],
        1,
        Formula::And(vec![or(&ps[..17]), or(&ps[17..])]),
        add(done, &[v(0)]),
    );
    b.t.goal = at(done, &[o(ObjectId(0))]);
    let (g, _) = ground(&b.t, &GroundConfig::default()).expect("grounds");
    assert_eq!(g.ops.len(), 100 + 28_900);
    let tight = GroundConfig {
        max_ops: 10_000,
        ..GroundConfig::default()
    };
    assert_too_large(ground(&b.t, &tight), "into alternatives");
}

#[test]
fn a_few_alternatives_of_a_long_conjunction_hit_the_literal_limit() {
    // 12 two-way disjunctions and `n` atoms: 4 096 alternatives of n + 12 literals each.
    let goal = |n: usize| {
        let t = explosive(n.max(24), 1, 0);
        let p = t.predicate_named("p").expect("p");
        let a = |i: usize| at(p, &[o(ObjectId(i as u32))]);
        let mut parts: Vec<Formula> = (0..12)
            .map(|i| Formula::Or(vec![a(2 * i), a(2 * i + 1)]))
            .collect();
        parts.extend((0..n).map(a));
        LiftedTask {
            goal: Formula::And(parts),
            ..t
        }
    };
    let (g, _) = ground(&goal(1_000), &GroundConfig::default()).expect("grounds");
    assert_eq!(g.goal.alternatives.len(), 4_096);
    assert_too_large(ground(&goal(5_000), &GroundConfig::default()), "literals");
}
