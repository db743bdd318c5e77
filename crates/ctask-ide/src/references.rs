//! Find references and document highlights: every occurrence of the name under the cursor,
//! as the checker's table of names records it (in the analysed file and in every file it
//! reads, PDDL domains, bindings and plan goals included).

use ctask_syntax::Span;

use crate::analysis::{Analysis, MAIN};
use ctask_check::ctask::names::{DefId, DefKind};

/// A definition named independently of one analysis: the file it is in and the span of its
/// name. Another analysis that reads the same file finds the same definition by it (the
/// editor asks every open file that imports the definition's file).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct DefKey {
    pub path: String,
    pub start: u32,
    pub end: u32,
}

/// One occurrence of a name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reference {
    pub span: Span,
    /// True where the name is defined.
    pub is_def: bool,
}

/// The definition the name at byte `offset` of the analysed file refers to. A binding's
/// domain name is also the binding's own symbol; the domain is what it refers to.
pub fn def_at(a: &Analysis, offset: usize) -> Option<DefId> {
    let occ = a.names.occurrence_at(MAIN, offset)?;
    if a.names.def(occ.def).kind != DefKind::Binding {
        return Some(occ.def);
    }
    a.names
        .occurrences_in(MAIN)
        .iter()
        .find(|o| o.span == occ.span && a.names.def(o.def).kind != DefKind::Binding)
        .map(|o| o.def)
}

/// The key of a definition of this analysis.
pub fn def_key(a: &Analysis, def: DefId) -> DefKey {
    let s = a.names.def(def).name_span;
    DefKey {
        path: a.sources.get(s.file).path.clone(),
        start: s.start,
        end: s.end,
    }
}

/// The definition of this analysis with that key, if it read the key's file as it was.
pub fn find_def(a: &Analysis, key: &DefKey) -> Option<DefId> {
    let (file, _) = a.sources.files().find(|(_, f)| f.path == key.path)?;
    let occ = a.names.occurrences_in(file);
    let i = occ.partition_point(|o| o.span.start < key.start);
    occ[i..]
        .iter()
        .take_while(|o| o.span.start == key.start)
        .find(|o| o.is_def && o.span.end == key.end && a.names.def(o.def).kind != DefKind::Binding)
        .map(|o| o.def)
}

/// Every occurrence of `def` in every file of the analysis, in file and source order.
pub fn occurrences_of(a: &Analysis, def: DefId) -> Vec<Reference> {
    a.names
        .occurrences
        .iter()
        .filter(|o| o.def == def)
        .map(|o| Reference {
            span: o.span,
            is_def: o.is_def,
        })
        .collect()
}

/// The references to the name at byte `offset` of the analysed file, in every file of the
/// analysis; the definition itself only when `include_declaration`.
pub fn references(a: &Analysis, offset: usize, include_declaration: bool) -> Vec<Reference> {
    let Some(def) = def_at(a, offset) else {
        return Vec::new();
    };
    occurrences_of(a, def)
        .into_iter()
        .filter(|r| include_declaration || !r.is_def)
        .collect()
}

/// The occurrences in the analysed file of the name at byte `offset`, its definition
/// included when it is in this file.
pub fn highlights(a: &Analysis, offset: usize) -> Vec<Reference> {
    let Some(def) = def_at(a, offset) else {
        return Vec::new();
    };
    occurrences_of(a, def)
        .into_iter()
        .filter(|r| r.span.file == MAIN)
        .collect()
}
