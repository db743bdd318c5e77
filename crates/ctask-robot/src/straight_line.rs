//! A straight line of the tool frame (`approach` and `retreat`, as MoveIt Task Constructor's
//! MoveRelative): the tool moves a distance along a fixed direction, keeping its
//! orientation. The line is followed by damped least-squares IK steps a few millimetres
//! apart, each seeded by the configuration before it and allowed no restart, so the arm
//! moves continuously; each step is checked as a motion at the scene's resolution, with any
//! held object on its link. A step that leaves the line's tolerance, or that needs a large
//! joint jump (a singularity, a joint limit), ends the attempt: a straight line either
//! exists from this configuration or it does not, so the solver draws no random numbers.

use super::scene::{GeoState, Scene, Segment};
use ctask_core::actions::EdgeSolver;
use ctask_core::stats::Stats;
use ctask_geom::{IkConfig, Pose, ToolId, Vector3, forward_kinematics, solve_ik, tool_pose};
use ctask_index::rng::SeededRng;
use ctask_motion::{RobotChecker, SpaceInfo, group_space};
use std::time::Instant;

/// The distance along the line between two IK steps, in metres.
pub const LINE_STEP: f64 = 0.005;

/// The largest joint-space step (Euclidean norm over the group) between two IK steps: a
/// larger one means the arm would swing rather than slide.
pub const MAX_JOINT_JUMP: f64 = 0.15;

/// Moves the tool of `vars` by `distance` along `direction`.
#[derive(Clone, Debug)]
pub struct StraightLine {
    pub group: String,
    pub vars: Vec<usize>,
    pub tool: ToolId,
    /// A unit vector, in the frame the robot stands in or (`in_tool`) the tool frame at the
    /// start of the motion.
    pub direction: Vector3,
    pub distance: f64,
    pub in_tool: bool,
}

impl EdgeSolver<Scene> for StraightLine {
    fn solve(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        let t0 = Instant::now();
        let out = self.line(scene, from, rng, stats);
        stats.count("motion_calls", 1);
        stats.count("straight_line_calls", 1);
        if out.is_none() {
            stats.count("motion_failures", 1);
        }
        stats.add_time("motion", t0.elapsed());
        out
    }

    fn deterministic(&self) -> bool {
        true
    }
}

