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
