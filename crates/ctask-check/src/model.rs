//! The typed model of a checked `.ctask` program: plain data that the action-graph compiler
//! and the runtime read without looking at source text again.
//!
//! Units are resolved: lengths are metres, angles radians, durations seconds. Poses are a
//! translation and a unit quaternion `(w, x, y, z)`. Shapes are centred on their frame with
//! cylinders and capsules along the frame's z axis. References between definitions are
//! typed indices into the tables of [`Model`]; references to world contents inside action
//! definitions (entities, joint groups, hands, configurations) are names, because an action
//! definition is shared by tasks in different worlds — each [`Task`] says which world and
//! robot resolve them, and the checker has verified that they do. Spans point back at the
//! source for messages of later stages.

use ctask_index::cmp::CmpOp;
use ctask_strips::{ActionId as PddlActionId, LiftedTask, ObjectId, PredId};
use ctask_syntax::Span;
use std::sync::Arc;

/// The typed indices of the model's tables are the workspace's one kind of typed index.
use ctask_index::index_type as id;

id!(/// A robot in [`Model::robots`].
    RobotId);
id!(/// A world in [`Model::worlds`].
    WorldId);
id!(/// An entity in [`Scene::entities`] of one world.
    EntityId);
id!(/// A PDDL domain in [`Model::domains`].
    DomainId);
id!(/// An action definition in [`Model::actions`].
    ActionId);
id!(/// A named condition in [`Model::predicates`].
    PredicateId);
id!(/// A fact in [`Model::facts`].
    FactId);
id!(/// A name registered from Rust, in [`Model::externs`].
    ExternId);
id!(/// A task in [`Model::tasks`].
    TaskId);
id!(/// A link in [`Robot::links`].
    LinkId);
id!(/// A joint in [`Robot::joints`].
    JointId);
id!(/// A joint group in [`Robot::groups`].
    GroupId);
id!(/// A hand in [`Robot::hands`].
    HandId);
id!(/// A `plan … goal …` expression, in [`Model::plans`].
    PlanId);
id!(/// A parameter of the enclosing action, predicate or binding.
    ParamId);
id!(/// A state of an automaton, in [`Automaton::states`].
    StateId);

/// A closed interval `lo..=hi` (`lo <= hi` is checked).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub const fn point(v: f64) -> Self {
        Interval { lo: v, hi: v }
    }

    pub fn contains(&self, v: f64) -> bool {
        self.lo <= v && v <= self.hi
    }
}

/// A rigid transform: translation in metres and a unit quaternion `(w, x, y, z)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub translation: [f64; 3],
    pub rotation: [f64; 4],
}

impl Pose {
    /// The pose as the geometry crate takes it.
    pub fn geometry(&self) -> ctask_geom::Pose {
        ctask_geom::pose_from_quaternion(self.translation, self.rotation)
    }

    pub const IDENTITY: Pose = Pose {
        translation: [0.0; 3],
        rotation: [1.0, 0.0, 0.0, 0.0],
    };

