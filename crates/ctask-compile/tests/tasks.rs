//! The thesis' tasks end to end: each shipped example is checked, compiled and run; its plan
//! document passes the independent validator; the same seed gives the same document.

use ctask_check::ctask::{SourceLoader, check};
use ctask_check::model::Model;
use ctask_compile::document::document;
use ctask_compile::{CompileError, Registry, RunOptions, RunReport, run};
use ctask_syntax::{SourceMap, has_errors};
use std::path::{Path, PathBuf};

/// Reads files relative to the examples directory.
struct Fs;

impl SourceLoader for Fs {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        let full = Path::new(from).parent().unwrap_or(Path::new("")).join(path);
        std::fs::read(&full)
            .map(|b| (full.display().to_string(), b))
            .map_err(|e| e.to_string())
    }
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn model(name: &str) -> Model {
    let path = example(name);
    let bytes = std::fs::read(&path).expect("the example exists");
    let mut sources = SourceMap::new();
    let checked = check(&mut sources, &path.display().to_string(), &bytes, &mut Fs);
    assert!(
        !has_errors(&checked.diagnostics),
        "{name}: {:?}",
        checked.diagnostics
    );
    checked.model
}

/// Runs `task` of `m` with the built-in registry, observing nothing.
fn run_builtin(m: &Model, task: &str, opts: &RunOptions) -> Result<RunReport, CompileError> {
    run(m, task, Registry::with_builtins(), opts, &mut |_| {})
}

fn solve(name: &str, task: &str, seed: u64) -> RunReport {
    let opts = RunOptions {
        seed,
        timeout_s: None,
        max_iterations: Some(20_000),
        ..RunOptions::default()
    };
    run_builtin(&model(name), task, &opts)
        .unwrap_or_else(|e| panic!("{name}/{task}: {}", e.message))
}

/// Solved, goal satisfied, and the document validates on its own.
fn assert_solved_and_valid(name: &str, task: &str, seed: u64) -> RunReport {
    let r = solve(name, task, seed);
    assert!(
        r.solved,
        "{name}/{task} seed {seed}: {:?} {:?}",
        r.stopped, r.failing
    );
    assert!(r.goal_satisfied, "{name}/{task} seed {seed}");
    let doc = document(&r, name, task, seed, false, false);
    let json = doc.to_json_pretty();
    let back = ctask_plan::Document::from_json(&json).expect("the document reads back");
    let report = ctask_plan::validate(&back);
    assert!(report.ok, "{name}/{task} seed {seed}: {report}");
    r
}

fn segment_names(r: &RunReport) -> Vec<String> {
    r.segments.iter().map(|(n, _)| n.clone()).collect()
}

#[test]
fn pick_place_drives_grasps_tucks_drives_and_places() {
    let r = assert_solved_and_valid("pick_place.ctask", "move_glass", 1);
    let names = segment_names(&r);
    // The order of thesis §4.1: drive, grasp (reach, close, attach), tuck, drive, place.
    let order = [
        "drive_near(glass)",
        "grasp(glass)",
        "attach glass",
        "move arm to tuck",
        "drive_near(table_b)",
        "place(glass, table_b)",
        "detach glass",
    ];
    let mut at = 0;
    for step in order {
        let found = names[at..].iter().position(|n| n.contains(step));
        let Some(k) = found else {
            panic!("`{step}` missing after segment {at}: {names:#?}")
        };
        at += k;
    }
}

#[test]
fn blocks_follow_the_symbolic_plan_made_for_the_start() {
    let r = assert_solved_and_valid("blocks_rearrange.ctask", "rearrange", 1);
    let steps: Vec<String> = segment_names(&r)
        .iter()
        .filter(|n| n.ends_with("/attach C") || n.ends_with("/attach B"))
        .cloned()
        .collect();
    // C sits on A at the start, so it is moved first; B goes onto C last.
    assert_eq!(steps.len(), 2, "{steps:?}");
    assert!(steps[0].contains("grasp-block(C)"), "{steps:?}");
    assert!(steps[1].contains("grasp-block(B)"), "{steps:?}");
    assert!(
        segment_names(&r)
            .iter()
            .any(|n| n.contains("place-block-next-to-block(C, A, T)")),
        "{:#?}",
        segment_names(&r)
    );
    assert_eq!(r.stats.counters["symbolic_plans"], 1);
}

