//! The goal check: a formula over the final state that the validator can evaluate on its
//! own, written as an externally tagged tree (`{"and": [...]}`, `{"pred": {...}}`, ...).
//!
//! Predicate and measure names are strings rather than closed enums, so that a document
//! naming a predicate this version does not know still parses; the validator then reports
//! the name instead of the reader refusing the whole document.

use serde::{Deserialize, Serialize};

/// A goal formula. `True` and `False` carry `()` so that they serialize as
/// `{"true": null}` and `{"false": null}` like every other node, instead of a bare string.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GoalCheck {
    And(Vec<GoalCheck>),
    Or(Vec<GoalCheck>),
    Not(Box<GoalCheck>),
    True(()),
    False(()),
    /// A geometric or bookkeeping predicate: `resting_on`, `clear_above`, `attached`,
    /// `inside`, `at_edge`, `touching`.
    Pred(GoalCall),
    /// A measure between objects compared with a number.
    Compare(Comparison),
    /// A discrete fact that must be set in the final state.
    Fact(String),
    /// A condition only the runtime can decide (a user-supplied test); the validator says
    /// that it could not check it.
    Extern(GoalCall),
}

/// A named predicate applied to object names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoalCall {
    pub name: String,
    #[serde(default)]
    pub args: Vec<String>,
}

/// `measure(args) op value`, e.g. `distance(a, b) < 0.08`. Measures: `distance`
/// (centre to centre) and `height_above` (bottom of the first minus top of the second).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    pub measure: String,
    #[serde(default)]
    pub args: Vec<String>,
    pub op: CompareOp,
    pub value: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CompareOp {
    #[serde(rename = "<")]
    Lt,
    #[serde(rename = "<=")]
    Le,
    #[serde(rename = ">")]
    Gt,
    #[serde(rename = ">=")]
    Ge,
    /// Equal within [`CompareOp::EQ_TOLERANCE`].
    #[serde(rename = "==")]
    Eq,
    #[serde(rename = "!=")]
    Ne,
}

impl CompareOp {
    /// Measures are computed from floating-point poses, so equality is approximate.
    pub const EQ_TOLERANCE: f64 = 1e-6;

    pub fn holds(self, lhs: f64, rhs: f64) -> bool {
        match self {
            CompareOp::Lt => lhs < rhs,
            CompareOp::Le => lhs <= rhs,
            CompareOp::Gt => lhs > rhs,
            CompareOp::Ge => lhs >= rhs,
            CompareOp::Eq => (lhs - rhs).abs() <= Self::EQ_TOLERANCE,
            CompareOp::Ne => (lhs - rhs).abs() > Self::EQ_TOLERANCE,
        }
    }

    pub fn symbol(self) -> &'static str {
        match self {
            CompareOp::Lt => "<",
            CompareOp::Le => "<=",
            CompareOp::Gt => ">",
            CompareOp::Ge => ">=",
            CompareOp::Eq => "==",
            CompareOp::Ne => "!=",
        }
    }
}

/// The value of a goal formula under three-valued (Kleene) logic: an `extern` node is
/// unknown, and stays unknown unless the rest of the formula decides the result anyway.
#[derive(Clone, Debug, PartialEq)]
pub enum Truth {
    True,
    False,
    /// Not decidable here; the text says which node and why.
    Unknown(String),
}

impl Truth {
    pub fn from_bool(b: bool) -> Self {
        if b { Truth::True } else { Truth::False }
    }
}

impl std::ops::Not for Truth {
    type Output = Truth;

    fn not(self) -> Truth {
        match self {
            Truth::True => Truth::False,
            Truth::False => Truth::True,
            u @ Truth::Unknown(_) => u,
        }
    }
}

/// What a goal formula's leaves are evaluated against. The validator implements it over
/// the replayed final state; `Err` means the leaf itself is malformed (an unknown object,
/// a wrong number of arguments), which is a finding rather than an unknown value.
pub trait GoalWorld {
    fn predicate(&self, call: &GoalCall) -> Result<bool, String>;
    fn measure(&self, name: &str, args: &[String]) -> Result<f64, String>;
    fn fact(&self, fact: &str) -> bool;
}

impl GoalCheck {
    /// Evaluates the formula. `and` is false as soon as one part is false, `or` true as soon
    /// as one part is true; otherwise an unknown part makes the whole unknown.
    pub fn evaluate(&self, w: &dyn GoalWorld) -> Result<Truth, String> {
        Ok(match self {
            GoalCheck::True(()) => Truth::True,
            GoalCheck::False(()) => Truth::False,
            GoalCheck::Not(inner) => !inner.evaluate(w)?,
            GoalCheck::And(parts) => combine(parts, w, Truth::False)?,
            GoalCheck::Or(parts) => combine(parts, w, Truth::True)?,
            GoalCheck::Pred(call) => Truth::from_bool(w.predicate(call)?),
            GoalCheck::Compare(c) => {
                if !c.value.is_finite() {
                    return Err(format!(
                        "the comparison `{}` has a non-finite value",
                        c.measure
                    ));
                }
                let lhs = w.measure(&c.measure, &c.args)?;
                Truth::from_bool(c.op.holds(lhs, c.value))
            }
            GoalCheck::Fact(f) => Truth::from_bool(w.fact(f)),
            GoalCheck::Extern(call) => Truth::Unknown(format!(
                "extern `{}({})` can only be decided by the runtime",
                call.name,
                call.args.join(", ")
            )),
        })
    }
}

