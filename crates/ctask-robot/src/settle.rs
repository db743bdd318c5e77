//! Settling a world's objects on their supports before planning starts.

use super::detach::REST_GAP;
use super::extent::{Face, Footprint, Side, extent_along, face};
use super::predicates::REST_TOLERANCE;
use super::scene::{EntityRef, GeoState, Scene};
use ctask_geom::{BoxTree, ObjectId, Point3, Pose, Vector3};

/// At most this many candidate supports are tested in all; the objects left when they run
/// out stay as placed. Only objects piled into one another reach it (thousands in one
/// spot, each a candidate for every other).
pub const MAX_SUPPORT_TESTS: usize = 1 << 24;

/// Sets every movable object that rests on something ([`super::predicates::resting_on`], or
/// the world's floor) [`REST_GAP`] above the highest entity it rests on, as a released object is, so that a
/// grasped object does not begin its first motion in contact with its support. What rests
/// on what is decided on the placement as written; lower objects settle first and an
/// object follows its supports as they rise, so stacks of any height stay stacked.
///
/// Supports are looked up in a tree of boxes, one per support around its top face (its
/// footprint's bounding square, [`REST_TOLERANCE`] above and below its top), so a world of
/// thousands of objects settles in about `n log n` even when all their tops are at one
/// height: an object's candidates are the supports whose box holds the centre of its
/// bottom.
pub fn settle(scene: &Scene, s: &mut GeoState) {
    let up = Vector3::z();
    let placed = scene.object_poses(s);
    let n = scene.movables.len();
    let bottom =
        |s: &GeoState, i: usize| extent_along(&scene.movables[i].shape, &s.objects[i], &up)[0];
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|a, b| bottom(s, *a).total_cmp(&bottom(s, *b)));
    let supports: Vec<EntityRef> = (0..scene.fixed.objects().len())
        .map(|i| EntityRef::Fixed(ObjectId::from_idx(i)))
        .chain((0..n).map(EntityRef::Movable))
        .collect();
    let tops: Vec<Face> = supports
        .iter()
        .map(|&y| {
            let (shape, pose) = scene.placed(&placed, y);
            face(shape, &pose, Side::Top)
        })
        .collect();
    let tree = BoxTree::new(
        tops.iter()
            .map(|f| {
                let r = match f.footprint {
                    Footprint::Rect { half } => half[0].hypot(half[1]),
                    Footprint::Disc { radius } => radius,
                } + REST_TOLERANCE;
                let c = f.frame.translation.vector;
                let (lo, hi) = (c.z - REST_TOLERANCE, c.z + REST_TOLERANCE);
                [c.x - r, c.y - r, lo, c.x + r, c.y + r, hi]
            })
            .collect(),
    );
    // Each face seen from its own frame, and where each support's top is now (as placed,
    // then raised with the support as it settles).
    let inverse: Vec<Pose> = tops.iter().map(|f| f.frame.inverse()).collect();
    let mut top_now: Vec<f64> = tops.iter().map(|f| f.frame.translation.vector.z).collect();
    let fixed = scene.fixed.objects().len();
    let mut tests = 0usize;
    for i in order {
        if s.held.get(i).is_some_and(Option::is_some) {
            continue;
        }
        let x = EntityRef::Movable(i);
        let (shape, pose) = scene.placed(&placed, x);
        let low = extent_along(shape, &pose, &up)[0];
        let centre = Point3::from(pose.translation.vector);
        let candidates = tree.overlapping(&[centre.x, centre.y, low, centre.x, centre.y, low]);
        tests += candidates.len();
        if tests > MAX_SUPPORT_TESTS {
            break;
        }
        let mut top = f64::NEG_INFINITY;
        for k in candidates {
            if supports[k] == x {
                continue;
            }
            let f = &tops[k];
            if (low - f.frame.translation.vector.z).abs() > REST_TOLERANCE {
                continue;
            }
            let c = inverse[k] * centre;
            if f.footprint.contains(c.x, c.y) {
                top = top.max(top_now[k]);
            }
        }
        // The floor holds up what stands on it as a surface would.
        if let Some(floor) = scene.fixed.floor()
            && (low - floor).abs() <= REST_TOLERANCE
        {
            top = top.max(floor);
        }
        if top.is_finite() {
            let lift = top + REST_GAP - low;
            s.objects[i].translation.vector.z += lift;
            top_now[fixed + i] += lift;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::resting_on;
    use crate::samplers::tests::arm6_scene;
    use crate::scene::Movable;
    use ctask_geom::{Pose, Shape, World};
    use ctask_index::rng::SeededRng;

    /// Settling as the definition says: each object, lowest first, against every entity as
    /// placed, lifted to where its supports are now.
    fn settle_pairwise(scene: &Scene, s: &mut GeoState) {
        let up = Vector3::z();
        let bottom =
            |s: &GeoState, i: usize| extent_along(&scene.movables[i].shape, &s.objects[i], &up)[0];
        let mut order: Vec<usize> = (0..scene.movables.len()).collect();
        order.sort_by(|a, b| bottom(s, *a).total_cmp(&bottom(s, *b)));
        let supports: Vec<EntityRef> = (0..scene.fixed.objects().len())
            .map(|i| EntityRef::Fixed(ObjectId::from_idx(i)))
            .chain((0..scene.movables.len()).map(EntityRef::Movable))
            .collect();
        let placed = s.clone();
        for i in order {
            let x = EntityRef::Movable(i);
            let top = supports
                .iter()
                .filter(|y| **y != x && resting_on(scene, &placed, x, **y))
                .map(|y| {
                    let (shape, pose) = scene.entity_geometry(s, *y);
                    extent_along(&shape, &pose, &up)[1]
                })
                .fold(f64::NEG_INFINITY, f64::max);
            if top.is_finite() {
                let lift = top + REST_GAP - bottom(s, i);
                s.objects[i].translation.vector.z += lift;
            }
        }
    }

    /// Two tables, and stacks of boxes of random sizes on them and on the floor, each box
    /// placed near the top of the one below (a little above or below it, some beyond the
    /// tolerance), and some standing apart.
    fn world(seed: u64) -> (Scene, GeoState) {
        let (mut scene, mut s) = arm6_scene();
        let mut rng = SeededRng::new(seed);
        let mut fixed = World::new();
        for (k, x) in [0.0, 2.0].iter().enumerate() {
            fixed
                .add_object(
                    format!("table{k}"),
                    Shape::cuboid(0.5, 0.5, 0.05),
                    World::WORLD,
                    Pose::translation(*x, 1.0, 0.7),
                )
                .unwrap();
        }
        scene.fixed = fixed;
        scene.movables.clear();
        s.objects.clear();
        for stack in 0..12 {
            let (x, mut z) = match stack % 3 {
                0 => (0.0, 0.75),
                1 => (2.0, 0.75),
                _ => (4.0 + stack as f64, 0.3),
            };
            for level in 0..1 + rng.below(5) {
                let h = rng.range(0.004, 0.1);
                let off = rng.range(-0.015, 0.015);
                let dx = rng.range(-0.05, 0.05);
                scene.movables.push(Movable {
                    name: format!("b{stack}_{level}"),
                    shape: Shape::cuboid(0.05, 0.05, h / 2.0),
                });
                s.objects
                    .push(Pose::translation(x + dx, 1.0, z + off + h / 2.0));
                z += off + h;
            }
        }
        s.held = vec![None; s.objects.len()];
        (scene, s)
    }

    #[test]
    fn settling_by_height_matches_testing_every_pair() {
        let mut lifted = 0;
        for seed in 0..40 {
            let (scene, s) = world(seed);
            let (mut a, mut b) = (s.clone(), s.clone());
            settle(&scene, &mut a);
            settle_pairwise(&scene, &mut b);
            for (i, (pa, pb)) in a.objects.iter().zip(&b.objects).enumerate() {
                let (za, zb) = (pa.translation.vector.z, pb.translation.vector.z);
                assert!(
                    (za - zb).abs() < 1e-12,
                    "seed {seed}, object {i}: {za} vs {zb}"
                );
                lifted += usize::from((za - s.objects[i].translation.vector.z).abs() > 1e-12);
            }
        }
        assert!(
            lifted > 100,
            "the worlds rest objects on each other ({lifted} moved)"
        );
    }

    #[test]
    fn a_stack_stays_stacked() {
        let (scene, mut s) = world(3);
        settle(&scene, &mut s);
        let resting = (0..scene.movables.len())
            .filter(|&i| {
                let x = EntityRef::Movable(i);
                (0..scene.movables.len()).any(|j| resting_on(&scene, &s, x, EntityRef::Movable(j)))
            })
            .count();
        assert!(resting > 0);
    }
}
