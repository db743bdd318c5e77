//! A plan document replayed for drawing: the robot rebuilt by ctask-plan (the validator's
//! own rebuild, so the picture shows the robot `ctask validate` checks), every segment
//! applied from `start`, and what the views need kept along the way: where the robot is
//! at the start and the end, the base's and the tool frame's paths, and where objects are
//! grasped and placed. Everything read from the document is checked first; a document the
//! views cannot show is an [`RenderError::Input`] naming the part that is wrong.

use crate::error::RenderError;
use ctask_geom::{Point3, Pose, Shape, forward_kinematics};
use ctask_plan::{DocSegment, Document, ObjectKind, rebuild};
use std::collections::BTreeMap;

/// The most interpolated states kept for one path; longer paths are thinned evenly, so a
/// huge document still gives a picture of bounded size.
const MAX_PATH_POINTS: usize = 20_000;

/// Interpolated states between two waypoints are at most this far apart in any variable
/// (radians or metres), so that the tool frame's path shows the arcs an arm motion makes.
const DRAW_STEP: f64 = 0.05;

/// At most this many states between two waypoints, whatever their distance.
const MAX_STEPS_PER_PAIR: usize = 64;

/// At most about this many interpolated states in all: a document of many waypoints gets
/// fewer states between each two, so that drawing it stays a matter of a second.
const MAX_STATES: usize = 400_000;

/// How many base footprints are drawn along the base's path.
const FOOTPRINTS: usize = 10;

/// A floor farther from the origin than this is not drawn: no world ctask plans in
/// reaches it, and plotters' pixel arithmetic would overflow on it.
const MAX_FLOOR: f64 = 1e6;

/// What an object of the world is in the picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Fixed,
    /// A fixed object something rests on at the start or the end.
    Surface,
    Region,
    Movable,
}

#[derive(Clone, Debug)]
pub struct Body {
    pub name: String,
    pub role: Role,
    pub shape: Shape,
    pub start: Pose,
    /// Where a movable object is at the end of the plan (the start pose for the others).
    pub end: Pose,
}

/// A collision shape of the robot, placed in the world.
pub type Placed = (Shape, Pose);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    Grasp,
    Place,
}

/// An object grasped or placed, numbered from 1 in plan order.
#[derive(Clone, Debug)]
pub struct Event {
    pub number: usize,
    pub kind: EventKind,
    pub object: String,
    pub at: Point3,
}

#[derive(Clone, Debug, Default)]
pub struct Scene {
    pub bodies: Vec<Body>,
    pub robot_start: Vec<Placed>,
    pub robot_end: Vec<Placed>,
    /// The base link's origin along the plan (empty for a robot with no planar joint).
    pub base_path: Vec<Point3>,
    /// The base link's shapes at evenly spaced points of its path.
    pub footprints: Vec<Vec<Placed>>,
    /// The first hand's tool frame (or the first tool) along the plan.
    pub tool_path: Vec<Point3>,
    pub events: Vec<Event>,
    /// The floor's height, when the world has one.
    pub floor: Option<f64>,
}

fn finite(what: &str, v: &[f64]) -> Result<(), RenderError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(RenderError::input(format!(
            "{what}: entry {i} is not a finite number"
        ))),
        None => Ok(()),
    }
}

fn pose(what: &str, p: &ctask_plan::DocPose) -> Result<Pose, RenderError> {
    ctask_plan::document::pose_from_doc(p).map_err(|e| RenderError::input(format!("{what}: {e}")))
}

/// Thins `v` to at most [`MAX_PATH_POINTS`] evenly spaced entries, keeping the last.
fn thin<T: Clone>(v: Vec<T>) -> Vec<T> {
    if v.len() <= MAX_PATH_POINTS {
        return v;
    }
    let n = v.len();
    let mut out: Vec<T> = (0..MAX_PATH_POINTS - 1)
        .map(|i| v[i * (n - 1) / (MAX_PATH_POINTS - 1)].clone())
        .collect();
    out.push(v[n - 1].clone());
    out
}

