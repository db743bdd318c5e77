//! Robots: a planar base, serial chains, hands, groups and configurations, written in the
//! `.ctask` file or read from URDF (ctask-geom's reader, collision meshes included) and
//! completed in the `.ctask` file.

use std::f64::consts::PI;
use std::sync::Arc;

use ctask_geom::{srdf, urdf};
use ctask_syntax::ctask::ast;
use ctask_syntax::pddl::hash::{FastMap, FastSet};
use ctask_syntax::{Diagnostic, FileId, Span};

use super::values::Quantity;
use super::{Checker, codes};
use crate::model::*;

/// How far along z a link shape reaches from its joint: where the next joint sits by default.
fn reach(shape: &Shape) -> f64 {
    match *shape {
        Shape::Box { size } => size[2],
        Shape::Cylinder { height, .. } => height,
        Shape::Sphere { .. } => 0.0,
        Shape::Capsule { length, .. } => length,
        Shape::Hull { ref points } => points.iter().map(|p| p[2]).fold(0.0, f64::max),
    }
}

/// The chains of a robot being checked: name, last link, joints (which move).
type Chains = Vec<(String, LinkId, Vec<JointId>)>;

/// What the check of one robot keeps beside the table of names, where its parts are
/// declared as they are created and looked up by name: the robot's id, its chains and
/// where its groups end.
struct Build {
    id: RobotId,
    chains: Chains,
    /// The first group whose last joint moves each link (a hand on that link moves with it).
    group_ending_at: FastMap<LinkId, usize>,
    /// The robot's parts so far put end to end (joint offsets and link shapes), kept as
    /// parts are added: an offset longer than that is suspicious, and summing every part at
    /// each offset would cost a robot of many chains the square of its size.
    length: f64,
    /// The SRDF's end effectors: name, the link a hand on it mounts on, its finger joints.
    end_effectors: Vec<(String, LinkId, Vec<JointId>)>,
    /// The URDF's mimic joints: each joint's name and the joint it follows.
    mimics: FastMap<String, String>,
}

