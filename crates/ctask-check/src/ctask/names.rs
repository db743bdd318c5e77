//! The definitions and references of one analysed file, built from the syntax trees.
//!
//! Every editor feature reads this table: hover and go-to-definition look up the occurrence
//! under the cursor, document symbols list the definitions of the file, completion lists
//! the names in scope, and semantic tokens colour names by what they refer to. The resolver
//! here is an editor's resolver: it finds the definition a name most plausibly means and
//! reports nothing (the checker does that). Names it cannot resolve (built-ins, names of a
//! URDF file) simply get no occurrence.

use rustc_hash::FxHashMap;

use ctask_syntax::ctask::ast::{self, CondKind, ExprKind, ItemKind};
use ctask_syntax::pddl::ast as pddl;
use ctask_syntax::{FileId, SourceMap, Span};

/// A definition in [`Index::defs`].
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct DefId(pub u32);

impl DefId {
    pub fn idx(self) -> usize {
        self.0 as usize
    }
}

/// What a name defines.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum DefKind {
    Robot,
    World,
    Domain,
    /// A `bind DOMAIN { … }` block (a symbol, not a name: it is never a resolution target).
    Binding,
    Action,
    Task,
    Predicate,
    Fact,
    Extern,
    Param,
    /// A placeholder of a binding entry (`x` in `predicate on(x, y) = …`).
    Placeholder,
    Base,
    Chain,
    Joint,
    Hand,
    Group,
    Config,
    Surface,
    Obstacle,
    Object,
    Region,
    /// A class tag (`as glass`): the first tag defines it.
    Class,
    State,
    PddlType,
    PddlPredicate,
    PddlAction,
    PddlConstant,
    PddlObject,
    PddlVariable,
}

impl DefKind {
    /// The word a hover or a symbol list shows for this kind.
    pub fn describe(self) -> &'static str {
        use DefKind::*;
        match self {
            Robot => "robot",
            World => "world",
            Domain => "PDDL domain",
            Binding => "binding",
            Action => "action",
            Task => "task",
            Predicate => "predicate",
            Fact => "fact",
            Extern => "extern",
            Param => "parameter",
            Placeholder => "binding placeholder",
            Base => "planar base",
            Chain => "chain",
            Joint => "joint",
            Hand => "hand",
            Group => "joint group",
            Config => "configuration",
            Surface => "surface",
            Obstacle => "obstacle",
            Object => "object",
            Region => "region",
            Class => "class",
            State => "automaton state",
            PddlType => "PDDL type",
            PddlPredicate => "PDDL predicate",
            PddlAction => "PDDL action",
            PddlConstant => "PDDL constant",
            PddlObject => "PDDL object",
            PddlVariable => "PDDL variable",
        }
    }

    /// Kinds whose definitions are local to a scope (parameters and the like).
    pub fn is_local(self) -> bool {
        matches!(
            self,
            DefKind::Param | DefKind::Placeholder | DefKind::PddlVariable | DefKind::State
        )
    }

    fn entity(k: ast::EntityKind) -> DefKind {
        match k {
            ast::EntityKind::Surface => DefKind::Surface,
            ast::EntityKind::Obstacle => DefKind::Obstacle,
            ast::EntityKind::Object => DefKind::Object,
            ast::EntityKind::Region => DefKind::Region,
        }
    }
}

/// One definition.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Def {
    pub name: String,
    pub kind: DefKind,
    /// The name where it is defined.
    pub name_span: Span,
    /// The whole definition.
    pub span: Span,
    /// A one-line signature: `action grasp(o: object)`, `(on ?x - block ?y - object)`.
    pub signature: String,
    /// The enclosing definition (a robot for its chains, a domain for its predicates).
    pub parent: Option<DefId>,
    /// For PDDL predicates and actions: the binding entry that gives them meaning.
    pub binding: Option<String>,
    /// For a PDDL predicate: how many arguments it takes.
    pub arity: Option<usize>,
}

/// A name that refers to a definition.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Occurrence {
    pub span: Span,
    pub def: DefId,
    /// True at the definition itself.
    pub is_def: bool,
}

/// A region of the file with the local names visible in it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scope {
    pub span: Span,
    pub defs: Vec<DefId>,
}

/// A string naming another file (`import "…"`, `urdf "…"`, `pddl file "…"`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileLink {
    pub span: Span,
    /// The path as resolved by the loader (or as written when it could not be resolved).
    pub target: String,
}

/// Text holding PDDL of one domain: an inline block or the goal of a `plan` expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PddlRegion {
    pub span: Span,
    pub domain: Option<DefId>,
}

/// The table of definitions and occurrences of one file.
#[derive(Clone, Debug, Default)]
pub struct Index {
    pub defs: Vec<Def>,
    /// Occurrences in the analysed file, sorted by start.
    pub occurrences: Vec<Occurrence>,
    pub scopes: Vec<Scope>,
    pub file_links: Vec<FileLink>,
    pub pddl_regions: Vec<PddlRegion>,
    /// Global (non-local) definitions by name.
    globals: FxHashMap<String, Vec<DefId>>,
    /// Definitions of each domain by lower-cased name.
    members: FxHashMap<(DefId, String), Vec<DefId>>,
}

