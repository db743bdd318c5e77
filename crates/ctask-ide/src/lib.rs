//! Editor analyses of `.ctask` files, as plain data: diagnostics, hover, go to definition,
//! document symbols, completion, semantic tokens and formatting. Positions are byte offsets
//! and results are spans into [`Analysis::sources`]; this crate knows nothing of LSP or
//! JSON (the editor server, `ctask-lsp`, converts) and does no IO (files arrive through a
//! [`SourceLoader`], the checker's).

mod analysis;
mod builtins;
mod completion;
mod definition;
mod format;
mod hover;
pub mod keywords;
mod symbols;
mod tokens;

pub use analysis::{Analysis, Checked, MAIN, analysis, analyze, check, check_cancellable};
pub use builtins::Builtin;
pub use completion::{Completion, CompletionKind, completions};
pub use ctask_check::ctask::names::{DefId, DefKind, Names};
pub use ctask_check::ctask::{FsLoader, MemoryLoader, SourceLoader};
pub use definition::{Target, definition};
pub use format::format;
pub use hover::{Hover, hover};
pub use symbols::{Symbol, document_symbols};
pub use tokens::{SemanticToken, TokenClass, semantic_tokens};
