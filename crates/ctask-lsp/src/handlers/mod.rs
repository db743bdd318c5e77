//! One module per request or notification kind the server answers with analysis results.

pub mod code_action;
pub mod completion;
pub mod definition;
pub mod diagnostics;
pub mod formatting;
pub mod hover;
pub mod semantic_tokens;
pub mod signature_help;
pub mod symbols;
