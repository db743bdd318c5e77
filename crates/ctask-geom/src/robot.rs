//! Robots as kinematic trees: links joined by fixed, revolute, prismatic and planar (mobile
//! base) joints, with collision geometry on links, tool frames, hands (finger joints and a
//! tool) and named joint groups. Everything is indexed by typed ids.

use crate::pose::{Pose, Vector3, pose_is_finite};
use crate::shapes::{Shape, ShapeError, Solid};
use nalgebra::Unit;
use std::fmt;

pub(crate) use ctask_index::index_type;

index_type!(
    /// A link of a [`Robot`].
    LinkId
);
index_type!(
    /// A joint of a [`Robot`].
    JointId
);
index_type!(
    /// A tool frame of a [`Robot`].
    ToolId
);
index_type!(
    /// A hand of a [`Robot`].
    HandId
);

/// One collision shape on a link.
#[derive(Clone, Debug)]
pub struct Geometry {
    pub shape: Shape,
    /// Pose of the shape in the link frame.
    pub origin: Pose,
    pub(crate) solid: Solid,
}

#[derive(Clone, Debug)]
pub struct Link {
    pub name: String,
    pub geometry: Vec<Geometry>,
    /// The joint whose child this link is; `None` only for the root.
    pub parent_joint: Option<JointId>,
}

/// How a joint moves its child relative to the joint frame (the parent link frame times the
/// joint origin).
#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    Fixed,
    /// Rotation by the variable about `axis` (a unit vector in the joint frame).
    Revolute {
        axis: Unit<Vector3>,
    },
    /// Translation by the variable along `axis`.
    Prismatic {
        axis: Unit<Vector3>,
    },
    /// A mobile base in the joint frame's x-y plane: variables `(x, y, yaw)`, yaw about z.
    Planar,
}

impl JointKind {
    /// How many configuration variables the joint has.
    pub fn dof(&self) -> usize {
        match self {
            JointKind::Fixed => 0,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::Planar => 3,
        }
    }
}

/// Limits of one configuration variable. A wrapping variable (a continuous joint, the yaw of
/// a mobile base) lives on the circle `[lo, hi)` with `hi - lo = 2 pi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VarLimit {
    pub lo: f64,
    pub hi: f64,
    pub wraps: bool,
}

impl VarLimit {
    pub fn new(lo: f64, hi: f64) -> Self {
        VarLimit {
            lo,
            hi,
            wraps: false,
        }
    }

    /// A variable on the circle `[-pi, pi)`.
    pub fn angle() -> Self {
        VarLimit {
            lo: -std::f64::consts::PI,
            hi: std::f64::consts::PI,
            wraps: true,
        }
    }

    /// The three variables of a planar joint free to turn anywhere on the square
    /// `[-half, half]²` of its parent's floor: x, y and the heading.
    pub fn planar(half: f64) -> Vec<VarLimit> {
        vec![
            VarLimit::new(-half, half),
            VarLimit::new(-half, half),
            VarLimit::angle(),
        ]
    }

    #[inline]
    pub fn contains(&self, v: f64) -> bool {
        // NaN fails both comparisons and is therefore never inside.
        v >= self.lo && v <= self.hi
    }
}

#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub parent: LinkId,
    pub child: LinkId,
    /// Pose of the joint frame in the parent link frame.
    pub origin: Pose,
    /// One limit per variable.
    pub limits: Vec<VarLimit>,
    /// Index of the joint's first variable in the robot's configuration vector.
    pub first_var: usize,
}

/// A frame rigidly attached to a link (a tool centre point, a camera).
#[derive(Clone, Debug)]
pub struct Tool {
    pub name: String,
    pub link: LinkId,
    pub offset: Pose,
}

/// A hand: the joints that move its fingers and the tool frame that grasps are expressed in.
#[derive(Clone, Debug)]
pub struct Hand {
    pub name: String,
    pub fingers: Vec<JointId>,
    pub tool: ToolId,
}

/// A named subset of joints planned together (an arm, the base, a hand).
#[derive(Clone, Debug)]
pub struct JointGroup {
    pub name: String,
    pub joints: Vec<JointId>,
}