impl StraightLine {
    fn line(
        &self,
        scene: &Scene,
        from: &GeoState,
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        let robot = &scene.robot;
        if !(self.distance.is_finite() && self.distance > 0.0) || self.vars.is_empty() {
            return None;
        }
        let mut links = vec![Pose::identity(); robot.links().len()];
        forward_kinematics(robot, &from.q, &mut links);
        let start_pose = tool_pose(robot, &links, self.tool);
        let frame = if self.in_tool {
            start_pose.rotation
        } else {
            robot.base_pose.rotation
        };
        let dir = frame * self.direction.normalize();
        let model = scene.collision_model(from).ok()?;
        let space = group_space(robot, &self.vars, scene.max_step, scene.max_step).ok()?;
        let mut checker =
            RobotChecker::new(robot, &model, self.vars.clone(), from.q.clone()).ok()?;
        let mut si = SpaceInfo::new(&space, &mut checker);
        si.time_checks = true;
        // No restart: a solution from elsewhere in configuration space would not be a
        // continuation of the line.
        let ik = IkConfig {
            restarts: 0,
            max_step: MAX_JOINT_JUMP,
            ..IkConfig::default()
        };
        let n = ((self.distance / LINE_STEP).ceil() as usize).max(1);
        let mut q = from.q.clone();
        let mut prev: Vec<f64> = self.vars.iter().map(|v| q[*v]).collect();
        let mut path = vec![prev.clone()];
        let mut ok = si.is_valid(&prev);
        for k in 1..=n {
            if !ok {
                break;
            }
            let along = self.distance * k as f64 / n as f64;
            let mut target = start_pose;
            target.translation.vector += dir * along;
            stats.count("ik_calls", 1);
            let Ok(sol) = solve_ik(robot, self.tool, &self.vars, &target, &q, &ik, rng) else {
                ok = false;
                break;
            };
            let next: Vec<f64> = self.vars.iter().map(|v| sol.q[*v]).collect();
            let jump = prev
                .iter()
                .zip(&next)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            ok = jump <= MAX_JOINT_JUMP && si.is_valid(&next) && si.check_motion(&prev, &next);
            q = sol.q;
            path.push(next.clone());
            prev = next;
        }
        stats.count("collision_checks", si.stats.validity_checks);
        stats.add_time("collision", si.stats.check_time);
        if !ok {
            return None;
        }
        let path = crate::config_planning::hull_checked(scene, from, &self.vars, path, stats)?;
        let end: Vec<f64> = self.vars.iter().map(|v| q[*v]).collect();
        Some(from.moved(&self.group, &self.vars, &end, path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ctask_geom::{CollisionConfig, JointKind, RobotBuilder, Shape, VarLimit, World};
    use std::collections::BTreeSet;

    /// A gantry: three prismatic joints move a small box tool in x, y and z; a wall stands
    /// across x = 0.5 when `wall`.
    fn gantry(wall: bool) -> (Scene, GeoState) {
        let mut b = RobotBuilder::new("gantry");
        b.link("base").link("lx").link("ly").link("lz");
        let slide = |v: Vector3| JointKind::Prismatic {
            axis: nalgebra::Unit::new_normalize(v),
        };
        let lim = || vec![VarLimit::new(-1.0, 1.0)];
        b.joint(
            "x",
            slide(Vector3::x()),
            "base",
            "lx",
            Pose::identity(),
            lim(),
        );
        b.joint(
            "y",
            slide(Vector3::y()),
            "lx",
            "ly",
            Pose::identity(),
            lim(),
        );
        b.joint(
            "z",
            slide(Vector3::z()),
            "ly",
            "lz",
            Pose::identity(),
            lim(),
        );
        b.geometry(
            "lz",
            Shape::Box {
                half_extents: Vector3::new(0.02, 0.02, 0.02),
            },
            Pose::identity(),
        );
        b.tool("tcp", "lz", Pose::identity());
        b.group("arm", &["x", "y", "z"]);
        let robot = b.build().expect("the gantry is well-formed");
        let mut fixed = World::new();
        if wall {
            fixed
                .add_object(
                    "wall",
                    Shape::Box {
                        half_extents: Vector3::new(0.01, 1.0, 1.0),
                    },
                    World::WORLD,
                    Pose::translation(0.5, 0.0, 0.0),
                )
                .expect("wall");
        }
        let scene = Scene {
            robot,
            fixed,
            movables: Vec::new(),
            regions: Vec::new(),
            collision: CollisionConfig::default(),
            max_step: 0.01,
            edge_cost: crate::EdgeCost::default(),
            hull_check: None,
        };
        let start = GeoState {
            q: vec![0.3, 0.1, 0.2],
            objects: Vec::new(),
            held: Vec::new(),
            facts: BTreeSet::new(),
        };
        (scene, start)
    }

    fn line(distance: f64) -> StraightLine {
        StraightLine {
            group: "arm".into(),
            vars: vec![0, 1, 2],
            tool: ToolId::from_idx(0),
            direction: Vector3::x(),
            distance,
            in_tool: false,
        }
    }

    fn run(mut l: StraightLine, scene: &Scene, start: &GeoState) -> Option<(GeoState, Segment)> {
        l.solve(scene, start, &mut SeededRng::new(0), &mut Stats::default())
    }

    #[test]
    fn the_tool_moves_along_the_line_in_small_steps() {
        let (scene, start) = gantry(false);
        let (to, seg) = run(line(0.3), &scene, &start).expect("a free line");
        assert!((to.q[0] - 0.6).abs() < 1e-3, "{:?}", to.q);
        assert!((to.q[1] - 0.1).abs() < 1e-3 && (to.q[2] - 0.2).abs() < 1e-3);
        let Segment::Motion { path, vars, .. } = seg else {
            panic!("a motion segment")
        };
        assert_eq!(vars, vec![0, 1, 2]);
        assert_eq!(path.len(), 61);
        for w in &path {
            assert!(
                (w[1] - 0.1).abs() < 1e-3 && (w[2] - 0.2).abs() < 1e-3,
                "{w:?}"
            );
        }
    }

    #[test]
    fn a_line_through_a_wall_or_out_of_reach_fails() {
        let (scene, start) = gantry(true);
        assert!(run(line(0.3), &scene, &start).is_none());
        assert!(
            run(line(0.1), &scene, &start).is_some(),
            "short of the wall"
        );
        let (scene, start) = gantry(false);
        assert!(
            run(line(2.0), &scene, &start).is_none(),
            "past the joint limit"
        );
    }
}
