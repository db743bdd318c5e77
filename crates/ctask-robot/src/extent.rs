//! How far shapes reach along a direction, and the faces things rest on: the measurements
//! behind the geometric predicates and the placement sampler.
//!
//! Shapes follow `ctask_geom::Shape`: centred on their frame, cylinders along local z,
//! capsules around the segment `a`–`b`. A surface is assumed to stand upright (its pose
//! turns it about world z only); its faces are then horizontal and their footprint is the
//! shape's outline seen from above, turned with the pose's yaw. For a tilted support the
//! footprint is that of its yaw frame, an approximation.

use ctask_geom::{Point3, Pose, Shape, Vector3};
use nalgebra::{Translation3, UnitQuaternion};

/// The range `[lo, hi]` of `p · dir` over the points `p` of `shape` placed at `pose` (world
/// coordinates). Exact for every shape kind; with `dir` a unit vector it is the extent of
/// the shape along that direction (`Vector3::z()` gives the bottom and the top).
pub fn extent_along(shape: &Shape, pose: &Pose, dir: &Vector3) -> [f64; 2] {
    // Everything is measured in the shape's frame: the direction turned into it, the
    // centre's offset added back.
    let local = pose.rotation.inverse() * dir;
    let c = pose.translation.vector.dot(dir);
    let (lo, hi) = match shape {
        Shape::Box { half_extents } => {
            let r = half_extents.x * local.x.abs()
                + half_extents.y * local.y.abs()
                + half_extents.z * local.z.abs();
            (-r, r)
        }
        Shape::Sphere { radius } => (-radius * dir.norm(), radius * dir.norm()),
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            let r = half_height * local.z.abs() + radius * local.x.hypot(local.y);
            (-r, r)
        }
        Shape::Capsule { a, b, radius } => {
            let (da, db) = (a.coords.dot(&local), b.coords.dot(&local));
            let r = radius * dir.norm();
            (da.min(db) - r, da.max(db) + r)
        }
        Shape::ConvexMesh { points } => points
            .iter()
            .map(|p| p.coords.dot(&local))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            }),
    };
    [c + lo, c + hi]
}

/// The yaw of a rotation: the heading of its local x axis seen from above (of its local y
/// axis, turned back a quarter, when x points straight up or down).
pub fn yaw_of(rotation: &UnitQuaternion<f64>) -> f64 {
    let x = rotation * Vector3::x();
    if x.x.hypot(x.y) > 1e-9 {
        x.y.atan2(x.x)
    } else {
        let y = rotation * Vector3::y();
        y.y.atan2(y.x) - std::f64::consts::FRAC_PI_2
    }
}

/// The outline of a horizontal face seen from above, in the face's own frame (centred on
/// its origin, axes along the support's yawed x and y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Footprint {
    /// `|x| <= half[0]`, `|y| <= half[1]`.
    Rect { half: [f64; 2] },
    /// `x² + y² <= radius²` (cylinders and spheres, vertical capsules).
    Disc { radius: f64 },
}

/// Points on a footprint's boundary count as inside within this margin (rounding).
const FOOTPRINT_EPS: f64 = 1e-9;

impl Footprint {
    /// Whether the face-frame point `(x, y)` lies on the footprint (boundary included).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match *self {
            Footprint::Rect { half } => {
                x.abs() <= half[0] + FOOTPRINT_EPS && y.abs() <= half[1] + FOOTPRINT_EPS
            }
            Footprint::Disc { radius } => x.hypot(y) <= radius + FOOTPRINT_EPS,
        }
    }
}

/// A horizontal face of a placed shape: its frame (origin at the face's centre, turned by
/// the shape's yaw) and its footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    pub frame: Pose,
    pub footprint: Footprint,
}

/// Which horizontal face of a shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Top,
    Bottom,
}

/// The top or bottom face of `shape` placed at `pose`: at the shape's highest (lowest)
/// point, centred on the middle of the shape's outline in its own x and y, turned by the
/// pose's yaw. For an upright, centred shape the top frame is `pose * (0, 0, half height)`.
pub fn face(shape: &Shape, pose: &Pose, side: Side) -> Face {
    let id = Pose::identity();
    let ex = extent_along(shape, &id, &Vector3::x());
    let ey = extent_along(shape, &id, &Vector3::y());
    let [zlo, zhi] = extent_along(shape, pose, &Vector3::z());
    let centre = pose * Point3::new(0.5 * (ex[0] + ex[1]), 0.5 * (ey[0] + ey[1]), 0.0);
    let z = match side {
        Side::Top => zhi,
        Side::Bottom => zlo,
    };
    let vertical_capsule = matches!(shape, Shape::Capsule { a, b, .. } if a.x == b.x && a.y == b.y);
    let footprint = match shape {
        Shape::Cylinder { radius, .. } | Shape::Sphere { radius } => {
            Footprint::Disc { radius: *radius }
        }
        Shape::Capsule { radius, .. } if vertical_capsule => Footprint::Disc { radius: *radius },
        _ => Footprint::Rect {
            half: [0.5 * (ex[1] - ex[0]), 0.5 * (ey[1] - ey[0])],
        },
    };
    Face {
        frame: Pose::from_parts(
            Translation3::new(centre.x, centre.y, z),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_of(&pose.rotation)),
        ),
        footprint,
    }
}