/// `and` (decisive = False) or `or` (decisive = True) over the parts.
fn combine(parts: &[GoalCheck], w: &dyn GoalWorld, decisive: Truth) -> Result<Truth, String> {
    let mut unknown = None;
    for p in parts {
        match p.evaluate(w)? {
            t if t == decisive => return Ok(decisive),
            Truth::Unknown(why) => {
                unknown.get_or_insert(why);
            }
            _ => {}
        }
    }
    Ok(match unknown {
        Some(why) => Truth::Unknown(why),
        None => !decisive,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Facts(Vec<&'static str>);

    impl GoalWorld for Facts {
        fn predicate(&self, call: &GoalCall) -> Result<bool, String> {
            Err(format!("no predicate `{}` here", call.name))
        }
        fn measure(&self, name: &str, _args: &[String]) -> Result<f64, String> {
            match name {
                "one" => Ok(1.0),
                _ => Err(format!("unknown measure `{name}`")),
            }
        }
        fn fact(&self, fact: &str) -> bool {
            self.0.contains(&fact)
        }
    }

    #[test]
    fn the_tree_has_the_documented_json_shape() {
        let g = GoalCheck::And(vec![
            GoalCheck::True(()),
            GoalCheck::Not(Box::new(GoalCheck::Fact("(door-open)".into()))),
            GoalCheck::Compare(Comparison {
                measure: "distance".into(),
                args: vec!["a".into(), "b".into()],
                op: CompareOp::Lt,
                value: 0.08,
            }),
            GoalCheck::Pred(GoalCall {
                name: "resting_on".into(),
                args: vec!["glass".into(), "table_b".into()],
            }),
        ]);
        let json = serde_json::to_string(&g).expect("a goal tree always serializes");
        assert_eq!(
            json,
            r#"{"and":[{"true":null},{"not":{"fact":"(door-open)"}},{"compare":{"measure":"distance","args":["a","b"],"op":"<","value":0.08}},{"pred":{"name":"resting_on","args":["glass","table_b"]}}]}"#
        );
        let back: GoalCheck = serde_json::from_str(&json).expect("round trip");
        assert_eq!(back, g);
    }

    #[test]
    fn extern_is_unknown_unless_decided_by_the_rest() {
        let w = Facts(vec!["f"]);
        let ext = GoalCheck::Extern(GoalCall {
            name: "poured".into(),
            args: vec!["cup".into()],
        });
        let unknown = GoalCheck::And(vec![GoalCheck::Fact("f".into()), ext.clone()]);
        assert!(matches!(unknown.evaluate(&w), Ok(Truth::Unknown(_))));
        let decided = GoalCheck::And(vec![GoalCheck::Fact("g".into()), ext.clone()]);
        assert_eq!(decided.evaluate(&w), Ok(Truth::False));
        let either = GoalCheck::Or(vec![ext, GoalCheck::Fact("f".into())]);
        assert_eq!(either.evaluate(&w), Ok(Truth::True));
        assert_eq!(GoalCheck::And(vec![]).evaluate(&w), Ok(Truth::True));
        assert_eq!(GoalCheck::Or(vec![]).evaluate(&w), Ok(Truth::False));
    }

    #[test]
    fn comparisons_and_malformed_leaves() {
        let w = Facts(vec![]);
        let cmp = |op, value| {
            GoalCheck::Compare(Comparison {
                measure: "one".into(),
                args: vec![],
                op,
                value,
            })
        };
        assert_eq!(cmp(CompareOp::Le, 1.0).evaluate(&w), Ok(Truth::True));
        assert_eq!(cmp(CompareOp::Lt, 1.0).evaluate(&w), Ok(Truth::False));
        assert_eq!(cmp(CompareOp::Eq, 1.0 + 1e-9).evaluate(&w), Ok(Truth::True));
        assert!(cmp(CompareOp::Gt, f64::NAN).evaluate(&w).is_err());
        let bad = GoalCheck::Compare(Comparison {
            measure: "volume".into(),
            args: vec![],
            op: CompareOp::Gt,
            value: 0.0,
        });
        assert_eq!(
            bad.evaluate(&w),
            Err("unknown measure `volume`".to_string())
        );
    }
}
