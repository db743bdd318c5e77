//! Hover: what the name under the cursor is.

use ctask_syntax::Span;

use crate::analysis::Analysis;
use ctask_check::ctask::names::DefKind;

/// What a hover shows, as data; the editor server renders it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hover {
    /// The name the hover is about.
    pub span: Span,
    /// "action", "PDDL predicate", "file", …
    pub kind: &'static str,
    /// The definition's one-line signature (or the file's path).
    pub signature: String,
    /// Further lines: where it is defined, its arity, its binding.
    pub notes: Vec<String>,
    /// The comment block right above the definition (`//` lines in `.ctask`, `;` lines in
    /// PDDL), without its markers.
    pub doc: Option<String>,
}

/// The hover at byte `offset` of the analysed file.
pub fn hover(a: &Analysis, offset: usize) -> Option<Hover> {
    let ix = &a.names;
    if let Some(l) = ix
        .file_links
        .iter()
        .find(|l| l.span.start as usize <= offset && offset <= l.span.end as usize)
    {
        return Some(Hover {
            span: l.span,
            kind: "file",
            signature: l.target.clone(),
            notes: Vec::new(),
            doc: None,
        });
    }
    let Some(occ) = ix.occurrence_at(crate::MAIN, offset) else {
        return builtin_hover(a, offset);
    };
    let def = ix.def(occ.def);
    let mut notes = Vec::new();
    if let Some(p) = def.parent {
        let p = ix.def(p);
        notes.push(format!("in {} `{}`", p.kind.describe(), p.name));
    }
    if def.span.file != crate::MAIN {
        notes.push(format!("defined in {}", a.sources.get(def.span.file).path));
    }
    match def.kind {
        DefKind::PddlPredicate | DefKind::PddlAction => {
            if let Some(n) = def.arity {
                notes.push(format!("arity {n}"));
            }
            match &def.binding {
                Some(b) => notes.push(format!("bound by `{b}`")),
                None => notes.push("not bound in this file".to_string()),
            }
        }
        DefKind::Domain => {
            let members: Vec<_> = ix.domain_members(occ.def).collect();
            let count = |k: DefKind| members.iter().filter(|m| ix.def(**m).kind == k).count();
            notes.push(format!(
                "{} types, {} predicates, {} actions",
                count(DefKind::PddlType),
                count(DefKind::PddlPredicate),
                count(DefKind::PddlAction)
            ));
        }
        _ => {}
    }
    Some(Hover {
        span: occ.span,
        kind: def.kind.describe(),
        signature: def.signature.clone(),
        notes,
        doc: doc_comment(a, def.span, def.kind.is_pddl()),
    })
}

/// The comment lines directly above the line where `span` starts, markers and one space
/// after them removed; a blank line ends the block. A definition that does not start its
/// line (a PDDL predicate after another) has none: the comment above is about the line.
fn doc_comment(a: &Analysis, span: Span, pddl: bool) -> Option<String> {
    let text = &a.sources.get(span.file).text;
    let start = (span.start as usize).min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    if !text[line_start..start].trim().is_empty() {
        return None;
    }
    let marker = if pddl { ";" } else { "//" };
    let mut lines = Vec::new();
    let mut end = line_start;
    // A long run of comments is still one block; the cap keeps a hover short.
    while end > 0 && lines.len() < 64 {
        let prev_start = text[..end - 1].rfind('\n').map_or(0, |i| i + 1);
        let line = text[prev_start..end - 1].trim();
        let Some(body) = line.strip_prefix(marker) else {
            break;
        };
        let body = body.trim_start_matches(marker.as_bytes()[0] as char);
        lines.push(
            body.strip_prefix(' ')
                .unwrap_or(body)
                .trim_end()
                .to_string(),
        );
        end = prev_start;
    }
    if lines.is_empty() {
        return None;
    }
    lines.reverse();
    Some(lines.join("\n"))
}

/// A hover on a built-in name, which has no definition in the index.
fn builtin_hover(a: &Analysis, offset: usize) -> Option<Hover> {
    let text = &a.sources.get(crate::MAIN).text;
    let t = ctask_syntax::ctask::tokenize(crate::MAIN, text)
        .into_iter()
        .find(|t| t.span.start as usize <= offset && offset <= t.span.end as usize)?;
    if t.kind != ctask_syntax::ctask::TokenKind::Ident {
        return None;
    }
    let b = crate::builtins::find(text.get(t.span.range())?)?;
    Some(Hover {
        span: t.span,
        kind: b.kind,
        signature: b.signature,
        notes: vec![b.doc.to_string()],
        doc: None,
    })
}
