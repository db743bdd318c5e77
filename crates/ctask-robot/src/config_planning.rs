//! Configuration planning (thesis §3.2.1): move one joint group from the state it is in to
//! a target configuration with a sampling-based motion planner, then shorten the path.
//! The other joints, the objects and the held objects stay as they are (held ones move
//! with the robot and are collision-checked as part of it).

use super::scene::{GeoState, Scene, Segment};
use ctask_core::actions::EdgeSolver;
use ctask_core::stats::Stats;
use ctask_index::rng::SeededRng;
use ctask_motion::{
    AnySpace, CBiRrt, CBiRrtConfig, Constraint, Planner, Prm, PrmConfig, Problem, RobotChecker,
    Rrt, RrtConfig, RrtConnect, RrtConnectConfig, SimplifyConfig, SpaceInfo, Termination,
    TsrConstraint, group_space, simplify,
};
use std::time::{Duration, Instant};

/// The primitive planners a configuration planning action may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MotionPlannerKind {
    /// Bidirectional RRT (RRT-Connect), the thesis' BiRRT.
    #[default]
    RrtConnect,
    Rrt,
    Prm,
    /// Constrained bidirectional RRT: RRT-Connect with stepwise extensions projected onto a
    /// path constraint (a TSR action's fixed coordinates); without one, RRT-Connect.
    CbiRrt,
    /// The straight line in configuration space, checked at the scene's resolution.
    Direct,
    /// A planner registered from Rust: [`MotionSettings::custom`] makes it.
    Custom,
}

impl MotionPlannerKind {
    pub fn by_name(name: &str) -> Option<Self> {
        match name {
            "birrt" | "rrt_connect" | "rrt-connect" | "rrtconnect" => Some(Self::RrtConnect),
            "rrt" => Some(Self::Rrt),
            "prm" => Some(Self::Prm),
            "direct" => Some(Self::Direct),
            "cbirrt" => Some(Self::CbiRrt),
            _ => None,
        }
    }

    fn planner(self) -> Option<Box<dyn Planner<AnySpace>>> {
        Some(match self {
            Self::RrtConnect => Box::new(RrtConnect::new(RrtConnectConfig::default())),
            Self::Rrt => Box::new(Rrt::new(RrtConfig::default())),
            Self::Prm => Box::new(Prm::new(PrmConfig::default())),
            Self::Direct | Self::CbiRrt | Self::Custom => return None,
        })
    }
}

/// How many planner iterations one second of a call's budget allows. A search must repeat
/// exactly with the same seed, so calls are bounded by iterations, not by the clock.
pub const ITERATIONS_PER_SECOND: f64 = 2000.0;

/// Makes a primitive planner registered from Rust, for one call.
pub type PlannerFactory = std::rc::Rc<dyn Fn() -> Box<dyn Planner<AnySpace>>>;

/// Planner choice and budget of one planning call.
#[derive(Clone)]
pub struct MotionSettings {
    pub planner: MotionPlannerKind,
    /// The budget of one call in seconds: `ITERATIONS_PER_SECOND` iterations per second, and
    /// four times as long as a time ceiling.
    pub budget_s: f64,
    pub simplify: bool,
    /// The search's own deadline: no call runs past it.
    pub deadline: Option<Instant>,
    /// The planner of [`MotionPlannerKind::Custom`].
    pub custom: Option<PlannerFactory>,
}

impl std::fmt::Debug for MotionSettings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MotionSettings")
            .field("planner", &self.planner)
            .field("budget_s", &self.budget_s)
            .field("simplify", &self.simplify)
            .field("custom", &self.custom.is_some())
            .finish()
    }
}

impl Default for MotionSettings {
    fn default() -> Self {
        MotionSettings {
            planner: MotionPlannerKind::RrtConnect,
            budget_s: 1.0,
            simplify: true,
            deadline: None,
            custom: None,
        }
    }
}

/// Plans `group` (its robot variables `vars`) to `target`.
#[derive(Clone, Debug)]
pub struct ConfigPlanning {
    pub group: String,
    pub vars: Vec<usize>,
    pub target: Vec<f64>,
    pub settings: MotionSettings,
}

