//! Checking `.ctask` programs: name resolution, kinds and arities, robots and worlds in
//! metres and radians, embedded PDDL with its bindings, automata, cycles and unused
//! definitions; the result is the typed [`crate::model::Model`] plus diagnostics.
//!
//! The checker does no IO. Imports, URDF files and `pddl file` blocks arrive through a
//! [`SourceLoader`]: the CLI passes one that reads the filesystem, tests pass
//! [`MemoryLoader`].

pub mod builtins;
pub mod codes;
mod cover;
mod domain;
mod expr;
pub mod names;
mod placement;
mod robot;
mod values;
mod world;

use std::collections::HashMap;

use ctask_syntax::pddl::hash::{FastMap, FastSet};

use ctask_syntax::ctask::ast;
use ctask_syntax::pddl::Diags;
use ctask_syntax::pddl::suggest::{did_you_mean, suggestion_limit};
use ctask_syntax::{Diagnostic, FileId, SourceMap, Span, source};

pub use builtins::{BUILTIN_PLANNERS, BUILTIN_PREDICATES, BUILTIN_SAMPLERS};

use crate::model::*;

/// Reads the files a program refers to. `from` is the path of the file that refers (as the
/// loader returned it earlier, or as the caller named the root file), `path` is what the
/// program wrote; the result is the path to show in messages and the file's bytes.
pub trait SourceLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String>;

    /// The path [`SourceLoader::load`] would give the file, without reading it; `None` when
    /// the loader cannot tell. A file already read under that path is not read again, in
    /// whichever spelling a program names it.
    fn resolve(&mut self, _from: &str, _path: &str) -> Option<String> {
        None
    }

    /// The folders that hold packages for URDF `package://` mesh URIs (ROS's
    /// `ROS_PACKAGE_PATH`); none unless the loader says.
    fn package_path(&mut self) -> Vec<String> {
        Vec::new()
    }
}

/// A loader over files held in memory, for tests and embedding. Paths are joined to the
/// directory of `from` and normalised (`a/./b/../c` is `a/c`).
#[derive(Debug, Default, Clone)]
pub struct MemoryLoader {
    pub files: HashMap<String, Vec<u8>>,
}

impl MemoryLoader {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn with(mut self, path: &str, bytes: impl Into<Vec<u8>>) -> Self {
        self.files.insert(path.to_string(), bytes.into());
        self
    }
}

/// Reads files from disk, relative to the directory of the file that names them. The path
/// it gives a file has `.` and `..` resolved lexically, so that one file named in several
/// spellings (`lib.ctask`, `./lib.ctask`, `d/../lib.ctask`) is one file to the checker:
/// imports are read once per path.
#[derive(Debug, Default)]
pub struct FsLoader;

impl FsLoader {
    fn full(from: &str, path: &str) -> std::path::PathBuf {
        normal_path(
            &std::path::Path::new(from)
                .parent()
                .unwrap_or_else(|| std::path::Path::new(""))
                .join(path),
        )
    }
}

impl SourceLoader for FsLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        let full = Self::full(from, path);
        match ctask_syntax::read_source(&full, true) {
            Ok(b) => Ok((full.display().to_string(), b)),
            Err(e) => Err(e.to_string()),
        }
    }

    fn resolve(&mut self, from: &str, path: &str) -> Option<String> {
        Some(Self::full(from, path).display().to_string())
    }

    /// The process's package path: `--package-path`'s folders, then `ROS_PACKAGE_PATH`.
    fn package_path(&mut self) -> Vec<String> {
        ctask_geom::urdf::PackagePath::from_env().folders
    }
}

/// `p` without `.` components, and with each `..` after a name removed with the name.
pub fn normal_path(p: &std::path::Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out = std::path::PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.components().next_back() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                // Above the root is the root.
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(".."),
            },
            c => out.push(c.as_os_str()),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

/// `path` relative to the directory of `from`, with `.` and `..` resolved lexically.
pub fn join_relative(from: &str, path: &str) -> String {
    let mut parts: Vec<&str> = if path.starts_with('/') {
        Vec::new()
    } else {
        let dir = from.rsplit_once('/').map_or("", |(d, _)| d);
        dir.split('/').filter(|p| !p.is_empty()).collect()
    };
    for p in path.split('/') {
        match p {
            "" | "." => {}
            ".." => {
                parts.pop();
            }
            p => parts.push(p),
        }
    }
    let joined = parts.join("/");
    if from.starts_with('/') || path.starts_with('/') {
        format!("/{joined}")
    } else {
        joined
    }
}

impl SourceLoader for MemoryLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        let full = join_relative(from, path);
        match self.files.get(&full) {
            Some(b) => Ok((full, b.clone())),
            None => Err(format!("no such file: {full}")),
        }
    }

    fn resolve(&mut self, from: &str, path: &str) -> Option<String> {
        Some(join_relative(from, path))
    }
}

/// What [`check`] produces.
#[derive(Debug)]
pub struct Checked {
    /// The model, complete as far as checking got; use it only when `diagnostics` has no
    /// error.
    pub model: Model,
    pub diagnostics: Vec<Diagnostic>,
    /// The syntax trees of the checked file and of the files it imports, in load order
    /// (the checked file first), for tools such as the editor that need the trees too and
    /// should not parse again.
    pub modules: Vec<(FileId, ast::Module)>,
    /// The definitions and uses of every name, as the check resolved them; the PDDL names,
    /// the PDDL problems of domain texts and the strings naming files only when the check
    /// was asked to record them ([`check_with_names`]).
    pub names: names::Names,
}

/// How many diagnostics one check lists before it only counts them (the limit of the
/// diagnostic list every pass shares).
pub use ctask_syntax::pddl::MAX_DIAGNOSTICS;

/// Checks the `.ctask` file `path` with contents `bytes` (and whatever it imports).
pub fn check(
    sources: &mut SourceMap,
    path: &str,
    bytes: &[u8],
    loader: &mut dyn SourceLoader,
) -> Checked {
    check_cancellable(sources, path, bytes, loader, &|| false)
        .expect("a check that is never cancelled has a result")
}

/// Like [`check`], for an editor: `cancel` is polled as the check goes (from several
/// threads while parsing), and once it says so the check stops and returns `None` (a newer
/// version of the text has arrived, and this result would be thrown away).
pub fn check_cancellable(
    sources: &mut SourceMap,
    path: &str,
    bytes: &[u8],
    loader: &mut dyn SourceLoader,
    cancel: ctask_syntax::ctask::Cancel<'_>,
) -> Option<Checked> {
    check_recording(sources, path, bytes, loader, cancel, false)
}

