//! From file bytes to a lifted task: decode, parse, pick the domain and problem, lower.

use ctask_strips::LiftedTask;
use ctask_syntax::pddl::ast::{Domain, Name, Problem};
use ctask_syntax::pddl::{PddlItem, parse_pddl};
use ctask_syntax::{Diagnostic, FileId, SourceMap, Span};

use super::codes;
use super::lower::lower;

/// Loads a task from a domain file and a problem file. Bytes that are not UTF-8 (or too many
/// of them) are reported through [`SourceMap::add_bytes`] and that file is not parsed.
/// Either file may hold both forms; the domain is taken from the domain file first and the
/// problem from the problem file first.
pub fn load_task(
    sources: &mut SourceMap,
    domain: (&str, &[u8]),
    problem: (&str, &[u8]),
) -> (Option<LiftedTask>, Vec<Diagnostic>) {
    load_files(sources, &[domain, problem])
}

/// Loads a task from any number of files holding `(define …)` forms: the domain is the first
/// domain in file order, the problem the first problem of the last file that has one (so a
/// problem file passed after a combined file wins). The task is `None` when anything had
/// an error.
pub fn load_files(
    sources: &mut SourceMap,
    files: &[(&str, &[u8])],
) -> (Option<LiftedTask>, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let mut unreadable = false;
    let mut parsed: Vec<(FileId, Vec<PddlItem>)> = Vec::new();
    for &(path, bytes) in files {
        let (id, err) = sources.add_bytes(path, bytes);
        if let Some(d) = err {
            diags.push(d);
            unreadable = true;
            continue;
        }
        let text = &sources.get(id).text;
        let (items, ds) = parse_pddl(id, text, 0..text.len());
        diags.extend(ds);
        parsed.push((id, items));
    }
    let domains: Vec<&Domain> = parsed
        .iter()
        .flat_map(|(_, items)| items.iter())
        .filter_map(|i| match i {
            PddlItem::Domain(d) => Some(d),
            PddlItem::Problem(_) => None,
        })
        .collect();
    let problems: Vec<&Problem> = parsed
        .iter()
        .rev()
        .flat_map(|(_, items)| items.iter())
        .filter_map(|i| match i {
            PddlItem::Problem(p) => Some(p),
            PddlItem::Domain(_) => None,
        })
        .collect();
    let domain_names: Vec<&Name> = domains.iter().map(|d| &d.name).collect();
    let problem_names: Vec<&Name> = problems.iter().map(|p| &p.name).collect();
    for (what, names) in [("domain", domain_names), ("problem", problem_names)] {
        for n in names.iter().skip(1) {
            diags.push(Diagnostic::warning(
                codes::EXTRA_DEFINITION,
                format!(
                    "this {what} is ignored: the task uses the {what} `{}`",
                    names[0].text
                ),
                n.span,
            ));
        }
    }
    if unreadable {
        return (None, diags);
    }
    let at_start = parsed
        .first()
        .map_or(Span::default(), |(id, _)| Span::new(*id, 0, 0));
    let (Some(domain), Some(problem)) = (domains.first(), problems.first()) else {
        let what = if domains.is_empty() {
            "domain"
        } else {
            "problem"
        };
        let span = match (domains.first(), problems.first()) {
            (Some(d), None) => Span::new(d.span.file, 0, 0),
            (None, Some(p)) => Span::new(p.span.file, 0, 0),
            _ => at_start,
        };
        diags.push(
            Diagnostic::error(
                codes::MISSING_DOMAIN_OR_PROBLEM,
                format!("no PDDL {what} found"),
                span,
            )
            .with_hint(format!("the input needs a `(define ({what} NAME) …)` form")),
        );
        if domains.is_empty() && problems.is_empty() {
            diags.push(
                Diagnostic::error(
                    codes::MISSING_DOMAIN_OR_PROBLEM,
                    "no PDDL problem found",
                    span,
                )
                .with_hint("the input needs a `(define (problem NAME) …)` form"),
            );
        }
        return (None, diags);
    };
    let (task, ds) = lower(domain, problem);
    diags.extend(ds);
    (task, diags)
}
