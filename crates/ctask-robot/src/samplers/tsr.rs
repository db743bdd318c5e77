//! The Task Space Region sampler (thesis §3.2.2–3.2.4): a tool pose drawn from a region
//! placed in the start state's geometry, reached by IK. The pose action is a region of one
//! pose, the sampled pose set a region free in some coordinates. While the tool's link holds
//! an object, the region is the held object's (a place region describes where the object
//! goes); the tool's target follows from the grasp.

use crate::config_planning::PathConstraint;
use crate::reach::PoseRegion;
use crate::sampler::{GoalSampler, ik_to};
use crate::scene::{GeoState, Scene};
use ctask_core::stats::Stats;
use ctask_geom::{IkConfig, ToolId, project_to_tsr};
use ctask_index::rng::SeededRng;

/// Goal configurations whose tool frame lies in a pose region.
#[derive(Clone, Debug)]
pub struct TsrSampler {
    pub tool: ToolId,
    pub region: PoseRegion,
    pub ik: IkConfig,
    /// The coordinates (x, y, z, roll, pitch, yaw) the region keeps along the whole motion
    /// (`tsr … hold`); the others constrain only its end.
    pub hold: [bool; 6],
}

/// How close to the region a projected tool pose must come (metres and radians mixed, as in
/// [`ctask_geom::Tsr::distance`]).
const PROJECTION_TOLERANCE: f64 = 1e-4;

impl TsrSampler {
    /// The region of the tool frame in state `from`: the region itself, or, while the
    /// tool's link holds an object, the region of the object carried over to the tool.
    fn tool_region(&self, scene: &Scene, from: &GeoState) -> Option<ctask_geom::Tsr> {
        let mut tsr = self.region.tsr(scene, from)?;
        let tool = scene.robot.tool(self.tool);
        if let Some(h) = from.held.iter().flatten().find(|h| h.link == tool.link) {
            // object = link · rel and tool = link · offset, so tool = object · rel⁻¹ · offset.
            tsr.offset = tsr.offset * h.rel.inverse() * tool.offset;
        }
        Some(tsr)
    }
}

/// Bounds of a path constraint on the coordinates a region leaves open (wide enough to be
/// no constraint; pitch stays within the range roll-pitch-yaw can describe).
const OPEN: [[f64; 2]; 6] = [
    [-1.0e3, 1.0e3],
    [-1.0e3, 1.0e3],
    [-1.0e3, 1.0e3],
    [-std::f64::consts::PI, std::f64::consts::PI],
    [-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2],
    [-std::f64::consts::PI, std::f64::consts::PI],
];

impl GoalSampler for TsrSampler {
    /// The region's fixed coordinates (bounds of zero width), held along the path when the
    /// start configuration already satisfies them: a plate slid across a table keeps its
    /// height and stays flat. A start off that manifold has no constraint.
    /// Only the coordinates the file holds constrain the path, at their bounds; a region
    /// without `hold` constrains only where the motion ends, even if the tool (or the held
    /// object) already lies in it where the motion starts.
    fn path_constraint(&self, scene: &Scene, from: &GeoState) -> Option<PathConstraint> {
        if !self.hold.contains(&true) {
            return None;
        }
        let mut tsr = self.tool_region(scene, from)?;
        for (k, b) in tsr.bounds.iter_mut().enumerate() {
            if !self.hold[k] {
                *b = OPEN[k];
            }
        }
        Some(PathConstraint {
            tool: self.tool,
            tsr,
            held: self.hold,
        })
    }

    fn sample(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        vars: &[usize],
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<Vec<f64>> {
        let tsr = self.tool_region(scene, from)?;
        // Exact IK to a pose drawn from the region suits arms with enough joints; an arm
        // that cannot match every drawn pose instead moves from a random configuration of
        // its group until its tool lies in the region.
        let pose = tsr.sample(rng);
        if let Some(q) = ik_to(scene, self.tool, vars, &pose, from, &self.ik, rng, stats) {
            return Some(q);
        }
        let limits = scene.robot.var_limits();
        let mut q = from.q.clone();
        for v in vars {
            let l = limits.get(*v)?;
            q[*v] = rng.range(l.lo, l.hi);
        }
        let d = project_to_tsr(
            &scene.robot,
            self.tool,
            vars,
            &tsr,
            &mut q,
            PROJECTION_TOLERANCE,
            &self.ik,
        )?;
        (d <= PROJECTION_TOLERANCE).then_some(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config_planning::{
        CONSTRAINT_TOLERANCE, MotionPlannerKind, MotionSettings, plan_group,
    };
    use crate::reach::FrameRef;
    use crate::scene::tests::arm_scene;
    use ctask_geom::Pose;

    /// A region at tool height `z`, free in x and y (within a metre) and in yaw, holding
    /// the coordinates `hold` along the way.
    fn sampler(scene: &Scene, z: f64, hold: [bool; 6]) -> TsrSampler {
        TsrSampler {
            tool: scene.robot.tool_by_name("tcp").expect("tcp"),
            region: PoseRegion {
                frame: FrameRef::World(Pose::identity()),
                offset: Pose::identity(),
                bounds: [
                    [-1.0, 1.0],
                    [-1.0, 1.0],
                    [z, z],
                    [0.0, 0.0],
                    [0.0, 0.0],
                    [-3.1, 3.1],
                ],
            },
            ik: crate::sampler::sampler_ik(),
            hold,
        }
    }

    const Z_FLAT: [bool; 6] = [false, false, true, true, true, false];

    #[test]
    fn only_the_held_coordinates_constrain_the_path() {
        // The planar arm's tool always moves at height 0.5, flat.
        let (scene, start) = arm_scene();
        // The start lies in the region, but a region without `hold` constrains its end only.
        assert!(
            sampler(&scene, 0.5, [false; 6])
                .path_constraint(&scene, &start)
                .is_none()
        );
        let on = sampler(&scene, 0.5, Z_FLAT).path_constraint(&scene, &start);
        let c = on.expect("z, roll and pitch are held");
        // Only the held coordinates constrain: x and y are open.
        assert!(c.tsr.bounds[0][1] - c.tsr.bounds[0][0] > 100.0);
        assert_eq!(c.tsr.bounds[2], [0.5, 0.5]);
        // CBiRRT plans around the post holding the constraint at every waypoint.
        let settings = MotionSettings {
            planner: MotionPlannerKind::CbiRrt,
            ..MotionSettings::default()
        };
        let mut stats = Stats::default();
        let path = plan_group(
            &scene,
            &start,
            &[0, 1],
            &[3.0, 0.0],
            &settings,
            Some(&c),
            &mut SeededRng::new(3),
            &mut stats,
        )
        .expect("a constrained path exists");
        assert_eq!(stats.counters["constrained_motion_calls"], 1);
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        for w in &path {
            let mut q = start.q.clone();
            q[0] = w[0];
            q[1] = w[1];
            ctask_geom::forward_kinematics(&scene.robot, &q, &mut links);
            let tool = ctask_geom::tool_pose(&scene.robot, &links, c.tool);
            assert!(c.tsr.distance(&tool) <= CONSTRAINT_TOLERANCE, "{w:?}");
        }
    }
}