/// Like [`check_cancellable`], and records in the table of names ([`Checked::names`]) what
/// only the editor's queries read: the PDDL definitions and their uses, the PDDL problems
/// of domain texts and the file links.
pub fn check_with_names(
    sources: &mut SourceMap,
    path: &str,
    bytes: &[u8],
    loader: &mut dyn SourceLoader,
    cancel: ctask_syntax::ctask::Cancel<'_>,
) -> Option<Checked> {
    check_recording(sources, path, bytes, loader, cancel, true)
}

fn check_recording(
    sources: &mut SourceMap,
    path: &str,
    bytes: &[u8],
    loader: &mut dyn SourceLoader,
    cancel: ctask_syntax::ctask::Cancel<'_>,
    record_names: bool,
) -> Option<Checked> {
    let (file, err) = sources.add_bytes(path, bytes);
    let mut c = Checker::new(sources, loader);
    c.cancel = cancel;
    c.record_names = record_names;
    if let Some(d) = err {
        c.diags.push(d);
        return Some(c.finish());
    }
    c.load_root(file);
    if c.cancelled() {
        return None;
    }
    c.run();
    if c.cancelled() {
        return None;
    }
    Some(c.finish())
}

/// Checks text already in `sources`.
pub fn check_file(sources: &mut SourceMap, file: FileId, loader: &mut dyn SourceLoader) -> Checked {
    let mut c = Checker::new(sources, loader);
    c.load_root(file);
    c.run();
    c.finish()
}

/// How large all planning instances of one check may be in total, in PDDL types, actions,
/// predicates and objects (an object counting once more for each 64 bytes of its name,
/// which every instance holds): each `plan` of each task is its domain lowered with the
/// world's entities. The thesis tasks need a few dozen, the 50 000-line benchmark program a
/// few thousand; half a million is some 250 MB of lowered domains.
pub const PLAN_BUDGET: usize = 500_000;

/// How many bytes of URDF and PDDL files one check takes in, counting a file once for each
/// reference: a file is read once, but each reference is a robot or a domain of its own,
/// built from the whole file. A robot's URDF is tens of kB to a few MB and a domain a few
/// kB, so real programs stay far below; a 5 MB file of references to one file would
/// otherwise build hundreds of thousands of robots or domains. Reading and building cost
/// about 0.15 s per megabyte, so the budget adds about a second at most to a check.
pub const REFERENCE_BUDGET: usize = 8 << 20;

/// Bytes of distinct URDF files one check reads into links and joints: XML parsing costs
/// about a quarter of a second per megabyte, so this keeps a check within a second.
pub const URDF_BUDGET: usize = 3 << 20;

/// What the collision meshes of one check's URDF files may take in all: bytes of mesh files
/// read, vertices kept and files read or looked for (each mesh is bounded on its own as
/// well, by `ctask_geom::mesh::MAX_MESH_BYTES` and `MAX_MESH_VERTICES`). Real arms need a
/// few MB, a few hundred thousand vertices and a few dozen files.
pub const MESH_BUDGET: ctask_geom::MeshBudget = ctask_geom::MeshBudget {
    bytes: 64 << 20,
    vertices: 4 << 20,
    reads: 10_000,
};

/// How many distinct imports one check reads (over all its files): a program imports a
/// handful, and each is a file-system call.
pub const MAX_IMPORTS: usize = 1024;

/// Bytes of imported `.ctask` text one check reads (besides the file it checks): each file
/// may hold 64 MiB, and a thousand of them would take minutes; a program's libraries are
/// kilobytes.
pub const IMPORT_BUDGET: usize = 16 << 20;

/// How many defined names "did you mean" compares in one check, over all its suggestions.
const SUGGEST_BUDGET: usize = 200_000;

/// What reading a URDF or PDDL file gave.
#[derive(Clone, Debug)]
enum Load {
    File(FileId),
    /// Read, but not text (the diagnostic of adding it to the sources).
    Bad(Box<Diagnostic>),
    /// The loader's error.
    Unreadable(String),
}

/// Frees `value` on a thread of its own. Freeing the hundreds of thousands of small
/// allocations of a huge file's trees or model is a noticeable share of checking it, and
/// a command-line tool need not wait for it; if no thread can be started, it is freed here.
pub fn drop_in_background<T: Send + 'static>(value: T) {
    let _ = std::thread::Builder::new()
        .name("ctask-free".into())
        .spawn(move || drop(value));
}

/// A string shortened for a message: a path or name a program wrote may be megabytes long.
pub(crate) fn clip(s: &str) -> String {
    const MAX: usize = 80;
    if s.chars().count() <= MAX {
        return s.to_string();
    }
    let mut out: String = s.chars().take(MAX).collect();
    out.push('…');
    out
}

/// Which definitions of each kind are used: a flag per definition, as a generated body may
/// use one a million times, and a set would hash each use.
#[derive(Debug, Default)]
pub struct Used {
    by_kind: [Vec<bool>; DefKind::COUNT],
}

impl Used {
    pub(crate) fn mark(&mut self, kind: DefKind, index: usize) {
        let v = &mut self.by_kind[kind as usize];
        if v.len() <= index {
            v.resize(index + 1, false);
        }
        v[index] = true;
    }

    pub(crate) fn contains(&self, kind: DefKind, index: usize) -> bool {
        self.by_kind[kind as usize]
            .get(index)
            .copied()
            .unwrap_or(false)
    }
}

/// The kinds of top-level names.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub(crate) enum DefKind {
    Robot,
    World,
    Domain,
    Predicate,
    Fact,
    ExternPredicate,
    ExternSampler,
    ExternPlanner,
    Action,
    Task,
}

impl DefKind {
    const COUNT: usize = DefKind::Task as usize + 1;

    /// The kind with its indefinite article, for messages ("an action").
    fn with_article(self) -> String {
        let d = self.describe();
        let article = if d.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        format!("{article} {d}")
    }

    fn describe(self) -> &'static str {
        match self {
            DefKind::Robot => "robot",
            DefKind::World => "world",
            DefKind::Domain => "domain",
            DefKind::Predicate => "predicate",
            DefKind::Fact => "fact",
            DefKind::ExternPredicate => "extern predicate",
            DefKind::ExternSampler => "extern sampler",
            DefKind::ExternPlanner => "extern planner",
            DefKind::Action => "action",
            DefKind::Task => "task",
        }
    }
}

/// Where an action body reaches into the world: checked again per task against the task's
/// world and robot. Names as written: most fit inline, and a body may use one entity a
/// million times.
#[derive(Clone, Debug)]
pub(crate) enum Need {
    Entity(ast::Name),
    Group(ast::Name),
    Hand(ast::Name),
    Config(ast::Name, ast::Name),
    /// Literal configuration values for a group.
    Values(ast::Name, ast::Numbers),
}

