//! Document symbols: the outline of the analysed file.

use ctask_syntax::Span;

use crate::analysis::{Analysis, MAIN};
use ctask_check::ctask::names::{DefId, DefKind};

/// One entry of the outline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Symbol {
    pub name: String,
    pub kind: DefKind,
    pub detail: String,
    /// The whole definition.
    pub span: Span,
    /// Its name.
    pub name_span: Span,
    pub children: Vec<Symbol>,
}

/// The definitions of the analysed file as a tree (robots hold their chains, worlds their
/// entities, domains their PDDL types, predicates and actions), in source order.
pub fn document_symbols(a: &Analysis) -> Vec<Symbol> {
    let ix = &a.names;
    let shown = |d: DefId| {
        let def = ix.def(d);
        def.span.file == MAIN && !def.kind.is_local() && def.kind != DefKind::Class
    };
    let mut children: Vec<Vec<DefId>> = vec![Vec::new(); ix.defs.len()];
    let mut roots = Vec::new();
    for i in 0..ix.defs.len() {
        let d = DefId::from_idx(i);
        if !shown(d) {
            continue;
        }
        match ix.def(d).parent {
            Some(p) if shown(p) => children[p.idx()].push(d),
            _ => roots.push(d),
        }
    }
    fn build(a: &Analysis, d: DefId, children: &[Vec<DefId>], depth: usize) -> Symbol {
        let def = a.names.def(d);
        let mut kids: Vec<Symbol> = if depth < 8 {
            children[d.idx()]
                .iter()
                .map(|c| build(a, *c, children, depth + 1))
                .collect()
        } else {
            Vec::new()
        };
        kids.sort_by_key(|s| s.span.start);
        Symbol {
            name: def.name.clone(),
            kind: def.kind,
            detail: def.signature.clone(),
            // A name always lies within what it names; PDDL names of an inline domain lie
            // within the domain item, so the invariant holds for the tree too.
            span: def.span.join(def.name_span),
            name_span: def.name_span,
            children: kids,
        }
    }
    let mut out: Vec<Symbol> = roots.iter().map(|d| build(a, *d, &children, 0)).collect();
    out.sort_by_key(|s| s.span.start);
    out
}
