//! `workspace/symbol`: the definitions of the open documents and of the files they read,
//! each once.

use std::collections::HashSet;
use std::sync::Arc;

use ctask_ide::Analysis;
use lsp_types as lsp;

use crate::convert;
use crate::handlers::symbols::kind;

/// At most this many symbols are returned; editors filter as the user types on.
const LIMIT: usize = 1000;

pub fn workspace_symbols(
    analyses: &[(lsp::Uri, Arc<Analysis>)],
    params: &lsp::WorkspaceSymbolParams,
) -> lsp::WorkspaceSymbolResponse {
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for (uri, a) in analyses {
        for s in ctask_ide::workspace_symbols(a, &params.query, LIMIT) {
            if out.len() >= LIMIT || !seen.insert((s.path.clone(), s.span.start, s.span.end)) {
                continue;
            }
            let Some(location) = convert::location(&a.sources, uri, s.span) else {
                continue;
            };
            #[allow(deprecated)]
            out.push(lsp::SymbolInformation {
                name: s.name,
                kind: kind(s.kind),
                tags: None,
                // Required by the struct; superseded by `tags`.
                deprecated: None,
                location,
                container_name: s.container,
            });
        }
    }
    lsp::WorkspaceSymbolResponse::Flat(out)
}
