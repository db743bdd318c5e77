//! Analysis off the message loop. The loop sends snapshots of documents; the worker always
//! analyses the newest snapshot of each document it has been sent, skipping versions that
//! were superseded while it was busy, and sends the results back. The loop drops a result
//! whose version is no longer the document's.
//!
//! A result holds the diagnostics to publish (the document's own, with those of the files
//! it reads summed up on the strings naming them, and those files' own diagnostics for
//! their URIs) and the analysis the queries read, together: once the editor has the
//! diagnostics of a version, queries are answered from its analysis. A check whose
//! document has a newer version scheduled (see [`Latest`]) stops early and is dropped, so
//! after a burst of keystrokes the newest version does not wait for the rest of an older
//! one.

use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Mutex};
use std::thread;

use crossbeam_channel::{Receiver, Sender};
use ctask_ide::Analysis;
use lsp_types::{Diagnostic, PublishDiagnosticsParams, Uri};

use crate::handlers;
use crate::loader::Overlay;

/// The newest version the message loop has scheduled for each document (by URI), shared
/// with the worker so that it can abandon a check that a newer version has superseded.
pub type Latest = Arc<Mutex<HashMap<String, i32>>>;

/// A document's text at one version.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub uri: Uri,
    pub version: i32,
    pub path: String,
    pub text: String,
    /// The texts of the open documents this one reads.
    pub overlay: Overlay,
}

/// What the worker sends back for each snapshot it analyses.
#[derive(Debug)]
pub struct Done {
    pub uri: Uri,
    pub version: i32,
    pub params: PublishDiagnosticsParams,
    /// The diagnostics of each other file the check read that has any, by its URI.
    pub imported: Vec<(Uri, Vec<Diagnostic>)>,
    pub analysis: Arc<Analysis>,
}

/// Analyses one snapshot at once (for a query about a document that has no analysis yet).
pub fn analyze(s: &Snapshot) -> Analysis {
    ctask_ide::analyze(&s.path, &s.text, &mut s.overlay.clone())
}

/// Starts the worker thread; it ends when `snapshots` is closed.
pub fn spawn(
    snapshots: Receiver<Snapshot>,
    done: Sender<Done>,
    latest: Latest,
) -> thread::JoinHandle<()> {
    thread::Builder::new()
        .name("ctask-analysis".into())
        .spawn(move || run(snapshots, done, latest))
        .expect("spawning a thread succeeds unless the process is out of resources")
}

fn run(snapshots: Receiver<Snapshot>, done: Sender<Done>, latest: Latest) {
    let mut pending: HashMap<String, Snapshot> = HashMap::new();
    loop {
        if pending.is_empty() {
            match snapshots.recv() {
                Ok(s) => {
                    pending.insert(s.uri.as_str().to_string(), s);
                }
                Err(_) => return,
            }
        }
        // Coalesce: of everything queued, only the newest snapshot per document counts.
        while let Ok(s) = snapshots.try_recv() {
            pending.insert(s.uri.as_str().to_string(), s);
        }
        let Some(key) = pending.keys().min().cloned() else {
            continue;
        };
        let s = pending
            .remove(&key)
            .expect("the key was just taken from the map");
        // A panic is a bug in an analysis; the server stays up and the document simply
        // gets no new results for this version.
        let sent = catch_unwind(AssertUnwindSafe(|| process(&s, &done, &latest)));
        if matches!(sent, Ok(false)) {
            return;
        }
    }
}

/// Checks, publishes, hands over the analysis; false when the loop has gone away. A check that a newer
/// version supersedes while it runs is dropped (the newer one is already queued).
fn process(s: &Snapshot, done: &Sender<Done>, latest: &Latest) -> bool {
    let key = s.uri.as_str();
    let superseded = || {
        latest
            .lock()
            .map(|m| m.get(key).is_some_and(|v| *v != s.version))
            .unwrap_or(false)
    };
    let mut loader = s.overlay.clone();
    let Some(checked) = ctask_ide::check_cancellable(&s.path, &s.text, &mut loader, &superseded)
    else {
        return true;
    };
    let params = handlers::diagnostics::publish(&checked, &s.uri, s.version);
    let imported = handlers::diagnostics::imported(&checked, &s.uri);
    let analysis = Arc::new(ctask_ide::analysis(checked));
    done.send(Done {
        uri: s.uri.clone(),
        version: s.version,
        params,
        imported,
        analysis,
    })
    .is_ok()
}