/// Why a robot model was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    DuplicateName {
        what: &'static str,
        name: String,
    },
    UnknownLink(String),
    UnknownJoint(String),
    /// A link is the child of more than one joint.
    TwoParents {
        link: String,
    },
    /// Joints form a cycle or the links are not connected to one root.
    NotATree {
        detail: String,
    },
    NoLinks,
    BadAxis {
        joint: String,
    },
    BadLimits {
        joint: String,
        lo: f64,
        hi: f64,
    },
    WrongLimitCount {
        joint: String,
        expected: usize,
        got: usize,
    },
    NonFinitePose {
        what: String,
    },
    Shape {
        link: String,
        error: ShapeError,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::DuplicateName { what, name } => write!(f, "duplicate {what} name `{name}`"),
            ModelError::UnknownLink(n) => write!(f, "unknown link `{n}`"),
            ModelError::UnknownJoint(n) => write!(f, "unknown joint `{n}`"),
            ModelError::TwoParents { link } => {
                write!(f, "link `{link}` is the child of more than one joint")
            }
            ModelError::NotATree { detail } => write!(f, "the joints do not form a tree: {detail}"),
            ModelError::NoLinks => write!(f, "a robot needs at least one link"),
            ModelError::BadAxis { joint } => {
                write!(f, "joint `{joint}` has a zero or non-finite axis")
            }
            ModelError::BadLimits { joint, lo, hi } => write!(
                f,
                "joint `{joint}` has limits [{lo}, {hi}]: the lower limit must not exceed the upper, and both must be finite"
            ),
            ModelError::WrongLimitCount {
                joint,
                expected,
                got,
            } => write!(f, "joint `{joint}` needs {expected} limits, got {got}"),
            ModelError::NonFinitePose { what } => write!(f, "{what} has a non-finite pose"),
            ModelError::Shape { link, error } => write!(f, "link `{link}`: {error}"),
        }
    }
}

impl std::error::Error for ModelError {}

/// A validated kinematic tree. Joints are stored in topological order (every joint's parent
/// link is the root or the child of an earlier joint), so forward kinematics is one pass.
#[derive(Clone, Debug)]
pub struct Robot {
    pub name: String,
    links: Vec<Link>,
    joints: Vec<Joint>,
    root: LinkId,
    /// Pose of the root link in the world.
    pub base_pose: Pose,
    n_vars: usize,
    var_joint: Vec<JointId>,
    tools: Vec<Tool>,
    hands: Vec<Hand>,
    groups: Vec<JointGroup>,
    pub(crate) steps: Vec<crate::fk::FkStep>,
}

impl Robot {
    pub fn links(&self) -> &[Link] {
        &self.links
    }
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    pub fn link(&self, id: LinkId) -> &Link {
        &self.links[id.idx()]
    }
    pub fn joint(&self, id: JointId) -> &Joint {
        &self.joints[id.idx()]
    }
    pub fn root(&self) -> LinkId {
        self.root
    }
    /// Length of a full configuration vector.
    pub fn n_vars(&self) -> usize {
        self.n_vars
    }
    /// The joint that owns configuration variable `var`.
    pub fn var_joint(&self, var: usize) -> JointId {
        self.var_joint[var]
    }
    pub fn tools(&self) -> &[Tool] {
        &self.tools
    }
    pub fn tool(&self, id: ToolId) -> &Tool {
        &self.tools[id.idx()]
    }
    pub fn hands(&self) -> &[Hand] {
        &self.hands
    }
    pub fn groups(&self) -> &[JointGroup] {
        &self.groups
    }

