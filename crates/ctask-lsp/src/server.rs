//! The message loop: the protocol's life cycle, the document store, and dispatch of
//! requests to the handlers. Analysis runs on the worker thread; the loop only applies
//! edits, answers queries from the last finished analysis (see [`crate::stale`]), and
//! publishes diagnostics, those of files the documents read included. A document is
//! checked again when a file it reads changes: in the editor, on disk as the client reports
//! it (`workspace/didChangeWatchedFiles`), or on disk as the loop sees it, looking at the
//! files' times and sizes once a second, for clients that report nothing.

use std::collections::{BTreeMap, HashMap};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::time::{Duration, SystemTime};

use crossbeam_channel::{Receiver, Sender, select};
use ctask_ide::{Analysis, MAIN};
use ctask_syntax::SourceFile;
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types as lsp;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::documents::Documents;
use crate::handlers;
use crate::loader::Overlay;
use crate::stale::Stale;
use crate::worker::{self, Done, Snapshot};

/// LSP's "content modified" error code: the request was about text that has changed.
const CONTENT_MODIFIED: i32 = -32801;
/// LSP's "request failed" error code (a rename that is refused).
const REQUEST_FAILED: i32 = -32803;
/// The most edits kept to map an older analysis onto the current text.
const MAX_EDITS: usize = 4096;
/// How often the files the documents read are looked at for changes on disk.
const POLL: Duration = Duration::from_secs(1);

/// LSP's "server not initialized" error code.
const SERVER_NOT_INITIALIZED: i32 = -32002;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Phase {
    /// Before `initialize`.
    Starting,
    Running,
    /// After `shutdown`: only `exit` means anything.
    ShutDown,
}

struct Server {
    conn: Connection,
    phase: Phase,
    docs: Documents,
    /// The newest analysis of each document, with the version it analysed.
    analyses: HashMap<String, (i32, Arc<Analysis>)>,
    to_worker: Sender<Snapshot>,
    from_worker: Receiver<Done>,
    /// The newest version sent to the worker per document.
    latest: worker::Latest,
    /// The line index of each document's current text, by version, for mapping positions.
    lines: HashMap<String, (i32, Arc<SourceFile>)>,
    /// The diagnostics of files that documents read, by the file's URI and by the reading
    /// document's URI.
    imported: HashMap<String, (lsp::Uri, BTreeMap<String, Vec<lsp::Diagnostic>>)>,
    /// The time and size of each file the documents read, as last seen.
    stamps: HashMap<String, Option<(SystemTime, u64)>>,
    /// Whether the client re-asks for semantic tokens when told to.
    tokens_refresh: bool,
    /// A semantic tokens request was refused as stale since the last refresh.
    tokens_refused: bool,
    next_request: i32,
}

/// Serves one client until `exit` (or the end of its input) and returns the exit code the
/// protocol asks for: 0 after `shutdown`, 1 otherwise.
pub fn serve(conn: Connection) -> i32 {
    let (to_worker, snapshots) = crossbeam_channel::unbounded();
    let (done, from_worker) = crossbeam_channel::unbounded();
    let latest = worker::Latest::default();
    let worker = worker::spawn(snapshots, done, latest.clone());
    let mut s = Server {
        conn,
        phase: Phase::Starting,
        docs: Documents::default(),
        analyses: HashMap::new(),
        to_worker,
        from_worker,
        latest,
        lines: HashMap::new(),
        imported: HashMap::new(),
        stamps: HashMap::new(),
        tokens_refresh: false,
        tokens_refused: false,
        next_request: 0,
    };
    let code = s.run();
    let Server { to_worker, .. } = s;
    drop(to_worker);
    // The worker finishes the analysis it is in, sees the closed channel and ends.
    let _ = worker.join();
    code
}

impl Server {
    fn run(&mut self) -> i32 {
        let poll = crossbeam_channel::tick(POLL);
        loop {
            select! {
                recv(self.conn.receiver) -> m => match m {
                    Ok(Message::Request(r)) => self.request(r),
                    Ok(Message::Notification(n)) if n.method == "exit" => return self.exit_code(),
                    Ok(Message::Notification(n)) => self.notification(n),
                    // The server sends no requests, so responses answer nothing.
                    Ok(Message::Response(_)) => {}
                    Err(_) => return self.exit_code(),
                },
                recv(self.from_worker) -> d => {
                    if let Ok(d) = d {
                        self.analysed(d);
                    }
                }
                recv(poll) -> _ => self.poll_files(),
            }
        }
    }

