//! Every IPC domain/problem pair in the shared benchmark set loads without errors (skipped
//! with the reason printed where `../shared` is absent, failed then under
//! `CTASK_REQUIRE_SHARED=1`).

use std::path::{Path, PathBuf};

use ctask_check::pddl::load_task;
use ctask_syntax::{Diagnostic, Severity, SourceMap};

/// The shared set's folder, or `None` after the skip is reported.
fn benchmarks(test: &str) -> Option<PathBuf> {
    ctask_testenv::shared_or_skip(test, "benchmarks/pddl")
}

/// The domain folders and, for each, its problem files in name order.
fn suite(root: &Path) -> Vec<(PathBuf, Vec<PathBuf>)> {
    let mut domains: Vec<PathBuf> = std::fs::read_dir(root)
        .expect("the benchmark folder is readable")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    domains.retain(|d| d.join("domain.pddl").is_file());
    domains.sort();
    domains
        .into_iter()
        .map(|d| {
            let mut problems: Vec<PathBuf> = std::fs::read_dir(&d)
                .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
                .unwrap_or_default();
            problems.retain(|p| {
                p.extension().is_some_and(|e| e == "pddl")
                    && p.file_name().is_some_and(|n| n != "domain.pddl")
            });
            problems.sort();
            (d, problems)
        })
        .collect()
}

fn render(sources: &SourceMap, diags: &[Diagnostic]) -> String {
    diags
        .iter()
        .map(|d| {
            let f = sources.get(d.span.file);
            let pos = f.position(d.span.start as usize);
            format!(
                "{}:{}:{}: {} {}: {}",
                f.path,
                pos.line + 1,
                pos.character + 1,
                d.severity.as_str(),
                d.code,
                d.message
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_benchmark_pair_loads_without_errors() {
    let Some(root) = benchmarks("every_benchmark_pair_loads_without_errors") else {
        return;
    };
    let suite = suite(&root);
    let mut pairs = 0;
    for (dir, problems) in &suite {
        let domain_path = dir.join("domain.pddl");
        let domain_bytes = std::fs::read(&domain_path).expect("a listed file is readable");
        let domain_name = dir
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        for problem_path in problems {
            let problem_bytes = std::fs::read(problem_path).expect("a listed file is readable");
            let mut sources = SourceMap::new();
            let (task, diags) = load_task(
                &mut sources,
                (&domain_path.to_string_lossy(), &domain_bytes),
                (&problem_path.to_string_lossy(), &problem_bytes),
            );
            let errors: Vec<Diagnostic> = diags
                .iter()
                .filter(|d| d.severity == Severity::Error)
                .cloned()
                .collect();
            assert!(errors.is_empty(), "{}", render(&sources, &errors));
            if !diags.is_empty() && problem_path == &problems[0] {
                // Warnings are allowed (published domains are often sloppy); show them once.
                eprintln!("{}", render(&sources, &diags));
            }
            let task = task.expect("no errors means a task");
            pairs += 1;
            assert!(
                !task.objects.is_empty(),
                "{}: no objects",
                problem_path.display()
            );
            assert!(
                !task.init.is_empty(),
                "{}: empty initial state",
                problem_path.display()
            );
            let expected_actions = match domain_name.as_str() {
                "blocks" => Some(4),
                "gripper" => Some(3),
                "logistics00" => Some(6),
                "depot" => Some(5),
                "driverlog" => Some(6),
                "miconic" => Some(4),
                "miconic-simpleadl" => Some(3),
                "rovers" => Some(9),
                "satellite" => Some(5),
                "zenotravel" => Some(5),
                _ => None,
            };
            if let Some(n) = expected_actions {
                assert_eq!(task.actions.len(), n, "{domain_name}: number of actions");
            }
            // Every action has parameters and an effect in these domains.
            for a in &task.actions {
                assert!(
                    a.num_params > 0,
                    "{domain_name}: {} has no parameters",
                    a.name
                );
            }
        }
    }
    assert!(pairs >= suite.len(), "at least one problem per domain");
    eprintln!(
        "loaded {pairs} benchmark pairs from {} domains",
        suite.len()
    );
}

#[test]
fn benchmark_object_counts_are_those_of_the_files() {
    let Some(root) = benchmarks("benchmark_object_counts_are_those_of_the_files") else {
        return;
    };
    let load = |dom: &str, prob: &str| {
        let d = std::fs::read(root.join(dom).join("domain.pddl")).expect("the domain is there");
        let p = std::fs::read(root.join(dom).join(prob)).expect("the problem is there");
        let mut sources = SourceMap::new();
        load_task(&mut sources, ("domain.pddl", &d), (prob, &p))
            .0
            .expect("the task loads")
    };
    {
        let t = load("blocks", "probBLOCKS-4-0.pddl");
        assert_eq!(t.objects.len(), 4);
        assert_eq!(t.predicates.len(), 5);
        assert_eq!(t.init.len(), 9);
        assert_eq!(t.types.len(), 1, "untyped: only `object`");
    }
    {
        let t = load("miconic-simpleadl", "s1-0.pddl");
        // passenger p0 and floors f0 f1; types object, passenger, floor.
        assert_eq!(t.objects.len(), 3);
        assert_eq!(t.types.len(), 3);
        assert_eq!(t.actions.len(), 3);
        let stop = &t.actions[t.action_named("stop").expect("declared").idx()];
        assert_eq!(stop.num_params, 1);
        assert_eq!(
            stop.vars.len(),
            3,
            "one parameter and two `forall` variables"
        );
    }
}