/// A path constraint: the tool frame stays in this region along the whole motion.
#[derive(Clone, Debug)]
pub struct PathConstraint {
    pub tool: ctask_geom::ToolId,
    pub tsr: ctask_geom::Tsr,
    /// The coordinates (x, y, z, roll, pitch, yaw) it keeps; the others are open.
    pub held: [bool; 6],
}

impl PathConstraint {
    /// The held coordinates by name, for messages: `z, roll, pitch`.
    pub fn held_names(&self) -> String {
        const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
        let names: Vec<&str> = AXES
            .iter()
            .zip(self.held)
            .filter(|(_, h)| *h)
            .map(|(a, _)| *a)
            .collect();
        names.join(", ")
    }
}

/// How close to a path constraint a state must be to count as on it.
pub const CONSTRAINT_TOLERANCE: f64 = 1e-3;

/// Plans a group from `from` to `target`; the path lists the group's variables. A
/// `constraint` is honoured by the CBiRRT planner (and only by it).
#[allow(clippy::too_many_arguments)]
pub fn plan_group(
    scene: &Scene,
    from: &GeoState,
    vars: &[usize],
    target: &[f64],
    settings: &MotionSettings,
    constraint: Option<&PathConstraint>,
    rng: &mut SeededRng,
    stats: &mut Stats,
) -> Option<Vec<Vec<f64>>> {
    let t0 = Instant::now();
    let model = scene.collision_model(from).ok()?;
    let space = group_space(&scene.robot, vars, scene.max_step, scene.max_step).ok()?;
    let mut checker =
        RobotChecker::new(&scene.robot, &model, vars.to_vec(), from.q.clone()).ok()?;
    let mut si = SpaceInfo::new(&space, &mut checker);
    si.time_checks = true;
    let start: Vec<f64> = vars.iter().map(|v| from.q[*v]).collect();
    // A target past a joint's limits cannot be reached: say which joint, rather than let a
    // planner search for it.
    let limits = scene.robot.var_limits();
    for (v, x) in vars.iter().zip(target) {
        if let Some(l) = limits.get(*v)
            && !l.wraps
            && !(l.lo - 1e-9..=l.hi + 1e-9).contains(x)
        {
            let joint = &scene.robot.joint(scene.robot.var_joint(*v)).name;
            stats.failure(format!(
                "the target configuration is out of joint limits: `{joint}` at {x:.4} outside [{:.4}, {:.4}]",
                l.lo, l.hi
            ));
            stats.count("motion_calls", 1);
            stats.add_time("motion", t0.elapsed());
            return None;
        }
    }
    if !si.is_valid(&start) {
        // No planner can leave a state in collision; say so rather than search.
        stats.failure(match scene.collision_text(from) {
            Some(why) => format!("the motion starts in collision: {why}"),
            None => "the motion starts in collision".to_string(),
        });
        stats.count("motion_calls", 1);
        stats.count("motion_start_in_collision", 1);
        stats.add_time("motion", t0.elapsed());
        return None;
    }
    if settings.planner == MotionPlannerKind::Direct {
        // The straight line: valid or not, no search.
        let ok = si.is_valid(target) && si.check_motion(&start, target);
        if !ok {
            stats.failure("the straight line to the target is not collision-free");
        }
        stats.count("motion_calls", 1);
        stats.count("collision_checks", si.stats.validity_checks);
        stats.add_time("collision", si.stats.check_time);
        stats.add_time("motion", t0.elapsed());
        let path = ok.then(|| vec![start, target.to_vec()])?;
        return hull_checked(scene, from, vars, path, stats);
    }
    // The iteration cap makes a call repeat exactly with the same seed; the time limit is
    // a ceiling that only a much slower machine reaches.
    let mut ceiling = settings.budget_s * 4.0;
    if let Some(d) = settings.deadline {
        ceiling = ceiling.min(d.saturating_duration_since(Instant::now()).as_secs_f64());
    }
    let termination = Termination {
        max_iterations: Some((settings.budget_s * ITERATIONS_PER_SECOND).ceil().max(1.0) as u64),
        ..Termination::seconds(ceiling)
    };
    // The planner polls its termination between iterations; the space refuses every state
    // once the ceiling has passed, which bounds one iteration, and the simplification after
    // it, however slow a collision check is.
    si.set_deadline(Instant::now() + Duration::from_secs_f64(ceiling.clamp(0.0, 1e9)));
    let problem = Problem::single(start, target.to_vec());
    let mut held = constraint
        .filter(|_| settings.planner == MotionPlannerKind::CbiRrt)
        .map(|c| {
            TsrConstraint::new(
                &scene.robot,
                c.tool,
                vars.to_vec(),
                c.tsr.clone(),
                from.q.clone(),
                CONSTRAINT_TOLERANCE,
            )
        });
    let constrained = held.is_some();
    let held_names = constraint
        .map(PathConstraint::held_names)
        .unwrap_or_default();
    if let Some(c) = constraint.filter(|_| constrained) {
        // A path that keeps coordinates must start where they hold.
        let mut links = vec![ctask_geom::Pose::identity(); scene.robot.links().len()];
        ctask_geom::forward_kinematics(&scene.robot, &from.q, &mut links);
        let at = ctask_geom::tool_pose(&scene.robot, &links, c.tool);
        if c.tsr.distance(&at) > CONSTRAINT_TOLERANCE {
            // The held coordinate furthest out of its bounds.
            const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
            let off = c.tsr.displacement(&at);
            let worst = (0..6)
                .filter(|k| c.held[*k])
                .max_by(|a, b| off[*a].abs().total_cmp(&off[*b].abs()))
                .unwrap_or(0);
            stats.failure(format!(
                "the motion starts {:.4} outside the region's held `{}` (it keeps {held_names}), so it cannot keep it",
                off[worst].abs(),
                AXES[worst]
            ));
            stats.count("motion_calls", 1);
            stats.add_time("motion", t0.elapsed());
            return None;
        }
    }
    let custom = match (settings.planner, &settings.custom) {
        (MotionPlannerKind::Custom, Some(make)) => Some(make()),
        (MotionPlannerKind::Custom, None) => return None,
        _ => None,
    };
    let sol = match custom.or_else(|| settings.planner.planner()) {
        Some(mut planner) => planner.solve(&mut si, &problem, &termination, rng),
        None => {
            let c = held.as_mut().map(|c| c as &mut dyn Constraint);
            CBiRrt::new(CBiRrtConfig::default(), c).solve(&mut si, &problem, &termination, rng)
        }
    };
    if constrained {
        stats.count("constrained_motion_calls", 1);
    }
    stats.count("motion_calls", 1);
    let mut path = sol.path.clone();
    // Shortcuts would leave the constraint: a constrained path is kept as planned.
    if sol.solved() && settings.simplify && !constrained {
        simplify(&mut si, &mut path, &SimplifyConfig::default(), rng);
    }
    // The planner's statistics are a snapshot of `si.stats`, which simplification then
    // adds to: `si.stats` alone holds the whole call.
    stats.count("collision_checks", si.stats.validity_checks);
    stats.add_time("collision", si.stats.check_time);
    stats.add_time("motion", t0.elapsed());
    if !sol.solved() {
        stats.failure(if si.is_valid(target) {
            if constrained {
                format!(
                    "the motion planner found no path that keeps {held_names} of the region within its budget"
                )
            } else {
                "the motion planner found no path within its budget".to_string()
            }
        } else {
            let mut goal = from.clone();
            for (v, x) in vars.iter().zip(target) {
                goal.q[*v] = *x;
            }
            match scene.collision_text(&goal) {
                Some(why) => format!("the target configuration is in collision: {why}"),
                None => "the target configuration is not valid".to_string(),
            }
        });
        stats.count("motion_failures", 1);
        stats.add_time("motion_failed", t0.elapsed());
    }
    let path = sol.solved().then_some(path)?;
    hull_checked(scene, from, vars, path, stats)
}

