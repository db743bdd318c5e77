//! Numbers with units, ranges, shapes and poses: from syntax to metres and radians, with the
//! range, size and unit checks.

use ctask_syntax::Diagnostic;
use ctask_syntax::ctask::ast::{self, Unit};

use super::{Checker, codes};
use crate::model::{Interval, Pose, Shape};

/// The quantity a number stands for, which decides the units it may carry.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Quantity {
    Length,
    Angle,
    Duration,
    /// A plain number (counts, fractions): no unit allowed.
    Plain,
}

impl Quantity {
    fn describe(self) -> &'static str {
        match self {
            Quantity::Length => "a length (m, cm, mm)",
            Quantity::Angle => "an angle (rad, deg)",
            Quantity::Duration => "a duration (s, ms)",
            Quantity::Plain => "a plain number",
        }
    }
}

/// A number in base units (m, rad, s) whatever its unit, for values whose quantity is only
/// known later; the unit is checked where it is.
pub(crate) fn base_units(n: &ast::Number) -> f64 {
    let f = match n.unit {
        None | Some(Unit::M) | Some(Unit::Rad) | Some(Unit::S) => 1.0,
        Some(Unit::Cm) => 0.01,
        Some(Unit::Mm) | Some(Unit::Ms) => 0.001,
        Some(Unit::Deg) => std::f64::consts::PI / 180.0,
    };
    n.value * f
}

/// `n` and the word, in the plural unless `n` is 1 ("1 argument", "2 arguments").
pub(super) fn count(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

/// "is" for one, "are" for any other count.
pub(super) fn is_are(n: usize) -> &'static str {
    if n == 1 { "is" } else { "are" }
}