pub(crate) struct Checker<'a> {
    pub sources: &'a mut SourceMap,
    pub loader: &'a mut dyn SourceLoader,
    /// Polled between items and passes; once it says so the check winds down and its
    /// result is discarded (see [`check_cancellable`]).
    cancel: ctask_syntax::ctask::Cancel<'a>,
    /// Set once `cancel` has said so.
    stopped: bool,
    /// Whether an import could not be read: names it would have defined are then not
    /// reported as unknown, only the import itself.
    import_failed: bool,
    /// Whether to record in the table of names what only the editor reads: the PDDL names,
    /// where the checked file's imports led, and the PDDL problems of each domain item's
    /// text (which the check itself ignores), by the span of the item's name.
    record_names: bool,
    import_links: Vec<names::FileLink>,
    name_problems: FastMap<Span, Vec<ctask_syntax::pddl::ast::Problem>>,
    /// The table of names: every definition and use; the checker declares its top-level
    /// items in it and resolves their names through it.
    pub(crate) names: names::Names,
    pub diags: Diags,
    pub model: Model,
    /// Parsed files in load order; the root first.
    pub modules: Vec<(FileId, ast::Module)>,
    /// The defined names by length in characters, for "did you mean": a suggestion is
    /// within a third of the name's length, so only names of about the same length are
    /// compared. Built once all names are declared.
    by_length: Vec<(usize, DefKind, String)>,
    /// How many more candidate names "did you mean" may compare: suggestions are a help,
    /// and a file with a hundred thousand names of one length must not make them costly.
    suggest_budget: std::cell::Cell<usize>,
    /// What is left of [`PLAN_BUDGET`], and whether running out was reported.
    pub(crate) plan_budget: usize,
    pub(crate) plan_budget_reported: bool,
    /// What each URDF or PDDL file reference read, by the file that names it and the path
    /// as written: a file named again is not read, nor its failure found, a second time.
    loads: FastMap<(FileId, String), Load>,
    /// The same, by the path the loader resolves a reference to: one file named in several
    /// spellings is read once.
    loads_by_path: FastMap<String, Load>,
    /// Each URDF file read, as links and joints.
    urdfs: FastMap<FileId, std::sync::Arc<robot::BuiltUrdf>>,
    /// What each bound domain's binding selects per PDDL type, built at its first plan.
    type_selections: FastMap<usize, std::sync::Arc<domain::TypeSelections>>,
    /// Each PDDL file read, as a domain.
    pddl_files: FastMap<FileId, std::sync::Arc<domain::ReadDomain>>,
    /// What is left of [`REFERENCE_BUDGET`], and whether running out was reported.
    reference_budget: usize,
    reference_budget_reported: bool,
    /// What is left of [`URDF_BUDGET`].
    pub(crate) urdf_budget: usize,
    /// What is left of [`MESH_BUDGET`].
    pub(crate) mesh_budget: ctask_geom::MeshBudget,
    /// What is left of [`cover::COVER_BUDGET`].
    pub(crate) cover_budget: usize,
    cover_budget_reported: bool,
    /// For each long class list compared by [`Checker::type_fits`], by address, the list
    /// (which keeps the address its own) and how many of its classes have each kind mask.
    fit_counts: std::cell::RefCell<FastMap<usize, (Classes, cover::MaskCounts)>>,
    /// Whether a long class list fits another (with a kind mask), by their addresses, with
    /// the lists themselves (which keep the addresses their own).
    #[allow(clippy::type_complexity)]
    fits: std::cell::RefCell<FastMap<(usize, usize, cover::KindMask), (Classes, Classes, bool)>>,
    /// Names of items that did not parse, so their uses are not reported as unknown.
    pub broken: FastSet<String>,
    /// The words of items that did not parse ([`ast::Module::broken_words`]): an unknown
    /// name among them is not reported, nor is an item unused that one of them names.
    pub broken_words: FastSet<String>,
    /// Uses of each definition, for the unused-definition warnings.
    pub used: Used,
    /// For each action, the last body whose calls were made unique that calls it (see
    /// `finish_ctx`): a mark per action rather than a set of the calls of every body.
    pub(crate) call_marks: Vec<u32>,
    pub(crate) bodies_done: u32,
    /// Calls from each action body (and each binding, under `None`) and their spans.
    pub calls: Vec<Vec<(ActionId, Span)>>,
    pub needs: Vec<Vec<(Need, Span)>>,
    /// The world requirements of each `predicate` body, and the predicates each action uses.
    pub pred_needs: Vec<Vec<(Need, Span)>>,
    pub preds_in: Vec<Vec<PredicateId>>,
    pub plans_in: Vec<Vec<PlanId>>,
    /// Where `traverse` appears in each action.
    pub traverses: Vec<Vec<Span>>,
    /// The file the check started from.
    pub root: Option<FileId>,
    pub domain_info: Vec<domain::DomainInfo>,
    /// The parsed goal of each plan (`None` after a syntax error in it).
    pub plan_goals: Vec<Option<std::sync::Arc<ast::PlanGoal>>>,
    /// Where each plan names its domain.
    pub plan_refs: Vec<Span>,
    /// `DOMAIN.pred` uses: domain, predicate index, span, and whether in a guard.
    pub bound_uses: Vec<(DomainId, usize, Span, bool)>,
    /// Arguments of `DOMAIN.pred(args)` uses, checked against the kinds the domain's binding
    /// maps the predicate's PDDL parameter types to, once every binding is read.
    pub bound_args: Vec<expr::BoundArg>,
    /// Diagnostics of plan instances already reported (several tasks may share a plan).
    pub reported: FastSet<(&'static str, Span)>,
    /// Per world: the actions whose world requirements were already checked there.
    pub world_actions: FastMap<usize, Marks>,
    /// The plans each action reaches through its calls, found at its first task.
    pub plans_from: FastMap<usize, std::rc::Rc<[PlanId]>>,
    /// (world, predicate) pairs whose requirements were already checked.
    pub world_preds: FastSet<(usize, usize)>,
    /// (world, domain) pairs whose binding's requirements were already checked.
    pub world_domains: FastSet<(usize, usize)>,
    pub reaches_plans: Option<std::rc::Rc<[bool]>>,
    /// For each action, whether it or an action it reaches has world requirements
    /// (entities, parts, `traverse`, named conditions); built at the first task.
    pub reaches_needs: Option<std::rc::Rc<[bool]>>,
    /// For each action, the distinct world requirements it and the actions it reaches
    /// have, when they are only names (see `Checker::need_summaries`); built at the first
    /// task.
    pub need_summaries: Option<std::rc::Rc<[Option<expr::NeedKeys>]>>,
}

