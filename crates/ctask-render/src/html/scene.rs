//! The plan document as the viewer's data: the robot as a joint tree the page can pose, the
//! world's shapes ready to draw (hulls as triangles), and the plan as a timeline. Every
//! number, name and size is checked on the way, so that the page never has to: a document
//! that cannot be drawn becomes an error message here.

use super::Error;
use ctask_geom::{JointKind, Point3, Pose, Robot, Shape, Vector3, forward_kinematics};
use ctask_plan::document::{pose_from_doc, pose_to_doc, shape_from_doc};
use ctask_plan::{DocPose, DocSegment, DocShape, Document, ObjectKind};
use serde::Serialize;
use std::collections::BTreeMap;

/// The most objects of a world the viewer draws.
pub const MAX_OBJECTS: usize = 10_000;
/// The most segments a plan may have for the viewer.
pub const MAX_SEGMENTS: usize = 100_000;
/// The most waypoints, over all motion segments, the viewer animates.
pub const MAX_WAYPOINTS: usize = 200_000;
/// The most points, over all convex meshes of the world and the robot, the viewer takes hulls
/// of.
pub const MAX_HULL_POINTS: usize = 1 << 20;

/// Joint-space distance (radians and metres, as the planner's spaces mix them) the robot
/// covers per second of the timeline at speed 1.
const UNITS_PER_SECOND: f64 = 1.0;
/// The time an attach, detach or fact is shown for, so that each is visible while playing.
const EVENT_SECONDS: f64 = 0.4;
/// The shortest time a motion takes on the timeline, so that tiny motions can be seen.
const MIN_MOTION_SECONDS: f64 = 0.2;

#[derive(Serialize)]
pub struct View {
    pub task: String,
    pub source: String,
    pub seed: u64,
    pub solved: bool,
    pub goal: String,
    pub goal_satisfied: bool,
    /// The action that kept failing, for a run that was not solved.
    pub failure: Option<String>,
    pub robot: ViewRobot,
    pub objects: Vec<ViewObject>,
    pub start: ViewStart,
    pub segments: Vec<ViewSegment>,
    /// The length of the timeline in seconds.
    pub duration: f64,
    pub check: ViewCheck,
}

#[derive(Serialize)]
pub struct ViewRobot {
    pub name: String,
    pub base: DocPose,
    pub root: usize,
    pub links: Vec<ViewLink>,
    pub joints: Vec<ViewJoint>,
    /// Per configuration variable: its name, and whether it lives on a circle (then the
    /// motion between two waypoints goes the short way round, as the planner's spaces do).
    pub vars: Vec<String>,
    pub wraps: Vec<bool>,
    pub tools: Vec<ViewTool>,
}

#[derive(Serialize)]
pub struct ViewLink {
    pub name: String,
    pub shapes: Vec<ViewPlaced>,
}

#[derive(Serialize)]
pub struct ViewPlaced {
    pub shape: ViewShape,
    pub origin: DocPose,
}

#[derive(Serialize)]
pub struct ViewJoint {
    pub name: String,
    pub kind: &'static str,
    pub parent: usize,
    pub child: usize,
    pub origin: DocPose,
    pub axis: [f64; 3],
    /// The index of the joint's first variable in `q`.
    pub var: usize,
}

#[derive(Serialize)]
pub struct ViewTool {
    pub name: String,
    pub link: usize,
    pub offset: DocPose,
}

/// A shape in its own frame, in the conventions of ctask-geom (cylinders along z with full
/// height `h`, capsules around the segment `a`–`b`).
#[derive(Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ViewShape {
    Box {
        half: [f64; 3],
    },
    Cylinder {
        r: f64,
        h: f64,
    },
    Sphere {
        r: f64,
    },
    Capsule {
        a: [f64; 3],
        b: [f64; 3],
        r: f64,
    },
    /// A convex hull: its vertices and its triangles, wound counter-clockwise seen from
    /// outside.
    Hull {
        vertices: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
    },
}

#[derive(Serialize)]
pub struct ViewObject {
    pub name: String,
    pub kind: &'static str,
    pub shape: ViewShape,
    pub pose: DocPose,
}

#[derive(Serialize)]
pub struct ViewStart {
    pub q: Vec<f64>,
    /// Object index → link index, for objects held at the start.
    pub attached: Vec<[usize; 2]>,
}