impl Checker<'_> {
    /// The value of a number in base units (m, rad, s), reporting a unit that does not fit.
    pub fn quantity(&mut self, n: &ast::Number, q: Quantity) -> f64 {
        let Some(u) = n.unit else {
            // A bare number is radians; beyond a full turn it was most likely meant as degrees.
            if q == Quantity::Angle && n.value.abs() > 2.0 * std::f64::consts::PI + 1e-9 {
                self.push(
                    Diagnostic::warning(
                        codes::WRONG_UNIT,
                        format!(
                            "{} rad is more than a full turn; angles without a unit are radians",
                            n.value
                        ),
                        n.span,
                    )
                    .with_hint(format!("for degrees write `{}deg`", n.value)),
                );
            }
            return n.value;
        };
        let factor = match (q, u) {
            (Quantity::Length, Unit::M) => Some(1.0),
            (Quantity::Length, Unit::Cm) => Some(0.01),
            (Quantity::Length, Unit::Mm) => Some(0.001),
            (Quantity::Angle, Unit::Rad) => Some(1.0),
            (Quantity::Angle, Unit::Deg) => Some(std::f64::consts::PI / 180.0),
            (Quantity::Duration, Unit::S) => Some(1.0),
            (Quantity::Duration, Unit::Ms) => Some(0.001),
            _ => None,
        };
        match factor {
            Some(f) => n.value * f,
            None => {
                self.push(Diagnostic::error(
                    codes::WRONG_UNIT,
                    format!(
                        "`{}` does not fit here: expected {}",
                        u.as_str(),
                        q.describe()
                    ),
                    n.span,
                ));
                n.value
            }
        }
    }

    pub fn length(&mut self, n: &ast::Number) -> f64 {
        self.quantity(n, Quantity::Length)
    }

    pub fn angle(&mut self, n: &ast::Number) -> f64 {
        self.quantity(n, Quantity::Angle)
    }

    /// A size that must be positive.
    pub fn size(&mut self, n: &ast::Number, what: &str) -> f64 {
        let v = self.length(n);
        if v <= 0.0 {
            self.push(
                Diagnostic::error(
                    codes::BAD_SIZE,
                    format!("{what} must be positive, found {}", n.value),
                    n.span,
                )
                .with_hint("sizes are full lengths in metres"),
            );
            return 1e-3;
        }
        v
    }

    /// A range with `lo <= hi` (and `lo < hi` unless `point_ok`).
    pub fn interval(&mut self, r: &ast::Range, q: Quantity, point_ok: bool) -> Interval {
        let lo = self.quantity(&r.lo, q);
        let hi = self.quantity(&r.hi, q);
        if lo > hi || (!point_ok && lo == hi) {
            let what = if lo > hi { "inverted" } else { "empty" };
            self.push(
                Diagnostic::error(
                    codes::BAD_RANGE,
                    format!("this range is {what}: {}..{}", r.lo.value, r.hi.value),
                    r.span,
                )
                .with_hint("write the lower bound first: `lo..hi` with lo < hi"),
            );
            return Interval {
                lo: lo.min(hi),
                hi: lo.max(hi),
            };
        }
        Interval { lo, hi }
    }

    /// `box(x, y, z)`, `cylinder(r, h)`, `sphere(r)`, `capsule(r, len)`, positional or named.
    pub fn shape(&mut self, s: &ast::Shape) -> Shape {
        let names: &[&str] = match s.kind {
            ast::ShapeKind::Box => &["x", "y", "z"],
            ast::ShapeKind::Cylinder => &["r", "h"],
            ast::ShapeKind::Sphere => &["r"],
            ast::ShapeKind::Capsule => &["r", "len"],
        };
        let mut vals: Vec<Option<f64>> = vec![None; names.len()];
        let mut positional = 0usize;
        for a in &s.args {
            let slot = match &a.name {
                Some(n) => match names.iter().position(|x| *x == n.text) {
                    Some(i) => i,
                    None => {
                        self.unknown(
                            codes::UNKNOWN_FIELD,
                            &format!("argument of `{}`", s.kind.as_str()),
                            n,
                            names.iter().copied(),
                        );
                        continue;
                    }
                },
                None => {
                    positional += 1;
                    positional - 1
                }
            };
            let ast::Value::Number(n) = &a.value else {
                self.push(Diagnostic::error(
                    codes::WRONG_VALUE,
                    format!("expected a number, found {}", a.value.describe()),
                    a.value.span(),
                ));
                continue;
            };
            if slot >= names.len() {
                self.push(Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "`{}` takes {} sizes ({})",
                        s.kind.as_str(),
                        names.len(),
                        names.join(", ")
                    ),
                    a.span(),
                ));
                continue;
            }
            let what = format!("the size `{}` of a {}", names[slot], s.kind.as_str());
            vals[slot] = Some(self.size(n, &what));
        }
        let missing: Vec<&str> = names
            .iter()
            .zip(&vals)
            .filter(|(_, v)| v.is_none())
            .map(|(n, _)| *n)
            .collect();
        if !missing.is_empty() {
            self.push(Diagnostic::error(
                codes::WRONG_ARITY,
                format!(
                    "`{}` needs {}: missing {}",
                    s.kind.as_str(),
                    names.join(", "),
                    missing.join(", ")
                ),
                s.span,
            ));
        }
        let v = |i: usize| vals[i].unwrap_or(1e-3);
        match s.kind {
            ast::ShapeKind::Box => Shape::Box {
                size: [v(0), v(1), v(2)],
            },
            ast::ShapeKind::Cylinder => Shape::Cylinder {
                radius: v(0),
                height: v(1),
            },
            ast::ShapeKind::Sphere => Shape::Sphere { radius: v(0) },
            ast::ShapeKind::Capsule => Shape::Capsule {
                radius: v(0),
                length: v(1),
            },
        }
    }

    /// A position of exactly `dims` numbers (2 or 3) in metres.
    pub fn position(&mut self, p: &ast::Numbers, dims: &[usize]) -> [f64; 3] {
        if !dims.contains(&p.items.len()) {
            let want = match dims {
                [2] => "(x, y)",
                [3] => "(x, y, z)",
                _ => "(x, y) or (x, y, z)",
            };
            self.push(Diagnostic::error(
                codes::WRONG_ARITY,
                format!(
                    "expected a position {want}, found {} numbers",
                    p.items.len()
                ),
                p.span,
            ));
        }
        let mut out = [0.0; 3];
        for (i, n) in p.items.iter().take(3).enumerate() {
            out[i] = self.length(n);
        }
        out
    }

    /// The rotation of an `at`: yaw, roll-pitch-yaw, or a quaternion (normalised).
    pub fn rotation(&mut self, r: &ast::Rotation, t: [f64; 3], yaw_only: bool) -> Pose {
        match r {
            ast::Rotation::Yaw(n) => {
                let y = self.angle(n);
                Pose::from_rpy(t, 0.0, 0.0, y)
            }
            ast::Rotation::Rpy(v) | ast::Rotation::Quat(v) if yaw_only => {
                self.push(
                    Diagnostic::error(
                        codes::WRONG_VALUE,
                        "only a `yaw` rotation fits here",
                        v.span,
                    )
                    .with_hint("bases and objects on surfaces turn about the vertical only"),
                );
                Pose::from_translation(t)
            }
            ast::Rotation::Rpy(v) => {
                if v.items.len() != 3 {
                    self.push(Diagnostic::error(
                        codes::WRONG_ARITY,
                        format!("`rpy` takes 3 angles, found {}", v.items.len()),
                        v.span,
                    ));
                }
                let mut a = [0.0; 3];
                for (i, n) in v.items.iter().take(3).enumerate() {
                    a[i] = self.angle(n);
                }
                Pose::from_rpy(t, a[0], a[1], a[2])
            }
            ast::Rotation::Quat(v) => {
                if v.items.len() != 4 {
                    self.push(Diagnostic::error(
                        codes::WRONG_ARITY,
                        format!(
                            "`quat` takes 4 numbers (w, x, y, z), found {}",
                            v.items.len()
                        ),
                        v.span,
                    ));
                    return Pose::from_translation(t);
                }
                let q: Vec<f64> = v.items.iter().map(|n| n.value).collect();
                let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm < 1e-9 {
                    self.push(Diagnostic::error(
                        codes::OUT_OF_RANGE,
                        "a quaternion cannot be zero",
                        v.span,
                    ));
                    return Pose::from_translation(t);
                }
                Pose {
                    translation: t,
                    rotation: [q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm],
                }
            }
        }
    }

    /// A full `at (x, y, z) [rotation]`.
    pub fn pose(&mut self, at: &ast::At, dims: &[usize]) -> Pose {
        let t = self.position(&at.position, dims);
        match &at.rotation {
            Some((r, _)) => self.rotation(r, t, false),
            None => Pose::from_translation(t),
        }
    }
}