fn norm(t: [f64; 3]) -> f64 {
    (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt()
}

/// How far a link's shapes reach from its frame, summed.
fn shapes_length(shapes: &[(Shape, Pose)]) -> f64 {
    shapes
        .iter()
        .map(|(s, p)| reach(s) + norm(p.translation))
        .sum()
}

impl Checker<'_> {
    pub(super) fn robot(&mut self, file: FileId, r: &ast::Robot, _span: Span) {
        let mut robot = Robot {
            name: r.name.text.to_string(),
            span: r.name.span,
            source: RobotSource::Inline,
            base: None,
            links: vec![Link {
                name: "base".into(),
                parent_joint: None,
                shapes: Vec::new(),
            }],
            joints: Vec::new(),
            groups: Vec::new(),
            hands: Vec::new(),
            configs: Vec::new(),
            srdf: None,
            disabled_pairs: None,
            collision: CollisionModelChoice::default(),
            files: None,
        };
        let mut end_effectors = Vec::new();
        let mut mimics = FastMap::default();
        if let Some(u) = &r.urdf
            && let Some(id) = self.load_file(file, u, "URDF file")
        {
            robot.source = RobotSource::Urdf(self.sources.get(id).path.clone());
            let read = self.urdf(id, u.span, &mut robot);
            // Decomposed meshes replace the URDF's shapes before anything (a base's
            // footprint, the robot's length) is added to or measured on them.
            if let Some(u) = &read
                && decomposed(r)
            {
                for (link, shapes) in robot.links.iter_mut().zip(decomposed_shapes(u)) {
                    link.shapes = shapes;
                }
            }
            let path = self.sources.get(id).path.clone();
            robot.files = Some(RobotFiles {
                urdf: self.file_ref(id, u),
                srdf: None,
                spheres: None,
                package_path: self.package_path(),
                meshes: read.as_ref().map_or_else(Vec::new, |u| {
                    u.mesh_files()
                        .into_iter()
                        .map(|(uri, m)| MeshRef {
                            uri,
                            path: super::join_relative(&path, &m.path),
                            sha256: m.sha256,
                        })
                        .collect()
                }),
            });
            if let Some(read) = &read {
                mimics = read
                    .joints
                    .iter()
                    .filter_map(|j| Some((j.name.clone(), j.mimic.clone()?)))
                    .collect();
            }
            if let Some(s) = &r.srdf
                && let Some(sid) = self.load_file(file, s, "SRDF file")
            {
                robot.srdf = Some(self.sources.get(sid).path.clone());
                let srdf = self.file_ref(sid, s);
                if let Some(f) = &mut robot.files {
                    f.srdf = Some(srdf);
                }
                if let Some(read) = read {
                    end_effectors = self.srdf(sid, s.span, &read, &mut robot);
                }
            }
        }
        // Chains remember their last link, so hands and later chains can mount on them.
        let mut b = Build {
            id: self.names.open_robot(),
            chains: Vec::new(),
            group_ending_at: FastMap::default(),
            length: robot
                .joints
                .iter()
                .map(|j| norm(j.origin.translation))
                .sum::<f64>()
                + robot
                    .links
                    .iter()
                    .map(|l| shapes_length(&l.shapes))
                    .sum::<f64>(),
            end_effectors,
            mimics,
        };
        debug_assert_eq!(b.id.idx(), self.model.robots.len());
        for (i, j) in robot.joints.iter().enumerate() {
            self.names
                .declare_joint(b.id, &j.name, JointId::from_idx(i));
        }
        for (i, l) in robot.links.iter().enumerate() {
            self.names.declare_link(b.id, &l.name, LinkId::from_idx(i));
        }
        for i in 0..robot.groups.len() {
            self.group_added(&mut b, &robot, i);
        }
        // The SRDF's groups and states.
        for g in &robot.groups {
            self.names.declare_described_group(&g.name);
        }
        for c in &robot.configs {
            self.names
                .declare_robot_config(b.id, c.group, &c.name, c.span);
        }
        let mut base_span: Option<Span> = None;
        for part in &r.parts {
            match part {
                ast::RobotPart::Base(fields, span) => {
                    if let Some(first) = base_span {
                        self.push(
                            Diagnostic::error(codes::DUPLICATE, "a second base", *span)
                                .with_label(first, "the first base"),
                        );
                        continue;
                    }
                    base_span = Some(*span);
                    let base = self.base(fields, *span);
                    if let Some(fp) = &base.footprint {
                        let at = Pose::from_translation([0.0, 0.0, fp.half_height()]);
                        b.length += shapes_length(&[(fp.clone(), at)]);
                        robot.links[0].shapes.push((fp.clone(), at));
                    }
                    robot.base = Some(base);
                    robot.groups.push(Group {
                        name: "base".into(),
                        kind: GroupKind::Base,
                        span: *span,
                    });
                    self.group_added(&mut b, &robot, robot.groups.len() - 1);
                }
                ast::RobotPart::Chain(c) => self.chain(c, &mut robot, &mut b),
                ast::RobotPart::Collision(c) => self.collision(file, c, &mut robot),
                _ => {}
            }
        }
        for part in &r.parts {
            match part {
                ast::RobotPart::Group(name, members, span) => {
                    self.group(name, members, *span, &mut robot, &mut b)
                }
                ast::RobotPart::Hand(h) => self.hand(h, &mut robot, &b),
                _ => {}
            }
        }
        for part in &r.parts {
            if let ast::RobotPart::Config(c) = part {
                self.config(c, &mut robot, &b);
            }
        }
        // The hands it mounted are the names a body may use as hands.
        for h in &robot.hands {
            self.names.declare_hand(&h.name);
        }
        // Only the configurations of the first group of a name count, as in `Robot::group`.
        for c in &robot.configs {
            if let Some(g) = robot.groups.get(c.group.idx())
                && self.names.robot_group(b.id, &g.name) == Some(c.group)
            {
                self.names.declare_config(&g.name, &c.name);
            }
        }
        self.model.robots.push(robot);
    }

    /// The path as written, as resolved, and the content hash of the loaded file `id`.
    fn file_ref(&self, id: FileId, written: &ast::StrLit) -> FileRef {
        let f = self.sources.get(id);
        FileRef {
            written: written.value.clone(),
            path: f.path.clone(),
            sha256: urdf::sha256_hex(f.text.as_bytes()),
        }
    }

    /// The folders `package://` URIs are looked for in, as the loader gives them.
    fn package_path(&mut self) -> Vec<String> {
        self.loader
            .package_path()
            .into_iter()
            .filter(|p| !p.is_empty())
            .collect()
    }

    /// The collision model a robot chooses: its own shapes, the spheres of a spherized
    /// URDF of the same links, or both (spheres to plan, its own shapes to check).
    fn collision(&mut self, file: FileId, c: &ast::CollisionDef, robot: &mut Robot) {
        robot.collision.kind = c.kind;
        let own = matches!(
            c.kind,
            ast::CollisionKind::Hulls | ast::CollisionKind::Decomposed
        );
        if c.kind == ast::CollisionKind::Decomposed && robot.files.is_none() {
            self.push(Diagnostic::warning(
                codes::UNUSED,
                "`collision decomposed` decomposes the collision meshes of a URDF, and this robot is not read from one: it plans on its own shapes",
                c.span,
            ));
        }
        let Some(path) = &c.spheres else {
            if !own {
                let kind = if c.kind == ast::CollisionKind::Both {
                    "both"
                } else {
                    "spheres"
                };
                self.push(Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "`collision {kind}` names the spherized URDF file its spheres come from"
                    ),
                    c.span,
                ));
            }
            return;
        };
        if own {
            let kind = if c.kind == ast::CollisionKind::Hulls {
                "hulls"
            } else {
                "decomposed"
            };
            self.push(Diagnostic::error(
                codes::WRONG_ARITY,
                format!("`collision {kind}` takes the robot's own meshes and names no file"),
                path.span,
            ));
            return;
        }
        let Some(id) = self.load_file(file, path, "URDF file") else {
            return;
        };
        let mut spheres = Robot {
            links: Vec::new(),
            joints: Vec::new(),
            ..robot.clone()
        };
        self.urdf(id, path.span, &mut spheres);
        robot.collision.spheres_file = Some(self.sources.get(id).path.clone());
        let spheres_ref = self.file_ref(id, path);
        if let Some(f) = &mut robot.files {
            f.spheres = Some(spheres_ref);
        }
        // The spheres stand in for the links' shapes: a link of the file the robot lacks
        // is a misnamed file, and a link with shapes but no spheres would plan through
        // anything.
        for s in &spheres.links {
            if !robot.links.iter().any(|l| l.name == s.name) {
                self.push(Diagnostic::error(
                    codes::BAD_URDF,
                    format!(
                        "the spherized URDF has a link `{}`, which the robot does not have",
                        super::clip(&s.name)
                    ),
                    path.span,
                ));
            }
        }
        for l in &robot.links {
            if !l.shapes.is_empty() && !spheres.links.iter().any(|s| s.name == l.name) {
                self.push(Diagnostic::error(
                    codes::BAD_URDF,
                    format!(
                        "the spherized URDF has no link `{}`, which has collision shapes: it would have no collision shape at all",
                        super::clip(&l.name)
                    ),
                    path.span,
                ));
            }
        }
        robot.collision.spheres = robot
            .links
            .iter()
            .map(|l| {
                spheres
                    .links
                    .iter()
                    .find(|s| s.name == l.name)
                    .map(|s| s.shapes.clone())
                    .unwrap_or_default()
            })
            .collect();
    }

    /// Warns about an offset (a tool frame, a chain's mount) longer than everything else of
    /// the robot put end to end: most likely a length meant in centimetres or millimetres.
    fn offset_within_reach(&mut self, offset: &Pose, at: &ast::At, b: &Build, what: &str) {
        let length = norm(offset.translation);
        // However small the robot, an offset up to a metre is plausible.
        let reach = b.length.max(1.0);
        if length > reach {
            self.push(
                Diagnostic::warning(
                    codes::OUT_OF_RANGE,
                    format!(
                        "this {what} is {length:.2} m long, longer than the rest of the robot end to end ({reach:.2} m)"
                    ),
                    at.position.span,
                )
                .with_hint("lengths without a unit are metres; write `cm` or `mm` for smaller units"),
            );
        }
    }

    /// Declares the robot's group `i` in the table and notes the link where it ends.
    fn group_added(&mut self, b: &mut Build, robot: &Robot, i: usize) {
        let g = &robot.groups[i];
        self.names
            .declare_group(b.id, &g.name, GroupId::from_idx(i));
        if let GroupKind::Joints(j) | GroupKind::BaseAndJoints(j) = &g.kind
            && let Some(last) = j.last()
        {
            b.group_ending_at
                .entry(robot.joints[last.idx()].child)
                .or_insert(i);
        }
    }

    fn base(&mut self, fields: &[ast::Field], span: Span) -> PlanarBase {
        let mut base = PlanarBase {
            x: Interval { lo: -1.0, hi: 1.0 },
            y: Interval { lo: -1.0, hi: 1.0 },
            yaw: None,
            footprint: None,
        };
        let mut seen = [false; 2];
        for f in fields {
            match (f.name.text.as_str(), &f.value) {
                ("x", ast::Value::Range(r)) => {
                    seen[0] = true;
                    base.x = self.interval(r, Quantity::Length, false);
                }
                ("y", ast::Value::Range(r)) => {
                    seen[1] = true;
                    base.y = self.interval(r, Quantity::Length, false);
                }
                ("yaw", ast::Value::Free(_)) => base.yaw = None,
                ("yaw", ast::Value::Range(r)) => {
                    base.yaw = Some(self.interval(r, Quantity::Angle, false))
                }
                ("footprint", ast::Value::Shape(s)) => base.footprint = Some(self.shape(s)),
                ("x" | "y" | "yaw" | "footprint", v) => {
                    let want = match f.name.text.as_str() {
                        "footprint" => "a shape",
                        "yaw" => "a range or `free`",
                        _ => "a range `lo..hi`",
                    };
                    self.push(Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!("expected {want}, found {}", v.describe()),
                        v.span(),
                    ));
                }
                _ => self.unknown(
                    codes::UNKNOWN_FIELD,
                    "base field",
                    &f.name,
                    ["x", "y", "yaw", "footprint"],
                ),
            }
        }
        if !(seen[0] && seen[1]) {
            self.push(
                Diagnostic::error(
                    codes::MISSING,
                    "a planar base needs its workspace bounds `x` and `y`",
                    span,
                )
                .with_hint("for example `base planar { x: -5..5, y: -5..5, yaw: free }`"),
            );
        }
        base
    }

    /// Finds the link a chain or hand mounts on: `base` (the root), a chain (its last link),
    /// or a link by name.
    fn mount(
        &mut self,
        name: &ast::Ident,
        robot: &Robot,
        b: &Build,
        what: &str,
    ) -> Option<(LinkId, Option<usize>)> {
        if name.text == "base" {
            return Some((LinkId(0), None));
        }
        if let Some(i) = self.names.robot_chain(b.id, &name.text) {
            return Some((b.chains[i].1, Some(i)));
        }
        if let Some(l) = self.names.robot_link(b.id, &name.text) {
            return Some((l, None));
        }
        if self.diags_full() {
            self.count_dropped_error();
            return None;
        }
        let mut cands: Vec<&str> = vec!["base"];
        cands.extend(b.chains.iter().map(|c| c.0.as_str()));
        cands.extend(robot.links.iter().map(|l| l.name.as_str()));
        self.unknown(codes::UNKNOWN_ROBOT_PART, what, name, cands);
        None
    }

    fn chain(&mut self, c: &ast::Chain, robot: &mut Robot, b: &mut Build) {
        let (parent, on_chain) = self
            .mount(&c.from, robot, b, "chain or link")
            .map_or((LinkId(0), None), |m| m);
        let mut mount = match &c.at {
            Some(at) => {
                let mount = self.pose(at, &[3]);
                self.offset_within_reach(&mount, at, b, "mount offset");
                mount
            }
            // On another chain, the chain starts where that chain's last link ends, as a
            // later joint within a chain starts where the link before it ends.
            None if on_chain.is_some() => {
                let end = robot.links[parent.idx()]
                    .shapes
                    .first()
                    .map_or(0.0, |(s, _)| reach(s));
                Pose::from_translation([0.0, 0.0, end])
            }
            None => Pose::IDENTITY,
        };
        let mut prev_reach = 0.0;
        let mut last = parent;
        let mut joints = Vec::new();
        for (i, j) in c.joints.iter().enumerate() {
            if let Some(k) = self.names.robot_joint(b.id, &j.name.text) {
                let first = robot.joints[k.idx()].span;
                self.defined_twice(
                    format!("the joint `{}` is defined twice", j.name.text),
                    j.name.span,
                    first,
                );
                continue;
            }
            let own = match &j.at {
                Some(at) => self.pose(at, &[3]),
                None => Pose::from_translation([0.0, 0.0, if i == 0 { 0.0 } else { prev_reach }]),
            };
            let origin = if i == 0 { mount.compose(&own) } else { own };
            mount = Pose::IDENTITY;
            let kind = j.kind;
            let axis = match &j.axis {
                None => [0.0, 0.0, 1.0],
                Some(ast::AxisDef::Named { axis, negative, .. }) => {
                    let mut a = [0.0; 3];
                    a[*axis as usize] = if *negative { -1.0 } else { 1.0 };
                    a
                }
                Some(ast::AxisDef::Vector(v)) => self.axis_vector(v),
            };
            let limits = match (kind, &j.limit) {
                (JointKind::Fixed, _) => Interval::point(0.0),
                (JointKind::Revolute, None) => Interval { lo: -PI, hi: PI },
                (JointKind::Revolute, Some(r)) => {
                    let iv = self.interval(r, Quantity::Angle, false);
                    if iv.lo < -2.0 * PI - 1e-9 || iv.hi > 2.0 * PI + 1e-9 {
                        self.push(
                            Diagnostic::error(
                                codes::OUT_OF_LIMITS,
                                "a revolute joint's limits must lie within one turn either way (-2π..2π)",
                                r.span,
                            )
                            .with_hint("angles without a unit are radians; write `deg` for degrees"),
                        );
                    }
                    iv
                }
                (JointKind::Prismatic, Some(r)) => self.interval(r, Quantity::Length, false),
                (JointKind::Prismatic, None) => {
                    self.push(Diagnostic::error(
                        codes::MISSING,
                        format!(
                            "the prismatic joint `{}` needs a `limit` in metres",
                            j.name.text
                        ),
                        j.name.span,
                    ));
                    Interval { lo: 0.0, hi: 0.1 }
                }
            };
            let jid = JointId::from_idx(robot.joints.len());
            let child = LinkId::from_idx(robot.links.len());
            let mut shapes = Vec::new();
            prev_reach = 0.0;
            if let Some((s, at)) = &j.link {
                let shape = self.shape(s);
                prev_reach = reach(&shape);
                let pose = match at {
                    Some(at) => self.pose(at, &[3]),
                    None => Pose::from_translation([0.0, 0.0, prev_reach / 2.0]),
                };
                shapes.push((shape, pose));
            }
            self.names.declare_link(b.id, &j.name.text, child);
            self.names.declare_joint(b.id, &j.name.text, jid);
            b.length += norm(origin.translation) + shapes_length(&shapes);
            robot.links.push(Link {
                name: j.name.text.to_string(),
                parent_joint: Some(jid),
                shapes,
            });
            robot.joints.push(Joint {
                name: j.name.text.to_string(),
                kind,
                parent: last,
                child,
                origin,
                axis,
                limits,
                span: j.name.span,
            });
            if kind != JointKind::Fixed {
                joints.push(jid);
            }
            last = child;
        }
        if c.joints.is_empty() {
            self.push(Diagnostic::warning(
                codes::MISSING,
                format!("the chain `{}` has no joints", c.name.text),
                c.name.span,
            ));
        }
        if let Some(g) = self.names.robot_group(b.id, &c.name.text) {
            let first = robot.groups[g.idx()].span;
            self.defined_twice(
                format!("the group `{}` is defined twice", c.name.text),
                c.name.span,
                first,
            );
            return;
        }
        robot.groups.push(Group {
            name: c.name.text.to_string(),
            kind: GroupKind::Joints(joints.clone()),
            span: c.name.span,
        });
        self.group_added(b, robot, robot.groups.len() - 1);
        self.names.declare_chain(b.id, &c.name.text, b.chains.len());
        b.chains.push((c.name.text.to_string(), last, joints));
    }

    fn axis_vector(&mut self, v: &ast::Numbers) -> [f64; 3] {
        if v.items.len() != 3 {
            self.push(Diagnostic::error(
                codes::WRONG_ARITY,
                format!("an axis has 3 components, found {}", v.items.len()),
                v.span,
            ));
            return [0.0, 0.0, 1.0];
        }
        let a = [v.items[0].value, v.items[1].value, v.items[2].value];
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if n < 1e-9 {
            self.push(Diagnostic::error(
                codes::OUT_OF_RANGE,
                "an axis cannot be the zero vector",
                v.span,
            ));
            return [0.0, 0.0, 1.0];
        }
        [a[0] / n, a[1] / n, a[2] / n]
    }

    fn group(
        &mut self,
        name: &ast::Ident,
        members: &[ast::Ident],
        span: Span,
        robot: &mut Robot,
        b: &mut Build,
    ) {
        let mut base = false;
        let mut joints: Vec<JointId> = Vec::new();
        // Each chain or group adds its joints once, however often it is listed: a member
        // list repeating a long chain would otherwise copy it again for every mention.
        let mut chains_in = FastSet::default();
        let mut groups_in = FastSet::default();
        for m in members {
            if m.text == "base" && robot.base.is_some() {
                base = true;
            } else if let Some(c) = self.names.robot_chain(b.id, &m.text) {
                if chains_in.insert(c) {
                    joints.extend(b.chains[c].2.iter().copied());
                }
            } else if let Some(g) = self.names.robot_group(b.id, &m.text) {
                if !groups_in.insert(g) {
                    continue;
                }
                match &robot.groups[g.idx()].kind {
                    GroupKind::Base => base = true,
                    GroupKind::Joints(j) => joints.extend(j.iter().copied()),
                    GroupKind::BaseAndJoints(j) => {
                        base = true;
                        joints.extend(j.iter().copied())
                    }
                }
            } else if let Some(i) = self.names.robot_joint(b.id, &m.text) {
                if robot.joints[i.idx()].kind == JointKind::Fixed {
                    self.push(Diagnostic::error(
                        codes::WRONG_TYPE,
                        format!("the joint `{}` is fixed and cannot be in a group", m.text),
                        m.span,
                    ));
                    continue;
                }
                joints.push(i);
            } else if self.diags_full() {
                self.count_dropped_error();
            } else {
                let mut cands: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
                cands.extend(robot.groups.iter().map(|g| g.name.as_str()));
                self.unknown(codes::UNKNOWN_ROBOT_PART, "joint or group", m, cands);
            }
        }
        if let Some(g) = self.names.robot_group(b.id, &name.text) {
            let first = robot.groups[g.idx()].span;
            self.defined_twice(
                format!("the group `{}` is defined twice", name.text),
                name.span,
                first,
            );
            return;
        }
        let mut seen = FastSet::default();
        joints.retain(|j| seen.insert(*j));
        let kind = match (base, joints.is_empty()) {
            (true, true) => GroupKind::Base,
            (true, false) => GroupKind::BaseAndJoints(joints),
            (false, _) => GroupKind::Joints(joints),
        };
        robot.groups.push(Group {
            name: name.text.to_string(),
            kind,
            span,
        });
        self.group_added(b, robot, robot.groups.len() - 1);
    }

    fn hand(&mut self, h: &ast::HandDef, robot: &mut Robot, b: &Build) {
        // A hand on an SRDF end effector mounts on its parent link, with the end
        // effector's sliding joints as its fingers unless it names its own.
        let ee = b.end_effectors.iter().find(|e| e.0 == h.on.text);
        let mounted = match ee {
            Some((_, link, _)) => Some((*link, None)),
            None => self.mount(&h.on, robot, b, "chain or link"),
        };
        let Some((link, chain)) = mounted else {
            return;
        };
        let group = match chain {
            Some(i) => self.names.robot_group(b.id, &b.chains[i].0),
            None => b.group_ending_at.get(&link).map(|&g| GroupId::from_idx(g)),
        };
        let open = h.open.map_or(0.08, |n| self.length(&n));
        let closed = h.closed.map_or(0.0, |n| self.length(&n));
        for (v, n) in [(open, h.open), (closed, h.closed)] {
            if let Some(n) = n
                && v < 0.0
            {
                self.push(Diagnostic::error(
                    codes::BAD_SIZE,
                    "a finger opening cannot be negative",
                    n.span,
                ));
            }
        }
        if open < closed {
            self.push(Diagnostic::error(
                codes::BAD_RANGE,
                "the hand opens less than it closes",
                h.name.span,
            ));
        }
        let tcp = match &h.tcp {
            Some(at) => {
                let tcp = self.pose(at, &[3]);
                self.offset_within_reach(&tcp, at, b, "tool frame");
                tcp
            }
            None => Pose::IDENTITY,
        };
        if let Some(k) = self.names.robot_hand(b.id, &h.name.text) {
            let first = robot.hands[k.idx()].span;
            self.defined_twice(
                format!("the hand `{}` is defined twice", h.name.text),
                h.name.span,
                first,
            );
            return;
        }
        let fingers = match (&h.fingers, ee) {
            (Some((names, span)), _) => self.fingers(names, *span, open, closed, robot, b),
            (None, Some((_, _, f))) if (1..=2).contains(&f.len()) => f.clone(),
            (None, _) => Vec::new(),
        };
        let k = HandId::from_idx(robot.hands.len());
        self.names.declare_robot_hand(b.id, &h.name.text, k);
        robot.hands.push(Hand {
            name: h.name.text.to_string(),
            link,
            group,
            open,
            closed,
            fingers,
            tcp,
            span: h.name.span,
        });
    }

    /// The finger joints of a hand: one or two prismatic joints of the robot, each able to
    /// move its share of the opening (half of it when there are two).
    fn fingers(
        &mut self,
        names: &[ast::Ident],
        span: Span,
        open: f64,
        closed: f64,
        robot: &Robot,
        b: &Build,
    ) -> Vec<JointId> {
        if names.is_empty() || names.len() > 2 {
            self.push(Diagnostic::error(
                codes::WRONG_ARITY,
                "a hand has one or two finger joints",
                span,
            ));
            return Vec::new();
        }
        let share = names.len() as f64;
        let mut out = Vec::new();
        for n in names {
            let Some(j) = self.names.robot_joint(b.id, &n.text) else {
                if self.diags_full() {
                    self.count_dropped_error();
                } else {
                    let cands: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
                    self.unknown(codes::UNKNOWN_ROBOT_PART, "joint", n, cands);
                }
                continue;
            };
            let joint = &robot.joints[j.idx()];
            if joint.kind == JointKind::Fixed {
                // A URDF may describe a gripper's linkage with its fingers fixed open: the
                // hand is still usable, only not by moving them.
                self.push(
                    Diagnostic::warning(
                        codes::WRONG_TYPE,
                        format!(
                            "the finger joint `{}` is fixed in the robot's description, so the hand cannot move it",
                            n.text
                        ),
                        n.span,
                    )
                    .with_hint(
                        "without `fingers` the hand grasps by its tool frame, and its finger links \
                         collide where the description puts them",
                    ),
                );
                continue;
            }
            if joint.kind != JointKind::Prismatic {
                self.push(Diagnostic::error(
                    codes::WRONG_TYPE,
                    format!(
                        "the finger joint `{}` is not prismatic; a hand's fingers slide",
                        n.text
                    ),
                    n.span,
                ));
                continue;
            }
            // ctask moves each named finger on its own: a joint the URDF ties to another
            // one moves as that one does only when the hand names both.
            if let Some(leader) = b.mimics.get(n.text.as_str())
                && !names.iter().any(|m| m.text.as_str() == leader.as_str())
            {
                self.push(
                    Diagnostic::warning(
                        codes::WRONG_TYPE,
                        format!(
                            "the finger joint `{}` mimics `{leader}` in the robot's description, which this hand does not move",
                            n.text
                        ),
                        n.span,
                    )
                    .with_hint(format!(
                        "name `{leader}` among the fingers too: the hand moves each finger it names by its share of the opening, and no other joint"
                    )),
                );
            }
            let l = joint.limits;
            for w in [open, closed] {
                if !(l.lo - 1e-9..=l.hi + 1e-9).contains(&(w / share)) {
                    self.push(Diagnostic::error(
                        codes::OUT_OF_LIMITS,
                        format!(
                            "the finger joint `{}` cannot move to {:.4} (its limits are {:.4}..{:.4}), the share of the opening {w:.4}",
                            n.text,
                            w / share,
                            l.lo,
                            l.hi
                        ),
                        n.span,
                    ));
                    break;
                }
            }
            out.push(j);
        }
        if out.len() != names.len() {
            return Vec::new();
        }
        out
    }

    fn config(&mut self, c: &ast::ConfigDef, robot: &mut Robot, b: &Build) {
        let Some(g) = self.names.robot_group(b.id, &c.group.text) else {
            if self.diags_full() {
                self.count_dropped_error();
                return;
            }
            let cands: Vec<&str> = robot.groups.iter().map(|g| g.name.as_str()).collect();
            let container = format!("the robot `{}`", robot.name);
            self.unknown_in(
                codes::UNKNOWN_ROBOT_PART,
                &container,
                "group",
                &c.group,
                cands,
            );
            return;
        };
        let values = self.config_values(robot, g, &c.values);
        if let Some(first) = self.names.robot_config(b.id, g, &c.name.text) {
            self.defined_twice(
                format!(
                    "the configuration `{}` of `{}` is defined twice",
                    c.name.text, c.group.text
                ),
                c.name.span,
                first,
            );
            return;
        }
        self.names
            .declare_robot_config(b.id, g, &c.name.text, c.name.span);
        robot.configs.push(Config {
            name: c.name.text.to_string(),
            group: g,
            values,
            span: c.name.span,
        });
    }

    /// Checks the values of a configuration of `group` against its size and joint limits.
    pub(super) fn config_values(
        &mut self,
        robot: &Robot,
        g: GroupId,
        values: &ast::Numbers,
    ) -> Vec<f64> {
        let group = &robot.groups[g.idx()];
        // Each value's quantity and limits, in configuration order: the base's x, y and yaw,
        // then the joints. Looked up by position, not gathered first: a move may give one
        // value to a group of thousands of joints, and a program may hold thousands of moves.
        let joints: &[JointId] = match &group.kind {
            GroupKind::Base => &[],
            GroupKind::Joints(j) | GroupKind::BaseAndJoints(j) => j,
        };
        let base = robot
            .base
            .as_ref()
            .filter(|_| matches!(group.kind, GroupKind::Base | GroupKind::BaseAndJoints(_)));
        let nbase = if base.is_some() { 3 } else { 0 };
        let slot = |i: usize| -> (&str, Quantity, Option<Interval>) {
            match (base, i) {
                (Some(b), 0) => ("x", Quantity::Length, Some(b.x)),
                (Some(b), 1) => ("y", Quantity::Length, Some(b.y)),
                (Some(b), 2) => ("yaw", Quantity::Angle, b.yaw),
                _ => {
                    let joint = &robot.joints[joints[i - nbase].idx()];
                    let q = if joint.kind == JointKind::Prismatic {
                        Quantity::Length
                    } else {
                        Quantity::Angle
                    };
                    (joint.name.as_str(), q, Some(joint.limits))
                }
            }
        };
        let nslots = nbase + joints.len();
        if values.items.len() != nslots {
            self.push(
                Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "the group `{}` has {}, but {} {} given",
                        group.name,
                        if nslots == 1 {
                            "1 degree of freedom".to_string()
                        } else {
                            format!("{nslots} degrees of freedom")
                        },
                        super::values::count(values.items.len(), "value"),
                        super::values::is_are(values.items.len())
                    ),
                    values.span,
                )
                .with_label(group.span, "the group is defined here"),
            );
        }
        let mut out = Vec::new();
        for (i, n) in values.items.iter().enumerate().take(nslots) {
            let (name, q, lim) = slot(i);
            let v = self.quantity(n, q);
            if let Some(l) = lim
                && !(l.lo - 1e-9..=l.hi + 1e-9).contains(&v)
            {
                self.push(Diagnostic::error(
                    codes::OUT_OF_LIMITS,
                    format!(
                        "{} is outside the limits of `{name}` ({:.4}..{:.4})",
                        n.value, l.lo, l.hi
                    ),
                    n.span,
                ));
            }
            out.push(v);
        }
        out
    }

    /// Fills `robot` with the links and joints of the URDF file `id`; errors point at `at`.
    /// A file is read into links and joints once, however many robots name it.
    fn urdf(&mut self, id: FileId, at: Span, robot: &mut Robot) -> Option<Arc<urdf::Urdf>> {
        let built = match self.urdfs.get(&id) {
            Some(b) => b.clone(),
            None => {
                let len = self.sources.get(id).text.len();
                let b = if len > self.urdf_budget {
                    // Not read: reported at every robot that names the file, as its
                    // other problems would be.
                    Arc::new(BuiltUrdf {
                        parts: None,
                        urdf: None,
                        problems: vec![(
                            codes::TOO_MUCH_REFERENCED,
                            format!(
                                "this URDF file would take the URDF text this check reads past {} MiB, so it is not read",
                                super::URDF_BUDGET >> 20
                            ),
                        )],
                    })
                } else {
                    self.urdf_budget -= len;
                    Arc::new(self.build_urdf(id))
                };
                self.urdfs.insert(id, b.clone());
                b
            }
        };
        for (code, message) in &built.problems {
            self.push(Diagnostic::error(code, message.clone(), at));
        }
        if let Some((links, joints)) = &built.parts {
            robot.links.clone_from(links);
            robot.joints = joints
                .iter()
                .map(|j| Joint {
                    span: at,
                    ..j.clone()
                })
                .collect();
        }
        built.urdf.clone()
    }

    /// Takes the SRDF file `id`'s groups (their movable joints), named states (as
    /// configurations) and disabled collision pairs into `robot`, built from `urdf`. Problems
    /// are errors at `at`, the robot's SRDF path.
    fn srdf(
        &mut self,
        id: FileId,
        at: Span,
        urdf: &urdf::Urdf,
        robot: &mut Robot,
    ) -> Vec<(String, LinkId, Vec<JointId>)> {
        let srdf = match srdf::Srdf::read(&self.sources.get(id).text) {
            Ok(s) => s,
            Err(e) => {
                self.push(Diagnostic::error(
                    codes::BAD_URDF,
                    format!("this SRDF file is broken: {e}"),
                    at,
                ));
                return Vec::new();
            }
        };
        for e in srdf.check(urdf) {
            self.push(Diagnostic::error(
                codes::BAD_URDF,
                format!("this SRDF file does not fit its URDF: {e}"),
                at,
            ));
        }
        for g in &srdf.groups {
            let Ok(parts) = srdf.group_parts(&g.name, urdf) else {
                continue;
            };
            let joints: Vec<JointId> = parts
                .joints
                .iter()
                .filter(|&&j| {
                    robot
                        .joints
                        .get(j)
                        .is_some_and(|j| j.kind != JointKind::Fixed)
                })
                .map(|&j| JointId::from_idx(j))
                .collect();
            if joints.is_empty() || robot.group(&g.name).is_some() {
                continue;
            }
            robot.groups.push(Group {
                name: g.name.clone(),
                kind: GroupKind::Joints(joints),
                span: at,
            });
        }
        for s in &srdf.group_states {
            let Some(g) = robot.group(&s.group) else {
                continue;
            };
            let GroupKind::Joints(joints) = &robot.groups[g.idx()].kind else {
                continue;
            };
            let mut values = Vec::with_capacity(joints.len());
            for j in joints {
                let joint = &robot.joints[j.idx()];
                match s.values.iter().find(|(n, _)| *n == joint.name) {
                    Some((_, v)) if v.len() == 1 && joint.limits.contains(v[0]) => {
                        values.push(v[0])
                    }
                    _ => break,
                }
            }
            if values.len() != joints.len() {
                self.push(Diagnostic::error(
                    codes::BAD_URDF,
                    format!(
                        "the SRDF state `{}` of `{}` does not give every joint of the group one value within its limits",
                        s.name, s.group
                    ),
                    at,
                ));
                continue;
            }
            if robot.config(g, &s.name).is_none() {
                robot.configs.push(Config {
                    name: s.name.clone(),
                    group: g,
                    values,
                    span: at,
                });
            }
        }
        let link = |name: &str| robot.links.iter().position(|l| l.name == name);
        robot.disabled_pairs = Some(
            srdf.disabled_collisions
                .iter()
                .filter_map(|p| {
                    Some((
                        LinkId::from_idx(link(&p.link1)?),
                        LinkId::from_idx(link(&p.link2)?),
                    ))
                })
                .collect(),
        );
        srdf.end_effectors
            .iter()
            .filter_map(|e| {
                let fingers = srdf
                    .group_parts(&e.group, urdf)
                    .ok()?
                    .joints
                    .into_iter()
                    .filter(|&j| robot.joints[j].kind == JointKind::Prismatic)
                    .map(JointId::from_idx)
                    .collect();
                Some((
                    e.name.clone(),
                    LinkId::from_idx(link(&e.parent_link)?),
                    fingers,
                ))
            })
            .collect()
    }

    /// Reads the URDF file `id` (ctask-geom's reader) and its collision meshes (through
    /// the loader, relative to the URDF file) into the model's links and joints.
    fn build_urdf(&mut self, id: FileId) -> BuiltUrdf {
        let read = urdf::read_urdf(&self.sources.get(id).text);
        let mut problems: Vec<(&'static str, String)> = read.problems.iter().map(problem).collect();
        let Some(mut u) = read.urdf else {
            return BuiltUrdf {
                parts: None,
                urdf: None,
                problems,
            };
        };
        let path = self.sources.get(id).path.clone();
        let package_path = self.loader.package_path();
        let mut meshes = LoaderMeshes {
            loader: &mut *self.loader,
            urdf: &path,
        };
        let mesh_problems = urdf::load_meshes(
            &mut u,
            &path,
            &package_path,
            &mut meshes,
            &mut self.mesh_budget,
        );
        problems.extend(mesh_problems.iter().map(problem));
        BuiltUrdf {
            parts: Some(parts(&u)),
            urdf: Some(Arc::new(u)),
            problems,
        }
    }
}

