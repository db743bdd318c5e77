//! Pictures of the documents ctask writes. Every renderer reads plain data (a plan
//! document, a trajectory tree, a hierarchy, an experiment's numbers) and returns the text
//! of one file: an SVG picture, drawn through plotters' SVG backend, or the self-contained
//! HTML page of the 3-D plan viewer ([`html`]). The CLI decides where it goes.

mod error;
pub mod gates;
mod geometry;
pub mod hierarchy;
pub mod html;
pub mod layout;
pub mod plan_view;
pub mod plot;
pub mod replay;
mod style;
pub mod tree;

pub use error::RenderError;

/// The largest document `ctask render` reads. A plan document of a long search with its
/// tree runs to a few megabytes; past this size a picture would hold more than anyone can
/// see, and reading it would cost seconds.
pub const MAX_DOCUMENT_BYTES: u64 = 64 << 20;
