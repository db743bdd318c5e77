//! The `grasps` sampler: tool poses that grasp an object where it stands in the start state,
//! from the side or from the top, reached by IK.
//!
//! The tool frame's z axis is the approach direction and the hand closes along its y axis.
//! A side grasp puts the tool at the object's centre (a wide object: at its rim, [`SIDE_GRIP_DEPTH`]
//! inside its outline) with z horizontal, pointing at the
//! object's vertical axis from an azimuth drawn uniformly, y horizontal too (so x points
//! down). A top grasp puts the tool on the object's vertical axis, [`top_grasp_depth`] below
//! its top, with z pointing down and a yaw about the vertical drawn uniformly.

use crate::extent::{Side, extent_along, face, horizontal_radius};
use crate::sampler::{GoalSampler, ik_to};
use crate::scene::{GeoState, Scene};
use ctask_core::stats::Stats;
use ctask_geom::{IkConfig, Pose, Shape, ToolId, Vector3};
use ctask_index::rng::SeededRng;
use nalgebra::{Translation3, UnitQuaternion};
use std::f64::consts::{FRAC_PI_2, PI};

/// Which grasps to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Approach {
    Side,
    Top,
    /// Side or top with equal odds, per draw.
    #[default]
    Any,
}

impl Approach {
    /// The approach for `side`, `top` or `any` (the words of the `approach:` option).
    pub fn by_name(name: &str) -> Option<Self> {
        match name {
            "side" => Some(Approach::Side),
            "top" => Some(Approach::Top),
            "any" => Some(Approach::Any),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Approach::Side => "side",
            Approach::Top => "top",
            Approach::Any => "any",
        }
    }
}

/// Goal configurations of the group that grasp movable object `object` with the tool.
/// A held object is not grasped again (every draw fails).
#[derive(Clone, Debug)]
pub struct GraspSampler {
    pub tool: ToolId,
    pub object: usize,
    pub approach: Approach,
    pub ik: IkConfig,
}

/// How far past an object's outline, towards its vertical axis, a side grasp reaches.
pub const SIDE_GRIP_DEPTH: f64 = 0.04;

/// How far below an object's top a top grasp closes: a quarter of the object's height, at
/// most 2 cm.
pub fn top_grasp_depth(shape: &Shape, pose: &Pose) -> f64 {
    let [lo, hi] = extent_along(shape, pose, &Vector3::z());
    (0.25 * (hi - lo)).min(0.02)
}

/// The tool pose of a side grasp at `centre` whose approach direction has azimuth `azimuth`.
pub fn side_grasp(centre: &Vector3, azimuth: f64) -> Pose {
    // A quarter turn about y takes the tool's z to the world's x (and its x to the world's
    // -z); the azimuth then turns the approach about the vertical.
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), azimuth)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), FRAC_PI_2);
    Pose::from_parts(Translation3::from(*centre), rotation)
}

/// The tool pose of a top grasp at `point`, pointing down, turned by `yaw` about the vertical.
pub fn top_grasp(point: &Vector3, yaw: f64) -> Pose {
    // A half turn about x points the tool's z down.
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI);
    Pose::from_parts(Translation3::from(*point), rotation)
}

