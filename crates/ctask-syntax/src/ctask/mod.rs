//! The `.ctask` language: lexer and item splitter (logos), grammar (pest, in
//! `grammar/ctask.pest`) and syntax tree.
//!
//! [`parse`] never fails: it returns the items that parsed and diagnostics for the rest. The
//! file is first split into top-level items ([`split`]), each item is parsed on its own, so
//! one syntax error never hides errors in other items. Name resolution, types and the typed
//! model live in `ctask-check`.

pub mod ast;
pub mod codes;
mod goal;
mod parse;
mod split;

pub use goal::parse_goal;
pub use split::{
    Chunk, ITEM_KEYWORDS, MAX_ITEM_BYTES, MAX_NESTING, Token, TokenKind, split, tokenize,
};

use crate::diagnostic::Diagnostic;
use crate::pddl::Diags;
use crate::span::FileId;
use ast::{Ident, Module};

/// Parses a whole `.ctask` file.
pub fn parse(file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
    let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
    let chunks = split(file, text, &mut diags);
    let mut module = Module::default();
    for c in chunks {
        let item = if c.skip {
            None
        } else {
            parse::parse_item(file, text, c.start, c.end, c.keyword, &mut diags)
        };
        match item {
            Some(i) => module.items.push(i),
            None => {
                if let Some((name, span)) = c.name {
                    module.broken.push((c.keyword, Ident { text: name, span }));
                }
            }
        }
    }
    (module, diags.into_vec())
}