#[derive(Serialize)]
pub struct ViewSegment {
    pub kind: &'static str,
    /// The action's path-like name, as the hierarchy's side table gives it.
    pub action: String,
    /// That name cut into the actions it descends through, outermost first.
    pub hierarchy: Vec<String>,
    pub t0: f64,
    pub t1: f64,
    /// For a motion: its group, the variables it moves, and each waypoint with its time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub vars: Vec<usize>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub times: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub path: Vec<Vec<f64>>,
    /// For an attach or detach: the object, and the link or the pose it is released at.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose: Option<DocPose>,
    /// For a fact: the fact and whether it is set or cleared.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fact: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<bool>,
}

/// What the page checks its own kinematics and replay against: every link's pose at the
/// start and at the end (from ctask-geom's forward kinematics) and every movable object's
/// final pose from the document.
#[derive(Serialize)]
pub struct ViewCheck {
    pub start_links: Vec<DocPose>,
    pub final_q: Vec<f64>,
    pub final_links: Vec<DocPose>,
    pub final_objects: BTreeMap<String, DocPose>,
}

/// Builds the viewer's data, or says why the document cannot be drawn.
pub fn view(doc: &Document) -> Result<View, Error> {
    if doc.format != ctask_plan::FORMAT {
        return Err(Error::new(format!(
            "the document has format `{}`; the viewer draws `{}`",
            doc.format,
            ctask_plan::FORMAT
        )));
    }
    bounded("objects in the world", doc.world.objects.len(), MAX_OBJECTS)?;
    bounded("segments", doc.segments.len(), MAX_SEGMENTS)?;
    let waypoints = doc
        .segments
        .iter()
        .map(|s| match s {
            DocSegment::Motion { path, .. } => path.len(),
            _ => 0,
        })
        .sum();
    bounded("waypoints", waypoints, MAX_WAYPOINTS)?;
    let hull_points = doc
        .world
        .objects
        .iter()
        .map(|o| &o.shape)
        .chain(
            doc.world
                .robot
                .links
                .iter()
                .flat_map(|l| l.geometry.iter().map(|g| &g.shape)),
        )
        .map(|s| match s {
            DocShape::ConvexMesh { points } => points.len(),
            _ => 0,
        })
        .sum();
    bounded("convex mesh points", hull_points, MAX_HULL_POINTS)?;

    let robot = ctask_plan::rebuild_robot(&doc.world.robot).map_err(Error::new)?;
    let vars = variable_names(&robot);
    if doc.joints != vars {
        return Err(Error::new(format!(
            "`joints` lists [{}], but the robot's variables are [{}]",
            doc.joints.join(", "),
            vars.join(", ")
        )));
    }
    let var_index: BTreeMap<&str, usize> = vars
        .iter()
        .enumerate()
        .map(|(i, v)| (v.as_str(), i))
        .collect();
    let view_robot = robot_view(&robot, vars.clone())?;

    let mut objects = Vec::with_capacity(doc.world.objects.len());
    let mut object_index = BTreeMap::new();
    for o in &doc.world.objects {
        let what = format!("{} `{}`", o.kind.describe(), o.name);
        if object_index
            .insert(o.name.as_str(), objects.len())
            .is_some()
        {
            return Err(Error::new(format!(
                "the world has two objects called `{}`",
                o.name
            )));
        }
        let shape =
            shape(&shape_from_doc(&o.shape)).map_err(|e| Error::new(format!("{what}: {e}")))?;
        objects.push(ViewObject {
            name: o.name.clone(),
            kind: kind_name(o.kind),
            shape,
            pose: checked_pose(&what, &o.pose)?,
        });
    }
    let movable = |name: &str, what: &str| -> Result<usize, Error> {
        match object_index.get(name) {
            Some(&i) if doc.world.objects[i].kind == ObjectKind::Object => Ok(i),
            Some(&i) => Err(Error::new(format!(
                "{what} names `{name}`, a {}, not a movable object",
                doc.world.objects[i].kind.describe()
            ))),
            None => Err(Error::new(format!(
                "{what} names `{name}`, which is not an object of the world"
            ))),
        }
    };
    let link = |name: &str, what: &str| -> Result<usize, Error> {
        robot.link_by_name(name).map(|l| l.idx()).ok_or_else(|| {
            Error::new(format!(
                "{what} names `{name}`, which is not a link of the robot"
            ))
        })
    };

    let n = vars.len();
    let start_q = checked_q("start.q", &doc.start.q, n)?;
    let final_q = checked_q("final.q", &doc.final_state.q, n)?;
    let mut attached = Vec::with_capacity(doc.start.attached.len());
    for (object, l) in &doc.start.attached {
        attached.push([
            movable(object, "start.attached")?,
            link(l, "start.attached")?,
        ]);
    }
    let mut final_objects = BTreeMap::new();
    for (name, pose) in &doc.final_state.objects {
        movable(name, "final.objects")?;
        final_objects.insert(
            name.clone(),
            checked_pose(&format!("final.objects `{name}`"), pose)?,
        );
    }

    let limits = robot.var_limits();
    let mut segments = Vec::with_capacity(doc.segments.len());
    let mut t = 0.0;
    for (i, seg) in doc.segments.iter().enumerate() {
        let what = format!("segment {i} ({})", seg.action());
        let mut v = ViewSegment {
            kind: seg.kind(),
            action: seg.action().to_string(),
            hierarchy: hierarchy(seg.action()),
            t0: t,
            t1: t,
            group: None,
            vars: Vec::new(),
            times: Vec::new(),
            path: Vec::new(),
            object: None,
            link: None,
            pose: None,
            fact: None,
            value: None,
        };
        match seg {
            DocSegment::Motion { group, path, .. } => {
                let names = doc.groups.get(group).ok_or_else(|| {
                    Error::new(format!(
                        "{what} moves group `{group}`, which `groups` does not list"
                    ))
                })?;
                let mut gv = Vec::with_capacity(names.len());
                for name in names {
                    gv.push(*var_index.get(name.as_str()).ok_or_else(|| {
                        Error::new(format!(
                            "group `{group}` lists `{name}`, which is not one of `joints`"
                        ))
                    })?);
                }
                if path.is_empty() {
                    return Err(Error::new(format!("{what} is a motion without waypoints")));
                }
                let mut times = Vec::with_capacity(path.len());
                let mut length = 0.0;
                for (k, w) in path.iter().enumerate() {
                    checked_q(&format!("{what}, waypoint {k},"), w, gv.len())?;
                    if k > 0 {
                        length += distance(&gv, &limits, &path[k - 1], w);
                    }
                    times.push(length);
                }
                let seconds = (length / UNITS_PER_SECOND).max(MIN_MOTION_SECONDS);
                let scale = if length > 0.0 { seconds / length } else { 0.0 };
                let last = times.len() - 1;
                for (k, x) in times.iter_mut().enumerate() {
                    // A motion that does not move spreads its waypoints evenly.
                    *x = t + if length > 0.0 {
                        *x * scale
                    } else if last > 0 {
                        seconds * k as f64 / last as f64
                    } else {
                        0.0
                    };
                }
                t += seconds;
                v.group = Some(group.clone());
                v.vars = gv;
                v.times = times;
                v.path = path.clone();
            }
            DocSegment::Attach {
                object, link: l, ..
            } => {
                v.object = Some(movable(object, &what)?);
                v.link = Some(link(l, &what)?);
                t += EVENT_SECONDS;
            }
            DocSegment::Detach { object, pose, .. } => {
                v.object = Some(movable(object, &what)?);
                v.pose = Some(checked_pose(&what, pose)?);
                t += EVENT_SECONDS;
            }
            DocSegment::Fact { fact, value, .. } => {
                v.fact = Some(fact.clone());
                v.value = Some(*value);
                t += EVENT_SECONDS;
            }
        }
        v.t1 = t;
        segments.push(v);
    }

    Ok(View {
        task: doc.task.clone(),
        source: doc.source.clone(),
        seed: doc.seed,
        solved: doc.solved,
        goal: doc.goal.expr.clone(),
        goal_satisfied: doc.goal.satisfied,
        failure: doc.failure.as_ref().map(|f| f.action.clone()),
        check: ViewCheck {
            start_links: link_poses(&robot, &start_q),
            final_links: link_poses(&robot, &final_q),
            final_q,
            final_objects,
        },
        robot: view_robot,
        objects,
        start: ViewStart {
            q: start_q,
            attached,
        },
        segments,
        duration: t,
    })
}

