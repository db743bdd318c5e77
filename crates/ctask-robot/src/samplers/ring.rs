//! The `ring` sampler: base poses of a mobile robot on an annulus around an entity, turned to
//! face an entity (the same one or another).

use crate::extent::yaw_of;
use crate::sampler::GoalSampler;
use crate::scene::{EntityRef, GeoState, Scene};
use ctask_core::stats::Stats;
use ctask_geom::fk::joint_frame;
use ctask_geom::tsr::wrap_angle;
use ctask_geom::{JointKind, Point3, Pose, VarLimit, forward_kinematics};
use ctask_index::rng::SeededRng;
use std::f64::consts::{PI, TAU};

/// Base configurations whose position, seen from above, lies on the annulus
/// `radius[0] <= r <= radius[1]` around the centre of `around` (uniform in area) and whose
/// heading (the base link's x axis) points at the centre of `facing`.
///
/// The group must contain the three variables (x, y, yaw) of a planar joint; the base moves
/// in that joint's frame, which is assumed level (turned about z only). A draw outside the
/// variables' limits fails; every other variable keeps its value.
#[derive(Clone, Debug, PartialEq)]
pub struct RingSampler {
    pub around: EntityRef,
    pub facing: EntityRef,
    pub radius: [f64; 2],
}

impl GoalSampler for RingSampler {
    fn no_goal(&self) -> &'static str {
        "no base pose: the robot has no planar base among the group's joints, or the radius is not a range of lengths"
    }

    fn sample(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        vars: &[usize],
        rng: &mut SeededRng,
        _stats: &mut Stats,
    ) -> Option<Vec<f64>> {
        let [r0, r1] = self.radius;
        if !(r0.is_finite() && r1.is_finite() && 0.0 <= r0 && r0 <= r1) {
            return None;
        }
        let robot = &scene.robot;
        // The planar joint whose three variables the group moves.
        let joint = vars
            .iter()
            .filter(|v| **v < robot.n_vars())
            .map(|v| robot.var_joint(*v))
            .find(|j| {
                let j = robot.joint(*j);
                j.kind == JointKind::Planar && (0..3).all(|k| vars.contains(&(j.first_var + k)))
            })?;
        let first = robot.joint(joint).first_var;
        let mut links = vec![Pose::identity(); robot.links().len()];
        forward_kinematics(robot, &from.q, &mut links);
        let frame = joint_frame(robot, &links, joint);

        let centre = scene
            .entity_geometry(from, self.around)
            .1
            .translation
            .vector;
        let target = scene
            .entity_geometry(from, self.facing)
            .1
            .translation
            .vector;
        // Uniform in area: the squared radius is uniform between the bounds.
        let r = rng.range(r0 * r0, r1 * r1).sqrt();
        let a = rng.range(-PI, PI);
        let (x, y) = (centre.x + r * a.cos(), centre.y + r * a.sin());
        let (dx, dy) = (target.x - x, target.y - y);
        if dx.hypot(dy) < 1e-9 {
            // Standing on the entity it should face: no heading.
            return None;
        }
        let local = frame.inverse() * Point3::new(x, y, frame.translation.vector.z);
        let yaw = dy.atan2(dx) - yaw_of(&frame.rotation);

        let limits = robot.var_limits();
        let mut q = from.q.clone();
        q[first] = within(&limits[first], local.x)?;
        q[first + 1] = within(&limits[first + 1], local.y)?;
        q[first + 2] = angle_within(&limits[first + 2], yaw)?;
        Some(q)
    }
}

fn within(l: &VarLimit, v: f64) -> Option<f64> {
    l.contains(v).then_some(v)
}

