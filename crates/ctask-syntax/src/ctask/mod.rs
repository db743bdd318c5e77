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
use ast::{Ident, Item, Module};

/// Parses a whole `.ctask` file.
///
/// Items are independent, so a large file's items are parsed on up to
/// [`MAX_PARSE_THREADS`] threads in contiguous runs; the result (items and diagnostics, in
/// file order) is the same as parsing them one after another.
pub fn parse(file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
    parse_cancellable(file, text, &|| false)
}

/// A test, polled while parsing, that says the result is no longer wanted (an editor's
/// newer version of the text has arrived). It may be called from several threads.
pub type Cancel<'a> = &'a (dyn Fn() -> bool + Sync);

/// Like [`parse`], but stops early once `cancel` says so (it is polled every
/// [`CANCEL_POLL_ITEMS`] items); the result is then incomplete, and a caller that asked for
/// cancellation discards it.
pub fn parse_cancellable(
    file: FileId,
    text: &str,
    cancel: Cancel<'_>,
) -> (Module, Vec<Diagnostic>) {
    let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
    let chunks = split(file, text, &mut diags);
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(MAX_PARSE_THREADS)
        .min(text.len() / PARSE_BYTES_PER_THREAD)
        .max(1);
    let runs = runs_of(&chunks, threads);
    let parsed: Vec<(Vec<Option<Item>>, Diags)> = if runs.len() <= 1 {
        vec![parse_run(file, text, &chunks, cancel)]
    } else {
        std::thread::scope(|scope| {
            let handles: Vec<_> = runs
                .iter()
                .map(|r| scope.spawn(|| parse_run(file, text, &chunks[r.clone()], cancel)))
                .collect();
            handles
                .into_iter()
                .map(|h| match h.join() {
                    Ok(result) => result,
                    Err(panic) => std::panic::resume_unwind(panic),
                })
                .collect()
        })
    };
    let mut module = Module::default();
    let mut items = parsed.into_iter().flat_map(|(items, run_diags)| {
        diags.append(run_diags);
        items
    });
    for c in &chunks {
        match items.next().flatten() {
            Some(i) => module.items.push(i),
            None => {
                if let Some((name, span)) = &c.name {
                    module.broken.push((
                        c.keyword,
                        Ident {
                            text: name.clone(),
                            span: *span,
                        },
                    ));
                }
            }
        }
    }
    drop(items);
    (module, diags.into_vec())
}

/// At most this many threads parse one file.
pub const MAX_PARSE_THREADS: usize = 4;
/// A file gets one more parsing thread per this many bytes: below it, starting a thread
/// costs more than it saves.
const PARSE_BYTES_PER_THREAD: usize = 64 << 10;

/// How often (in items) a cancellable parse asks whether to go on.
pub const CANCEL_POLL_ITEMS: usize = 32;

fn parse_run(
    file: FileId,
    text: &str,
    chunks: &[Chunk],
    cancel: Cancel<'_>,
) -> (Vec<Option<Item>>, Diags) {
    let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
    let mut stopped = false;
    let items = chunks
        .iter()
        .enumerate()
        .map(|(i, c)| {
            if !stopped && i % CANCEL_POLL_ITEMS == CANCEL_POLL_ITEMS - 1 {
                stopped = cancel();
            }
            if c.skip || stopped {
                None
            } else {
                parse::parse_item(
                    file,
                    text,
                    c.start,
                    c.end,
                    c.keyword,
                    c.keywords_inside,
                    &mut diags,
                )
            }
        })
        .collect();
    (items, diags)
}

/// Cuts `chunks` into at most `n` contiguous runs of about equal byte size.
fn runs_of(chunks: &[Chunk], n: usize) -> Vec<std::ops::Range<usize>> {
    let total: usize = chunks.iter().map(|c| c.end - c.start).sum();
    let mut runs = Vec::with_capacity(n);
    let mut start = 0;
    let mut bytes = 0;
    for (i, c) in chunks.iter().enumerate() {
        bytes += c.end - c.start;
        if runs.len() + 1 < n && bytes * n >= total * (runs.len() + 1) {
            runs.push(start..i + 1);
            start = i + 1;
        }
    }
    if start < chunks.len() {
        runs.push(start..chunks.len());
    }
    runs
}