fn bounded(what: &str, n: usize, max: usize) -> Result<(), Error> {
    if n > max {
        Err(Error::new(format!(
            "the document has {n} {what}; the viewer draws at most {max}"
        )))
    } else {
        Ok(())
    }
}

fn kind_name(kind: ObjectKind) -> &'static str {
    match kind {
        ObjectKind::Fixed => "fixed",
        ObjectKind::Object => "object",
        ObjectKind::Region => "region",
    }
}

/// The variable names the document format gives a robot: a joint with one variable lends it
/// its name, a planar joint `J` has `J.x`, `J.y` and `J.yaw`.
fn variable_names(robot: &Robot) -> Vec<String> {
    let mut names = Vec::with_capacity(robot.n_vars());
    for j in robot.joints() {
        match j.kind {
            JointKind::Planar => names.extend(["x", "y", "yaw"].map(|v| format!("{}.{v}", j.name))),
            JointKind::Fixed => {}
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => names.push(j.name.clone()),
        }
    }
    names
}

fn robot_view(robot: &Robot, vars: Vec<String>) -> Result<ViewRobot, Error> {
    let mut links = Vec::with_capacity(robot.links().len());
    for l in robot.links() {
        let mut shapes = Vec::with_capacity(l.geometry.len());
        for g in &l.geometry {
            shapes.push(ViewPlaced {
                shape: shape(&g.shape)
                    .map_err(|e| Error::new(format!("a shape of link `{}`: {e}", l.name)))?,
                origin: pose_to_doc(&g.origin),
            });
        }
        links.push(ViewLink {
            name: l.name.clone(),
            shapes,
        });
    }
    let joints = robot
        .joints()
        .iter()
        .map(|j| {
            let (kind, axis) = match &j.kind {
                JointKind::Fixed => ("fixed", Vector3::z()),
                JointKind::Revolute { axis } => ("revolute", axis.into_inner()),
                JointKind::Prismatic { axis } => ("prismatic", axis.into_inner()),
                JointKind::Planar => ("planar", Vector3::z()),
            };
            ViewJoint {
                name: j.name.clone(),
                kind,
                parent: j.parent.idx(),
                child: j.child.idx(),
                origin: pose_to_doc(&j.origin),
                axis: [axis.x, axis.y, axis.z],
                var: j.first_var,
            }
        })
        .collect();
    Ok(ViewRobot {
        name: robot.name.clone(),
        base: pose_to_doc(&robot.base_pose),
        root: robot.root().idx(),
        links,
        joints,
        wraps: robot.var_limits().iter().map(|l| l.wraps).collect(),
        vars,
        tools: robot
            .tools()
            .iter()
            .map(|t| ViewTool {
                name: t.name.clone(),
                link: t.link.idx(),
                offset: pose_to_doc(&t.offset),
            })
            .collect(),
    })
}