    pub fn from_translation(t: [f64; 3]) -> Self {
        Pose {
            translation: t,
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }

    /// Roll about x, then pitch about y, then yaw about z (the URDF convention), all in
    /// radians.
    pub fn from_rpy(t: [f64; 3], roll: f64, pitch: f64, yaw: f64) -> Self {
        let (sr, cr) = (roll / 2.0).sin_cos();
        let (sp, cp) = (pitch / 2.0).sin_cos();
        let (sy, cy) = (yaw / 2.0).sin_cos();
        Pose {
            translation: t,
            rotation: [
                cr * cp * cy + sr * sp * sy,
                sr * cp * cy - cr * sp * sy,
                cr * sp * cy + sr * cp * sy,
                cr * cp * sy - sr * sp * cy,
            ],
        }
    }

    /// `self * other`: `other` expressed in the frame `self` maps to its parent.
    pub fn compose(&self, other: &Pose) -> Pose {
        let q = quat_mul(self.rotation, other.rotation);
        let t = rotate(self.rotation, other.translation);
        Pose {
            translation: [
                self.translation[0] + t[0],
                self.translation[1] + t[1],
                self.translation[2] + t[2],
            ],
            rotation: q,
        }
    }

    /// The rotation about z, for poses that only turn about the vertical.
    pub fn yaw(&self) -> f64 {
        let [w, x, y, z] = self.rotation;
        (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
    }
}

fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let p = quat_mul(
        quat_mul(q, [0.0, v[0], v[1], v[2]]),
        [q[0], -q[1], -q[2], -q[3]],
    );
    [p[1], p[2], p[3]]
}

/// A collision shape, centred on its frame; cylinders and capsules run along z.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Full side lengths.
    Box {
        size: [f64; 3],
    },
    Cylinder {
        radius: f64,
        height: f64,
    },
    Sphere {
        radius: f64,
    },
    /// `length` is the segment between the two hemisphere centres.
    Capsule {
        radius: f64,
        length: f64,
    },
    /// The convex hull of these points (its vertices), in the shape's frame: a URDF
    /// collision mesh. Shared, since every robot naming a URDF file holds its shapes.
    Hull {
        points: std::sync::Arc<[[f64; 3]]>,
    },
}

impl Shape {
    /// The shape as the geometry crate takes it (a hull as a convex mesh of its points).
    pub fn geometry(&self) -> ctask_geom::Shape {
        use ctask_geom::{Point3, Vector3};
        match *self {
            Shape::Hull { ref points } => ctask_geom::Shape::ConvexMesh {
                points: points.iter().map(|p| Point3::from(*p)).collect(),
            },
            Shape::Box { size } => ctask_geom::Shape::Box {
                half_extents: Vector3::new(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
            },
            Shape::Cylinder { radius, height } => ctask_geom::Shape::Cylinder {
                radius,
                half_height: height / 2.0,
            },
            Shape::Sphere { radius } => ctask_geom::Shape::Sphere { radius },
            Shape::Capsule { radius, length } => ctask_geom::Shape::Capsule {
                a: Point3::new(0.0, 0.0, -length / 2.0),
                b: Point3::new(0.0, 0.0, length / 2.0),
                radius,
            },
        }
    }

    /// Half the extent along z: the distance from the centre to the top.
    pub fn half_height(&self) -> f64 {
        match *self {
            Shape::Box { size } => size[2] / 2.0,
            Shape::Cylinder { height, .. } => height / 2.0,
            Shape::Sphere { radius } => radius,
            Shape::Capsule { radius, length } => length / 2.0 + radius,
            Shape::Hull { ref points } => points.iter().map(|p| p[2]).fold(0.0, f64::max),
        }
    }
}

// ----- robots -----

#[derive(Clone, Debug, PartialEq)]
pub enum RobotSource {
    /// Described in the `.ctask` file.
    Inline,
    /// Read from this URDF file (as resolved by the source loader).
    Urdf(String),
}

/// A robot's kinematic description: a tree of links and joints rooted at link 0, an
/// optional planar base that moves link 0 in the world's xy-plane, named groups, hands and
/// configurations. Forward kinematics needs nothing else: a link's pose is the base pose
/// times, along the joints from the root, `origin * motion(axis, value)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub span: Span,
    pub source: RobotSource,
    pub base: Option<PlanarBase>,
    pub links: Vec<Link>,
    /// In topological order: a joint's parent link is the root or the child of an earlier
    /// joint.
    pub joints: Vec<Joint>,
    pub groups: Vec<Group>,
    pub hands: Vec<Hand>,
    pub configs: Vec<Config>,
    /// The SRDF file its groups, states and collision pairs came from (as resolved).
    pub srdf: Option<String>,
    /// Link pairs never checked against each other (the SRDF's `disable_collisions`); when
    /// `None`, links three or more joints apart are checked.
    pub disabled_pairs: Option<Vec<(LinkId, LinkId)>>,
    pub collision: CollisionModelChoice,
    /// The files a URDF robot was read from, with their content hashes; `None` for a robot
    /// described in the `.ctask` file.
    pub files: Option<RobotFiles>,
}

