//! Analysis off the message loop. The loop sends snapshots of documents; the worker always
//! analyses the newest snapshot of each document it has been sent, skipping versions that
//! were superseded while it was busy, and sends the results back. The loop drops a result
//! whose version is no longer the document's.

use std::collections::HashMap;
use std::sync::Arc;
use std::thread;

use crossbeam_channel::{Receiver, Sender};
use ctask_ide::Analysis;
use lsp_types::Uri;

use crate::loader::FsLoader;

/// A document's text at one version.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub uri: Uri,
    pub version: i32,
    pub path: String,
    pub text: String,
}

/// A finished analysis.
#[derive(Debug)]
pub struct Done {
    pub uri: Uri,
    pub version: i32,
    pub analysis: Arc<Analysis>,
}

/// Analyses one snapshot.
pub fn analyze(s: &Snapshot) -> Analysis {
    ctask_ide::analyze(&s.path, &s.text, &mut FsLoader)
}

/// Starts the worker thread; it ends when `snapshots` is closed.
pub fn spawn(snapshots: Receiver<Snapshot>, done: Sender<Done>) -> thread::JoinHandle<()> {
    thread::Builder::new()
        .name("ctask-analysis".into())
        .spawn(move || run(snapshots, done))
        .expect("spawning a thread succeeds unless the process is out of resources")
}

fn run(snapshots: Receiver<Snapshot>, done: Sender<Done>) {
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
        let analysis = Arc::new(analyze(&s));
        let result = Done {
            uri: s.uri,
            version: s.version,
            analysis,
        };
        if done.send(result).is_err() {
            return;
        }
    }
}
