//! Narrow phase: whether two placed solids intersect (closed sets: touching counts), and how
//! far apart they are. Sphere, capsule and box pairs with a sphere or capsule use the exact
//! closed forms in [`crate::segment`]; box pairs use parry's separating-axis test; every
//! other pair goes through parry's general query dispatcher.

use crate::convert::{point_to_parry, pose_to_parry};
use crate::pose::{Frame, Point3, Pose, Vector3};
use crate::segment::{
    point_box_dist_sq, point_segment_dist_sq, segment_box_dist_sq, segment_segment_dist_sq,
};
use crate::shapes::Solid;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Shape as PShape};

/// A solid reduced to what the closed forms need, in world coordinates: a point (sphere
/// centre) or segment (capsule axis) with a radius.
struct Round(Point3, Point3, f64);

#[inline]
fn round(s: &Solid, f: &Frame) -> Option<Round> {
    match s {
        Solid::Ball { radius } => {
            let c = Point3::from(f.pos);
            Some(Round(c, c, *radius))
        }
        Solid::Capsule { a, b, radius } => Some(Round(f.point(a), f.point(b), *radius)),
        _ => None,
    }
}

/// Squared distance between two round solids' cores, and the sum of radii.
#[inline]
fn round_round(a: &Round, b: &Round) -> (f64, f64) {
    let (Round(a0, a1, ra), Round(b0, b1, rb)) = (a, b);
    let d2 = if a0 == a1 {
        point_segment_dist_sq(a0, b0, b1)
    } else if b0 == b1 {
        point_segment_dist_sq(b0, a0, a1)
    } else {
        segment_segment_dist_sq(a0, a1, b0, b1)
    };
    (d2, ra + rb)
}

/// Squared distance from a round solid's core to a box, and the radius.
#[inline]
fn round_box(r: &Round, bf: &Frame, half: &Vector3) -> (f64, f64) {
    let Round(a, b, radius) = r;
    let la = bf.inverse_point(&a.coords);
    let d2 = if a == b {
        point_box_dist_sq(&la, half)
    } else {
        segment_box_dist_sq(&la, &bf.inverse_point(&b.coords), half)
    };
    (d2, *radius)
}

/// Runs `f` on the parry shape and pose of a solid. Shapes are built on the stack (they are a
/// few numbers each), except the convex hull, which the solid owns.
fn with_parry<R>(
    s: &Solid,
    fr: &Frame,
    f: impl FnOnce(&dyn PShape, parry3d_f64::math::Pose) -> R,
) -> R {
    let p = fr.to_pose();
    match s {
        Solid::Cuboid { half } => f(
            &Cuboid::new(parry3d_f64::math::Vector::new(half.x, half.y, half.z)),
            pose_to_parry(&p),
        ),
        Solid::Ball { radius } => f(&Ball::new(*radius), pose_to_parry(&p)),
        Solid::Capsule { a, b, radius } => f(
            &Capsule::new(point_to_parry(a), point_to_parry(b), *radius),
            pose_to_parry(&p),
        ),
        Solid::Cylinder { shape, fix } => f(shape, pose_to_parry(&(p * fix))),
        Solid::Convex { shape } => f(shape.as_ref(), pose_to_parry(&p)),
    }
}