/// A file a robot was read from: the path as the program wrote it, as the loader resolved
/// it, and the SHA-256 of the bytes read.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FileRef {
    pub written: String,
    pub path: String,
    pub sha256: String,
}

/// A collision mesh a URDF names: its URI, the path it was read at (as the loader
/// resolved it) and the SHA-256 of its bytes.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MeshRef {
    pub uri: String,
    pub path: String,
    pub sha256: String,
}

/// Every file a URDF robot was read from, so that a plan can be checked against them
/// later.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RobotFiles {
    pub urdf: FileRef,
    pub srdf: Option<FileRef>,
    /// The spherized URDF of `collision spheres` or `collision both`.
    pub spheres: Option<FileRef>,
    /// The folders `package://` URIs were looked for in before the URDF's own.
    pub package_path: Vec<String>,
    /// The URDF's collision meshes that were read, by URI, each once, in URI order.
    pub meshes: Vec<MeshRef>,
}

/// Which collision model the robot plans and is validated with, as the syntax names it.
pub use ctask_syntax::ctask::ast::CollisionKind;

/// The collision model chosen for a robot, with the spheres of a spherized URDF when it
/// names one: per link of the robot, in link order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CollisionModelChoice {
    pub kind: CollisionKind,
    /// The spherized URDF (as resolved).
    pub spheres_file: Option<String>,
    pub spheres: Vec<Vec<(Shape, Pose)>>,
}

impl Robot {
    pub fn group(&self, name: &str) -> Option<GroupId> {
        self.groups
            .iter()
            .position(|g| g.name == name)
            .map(GroupId::from_idx)
    }

    pub fn hand(&self, name: &str) -> Option<HandId> {
        self.hands
            .iter()
            .position(|h| h.name == name)
            .map(HandId::from_idx)
    }

    /// The configuration `name` of group `group`.
    pub fn config(&self, group: GroupId, name: &str) -> Option<&Config> {
        self.configs
            .iter()
            .find(|c| c.group == group && c.name == name)
    }
}

/// The planar base: x, y and yaw of link 0 in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarBase {
    pub x: Interval,
    pub y: Interval,
    /// `None` when the yaw is free (the whole circle).
    pub yaw: Option<Interval>,
    pub footprint: Option<Shape>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub name: String,
    /// The joint that moves this link; `None` for the root.
    pub parent_joint: Option<JointId>,
    /// Collision shapes in the link frame.
    pub shapes: Vec<(Shape, Pose)>,
}

/// The kind of a joint, as the syntax names it.
pub use ctask_syntax::ctask::ast::JointKind;