/// A URDF file read into a robot's links and joints (`None` when it has no usable tree),
/// with what is wrong with it as diagnostic codes and messages, to be reported at each
/// robot that names the file.
#[derive(Debug)]
pub(super) struct BuiltUrdf {
    parts: Option<(Vec<Link>, Vec<Joint>)>,
    /// The file as read, for the SRDF that names its parts.
    urdf: Option<Arc<urdf::Urdf>>,
    problems: Vec<(&'static str, String)>,
}

/// Mesh files read through the checker's loader, relative to the URDF file.
struct LoaderMeshes<'a> {
    loader: &'a mut dyn super::SourceLoader,
    urdf: &'a str,
}

impl urdf::MeshSource for LoaderMeshes<'_> {
    fn read(&mut self, path: &str) -> Result<Vec<u8>, String> {
        self.loader.load(self.urdf, path).map(|(_, bytes)| bytes)
    }
}

/// A URDF problem as a diagnostic code and message.
fn problem(p: &urdf::UrdfProblem) -> (&'static str, String) {
    use urdf::{MeshProblem, UrdfProblem};
    let code = match p {
        UrdfProblem::BadLimits { .. } => codes::BAD_RANGE,
        UrdfProblem::Mesh {
            problem: MeshProblem::Unread { .. },
            ..
        } => codes::CANNOT_READ,
        UrdfProblem::Mesh {
            problem: MeshProblem::OverBudget { .. },
            ..
        } => codes::TOO_MUCH_REFERENCED,
        _ => codes::BAD_URDF,
    };
    (code, p.to_string())
}

