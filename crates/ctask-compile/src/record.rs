//! Recording: a search's scene, start and final states and segments become a
//! self-contained [`Document`]. The robot is written out joint by joint through
//! `ctask_geom::Robot`'s accessors, so a reader needs neither the `.ctask` file nor a URDF.

use crate::run::Executed;
use ctask_geom::{JointKind, LinkId, ObjectId, Pose, Robot, forward_kinematics};
use ctask_plan::document::{
    DocExecution, DocFloor, DocGeometry, DocGoal, DocGroup, DocHand, DocJoint, DocJointKind,
    DocLimit, DocLink, DocObject, DocRobot, DocRobotSource, DocSegment, DocState, DocStats,
    DocTool, DocTraversal, DocWorld, Document, FORMAT, Failure, ObjectKind, pose_to_doc,
    shape_to_doc,
};
use ctask_robot::{GeoState, Scene, Segment};
use std::collections::BTreeMap;

/// Everything a document is made from, as plain borrowed data.
#[derive(Debug)]
pub struct RecordInput<'a> {
    pub source: &'a str,
    pub task: &'a str,
    pub seed: u64,
    pub solved: bool,
    pub scene: &'a Scene,
    pub start: &'a GeoState,
    /// Each segment with the name of the action that produced it.
    pub segments: &'a [(String, Segment)],
    pub final_state: &'a GeoState,
    pub stats: DocStats,
    pub goal: DocGoal,
    pub failure: Option<Failure>,
    pub tree: Option<serde_json::Value>,
    pub execution: Option<&'a Executed>,
    /// Where a URDF robot came from.
    pub robot_source: Option<&'a DocRobotSource>,
}

/// Writes the document. Nothing here can fail: an index the runtime got wrong (an object
/// or link number out of range) is written as `#index`, and the validator reports the name.
pub fn record(input: RecordInput<'_>) -> Document {
    let scene = input.scene;
    let robot = &scene.robot;
    let joints = var_names(robot);
    let groups = robot
        .groups()
        .iter()
        .map(|g| {
            let names = robot
                .group_vars(&g.joints)
                .into_iter()
                .map(|v| joints[v].clone())
                .collect();
            (g.name.clone(), names)
        })
        .collect();
    // Fixed objects are written with their poses resolved to the world frame, so a reader
    // needs no frame tree.
    let mut objects: Vec<DocObject> = scene
        .fixed
        .objects()
        .iter()
        .enumerate()
        .map(|(i, o)| DocObject {
            name: o.name.clone(),
            kind: ObjectKind::Fixed,
            shape: shape_to_doc(&o.shape),
            pose: pose_to_doc(&scene.fixed.object_pose(ObjectId::from_idx(i))),
        })
        .collect();
    let start_poses = current_poses(scene, input.start);
    objects.extend(scene.movables.iter().enumerate().map(|(i, m)| {
        DocObject {
            name: m.name.clone(),
            kind: ObjectKind::Object,
            shape: shape_to_doc(&m.shape),
            pose: start_poses
                .get(i)
                .map(pose_to_doc)
                .unwrap_or_else(|| pose_to_doc(&Pose::identity())),
        }
    }));
    objects.extend(scene.regions.iter().map(|r| DocObject {
        name: r.name.clone(),
        kind: ObjectKind::Region,
        shape: shape_to_doc(&r.shape),
        pose: pose_to_doc(&r.pose),
    }));
    Document {
        format: FORMAT.to_string(),
        source: input.source.to_string(),
        task: input.task.to_string(),
        seed: input.seed,
        solved: input.solved,
        stats: input.stats,
        joints,
        groups,
        world: DocWorld {
            objects,
            floor: scene.fixed.floor().map(|z| DocFloor { z }),
            robot: robot_to_doc(scene, input.robot_source),
        },
        start: state_to_doc(scene, input.start),
        segments: input
            .segments
            .iter()
            .map(|(action, seg)| segment_to_doc(scene, action, seg))
            .collect(),
        final_state: state_to_doc(scene, input.final_state),
        goal: input.goal,
        failure: input.failure,
        tree: input.tree,
        execution: input.execution.map(|e| execution_to_doc(scene, e)),
    }
}