    fn exit_code(&self) -> i32 {
        if self.phase == Phase::ShutDown { 0 } else { 1 }
    }

    fn send(&self, m: impl Into<Message>) {
        // The writer only goes away when the process is ending.
        let _ = self.conn.sender.send(m.into());
    }

    fn reply_err(&self, id: RequestId, code: i32, message: impl Into<String>) {
        self.send(Response::new_err(id, code, message.into()));
    }

    /// A request's parameters as `P`; `None` once the request is answered as invalid.
    fn params<P: DeserializeOwned>(&self, id: &RequestId, params: serde_json::Value) -> Option<P> {
        match serde_json::from_value::<P>(params) {
            Ok(p) => Some(p),
            Err(e) => {
                self.reply_err(
                    id.clone(),
                    ErrorCode::InvalidParams as i32,
                    format!("invalid parameters: {e}"),
                );
                None
            }
        }
    }

    fn request(&mut self, r: Request) {
        match self.phase {
            Phase::Starting if r.method == "initialize" => {
                self.phase = Phase::Running;
                self.tokens_refresh = r
                    .params
                    .pointer("/capabilities/workspace/semanticTokens/refreshSupport")
                    .and_then(serde_json::Value::as_bool)
                    .unwrap_or(false);
                self.send(Response::new_ok(r.id, initialize_result()));
            }
            Phase::Starting => self.reply_err(
                r.id,
                SERVER_NOT_INITIALIZED,
                "the server is not initialized",
            ),
            Phase::ShutDown => self.reply_err(
                r.id,
                ErrorCode::InvalidRequest as i32,
                "the server is shut down",
            ),
            Phase::Running => self.dispatch(r),
        }
    }

    fn dispatch(&mut self, r: Request) {
        match r.method.as_str() {
            "initialize" => self.reply_err(
                r.id,
                ErrorCode::InvalidRequest as i32,
                "the server is already initialized",
            ),
            "shutdown" => {
                self.phase = Phase::ShutDown;
                self.send(Response::new_ok(r.id, ()));
            }
            "textDocument/hover" => {
                self.query(r, |a, p: lsp::HoverParams| handlers::hover::hover(a, &p))
            }
            "textDocument/definition" => self.query(r, |a, p: lsp::GotoDefinitionParams| {
                handlers::definition::definition(a, &p)
            }),
            "textDocument/documentSymbol" => self.query(r, |a, _: lsp::DocumentSymbolParams| {
                Some(handlers::symbols::document_symbols(a))
            }),
            "textDocument/completion" => self.query(r, |a, p: lsp::CompletionParams| {
                Some(handlers::completion::completion(a, &p))
            }),
            "textDocument/semanticTokens/full" => {
                // Tokens are one relative-encoded run that cannot be mapped across edits.
                if self.refuse_stale(&r) {
                    self.tokens_refused = true;
                    return;
                }
                self.query(r, |a, _: lsp::SemanticTokensParams| {
                    Some(handlers::semantic_tokens::full(a))
                })
            }
            "textDocument/references" => {
                let others = self.others(&r);
                self.query(r, |a, p: lsp::ReferenceParams| {
                    handlers::references::references(a, &p, &others)
                })
            }
            "textDocument/documentHighlight" => self
                .query(r, |a, p: lsp::DocumentHighlightParams| {
                    handlers::highlight::highlights(a, &p)
                }),
            "textDocument/prepareRename" => {
                if self.refuse_stale(&r) {
                    return;
                }
                self.query_or_fail(r, |a, p: lsp::TextDocumentPositionParams| {
                    handlers::rename::prepare(a, &p).map(Some)
                })
            }
            "textDocument/rename" => {
                // The edits must fit the text exactly, so only the current analysis will do.
                if self.refuse_stale(&r) {
                    return;
                }
                let others = self.others(&r);
                self.query_or_fail(r, |a, p: lsp::RenameParams| {
                    handlers::rename::rename(a, &p, &others).map(Some)
                })
            }
            "textDocument/foldingRange" => self.query(r, |a, _: lsp::FoldingRangeParams| {
                Some(handlers::folding::folding_ranges(a))
            }),
            "workspace/symbol" => self.workspace_symbols(r),
            "textDocument/formatting" => {
                self.on_text(r, |path, text, _: lsp::DocumentFormattingParams| {
                    handlers::formatting::formatting(path, text)
                })
            }
            "textDocument/rangeFormatting" => {
                self.on_text(r, |path, text, p: lsp::DocumentRangeFormattingParams| {
                    handlers::formatting::range_formatting(path, text, p.range)
                })
            }
            "textDocument/signatureHelp" => self.query(r, |a, p: lsp::SignatureHelpParams| {
                handlers::signature_help::signature_help(a, &p)
            }),
            "textDocument/codeAction" => self.query(r, |a, p: lsp::CodeActionParams| {
                Some(handlers::code_action::code_actions(a, &p))
            }),
            _ => self.reply_err(
                r.id,
                ErrorCode::MethodNotFound as i32,
                format!("unknown method `{}`", r.method),
            ),
        }
    }

