//! Action costs and derived predicates, on tasks built without the front end.

mod common;

use common::*;
use ctask_strips::*;

const ASTAR_BLIND: PlannerConfig = PlannerConfig {
    search: SearchKind::AStar,
    heuristic: HeuristicKind::Blind,
    costs: None,
};

/// Places x, y, z; `drive` along roads x→y→z costs their length (3 and 4), `fly` anywhere
/// costs 100. The goal is to be at z.
fn roads(metric: bool) -> (LiftedTask, [ObjectId; 3]) {
    let mut b = B::new();
    let place = b.ty("place", OBJECT_TYPE);
    let [x, y, z] = ["x", "y", "z"].map(|n| b.obj(n, place));
    let at_p = b.pred("at", &[place]);
    let road = b.pred("road", &[place, place]);
    let drive = b.action(
        "drive",
        &[place, place],
        2,
        Formula::And(vec![at(at_p, &[v(0)]), at(road, &[v(0), v(1)])]),
        Effect::And(vec![del(at_p, &[v(0)]), add(at_p, &[v(1)])]),
    );
    let fly = b.action(
        "fly",
        &[place, place],
        2,
        at(at_p, &[v(0)]),
        Effect::And(vec![del(at_p, &[v(0)]), add(at_p, &[v(1)])]),
    );
    b.t.functions.push(Function {
        name: "length".into(),
        params: vec![vec![place], vec![place]],
    });
    let len = FuncId(0);
    b.t.actions[drive.idx()].cost = vec![CostTerm::Function(len, vec![v(0), v(1)])];
    b.t.actions[fly.idx()].cost = vec![CostTerm::Const(100)];
    b.init(at_p, &[x]);
    // A road z → x without a length: driving it is not possible.
    for (a, c, value) in [(x, y, Some(3)), (y, z, Some(4)), (z, x, None)] {
        b.init(road, &[a, c]);
        if let Some(value) = value {
            b.t.function_values.push(FunctionValue {
                func: len,
                args: vec![a, c],
                value,
            });
        }
    }
    b.t.goal = at(at_p, &[o(z)]);
    b.t.metric = metric;
    (b.t, [x, y, z])
}

