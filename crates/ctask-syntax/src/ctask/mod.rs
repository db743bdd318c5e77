//! The `.ctask` language: lexer and item splitter (logos), grammar (pest, in
//! `grammar/ctask.pest`) and syntax tree.
//!
//! [`parse`] never fails: it returns the items that parsed and diagnostics for the rest. The
//! file is first split into top-level items ([`split`]), each item is parsed on its own, so
//! one syntax error never hides errors in other items. Name resolution, types and the typed
//! model live in `ctask-check`.

pub mod ast;
pub mod codes;
mod parse;
mod split;

pub use split::{
    Chunk, ITEM_KEYWORDS, MAX_ITEM_BYTES, MAX_NESTING, Token, TokenKind, split, tokenize,
};

use rayon::prelude::*;

use crate::diagnostic::Diagnostic;
use crate::pddl::Diags;
use crate::span::FileId;
use ast::{Ident, Item, Module, Name};

/// Parses a whole `.ctask` file.
///
/// Items are independent, so a file of more than [`PARALLEL_BYTES`] is cut into blocks of
/// neighbouring items that rayon parses in parallel; the blocks are put together in file
/// order. The blocks depend only on the text, never on the number of threads, so the result
/// (items and diagnostics) is the same as parsing the items one after another.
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
    let chunks = split::split(file, text, &mut diags);
    let blocks = blocks(&chunks);
    let parsed: Vec<Parsed> = if blocks.len() <= 1 || text.len() < PARALLEL_BYTES {
        vec![parse_block(file, text, &chunks, 0..chunks.len(), cancel)]
    } else {
        blocks
            .into_par_iter()
            .map(|b| parse_block(file, text, &chunks, b, cancel))
            .collect()
    };
    // The first block's vector takes the others' items, with room for all of them made
    // once (untouched room costs no memory).
    let mut items: Vec<Item> = Vec::new();
    let mut failed = Vec::new();
    for (k, p) in parsed.into_iter().enumerate() {
        if k == 0 {
            items = p.items;
            items.reserve(chunks.len().saturating_sub(items.len()));
        } else {
            items.extend(p.items);
        }
        failed.extend(p.failed);
        diags.append(p.diags);
    }
    let broken_words = broken_words(file, text, &chunks, &failed);
    let broken = failed
        .into_iter()
        .filter_map(|i| {
            let c = &chunks[i];
            let span = c.name?;
            Some((
                c.keyword,
                Ident {
                    text: Name::new(&text[span.range()]),
                    span,
                },
            ))
        })
        .collect();
    (
        Module {
            items,
            broken,
            broken_words,
        },
        diags.into_vec(),
    )
}

/// The words of the failed items that define names other items use (see
/// [`Module::broken_words`]), in the order they first come.
fn broken_words(file: FileId, text: &str, chunks: &[split::Chunk], failed: &[usize]) -> Vec<Name> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for &i in failed {
        let c = &chunks[i];
        if !matches!(c.keyword, "robot" | "world" | "domain" | "bind") {
            continue;
        }
        let end = c.end.min(text.len());
        let Some(body) = text.get(c.start..end) else {
            continue;
        };
        for t in tokenize(file, body) {
            if t.kind == TokenKind::Ident {
                let w = &body[t.span.range()];
                if seen.insert(w) {
                    out.push(Name::new(w));
                }
            }
        }
    }
    out
}

/// A file at least this large is parsed on several threads: below it, handing out the work
/// costs more than it saves.
pub const PARALLEL_BYTES: usize = 64 << 10;

/// A block of neighbouring items parsed on one thread holds at least this many bytes (or
/// one item that is larger): enough that a thread's share of the work outweighs taking it,
/// small enough that a file of small items makes blocks for every thread.
const BLOCK_BYTES: usize = 32 << 10;

/// How often (in items) a cancellable parse asks whether to go on.
pub const CANCEL_POLL_ITEMS: usize = 32;

/// The chunks cut into blocks of neighbouring chunks of at least [`BLOCK_BYTES`] each
/// (the last may be smaller), as ranges of indices.
fn blocks(chunks: &[Chunk]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut from = 0;
    let mut bytes = 0;
    for (i, c) in chunks.iter().enumerate() {
        bytes += c.end - c.start;
        if bytes >= BLOCK_BYTES {
            out.push(from..i + 1);
            from = i + 1;
            bytes = 0;
        }
    }
    if from < chunks.len() {
        out.push(from..chunks.len());
    }
    out
}

