//! One analysed file: sources, syntax trees, diagnostics and the index, computed together
//! from a snapshot of the text. Every editor query is a function of an [`Analysis`].

use ctask_check::ctask::{SourceLoader, join_relative};
use ctask_check::model::Model;
use ctask_syntax::ctask::ast::{self, DomainSource, ItemKind, Module};
use ctask_syntax::pddl::PddlItem;
use ctask_syntax::{Diagnostic, FileId, SourceMap};

use crate::index::{self, DomainSourceTree, FileLink, Index};

/// The analysed file is always the first file of [`Analysis::sources`].
pub const MAIN: FileId = FileId(0);

/// Imports deeper than this are not followed (a cycle or a very deep chain is not worth
/// the editor's time; the checker reports real problems with imports).
const MAX_IMPORT_DEPTH: usize = 8;
/// At most this many files are loaded besides the analysed one.
const MAX_LOADED_FILES: usize = 64;

/// A PDDL domain item with the PDDL it holds (inline or from its file).
#[derive(Clone, Debug)]
pub struct DomainTree {
    pub domain: ast::Domain,
    pub items: Vec<PddlItem>,
}

/// Everything the editor knows about one version of one file.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The analysed file ([`MAIN`]) and the files it reaches.
    pub sources: SourceMap,
    pub module: Module,
    /// Modules of imported `.ctask` files.
    pub imported: Vec<Module>,
    pub domains: Vec<DomainTree>,
    /// The diagnostics of `ctask check` on this file (in the analysed file and in the files
    /// it reaches), in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// The checked model (complete only when `diagnostics` has no error).
    pub model: Model,
    pub index: Index,
}

/// The result of `ctask check` on one text: the first half of an analysis, and all the
/// editor needs for diagnostics.
#[derive(Debug)]
pub struct Checked {
    /// The checked file ([`MAIN`]) and the files it reaches.
    pub sources: SourceMap,
    /// In the order `ctask check` reports them.
    pub diagnostics: Vec<Diagnostic>,
    pub model: Model,
    /// The checked file's syntax tree, as the checker parsed it.
    pub module: Module,
}

/// Checks `text` as the `.ctask` file at `path`: exactly the diagnostics of `ctask check`.
pub fn check(path: &str, text: &str, loader: &mut dyn SourceLoader) -> Checked {
    check_cancellable(path, text, loader, &|| false)
        .expect("a check that is never cancelled has a result")
}

/// Like [`check`], but gives up (`None`) once `cancel` says so: it is polled as the check
/// goes, from several threads while parsing.
pub fn check_cancellable(
    path: &str,
    text: &str,
    loader: &mut dyn SourceLoader,
    cancel: ctask_syntax::ctask::Cancel<'_>,
) -> Option<Checked> {
    let mut sources = SourceMap::new();
    let checked =
        ctask_check::ctask::check_cancellable(&mut sources, path, text.as_bytes(), loader, cancel)?;
    let mut diagnostics = checked.diagnostics;
    // `ctask check` reports in this order too.
    diagnostics.sort_by_key(|d| (d.span.file, d.span.start));
    // The checker parsed the file (unless it refused it, e.g. as too large, when there is
    // nothing to index).
    let module = checked
        .modules
        .into_iter()
        .find(|(f, _)| *f == MAIN)
        .map(|(_, m)| m)
        .unwrap_or_default();
    Some(Checked {
        sources,
        diagnostics,
        model: checked.model,
        module,
    })
}

/// Analyses `text` as the `.ctask` file at `path`: the checker's diagnostics, then the
/// index for the editor's queries, built from the checker's syntax tree.
pub fn analyze(path: &str, text: &str, loader: &mut dyn SourceLoader) -> Analysis {
    index(check(path, text, loader), loader)
}

