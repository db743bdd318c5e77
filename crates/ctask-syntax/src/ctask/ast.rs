//! The `.ctask` syntax tree. Every node carries its span (byte offsets into the file).
//!
//! The tree holds what parsed: an item with a syntax error is left out and its name is kept
//! in [`Module::broken`], so that the checker does not report every use of it as unknown.
//! Nesting is bounded by [`super::MAX_NESTING`], so walking and dropping the tree
//! recursively is safe.

use ctask_index::cmp::CmpOp;
use std::sync::Arc;

use crate::diagnostic::Diagnostic;
use crate::pddl::ast::Gd;
use crate::span::Span;

/// The text of a name. Names of up to 24 bytes (nearly all) are held in place, without an
/// allocation of their own: a generated program's tree holds a name for every call and
/// argument, and the checker copies them into its model.
pub type Name = compact_str::CompactString;

/// A name as written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ident {
    pub text: Name,
    pub span: Span,
}

/// A string literal with its escapes resolved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StrLit {
    pub value: String,
    pub span: Span,
}

/// A unit suffix of a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    M,
    Cm,
    Mm,
    Rad,
    Deg,
    S,
    Ms,
}

impl Unit {
    pub fn of(s: &str) -> Option<Unit> {
        Some(match s {
            "m" => Unit::M,
            "cm" => Unit::Cm,
            "mm" => Unit::Mm,
            "rad" => Unit::Rad,
            "deg" => Unit::Deg,
            "s" => Unit::S,
            "ms" => Unit::Ms,
            _ => return None,
        })
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Unit::M => "m",
            Unit::Cm => "cm",
            Unit::Mm => "mm",
            Unit::Rad => "rad",
            Unit::Deg => "deg",
            Unit::S => "s",
            Unit::Ms => "ms",
        }
    }
}

/// A number and its optional unit, as written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Number {
    pub value: f64,
    pub unit: Option<Unit>,
    pub span: Span,
}

/// `lo..hi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub lo: Number,
    pub hi: Number,
    pub span: Span,
}

/// `(a, b, c)` or `[a, b, c]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    pub items: Vec<Number>,
    pub span: Span,
}

/// `a.b.c`: a name, or names joined by dots. Its span runs from its first name to its last.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Path {
    parts: Parts,
}

/// A path's names. Most paths are one name, kept in place: a name argument would otherwise
/// be an allocation of its own for a list of one.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Parts {
    One([Ident; 1]),
    Many(Box<[Ident]>),
}

impl Path {
    /// The path of `parts` (an empty list reads as one empty name at `at`).
    pub fn new(mut parts: Vec<Ident>, at: Span) -> Path {
        let parts = match parts.len() {
            0 => Parts::One([Ident {
                text: Name::new(""),
                span: at,
            }]),
            1 => Parts::One([parts.remove(0)]),
            _ => Parts::Many(parts.into_boxed_slice()),
        };
        Path { parts }
    }

    /// The path of one name.
    pub fn name(name: Ident) -> Path {
        Path {
            parts: Parts::One([name]),
        }
    }

    /// From the first name to the last.
    pub fn span(&self) -> Span {
        let parts = self.parts();
        let first = parts[0].span;
        Span {
            end: parts[parts.len() - 1].span.end.max(first.start),
            ..first
        }
    }

    /// The names, first to last (at least one).
    pub fn parts(&self) -> &[Ident] {
        match &self.parts {
            Parts::One(one) => one,
            Parts::Many(many) => many,
        }
    }

    /// The first name (every path has one).
    pub fn head(&self) -> &Ident {
        &self.parts()[0]
    }

