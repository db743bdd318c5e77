//! The typed model of the examples: what the runtime will read, in metres and radians.

use std::path::Path;

use ctask_check::ctask::{SourceLoader, check};
use ctask_check::model::*;
use ctask_syntax::{SourceMap, has_errors};

/// Reads the files an example names from the repository, as the CLI does.
struct Files;

impl SourceLoader for Files {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        let p = Path::new(from).parent().unwrap_or(Path::new("")).join(path);
        std::fs::read(&p)
            .map(|b| (p.display().to_string(), b))
            .map_err(|e| e.to_string())
    }
}

fn model(example: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(example);
    let bytes = std::fs::read(&path).expect("the example exists");
    let mut sources = SourceMap::new();
    let checked = check(
        &mut sources,
        &path.display().to_string(),
        &bytes,
        &mut Files,
    );
    assert!(
        !has_errors(&checked.diagnostics),
        "{example}: {:?}",
        checked.diagnostics
    );
    checked.model
}

/// Checks a self-contained program given as text (no file it imports exists).
fn check_text(src: &str) -> ctask_check::ctask::Checked {
    let mut sources = SourceMap::new();
    check(
        &mut sources,
        "inline.ctask",
        src.as_bytes(),
        &mut ctask_check::ctask::MemoryLoader::new(),
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn pick_place_robot_is_a_kinematic_description() {
    let m = model("pick_place.ctask");
    let r = m.robot("mm").expect("the robot");
    assert_eq!(r.source, RobotSource::Inline);
    let base = r.base.as_ref().expect("a planar base");
    assert_eq!((base.x.lo, base.x.hi, base.yaw), (-5.0, 5.0, None));
    assert_eq!(r.joints.len(), 7);
    let arm = r.group("arm").expect("the chain is a group");
    assert_eq!(r.groups[arm.idx()].dof(), 7);
    assert_eq!(r.groups[r.group("base").expect("base").idx()].dof(), 3);
    // The first joint sits where the chain is mounted; each later one at the end of the
    // link before it.
    assert_eq!(r.joints[0].origin.translation, [0.2, 0.0, 0.4]);
    assert_eq!(r.joints[1].origin.translation, [0.0, 0.0, 0.10]);
    assert_eq!(r.joints[0].parent, LinkId(0));
    assert_eq!(r.joints[1].parent, r.joints[0].child);
    assert!(close(r.joints[0].limits.hi, 170f64.to_radians()));
    assert_eq!(r.joints[1].axis, [0.0, 1.0, 0.0]);
    let (shape, pose) = r.links[r.joints[1].child.idx()].shapes[0].clone();
    assert_eq!(
        shape,
        Shape::Capsule {
            radius: 0.05,
            length: 0.35
        }
    );
    assert!(close(pose.translation[2], 0.175));
    let h = &r.hands[r.hand("gripper").expect("the hand").idx()];
    assert_eq!(h.link, r.joints[6].child);
    assert_eq!(h.group, Some(arm));
    assert_eq!(
        (h.open, h.closed, h.tcp.translation),
        (0.08, 0.0, [0.0, 0.0, 0.12])
    );
    let tuck = r.config(arm, "tuck").expect("tuck");
    assert_eq!(tuck.values.len(), 7);
}

#[test]
fn pick_place_world_places_the_glass_on_its_table() {
    let m = model("pick_place.ctask");
    let w = m.world("kitchen").expect("the world");
    let s = w.scene().expect("a scene");
    assert_eq!(s.robots.len(), 1);
    let glass = &s.entities[s.entity("glass").expect("glass").idx()];
    assert_eq!(glass.kind, EntityKind::Object);
    assert_eq!(glass.class.as_deref(), Some("glass"));
    assert_eq!(glass.on, s.entity("table_a"));
    // On top of the table: table centre 0.72 + half its thickness + half the glass.
    assert!(close(glass.pose.translation[0], 2.1));
    assert!(close(glass.pose.translation[2], 0.72 + 0.025 + 0.06));
    let t = m.task("move_glass").expect("the task");
    assert_eq!(t.world.idx(), 0);
    assert!(matches!(
        t.goal,
        Some(Cond::Builtin {
            name: "resting_on",
            ..
        })
    ));
    let ExprKind::Call { action, args } = &t.body.kind else {
        panic!("the task calls pick_place")
    };
    assert_eq!(m.actions[action.idx()].name, "pick_place");
    assert_eq!(
        args,
        &[Term::Entity("glass".into()), Term::Entity("table_b".into())]
    );
}

#[test]
fn actions_keep_their_planning_options() {
    let m = model("pick_place.ctask");
    let place = m.action("place").expect("place");
    let ExprKind::Sequence(steps) = &place.body.kind else {
        panic!("a sequence")
    };
    let ExprKind::Tsr(t) = &steps[0].kind else {
        panic!("a TSR first")
    };
    let TsrExpr {
        group,
        tsr,
        planning,
        hold,
    } = &**t;
    assert_eq!(group, "arm");
    assert_eq!(*hold, [false; 6], "a place holds nothing on the way");
    assert_eq!(planning.planner, "cbirrt");
    assert_eq!(planning.count, 8);
    assert_eq!(
        tsr.frame,
        Frame::Entity(Term::Param(ParamId(1)), Anchor::Top)
    );
    assert_eq!(tsr.bounds[0], Some(Interval { lo: -0.3, hi: 0.3 }));
    assert_eq!(tsr.bounds[2], Some(Interval::point(0.07)));
    assert_eq!(tsr.bounds[5], None);
    let drive = m.action("drive_near").expect("drive_near");
    let ExprKind::Poses(p) = &drive.body.kind else {
        panic!("a sampled pose set")
    };
    let PosesExpr {
        group,
        sampler,
        builtin,
        planning,
        ..
    } = &**p;
    assert_eq!(
        (group.as_str(), sampler.as_str(), *builtin),
        ("base", "ring", true)
    );
    assert_eq!((planning.count, planning.budget), (20, Some(2.0)));
}

#[test]
fn blocks_plan_is_instantiated_with_the_world_objects() {
    let m = model("blocks_rearrange.ctask");
    let d = &m.domains[0];
    let b = d.binding.as_ref().expect("bound");
    assert_eq!(b.predicates.len(), 4);
    assert_eq!(b.actions.len(), 4);
    let t = m.task("rearrange").expect("the task");
    assert_eq!(t.plans.len(), 1);
    let inst = &t.plans[0];
    let names: Vec<&str> = inst.task.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["t", "a", "b", "c"]);
    assert!(
        inst.task.init.is_empty(),
        "the runtime evaluates the initial state"
    );
    let scene = m.worlds[t.world.idx()].scene().expect("a scene");
    for (i, o) in inst.task.objects.iter().enumerate() {
        let e = inst
            .entity(ctask_strips::ObjectId(i as u32))
            .expect("an entity");
        assert!(scene.entities[e.idx()].name.eq_ignore_ascii_case(&o.name));
    }
    assert!(matches!(t.goal, Some(Cond::And(ref v)) if matches!(v[0], Cond::Bound { .. })));
}

#[test]
fn table_clearing_is_a_repetition_over_a_parallel() {
    let m = model("table_clearing.ctask");
    let t = m.task("clear_table").expect("the task");
    let ExprKind::Sequence(steps) = &t.body.kind else {
        panic!("a sequence")
    };
    let ExprKind::Repeat { until, body } = &steps[0].kind else {
        panic!("a repetition first")
    };
    assert!(matches!(
        **until,
        Cond::Builtin {
            name: "at_edge",
            ..
        }
    ));
    let ExprKind::Parallel(alts) = &body.kind else {
        panic!("over a parallel")
    };
    let ExprKind::Call { args, .. } = &alts[0].kind else {
        panic!("a call")
    };
    assert_eq!(args[0], Term::Any(Selector::Class("glass".into())));
}

#[test]
fn three_glasses_reads_its_robot_from_urdf_and_runs_an_automaton() {
    let m = model("three_glasses_bin.ctask");
    let r = m.robot("mm").expect("the robot");
    assert!(matches!(&r.source, RobotSource::Urdf(p) if p.ends_with("mm7.urdf")));
    assert_eq!(r.links[0].name, "base_link");
    assert_eq!(r.joints.len(), 8);
    assert_eq!(r.joints[7].kind, JointKind::Fixed);
    let arm = r.group("arm").expect("named in the .ctask file");
    assert_eq!(r.groups[arm.idx()].dof(), 7);
    let hand = &r.hands[0];
    assert_eq!(r.links[hand.link.idx()].name, "tool");
    // The PDDL form: one plan instance over the three glasses.
    let t = m.task("bin_glasses").expect("the task");
    assert!(matches!(t.body.kind, ExprKind::Plan(_)));
    assert_eq!(t.plans.len(), 1);
    assert_eq!(t.plans[0].entities.iter().flatten().count(), 3);
    let t = m.task("bin_glasses_automaton").expect("the automaton form");
    let ExprKind::Automaton(a) = &t.body.kind else {
        panic!("an automaton")
    };
    assert_eq!(a.states.len(), 2);
    assert_eq!(a.states[a.start.idx()].name, "fill");
    assert_eq!(a.accepting.len(), 1);
    let ts = &a.states[a.start.idx()].branches[0].transitions;
    assert_eq!(ts.len(), 2);
    assert!(ts[0].guard.is_some() && ts[1].guard.is_none());
}

#[test]
fn gates_world_keeps_its_parameters() {
    let m = model("gates.ctask");
    let WorldKind::Gates(g) = &m.worlds[0].kind else {
        panic!("a gate world")
    };
    assert_eq!(
        (g.walls, g.gates, g.open, g.step, g.dirichlet, g.seed),
        (8, 3, 0.2, 0.3, 1.0, 1)
    );
    assert_eq!(m.tasks[0].body.kind, ExprKind::Traverse);
    assert_eq!(m.tasks[0].robot, None);
}

/// A chain mounted on another chain without `at` starts where that chain's last link ends,
/// as a later joint within one chain starts where the previous link ends; with `at`, the
/// offset is in the last link's frame.
#[test]
fn a_chain_on_a_chain_starts_at_the_end_of_its_last_link() {
    let src = "robot r {
  chain torso from base { joint t1 revolute link capsule(r: 0.05, len: 0.4) }
  chain arm from torso { joint a1 revolute link capsule(r: 0.04, len: 0.3) joint a2 revolute }
  chain head from torso at (0, 0, 0.1) { joint h1 revolute }
}
";
    let checked = check_text(src);
    assert!(
        !has_errors(&checked.diagnostics),
        "{:?}",
        checked.diagnostics
    );
    let r = &checked.model.robots[0];
    let z = |name: &str| {
        r.joints
            .iter()
            .find(|j| j.name == name)
            .map(|j| j.origin.translation[2])
            .expect("a joint of the robot")
    };
    // Within a chain: a2 sits at the end of a1's link.
    assert!(close(z("a2"), 0.3), "{}", z("a2"));
    // On a chain: arm's first joint sits at the end of torso's last link.
    assert!(close(z("a1"), 0.4), "{}", z("a1"));
    // With `at`: the offset in torso's last link frame, nothing added.
    assert!(close(z("h1"), 0.1), "{}", z("h1"));
}

