//! `textDocument/completion`.

use ctask_ide::{Analysis, CompletionKind, DefKind};
use lsp_types as lsp;

use crate::convert;

pub fn completion(a: &Analysis, params: &lsp::CompletionParams) -> lsp::CompletionResponse {
    let off = convert::offset(a, params.text_document_position.position);
    let items = ctask_ide::completions(a, off)
        .into_iter()
        .map(|c| lsp::CompletionItem {
            label: c.label,
            kind: Some(kind(c.kind)),
            detail: Some(c.detail),
            ..Default::default()
        })
        .collect();
    lsp::CompletionResponse::Array(items)
}

fn kind(k: CompletionKind) -> lsp::CompletionItemKind {
    use DefKind::*;
    let k = match k {
        CompletionKind::Keyword => return lsp::CompletionItemKind::KEYWORD,
        CompletionKind::Builtin => return lsp::CompletionItemKind::FUNCTION,
        CompletionKind::Def(k) => k,
    };
    match k {
        Robot | World => lsp::CompletionItemKind::STRUCT,
        Domain | Binding => lsp::CompletionItemKind::MODULE,
        Action | Task | PddlAction => lsp::CompletionItemKind::FUNCTION,
        Predicate | Fact | Extern | PddlPredicate => lsp::CompletionItemKind::METHOD,
        Param | Placeholder | PddlVariable => lsp::CompletionItemKind::VARIABLE,
        Base | Chain | Joint | Hand | Group => lsp::CompletionItemKind::FIELD,
        Config | State => lsp::CompletionItemKind::ENUM_MEMBER,
        Surface | Obstacle | Object | Region | PddlConstant | PddlObject => {
            lsp::CompletionItemKind::CONSTANT
        }
        Class | PddlType => lsp::CompletionItemKind::CLASS,
    }
}
