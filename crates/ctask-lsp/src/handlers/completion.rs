//! `textDocument/completion`: the kinds of name that fit the cursor, most relevant first
//! (`sortText`), marked incomplete when the list was cut.

use ctask_ide::{Analysis, CompletionKind, DefKind};
use lsp_types as lsp;

use crate::convert;

pub fn completion(a: &Analysis, params: &lsp::CompletionParams) -> lsp::CompletionResponse {
    let off = convert::offset(a, params.text_document_position.position);
    let found = ctask_ide::completions(a, off);
    let items = found
        .items
        .into_iter()
        .enumerate()
        .map(|(i, c)| lsp::CompletionItem {
            kind: Some(kind(c.kind)),
            detail: Some(c.detail),
            // The list comes sorted; the index keeps that order in editors that sort by
            // `sortText` (all of them, when it is given).
            sort_text: Some(format!("{i:04}")),
            label: c.label,
            ..Default::default()
        })
        .collect();
    lsp::CompletionResponse::List(lsp::CompletionList {
        is_incomplete: found.incomplete,
        items,
    })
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