/// The executed motion: each traversal's segment as the robot drove it.
fn execution_to_doc(scene: &Scene, e: &Executed) -> DocExecution {
    DocExecution {
        traversal: e.traversal.clone(),
        rate: e.rate,
        edge_cost: e.edge_cost.to_string(),
        cost: e.cost,
        cost_after_plan: e.cost_after_plan,
        trace: e
            .motions
            .iter()
            .map(|(m, action, seg)| {
                let mut segment = segment_to_doc(scene, action, seg);
                if !m.forward
                    && let DocSegment::Motion { path, .. } = &mut segment
                {
                    path.reverse();
                }
                DocTraversal {
                    forward: m.forward,
                    iteration: m.iteration,
                    after_plan: m.after_plan,
                    cost: m.cost,
                    segment,
                }
            })
            .collect(),
    }
}

/// The names of the robot's variables in configuration order: a one-variable joint's
/// variable is the joint's name, a planar joint `J` has `J.x`, `J.y`, `J.yaw`.
fn var_names(robot: &Robot) -> Vec<String> {
    let mut names = Vec::with_capacity(robot.n_vars());
    for j in robot.joints() {
        match j.kind {
            JointKind::Fixed => {}
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => names.push(j.name.clone()),
            JointKind::Planar => {
                for suffix in ["x", "y", "yaw"] {
                    names.push(format!("{}.{suffix}", j.name));
                }
            }
        }
    }
    names
}

fn link_name(robot: &Robot, link: LinkId) -> String {
    robot
        .links()
        .get(link.idx())
        .map(|l| l.name.clone())
        .unwrap_or_else(|| format!("#{}", link.idx()))
}

fn object_name(scene: &Scene, object: usize) -> String {
    scene
        .movables
        .get(object)
        .map(|m| m.name.clone())
        .unwrap_or_else(|| format!("#{object}"))
}

/// The self-collision pairs as the document lists them: the pairs, or, when that is
/// shorter, the pairs of distinct links left out (a chain of a thousand links checks half a
/// million pairs and leaves out a few thousand).
#[allow(clippy::type_complexity)]
fn self_collision_to_doc(
    robot: &Robot,
    pairs: &[(LinkId, LinkId)],
) -> (Vec<[String; 2]>, Option<Vec<[String; 2]>>) {
    let name = |l: usize| link_name(robot, ctask_geom::LinkId::from_idx(l));
    let n = robot.links().len();
    let all = n * n.saturating_sub(1) / 2;
    let mut checked: Vec<(usize, usize)> = pairs
        .iter()
        .filter(|(a, b)| a != b)
        .map(|&(a, b)| (a.idx().min(b.idx()), a.idx().max(b.idx())))
        .collect();
    checked.sort_unstable();
    checked.dedup();
    if all - checked.len() >= checked.len() {
        let listed = pairs
            .iter()
            .map(|&(a, b)| [name(a.idx()), name(b.idx())])
            .collect();
        return (listed, None);
    }
    let mut except = Vec::with_capacity(all - checked.len());
    let mut next = checked.iter().peekable();
    for a in 0..n {
        for b in a + 1..n {
            if next.peek() == Some(&&(a, b)) {
                next.next();
            } else {
                except.push([name(a), name(b)]);
            }
        }
    }
    (Vec::new(), Some(except))
}

/// The robot as the document holds it. A scene with a hull check plans on spheres and is
/// validated on the hulls: the links' shapes and checked pairs are the hull check's.
fn robot_to_doc(scene: &Scene, source: Option<&DocRobotSource>) -> DocRobot {
    let robot = &scene.robot;
    let (shapes, pairs) = match &scene.hull_check {
        Some(h) => (&h.robot, &h.collision.self_pairs),
        None => (robot, &scene.collision.self_pairs),
    };
    let joint_name = |j: ctask_geom::JointId| robot.joint(j).name.clone();
    let (self_collision, self_collision_except) = self_collision_to_doc(robot, pairs);
    DocRobot {
        name: robot.name.clone(),
        base_pose: Some(pose_to_doc(&robot.base_pose)),
        links: shapes
            .links()
            .iter()
            .map(|l| DocLink {
                name: l.name.clone(),
                geometry: l
                    .geometry
                    .iter()
                    .map(|g| DocGeometry {
                        shape: shape_to_doc(&g.shape),
                        origin: pose_to_doc(&g.origin),
                    })
                    .collect(),
            })
            .collect(),
        joints: robot
            .joints()
            .iter()
            .map(|j| {
                let (kind, axis) = match &j.kind {
                    JointKind::Fixed => (DocJointKind::Fixed, None),
                    JointKind::Revolute { axis } => (DocJointKind::Revolute, Some(*axis)),
                    JointKind::Prismatic { axis } => (DocJointKind::Prismatic, Some(*axis)),
                    JointKind::Planar => (DocJointKind::Planar, None),
                };
                DocJoint {
                    name: j.name.clone(),
                    kind,
                    parent: link_name(robot, j.parent),
                    child: link_name(robot, j.child),
                    origin: pose_to_doc(&j.origin),
                    axis: axis.map(|a| [a.x, a.y, a.z]),
                    limits: j
                        .limits
                        .iter()
                        .map(|l| DocLimit {
                            lo: l.lo,
                            hi: l.hi,
                            wraps: l.wraps,
                        })
                        .collect(),
                }
            })
            .collect(),
        tools: robot
            .tools()
            .iter()
            .map(|t| DocTool {
                name: t.name.clone(),
                link: link_name(robot, t.link),
                offset: pose_to_doc(&t.offset),
            })
            .collect(),
        hands: robot
            .hands()
            .iter()
            .map(|h| DocHand {
                name: h.name.clone(),
                fingers: h.fingers.iter().map(|&f| joint_name(f)).collect(),
                tool: robot.tool(h.tool).name.clone(),
            })
            .collect(),
        groups: robot
            .groups()
            .iter()
            .map(|g| DocGroup {
                name: g.name.clone(),
                joints: g.joints.iter().map(|&j| joint_name(j)).collect(),
            })
            .collect(),
        self_collision,
        self_collision_except,
        source: source.cloned(),
    }
}

