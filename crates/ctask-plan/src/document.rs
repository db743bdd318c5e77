//! The plan document (`ctask-plan/1`) as serde types, field for field as
//! `PLAN-FORMAT.md` describes it, and the conversions between its plain arrays and
//! ctask-geom's poses and shapes.
//!
//! Every map is a `BTreeMap` and every list keeps the order it was written in, so the same
//! document always serializes to the same bytes. Unknown fields are ignored on reading
//! ("more fields may be added").

use crate::goal::GoalCheck;
use ctask_geom::{Point3, Pose, Shape, Vector3};
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The value of `format` this crate writes and reads.
pub const FORMAT: &str = "ctask-plan/1";

/// A pose as `[x, y, z, qw, qx, qy, qz]` (metres; unit quaternion).
pub type DocPose = [f64; 7];

/// A quaternion whose norm is this close to 1 is accepted and normalized; hand-written
/// documents round their quaternions to a few digits.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Document {
    pub format: String,
    pub source: String,
    pub task: String,
    pub seed: u64,
    pub solved: bool,
    pub stats: DocStats,
    /// Every robot variable, in configuration (`q`) order.
    pub joints: Vec<String>,
    /// Group name → its variable names, in the group's order.
    pub groups: BTreeMap<String, Vec<String>>,
    pub world: DocWorld,
    pub start: DocState,
    pub segments: Vec<DocSegment>,
    #[serde(rename = "final")]
    pub final_state: DocState,
    pub goal: DocGoal,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
    /// The trajectory tree, when the caller asked for it; opaque to this crate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tree: Option<serde_json::Value>,
    /// The motion a robot executed while the plan was searched for, when one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub execution: Option<DocExecution>,
}

/// What the robot executed during planning (thesis ch. 6): every edge it traversed, in
/// order, reversals included, replayable from `start` as the plan's segments are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocExecution {
    /// The traversal policy, as `ctask run --traversal` names it.
    pub traversal: String,
    /// Cost units the robot moved per planner iteration.
    pub rate: f64,
    /// How an edge's cost is measured, as `ctask run --edge-cost` writes it: `length`
    /// (joint-space path length, the default, then not written), `length:G=W,…` (group G's
    /// length times W) or `duration:G=V,…` (seconds, each step its largest variable change
    /// over group G's speed V; groups not listed count 1).
    #[serde(
        default = "default_edge_cost",
        skip_serializing_if = "is_default_edge_cost"
    )]
    pub edge_cost: String,
    /// The cost of the whole trace.
    pub cost: f64,
    /// The cost of the motion after the plan was complete; absent for an unsolved run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost_after_plan: Option<f64>,
    pub trace: Vec<DocTraversal>,
}

fn default_edge_cost() -> String {
    "length".into()
}

fn is_default_edge_cost(s: &str) -> bool {
    s == "length"
}

/// One edge as the robot traversed it. A reversed motion's path is written in the order
/// the robot drove it, so the trace replays like a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocTraversal {
    /// Whether the edge was traversed as planned rather than back.
    pub forward: bool,
    /// The planner iteration during which the robot started it, from 1; 0 after planning.
    pub iteration: u64,
    pub after_plan: bool,
    pub cost: f64,
    pub segment: DocSegment,
}

/// What the search counted, and the resolution its edges are re-checked at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocStats {
    pub iterations: u64,
    pub states: u64,
    pub motion_calls: u64,
    pub collision_checks: u64,
    pub symbolic_plans: u64,
    pub planning_s: f64,
    /// The validation max step: consecutive checked states of a motion are at most this far
    /// apart in the Euclidean norm of the group's variables (radians and metres mixed, as in
    /// the planner's joint spaces; wrapping variables by their short-way difference), or, for
    /// a group that is one planar joint, at most this far in xy and in yaw each.
    pub resolution: f64,
    /// Seconds per component (`motion`, `symbolic`, …), when measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_s: Option<BTreeMap<String, f64>>,
}