#[test]
fn operators_cost_what_their_terms_say_and_the_optimal_plan_is_the_cheapest() {
    let (t, [x, _, z]) = roads(true);
    let (g, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    let cost_of = |name: &str, a: ObjectId, b: ObjectId| {
        g.ops
            .iter()
            .find(|op| t.actions[op.action.idx()].name == name && op.args == [a, b])
            .map(|op| op.cost)
    };
    assert_eq!(
        cost_of("drive", x, t.object_named("y").expect("y")),
        Some(3)
    );
    assert_eq!(cost_of("fly", x, z), Some(100));
    assert_eq!(cost_of("drive", z, x), None, "its length is undefined");
    let plan = solve(&t, ASTAR_BLIND).expect("a plan");
    assert_eq!(plan.len(), 2, "drive twice rather than fly once");
    validate(&t, &plan).expect("valid");
    assert_eq!(plan_cost(&t, &plan), Some(7));
}

#[test]
fn without_a_metric_every_action_costs_one() {
    let (t, [x, _, z]) = roads(false);
    let plan = solve(&t, ASTAR_BLIND).expect("a plan");
    assert_eq!(plan.len(), 1, "flying is one step");
    assert_eq!(plan_cost(&t, &plan), Some(1));
    let fly = t.action_named("fly").expect("fly");
    assert_eq!(
        plan,
        [PlanStep {
            action: fly,
            args: vec![x, z]
        }]
    );
}

#[test]
fn the_validator_rejects_a_step_whose_cost_is_undefined() {
    let (mut t, [x, _, z]) = roads(true);
    t.init.retain(|a| a.args.first() != Some(&x));
    t.init.push(GroundAtom {
        pred: t.predicate_named("at").expect("at"),
        args: vec![z],
    });
    t.goal = Formula::Atom(Atom {
        pred: t.predicate_named("at").expect("at"),
        args: vec![Term::Object(x)],
    });
    let drive = t.action_named("drive").expect("drive");
    let step = PlanStep {
        action: drive,
        args: vec![z, x],
    };
    assert!(matches!(
        validate(&t, std::slice::from_ref(&step)),
        Err(PlanError::NotApplicable { step: 0, .. })
    ));
    assert_eq!(plan_cost(&t, &[step]), None);
}

/// Nodes n0 … n3 with edges n0 → n1 and n2 → n3; `reach` (derived) is what the start n0
/// reaches, `cut` (derived, a stratum higher) is its negation. `link ?a ?b` adds an edge
/// from a reached node; the goal asks for `reach n3` and `not (cut n2)`.
fn graph() -> (LiftedTask, [ObjectId; 4], [PredId; 4]) {
    let mut b = B::new();
    let node = b.ty("node", OBJECT_TYPE);
    let ns = ["n0", "n1", "n2", "n3"].map(|n| b.obj(n, node));
    let edge = b.pred("edge", &[node, node]);
    let start = b.pred("start", &[node]);
    let reach = b.pred("reach", &[node]);
    let cut = b.pred("cut", &[node]);
    b.action(
        "link",
        &[node, node],
        2,
        at(reach, &[v(0)]),
        add(edge, &[v(0), v(1)]),
    );
    let var = |name: &str| Var {
        name: name.into(),
        types: vec![node],
    };
    // An axiom with one head variable, the first of `vars`.
    let axiom = |vars, num_params, pred, body| Axiom {
        vars,
        num_head: 1,
        num_params,
        head: Atom {
            pred,
            args: vec![v(0)],
        },
        body,
    };
    b.t.axioms
        .push(axiom(vec![var("?a")], 1, reach, at(start, &[v(0)])));
    b.t.axioms.push(axiom(
        vec![var("?a"), var("?b")],
        2,
        reach,
        Formula::And(vec![at(reach, &[v(1)]), at(edge, &[v(1), v(0)])]),
    ));
    b.t.axioms
        .push(axiom(vec![var("?a")], 1, cut, not(at(reach, &[v(0)]))));
    b.t.stratify().expect("stratified");
    b.init(start, &[ns[0]]);
    b.init(edge, &[ns[0], ns[1]]);
    b.init(edge, &[ns[2], ns[3]]);
    b.t.goal = Formula::And(vec![at(reach, &[o(ns[3])]), not(at(cut, &[o(ns[2])]))]);
    (b.t, ns, [edge, start, reach, cut])
}

#[test]
fn derived_facts_are_recomputed_in_every_state() {
    let (t, ns, [_, _, reach, cut]) = graph();
    assert_eq!(t.stratum_of(reach), 0);
    assert_eq!(t.stratum_of(cut), 1);
    let (g, _) = ground(&t, &GroundConfig::default()).expect("grounds");
    let holds = |s: &[u64], p: PredId, x: ObjectId| {
        g.fact(&GroundAtom {
            pred: p,
            args: vec![x],
        })
        .is_some_and(|f| s.has(f))
    };
    assert!(holds(&g.init, reach, ns[1]));
    assert!(!holds(&g.init, reach, ns[3]));
    assert!(holds(&g.init, cut, ns[3]));
    // Linking n1 → n2 makes n2 and n3 reached and no longer cut.
    let link = g
        .ops
        .iter()
        .find(|op| op.args == [ns[1], ns[2]])
        .expect("link n1 n2");
    let s = g.apply(link, &g.init);
    assert!(holds(&s, reach, ns[3]));
    assert!(!holds(&s, cut, ns[2]) && !holds(&s, cut, ns[3]));
    for c in configs() {
        let plan = solve(&t, c).unwrap_or_else(|| panic!("{c:?}: no plan"));
        validate(&t, &plan).unwrap_or_else(|e| panic!("{c:?}: {e}"));
        if c.search == SearchKind::AStar {
            assert_eq!(plan.len(), 1, "{c:?}");
        }
    }
}

#[test]
fn a_predicate_depending_on_its_own_negation_has_no_stratum() {
    let (mut t, _, [_, _, reach, _]) = graph();
    t.axioms[1].body = not(at(reach, &[v(1)]));
    // `reach` is on the negative cycle; `cut`, which reads it, has no stratum either.
    let err = t.stratify().expect_err("no stratification");
    assert!(err == reach || err == t.predicate_named("cut").expect("cut"));
}
