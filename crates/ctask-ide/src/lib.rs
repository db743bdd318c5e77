//! Editor analyses of `.ctask` files, as plain data: diagnostics, hover, go to definition,
//! document symbols, completion, signature help, quick fixes, semantic tokens and
//! formatting. Positions are byte offsets
//! and results are spans into [`Analysis::sources`]; this crate knows nothing of LSP or
//! JSON (the editor server, `ctask-lsp`, converts) and does no IO (files arrive through a
//! [`SourceLoader`], the checker's).

mod analysis;
mod builtins;
mod code_actions;
mod completion;
mod definition;
mod format;
mod hover;
pub mod keywords;
mod signature_help;
mod symbols;
mod tokens;

pub use analysis::{Analysis, Checked, MAIN, analysis, analyze, check, check_cancellable};
pub use builtins::Builtin;
pub use code_actions::{CodeAction, code_actions};
pub use completion::{Completion, CompletionKind, Completions, MAX_COMPLETIONS, completions};
pub use ctask_check::ctask::names::{DefId, DefKind, Names};
pub use ctask_check::ctask::{FsLoader, MemoryLoader, SourceLoader};
pub use ctask_syntax::{Edit, Fix};
pub use definition::{Target, definition};
pub use format::format;
pub use hover::{Hover, hover};
pub use signature_help::{SignatureHelp, signature_help};
pub use symbols::{Symbol, document_symbols};
pub use tokens::{SemanticToken, TokenClass, semantic_tokens};