fn model_pose(o: &urdf::Origin) -> Pose {
    Pose::from_rpy(o.xyz, o.rpy[0], o.rpy[1], o.rpy[2])
}

/// Whether the robot asks for its meshes decomposed (`collision decomposed`).
fn decomposed(r: &ast::Robot) -> bool {
    r.parts.iter().any(
        |p| matches!(p, ast::RobotPart::Collision(c) if c.kind == ast::CollisionKind::Decomposed),
    )
}

/// The shapes of each link of a URDF robot with its meshes decomposed into convex parts
/// (ctask-geom's decomposition), its other geometry as [`parts`] gives it.
fn decomposed_shapes(u: &urdf::Urdf) -> Vec<Vec<(Shape, Pose)>> {
    u.links
        .iter()
        .map(|l| {
            l.collisions
                .iter()
                .flat_map(|c| {
                    let pose = model_pose(&c.origin);
                    let shapes: Vec<Shape> = match &c.geometry {
                        urdf::Geometry::Mesh { .. } => c
                            .geometry
                            .decomposed()
                            .into_iter()
                            .filter_map(|s| match s {
                                ctask_geom::Shape::ConvexMesh { points } => Some(Shape::Hull {
                                    points: points.iter().map(|p| [p.x, p.y, p.z]).collect(),
                                }),
                                _ => None,
                            })
                            .collect(),
                        g => model_shape(g).into_iter().collect(),
                    };
                    shapes.into_iter().map(move |s| (s, pose))
                })
                .collect()
        })
        .collect()
}

