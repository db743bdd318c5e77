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
    parse_with(file, text, cancel, MAX_BATCH_ITEMS)
}

/// [`parse`] with every item parsed by a grammar call of its own: what the batched parse
/// must give (the tests and the fuzz target compare the two).
#[doc(hidden)]
pub fn parse_one_by_one(file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
    parse_with(file, text, &|| false, 1)
}

fn parse_with(
    file: FileId,
    text: &str,
    cancel: Cancel<'_>,
    batch: usize,
) -> (Module, Vec<Diagnostic>) {
    let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
    let chunks = split(file, text, &mut diags);
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(MAX_PARSE_THREADS)
        .min(text.len() / PARSE_BYTES_PER_THREAD)
        .max(1);
    let runs = runs_of(&chunks, threads);
    let parsed: Vec<Parsed> = if runs.len() <= 1 {
        vec![parse_run(file, text, &chunks, cancel, batch)]
    } else {
        std::thread::scope(|scope| {
            let handles: Vec<_> = runs
                .iter()
                .map(|r| scope.spawn(|| parse_run(file, text, &chunks[r.clone()], cancel, batch)))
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
    // The first run's vector takes the others' items (a large allocation grows without
    // copying its pages); the runs' failed chunks are numbered from the file's first chunk.
    let mut parsed = parsed.into_iter().zip(&runs);
    let mut items = Vec::new();
    let mut failed = Vec::new();
    if let Some((first, _)) = parsed.next() {
        items = first.items;
        failed = first.failed;
        diags.append(first.diags);
    }
    for (run, range) in parsed {
        items.extend(run.items);
        failed.extend(run.failed.into_iter().map(|i| i + range.start));
        diags.append(run.diags);
    }
    let broken = failed
        .into_iter()
        .filter_map(|i| {
            let c = &chunks[i];
            let span = c.name?;
            Some((
                c.keyword,
                Ident {
                    text: text[span.range()].to_string(),
                    span,
                },
            ))
        })
        .collect();
    let module = Module { items, broken };
    (module, diags.into_vec())
}

/// At most this many threads parse one file.
pub const MAX_PARSE_THREADS: usize = 4;
/// A file gets one more parsing thread per this many bytes: below it, starting a thread
/// costs more than it saves.
const PARSE_BYTES_PER_THREAD: usize = 64 << 10;

/// How often (in items) a cancellable parse asks whether to go on.
pub const CANCEL_POLL_ITEMS: usize = 32;

/// At most this many items of one kind are parsed with one grammar call.
const MAX_BATCH_ITEMS: usize = 128;

/// What a run of chunks parsed to.
struct Parsed {
    /// The items that parsed, in file order.
    items: Vec<Item>,
    /// The chunks that did not (or were not parsed), as indices into the run, ascending.
    failed: Vec<usize>,
    diags: Diags,
}

/// Parses `chunks` in order: runs of up to `batch` neighbouring items of one kind with one
/// grammar call each, the others (and any run that does not parse as a whole) one by one.
fn parse_run(
    file: FileId,
    text: &str,
    chunks: &[Chunk],
    cancel: Cancel<'_>,
    batch: usize,
) -> Parsed {
    let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
    // Failed chunks are kept as indices, not as empty slots among the items: a file of a
    // million broken words would otherwise hold a million item-sized holes.
    let mut items = Vec::with_capacity(chunks.len());
    let mut failed = Vec::new();
    let mut keep = |i: usize, item: Option<Item>, items: &mut Vec<Item>| match item {
        Some(item) => items.push(item),
        None => failed.push(i),
    };
    let mut next_poll = CANCEL_POLL_ITEMS;
    let one = |c: &Chunk, diags: &mut Diags| {
        parse::parse_item(
            file,
            text,
            c.start,
            c.end,
            c.keyword,
            c.keywords_inside,
            diags,
        )
    };
    let batchable = |c: &Chunk| !c.skip && !c.keywords_inside;
    // After a run that did not parse as a whole, runs start short again and double with
    // every success: in a file of broken items a long run would fail at once every time.
    let mut size = batch;
    let mut i = 0;
    while i < chunks.len() {
        if i >= next_poll {
            next_poll = i + CANCEL_POLL_ITEMS;
            if cancel() {
                (i..chunks.len()).for_each(|j| keep(j, None, &mut items));
                break;
            }
        }
        let c = &chunks[i];
        if c.skip {
            keep(i, None, &mut items);
            i += 1;
            continue;
        }
        let rule = parse::batch_rule(c.keyword).filter(|_| size > 1 && batchable(c));
        let run = chunks[i..]
            .iter()
            .take(size)
            .take_while(|d| d.keyword == c.keyword && batchable(d))
            .count();
        if let Some(rule) = rule
            && run > 1
        {
            match parse::parse_batch(file, text, &chunks[i..i + run], rule, &mut diags) {
                Ok(parsed) => {
                    for (j, item) in parsed.into_iter().enumerate() {
                        keep(i + j, item, &mut items);
                    }
                    i += run;
                    size = (size * 2).min(batch);
                }
                Err(k) => {
                    for j in i..=i + k {
                        let item = one(&chunks[j], &mut diags);
                        keep(j, item, &mut items);
                    }
                    i += k + 1;
                    size = 1;
                }
            }
        } else {
            let errors = diags.error_count();
            let item = one(c, &mut diags);
            // An item kept in spite of an error (text after it) is no sign that the next
            // run would parse.
            if item.is_some() && diags.error_count() == errors {
                size = (size * 2).min(batch);
            }
            keep(i, item, &mut items);
            i += 1;
        }
    }
    Parsed {
        items,
        failed,
        diags,
    }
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