    /// Answers a request about one document from its last finished analysis, mapped onto
    /// the current text when the document changed since (refused as content modified when
    /// the request or its answer is about edited text); `null` for a document that is not
    /// open.
    fn query<P, R>(&mut self, r: Request, f: impl FnOnce(&Analysis, P) -> Option<R>)
    where
        P: DeserializeOwned + HasDocument,
        R: Serialize,
    {
        self.query_or_fail(r, |a, p| Ok(f(a, p)));
    }

    /// Like [`Server::query`], for requests that can be refused with a reason (a rename).
    fn query_or_fail<P, R>(
        &mut self,
        r: Request,
        f: impl FnOnce(&Analysis, P) -> Result<Option<R>, String>,
    ) where
        P: DeserializeOwned + HasDocument,
        R: Serialize,
    {
        let Some(p) = self.params::<P>(&r.id, r.params.clone()) else {
            return;
        };
        let uri = p.document().clone();
        let Some((a, stale)) = self.analysis_for(&uri) else {
            return self.send(Response::new_ok(r.id, ()));
        };
        let mut params = r.params;
        let edits = match &stale {
            Some(s) => self
                .docs
                .get(&uri)
                .map(|d| d.edits_after(s.0))
                .unwrap_or_default(),
            None => Vec::new(),
        };
        let view = stale.as_ref().map(|(_, new)| Stale {
            old: a.sources.get(MAIN),
            new: new.as_ref(),
            edits: &edits,
        });
        if let Some(v) = &view
            && !v.params_to_old(&mut params)
        {
            return self.reply_err(r.id, CONTENT_MODIFIED, "the text there changed since");
        }
        let Ok(params) = serde_json::from_value::<P>(params) else {
            return self.reply_err(r.id, CONTENT_MODIFIED, "the text there changed since");
        };
        let result = match catch_unwind(AssertUnwindSafe(|| f(&a, params))) {
            Ok(Ok(Some(result))) => serde_json::to_value(result).map_err(|e| e.to_string()),
            Ok(Ok(None)) => Ok(serde_json::Value::Null),
            Ok(Err(why)) => Err(why),
            Err(_) => {
                return self.reply_err(
                    r.id,
                    ErrorCode::InternalError as i32,
                    "the request failed inside the server",
                );
            }
        };
        match result {
            Ok(mut value) => {
                if let Some(v) = &view
                    && !v.result_to_new(&mut value, uri.as_str())
                {
                    return self.reply_err(r.id, CONTENT_MODIFIED, "the text there changed since");
                }
                self.send(Response::new_ok(r.id, value));
            }
            Err(why) => self.reply_err(r.id, REQUEST_FAILED, why),
        }
    }

    /// Answers a request from the document's current text alone (formatting).
    fn on_text<P, R>(&mut self, r: Request, f: impl FnOnce(&str, &str, P) -> R)
    where
        P: DeserializeOwned + HasDocument,
        R: Serialize,
    {
        let Some(p) = self.params::<P>(&r.id, r.params) else {
            return;
        };
        let Some(doc) = self.docs.get(p.document()) else {
            return self.send(Response::new_ok(r.id, ()));
        };
        let (path, text) = (doc.path.clone(), doc.text.clone());
        match catch_unwind(AssertUnwindSafe(|| f(&path, &text, p))) {
            Ok(result) => self.send(Response::new_ok(r.id, result)),
            Err(_) => self.reply_err(
                r.id,
                ErrorCode::InternalError as i32,
                "the request failed inside the server",
            ),
        }
    }