/// The angle `v + 2πk` that lies within the limits, if any (wrapping variables always have
/// one).
fn angle_within(l: &VarLimit, v: f64) -> Option<f64> {
    if l.wraps {
        return Some(l.lo + (v - l.lo).rem_euclid(l.hi - l.lo));
    }
    // The representative nearest the range's lower end from above.
    let w = wrap_angle(v - l.lo) + l.lo;
    [w, w + TAU].into_iter().find(|c| l.contains(*c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Movable, Scene};
    use ctask_geom::{CollisionConfig, RobotBuilder, Shape, Vector3, World};
    use std::collections::BTreeSet;

    /// A mobile base (planar joint from a world link whose frame is turned and shifted, so
    /// that world and joint coordinates differ) carrying a one-joint arm, a table and a cup.
    fn mobile_scene() -> (Scene, GeoState) {
        let mut b = RobotBuilder::new("mobile");
        b.link("world").link("base").link("arm");
        b.geometry("base", Shape::cylinder(0.25, 0.1), Pose::identity());
        b.joint(
            "drive",
            JointKind::Planar,
            "world",
            "base",
            Pose::new(Vector3::new(0.5, -0.2, 0.0), Vector3::z() * 0.4),
            VarLimit::planar(4.0),
        );
        b.joint(
            "lift",
            JointKind::Prismatic {
                axis: Vector3::z_axis(),
            },
            "base",
            "arm",
            Pose::identity(),
            vec![VarLimit::new(0.0, 0.5)],
        );
        b.group("base", &["drive"]);
        let robot = b.build().expect("the test robot is well-formed");
        let mut fixed = World::new();
        fixed
            .add_object(
                "table",
                Shape::cuboid(0.4, 0.3, 0.02),
                World::WORLD,
                Pose::translation(2.0, 1.0, 0.7),
            )
            .expect("table");
        let scene = Scene {
            robot,
            fixed,
            movables: vec![Movable {
                name: "cup".into(),
                shape: Shape::cylinder(0.04, 0.05),
            }],
            regions: Vec::new(),
            collision: CollisionConfig::default(),
            max_step: 0.01,
            edge_cost: crate::EdgeCost::default(),
            hull_check: None,
        };
        let s = GeoState {
            q: vec![0.0, 0.0, 0.0, 0.3],
            objects: vec![Pose::translation(2.2, 0.9, 0.77)],
            held: vec![None],
            facts: BTreeSet::new(),
        };
        (scene, s)
    }

    #[test]
    fn base_poses_lie_on_the_ring_and_face_the_target() {
        let (scene, s) = mobile_scene();
        let table = scene.entity("table").expect("table");
        let cup = scene.entity("cup").expect("cup");
        let mut ring = RingSampler {
            around: table,
            facing: cup,
            radius: [0.6, 0.9],
        };
        let mut rng = SeededRng::new(5);
        let mut stats = Stats::default();
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        let base = scene.robot.link_by_name("base").expect("base");
        let mut radii = Vec::new();
        for _ in 0..200 {
            let q = ring
                .sample(&scene, &s, &[0, 1, 2], &mut rng, &mut stats)
                .expect("the ring lies within the limits");
            assert_eq!(q[3], 0.3, "the lift keeps its value");
            assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&q[2]));
            forward_kinematics(&scene.robot, &q, &mut links);
            let p = links[base.idx()];
            let d = (p.translation.vector - Vector3::new(2.0, 1.0, 0.0))
                .xy()
                .norm();
            assert!((0.6 - 1e-9..=0.9 + 1e-9).contains(&d), "{d}");
            radii.push(d);
            let heading = p.rotation * Vector3::x();
            let to_cup = (Vector3::new(2.2, 0.9, 0.0) - p.translation.vector).xy();
            let angle = heading.xy().angle(&to_cup);
            assert!(angle < 1e-6, "off by {angle}");
            assert!(heading.z.abs() < 1e-12);
            assert_eq!(
                scene.base_position(&GeoState { q, ..s.clone() }),
                p.translation.vector
            );
        }
        // Uniform in area: more than half the draws land in the outer half of the width
        // (the outer annulus 0.75..0.9 holds 55 % of the area).
        let outer = radii.iter().filter(|r| **r > 0.75).count();
        assert!(outer > 90 && outer < 140, "{outer}");
    }

    #[test]
    fn draws_beyond_the_limits_or_without_a_base_fail() {
        let (scene, s) = mobile_scene();
        let table = scene.entity("table").expect("table");
        let mut rng = SeededRng::new(1);
        let mut stats = Stats::default();
        // The ring reaches 10 m out; the base may move 4 m.
        let mut far = RingSampler {
            around: table,
            facing: table,
            radius: [9.0, 10.0],
        };
        assert!(
            far.sample(&scene, &s, &[0, 1, 2], &mut rng, &mut stats)
                .is_none()
        );
        let mut ring = RingSampler {
            around: table,
            facing: table,
            radius: [0.5, 0.6],
        };
        assert!(
            ring.sample(&scene, &s, &[3], &mut rng, &mut stats)
                .is_none()
        );
        assert!(
            ring.sample(&scene, &s, &[0, 1], &mut rng, &mut stats)
                .is_none()
        );
        // The base's own pose with the lift in the group too: the lift keeps its value.
        let q = ring
            .sample(&scene, &s, &[0, 1, 2, 3], &mut rng, &mut stats)
            .expect("in reach");
        assert_eq!(q[3], 0.3);
        let mut bad = RingSampler {
            radius: [0.6, 0.5],
            ..ring.clone()
        };
        assert!(
            bad.sample(&scene, &s, &[0, 1, 2], &mut rng, &mut stats)
                .is_none()
        );
    }

    #[test]
    fn angles_are_brought_into_their_limits() {
        assert_eq!(angle_within(&VarLimit::angle(), 0.5), Some(0.5));
        let w = angle_within(&VarLimit::angle(), 4.0).expect("wraps");
        assert!((w - (4.0 - TAU)).abs() < 1e-12);
        let l = VarLimit::new(0.0, 6.0);
        let w = angle_within(&l, -1.0).expect("one turn up");
        assert!((w - (TAU - 1.0)).abs() < 1e-12);
        assert_eq!(angle_within(&VarLimit::new(0.0, 1.0), -2.0), None);
    }
}
