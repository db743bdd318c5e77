//! The built-in predicates, samplers and planners, as data: the checker reads these tables
//! for names, arities and argument kinds, and the runtime registers its implementations
//! under the same names (next to the ones a program declares with `extern`).

use crate::model::EntityKind;

/// Which entity kinds an argument accepts.
pub type Kinds = &'static [EntityKind];

const ANY: Kinds = &[
    EntityKind::Object,
    EntityKind::Surface,
    EntityKind::Obstacle,
    EntityKind::Region,
];
const OBJECT: Kinds = &[EntityKind::Object];
const SUPPORT: Kinds = &[EntityKind::Object, EntityKind::Surface];
const CONTAINER: Kinds = &[EntityKind::Region, EntityKind::Surface, EntityKind::Object];
const SURFACE: Kinds = &[EntityKind::Surface];

/// A built-in geometric predicate (or a measure, which conditions compare with a number).
#[derive(Debug)]
pub struct BuiltinPredicate {
    pub name: &'static str,
    pub params: &'static [(&'static str, Kinds)],
    /// How many trailing parameters may be left out.
    pub optional: usize,
    /// True for a measure such as `distance`, used as `distance(a, b) < 0.1`.
    pub measure: bool,
    pub doc: &'static str,
}

pub const BUILTIN_PREDICATES: &[BuiltinPredicate] = &[
    BuiltinPredicate {
        name: "resting_on",
        params: &[("x", OBJECT), ("y", SUPPORT)],
        optional: 0,
        measure: false,
        doc: "x is supported by the top of y (in contact, within its footprint)",
    },
    BuiltinPredicate {
        name: "clear_above",
        params: &[("x", SUPPORT)],
        optional: 0,
        measure: false,
        doc: "nothing rests on x",
    },
    BuiltinPredicate {
        name: "attached",
        params: &[("x", OBJECT), ("hand", &[])],
        optional: 1,
        measure: false,
        doc: "x is held (by the named hand, if given)",
    },
    BuiltinPredicate {
        name: "hand_empty",
        params: &[("hand", &[])],
        optional: 1,
        measure: false,
        doc: "the hand (or every hand) holds nothing",
    },
    BuiltinPredicate {
        name: "inside",
        params: &[("x", OBJECT), ("container", CONTAINER)],
        optional: 0,
        measure: false,
        doc: "x lies within the volume of the container (a region, or above a surface)",
    },
    BuiltinPredicate {
        name: "at_edge",
        params: &[("x", OBJECT), ("s", SURFACE)],
        optional: 0,
        measure: false,
        doc: "x rests on s and overhangs the edge of s nearest the robot",
    },
    BuiltinPredicate {
        name: "touching",
        params: &[("x", ANY), ("y", ANY)],
        optional: 0,
        measure: false,
        doc: "the shapes of x and y are in contact",
    },
    BuiltinPredicate {
        name: "distance",
        params: &[("x", ANY), ("y", ANY)],
        optional: 0,
        measure: true,
        doc: "the distance between the centres of x and y, in metres",
    },
    BuiltinPredicate {
        name: "height_above",
        params: &[("x", ANY), ("y", ANY)],
        optional: 0,
        measure: true,
        doc: "how far the bottom of x is above the top of y, in metres",
    },
];

/// The kind of a named sampler option's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptionKind {
    /// An entity.
    Entity(Kinds),
    /// A length range such as `0.6..0.9`.
    LengthRange,
    /// One of these words.
    Word(&'static [&'static str]),
}

/// A built-in generator of hand or base poses for `poses GROUP from SAMPLER(…)`.
#[derive(Debug)]
pub struct BuiltinSampler {
    pub name: &'static str,
    /// Positional entity arguments.
    pub params: &'static [(&'static str, Kinds)],
    /// Named options and whether each is required.
    pub options: &'static [(&'static str, OptionKind, bool)],
    pub doc: &'static str,
}

pub const BUILTIN_SAMPLERS: &[BuiltinSampler] = &[
    BuiltinSampler {
        name: "ring",
        params: &[],
        options: &[
            ("around", OptionKind::Entity(ANY), true),
            ("radius", OptionKind::LengthRange, true),
            ("facing", OptionKind::Entity(ANY), false),
        ],
        doc: "base poses on a ring around an entity, facing it (or another entity)",
    },
    BuiltinSampler {
        name: "grasps",
        params: &[("o", OBJECT)],
        options: &[("approach", OptionKind::Word(&["side", "top", "any"]), false)],
        doc: "hand poses that grasp the object from the side, from the top, or either",
    },
    BuiltinSampler {
        name: "placements",
        params: &[("o", OBJECT), ("onto", CONTAINER)],
        options: &[],
        doc: "hand poses that put the held object on (or into) the target",
    },
];

/// A built-in primitive planner for the configuration planning action.
#[derive(Debug)]
pub struct BuiltinPlanner {
    pub name: &'static str,
    /// True when it can keep the hand inside a task space region while it plans.
    pub constrained: bool,
    pub doc: &'static str,
}

pub const BUILTIN_PLANNERS: &[BuiltinPlanner] = &[
    BuiltinPlanner {
        name: "birrt",
        constrained: false,
        doc: "bidirectional RRT (RRT-Connect)",
    },
    BuiltinPlanner {
        name: "rrt",
        constrained: false,
        doc: "RRT",
    },
    BuiltinPlanner {
        name: "prm",
        constrained: false,
        doc: "probabilistic roadmap",
    },
    BuiltinPlanner {
        name: "cbirrt",
        constrained: true,
        doc: "constrained bidirectional RRT, for TSR constraints",
    },
    BuiltinPlanner {
        name: "direct",
        constrained: false,
        doc: "a straight line in configuration space, checked for collisions",
    },
];

/// The planner used when an action names none.
pub const DEFAULT_PLANNER: &str = "birrt";
/// The planner used for a TSR action that names none.
pub const DEFAULT_TSR_PLANNER: &str = "cbirrt";
/// The sample count of `pose`, `poses` and `tsr` when none is given.
pub const DEFAULT_COUNT: u32 = 8;

pub fn predicate(name: &str) -> Option<&'static BuiltinPredicate> {
    BUILTIN_PREDICATES.iter().find(|p| p.name == name)
}

pub fn sampler(name: &str) -> Option<&'static BuiltinSampler> {
    BUILTIN_SAMPLERS.iter().find(|p| p.name == name)
}

pub fn planner(name: &str) -> Option<&'static BuiltinPlanner> {
    BUILTIN_PLANNERS.iter().find(|p| p.name == name)
}