/// After an import that could not be read, the names that file would have defined are
/// not reported as unknown: they would bury the one root cause under a cascade. The
/// import's error says how many were left out and comes first.
fn root_cause_first(diagnostics: &mut Vec<Diagnostic>) {
    let unknown = |d: &Diagnostic| {
        d.severity == ctask_syntax::Severity::Error
            && matches!(
                d.code,
                codes::UNKNOWN_NAME | codes::UNKNOWN_ENTITY | codes::UNKNOWN_KIND
            )
    };
    let left_out = diagnostics.iter().filter(|d| unknown(d)).count();
    diagnostics.retain(|d| !unknown(d));
    // The import that could not be read, or whose bytes are no text or too many.
    let is_root = |d: &Diagnostic| {
        [codes::CANNOT_READ, source::NOT_UTF8, source::TOO_LARGE].contains(&d.code)
    };
    if let Some(i) = diagnostics.iter().position(is_root) {
        let mut root = diagnostics.remove(i);
        if left_out > 0 {
            let note = format!(
                "{left_out} unknown name{} not reported, as the file may define {}",
                if left_out == 1 { " is" } else { "s are" },
                if left_out == 1 { "it" } else { "them" }
            );
            root.hint = Some(match root.hint.take() {
                Some(h) => format!("{h}; {note}"),
                None => note,
            });
        }
        diagnostics.insert(0, root);
    }
}

impl<'a> Checker<'a> {
    fn new(sources: &'a mut SourceMap, loader: &'a mut dyn SourceLoader) -> Self {
        Checker {
            sources,
            loader,
            cancel: &|| false,
            stopped: false,
            import_failed: false,
            record_names: false,
            import_links: Vec::new(),
            name_problems: FastMap::default(),
            names: names::Names::default(),
            diags: Diags::with_overflow_code(ctask_syntax::ctask::codes::TOO_MANY_ERRORS),
            model: Model::default(),
            modules: Vec::new(),
            by_length: Vec::new(),
            suggest_budget: std::cell::Cell::new(SUGGEST_BUDGET),
            plan_budget: PLAN_BUDGET,
            plan_budget_reported: false,
            loads: FastMap::default(),
            loads_by_path: FastMap::default(),
            urdfs: FastMap::default(),
            pddl_files: FastMap::default(),
            type_selections: FastMap::default(),
            reference_budget: REFERENCE_BUDGET,
            urdf_budget: URDF_BUDGET,
            mesh_budget: MESH_BUDGET,
            reference_budget_reported: false,
            cover_budget: cover::COVER_BUDGET,
            cover_budget_reported: false,
            fit_counts: Default::default(),
            fits: Default::default(),
            broken: FastSet::default(),
            broken_words: FastSet::default(),
            used: Used::default(),
            call_marks: Vec::new(),
            bodies_done: 0,
            calls: Vec::new(),
            needs: Vec::new(),
            pred_needs: Vec::new(),
            preds_in: Vec::new(),
            plans_in: Vec::new(),
            traverses: Vec::new(),
            root: None,
            domain_info: Vec::new(),
            plan_goals: Vec::new(),
            plan_refs: Vec::new(),
            bound_uses: Vec::new(),
            bound_args: Vec::new(),
            reported: FastSet::default(),
            world_actions: FastMap::default(),
            plans_from: FastMap::default(),
            world_domains: FastSet::default(),
            world_preds: FastSet::default(),
            reaches_plans: None,
            reaches_needs: None,
            need_summaries: None,
        }
    }

    fn finish(self) -> Checked {
        let mut diagnostics = self.diags.into_vec();
        if self.import_failed {
            root_cause_first(&mut diagnostics);
        }
        Checked {
            model: self.model,
            diagnostics,
            modules: self.modules,
            names: self.names,
        }
    }

    pub fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// Reports `message`, that a name at `span` is defined a second time, pointing at its
    /// first definition at `first`.
    pub fn defined_twice(&mut self, message: String, span: Span, first: Span) {
        self.push(
            Diagnostic::error(codes::DUPLICATE, message, span)
                .with_label(first, "first defined here"),
        );
    }

    /// Pushes the error `make` builds, or only counts it once the list is full: a long list
    /// of wrong arguments would otherwise word thousands of messages nobody sees.
    pub fn error_with(&mut self, make: impl FnOnce() -> Diagnostic) {
        if self.diags.is_full() {
            self.diags.count_dropped_error();
        } else {
            self.diags.push(make());
        }
    }

    /// True once the check has been cancelled (asks `cancel` until it says so).
    pub fn cancelled(&mut self) -> bool {
        if !self.stopped {
            self.stopped = (self.cancel)();
        }
        self.stopped
    }

    pub fn error(&mut self, code: &'static str, msg: impl Into<String>, span: Span) {
        self.diags.push(Diagnostic::error(code, msg, span));
    }