/// The model's shape of a URDF geometry; `None` for a mesh without a hull.
fn model_shape(g: &urdf::Geometry) -> Option<Shape> {
    Some(match g {
        urdf::Geometry::Box { size } => Shape::Box { size: *size },
        urdf::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: *radius,
            height: *length,
        },
        urdf::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
        urdf::Geometry::Mesh { hull, .. } => Shape::Hull {
            points: hull.as_ref()?.iter().map(|p| [p.x, p.y, p.z]).collect(),
        },
    })
}

/// The model's links and joints of a URDF robot. A mesh without a hull (its problem is
/// reported) gives no shape; a zero axis becomes x, as it always has.
fn parts(u: &urdf::Urdf) -> (Vec<Link>, Vec<Joint>) {
    let links = u
        .links
        .iter()
        .map(|l| Link {
            name: l.name.clone(),
            parent_joint: l.parent_joint.map(JointId::from_idx),
            shapes: l
                .collisions
                .iter()
                .filter_map(|c| Some((model_shape(&c.geometry)?, model_pose(&c.origin))))
                .collect(),
        })
        .collect();
    let joints = u
        .joints
        .iter()
        .map(|j| Joint {
            name: j.name.clone(),
            kind: match j.kind {
                urdf::UrdfJointKind::Revolute | urdf::UrdfJointKind::Continuous => {
                    JointKind::Revolute
                }
                urdf::UrdfJointKind::Prismatic => JointKind::Prismatic,
                urdf::UrdfJointKind::Fixed => JointKind::Fixed,
            },
            parent: LinkId::from_idx(j.parent),
            child: LinkId::from_idx(j.child),
            origin: model_pose(&j.origin),
            axis: j.axis.unwrap_or([1.0, 0.0, 0.0]),
            limits: Interval {
                lo: j.limits.0,
                hi: j.limits.1,
            },
            span: Span::default(),
        })
        .collect();
    (links, joints)
}
