//! Rebuilding the robot and the world from a document, for the validator and for any
//! reader that needs the geometry (the pictures of a plan). Every name, number and pose is
//! checked on the way in; a malformed model becomes an error message, never a panic.

use crate::document::{
    DocJointKind, DocObject, DocPose, DocRobot, ObjectKind, pose_from_doc, shape_from_doc,
};
use ctask_geom::shapes::Solid;
use ctask_geom::{
    CollisionConfig, JointKind, LinkId, Pose, Robot, RobotBuilder, Shape, VarLimit, Vector3, World,
};
use nalgebra::Unit;
use std::collections::{BTreeMap, BTreeSet};

/// An axis whose norm is this close to 1 is normalized; a hand-written `[0, 0.7071, 0.7071]`
/// is meant as a unit vector.
const AXIS_NORM_TOLERANCE: f64 = 1e-3;

/// One object of the document's world, prepared for geometric queries.
#[derive(Clone, Debug)]
pub struct Body {
    pub name: String,
    pub kind: ObjectKind,
    pub shape: Shape,
    pub solid: Solid,
    /// The pose the world section gives (for a movable object: its start pose).
    pub pose: Pose,
}

/// The document's robot and world, rebuilt.
#[derive(Debug)]
pub struct Model {
    pub robot: Robot,
    pub collision: CollisionConfig,
    /// The fixed objects only, in document order: the static part of every collision check.
    pub fixed: World,
    /// Every object of the world section, in document order.
    pub bodies: Vec<Body>,
    /// Indices into `bodies` of the movable objects, in document order.
    pub movables: Vec<usize>,
    /// The names of the robot's variables in configuration order, as the document format
    /// defines them (`variable_names`).
    pub var_names: Vec<String>,
}

impl Model {
    pub fn body(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The index among the movables of the object called `name`, or why there is none.
    pub fn movable(&self, name: &str) -> Result<usize, String> {
        match self.body(name) {
            None => Err(format!("there is no object `{name}` in the world")),
            Some(b) => self.movables.iter().position(|&m| m == b).ok_or_else(|| {
                format!(
                    "`{name}` is a {}, not a movable object",
                    self.bodies[b].kind.describe()
                )
            }),
        }
    }

    pub fn movable_name(&self, i: usize) -> &str {
        &self.bodies[self.movables[i]].name
    }
}

fn pose(what: &str, p: &DocPose) -> Result<Pose, String> {
    pose_from_doc(p).map_err(|e| format!("{what}: {e}"))
}

/// Rebuilds the robot and the world; the errors list everything found wrong.
pub fn rebuild(robot_doc: &DocRobot, objects: &[DocObject]) -> Result<Model, Vec<String>> {
    let mut errors = Vec::new();
    let robot_and_pairs = build_robot(robot_doc).map_err(|e| errors.push(e));
    let world = build_world(objects).map_err(|mut e| errors.append(&mut e));
    match (robot_and_pairs, world) {
        (Ok((robot, collision)), Ok((fixed, bodies, movables))) => Ok(Model {
            var_names: variable_names(robot_doc, &robot),
            robot,
            collision,
            fixed,
            bodies,
            movables,
        }),
        _ => Err(errors),
    }
}

/// Names the rebuilt robot's variables as the document format does: a joint with one
/// variable lends it its name, a planar joint `J` has `J.x`, `J.y` and `J.yaw`. The kinds are
/// read from the document's joints, not from the code that wrote them, so that a writer
/// naming variables wrongly is caught by the `joints` check.
fn variable_names(doc: &DocRobot, robot: &Robot) -> Vec<String> {
    let kinds: BTreeMap<&str, DocJointKind> = doc
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.kind))
        .collect();
    let mut names = Vec::with_capacity(robot.n_vars());
    for j in robot.joints() {
        match kinds.get(j.name.as_str()) {
            Some(DocJointKind::Planar) => {
                names.extend(["x", "y", "yaw"].map(|v| format!("{}.{v}", j.name)));
            }
            Some(DocJointKind::Fixed) => {}
            _ => names.push(j.name.clone()),
        }
    }
    names
}

