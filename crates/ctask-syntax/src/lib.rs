//! Source text for ctask: files, spans, diagnostics as data, and the parsers for `.ctask`
//! files and for PDDL (standalone or embedded in `.ctask` files). Parsing never fails: every entry point
//! returns what it could build together with diagnostics.

pub mod ctask;
pub mod diagnostic;
pub mod pddl;
pub mod source;
pub mod span;

pub use diagnostic::{Diagnostic, Edit, Fix, Label, MAX_MESSAGE, Severity, has_errors};
pub use source::{Position, SourceFile, SourceMap, read_bounded, read_source};
pub use span::{FileId, Span};
