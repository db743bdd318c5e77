//! ctask from Rust: check a `.ctask` program, register predicates, samplers and planners of
//! your own, run a task through the hierarchical planner, and read or validate the plan.
//! The `ctask` command runs every step of `check`, `run`, `graph` and `validate` through
//! this crate, so an embedding program and the command line run the same code.
//!
//! ```no_run
//! use ctask::{Program, Registry, RunOptions};
//!
//! let program = Program::from_source("demo.ctask", "/* robot, world, actions, task */")
//!     .expect("the program checks");
//! let mut registry = Registry::with_builtins();
//! registry.predicate("tidy", |_scene, _state, _args| true);
//! let plan = program
//!     .run("my_task", registry, &RunOptions::default())
//!     .expect("the task compiles");
//! println!("solved: {}, {} segments", plan.report.solved, plan.report.segments.len());
//! let json = plan.document.to_json_pretty();
//! # let _ = json;
//! ```
//!
//! Diagnostics are data ([`Diagnostic`]): each has a code, a severity, a message, a span
//! into the [`SourceMap`] and labels; render them as you like.

pub use ctask_check::ctask::{FsLoader, MemoryLoader, SourceLoader};
pub use ctask_check::model::Model;
pub use ctask_compile::document::{document, stop_text};
pub use ctask_compile::run::DEFAULT_FOCUS;
pub use ctask_compile::{
    CompileError, DEFAULT_EXEC_RATE, Executed, Execution, Nodes, Progress, Registry, RunOptions,
    RunReport, SamplerArg, SamplerRequest,
};
/// The names `--traversal` and [`Execution::simulated`] accept.
pub use ctask_core::execute::NAMES as TRAVERSALS;
/// What a robot of your own implements to be driven while the search runs, and what it is
/// told of each edge.
pub use ctask_core::execute::{Executor, Motion};
/// The names `--policy` and [`RunOptions::policy`] accept.
pub use ctask_core::policy::NAMES as POLICIES;
pub use ctask_gates::GateDocument;
/// The folders `package://` mesh URIs are looked for in; `PackagePath::set_given` sets
/// those of `--package-path` for every URDF the process reads.
pub use ctask_geom::urdf::PackagePath;
pub use ctask_plan::{Document, Options as ValidateOptions, Report, validate, validate_with};
pub use ctask_robot::{EdgeCost, EntityRef, GeoState, GoalSampler, Scene, Segment};
pub use ctask_syntax::{Diagnostic, Severity, SourceMap, Span};

use std::path::Path;

/// Why [`Program::open`] gave no program.
#[derive(Debug)]
pub enum OpenError {
    /// The file could not be read; the message names it and says why.
    Read(String),
    /// The program has errors: all its diagnostics, located in `sources`.
    Check {
        sources: SourceMap,
        diagnostics: Vec<Diagnostic>,
    },
}

/// What checking files from the file system found, each file with what it imports.
#[derive(Debug)]
pub struct CheckedFiles {
    pub sources: SourceMap,
    /// Every file's diagnostics, in source order (file, then offset).
    pub diagnostics: Vec<Diagnostic>,
    /// One message per file that could not be read, naming it.
    pub unreadable: Vec<String>,
}

/// Syntax trees and a model of at least this many items, or of a file of at least this many
/// bytes (a few large items hold as many allocations as many small ones), are freed off the
/// calling thread.
const BACKGROUND_DROP_ITEMS: usize = 10_000;
const BACKGROUND_DROP_BYTES: usize = 256 << 10;

