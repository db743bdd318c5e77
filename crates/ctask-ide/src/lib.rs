//! Editor analyses of `.ctask` files, as plain data: diagnostics (with those of the files
//! read, on the strings naming them), hover, go to definition, references and highlights,
//! rename, document and workspace symbols, folding ranges, completion, signature help,
//! quick fixes, semantic tokens and
//! formatting. Positions are byte offsets
//! and results are spans into [`Analysis::sources`]; this crate knows nothing of LSP or
//! JSON (the editor server, `ctask-lsp`, converts) and does no IO (files arrive through a
//! [`SourceLoader`], the checker's).

mod analysis;
mod builtins;
mod code_actions;
mod completion;
mod definition;
mod folding;
mod format;
mod hover;
mod imports;
pub mod keywords;
mod references;
mod rename;
mod signature_help;
mod symbols;
mod tokens;
mod workspace;

pub use analysis::{Analysis, Checked, MAIN, analysis, analyze, check, check_cancellable};
pub use builtins::Builtin;
pub use code_actions::{CodeAction, code_actions};
pub use completion::{Completion, CompletionKind, Completions, MAX_COMPLETIONS, completions};
pub use ctask_check::ctask::names::{DefId, DefKind, Names};
pub use ctask_check::ctask::{FsLoader, MemoryLoader, SourceLoader};
pub use ctask_syntax::{Edit, Fix};
pub use definition::{Target, definition};
pub use folding::{Fold, FoldKind, folding_ranges};
pub use format::{format, format_range};
pub use hover::{Hover, hover};
pub use imports::{IN_READ_FILE, import_diagnostics};
pub use references::{
    DefKey, Reference, def_at, def_key, find_def, highlights, occurrences_of, references,
};
pub use rename::{prepare_rename, rename, rename_def};
pub use signature_help::{SignatureHelp, signature_help};
pub use symbols::{Symbol, document_symbols};
pub use tokens::{SemanticToken, TokenClass, semantic_tokens};
pub use workspace::{WorkspaceSymbol, workspace_symbols};
