//! `ctask graph FILE`: print the hierarchy of actions a task compiles to, as Graphviz dot,
//! JSON or an SVG picture laid out by ctask itself, each action with its kind and source
//! location.

use ctask::{Nodes, Registry, SourceMap, Span};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GraphFormat {
    #[default]
    Dot,
    Json,
    Svg,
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
    let program = match crate::open_program(&args.file, 2) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let Some(task) = args
        .task
        .clone()
        .or_else(|| program.default_task().map(str::to_string))
    else {
        let own = if program.tasks().is_empty() {
            ""
        } else {
            " of its own; name one with `--task`"
        };
        eprintln!("error: `{}` defines no task{own}", args.file.display());
        return ExitCode::from(1);
    };
    let nodes = match program.hierarchy(&task, Registry::with_builtins()) {
        Ok(n) => n,
        Err(e) => {
            crate::render_to_stderr(&program.sources, &[e.to_diagnostic()]);
            return ExitCode::from(1);
        }
    };
    let sources = &program.sources;
    match args.format {
        // A closed pipe (`ctask graph … | head`) is not an error of the graph.
        GraphFormat::Dot => {
            let _ = write!(std::io::stdout().lock(), "{}", dot(&nodes, sources));
        }
        GraphFormat::Json => {
            let _ = writeln!(std::io::stdout().lock(), "{}", json(&nodes, sources));
        }
        GraphFormat::Svg => match svg(&task, &nodes, sources) {
            Ok(text) => {
                let _ = write!(std::io::stdout().lock(), "{text}");
            }
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        },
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

fn svg(
    task: &str,
    nodes: &Nodes,
    sources: &SourceMap,
) -> Result<String, ctask_render::RenderError> {
    let actions: Vec<ctask_render::hierarchy::Action> = nodes
        .nodes
        .iter()
        .map(|n| ctask_render::hierarchy::Action {
            label: label(&n.name).to_string(),
            kind: n.kind.to_string(),
            // The file's name is enough beside the line; the whole path would widen every box.
            at: location(sources, n.span).map(|(f, l, _)| {
                let name = std::path::Path::new(&f)
                    .file_name()
                    .map_or(f.clone(), |n| n.to_string_lossy().into_owned());
                format!("{name}:{l}")
            }),
            parent: n.parent.map(|p| p.0 as usize),
        })
        .collect();
    ctask_render::hierarchy::render(&format!("The action hierarchy of task {task}"), &actions)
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
