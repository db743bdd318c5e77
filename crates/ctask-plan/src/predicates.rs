//! The validator's own geometric predicates and measures, evaluated on the replayed final
//! state. They mirror the definitions of the `.ctask` built-ins (ctask-core's
//! `geo::predicates`) on a separate code path. Surfaces are assumed upright (turned about z
//! only): a footprint is the shape's outline seen from above in its own frame, and "bottom"
//! and "top" are the lowest and highest z of the shape's local bounding box placed in the
//! world, which is exact for boxes and upright cylinders.
//!
//! Definitions (the constants are public so that documentation and tests quote them):
//! - `resting_on(x, y)`: x is not held, x's bottom is within [`RESTING_GAP`] of y's top, and
//!   x's centre lies within y's top footprint (boundary included).
//! - `clear_above(x)`: no movable object rests on x.
//! - `attached(x)`, `attached(x, hand)`: x is held (by the link of the hand's tool).
//! - `hand_empty()`, `hand_empty(hand)`: nothing is held (by that hand).
//! - `inside(x, c)`: x's centre is inside c's volume when c is a region or a movable object;
//!   when c is a fixed object (a surface), x's centre is over c's top footprint and from 0
//!   to [`INSIDE_HEIGHT`] above its top.
//! - `at_edge(x, s)`: `resting_on(x, s)` and x overhangs the edge of s's top face nearest
//!   the robot's base by at least [`AT_EDGE_FRACTION`] of x's half extent across that edge.
//!   The base is the link the first planar joint moves, or the root link without one; for a
//!   rectangular top the edge is the side whose line the base lies farthest beyond, for a
//!   round top the rim towards the base.
//! - `touching(a, b)`: the narrow-phase distance between the two shapes is at most
//!   [`TOUCHING_GAP`] (an exact distance, not centre distance minus radii).
//! - measures `distance(a, b)` (centre to centre) and `height_above(a, b)` (bottom of a
//!   minus top of b).
//!
//! Nothing rests on, is inside, or touches itself.

use crate::document::ObjectKind;
use crate::goal::{GoalCall, GoalWorld};
use crate::rebuild::Body;
use ctask_geom::shapes::Solid;
use ctask_geom::{Point3, Pose, Shape, Vector3};
use std::collections::{BTreeMap, BTreeSet};

/// How far x's bottom may be from y's top for `resting_on`, in metres.
pub const RESTING_GAP: f64 = 0.01;
/// How far above a surface's top `inside` reaches, in metres.
pub const INSIDE_HEIGHT: f64 = 0.5;
/// The overhang `at_edge` needs, as a fraction of the object's half extent.
pub const AT_EDGE_FRACTION: f64 = 0.25;
/// The largest gap that still counts as `touching`, in metres.
pub const TOUCHING_GAP: f64 = 1e-3;

/// A body of the final state: its shape and where it is.
#[derive(Clone, Debug)]
pub(crate) struct Placed<'a> {
    pub body: &'a Body,
    pub pose: Pose,
}

/// The final state as the goal sees it.
#[derive(Debug)]
pub(crate) struct FinalWorld<'a> {
    pub bodies: Vec<Placed<'a>>,
    /// Held object → holding link.
    pub attached: BTreeMap<String, String>,
    /// Hand → the link its tool frame is on.
    pub hands: BTreeMap<String, String>,
    pub facts: &'a BTreeSet<String>,
    /// World position of the robot's base (see the module documentation).
    pub base: Vector3,
}

/// The shape's bounding box in its own frame, as (min, max).
fn local_box(shape: &Shape) -> (Vector3, Vector3) {
    match shape {
        Shape::Box { half_extents } => (-half_extents, *half_extents),
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            let h = Vector3::new(*radius, *radius, *half_height);
            (-h, h)
        }
        Shape::Sphere { radius } => (-Vector3::repeat(*radius), Vector3::repeat(*radius)),
        Shape::Capsule { a, b, radius } => {
            let r = Vector3::repeat(*radius);
            (a.coords.inf(&b.coords) - r, a.coords.sup(&b.coords) + r)
        }
        Shape::ConvexMesh { points } => {
            let mut lo = Vector3::repeat(f64::INFINITY);
            let mut hi = Vector3::repeat(f64::NEG_INFINITY);
            for p in points {
                lo = lo.inf(&p.coords);
                hi = hi.sup(&p.coords);
            }
            (lo, hi)
        }
    }
}