/// Checks each file on its own, with what it imports, into one source map, and keeps only
/// the diagnostics.
pub fn check_files<P: AsRef<Path>>(paths: &[P]) -> CheckedFiles {
    let mut sources = SourceMap::new();
    let mut diagnostics = Vec::new();
    let mut unreadable = Vec::new();
    for path in paths {
        let path = path.as_ref();
        let bytes = match read_program(path) {
            Ok(b) => b,
            Err(message) => {
                unreadable.push(message);
                continue;
            }
        };
        let checked = ctask_check::ctask::check(
            &mut sources,
            &path.display().to_string(),
            &bytes,
            &mut FsLoader,
        );
        diagnostics.extend(checked.diagnostics);
        let items: usize = checked.modules.iter().map(|(_, m)| m.items.len()).sum();
        if items >= BACKGROUND_DROP_ITEMS || bytes.len() >= BACKGROUND_DROP_BYTES {
            ctask_check::ctask::drop_in_background((checked.model, checked.modules));
        }
    }
    // Checks run in passes; the reader wants the findings in source order.
    diagnostics.sort_by_key(|d| (d.span.file, d.span.start));
    CheckedFiles {
        sources,
        diagnostics,
        unreadable,
    }
}

/// A file named by the user, read up to the source size limit (it may be a pipe).
fn read_program(path: &Path) -> Result<Vec<u8>, String> {
    ctask_syntax::read_source(path, false)
        .map_err(|e| format!("cannot read `{}`: {e}", path.display()))
}

/// The largest plan document read: a long run of a large robot writes tens of megabytes.
const MAX_PLAN_BYTES: usize = 512 << 20;

/// Reads a plan document (`ctask run … -o plan.json`) from a file; the error names the file
/// and says what is wrong with it.
pub fn read_document(path: &Path) -> Result<Document, String> {
    let name = path.display();
    let text = match ctask_syntax::read_bounded(path, MAX_PLAN_BYTES, false) {
        Ok(b) if b.len() > MAX_PLAN_BYTES => {
            return Err(format!(
                "`{name}` is larger than {} MiB, more than a plan document holds",
                MAX_PLAN_BYTES >> 20
            ));
        }
        Ok(b) => String::from_utf8(b).map_err(|e| {
            format!(
                "`{name}` is not UTF-8 (byte {})",
                e.utf8_error().valid_up_to()
            )
        })?,
        Err(e) => return Err(format!("cannot read `{name}`: {e}")),
    };
    Document::from_json(&text).map_err(|e| format!("`{name}`: {e}"))
}

/// A document `ctask run` writes: a plan of the robot domain, or of a gate world.
#[derive(Debug)]
pub enum AnyDocument {
    Plan(Box<Document>),
    Gates(Box<GateDocument>),
}

/// [`read_document`] for either kind, told apart by the `format` field.
pub fn read_any_document(path: &Path) -> Result<AnyDocument, String> {
    let name = path.display();
    let head = ctask_syntax::read_bounded(path, MAX_PLAN_BYTES, false)
        .map_err(|e| format!("cannot read `{name}`: {e}"))?;
    #[derive(serde::Deserialize)]
    struct Format {
        format: Option<String>,
    }
    let is_gates = serde_json::from_slice::<Format>(&head)
        .ok()
        .and_then(|f| f.format)
        .is_some_and(|f| f == ctask_gates::document::FORMAT);
    if is_gates {
        let text = String::from_utf8(head).map_err(|_| format!("`{name}` is not UTF-8"))?;
        return GateDocument::from_json(&text)
            .map(|d| AnyDocument::Gates(Box::new(d)))
            .map_err(|e| format!("`{name}`: {e}"));
    }
    read_document(path).map(|d| AnyDocument::Plan(Box::new(d)))
}

/// Re-checks a gate plan document on its own; empty when it holds.
pub fn check_gates(doc: &GateDocument) -> Vec<String> {
    ctask_gates::check(doc)
}

/// What the plan document holds besides the plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DocumentOptions {
    /// The trajectory graph's edges.
    pub tree: bool,
    /// The measured times; without them, runs with the same seed write the same bytes.
    pub timing: bool,
}

impl Default for DocumentOptions {
    fn default() -> Self {
        DocumentOptions {
            tree: false,
            timing: true,
        }
    }
}

