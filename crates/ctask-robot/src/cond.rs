//! Conditions over a state as plain data: what `repeat until`, transition guards, task goals
//! and predicate bindings compile to. A condition combines the built-in predicates and
//! measures, facts set by virtual actions and predicates the embedding program registers
//! ([`ExternPredicates`]) with `not`, `and` and `or`.

use super::predicates::{Snapshot, attached, hand_empty};
use super::scene::{EntityRef, GeoState, Scene};
use ctask_geom::HandId;
use ctask_index::cmp::CmpOp;
use std::fmt::Write as _;

/// A built-in predicate of the `.ctask` language, less the measures (the compiler's tests
/// check that the two lists agree).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BuiltinPred {
    /// `resting_on(x, y)`
    RestingOn,
    /// `clear_above(x)`
    ClearAbove,
    /// `attached(x[, hand])`
    Attached,
    /// `hand_empty([hand])`
    HandEmpty,
    /// `inside(x, container)`
    Inside,
    /// `at_edge(x, surface)`
    AtEdge,
    /// `touching(x, y)`
    Touching,
}

impl BuiltinPred {
    pub const ALL: [BuiltinPred; 7] = [
        BuiltinPred::RestingOn,
        BuiltinPred::ClearAbove,
        BuiltinPred::Attached,
        BuiltinPred::HandEmpty,
        BuiltinPred::Inside,
        BuiltinPred::AtEdge,
        BuiltinPred::Touching,
    ];

    pub fn by_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The name in `.ctask` source.
    pub fn name(self) -> &'static str {
        match self {
            BuiltinPred::RestingOn => "resting_on",
            BuiltinPred::ClearAbove => "clear_above",
            BuiltinPred::Attached => "attached",
            BuiltinPred::HandEmpty => "hand_empty",
            BuiltinPred::Inside => "inside",
            BuiltinPred::AtEdge => "at_edge",
            BuiltinPred::Touching => "touching",
        }
    }

    /// How many entity arguments the predicate takes (the hand is not one of them).
    pub fn arity(self) -> usize {
        match self {
            BuiltinPred::HandEmpty => 0,
            BuiltinPred::ClearAbove | BuiltinPred::Attached => 1,
            BuiltinPred::RestingOn
            | BuiltinPred::Inside
            | BuiltinPred::AtEdge
            | BuiltinPred::Touching => 2,
        }
    }
}

/// A built-in measure, compared with a length in a condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Measure {
    /// `distance(a, b)`: centre to centre.
    Distance,
    /// `height_above(a, b)`: the bottom of `a` above the top of `b`.
    HeightAbove,
}

impl Measure {
    pub const ALL: [Measure; 2] = [Measure::Distance, Measure::HeightAbove];

    pub fn by_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            Measure::Distance => "distance",
            Measure::HeightAbove => "height_above",
        }
    }
}

/// A condition over a state of a scene.
#[derive(Clone, Debug, PartialEq)]
pub enum GeoCond {
    True,
    False,
    /// A built-in predicate on entities; `hand` is the optional hand of `attached` and
    /// `hand_empty` (ignored by the others). Wrong argument counts evaluate to false.
    Pred {
        name: BuiltinPred,
        args: Vec<EntityRef>,
        hand: Option<HandId>,
    },
    /// `measure(a, b) op value`.
    Compare {
        measure: Measure,
        a: EntityRef,
        b: EntityRef,
        op: CmpOp,
        value: f64,
    },
    /// True when the fact string is in the state's facts.
    Fact(String),
    /// A predicate the embedding program implements; unknown names evaluate to false.
    Extern {
        name: String,
        args: Vec<EntityRef>,
    },
    Not(Box<GeoCond>),
    /// True when every part is (so the empty conjunction is true).
    And(Vec<GeoCond>),
    /// True when some part is (so the empty disjunction is false).
    Or(Vec<GeoCond>),
}

/// Predicates registered by the program that embeds ctask (`extern predicate` in `.ctask`).
pub trait ExternPredicates {
    /// Evaluates the predicate `name` on `args` in state `s`; `None` when no predicate of that
    /// name is registered.
    fn eval(&self, name: &str, scene: &Scene, s: &GeoState, args: &[EntityRef]) -> Option<bool>;
}