fn corners(lo: &Vector3, hi: &Vector3) -> [Vector3; 8] {
    let mut out = [Vector3::zeros(); 8];
    for (i, c) in out.iter_mut().enumerate() {
        *c = Vector3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
    }
    out
}

impl Placed<'_> {
    fn centre(&self) -> Vector3 {
        self.pose.translation.vector
    }

    /// The corners of the shape's local box, mapped by `to` (a pose from the shape's frame).
    fn box_corners_in(&self, to: &Pose) -> [Vector3; 8] {
        let (lo, hi) = local_box(&self.body.shape);
        corners(&lo, &hi).map(|c| (to * Point3::from(c)).coords)
    }

    /// The lowest and highest z of the shape in the world.
    fn z_range(&self) -> (f64, f64) {
        let cs = self.box_corners_in(&self.pose);
        let lo = cs.iter().map(|c| c.z).fold(f64::INFINITY, f64::min);
        let hi = cs.iter().map(|c| c.z).fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }

    fn bottom(&self) -> f64 {
        self.z_range().0
    }

    fn top(&self) -> f64 {
        self.z_range().1
    }

    fn local(&self, p: &Vector3) -> Vector3 {
        self.pose.inverse_transform_point(&Point3::from(*p)).coords
    }

    /// Whether the world point lies within the shape's outline seen from above, in the
    /// shape's own frame (round for spheres and cylinders).
    fn footprint_contains(&self, p: &Vector3) -> bool {
        let l = self.local(p);
        match &self.body.shape {
            Shape::Sphere { radius } | Shape::Cylinder { radius, .. } => {
                l.x * l.x + l.y * l.y <= radius * radius
            }
            s => {
                let (lo, hi) = local_box(s);
                (lo.x..=hi.x).contains(&l.x) && (lo.y..=hi.y).contains(&l.y)
            }
        }
    }

    /// Whether the world point lies inside the shape (a convex mesh by its bounding box).
    fn volume_contains(&self, p: &Vector3) -> bool {
        let l = self.local(p);
        match &self.body.shape {
            Shape::Box { half_extents: h } => {
                l.x.abs() <= h.x && l.y.abs() <= h.y && l.z.abs() <= h.z
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => l.x * l.x + l.y * l.y <= radius * radius && l.z.abs() <= *half_height,
            Shape::Sphere { radius } => l.norm() <= *radius,
            Shape::Capsule { a, b, radius } => {
                let ab = b - a;
                let len2 = ab.norm_squared();
                let t = if len2 > 0.0 {
                    ((l - a.coords).dot(&ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (a.coords + t * ab - l).norm() <= *radius
            }
            Shape::ConvexMesh { .. } => {
                // The hull's faces are not at hand here; the narrow phase's distance to a
                // tiny ball at the point decides.
                let Ok(dot) = Solid::new(&Shape::sphere(1e-9)) else {
                    return false;
                };
                ctask_geom::narrow::distance(
                    &self.body.solid,
                    &self.pose,
                    &dot,
                    &Pose::translation(p.x, p.y, p.z),
                ) <= 0.0
            }
        }
    }
}

impl<'a> FinalWorld<'a> {
    fn get(&self, name: &str) -> Result<&Placed<'a>, String> {
        self.bodies
            .iter()
            .find(|b| b.body.name == name)
            .ok_or_else(|| format!("the goal check names `{name}`, which is not in the world"))
    }

    fn held(&self, x: &Placed<'_>) -> bool {
        x.body.kind == ObjectKind::Object && self.attached.contains_key(&x.body.name)
    }

    fn resting_on(&self, x: &Placed<'_>, y: &Placed<'_>) -> bool {
        !std::ptr::eq(x.body, y.body)
            && !self.held(x)
            && (x.bottom() - y.top()).abs() <= RESTING_GAP
            && y.footprint_contains(&x.centre())
    }

    fn clear_above(&self, x: &Placed<'_>) -> bool {
        !self
            .bodies
            .iter()
            .filter(|b| b.body.kind == ObjectKind::Object)
            .any(|b| self.resting_on(b, x))
    }

    fn inside(&self, x: &Placed<'_>, c: &Placed<'_>) -> bool {
        if std::ptr::eq(x.body, c.body) {
            return false;
        }
        let p = x.centre();
        match c.body.kind {
            ObjectKind::Region | ObjectKind::Object => c.volume_contains(&p),
            ObjectKind::Fixed => {
                let top = c.top();
                p.z >= top && p.z <= top + INSIDE_HEIGHT && c.footprint_contains(&p)
            }
        }
    }

    fn at_edge(&self, x: &Placed<'_>, s: &Placed<'_>) -> bool {
        if !self.resting_on(x, s) {
            return false;
        }
        // In s's frame, seen from above: the outward direction of the edge facing the base
        // and that edge's offset from the origin along it.
        let (lo, hi) = local_box(&s.body.shape);
        let base = s.local(&self.base);
        let (dir, edge) = match &s.body.shape {
            Shape::Sphere { radius } | Shape::Cylinder { radius, .. } => {
                let r = base.x.hypot(base.y);
                if r <= 1e-9 {
                    // The base is straight above the centre: no rim faces it.
                    return false;
                }
                (Vector3::new(base.x / r, base.y / r, 0.0), *radius)
            }
            _ => {
                let sides = [
                    (Vector3::x(), hi.x),
                    (-Vector3::x(), -lo.x),
                    (Vector3::y(), hi.y),
                    (-Vector3::y(), -lo.y),
                ];
                let beyond = |(n, off): &(Vector3, f64)| n.dot(&base) - off;
                let mut best = sides[0];
                for side in &sides[1..] {
                    if beyond(side) > beyond(&best) {
                        best = *side;
                    }
                }
                best
            }
        };
        let in_s = s.pose.inverse() * x.pose;
        let along: Vec<f64> = x.box_corners_in(&in_s).iter().map(|c| dir.dot(c)).collect();
        let outer = along.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let inner = along.iter().copied().fold(f64::INFINITY, f64::min);
        outer - edge >= AT_EDGE_FRACTION * (outer - inner) / 2.0
    }

    fn touching(&self, a: &Placed<'_>, b: &Placed<'_>) -> bool {
        !std::ptr::eq(a.body, b.body)
            && ctask_geom::narrow::distance(&a.body.solid, &a.pose, &b.body.solid, &b.pose)
                <= TOUCHING_GAP
    }
}

fn arity(name: &str, args: &[String], n: usize) -> Result<(), String> {
    if args.len() == n {
        Ok(())
    } else {
        Err(format!(
            "`{name}` takes {n} argument{}, the goal check gives {}",
            if n == 1 { "" } else { "s" },
            args.len()
        ))
    }
}

impl GoalWorld for FinalWorld<'_> {
    fn predicate(&self, call: &GoalCall) -> Result<bool, String> {
        let name = call.name.as_str();
        let a = &call.args;
        match name {
            "attached" | "hand_empty" => {
                let objects = usize::from(name == "attached");
                if a.len() != objects && a.len() != objects + 1 {
                    return Err(format!(
                        "`{name}` takes {} argument{} and optionally a hand, the goal check gives {}",
                        objects,
                        if objects == 1 { "" } else { "s" },
                        a.len()
                    ));
                }
                let link = match a.get(objects) {
                    None => None,
                    Some(hand) => Some(self.hands.get(hand).ok_or_else(|| {
                        format!("the goal check names hand `{hand}`, which the robot does not have")
                    })?),
                };
                let held_by = |l: &String| link.is_none_or(|want| want == l);
                Ok(if objects == 1 {
                    let x = self.get(&a[0])?;
                    self.attached.get(&x.body.name).is_some_and(held_by)
                } else {
                    !self.attached.values().any(held_by)
                })
            }
            "clear_above" => {
                arity(name, a, 1)?;
                Ok(self.clear_above(self.get(&a[0])?))
            }
            "resting_on" | "inside" | "at_edge" | "touching" => {
                arity(name, a, 2)?;
                let (x, y) = (self.get(&a[0])?, self.get(&a[1])?);
                Ok(match name {
                    "resting_on" => self.resting_on(x, y),
                    "inside" => self.inside(x, y),
                    "at_edge" => self.at_edge(x, y),
                    _ => self.touching(x, y),
                })
            }
            _ => Err(format!(
                "unknown predicate `{name}` (the validator knows resting_on, clear_above, attached, hand_empty, inside, at_edge, touching)"
            )),
        }
    }

    fn measure(&self, name: &str, args: &[String]) -> Result<f64, String> {
        match name {
            "distance" | "height_above" => {
                arity(name, args, 2)?;
                let (a, b) = (self.get(&args[0])?, self.get(&args[1])?);
                Ok(if name == "distance" {
                    (a.centre() - b.centre()).norm()
                } else {
                    a.bottom() - b.top()
                })
            }
            _ => Err(format!(
                "unknown measure `{name}` (the validator knows distance, height_above)"
            )),
        }
    }

    fn fact(&self, fact: &str) -> bool {
        self.facts.contains(fact)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ctask_geom::shapes::Solid;

    fn body(name: &str, kind: ObjectKind, shape: Shape) -> Body {
        Body {
            name: name.into(),
            kind,
            solid: Solid::new(&shape).expect("valid test shape"),
            shape,
            pose: Pose::identity(),
        }
    }

    fn call(name: &str, args: &[&str]) -> GoalCall {
        GoalCall {
            name: name.into(),
            args: args.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// A table 1 m x 1 m with its top at z 0.5, centred at x 1; a 0.1 m cube; a region
    /// box above the table's far half; the robot's base at the origin.
    fn check(cube_at: Vector3, pred: &str, args: &[&str]) -> bool {
        let table = body("table", ObjectKind::Fixed, Shape::cuboid(0.5, 0.5, 0.25));
        let cube = body("cube", ObjectKind::Object, Shape::cuboid(0.05, 0.05, 0.05));
        let bin = body("bin", ObjectKind::Region, Shape::cuboid(0.25, 0.5, 0.2));
        let facts = BTreeSet::new();
        let w = FinalWorld {
            bodies: vec![
                Placed {
                    body: &table,
                    pose: Pose::translation(1.0, 0.0, 0.25),
                },
                Placed {
                    body: &cube,
                    pose: Pose::translation(cube_at.x, cube_at.y, cube_at.z),
                },
                Placed {
                    body: &bin,
                    pose: Pose::translation(1.25, 0.0, 0.7),
                },
            ],
            attached: BTreeMap::new(),
            hands: BTreeMap::new(),
            facts: &facts,
            base: Vector3::zeros(),
        };
        w.predicate(&call(pred, args)).expect("well-formed call")
    }

    #[test]
    fn resting_inside_and_clear() {
        // 5 mm above the table's top, outside the region.
        let on = Vector3::new(0.8, 0.0, 0.555);
        assert!(check(on, "resting_on", &["cube", "table"]));
        assert!(!check(on, "clear_above", &["table"]));
        assert!(check(on, "clear_above", &["cube"]));
        assert!(check(on, "inside", &["cube", "table"]));
        assert!(!check(on, "inside", &["cube", "bin"]));
        assert!(check(
            Vector3::new(1.3, 0.0, 0.555),
            "inside",
            &["cube", "bin"]
        ));
        // Floating 2 cm above: not resting, still above the surface.
        let high = Vector3::new(1.0, 0.0, 0.57);
        assert!(!check(high, "resting_on", &["cube", "table"]));
        assert!(check(high, "inside", &["cube", "table"]));
        // Beside the table at the right height: not on it.
        assert!(!check(
            Vector3::new(1.6, 0.0, 0.555),
            "resting_on",
            &["cube", "table"]
        ));
        assert!(!check(on, "touching", &["cube", "table"]));
        let close = Vector3::new(0.8, 0.0, 0.5505);
        assert!(check(close, "touching", &["cube", "table"]));
    }

    #[test]
    fn at_edge_is_the_side_facing_the_robot() {
        // The near edge is at x 0.5. Centre at 0.52: 0.03 of the cube's 0.05 half extent
        // hangs over, more than a quarter.
        assert!(check(
            Vector3::new(0.52, 0.0, 0.55),
            "at_edge",
            &["cube", "table"]
        ));
        // Centre at 0.54: only 0.01 over, less than a quarter of 0.05.
        assert!(!check(
            Vector3::new(0.54, 0.0, 0.55),
            "at_edge",
            &["cube", "table"]
        ));
        // Overhanging the far edge does not count.
        assert!(!check(
            Vector3::new(1.48, 0.0, 0.55),
            "at_edge",
            &["cube", "table"]
        ));
    }
}
