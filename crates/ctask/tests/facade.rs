//! The embedding API: the example program runs to a valid plan whose goal a Rust predicate
//! decides, and a program with errors gives its diagnostics back as data.

use ctask::{Program, Registry, RunOptions};

// The program of `examples/embed.rs`, shared so that the example stays tested.
const PROGRAM: &str = include_str!("../examples/desk.ctask");

#[test]
fn a_registered_predicate_decides_the_goal_of_an_embedded_program() {
    let program = Program::from_source("desk.ctask", PROGRAM).expect("checks");
    assert_eq!(program.tasks(), ["tidy"]);
    let run = |threshold: f64| {
        let mut registry = Registry::with_builtins();
        registry.predicate("left_of_robot", move |scene, s, args| {
            let (_, pose) = scene.entity_geometry(s, args[0]);
            pose.translation.vector.y > threshold
        });
        let opts = RunOptions {
            max_iterations: Some(3000),
            ..RunOptions::default()
        };
        program.run("tidy", registry, &opts).expect("compiles")
    };
    let plan = run(0.1);
    assert!(plan.report.solved);
    assert!(ctask::validate(&plan.document).ok);
    let y = plan.document.final_state.objects["cube"][1];
    assert!(y > 0.1, "{y}");
    // A goal no placement on the desk can meet: the search ends without a plan.
    let impossible = run(5.0);
    assert!(!impossible.report.solved);
}

#[test]
fn errors_come_back_as_diagnostics() {
    let Err((_, diagnostics)) = Program::from_source("bad.ctask", "task t in nowhere = hand open")
    else {
        panic!("an unknown world is an error")
    };
    assert!(diagnostics.iter().any(|d| d.is_error()));
}

/// The file-system side the `ctask` command uses: opening a program, checking files, running
/// with document options and reading the document back.
#[test]
fn a_program_opened_from_a_file_runs_to_a_document_that_reads_back() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let desk = dir.join("examples/desk.ctask");
    let program = Program::open(&desk).expect("the example checks");
    assert_eq!(program.default_task(), Some("tidy"));
    assert_eq!(program.path(), desk.display().to_string());
    let mut registry = Registry::with_builtins();
    registry.predicate("left_of_robot", |_, _, _| true);
    let opts = RunOptions {
        max_iterations: Some(50),
        ..RunOptions::default()
    };
    let untimed = ctask::DocumentOptions {
        tree: true,
        timing: false,
    };
    let plan = program
        .run_documented("tidy", registry, &opts, untimed, &mut |_| {})
        .expect("compiles");
    assert!(plan.document.stats.time_s.is_none());
    assert!(plan.document.tree.is_some());
    let out = std::env::temp_dir().join(format!("ctask-facade-{}.json", std::process::id()));
    std::fs::write(&out, plan.document.to_json_pretty()).expect("temporary file");
    let back = ctask::read_document(&out);
    let _ = std::fs::remove_file(&out);
    assert_eq!(back.expect("reads back"), plan.document);

    let missing = dir.join("examples/missing.ctask");
    let checked = ctask::check_files(&[missing.clone(), desk]);
    assert_eq!(checked.unreadable.len(), 1);
    assert!(checked.unreadable[0].contains("missing.ctask"));
    assert!(!checked.diagnostics.iter().any(|d| d.is_error()));
    assert!(matches!(
        Program::open(&missing),
        Err(ctask::OpenError::Read(_))
    ));
    assert!(ctask::read_document(&missing).is_err());
}
