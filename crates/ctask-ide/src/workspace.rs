//! Workspace symbols: the named definitions of every file an analysis read (the analysed
//! file and what it imports, PDDL files included) whose name matches a query.

use ctask_syntax::Span;

use crate::analysis::Analysis;
use ctask_check::ctask::names::DefKind;

/// One definition of the workspace.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WorkspaceSymbol {
    pub name: String,
    pub kind: DefKind,
    /// The path of the file it is in.
    pub path: String,
    /// The whole definition.
    pub span: Span,
    /// The name of the enclosing definition (a robot for its chains, a domain for its
    /// predicates).
    pub container: Option<String>,
}

/// Whether `name` matches `query`: the query's characters appear in the name in order,
/// without regard to case (as editors filter), and the empty query matches everything.
pub fn matches(name: &str, query: &str) -> bool {
    let mut q = query.chars().flat_map(char::to_lowercase).peekable();
    for c in name.chars().flat_map(char::to_lowercase) {
        if q.peek() == Some(&c) {
            q.next();
        }
    }
    q.peek().is_none()
}

/// The definitions of the analysis that match `query`, at most `limit`, in file and source
/// order; parameters and other local names are not workspace symbols.
pub fn workspace_symbols(a: &Analysis, query: &str, limit: usize) -> Vec<WorkspaceSymbol> {
    let ix = &a.names;
    let mut out = Vec::new();
    for d in ix.all_globals() {
        let def = ix.def(d);
        if def.kind == DefKind::Class || !matches(&def.name, query) {
            continue;
        }
        out.push(WorkspaceSymbol {
            name: def.name.clone(),
            kind: def.kind,
            path: a.sources.get(def.name_span.file).path.clone(),
            span: def.span.join(def.name_span),
            container: def.parent.map(|p| ix.def(p).name.clone()),
        });
        if out.len() >= limit {
            break;
        }
    }
    out.sort_by_key(|s| (s.span.file, s.span.start));
    out
}
