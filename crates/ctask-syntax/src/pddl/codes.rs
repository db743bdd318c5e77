//! Stable diagnostic codes of the PDDL parser. The table with explanations is in
//! `crates/ctask-check/README.md`, next to the codes of the checker.

/// A character that cannot start any PDDL token.
pub const UNEXPECTED_CHAR: &str = "P0001";
/// A token where the grammar expects something else ("expected …, found …").
pub const UNEXPECTED_TOKEN: &str = "P0002";
/// A `(` without its `)` before the end of the input.
pub const UNCLOSED_PAREN: &str = "P0003";
/// A `)` with no `(` to close.
pub const UNMATCHED_PAREN: &str = "P0004";
/// Parentheses nested deeper than [`super::MAX_DEPTH`].
pub const NESTING_TOO_DEEP: &str = "P0005";
/// The diagnostic cap was reached.
pub const TOO_MANY_ERRORS: &str = "P0006";
/// A section keyword that PDDL does not define, such as `(:actions …)`.
pub const UNKNOWN_SECTION: &str = "P0007";
/// A section given twice where only one is allowed (`:precondition`, `:goal`, …).
pub const DUPLICATE_SECTION: &str = "P0008";
/// A part that ctask reads but ignores (a warning): `(not …)` in `:init`, `:length`.
pub const IGNORED: &str = "P0009";

/// A requirement PDDL defines but ctask does not support.
pub const UNSUPPORTED_REQUIREMENT: &str = "P0101";
/// A requirement keyword PDDL does not define.
pub const UNKNOWN_REQUIREMENT: &str = "P0102";
/// A section that belongs to an unsupported requirement (`:durative-action`,
/// `:constraints`).
pub const UNSUPPORTED_SECTION: &str = "P0103";
/// A numeric expression or effect beyond action costs, or another construct of an
/// unsupported requirement inside a formula (`decrease`, `(< …)`, arithmetic, `preference`).
pub const UNSUPPORTED_EXPRESSION: &str = "P0104";
