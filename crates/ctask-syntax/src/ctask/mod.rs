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
mod pieces;
mod split;

pub use goal::parse_goal;
pub use split::{
    Chunk, ITEM_KEYWORDS, List, ListKind, MAX_ITEM_BYTES, MAX_NESTING, PIECE_BYTES, Token,
    TokenKind, split, tokenize,
};

use crate::diagnostic::Diagnostic;
use crate::pddl::Diags;
use crate::span::FileId;
use ast::{Ident, Item, Module, Name};
use std::sync::Mutex;

/// Parses a whole `.ctask` file.
///
/// Items are independent, so a large file's items are parsed on up to
/// [`MAX_PARSE_THREADS`] threads, each starting on a contiguous run of about equal size;
/// where two runs meet inside an item with a long list (see [`List`]), the list is parsed in
/// two pieces, one in each run. A thread that is done takes the back half of what another
/// has left. The result (items and diagnostics, in file order) is the same as parsing the
/// items whole one after another, however the work was shared.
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
    parse_with(file, text, cancel, MAX_BATCH_ITEMS, PIECE_BYTES, 1)
}

/// [`parse`] with every item parsed whole by a grammar call of its own: what the batched
/// parse, and the parse of lists in pieces, must give (the tests and the fuzz target
/// compare them).
#[doc(hidden)]
pub fn parse_one_by_one(file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
    parse_with(file, text, &|| false, 1, usize::MAX, 1)
}

/// [`parse`] with the work cut into (at least) `runs` runs, whatever the file's size, and
/// lists with a place to cut every `piece_bytes`: for the tests and the fuzz target, which
/// compare it with [`parse_one_by_one`]. The runs share the threads as in [`parse`].
#[doc(hidden)]
pub fn parse_in_pieces(
    file: FileId,
    text: &str,
    piece_bytes: usize,
    runs: usize,
) -> (Module, Vec<Diagnostic>) {
    parse_with(
        file,
        text,
        &|| false,
        MAX_BATCH_ITEMS,
        piece_bytes.max(1),
        runs,
    )
}

/// [`parse`] on one thread, with lists cut every `piece_bytes` and the work divided into
/// runs at the indices `cuts` (ascending; those past the end are ignored), each run done
/// on its own as a thread does it and the runs put together: what any sharing of the work
/// among threads may give. For the tests and the fuzz target, which compare it with
/// [`parse_one_by_one`].
#[doc(hidden)]
pub fn parse_divided(
    file: FileId,
    text: &str,
    piece_bytes: usize,
    cuts: &[usize],
) -> (Module, Vec<Diagnostic>) {
    let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
    let chunks = split::split_with(file, text, &mut diags, piece_bytes.max(1));
    let work: Vec<Work> = plan(&chunks, 1, piece_bytes.max(1))
        .into_iter()
        .flatten()
        .collect();
    let mut done = Vec::with_capacity(work.len());
    let mut from = 0;
    for &to in cuts.iter().chain([&work.len()]) {
        let mut run = from..to.clamp(from, work.len());
        from = run.end;
        let next = &mut || run.next();
        done.extend(run_work(
            file,
            text,
            &chunks,
            &work,
            next,
            &|| false,
            MAX_BATCH_ITEMS,
        ));
    }
    finish(file, text, &chunks, &work, done, &|| false, diags)
}

fn parse_with(
    file: FileId,
    text: &str,
    cancel: Cancel<'_>,
    batch: usize,
    piece_bytes: usize,
    min_runs: usize,
) -> (Module, Vec<Diagnostic>) {
    let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
    let chunks = split::split_with(file, text, &mut diags, piece_bytes);
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(MAX_PARSE_THREADS)
        .min(text.len() / PARSE_BYTES_PER_THREAD)
        .max(1);
    let mut runs = plan(&chunks, threads.max(min_runs), piece_bytes);
    if runs.len() > threads {
        // More runs than threads (only for the tests): each thread takes neighbouring runs.
        let per = runs.len().div_ceil(threads);
        runs = runs.chunks(per).map(|r| r.concat()).collect();
    }
    let mut shares = Vec::with_capacity(runs.len());
    let mut at = 0;
    for r in &runs {
        shares.push(Mutex::new(at..at + r.len()));
        at += r.len();
    }
    let work: Vec<Work> = runs.into_iter().flatten().collect();
    let done: Vec<Done> = if shares.len() <= 1 {
        let mut all = 0..work.len();
        run_work(
            file,
            text,
            &chunks,
            &work,
            &mut || all.next(),
            cancel,
            batch,
        )
    } else {
        let mut parts: Vec<(usize, Vec<Done>)> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..shares.len())
                .map(|me| {
                    let (chunks, work, shares) = (&chunks, &work, &shares);
                    scope.spawn(move || {
                        share_work(shares, me, |next| {
                            run_work(file, text, chunks, work, next, cancel, batch)
                        })
                    })
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|h| match h.join() {
                    Ok(result) => result,
                    Err(panic) => std::panic::resume_unwind(panic),
                })
                .collect()
        });
        parts.sort_unstable_by_key(|p| p.0);
        parts.into_iter().flat_map(|p| p.1).collect()
    };
    finish(file, text, &chunks, &work, done, cancel, diags)
}

/// The parts of the work (indices into it) a thread has yet to take: it takes them from the
/// front, and a thread that has run out takes the back half of the most that another has
/// left. Where the host lets one thread fall behind, the other does its work, rather than
/// each doing a fixed half and the file taking as long as the slower half.
type Share = Mutex<std::ops::Range<usize>>;

