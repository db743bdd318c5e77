//! Stable diagnostic codes of the `.ctask` checker (`C01xx`–`C09xx`). The parser's codes
//! (`C00xx`) are in `ctask_syntax::ctask::codes`; `README.md` lists them all.

/// An unknown action, predicate, fact, sampler, planner, domain, world or robot.
pub const UNKNOWN_NAME: &str = "C0101";
/// An unknown joint group, joint, link, hand or configuration of a robot.
pub const UNKNOWN_ROBOT_PART: &str = "C0102";
/// An unknown entity (object, surface, obstacle, region) or class.
pub const UNKNOWN_ENTITY: &str = "C0103";
/// A PDDL type, predicate or action that the bound domain does not declare.
pub const UNKNOWN_PDDL_NAME: &str = "C0104";
/// An unknown automaton state.
pub const UNKNOWN_STATE: &str = "C0105";
/// An unknown field, option or shape argument.
pub const UNKNOWN_FIELD: &str = "C0106";
/// An unknown parameter kind.
pub const UNKNOWN_KIND: &str = "C0107";

/// Two definitions with the same name.
pub const DUPLICATE: &str = "C0201";

/// The wrong number of arguments, values or placeholders.
pub const WRONG_ARITY: &str = "C0301";
/// An argument whose kind does not fit the parameter.
pub const WRONG_TYPE: &str = "C0302";
/// A value of the wrong form: a number where a range is expected, and the like.
pub const WRONG_VALUE: &str = "C0303";
/// A unit that does not fit the quantity (`2s` as a length).
pub const WRONG_UNIT: &str = "C0304";
/// A required field or part is missing.
pub const MISSING: &str = "C0305";

/// A domain predicate the binding leaves unbound.
pub const UNBOUND_PREDICATE: &str = "C0401";
/// A domain action the binding leaves unbound.
pub const UNBOUND_ACTION: &str = "C0402";
/// A domain type the binding maps to no entities.
pub const UNBOUND_TYPE: &str = "C0403";
/// A bound action or condition whose parameter kinds do not fit the PDDL parameter types.
pub const BINDING_TYPE_MISMATCH: &str = "C0404";
/// A `plan` over a domain that has no binding.
pub const DOMAIN_NOT_BOUND: &str = "C0405";
/// A domain bound twice.
pub const DUPLICATE_BINDING: &str = "C0406";
/// An action binding's `cost` that replaces the cost the PDDL action declares (a warning).
pub const COST_OVERRIDDEN: &str = "C0407";

/// An automaton without a start state, or with several.
pub const AUTOMATON_START: &str = "C0501";
/// An automaton state no transition reaches (a warning).
pub const UNREACHABLE_STATE: &str = "C0502";
/// No accepting state is reachable from the start state.
pub const NO_ACCEPTING_STATE: &str = "C0503";
/// A transition guard that is not a bound predicate.
pub const GUARD_NOT_BOUND: &str = "C0504";
/// A state with no branches, which would drop every configuration (a warning).
pub const EMPTY_STATE: &str = "C0505";

/// An inverted or empty range.
pub const BAD_RANGE: &str = "C0601";
/// A negative or zero size.
pub const BAD_SIZE: &str = "C0602";
/// Joint limits outside the joint's range, or a configuration value outside its limits.
pub const OUT_OF_LIMITS: &str = "C0603";
/// A value outside what the construct allows (a count of 0, `open: 1.5`).
pub const OUT_OF_RANGE: &str = "C0604";
/// An object placed beside the top of the surface it is on, so nothing holds it up.
pub const OFF_SURFACE: &str = "C0605";
/// An object that starts inside an obstacle, a surface or another object.
pub const OVERLAP: &str = "C0606";

/// Action definitions that call each other in a cycle.
pub const CYCLE: &str = "C0701";

/// A definition nothing uses (a warning).
pub const UNUSED: &str = "C0801";

/// An imported file, URDF or PDDL file that cannot be read.
pub const CANNOT_READ: &str = "C0901";
/// A URDF file that does not parse or uses unsupported joints.
pub const BAD_URDF: &str = "C0902";
/// A construct used where the world cannot support it (`traverse` outside a gate world,
/// a group no robot of the task's world has).
pub const WRONG_WORLD: &str = "C0903";
/// A planner used for something it cannot do (a TSR without a constrained planner; a
/// warning).
pub const PLANNER_MISMATCH: &str = "C0904";
/// More planning instances than one check builds: each `plan` of each task is its domain
/// lowered with the world's entities, and their total size is bounded.
pub const TOO_MANY_PLANS: &str = "C0905";
/// More URDF, PDDL or imported text than one check reads: each reference of a URDF or
/// PDDL file reads it again (a robot or domain of its own), and their total is bounded, as
/// is the imported `.ctask` text.
pub const TOO_MUCH_REFERENCED: &str = "C0906";
/// PDDL types that cover more entity classes than one check builds: each type covers the
/// classes of all its subtypes, and their total is bounded.
pub const TOO_MANY_COVERED: &str = "C0907";
