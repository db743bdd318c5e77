//! The `placements` sampler: tool poses that put the held object down on (or into) a target,
//! reached by IK.
//!
//! A draw keeps the object's orientation up to a turn about the vertical: the world
//! orientation it had when it was grasped is turned about world z by a yaw drawn uniformly. Its bottom goes
//! [`PLACE_CLEARANCE`] above the top face of the target (above the bottom of a region), its
//! centre uniformly over that face's footprint shrunk so that the object's outline stays
//! on it ([`placement_area`]). The tool pose follows from the grasp the hand has in the
//! start state: `target · (tool⁻¹ · object)⁻¹`.

use crate::extent::{Face, Footprint, Side, extent_along, face, horizontal_radius};
use crate::sampler::{GoalSampler, ik_to};
use crate::scene::{EntityRef, GeoState, Scene};
use ctask_core::stats::Stats;
use ctask_geom::{IkConfig, Point3, Pose, Shape, ToolId, Vector3, forward_kinematics, tool_pose};
use ctask_index::rng::SeededRng;
use nalgebra::{Translation3, UnitQuaternion};
use std::f64::consts::PI;

/// The gap left under a placed object, so that the goal configuration is free of collision
/// with the support; releasing the object closes it (`DetachSolver::onto`).
pub const PLACE_CLEARANCE: f64 = 0.005;

/// Goal configurations of the group that put the held movable object `object` onto `onto`.
#[derive(Clone, Debug)]
pub struct PlacementSampler {
    pub tool: ToolId,
    pub object: usize,
    pub onto: EntityRef,
    pub ik: IkConfig,
}

/// Where the centre of an object turned by `rotation` may go on a face so that its outline,
/// seen from above, stays on the footprint: per axis of a rectangle, the interval shrunk by
/// the object's extent along that axis (collapsed to the face's centre line when the object
/// is wider than the face); for a disc, the disc shrunk by the object's horizontal radius
/// (collapsed to the centre when nothing is left). In the face's frame.
pub fn placement_area(face: &Face, shape: &Shape, rotation: &UnitQuaternion<f64>) -> Footprint {
    match face.footprint {
        Footprint::Rect { half } => {
            let turned = Pose::from_parts(Translation3::identity(), *rotation);
            let mut out = [0.0; 2];
            for (k, axis) in [Vector3::x(), Vector3::y()].into_iter().enumerate() {
                let world_axis = face.frame.rotation * axis;
                let [lo, hi] = extent_along(shape, &turned, &world_axis);
                // A centred shape reaches as far each way; the wider side decides.
                out[k] = (half[k] - lo.abs().max(hi.abs())).max(0.0);
            }
            Footprint::Rect { half: out }
        }
        Footprint::Disc { radius } => Footprint::Disc {
            radius: (radius - horizontal_radius(shape, rotation)).max(0.0),
        },
    }
}

/// A point drawn uniformly over a footprint (in its face's frame).
fn sample_footprint(fp: &Footprint, rng: &mut SeededRng) -> (f64, f64) {
    match *fp {
        Footprint::Rect { half } => (rng.range(-half[0], half[0]), rng.range(-half[1], half[1])),
        Footprint::Disc { radius } => {
            let r = radius * rng.uniform().sqrt();
            let a = rng.range(-PI, PI);
            (r * a.cos(), r * a.sin())
        }
    }
}