/// A shape as the page draws it; a convex mesh becomes its hull's triangles.
fn shape(s: &Shape) -> Result<ViewShape, String> {
    s.validate().map_err(|e| e.to_string())?;
    let p = |v: &Point3| [v.x, v.y, v.z];
    Ok(match s {
        Shape::Box { half_extents: h } => ViewShape::Box {
            half: [h.x, h.y, h.z],
        },
        Shape::Cylinder {
            radius,
            half_height,
        } => ViewShape::Cylinder {
            r: *radius,
            h: 2.0 * half_height,
        },
        Shape::Sphere { radius } => ViewShape::Sphere { r: *radius },
        Shape::Capsule { a, b, radius } => ViewShape::Capsule {
            a: p(a),
            b: p(b),
            r: *radius,
        },
        Shape::ConvexMesh { points } => {
            let (vertices, mut triangles) =
                ctask_geom::convex_hull_triangles(points.clone()).map_err(|e| e.to_string())?;
            outward(&vertices, &mut triangles);
            ViewShape::Hull {
                vertices: vertices.iter().map(p).collect(),
                triangles,
            }
        }
    })
}

/// Winds every triangle of a convex hull counter-clockwise seen from outside (its normal
/// points away from the centroid), so that the page can light and cull them.
fn outward(vertices: &[Point3], triangles: &mut [[u32; 3]]) {
    let n = vertices.len().max(1) as f64;
    let centroid = vertices.iter().fold(Vector3::zeros(), |c, v| c + v.coords) / n;
    for t in triangles {
        let [a, b, c] = t.map(|i| vertices[i as usize].coords);
        let normal = (b - a).cross(&(c - a));
        if normal.dot(&(a - centroid)) < 0.0 {
            t.swap(1, 2);
        }
    }
}

