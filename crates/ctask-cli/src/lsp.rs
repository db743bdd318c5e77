//! `ctask lsp`: the language server on standard input and output (see `ctask-lsp`).

use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct LspArgs {
    /// Accepted because some editors pass it; standard input and output are the only
    /// transport.
    #[arg(long)]
    stdio: bool,
}

pub fn run(args: LspArgs) -> ExitCode {
    let _ = args.stdio;
    // 0 after `shutdown` then `exit`, 1 when the client exits (or vanishes) without
    // shutting the server down, as the protocol specifies.
    ExitCode::from(ctask_lsp::run_stdio().clamp(0, 255) as u8)
}
