//! The world of a task as the runtime sees it: the checked robot becomes a `ctask_geom`
//! kinematic tree (a planar base joint when the robot drives, a prismatic finger joint per
//! hand, a tool frame per hand), surfaces and obstacles become fixed collision geometry,
//! objects become movables and regions stay collision-free volumes.

use ctask_check::model::{self, EntityKind, GroupKind, JointKind as MJointKind, Model, Task};
use ctask_geom::{
    CollisionConfig, CollisionModel, JointKind, Pose, Robot, RobotBuilder, Shape, VarLimit,
    Vector3, World,
};
use ctask_robot::{GeoState, Movable, Region, Scene};
use nalgebra::Unit;
use std::collections::BTreeSet;

/// The largest joint-space step between checked states on an edge: 0.01 rad or m, the
/// resolution of ctask's motion benchmark.
pub const MAX_STEP: f64 = 0.01;

/// The name of the root link added under a robot with a planar base.
pub const WORLD_LINK: &str = "world";

/// The most links a robot `ctask run` plans for has (see [`ctask_geom::MAX_ROBOT_LINKS`]).
pub const MAX_LINKS: usize = ctask_geom::MAX_ROBOT_LINKS;

/// The most pairs of collision shapes a robot's self-collision check may test.
pub use ctask_geom::MAX_SHAPE_PAIRS;

/// The variable layout of a compiled robot, for looking up groups and configurations.
#[derive(Clone, Debug)]
pub struct RobotLayout {
    /// The robot's variables of each model group, in the group's configuration order.
    pub group_vars: Vec<Vec<usize>>,
    /// For each model hand: its finger variables and its tool.
    pub hands: Vec<(Vec<usize>, ctask_geom::ToolId)>,
}

impl RobotLayout {
    /// The finger values that open hand `h` to `width`: a hand's own finger joint takes the
    /// width, and each of the robot's finger joints its share of it.
    pub fn finger_values(&self, h: usize, width: f64) -> Vec<f64> {
        let n = self.hands[h].0.len().max(1);
        vec![width / n as f64; n]
    }
}

/// A task's scene, its start state and how the model's names map onto it.
#[derive(Debug)]
pub struct TaskWorld {
    pub scene: Scene,
    pub start: GeoState,
    pub layout: RobotLayout,
    /// Self-collision pairs left out because the links touch in the start configuration.
    pub touching_pairs: usize,
    /// Where a URDF robot came from, as the plan document records it.
    pub robot_source: Option<ctask_plan::DocRobotSource>,
}

/// The finger joint of a hand.
pub fn finger_joint(hand: &str) -> String {
    format!("{hand}.finger")
}