/// A checked program: its sources (for locating spans) and its typed model.
#[derive(Debug)]
pub struct Program {
    pub sources: SourceMap,
    pub model: Model,
    /// Warnings the check reported (errors make [`Program::from_source`] fail).
    pub warnings: Vec<Diagnostic>,
}

/// What a run gives back: the runtime's report and the plan document.
#[derive(Debug)]
pub struct Plan {
    pub report: RunReport,
    pub document: Document,
}

impl Program {
    /// Checks `text` as the file `path`; files it imports are looked up with `loader`.
    pub fn load(
        path: &str,
        text: &[u8],
        loader: &mut dyn SourceLoader,
    ) -> Result<Program, (SourceMap, Vec<Diagnostic>)> {
        let mut sources = SourceMap::new();
        let checked = ctask_check::ctask::check(&mut sources, path, text, loader);
        if ctask_syntax::has_errors(&checked.diagnostics) {
            return Err((sources, checked.diagnostics));
        }
        Ok(Program {
            sources,
            model: checked.model,
            warnings: checked.diagnostics,
        })
    }

    /// Reads the file at `path` and checks it; the files it imports are read from the file
    /// system relative to it.
    pub fn open(path: &Path) -> Result<Program, OpenError> {
        let bytes = read_program(path).map_err(OpenError::Read)?;
        Self::load(&path.display().to_string(), &bytes, &mut FsLoader).map_err(
            |(sources, diagnostics)| OpenError::Check {
                sources,
                diagnostics,
            },
        )
    }

    /// Checks a self-contained program held in a string.
    pub fn from_source(path: &str, text: &str) -> Result<Program, (SourceMap, Vec<Diagnostic>)> {
        Self::load(path, text.as_bytes(), &mut MemoryLoader::new())
    }

    /// The path of the program's main file, as it was given.
    pub fn path(&self) -> String {
        self.sources
            .files()
            .next()
            .map(|(_, f)| f.path.clone())
            .unwrap_or_default()
    }

    /// The task to run when none is named: the first task of the program's own file.
    /// A task of an imported file is never the default; `None` when the file itself
    /// defines no task.
    pub fn default_task(&self) -> Option<&str> {
        let main = self.sources.files().next()?.0;
        self.model
            .tasks
            .iter()
            .find(|t| t.span.file == main)
            .map(|t| t.name.as_str())
    }

    /// The names of the program's tasks.
    pub fn tasks(&self) -> Vec<&str> {
        self.model.tasks.iter().map(|t| t.name.as_str()).collect()
    }

    /// Compiles and runs `task` with the names in `registry`.
    pub fn run(
        &self,
        task: &str,
        registry: Registry,
        opts: &RunOptions,
    ) -> Result<Plan, CompileError> {
        self.run_observed(task, registry, opts, &mut |_| {})
    }

    /// [`Program::run`], with a callback after every iteration of the search.
    pub fn run_observed(
        &self,
        task: &str,
        registry: Registry,
        opts: &RunOptions,
        observe: &mut dyn FnMut(Progress),
    ) -> Result<Plan, CompileError> {
        self.run_documented(task, registry, opts, DocumentOptions::default(), observe)
    }

    /// [`Program::run_observed`], with a say in what the plan document holds. The search
    /// stops early when `opts.cancel` is set, and the document holds what it found.
    pub fn run_documented(
        &self,
        task: &str,
        registry: Registry,
        opts: &RunOptions,
        doc: DocumentOptions,
        observe: &mut dyn FnMut(Progress),
    ) -> Result<Plan, CompileError> {
        let report = ctask_compile::run(&self.model, task, registry, opts, observe)?;
        Ok(self.plan(report, task, opts, doc))
    }