/// The goal as the user wrote it, whether the run reached it, and optionally a formula the
/// validator evaluates on the final state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocGoal {
    pub satisfied: bool,
    pub expr: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub check: Option<GoalCheck>,
}

/// Why an unsolved run gave up: the action that kept failing and how often.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    pub action: String,
    pub attempts: u64,
    pub failures: u64,
    pub reason: String,
    /// Why the action's attempts failed, in words, most frequent first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub causes: Vec<Cause>,
}

/// One reason an action's attempts failed, and how many did for it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cause {
    pub reason: String,
    pub count: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocWorld {
    pub objects: Vec<DocObject>,
    /// The world's floor; absent in a world without one (`floor none`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<DocFloor>,
    pub robot: DocRobot,
}

/// The ground plane: nothing but the links the robot stands on (its root, a planar base's
/// link and what is fixed to them) may reach down to it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocFloor {
    /// Its height in the world frame (metres).
    pub z: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectKind {
    /// An obstacle or surface that never moves.
    Fixed,
    /// A movable object; its pose here is its pose at the start.
    Object,
    /// A named volume for goals; it has no collision.
    Region,
}

impl ObjectKind {
    pub fn describe(self) -> &'static str {
        match self {
            ObjectKind::Fixed => "fixed object",
            ObjectKind::Object => "object",
            ObjectKind::Region => "region",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocObject {
    pub name: String,
    pub kind: ObjectKind,
    pub shape: DocShape,
    pub pose: DocPose,
}

/// A shape in its own frame (ctask-geom's conventions: boxes, spheres and cylinders centred
/// on the origin, cylinders along z with full height `h`, capsules around the segment
/// `a`–`b`, convex meshes as the hull of their points).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DocShape {
    Box { half_extents: [f64; 3] },
    Cylinder { r: f64, h: f64 },
    Sphere { r: f64 },
    Capsule { a: [f64; 3], b: [f64; 3], r: f64 },
    ConvexMesh { points: Vec<[f64; 3]> },
}

/// The robot, self-contained: enough to rebuild it with `RobotBuilder` and recompute
/// forward kinematics and collisions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocRobot {
    pub name: String,
    /// Pose of the root link in the world (identity when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_pose: Option<DocPose>,
    pub links: Vec<DocLink>,
    /// Joints in configuration order (topological: every parent is the root or an earlier
    /// joint's child).
    pub joints: Vec<DocJoint>,
    #[serde(default)]
    pub tools: Vec<DocTool>,
    #[serde(default)]
    pub hands: Vec<DocHand>,
    #[serde(default)]
    pub groups: Vec<DocGroup>,
    /// Link pairs checked for self-collision (the search's collision settings).
    #[serde(default)]
    pub self_collision: Vec<[String; 2]>,
    /// Instead of `self_collision`, for robots of many links: every pair of distinct links
    /// is checked except these. The recorder writes the shorter of the two lists.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub self_collision_except: Option<Vec<[String; 2]>>,
    /// Where a robot read from a URDF came from, for a validator that rebuilds it from the
    /// same files; absent for a robot described in the `.ctask` file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<DocRobotSource>,
}

/// The files a URDF robot was read from and the collision model it planned with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocRobotSource {
    pub urdf: DocFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srdf: Option<DocFile>,
    pub collision: DocCollision,
    /// The spherized URDF of `spheres` and `both`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spheres: Option<DocFile>,
    /// The folders `package://` URIs were looked for in before the URDF's own folder and
    /// its parents.
    #[serde(default)]
    pub package_path: Vec<String>,
    /// The URDF's collision meshes, each once, in URI order.
    #[serde(default)]
    pub meshes: Vec<DocMeshFile>,
}

/// A file as the program named it (`written`), as it was read (`path`, relative to the
/// folder `ctask run` ran in unless absolute), and the SHA-256 of its bytes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DocFile {
    pub path: String,
    pub written: String,
    pub sha256: String,
}

/// A collision mesh: the URI the URDF names, the path it was read at and its SHA-256.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DocMeshFile {
    pub uri: String,
    pub path: String,
    pub sha256: String,
}