#[test]
fn table_clearing_slides_the_plate_then_grasps_it() {
    let r = assert_solved_and_valid("table_clearing.ctask", "clear_table", 1);
    let names = segment_names(&r);
    let slide = names.iter().position(|n| n.contains("slide(plate, table)"));
    let grasp = names
        .iter()
        .rposition(|n| n.ends_with("grasp(plate)/attach plate"));
    assert!(slide.is_some() && grasp > slide, "{names:#?}");
}

#[test]
fn table_clearing_as_an_automaton_reaches_its_accepting_state() {
    let r = assert_solved_and_valid("table_clearing.ctask", "clear_table_automaton", 1);
    let names = segment_names(&r);
    assert!(
        names
            .last()
            .is_some_and(|n| n.contains("/ready/") && n.ends_with("attach plate")),
        "{names:#?}"
    );
}

#[test]
fn three_glasses_end_in_the_bin() {
    let r = assert_solved_and_valid("three_glasses_bin.ctask", "bin_glasses", 1);
    // The goal (every glass inside the bin) holds; each glass was let go of at least once.
    let names = segment_names(&r);
    for g in ["glass1", "glass2", "glass3"] {
        assert!(
            names.iter().any(|n| n.ends_with(&format!("/detach {g}"))),
            "{names:#?}"
        );
    }
}

#[test]
fn the_panda_picks_the_can_from_the_shelf_with_its_own_fingers() {
    let r = assert_solved_and_valid("panda_pick_place.ctask", "can_to_table", 1);
    let names = segment_names(&r);
    let at = |part: &str| {
        names
            .iter()
            .position(|n| n.contains(part))
            .unwrap_or_else(|| panic!("no `{part}` in {names:#?}"))
    };
    assert!(at("hand close") < at("attach can"));
    assert!(at("attach can") < at("retreat panda_arm 0.150 m"));
    assert!(at("detach can") < at("retreat panda_arm 0.080 m"));
    // The two finger joints close on the can, 6 cm wide, and stop short of it.
    let close = &r.segments[at("hand close")].1;
    let ctask_robot::Segment::Motion { path, vars, .. } = close else {
        panic!("the hand moves")
    };
    assert_eq!(vars.len(), 2);
    let end = path.last().expect("a path");
    assert!(end.iter().all(|f| (0.030..0.031).contains(f)), "{end:?}");
}

#[test]
fn the_ur5_puts_both_boxes_into_the_bin_above_the_floor() {
    let r = assert_solved_and_valid("ur5_bin.ctask", "boxes_to_bin", 1);
    let names = segment_names(&r);
    for b in ["box1", "box2"] {
        let at = |part: &str| {
            names
                .iter()
                .position(|n| n.contains(&format!("box_to_bin({b})")) && n.contains(part))
                .unwrap_or_else(|| panic!("no `{part}` for {b} in {names:#?}"))
        };
        assert!(at(&format!("attach {b}")) < at("retreat manipulator 0.100 m"));
        assert!(at(&format!("detach {b}")) < names.len());
    }
    // The Robotiq fingers are fixed: the hand closes its own shapeless finger joint.
    let doc = document(&r, "ur5_bin.ctask", "boxes_to_bin", 1, false, false);
    assert!(
        doc.joints.iter().any(|j| j == "gripper.finger"),
        "{:?}",
        doc.joints
    );
    assert_eq!(doc.world.floor, Some(ctask_plan::DocFloor { z: 0.0 }));
}

#[test]
fn four_of_five_other_seeds_solve_every_task() {
    let tasks = [
        ("pick_place.ctask", "move_glass"),
        ("blocks_rearrange.ctask", "rearrange"),
        ("table_clearing.ctask", "clear_table"),
        ("three_glasses_bin.ctask", "bin_glasses"),
    ];
    for (file, task) in tasks {
        let solved = (2..=6)
            .filter(|seed| {
                let r = solve(file, task, *seed);
                if !r.solved {
                    return false;
                }
                let doc = document(&r, file, task, *seed, false, false);
                ctask_plan::validate(&doc).ok
            })
            .count();
        assert!(solved >= 4, "{file}: {solved} of 5 seeds");
    }
}