    /// [`Program::run_documented`] with a robot moving over the trajectory tree while the
    /// search runs (thesis ch. 6): the document records, besides the plan, every edge the
    /// robot traversed and what the motion after planning cost. The search takes the same
    /// iterations as without the robot.
    pub fn run_interleaved(
        &self,
        task: &str,
        registry: Registry,
        opts: &RunOptions,
        execution: Execution,
        doc: DocumentOptions,
        observe: &mut dyn FnMut(Progress),
    ) -> Result<Plan, CompileError> {
        let report =
            ctask_compile::run_interleaved(&self.model, task, registry, opts, execution, observe)?;
        Ok(self.plan(report, task, opts, doc))
    }

    fn plan(&self, report: RunReport, task: &str, opts: &RunOptions, doc: DocumentOptions) -> Plan {
        let document = document(&report, &self.path(), task, opts.seed, doc.tree, doc.timing);
        Plan { report, document }
    }

    /// Whether `task` runs in a gate world (`world … = gate_traversal { … }`), which
    /// [`Program::run_gates`] plans in rather than [`Program::run`].
    pub fn is_gate_task(&self, task: &str) -> bool {
        self.gate_world(task).is_some()
    }

    fn gate_world(&self, task: &str) -> Option<&ctask_check::model::GateWorld> {
        let t = self.model.task(task)?;
        match &self.model.worlds.get(t.world.idx())?.kind {
            ctask_check::model::WorldKind::Gates(g) => Some(g),
            ctask_check::model::WorldKind::Scene(_) => None,
        }
    }

    /// Plans `task` in its gate world with ctask-gates (thesis §5.3): the world is drawn
    /// from the world's `seed`, the search from `opts.seed` with `opts.policy` under
    /// `opts.focus`, for at most `opts.max_iterations` sampled transitions. The error, on
    /// the task or its world, says why the task cannot run (not a gate task, a world other
    /// than the shared specification's, one whose generator finds no feasible world, an
    /// unknown policy).
    pub fn run_gates(&self, task: &str, opts: &RunOptions) -> Result<GateDocument, Diagnostic> {
        let refuse = |message: String, span: Span| Diagnostic::error("R0001", message, span);
        let Some(g) = self.gate_world(task) else {
            let span = self.model.task(task).map_or_else(Span::default, |t| t.span);
            return Err(refuse(
                format!("the task `{task}` does not run in a gate world"),
                span,
            ));
        };
        // The generator implements the shared specification's constants only.
        if g.gates as usize != ctask_gates::world::GATES
            || g.open != ctask_gates::world::OPEN
            || g.dirichlet != 1.0
        {
            return Err(refuse(
                format!(
                    "ctask plans in gate worlds with {} gates, open {} and dirichlet 1 only, \
                     as ../shared/benchmarks/gates/README.md specifies",
                    ctask_gates::world::GATES,
                    ctask_gates::world::OPEN
                ),
                g.span,
            ));
        }
        let spec = ctask_gates::Spec {
            walls: g.walls as usize,
            step: g.step,
        };
        let world = spec.generate(g.seed).map_err(|e| refuse(e, g.span))?.world;
        let inner = ctask_core::policy::by_name(&opts.policy).ok_or_else(|| {
            let message = format!(
                "no policy `{}` ({})",
                opts.policy,
                ctask_core::policy::NAMES.join(", ")
            );
            refuse(message, g.span)
        })?;
        let policy = Box::new(ctask_core::policy::Focused::new(inner, opts.focus));
        let budget = opts.max_iterations.unwrap_or(u64::MAX);
        let (trial, samples) = ctask_gates::run_logged(&world, policy, budget, opts.seed);
        let info = ctask_gates::RunInfo {
            source: self.path(),
            task: task.into(),
            world_seed: g.seed,
            seed: opts.seed,
            policy: opts.policy.clone(),
            focus: opts.focus,
            budget,
        };
        Ok(ctask_gates::document(&world, info, &trial, &samples))
    }

    /// The hierarchy of actions `task` compiles to, before any search.
    pub fn hierarchy(&self, task: &str, registry: Registry) -> Result<Nodes, CompileError> {
        ctask_compile::hierarchy(&self.model, task, registry)
    }
}