    pub fn link_by_name(&self, name: &str) -> Option<LinkId> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .map(LinkId::from_idx)
    }
    pub fn joint_by_name(&self, name: &str) -> Option<JointId> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .map(JointId::from_idx)
    }
    pub fn tool_by_name(&self, name: &str) -> Option<ToolId> {
        self.tools
            .iter()
            .position(|t| t.name == name)
            .map(ToolId::from_idx)
    }
    pub fn group_by_name(&self, name: &str) -> Option<&JointGroup> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// The limits of every configuration variable, in order.
    pub fn var_limits(&self) -> Vec<VarLimit> {
        self.joints
            .iter()
            .flat_map(|j| j.limits.iter().copied())
            .collect()
    }

    /// The configuration variables of a set of joints, in the order given.
    pub fn group_vars(&self, joints: &[JointId]) -> Vec<usize> {
        joints
            .iter()
            .flat_map(|j| {
                let jt = &self.joints[j.idx()];
                jt.first_var..jt.first_var + jt.kind.dof()
            })
            .collect()
    }

    /// A configuration with every variable at the middle of its range (zero for wrapping
    /// variables and for ranges that contain zero, which is the natural rest pose).
    pub fn neutral(&self) -> Vec<f64> {
        self.var_limits()
            .iter()
            .map(|l| {
                if l.wraps || l.contains(0.0) {
                    0.0
                } else {
                    0.5 * (l.lo + l.hi)
                }
            })
            .collect()
    }

    /// Adds a tool frame to a built robot (URDF has none).
    pub fn add_tool(
        &mut self,
        name: impl Into<String>,
        link: LinkId,
        offset: Pose,
    ) -> Result<ToolId, ModelError> {
        let name = name.into();
        if link.idx() >= self.links.len() {
            return Err(ModelError::UnknownLink(format!("#{}", link.0)));
        }
        if !pose_is_finite(&offset) {
            return Err(ModelError::NonFinitePose {
                what: format!("tool `{name}`"),
            });
        }
        if self.tools.iter().any(|t| t.name == name) {
            return Err(ModelError::DuplicateName { what: "tool", name });
        }
        self.tools.push(Tool { name, link, offset });
        Ok(ToolId::from_idx(self.tools.len() - 1))
    }

    /// Adds a hand (finger joints and a tool) to a built robot.
    pub fn add_hand(
        &mut self,
        name: impl Into<String>,
        fingers: Vec<JointId>,
        tool: ToolId,
    ) -> Result<HandId, ModelError> {
        if tool.idx() >= self.tools.len() {
            return Err(ModelError::UnknownLink(format!("tool #{}", tool.0)));
        }
        if let Some(f) = fingers.iter().find(|f| f.idx() >= self.joints.len()) {
            return Err(ModelError::UnknownJoint(format!("#{}", f.0)));
        }
        self.hands.push(Hand {
            name: name.into(),
            fingers,
            tool,
        });
        Ok(HandId::from_idx(self.hands.len() - 1))
    }

    /// The links the robot stands on, which may touch a world's floor: the root, a planar
    /// base's link (it slides on the ground and never leaves it), and every link joined to
    /// one of these by a fixed joint. Joints come parents first, so one pass finds them.
    pub fn grounded_links(&self) -> Vec<bool> {
        let mut grounded = vec![false; self.links.len()];
        if let Some(g) = grounded.get_mut(self.root.idx()) {
            *g = true;
        }
        for j in &self.joints {
            let rigid = matches!(j.kind, JointKind::Fixed | JointKind::Planar);
            if rigid && grounded[j.parent.idx()] {
                grounded[j.child.idx()] = true;
            }
        }
        grounded
    }

    /// The joints from the root down to `link`, root first.
    pub fn chain_to(&self, link: LinkId) -> Vec<JointId> {
        let mut chain = Vec::new();
        let mut cur = link;
        while let Some(j) = self.links[cur.idx()].parent_joint {
            chain.push(j);
            cur = self.joints[j.idx()].parent;
        }
        chain.reverse();
        chain
    }
}

/// A chain of links that each turn about z, as [`RobotBuilder::planar_chain`] adds it.
#[derive(Clone, Debug)]
pub struct PlanarChain<'a> {
    /// Link `i` is named `{link}{i}`, and the joint that turns it `{joint}{i}`.
    pub link: &'a str,
    pub joint: &'a str,
    /// The link the chain hangs from.
    pub parent: &'a str,
    /// Where the first joint sits on `parent`.
    pub origin: Pose,
    /// How far along x each later joint sits from the one before.
    pub spacing: f64,
    /// How far each joint turns: one entry per link.
    pub limits: Vec<VarLimit>,
}

