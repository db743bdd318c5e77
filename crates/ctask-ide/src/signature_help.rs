//! Signature help: inside the parentheses of a call of an action, a sampler or a
//! predicate (a `.ctask` one, a built-in, or a PDDL predicate as `domain.pred(…)`), its
//! signature and the parameter the cursor is on.

use ctask_check::ctask::names::DefKind;
use ctask_syntax::ctask::TokenKind;

use crate::analysis::{Analysis, MAIN};

/// The signature of the call around a position.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SignatureHelp {
    /// One line: `action grasp(o: object)`, `grasps(o: object, approach?: …)`.
    pub label: String,
    /// The byte range of each parameter in `label`.
    pub params: Vec<(usize, usize)>,
    /// The parameter the cursor is on, when the call has that many.
    pub active: Option<usize>,
    pub doc: Option<String>,
}

/// The signature help at byte `offset` of the analysed file, if it is inside a call.
pub fn signature_help(a: &Analysis, offset: usize) -> Option<SignatureHelp> {
    let text = &a.sources.get(MAIN).text;
    let offset = offset.min(text.len());
    if !text.is_char_boundary(offset) || a.names.pddl_region_at(MAIN, offset).is_some() {
        return None;
    }
    // Calls do not span items: the tokens from the start of the item the cursor is in.
    let from = a
        .module
        .items
        .iter()
        .map(|i| i.span.start as usize)
        .take_while(|s| *s <= offset)
        .last()
        .unwrap_or(0);
    let toks = ctask_syntax::ctask::tokenize(MAIN, &text[from..offset]);
    let word =
        |i: usize| &text[from + toks[i].span.start as usize..from + toks[i].span.end as usize];
    // The innermost `(` still open, and the commas after it at its depth.
    let mut depth = 0usize;
    let mut commas = 0usize;
    let mut last_comma = None;
    let mut open = None;
    for i in (0..toks.len()).rev() {
        match toks[i].kind {
            TokenKind::RParen | TokenKind::RBrace | TokenKind::RBracket => depth += 1,
            TokenKind::LParen | TokenKind::LBrace | TokenKind::LBracket if depth > 0 => depth -= 1,
            TokenKind::LParen => {
                open = Some(i);
                break;
            }
            // A `{` or `[` left open around the cursor: it is not in a call's parentheses.
            TokenKind::LBrace | TokenKind::LBracket => return None,
            TokenKind::Punct if depth == 0 && word(i) == "," => {
                commas += 1;
                last_comma.get_or_insert(i);
            }
            _ => {}
        }
    }
    let open = open?;
    let name_at = open.checked_sub(1)?;
    if toks[name_at].kind != TokenKind::Ident {
        return None;
    }
    let name = word(name_at);
    let qualifier =
        (name_at >= 2 && word(name_at - 1) == "." && toks[name_at - 2].kind == TokenKind::Ident)
            .then(|| word(name_at - 2));
    let (label, params, doc) = match qualifier {
        Some(domain) => pddl_signature(a, domain, name)?,
        None => ctask_signature(a, name)?,
    };
    // A named argument (`approach: side`) is on the parameter of that name.
    let arg_start = last_comma.unwrap_or(open) + 1;
    let named = (arg_start + 1 < toks.len()
        && toks[arg_start].kind == TokenKind::Ident
        && word(arg_start + 1) == ":")
        .then(|| word(arg_start));
    let active = match named {
        Some(n) => params
            .iter()
            .position(|&(s, e)| param_name(&label[s..e]) == n),
        None => (commas < params.len()).then_some(commas),
    };
    Some(SignatureHelp {
        label,
        params,
        active,
        doc,
    })
}

type Signature = (String, Vec<(usize, usize)>, Option<String>);

/// A call of a `.ctask` action, predicate, fact or extern, or of a built-in.
fn ctask_signature(a: &Analysis, name: &str) -> Option<Signature> {
    let ix = &a.names;
    let def = [
        DefKind::Action,
        DefKind::Predicate,
        DefKind::Fact,
        DefKind::Extern,
    ]
    .iter()
    .find_map(|k| ix.global(name, *k));
    let (label, doc) = match def {
        Some(d) => (ix.def(d).signature.clone(), None),
        None => {
            let b = crate::builtins::find(name)?;
            (b.signature, Some(b.doc.to_string()))
        }
    };
    let params = split_params(&label)?;
    Some((label, params, doc))
}

/// A call `domain.pred(…)` of a PDDL predicate: its signature `(pred ?x - t ?y - u)`, one
/// parameter per variable.
fn pddl_signature(a: &Analysis, domain: &str, name: &str) -> Option<Signature> {
    let ix = &a.names;
    let d = ix.global(domain, DefKind::Domain)?;
    let p = ix
        .domain_members(d)
        .find(|m| ix.def(*m).kind == DefKind::PddlPredicate && ix.def(*m).name == name)?;
    let label = ix.def(p).signature.clone();
    let end = label.rfind(')').unwrap_or(label.len());
    let starts: Vec<usize> = label.match_indices('?').map(|(i, _)| i).collect();
    let params = starts
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            let e = starts.get(k + 1).copied().unwrap_or(end);
            (s, s + label[s..e].trim_end().len())
        })
        .collect();
    Some((label, params, None))
}

/// The byte ranges of the parameters between the first `(` of `label` and its last `)`.
fn split_params(label: &str) -> Option<Vec<(usize, usize)>> {
    let open = label.find('(')?;
    let close = label.rfind(')')?;
    if close <= open + 1 {
        return Some(Vec::new());
    }
    let mut out = Vec::new();
    let mut start = open + 1;
    let mut depth = 0i32;
    for (i, c) in label[open + 1..close].char_indices() {
        let i = open + 1 + i;
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(trimmed(label, start, i));
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(trimmed(label, start, close));
    Some(out)
}

fn trimmed(label: &str, s: usize, e: usize) -> (usize, usize) {
    let part = &label[s..e];
    let lead = part.len() - part.trim_start().len();
    (s + lead, s + part.trim_end().len())
}

/// The name of a parameter as the label writes it (`o: object`, `approach?: …`).
fn param_name(p: &str) -> &str {
    let end = p.find([':', '?']).unwrap_or(p.len());
    p[..end].trim()
}
