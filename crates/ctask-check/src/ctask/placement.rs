//! Where a world's objects stand: an object may not start inside an obstacle, a surface or
//! another object, nor below the world's floor. An object that overlaps something deeper than [`TOLERANCE`] gets one
//! error, naming the deepest overlap and its depth: an object placed `on` a support touches
//! it, and touching is allowed. Entities whose placement could not be resolved (a cycle, an
//! unknown support) are left out, as they have no pose.
//!
//! Pairs are found by sweeping the entities' bounding boxes along x (sorted by their lower
//! end), so a world of n entities that do not crowd each other costs O(n log n); the exact
//! depth comes from ctask-geom. The sweep stops after [`MAX_PAIRS`] pairs of bounding boxes
//! or [`MAX_TESTS`] exact tests, with a warning that the check is incomplete, so a hostile
//! world of many entities piled in one place stays within its budget.

use ctask_geom::narrow::penetration;
use ctask_geom::shapes::Solid;
use ctask_syntax::Diagnostic;

use super::{Checker, codes};
use crate::model::*;

/// Overlaps up to this deep (in metres) are contact, not an error.
pub const TOLERANCE: f64 = 1e-4;

/// Pairs of bounding boxes compared for one world at most.
pub const MAX_PAIRS: usize = 200_000;

/// Exact overlap tests made for one world at most.
pub const MAX_TESTS: usize = 2_000;

impl Checker<'_> {
    /// `resolved[i]` tells whether entity i's pose is known, `written[i]` whether its
    /// position was written whole; `floor` is the world's floor.
    pub(super) fn check_placements(
        &mut self,
        entities: &[Entity],
        resolved: &[bool],
        floor: Option<f64>,
        written: &[bool],
    ) {
        struct Placed {
            i: usize,
            solid: Solid,
            pose: ctask_geom::Pose,
            lo: [f64; 3],
            hi: [f64; 3],
        }
        let mut placed: Vec<Placed> = Vec::new();
        for (i, e) in entities.iter().enumerate() {
            if e.kind == EntityKind::Region || !resolved.get(i).copied().unwrap_or(false) {
                continue;
            }
            // A shape the geometry refuses (a zero size) has its own diagnostic already.
            let Ok(solid) = Solid::new(&e.shape.geometry()) else {
                continue;
            };
            let pose = e.pose.geometry();
            let (lo, hi) = solid.aabb(&pose);
            // A box's bottom is the shape's lowest point, so this is exact.
            if let Some(floor) = floor
                && e.kind == EntityKind::Object
                && written.get(i).copied().unwrap_or(false)
                && lo.z < floor - TOLERANCE
            {
                self.push(
                    Diagnostic::error(
                        codes::OVERLAP,
                        format!(
                            "`{}` starts below the floor: its bottom is {:.1} mm under it",
                            e.name,
                            (floor - lo.z) * 1000.0
                        ),
                        e.span,
                    )
                    .with_hint(
                        "raise it or place it `on` a surface; a world without a floor says \
                         `floor none`",
                    ),
                );
            }
            placed.push(Placed {
                i,
                solid,
                pose,
                lo: [lo.x, lo.y, lo.z],
                hi: [hi.x, hi.y, hi.z],
            });
        }
        placed.sort_by(|a, b| a.lo[0].total_cmp(&b.lo[0]).then(a.i.cmp(&b.i)));
        let (mut pairs, mut tests) = (0usize, 0usize);
        let mut incomplete = false;
        // Per object: the deepest overlap and the entity it overlaps.
        let mut deepest: Vec<Option<(f64, usize)>> = vec![None; entities.len()];
        'sweep: for (n, a) in placed.iter().enumerate() {
            for b in &placed[n + 1..] {
                if b.lo[0] > a.hi[0] + TOLERANCE {
                    break;
                }
                pairs += 1;
                if pairs > MAX_PAIRS {
                    incomplete = true;
                    break 'sweep;
                }
                let (ea, eb) = (&entities[a.i], &entities[b.i]);
                if ea.kind != EntityKind::Object && eb.kind != EntityKind::Object {
                    continue;
                }
                if (0..3).any(|k| b.lo[k] > a.hi[k] + TOLERANCE || a.lo[k] > b.hi[k] + TOLERANCE) {
                    continue;
                }
                if tests == MAX_TESTS {
                    incomplete = true;
                    break 'sweep;
                }
                tests += 1;
                let depth = penetration(&a.solid, &a.pose, &b.solid, &b.pose);
                if depth > TOLERANCE {
                    // The error goes on an object: the later one in the file when both are.
                    let (obj, other) = match (ea.kind, eb.kind) {
                        (EntityKind::Object, EntityKind::Object) => (a.i.max(b.i), a.i.min(b.i)),
                        (EntityKind::Object, _) => (a.i, b.i),
                        _ => (b.i, a.i),
                    };
                    if deepest[obj].is_none_or(|(d, _)| depth > d) {
                        deepest[obj] = Some((depth, other));
                    }
                }
            }
        }
        if incomplete && let Some(first) = entities.first() {
            self.push(Diagnostic::warning(
                codes::OVERLAP,
                format!(
                    "this world's entities crowd each other too much to check every pair for \
                     overlaps (checked {tests} pairs)"
                ),
                first.span,
            ));
        }
        for (i, found) in deepest.into_iter().enumerate() {
            let Some((depth, other)) = found else {
                continue;
            };
            if self.diags_full() {
                self.count_dropped_error();
                continue;
            }
            let (obj, other) = (&entities[i], &entities[other]);
            self.push(
                Diagnostic::error(
                    codes::OVERLAP,
                    format!(
                        "`{}` starts inside the {} `{}`: they overlap by {:.1} mm",
                        obj.name,
                        other.kind.as_str(),
                        other.name,
                        depth * 1000.0
                    ),
                    obj.span,
                )
                .with_label(other.span, "overlapped here")
                .with_hint("move it, or place it `on` its support, which puts it on top"),
            );
        }
    }
}