/// No extern predicates: every extern predicate is unknown, so it evaluates to false.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoExterns;

impl ExternPredicates for NoExterns {
    fn eval(&self, _: &str, _: &Scene, _: &GeoState, _: &[EntityRef]) -> Option<bool> {
        None
    }
}

/// The snapshot of the state, made on first use.
fn snapshot<'s, 'a>(
    snap: &'s mut Option<Snapshot<'a>>,
    scene: &'a Scene,
    s: &'a GeoState,
) -> &'s Snapshot<'a> {
    snap.get_or_insert_with(|| Snapshot::new(scene, s))
}

impl GeoCond {
    /// Whether the condition holds in `s`. Parts are evaluated left to right and stop as
    /// soon as the result is known.
    pub fn eval(&self, scene: &Scene, s: &GeoState, ext: &dyn ExternPredicates) -> bool {
        // Forward kinematics for the held objects runs once, and only when a geometric part
        // needs it.
        let mut snap = None;
        self.eval_in(scene, s, ext, &mut snap)
    }

    fn eval_in<'a>(
        &self,
        scene: &'a Scene,
        s: &'a GeoState,
        ext: &dyn ExternPredicates,
        snap: &mut Option<Snapshot<'a>>,
    ) -> bool {
        match self {
            GeoCond::True => true,
            GeoCond::False => false,
            GeoCond::Pred { name, args, hand } => {
                if args.len() != name.arity() {
                    return false;
                }
                let (x, y) = (args.first().copied(), args.get(1).copied());
                match (name, x, y) {
                    (BuiltinPred::Attached, Some(x), _) => attached(scene, s, x, *hand),
                    (BuiltinPred::HandEmpty, ..) => hand_empty(scene, s, *hand),
                    (BuiltinPred::ClearAbove, Some(x), _) => {
                        snapshot(snap, scene, s).clear_above(x)
                    }
                    (BuiltinPred::RestingOn, Some(x), Some(y)) => {
                        snapshot(snap, scene, s).resting_on(x, y)
                    }
                    (BuiltinPred::Inside, Some(x), Some(y)) => {
                        snapshot(snap, scene, s).inside(x, y)
                    }
                    (BuiltinPred::AtEdge, Some(x), Some(y)) => {
                        snapshot(snap, scene, s).at_edge(x, y)
                    }
                    (BuiltinPred::Touching, Some(x), Some(y)) => {
                        snapshot(snap, scene, s).touching(x, y)
                    }
                    _ => false,
                }
            }
            GeoCond::Compare {
                measure,
                a,
                b,
                op,
                value,
            } => {
                let snap = snapshot(snap, scene, s);
                let m = match measure {
                    Measure::Distance => snap.distance(*a, *b),
                    Measure::HeightAbove => snap.height_above(*a, *b),
                };
                op.holds(m, *value)
            }
            GeoCond::Fact(f) => s.facts.contains(f),
            GeoCond::Extern { name, args } => ext.eval(name, scene, s, args).unwrap_or(false),
            GeoCond::Not(c) => !c.eval_in(scene, s, ext, snap),
            GeoCond::And(cs) => cs.iter().all(|c| c.eval_in(scene, s, ext, snap)),
            GeoCond::Or(cs) => cs.iter().any(|c| c.eval_in(scene, s, ext, snap)),
        }
    }

    /// The condition in `.ctask` syntax with entity and hand names, for reports:
    /// `resting_on(glass, table_b) and distance(a, b) < 0.08`. Parentheses appear where the
    /// precedence (`not`, then `and`, then `or`) needs them.
    pub fn describe(&self, scene: &Scene) -> String {
        let mut out = String::new();
        self.write(scene, &mut out);
        out
    }

    /// Binding strength of the printed form: 1 for `or`, 2 for `and`, 3 for everything that
    /// needs no parentheses (a one-part `and` or `or` prints as its part).
    fn level(&self) -> u8 {
        match self {
            GeoCond::And(cs) | GeoCond::Or(cs) if cs.len() == 1 => cs[0].level(),
            GeoCond::Or(cs) if cs.len() > 1 => 1,
            GeoCond::And(cs) if cs.len() > 1 => 2,
            _ => 3,
        }
    }

    fn write_part(&self, scene: &Scene, min_level: u8, out: &mut String) {
        if self.level() < min_level {
            out.push('(');
            self.write(scene, out);
            out.push(')');
        } else {
            self.write(scene, out);
        }
    }

    fn write(&self, scene: &Scene, out: &mut String) {
        let names = |args: &[EntityRef]| {
            args.iter()
                .map(|a| scene.entity_name(*a))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self {
            GeoCond::True => out.push_str("true"),
            GeoCond::False => out.push_str("false"),
            GeoCond::Pred { name, args, hand } => {
                let mut list = names(args);
                let hand = match name {
                    BuiltinPred::Attached | BuiltinPred::HandEmpty => *hand,
                    _ => None,
                };
                if let Some(h) = hand {
                    if !list.is_empty() {
                        list.push_str(", ");
                    }
                    list.push_str(
                        scene
                            .robot
                            .hands()
                            .get(h.idx())
                            .map_or("?", |h| h.name.as_str()),
                    );
                }
                let _ = write!(out, "{}({list})", name.name());
            }
            GeoCond::Compare {
                measure,
                a,
                b,
                op,
                value,
            } => {
                let _ = write!(
                    out,
                    "{}({}, {}) {} {value}",
                    measure.name(),
                    scene.entity_name(*a),
                    scene.entity_name(*b),
                    op.symbol()
                );
            }
            GeoCond::Fact(f) => out.push_str(f),
            GeoCond::Extern { name, args } => {
                let _ = write!(out, "{name}({})", names(args));
            }
            GeoCond::Not(c) => {
                out.push_str("not ");
                c.write_part(scene, 3, out);
            }
            GeoCond::And(cs) | GeoCond::Or(cs) => {
                let (word, empty, level) = match self {
                    GeoCond::And(_) => (" and ", "true", 2),
                    _ => (" or ", "false", 1),
                };
                if cs.is_empty() {
                    out.push_str(empty);
                }
                for (i, c) in cs.iter().enumerate() {
                    if i > 0 {
                        out.push_str(word);
                    }
                    // A lone part prints bare: its own level stands for the whole.
                    let min = if cs.len() == 1 { 0 } else { level };
                    c.write_part(scene, min, out);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::tests::{e, entities, table_scene};
    use crate::scene::Held;
    use ctask_geom::Pose;

    /// Extern predicates of a test program: `is_cube(x)` by name.
    #[derive(Debug)]
    struct Cubes;

    impl ExternPredicates for Cubes {
        fn eval(
            &self,
            name: &str,
            scene: &Scene,
            _: &GeoState,
            args: &[EntityRef],
        ) -> Option<bool> {
            (name == "is_cube")
                .then(|| args.len() == 1 && scene.entity_name(args[0]).starts_with("cube"))
        }
    }

    #[test]
    fn names_round_trip() {
        for p in BuiltinPred::ALL {
            assert_eq!(BuiltinPred::by_name(p.name()), Some(p));
        }
        for m in Measure::ALL {
            assert_eq!(Measure::by_name(m.name()), Some(m));
        }
        assert_eq!(BuiltinPred::by_name("distance"), None);
        assert_eq!(Measure::by_name("resting_on"), None);
    }

    #[test]
    fn evaluates_predicates_measures_facts_and_externs() {
        let (scene, mut s) = table_scene();
        let [cube, cube2, can, table] = entities(&scene, ["cube", "cube2", "can", "table"]);
        let on = |x, y| GeoCond::Pred {
            name: BuiltinPred::RestingOn,
            args: vec![x, y],
            hand: None,
        };
        let near = GeoCond::Compare {
            measure: Measure::Distance,
            a: cube,
            b: cube2,
            op: CmpOp::Lt,
            value: 0.05,
        };
        let ev = |c: &GeoCond, s: &GeoState| c.eval(&scene, s, &NoExterns);
        assert!(ev(&on(cube, table), &s));
        assert!(!ev(&on(cube2, table), &s));
        assert!(ev(&near, &s));
        assert!(ev(&GeoCond::And(vec![on(cube, table), near.clone()]), &s));
        assert!(ev(&GeoCond::Or(vec![on(cube2, table), on(can, table)]), &s));
        assert!(ev(&GeoCond::Not(Box::new(on(cube2, table))), &s));
        assert!(ev(&GeoCond::And(vec![]), &s) && !ev(&GeoCond::Or(vec![]), &s));
        assert!(ev(&GeoCond::True, &s) && !ev(&GeoCond::False, &s));
        let wrong_arity = GeoCond::Pred {
            name: BuiltinPred::RestingOn,
            args: vec![cube],
            hand: None,
        };
        assert!(!ev(&wrong_arity, &s));
        let high = GeoCond::Compare {
            measure: Measure::HeightAbove,
            a: cube2,
            b: table,
            op: CmpOp::Ge,
            value: 0.04,
        };
        assert!(ev(&high, &s));
        // Facts.
        let door = GeoCond::Fact("door_open(cube)".into());
        assert!(!ev(&door, &s));
        s.facts.insert("door_open(cube)".into());
        assert!(ev(&door, &s));
        // Hands.
        let empty = GeoCond::Pred {
            name: BuiltinPred::HandEmpty,
            args: vec![],
            hand: Some(HandId(0)),
        };
        let holding = GeoCond::Pred {
            name: BuiltinPred::Attached,
            args: vec![can],
            hand: Some(HandId(0)),
        };
        assert!(ev(&empty, &s) && !ev(&holding, &s));
        s.held[2] = Some(Held {
            link: scene.robot.tool(scene.robot.hands()[0].tool).link,
            rel: Pose::identity(),
        });
        assert!(!ev(&empty, &s) && ev(&holding, &s));
        // Externs: unknown names are false; registered ones answer.
        let ext = GeoCond::Extern {
            name: "is_cube".into(),
            args: vec![cube2],
        };
        assert!(!ev(&ext, &s));
        assert!(ext.eval(&scene, &s, &Cubes));
        let other = GeoCond::Extern {
            name: "upright".into(),
            args: vec![cube2],
        };
        assert!(!other.eval(&scene, &s, &Cubes));
    }

    #[test]
    fn describes_in_source_syntax() {
        let (scene, _) = table_scene();
        let (cube, cube2, table) = (e(&scene, "cube"), e(&scene, "cube2"), e(&scene, "table"));
        let on = GeoCond::Pred {
            name: BuiltinPred::RestingOn,
            args: vec![cube, table],
            hand: None,
        };
        let near = GeoCond::Compare {
            measure: Measure::Distance,
            a: cube,
            b: cube2,
            op: CmpOp::Lt,
            value: 0.08,
        };
        let held = GeoCond::Pred {
            name: BuiltinPred::Attached,
            args: vec![cube],
            hand: Some(HandId(0)),
        };
        let empty = GeoCond::Pred {
            name: BuiltinPred::HandEmpty,
            args: vec![],
            hand: None,
        };
        let c = GeoCond::And(vec![on.clone(), near.clone()]);
        assert_eq!(
            c.describe(&scene),
            "resting_on(cube, table) and distance(cube, cube2) < 0.08"
        );
        let c = GeoCond::And(vec![
            GeoCond::Or(vec![held.clone(), empty.clone()]),
            GeoCond::Not(Box::new(GeoCond::And(vec![
                on.clone(),
                GeoCond::Fact("door_open(cube)".into()),
            ]))),
            GeoCond::Extern {
                name: "upright".into(),
                args: vec![cube2],
            },
        ]);
        assert_eq!(
            c.describe(&scene),
            "(attached(cube, hand) or hand_empty()) and not (resting_on(cube, table) and \
             door_open(cube)) and upright(cube2)"
        );
        let c = GeoCond::Or(vec![
            GeoCond::And(vec![on, near]),
            GeoCond::Not(Box::new(GeoCond::True)),
        ]);
        assert_eq!(
            c.describe(&scene),
            "resting_on(cube, table) and distance(cube, cube2) < 0.08 or not true"
        );
        // A one-part conjunction prints as its part and keeps the part's parentheses.
        let c = GeoCond::Not(Box::new(GeoCond::And(vec![GeoCond::Or(vec![
            GeoCond::True,
            GeoCond::False,
        ])])));
        assert_eq!(c.describe(&scene), "not (true or false)");
        assert_eq!(GeoCond::And(vec![]).describe(&scene), "true");
        assert_eq!(GeoCond::Or(vec![]).describe(&scene), "false");
    }
}