#[test]
fn the_same_seed_writes_the_same_document_byte_for_byte() {
    let a = solve("table_clearing.ctask", "clear_table", 7);
    let b = solve("table_clearing.ctask", "clear_table", 7);
    let da = document(&a, "t", "clear_table", 7, true, false).to_json_pretty();
    let db = document(&b, "t", "clear_table", 7, true, false).to_json_pretty();
    assert_eq!(da, db);
    let c = solve("table_clearing.ctask", "clear_table", 8);
    let dc = document(&c, "t", "clear_table", 8, true, false).to_json_pretty();
    assert_ne!(da, dc, "another seed searches differently");
}

/// The four-joint arm on a fixed base that the inline tasks below use, with its hand.
macro_rules! arm_chain {
    () => {
        r#"  chain arm from base at (0, 0, 0.75) {
    joint j1 revolute axis z limit -2.9..2.9 link capsule(r: 0.05, len: 0.3)
    joint j2 revolute axis y limit -1.7..1.7 link capsule(r: 0.05, len: 0.3)
    joint j3 revolute axis y limit -2.0..2.0 link capsule(r: 0.04, len: 0.25)
    joint j4 revolute axis z limit -2.9..2.9 link cylinder(r: 0.04, h: 0.04)
  }
  hand gripper on arm { open 0.08 closed 0.0 tcp (0, 0, 0.1) }
"#
    };
}

/// An arm on a table with a cube it cannot reach.
const OUT_OF_REACH: &str = concat!(
    "\nrobot arm {\n",
    arm_chain!(),
    r#"}
world far {
  robot arm at (0, 0)
  surface t: box(1.0, 1.0, 0.05) at (3.0, 0.0, 0.7)
  object cube: box(0.05, 0.05, 0.05) on t at (0.0, 0.0)
}
action grab(o: object) = sequence {
  poses arm from grasps(o, approach: top) count 4 via birrt
  hand close
  attach o to gripper
}
task fetch in far = grab(cube) goal attached(cube)
"#
);

fn inline_model(src: &str) -> Model {
    let mut sources = SourceMap::new();
    let checked = check(
        &mut sources,
        "inline.ctask",
        src.as_bytes(),
        &mut ctask_check::ctask::MemoryLoader::new(),
    );
    assert!(
        !has_errors(&checked.diagnostics),
        "{:?}",
        checked.diagnostics
    );
    checked.model
}

#[test]
fn an_object_out_of_reach_ends_unsolved_naming_the_action_that_kept_failing() {
    let m = inline_model(OUT_OF_REACH);
    let r = run_builtin(&m, "fetch", &RunOptions::default()).expect("it compiles");
    assert!(!r.solved);
    assert_eq!(r.stopped, Some(ctask_core::StopReason::NoWork));
    let f = r.failing.clone().expect("a failing action");
    assert!(
        f.action.ends_with("poses arm from grasps(cube)"),
        "{}",
        f.action
    );
    assert!(f.stats.attempts > f.stats.successes);
    // The side table points at the `poses` line of the source.
    let line = OUT_OF_REACH[..f.span.start as usize].matches('\n').count() + 1;
    assert_eq!(line, 17, "{f:?}");
    // The document of an unsolved run is still written, and says so.
    let doc = document(&r, "inline.ctask", "fetch", 1, false, false);
    assert!(!doc.solved);
    assert!(doc.failure.is_some());
}

#[test]
fn iteration_budget_and_cancellation_hold() {
    let m = model("three_glasses_bin.ctask");
    let opts = RunOptions {
        max_iterations: Some(7),
        ..RunOptions::default()
    };
    let r = run_builtin(&m, "bin_glasses", &opts).expect("runs");
    assert!(!r.solved);
    assert_eq!(r.stats.iterations, 7);
    assert_eq!(r.stopped, Some(ctask_core::StopReason::Iterations));
    let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let opts = RunOptions {
        cancel: Some(cancel),
        ..RunOptions::default()
    };
    let r = run_builtin(&m, "bin_glasses", &opts).expect("runs");
    assert_eq!(r.stopped, Some(ctask_core::StopReason::Cancelled));
    assert_eq!(r.stats.iterations, 0);
}