#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub parent: LinkId,
    pub child: LinkId,
    /// The joint frame in the parent link's frame (at joint value 0).
    pub origin: Pose,
    /// A unit vector in the joint frame.
    pub axis: [f64; 3],
    /// Radians for revolute joints, metres for prismatic ones; a point for fixed joints.
    pub limits: Interval,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum GroupKind {
    /// The planar base's x, y, yaw.
    Base,
    /// Movable joints, in the order configurations list their values.
    Joints(Vec<JointId>),
    /// The base followed by joints.
    BaseAndJoints(Vec<JointId>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    pub name: String,
    pub kind: GroupKind,
    pub span: Span,
}

impl Group {
    /// The number of values in a configuration of this group.
    pub fn dof(&self) -> usize {
        match &self.kind {
            GroupKind::Base => 3,
            GroupKind::Joints(j) => j.len(),
            GroupKind::BaseAndJoints(j) => 3 + j.len(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Hand {
    pub name: String,
    /// The link the hand is mounted on.
    pub link: LinkId,
    /// The group that moves the hand (the chain it is on), when there is one.
    pub group: Option<GroupId>,
    /// Finger opening in metres when open and when closed.
    pub open: f64,
    pub closed: f64,
    /// The robot's own joints that open and close the hand (each moves half the opening
    /// when there are two, the whole opening when there is one); none for a hand whose
    /// fingers are a joint of ctask's own.
    pub fingers: Vec<JointId>,
    /// The tool frame in the link frame.
    pub tcp: Pose,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub name: String,
    pub group: GroupId,
    pub values: Vec<f64>,
    pub span: Span,
}

// ----- worlds -----

#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub name: String,
    pub span: Span,
    pub kind: WorldKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum WorldKind {
    Scene(Scene),
    Gates(GateWorld),
}

impl World {
    pub fn scene(&self) -> Option<&Scene> {
        match &self.kind {
            WorldKind::Scene(s) => Some(s),
            WorldKind::Gates(_) => None,
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    pub robots: Vec<RobotPlacement>,
    pub entities: Vec<Entity>,
    /// The height of the floor, the ground plane robots and objects stand on; `None` in a
    /// world that says `floor none`. It is not an entity: no name refers to it.
    pub floor: Option<f64>,
}

impl Scene {
    pub fn entity(&self, name: &str) -> Option<EntityId> {
        self.entities
            .iter()
            .position(|e| e.name == name)
            .map(EntityId::from_idx)
    }
}

/// Where a robot's base starts in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotPlacement {
    pub robot: RobotId,
    pub x: f64,
    pub y: f64,
    /// The height of the base above the floor.
    pub z: f64,
    pub yaw: f64,
    /// The configuration the robot starts in, of one of its groups: group and values.
    pub config: Option<(GroupId, Vec<f64>)>,
    pub span: Span,
}

/// The kind of a world entity, as the syntax names it.
pub use ctask_syntax::ctask::ast::EntityKind;

/// A surface, obstacle, movable object or region (a volume with no collision, for
/// `inside`).
#[derive(Clone, Debug, PartialEq)]
pub struct Entity {
    pub name: String,
    pub kind: EntityKind,
    /// The class from `as CLASS`.
    pub class: Option<String>,
    pub shape: Shape,
    /// The shape's centre in the world frame.
    pub pose: Pose,
    /// The entity it was placed on, if it was placed with `on`.
    pub on: Option<EntityId>,
    pub span: Span,
}

/// The gate traversal toy world (`../shared/benchmarks/gates/README.md`).
#[derive(Clone, Debug, PartialEq)]
pub struct GateWorld {
    pub walls: u32,
    pub gates: u32,
    pub open: f64,
    pub step: f64,
    pub dirichlet: f64,
    pub seed: u64,
    /// The `gate_traversal { … }` block, for diagnostics about the world as a whole.
    pub span: Span,
}

// ----- types of parameters -----

/// What a parameter accepts: entities of these kinds, or of these classes.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct EntityType {
    pub kinds: Vec<EntityKind>,
    pub classes: Classes,
}

impl EntityType {
    pub fn any() -> Self {
        EntityType {
            kinds: EntityKind::ALL.to_vec(),
            classes: Classes::default(),
        }
    }

    /// Entities of one kind.
    pub fn kind(k: EntityKind) -> Self {
        EntityType {
            kinds: vec![k],
            classes: Classes::default(),
        }
    }

    pub fn admits(&self, e: &Entity) -> bool {
        self.admits_kind(e.kind, e.class.as_deref())
    }

    /// True when an entity of `kind` and `class` is admitted.
    pub fn admits_kind(&self, kind: EntityKind, class: Option<&str>) -> bool {
        self.kinds.contains(&kind) || class.is_some_and(|c| self.classes.contains(c))
    }

    /// True when nothing is admitted.
    pub fn is_empty(&self) -> bool {
        self.kinds.is_empty() && self.classes.is_empty()
    }

    /// Adds what `other` admits; kinds and classes stay sorted and without repeats.
    pub fn add(&mut self, other: &EntityType) {
        self.kinds.extend(other.kinds.iter().copied());
        self.kinds.sort_by_key(|k| *k as u8);
        self.kinds.dedup();
        self.classes = self.classes.union(&other.classes);
    }

    /// For messages: `object | surface`, the first [`DESCRIBED`] names of a longer list
    /// and how many more there are; "no entity at all" for a type that admits nothing (a
    /// PDDL type no `type` line binds), never an empty string.
    pub fn describe(&self) -> String {
        if self.is_empty() {
            return "no entity at all".to_string();
        }
        let names = self
            .kinds
            .iter()
            .map(|k| k.as_str())
            .chain(self.classes.iter());
        shown_list(names, self.kinds.len() + self.classes.len(), " | ")
    }
}

/// How many names of a list a message shows.
pub const DESCRIBED: usize = 12;

/// The first [`DESCRIBED`] of `total` names joined by `sep`, then `… (N more)` when there
/// are more.
pub fn shown_list<'a>(names: impl Iterator<Item = &'a str>, total: usize, sep: &str) -> String {
    let mut s = names.take(DESCRIBED).collect::<Vec<_>>().join(sep);
    if total > DESCRIBED {
        s.push_str(&format!("{sep}… ({} more)", total - DESCRIBED));
    }
    s
}

/// Class names, sorted and without repeats. The list is shared: the PDDL types of a
/// hierarchy hand one list up to each supertype that adds nothing of its own, so a chain
/// of thousands of types holds one list, not thousands of copies.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Classes(Arc<[Arc<str>]>);

impl Classes {
    /// The classes of `names`, in any order and with repeats.
    pub fn new(names: Vec<Arc<str>>) -> Self {
        let mut names = names;
        names.sort_unstable();
        names.dedup();
        Classes(names.into())
    }

    /// One class.
    pub fn one(name: &str) -> Self {
        Classes(Arc::from([Arc::from(name)]))
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    pub fn contains(&self, name: &str) -> bool {
        self.0.binary_search_by(|c| (**c).cmp(name)).is_ok()
    }

    /// The names, sorted.
    pub fn iter(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|c| &**c)
    }

    /// The shared names themselves, sorted.
    pub fn names(&self) -> &[Arc<str>] {
        &self.0
    }

    /// True when both are the same shared list (and so equal).
    pub fn same(&self, other: &Classes) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }

    /// The classes of either. When one holds all of the other's, that one is shared
    /// rather than copied.
    pub fn union(&self, other: &Classes) -> Classes {
        if other.is_empty() || self.same(other) {
            return self.clone();
        }
        if self.is_empty() {
            return other.clone();
        }
        let (a, b) = (&self.0, &other.0);
        let mut out: Vec<Arc<str>> = Vec::with_capacity(a.len().max(b.len()));
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].cmp(&b[j]) {
                std::cmp::Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    out.push(b[j].clone());
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    out.push(a[i].clone());
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend(a[i..].iter().cloned());
        out.extend(b[j..].iter().cloned());
        if out.len() == a.len() {
            return self.clone();
        }
        if out.len() == b.len() {
            return other.clone();
        }
        Classes(out.into())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub ty: EntityType,
    pub span: Span,
}

// ----- definitions -----

/// A PDDL domain with its binding to the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub name: String,
    pub span: Span,
    /// The domain lowered alone (no objects, goal `true`): its types, constants, predicate
    /// and action tables are the ones the bindings and every plan instance index.
    pub lifted: LiftedTask,
    pub binding: Option<Binding>,
}

/// `bind DOMAIN { … }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub span: Span,
    /// For each type of [`Domain::lifted`] (by `TypeId` index): the world entities that are
    /// objects of exactly this type; empty for types only reached through subtypes.
    pub types: Vec<Vec<Selector>>,
    /// One per bound predicate of the domain (every one, in a binding without errors), in
    /// `PredId` order.
    pub predicates: Vec<PredicateBinding>,
    /// One per bound action of the domain (every one, in a binding without errors), in
    /// `ActionId` order.
    pub actions: Vec<ActionBinding>,
}

/// Which entities a PDDL type or an `any` covers.
#[derive(Clone, Debug, PartialEq)]
pub enum Selector {
    Kind(EntityKind),
    Class(String),
    Names(Vec<String>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct PredicateBinding {
    pub pred: PredId,
    /// One per PDDL parameter; the condition refers to them as [`Term::Param`].
    pub params: Vec<Param>,
    pub cond: Cond,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ActionBinding {
    pub action: PddlActionId,
    pub params: Vec<Param>,
    pub body: Expr,
    /// `cost EXPR`: what one application costs the symbolic planner, read off the
    /// geometry of each start configuration; it replaces the domain's own cost.
    pub cost: Option<CostExpr>,
    pub span: Span,
}

/// A numeric expression over an action binding's parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum CostExpr {
    Const(f64),
    /// A built-in measure (`distance`, `height_above`) of the parameters `args`.
    Measure {
        measure: &'static str,
        args: Vec<ParamId>,
    },
    Binary {
        op: CostOp,
        lhs: Box<CostExpr>,
        rhs: Box<CostExpr>,
    },
}

/// The arithmetic of a cost is the syntax's own operator type.
pub use ctask_syntax::ctask::ast::CostOp;

impl CostExpr {
    /// The value, with `measure` giving each measure's value on its arguments. The result
    /// is whatever the arithmetic gives (a division by zero is infinite or NaN); the runtime
    /// rejects what is not a finite, non-negative cost.
    pub fn eval(&self, measure: &mut dyn FnMut(&'static str, &[ParamId]) -> f64) -> f64 {
        match self {
            CostExpr::Const(c) => *c,
            CostExpr::Measure { measure: m, args } => measure(m, args),
            CostExpr::Binary { op, lhs, rhs } => {
                let (a, b) = (lhs.eval(measure), rhs.eval(measure));
                match op {
                    CostOp::Add => a + b,
                    CostOp::Sub => a - b,
                    CostOp::Mul => a * b,
                    CostOp::Div => a / b,
                }
            }
        }
    }
}

/// `predicate NAME(params) = CONDITION`.
#[derive(Clone, Debug, PartialEq)]
pub struct PredicateDef {
    pub name: String,
    pub params: Vec<Param>,
    pub body: Cond,
    pub span: Span,
}

/// `fact NAME(params)`: discrete state, false until `set`.
#[derive(Clone, Debug, PartialEq)]
pub struct FactDef {
    pub name: String,
    pub params: Vec<Param>,
    pub span: Span,
}

/// What an extern registers, as the syntax names it.
pub use ctask_syntax::ctask::ast::ExternKind;

/// A predicate, sampler or planner that the embedding program registers by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Extern {
    pub name: String,
    pub kind: ExternKind,
    pub params: Vec<Param>,
    pub span: Span,
}

/// `action NAME(params) = ACTION`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDef {
    pub name: String,
    pub params: Vec<Param>,
    pub body: Expr,
    pub span: Span,
}

/// `task NAME in WORLD = ACTION [goal CONDITION]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub name: String,
    pub span: Span,
    pub world: WorldId,
    /// The robot that resolves group, hand and configuration names: the world's first
    /// robot; `None` in a world without robots (the gate world).
    pub robot: Option<RobotId>,
    pub body: Expr,
    pub goal: Option<Cond>,
    /// Every `plan` reachable from the task, instantiated with the task world's objects.
    pub plans: Vec<PlanInstance>,
}

/// A `plan … goal …` expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub domain: DomainId,
    /// The goal text, for messages.
    pub goal_span: Span,
}

/// A plan expression for one task's world: the domain's lifted task with the world's
/// entities as objects and the goal lowered; `init` is left empty for the runtime, which
/// fills it by evaluating the bound predicates on each start configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanInstance {
    pub plan: PlanId,
    pub task: LiftedTask,
    /// For each object of `task` (by `ObjectId`): the world entity, or `None` for a domain
    /// constant that names no entity.
    pub entities: Vec<Option<EntityId>>,
}

