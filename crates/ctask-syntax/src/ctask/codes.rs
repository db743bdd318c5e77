//! Stable diagnostic codes of the `.ctask` parser (`C00xx`). The checker's codes (`C01xx` and
//! up) are in `ctask_check::ctask::codes`; `crates/ctask-check/README.md` lists them all.

/// Text at the top level that does not start an item (`import`, `robot`, `world`, …).
pub const EXPECTED_ITEM: &str = "C0001";
/// A syntax error inside an item: "expected …, found …".
pub const SYNTAX: &str = "C0002";
/// Braces, parentheses or brackets nested deeper than [`super::MAX_NESTING`].
pub const NESTING_TOO_DEEP: &str = "C0003";
/// The diagnostic cap was reached.
pub const TOO_MANY_ERRORS: &str = "C0004";
/// A part or option given twice where only one is allowed (`via`, `axis`, `limit`, …).
pub const DUPLICATE_PART: &str = "C0005";
/// A number that does not fit in a 64-bit float, or a count that is not a whole number.
pub const BAD_NUMBER: &str = "C0006";
/// An item keyword used inside another item, where it cannot appear.
pub const MISPLACED_ITEM: &str = "C0007";
/// An item larger than [`super::MAX_ITEM_BYTES`], which is refused unparsed.
pub const ITEM_TOO_LARGE: &str = "C0008";
/// A block comment `/*` without its `*/`, which makes the rest of the file a comment.
pub const UNCLOSED_COMMENT: &str = "C0009";