/// What a block of chunks parsed to.
struct Parsed {
    /// The items that parsed, in file order.
    items: Vec<Item>,
    /// The chunks that did not (or were not parsed), as indices into the file's chunks.
    /// Failed chunks are kept as indices, not as empty slots among the items: a file of a
    /// million broken words would otherwise hold a million item-sized holes.
    failed: Vec<usize>,
    /// The block's diagnostics, with a cap of their own: once full, syntax errors are no
    /// longer explained. A diagnostic that the file's list keeps is among the first of its
    /// block too, so the file's diagnostics are those of parsing it in one piece.
    diags: Diags,
}

/// Parses the chunks `range` in order, each with a grammar call of its own.
fn parse_block(
    file: FileId,
    text: &str,
    chunks: &[Chunk],
    range: std::ops::Range<usize>,
    cancel: Cancel<'_>,
) -> Parsed {
    let mut out = Parsed {
        items: Vec::with_capacity(range.len()),
        failed: Vec::new(),
        diags: Diags::with_overflow_code(codes::TOO_MANY_ERRORS),
    };
    // A block asks once before it starts, as a thread may take it up long after the
    // parse began.
    let mut next_poll = range.start;
    for i in range.clone() {
        if i >= next_poll {
            next_poll = i + CANCEL_POLL_ITEMS;
            if cancel() {
                out.failed.extend(i..range.end);
                break;
            }
        }
        let c = &chunks[i];
        let item = if c.skip {
            None
        } else {
            parse::parse_item(
                file,
                text,
                c.start,
                c.end,
                c.keyword,
                c.keywords_inside,
                &mut out.diags,
            )
        };
        match item {
            Some(item) => out.items.push(item),
            None => out.failed.push(i),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chunk(start: usize, end: usize) -> Chunk {
        Chunk {
            keyword: "action",
            name: None,
            start,
            end,
            skip: false,
            keywords_inside: false,
        }
    }

    #[test]
    fn blocks_hold_every_chunk_once_in_order() {
        let small: Vec<Chunk> = (0..1000).map(|i| chunk(i * 100, i * 100 + 90)).collect();
        let b = blocks(&small);
        assert!(b.len() > 1, "{b:?}");
        assert_eq!(b.first().map(|r| r.start), Some(0));
        assert_eq!(b.last().map(|r| r.end), Some(1000));
        assert!(b.windows(2).all(|w| w[0].end == w[1].start));
        // A chunk larger than a block is a block of its own.
        let large = vec![chunk(0, 10), chunk(10, 10 + BLOCK_BYTES * 3), chunk(0, 10)];
        assert_eq!(blocks(&large), vec![0..2, 2..3]);
        assert!(blocks(&[]).is_empty());
    }

    #[test]
    fn a_large_file_parses_as_one_block_would() {
        // Items of every kind, broken ones among them: far more errors than the diagnostic
        // cap, so that the blocks' lists fill up at different places.
        let items = [
            "task t in w = a() goal p(x) and not q(y) < 3cm",
            "action a(x: glass) = sequence { b(x) move arm to home budget 2s }",
            "action b = c(",
            "task u in w = move arm to [1, 2",
            "world w { object o: box(1, 1, 1) at (0, 0, 0) object o: box(1, 1, 1) at (0, 0, 0) }",
            "robot r { base planar { x: -1..1, x: 0..1 } }",
            "task v in w = plan d goal (and (on a b) x)",
            "predicate p(x: glass) = resting_on(x, t) stray",
            "action c() = f(robot)",
        ];
        let mut text = String::new();
        for i in 0.. {
            if text.len() > 4 * PARALLEL_BYTES {
                break;
            }
            text.push_str(items[i * 7 % items.len()]);
            text.push_str(if i % 3 == 0 { "\n" } else { " " });
        }
        let (module, diags) = parse(FileId(0), &text);
        let mut whole = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
        let chunks = split::split(FileId(0), &text, &mut whole);
        assert!(blocks(&chunks).len() > 4);
        let one = parse_block(FileId(0), &text, &chunks, 0..chunks.len(), &|| false);
        whole.append(one.diags);
        assert!(module.items == one.items);
        assert_eq!(module.broken.len(), one.failed.len());
        assert_eq!(diags, whole.into_vec());
        assert_eq!(diags.last().map(|d| d.code), Some(codes::TOO_MANY_ERRORS));
    }

    #[test]
    fn a_parse_cancelled_from_the_start_parses_no_item() {
        let text = "action a() = f()\n".repeat(PARALLEL_BYTES / 8);
        let (module, _) = parse_cancellable(FileId(0), &text, &|| true);
        assert!(module.items.is_empty());
        assert_eq!(parse(FileId(0), &text).0.items.len(), PARALLEL_BYTES / 8);
    }
}