impl Index {
    pub fn def(&self, id: DefId) -> &Def {
        &self.defs[id.idx()]
    }

    /// The occurrence whose span contains `offset` (a cursor just after a name counts).
    pub fn occurrence_at(&self, offset: usize) -> Option<&Occurrence> {
        let o = offset as u32;
        let i = self.occurrences.partition_point(|x| x.span.start <= o);
        // The candidates are the occurrences starting at or before the cursor; prefer one
        // that contains it strictly, then one that ends right at it.
        let mut best: Option<&Occurrence> = None;
        for x in self.occurrences[..i].iter().rev().take(4) {
            if x.span.start <= o && o < x.span.end {
                return Some(x);
            }
            if x.span.end == o && best.is_none() {
                best = Some(x);
            }
        }
        best
    }

    /// Global definitions with this name.
    pub fn globals(&self, name: &str) -> &[DefId] {
        self.globals.get(name).map_or(&[], Vec::as_slice)
    }

    /// Every global definition (for completion).
    pub fn all_globals(&self) -> impl Iterator<Item = DefId> + '_ {
        self.defs
            .iter()
            .enumerate()
            .filter(|(_, d)| !d.kind.is_local() && d.kind != DefKind::Binding)
            .map(|(i, _)| DefId(i as u32))
    }

    /// The definitions of a domain (predicates, types, actions, constants).
    pub fn domain_members(&self, domain: DefId) -> impl Iterator<Item = DefId> + '_ {
        self.defs
            .iter()
            .enumerate()
            .filter(move |(_, d)| d.parent == Some(domain) && !d.kind.is_local())
            .map(|(i, _)| DefId(i as u32))
    }

    /// The local definitions visible at `offset`, innermost scope first.
    pub fn locals_at(&self, offset: usize) -> Vec<DefId> {
        let o = offset as u32;
        let mut scopes: Vec<&Scope> = self
            .scopes
            .iter()
            .filter(|s| s.span.start <= o && o <= s.span.end)
            .collect();
        scopes.sort_by_key(|s| std::cmp::Reverse(s.span.start));
        scopes.iter().flat_map(|s| s.defs.iter().copied()).collect()
    }

    /// The PDDL region containing `offset`, innermost (a goal inside nothing else) first.
    pub fn pddl_region_at(&self, offset: usize) -> Option<PddlRegion> {
        let o = offset as u32;
        self.pddl_regions
            .iter()
            .filter(|r| r.span.start <= o && o <= r.span.end)
            .min_by_key(|r| r.span.len())
            .copied()
    }

    fn add(&mut self, def: Def, global: bool) -> DefId {
        let id = DefId(self.defs.len() as u32);
        if global {
            self.globals.entry(def.name.clone()).or_default().push(id);
        }
        if let Some(p) = def.parent
            && self.defs[p.idx()].kind == DefKind::Domain
        {
            self.members
                .entry((p, def.name.to_ascii_lowercase()))
                .or_default()
                .push(id);
        }
        self.defs.push(def);
        id
    }

    fn member(&self, domain: DefId, name: &str, kind: DefKind) -> Option<DefId> {
        self.members
            .get(&(domain, name.to_ascii_lowercase()))?
            .iter()
            .copied()
            .find(|d| self.defs[d.idx()].kind == kind)
    }
}

/// A PDDL tree to index, and which domain definition it belongs to.
#[derive(Clone, Debug)]
pub struct DomainSourceTree<'a> {
    pub domain: &'a ast::Domain,
    pub items: &'a [pddl::PddlItem],
}

/// Builds the index of `main` (in file [`crate::MAIN`]); `imported` modules contribute their
/// definitions, and `domains` (one per domain item, in order, of `main` then of imported
/// modules) their PDDL. `file_links` are the resolved targets of the strings naming files.
pub(crate) fn build(
    sources: &SourceMap,
    main: &ast::Module,
    imported: &[&ast::Module],
    domains: &[DomainSourceTree<'_>],
    file_links: Vec<FileLink>,
) -> Index {
    let mut b = Builder {
        sources,
        ix: Index::default(),
        scopes: Vec::new(),
        domain_defs: FxHashMap::default(),
        main: FileId(0),
    };
    b.ix.file_links = file_links;
    // Definitions first, so that a use before its definition still resolves.
    for m in std::iter::once(main).chain(imported.iter().copied()) {
        for item in &m.items {
            b.define_item(item);
        }
    }
    for d in domains {
        b.define_pddl(d);
    }
    for item in &main.items {
        b.refs_item(item);
    }
    for d in domains {
        if d.domain.name.span.file == b.main || pddl_in_main(d) {
            b.refs_pddl(d);
        }
    }
    b.ix.occurrences.retain(|o| o.span.file == FileId(0));
    b.ix.occurrences.sort_by_key(|o| (o.span.start, o.span.end));
    b.ix.occurrences
        .dedup_by(|a, b| a.span == b.span && a.def == b.def);
    b.ix
}

fn pddl_in_main(d: &DomainSourceTree<'_>) -> bool {
    d.items.iter().any(|i| i.span().file == FileId(0))
}

/// Collapses whitespace runs and clips, for one-line signatures.
pub(crate) fn one_line(s: &str) -> String {
    const MAX: usize = 160;
    let mut out = String::new();
    for w in s.split_whitespace() {
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(w);
        if out.len() > MAX {
            let mut cut = MAX;
            while !out.is_char_boundary(cut) {
                cut -= 1;
            }
            out.truncate(cut);
            out.push('…');
            break;
        }
    }
    out
}

struct Builder<'a> {
    sources: &'a SourceMap,
    ix: Index,
    /// Local names, innermost last.
    scopes: Vec<Vec<(String, DefId)>>,
    /// The domain definition of each domain item, by the span of its name.
    domain_defs: FxHashMap<Span, DefId>,
    main: FileId,
}