    /// Refuses a request about a document whose last analysis is older than its text, as
    /// content modified; true when it did.
    fn refuse_stale(&mut self, r: &Request) -> bool {
        let Some(uri) = r
            .params
            .pointer("/textDocument/uri")
            .and_then(|u| u.as_str())
        else {
            return false;
        };
        let stale = self
            .docs
            .docs()
            .find(|d| d.uri.as_str() == uri)
            .is_some_and(|d| self.analyses.get(uri).is_some_and(|(v, _)| *v != d.version));
        if stale {
            self.reply_err(
                r.id.clone(),
                CONTENT_MODIFIED,
                "the document is being checked",
            );
        }
        stale
    }

    /// The analyses of the other open documents whose analysis is of their current text.
    fn others(&self, r: &Request) -> Vec<(lsp::Uri, Arc<Analysis>)> {
        let me = r
            .params
            .pointer("/textDocument/uri")
            .and_then(|u| u.as_str());
        self.docs
            .docs()
            .filter(|d| Some(d.uri.as_str()) != me)
            .filter_map(|d| {
                let (v, a) = self.analyses.get(d.uri.as_str())?;
                (*v == d.version).then(|| (d.uri.clone(), a.clone()))
            })
            .collect()
    }

    fn workspace_symbols(&mut self, r: Request) {
        let Some(p) = self.params::<lsp::WorkspaceSymbolParams>(&r.id, r.params) else {
            return;
        };
        // Documents in a stable order; a stale analysis still names its definitions, at
        // the positions of the text it read.
        let mut analyses: Vec<(lsp::Uri, Arc<Analysis>)> = self
            .docs
            .docs()
            .filter_map(|d| Some((d.uri.clone(), self.analyses.get(d.uri.as_str())?.1.clone())))
            .collect();
        analyses.sort_by(|a, b| a.0.as_str().cmp(b.0.as_str()));
        match catch_unwind(AssertUnwindSafe(|| {
            handlers::workspace_symbols::workspace_symbols(&analyses, &p)
        })) {
            Ok(result) => self.send(Response::new_ok(r.id, result)),
            Err(_) => self.reply_err(
                r.id,
                ErrorCode::InternalError as i32,
                "the request failed inside the server",
            ),
        }
    }

    /// The last finished analysis of a document, with the line index of its current text
    /// when the analysis is older (and its version); computed now when there is none yet.
    #[allow(clippy::type_complexity)]
    fn analysis_for(
        &mut self,
        uri: &lsp::Uri,
    ) -> Option<(Arc<Analysis>, Option<(i32, Arc<SourceFile>)>)> {
        let doc = self.docs.get(uri)?;
        if let Some((v, a)) = self.analyses.get(uri.as_str()) {
            if *v == doc.version {
                return Some((a.clone(), None));
            }
            let (v, a) = (*v, a.clone());
            let key = uri.as_str().to_string();
            let index = match self.lines.get(&key) {
                Some((lv, f)) if *lv == doc.version => f.clone(),
                _ => {
                    let f = Arc::new(SourceFile::new(doc.path.clone(), doc.text.clone()));
                    self.lines.insert(key, (doc.version, f.clone()));
                    f
                }
            };
            return Some((a, Some((v, index))));
        }
        let snap = self.snapshot(uri)?;
        let a = Arc::new(catch_unwind(AssertUnwindSafe(|| worker::analyze(&snap))).ok()?);
        self.analyses
            .insert(uri.as_str().to_string(), (snap.version, a.clone()));
        Some((a, None))
    }