/// Separating-axis test of two oriented boxes (the 15 axes of Gottschalk et al.: three face
/// normals of each box and the nine edge cross products), with early exit on the first
/// separating axis. A pair is apart only if some axis separates it strictly, so touching
/// boxes intersect. Cross products of (nearly) parallel edges vanish and cannot separate
/// anything the face axes do not; they are skipped rather than tested with rounding noise.
#[inline]
pub fn boxes_intersect(fa: &Frame, a: &Vector3, fb: &Frame, b: &Vector3) -> bool {
    let t = fa.inverse_point(&fb.pos);
    // Face axes of A first: they need only |R| rows, and most pairs separate here.
    let r = fa.rot.tr_mul(&fb.rot);
    let abs = r.abs();
    for i in 0..3 {
        let rb = b.x * abs[(i, 0)] + b.y * abs[(i, 1)] + b.z * abs[(i, 2)];
        if t[i].abs() > a[i] + rb {
            return false;
        }
    }
    for j in 0..3 {
        let ra = a.x * abs[(0, j)] + a.y * abs[(1, j)] + a.z * abs[(2, j)];
        let tj = t.x * r[(0, j)] + t.y * r[(1, j)] + t.z * r[(2, j)];
        if tj.abs() > ra + b[j] {
            return false;
        }
    }
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            if abs[(i, j)] > 1.0 - 1e-12 {
                continue;
            }
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let ra = a[i1] * abs[(i2, j)] + a[i2] * abs[(i1, j)];
            let rb = b[j1] * abs[(i, j2)] + b[j2] * abs[(i, j1)];
            let d = t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)];
            if d.abs() > ra + rb {
                return false;
            }
        }
    }
    true
}

/// Whether two solids in the given frames intersect or touch (the collision hot path).
#[inline]
pub fn intersects_frames(s1: &Solid, f1: &Frame, s2: &Solid, f2: &Frame) -> bool {
    match (s1, s2) {
        (Solid::Cuboid { half: h1 }, Solid::Cuboid { half: h2 }) => boxes_intersect(f1, h1, f2, h2),
        (Solid::Cuboid { half }, _) => match round(s2, f2) {
            Some(r) => {
                let (d2, rad) = round_box(&r, f1, half);
                d2 <= rad * rad
            }
            None => general_intersects(s1, f1, s2, f2),
        },
        (_, Solid::Cuboid { half }) => match round(s1, f1) {
            Some(r) => {
                let (d2, rad) = round_box(&r, f2, half);
                d2 <= rad * rad
            }
            None => general_intersects(s1, f1, s2, f2),
        },
        _ => match (round(s1, f1), round(s2, f2)) {
            (Some(a), Some(b)) => {
                let (d2, rad) = round_round(&a, &b);
                d2 <= rad * rad
            }
            _ => general_intersects(s1, f1, s2, f2),
        },
    }
}

/// Whether two solids at the given world poses intersect or touch.
pub fn intersects(s1: &Solid, p1: &Pose, s2: &Solid, p2: &Pose) -> bool {
    intersects_frames(s1, &Frame::from_pose(p1), s2, &Frame::from_pose(p2))
}

fn general_intersects(s1: &Solid, f1: &Frame, s2: &Solid, f2: &Frame) -> bool {
    with_parry(s1, f1, |g1, q1| {
        with_parry(s2, f2, |g2, q2| {
            // Every solid is convex, which parry supports; if a future shape were not, treating
            // the pair as colliding keeps the planner safe rather than silently wrong.
            query::intersection_test(&q1, g1, &q2, g2)
                .map(|r| r.intersecting)
                .unwrap_or(true)
        })
    })
}

/// The distance between two solids in the given frames (0 when they touch or overlap).
pub fn distance_frames(s1: &Solid, f1: &Frame, s2: &Solid, f2: &Frame) -> f64 {
    let from_sq = |d2: f64, r: f64| (d2.sqrt() - r).max(0.0);
    match (s1, s2, round(s1, f1), round(s2, f2)) {
        (_, _, Some(a), Some(b)) => {
            let (d2, r) = round_round(&a, &b);
            from_sq(d2, r)
        }
        (Solid::Cuboid { half }, _, None, Some(b)) => {
            let (d2, r) = round_box(&b, f1, half);
            from_sq(d2, r)
        }
        (_, Solid::Cuboid { half }, Some(a), None) => {
            let (d2, r) = round_box(&a, f2, half);
            from_sq(d2, r)
        }
        _ => with_parry(s1, f1, |g1, q1| {
            with_parry(s2, f2, |g2, q2| {
                query::distance(&q1, g1, &q2, g2)
                    .map(|d| d.distance)
                    .unwrap_or(0.0)
            })
        }),
    }
}