/// Builds the geometric robot. Variable order: the base (x, y, yaw) first when there is one,
/// then the model's movable joints in order, then one finger per hand that has no finger
/// joints of the robot's own. `spheres` takes the links' shapes from the spherized URDF
/// the robot names instead of their own.
pub fn build_robot(r: &model::Robot, spheres: bool) -> Result<(Robot, RobotLayout), String> {
    let mut b = RobotBuilder::new(r.name.clone());
    if let Some(base) = &r.base {
        b.link(WORLD_LINK);
        let yaw = match base.yaw {
            None => VarLimit::angle(),
            Some(iv) => VarLimit::new(iv.lo, iv.hi),
        };
        b.joint(
            "base",
            JointKind::Planar,
            WORLD_LINK,
            &r.links[0].name,
            Pose::identity(),
            vec![
                VarLimit::new(base.x.lo, base.x.hi),
                VarLimit::new(base.y.lo, base.y.hi),
                yaw,
            ],
        );
    }
    let use_spheres = spheres && r.collision.spheres.len() == r.links.len();
    for (i, l) in r.links.iter().enumerate() {
        b.link(l.name.clone());
        let shapes = if use_spheres {
            &r.collision.spheres[i]
        } else {
            &l.shapes
        };
        for (s, p) in shapes {
            b.geometry(&l.name, s.geometry(), p.geometry());
        }
    }
    for j in &r.joints {
        let axis = Unit::new_normalize(Vector3::new(j.axis[0], j.axis[1], j.axis[2]));
        let (kind, limits) = match j.kind {
            MJointKind::Fixed => (JointKind::Fixed, vec![]),
            MJointKind::Revolute => (
                JointKind::Revolute { axis },
                vec![VarLimit::new(j.limits.lo, j.limits.hi)],
            ),
            MJointKind::Prismatic => (
                JointKind::Prismatic { axis },
                vec![VarLimit::new(j.limits.lo, j.limits.hi)],
            ),
        };
        b.joint(
            j.name.clone(),
            kind,
            &r.links[j.parent.idx()].name,
            &r.links[j.child.idx()].name,
            j.origin.geometry(),
            limits,
        );
    }
    for h in &r.hands {
        if !h.fingers.is_empty() {
            // The robot's own finger joints open and close the hand.
            b.tool(
                h.name.clone(),
                &r.links[h.link.idx()].name,
                h.tcp.geometry(),
            );
            let names: Vec<&str> = h
                .fingers
                .iter()
                .map(|j| r.joints[j.idx()].name.as_str())
                .collect();
            b.hand(h.name.clone(), &names, &h.name);
            continue;
        }
        let fingers = format!("{}.fingers", h.name);
        b.link(fingers.clone());
        let (lo, hi) = (h.open.min(h.closed), h.open.max(h.closed));
        b.joint(
            finger_joint(&h.name),
            JointKind::Prismatic {
                axis: Unit::new_normalize(Vector3::y()),
            },
            &r.links[h.link.idx()].name,
            &fingers,
            h.tcp.geometry(),
            vec![VarLimit::new(lo, hi)],
        );
        b.tool(
            h.name.clone(),
            &r.links[h.link.idx()].name,
            h.tcp.geometry(),
        );
        b.hand(h.name.clone(), &[&finger_joint(&h.name)], &h.name);
    }
    let joint_names = |g: &model::Group| -> Vec<String> {
        let mut names = Vec::new();
        let joints = match &g.kind {
            GroupKind::Base => {
                names.push("base".to_string());
                &[][..]
            }
            GroupKind::Joints(j) => &j[..],
            GroupKind::BaseAndJoints(j) => {
                names.push("base".to_string());
                &j[..]
            }
        };
        names.extend(joints.iter().map(|j| r.joints[j.idx()].name.clone()));
        names
    };
    for g in &r.groups {
        let names = joint_names(g);
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        b.group(g.name.clone(), &refs);
    }
    for h in &r.hands {
        if r.group(&h.name).is_none() {
            let names = hand_joints(r, h);
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            b.group(h.name.clone(), &refs);
        }
    }
    let robot = b
        .build()
        .map_err(|e| format!("robot `{}`: {e:?}", r.name))?;
    let mut group_vars = Vec::new();
    for g in &r.groups {
        let ids: Option<Vec<_>> = joint_names(g)
            .iter()
            .map(|n| robot.joint_by_name(n))
            .collect();
        let ids = ids.ok_or_else(|| format!("group `{}` names a missing joint", g.name))?;
        group_vars.push(robot.group_vars(&ids));
    }
    let mut hands = Vec::new();
    for h in &r.hands {
        let mut vars = Vec::new();
        for name in hand_joints(r, h) {
            let j = robot
                .joint_by_name(&name)
                .ok_or("a hand lost its finger joint")?;
            vars.push(robot.joint(j).first_var);
        }
        let tool = robot
            .tool_by_name(&h.name)
            .ok_or("a hand lost its tool frame")?;
        hands.push((vars, tool));
    }
    Ok((robot, RobotLayout { group_vars, hands }))
}

/// The joints that open and close a hand: the robot's finger joints, or the hand's own.
fn hand_joints(r: &model::Robot, h: &model::Hand) -> Vec<String> {
    if h.fingers.is_empty() {
        vec![finger_joint(&h.name)]
    } else {
        h.fingers
            .iter()
            .map(|j| r.joints[j.idx()].name.clone())
            .collect()
    }
}

/// The link pairs of `robot` checked against each other: every pair but the ones the
/// robot's SRDF disables, or, without one, the pairs three or more joints apart.
fn checked_pairs(r: &model::Robot, robot: &Robot) -> Vec<(ctask_geom::LinkId, ctask_geom::LinkId)> {
    let Some(disabled) = &r.disabled_pairs else {
        return self_pairs(robot);
    };
    let id = |l: model::LinkId| robot.link_by_name(&r.links[l.idx()].name);
    let off: std::collections::HashSet<(usize, usize)> = disabled
        .iter()
        .filter_map(|&(a, b)| {
            let (a, b) = (id(a)?.idx(), id(b)?.idx());
            Some((a.min(b), a.max(b)))
        })
        .collect();
    let n = robot.links().len();
    let mut pairs = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            if !off.contains(&(a, b)) {
                pairs.push((
                    ctask_geom::LinkId::from_idx(a),
                    ctask_geom::LinkId::from_idx(b),
                ));
            }
        }
    }
    pairs
}