/// Completes an analysis from the checker's result: loads what the file imports (through
/// `loader`) and builds the index.
pub fn index(checked: Checked, loader: &mut dyn SourceLoader) -> Analysis {
    let Checked {
        mut sources,
        diagnostics,
        model,
        module,
    } = checked;
    let path = sources.get(MAIN).path.clone();
    let mut links = Vec::new();
    let mut imported = Vec::new();
    let mut seen = vec![path];
    load_imports(
        &mut sources,
        loader,
        MAIN,
        &module,
        0,
        &mut imported,
        &mut seen,
        &mut links,
    );
    file_links(&sources, MAIN, &module, &mut links);

    let mut domains = Vec::new();
    for (fid, m) in std::iter::once((MAIN, &module))
        .chain(imported.iter().map(|(f, m): &(FileId, Module)| (*f, m)))
    {
        for item in &m.items {
            let ItemKind::Domain(d) = &item.kind else {
                continue;
            };
            let items = match &d.source {
                DomainSource::Inline(span) => {
                    let text = &sources.get(fid).text;
                    ctask_syntax::pddl::parse_pddl(fid, text, span.range()).0
                }
                DomainSource::File(s) => {
                    let importer = sources.get(fid).path.clone();
                    match loader.load(&importer, &s.value) {
                        Ok((target, bytes)) if sources.files().count() <= MAX_LOADED_FILES => {
                            let (id, _) = sources.add_bytes(target, &bytes);
                            let text = &sources.get(id).text;
                            ctask_syntax::pddl::parse_pddl(id, text, 0..text.len()).0
                        }
                        _ => Vec::new(),
                    }
                }
            };
            domains.push(DomainTree {
                domain: d.clone(),
                items,
            });
        }
    }

    let imported_modules: Vec<&Module> = imported.iter().map(|(_, m)| m).collect();
    let trees: Vec<DomainSourceTree<'_>> = domains
        .iter()
        .map(|d| DomainSourceTree {
            domain: &d.domain,
            items: &d.items,
        })
        .collect();
    let index = index::build(&sources, &module, &imported_modules, &trees, links);
    drop(trees);
    Analysis {
        sources,
        module,
        imported: imported.into_iter().map(|(_, m)| m).collect(),
        domains,
        diagnostics,
        model,
        index,
    }
}

#[allow(clippy::too_many_arguments)]
fn load_imports(
    sources: &mut SourceMap,
    loader: &mut dyn SourceLoader,
    file: FileId,
    module: &Module,
    depth: usize,
    out: &mut Vec<(FileId, Module)>,
    seen: &mut Vec<String>,
    links: &mut Vec<FileLink>,
) {
    for item in &module.items {
        let ItemKind::Import(s) = &item.kind else {
            continue;
        };
        let importer = sources.get(file).path.clone();
        let written = join_relative(&importer, &s.value);
        if depth >= MAX_IMPORT_DEPTH
            || seen.contains(&written)
            || sources.files().count() > MAX_LOADED_FILES
        {
            continue;
        }
        seen.push(written.clone());
        let Ok((target, bytes)) = loader.load(&importer, &s.value) else {
            if file == MAIN {
                links.push(FileLink {
                    span: s.span,
                    target: written,
                });
            }
            continue;
        };
        if file == MAIN {
            links.push(FileLink {
                span: s.span,
                target: target.clone(),
            });
        }
        let (id, _) = sources.add_bytes(target, &bytes);
        let (m, _) = ctask_syntax::ctask::parse(id, &sources.get(id).text);
        load_imports(sources, loader, id, &m, depth + 1, out, seen, links);
        out.push((id, m));
    }
}

/// Strings of the analysed file that name other files besides imports: URDF robots and
/// PDDL domain files.
fn file_links(sources: &SourceMap, file: FileId, module: &Module, links: &mut Vec<FileLink>) {
    let importer = &sources.get(file).path;
    for item in &module.items {
        let s = match &item.kind {
            ItemKind::Robot(r) => r.urdf.as_ref(),
            ItemKind::Domain(d) => match &d.source {
                DomainSource::File(s) => Some(s),
                DomainSource::Inline(_) => None,
            },
            _ => None,
        };
        if let Some(s) = s {
            links.push(FileLink {
                span: s.span,
                target: join_relative(importer, &s.value),
            });
        }
    }
}
