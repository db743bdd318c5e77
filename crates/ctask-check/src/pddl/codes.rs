//! Stable diagnostic codes of the PDDL checker (`P02xx`–`P07xx`). The parser's codes
//! (`P00xx`, `P01xx`) are in `ctask_syntax::pddl::codes`; `README.md` lists them all.

pub const UNKNOWN_PREDICATE: &str = "P0201";
pub const UNKNOWN_TYPE: &str = "P0202";
pub const UNKNOWN_OBJECT: &str = "P0203";
pub const UNKNOWN_VARIABLE: &str = "P0204";
pub const DOMAIN_NAME_MISMATCH: &str = "P0205";
pub const NO_DOMAIN_NAMED: &str = "P0206";
pub const MISSING_DOMAIN_OR_PROBLEM: &str = "P0207";
pub const VARIABLE_IN_INIT: &str = "P0208";
pub const EXTRA_DEFINITION: &str = "P0209";
pub const MISSING_GOAL: &str = "P0210";

pub const DUPLICATE_TYPE: &str = "P0301";
pub const DUPLICATE_PREDICATE: &str = "P0302";
pub const DUPLICATE_ACTION: &str = "P0303";
pub const DUPLICATE_OBJECT: &str = "P0304";
pub const DUPLICATE_VARIABLE: &str = "P0305";
pub const OBJECT_REPEATS_CONSTANT: &str = "P0306";

pub const WRONG_ARITY: &str = "P0401";
pub const TYPE_MISMATCH: &str = "P0402";
pub const TYPE_CYCLE: &str = "P0403";
pub const OBJECT_SUPERTYPE: &str = "P0404";

pub const UNDECLARED_REQUIREMENT: &str = "P0501";

pub const UNKNOWN_FUNCTION: &str = "P0701";
pub const UNSUPPORTED_NUMERIC: &str = "P0702";
pub const DUPLICATE_VALUE: &str = "P0703";
pub const NOT_STRATIFIED: &str = "P0704";
pub const DERIVED_IN_EFFECT: &str = "P0705";

pub const PLAN_UNKNOWN_ACTION: &str = "P0601";
pub const PLAN_WRONG_ARITY: &str = "P0602";
pub const PLAN_UNKNOWN_OBJECT: &str = "P0603";
pub const PLAN_TYPE_MISMATCH: &str = "P0604";
pub const PLAN_SYNTAX: &str = "P0605";