/// Kinds a name in a value position may mean, in order of preference.
const VALUE_KINDS: &[DefKind] = &[
    DefKind::Object,
    DefKind::Surface,
    DefKind::Region,
    DefKind::Obstacle,
    DefKind::Class,
    DefKind::Config,
    DefKind::Hand,
    DefKind::Chain,
    DefKind::Group,
    DefKind::Base,
    DefKind::Joint,
    DefKind::Robot,
    DefKind::World,
];
const GROUP_KINDS: &[DefKind] = &[DefKind::Chain, DefKind::Group, DefKind::Base];
const ENTITY_KINDS: &[DefKind] = &[
    DefKind::Object,
    DefKind::Surface,
    DefKind::Region,
    DefKind::Obstacle,
];

impl<'a> Builder<'a> {
    fn text(&self, s: Span) -> &'a str {
        let t = &self.sources.get(s.file).text;
        t.get(s.range()).unwrap_or("")
    }

    fn def(
        &mut self,
        name: &str,
        kind: DefKind,
        name_span: Span,
        span: Span,
        signature: String,
        parent: Option<DefId>,
    ) -> DefId {
        let global = !kind.is_local() && kind != DefKind::Binding;
        let id = self.ix.add(
            Def {
                name: name.to_string(),
                kind,
                name_span,
                span,
                signature,
                parent,
                binding: None,
                arity: None,
            },
            global,
        );
        self.occ(name_span, id, true);
        id
    }

    fn occ(&mut self, span: Span, def: DefId, is_def: bool) {
        self.ix.occurrences.push(Occurrence { span, def, is_def });
    }

    fn local(&mut self, name: &str, kind: DefKind, span: Span, signature: String) -> DefId {
        let parent = None;
        let id = self.def(name, kind, span, span, signature, parent);
        if let Some(s) = self.scopes.last_mut() {
            s.push((name.to_string(), id));
        }
        id
    }

    fn push_scope(&mut self) {
        self.scopes.push(Vec::new());
    }

    fn pop_scope(&mut self, span: Span) {
        let defs = self.scopes.pop().unwrap_or_default();
        if !defs.is_empty() {
            self.ix.scopes.push(Scope {
                span,
                defs: defs.into_iter().map(|(_, d)| d).collect(),
            });
        }
    }

    fn lookup_local(&self, name: &str) -> Option<DefId> {
        self.scopes
            .iter()
            .rev()
            .flat_map(|s| s.iter().rev())
            .find(|(n, _)| n == name)
            .map(|(_, d)| *d)
    }

    /// Resolves a name: local names first, then globals of the preferred kinds in order,
    /// then any global of that name.
    fn resolve(&self, name: &str, prefer: &[DefKind]) -> Option<DefId> {
        if let Some(d) = self.lookup_local(name) {
            return Some(d);
        }
        let g = self.ix.globals(name);
        for k in prefer {
            if let Some(d) = g.iter().find(|d| self.ix.defs[d.idx()].kind == *k) {
                return Some(*d);
            }
        }
        g.first().copied()
    }

    fn use_name(&mut self, id: &ast::Ident, prefer: &[DefKind]) -> Option<DefId> {
        let d = self.resolve(&id.text, prefer)?;
        self.occ(id.span, d, false);
        Some(d)
    }

    /// A name that must be of one of these kinds (no fallback to other kinds).
    fn use_strict(&mut self, id: &ast::Ident, kinds: &[DefKind]) -> Option<DefId> {
        let d = self
            .lookup_local(&id.text)
            .filter(|d| kinds.contains(&self.ix.defs[d.idx()].kind))
            .or_else(|| {
                let g = self.ix.globals(&id.text);
                kinds
                    .iter()
                    .find_map(|k| g.iter().find(|d| self.ix.defs[d.idx()].kind == *k))
                    .copied()
            })?;
        self.occ(id.span, d, false);
        Some(d)
    }

    fn domain_of(&self, name: &str) -> Option<DefId> {
        self.ix
            .globals(name)
            .iter()
            .copied()
            .find(|d| self.ix.defs[d.idx()].kind == DefKind::Domain)
    }

    // ----- definitions -----

    fn define_item(&mut self, item: &ast::Item) {
        match &item.kind {
            ItemKind::Import(_) => {}
            ItemKind::Robot(r) => {
                let head = match &r.urdf {
                    Some(u) => format!("robot {} = urdf {:?}", r.name.text, u.value),
                    None => format!("robot {}", r.name.text),
                };
                let robot = self.def(
                    &r.name.text,
                    DefKind::Robot,
                    r.name.span,
                    item.span,
                    head,
                    None,
                );
                for p in &r.parts {
                    self.define_robot_part(robot, p);
                }
            }
            ItemKind::World(w) => {
                let world = self.def(
                    &w.name.text,
                    DefKind::World,
                    w.name.span,
                    item.span,
                    match &w.kind {
                        ast::WorldKind::Gates(..) => {
                            format!("world {} = gate_traversal", w.name.text)
                        }
                        ast::WorldKind::Scene(_) => format!("world {}", w.name.text),
                    },
                    None,
                );
                if let ast::WorldKind::Scene(parts) = &w.kind {
                    for p in parts {
                        if let ast::WorldPart::Entity(e) = p {
                            let sig = one_line(self.text(e.span));
                            self.def(
                                &e.name.text,
                                DefKind::entity(e.kind),
                                e.name.span,
                                e.span,
                                sig,
                                Some(world),
                            );
                            if let Some(c) = &e.class
                                && !self
                                    .ix
                                    .globals(&c.text)
                                    .iter()
                                    .any(|d| self.ix.defs[d.idx()].kind == DefKind::Class)
                            {
                                self.def(
                                    &c.text,
                                    DefKind::Class,
                                    c.span,
                                    c.span,
                                    format!("class {} (entities tagged `as {}`)", c.text, c.text),
                                    None,
                                );
                            }
                        }
                    }
                }
            }
            ItemKind::Domain(d) => {
                let sig = match &d.source {
                    ast::DomainSource::Inline(_) => {
                        format!("domain {} = pddl {{ … }}", d.name.text)
                    }
                    ast::DomainSource::File(f) => {
                        format!("domain {} = pddl file {:?}", d.name.text, f.value)
                    }
                };
                let id = self.def(
                    &d.name.text,
                    DefKind::Domain,
                    d.name.span,
                    item.span,
                    sig,
                    None,
                );
                self.domain_defs.insert(d.name.span, id);
            }
            ItemKind::Bind(b) => {
                self.def(
                    &b.domain.text,
                    DefKind::Binding,
                    b.domain.span,
                    item.span,
                    format!("bind {}", b.domain.text),
                    None,
                );
            }
            ItemKind::Predicate(p) => {
                let sig = format!("predicate {}({})", p.name.text, params_sig(&p.params));
                self.def(
                    &p.name.text,
                    DefKind::Predicate,
                    p.name.span,
                    item.span,
                    sig,
                    None,
                );
            }
            ItemKind::Fact(f) => {
                let sig = format!("fact {}({})", f.name.text, params_sig(&f.params));
                self.def(
                    &f.name.text,
                    DefKind::Fact,
                    f.name.span,
                    item.span,
                    sig,
                    None,
                );
            }
            ItemKind::Extern(e) => {
                let sig = match e.kind {
                    ast::ExternKind::Planner => format!("extern planner {}", e.name.text),
                    k => format!(
                        "extern {} {}({})",
                        k.as_str(),
                        e.name.text,
                        params_sig(&e.params)
                    ),
                };
                self.def(
                    &e.name.text,
                    DefKind::Extern,
                    e.name.span,
                    item.span,
                    sig,
                    None,
                );
            }
            ItemKind::Action(a) => {
                let sig = format!("action {}({})", a.name.text, params_sig(&a.params));
                self.def(
                    &a.name.text,
                    DefKind::Action,
                    a.name.span,
                    item.span,
                    sig,
                    None,
                );
            }
            ItemKind::Task(t) => {
                let sig = format!("task {} in {}", t.name.text, t.world.text);
                self.def(
                    &t.name.text,
                    DefKind::Task,
                    t.name.span,
                    item.span,
                    sig,
                    None,
                );
            }
        }
    }

    fn define_robot_part(&mut self, robot: DefId, p: &ast::RobotPart) {
        match p {
            ast::RobotPart::Base(_, span) => {
                // `base` is the keyword that starts the part; it is also the group's name.
                let name_span = Span::new(span.file, span.start as usize, span.start as usize + 4);
                let sig = one_line(self.text(*span));
                self.def("base", DefKind::Base, name_span, *span, sig, Some(robot));
            }
            ast::RobotPart::Chain(c) => {
                let sig = format!(
                    "chain {} from {} ({} joints)",
                    c.name.text,
                    c.from.text,
                    c.joints.len()
                );
                let chain = self.def(
                    &c.name.text,
                    DefKind::Chain,
                    c.name.span,
                    c.span,
                    sig,
                    Some(robot),
                );
                for j in &c.joints {
                    let sig = one_line(self.text(j.span));
                    self.def(
                        &j.name.text,
                        DefKind::Joint,
                        j.name.span,
                        j.span,
                        sig,
                        Some(chain),
                    );
                }
            }
            ast::RobotPart::Hand(h) => {
                let sig = one_line(self.text(h.span));
                self.def(
                    &h.name.text,
                    DefKind::Hand,
                    h.name.span,
                    h.span,
                    sig,
                    Some(robot),
                );
            }
            ast::RobotPart::Group(name, _, span) => {
                let sig = one_line(self.text(*span));
                self.def(
                    &name.text,
                    DefKind::Group,
                    name.span,
                    *span,
                    sig,
                    Some(robot),
                );
            }
            ast::RobotPart::Config(c) => {
                let sig = one_line(self.text(c.span));
                self.def(
                    &c.name.text,
                    DefKind::Config,
                    c.name.span,
                    c.span,
                    sig,
                    Some(robot),
                );
            }
        }
    }

    fn define_pddl(&mut self, d: &DomainSourceTree<'_>) {
        let Some(&domain) = self.domain_defs.get(&d.domain.name.span) else {
            return;
        };
        for item in d.items {
            match item {
                pddl::PddlItem::Domain(dom) => {
                    for t in &dom.types {
                        let sig = match &t.ty {
                            pddl::TypeSpec::Name(n) => {
                                format!("(:types {} - {})", t.name.text, n.text)
                            }
                            pddl::TypeSpec::Either(ns, _) => format!(
                                "(:types {} - (either {}))",
                                t.name.text,
                                ns.iter()
                                    .map(|n| n.text.as_str())
                                    .collect::<Vec<_>>()
                                    .join(" ")
                            ),
                            pddl::TypeSpec::Implicit => format!("(:types {})", t.name.text),
                        };
                        self.def(
                            &t.name.text,
                            DefKind::PddlType,
                            t.name.span,
                            t.name.span,
                            sig,
                            Some(domain),
                        );
                    }
                    for c in &dom.constants {
                        let sig = format!("(:constants {})", typed_sig(c));
                        self.def(
                            &c.name.text,
                            DefKind::PddlConstant,
                            c.name.span,
                            c.name.span,
                            sig,
                            Some(domain),
                        );
                    }
                    for p in &dom.predicates {
                        let sig = one_line(self.text(p.span));
                        let id = self.def(
                            &p.name.text,
                            DefKind::PddlPredicate,
                            p.name.span,
                            p.span,
                            sig,
                            Some(domain),
                        );
                        self.ix.defs[id.idx()].arity = Some(p.params.len());
                    }
                    for a in &dom.actions {
                        let params: Vec<String> = a.params.iter().map(typed_sig).collect();
                        let sig = format!(
                            "(:action {} :parameters ({}))",
                            a.name.text,
                            params.join(" ")
                        );
                        let id = self.def(
                            &a.name.text,
                            DefKind::PddlAction,
                            a.name.span,
                            a.span,
                            sig,
                            Some(domain),
                        );
                        self.ix.defs[id.idx()].arity = Some(a.params.len());
                    }
                }
                pddl::PddlItem::Problem(p) => {
                    for o in &p.objects {
                        let sig = format!("(:objects {})", typed_sig(o));
                        self.def(
                            &o.name.text,
                            DefKind::PddlObject,
                            o.name.span,
                            o.name.span,
                            sig,
                            Some(domain),
                        );
                    }
                }
            }
        }
    }

    // ----- references: PDDL -----

    fn refs_pddl(&mut self, d: &DomainSourceTree<'_>) {
        let Some(&domain) = self.domain_defs.get(&d.domain.name.span) else {
            return;
        };
        if let ast::DomainSource::Inline(span) = d.domain.source {
            self.ix.pddl_regions.push(PddlRegion {
                span,
                domain: Some(domain),
            });
        }
        for item in d.items {
            match item {
                pddl::PddlItem::Domain(dom) => {
                    for t in &dom.types {
                        self.pddl_type_refs(domain, &t.ty);
                    }
                    for c in &dom.constants {
                        self.pddl_type_refs(domain, &c.ty);
                    }
                    for p in &dom.predicates {
                        self.push_scope();
                        self.pddl_params(domain, &p.params);
                        self.pop_scope(p.span);
                    }
                    for a in &dom.actions {
                        self.push_scope();
                        self.pddl_params(domain, &a.params);
                        if let Some(g) = &a.precondition {
                            self.pddl_gd(domain, g);
                        }
                        if let Some(e) = &a.effect {
                            self.pddl_eff(domain, e);
                        }
                        self.pop_scope(a.span);
                    }
                }
                pddl::PddlItem::Problem(p) => {
                    for o in &p.objects {
                        self.pddl_type_refs(domain, &o.ty);
                    }
                    for a in &p.init {
                        self.pddl_atom(domain, a);
                    }
                    if let Some(g) = &p.goal {
                        self.pddl_gd(domain, g);
                    }
                }
            }
        }
    }

    fn pddl_type_refs(&mut self, domain: DefId, ty: &pddl::TypeSpec) {
        let names: &[pddl::Name] = match ty {
            pddl::TypeSpec::Implicit => &[],
            pddl::TypeSpec::Name(n) => std::slice::from_ref(n),
            pddl::TypeSpec::Either(ns, _) => ns,
        };
        for n in names {
            if let Some(t) = self.ix.member(domain, &n.text, DefKind::PddlType) {
                self.occ(n.span, t, false);
            }
        }
    }

    fn pddl_params(&mut self, domain: DefId, params: &[pddl::Typed]) {
        for p in params {
            self.pddl_type_refs(domain, &p.ty);
            let sig = typed_sig(p);
            self.local(&p.name.text, DefKind::PddlVariable, p.name.span, sig);
        }
    }

    fn pddl_term(&mut self, domain: DefId, t: &pddl::Term) {
        match t {
            pddl::Term::Var(n) => {
                if let Some(d) = self.lookup_local(&n.text) {
                    self.occ(n.span, d, false);
                }
            }
            pddl::Term::Name(n) => {
                let d = self
                    .ix
                    .member(domain, &n.text, DefKind::PddlConstant)
                    .or_else(|| self.ix.member(domain, &n.text, DefKind::PddlObject))
                    .or_else(|| {
                        // A goal inside a `.ctask` task names world entities as written.
                        let src = self.text(n.span).to_string();
                        self.resolve(&src, ENTITY_KINDS)
                            .filter(|d| ENTITY_KINDS.contains(&self.ix.defs[d.idx()].kind))
                    });
                if let Some(d) = d {
                    self.occ(n.span, d, false);
                }
            }
        }
    }

    fn pddl_atom(&mut self, domain: DefId, a: &pddl::AtomAst) {
        if let Some(p) = self.ix.member(domain, &a.pred.text, DefKind::PddlPredicate) {
            self.occ(a.pred.span, p, false);
        }
        for t in &a.args {
            self.pddl_term(domain, t);
        }
    }

    fn pddl_gd(&mut self, domain: DefId, g: &pddl::Gd) {
        match &g.kind {
            pddl::GdKind::Atom(a) => self.pddl_atom(domain, a),
            pddl::GdKind::Equals(a, b) => {
                self.pddl_term(domain, a);
                self.pddl_term(domain, b);
            }
            pddl::GdKind::And(gs) | pddl::GdKind::Or(gs) => {
                for g in gs {
                    self.pddl_gd(domain, g);
                }
            }
            pddl::GdKind::Not(g) => self.pddl_gd(domain, g),
            pddl::GdKind::Imply(a, b) => {
                self.pddl_gd(domain, a);
                self.pddl_gd(domain, b);
            }
            pddl::GdKind::Exists(vs, g) | pddl::GdKind::Forall(vs, g) => {
                self.push_scope();
                self.pddl_params(domain, vs);
                self.pddl_gd(domain, g);
                self.pop_scope(g.span);
            }
            pddl::GdKind::Error => {}
        }
    }

    fn pddl_eff(&mut self, domain: DefId, e: &pddl::Eff) {
        match &e.kind {
            pddl::EffKind::And(es) => {
                for e in es {
                    self.pddl_eff(domain, e);
                }
            }
            pddl::EffKind::Add(a) | pddl::EffKind::Delete(a) => self.pddl_atom(domain, a),
            pddl::EffKind::Forall(vs, e) => {
                self.push_scope();
                self.pddl_params(domain, vs);
                self.pddl_eff(domain, e);
                self.pop_scope(e.span);
            }
            pddl::EffKind::When(g, e) => {
                self.pddl_gd(domain, g);
                self.pddl_eff(domain, e);
            }
            pddl::EffKind::Error => {}
        }
    }

    // ----- references: .ctask -----

    fn refs_item(&mut self, item: &ast::Item) {
        match &item.kind {
            ItemKind::Import(_) => {}
            ItemKind::Robot(r) => {
                for p in &r.parts {
                    match p {
                        ast::RobotPart::Base(fields, _) => self.fields(fields),
                        ast::RobotPart::Chain(c) => {
                            self.use_strict(
                                &c.from,
                                &[DefKind::Chain, DefKind::Joint, DefKind::Base],
                            );
                        }
                        ast::RobotPart::Hand(h) => {
                            self.use_strict(
                                &h.on,
                                &[DefKind::Chain, DefKind::Group, DefKind::Joint],
                            );
                        }
                        ast::RobotPart::Group(_, members, _) => {
                            for m in members {
                                self.use_strict(m, &[DefKind::Joint]);
                            }
                        }
                        ast::RobotPart::Config(c) => {
                            self.use_strict(&c.group, GROUP_KINDS);
                        }
                    }
                }
            }
            ItemKind::World(w) => match &w.kind {
                ast::WorldKind::Gates(fields, _) => self.fields(fields),
                ast::WorldKind::Scene(parts) => {
                    for p in parts {
                        match p {
                            ast::WorldPart::Robot(r, _, _) => {
                                self.use_strict(r, &[DefKind::Robot]);
                            }
                            ast::WorldPart::Entity(e) => {
                                self.shape(&e.shape);
                                if let ast::Placement::On(s, _) = &e.placement {
                                    self.use_strict(
                                        s,
                                        &[DefKind::Surface, DefKind::Object, DefKind::Region],
                                    );
                                }
                                if let Some(c) = &e.class {
                                    self.use_strict(c, &[DefKind::Class]);
                                }
                            }
                        }
                    }
                }
            },
            ItemKind::Domain(_) => {}
            ItemKind::Bind(b) => self.bind(b),
            ItemKind::Predicate(p) => {
                self.push_scope();
                self.params(&p.params);
                self.cond(&p.body);
                self.pop_scope(item.span);
            }
            ItemKind::Fact(f) => {
                self.push_scope();
                self.params(&f.params);
                self.pop_scope(item.span);
            }
            ItemKind::Extern(e) => {
                self.push_scope();
                self.params(&e.params);
                self.pop_scope(item.span);
            }
            ItemKind::Action(a) => {
                self.push_scope();
                self.params(&a.params);
                self.expr(&a.body);
                self.pop_scope(item.span);
            }
            ItemKind::Task(t) => {
                self.use_strict(&t.world, &[DefKind::World]);
                self.expr(&t.body);
                if let Some(g) = &t.goal {
                    self.cond(g);
                }
            }
        }
    }

    fn bind(&mut self, b: &ast::Bind) {
        let domain = self.domain_of(&b.domain.text);
        if let Some(d) = domain {
            self.occ(b.domain.span, d, false);
        }
        for t in &b.types {
            if let Some(d) = domain
                && let Some(ty) = self.ix.member(d, &t.pddl_type.text, DefKind::PddlType)
            {
                self.occ(t.pddl_type.span, ty, false);
            }
            for s in &t.selectors {
                match s {
                    ast::Selector::Name(n) => {
                        self.use_strict(
                            n,
                            &[
                                DefKind::Class,
                                DefKind::Object,
                                DefKind::Surface,
                                DefKind::Region,
                                DefKind::Obstacle,
                            ],
                        );
                    }
                    ast::Selector::Set(ns, _) => {
                        for n in ns {
                            self.use_strict(n, ENTITY_KINDS);
                        }
                    }
                }
            }
        }
        for p in &b.predicates {
            let target =
                domain.and_then(|d| self.ix.member(d, &p.name.text, DefKind::PddlPredicate));
            if let Some(t) = target {
                self.occ(p.name.span, t, false);
                let text = one_line(self.text(p.span));
                self.ix.defs[t.idx()].binding = Some(text);
            }
            self.push_scope();
            for (i, x) in p.params.iter().enumerate() {
                let sig = format!("{} (argument {} of {})", x.text, i + 1, p.name.text);
                self.local(&x.text, DefKind::Placeholder, x.span, sig);
            }
            self.cond(&p.body);
            self.pop_scope(p.span);
        }
        for a in &b.actions {
            let target = domain.and_then(|d| self.ix.member(d, &a.name.text, DefKind::PddlAction));
            if let Some(t) = target {
                self.occ(a.name.span, t, false);
                let text = one_line(self.text(a.span));
                self.ix.defs[t.idx()].binding = Some(text);
            }
            self.push_scope();
            for (i, x) in a.params.iter().enumerate() {
                let sig = format!("{} (argument {} of {})", x.text, i + 1, a.name.text);
                self.local(&x.text, DefKind::Placeholder, x.span, sig);
            }
            self.expr(&a.body);
            self.pop_scope(a.span);
        }
    }

    fn params(&mut self, params: &[ast::Param]) {
        for p in params {
            let types: Vec<&str> = p.types.iter().map(|t| t.text.as_str()).collect();
            let sig = format!("{}: {}", p.name.text, types.join(" | "));
            self.local(&p.name.text, DefKind::Param, p.name.span, sig);
            for t in &p.types {
                self.use_strict(t, &[DefKind::Class]);
            }
        }
    }

    fn fields(&mut self, fields: &[ast::Field]) {
        for f in fields {
            self.value(&f.value);
        }
    }

    fn shape(&mut self, s: &ast::Shape) {
        for a in &s.args {
            self.value(&a.value);
        }
    }

    fn args(&mut self, args: &[ast::Arg]) {
        for a in args {
            self.value(&a.value);
        }
    }

    fn value(&mut self, v: &ast::Value) {
        match v {
            ast::Value::Path(p) => {
                self.use_name(p.head(), VALUE_KINDS);
            }
            ast::Value::Any(n, _) => {
                self.use_name(n, &[DefKind::Class]);
            }
            ast::Value::Shape(s) => self.shape(s),
            _ => {}
        }
    }

    fn opts(&mut self, o: &ast::Opts) {
        if let Some(v) = &o.via {
            self.use_strict(v, &[DefKind::Extern]);
        }
    }

    fn call(&mut self, c: &ast::Call, prefer: &[DefKind]) {
        self.use_strict(&c.name, prefer);
        self.args(&c.args);
    }

    fn expr(&mut self, e: &ast::Expr) {
        match &e.kind {
            ExprKind::Sequence(es) | ExprKind::Parallel(es) | ExprKind::Checkpoint(es) => {
                for e in es {
                    self.expr(e);
                }
            }
            ExprKind::Repeat(c, es) => {
                self.cond(c);
                for e in es {
                    self.expr(e);
                }
            }
            ExprKind::Move(m) => {
                self.use_strict(&m.group, GROUP_KINDS);
                if let ast::MoveTarget::Named(c) = &m.target {
                    self.use_strict(c, &[DefKind::Config]);
                }
                self.opts(&m.opts);
            }
            ExprKind::Pose(p) => {
                self.use_strict(&p.group, GROUP_KINDS);
                if let Some(f) = &p.frame {
                    self.use_name(f.head(), VALUE_KINDS);
                }
                self.opts(&p.opts);
            }
            ExprKind::Poses(g, c, o) => {
                self.use_strict(g, GROUP_KINDS);
                self.call(c, &[DefKind::Extern]);
                self.opts(o);
            }
            ExprKind::Tsr(g, fields, o) => {
                self.use_strict(g, GROUP_KINDS);
                self.fields(fields);
                self.opts(o);
            }
            ExprKind::Hand(h, _) => {
                if let Some(h) = h {
                    self.use_strict(h, &[DefKind::Hand]);
                }
            }
            ExprKind::Attach(o, h) => {
                self.use_name(o.head(), VALUE_KINDS);
                self.use_strict(h, &[DefKind::Hand]);
            }
            ExprKind::Detach(o, onto) => {
                self.use_name(o.head(), VALUE_KINDS);
                if let Some(s) = onto {
                    self.use_name(s.head(), VALUE_KINDS);
                }
            }
            ExprKind::Set(_, c) => self.call(c, &[DefKind::Fact]),
            ExprKind::Plan(d, goal) => {
                let domain = self.use_strict(d, &[DefKind::Domain]);
                self.ix.pddl_regions.push(PddlRegion {
                    span: goal.span,
                    domain,
                });
                if let Some(d) = domain {
                    self.pddl_gd(d, &goal.gd);
                }
            }
            ExprKind::Automaton(a) => {
                self.push_scope();
                for s in &a.states {
                    let sig = format!("state {} ({} branches)", s.name.text, s.branches.len());
                    self.local(&s.name.text, DefKind::State, s.name.span, sig);
                }
                for n in a.starts.iter().chain(&a.accepts) {
                    self.use_strict(n, &[DefKind::State]);
                }
                for s in &a.states {
                    for b in &s.branches {
                        self.expr(&b.action);
                        for t in &b.transitions {
                            self.use_strict(&t.target, &[DefKind::State]);
                            if let Some(g) = &t.guard {
                                self.cond(g);
                            }
                        }
                    }
                }
                self.pop_scope(e.span);
            }
            ExprKind::Traverse => {}
            ExprKind::Call(c) => self.call(c, &[DefKind::Action]),
        }
    }

    fn cond(&mut self, c: &ast::Cond) {
        match &c.kind {
            CondKind::True | CondKind::False => {}
            CondKind::Pred(p) => self.pred_call(p),
            CondKind::Compare(p, _, _) => self.pred_call(p),
            CondKind::Not(c) => self.cond(c),
            CondKind::And(cs) | CondKind::Or(cs) => {
                for c in cs {
                    self.cond(c);
                }
            }
        }
    }

    fn pred_call(&mut self, p: &ast::PredCall) {
        let parts = p.name.parts();
        if parts.len() >= 2
            && let Some(d) = self.domain_of(&parts[0].text)
        {
            self.occ(parts[0].span, d, false);
            if let Some(pred) = self.ix.member(d, &parts[1].text, DefKind::PddlPredicate) {
                self.occ(parts[1].span, pred, false);
            }
        } else {
            self.use_strict(
                p.name.head(),
                &[DefKind::Predicate, DefKind::Fact, DefKind::Extern],
            );
        }
        self.args(&p.args);
    }
}

fn params_sig(params: &[ast::Param]) -> String {
    params
        .iter()
        .map(|p| {
            let types: Vec<&str> = p.types.iter().map(|t| t.text.as_str()).collect();
            format!("{}: {}", p.name.text, types.join(" | "))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn typed_sig(t: &pddl::Typed) -> String {
    match &t.ty {
        pddl::TypeSpec::Implicit => t.name.text.to_string(),
        pddl::TypeSpec::Name(n) => format!("{} - {}", t.name.text, n.text),
        pddl::TypeSpec::Either(ns, _) => format!(
            "{} - (either {})",
            t.name.text,
            ns.iter()
                .map(|n| n.text.as_str())
                .collect::<Vec<_>>()
                .join(" ")
        ),
    }
}