/// Links joined by at most two joints are not tested against each other: short links of a
/// chain overlap their neighbours' neighbours at the joints by design.
fn self_pairs(robot: &Robot) -> Vec<(ctask_geom::LinkId, ctask_geom::LinkId)> {
    use ctask_geom::LinkId;
    let n = robot.links().len();
    let parent = |l: usize| {
        robot
            .link(LinkId::from_idx(l))
            .parent_joint
            .map(|j| robot.joint(j).parent.idx())
    };
    // The pairs at most two joints apart: a link and its parent, its grandparent, and its
    // siblings. Found link by link rather than by walking every pair's ancestors, which is
    // quartic in a chain's length.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut near: std::collections::HashSet<(usize, usize)> = std::collections::HashSet::new();
    let key = |a: usize, b: usize| (a.min(b), a.max(b));
    for l in 0..n {
        if let Some(p) = parent(l) {
            children[p].push(l);
            near.insert(key(l, p));
            if let Some(g) = parent(p) {
                near.insert(key(l, g));
            }
        }
    }
    for cs in &children {
        for (k, &a) in cs.iter().enumerate() {
            for &b in &cs[k + 1..] {
                near.insert(key(a, b));
            }
        }
    }
    let mut pairs = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            if !near.contains(&(a, b)) {
                pairs.push((LinkId::from_idx(a), LinkId::from_idx(b)));
            }
        }
    }
    pairs
}

/// The scene and start state of `task`.
pub fn task_world(model: &Model, task: &Task) -> Result<TaskWorld, String> {
    let world = &model.worlds[task.world.idx()];
    let Some(sc) = world.scene() else {
        return Err(format!(
            "the world `{}` is a gate world, which `ctask run` does not plan in",
            world.name
        ));
    };
    let Some(rid) = task.robot else {
        return Err(format!("the world `{}` has no robot", world.name));
    };
    let mr = &model.robots[rid.idx()];
    let spheres = matches!(
        mr.collision.kind,
        model::CollisionKind::Spheres | model::CollisionKind::Both
    );
    let (robot, layout) = build_robot(mr, spheres)?;
    // `collision both`: the same robot with its own shapes checks every planned motion.
    let mut hull_robot = if mr.collision.kind == model::CollisionKind::Both {
        Some(build_robot(mr, false)?.0)
    } else {
        None
    };
    if robot.links().len() > MAX_LINKS {
        return Err(format!(
            "the robot `{}` has {} links; `ctask run` plans for robots of at most {MAX_LINKS} links",
            mr.name,
            robot.links().len()
        ));
    }
    let mut fixed = World::new();
    fixed.set_floor(sc.floor);
    let mut movables = Vec::new();
    let mut regions = Vec::new();
    let mut objects = Vec::new();
    for e in &sc.entities {
        let shape = e.shape.geometry();
        let pose = e.pose.geometry();
        match e.kind {
            EntityKind::Surface | EntityKind::Obstacle => {
                fixed
                    .add_object(e.name.clone(), shape, World::WORLD, pose)
                    .map_err(|err| format!("`{}`: {err:?}", e.name))?;
            }
            EntityKind::Object => {
                movables.push(Movable {
                    name: e.name.clone(),
                    shape,
                });
                objects.push(pose);
            }
            EntityKind::Region => regions.push(Region {
                name: e.name.clone(),
                shape,
                pose,
            }),
        }
    }
    // The start configuration: the placement for the base, zero (or the nearest limit) for
    // every joint, hands open.
    let limits = robot.var_limits();
    let mut q: Vec<f64> = limits.iter().map(|l| 0.0f64.clamp(l.lo, l.hi)).collect();
    let placement = sc.robots.iter().find(|p| p.robot == rid);
    let mut robot = robot;
    if let Some(p) = placement {
        if mr.base.is_some() {
            q[0] = p.x;
            q[1] = p.y;
            q[2] = p.yaw;
            if p.z != 0.0 {
                robot.base_pose = Pose::translation(0.0, 0.0, p.z);
            }
        } else {
            robot.base_pose = Pose::new(Vector3::new(p.x, p.y, p.z), Vector3::z() * p.yaw);
        }
    }
    if let Some(h) = &mut hull_robot {
        h.base_pose = robot.base_pose;
    }
    for (i, h) in mr.hands.iter().enumerate() {
        for (var, x) in layout.hands[i]
            .0
            .iter()
            .zip(layout.finger_values(i, h.open))
        {
            q[*var] = x;
        }
    }
    if let Some((g, values)) = placement.and_then(|p| p.config.as_ref()) {
        for (var, x) in layout.group_vars[g.idx()].iter().zip(values) {
            q[*var] = *x;
        }
    }
    let (collision, touching_pairs) = self_collision(mr, &robot, &q)?;
    let hull_check = match hull_robot {
        Some(robot) => {
            let (collision, _) = self_collision(mr, &robot, &q)?;
            Some(ctask_robot::HullCheck { robot, collision })
        }
        None => None,
    };
    let n = movables.len();
    let scene = Scene {
        robot,
        fixed,
        movables,
        regions,
        collision,
        max_step: MAX_STEP,
        edge_cost: ctask_robot::EdgeCost::default(),
        hull_check,
    };
    let mut start = GeoState {
        q,
        objects,
        held: vec![None; n],
        facts: BTreeSet::new(),
    };
    ctask_robot::settle(&scene, &mut start);
    Ok(TaskWorld {
        scene,
        start,
        layout,
        touching_pairs,
        robot_source: robot_source(mr),
    })
}