/// Every movable object's world pose in `s`: a held object is where its link carries it
/// (the state keeps its grasp-time pose, which is not where it is).
fn current_poses(scene: &Scene, s: &GeoState) -> Vec<Pose> {
    let robot = &scene.robot;
    let mut links = vec![Pose::identity(); robot.links().len()];
    if s.q.len() == robot.n_vars() {
        forward_kinematics(robot, &s.q, &mut links);
    }
    s.objects
        .iter()
        .enumerate()
        .map(|(i, p)| match s.held.get(i).copied().flatten() {
            Some(h) if h.link.idx() < links.len() => links[h.link.idx()] * h.rel,
            _ => *p,
        })
        .collect()
}

fn state_to_doc(scene: &Scene, s: &GeoState) -> DocState {
    let poses = current_poses(scene, s);
    let attached: BTreeMap<String, String> = s
        .held
        .iter()
        .enumerate()
        .filter_map(|(i, h)| h.map(|h| (object_name(scene, i), link_name(&scene.robot, h.link))))
        .collect();
    DocState {
        q: s.q.clone(),
        attached,
        objects: poses
            .iter()
            .enumerate()
            .map(|(i, p)| (object_name(scene, i), pose_to_doc(p)))
            .collect(),
        // A BTreeSet iterates in sorted order.
        facts: s.facts.iter().cloned().collect(),
    }
}

fn segment_to_doc(scene: &Scene, action: &str, seg: &Segment) -> DocSegment {
    let action = action.to_string();
    match seg {
        Segment::Motion { group, vars, path } => DocSegment::Motion {
            action,
            group: group.clone(),
            path: in_group_order(&scene.robot, group, vars, path),
        },
        Segment::Attach { object, link } => DocSegment::Attach {
            action,
            object: object_name(scene, *object),
            link: link_name(&scene.robot, *link),
        },
        Segment::Detach { object, pose } => DocSegment::Detach {
            action,
            object: object_name(scene, *object),
            pose: pose_to_doc(pose),
        },
        Segment::Fact { fact, value } => DocSegment::Fact {
            action,
            fact: fact.clone(),
            value: *value,
        },
    }
}

/// Waypoint rows in the group's variable order. The runtime lists `vars` in that order
/// already; if it listed the same variables in another order the rows are permuted, and
/// anything else is written as it is for the validator to report.
fn in_group_order(robot: &Robot, group: &str, vars: &[usize], path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let Some(g) = robot.group_by_name(group) else {
        return path.to_vec();
    };
    let order = robot.group_vars(&g.joints);
    if order == vars {
        return path.to_vec();
    }
    let Some(perm) = order
        .iter()
        .map(|v| vars.iter().position(|w| w == v))
        .collect::<Option<Vec<usize>>>()
    else {
        return path.to_vec();
    };
    if vars.len() != order.len() {
        return path.to_vec();
    }
    path.iter()
        .map(|row| {
            if row.len() == vars.len() {
                perm.iter().map(|&k| row[k]).collect()
            } else {
                row.clone()
            }
        })
        .collect()
}