    fn notification(&mut self, n: Notification) {
        if self.phase != Phase::Running {
            return;
        }
        // Malformed parameters of a notification cannot be answered; they are dropped.
        match n.method.as_str() {
            "textDocument/didOpen" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidOpenTextDocumentParams>(n.params) {
                    let d = p.text_document;
                    self.docs.open(d.uri.clone(), d.version, d.text);
                    self.schedule(&d.uri);
                }
            }
            "textDocument/didChange" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidChangeTextDocumentParams>(n.params)
                {
                    let uri = p.text_document.uri;
                    if let Some(doc) =
                        self.docs
                            .change(&uri, p.text_document.version, p.content_changes)
                    {
                        // Past this many edits since the last analysis, mapping positions
                        // costs more than analysing again: the next query does that.
                        if doc.edits.len() > MAX_EDITS {
                            self.analyses.remove(uri.as_str());
                            self.docs.forget_edits(&uri);
                        }
                        self.schedule(&uri);
                        self.schedule_readers_of(&crate::convert::uri_to_path(&uri));
                    }
                }
            }
            "textDocument/didSave" => {
                // Files this one imports may have changed on disk as well.
                if let Ok(p) = serde_json::from_value::<lsp::DidSaveTextDocumentParams>(n.params) {
                    self.schedule(&p.text_document.uri);
                    self.schedule_readers_of(&crate::convert::uri_to_path(&p.text_document.uri));
                }
            }
            "textDocument/didClose" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidCloseTextDocumentParams>(n.params) {
                    let uri = p.text_document.uri;
                    self.docs.close(&uri);
                    self.analyses.remove(uri.as_str());
                    self.lines.remove(uri.as_str());
                    self.notify::<lsp::notification::PublishDiagnostics>(
                        lsp::PublishDiagnosticsParams {
                            uri: uri.clone(),
                            diagnostics: Vec::new(),
                            version: None,
                        },
                    );
                    // Its diagnostics in the files it read go; the documents reading it
                    // read it from disk again; what they found in it is shown again.
                    let targets: Vec<String> = self.imported.keys().cloned().collect();
                    for t in targets {
                        self.set_imported(&t, uri.as_str(), None);
                    }
                    self.schedule_readers_of(&crate::convert::uri_to_path(&uri));
                    self.publish_imported(uri.as_str());
                }
            }
            "workspace/didChangeWatchedFiles" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidChangeWatchedFilesParams>(n.params)
                {
                    for c in p.changes {
                        let path = crate::convert::uri_to_path(&c.uri);
                        self.stamps.insert(path.clone(), stamp(&path));
                        self.schedule_readers_of(&path);
                    }
                }
            }
            // `$/cancelRequest`, `initialized`, `$/setTrace`, configuration changes and
            // anything unknown: nothing to do. Requests are answered in order as they
            // arrive, so there is never a pending one to cancel.
            _ => {}
        }
    }

    fn notify<N: lsp::notification::Notification>(&self, params: N::Params) {
        self.send(Notification::new(N::METHOD.to_string(), params));
    }

    /// The document's current text, with the open documents its last analysis read.
    fn snapshot(&self, uri: &lsp::Uri) -> Option<Snapshot> {
        let d = self.docs.get(uri)?;
        let mut texts = HashMap::new();
        if let Some((_, a)) = self.analyses.get(uri.as_str()) {
            for (f, file) in a.sources.files() {
                if f == MAIN {
                    continue;
                }
                if let Some(o) = self.docs.docs().find(|o| o.path == file.path) {
                    texts.insert(o.path.clone(), o.text.clone());
                }
            }
        }
        Some(Snapshot {
            uri: d.uri.clone(),
            version: d.version,
            path: d.path.clone(),
            text: d.text.clone(),
            overlay: Overlay {
                texts: Arc::new(texts),
            },
        })
    }

    fn schedule(&self, uri: &lsp::Uri) {
        if let Some(s) = self.snapshot(uri) {
            // Recorded before the snapshot is sent, so a check of an older version that
            // polls in between already sees it superseded.
            if let Ok(mut m) = self.latest.lock() {
                m.insert(s.uri.as_str().to_string(), s.version);
            }
            let _ = self.to_worker.send(s);
        }
    }

    /// The open documents whose last analysis read the file at `path`.
    fn readers_of(&self, path: &str) -> Vec<lsp::Uri> {
        let mut out: Vec<lsp::Uri> = self
            .docs
            .docs()
            .filter(|d| d.path != path)
            .filter(|d| {
                self.analyses.get(d.uri.as_str()).is_some_and(|(_, a)| {
                    a.sources
                        .files()
                        .any(|(f, file)| f != MAIN && file.path == path)
                })
            })
            .map(|d| d.uri.clone())
            .collect();
        out.sort_by(|a, b| a.as_str().cmp(b.as_str()));
        out
    }

    fn schedule_readers_of(&self, path: &str) {
        for uri in self.readers_of(path) {
            self.schedule(&uri);
        }
    }

    /// Looks at the files the open documents read (and that are not open themselves) and
    /// checks again the documents reading one that changed on disk.
    fn poll_files(&mut self) {
        let mut paths: Vec<String> = Vec::new();
        for d in self.docs.docs() {
            if let Some((_, a)) = self.analyses.get(d.uri.as_str()) {
                for (f, file) in a.sources.files() {
                    if f != MAIN && !self.docs.docs().any(|o| o.path == file.path) {
                        paths.push(file.path.clone());
                    }
                }
            }
        }
        paths.sort();
        paths.dedup();
        for p in paths {
            let now = stamp(&p);
            match self.stamps.insert(p.clone(), now) {
                Some(before) if before != now => self.schedule_readers_of(&p),
                _ => {}
            }
        }
    }

    /// A result from the worker. Its analysis replaces an older one (queries read it until a
    /// newer one comes); its diagnostics are published only when it is of the document's
    /// current version.
    fn analysed(&mut self, d: Done) {
        let Some(doc) = self.docs.get(&d.uri) else {
            return;
        };
        let current = doc.version == d.version;
        if d.version < doc.edits_from {
            // Older than the edits kept: it cannot be mapped onto the text.
            return;
        }
        let key = d.uri.as_str().to_string();
        if self.analyses.get(&key).is_some_and(|(v, _)| *v > d.version) {
            return;
        }
        let first = !self.analyses.contains_key(&key);
        for (f, file) in d.analysis.sources.files() {
            if f != MAIN && !self.stamps.contains_key(&file.path) {
                self.stamps.insert(file.path.clone(), stamp(&file.path));
            }
        }
        self.docs.analysed(&d.uri, d.version);
        self.analyses
            .insert(key.clone(), (d.version, d.analysis.clone()));
        if !current {
            return;
        }
        self.notify::<lsp::notification::PublishDiagnostics>(d.params);
        let mut now: HashMap<String, (lsp::Uri, Vec<lsp::Diagnostic>)> = d
            .imported
            .into_iter()
            .map(|(u, ds)| (u.as_str().to_string(), (u, ds)))
            .collect();
        let mut targets: Vec<String> = self
            .imported
            .iter()
            .filter(|(_, (_, by))| by.contains_key(&key))
            .map(|(t, _)| t.clone())
            .chain(now.keys().cloned())
            .collect();
        targets.sort();
        targets.dedup();
        for t in targets {
            let entry = now.remove(&t);
            if let Some((u, _)) = &entry {
                self.imported
                    .entry(t.clone())
                    .or_insert_with(|| (u.clone(), BTreeMap::new()));
            }
            self.set_imported(&t, &key, entry.map(|(_, ds)| ds));
        }
        // The first check read the open documents it imports from disk; now that they are
        // known, it is done again on the editor's text.
        if first
            && d.analysis
                .sources
                .files()
                .any(|(f, file)| f != MAIN && self.docs.docs().any(|o| o.path == file.path))
        {
            self.schedule(&d.uri);
        }
        if self.tokens_refused && self.tokens_refresh {
            self.tokens_refused = false;
            self.next_request += 1;
            self.send(Request::new(
                RequestId::from(format!("ctask-{}", self.next_request)),
                "workspace/semanticTokens/refresh".to_string(),
                (),
            ));
        }
    }

    /// Records what `reader` found in the file `target` (nothing: `None`) and publishes the
    /// file's diagnostics when that changed them.
    fn set_imported(&mut self, target: &str, reader: &str, ds: Option<Vec<lsp::Diagnostic>>) {
        let Some((_, by)) = self.imported.get_mut(target) else {
            return;
        };
        let changed = match ds {
            Some(ds) if !ds.is_empty() => by.insert(reader.to_string(), ds.clone()) != Some(ds),
            _ => by.remove(reader).is_some(),
        };
        if changed {
            self.publish_imported(target);
        }
    }

    /// Publishes the diagnostics that the documents reading `target` found in it, each once,
    /// unless it is open (its own analysis publishes them).
    fn publish_imported(&mut self, target: &str) {
        let Some((uri, by)) = self.imported.get(target) else {
            return;
        };
        if self.docs.get(uri).is_some() {
            return;
        }
        let mut all: Vec<lsp::Diagnostic> = Vec::new();
        for ds in by.values() {
            for d in ds {
                if !all.contains(d) {
                    all.push(d.clone());
                }
            }
        }
        let uri = uri.clone();
        if by.is_empty() {
            self.imported.remove(target);
        }
        self.notify::<lsp::notification::PublishDiagnostics>(lsp::PublishDiagnosticsParams {
            uri,
            diagnostics: all,
            version: None,
        });
    }
}