impl PlanInstance {
    pub fn entity(&self, o: ObjectId) -> Option<EntityId> {
        self.entities.get(o.idx()).copied().flatten()
    }
}

// ----- actions -----

/// An argument of an action, predicate or fact.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// A parameter of the enclosing definition.
    Param(ParamId),
    /// A world entity by name (resolved in the task's world).
    Entity(String),
    /// Every entity the selector covers, as alternatives (a parallel over them).
    Any(Selector),
    /// `any KIND where COND`: the alternatives of [`Term::Any`], each tried only from the
    /// configurations where the filter holds of its entity.
    AnyWhere(Box<Filtered>),
}

/// The entities a selector covers that meet a condition, checked in each configuration.
/// In `cond` the entity is the parameter `var`, which follows the enclosing definition's
/// parameters (and the quantifiers around it).
#[derive(Clone, Debug, PartialEq)]
pub struct Filtered {
    pub selector: Selector,
    pub var: ParamId,
    pub cond: Cond,
}

/// `forall` (`all`) or `exists` over the entities a selector covers; in `body` the entity
/// is the parameter `var`, as in [`Filtered`].
#[derive(Clone, Debug, PartialEq)]
pub struct Quant {
    pub all: bool,
    pub var: ParamId,
    pub over: Selector,
    pub body: Cond,
}

