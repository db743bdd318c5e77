//! The message loop: the protocol's life cycle, the document store, and dispatch of
//! requests to the handlers. Analysis runs on the worker thread; the loop only applies
//! edits, answers queries from the newest analysis, and publishes diagnostics.

use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

use crossbeam_channel::{Receiver, Sender, select};
use ctask_ide::Analysis;
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types as lsp;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::documents::Documents;
use crate::handlers;
use crate::worker::{self, Done, Snapshot};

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

    fn request(&mut self, r: Request) {
        match self.phase {
            Phase::Starting if r.method == "initialize" => {
                self.phase = Phase::Running;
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
            "textDocument/semanticTokens/full" => self
                .query(r, |a, _: lsp::SemanticTokensParams| {
                    Some(handlers::semantic_tokens::full(a))
                }),
            "textDocument/formatting" => self.query(r, |a, _: lsp::DocumentFormattingParams| {
                Some(handlers::formatting::formatting(a))
            }),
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

    /// Answers a request about one document from its current analysis; `null` for a
    /// document that is not open.
    fn query<P, R>(&mut self, r: Request, f: impl FnOnce(&Analysis, P) -> Option<R>)
    where
        P: DeserializeOwned + HasDocument,
        R: Serialize,
    {
        let params: P = match serde_json::from_value(r.params) {
            Ok(p) => p,
            Err(e) => {
                return self.reply_err(
                    r.id,
                    ErrorCode::InvalidParams as i32,
                    format!("invalid parameters: {e}"),
                );
            }
        };
        let Some(a) = self.current(params.document()) else {
            return self.send(Response::new_ok(r.id, ()));
        };
        match catch_unwind(AssertUnwindSafe(|| f(&a, params))) {
            Ok(Some(result)) => self.send(Response::new_ok(r.id, result)),
            Ok(None) => self.send(Response::new_ok(r.id, ())),
            Err(_) => self.reply_err(
                r.id,
                ErrorCode::InternalError as i32,
                "the request failed inside the server",
            ),
        }
    }

    /// The analysis of the document's current text: the newest one when it is current,
    /// else computed now (a query must not see a stale analysis).
    fn current(&mut self, uri: &lsp::Uri) -> Option<Arc<Analysis>> {
        let doc = self.docs.get(uri)?;
        if let Some((v, a)) = self.analyses.get(uri.as_str())
            && *v == doc.version
        {
            return Some(a.clone());
        }
        let snap = Snapshot {
            uri: doc.uri.clone(),
            version: doc.version,
            path: doc.path.clone(),
            text: doc.text.clone(),
        };
        let a = Arc::new(catch_unwind(AssertUnwindSafe(|| worker::analyze(&snap))).ok()?);
        self.analyses
            .insert(uri.as_str().to_string(), (snap.version, a.clone()));
        Some(a)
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
                    if self
                        .docs
                        .change(&uri, p.text_document.version, p.content_changes)
                        .is_some()
                    {
                        self.schedule(&uri);
                    }
                }
            }
            "textDocument/didSave" => {
                // Files this one imports may have changed on disk as well.
                if let Ok(p) = serde_json::from_value::<lsp::DidSaveTextDocumentParams>(n.params) {
                    self.schedule(&p.text_document.uri);
                }
            }
            "textDocument/didClose" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidCloseTextDocumentParams>(n.params) {
                    let uri = p.text_document.uri;
                    self.docs.close(&uri);
                    self.analyses.remove(uri.as_str());
                    self.notify::<lsp::notification::PublishDiagnostics>(
                        lsp::PublishDiagnosticsParams {
                            uri,
                            diagnostics: Vec::new(),
                            version: None,
                        },
                    );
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

    fn schedule(&self, uri: &lsp::Uri) {
        if let Some(d) = self.docs.get(uri) {
            // Recorded before the snapshot is sent, so a check of an older version that
            // polls in between already sees it superseded.
            if let Ok(mut m) = self.latest.lock() {
                m.insert(d.uri.as_str().to_string(), d.version);
            }
            let _ = self.to_worker.send(Snapshot {
                uri: d.uri.clone(),
                version: d.version,
                path: d.path.clone(),
                text: d.text.clone(),
            });
        }
    }

    /// A result from the worker: used when it is of the document's current version,
    /// dropped when the document changed (or closed) since.
    fn analysed(&mut self, d: Done) {
        let (uri, version) = match &d {
            Done::Diagnostics { uri, version, .. } | Done::Analysis { uri, version, .. } => {
                (uri, *version)
            }
        };
        if self.docs.get(uri).is_none_or(|doc| doc.version != version) {
            return;
        }
        match d {
            Done::Diagnostics { params, .. } => {
                self.notify::<lsp::notification::PublishDiagnostics>(params);
            }
            Done::Analysis {
                uri,
                version,
                analysis,
            } => {
                self.analyses
                    .insert(uri.as_str().to_string(), (version, analysis));
            }
        }
    }
}

/// Request parameters that name a document.
trait HasDocument {
    fn document(&self) -> &lsp::Uri;
}

impl HasDocument for lsp::HoverParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document_position_params.text_document.uri
    }
}

impl HasDocument for lsp::GotoDefinitionParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document_position_params.text_document.uri
    }
}

impl HasDocument for lsp::DocumentSymbolParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document.uri
    }
}

impl HasDocument for lsp::CompletionParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document_position.text_document.uri
    }
}

impl HasDocument for lsp::SemanticTokensParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document.uri
    }
}

impl HasDocument for lsp::DocumentFormattingParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document.uri
    }
}

impl HasDocument for lsp::SignatureHelpParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document_position_params.text_document.uri
    }
}

impl HasDocument for lsp::CodeActionParams {
    fn document(&self) -> &lsp::Uri {
        &self.text_document.uri
    }
}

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