/// How deep two solids at the given world poses overlap: the distance one must move to
/// separate them (0 when they are apart or only touch).
pub fn penetration(s1: &Solid, p1: &Pose, s2: &Solid, p2: &Pose) -> f64 {
    let (f1, f2) = (Frame::from_pose(p1), Frame::from_pose(p2));
    with_parry(s1, &f1, |g1, q1| {
        with_parry(s2, &f2, |g2, q2| {
            match query::contact(&q1, g1, &q2, g2, 0.0) {
                Ok(Some(c)) => (-c.dist).max(0.0),
                Ok(None) => 0.0,
                // Every solid is convex; were one not, report no depth rather than a guess.
                Err(_) => 0.0,
            }
        })
    })
}

/// The distance between two solids at the given world poses (0 when they touch or overlap).
pub fn distance(s1: &Solid, p1: &Pose, s2: &Solid, p2: &Pose) -> f64 {
    distance_frames(s1, &Frame::from_pose(p1), s2, &Frame::from_pose(p2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::Shape;

    fn solid(s: Shape) -> Solid {
        Solid::new(&s).expect("valid test shape")
    }

    #[test]
    fn touching_counts_as_collision() {
        let a = solid(Shape::cuboid(0.5, 0.5, 0.5));
        let b = solid(Shape::cuboid(0.5, 0.5, 0.5));
        // Faces exactly touching at x = 0.5.
        assert!(intersects(
            &a,
            &Pose::identity(),
            &b,
            &Pose::translation(1.0, 0.0, 0.0)
        ));
        assert!(!intersects(
            &a,
            &Pose::identity(),
            &b,
            &Pose::translation(1.0 + 1e-9, 0.0, 0.0)
        ));
        let s = solid(Shape::sphere(0.5));
        assert!(intersects(
            &s,
            &Pose::identity(),
            &s,
            &Pose::translation(1.0, 0.0, 0.0)
        ));
        assert!(!intersects(
            &s,
            &Pose::identity(),
            &s,
            &Pose::translation(1.000001, 0.0, 0.0)
        ));
        // Sphere touching a box face.
        assert!(intersects(
            &a,
            &Pose::identity(),
            &s,
            &Pose::translation(1.0, 0.0, 0.0)
        ));
        assert!(!intersects(
            &a,
            &Pose::identity(),
            &s,
            &Pose::translation(1.0 + 1e-9, 0.0, 0.0)
        ));
        // Capsules side by side, touching along their length.
        let c = solid(Shape::capsule(
            Point3::new(0.0, 0.0, -1.0),
            Point3::new(0.0, 0.0, 1.0),
            0.25,
        ));
        assert!(intersects(
            &c,
            &Pose::identity(),
            &c,
            &Pose::translation(0.5, 0.0, 0.0)
        ));
        assert!(!intersects(
            &c,
            &Pose::identity(),
            &c,
            &Pose::translation(0.5 + 1e-9, 0.0, 0.0)
        ));
        // Capsule end touching a box top.
        assert!(intersects(
            &a,
            &Pose::identity(),
            &c,
            &Pose::translation(0.0, 0.0, 1.75)
        ));
        assert!(!intersects(
            &a,
            &Pose::identity(),
            &c,
            &Pose::translation(0.0, 0.0, 1.76)
        ));
    }

    #[test]
    fn rotated_boxes() {
        let a = solid(Shape::cuboid(1.0, 0.1, 0.5));
        // A thin bar turned 45 degrees whose corner reaches towards the other bar.
        // Its lowest corner is at y = 0.8 - (sin 45 + 0.1 cos 45) = 0.022, inside the first.
        let q = std::f64::consts::FRAC_PI_4;
        let p = Pose::new(Vector3::new(0.0, 0.8, 0.0), Vector3::z() * q);
        assert!(intersects(&a, &Pose::identity(), &a, &p));
        // Raised to 1.0 the corner is at 0.222, clear of the first bar's top at 0.1.
        let p = Pose::new(Vector3::new(0.0, 1.0, 0.0), Vector3::z() * q);
        assert!(!intersects(&a, &Pose::identity(), &a, &p));
        // Turned upright at y = 1.1 its lower face is exactly at y = 0.1: touching.
        let up = Pose::new(
            Vector3::new(0.0, 1.125, 0.0),
            Vector3::z() * std::f64::consts::FRAC_PI_2,
        );
        assert!(intersects(
            &Solid::Cuboid {
                half: Vector3::new(1.0, 0.125, 0.5)
            },
            &Pose::identity(),
            &a,
            &up
        ));
        let away = Pose::new(
            Vector3::new(0.0, 1.2, 0.0),
            Vector3::z() * std::f64::consts::FRAC_PI_2,
        );
        assert!(!intersects(&a, &Pose::identity(), &a, &away));
    }

    #[test]
    fn box_test_agrees_with_parry() {
        let mut rng = ctask_index::rng::SeededRng::new(9);
        let mut hits = 0;
        for n in 0..20_000 {
            let h1 = Vector3::new(
                rng.range(0.05, 1.0),
                rng.range(0.05, 1.0),
                rng.range(0.05, 1.0),
            );
            let h2 = Vector3::new(
                rng.range(0.05, 1.0),
                rng.range(0.05, 1.0),
                rng.range(0.05, 1.0),
            );
            let axis = |rng: &mut ctask_index::rng::SeededRng| {
                Vector3::new(rng.normal(), rng.normal(), rng.normal())
            };
            // Every third pair turns only about z (the planar case with parallel edges).
            let rot = |rng: &mut ctask_index::rng::SeededRng| {
                if n % 3 == 0 {
                    Vector3::z() * rng.range(-3.2, 3.2)
                } else {
                    axis(rng) * rng.range(0.0, 1.0)
                }
            };
            let p1 = Pose::new(axis(&mut rng) * 0.3, rot(&mut rng));
            let p2 = Pose::new(axis(&mut rng) * 0.8, rot(&mut rng));
            let ours = boxes_intersect(&Frame::from_pose(&p1), &h1, &Frame::from_pose(&p2), &h2);
            let pos12 = pose_to_parry(&(p1.inverse() * p2));
            let theirs = query::details::intersection_test_cuboid_cuboid(
                &pos12,
                &Cuboid::new(parry3d_f64::math::Vector::new(h1.x, h1.y, h1.z)),
                &Cuboid::new(parry3d_f64::math::Vector::new(h2.x, h2.y, h2.z)),
            );
            assert_eq!(ours, theirs, "pair {n}: {p1:?} {h1} / {p2:?} {h2}");
            hits += usize::from(ours);
        }
        assert!(
            hits > 2000 && hits < 18_000,
            "both outcomes are exercised ({hits})"
        );
    }

    #[test]
    fn general_pairs_and_distances() {
        let cyl = solid(Shape::cylinder(0.5, 1.0));
        let b = solid(Shape::sphere(0.5));
        // The cylinder runs along z: a sphere beside it at x = 1 touches, at z = 1.6 it is off
        // the end cap by 0.1.
        assert!(intersects(
            &cyl,
            &Pose::identity(),
            &b,
            &Pose::translation(0.99, 0.0, 0.0)
        ));
        assert!(!intersects(
            &cyl,
            &Pose::identity(),
            &b,
            &Pose::translation(0.0, 0.0, 1.6)
        ));
        let d = distance(
            &cyl,
            &Pose::identity(),
            &b,
            &Pose::translation(0.0, 0.0, 1.6),
        );
        assert!((d - 0.1).abs() < 1e-6, "{d}");
        let bx = solid(Shape::cuboid(0.5, 0.5, 0.5));
        let d = distance(
            &bx,
            &Pose::identity(),
            &bx,
            &Pose::translation(2.0, 0.0, 0.0),
        );
        assert!((d - 1.0).abs() < 1e-9, "{d}");
        let d = distance(
            &bx,
            &Pose::identity(),
            &b,
            &Pose::translation(0.0, 2.0, 0.0),
        );
        assert!((d - 1.0).abs() < 1e-12, "{d}");
        assert_eq!(distance(&bx, &Pose::identity(), &b, &Pose::identity()), 0.0);
    }
}