/// A pose the page may use as it is: finite, with a unit quaternion (normalized here).
fn checked_pose(what: &str, p: &DocPose) -> Result<DocPose, Error> {
    pose_from_doc(p)
        .map(|pose: Pose| pose_to_doc(&pose))
        .map_err(|e| Error::new(format!("{what}: {e}")))
}

fn checked_q(what: &str, q: &[f64], n: usize) -> Result<Vec<f64>, Error> {
    if q.len() != n {
        return Err(Error::new(format!(
            "{what} has {} values, where {n} are expected",
            q.len()
        )));
    }
    if let Some(k) = q.iter().position(|x| !x.is_finite()) {
        return Err(Error::new(format!(
            "{what} value {k} is not a finite number"
        )));
    }
    Ok(q.to_vec())
}

/// The joint-space distance between two waypoints of a group (wrapping variables the short
/// way round), which sets how long the motion between them takes on the timeline.
fn distance(vars: &[usize], limits: &[ctask_geom::VarLimit], a: &[f64], b: &[f64]) -> f64 {
    vars.iter()
        .zip(a.iter().zip(b))
        .map(|(&v, (x, y))| {
            let l = &limits[v];
            let mut d = (y - x).abs();
            if l.wraps {
                let period = l.hi - l.lo;
                d %= period;
                d = d.min(period - d);
            }
            d * d
        })
        .sum::<f64>()
        .sqrt()
}

fn link_poses(robot: &Robot, q: &[f64]) -> Vec<DocPose> {
    let mut out = vec![Pose::identity(); robot.links().len()];
    forward_kinematics(robot, q, &mut out);
    out.iter().map(pose_to_doc).collect()
}

/// Cuts a path-like action name (`task/pick(glass)/grasp`) at the slashes outside
/// parentheses and quotes, so that an argument holding a slash stays whole.
fn hierarchy(action: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut depth = 0usize;
    let mut quoted = false;
    let mut start = 0;
    for (i, c) in action.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '(' | '[' if !quoted => depth += 1,
            ')' | ']' if !quoted => depth = depth.saturating_sub(1),
            '/' if !quoted && depth == 0 => {
                parts.push(action[start..i].to_string());
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(action[start..].to_string());
    parts.retain(|p| !p.is_empty());
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn action_names_are_cut_at_slashes_outside_arguments() {
        assert_eq!(
            hierarchy("pick_place/place(glass, \"a/b\")/detach"),
            ["pick_place", "place(glass, \"a/b\")", "detach"]
        );
        assert_eq!(hierarchy("t/move(x/y)"), ["t", "move(x/y)"]);
        assert_eq!(hierarchy(""), Vec::<String>::new());
    }

    #[test]
    fn hull_triangles_face_outward() {
        let mut points = Vec::new();
        for x in [0.0, 1.0] {
            for y in [0.0, 2.0] {
                for z in [0.0, 3.0] {
                    points.push(Point3::new(x, y, z));
                }
            }
        }
        let ViewShape::Hull {
            vertices,
            triangles,
        } = shape(&Shape::ConvexMesh { points }).expect("a box's corners span a volume")
        else {
            panic!("a convex mesh is drawn as a hull");
        };
        assert_eq!(vertices.len(), 8);
        assert_eq!(triangles.len(), 12);
        let c = Vector3::new(0.5, 1.0, 1.5);
        for t in triangles {
            let [a, b, d] = t.map(|i| Vector3::from(vertices[i as usize]));
            assert!((b - a).cross(&(d - a)).dot(&(a - c)) > 0.0, "{t:?}");
        }
    }

    #[test]
    fn a_wrapping_variable_is_timed_the_short_way_round() {
        let limits = [ctask_geom::VarLimit::angle()];
        let d = distance(&[0], &limits, &[3.0], &[-3.0]);
        assert!(
            (d - (2.0 * std::f64::consts::PI - 6.0)).abs() < 1e-12,
            "{d}"
        );
        let straight = [ctask_geom::VarLimit::new(-5.0, 5.0)];
        assert_eq!(distance(&[0], &straight, &[3.0], &[-3.0]), 6.0);
    }
}