#[test]
fn a_predicate_registered_from_rust_decides_the_goal() {
    let src = OUT_OF_REACH
        .replace(
            "task fetch in far = grab(cube) goal attached(cube)",
            "extern predicate always_false(o: object)\ntask idle in far = hand open goal always_false(cube)",
        );
    let m = inline_model(&src);
    let mut registry = Registry::with_builtins();
    let calls = std::rc::Rc::new(std::cell::Cell::new(0));
    let seen = calls.clone();
    registry.predicate("always_false", move |_, _, args| {
        seen.set(seen.get() + 1);
        assert_eq!(args.len(), 1);
        false
    });
    let r = run(&m, "idle", registry, &RunOptions::default(), &mut |_| {}).expect("runs");
    // The hand opens, but the goal never holds: the run cannot succeed.
    assert!(!r.solved);
    assert!(calls.get() >= 1);
}

/// A planner written outside ctask: RRT-Connect behind a counter.
struct Counting {
    inner: ctask_motion::RrtConnect,
    calls: std::rc::Rc<std::cell::Cell<u32>>,
}

impl ctask_motion::Planner<ctask_motion::AnySpace> for Counting {
    fn name(&self) -> &'static str {
        "counting"
    }

    fn solve(
        &mut self,
        si: &mut ctask_motion::SpaceInfo<'_, ctask_motion::AnySpace>,
        problem: &ctask_motion::Problem,
        termination: &ctask_motion::Termination,
        rng: &mut ctask_index::rng::SeededRng,
    ) -> ctask_motion::Solution {
        self.calls.set(self.calls.get() + 1);
        self.inner.solve(si, problem, termination, rng)
    }
}

#[test]
fn a_planner_registered_from_rust_plans_the_motions_that_name_it() {
    let src = OUT_OF_REACH
        .replace(
            "task fetch in far = grab(cube) goal attached(cube)",
            "extern planner counting\ntask reach_up in far = move arm to [0.5, 0.3, 0.2, 0.0] via counting",
        )
        .replace("surface t: box(1.0, 1.0, 0.05) at (3.0, 0.0, 0.7)", "surface t: box(1.0, 1.0, 0.05) at (3.0, 0.0, 0.2)");
    let m = inline_model(&src);
    let calls = std::rc::Rc::new(std::cell::Cell::new(0));
    let mut registry = Registry::with_builtins();
    let c = calls.clone();
    registry.planner_fn("counting", move || {
        Box::new(Counting {
            inner: ctask_motion::RrtConnect::new(ctask_motion::RrtConnectConfig::default()),
            calls: c.clone(),
        })
    });
    let r = run(
        &m,
        "reach_up",
        registry,
        &RunOptions::default(),
        &mut |_| {},
    )
    .expect("runs");
    assert!(r.solved, "{:?}", r.failing);
    assert_eq!(calls.get(), 1);
}

#[test]
fn a_stack_of_thousands_of_objects_settles_and_its_top_is_used_by_name() {
    let n = 3000;
    let mut src = OUT_OF_REACH.replace(
        "  object cube: box(0.05, 0.05, 0.05) on t at (0.0, 0.0)\n",
        "  object c0: box(0.05, 0.05, 0.05) on t at (0.0, 0.0)\n",
    );
    let stack: String = (1..n)
        .map(|i| {
            format!(
                "  object c{i}: box(0.05, 0.05, 0.05) on c{} at (0.0, 0.0)\n",
                i - 1
            )
        })
        .collect();
    src = src.replace("}\naction grab", &format!("{stack}}}\naction grab"));
    let uses = format!("grab(c{}) ", n - 1).repeat(300);
    src = src.replace(
        "task fetch in far = grab(cube) goal attached(cube)",
        &format!("task fetch in far = sequence {{ {uses}}}"),
    );
    let m = inline_model(&src);
    let task = m.task("fetch").expect("the task");
    let world = ctask_compile::task_world(&m, task).expect("the world builds");
    // Each cube settles a hair above the one below it.
    let z: Vec<f64> = (0..n)
        .map(|i| world.start.objects[i].translation.vector.z)
        .collect();
    let gap = ctask_robot::detach::REST_GAP;
    assert!((z[0] - (0.725 + 0.025 + gap)).abs() < 1e-9, "{}", z[0]);
    for i in 1..n {
        assert!(
            (z[i] - z[i - 1] - 0.05 - gap).abs() < 1e-9,
            "cube {i}: {} over {}",
            z[i],
            z[i - 1]
        );
    }
    // Every use of the top cube compiles to a grasp of it.
    let nodes = ctask_compile::hierarchy(&m, "fetch", Registry::with_builtins()).expect("compiles");
    let grasps = nodes
        .nodes
        .iter()
        .filter(|x| x.name.ends_with(&format!("grasps(c{})", n - 1)))
        .count();
    assert_eq!(grasps, 300);
}