/// Builds a [`Robot`] from links and joints added in any order; [`RobotBuilder::build`]
/// checks that they form a tree and sorts the joints topologically.
#[derive(Clone, Debug, Default)]
pub struct RobotBuilder {
    name: String,
    links: Vec<(String, Vec<(Shape, Pose)>)>,
    joints: Vec<(String, JointKind, String, String, Pose, Vec<VarLimit>)>,
    tools: Vec<(String, String, Pose)>,
    hands: Vec<(String, Vec<String>, String)>,
    groups: Vec<(String, Vec<String>)>,
    base_pose: Option<Pose>,
}

impl RobotBuilder {
    pub fn new(name: impl Into<String>) -> Self {
        RobotBuilder {
            name: name.into(),
            ..Default::default()
        }
    }

    pub fn link(&mut self, name: impl Into<String>) -> &mut Self {
        self.links.push((name.into(), Vec::new()));
        self
    }

    /// Adds a collision shape to the most recently added link with this name.
    pub fn geometry(&mut self, link: &str, shape: Shape, origin: Pose) -> &mut Self {
        if let Some(l) = self.links.iter_mut().rev().find(|l| l.0 == link) {
            l.1.push((shape, origin));
        } else {
            // Remember the shape under a link that does not exist yet, so that build() can
            // report the unknown name instead of losing the shape silently.
            self.links
                .push((format!("\0{link}"), vec![(shape, origin)]));
        }
        self
    }

    /// Adds a joint. `limits` needs one entry per variable (none for a fixed joint).
    pub fn joint(
        &mut self,
        name: impl Into<String>,
        kind: JointKind,
        parent: &str,
        child: &str,
        origin: Pose,
        limits: Vec<VarLimit>,
    ) -> &mut Self {
        self.joints.push((
            name.into(),
            kind,
            parent.into(),
            child.into(),
            origin,
            limits,
        ));
        self
    }

    pub fn tool(&mut self, name: impl Into<String>, link: &str, offset: Pose) -> &mut Self {
        self.tools.push((name.into(), link.into(), offset));
        self
    }

    pub fn hand(&mut self, name: impl Into<String>, fingers: &[&str], tool: &str) -> &mut Self {
        self.hands.push((
            name.into(),
            fingers.iter().map(|s| s.to_string()).collect(),
            tool.into(),
        ));
        self
    }

    pub fn group(&mut self, name: impl Into<String>, joints: &[&str]) -> &mut Self {
        self.groups
            .push((name.into(), joints.iter().map(|s| s.to_string()).collect()));
        self
    }

    /// Adds the links and revolute joints of `chain` (the planar arms of the motion suite,
    /// the tests and the benchmarks) and returns the links' names, to give them shapes.
    pub fn planar_chain(&mut self, chain: &PlanarChain) -> Vec<String> {
        let mut names: Vec<String> = Vec::with_capacity(chain.limits.len());
        for (i, limit) in chain.limits.iter().enumerate() {
            let name = format!("{}{i}", chain.link);
            self.link(name.clone());
            let (parent, origin) = match names.last() {
                None => (chain.parent, chain.origin),
                Some(last) => (last.as_str(), Pose::translation(chain.spacing, 0.0, 0.0)),
            };
            self.joint(
                format!("{}{i}", chain.joint),
                JointKind::Revolute {
                    axis: Vector3::z_axis(),
                },
                parent,
                &name,
                origin,
                vec![*limit],
            );
            names.push(name);
        }
        names
    }

    pub fn base_pose(&mut self, pose: Pose) -> &mut Self {
        self.base_pose = Some(pose);
        self
    }