/// The document's robot, rebuilt and checked as the validator rebuilds it, for readers
/// that draw or replay it; the error names what is malformed.
pub fn robot(doc: &DocRobot) -> Result<Robot, String> {
    build_robot(doc).map(|(robot, _)| robot)
}

fn build_robot(doc: &DocRobot) -> Result<(Robot, CollisionConfig), String> {
    let prefix = |e: String| format!("the robot `{}` is malformed: {e}", doc.name);
    let links: BTreeSet<&str> = doc.links.iter().map(|l| l.name.as_str()).collect();
    let mut b = RobotBuilder::new(doc.name.clone());
    for l in &doc.links {
        b.link(l.name.clone());
    }
    for l in &doc.links {
        for (i, g) in l.geometry.iter().enumerate() {
            let origin =
                pose(&format!("shape {i} of link `{}`", l.name), &g.origin).map_err(prefix)?;
            b.geometry(&l.name, shape_from_doc(&g.shape), origin);
        }
    }
    for j in &doc.joints {
        // The builder would say "unknown link"; naming the joint and its role is clearer.
        for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !links.contains(link.as_str()) {
                return Err(prefix(format!(
                    "joint `{}` names {role} link `{link}`, which is not one of the robot's links",
                    j.name
                )));
            }
        }
        let axis = || -> Result<Unit<Vector3>, String> {
            let a = j
                .axis
                .ok_or_else(|| format!("joint `{}` needs an axis", j.name))?;
            let v = Vector3::new(a[0], a[1], a[2]);
            let n = v.norm();
            if !n.is_finite() || (n - 1.0).abs() > AXIS_NORM_TOLERANCE {
                return Err(format!(
                    "joint `{}` has axis {a:?}, which is not a unit vector",
                    j.name
                ));
            }
            Ok(Unit::new_normalize(v))
        };
        let kind = match j.kind {
            DocJointKind::Fixed => JointKind::Fixed,
            DocJointKind::Revolute => JointKind::Revolute {
                axis: axis().map_err(prefix)?,
            },
            DocJointKind::Prismatic => JointKind::Prismatic {
                axis: axis().map_err(prefix)?,
            },
            DocJointKind::Planar => JointKind::Planar,
        };
        let origin =
            pose(&format!("the origin of joint `{}`", j.name), &j.origin).map_err(prefix)?;
        let limits = j
            .limits
            .iter()
            .map(|l| VarLimit {
                lo: l.lo,
                hi: l.hi,
                wraps: l.wraps,
            })
            .collect();
        b.joint(j.name.clone(), kind, &j.parent, &j.child, origin, limits);
    }
    for t in &doc.tools {
        let offset =
            pose(&format!("the offset of tool `{}`", t.name), &t.offset).map_err(prefix)?;
        b.tool(t.name.clone(), &t.link, offset);
    }
    for h in &doc.hands {
        let fingers: Vec<&str> = h.fingers.iter().map(String::as_str).collect();
        b.hand(h.name.clone(), &fingers, &h.tool);
    }
    for g in &doc.groups {
        let joints: Vec<&str> = g.joints.iter().map(String::as_str).collect();
        b.group(g.name.clone(), &joints);
    }
    if let Some(p) = &doc.base_pose {
        b.base_pose(pose("the robot's base pose", p).map_err(prefix)?);
    }
    let robot = b.build().map_err(|e| prefix(e.to_string()))?;
    let mut names = BTreeSet::new();
    for g in &doc.groups {
        if !names.insert(g.name.as_str()) {
            return Err(prefix(format!("two groups are called `{}`", g.name)));
        }
    }
    let pair_ids = |list: &[[String; 2]]| -> Result<Vec<(LinkId, LinkId)>, String> {
        let mut out = Vec::with_capacity(list.len());
        for [a, b] in list {
            let id = |n: &str| -> Result<LinkId, String> {
                robot.link_by_name(n).ok_or_else(|| {
                    prefix(format!(
                        "the self-collision pair ({a}, {b}) names `{n}`, which is not a link"
                    ))
                })
            };
            out.push((id(a)?, id(b)?));
        }
        Ok(out)
    };
    let self_pairs = match &doc.self_collision_except {
        None => pair_ids(&doc.self_collision)?,
        Some(_) if !doc.self_collision.is_empty() => {
            return Err(prefix(
                "both `self_collision` and `self_collision_except` are given".to_string(),
            ));
        }
        Some(except) => {
            let n = robot.links().len();
            if n > MAX_EXCEPT_LINKS {
                return Err(prefix(format!(
                    "`self_collision_except` on a robot of {n} links: at most {MAX_EXCEPT_LINKS} are read"
                )));
            }
            let mut left_out: Vec<(usize, usize)> = pair_ids(except)?
                .into_iter()
                .map(|(a, b)| (a.idx().min(b.idx()), a.idx().max(b.idx())))
                .collect();
            left_out.sort_unstable();
            let mut pairs = Vec::new();
            for a in 0..n {
                for b in a + 1..n {
                    if left_out.binary_search(&(a, b)).is_err() {
                        pairs.push((LinkId::from_idx(a), LinkId::from_idx(b)));
                    }
                }
            }
            pairs
        }
    };
    let config = CollisionConfig { self_pairs };
    let shape_pairs = config.geometry_pairs(&robot);
    if shape_pairs > MAX_SHAPE_PAIRS {
        return Err(prefix(format!(
            "the self-collision pairs come to {shape_pairs} pairs of collision shapes; at most {MAX_SHAPE_PAIRS} are checked"
        )));
    }
    Ok((robot, config))
}