/// Asserts that compiling the task `fetch` of `src` is refused with a message that says
/// `why`.
fn assert_fetch_refused(src: &str, why: &str) {
    let m = inline_model(src);
    let e = ctask_compile::hierarchy(&m, "fetch", Registry::with_builtins())
        .expect_err("the task is refused");
    assert!(e.message.contains(why), "{}", e.message);
}

#[test]
fn any_arguments_past_ten_thousand_combinations_are_refused() {
    let n = 150;
    let cubes: String = (0..n)
        .map(|i| {
            // A grid of 15 columns and 14 rows 6 cm apart, clear of `cube` in the middle.
            let x = -0.42 + 0.06 * f64::from(i % 15);
            let row = i / 15;
            let y = 0.06 * f64::from(row / 2 + 1) * if row % 2 == 0 { 1.0 } else { -1.0 };
            format!("  object k{i}: box(0.05, 0.05, 0.05) on t at ({x:.3}, {y:.3}) as cube\n")
        })
        .collect();
    let src = OUT_OF_REACH
        .replace("}\naction grab", &format!("{cubes}}}\naction grab"))
        .replace(
            "task fetch in far = grab(cube) goal attached(cube)",
            "action two(a: object, b: object) = sequence { }\ntask fetch in far = two(any cube, any cube)",
        );
    assert_fetch_refused(&src, "more than 10 000 combinations");
}

#[test]
fn a_call_graph_that_doubles_at_every_level_is_refused_at_the_node_budget() {
    // a0 calls a1 twice, a1 calls a2 twice, …: 2^20 calls of a20 from a file of 1.5 kB.
    let mut src = OUT_OF_REACH.replace("task fetch in far = grab(cube) goal attached(cube)", "");
    for i in 0..20 {
        src += &format!("action a{i}() = sequence {{ a{}() a{}() }}\n", i + 1, i + 1);
    }
    src += "action a20() = sequence { hand open }\ntask fetch in far = a0()\n";
    assert_fetch_refused(&src, "more than 500000 actions");
}

#[test]
fn a_robot_of_more_links_than_the_runtime_plans_for_is_refused_by_name() {
    // The arm of OUT_OF_REACH with its chain grown to the limit, then one link past it
    // (the base link and the hand's finger are links too).
    let chain = |joints: usize| {
        let links: String = (5..=joints)
            .map(|i| format!("    joint j{i} revolute axis z limit -1..1 link sphere(r: 0.01)\n"))
            .collect();
        OUT_OF_REACH.replace(
            "link cylinder(r: 0.04, h: 0.04)\n",
            &format!("link cylinder(r: 0.04, h: 0.04)\n{links}"),
        )
    };
    let at_limit = inline_model(&chain(ctask_compile::scene::MAX_LINKS - 2));
    let task = at_limit.task("fetch").expect("the task");
    let world = ctask_compile::task_world(&at_limit, task).expect("at the limit it builds");
    assert_eq!(
        world.scene.robot.links().len(),
        ctask_compile::scene::MAX_LINKS
    );
    let past = inline_model(&chain(ctask_compile::scene::MAX_LINKS - 1));
    let task = past.task("fetch").expect("the task");
    let e = ctask_compile::task_world(&past, task).expect_err("one link too many");
    assert!(
        e.contains("the robot `arm` has 2049 links") && e.contains("at most 2048"),
        "{e}"
    );
}

