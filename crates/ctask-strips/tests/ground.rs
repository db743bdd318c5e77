//! The grounding stages on small tasks whose ground sizes are known by hand.

mod common;

use common::*;
use ctask_strips::ground::{normalize, static_predicates};
use ctask_strips::*;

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
    let mut t = gripper(1);
    let stuck = PredId::from_idx(t.predicates.len());
    t.predicates.push(Predicate {
        name: "can-move".into(),
        params: vec![],
    });
    if let Formula::And(fs) = &mut t.actions[0].precondition {
        fs.push(Formula::Atom(Atom {
            pred: stuck,
            args: vec![],
        }));
    }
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