/// The collision model a robot planned with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DocCollision {
    /// The URDF's meshes as convex hulls (and its other shapes).
    Hulls,
    /// The spheres of a spherized URDF; the document's link geometry is those spheres.
    Spheres,
    /// Spheres to plan, hulls to check: the document's link geometry is the hulls.
    Both,
    /// The URDF's meshes decomposed into convex parts (ctask-geom's decomposition); the
    /// document's link geometry is those parts.
    Decomposed,
}

impl DocCollision {
    pub fn name(self) -> &'static str {
        match self {
            DocCollision::Hulls => "hulls",
            DocCollision::Spheres => "spheres",
            DocCollision::Both => "both",
            DocCollision::Decomposed => "decomposed",
        }
    }

    /// What the URDF's meshes are under this model when a robot is rebuilt from its files:
    /// hulls, unless the plan was made on their decomposition.
    pub fn meshes(self) -> &'static str {
        match self {
            DocCollision::Decomposed => "convex parts",
            _ => "hulls",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocLink {
    pub name: String,
    #[serde(default)]
    pub geometry: Vec<DocGeometry>,
}

/// One collision shape of a link, placed by `origin` in the link frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocGeometry {
    pub shape: DocShape,
    pub origin: DocPose,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DocJointKind {
    Fixed,
    Revolute,
    Prismatic,
    /// A mobile base: variables `J.x`, `J.y`, `J.yaw` in the joint frame's x-y plane.
    Planar,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocJoint {
    pub name: String,
    pub kind: DocJointKind,
    pub parent: String,
    pub child: String,
    /// Pose of the joint frame in the parent link frame.
    pub origin: DocPose,
    /// Unit axis in the joint frame (revolute and prismatic joints only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<[f64; 3]>,
    /// One per variable: none for fixed, one for revolute/prismatic, three for planar.
    #[serde(default)]
    pub limits: Vec<DocLimit>,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocLimit {
    pub lo: f64,
    pub hi: f64,
    /// The variable lives on the circle `[lo, hi)`; any value is allowed.
    #[serde(default)]
    pub wraps: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocTool {
    pub name: String,
    pub link: String,
    pub offset: DocPose,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocHand {
    pub name: String,
    pub fingers: Vec<String>,
    pub tool: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocGroup {
    pub name: String,
    pub joints: Vec<String>,
}

/// A state of the plan: the configuration, which link holds which object, every movable
/// object's world pose (a held object's pose is where its link carries it) and the set facts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocState {
    pub q: Vec<f64>,
    #[serde(default)]
    pub attached: BTreeMap<String, String>,
    #[serde(default)]
    pub objects: BTreeMap<String, DocPose>,
    /// Sorted, without duplicates.
    #[serde(default)]
    pub facts: Vec<String>,
}

/// One step of the plan. `action` names the action that produced it (given by the caller).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DocSegment {
    /// Waypoints of one group's variables, in the group's order; the first is where the
    /// group is when the segment starts.
    Motion {
        action: String,
        group: String,
        path: Vec<Vec<f64>>,
    },
    /// `object` becomes rigidly attached to `link` where it is now.
    Attach {
        action: String,
        object: String,
        link: String,
    },
    /// `object` is released and rests at `pose`.
    Detach {
        action: String,
        object: String,
        pose: DocPose,
    },
    /// A discrete fact is set (`value` true) or cleared.
    Fact {
        action: String,
        fact: String,
        value: bool,
    },
}

impl DocSegment {
    pub fn action(&self) -> &str {
        match self {
            DocSegment::Motion { action, .. }
            | DocSegment::Attach { action, .. }
            | DocSegment::Detach { action, .. }
            | DocSegment::Fact { action, .. } => action,
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            DocSegment::Motion { .. } => "motion",
            DocSegment::Attach { .. } => "attach",
            DocSegment::Detach { .. } => "detach",
            DocSegment::Fact { .. } => "fact",
        }
    }
}

impl Document {
    /// The document as indented JSON. Non-finite numbers have no JSON form and come out as
    /// `null`, which [`Document::from_json`] then refuses; the recorder writes what the
    /// search produced, so such a number is a bug upstream that the reader makes visible.
    ///
    /// Arrays of plain numbers (poses, waypoints, `q`) are kept on one line each, so that a
    /// long path reads as one row per waypoint.
    pub fn to_json_pretty(&self) -> String {
        // Serialization cannot fail: every map key is a string and every type is plain data.
        let text =
            serde_json::to_string_pretty(self).expect("plan documents have only string map keys");
        inline_scalar_arrays(&text)
    }

    /// Reads a document. The error names the line and column where reading stopped, and
    /// says whether the text is not JSON at all or JSON of the wrong shape.
    pub fn from_json(text: &str) -> Result<Document, String> {
        let doc: Document = serde_json::from_str(text).map_err(|e| {
            let what = match e.classify() {
                serde_json::error::Category::Data => "does not match the ctask-plan/1 format",
                serde_json::error::Category::Eof => "ends early",
                serde_json::error::Category::Syntax | serde_json::error::Category::Io => {
                    "is not valid JSON"
                }
            };
            format!("the plan document {what}: {e}")
        })?;
        if doc.format != FORMAT {
            return Err(format!(
                "the plan document has format `{}`; this reader understands `{FORMAT}`",
                doc.format
            ));
        }
        Ok(doc)
    }
}

/// Rewrites every array of serde_json's pretty output that holds only numbers and literals
/// (`true`, `false`, `null`) as `[a, b, c]` on one line. Strings are skipped over whole, so a
/// bracket inside a string is never taken for an array.
fn inline_scalar_arrays(pretty: &str) -> String {
    let bytes = pretty.as_bytes();
    let mut out = String::with_capacity(pretty.len());
    let mut i = 0;
    let mut copied = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                // Skip the string, honouring backslash escapes.
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            b'[' => {
                let close = bytes[i + 1..]
                    .iter()
                    .position(|b| matches!(b, b']' | b'[' | b'{' | b'"'))
                    .map(|k| i + 1 + k);
                match close {
                    Some(j) if bytes[j] == b']' => {
                        out.push_str(&pretty[copied..i]);
                        let items: Vec<&str> = pretty[i + 1..j]
                            .split(',')
                            .map(str::trim)
                            .filter(|t| !t.is_empty())
                            .collect();
                        out.push('[');
                        out.push_str(&items.join(", "));
                        out.push(']');
                        i = j + 1;
                        copied = i;
                    }
                    _ => i += 1,
                }
            }
            _ => i += 1,
        }
    }
    out.push_str(&pretty[copied.min(pretty.len())..]);
    out
}

/// `[x, y, z, qw, qx, qy, qz]` of a pose.
pub fn pose_to_doc(p: &Pose) -> DocPose {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    [t.x, t.y, t.z, q.w, q.i, q.j, q.k]
}

/// A pose from its array form: every number finite and the quaternion of unit norm within
/// [`QUATERNION_NORM_TOLERANCE`] (then normalized).
pub fn pose_from_doc(p: &DocPose) -> Result<Pose, String> {
    if let Some(i) = p.iter().position(|v| !v.is_finite()) {
        return Err(format!("pose entry {i} is not a finite number"));
    }
    let q = Quaternion::new(p[3], p[4], p[5], p[6]);
    let n = q.norm();
    if (n - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(format!(
            "the pose's quaternion has norm {n} (a rotation needs norm 1)"
        ));
    }
    Ok(Pose::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(q),
    ))
}

fn arr(v: &Vector3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn pt(p: &Point3) -> [f64; 3] {
    [p.x, p.y, p.z]
}

pub fn shape_to_doc(s: &Shape) -> DocShape {
    match s {
        Shape::Box { half_extents } => DocShape::Box {
            half_extents: arr(half_extents),
        },
        Shape::Cylinder {
            radius,
            half_height,
        } => DocShape::Cylinder {
            r: *radius,
            h: 2.0 * half_height,
        },
        Shape::Sphere { radius } => DocShape::Sphere { r: *radius },
        Shape::Capsule { a, b, radius } => DocShape::Capsule {
            a: pt(a),
            b: pt(b),
            r: *radius,
        },
        Shape::ConvexMesh { points } => DocShape::ConvexMesh {
            points: points.iter().map(pt).collect(),
        },
    }
}

/// The ctask-geom shape. Sizes are not checked here: the robot builder and the world check
/// them when the shape is used and report a bad size with the owner's name.
pub fn shape_from_doc(s: &DocShape) -> Shape {
    let p = |a: &[f64; 3]| Point3::new(a[0], a[1], a[2]);
    match s {
        DocShape::Box { half_extents: h } => Shape::cuboid(h[0], h[1], h[2]),
        DocShape::Cylinder { r, h } => Shape::cylinder(*r, 0.5 * h),
        DocShape::Sphere { r } => Shape::sphere(*r),
        DocShape::Capsule { a, b, r } => Shape::capsule(p(a), p(b), *r),
        DocShape::ConvexMesh { points } => Shape::ConvexMesh {
            points: points.iter().map(p).collect(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_have_the_documented_json_shape() {
        let cases = [
            (
                Shape::cuboid(0.1, 0.2, 0.3),
                r#"{"box":{"half_extents":[0.1,0.2,0.3]}}"#,
            ),
            (
                Shape::cylinder(0.035, 0.06),
                r#"{"cylinder":{"r":0.035,"h":0.12}}"#,
            ),
            (Shape::sphere(0.5), r#"{"sphere":{"r":0.5}}"#),
            (
                Shape::capsule(Point3::origin(), Point3::new(1.0, 0.0, 0.0), 0.25),
                r#"{"capsule":{"a":[0.0,0.0,0.0],"b":[1.0,0.0,0.0],"r":0.25}}"#,
            ),
            (
                Shape::ConvexMesh {
                    points: vec![Point3::origin(), Point3::new(0.5, 0.0, 1.0)],
                },
                r#"{"convex_mesh":{"points":[[0.0,0.0,0.0],[0.5,0.0,1.0]]}}"#,
            ),
        ];
        for (shape, json) in cases {
            let d = shape_to_doc(&shape);
            assert_eq!(serde_json::to_string(&d).expect("plain data"), json);
            assert_eq!(shape_from_doc(&d), shape);
        }
    }

    #[test]
    fn number_arrays_go_on_one_line_and_strings_are_left_alone() {
        let v = serde_json::json!({
            "path": [[0.0, 1.5], [2.0, -3.0]],
            "name": "a [1, 2] \\\" [3]",
            "empty": [],
            "flags": [true, null],
        });
        let pretty = serde_json::to_string_pretty(&v).expect("plain data");
        let inlined = inline_scalar_arrays(&pretty);
        assert!(inlined.contains("[0.0, 1.5],\n"), "{inlined}");
        assert!(inlined.contains("[true, null]"), "{inlined}");
        assert!(inlined.contains(r#""a [1, 2] \\\" [3]""#), "{inlined}");
        let back: serde_json::Value = serde_json::from_str(&inlined).expect("still JSON");
        assert_eq!(back, v);
    }

    #[test]
    fn poses_round_trip_and_bad_quaternions_are_refused() {
        let p = ctask_geom::pose_from_xyz_rpy([1.0, -2.0, 0.5], [0.1, 0.2, 0.3]);
        let back = pose_from_doc(&pose_to_doc(&p)).expect("a unit quaternion");
        assert!((back.translation.vector - p.translation.vector).norm() < 1e-15);
        assert!(back.rotation.angle_to(&p.rotation) < 1e-12);
        // Rounded by hand: accepted and normalized.
        let r = pose_from_doc(&[0.0, 0.0, 0.0, 0.707, 0.0, 0.0, 0.707]).expect("near unit");
        assert!((r.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        assert!(pose_from_doc(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
        assert!(pose_from_doc(&[f64::NAN, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).is_err());
    }
}