#[test]
fn a_robot_whose_links_hold_many_shapes_each_is_refused_by_its_shape_pairs() {
    // 60 links of 120 boxes: some 1 600 link pairs apart, 23 M pairs of boxes.
    let (links, shapes) = (60, 120);
    let boxes =
        "<collision><geometry><box size=\"0.01 0.01 0.01\"/></geometry></collision>".repeat(shapes);
    let mut urdf =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"l0\"/>\n");
    for i in 1..=links {
        urdf += &format!("<link name=\"l{i}\">{boxes}</link>\n");
        urdf += &format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        );
    }
    urdf += "</robot>\n";
    let src = "robot r = urdf \"r.urdf\" { }\nworld w { robot r at (0, 0) }\ntask t in w = sequence { }\n";
    let mut sources = SourceMap::new();
    let checked = check(
        &mut sources,
        "inline.ctask",
        src.as_bytes(),
        &mut ctask_check::ctask::MemoryLoader::new().with("r.urdf", urdf),
    );
    assert!(
        !has_errors(&checked.diagnostics),
        "{:?}",
        checked.diagnostics
    );
    let task = checked.model.task("t").expect("the task");
    let e = ctask_compile::task_world(&checked.model, task).expect_err("too many shape pairs");
    assert!(
        e.contains("pairs of collision shapes") && e.contains("at most 4194304"),
        "{e}"
    );
}

#[test]
fn predicates_that_use_the_one_before_twice_are_refused_past_the_term_budget() {
    // p0 is one test; each p(i + 1) uses p(i) twice: p20 is two million terms.
    let mut src = OUT_OF_REACH.replace(
        "task fetch in far = grab(cube) goal attached(cube)",
        "predicate p0(x: object) = attached(x)\n",
    );
    for i in 0..20 {
        src += &format!("predicate p{}(x: object) = p{i}(x) or not p{i}(x)\n", i + 1);
    }
    let short = format!("{src}task fetch in far = grab(cube) goal p3(cube)\n");
    let m = inline_model(&short);
    ctask_compile::hierarchy(&m, "fetch", Registry::with_builtins()).expect("16 terms compile");
    let long = format!("{src}task fetch in far = grab(cube) goal p20(cube)\n");
    assert_fetch_refused(&long, "expands to more than 100000 terms");
}

/// The objects a plan attaches, in order.
fn attached_objects(r: &RunReport) -> Vec<usize> {
    r.segments
        .iter()
        .filter_map(|(_, s)| match s {
            ctask_robot::Segment::Attach { object, .. } => Some(*object),
            _ => None,
        })
        .collect()
}

#[test]
fn a_filtered_any_moves_each_cup_once_and_the_quantified_goal_needs_no_names() {
    for seed in [1, 2, 3] {
        let r = assert_solved_and_valid("cups_tray.ctask", "cups_to_tray", seed);
        let mut moved = attached_objects(&r);
        moved.sort_unstable();
        assert_eq!(moved, vec![0, 1, 2, 3], "seed {seed}: each cup once");
    }
}

/// An automaton whose one branch leads on only when a fact holds that nothing sets.
const NEVER_OPEN: &str = concat!(
    "\nrobot arm {\n",
    arm_chain!(),
    r#"  config up: arm = [0, 0, 0, 0]
  config side: arm = [1.0, 0.5, 0.5, 0]
}
world lab {
  robot arm at (0, 0)
}
fact door_open()
task wait in lab = automaton {
  start here
  state here {
    move arm to side via birrt -> there when door_open()
  }
  state there {
    move arm to up via birrt -> done
  }
  accept done
}
task wait_unguarded in lab = automaton {
  start here
  state here {
    move arm to side via birrt -> there when door_open()
                               -> here
  }
  state there {
    move arm to up via birrt -> done
  }
  accept done
}
"#
);

#[test]
fn a_guard_the_action_cannot_change_is_read_before_the_action_runs() {
    let m = inline_model(NEVER_OPEN);
    let opts = RunOptions {
        max_iterations: Some(200),
        ..RunOptions::default()
    };
    // The motion cannot open the door: the branch is not started, so nothing is planned.
    let r = run_builtin(&m, "wait", &opts).expect("it compiles");
    assert!(!r.solved);
    assert_eq!(r.stopped, Some(ctask_core::StopReason::NoWork));
    assert_eq!(
        r.states, 1,
        "only the start state: {:?}",
        r.stats.per_action
    );
    // With a transition that always holds the branch runs, as before.
    let r = run_builtin(&m, "wait_unguarded", &opts).expect("it compiles");
    assert!(!r.solved);
    assert!(r.states > 1);
}