/// A frame for poses and TSRs: the world, or a point on an entity.
#[derive(Clone, Debug, PartialEq)]
pub enum Frame {
    World,
    Entity(Term, Anchor),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The shape's centre.
    Centre,
    /// The centre of the shape's top face.
    Top,
    /// The centre of the shape's bottom face.
    Bottom,
}

/// How a planning action plans: a primitive planner by name, a time budget, a sample count.
#[derive(Clone, Debug, PartialEq)]
pub struct Planning {
    pub planner: String,
    /// Seconds; `None` means the runtime's default.
    pub budget: Option<f64>,
    pub count: u32,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ConfigTarget {
    Named(String),
    Values(Vec<f64>),
}

/// A task space region: a frame and bounds per axis (x, y, z in metres; roll, pitch, yaw in
/// radians); `None` is a free axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Tsr {
    pub frame: Frame,
    pub bounds: [Option<Interval>; 6],
}

/// A value passed to a sampler.
#[derive(Clone, Debug, PartialEq)]
pub enum SamplerValue {
    Term(Term),
    Number(f64),
    Range(Interval),
    Word(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

/// The kinds of actions. Each variant holds at most 32 bytes (larger payloads are boxed),
/// so that an expression is 56 bytes: a generated program's body of 100 000 calls is then
/// 5.6 MB of expressions instead of 27 MB.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    Sequence(Vec<Expr>),
    /// Alternatives: one of them must be performed.
    Parallel(Vec<Expr>),
    Repeat {
        until: Box<Cond>,
        body: Box<Expr>,
    },
    Checkpoint(Box<Expr>),
    /// Configuration planning to a named or literal configuration.
    Move(Box<MoveExpr>),
    /// Sampled configurations whose hand (or base) reaches a pose.
    Pose(Box<PoseExpr>),
    /// Poses from a generator, each delegated to a pose action.
    Poses(Box<PosesExpr>),
    Tsr(Box<TsrExpr>),
    /// A straight line of a group's tool frame.
    Relative(Box<RelativeExpr>),
    /// Hand movement; `open` is the target setting.
    Hand {
        hand: Option<String>,
        open: bool,
    },
    Attach {
        object: Box<Term>,
        hand: String,
    },
    Detach {
        object: Box<Term>,
        onto: Option<Box<Term>>,
    },
    Set {
        fact: FactId,
        args: Vec<Term>,
        value: bool,
    },
    Plan(PlanId),
    Automaton(Box<Automaton>),
    Traverse,
    Call {
        action: ActionId,
        args: Vec<Term>,
    },
}

// Keeps the variants small (a new large one would grow every expression of every program).
const _: () = assert!(std::mem::size_of::<Expr>() <= 56);

/// `move GROUP to TARGET`.
#[derive(Clone, Debug, PartialEq)]
pub struct MoveExpr {
    pub group: String,
    pub target: ConfigTarget,
    pub planning: Planning,
}

/// `approach GROUP along AXIS DIST [in tool]` (or `retreat`): the tool frame of the hand on
/// the group moves `distance` along `direction`, a unit axis of the frame the robot stands
/// in (of the tool frame at the start when `in_tool`), keeping its orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct RelativeExpr {
    pub group: String,
    pub direction: [f64; 3],
    /// Metres.
    pub distance: f64,
    pub in_tool: bool,
    pub retreat: bool,
}

