//! The ctask language server: LSP over stdio. This is the only crate that knows LSP and
//! JSON-RPC; every analysis comes from `ctask-ide` as plain data and is converted here.
//!
//! Threads: a reader (framing, [`transport`]), a writer, the message loop ([`server`]) and
//! one analysis worker ([`worker`]) that always analyses the newest version of a document.

mod convert;
mod documents;
mod handlers;
mod loader;
mod server;
mod stale;
pub mod transport;
mod worker;

/// Serves LSP on standard input and output until `exit`; returns the process exit code.
pub fn run_stdio() -> i32 {
    let stdin = std::io::BufReader::new(std::io::stdin());
    let (conn, threads) = transport::connect(stdin, std::io::stdout());
    let code = server::serve(conn);
    // Queued messages (the reply to `shutdown`) still go out before the process ends.
    if threads.join_writer().is_err() {
        return 1;
    }
    code
}