/// An arm whose one motion ends inside a block.
const INTO_THE_BLOCK: &str = concat!(
    "\nrobot arm {\n",
    arm_chain!(),
    r#"  config bent: arm = [0, 1.5, 0, 0]
}
world lab {
  robot arm at (0, 0)
  obstacle left:  box(0.3, 0.3, 0.3) at (0.45, 0, 0.9)
  obstacle right: box(0.3, 0.3, 0.3) at (-0.45, 0, 0.9)
}
task bend in lab = move arm to bent via birrt
"#
);

#[test]
fn an_unsolved_run_says_why_its_blocking_action_failed() {
    let m = inline_model(INTO_THE_BLOCK);
    let r = run_builtin(&m, "bend", &RunOptions::default()).expect("it compiles");
    assert!(!r.solved);
    let f = r.failing.clone().expect("a failing action");
    assert_eq!(f.stats.successes, 0);
    let last = f.last.clone().expect("a reason");
    assert!(
        last.starts_with("the target configuration is in collision: link `")
            && (last.ends_with("touches `left`") || last.ends_with("touches `right`")),
        "{last}"
    );
    assert_eq!(f.reasons.len(), 1, "{:?}", f.reasons);
    // The document carries the reasons too.
    let doc = document(&r, "inline.ctask", "bend", 1, false, false);
    let causes = &doc.failure.expect("a failure").causes;
    assert_eq!(causes.len(), 1);
    assert_eq!(causes[0].reason, last);
}

/// The points the tour's drives go to, in order, and the base's travel in the plane (m).
fn tour(r: &RunReport) -> (Vec<String>, f64) {
    let mut order = Vec::new();
    let mut travel = 0.0;
    for (name, seg) in &r.segments {
        let ctask_robot::Segment::Motion { group, path, .. } = seg else {
            continue;
        };
        if group != "base" {
            continue;
        }
        if let Some(to) = name
            .split("/drive_to(")
            .nth(1)
            .and_then(|s| s.split(')').next())
            .and_then(|s| s.split(", ").nth(1))
        {
            order.push(to.to_string());
        }
        for w in path.windows(2) {
            travel += (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        }
    }
    (order, travel)
}

#[test]
fn a_drive_that_costs_its_distance_visits_the_near_points_first() {
    let with = assert_solved_and_valid("inspection_tour.ctask", "inspect", 1);
    let (order, travel) = tour(&with);
    assert_eq!(order, ["near_post", "mid_post", "far_post"], "{order:?}");
    // The plan's sequence says what it costs: three drives of 1.581 m between the points.
    let plans: Vec<&str> = with
        .nodes
        .nodes
        .iter()
        .filter(|n| n.kind == "sequence" && n.name.contains("/plan of "))
        .map(|n| n.name.as_str())
        .collect();
    assert_eq!(plans, ["inspect/plan tour/plan of 3 steps, cost 4.743"]);
    // The same tour with steps counted instead: the planner drives to the far point first
    // and comes back, which travels farther.
    let text = std::fs::read_to_string(example("inspection_tour.ctask")).expect("the example");
    assert!(text.contains(" cost distance(a, b)"));
    let m = inline_model(&text.replace(" cost distance(a, b)", ""));
    let opts = RunOptions {
        seed: 1,
        timeout_s: None,
        max_iterations: Some(20_000),
        ..RunOptions::default()
    };
    let without = run_builtin(&m, "inspect", &opts).expect("the task compiles");
    assert!(without.solved, "{:?}", without.failing);
    let (order_unit, travel_unit) = tour(&without);
    assert_eq!(order_unit.len(), 3, "{order_unit:?}");
    assert_ne!(order_unit, order);
    assert!(travel < travel_unit, "{travel} m against {travel_unit} m");
}

#[test]
fn a_negative_cost_fails_the_plan_with_a_reason() {
    let text = std::fs::read_to_string(example("inspection_tour.ctask")).expect("the example");
    let m = inline_model(&text.replace(" cost distance(a, b)", " cost 1 - distance(a, b)"));
    let r = run_builtin(&m, "inspect", &RunOptions::default()).expect("the task compiles");
    assert!(!r.solved);
    let reasons = format!("{:?}", r.failing);
    assert!(
        reasons.contains("the cost of the symbolic step (drive ")
            && reasons.contains("is negative"),
        "{reasons}"
    );
}