/// `pose GROUP at … [in FRAME]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseExpr {
    pub group: String,
    pub pose: Pose,
    pub frame: Frame,
    pub planning: Planning,
}

/// `poses GROUP from SAMPLER(args)`.
#[derive(Clone, Debug, PartialEq)]
pub struct PosesExpr {
    pub group: String,
    pub sampler: String,
    /// True for a built-in sampler, false for one registered from Rust.
    pub builtin: bool,
    pub args: Vec<(Option<String>, SamplerValue)>,
    pub planning: Planning,
}

/// `tsr GROUP { … }`.
#[derive(Clone, Debug, PartialEq)]
pub struct TsrExpr {
    pub group: String,
    pub tsr: Tsr,
    pub planning: Planning,
    /// The coordinates (x, y, z, roll, pitch, yaw) the region keeps along the motion.
    pub hold: [bool; 6],
}

/// An automaton (thesis §3.3.2): a repetition over a parallel of its states' branches.
#[derive(Clone, Debug, PartialEq)]
pub struct Automaton {
    pub states: Vec<State>,
    pub start: StateId,
    /// States whose configurations leave the automaton as its goal set.
    pub accepting: Vec<StateId>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub name: String,
    pub branches: Vec<Branch>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    pub action: Expr,
    /// Tried in order; the first whose guard holds takes the configuration.
    pub transitions: Vec<Transition>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    pub target: StateId,
    pub guard: Option<Cond>,
    pub span: Span,
}