    /// The path's name when it is one name, else the path.
    pub fn into_name(self) -> Result<Ident, Path> {
        match self.parts {
            Parts::One([name]) => Ok(name),
            Parts::Many(_) => Err(self),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeKind {
    Box,
    Cylinder,
    Sphere,
    Capsule,
}

impl ShapeKind {
    pub fn as_str(self) -> &'static str {
        match self {
            ShapeKind::Box => "box",
            ShapeKind::Cylinder => "cylinder",
            ShapeKind::Sphere => "sphere",
            ShapeKind::Capsule => "capsule",
        }
    }
}

/// `box(1, 2, 3)`, `cylinder(r: 0.1, h: 0.2)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub kind: ShapeKind,
    pub kind_span: Span,
    pub args: Vec<Arg>,
    pub span: Span,
}

/// A value in an argument or field position.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `free`: the whole range of an axis.
    Free(Span),
    /// Boxed, as is a shape: the other forms fit in half the size, and a program's values
    /// are mostly numbers and names.
    Range(Box<Range>),
    Number(Number),
    /// `(…)`.
    Vector(Numbers),
    /// `[…]`.
    List(Numbers),
    Shape(Box<Shape>),
    /// `any glass` (`where COND`): every entity of a class or kind, as alternatives. Boxed:
    /// it is the largest form, and rare.
    Any(Box<AnyOf>, Span),
    String(StrLit),
    Path(Path),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Free(s) | Value::Any(_, s) => *s,
            Value::Range(r) => r.span,
            Value::Number(n) => n.span,
            Value::Vector(v) | Value::List(v) => v.span,
            Value::Shape(s) => s.span,
            Value::String(s) => s.span,
            Value::Path(p) => p.span(),
        }
    }

    /// What the value is, for messages ("expected a range, found a number").
    pub fn describe(&self) -> &'static str {
        match self {
            Value::Free(_) => "`free`",
            Value::Range(_) => "a range",
            Value::Number(_) => "a number",
            Value::Vector(_) => "a vector",
            Value::List(_) => "a list",
            Value::Shape(_) => "a shape",
            Value::Any(..) => "`any …`",
            Value::String(_) => "a string",
            Value::Path(_) => "a name",
        }
    }
}

/// `[name:] value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    /// Boxed: most arguments have none.
    pub name: Option<Box<Ident>>,
    pub value: Value,
}

impl Arg {
    /// From the name (if any) to the end of the value.
    pub fn span(&self) -> Span {
        let v = self.value.span();
        self.name.as_ref().map_or(v, |n| n.span.join(v))
    }
}

// Arguments are the most numerous nodes of a generated program's tree (a call of one
// argument is mostly its argument); this keeps them from growing back.
const _: () = assert!(std::mem::size_of::<Arg>() <= 56);

/// `name: value` in a `{ … }` block.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    pub name: Ident,
    pub value: Value,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Rotation {
    Yaw(Number),
    Rpy(Numbers),
    /// `quat (w, x, y, z)`.
    Quat(Numbers),
}

/// `at (x, y[, z]) [yaw θ | rpy (r, p, y) | quat (w, x, y, z)]`.
#[derive(Clone, Debug, PartialEq)]
pub struct At {
    pub position: Numbers,
    pub rotation: Option<(Rotation, Span)>,
    pub span: Span,
}

// ----- items -----

/// One parsed file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Module {
    pub items: Vec<Item>,
    /// Items that did not parse: their keyword and name (if the splitter found one).
    pub broken: Vec<(&'static str, Ident)>,
    /// Every word inside the robots, worlds, domains and bindings that did not parse, once
    /// each: the names they may have defined, which the checker then does not report as
    /// unknown (their item's error is the root cause).
    pub broken_words: Vec<Name>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub kind: ItemKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ItemKind {
    Import(StrLit),
    Robot(Robot),
    World(World),
    Domain(Domain),
    Bind(Bind),
    Predicate(PredicateDef),
    Fact(FactDef),
    Extern(ExternDef),
    Action(ActionDef),
    Task(TaskDef),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: Ident,
    /// `= urdf "path"` or `from urdf "path"`.
    pub urdf: Option<StrLit>,
    /// `srdf "path"` after the URDF file.
    pub srdf: Option<StrLit>,
    pub parts: Vec<RobotPart>,
}

/// Which collision model a robot plans and is validated with; the checked model keeps the
/// same type.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CollisionKind {
    /// The links' own shapes (a URDF's meshes as convex hulls).
    #[default]
    Hulls,
    /// The spheres of a spherized URDF.
    Spheres,
    /// The spheres to plan with; every planned motion is then checked on the links' own
    /// shapes before it is accepted, and the plan is validated on those.
    Both,
    /// The links' own shapes with each URDF mesh decomposed into convex parts
    /// (ctask-geom's V-HACD) instead of its one hull.
    Decomposed,
}