/// Replays `segments` from the document's start (the plan's own segments, or the motion a
/// robot executed) and collects what the views draw.
pub fn replay(doc: &Document, segments: &[DocSegment]) -> Result<Scene, RenderError> {
    let model = rebuild(&doc.world.robot, &doc.world.objects).map_err(|errors| {
        RenderError::input(format!(
            "the plan document's robot or world cannot be rebuilt: {}",
            errors.join("; ")
        ))
    })?;
    let robot = &model.robot;
    if model.var_names != doc.joints {
        return Err(RenderError::input(format!(
            "the document's `joints` ({}) are not the variables of its robot ({})",
            doc.joints.join(", "),
            model.var_names.join(", ")
        )));
    }
    let n = robot.n_vars();
    for (what, q) in [("start.q", &doc.start.q), ("final.q", &doc.final_state.q)] {
        if q.len() != n {
            return Err(RenderError::input(format!(
                "{what} has {} values; the robot has {n} variables",
                q.len()
            )));
        }
        finite(what, q)?;
    }
    let index: BTreeMap<&str, usize> = doc
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.as_str(), i))
        .collect();
    let mut groups: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for (g, vars) in &doc.groups {
        let ids = vars
            .iter()
            .map(|v| {
                index.get(v.as_str()).copied().ok_or_else(|| {
                    RenderError::input(format!("group `{g}` names `{v}`, which is not a joint"))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        groups.insert(g.as_str(), ids);
    }
    let wraps: Vec<bool> = robot.var_limits().iter().map(|l| l.wraps).collect();
    let planar = robot
        .joints()
        .iter()
        .find(|j| matches!(j.kind, ctask_geom::JointKind::Planar))
        .map(|j| j.child);
    let tool = robot
        .hands()
        .first()
        .map(|h| h.tool)
        .or_else(|| (!robot.tools().is_empty()).then(|| ctask_geom::ToolId::from_idx(0)));

    let mut links = vec![Pose::identity(); robot.links().len()];
    let placed = |links: &[Pose], only: Option<ctask_geom::LinkId>| -> Vec<Placed> {
        robot
            .links()
            .iter()
            .enumerate()
            .filter(|(i, _)| only.is_none_or(|l| l.idx() == *i))
            .flat_map(|(i, l)| {
                l.geometry
                    .iter()
                    .map(move |g| (g.shape.clone(), links[i] * g.origin))
            })
            .collect()
    };

    // Movable objects: their start poses (the `start` state's, where given), then followed
    // through attach and detach.
    let mut objects: BTreeMap<String, Pose> = BTreeMap::new();
    for &m in &model.movables {
        let b = &model.bodies[m];
        let p = match doc.start.objects.get(&b.name) {
            Some(p) => pose(&format!("start.objects.{}", b.name), p)?,
            None => b.pose,
        };
        objects.insert(b.name.clone(), p);
    }
    let start_objects = objects.clone();
    // Held object → (link, pose in the link frame).
    let mut held: BTreeMap<String, (ctask_geom::LinkId, Pose)> = BTreeMap::new();

    let mut q = doc.start.q.clone();
    forward_kinematics(robot, &q, &mut links);
    let robot_start = placed(&links, None);
    let mut base_poses: Vec<Pose> = Vec::new();
    let mut tool_path: Vec<Point3> = Vec::new();
    let record = |links: &[Pose], base_poses: &mut Vec<Pose>, tool_path: &mut Vec<Point3>| {
        if let Some(b) = planar {
            base_poses.push(links[b.idx()]);
        }
        if let Some(t) = tool {
            let p = ctask_geom::tool_pose(robot, links, t);
            tool_path.push(Point3::from(p.translation.vector));
        }
    };
    record(&links, &mut base_poses, &mut tool_path);
    let waypoints: usize = segments
        .iter()
        .map(|s| match s {
            DocSegment::Motion { path, .. } => path.len(),
            _ => 0,
        })
        .sum();
    let max_steps = (MAX_STATES / waypoints.max(1)).clamp(1, MAX_STEPS_PER_PAIR);
    let mut events = Vec::new();
    for (k, s) in segments.iter().enumerate() {
        let at = |m: String| RenderError::input(format!("segment {k} ({}): {m}", s.action()));
        match s {
            DocSegment::Motion { group, path, .. } => {
                let vars = groups
                    .get(group.as_str())
                    .ok_or_else(|| at(format!("there is no group `{group}`")))?;
                for (w, p) in path.iter().enumerate() {
                    if p.len() != vars.len() {
                        return Err(at(format!(
                            "waypoint {w} has {} values; group `{group}` has {} variables",
                            p.len(),
                            vars.len()
                        )));
                    }
                    finite(&format!("segment {k}, waypoint {w}"), p)?;
                    let from: Vec<f64> = vars.iter().map(|&v| q[v]).collect();
                    let delta: Vec<f64> = vars
                        .iter()
                        .zip(p)
                        .zip(&from)
                        .map(|((&v, &to), &fr)| {
                            let d = to - fr;
                            if wraps[v] {
                                // The short way round, as the planner and validator move.
                                (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                                    - std::f64::consts::PI
                            } else {
                                d
                            }
                        })
                        .collect();
                    let largest = delta.iter().fold(0.0f64, |m, d| m.max(d.abs()));
                    let steps = ((largest / DRAW_STEP).ceil() as usize).clamp(1, max_steps);
                    for i in 1..=steps {
                        let t = i as f64 / steps as f64;
                        for ((&v, &fr), d) in vars.iter().zip(&from).zip(&delta) {
                            q[v] = fr + t * d;
                        }
                        forward_kinematics(robot, &q, &mut links);
                        record(&links, &mut base_poses, &mut tool_path);
                    }
                    // Land exactly on the waypoint, as written.
                    for (&v, &to) in vars.iter().zip(p) {
                        q[v] = to;
                    }
                }
                forward_kinematics(robot, &q, &mut links);
                for (name, (link, rel)) in &held {
                    objects.insert(name.clone(), links[link.idx()] * rel);
                }
            }
            DocSegment::Attach { object, link, .. } => {
                let l = robot
                    .link_by_name(link)
                    .ok_or_else(|| at(format!("there is no link `{link}`")))?;
                let p = *objects
                    .get(object)
                    .ok_or_else(|| at(format!("there is no movable object `{object}`")))?;
                held.insert(object.clone(), (l, links[l.idx()].inverse() * p));
                events.push(Event {
                    number: events.len() + 1,
                    kind: EventKind::Grasp,
                    object: object.clone(),
                    at: Point3::from(p.translation.vector),
                });
            }
            DocSegment::Detach {
                object, pose: p, ..
            } => {
                let p = pose(&format!("segment {k}: the pose of `{object}`"), p)?;
                if !objects.contains_key(object) {
                    return Err(at(format!("there is no movable object `{object}`")));
                }
                held.remove(object);
                objects.insert(object.clone(), p);
                events.push(Event {
                    number: events.len() + 1,
                    kind: EventKind::Place,
                    object: object.clone(),
                    at: Point3::from(p.translation.vector),
                });
            }
            DocSegment::Fact { .. } => {}
        }
    }

    // The end as the document states it: `final.q`, and `final.objects` where given.
    forward_kinematics(robot, &doc.final_state.q, &mut links);
    let robot_end = placed(&links, None);
    for (name, p) in &doc.final_state.objects {
        if objects.contains_key(name) {
            objects.insert(name.clone(), pose(&format!("final.objects.{name}"), p)?);
        }
    }

    let footprints = match planar {
        Some(b) if base_poses.len() > 1 => {
            let n = base_poses.len();
            (0..FOOTPRINTS)
                .map(|i| {
                    let mut at = vec![Pose::identity(); robot.links().len()];
                    at[b.idx()] = base_poses[i * (n - 1) / (FOOTPRINTS - 1)];
                    placed(&at, Some(b))
                })
                .collect()
        }
        _ => Vec::new(),
    };
    let base_path = thin(
        base_poses
            .iter()
            .map(|p| Point3::from(p.translation.vector))
            .collect(),
    );

    let mut bodies: Vec<Body> = model
        .bodies
        .iter()
        .map(|b| Body {
            name: b.name.clone(),
            role: match b.kind {
                ObjectKind::Fixed => Role::Fixed,
                ObjectKind::Region => Role::Region,
                ObjectKind::Object => Role::Movable,
            },
            shape: b.shape.clone(),
            start: start_objects.get(&b.name).copied().unwrap_or(b.pose),
            end: objects.get(&b.name).copied().unwrap_or(b.pose),
        })
        .collect();
    mark_surfaces(&mut bodies);
    Ok(Scene {
        bodies,
        robot_start,
        robot_end,
        base_path,
        footprints,
        tool_path: thin(tool_path),
        events,
        floor: doc
            .world
            .floor
            .map(|f| f.z)
            .filter(|z| z.abs() <= MAX_FLOOR),
    })
}

/// A fixed object is a surface when a movable object stands on it at the start or the
/// end: the object's centre lies over the fixed object's footprint and its bottom within
/// 2 cm of the fixed object's top.
fn mark_surfaces(bodies: &mut [Body]) {
    use crate::geometry::{View, outline};
    let extent = |b: &Body, p: &Pose, view: View| -> Option<(f64, f64, f64, f64)> {
        let o = outline(&b.shape, p, view);
        if o.is_empty() {
            return None;
        }
        Some(o.iter().fold(
            (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
            |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
        ))
    };
    let mut surfaces = Vec::new();
    for (i, f) in bodies.iter().enumerate() {
        if f.role != Role::Fixed {
            continue;
        }
        let (Some(top), Some(side)) = (
            extent(f, &f.start, View::Top),
            extent(f, &f.start, View::Side),
        ) else {
            continue;
        };
        let under = bodies.iter().filter(|m| m.role == Role::Movable).any(|m| {
            [m.start, m.end].iter().any(|p| {
                let c = p.translation.vector;
                let bottom = extent(m, p, View::Side).map_or(c.z, |e| e.2);
                c.x >= top.0
                    && c.x <= top.1
                    && c.y >= top.2
                    && c.y <= top.3
                    && (bottom - side.3).abs() < 0.02
            })
        });
        if under {
            surfaces.push(i);
        }
    }
    for i in surfaces {
        bodies[i].role = Role::Surface;
    }
}