/// An import that cannot be read is the one error reported: the names it would have
/// defined are not reported as unknown, and the import's error says how many were left
/// out.
#[test]
fn a_missing_import_is_the_root_error_without_a_cascade() {
    let src = "import \"nothere.ctask\"\n\ntask t in lab = grasp(cup) goal attached(cup)\n";
    let checked = check_text(src);
    let errors: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.severity == ctask_syntax::Severity::Error)
        .collect();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].code, "C0901");
    assert!(
        errors[0]
            .hint
            .as_deref()
            .is_some_and(|h| h.contains("3 unknown names are not reported")),
        "{errors:?}"
    );
}

#[test]
fn panda_takes_its_groups_states_and_collision_pairs_from_its_srdf() {
    let m = model("panda_pick_place.ctask");
    let r = m.robot("panda").expect("the robot");
    assert!(r.srdf.as_deref().is_some_and(|p| p.ends_with("panda.srdf")));
    // The SRDF's chain from link0 to link8 is the seven revolute joints.
    let arm = r.group("panda_arm").expect("the SRDF's group");
    let GroupKind::Joints(joints) = &r.groups[arm.idx()].kind else {
        panic!("a group of joints")
    };
    let names: Vec<&str> = joints
        .iter()
        .map(|j| r.joints[j.idx()].name.as_str())
        .collect();
    assert_eq!(names.len(), 7);
    assert_eq!(names[0], "panda_joint1");
    assert_eq!(names[6], "panda_joint7");
    let ready = r.config(arm, "ready").expect("the SRDF's state");
    assert_eq!(ready.values[3], -2.356);
    let pairs = r.disabled_pairs.as_ref().expect("the SRDF's pairs");
    let named = |a: &str, b: &str| {
        pairs.iter().any(|(x, y)| {
            let (x, y) = (&r.links[x.idx()].name, &r.links[y.idx()].name);
            (x == a && y == b) || (x == b && y == a)
        })
    };
    assert!(named("panda_link0", "panda_link1"));
    assert!(named("panda_hand", "panda_leftfinger"));
    assert!(!named("panda_link0", "panda_hand"));
    // The hand opens and closes by the URDF's two sliding finger joints.
    let hand = &r.hands[0];
    assert_eq!(hand.fingers.len(), 2);
    assert_eq!(r.joints[hand.fingers[0].idx()].name, "panda_finger_joint1");
    assert_eq!(r.links[hand.link.idx()].name, "panda_hand");
    // The robot starts in `ready`.
    let w = m.world("shelf_scene").expect("the world");
    let p = &w.scene().expect("a scene").robots[0];
    assert_eq!(p.config.as_ref().map(|(g, _)| *g), Some(arm));
    let t = m.task("can_to_table").expect("the task");
    let ExprKind::Sequence(steps) = &t.body.kind else {
        panic!("a sequence")
    };
    assert_eq!(steps.len(), 3);
}