fn lock(s: &Share) -> std::sync::MutexGuard<'_, std::ops::Range<usize>> {
    s.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Runs `run` on the work of thread `me` (a run of neighbouring parts each time: `run`
/// takes them one after another with the function it is given), then on what it takes
/// from others, until no thread has any left. Each run's first index and result.
fn share_work<T>(
    shares: &[Share],
    me: usize,
    mut run: impl FnMut(&mut dyn FnMut() -> Option<usize>) -> Vec<T>,
) -> Vec<(usize, Vec<T>)> {
    let mut out = Vec::new();
    loop {
        let mut first = None;
        let mut next = || {
            let mut r = lock(&shares[me]);
            let k = r.next()?;
            first.get_or_insert(k);
            Some(k)
        };
        let done = run(&mut next);
        if let Some(k) = first {
            out.push((k, done));
        }
        // The thread with the most parts left gives the back half of them.
        let stolen = loop {
            let most = (0..shares.len())
                .filter(|&t| t != me)
                .map(|t| (lock(&shares[t]).len(), t))
                .max();
            let Some((_, from)) = most.filter(|m| m.0 > 0) else {
                break None;
            };
            let mut r = lock(&shares[from]);
            if r.is_empty() {
                // Taken by its owner since: look again.
                continue;
            }
            let mid = r.start + r.len() / 2;
            let back = mid..r.end;
            r.end = mid;
            break Some(back);
        };
        match stolen {
            Some(back) => *lock(&shares[me]) = back,
            None => return out,
        }
    }
}

/// Puts together what the threads gave for `work`: the module and the diagnostics, in file
/// order.
fn finish(
    file: FileId,
    text: &str,
    chunks: &[Chunk],
    work: &[Work],
    done: Vec<Done>,
    cancel: Cancel<'_>,
    mut diags: Diags,
) -> (Module, Vec<Diagnostic>) {
    // The first run's vector takes the others' items (a large allocation grows without
    // copying its pages).
    let mut items = Vec::new();
    let mut failed = Vec::new();
    let mut assembly: Option<Assembly> = None;
    // The last chunk in pieces whose item a thread gave whole.
    let mut given: Option<usize> = None;
    for (w, d) in work.iter().zip(done) {
        match (w, d) {
            (&(Work::Blanked(i, _) | Work::Piece(i, _)), Done::Item(run)) => {
                if given == Some(i) {
                    continue;
                }
                given = Some(i);
                assembly = assembly.filter(|a| a.chunk != i);
                items.extend(run.items);
                if !run.failed.is_empty() {
                    failed.push(i);
                }
                diags.append(run.diags);
            }
            (&(Work::Blanked(i, _) | Work::Piece(i, _)), _) if given == Some(i) => {}
            (Work::Chunks(range), Done::Chunks(run)) => {
                if items.is_empty() {
                    items = run.items;
                } else {
                    items.extend(run.items);
                }
                failed.extend(run.failed.into_iter().map(|i| i + range.start));
                diags.append(run.diags);
            }
            (&Work::Blanked(i, pieces), Done::Blanked(item)) => {
                assembly = Some(Assembly {
                    chunk: i,
                    pieces,
                    item,
                    parts: Vec::new(),
                });
            }
            (&Work::Piece(i, _), Done::Piece(parts)) => {
                let Some(a) = assembly.as_mut().filter(|a| a.chunk == i) else {
                    continue;
                };
                a.parts.push(parts);
                let c = &chunks[i];
                let Some(list) = c.list.as_deref() else {
                    continue;
                };
                if a.parts.len() < a.pieces {
                    continue;
                }
                let Some(a) = assembly.take() else { continue };
                let whole = a.finish(list, &mut diags).or_else(|| {
                    // Something was in doubt (usually a syntax error): the item is parsed
                    // whole, as without pieces, unless nobody wants the result.
                    if cancel() {
                        return None;
                    }
                    parse_chunk(file, text, c, &mut diags)
                });
                match whole {
                    Some(item) => items.push(item),
                    None => failed.push(i),
                }
            }
            _ => {}
        }
    }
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
    let module = Module { items, broken };
    (module, diags.into_vec())
}

/// At most this many threads parse one file.
pub const MAX_PARSE_THREADS: usize = 4;
/// A file gets one more parsing thread per this many bytes: below it, starting a thread
/// costs more than it saves.
const PARSE_BYTES_PER_THREAD: usize = 64 << 10;

/// A list with at least this many places to cut is parsed in pieces at every one of them,
/// on one thread or several: pest's token queue for one parse grows by doubling and is
/// written to fresh memory, so a 1 MB list parsed whole takes about a hundred megabytes the
/// kernel must clear, where pieces of one cut each reuse a few.
const LONG_LIST_CUTS: usize = 8;

/// Neighbouring chunks parsed whole make one part of the work of at most about this many
/// times the bytes of a list's piece: a thread that is done takes half of the parts another
/// has left, and a file of small items would otherwise be one part per thread.
const CHUNKS_PART_PIECES: usize = 4;

/// How often (in items) a cancellable parse asks whether to go on.
pub const CANCEL_POLL_ITEMS: usize = 32;

/// At most this many items of one kind are parsed with one grammar call.
const MAX_BATCH_ITEMS: usize = 128;

/// A part of the parsing work, in file order.
#[derive(Clone, Debug)]
enum Work {
    /// Chunks parsed whole, in runs of one kind (see [`parse_run`]).
    Chunks(std::ops::Range<usize>),
    /// A chunk with a long list ([`Chunk::list`]), parsed with the list's text blanked out,
    /// and how many pieces the list is parsed in.
    Blanked(usize, usize),
    /// A piece of a chunk's list: the chunk and the piece's byte range.
    Piece(usize, std::ops::Range<usize>),
}

/// What a part of the work gave. A blanked chunk or a piece that gives `None` makes its
/// item be parsed whole.
enum Done {
    Chunks(Parsed),
    Blanked(Option<Item>),
    Piece(Option<pieces::Parts>),
    /// The whole item of a chunk in pieces, put together (or parsed whole) by the thread
    /// that did the work: the item, or none and the chunk as failed, and the diagnostics.
    /// The chunk's other parts, here and in other runs, are then not used.
    Item(Parsed),
    /// A part whose result went into an [`Done::Item`] of this run, or into the
    /// [`Done::Chunks`] of the chunks parsed whole just before it.
    Used,
}

/// The parts of one chunk parsed in pieces, while they are gathered.
struct Assembly {
    chunk: usize,
    pieces: usize,
    item: Option<Item>,
    parts: Vec<Option<pieces::Parts>>,
}

impl Assembly {
    /// The whole item, when the blanked item and every piece parsed; what putting it
    /// together reports (a block's repeated fields) goes to `diags`.
    fn finish(self, list: &List, diags: &mut Diags) -> Option<Item> {
        let mut item = self.item?;
        let parts: Option<Vec<_>> = self.parts.into_iter().collect();
        pieces::splice(&mut item, list, parts?, diags).then_some(item)
    }
}

/// Parses one chunk whole, with a grammar call of its own.
fn parse_chunk(file: FileId, text: &str, c: &Chunk, diags: &mut Diags) -> Option<Item> {
    parse::parse_item(
        file,
        text,
        c.start,
        c.end,
        c.keyword,
        c.keywords_inside,
        diags,
    )
}

/// Cuts the work for `chunks` into `n` contiguous runs of about equal byte size (fewer for
/// a file of fewer items). A chunk is parsed whole, unless a place where two runs meet falls
/// into one with a long list: then it is parsed blanked, and its list in pieces cut at the
/// list's places to cut nearest to where the runs meet. Chunks parsed whole make parts of
/// about [`CHUNKS_PART_PIECES`] times `piece_bytes` (the size of a list's piece) each.
fn plan(chunks: &[Chunk], n: usize, piece_bytes: usize) -> Vec<Vec<Work>> {
    let part_bytes = piece_bytes.saturating_mul(CHUNKS_PART_PIECES);
    let total: usize = chunks.iter().map(|c| c.end - c.start).sum();
    let mut runs: Vec<Vec<Work>> = vec![Vec::new()];
    // Bytes of work in the chunks before the current one.
    let mut before = 0;
    for (i, c) in chunks.iter().enumerate() {
        let len = c.end - c.start;
        let mut cuts: Vec<usize> = Vec::new();
        if let Some(list) = c.list.as_deref() {
            // Where the next run should start, in bytes of work.
            while runs.len() + cuts.len() < n {
                let b = total * (runs.len() + cuts.len()) / n;
                if b >= before + len {
                    break;
                }
                let at = c.start + b.saturating_sub(before);
                let after = cuts.last().copied().unwrap_or(list.body().start);
                let Some(cut) = list
                    .cuts
                    .iter()
                    .copied()
                    .filter(|&k| k > after)
                    .min_by_key(|&k| k.abs_diff(at))
                else {
                    break;
                };
                cuts.push(cut);
            }
        }
        before += len;
        // A long list is cut at every place to cut, besides where runs meet.
        let long = c.list.as_deref().filter(|l| l.cuts.len() >= LONG_LIST_CUTS);
        match c
            .list
            .as_deref()
            .filter(|_| !cuts.is_empty() || long.is_some())
        {
            Some(list) => {
                let at: &[usize] = if long.is_some() { &list.cuts } else { &cuts };
                let mut run = runs.pop().unwrap_or_default();
                run.push(Work::Blanked(i, at.len() + 1));
                let mut from = list.body().start;
                let mut meet = cuts.iter().peekable();
                for &cut in at {
                    run.push(Work::Piece(i, from..cut));
                    if meet.next_if_eq(&&cut).is_some() {
                        runs.push(std::mem::take(&mut run));
                    }
                    from = cut;
                }
                run.push(Work::Piece(i, from..list.body().end));
                runs.push(run);
            }
            None => {
                let run = runs.last_mut().expect("there is always a run");
                match run.last_mut() {
                    Some(Work::Chunks(r))
                        if r.end == i && c.end - chunks[r.start].start <= part_bytes =>
                    {
                        r.end = i + 1
                    }
                    _ => run.push(Work::Chunks(i..i + 1)),
                }
            }
        }
        if runs.len() < n && before * n >= total * runs.len() && i + 1 < chunks.len() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Does the parts of `work` that `next` gives, which follow one another, in order: one
/// result for each. A chunk whose blanked item and pieces are all among them is put
/// together here, on the thread that parsed it; and a chunk with a part that does not parse
/// (usually a syntax error) is parsed whole here at once, its remaining parts skipped.
/// Neighbouring pieces of a list go into one vector, the first's (see [`Gathering`]), and
/// neighbouring parts of chunks parsed whole into one result, the first's.
fn run_work(
    file: FileId,
    text: &str,
    chunks: &[Chunk],
    work: &[Work],
    next: &mut dyn FnMut() -> Option<usize>,
    cancel: Cancel<'_>,
    batch: usize,
) -> Vec<Done> {
    let mut out = Vec::new();
    let mut gathering: Option<Gathering> = None;
    // The last chunk this run parsed whole.
    let mut whole: Option<usize> = None;
    // The chunk whose blanked item and pieces so far this run parsed, and where the last
    // piece's elements start: a syntax error after it is found with the list before that
    // blanked out (see `pieces::syntax_error_after`).
    let mut clean: Option<(usize, usize)> = None;
    // Where in `out` the result of the chunks parsed whole just before is, and the first
    // of those chunks: neighbouring parts of chunks go into one result, as if one part.
    let mut series: Option<(usize, usize)> = None;
    let parse_whole = |i: usize| {
        let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
        let item = if cancel() {
            None
        } else {
            parse_chunk(file, text, &chunks[i], &mut diags)
        };
        item_done(item, diags)
    };
    while let Some(n) = next() {
        let done = match &work[n] {
            Work::Chunks(r) => {
                Gathering::flush(&mut gathering, &mut out);
                let run = &chunks[r.clone()];
                if let Some((at, first)) = series
                    && let Done::Chunks(into) = &mut out[at]
                {
                    parse_run(file, text, run, r.start - first, cancel, batch, into);
                    Done::Used
                } else {
                    series = Some((out.len(), r.start));
                    // Room for the items of all the parts of chunks that follow, as this run
                    // may do them all: untouched room costs no memory, and a vector grown as
                    // it goes would be copied each time.
                    let room = work[n..]
                        .iter()
                        .map_while(|w| match w {
                            Work::Chunks(r) => Some(r.len()),
                            _ => None,
                        })
                        .sum();
                    let mut into = Parsed {
                        items: Vec::with_capacity(room),
                        failed: Vec::new(),
                        diags: Diags::with_overflow_code(codes::TOO_MANY_ERRORS),
                    };
                    parse_run(file, text, run, 0, cancel, batch, &mut into);
                    Done::Chunks(into)
                }
            }
            &Work::Blanked(i, pieces) => {
                Gathering::flush(&mut gathering, &mut out);
                let item = chunks[i]
                    .list
                    .as_deref()
                    .filter(|_| !cancel())
                    .and_then(|l| pieces::parse_blanked(file, text, &chunks[i], l));
                clean = chunks[i]
                    .list
                    .as_deref()
                    .filter(|_| item.is_some())
                    .map(|l| (i, l.body().start));
                if item.is_none() {
                    whole = Some(i);
                    parse_whole(i)
                } else {
                    gathering = Some(Gathering {
                        at: out.len(),
                        blanked: true,
                        a: Assembly {
                            chunk: i,
                            pieces,
                            item,
                            parts: Vec::with_capacity(pieces),
                        },
                    });
                    Done::Used
                }
            }
            Work::Piece(i, range) => {
                let i = *i;
                if whole == Some(i) {
                    Done::Used
                } else {
                    if gathering.as_ref().is_none_or(|g| g.a.chunk != i) {
                        Gathering::flush(&mut gathering, &mut out);
                        gathering = Some(Gathering {
                            at: out.len(),
                            blanked: false,
                            a: Assembly {
                                chunk: i,
                                pieces: 0,
                                item: None,
                                parts: Vec::new(),
                            },
                        });
                    }
                    // The pieces after a run's first go straight into the first's elements.
                    let into = gathering
                        .as_mut()
                        .and_then(|g| g.a.parts.first_mut())
                        .and_then(Option::as_mut);
                    let parts = chunks[i]
                        .list
                        .as_deref()
                        .filter(|_| !cancel())
                        .and_then(|l| {
                            pieces::parse_piece(file, text, &chunks[i], l, range.clone(), into)
                        });
                    let after = clean.filter(|c| c.0 == i).map(|c| c.1);
                    clean = match &parts {
                        Some(p) if after.is_some() => Some((i, p.elements_start(range.start))),
                        _ => None,
                    };
                    match parts {
                        None => {
                            // The parts before are not used: the item is parsed whole.
                            gathering = None;
                            whole = Some(i);
                            let c = &chunks[i];
                            let error = c.list.as_deref().zip(after).and_then(|(l, keep)| {
                                pieces::syntax_error_after(file, text, c, l, keep, range.start)
                            });
                            match error {
                                Some(d) => {
                                    let mut diags =
                                        Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
                                    diags.push(d);
                                    item_done(None, diags)
                                }
                                None => parse_whole(i),
                            }
                        }
                        Some(p) => {
                            let g = gathering.as_mut().expect("gathering chunk i: set above");
                            g.a.parts.push(Some(p));
                            if !g.blanked || g.a.parts.len() < g.a.pieces {
                                Done::Used
                            } else {
                                let g = gathering.take().expect("gathering chunk i: set above");
                                let mut diags = Diags::with_overflow_code(codes::TOO_MANY_ERRORS);
                                match chunks[i]
                                    .list
                                    .as_deref()
                                    .and_then(|l| g.a.finish(l, &mut diags))
                                {
                                    Some(item) => item_done(Some(item), diags),
                                    // Something was in doubt: the item is parsed whole, as
                                    // without pieces.
                                    None => parse_whole(i),
                                }
                            }
                        }
                    }
                }
            }
        };
        if !matches!(work[n], Work::Chunks(_)) {
            series = None;
        }
        out.push(done);
    }
    Gathering::flush(&mut gathering, &mut out);
    out
}

/// A chunk's blanked item and pieces, or only pieces, that a run parsed one after another,
/// while the run goes on: the pieces after the first append their elements to the first's
/// (and give an empty vector). The run's results for them wait as [`Done::Used`] from
/// `at` on; when the run ends, or moves on to another chunk, without the whole chunk, they
/// become the blanked item and the pieces, put together with the other runs' parts.
struct Gathering {
    at: usize,
    /// Whether the run parsed the blanked item (the chunk's first part) too.
    blanked: bool,
    a: Assembly,
}

impl Gathering {
    fn flush(g: &mut Option<Gathering>, out: &mut [Done]) {
        let Some(g) = g.take() else { return };
        let mut at = g.at;
        if g.blanked {
            out[at] = Done::Blanked(g.a.item);
            at += 1;
        }
        for (k, p) in g.a.parts.into_iter().enumerate() {
            out[at + k] = Done::Piece(p);
        }
    }
}

/// The whole item of a chunk in pieces as a thread gives it: the item, or none and the
/// chunk as failed, with its diagnostics.
fn item_done(item: Option<Item>, diags: Diags) -> Done {
    Done::Item(Parsed {
        failed: if item.is_none() { vec![0] } else { Vec::new() },
        items: item.into_iter().collect(),
        diags,
    })
}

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
/// What they give goes on after what `into` holds, as if they came `offset` chunks after
/// the first chunk of `into` (to which the indices of failed chunks are relative): a
/// thread's neighbouring parts of the work make one result, with one list of diagnostics
/// that stops explaining errors once full (the caller reserves room for the items).
fn parse_run(
    file: FileId,
    text: &str,
    chunks: &[Chunk],
    offset: usize,
    cancel: Cancel<'_>,
    batch: usize,
    into: &mut Parsed,
) {
    let Parsed {
        items,
        failed,
        diags,
    } = into;
    // Failed chunks are kept as indices, not as empty slots among the items: a file of a
    // million broken words would otherwise hold a million item-sized holes.
    let mut keep = |i: usize, item: Option<Item>, items: &mut Vec<Item>| match item {
        Some(item) => items.push(item),
        None => failed.push(offset + i),
    };
    let mut next_poll = CANCEL_POLL_ITEMS;
    let one = |c: &Chunk, diags: &mut Diags| parse_chunk(file, text, c, diags);
    let batchable = |c: &Chunk| !c.skip && !c.keywords_inside;
    // After a run that did not parse as a whole, runs start short again and double with
    // every success: in a file of broken items a long run would fail at once every time.
    let mut size = batch;
    let mut i = 0;
    while i < chunks.len() {
        if i >= next_poll {
            next_poll = i + CANCEL_POLL_ITEMS;
            if cancel() {
                (i..chunks.len()).for_each(|j| keep(j, None, items));
                break;
            }
        }
        let c = &chunks[i];
        if c.skip {
            keep(i, None, items);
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
            match parse::parse_batch(file, text, &chunks[i..i + run], rule, diags) {
                Ok(parsed) => {
                    for (j, item) in parsed.into_iter().enumerate() {
                        keep(i + j, item, items);
                    }
                    i += run;
                    size = (size * 2).min(batch);
                }
                Err(k) => {
                    for j in i..=i + k {
                        let item = one(&chunks[j], diags);
                        keep(j, item, items);
                    }
                    i += k + 1;
                    size = 1;
                }
            }
        } else {
            let errors = diags.error_count();
            let item = one(c, diags);
            // An item kept in spite of an error (text after it) is no sign that the next
            // run would parse.
            if item.is_some() && diags.error_count() == errors {
                size = (size * 2).min(batch);
            }
            keep(i, item, items);
            i += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The work for `text` cut into `runs` runs, and whether every blanked item and every
    /// piece of it parsed (so that nothing fell back to parsing an item whole).
    fn pieces_of(text: &str, piece_bytes: usize, runs: usize) -> (usize, bool) {
        let mut d = Diags::new();
        let chunks = split::split_with(FileId(0), text, &mut d, piece_bytes);
        let work: Vec<Work> = plan(&chunks, runs, piece_bytes)
            .into_iter()
            .flatten()
            .collect();
        let pieces = work.iter().filter(|w| matches!(w, Work::Piece(..))).count();
        let list = |i: usize| {
            chunks[i]
                .list
                .as_deref()
                .expect("a chunk in pieces has a list")
        };
        // Each chunk in pieces, put together from its blanked item and its pieces.
        let parsed = work.iter().all(|w| {
            let &Work::Blanked(i, n) = w else {
                return true;
            };
            let parts = work
                .iter()
                .filter_map(|p| match p {
                    Work::Piece(j, range) if *j == i => Some(pieces::parse_piece(
                        FileId(0),
                        text,
                        &chunks[i],
                        list(i),
                        range.clone(),
                        None,
                    )),
                    _ => None,
                })
                .collect();
            let a = Assembly {
                chunk: i,
                pieces: n,
                item: pieces::parse_blanked(FileId(0), text, &chunks[i], list(i)),
                parts,
            };
            a.finish(list(i), &mut Diags::new()).is_some()
        });
        (pieces, parsed)
    }

    /// `text` is parsed in more than `LONG_LIST_CUTS` pieces, every one of which parses, for
    /// one, two and three runs, with places to cut every 64 bytes; and the result is the
    /// whole parse's.
    fn cut_everywhere(text: &str) {
        for runs in [1, 2, 3] {
            let (pieces, parsed) = pieces_of(text, 64, runs);
            assert!(pieces > LONG_LIST_CUTS, "{pieces} pieces");
            assert!(parsed, "every piece parsed, {runs} runs: {}", &text[..60]);
            same_as_whole(text, 64, runs);
        }
    }

    fn same_as_whole(text: &str, piece_bytes: usize, runs: usize) {
        assert!(
            parse_in_pieces(FileId(0), text, piece_bytes, runs)
                == parse_one_by_one(FileId(0), text),
            "{text}"
        );
    }

    #[test]
    fn a_long_block_is_cut_where_runs_meet() {
        let body: String = (0..300)
            .map(|i| match i % 5 {
                0 => format!("f(a{i}) "),
                1 => format!("pose arm at (0, 0, {i}) rpy (0, 0, 1) in t.top budget 2s\n  "),
                2 => "sequence { g() h(1, x: 2) } ".to_string(),
                // A plan's goal is read with the piece it is in.
                3 => format!("plan d goal (and (on a b{i}) (Not (ON B c))) "),
                _ => "move arm to home via rrt detach x onto y\n".to_string(),
            })
            .collect();
        let text =
            format!("world w {{ }}\naction a() = sequence {{ {body} }}\ntask t in w = a()\n");
        for runs in [2, 3, 4] {
            // Places to cut every 2 KB: fewer than a long list has.
            let (pieces, parsed) = pieces_of(&text, 2048, runs);
            assert_eq!(pieces, runs, "one piece for each run");
            assert!(parsed, "every piece parsed");
            same_as_whole(&text, 2048, runs);
        }
        // Short lists or one run: no pieces.
        assert_eq!(pieces_of(&text, 1 << 20, 4).0, 0);
        assert_eq!(pieces_of(&text, 2048, 1).0, 0);
    }

    #[test]
    fn small_items_make_parts_of_bounded_size_in_each_run() {
        let text: String = (0..3000)
            .map(|i| format!("task t{i} in w = a({i})\n"))
            .collect();
        let mut d = Diags::new();
        let chunks = split::split_with(FileId(0), &text, &mut d, 256);
        for runs in [1, 2] {
            let plan = plan(&chunks, runs, 256);
            assert_eq!(plan.len(), runs);
            let mut next = 0;
            for w in plan.iter().flatten() {
                let Work::Chunks(r) = w else {
                    panic!("small items are parsed whole: {w:?}")
                };
                assert_eq!(r.start, next, "the parts follow one another");
                next = r.end;
                let bytes = chunks[r.end - 1].end - chunks[r.start].start;
                assert!(
                    bytes <= 256 * CHUNKS_PART_PIECES || r.len() == 1,
                    "{bytes} bytes in a part of {} chunks",
                    r.len()
                );
            }
            assert_eq!(next, chunks.len(), "every chunk in a part");
            // Many parts in each run, for another thread to take half of.
            assert!(
                plan.iter().all(|run| run.len() >= 20),
                "{:?}",
                plan.iter().map(Vec::len).collect::<Vec<_>>()
            );
        }
        same_as_whole(&text, 256, 2);
    }

    #[test]
    fn a_long_list_is_cut_at_every_place_to_cut() {
        let body: String = (0..400)
            .map(|i| match i % 4 {
                0 => format!("f(a{i}) "),
                1 => format!("pose arm at (0, 0, {i}) rpy (0, 0, 1) in t.top budget 2s\n  "),
                2 => format!("plan d goal (and (on a b{i}) (Not (ON B c))) "),
                _ => "sequence { g() h(1, x: 2) } detach x onto y\n".to_string(),
            })
            .collect();
        let text = format!("action a() = sequence {{ {body} }}\ntask t in w = a()\n");
        let mut d = Diags::new();
        let chunks = split::split_with(FileId(0), &text, &mut d, 256);
        let cuts = chunks[0].list.as_deref().map_or(0, |l| l.cuts.len());
        assert!(cuts >= LONG_LIST_CUTS, "{cuts} places to cut");
        for runs in [1, 2, 3] {
            let (pieces, parsed) = pieces_of(&text, 256, runs);
            assert_eq!(pieces, cuts + 1, "a piece between every two places to cut");
            assert!(parsed, "every piece parsed");
            // The pieces are shared out among the runs.
            assert_eq!(plan(&chunks, runs, 256).len(), runs);
            same_as_whole(&text, 256, runs);
        }
    }

    #[test]
    fn a_world_with_many_parts_is_cut_where_runs_meet() {
        let parts: String = (0..300)
            .map(|i| match i % 3 {
                0 => format!("object o{i}: box(1, 1, 1) on t at (0, 0) yaw 90deg as glass\n"),
                1 => format!("surface s{i}: box(1, 1, 0.1) at (0, 0, {i}) "),
                _ => "robot r at (1, 2) rpy (0, 0, 1) ".to_string(),
            })
            .collect();
        let text = format!("world w {{ {parts} }}\n");
        let (pieces, parsed) = pieces_of(&text, 2048, 3);
        assert_eq!(pieces, 3);
        assert!(parsed);
        same_as_whole(&text, 2048, 3);
        // With places to cut every 64 bytes, at every one of them.
        assert!(pieces_of(&text, 64, 3).0 > 100);
        same_as_whole(&text, 64, 3);
    }

    #[test]
    fn a_long_condition_is_cut_at_its_ands() {
        let ops: Vec<String> = (0..300)
            .map(|i| match i % 6 {
                0 => format!("q(a{i})"),
                1 => format!("distance(a, b{i}) < {i}cm"),
                2 => "not not r()".to_string(),
                3 => "(s(x) or t(y, z: 2) and true)".to_string(),
                4 => "false".to_string(),
                _ => format!("d.on(a, b) /* {i} */\n"),
            })
            .collect();
        let cond = ops.join(" and ");
        for text in [
            format!("predicate p(a: object) = {cond}\naction b() = f()\n"),
            format!("task t in w = sequence {{ f() plan d goal (and (on a b)) }} goal {cond}  "),
        ] {
            cut_everywhere(&text);
        }
        // One operand per piece, and pieces that end at the condition's end.
        let text = "predicate p() = q(1) and r(2) and s(3)";
        assert_eq!(pieces_of(text, 1, 3), (3, true));
        same_as_whole(text, 1, 3);
        // The operands of `or` are not cut; a damaged piece parses the item whole.
        for text in [
            format!("predicate p() = {cond} or q()"),
            format!("predicate p() = q() or {cond}"),
        ] {
            assert_eq!(pieces_of(&text, 64, 2).0, 0);
            same_as_whole(&text, 64, 2);
        }
        for bad in ["q(1) q(2)", "and q()", "q() and", "q(robot)", "q(1) > "] {
            let text = format!("predicate p() = {cond} and {bad} and {cond}\n");
            assert!(!pieces_of(&text, 64, 2).1, "{bad}");
            same_as_whole(&text, 64, 2);
            let (_, diags) = parse_in_pieces(FileId(0), &text, 64, 2);
            assert_eq!(diags.len(), 1, "{bad}: {diags:?}");
        }
    }

    #[test]
    fn a_long_field_block_is_cut_at_its_names() {
        let fields: String = (0..300)
            .map(|i| match i % 7 {
                0 => format!("x{i}: -1..1, "),
                1 => format!("y: {i}cm "),
                2 => "footprint: box(0.5, 0.4), ".to_string(),
                3 => format!("f{i}: any glass "),
                4 => format!("g{i}: a.b /* {i} */\n"),
                5 => format!("s{i}: \"{i}\", "),
                _ => format!("v{i}: (1, 2, {i}) "),
            })
            .collect();
        for text in [
            format!("robot r {{ base planar {{ {fields} }} chain arm from base {{ }} }}\n"),
            format!("world w = gate_traversal {{ {fields} }}\naction b() = f()\n"),
        ] {
            cut_everywhere(&text);
            // `y` and `footprint`, 43 times each: every repeat is reported, in order, as by
            // the whole parse (which `same_as_whole` compares).
            let (_, diags) = parse_in_pieces(FileId(0), &text, 64, 2);
            assert_eq!(diags.len(), 2 * 42);
        }
        for bad in ["x 1", "x: ", ": 1", "x: 1 2", "x: robot"] {
            let text = format!("robot r {{ base planar {{ {fields} {bad} {fields} }} }}\n");
            same_as_whole(&text, 64, 2);
        }
    }

    #[test]
    fn any_division_of_the_work_among_threads_gives_the_whole_parse() {
        // Where threads take work from each other, a run may start and end anywhere: at a
        // chunk's blanked item, at any of its pieces, or between chunks.
        let calls: String = (0..40).map(|i| format!("f(a{i}) g({i}, x: 2) ")).collect();
        let ands: Vec<String> = (0..40).map(|i| format!("q(a{i})")).collect();
        let ands = ands.join(" and ");
        let fields: String = (0..40).map(|i| format!("x{i}: -1..1, y: {i} ")).collect();
        let arrows: String = (0..30)
            .map(|i| format!("g() -> s{i} -> t when q() "))
            .collect();
        let parts: String = (0..40)
            .map(|i| format!("object o{i}: box(1, 1, 1) at (0, 0, 0) "))
            .collect();
        let good = format!(
            "action a() = sequence {{ {calls} }}\npredicate p() = {ands}\n\
             robot r {{ base planar {{ {fields} }} }}\nworld w {{ {parts} }}\n\
             task t in w = automaton {{ start s state s {{ f() {arrows}}} accept s }}\n\
             action b() = sequence {{ {calls} }}\n"
        );
        let broken = [
            format!("action a() = sequence {{ {calls} g(1 2) {calls} }}\naction b() = f()\n"),
            format!("action a() = sequence {{ {calls} {calls} g(1 2) }}\n"),
            format!("predicate p() = {ands} and q(1) q(2) and {ands}\n"),
            format!("robot r {{ base planar {{ {fields} x 1 {fields} }} }}\n"),
        ];
        for text in std::iter::once(&good).chain(&broken) {
            let whole = parse_one_by_one(FileId(0), text);
            let mut d = Diags::new();
            let chunks = split::split_with(FileId(0), text, &mut d, 64);
            let n = plan(&chunks, 1, 64).into_iter().flatten().count();
            assert!(n > LONG_LIST_CUTS, "{n} parts of the work");
            for k in 0..=n {
                assert!(
                    parse_divided(FileId(0), text, 64, &[k]) == whole,
                    "cut at {k}: {text}"
                );
            }
            for k in (1..n).step_by(7) {
                for j in (k + 1..n).step_by(5) {
                    assert!(
                        parse_divided(FileId(0), text, 64, &[k, j]) == whole,
                        "cut at {k}, {j}"
                    );
                }
            }
        }
    }

    #[test]
    fn threads_share_out_all_the_work_once() {
        // Four threads of different speeds, one with all the work to begin with.
        for first in [
            vec![0..500, 500..500, 500..500, 500..500],
            vec![0..1, 1..2, 2..3, 3..500],
        ] {
            let shares: Vec<Share> = first.into_iter().map(Mutex::new).collect();
            let runs: Vec<(usize, Vec<usize>)> = std::thread::scope(|scope| {
                let handles: Vec<_> = (0..4)
                    .map(|me| {
                        let shares = &shares;
                        scope.spawn(move || {
                            share_work(shares, me, |next| {
                                let mut got = Vec::new();
                                while let Some(k) = next() {
                                    std::thread::sleep(std::time::Duration::from_micros(
                                        me as u64 * 50,
                                    ));
                                    got.push(k);
                                }
                                got
                            })
                        })
                    })
                    .collect();
                handles
                    .into_iter()
                    .flat_map(|h| h.join().expect("no panic"))
                    .collect()
            });
            let mut runs = runs;
            runs.sort();
            // Each run is a range of neighbouring parts, and together they are all, once.
            let mut all = Vec::new();
            for (start, got) in runs {
                assert_eq!(got.first(), Some(&start));
                assert!(got.windows(2).all(|w| w[1] == w[0] + 1), "{got:?}");
                all.extend(got);
            }
            assert_eq!(all, (0..500).collect::<Vec<_>>());
        }
    }

    #[test]
    fn a_syntax_error_in_a_piece_parses_the_item_whole() {
        let body: String = (0..200).map(|i| format!("f(a{i}) ")).collect();
        let text = format!("action a() = sequence {{ {body} g(1 2) {body} }}\naction b() = f()\n");
        let (pieces, parsed) = pieces_of(&text, 512, 2);
        assert_eq!(pieces, 2);
        assert!(!parsed, "the broken piece does not parse");
        same_as_whole(&text, 512, 2);
        same_as_whole(&text, 64, 2);
        let (_, diags) = parse_in_pieces(FileId(0), &text, 64, 2);
        assert_eq!(diags.len(), 1, "{diags:?}");
        assert_eq!(diags[0].code, codes::SYNTAX);
    }

    #[test]
    fn a_long_automaton_state_is_cut_at_its_arrows() {
        let transitions: String = (0..300)
            .map(|i| match i % 6 {
                0 => format!("-> s{i} "),
                1 => "-> s when q() and not r(1) ".to_string(),
                2 => "-> t when dist(a, b) > 3 ".to_string(),
                3 => format!("g(a{i}) -> s "),
                4 => "sequence { f() } -> s when true ".to_string(),
                _ => "move arm to [0, 1] -> s /* c */ ".to_string(),
            })
            .collect();
        let state = format!("state s {{ f() {transitions}}}");
        for text in [
            format!("task t in w = automaton {{ start s {state} state e {{ }} accept e }}\n"),
            format!("action a() = sequence {{ f() automaton {{ start s {state} accept s }} }}\n"),
            format!("bind d {{ action m(x) -> automaton {{ start s {state} accept s }} }}\n"),
        ] {
            assert!(parse_one_by_one(FileId(0), &text).1.is_empty());
            cut_everywhere(&text);
        }
        // A branch without an action or without a transition, a transition that is not
        // one: the item is parsed whole, with the whole parse's error.
        for bad in [
            "-> -> s",
            "f() f() -> s",
            "-> s when",
            "-> s when q() or",
            "} -> s {",
        ] {
            let text = format!(
                "task t in w = automaton {{ start s state s {{ f() {transitions}{bad} {transitions}}} }}\n"
            );
            assert!(!parse_one_by_one(FileId(0), &text).1.is_empty(), "{bad}");
            same_as_whole(&text, 64, 2);
            same_as_whole(&text, 256, 1);
        }
        for text in [
            format!("task t in w = automaton {{ start s state s {{ {transitions}}} }}\n"),
            format!("task t in w = automaton {{ start s state s {{ f() {transitions} g() }} }}\n"),
        ] {
            assert!(!pieces_of(&text, 64, 2).1);
            same_as_whole(&text, 64, 2);
            let (_, diags) = parse_in_pieces(FileId(0), &text, 64, 2);
            assert_eq!(diags.len(), 1, "{diags:?}");
        }
    }

    /// For the first list of `text` in pieces of `piece_bytes`: the syntax error found from
    /// the piece before the first one that does not parse, and the diagnostics of parsing
    /// the item whole. `None` when every piece parses or the error is not found that way.
    fn late_error(text: &str, piece_bytes: usize) -> Option<(Diagnostic, Vec<Diagnostic>)> {
        let mut d = Diags::new();
        let chunks = split::split_with(FileId(0), text, &mut d, piece_bytes);
        let work: Vec<Work> = plan(&chunks, 1, piece_bytes)
            .into_iter()
            .flatten()
            .collect();
        let mut keep = None;
        for w in &work {
            let Work::Piece(i, range) = w else { continue };
            let c = &chunks[*i];
            let list = c.list.as_deref()?;
            match pieces::parse_piece(FileId(0), text, c, list, range.clone(), None) {
                Some(p) => keep = Some(p.elements_start(range.start)),
                None => {
                    let error =
                        pieces::syntax_error_after(FileId(0), text, c, list, keep?, range.start)?;
                    let mut diags = Diags::new();
                    assert!(parse_chunk(FileId(0), text, c, &mut diags).is_none());
                    return Some((error, diags.into_vec()));
                }
            }
        }
        None
    }

    #[test]
    fn a_syntax_error_late_in_a_list_is_found_from_the_piece_before() {
        let actions: String = (0..200)
            .map(|i| match i % 4 {
                0 => format!("f(a{i}) "),
                1 => "move arm to home via rrt budget 2 ".to_string(),
                2 => "pose h at (0, 0, 1) rpy (0, 0, 1) in w.t ".to_string(),
                _ => "detach g onto t /* c */ ".to_string(),
            })
            .collect();
        let parts: String = (0..200)
            .map(|i| format!("object o{i}: box(1, 1, 1) on t at (0, 0) yaw 1 "))
            .collect();
        let conds: String = (0..600).map(|i| format!("q(a{i}) and ")).collect();
        let cases: Vec<(String, &[&str])> = vec![
            (
                format!("action a() = sequence {{ {actions}BAD {actions} }}\n"),
                &[
                    "g(1 2)",
                    "123",
                    "via x",
                    "pose h at (1, 2 x)",
                    "detach x onto",
                    "f(a) ,",
                    "pose h at (0, 0, 1) yaw x",
                ],
            ),
            (
                format!("world w {{ surface t: box(1, 1, 1) at (0, 0, 0) {parts}BAD {parts} }}"),
                &[
                    "object o: box(1, 1) at (0, 0, 0) rpy (1, 2 x)",
                    "object 5",
                    "surface s box",
                    "yaw 2",
                ],
            ),
            (
                format!("predicate p() = {conds}BAD and {conds}true\n"),
                &["q(1 2)", "not", "(q() q())", "q() > x", "and"],
            ),
        ];
        // An unclosed bracket leaves no list to cut where the splitter looks for one, and
        // a condition with `or` at the top is not cut.
        for b in ["pose h at (1, 2", "sequence {"] {
            let text = format!("action a() = sequence {{ {actions}{b} {actions} }}\n");
            assert!(late_error(&text, 64).is_none(), "{b}");
            same_as_whole(&text, 64, 2);
        }
        let text = format!("predicate p() = {conds}q() or and {conds}true\n");
        assert!(late_error(&text, 64).is_none());
        same_as_whole(&text, 64, 2);
        for (template, bad) in cases {
            for b in bad {
                let text = template.replace("BAD", b);
                for piece_bytes in [64, 256, 1024] {
                    let Some((error, whole)) = late_error(&text, piece_bytes) else {
                        panic!(
                            "{b} in pieces of {piece_bytes}: the error is found from the piece before"
                        );
                    };
                    assert_eq!(whole, vec![error], "{b} in pieces of {piece_bytes}");
                    same_as_whole(&text, piece_bytes, 1);
                    same_as_whole(&text, piece_bytes, 2);
                }
            }
        }
    }

    #[test]
    fn a_reserved_name_in_a_piece_parses_the_item_whole() {
        let body: String = (0..200).map(|i| format!("f(a{i}) ")).collect();
        for bad in ["g(robot)", "action()"] {
            let text = format!("action a() = sequence {{ {body} {bad} {body} }}\n");
            assert!(!pieces_of(&text, 64, 2).1);
            same_as_whole(&text, 64, 2);
            let (_, diags) = parse_in_pieces(FileId(0), &text, 64, 2);
            assert_eq!(diags.len(), 1, "{diags:?}");
            assert_eq!(diags[0].code, codes::MISPLACED_ITEM);
        }
    }
}