/// `collision hulls`, `collision spheres "file"`, `collision both "file"` or `collision
/// decomposed`.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionDef {
    pub kind: CollisionKind,
    pub spheres: Option<StrLit>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum RobotPart {
    /// `base planar { x: …, y: …, yaw: …, footprint: … }`.
    Base(Vec<Field>, Span),
    Chain(Chain),
    Hand(HandDef),
    /// `group NAME = [a, b]`.
    Group(Ident, Vec<Ident>, Span),
    Config(ConfigDef),
    Collision(CollisionDef),
}

/// `chain NAME from PARENT [at …] { joint … }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    pub name: Ident,
    pub from: Ident,
    pub at: Option<At>,
    pub joints: Vec<JointDef>,
    pub span: Span,
}

/// The kind of a joint; the checked model keeps the same type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
    Fixed,
}

/// An axis as written: a named one (`x`, `-y`) or a vector.
#[derive(Clone, Debug, PartialEq)]
pub enum AxisDef {
    Named {
        axis: u8,
        negative: bool,
        span: Span,
    },
    Vector(Numbers),
}

#[derive(Clone, Debug, PartialEq)]
pub struct JointDef {
    pub name: Ident,
    pub kind: JointKind,
    pub kind_span: Span,
    pub axis: Option<AxisDef>,
    pub limit: Option<Range>,
    /// The link after the joint and where the shape sits in the link frame.
    pub link: Option<(Shape, Option<At>)>,
    /// Where the joint sits in the previous link's frame.
    pub at: Option<At>,
    pub span: Span,
}

/// `hand NAME on CHAIN_OR_LINK { open w  closed w  tcp (…) }`.
#[derive(Clone, Debug, PartialEq)]
pub struct HandDef {
    pub name: Ident,
    pub on: Ident,
    pub open: Option<Number>,
    pub closed: Option<Number>,
    pub tcp: Option<At>,
    /// `fingers [joint, …]`: the joints the hand opens and closes by.
    pub fingers: Option<(Vec<Ident>, Span)>,
    pub span: Span,
}

/// `config NAME: GROUP = [values]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigDef {
    pub name: Ident,
    pub group: Ident,
    pub values: Numbers,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub name: Ident,
    pub kind: WorldKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum WorldKind {
    /// `= gate_traversal { walls: 8, … }`.
    Gates(Vec<Field>, Span),
    Scene(Vec<WorldPart>),
}

#[derive(Clone, Debug, PartialEq)]
pub enum WorldPart {
    /// `robot NAME [at …] [config NAME]`.
    Robot(Ident, Option<At>, Option<Ident>, Span),
    Entity(EntityDef),
    /// `floor none`: the world has no ground plane.
    NoFloor(Span),
}

/// The kind of a world entity; the checked model keeps the same type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EntityKind {
    Surface,
    Obstacle,
    Object,
    Region,
}

