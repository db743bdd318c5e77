//! A small builder for lifted tasks, so the solver is tested without the front end.

#![allow(dead_code)]

use ctask_strips::*;

#[derive(Debug)]
pub struct B {
    pub t: LiftedTask,
}

pub fn v(i: u32) -> Term {
    Term::Var(VarId(i))
}

impl B {
    pub fn new() -> Self {
        B {
            t: LiftedTask::new("d", "p"),
        }
    }

    pub fn ty(&mut self, name: &str, parent: TypeId) -> TypeId {
        self.t.types.push(TypeDef {
            name: name.into(),
            parents: vec![parent],
        });
        TypeId::from_idx(self.t.types.len() - 1)
    }

    pub fn obj(&mut self, name: &str, ty: TypeId) -> ObjectId {
        self.t.objects.push(Object {
            name: name.into(),
            types: vec![ty],
        });
        ObjectId::from_idx(self.t.objects.len() - 1)
    }

    pub fn pred(&mut self, name: &str, params: &[TypeId]) -> PredId {
        self.t.predicates.push(Predicate {
            name: name.into(),
            params: params.iter().map(|t| vec![*t]).collect(),
        });
        PredId::from_idx(self.t.predicates.len() - 1)
    }

    /// An action whose variables are `vars` (the first `nparams` are parameters).
    pub fn action(
        &mut self,
        name: &str,
        vars: &[TypeId],
        nparams: usize,
        pre: Formula,
        eff: Effect,
    ) -> ActionId {
        self.t.actions.push(Action {
            name: name.into(),
            vars: vars
                .iter()
                .enumerate()
                .map(|(i, t)| Var {
                    name: format!("?v{i}"),
                    types: vec![*t],
                })
                .collect(),
            num_params: nparams,
            precondition: pre,
            effect: eff,
            cost: Vec::new(),
        });
        ActionId::from_idx(self.t.actions.len() - 1)
    }

    pub fn init(&mut self, p: PredId, args: &[ObjectId]) {
        self.t.init.push(GroundAtom {
            pred: p,
            args: args.to_vec(),
        });
    }
}

pub fn at(p: PredId, args: &[Term]) -> Formula {
    Formula::Atom(Atom {
        pred: p,
        args: args.to_vec(),
    })
}

pub fn add(p: PredId, args: &[Term]) -> Effect {
    Effect::Add(Atom {
        pred: p,
        args: args.to_vec(),
    })
}

pub fn del(p: PredId, args: &[Term]) -> Effect {
    Effect::Delete(Atom {
        pred: p,
        args: args.to_vec(),
    })
}

pub fn not(f: Formula) -> Formula {
    Formula::Not(Box::new(f))
}

pub fn o(x: ObjectId) -> Term {
    Term::Object(x)
}

/// The 4-operator blocksworld with the given initial towers and goal towers (bottom first).
pub fn blocks(n: usize, init: &[&[usize]], goal: &[&[usize]]) -> LiftedTask {
    let mut b = B::new();
    let obj = OBJECT_TYPE;
    let on = b.pred("on", &[obj, obj]);
    let ontable = b.pred("ontable", &[obj]);
    let clear = b.pred("clear", &[obj]);
    let empty = b.pred("handempty", &[]);
    let holding = b.pred("holding", &[obj]);
    b.action(
        "pick-up",
        &[obj],
        1,
        Formula::And(vec![
            at(clear, &[v(0)]),
            at(ontable, &[v(0)]),
            at(empty, &[]),
        ]),
        Effect::And(vec![
            del(ontable, &[v(0)]),
            del(clear, &[v(0)]),
            del(empty, &[]),
            add(holding, &[v(0)]),
        ]),
    );
    b.action(
        "put-down",
        &[obj],
        1,
        at(holding, &[v(0)]),
        Effect::And(vec![
            del(holding, &[v(0)]),
            add(clear, &[v(0)]),
            add(empty, &[]),
            add(ontable, &[v(0)]),
        ]),
    );
    b.action(
        "stack",
        &[obj, obj],
        2,
        Formula::And(vec![at(holding, &[v(0)]), at(clear, &[v(1)])]),
        Effect::And(vec![
            del(holding, &[v(0)]),
            del(clear, &[v(1)]),
            add(clear, &[v(0)]),
            add(empty, &[]),
            add(on, &[v(0), v(1)]),
        ]),
    );
    b.action(
        "unstack",
        &[obj, obj],
        2,
        Formula::And(vec![
            at(on, &[v(0), v(1)]),
            at(clear, &[v(0)]),
            at(empty, &[]),
        ]),
        Effect::And(vec![
            add(holding, &[v(0)]),
            add(clear, &[v(1)]),
            del(clear, &[v(0)]),
            del(empty, &[]),
            del(on, &[v(0), v(1)]),
        ]),
    );
    let ids: Vec<ObjectId> = (0..n).map(|i| b.obj(&format!("b{i}"), obj)).collect();
    b.init(empty, &[]);
    for tower in init {
        b.init(ontable, &[ids[tower[0]]]);
        for w in tower.windows(2) {
            b.init(on, &[ids[w[1]], ids[w[0]]]);
        }
        b.init(clear, &[ids[*tower.last().expect("non-empty tower")]]);
    }
    let mut g = Vec::new();
    for tower in goal {
        g.push(at(ontable, &[o(ids[tower[0]])]));
        for w in tower.windows(2) {
            g.push(at(on, &[o(ids[w[1]]), o(ids[w[0]])]));
        }
    }
    b.t.goal = Formula::And(g);
    b.t
}

