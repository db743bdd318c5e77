//! The shared motion benchmark suite (`motion-anchor-suite/1`, see
//! `../shared/benchmarks/motion/README.md`) built on ctask-geom's robot and collision model,
//! so that the benchmark measures the real geometry stack: planar arms are chains of thin
//! cuboids (z half extent 0.5), the SE(2) body is a cuboid on a planar joint, the spatial arm
//! is a revolute chain of capsules, and obstacles are boxes.

use crate::robot_checker::{RobotChecker, group_space};
use crate::space::AnySpace;
use ctask_geom::{
    CollisionConfig, CollisionModel, JointKind, LinkId, PlanarChain, Point3, Pose, Robot,
    RobotBuilder, Shape, VarLimit, Vector3, World,
};
use nalgebra::Unit;
use serde::Deserialize;
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    PlanarArm,
    Se2Rigid,
    SpatialArm,
}

/// One problem of the suite, ready to plan.
#[derive(Debug)]
pub struct SuiteProblem {
    pub id: String,
    pub kind: Kind,
    pub robot: Robot,
    pub model: CollisionModel,
    pub space: AnySpace,
    /// The robot variables the planning state holds (all of them here).
    pub vars: Vec<usize>,
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
    /// RRT-Connect's and RRT's extension range, as written in the suite.
    pub range: f64,
    pub time_limit_s: f64,
}

impl SuiteProblem {
    pub fn checker(&self) -> RobotChecker<'_> {
        RobotChecker::new(
            &self.robot,
            &self.model,
            self.vars.clone(),
            self.robot.neutral(),
        )
        .expect("the suite builds the checker's variables from the same robot")
    }
}

#[derive(Debug)]
pub enum SuiteError {
    /// Not JSON, or JSON of the wrong shape; the message carries line and column.
    Json(serde_json::Error),
    Format(String),
    Problem {
        id: String,
        message: String,
    },
}

impl fmt::Display for SuiteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SuiteError::Json(e) => write!(f, "invalid problem file: {e}"),
            SuiteError::Format(m) => write!(f, "invalid problem file: {m}"),
            SuiteError::Problem { id, message } => write!(f, "problem `{id}`: {message}"),
        }
    }
}

impl std::error::Error for SuiteError {}

#[derive(Deserialize)]
struct RawFile {
    format: String,
    problems: Vec<RawProblem>,
}

#[derive(Deserialize)]
struct RawBox {
    min: Vec<f64>,
    max: Vec<f64>,
}

#[derive(Deserialize)]
struct RawMotionCheck {
    max_step: Option<f64>,
    max_step_xy: Option<f64>,
    max_step_theta: Option<f64>,
}

#[derive(Deserialize)]
struct RawArm {
    n_links: usize,
    link_length: f64,
    link_width: f64,
    base: [f64; 2],
    self_collision_min_index_gap: usize,
}

#[derive(Deserialize)]
struct RawRigid {
    half_extents: [f64; 2],
}

#[derive(Deserialize)]
struct RawJoint {
    origin: [f64; 3],
    axis: [f64; 3],
}

#[derive(Deserialize)]
struct RawCapsule {
    frame: usize,
    a: [f64; 3],
    b: [f64; 3],
    radius: f64,
}

#[derive(Deserialize)]
struct RawChain {
    joints: Vec<RawJoint>,
    capsules: Vec<RawCapsule>,
    self_collision_pairs: Vec<[usize; 2]>,
}

#[derive(Deserialize)]
struct RawProblem {
    id: String,
    kind: String,
    limits: Vec<[f64; 2]>,
    start: Vec<f64>,
    goal: Vec<f64>,
    obstacles: Vec<RawBox>,
    motion_check: RawMotionCheck,
    planner_range: f64,
    time_limit_s: f64,
    arm: Option<RawArm>,
    robot: Option<RawRigid>,
    chain: Option<RawChain>,
}

/// Parses and builds every problem of a suite file.
pub fn parse_suite(text: &str) -> Result<Vec<SuiteProblem>, SuiteError> {
    let raw: RawFile = serde_json::from_str(text).map_err(SuiteError::Json)?;
    if raw.format != "motion-anchor-suite/1" {
        return Err(SuiteError::Format(format!(
            "format `{}` is not `motion-anchor-suite/1`",
            raw.format
        )));
    }
    raw.problems.into_iter().map(build).collect()
}