/// The largest horizontal distance from the vertical line through the shape's centre to a
/// point of the shape turned by `rotation`: the radius of the disc that covers it from above.
pub fn horizontal_radius(shape: &Shape, rotation: &UnitQuaternion<f64>) -> f64 {
    let flat = |v: Vector3| v.x.hypot(v.y);
    match shape {
        Shape::Box { half_extents: h } => {
            let mut r: f64 = 0.0;
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        let corner = Vector3::new(sx * h.x, sy * h.y, sz * h.z);
                        r = r.max(flat(rotation * corner));
                    }
                }
            }
            r
        }
        Shape::Sphere { radius } => *radius,
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            // The axis tilts the end discs apart; each disc reaches its radius further out
            // in the horizontal plane at most.
            let axis = rotation * Vector3::z();
            half_height * flat(axis) + radius
        }
        Shape::Capsule { a, b, radius } => {
            flat(rotation * a.coords).max(flat(rotation * b.coords)) + radius
        }
        Shape::ConvexMesh { points } => points
            .iter()
            .map(|p| flat(rotation * p.coords))
            .fold(0.0, f64::max),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn extents_are_exact_for_each_shape_kind() {
        let z = Vector3::z();
        let up = Pose::translation(1.0, 2.0, 3.0);
        assert_eq!(
            extent_along(&Shape::cuboid(0.1, 0.2, 0.3), &up, &z),
            [2.7, 3.3]
        );
        assert_eq!(extent_along(&Shape::sphere(0.5), &up, &z), [2.5, 3.5]);
        assert_eq!(
            extent_along(&Shape::cylinder(0.1, 0.4), &up, &z),
            [2.6, 3.4]
        );
        // A cylinder lying along x: its radius is its half height now.
        let lying = Pose::new(Vector3::zeros(), Vector3::y() * FRAC_PI_2);
        let [lo, hi] = extent_along(&Shape::cylinder(0.1, 0.4), &lying, &z);
        assert!((lo + 0.1).abs() < 1e-12 && (hi - 0.1).abs() < 1e-12);
        let cap = Shape::capsule(
            Point3::new(0.0, 0.0, -0.1),
            Point3::new(0.0, 0.0, 0.3),
            0.05,
        );
        let [lo, hi] = extent_along(&cap, &Pose::identity(), &z);
        assert!((lo + 0.15).abs() < 1e-12 && (hi - 0.35).abs() < 1e-12);
        let tet = Shape::ConvexMesh {
            points: vec![
                Point3::new(0.0, 0.0, -0.2),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 0.5),
            ],
        };
        assert_eq!(extent_along(&tet, &Pose::identity(), &z), [-0.2, 0.5]);
        // A box turned 45 degrees about z reaches its half diagonal along x.
        let turned = Pose::new(Vector3::zeros(), Vector3::z() * std::f64::consts::FRAC_PI_4);
        let [_, hi] = extent_along(&Shape::cuboid(0.1, 0.1, 0.1), &turned, &Vector3::x());
        assert!((hi - 0.1 * 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn top_faces_of_upright_shapes() {
        let pose = Pose::new(Vector3::new(1.0, 0.0, 0.5), Vector3::z() * 0.3);
        let f = face(&Shape::cuboid(0.3, 0.2, 0.05), &pose, Side::Top);
        let expected = pose * Pose::translation(0.0, 0.0, 0.05);
        assert!((f.frame.translation.vector - expected.translation.vector).norm() < 1e-12);
        assert!(f.frame.rotation.angle_to(&expected.rotation) < 1e-12);
        assert_eq!(f.footprint, Footprint::Rect { half: [0.3, 0.2] });
        let f = face(&Shape::cylinder(0.2, 0.1), &pose, Side::Bottom);
        assert!((f.frame.translation.vector.z - 0.4).abs() < 1e-12);
        assert_eq!(f.footprint, Footprint::Disc { radius: 0.2 });
        assert!(f.footprint.contains(0.2, 0.0) && !f.footprint.contains(0.15, 0.15));
        assert!((yaw_of(&pose.rotation) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn horizontal_radius_covers_the_outline() {
        let id = UnitQuaternion::identity();
        let r = horizontal_radius(&Shape::cuboid(0.3, 0.4, 1.0), &id);
        assert!((r - 0.5).abs() < 1e-12);
        assert_eq!(horizontal_radius(&Shape::cylinder(0.1, 1.0), &id), 0.1);
    }
}