/// Gripper (typed) with `n` balls starting in room a, goal: all in room b.
pub fn gripper(n: usize) -> LiftedTask {
    let mut b = B::new();
    let room = b.ty("room", OBJECT_TYPE);
    let ball = b.ty("ball", OBJECT_TYPE);
    let grip = b.ty("gripper", OBJECT_TYPE);
    let at_robby = b.pred("at-robby", &[room]);
    let at_ball = b.pred("at", &[ball, room]);
    let free = b.pred("free", &[grip]);
    let carry = b.pred("carry", &[ball, grip]);
    b.action(
        "move",
        &[room, room],
        2,
        Formula::And(vec![
            at(at_robby, &[v(0)]),
            not(Formula::Equals(v(0), v(1))),
        ]),
        Effect::And(vec![add(at_robby, &[v(1)]), del(at_robby, &[v(0)])]),
    );
    b.action(
        "pick",
        &[ball, room, grip],
        3,
        Formula::And(vec![
            at(at_ball, &[v(0), v(1)]),
            at(at_robby, &[v(1)]),
            at(free, &[v(2)]),
        ]),
        Effect::And(vec![
            add(carry, &[v(0), v(2)]),
            del(at_ball, &[v(0), v(1)]),
            del(free, &[v(2)]),
        ]),
    );
    b.action(
        "drop",
        &[ball, room, grip],
        3,
        Formula::And(vec![at(carry, &[v(0), v(2)]), at(at_robby, &[v(1)])]),
        Effect::And(vec![
            add(at_ball, &[v(0), v(1)]),
            add(free, &[v(2)]),
            del(carry, &[v(0), v(2)]),
        ]),
    );
    let ra = b.obj("rooma", room);
    let rb = b.obj("roomb", room);
    let l = b.obj("left", grip);
    let r = b.obj("right", grip);
    b.init(at_robby, &[ra]);
    b.init(free, &[l]);
    b.init(free, &[r]);
    let mut g = Vec::new();
    for i in 0..n {
        let x = b.obj(&format!("ball{i}"), ball);
        b.init(at_ball, &[x, ra]);
        g.push(at(at_ball, &[o(x), o(rb)]));
    }
    b.t.goal = Formula::And(g);
    b.t
}

/// Gripper with one ball whose robot cannot move: `move` requires `can-move`, which
/// nothing makes true.
pub fn stuck_gripper() -> LiftedTask {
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
    t
}

/// A* with h_max: optimal plans.
pub const ASTAR_MAX: PlannerConfig = PlannerConfig {
    search: SearchKind::AStar,
    heuristic: HeuristicKind::Max,
    costs: None,
};

/// Grounds from the initial state and plans; panics only on a solver bug, which is what a
/// test should report.
pub fn solve(t: &LiftedTask, config: PlannerConfig) -> Option<Vec<PlanStep>> {
    let (g, _) = ground(t, &GroundConfig::default()).expect("grounding a small task succeeds");
    match plan(&g, &g.init, &g.goal, config, &Budget::seconds(60.0)).0 {
        Outcome::Solved(ops) => Some(ops.iter().map(|o| g.op(*o).step()).collect()),
        Outcome::Unsolvable => None,
        Outcome::Exhausted(e) => panic!("budget exhausted on a small task: {e:?}"),
    }
}

pub fn configs() -> Vec<PlannerConfig> {
    let mut out = Vec::new();
    for search in [
        SearchKind::LazyGbfs,
        SearchKind::EagerGbfs,
        SearchKind::AStar,
        SearchKind::WeightedAStar(3),
    ] {
        for heuristic in [
            HeuristicKind::Ff,
            HeuristicKind::Add,
            HeuristicKind::Max,
            HeuristicKind::Blind,
            HeuristicKind::GoalCount,
            HeuristicKind::Landmarks,
            HeuristicKind::FfLandmarks,
        ] {
            out.push(PlannerConfig {
                search,
                heuristic,
                costs: None,
            });
        }
    }
    out
}