    pub fn build(&self) -> Result<Robot, ModelError> {
        if let Some((n, _)) = self.links.iter().find(|l| l.0.starts_with('\0')) {
            return Err(ModelError::UnknownLink(n[1..].to_string()));
        }
        if self.links.is_empty() {
            return Err(ModelError::NoLinks);
        }
        let mut links = Vec::with_capacity(self.links.len());
        for (name, geoms) in &self.links {
            if links.iter().any(|l: &Link| &l.name == name) {
                return Err(ModelError::DuplicateName {
                    what: "link",
                    name: name.clone(),
                });
            }
            let mut geometry = Vec::with_capacity(geoms.len());
            for (shape, origin) in geoms {
                if !pose_is_finite(origin) {
                    return Err(ModelError::NonFinitePose {
                        what: format!("geometry of link `{name}`"),
                    });
                }
                let solid = Solid::new(shape).map_err(|error| ModelError::Shape {
                    link: name.clone(),
                    error,
                })?;
                geometry.push(Geometry {
                    shape: shape.clone(),
                    origin: *origin,
                    solid,
                });
            }
            links.push(Link {
                name: name.clone(),
                geometry,
                parent_joint: None,
            });
        }
        let link_names: Vec<String> = links.iter().map(|l| l.name.clone()).collect();
        let find_link = |n: &str| {
            link_names
                .iter()
                .position(|l| l == n)
                .map(LinkId::from_idx)
                .ok_or_else(|| ModelError::UnknownLink(n.to_string()))
        };
        // Validate joints and resolve their links.
        let mut raw = Vec::with_capacity(self.joints.len());
        for (name, kind, parent, child, origin, limits) in &self.joints {
            if raw
                .iter()
                .any(|(n, ..): &(String, _, _, _, _, _)| n == name)
            {
                return Err(ModelError::DuplicateName {
                    what: "joint",
                    name: name.clone(),
                });
            }
            let p = find_link(parent)?;
            let c = find_link(child)?;
            if !pose_is_finite(origin) {
                return Err(ModelError::NonFinitePose {
                    what: format!("joint `{name}`"),
                });
            }
            if let JointKind::Revolute { axis } | JointKind::Prismatic { axis } = kind {
                if !axis.iter().all(|v| v.is_finite()) || (axis.norm() - 1.0).abs() > 1e-6 {
                    return Err(ModelError::BadAxis {
                        joint: name.clone(),
                    });
                }
            }
            if limits.len() != kind.dof() {
                return Err(ModelError::WrongLimitCount {
                    joint: name.clone(),
                    expected: kind.dof(),
                    got: limits.len(),
                });
            }
            for l in limits {
                if !(l.lo.is_finite() && l.hi.is_finite() && l.lo <= l.hi) {
                    return Err(ModelError::BadLimits {
                        joint: name.clone(),
                        lo: l.lo,
                        hi: l.hi,
                    });
                }
            }
            raw.push((name.clone(), kind.clone(), p, c, *origin, limits.clone()));
        }
        // Each link has at most one parent joint.
        let mut parent_of: Vec<Option<usize>> = vec![None; links.len()];
        for (i, r) in raw.iter().enumerate() {
            if parent_of[r.3.idx()].is_some() {
                return Err(ModelError::TwoParents {
                    link: links[r.3.idx()].name.clone(),
                });
            }
            parent_of[r.3.idx()] = Some(i);
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| parent_of[l].is_none())
            .collect();
        if roots.len() != 1 {
            let names: Vec<&str> = roots.iter().map(|&l| links[l].name.as_str()).collect();
            return Err(ModelError::NotATree {
                detail: if names.is_empty() {
                    "every link has a parent, so there is a cycle".into()
                } else {
                    format!("several root links: {}", names.join(", "))
                },
            });
        }
        let root = LinkId::from_idx(roots[0]);
        // Topological order: breadth first from the root.
        let mut order = Vec::with_capacity(raw.len());
        let mut frontier = vec![root];
        let mut seen = vec![false; links.len()];
        seen[root.idx()] = true;
        while let Some(l) = frontier.pop() {
            for (i, r) in raw.iter().enumerate() {
                if r.2 == l && !seen[r.3.idx()] {
                    seen[r.3.idx()] = true;
                    order.push(i);
                    frontier.push(r.3);
                }
            }
        }
        if order.len() != raw.len() {
            return Err(ModelError::NotATree {
                detail: "some links are not connected to the root (a cycle)".into(),
            });
        }
        let mut joints = Vec::with_capacity(raw.len());
        let mut var_joint = Vec::new();
        let mut n_vars = 0;
        for &i in &order {
            let (name, kind, parent, child, origin, limits) = raw[i].clone();
            let id = JointId::from_idx(joints.len());
            links[child.idx()].parent_joint = Some(id);
            let dof = kind.dof();
            for _ in 0..dof {
                var_joint.push(id);
            }
            joints.push(Joint {
                name,
                kind,
                parent,
                child,
                origin,
                limits,
                first_var: n_vars,
            });
            n_vars += dof;
        }
        let find_joint = |n: &str| {
            joints
                .iter()
                .position(|j: &Joint| j.name == n)
                .map(JointId::from_idx)
                .ok_or_else(|| ModelError::UnknownJoint(n.to_string()))
        };
        let mut tools = Vec::new();
        for (name, link, offset) in &self.tools {
            if !pose_is_finite(offset) {
                return Err(ModelError::NonFinitePose {
                    what: format!("tool `{name}`"),
                });
            }
            tools.push(Tool {
                name: name.clone(),
                link: find_link(link)?,
                offset: *offset,
            });
        }
        let mut hands = Vec::new();
        for (name, fingers, tool) in &self.hands {
            let tool = tools
                .iter()
                .position(|t| &t.name == tool)
                .map(ToolId::from_idx)
                .ok_or_else(|| ModelError::UnknownLink(format!("tool {tool}")))?;
            let fingers = fingers
                .iter()
                .map(|f| find_joint(f))
                .collect::<Result<_, _>>()?;
            hands.push(Hand {
                name: name.clone(),
                fingers,
                tool,
            });
        }
        let mut groups = Vec::new();
        for (name, js) in &self.groups {
            groups.push(JointGroup {
                name: name.clone(),
                joints: js.iter().map(|j| find_joint(j)).collect::<Result<_, _>>()?,
            });
        }
        let base_pose = self.base_pose.unwrap_or_else(Pose::identity);
        if !pose_is_finite(&base_pose) {
            return Err(ModelError::NonFinitePose {
                what: "the robot base".into(),
            });
        }
        let steps = joints.iter().map(crate::fk::FkStep::new).collect();
        Ok(Robot {
            name: self.name.clone(),
            steps,
            links,
            joints,
            root,
            base_pose,
            n_vars,
            var_joint,
            tools,
            hands,
            groups,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Joins `parent` to `child` by `name`, a hinge about z with the limits `lo..hi`.
    fn hinge(b: &mut RobotBuilder, name: &str, parent: &str, child: &str, lo: f64, hi: f64) {
        b.joint(
            name,
            JointKind::Revolute {
                axis: Vector3::z_axis(),
            },
            parent,
            child,
            Pose::identity(),
            vec![VarLimit::new(lo, hi)],
        );
    }

    #[test]
    fn joints_are_sorted_topologically() {
        let mut b = RobotBuilder::new("r");
        b.link("base").link("a").link("b");
        // Added child-first on purpose.
        hinge(&mut b, "j2", "a", "b", -1.0, 1.0);
        hinge(&mut b, "j1", "base", "a", -1.0, 1.0);
        let r = b.build().expect("a chain is a tree");
        assert_eq!(r.joints()[0].name, "j1");
        assert_eq!(r.joints()[1].name, "j2");
        assert_eq!(r.n_vars(), 2);
        assert_eq!(r.chain_to(r.link_by_name("b").expect("exists")).len(), 2);
    }

    #[test]
    fn inverted_limits_and_cycles_are_errors() {
        let mut b = RobotBuilder::new("r");
        b.link("base").link("a");
        hinge(&mut b, "j", "base", "a", 1.0, -1.0);
        assert!(matches!(b.build(), Err(ModelError::BadLimits { .. })));

        let mut b = RobotBuilder::new("r");
        b.link("a").link("b");
        hinge(&mut b, "j1", "a", "b", -1.0, 1.0);
        hinge(&mut b, "j2", "b", "a", -1.0, 1.0);
        assert!(matches!(b.build(), Err(ModelError::NotATree { .. })));

        let mut b = RobotBuilder::new("r");
        b.link("a").link("b");
        b.joint("j", JointKind::Fixed, "a", "c", Pose::identity(), vec![]);
        assert!(matches!(b.build(), Err(ModelError::UnknownLink(_))));

        let mut b = RobotBuilder::new("r");
        b.link("a")
            .geometry("a", Shape::sphere(0.0), Pose::identity());
        assert!(matches!(b.build(), Err(ModelError::Shape { .. })));
    }
}