/// The modification time and size of a file, as far as they can be read.
fn stamp(path: &str) -> Option<(SystemTime, u64)> {
    let m = std::fs::metadata(path).ok()?;
    Some((m.modified().ok()?, m.len()))
}

/// Request parameters that name a document.
trait HasDocument {
    fn document(&self) -> &lsp::Uri;
}

/// `HasDocument` for request parameters whose document `|p| …` reaches.
macro_rules! has_document {
    (|$p:ident| $uri:expr => $($params:ident),+ $(,)?) => {
        $(impl HasDocument for lsp::$params {
            fn document(&self) -> &lsp::Uri {
                let $p = self;
                &$uri
            }
        })+
    };
}

has_document!(|p| p.text_document_position_params.text_document.uri =>
    HoverParams, GotoDefinitionParams, DocumentHighlightParams, SignatureHelpParams);
has_document!(|p| p.text_document.uri =>
    DocumentSymbolParams, SemanticTokensParams, DocumentFormattingParams,
    TextDocumentPositionParams, FoldingRangeParams, DocumentRangeFormattingParams,
    CodeActionParams);
has_document!(|p| p.text_document_position.text_document.uri =>
    CompletionParams, ReferenceParams, RenameParams);

fn initialize_result() -> lsp::InitializeResult {
    lsp::InitializeResult {
        capabilities: lsp::ServerCapabilities {
            position_encoding: Some(lsp::PositionEncodingKind::UTF16),
            text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
                lsp::TextDocumentSyncOptions {
                    open_close: Some(true),
                    change: Some(lsp::TextDocumentSyncKind::INCREMENTAL),
                    save: Some(lsp::TextDocumentSyncSaveOptions::Supported(true)),
                    ..Default::default()
                },
            )),
            hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
            definition_provider: Some(lsp::OneOf::Left(true)),
            document_symbol_provider: Some(lsp::OneOf::Left(true)),
            completion_provider: Some(lsp::CompletionOptions {
                trigger_characters: Some(vec![".".to_string(), "(".to_string()]),
                ..Default::default()
            }),
            semantic_tokens_provider: Some(
                lsp::SemanticTokensServerCapabilities::SemanticTokensOptions(
                    lsp::SemanticTokensOptions {
                        legend: handlers::semantic_tokens::legend(),
                        full: Some(lsp::SemanticTokensFullOptions::Bool(true)),
                        range: None,
                        ..Default::default()
                    },
                ),
            ),
            document_formatting_provider: Some(lsp::OneOf::Left(true)),
            document_range_formatting_provider: Some(lsp::OneOf::Left(true)),
            references_provider: Some(lsp::OneOf::Left(true)),
            document_highlight_provider: Some(lsp::OneOf::Left(true)),
            rename_provider: Some(lsp::OneOf::Right(lsp::RenameOptions {
                prepare_provider: Some(true),
                work_done_progress_options: Default::default(),
            })),
            folding_range_provider: Some(lsp::FoldingRangeProviderCapability::Simple(true)),
            workspace_symbol_provider: Some(lsp::OneOf::Left(true)),
            signature_help_provider: Some(lsp::SignatureHelpOptions {
                trigger_characters: Some(vec!["(".to_string(), ",".to_string()]),
                ..Default::default()
            }),
            code_action_provider: Some(lsp::CodeActionProviderCapability::Options(
                lsp::CodeActionOptions {
                    code_action_kinds: Some(vec![lsp::CodeActionKind::QUICKFIX]),
                    ..Default::default()
                },
            )),
            ..Default::default()
        },
        server_info: Some(lsp::ServerInfo {
            name: "ctask".to_string(),
            version: Some(env!("CARGO_PKG_VERSION").to_string()),
        }),
    }
}
