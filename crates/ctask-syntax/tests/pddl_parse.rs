//! The PDDL parser on real files: every benchmark file parses without diagnostics, and every
//! name in the tree is the lower-cased text its span points at. Skipped with the reason
//! printed where `../shared` is absent, failed then under `CTASK_REQUIRE_SHARED=1`.

use std::path::Path;

use ctask_syntax::FileId;
use ctask_syntax::pddl::ast::{Eff, EffKind, Gd, GdKind, Name, PddlItem, Term, TypeSpec, Typed};
use ctask_syntax::pddl::parse_pddl;

fn names_in_typed<'a>(list: &'a [Typed], out: &mut Vec<&'a Name>) {
    for t in list {
        out.push(&t.name);
        match &t.ty {
            TypeSpec::Implicit => {}
            TypeSpec::Name(n) => out.push(n),
            TypeSpec::Either(ns, _) => out.extend(ns),
        }
    }
}

fn names_in_gd<'a>(g: &'a Gd, out: &mut Vec<&'a Name>) {
    match &g.kind {
        GdKind::Atom(a) => {
            out.push(&a.pred);
            out.extend(a.args.iter().map(Term::name));
        }
        GdKind::Equals(a, b) => out.extend([a.name(), b.name()]),
        GdKind::And(v) | GdKind::Or(v) => v.iter().for_each(|g| names_in_gd(g, out)),
        GdKind::Not(g) => names_in_gd(g, out),
        GdKind::Imply(a, b) => {
            names_in_gd(a, out);
            names_in_gd(b, out);
        }
        GdKind::Exists(vs, g) | GdKind::Forall(vs, g) => {
            names_in_typed(vs, out);
            names_in_gd(g, out);
        }
        GdKind::Error => {}
    }
}

fn names_in_eff<'a>(e: &'a Eff, out: &mut Vec<&'a Name>) {
    match &e.kind {
        EffKind::And(v) => v.iter().for_each(|e| names_in_eff(e, out)),
        EffKind::Add(a) | EffKind::Delete(a) => {
            out.push(&a.pred);
            out.extend(a.args.iter().map(Term::name));
        }
        EffKind::Forall(vs, e) => {
            names_in_typed(vs, out);
            names_in_eff(e, out);
        }
        EffKind::When(c, e) => {
            names_in_gd(c, out);
            names_in_eff(e, out);
        }
        EffKind::Increase(..) | EffKind::Error => {}
    }
}

fn all_names(item: &PddlItem) -> Vec<&Name> {
    let mut out = Vec::new();
    match item {
        PddlItem::Domain(d) => {
            out.push(&d.name);
            names_in_typed(&d.types, &mut out);
            names_in_typed(&d.constants, &mut out);
            for p in &d.predicates {
                out.push(&p.name);
                names_in_typed(&p.params, &mut out);
            }
            for a in &d.actions {
                out.push(&a.name);
                names_in_typed(&a.params, &mut out);
                if let Some(g) = &a.precondition {
                    names_in_gd(g, &mut out);
                }
                if let Some(e) = &a.effect {
                    names_in_eff(e, &mut out);
                }
            }
        }
        PddlItem::Problem(p) => {
            out.push(&p.name);
            out.extend(&p.domain);
            names_in_typed(&p.objects, &mut out);
            for a in &p.init {
                out.push(&a.pred);
                out.extend(a.args.iter().map(Term::name));
            }
            if let Some(g) = &p.goal {
                names_in_gd(g, &mut out);
            }
        }
    }
    out
}

#[test]
fn every_benchmark_file_parses_cleanly_with_faithful_spans() {
    let test = "every_benchmark_file_parses_cleanly_with_faithful_spans";
    let Some(root) = ctask_testenv::shared_or_skip(test, "benchmarks/pddl") else {
        return;
    };
    let dirs = std::fs::read_dir(root).expect("the benchmark folder is readable");
    let mut files = 0;
    for dir in dirs.flatten() {
        let Ok(entries) = std::fs::read_dir(dir.path()) else {
            continue;
        };
        for f in entries.flatten() {
            let path = f.path();
            if path.extension().is_none_or(|e| e != "pddl") {
                continue;
            }
            let text = std::fs::read_to_string(&path).expect("benchmark files are UTF-8");
            let (items, diags) = parse_pddl(FileId(0), &text, 0..text.len());
            assert!(diags.is_empty(), "{}: {diags:?}", path.display());
            assert_eq!(items.len(), 1, "{}", path.display());
            for n in all_names(&items[0]) {
                assert_eq!(
                    text[n.span.range()].to_ascii_lowercase(),
                    n.text.as_str(),
                    "{}",
                    path.display()
                );
            }
            files += 1;
        }
    }
    assert!(files > 0);
}

#[test]
fn embedded_pddl_reports_positions_in_the_enclosing_file() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/pddl/ok/typed-adl.pddl");
    let pddl = std::fs::read_to_string(path).expect("the fixture is in the repository");
    let text = format!("world w {{}}\npddl {{\n{pddl}\n}}\n(junk outside)");
    let start = text.find("pddl {").expect("present") + "pddl {".len();
    let end = text.rfind('}').expect("present");
    let (items, diags) = parse_pddl(FileId(2), &text, start..end);
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(items.len(), 2);
    for item in &items {
        for n in all_names(item) {
            assert_eq!(n.span.file, FileId(2));
            assert!((start..end).contains(&(n.span.start as usize)));
            assert_eq!(text[n.span.range()].to_ascii_lowercase(), n.text.as_str());
        }
    }
}