impl GoalSampler for PlacementSampler {
    fn sample(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        vars: &[usize],
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<Vec<f64>> {
        from.held.get(self.object)?.as_ref()?;
        if self.onto == EntityRef::Movable(self.object) {
            return None;
        }
        let shape = &scene.movables.get(self.object)?.shape;
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        forward_kinematics(&scene.robot, &from.q, &mut links);
        let object = scene.object_poses(from)[self.object];
        let grasp = tool_pose(&scene.robot, &links, self.tool).inverse() * object;

        let (support, support_pose) = scene.entity_geometry(from, self.onto);
        let side = match self.onto {
            EntityRef::Region(_) => Side::Bottom,
            _ => Side::Top,
        };
        let face = face(&support, &support_pose, side);
        let yaw = rng.range(-PI, PI);
        // The orientation the object had when it was grasped (it stood on something then),
        // not the one the carrying arm gives it now.
        let resting = from.objects[self.object].rotation;
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * resting;
        let (u, v) = sample_footprint(&placement_area(&face, shape, &rotation), rng);
        let over = face.frame * Point3::new(u, v, 0.0);
        // The bottom of the turned object, relative to its centre.
        let turned = Pose::from_parts(Translation3::identity(), rotation);
        let bottom = extent_along(shape, &turned, &Vector3::z())[0];
        let z = face.frame.translation.vector.z + PLACE_CLEARANCE - bottom;
        let target = Pose::from_parts(Translation3::new(over.x, over.y, z), rotation);

        let tool_target = target * grasp.inverse();
        ik_to(
            scene,
            self.tool,
            vars,
            &tool_target,
            from,
            &self.ik,
            rng,
            stats,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::{inside, resting_on};
    use crate::samplers::grasps::top_grasp;
    use crate::samplers::tests::arm6_scene;
    use crate::scene::Held;
    use ctask_geom::solve_ik;

    /// The arm6 scene with the bottle held in a top grasp above the table (turned a little,
    /// so that the object's yaw is not the tool's).
    fn holding() -> (Scene, GeoState, ToolId) {
        let (scene, mut s) = arm6_scene();
        let tool = scene.robot.tool_by_name("tcp").expect("tcp");
        let vars: Vec<usize> = (0..6).collect();
        let at = top_grasp(&Vector3::new(0.35, 0.2, 0.6), 0.7);
        let sol = solve_ik(
            &scene.robot,
            tool,
            &vars,
            &at,
            &s.q,
            &IkConfig::default(),
            &mut SeededRng::new(3),
        )
        .expect("the holding pose is reachable");
        s.q = sol.q;
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        forward_kinematics(&scene.robot, &s.q, &mut links);
        let link = scene.robot.tool(tool).link;
        // The bottle hangs 4 cm along the tool's z (below it), upright.
        let object = tool_pose(&scene.robot, &links, tool)
            * Pose::from_parts(
                Translation3::new(0.0, 0.0, 0.04),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI),
            );
        s.held[0] = Some(Held {
            link,
            rel: links[link.idx()].inverse() * object,
        });
        (scene, s, tool)
    }

    #[test]
    fn placements_put_the_bottom_just_over_the_table() {
        let (scene, s, tool) = holding();
        let table = scene.entity("table").expect("table");
        let mut sampler = PlacementSampler {
            tool,
            object: 0,
            onto: table,
            ik: IkConfig::default(),
        };
        let vars: Vec<usize> = (0..6).collect();
        let (mut rng, mut stats) = (SeededRng::new(8), Stats::default());
        let before = scene.object_poses(&s)[0];
        let mut reached = 0;
        for _ in 0..12 {
            let Some(q) = sampler.sample(&scene, &s, &vars, &mut rng, &mut stats) else {
                continue;
            };
            reached += 1;
            let placed = GeoState { q, ..s.clone() };
            let p = scene.object_poses(&placed)[0];
            let (shape, _) = scene.entity_geometry(&placed, EntityRef::Movable(0));
            let bottom = extent_along(&shape, &p, &Vector3::z())[0];
            // Table top at 0.22.
            assert!((bottom - 0.225).abs() < 1e-3, "bottom at {bottom}");
            // Upright as before, turned about the vertical only.
            let up = p.rotation * Vector3::z();
            assert!((up - before.rotation * Vector3::z()).norm() < 2e-3, "{up}");
            // Over the table, with the whole bottle (radius 3 cm) on it.
            let c = p.translation.vector;
            assert!((c.x - 0.45).abs() <= 0.3 - 0.03 + 1e-3, "{c}");
            assert!(c.y.abs() <= 0.3 - 0.03 + 1e-3, "{c}");
            // Once released and lowered, it rests on the table.
            let mut released = placed.clone();
            released.held[0] = None;
            released.objects[0] = p;
            assert!(resting_on(&scene, &released, EntityRef::Movable(0), table));
        }
        assert!(reached >= 6, "{reached} of 12 draws reached");
    }

    #[test]
    fn placements_into_a_region_start_at_its_bottom() {
        let (scene, s, tool) = holding();
        let bin = scene.entity("bin").expect("bin");
        let mut sampler = PlacementSampler {
            tool,
            object: 0,
            onto: bin,
            ik: IkConfig::default(),
        };
        let vars: Vec<usize> = (0..6).collect();
        let (mut rng, mut stats) = (SeededRng::new(2), Stats::default());
        let mut reached = 0;
        for _ in 0..8 {
            let Some(q) = sampler.sample(&scene, &s, &vars, &mut rng, &mut stats) else {
                continue;
            };
            reached += 1;
            let placed = GeoState { q, ..s.clone() };
            let p = scene.object_poses(&placed)[0];
            let bottom = extent_along(&scene.movables[0].shape, &p, &Vector3::z())[0];
            // The bin's bottom is at z 0.1.
            assert!((bottom - 0.105).abs() < 1e-3, "bottom at {bottom}");
            assert!(inside(&scene, &placed, EntityRef::Movable(0), bin));
        }
        assert!(reached >= 4, "{reached} of 8 draws reached");
    }

    #[test]
    fn only_held_objects_are_placed() {
        let (scene, s) = arm6_scene();
        let mut sampler = PlacementSampler {
            tool: scene.robot.tool_by_name("tcp").expect("tcp"),
            object: 0,
            onto: scene.entity("table").expect("table"),
            ik: IkConfig::default(),
        };
        let vars: Vec<usize> = (0..6).collect();
        let (mut rng, mut stats) = (SeededRng::new(2), Stats::default());
        assert!(
            sampler
                .sample(&scene, &s, &vars, &mut rng, &mut stats)
                .is_none()
        );
        let (scene, s, _) = holding();
        sampler.onto = EntityRef::Movable(0);
        assert!(
            sampler
                .sample(&scene, &s, &vars, &mut rng, &mut stats)
                .is_none()
        );
    }

    #[test]
    fn the_area_keeps_the_outline_on_the_face() {
        let f = face(
            &Shape::cuboid(0.3, 0.2, 0.02),
            &Pose::new(Vector3::zeros(), Vector3::z() * 0.5),
            Side::Top,
        );
        // A 10 × 4 cm box turned with the face keeps its own half sizes as margins.
        let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5);
        let a = placement_area(&f, &Shape::cuboid(0.05, 0.02, 0.02), &turned);
        let Footprint::Rect { half } = a else {
            panic!("{a:?}")
        };
        assert!((half[0] - 0.25).abs() < 1e-12 && (half[1] - 0.18).abs() < 1e-12);
        // Too wide for the face: the centre line.
        let a = placement_area(&f, &Shape::cuboid(0.5, 0.02, 0.02), &turned);
        let Footprint::Rect { half } = a else {
            panic!("{a:?}")
        };
        assert!(half[0] == 0.0 && (half[1] - 0.18).abs() < 1e-12);
        let disc = face(&Shape::cylinder(0.2, 0.1), &Pose::identity(), Side::Top);
        let id = UnitQuaternion::identity();
        let a = placement_area(&disc, &Shape::cylinder(0.05, 0.1), &id);
        let Footprint::Disc { radius } = a else {
            panic!("{a:?}")
        };
        assert!((radius - 0.15).abs() < 1e-12);
        let a = placement_area(&disc, &Shape::cylinder(0.3, 0.1), &id);
        assert_eq!(a, Footprint::Disc { radius: 0.0 });
    }
}