impl EntityKind {
    pub const ALL: [EntityKind; 4] = [
        EntityKind::Object,
        EntityKind::Surface,
        EntityKind::Obstacle,
        EntityKind::Region,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            EntityKind::Surface => "surface",
            EntityKind::Obstacle => "obstacle",
            EntityKind::Object => "object",
            EntityKind::Region => "region",
        }
    }

    pub fn of(s: &str) -> Option<EntityKind> {
        Some(match s {
            "surface" => EntityKind::Surface,
            "obstacle" => EntityKind::Obstacle,
            "object" => EntityKind::Object,
            "region" => EntityKind::Region,
            _ => return None,
        })
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Placement {
    /// `on SURFACE at (x, y) [yaw θ]`: relative to the centre of the surface's top.
    On(Ident, At),
    /// `at (x, y, z) [rotation]`: the shape's centre in the world frame.
    At(At),
}

/// `object NAME: SHAPE PLACEMENT [as CLASS]`, and the same for the other kinds.
#[derive(Clone, Debug, PartialEq)]
pub struct EntityDef {
    pub kind: EntityKind,
    pub name: Ident,
    pub shape: Shape,
    pub placement: Placement,
    pub class: Option<Ident>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub name: Ident,
    pub source: DomainSource,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DomainSource {
    /// The byte range of the PDDL text between the braces.
    Inline(Span),
    File(StrLit),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Bind {
    pub domain: Ident,
    pub types: Vec<BindType>,
    pub predicates: Vec<BindPredicate>,
    pub actions: Vec<BindAction>,
}

/// One alternative of `type T = …`: a kind or class name, or an explicit `{a, b}` set.
#[derive(Clone, Debug, PartialEq)]
pub enum Selector {
    Name(Ident),
    Set(Vec<Ident>, Span),
}

/// `type PDDL_TYPE = SELECTOR | SELECTOR`.
#[derive(Clone, Debug, PartialEq)]
pub struct BindType {
    pub pddl_type: Ident,
    pub selectors: Vec<Selector>,
    pub span: Span,
}

/// `predicate p(x, y) = CONDITION`.
#[derive(Clone, Debug, PartialEq)]
pub struct BindPredicate {
    pub name: Ident,
    pub params: Vec<Ident>,
    pub params_span: Span,
    pub body: Cond,
    pub span: Span,
}

/// `action a(x, y) -> ACTION [cost EXPR]`.
#[derive(Clone, Debug, PartialEq)]
pub struct BindAction {
    pub name: Ident,
    pub params: Vec<Ident>,
    pub params_span: Span,
    pub body: Expr,
    pub cost: Option<CostExpr>,
    pub span: Span,
}

/// The numeric expression after `cost` in an action binding.
#[derive(Clone, Debug, PartialEq)]
pub enum CostExpr {
    Number(Number),
    /// `distance(a, b)`: a measure (or, for the checker to reject, any other call).
    Call {
        name: Ident,
        args: Vec<CostExpr>,
        args_span: Span,
        span: Span,
    },
    /// A bare name, which is never a number; kept so that the checker can say so.
    Name(Ident),
    Binary {
        op: CostOp,
        lhs: Box<CostExpr>,
        rhs: Box<CostExpr>,
        span: Span,
    },
}

impl CostExpr {
    pub fn span(&self) -> Span {
        match self {
            CostExpr::Number(n) => n.span,
            CostExpr::Call { span, .. } | CostExpr::Binary { span, .. } => *span,
            CostExpr::Name(n) => n.span,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CostOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// `name: kind | kind`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: Ident,
    pub types: Vec<Ident>,
    pub span: Span,
}

/// `predicate NAME(params) = CONDITION`.
#[derive(Clone, Debug, PartialEq)]
pub struct PredicateDef {
    pub name: Ident,
    pub params: Vec<Param>,
    pub body: Cond,
}

/// `fact NAME(params)`: a discrete state variable, changed by `set`.
#[derive(Clone, Debug, PartialEq)]
pub struct FactDef {
    pub name: Ident,
    pub params: Vec<Param>,
}

/// What an `extern` registers; the checked model keeps the same type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExternKind {
    Predicate,
    Sampler,
    Planner,
}

impl ExternKind {
    pub fn as_str(self) -> &'static str {
        match self {
            ExternKind::Predicate => "predicate",
            ExternKind::Sampler => "sampler",
            ExternKind::Planner => "planner",
        }
    }
}

/// `extern predicate|sampler NAME(params)`, `extern planner NAME`: registered from Rust.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternDef {
    pub kind: ExternKind,
    pub name: Ident,
    pub params: Vec<Param>,
}

/// `action NAME(params) = ACTION`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDef {
    pub name: Ident,
    pub params: Vec<Param>,
    pub body: Expr,
}

/// `task NAME in WORLD = ACTION [goal CONDITION]`.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskDef {
    pub name: Ident,
    pub world: Ident,
    pub body: Expr,
    pub goal: Option<Box<Cond>>,
}

// ----- actions -----

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

// A long sequence is a vector of these; this keeps them from growing back.
const _: () = assert!(std::mem::size_of::<Expr>() <= 104);