    /// Reports "`{container}` has no {what} `name`" with a "did you mean" hint.
    pub fn unknown_in<'c>(
        &mut self,
        code: &'static str,
        container: &str,
        what: &str,
        name: &ast::Ident,
        candidates: impl IntoIterator<Item = &'c str>,
    ) {
        self.unknown_report(
            code,
            || format!("{container} has no {what} `{}`", clip(&name.text)),
            name,
            candidates,
        );
    }

    /// Reports an unknown kind or class, with `kinds` and every class as candidates (built
    /// only when the report is kept).
    pub fn unknown_kind_or_class(&mut self, name: &ast::Ident, kinds: &[&str]) {
        if self.diags.is_full() {
            self.diags.count_dropped_error();
            return;
        }
        let classes: Vec<String> = self.names.class_names().map(String::from).collect();
        let candidates = kinds
            .iter()
            .copied()
            .chain(classes.iter().map(String::as_str));
        self.unknown(codes::UNKNOWN_ENTITY, "kind or class", name, candidates);
    }

    /// Reports an unknown name with a "did you mean" hint from `candidates`.
    pub fn unknown<'c>(
        &mut self,
        code: &'static str,
        what: &str,
        name: &ast::Ident,
        candidates: impl IntoIterator<Item = &'c str>,
    ) {
        // A name an item that did not parse may define: that item's error is the cause.
        if !self.diags.is_full() && self.broken_words.contains(name.text.as_str()) {
            return;
        }
        self.unknown_report(
            code,
            || format!("unknown {what} `{}`", clip(&name.text)),
            name,
            candidates,
        );
    }

    /// Reports the error `message` words at `name` with a "did you mean" hint from
    /// `candidates`; past the cap it only counts it, without comparing it with every
    /// candidate.
    fn unknown_report<'c>(
        &mut self,
        code: &'static str,
        message: impl FnOnce() -> String,
        name: &ast::Ident,
        candidates: impl IntoIterator<Item = &'c str>,
    ) {
        if self.diags.is_full() {
            self.diags.count_dropped_error();
            return;
        }
        let mut d = Diagnostic::error(code, message(), name.span);
        if let Some(s) = self.suggest(&name.text, candidates) {
            d = d.with_suggestion(name.span, s);
        }
        self.diags.push(d);
    }

    // ----- loading -----

    fn load_root(&mut self, file: FileId) {
        self.root = Some(file);
        let mut seen: FastSet<String> = FastSet::default();
        let root = self.sources.get(file).path.clone();
        // The root as a loader names it too, so that an import of it is not read again.
        seen.insert(
            normal_path(std::path::Path::new(&root))
                .display()
                .to_string(),
        );
        seen.insert(root);
        // What each import of each file came to (`None`: read), so that an import written
        // many times is read once; and how many distinct files were read.
        let mut tried: FastMap<(FileId, String), Option<String>> = FastMap::default();
        let mut reads = 0usize;
        let mut import_budget = IMPORT_BUDGET;
        let mut queue = vec![file];
        while let Some(f) = queue.pop() {
            let (module, ds) = {
                let text = &self.sources.get(f).text;
                ctask_syntax::ctask::parse_cancellable(f, text, self.cancel)
            };
            for d in ds {
                self.push(d);
            }
            let from = self.sources.get(f).path.clone();
            for item in &module.items {
                let ast::ItemKind::Import(s) = &item.kind else {
                    continue;
                };
                let key = (f, s.value.clone());
                if let Some(earlier) = tried.get(&key) {
                    match earlier {
                        Some(_) if self.diags.is_full() => self.diags.count_dropped_error(),
                        Some(e) => {
                            let d = Self::cannot_import(s, e);
                            self.push(d);
                        }
                        None => {}
                    }
                    continue;
                }
                // A file already read, named in another spelling: nothing to read.
                if self
                    .loader
                    .resolve(&from, &s.value)
                    .is_some_and(|p| seen.contains(&p))
                {
                    tried.insert(key, None);
                    continue;
                }
                reads += 1;
                if reads > MAX_IMPORTS {
                    if reads == MAX_IMPORTS + 1 {
                        self.push(Diagnostic::error(
                            codes::CANNOT_READ,
                            format!(
                                "more than {MAX_IMPORTS} imports in one check; this one and the later ones are not read"
                            ),
                            s.span,
                        ));
                    }
                    continue;
                }
                let loaded = self.loader.load(&from, &s.value);
                tried.insert(key, loaded.as_ref().err().cloned());
                if self.record_names && f == file {
                    self.import_links.push(names::FileLink {
                        span: s.span,
                        target: match &loaded {
                            Ok((path, _)) => path.clone(),
                            Err(_) => join_relative(&from, &s.value),
                        },
                    });
                }
                match loaded {
                    Ok((path, bytes)) => {
                        if !seen.insert(path.clone()) {
                            // Each file is loaded once, so import cycles are harmless.
                            continue;
                        }
                        if bytes.len() > import_budget {
                            self.push(Diagnostic::error(
                                codes::TOO_MUCH_REFERENCED,
                                format!(
                                    "this import would take the imported text of this check past {} MiB, so it is not read",
                                    IMPORT_BUDGET >> 20
                                ),
                                s.span,
                            ));
                            import_budget = 0;
                            continue;
                        }
                        import_budget -= bytes.len();
                        let (id, err) = self.sources.add_bytes(path, &bytes);
                        match err {
                            Some(d) => {
                                self.import_failed = true;
                                self.push(d.with_label(s.span, "imported here"));
                            }
                            None => queue.push(id),
                        }
                    }
                    Err(e) => {
                        self.import_failed = true;
                        let d = Self::cannot_import(s, &e);
                        self.push(d);
                    }
                }
            }
            self.modules.push((f, module));
        }
    }

    fn cannot_import(s: &ast::StrLit, e: &str) -> Diagnostic {
        Diagnostic::error(
            codes::CANNOT_READ,
            format!("cannot import `{}`: {}", clip(&s.value), clip(e)),
            s.span,
        )
        .with_hint("imports are read relative to the importing file")
    }

    /// Loads a file a program refers to (URDF, PDDL) and adds it to the source map.
    pub fn load_file(&mut self, from: FileId, lit: &ast::StrLit, what: &str) -> Option<FileId> {
        let key = (from, lit.value.clone());
        let load = match self.loads.get(&key) {
            Some(l) => l.clone(),
            None => {
                let from_path = self.sources.get(from).path.clone();
                let resolved = self.loader.resolve(&from_path, &lit.value);
                let known = resolved.as_ref().and_then(|p| self.loads_by_path.get(p));
                let l = match known {
                    Some(l) => l.clone(),
                    None => {
                        let l = match self.loader.load(&from_path, &lit.value) {
                            Ok((path, bytes)) => match self.sources.add_bytes(path, &bytes) {
                                (_, Some(d)) => Load::Bad(Box::new(d)),
                                (id, None) => Load::File(id),
                            },
                            Err(e) => Load::Unreadable(e),
                        };
                        if let Some(p) = resolved {
                            self.loads_by_path.insert(p, l.clone());
                        }
                        l
                    }
                };
                self.loads.insert(key, l.clone());
                l
            }
        };
        match load {
            Load::File(id) => {
                let len = self.sources.get(id).text.len();
                if len <= self.reference_budget {
                    self.reference_budget -= len;
                    return Some(id);
                }
                self.reference_budget = 0;
                if !std::mem::replace(&mut self.reference_budget_reported, true) {
                    self.push(
                        Diagnostic::error(
                            codes::TOO_MUCH_REFERENCED,
                            format!(
                                "the URDF and PDDL files this check reads exceed {} MiB in all (a file counts once for each reference); this {what} and the later ones are not read",
                                REFERENCE_BUDGET >> 20
                            ),
                            lit.span,
                        )
                        .with_hint("define the robot or domain once and use it by name"),
                    );
                }
                None
            }
            Load::Bad(d) => {
                self.push(d.with_label(lit.span, format!("the {what} named here")));
                None
            }
            Load::Unreadable(e) => {
                self.push(
                    Diagnostic::error(
                        codes::CANNOT_READ,
                        format!(
                            "cannot read the {what} `{}`: {}",
                            clip(&lit.value),
                            clip(&e)
                        ),
                        lit.span,
                    )
                    .with_hint("paths are read relative to the .ctask file"),
                );
                None
            }
        }
    }

    // ----- the passes -----

    fn run(&mut self) {
        let modules = std::mem::take(&mut self.modules);
        self.names = names::define(self.sources, &modules);
        // Imported files first: a name the root file redefines is reported in the root.
        for (_, m) in modules.iter().rev() {
            for (_, id) in &m.broken {
                self.broken.insert(id.text.to_string());
            }
            for w in &m.broken_words {
                self.broken_words.insert(w.to_string());
            }
        }
        self.declare(&modules);
        let items: Vec<(FileId, &ast::Item)> = modules
            .iter()
            .rev()
            .flat_map(|(f, m)| m.items.iter().map(move |i| (*f, i)))
            .collect();

        for (f, i) in &items {
            if let ast::ItemKind::Robot(r) = &i.kind {
                self.robot(*f, r, i.span);
            }
        }
        for (_, i) in &items {
            if let ast::ItemKind::World(w) = &i.kind {
                self.world(w, i.span);
            }
        }
        for (f, i) in &items {
            if let ast::ItemKind::Domain(d) = &i.kind {
                self.domain(*f, d, i.span);
            }
        }
        // The uses of names resolved once the PDDL is read, for the passes that ask the
        // table what a name in a body refers to.
        self.resolve_names(&modules);
        // Signatures before bodies, so that any body may use any definition.
        for (_, i) in &items {
            match &i.kind {
                ast::ItemKind::Fact(d) => {
                    let params = self.params(&d.params);
                    self.model.facts.push(FactDef {
                        name: d.name.text.to_string(),
                        params,
                        span: d.name.span,
                    });
                }
                ast::ItemKind::Extern(d) => {
                    let params = self.params(&d.params);
                    self.model.externs.push(Extern {
                        name: d.name.text.to_string(),
                        kind: d.kind,
                        params,
                        span: d.name.span,
                    });
                }
                ast::ItemKind::Predicate(d) => {
                    let params = self.params(&d.params);
                    self.model.predicates.push(PredicateDef {
                        name: d.name.text.to_string(),
                        params,
                        body: Cond::True,
                        span: d.name.span,
                    });
                }
                ast::ItemKind::Action(d) => {
                    let params = self.params(&d.params);
                    self.model.actions.push(ActionDef {
                        name: d.name.text.to_string(),
                        params,
                        body: Expr {
                            kind: ExprKind::Sequence(Vec::new()),
                            span: d.body.span,
                        },
                        span: d.name.span,
                    });
                    self.calls.push(Vec::new());
                    self.needs.push(Vec::new());
                    self.preds_in.push(Vec::new());
                    self.plans_in.push(Vec::new());
                    self.traverses.push(Vec::new());
                }
                _ => {}
            }
        }
        if self.cancelled() {
            drop(items);
            self.modules = modules;
            return;
        }
        let mut pi = 0;
        let mut ai = 0;
        for (n, (_, i)) in items.iter().enumerate() {
            // Past a cancellation the bodies are not checked; the result is discarded.
            if n % 64 == 63 && self.cancelled() {
                break;
            }
            match &i.kind {
                ast::ItemKind::Predicate(d) => {
                    let params = self.model.predicates[pi].params.clone();
                    let mut ctx = expr::Ctx::new(params.clone(), &self.names);
                    let body = self.cond(&d.body, &params, Some(&mut ctx));
                    self.model.predicates[pi].body = body;
                    self.pred_needs.push(ctx.needs);
                    pi += 1;
                }
                ast::ItemKind::Action(d) => {
                    let params = self.model.actions[ai].params.clone();
                    let mut ctx = expr::Ctx::new(params, &self.names);
                    let body = self.expr(&d.body, &mut ctx);
                    self.model.actions[ai].body = body;
                    self.finish_ctx(ctx, ai);
                    ai += 1;
                }
                _ => {}
            }
        }
        for (f, i) in &items {
            if let ast::ItemKind::Bind(b) = &i.kind {
                self.bind(*f, b, i.span);
            }
        }
        self.check_plans_bound();
        self.predicate_cycles(&items);
        self.action_cycles();
        for (f, i) in &items {
            // Once the diagnostic list is full, further tasks could only add diagnostics
            // nobody sees, and the model is not used when there are errors.
            if self.diags.is_full() || self.cancelled() {
                break;
            }
            if let ast::ItemKind::Task(t) = &i.kind {
                self.task(*f, t, i.span);
            }
        }
        // After the tasks: their goals use `DOMAIN.pred` too.
        self.check_bound_uses();
        self.check_bound_args();
        self.unused(&items);
        drop(items);
        self.modules = modules;
    }

    /// Completes the table of names with the PDDL the domain pass read and every use, for
    /// the passes after it: `modules` are the trees, the checked file first.
    fn resolve_names(&mut self, modules: &[(FileId, ast::Module)]) {
        let domain_of: FastMap<Span, usize> = self
            .model
            .domains
            .iter()
            .enumerate()
            .map(|(i, d)| (d.span, i))
            .collect();
        let mut domains = Vec::new();
        for (_, m) in modules {
            for item in &m.items {
                let ast::ItemKind::Domain(d) = &item.kind else {
                    continue;
                };
                let info = domain_of.get(&d.name.span).map(|&i| &self.domain_info[i]);
                // The PDDL names only the editor reads: the checker resolves them while
                // lowering, and a check of a program holding a million of them should not
                // pay for a second table of them.
                domains.push(names::DomainTrees {
                    item: d,
                    domain: info
                        .and_then(|i| i.ast.as_ref())
                        .filter(|_| self.record_names),
                    problems: self
                        .name_problems
                        .get(&d.name.span)
                        .map_or(&[], Vec::as_slice),
                });
            }
        }
        let mut links = std::mem::take(&mut self.import_links);
        if let Some((root, m)) = modules.first().filter(|_| self.record_names) {
            let importer = &self.sources.get(*root).path;
            for item in &m.items {
                let s = match &item.kind {
                    ast::ItemKind::Robot(r) => r.urdf.as_ref(),
                    ast::ItemKind::Domain(d) => match &d.source {
                        ast::DomainSource::File(s) => Some(s),
                        ast::DomainSource::Inline(_) => None,
                    },
                    _ => None,
                };
                if let Some(s) = s {
                    links.push(names::FileLink {
                        span: s.span,
                        target: join_relative(importer, &s.value),
                    });
                }
            }
        }
        let defined = std::mem::take(&mut self.names);
        self.names = names::resolve(defined, self.sources, modules, &domains, links);
    }

    /// Registers every top-level name in the table of names (imported files first) and
    /// reports duplicates.
    fn declare(&mut self, modules: &[(FileId, ast::Module)]) {
        let mut counters: FastMap<DefKind, usize> = FastMap::default();
        let mut externs = 0usize;
        for (_, m) in modules.iter().rev() {
            for item in &m.items {
                let Some((kind, name)) = item_name(&item.kind) else {
                    continue;
                };
                let index = if matches!(
                    kind,
                    DefKind::ExternPredicate | DefKind::ExternSampler | DefKind::ExternPlanner
                ) {
                    externs += 1;
                    externs - 1
                } else {
                    let c = counters.entry(kind).or_insert(0);
                    *c += 1;
                    *c - 1
                };
                let builtin = match kind {
                    DefKind::Predicate | DefKind::ExternPredicate | DefKind::Fact => {
                        builtins::predicate(&name.text).is_some()
                    }
                    DefKind::ExternSampler => builtins::sampler(&name.text).is_some(),
                    DefKind::ExternPlanner => builtins::planner(&name.text).is_some(),
                    _ => false,
                };
                if builtin {
                    self.push(
                        Diagnostic::error(
                            codes::DUPLICATE,
                            format!("`{}` is a built-in name", name.text),
                            name.span,
                        )
                        .with_hint("choose another name; built-ins cannot be redefined"),
                    );
                }
                let Some(def) = self.names.item_def(name.span) else {
                    continue;
                };
                let item = names::Item { def, kind, index };
                if let Err(first) = self.names.declare_item(&name.text, item) {
                    if self.diags.is_full() {
                        self.diags.count_dropped_error();
                        continue;
                    }
                    let first_span = self.item_span(first);
                    self.defined_twice(
                        format!(
                            "`{}` is defined twice (first as {})",
                            name.text,
                            first.kind.with_article()
                        ),
                        name.span,
                        first_span,
                    );
                }
            }
        }
        self.by_length = self
            .names
            .items()
            .map(|(n, d)| (n.chars().count(), d.kind, n.to_string()))
            .collect();
        self.by_length.sort_unstable_by_key(|(len, _, _)| *len);
    }

    /// Where the top-level item `item` is named.
    pub(crate) fn item_span(&self, item: names::Item) -> Span {
        self.names.def(item.def).name_span
    }

    /// The candidate closest to `name` ([`did_you_mean`]), within what is left of
    /// [`SUGGEST_BUDGET`]: a candidate list longer than that gets no suggestion (a hundred
    /// unknown surfaces in a world of twenty thousand entities would otherwise compare two
    /// million names).
    pub fn suggest<'c>(
        &self,
        name: &str,
        candidates: impl IntoIterator<Item = &'c str>,
    ) -> Option<&'c str> {
        let budget = self.suggest_budget.get();
        let candidates: Vec<&'c str> = candidates.into_iter().take(budget + 1).collect();
        if candidates.len() > budget {
            return None;
        }
        self.suggest_budget.set(budget - candidates.len());
        did_you_mean(name, candidates)
    }

    /// The defined name of one of `kinds` (or one of `extra`) closest to `name`, for "did you
    /// mean". One pass over the definitions, allocating only the answer: a file with a
    /// hundred thousand definitions may have a hundred unknown names.
    pub fn similar_name(&self, name: &str, kinds: &[DefKind], extra: &[&str]) -> Option<String> {
        let len = name.chars().count();
        let limit = suggestion_limit(name);
        let lo = self
            .by_length
            .partition_point(|(l, _, _)| *l < len.saturating_sub(limit));
        let hi = self
            .by_length
            .partition_point(|(l, _, _)| *l <= len.saturating_add(limit));
        let window = &self.by_length[lo..hi.max(lo)];
        let budget = self.suggest_budget.get();
        let window = if window.len() <= budget {
            self.suggest_budget.set(budget - window.len());
            window
        } else {
            &[]
        };
        let defined = window
            .iter()
            .filter(|(_, k, _)| kinds.contains(k))
            .map(|(_, _, n)| n.as_str());
        did_you_mean(name, defined.chain(extra.iter().copied())).map(str::to_string)
    }

    /// True once the diagnostic list is full: a check may then skip building an error (and
    /// its suggestions) and only count it with [`Checker::count_dropped_error`].
    pub fn diags_full(&self) -> bool {
        self.diags.is_full()
    }

    pub fn count_dropped_error(&mut self) {
        self.diags.count_dropped_error();
    }

    /// Looks up a top-level name of one of `kinds`, marking it used; reports unknown names
    /// (unless an item of that name failed to parse) and names of another kind.
    pub fn lookup(
        &mut self,
        name: &ast::Ident,
        kinds: &[DefKind],
        what: &str,
        extra: &[&str],
    ) -> Option<names::Item> {
        match self.names.item(&name.text) {
            Some(d) if kinds.contains(&d.kind) => {
                self.used.mark(d.kind, d.index);
                Some(d)
            }
            Some(d) => {
                self.push(
                    Diagnostic::error(
                        codes::WRONG_TYPE,
                        format!(
                            "`{}` is {}, not {} {what}",
                            name.text,
                            d.kind.with_article(),
                            if what.starts_with(['a', 'e', 'i', 'o', 'u']) {
                                "an"
                            } else {
                                "a"
                            }
                        ),
                        name.span,
                    )
                    .with_label(self.item_span(d), "defined here"),
                );
                None
            }
            None => {
                if self.diags_full() {
                    self.count_dropped_error();
                } else if !self.broken.contains(name.text.as_str()) {
                    let similar = self.similar_name(&name.text, kinds, extra);
                    self.unknown(codes::UNKNOWN_NAME, what, name, similar.as_deref());
                }
                None
            }
        }
    }

    /// Where the first parameter, placeholder or state of its list is named, when the
    /// one named at `span` repeats its name (as the table of names found).
    pub(crate) fn repeated_local(&self, span: Span) -> Option<Span> {
        let first = self.names.repeats(self.names.def_at(span)?)?;
        Some(self.names.def(first).name_span)
    }

    /// Lowers parameter declarations `name: kind | class`.
    pub fn params(&mut self, params: &[ast::Param]) -> Vec<Param> {
        let mut out: Vec<Param> = Vec::with_capacity(params.len());
        for p in params {
            if let Some(first) = self.repeated_local(p.name.span) {
                self.push(
                    Diagnostic::error(
                        codes::DUPLICATE,
                        format!("the parameter `{}` is declared twice", p.name.text),
                        p.name.span,
                    )
                    .with_label(first, "first declared here"),
                );
            }
            let ty = self.entity_type(&p.types);
            out.push(Param {
                name: p.name.text.to_string(),
                ty,
                span: p.name.span,
            });
        }
        out
    }

    /// `object | surface | glass`: kinds, `entity` (every kind), or classes.
    pub fn entity_type(&mut self, names: &[ast::Ident]) -> EntityType {
        let mut ty = EntityType::default();
        let mut classes: Vec<std::sync::Arc<str>> = Vec::new();
        for n in names {
            if n.text == "entity" {
                ty.kinds.extend(EntityKind::ALL);
            } else if let Some(k) = EntityKind::of(&n.text) {
                ty.kinds.push(k);
            } else if self.names.class_kinds(&n.text).is_some() {
                classes.push(std::sync::Arc::from(n.text.as_str()));
            } else if self.diags_full() {
                self.count_dropped_error();
                return EntityType::default();
            } else {
                let mut cands: Vec<&str> =
                    vec!["object", "surface", "obstacle", "region", "entity"];
                cands.extend(self.names.class_names());
                let cands: Vec<String> = cands.into_iter().map(String::from).collect();
                let mut d = Diagnostic::error(
                    codes::UNKNOWN_KIND,
                    format!("unknown kind `{}`", n.text),
                    n.span,
                )
                .with_hint(
                    "a parameter is an `object`, `surface`, `obstacle`, `region`, `entity`, or a class named with `as` in a world",
                );
                if let Some(s) = self.suggest(&n.text, cands.iter().map(String::as_str)) {
                    d = d.with_suggestion(n.span, s);
                }
                self.push(d);
                // An unknown kind fits everywhere, so that its uses are not reported again.
                return EntityType::default();
            }
        }
        ty.kinds.sort_by_key(|k| *k as u8);
        ty.kinds.dedup();
        ty.classes = Classes::new(classes);
        ty
    }

    /// True when every entity `sub` admits is admitted by `sup` (across all worlds): each
    /// of its kinds is one of `sup`'s, and each of its classes is one of `sup`'s classes or
    /// only ever of kinds `sup` admits.
    pub fn type_fits(&self, sub: &EntityType, sup: &EntityType) -> bool {
        let sup_kinds = cover::kind_mask(&sup.kinds);
        if cover::kind_mask(&sub.kinds) & !sup_kinds != 0 {
            return false;
        }
        let mask = |c: &str| self.names.class_kinds(c).unwrap_or(cover::UNDECLARED);
        let counts = |c: &Classes| {
            let key = c.names().as_ptr() as usize;
            if let Some((_, n)) = self.fit_counts.borrow().get(&key) {
                return *n;
            }
            let n = cover::mask_counts(c, &mask);
            self.fit_counts.borrow_mut().insert(key, (c.clone(), n));
            n
        };
        if sub.classes.len() <= cover::SHORT || sub.classes.same(&sup.classes) {
            return cover::classes_fit(&sub.classes, &sup.classes, sup_kinds, &mask, &counts);
        }
        // A long list is compared with each other list once: a program may pass one
        // parameter of a thousand classes to the same action a thousand times.
        let ptr = |c: &Classes| {
            if c.is_empty() {
                0
            } else {
                c.names().as_ptr() as usize
            }
        };
        let key = (ptr(&sub.classes), ptr(&sup.classes), sup_kinds);
        if let Some((.., fits)) = self.fits.borrow().get(&key) {
            return *fits;
        }
        let fits = cover::classes_fit(&sub.classes, &sup.classes, sup_kinds, &mask, &counts);
        self.fits
            .borrow_mut()
            .insert(key, (sub.classes.clone(), sup.classes.clone(), fits));
        fits
    }

    /// Reports definitions nothing refers to.
    fn unused(&mut self, items: &[(FileId, &ast::Item)]) {
        let root = self.modules_root();
        for (f, i) in items {
            // Definitions of imported files are a library: only the root file's count.
            if Some(*f) != root {
                continue;
            }
            // A task is run, not referred to.
            let Some((kind, name)) = item_name(&i.kind).filter(|(k, _)| *k != DefKind::Task) else {
                continue;
            };
            let Some(def) = self.names.item(&name.text) else {
                continue;
            };
            if self.item_span(def) != name.span
                || self.used.contains(kind, def.index)
                || self.broken_words.contains(name.text.as_str())
            {
                continue;
            }
            self.push(
                Diagnostic::warning(
                    codes::UNUSED,
                    format!("the {} `{}` is never used", kind.describe(), name.text),
                    name.span,
                )
                .with_hint("remove it, or use it from a task"),
            );
        }
    }

    fn modules_root(&self) -> Option<FileId> {
        self.root
    }
}