fn obstacle_world(id: &str, boxes: &[RawBox], planar: bool) -> Result<World, SuiteError> {
    let err = |message: String| SuiteError::Problem {
        id: id.to_string(),
        message,
    };
    let mut w = World::new();
    let dim = if planar { 2 } else { 3 };
    for (i, b) in boxes.iter().enumerate() {
        if b.min.len() != dim || b.max.len() != dim {
            return Err(err(format!("obstacle {i} needs {dim}-D min and max")));
        }
        let mut lo = [0.0, 0.0, -0.5];
        let mut hi = [0.0, 0.0, 0.5];
        lo[..dim].copy_from_slice(&b.min);
        hi[..dim].copy_from_slice(&b.max);
        let half = Vector3::new(
            0.5 * (hi[0] - lo[0]),
            0.5 * (hi[1] - lo[1]),
            0.5 * (hi[2] - lo[2]),
        );
        let c = Pose::translation(
            0.5 * (hi[0] + lo[0]),
            0.5 * (hi[1] + lo[1]),
            0.5 * (hi[2] + lo[2]),
        );
        w.add_object(
            format!("obstacle{i}"),
            Shape::Box { half_extents: half },
            World::WORLD,
            c,
        )
        .map_err(|e| err(e.to_string()))?;
    }
    Ok(w)
}

