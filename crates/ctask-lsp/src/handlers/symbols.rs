//! `textDocument/documentSymbol`: the outline, nested.

use ctask_ide::{Analysis, DefKind, MAIN, Symbol};
use lsp_types as lsp;

use crate::convert;

pub fn document_symbols(a: &Analysis) -> lsp::DocumentSymbolResponse {
    let file = a.sources.get(MAIN);
    fn conv(file: &ctask_syntax::SourceFile, s: Symbol) -> lsp::DocumentSymbol {
        #[allow(deprecated)]
        lsp::DocumentSymbol {
            name: s.name,
            detail: Some(s.detail),
            kind: kind(s.kind),
            tags: None,
            // Required by the struct; superseded by `tags`.
            deprecated: None,
            range: convert::range(file, s.span),
            selection_range: convert::range(file, s.name_span),
            children: (!s.children.is_empty())
                .then(|| s.children.into_iter().map(|c| conv(file, c)).collect()),
        }
    }
    lsp::DocumentSymbolResponse::Nested(
        ctask_ide::document_symbols(a)
            .into_iter()
            .map(|s| conv(file, s))
            .collect(),
    )
}

pub fn kind(k: DefKind) -> lsp::SymbolKind {
    use DefKind::*;
    match k {
        Robot | World => lsp::SymbolKind::STRUCT,
        Domain | Binding => lsp::SymbolKind::MODULE,
        Action | Task | PddlAction => lsp::SymbolKind::FUNCTION,
        Predicate | Fact | Extern | PddlPredicate => lsp::SymbolKind::METHOD,
        Param | Placeholder | PddlVariable => lsp::SymbolKind::VARIABLE,
        Base | Chain | Joint | Hand | Group => lsp::SymbolKind::FIELD,
        Config | State => lsp::SymbolKind::ENUM_MEMBER,
        Surface | Obstacle | Object | Region | PddlConstant | PddlObject => lsp::SymbolKind::OBJECT,
        Class | PddlType => lsp::SymbolKind::CLASS,
    }
}