impl GoalSampler for GraspSampler {
    fn sample(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        vars: &[usize],
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<Vec<f64>> {
        if from.held.get(self.object)?.is_some() {
            return None;
        }
        let shape = &scene.movables.get(self.object)?.shape;
        let pose = *from.objects.get(self.object)?;
        let side = match self.approach {
            Approach::Side => true,
            Approach::Top => false,
            Approach::Any => rng.below(2) == 0,
        };
        let angle = rng.range(-PI, PI);
        let target = if side {
            // A wide object is held at its rim: the fingers reach at most SIDE_GRIP_DEPTH
            // past its outline towards the axis (a glass is held at its axis).
            let radius = horizontal_radius(shape, &pose.rotation);
            let back = (radius - SIDE_GRIP_DEPTH).max(0.0);
            let approach = Vector3::new(angle.cos(), angle.sin(), 0.0);
            side_grasp(&(pose.translation.vector - approach * back), angle)
        } else {
            let top = face(shape, &pose, Side::Top).frame.translation.vector;
            let depth = top_grasp_depth(shape, &pose);
            top_grasp(&(top - Vector3::z() * depth), angle)
        };
        ik_to(scene, self.tool, vars, &target, from, &self.ik, rng, stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::tests::arm6_scene;
    use crate::scene::Held;
    use ctask_geom::{forward_kinematics, tool_pose};

    fn tool_at(scene: &Scene, q: &[f64], tool: ToolId) -> Pose {
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        forward_kinematics(&scene.robot, q, &mut links);
        tool_pose(&scene.robot, &links, tool)
    }

    fn draws(approach: Approach, object: usize, n: usize) -> Vec<(Pose, Vec<f64>)> {
        let (scene, s) = arm6_scene();
        let tool = scene.robot.tool_by_name("tcp").expect("tcp");
        let mut sampler = GraspSampler {
            tool,
            object,
            approach,
            ik: IkConfig::default(),
        };
        let mut rng = SeededRng::new(11);
        let mut stats = Stats::default();
        let vars: Vec<usize> = (0..6).collect();
        let out: Vec<(Pose, Vec<f64>)> = (0..n)
            .filter_map(|_| sampler.sample(&scene, &s, &vars, &mut rng, &mut stats))
            .map(|q| (tool_at(&scene, &q, tool), q))
            .collect();
        assert_eq!(stats.counters["ik_calls"], n as u64);
        out
    }

    #[test]
    fn side_grasps_hold_the_centre_with_a_horizontal_approach() {
        let (scene, s) = arm6_scene();
        let centre = s.objects[0].translation.vector;
        let got = draws(Approach::Side, 0, 12);
        assert!(got.len() >= 6, "{} of 12 draws reached", got.len());
        for (p, q) in &got {
            assert!((p.translation.vector - centre).norm() < 1e-3, "{p:?}");
            let z = p.rotation * Vector3::z();
            let y = p.rotation * Vector3::y();
            assert!(z.z.abs() < 2e-3 && y.z.abs() < 2e-3, "{z} {y}");
            assert_eq!(q[6], s.q[6], "the finger is not in the group");
        }
        assert!(scene.movables[0].name == "bottle");
    }

    #[test]
    fn top_grasps_point_down_into_the_top() {
        let (_, s) = arm6_scene();
        // The box (1) is 4 cm tall: a top grasp closes 1 cm under its top at z 0.26.
        let c = s.objects[1].translation.vector;
        let got = draws(Approach::Top, 1, 12);
        assert!(got.len() >= 6, "{} of 12 draws reached", got.len());
        for (p, _) in &got {
            let expected = Vector3::new(c.x, c.y, 0.25);
            assert!((p.translation.vector - expected).norm() < 1e-3, "{p:?}");
            let z = p.rotation * Vector3::z();
            assert!((z + Vector3::z()).norm() < 2e-3, "{z}");
        }
    }

    #[test]
    fn any_mixes_both_and_held_objects_are_refused() {
        let got = draws(Approach::Any, 0, 16);
        let side = got
            .iter()
            .filter(|(p, _)| (p.rotation * Vector3::z()).z.abs() < 0.1)
            .count();
        assert!(side > 0 && side < got.len(), "{side} side of {}", got.len());
        let (scene, mut s) = arm6_scene();
        s.held[0] = Some(Held {
            link: scene.robot.root(),
            rel: Pose::identity(),
        });
        let mut sampler = GraspSampler {
            tool: scene.robot.tool_by_name("tcp").expect("tcp"),
            object: 0,
            approach: Approach::Side,
            ik: IkConfig::default(),
        };
        let vars: Vec<usize> = (0..6).collect();
        let (mut rng, mut stats) = (SeededRng::new(0), Stats::default());
        assert!(
            sampler
                .sample(&scene, &s, &vars, &mut rng, &mut stats)
                .is_none()
        );
        sampler.object = 9;
        assert!(
            sampler
                .sample(&scene, &s, &vars, &mut rng, &mut stats)
                .is_none()
        );
        for a in [Approach::Side, Approach::Top, Approach::Any] {
            assert_eq!(Approach::by_name(a.name()), Some(a));
        }
    }

    #[test]
    fn grasp_frames_follow_the_convention() {
        let p = side_grasp(&Vector3::zeros(), FRAC_PI_2);
        assert!((p.rotation * Vector3::z() - Vector3::y()).norm() < 1e-12);
        assert!((p.rotation * Vector3::x() + Vector3::z()).norm() < 1e-12);
        let p = top_grasp(&Vector3::zeros(), 0.0);
        assert!((p.rotation * Vector3::z() + Vector3::z()).norm() < 1e-12);
        assert!((p.rotation * Vector3::x() - Vector3::x()).norm() < 1e-12);
    }
}