/// The most links a document's `self_collision_except` is expanded for: every pair of
/// them is checked but the listed ones (as many as `ctask run` plans with).
const MAX_EXCEPT_LINKS: usize = ctask_geom::MAX_ROBOT_LINKS;

/// The most pairs of collision shapes a document's self-collision list may stand for (as
/// `ctask run` plans with).
const MAX_SHAPE_PAIRS: u64 = ctask_geom::MAX_SHAPE_PAIRS;

#[allow(clippy::type_complexity)]
fn build_world(objects: &[DocObject]) -> Result<(World, Vec<Body>, Vec<usize>), Vec<String>> {
    let mut errors = Vec::new();
    let mut fixed = World::new();
    let mut bodies = Vec::with_capacity(objects.len());
    let mut movables = Vec::new();
    let mut seen = BTreeSet::new();
    for o in objects {
        if !seen.insert(o.name.as_str()) {
            errors.push(format!("the world has two objects called `{}`", o.name));
            continue;
        }
        let shape = shape_from_doc(&o.shape);
        let solid = match Solid::new(&shape) {
            Ok(s) => s,
            Err(e) => {
                errors.push(format!("{} `{}`: {e}", o.kind.describe(), o.name));
                continue;
            }
        };
        let p = match pose(&format!("{} `{}`", o.kind.describe(), o.name), &o.pose) {
            Ok(p) => p,
            Err(e) => {
                errors.push(e);
                continue;
            }
        };
        match o.kind {
            ObjectKind::Fixed => {
                if let Err(e) = fixed.add_object(o.name.clone(), shape.clone(), World::WORLD, p) {
                    errors.push(e.to_string());
                    continue;
                }
            }
            ObjectKind::Object => movables.push(bodies.len()),
            ObjectKind::Region => {}
        }
        bodies.push(Body {
            name: o.name.clone(),
            kind: o.kind,
            shape,
            solid,
            pose: p,
        });
    }
    if errors.is_empty() {
        Ok((fixed, bodies, movables))
    } else {
        Err(errors)
    }
}