fn build(p: RawProblem) -> Result<SuiteProblem, SuiteError> {
    let id = p.id.clone();
    let err = |message: String| SuiteError::Problem {
        id: id.clone(),
        message,
    };
    let dim = p.limits.len();
    if p.start.len() != dim || p.goal.len() != dim {
        return Err(err(format!(
            "start and goal need {dim} values, one per limit"
        )));
    }
    let limits: Vec<VarLimit> = p.limits.iter().map(|l| VarLimit::new(l[0], l[1])).collect();
    let mc = &p.motion_check;
    let need =
        |v: Option<f64>, name: &str| v.ok_or_else(|| err(format!("motion_check needs `{name}`")));
    let (kind, robot, world, config, space_steps) = match p.kind.as_str() {
        "planar_arm" => {
            let a = p
                .arm
                .as_ref()
                .ok_or_else(|| err("kind planar_arm needs `arm`".into()))?;
            if a.n_links != dim {
                return Err(err(format!("{} links but {dim} limits", a.n_links)));
            }
            let mut b = RobotBuilder::new(id.clone());
            b.link("base");
            let links = b.planar_chain(&PlanarChain {
                link: "link",
                joint: "joint",
                parent: "base",
                origin: Pose::translation(a.base[0], a.base[1], 0.0),
                spacing: a.link_length,
                limits: limits.clone(),
            });
            for name in links {
                b.geometry(
                    &name,
                    Shape::cuboid(0.5 * a.link_length, 0.5 * a.link_width, 0.5),
                    Pose::translation(0.5 * a.link_length, 0.0, 0.0),
                );
            }
            let robot = b.build().map_err(|e| err(e.to_string()))?;
            // Links i and j (robot links i + 1, j + 1) with j - i >= g collide; 0 turns
            // self-collision off.
            let g = a.self_collision_min_index_gap;
            let mut pairs = Vec::new();
            if g > 0 {
                for i in 0..a.n_links {
                    for j in i + g..a.n_links {
                        pairs.push((LinkId::from_idx(i + 1), LinkId::from_idx(j + 1)));
                    }
                }
            }
            let world = obstacle_world(&id, &p.obstacles, true)?;
            let step = need(mc.max_step, "max_step")?;
            (
                Kind::PlanarArm,
                robot,
                world,
                CollisionConfig { self_pairs: pairs },
                (step, step),
            )
        }
        "se2_rigid" => {
            let r = p
                .robot
                .as_ref()
                .ok_or_else(|| err("kind se2_rigid needs `robot`".into()))?;
            if dim != 3 {
                return Err(err("an SE(2) problem has three limits (x, y, theta)".into()));
            }
            let mut b = RobotBuilder::new(id.clone());
            b.link("world").link("body");
            b.geometry(
                "body",
                Shape::cuboid(r.half_extents[0], r.half_extents[1], 0.5),
                Pose::identity(),
            );
            b.joint(
                "base",
                JointKind::Planar,
                "world",
                "body",
                Pose::identity(),
                vec![limits[0], limits[1], VarLimit::angle()],
            );
            let robot = b.build().map_err(|e| err(e.to_string()))?;
            let world = obstacle_world(&id, &p.obstacles, true)?;
            let steps = (
                need(mc.max_step_xy, "max_step_xy")?,
                need(mc.max_step_theta, "max_step_theta")?,
            );
            (
                Kind::Se2Rigid,
                robot,
                world,
                CollisionConfig::default(),
                steps,
            )
        }
        "spatial_arm" => {
            let c = p
                .chain
                .as_ref()
                .ok_or_else(|| err("kind spatial_arm needs `chain`".into()))?;
            if c.joints.len() != dim {
                return Err(err(format!("{} joints but {dim} limits", c.joints.len())));
            }
            let mut b = RobotBuilder::new(id.clone());
            b.link("base");
            for (k, j) in c.joints.iter().enumerate() {
                let name = format!("link{k}");
                b.link(name.clone());
                let axis = Unit::try_new(Vector3::from(j.axis), 1e-12)
                    .filter(|a| a.iter().all(|v| v.is_finite()))
                    .ok_or_else(|| err(format!("joint {k} has a zero axis")))?;
                let parent = if k == 0 {
                    "base".to_string()
                } else {
                    format!("link{}", k - 1)
                };
                b.joint(
                    format!("joint{k}"),
                    JointKind::Revolute { axis },
                    &parent,
                    &name,
                    Pose::translation(j.origin[0], j.origin[1], j.origin[2]),
                    vec![limits[k]],
                );
            }
            for (i, cap) in c.capsules.iter().enumerate() {
                if cap.frame >= dim {
                    return Err(err(format!(
                        "capsule {i} is on frame {} of {dim}",
                        cap.frame
                    )));
                }
                b.geometry(
                    &format!("link{}", cap.frame),
                    Shape::capsule(Point3::from(cap.a), Point3::from(cap.b), cap.radius),
                    Pose::identity(),
                );
            }
            let robot = b.build().map_err(|e| err(e.to_string()))?;
            // Self pairs are listed per capsule; collision pairs are per link. They agree when
            // every capsule pair of a listed link pair is listed too, which is checked here.
            let frame = |i: usize| c.capsules.get(i).map(|c| c.frame);
            let mut link_pairs = Vec::new();
            for &[a, b2] in &c.self_collision_pairs {
                let (fa, fb) = frame(a)
                    .zip(frame(b2))
                    .ok_or_else(|| err(format!("self pair ({a}, {b2}) names no capsule")))?;
                if fa == fb {
                    return Err(err(format!("self pair ({a}, {b2}) is on one link")));
                }
                let lp = (
                    LinkId::from_idx(fa.min(fb) + 1),
                    LinkId::from_idx(fa.max(fb) + 1),
                );
                if !link_pairs.contains(&lp) {
                    link_pairs.push(lp);
                }
            }
            for &(la, lb) in &link_pairs {
                for (i, ci) in c.capsules.iter().enumerate() {
                    for (j, cj) in c.capsules.iter().enumerate() {
                        if ci.frame + 1 == la.idx()
                            && cj.frame + 1 == lb.idx()
                            && !c
                                .self_collision_pairs
                                .iter()
                                .any(|p| *p == [i, j] || *p == [j, i])
                        {
                            return Err(err(format!(
                                "self pairs must cover whole links: ({i}, {j}) is missing"
                            )));
                        }
                    }
                }
            }
            let world = obstacle_world(&id, &p.obstacles, false)?;
            let step = need(mc.max_step, "max_step")?;
            (
                Kind::SpatialArm,
                robot,
                world,
                CollisionConfig {
                    self_pairs: link_pairs,
                },
                (step, step),
            )
        }
        other => return Err(err(format!("unknown kind `{other}`"))),
    };
    let vars: Vec<usize> = (0..robot.n_vars()).collect();
    let space =
        group_space(&robot, &vars, space_steps.0, space_steps.1).map_err(|e| err(e.to_string()))?;
    let model = CollisionModel::new(&robot, &world, config);
    if !(p.planner_range.is_finite() && p.planner_range > 0.0) {
        return Err(err(format!(
            "planner_range must be positive, got {}",
            p.planner_range
        )));
    }
    if !(p.time_limit_s.is_finite() && p.time_limit_s > 0.0) {
        return Err(err(format!(
            "time_limit_s must be positive, got {}",
            p.time_limit_s
        )));
    }
    Ok(SuiteProblem {
        id: p.id,
        kind,
        robot,
        model,
        space,
        vars,
        start: p.start,
        goal: p.goal,
        range: p.planner_range,
        time_limit_s: p.time_limit_s,
    })
}
