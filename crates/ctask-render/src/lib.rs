//! Pictures of the documents ctask writes. Every renderer reads plain data (a plan
//! document, a trajectory tree, a hierarchy) and returns the bytes of one file; the CLI
//! decides where they go.

pub mod html;
