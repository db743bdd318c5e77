//! ctask from Rust: check a `.ctask` program, register predicates, samplers and planners of
//! your own, run a task through the hierarchical planner, and read or validate the plan.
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

pub use ctask_check::ctask::{MemoryLoader, SourceLoader};
pub use ctask_check::model::Model;
pub use ctask_compile::document::document;
pub use ctask_compile::{
    CompileError, Nodes, Progress, Registry, RunOptions, RunReport, SamplerArg, SamplerRequest,
};
pub use ctask_plan::{Document, Report, validate};
pub use ctask_robot::{EntityRef, GeoState, GoalSampler, Scene};
pub use ctask_syntax::{Diagnostic, Severity, SourceMap, Span};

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

    /// Checks a self-contained program held in a string.
    pub fn from_source(path: &str, text: &str) -> Result<Program, (SourceMap, Vec<Diagnostic>)> {
        Self::load(path, text.as_bytes(), &mut MemoryLoader::new())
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
        let report = ctask_compile::run(&self.model, task, registry, opts, observe)?;
        let source = self
            .sources
            .files()
            .next()
            .map(|(_, f)| f.path.clone())
            .unwrap_or_default();
        let document = document(&report, &source, task, opts.seed, false, true);
        Ok(Plan { report, document })
    }

    /// The hierarchy of actions `task` compiles to, before any search.
    pub fn hierarchy(&self, task: &str, registry: Registry) -> Result<Nodes, CompileError> {
        ctask_compile::hierarchy(&self.model, task, registry)
    }
}