/// A set of small indices as one bit each: a set per world of the actions its tasks reach
/// stays small for thousands of worlds over thousands of actions.
#[derive(Debug, Default, Clone)]
pub(crate) struct Marks(Vec<u64>);

impl Marks {
    /// Marks `i`; true when it was not marked before.
    pub fn insert(&mut self, i: usize) -> bool {
        let (w, b) = (i / 64, 1u64 << (i % 64));
        if w >= self.0.len() {
            self.0.resize(w + 1, 0);
        }
        let fresh = self.0[w] & b == 0;
        self.0[w] |= b;
        fresh
    }
}

/// The kind and name of a named top-level item (all but imports and bindings).
fn item_name(kind: &ast::ItemKind) -> Option<(DefKind, &ast::Ident)> {
    Some(match kind {
        ast::ItemKind::Robot(r) => (DefKind::Robot, &r.name),
        ast::ItemKind::World(w) => (DefKind::World, &w.name),
        ast::ItemKind::Domain(d) => (DefKind::Domain, &d.name),
        ast::ItemKind::Predicate(p) => (DefKind::Predicate, &p.name),
        ast::ItemKind::Fact(p) => (DefKind::Fact, &p.name),
        ast::ItemKind::Extern(e) => (
            match e.kind {
                ast::ExternKind::Predicate => DefKind::ExternPredicate,
                ast::ExternKind::Sampler => DefKind::ExternSampler,
                ast::ExternKind::Planner => DefKind::ExternPlanner,
            },
            &e.name,
        ),
        ast::ItemKind::Action(a) => (DefKind::Action, &a.name),
        ast::ItemKind::Task(t) => (DefKind::Task, &t.name),
        ast::ItemKind::Import(_) | ast::ItemKind::Bind(_) => return None,
    })
}
