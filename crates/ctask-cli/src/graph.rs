//! `ctask graph FILE`: print the hierarchy of actions a task compiles to, as Graphviz dot
//! or JSON, each action with its kind and source location.

use crate::check::FsLoader;
use crate::render::render;
use ctask_check::ctask::check;
use ctask_compile::{Nodes, Registry, hierarchy};
use ctask_syntax::{Diagnostic, SourceMap, Span, has_errors};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GraphFormat {
    #[default]
    Dot,
    Json,
}

#[derive(clap::Args, Debug)]
pub struct GraphArgs {
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// The task (default: the file's first).
    #[arg(long)]
    task: Option<String>,
    #[arg(long, value_enum, default_value_t = GraphFormat::Dot)]
    format: GraphFormat,
}

fn location(sources: &SourceMap, span: Span) -> Option<(String, u32, u32)> {
    sources
        .files()
        .find(|(id, _)| *id == span.file)
        .map(|(_, f)| {
            let p = f.position(span.start as usize);
            (f.path.clone(), p.line + 1, p.character + 1)
        })
}

fn dot_escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

pub fn run(args: GraphArgs) -> ExitCode {
    let path = args.file.display().to_string();
    let bytes = match ctask_syntax::read_source(&args.file, false) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: cannot read `{path}`: {e}");
            return ExitCode::from(2);
        }
    };
    let mut sources = SourceMap::new();
    let checked = check(&mut sources, &path, &bytes, &mut FsLoader);
    if has_errors(&checked.diagnostics) {
        let errors: Vec<Diagnostic> = checked
            .diagnostics
            .into_iter()
            .filter(Diagnostic::is_error)
            .collect();
        render(
            &sources,
            &errors,
            crate::stderr_color(),
            &mut std::io::stderr().lock(),
        );
        return ExitCode::from(1);
    }
    let model = checked.model;
    let Some(task) = args
        .task
        .clone()
        .or_else(|| model.tasks.first().map(|t| t.name.clone()))
    else {
        eprintln!("error: `{path}` defines no task");
        return ExitCode::from(1);
    };
    let nodes = match hierarchy(&model, &task, Registry::with_builtins()) {
        Ok(n) => n,
        Err(e) => {
            let d = Diagnostic::error("R0001", e.message, e.span);
            render(
                &sources,
                &[d],
                crate::stderr_color(),
                &mut std::io::stderr().lock(),
            );
            return ExitCode::from(1);
        }
    };
    match args.format {
        // A closed pipe (`ctask graph … | head`) is not an error of the graph.
        GraphFormat::Dot => {
            let _ = write!(std::io::stdout().lock(), "{}", dot(&nodes, &sources));
        }
        GraphFormat::Json => {
            let _ = writeln!(std::io::stdout().lock(), "{}", json(&nodes, &sources));
        }
    }
    ExitCode::SUCCESS
}

/// The last path component of an action's name: what the action itself does.
fn label(name: &str) -> &str {
    name.rsplit('/').next().unwrap_or(name)
}

fn dot(nodes: &Nodes, sources: &SourceMap) -> String {
    let mut out = String::from("digraph ctask {\n  node [shape=box, fontname=\"monospace\"];\n");
    for (i, n) in nodes.nodes.iter().enumerate() {
        let at = location(sources, n.span)
            .map(|(_, l, c)| format!("\\n{l}:{c}"))
            .unwrap_or_default();
        out.push_str(&format!(
            "  a{i} [label=\"{}\\n[{}]{at}\"];\n",
            dot_escape(label(&n.name)),
            n.kind
        ));
        if let Some(p) = n.parent {
            out.push_str(&format!("  a{} -> a{i};\n", p.0));
        }
    }
    out.push_str("}\n");
    out
}

fn json(nodes: &Nodes, sources: &SourceMap) -> String {
    let list: Vec<serde_json::Value> = nodes
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let loc = location(sources, n.span);
            serde_json::json!({
                "id": i,
                "name": n.name,
                "kind": n.kind,
                "parent": n.parent.map(|p| p.0),
                "file": loc.as_ref().map(|l| l.0.clone()),
                "line": loc.as_ref().map(|l| l.1),
                "column": loc.as_ref().map(|l| l.2),
                "span": {"start": n.span.start, "end": n.span.end},
            })
        })
        .collect();
    serde_json::json!({ "actions": list }).to_string()
}
