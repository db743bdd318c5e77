//! Rename: every occurrence of a definition, in every file the analysis read, gets the new
//! name; a name that is not a name, a keyword or built-in, or a name that another
//! definition would then share (so that some use would mean something else) is refused.

use ctask_syntax::Span;

use crate::analysis::{Analysis, MAIN};
use crate::references::{def_at, occurrences_of};
use ctask_check::ctask::names::{DefId, DefKind};

/// The name at byte `offset` of the analysed file, when it can be renamed: its span there.
pub fn prepare_rename(a: &Analysis, offset: usize) -> Result<Span, String> {
    let def = def_at(a, offset).ok_or("no name that this file defines or imports is here")?;
    renamable(a, def)?;
    let occ = a
        .names
        .occurrence_at(MAIN, offset)
        .expect("`def_at` found an occurrence here");
    Ok(occ.span)
}

/// The spans to replace with `new_name` to rename the name at byte `offset`, in every
/// file of the analysis.
pub fn rename(a: &Analysis, offset: usize, new_name: &str) -> Result<Vec<Span>, String> {
    let def = def_at(a, offset).ok_or("no name that this file defines or imports is here")?;
    rename_def(a, def, new_name)
}

/// The spans to replace with `new_name` to rename `def`, in every file of the analysis.
pub fn rename_def(a: &Analysis, def: DefId, new_name: &str) -> Result<Vec<Span>, String> {
    renamable(a, def)?;
    let d = a.names.def(def);
    valid_name(d.kind, new_name)?;
    if same_name(d.kind, &d.name, new_name) {
        // Nothing changes (but the case of PDDL names, which is the user's to choose).
        if d.name == new_name {
            return Ok(Vec::new());
        }
    } else if let Some(why) = clash(a, def, new_name) {
        return Err(why);
    }
    let mut spans: Vec<Span> = occurrences_of(a, def).into_iter().map(|r| r.span).collect();
    spans.sort_by_key(|s| (s.file, s.start, s.end));
    spans.dedup();
    Ok(spans)
}

/// Why `def` cannot be renamed at all.
fn renamable(a: &Analysis, def: DefId) -> Result<(), String> {
    let d = a.names.def(def);
    match d.kind {
        DefKind::Binding => return Err("a binding is named by its domain".into()),
        DefKind::Base => return Err("`base` is the keyword that names a planar base".into()),
        _ => {}
    }
    // Every occurrence must spell the name, or replacing it would change other text.
    for r in occurrences_of(a, def) {
        let text = &a.sources.get(r.span.file).text;
        if !text
            .get(r.span.range())
            .is_some_and(|t| same_name(d.kind, t, &d.name))
        {
            return Err(format!(
                "`{}` is not written as its name everywhere",
                d.name
            ));
        }
    }
    Ok(())
}

/// PDDL names are case-insensitive; `.ctask` names are not.
fn same_name(k: DefKind, x: &str, y: &str) -> bool {
    if k.is_pddl() {
        x.eq_ignore_ascii_case(y)
    } else {
        x == y
    }
}

/// A name as the `.ctask` lexer reads one: letters, digits and `_`, with `-` between them.
fn is_ident(s: &str) -> bool {
    let b = s.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    !b.is_empty()
        && (b[0].is_ascii_alphabetic() || b[0] == b'_')
        && b.iter().all(|&c| word(c) || c == b'-')
        && !b.windows(2).any(|w| w[0] == b'-' && !word(w[1]))
        && b[b.len() - 1] != b'-'
}

/// Why `name` cannot be the name of a definition of kind `k`. PDDL names bound in `.ctask`
/// must be `.ctask` names too, so one rule serves both (PDDL variables start with `?`).
fn valid_name(k: DefKind, name: &str) -> Result<(), String> {
    let word = if k == DefKind::PddlVariable {
        name.strip_prefix('?')
            .ok_or_else(|| format!("a PDDL variable starts with `?`, and `{name}` does not"))?
    } else {
        name
    };
    if !is_ident(word) {
        return Err(format!("`{name}` is not a name"));
    }
    let lower = word.to_ascii_lowercase();
    if crate::keywords::is_keyword(word) || crate::keywords::PDDL_WORDS.contains(&lower.as_str()) {
        return Err(format!("`{name}` is a keyword"));
    }
    if k != DefKind::PddlVariable && crate::builtins::find(word).is_some() {
        return Err(format!("`{name}` is the name of a built-in"));
    }
    Ok(())
}

/// Why renaming `def` to `new` would change what some name means: another definition of
/// that name that a use of either could then mean.
fn clash(a: &Analysis, def: DefId, new: &str) -> Option<String> {
    let ix = &a.names;
    let d = ix.def(def);
    let at = |o: DefId| {
        let s = ix.def(o).name_span;
        let f = a.sources.get(s.file);
        format!("{}:{}", f.path, f.position(s.start as usize).line + 1)
    };
    let taken = |o: DefId| {
        let e = ix.def(o);
        Some(format!(
            "`{new}` is already the name of the {} `{}` ({})",
            e.kind.describe(),
            e.name,
            at(o)
        ))
    };
    // The scopes a local definition belongs to.
    let scopes_of = |x: DefId| -> Vec<Span> {
        ix.scopes
            .iter()
            .filter(|s| s.defs.contains(&x))
            .map(|s| s.span)
            .collect()
    };
    let nested = |p: Span, q: Span| {
        p.file == q.file
            && ((p.start <= q.start && q.end <= p.end) || (q.start <= p.start && p.end <= q.end))
    };
    let mine = if d.kind.is_local() {
        scopes_of(def)
    } else {
        Vec::new()
    };
    for (i, e) in ix.defs.iter().enumerate() {
        let other = DefId::from_idx(i);
        if other == def || !same_name(d.kind, &e.name, new) || e.kind == DefKind::Binding {
            continue;
        }
        let clashes = if d.kind.is_pddl() && d.kind != DefKind::PddlVariable {
            // Members of one domain share its namespace; other domains are theirs.
            e.kind.is_pddl() && e.kind != DefKind::PddlVariable && e.parent == d.parent
        } else if d.kind.is_local() {
            // Locals of one scope, or of scopes inside each other, would meet.
            e.kind.is_local()
                && scopes_of(other)
                    .iter()
                    .any(|s| mine.iter().any(|m| nested(*m, *s)))
        } else {
            // Top-level items, robot parts and world entities share the global names.
            !e.kind.is_pddl() && !e.kind.is_local()
        };
        if clashes {
            return taken(other);
        }
    }
    // A use of a global of the new name inside the local's scope would come to mean the
    // local.
    if d.kind.is_local() {
        for o in &ix.occurrences {
            let e = ix.def(o.def);
            if !o.is_def
                && o.def != def
                && same_name(d.kind, &e.name, new)
                && mine.iter().any(|m| nested(*m, o.span))
            {
                return taken(o.def);
            }
        }
    } else {
        // A use of the global inside the scope of a local of the new name would come to
        // mean the local.
        for r in occurrences_of(a, def) {
            if r.is_def {
                continue;
            }
            if let Some(l) = ix
                .locals_at(r.span.file, r.span.start as usize)
                .into_iter()
                .find(|l| same_name(d.kind, &ix.def(*l).name, new))
            {
                return Some(format!(
                    "a use of `{}` ({}) would then mean the {} `{new}`",
                    d.name,
                    {
                        let f = a.sources.get(r.span.file);
                        format!("{}:{}", f.path, f.position(r.span.start as usize).line + 1)
                    },
                    ix.def(l).kind.describe()
                ));
            }
        }
    }
    None
}
