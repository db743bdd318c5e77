//! PDDL: lexer, parser and syntax tree.
//!
//! [`parse_pddl`] reads any number of `(define …)` forms from a byte range of a text (a
//! standalone `.pddl` file, or a block embedded in a `.ctask` file) and returns the tree it
//! built together with diagnostics; [`parse_goal`] reads one goal description (a `plan`'s
//! goal in a `.ctask` item) the way a problem's `:goal` is read. Name resolution and type checking live in `ctask-check`.

pub mod ast;
pub mod codes;
mod diags;
pub mod hash;
mod intern;
pub mod lexer;
mod parser;
pub mod suggest;

pub use ast::PddlItem;
pub use diags::{Diags, MAX_DIAGNOSTICS};
pub use lexer::{Token, TokenKind, tokenize};
pub use parser::{MAX_DEPTH, parse_goal, parse_pddl};
