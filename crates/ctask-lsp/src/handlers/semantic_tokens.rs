//! `textDocument/semanticTokens/full`: the lexers' tokens, relative-encoded in UTF-16.

use ctask_ide::{Analysis, MAIN, TokenClass};
use lsp_types as lsp;

/// The token types, in the order of their indices in the legend.
const TYPES: &[(TokenClass, lsp::SemanticTokenType)] = &[
    (TokenClass::Keyword, lsp::SemanticTokenType::KEYWORD),
    (TokenClass::Number, lsp::SemanticTokenType::NUMBER),
    (TokenClass::String, lsp::SemanticTokenType::STRING),
    (TokenClass::Operator, lsp::SemanticTokenType::OPERATOR),
    (TokenClass::Struct, lsp::SemanticTokenType::STRUCT),
    (TokenClass::Namespace, lsp::SemanticTokenType::NAMESPACE),
    (TokenClass::Function, lsp::SemanticTokenType::FUNCTION),
    (TokenClass::Method, lsp::SemanticTokenType::METHOD),
    (TokenClass::Parameter, lsp::SemanticTokenType::PARAMETER),
    (TokenClass::Variable, lsp::SemanticTokenType::VARIABLE),
    (TokenClass::Property, lsp::SemanticTokenType::PROPERTY),
    (TokenClass::EnumMember, lsp::SemanticTokenType::ENUM_MEMBER),
    (TokenClass::Type, lsp::SemanticTokenType::TYPE),
];

pub fn legend() -> lsp::SemanticTokensLegend {
    lsp::SemanticTokensLegend {
        token_types: TYPES.iter().map(|(_, t)| t.clone()).collect(),
        token_modifiers: vec![lsp::SemanticTokenModifier::DEFINITION],
    }
}

pub fn full(a: &Analysis) -> lsp::SemanticTokens {
    let file = a.sources.get(MAIN);
    let mut data = Vec::new();
    let (mut line, mut col) = (0u32, 0u32);
    for t in ctask_ide::semantic_tokens(a) {
        let start = file.position_utf16(t.span.start as usize);
        let end = file.position_utf16(t.span.end as usize);
        // Tokens never span lines; a defensive check keeps the encoding valid anyway.
        if end.line != start.line || end.character <= start.character {
            continue;
        }
        let ty = TYPES
            .iter()
            .position(|(c, _)| *c == t.class)
            .expect("every token class has a legend entry") as u32;
        data.push(lsp::SemanticToken {
            delta_line: start.line - line,
            delta_start: if start.line == line {
                start.character - col
            } else {
                start.character
            },
            length: end.character - start.character,
            token_type: ty,
            token_modifiers_bitset: u32::from(t.definition),
        });
        line = start.line;
        col = start.character;
    }
    lsp::SemanticTokens {
        result_id: None,
        data,
    }
}
