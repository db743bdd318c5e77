//! Embedding ctask: a program in a string, a geometric predicate registered from Rust and
//! used as the task's goal, a run, and the plan read back and validated; then the same run
//! with a robot driven over the trajectory tree while it plans.
//!
//! `cargo run --release -p ctask --example embed`

use ctask::{
    DocumentOptions, EntityRef, Execution, Executor, GeoState, Motion, Program, Registry,
    RunOptions, Scene, Segment,
};

/// A stand-in for a robot's driver: it is told when each edge starts and ends. A real one
/// would send the segment's path to the controller in `begin` and block in `end` until
/// the robot got there, so that the planner waits on the robot.
struct Driver;

impl Executor<Scene> for Driver {
    fn begin(&mut self, m: &Motion, seg: &Segment) {
        let what = match seg {
            Segment::Motion { group, .. } => format!("move {group}"),
            Segment::Attach { .. } => "attach".to_string(),
            Segment::Detach { .. } => "detach".to_string(),
            Segment::Fact { fact, .. } => format!("set {fact}"),
        };
        let when = if m.after_plan {
            "after planning".to_string()
        } else {
            format!("at iteration {}", m.iteration)
        };
        let way = if m.forward { "" } else { " (back)" };
        println!("  robot: {what}{way}, {:.3} units, {when}", m.cost);
    }

    fn end(&mut self, _: &Motion) {}
}

// The program: an arm, a desk and a cube, and a goal that names a predicate implemented
// here.
const PROGRAM: &str = include_str!("desk.ctask");

/// The built-in names and "left of the robot": the object's centre has y > 0.1 in the
/// world.
fn registry() -> Registry {
    let mut registry = Registry::with_builtins();
    registry.predicate(
        "left_of_robot",
        |scene: &Scene, s: &GeoState, args: &[EntityRef]| {
            args.first().is_some_and(|e| {
                let (_, pose) = scene.entity_geometry(s, *e);
                pose.translation.vector.y > 0.1
            })
        },
    );
    registry
}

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
    let opts = RunOptions {
        seed: 1,
        ..RunOptions::default()
    };
    let plan = match program.run("tidy", registry(), &opts) {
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

    // The same search with the robot moving meanwhile: it takes the same iterations.
    let execution = Execution {
        executor: Box::new(Driver),
        ..Execution::simulated("dynamic", ctask::DEFAULT_EXEC_RATE).expect("a known traversal")
    };
    let doc = DocumentOptions::default();
    let driven =
        match program.run_interleaved("tidy", registry(), &opts, execution, doc, &mut |_| {}) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("error: {}", e.message);
                std::process::exit(1);
            }
        };
    if let Some(x) = &driven.document.execution {
        println!(
            "driven: {} edges, {:.3} units after planning",
            x.trace.len(),
            x.cost_after_plan.unwrap_or(0.0)
        );
    }
    let check = ctask::validate(&driven.document);
    println!("validation with the executed trace: {check}");
    if !check.ok || driven.report.stats.iterations != r.stats.iterations {
        std::process::exit(3);
    }
}
