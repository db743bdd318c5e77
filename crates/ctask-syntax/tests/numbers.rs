//! Numbers are one token: digits, an optional fraction and exponent, and an optional unit.

use ctask_syntax::FileId;
use ctask_syntax::ctask::ast::{ExprKind, ItemKind, Unit, Value};
use ctask_syntax::ctask::parse;

/// The values and units of the arguments of the one call in `action a() = f(ARGS)`.
fn args(list: &str) -> (Vec<(f64, Option<Unit>)>, usize) {
    let text = format!("action a() = f({list})");
    let (m, diags) = parse(FileId(0), &text);
    let Some(ItemKind::Action(a)) = m.items.first().map(|i| &i.kind) else {
        return (Vec::new(), diags.len());
    };
    let ExprKind::Call(c) = &a.body.kind else {
        panic!("not a call: {:?}", a.body.kind);
    };
    let values = c
        .args
        .iter()
        .map(|arg| match &arg.value {
            Value::Number(n) => {
                assert_eq!(&text[n.span.range()], text[n.span.range()].trim());
                (n.value, n.unit)
            }
            other => panic!("not a number: {other:?}"),
        })
        .collect();
    (values, diags.len())
}

#[test]
fn a_number_carries_its_value_and_unit() {
    let (v, errors) = args("1, -2.5, 3e2, 1.5E-1m, 90deg, 2mm, 3cm, 0.5s, 20ms, 1rad, 7e1s");
    assert_eq!(errors, 0);
    assert_eq!(
        v,
        vec![
            (1.0, None),
            (-2.5, None),
            (300.0, None),
            (0.15, Some(Unit::M)),
            (90.0, Some(Unit::Deg)),
            (2.0, Some(Unit::Mm)),
            (3.0, Some(Unit::Cm)),
            (0.5, Some(Unit::S)),
            (20.0, Some(Unit::Ms)),
            (1.0, Some(Unit::Rad)),
            (70.0, Some(Unit::S)),
        ]
    );
}

#[test]
fn a_unit_is_not_the_start_of_a_longer_word() {
    // `2mx` is not 2 m followed by `x`, nor is `3 m` a number with a unit.
    assert!(args("2mx").1 > 0);
    assert!(args("3 m").1 > 0);
    assert!(args("1e").1 > 0);
}

#[test]
fn a_number_too_large_for_a_float_is_reported() {
    let big = "9".repeat(400);
    assert_eq!(args(&big).1, 1);
}