// ----- conditions -----

/// A condition over a configuration.
#[derive(Clone, Debug, PartialEq)]
pub enum Cond {
    True,
    False,
    /// A built-in predicate, by its name in [`crate::ctask::BUILTIN_PREDICATES`].
    Builtin {
        name: &'static str,
        args: Vec<Term>,
    },
    /// A built-in measure compared with a number (`distance(a, b) < 0.08`).
    Compare {
        measure: &'static str,
        args: Vec<Term>,
        op: CmpOp,
        value: f64,
    },
    User {
        pred: PredicateId,
        args: Vec<Term>,
    },
    /// A PDDL predicate through its binding.
    Bound {
        domain: DomainId,
        pred: PredId,
        args: Vec<Term>,
    },
    Fact {
        fact: FactId,
        args: Vec<Term>,
    },
    Extern {
        ext: ExternId,
        args: Vec<Term>,
    },
    Not(Box<Cond>),
    And(Vec<Cond>),
    Or(Vec<Cond>),
    Quant(Box<Quant>),
}

/// Everything a checked program defines.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Model {
    pub robots: Vec<Robot>,
    pub worlds: Vec<World>,
    pub domains: Vec<Domain>,
    pub predicates: Vec<PredicateDef>,
    pub facts: Vec<FactDef>,
    pub externs: Vec<Extern>,
    pub actions: Vec<ActionDef>,
    pub plans: Vec<Plan>,
    pub tasks: Vec<Task>,
}

impl Model {
    pub fn task(&self, name: &str) -> Option<&Task> {
        self.tasks.iter().find(|t| t.name == name)
    }

    pub fn robot(&self, name: &str) -> Option<&Robot> {
        self.robots.iter().find(|r| r.name == name)
    }

    pub fn world(&self, name: &str) -> Option<&World> {
        self.worlds.iter().find(|w| w.name == name)
    }

    pub fn action(&self, name: &str) -> Option<&ActionDef> {
        self.actions.iter().find(|a| a.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_and_compose_agree_on_a_quarter_turn() {
        let p = Pose::from_rpy([1.0, 0.0, 0.0], 0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let q = p.compose(&Pose::from_translation([1.0, 0.0, 0.0]));
        assert!((q.translation[0] - 1.0).abs() < 1e-12);
        assert!((q.translation[1] - 1.0).abs() < 1e-12);
        assert!((p.yaw() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}

#[cfg(test)]
mod describe_tests {
    use super::*;

    #[test]
    fn an_empty_type_is_described_in_words() {
        let empty = EntityType::default();
        assert!(empty.is_empty());
        assert_eq!(empty.describe(), "no entity at all");
    }
}