/// `path` (of `vars`, from `from`) when it passes the scene's hull check, which a scene
/// planning on spheres has; otherwise a failed call whose reason names the contact, so the
/// search tries again rather than keep a motion through a mesh.
pub(crate) fn hull_checked(
    scene: &Scene,
    from: &GeoState,
    vars: &[usize],
    path: Vec<Vec<f64>>,
    stats: &mut Stats,
) -> Option<Vec<Vec<f64>>> {
    if scene.hull_check.is_none() {
        return Some(path);
    }
    let t0 = Instant::now();
    let checked = scene.hull_check_motion(from, vars, &path);
    stats.add_time("collision", t0.elapsed());
    match checked {
        Ok(()) => Some(path),
        Err(why) => {
            stats.failure(format!(
                "the motion planned on the spheres fails the hull check: {why}"
            ));
            stats.count("hull_check_failures", 1);
            None
        }
    }
}

impl EdgeSolver<Scene> for ConfigPlanning {
    fn solve(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        if self.target.len() != self.vars.len() {
            return None;
        }
        let path = plan_group(
            scene,
            from,
            &self.vars,
            &self.target,
            &self.settings,
            None,
            rng,
            stats,
        )?;
        Some(from.moved(&self.group, &self.vars, &self.target, path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::tests::{arm_scene, solve_once};

    #[test]
    fn plans_around_the_post_and_keeps_the_rest_of_the_state() {
        let (scene, start) = arm_scene();
        let mut solver = ConfigPlanning {
            group: "arm".into(),
            vars: vec![0, 1],
            target: vec![3.0, 0.0],
            settings: MotionSettings::default(),
        };
        let mut rng = SeededRng::new(1);
        let mut stats = Stats::default();
        let (to, seg) = solver
            .solve(&scene, &start, &mut rng, &mut stats)
            .expect("a path exists around the post");
        assert_eq!(to.q, vec![3.0, 0.0, 0.0]);
        assert_eq!(to.objects, start.objects);
        let Segment::Motion { path, vars, .. } = seg else {
            panic!("a motion segment")
        };
        assert_eq!(vars, vec![0, 1]);
        assert_eq!(path.first(), Some(&vec![0.0, 0.0]));
        assert_eq!(path.last(), Some(&vec![3.0, 0.0]));
        // Every waypoint is collision-free, and the straight swing would not have been.
        for w in &path {
            let mut s = start.clone();
            s.q[0] = w[0];
            s.q[1] = w[1];
            assert!(scene.valid(&s), "{w:?}");
        }
        assert!(stats.counters["collision_checks"] > 0);
    }

    #[test]
    fn a_path_the_hull_check_refuses_is_a_failed_call_that_says_why() {
        let (mut scene, start) = arm_scene();
        // The same arm with a first link a metre long: swinging from +x to -x passes it
        // through the post whatever the second joint does.
        scene.hull_check = Some(crate::scene::HullCheck {
            robot: crate::scene::tests::arm_robot(1.0),
            collision: scene.collision.clone(),
        });
        let mut solver = ConfigPlanning {
            group: "arm".into(),
            vars: vec![0, 1],
            target: vec![3.0, 0.0],
            settings: MotionSettings::default(),
        };
        let mut stats = Stats::default();
        let got = solver.solve(&scene, &start, &mut SeededRng::new(1), &mut stats);
        assert!(got.is_none(), "a path through the post on the hulls");
        assert_eq!(stats.counters["hull_check_failures"], 1);
        let action = ctask_core::action::ActionId(0);
        stats.attempt(action, false);
        let why = stats.reasons[&action].counts[0].0.clone();
        assert!(why.contains("fails the hull check"), "{why}");
        assert!(why.contains("link `l1` touches `post`"), "{why}");
        // A motion the hulls allow is accepted as planned.
        let mut short = ConfigPlanning {
            target: vec![0.3, 0.0],
            ..solver
        };
        assert!(solve_once(&mut short, &scene, &start, 1).is_some());
    }

    #[test]
    fn a_target_in_collision_fails_honestly() {
        let (scene, start) = arm_scene();
        let mut solver = ConfigPlanning {
            group: "arm".into(),
            vars: vec![0, 1],
            target: vec![std::f64::consts::FRAC_PI_2, 0.0],
            settings: MotionSettings {
                budget_s: 0.05,
                ..MotionSettings::default()
            },
        };
        assert!(solve_once(&mut solver, &scene, &start, 2).is_none());
    }
}
