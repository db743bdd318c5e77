//! Semantic tokens: the lexers' tokens, with names classified by what they refer to.

use ctask_syntax::Span;
use ctask_syntax::ctask::TokenKind;
use ctask_syntax::pddl::TokenKind as PddlKind;

use crate::analysis::{Analysis, MAIN};
use crate::keywords::{PDDL_WORDS, is_keyword};
use ctask_check::ctask::names::DefKind;

/// The classes of highlighted text. They follow the editor's usual vocabulary, so the
/// editor server maps them one to one.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum TokenClass {
    Keyword,
    Number,
    String,
    Operator,
    /// Robots and worlds.
    Struct,
    /// Domains and bindings.
    Namespace,
    /// Actions, tasks, PDDL actions.
    Function,
    /// Predicates, facts, externs, PDDL predicates.
    Method,
    Parameter,
    /// Entities, PDDL constants and objects.
    Variable,
    /// Robot parts: base, chains, joints, hands, groups.
    Property,
    /// Configurations and automaton states.
    EnumMember,
    /// Classes and PDDL types.
    Type,
}

/// One highlighted token.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct SemanticToken {
    pub span: Span,
    pub class: TokenClass,
    /// True where the token defines the name.
    pub definition: bool,
}

fn class_of(k: DefKind) -> TokenClass {
    use DefKind::*;
    match k {
        Robot | World => TokenClass::Struct,
        Domain | Binding => TokenClass::Namespace,
        Action | Task | PddlAction => TokenClass::Function,
        Predicate | Fact | Extern | PddlPredicate => TokenClass::Method,
        Param | Placeholder | PddlVariable => TokenClass::Parameter,
        Base | Chain | Joint | Hand | Group => TokenClass::Property,
        Config | State => TokenClass::EnumMember,
        Surface | Obstacle | Object | Region | PddlConstant | PddlObject => TokenClass::Variable,
        Class | PddlType => TokenClass::Type,
    }
}

/// Every token of the analysed file in order, embedded PDDL included.
pub fn semantic_tokens(a: &Analysis) -> Vec<SemanticToken> {
    let text = &a.sources.get(MAIN).text;
    let ix = &a.names;
    let mut out = Vec::new();
    let name = |span: Span, fallback: Option<TokenClass>| -> Option<SemanticToken> {
        if let Some(o) = ix.occurrence_at(MAIN, span.start as usize)
            && o.span == span
        {
            return Some(SemanticToken {
                span,
                class: class_of(ix.def(o.def).kind),
                definition: o.is_def,
            });
        }
        fallback.map(|class| SemanticToken {
            span,
            class,
            definition: false,
        })
    };
    for t in ctask_syntax::ctask::tokenize(MAIN, text) {
        let word = text.get(t.span.range()).unwrap_or("");
        let tok = match t.kind {
            TokenKind::Ident => {
                // A keyword that is also a name here (`base` as a group) is shown as the name.
                let kw = is_keyword(word) || PDDL_WORDS.contains(&word);
                name(t.span, kw.then_some(TokenClass::Keyword))
            }
            TokenKind::Number => Some(plain(t.span, TokenClass::Number)),
            TokenKind::String => Some(plain(t.span, TokenClass::String)),
            TokenKind::Punct => Some(plain(t.span, TokenClass::Operator)),
            TokenKind::Pddl => {
                pddl_tokens(a, t.span, &name, &mut out);
                None
            }
            _ => None,
        };
        out.extend(tok);
    }
    out
}

fn plain(span: Span, class: TokenClass) -> SemanticToken {
    SemanticToken {
        span,
        class,
        definition: false,
    }
}

fn pddl_tokens(
    a: &Analysis,
    block: Span,
    name: &dyn Fn(Span, Option<TokenClass>) -> Option<SemanticToken>,
    out: &mut Vec<SemanticToken>,
) {
    let text = &a.sources.get(MAIN).text;
    let (tokens, _) = ctask_syntax::pddl::tokenize(MAIN, text, block.range());
    for t in tokens {
        let word = text.get(t.span.range()).unwrap_or("");
        let tok = match t.kind {
            PddlKind::Keyword => Some(plain(t.span, TokenClass::Keyword)),
            PddlKind::Name => {
                let kw = PDDL_WORDS.contains(&word.to_ascii_lowercase().as_str());
                name(t.span, kw.then_some(TokenClass::Keyword))
            }
            PddlKind::Var => name(t.span, Some(TokenClass::Parameter)),
            PddlKind::Number => Some(plain(t.span, TokenClass::Number)),
            PddlKind::Dash | PddlKind::Eq | PddlKind::Op => {
                Some(plain(t.span, TokenClass::Operator))
            }
            _ => None,
        };
        out.extend(tok);
    }
}