/// Options of the planning actions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Opts {
    pub via: Option<Ident>,
    pub budget: Option<Number>,
    pub count: Option<Number>,
    /// A `tsr`'s `hold` coordinates.
    pub hold: Vec<Ident>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum MoveTarget {
    Named(Ident),
    Values(Numbers),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HandSetting {
    Open,
    Close,
}

/// `name(args)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub name: Ident,
    pub args: Vec<Arg>,
    pub args_span: Span,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    Sequence(Vec<Expr>),
    Parallel(Vec<Expr>),
    Repeat(Box<Cond>, Vec<Expr>),
    Checkpoint(Vec<Expr>),
    /// `move GROUP to CONFIG`. The rare forms with large payloads are boxed, so that the
    /// common ones (calls) set the size of every action.
    Move(Box<MoveTo>),
    /// `pose GROUP at … [in FRAME]`.
    Pose(Box<PoseAt>),
    /// `poses GROUP from SAMPLER(args)`.
    Poses(Ident, Box<Call>, Box<Opts>),
    /// `tsr GROUP { frame: …, x: …, … }`.
    Tsr(Ident, Vec<Field>, Box<Opts>),
    /// `hand [HAND] open|close`.
    Hand(Option<Ident>, HandSetting),
    /// `approach GROUP along AXIS DIST [in tool]`, `retreat …`.
    Relative(Box<RelativeMove>),
    /// `attach OBJECT to HAND`.
    Attach(Path, Ident),
    /// `detach OBJECT [onto SURFACE]`.
    Detach(Path, Option<Path>),
    /// `set [not] FACT(args)`.
    Set(bool, Box<Call>),
    /// `plan DOMAIN goal (PDDL)`.
    Plan(Ident, Arc<PlanGoal>),
    Automaton(Automaton),
    Traverse,
    Call(Call),
}

/// `move GROUP to CONFIG`.
#[derive(Clone, Debug, PartialEq)]
pub struct MoveTo {
    pub group: Ident,
    pub target: MoveTarget,
    pub opts: Opts,
}

/// A straight line of the tool frame: `approach`/`retreat GROUP along AXIS DIST [in tool]`.
#[derive(Clone, Debug, PartialEq)]
pub struct RelativeMove {
    /// `retreat` rather than `approach` (the same motion; the word says what it is for).
    pub retreat: bool,
    pub group: Ident,
    /// The axis index (0 x, 1 y, 2 z) and whether it is negated.
    pub axis: u8,
    pub negative: bool,
    pub axis_span: Span,
    pub distance: Number,
    /// The axis is the tool's rather than the robot base's.
    pub in_tool: bool,
}

/// `pose GROUP at … [in FRAME]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseAt {
    pub group: Ident,
    pub at: At,
    pub frame: Option<Path>,
    pub opts: Opts,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Automaton {
    pub starts: Vec<Ident>,
    pub accepts: Vec<Ident>,
    pub states: Vec<StateDef>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct StateDef {
    pub name: Ident,
    pub branches: Vec<Branch>,
    pub span: Span,
}

/// An action of a state and where its configurations go.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    pub action: Expr,
    pub transitions: Vec<Transition>,
}

/// `-> TARGET [when GUARD]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    pub target: Ident,
    pub guard: Option<Cond>,
    pub span: Span,
}

// ----- conditions -----

/// `name(args)` or `domain.name(args)` in a condition.
#[derive(Clone, Debug, PartialEq)]
pub struct PredCall {
    pub name: Path,
    pub args: Vec<Arg>,
    pub args_span: Span,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Cond {
    pub kind: CondKind,
    pub span: Span,
}

// A long condition is a vector of these; this keeps them from growing back.
const _: () = assert!(std::mem::size_of::<Cond>() <= 104);

/// The entities an `any` stands for: those of a kind or class, and of them only those that
/// meet `filter` (in which the kind's name stands for the entity) when it is given.
#[derive(Clone, Debug, PartialEq)]
pub struct AnyOf {
    pub kind: Ident,
    pub filter: Option<Cond>,
}

/// `forall var: kind . body` (`all`) or `exists var: kind . body`.
#[derive(Clone, Debug, PartialEq)]
pub struct Quant {
    pub all: bool,
    pub var: Ident,
    pub kind: Ident,
    pub body: Cond,
}

#[derive(Clone, Debug, PartialEq)]
pub enum CondKind {
    True,
    False,
    Pred(PredCall),
    /// `distance(a, b) < 0.1`. The call is boxed: comparisons are rare, and unboxed it made
    /// every condition a third larger.
    Compare(Box<PredCall>, CmpOp, Number),
    Not(Box<Cond>),
    And(Vec<Cond>),
    Or(Vec<Cond>),
    Quant(Box<Quant>),
}

/// The PDDL goal of a `plan`, read by the PDDL parser with its item (on the parsing
/// threads), not by each of the goal's readers (the checker, the editor index) on their
/// own. Shared, as the checker keeps it for every instance of the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanGoal {
    /// The goal's text in the file, from its `(` to its `)`.
    pub span: Span,
    /// The goal as the PDDL front end reads it.
    pub gd: Gd,
    /// What reading it reported; the checker reports these.
    pub diags: Vec<Diagnostic>,
}