/// The link pairs of `robot` checked against each other in configuration `q`, and how
/// many were left out because they touch there.
fn self_collision(
    mr: &model::Robot,
    robot: &Robot,
    q: &[f64],
) -> Result<(CollisionConfig, usize), String> {
    let mut collision = CollisionConfig {
        self_pairs: checked_pairs(mr, robot),
    };
    let shape_pairs = collision.geometry_pairs(robot);
    if shape_pairs > MAX_SHAPE_PAIRS {
        return Err(format!(
            "the robot `{}` would test {shape_pairs} pairs of collision shapes against each other; `ctask run` tests at most {MAX_SHAPE_PAIRS} (fewer links, or fewer shapes per link)",
            mr.name
        ));
    }
    // Pairs already touching at the start are modelling overlaps, not collisions to avoid.
    let before = collision.self_pairs.len();
    let empty = World::new();
    let mut links = vec![Pose::identity(); robot.links().len()];
    ctask_geom::forward_kinematics(robot, q, &mut links);
    let probe = CollisionModel::new(robot, &empty, collision.clone());
    let mut ws = probe.workspace();
    let touching: std::collections::HashSet<(ctask_geom::LinkId, ctask_geom::LinkId)> = probe
        .self_contacts(&links, &mut ws)
        .into_iter()
        .flat_map(|(a, b)| [(a, b), (b, a)])
        .collect();
    collision.self_pairs.retain(|p| !touching.contains(p));
    let touching_pairs = before - collision.self_pairs.len();
    Ok((collision, touching_pairs))
}

/// The files a URDF robot was read from, as the plan document records them.
/// The robot's files as the plan document records them. Paths are made absolute (against
/// the working directory of the run, without touching the file system), so that `ctask
/// validate` finds the files from any folder; `written` keeps each as the file wrote it.
fn robot_source(mr: &model::Robot) -> Option<ctask_plan::DocRobotSource> {
    let f = mr.files.as_ref()?;
    let absolute = |p: &str| -> String {
        std::path::absolute(p)
            .ok()
            .and_then(|a| a.to_str().map(String::from))
            .unwrap_or_else(|| p.to_string())
    };
    let file = |r: &model::FileRef| ctask_plan::DocFile {
        path: absolute(&r.path),
        written: r.written.clone(),
        sha256: r.sha256.clone(),
    };
    Some(ctask_plan::DocRobotSource {
        urdf: file(&f.urdf),
        srdf: f.srdf.as_ref().map(file),
        collision: match mr.collision.kind {
            model::CollisionKind::Hulls => ctask_plan::DocCollision::Hulls,
            model::CollisionKind::Spheres => ctask_plan::DocCollision::Spheres,
            model::CollisionKind::Both => ctask_plan::DocCollision::Both,
            model::CollisionKind::Decomposed => ctask_plan::DocCollision::Decomposed,
        },
        spheres: f.spheres.as_ref().map(file),
        package_path: f.package_path.iter().map(|p| absolute(p)).collect(),
        meshes: f
            .meshes
            .iter()
            .map(|m| ctask_plan::DocMeshFile {
                uri: m.uri.clone(),
                path: absolute(&m.path),
                sha256: m.sha256.clone(),
            })
            .collect(),
    })
}

/// The radius of a sphere about the shape's centre that contains it.
pub fn bounding_radius(s: &Shape) -> f64 {
    match s {
        Shape::Box { half_extents } => half_extents.norm(),
        Shape::Cylinder {
            radius,
            half_height,
        } => (radius * radius + half_height * half_height).sqrt(),
        Shape::Sphere { radius } => *radius,
        Shape::Capsule { a, b, radius } => a.coords.norm().max(b.coords.norm()) + radius,
        Shape::ConvexMesh { points } => points.iter().map(|p| p.coords.norm()).fold(0.0, f64::max),
    }
}
