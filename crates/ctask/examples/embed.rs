//! Embedding ctask: a program in a string, a geometric predicate registered from Rust and
//! used as the task's goal, a run, and the plan read back and validated.
//!
//! `cargo run --release -p ctask --example embed`

use ctask::{EntityRef, GeoState, Program, Registry, RunOptions, Scene};

// The program: an arm, a desk and a cube, and a goal that names a predicate implemented
// here.
const PROGRAM: &str = include_str!("desk.ctask");

fn main() {
    let program = match Program::from_source("desk.ctask", PROGRAM) {
        Ok(p) => p,
        Err((_, diagnostics)) => {
            for d in diagnostics {
                eprintln!("{} {}: {}", d.severity.as_str(), d.code, d.message);
            }
            std::process::exit(1);
        }
    };
    let mut registry = Registry::with_builtins();
    // "Left of the robot": the object's centre has y > 0.1 in the world.
    registry.predicate(
        "left_of_robot",
        |scene: &Scene, s: &GeoState, args: &[EntityRef]| {
            args.first().is_some_and(|e| {
                let (_, pose) = scene.entity_geometry(s, *e);
                pose.translation.vector.y > 0.1
            })
        },
    );
    let opts = RunOptions {
        seed: 1,
        ..RunOptions::default()
    };
    let plan = match program.run("tidy", registry, &opts) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {}", e.message);
            std::process::exit(1);
        }
    };
    let r = &plan.report;
    println!(
        "solved: {} after {} iterations ({} states, {} motion-planner calls)",
        r.solved,
        r.stats.iterations,
        r.states,
        r.stats.counters.get("motion_calls").copied().unwrap_or(0)
    );
    for (action, _) in &r.segments {
        println!("  {action}");
    }
    let cube = plan.document.final_state.objects.get("cube");
    println!("the cube ends at {cube:?}");
    let check = ctask::validate(&plan.document);
    println!("validation: {check}");
    if !(r.solved && check.ok) {
        std::process::exit(3);
    }
}
