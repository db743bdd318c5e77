//! Record → JSON → read → validate on a small hand-built mobile manipulator, then one
//! corruption per test, each asserting which segment the finding names and why.

use ctask_compile::{RecordInput, record};
use ctask_geom::{
    CollisionConfig, JointKind, LinkId, Pose, RobotBuilder, Shape, VarLimit, Vector3, World,
};
use ctask_plan::{
    CompareOp, Comparison, DocExecution, DocGoal, DocSegment, DocStats, DocTraversal, Document,
    GoalCall, GoalCheck, Report, validate,
};
use ctask_robot::{GeoState, Movable, Scene, Segment};
use std::collections::{BTreeMap, BTreeSet};

/// A planar base (`base`) carrying a lift (`lift`, prismatic z) and a two-joint arm
/// (`j1`, `j2`, about z) at height 0.5 with a tool `tcp` at the arm's end and a one-finger
/// hand. A table (top at z 0.47) stands in front of the robot, a post behind it to its
/// right; a 4 cm cube lies on the table, 1 mm above its top.
fn scene() -> Scene {
    let mut b = RobotBuilder::new("mm");
    b.link("world")
        .link("base_link")
        .link("mast")
        .link("l1")
        .link("l2")
        .link("finger");
    b.geometry(
        "base_link",
        Shape::cuboid(0.2, 0.2, 0.1),
        Pose::translation(0.0, 0.0, 0.1),
    );
    b.geometry(
        "l1",
        Shape::cuboid(0.2, 0.02, 0.02),
        Pose::translation(0.2, 0.0, 0.0),
    );
    b.geometry(
        "l2",
        Shape::cuboid(0.15, 0.02, 0.02),
        Pose::translation(0.15, 0.0, 0.0),
    );
    b.geometry("finger", Shape::cuboid(0.01, 0.01, 0.01), Pose::identity());
    b.joint(
        "base",
        JointKind::Planar,
        "world",
        "base_link",
        Pose::identity(),
        VarLimit::planar(5.0),
    );
    b.joint(
        "lift",
        JointKind::Prismatic {
            axis: Vector3::z_axis(),
        },
        "base_link",
        "mast",
        Pose::translation(0.0, 0.0, 0.5),
        vec![VarLimit::new(0.0, 0.2)],
    );
    let about_z = JointKind::Revolute {
        axis: Vector3::z_axis(),
    };
    b.joint(
        "j1",
        about_z.clone(),
        "mast",
        "l1",
        Pose::identity(),
        vec![VarLimit::new(-3.0, 3.0)],
    );
    b.joint(
        "j2",
        about_z,
        "l1",
        "l2",
        Pose::translation(0.4, 0.0, 0.0),
        vec![VarLimit::new(-2.5, 2.5)],
    );
    b.joint(
        "finger",
        JointKind::Prismatic {
            axis: Vector3::y_axis(),
        },
        "l2",
        "finger",
        Pose::translation(0.3, 0.0, 0.0),
        vec![VarLimit::new(0.0, 0.04)],
    );
    b.tool("tcp", "l2", Pose::translation(0.3, 0.0, 0.0));
    b.hand("gripper", &["finger"], "tcp");
    b.group("base", &["base"]);
    b.group("arm", &["lift", "j1", "j2"]);
    b.group("hand", &["finger"]);
    let robot = b.build().expect("the test robot is a tree");
    let mut fixed = World::new();
    fixed
        .add_object(
            "table",
            Shape::cuboid(0.3, 0.5, 0.235),
            World::WORLD,
            Pose::translation(1.0, 0.0, 0.235),
        )
        .expect("valid table");
    fixed
        .add_object(
            "post",
            Shape::cuboid(0.1, 0.1, 0.5),
            World::WORLD,
            Pose::translation(0.0, -0.8, 0.5),
        )
        .expect("valid post");
    let collision = CollisionConfig {
        self_pairs: vec![(
            robot.link_by_name("base_link").expect("exists"),
            robot.link_by_name("l2").expect("exists"),
        )],
    };
    Scene {
        robot,
        fixed,
        movables: vec![Movable {
            name: "cube".into(),
            shape: Shape::cuboid(0.02, 0.02, 0.02),
        }],
        regions: Vec::new(),
        collision,
        max_step: 0.01,
        edge_cost: ctask_robot::EdgeCost::default(),
        hull_check: None,
    }
}

fn motion(scene: &Scene, group: &str, path: &[&[f64]]) -> Segment {
    let g = scene.robot.group_by_name(group).expect("a test group");
    Segment::Motion {
        group: group.into(),
        vars: scene.robot.group_vars(&g.joints),
        path: path.iter().map(|w| w.to_vec()).collect(),
    }
}

/// Swing the arm over the cube, grasp it 6 cm ahead of the tool frame, lift it, drive
/// 0.3 m to the left, lower it and put it down 1 cm lower (onto the table), mark it, and
/// swing the arm away.
fn plan(scene: &Scene) -> (GeoState, Vec<(String, Segment)>, GeoState) {
    let start = GeoState {
        q: vec![0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        objects: vec![Pose::translation(0.76, 0.0, 0.491)],
        held: vec![None],
        facts: BTreeSet::new(),
    };
    let l2 = scene.robot.link_by_name("l2").expect("exists");
    let placed = Pose::translation(0.76, 0.3, 0.49);
    let segments = vec![
        (
            "pick/approach".to_string(),
            motion(
                scene,
                "arm",
                &[&[0.0, 1.0, 0.0], &[0.0, 0.5, 0.0], &[0.0, 0.0, 0.0]],
            ),
        ),
        (
            "pick/grasp(cube)/attach".into(),
            Segment::Attach {
                object: 0,
                link: l2,
            },
        ),
        (
            "pick/lift".into(),
            motion(scene, "arm", &[&[0.0, 0.0, 0.0], &[0.05, 0.0, 0.0]]),
        ),
        (
            "place/drive".into(),
            motion(
                scene,
                "base",
                &[&[0.0, 0.0, 0.0], &[0.0, 0.15, 0.0], &[0.0, 0.3, 0.0]],
            ),
        ),
        (
            "place/lower".into(),
            motion(scene, "arm", &[&[0.05, 0.0, 0.0], &[0.01, 0.0, 0.0]]),
        ),
        (
            "place/release(cube)/detach".into(),
            Segment::Detach {
                object: 0,
                pose: placed,
            },
        ),
        (
            "place/mark".into(),
            Segment::Fact {
                fact: "(on cube table)".into(),
                value: true,
            },
        ),
        (
            "retreat".into(),
            motion(scene, "arm", &[&[0.01, 0.0, 0.0], &[0.01, 0.5, 0.0]]),
        ),
    ];
    let end = GeoState {
        q: vec![0.0, 0.3, 0.0, 0.01, 0.5, 0.0, 0.0],
        objects: vec![placed],
        held: vec![None],
        facts: ["(on cube table)".to_string()].into_iter().collect(),
    };
    (start, segments, end)
}

fn goal_check() -> GoalCheck {
    let call = |name: &str, args: &[&str]| GoalCall {
        name: name.into(),
        args: args.iter().map(|s| s.to_string()).collect(),
    };
    GoalCheck::And(vec![
        GoalCheck::Pred(call("resting_on", &["cube", "table"])),
        GoalCheck::Fact("(on cube table)".into()),
        GoalCheck::Compare(Comparison {
            measure: "distance".into(),
            args: vec!["cube".into(), "post".into()],
            op: CompareOp::Gt,
            value: 1.0,
        }),
        GoalCheck::Not(Box::new(GoalCheck::Pred(call("attached", &["cube"])))),
        GoalCheck::Pred(call("hand_empty", &["gripper"])),
    ])
}

fn recorded() -> Document {
    recorded_in(&scene())
}

fn recorded_in(scene: &Scene) -> Document {
    let scene = scene.clone();
    let (start, segments, end) = plan(&scene);
    record(RecordInput {
        source: "tests/record_validate.rs",
        task: "move_cube",
        seed: 7,
        solved: true,
        scene: &scene,
        start: &start,
        segments: &segments,
        final_state: &end,
        stats: DocStats {
            iterations: 12,
            states: 9,
            motion_calls: 5,
            collision_checks: 0,
            symbolic_plans: 0,
            planning_s: 0.01,
            resolution: scene.max_step,
            time_s: Some(BTreeMap::from([("motion".to_string(), 0.005)])),
        },
        goal: DocGoal {
            satisfied: true,
            expr: "(on cube table)".into(),
            check: Some(goal_check()),
        },
        failure: None,
        tree: None,
        execution: None,
        robot_source: None,
    })
}

/// The recorded document after a trip through its JSON text.
fn document() -> Document {
    Document::from_json(&recorded().to_json_pretty()).expect("the recorder writes readable JSON")
}

/// The only finding of an invalid report.
fn only_finding(report: &Report) -> &ctask_plan::Finding {
    assert!(!report.ok, "expected findings:\n{report}");
    assert_eq!(report.findings.len(), 1, "{report}");
    &report.findings[0]
}

fn path_mut(doc: &mut Document, segment: usize) -> &mut Vec<Vec<f64>> {
    match &mut doc.segments[segment] {
        DocSegment::Motion { path, .. } => path,
        other => panic!("segment {segment} is a {} segment", other.kind()),
    }
}

#[test]
fn a_recorded_plan_reads_back_and_validates() {
    let doc = document();
    assert_eq!(
        doc.joints,
        ["base.x", "base.y", "base.yaw", "lift", "j1", "j2", "finger"]
    );
    assert_eq!(doc.groups["arm"], ["lift", "j1", "j2"]);
    assert_eq!(doc.world.objects.len(), 3);
    assert_eq!(
        doc.world.robot.self_collision,
        [["base_link".to_string(), "l2".to_string()]]
    );
    assert_eq!(doc.final_state.facts, ["(on cube table)"]);
    let report = validate(&doc);
    assert!(report.ok, "{report}");
    assert!(report.notes.is_empty(), "{report}");
    assert_eq!(report.checked.segments, 8);
    // The base drives 0.3 m at 0.01: 30 states, plus its start.
    assert!(report.checked.states_checked > 31, "{report}");
    assert!(
        report
            .to_string()
            .starts_with("plan is valid (8 segments, ")
    );
}

#[test]
fn json_round_trip_is_byte_identical() {
    let first = recorded().to_json_pretty();
    let again = Document::from_json(&first)
        .expect("readable")
        .to_json_pretty();
    assert_eq!(first, again);
    assert!(first.contains(r#""format": "ctask-plan/1""#));
    assert!(first.contains(r#""kind": "motion""#));
    assert!(first.contains(r#""final": {"#));
}

#[test]
fn a_discontinuous_waypoint_is_found() {
    let mut doc = document();
    path_mut(&mut doc, 2)[0][0] = 0.02;
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, Some(2));
    assert_eq!(f.action.as_deref(), Some("pick/lift"));
    assert!(
        f.message
            .starts_with("waypoint 0 puts `lift` at 0.02 but the plan has it at 0"),
        "{f}"
    );
    assert!(report.notes[0].contains("stopped at segment 2"), "{report}");
}

#[test]
fn a_joint_beyond_its_limit_is_found() {
    let mut doc = document();
    path_mut(&mut doc, 0)[1][1] = 3.5;
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, Some(0));
    assert_eq!(
        f.message,
        "waypoint 1: `j1` is 3.5, outside its limits [-3, 3]"
    );
}

#[test]
fn a_motion_through_the_obstacle_names_the_parts() {
    let mut doc = document();
    *path_mut(&mut doc, 3) = vec![vec![0.0, 0.0, 0.0], vec![0.0, -0.8, 0.0]];
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, Some(3));
    assert_eq!(f.action.as_deref(), Some("place/drive"));
    // The base's near face (y -0.2) meets the post's (y -0.7) after 0.5 of the 0.8 m, at
    // state 50 of 80, where rounding decides whether they touch; state 51 overlaps.
    assert_eq!(
        f.message,
        "link `base_link` (shape 0) touches fixed object `post` between waypoints 0 and 1 at t = 0.637 (state 51 of 80)"
    );
}

#[test]
fn attaching_from_far_away_is_found() {
    let mut doc = document();
    path_mut(&mut doc, 0).pop();
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, Some(1));
    assert_eq!(
        f.to_string(),
        "segment 1 (pick/grasp(cube)/attach): the hand's tool frame is 0.366 m from cube (at most 0.1 m)"
    );
}

#[test]
fn detaching_an_object_not_held_is_found() {
    let mut doc = document();
    doc.segments.insert(
        0,
        DocSegment::Detach {
            action: "oops/detach".into(),
            object: "cube".into(),
            pose: [0.76, 0.0, 0.491, 1.0, 0.0, 0.0, 0.0],
        },
    );
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, Some(0));
    assert_eq!(f.message, "`cube` is not held, so it cannot be detached");
}

#[test]
fn detaching_far_from_the_hand_is_found() {
    let mut doc = document();
    let DocSegment::Detach { pose, .. } = &mut doc.segments[5] else {
        panic!("segment 5 is the detach");
    };
    pose[2] = 0.40;
    let f = only_finding(&validate(&doc)).clone();
    assert_eq!(f.segment, Some(5));
    assert_eq!(
        f.message,
        "the detach pose is 0.101 m from where link `l2` holds cube (at most 0.05 m)"
    );
}

#[test]
fn a_final_state_mismatch_is_found() {
    let mut doc = document();
    doc.final_state.q[4] = 0.4;
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, None);
    assert_eq!(
        f.message,
        "final: `j1` is 0.5 after the replay but the document says 0.4"
    );
    let mut doc = document();
    doc.final_state
        .objects
        .insert("cube".into(), [0.76, 0.3, 0.52, 1.0, 0.0, 0.0, 0.0]);
    let report = validate(&doc);
    assert!(
        only_finding(&report)
            .message
            .starts_with("final: `cube` is not where the replay leaves it"),
        "{report}"
    );
}

#[test]
fn a_false_goal_check_in_a_solved_run_is_found() {
    let mut doc = document();
    doc.goal.check = Some(GoalCheck::Pred(GoalCall {
        name: "resting_on".into(),
        args: vec!["cube".into(), "post".into()],
    }));
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, None);
    assert_eq!(
        f.message,
        "the run is marked solved but the goal check is false on the final state: (on cube table)"
    );
}

#[test]
fn an_extern_goal_is_a_note_not_a_finding() {
    let mut doc = document();
    doc.goal.check = Some(GoalCheck::Extern(GoalCall {
        name: "looks_tidy".into(),
        args: vec!["table".into()],
    }));
    let report = validate(&doc);
    assert!(report.ok, "{report}");
    assert_eq!(
        report.notes,
        [
            "the goal check could not be decided: extern `looks_tidy(table)` can only be decided by the runtime"
        ]
    );
}

#[test]
fn malformed_json_names_line_and_column() {
    let text = recorded().to_json_pretty();
    let broken = text.replacen("\"seed\": 7,", "\"seed\": 7", 1);
    let err = Document::from_json(&broken).expect_err("a missing comma");
    assert!(
        err.starts_with("the plan document is not valid JSON: "),
        "{err}"
    );
    assert!(err.contains(" at line 6 column 3"), "{err}");
    let wrong = text.replacen("\"seed\": 7,", "\"seed\": \"seven\",", 1);
    let err = Document::from_json(&wrong).expect_err("a string seed");
    assert!(
        err.starts_with("the plan document does not match the ctask-plan/1 format: invalid type"),
        "{err}"
    );
    assert!(err.contains("line 5 column"), "{err}");
    let err = Document::from_json(&text[..text.len() / 2]).expect_err("cut short");
    assert!(err.starts_with("the plan document ends early"), "{err}");
    let other = text.replacen("ctask-plan/1", "ctask-plan/9", 1);
    assert_eq!(
        Document::from_json(&other).expect_err("another version"),
        "the plan document has format `ctask-plan/9`; this reader understands `ctask-plan/1`"
    );
}

#[test]
fn an_unknown_group_is_found() {
    let mut doc = document();
    let DocSegment::Motion { group, .. } = &mut doc.segments[0] else {
        panic!("segment 0 is a motion");
    };
    *group = "arms".into();
    let f = only_finding(&validate(&doc)).clone();
    assert_eq!(f.segment, Some(0));
    assert_eq!(
        f.message,
        "unknown group `arms` (the robot's groups: base, arm, hand)"
    );
}

#[test]
fn nan_in_a_path_is_found() {
    let mut doc = document();
    path_mut(&mut doc, 3)[1][0] = f64::NAN;
    let f = only_finding(&validate(&doc)).clone();
    assert_eq!(f.segment, Some(3));
    assert_eq!(
        f.message,
        "waypoint 1: `base.x` is NaN, not a finite number"
    );
    // NaN has no JSON form: written out it becomes null, which the reader refuses.
    let err = Document::from_json(&doc.to_json_pretty()).expect_err("null in a path");
    assert!(err.contains("invalid type: null, expected f64"), "{err}");
}

#[test]
fn a_joint_with_a_missing_parent_link_is_found() {
    let mut doc = document();
    let j1 = doc
        .world
        .robot
        .joints
        .iter_mut()
        .find(|j| j.name == "j1")
        .expect("j1 is recorded");
    j1.parent = "torso".into();
    let report = validate(&doc);
    let f = only_finding(&report);
    assert_eq!(f.segment, None);
    assert_eq!(
        f.message,
        "the robot `mm` is malformed: joint `j1` names parent link `torso`, which is not one of the robot's links"
    );
    assert_eq!(report.checked.segments, 0);
}

#[test]
fn a_plan_past_the_validators_state_budget_is_refused_before_any_check() {
    // One pair of waypoints past the per-pair bound.
    let mut doc = document();
    doc.stats.resolution = 1e-7;
    let report = validate(&doc);
    let f = only_finding(&report);
    assert!(
        f.message.contains("5.000e6 steps of 0.0000001 apart"),
        "{f}"
    );
    assert_eq!(report.checked.states_checked, 0);
    // Twelve pairs of 500 000 states each: within the per-pair bound, past the total.
    let mut doc = document();
    doc.stats.resolution = 1e-6;
    let path = path_mut(&mut doc, 0);
    path.truncate(1);
    for k in 0..12 {
        let j1 = if k % 2 == 0 { 0.5 } else { 1.0 };
        path.push(vec![0.0, j1, 0.0]);
    }
    let report = validate(&doc);
    let f = only_finding(&report);
    assert!(
        f.message.contains("more than 5000000 interpolated states"),
        "{f}"
    );
    assert_eq!(report.checked.states_checked, 0, "counted, not checked");
}

#[test]
fn pairs_left_out_stand_for_the_pairs_checked_when_they_are_fewer() {
    let doc = document();
    let links: Vec<String> = doc
        .world
        .robot
        .links
        .iter()
        .map(|l| l.name.clone())
        .collect();
    let listed = doc.world.robot.self_collision.clone();
    assert_eq!(listed.len(), 1);
    let mut except = Vec::new();
    for (i, a) in links.iter().enumerate() {
        for b in &links[i + 1..] {
            let pair = [a.clone(), b.clone()];
            if !listed.contains(&pair) {
                except.push(pair);
            }
        }
    }
    // The same check written the other way: the one pair, as all but the rest.
    let mut other = doc.clone();
    other.world.robot.self_collision.clear();
    other.world.robot.self_collision_except = Some(except.clone());
    let (a, b) = (validate(&doc), validate(&other));
    assert!(b.ok, "{b}");
    assert_eq!(a.checked.states_checked, b.checked.states_checked);
    // Both lists at once are refused.
    other.world.robot.self_collision = listed;
    assert!(!validate(&other).ok);
    // The recorder writes the pairs left out when it checks most of them.
    let mut scene = scene();
    let n = scene.robot.links().len();
    scene.collision.self_pairs = (0..n)
        .flat_map(|a| (a + 1..n).map(move |b| (LinkId::from_idx(a), LinkId::from_idx(b))))
        .filter(|&(a, b)| (a.idx(), b.idx()) != (0, 1))
        .collect();
    let doc = recorded_in(&scene);
    assert!(doc.world.robot.self_collision.is_empty());
    assert_eq!(
        doc.world.robot.self_collision_except,
        Some(vec![[links[0].clone(), links[1].clone()]])
    );
    let back = Document::from_json(&doc.to_json_pretty()).expect("reads back");
    assert_eq!(back, doc);
}

/// The joint-space length of a motion (the steps of these plans are short, so no variable
/// wraps within one), 0 for a segment that moves nothing.
fn length(seg: &DocSegment) -> f64 {
    let DocSegment::Motion { path, .. } = seg else {
        return 0.0;
    };
    path.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (b - a) * (b - a))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

/// The plan's segments as a trace the robot drove: the first motion forward, back and
/// forward again, then the rest of the plan after planning, every edge costing its
/// joint-space length.
fn with_trace(mut doc: Document) -> Document {
    let mut trace = Vec::new();
    let step = |seg: &DocSegment, forward: bool, after_plan: bool| DocTraversal {
        forward,
        iteration: if after_plan { 0 } else { 1 },
        after_plan,
        cost: length(seg),
        segment: seg.clone(),
    };
    let first = doc.segments[0].clone();
    let DocSegment::Motion { mut path, .. } = first.clone() else {
        panic!("the plan starts with a motion")
    };
    path.reverse();
    let back = match first.clone() {
        DocSegment::Motion { action, group, .. } => DocSegment::Motion {
            action,
            group,
            path,
        },
        other => other,
    };
    trace.push(step(&first, true, false));
    trace.push(step(&back, false, false));
    trace.push(step(&first, true, true));
    for seg in &doc.segments[1..] {
        trace.push(step(seg, true, true));
    }
    let cost: f64 = trace.iter().map(|t| t.cost).sum();
    let after: f64 = trace.iter().filter(|t| t.after_plan).map(|t| t.cost).sum();
    doc.execution = Some(DocExecution {
        traversal: "greedy".into(),
        rate: 0.25,
        edge_cost: "length".into(),
        cost,
        cost_after_plan: Some(after),
        trace,
    });
    doc
}

#[test]
fn a_document_without_a_trace_writes_none_and_one_with_a_reversal_validates() {
    assert!(!recorded().to_json_pretty().contains("\"execution\""));
    let doc = with_trace(document());
    let doc = Document::from_json(&doc.to_json_pretty()).expect("reads back");
    let report = validate(&doc);
    assert!(report.ok, "{report}");
    assert_eq!(report.checked.executed, 10);
}

#[test]
fn a_trace_that_skips_the_way_back_or_miscounts_its_cost_is_found() {
    let mut doc = with_trace(document());
    let x = doc.execution.as_mut().expect("a trace");
    // Forward twice: the second drive starts at the first one's end, not at the start.
    x.trace[1] = x.trace[0].clone();
    let report = validate(&doc);
    let f = only_finding(&report);
    assert!(f.message.starts_with("executed edge 1"), "{report}");
    assert!(f.message.contains("waypoint 0 puts"), "{report}");

    let mut doc = with_trace(document());
    let x = doc.execution.as_mut().expect("a trace");
    x.cost += 1.0;
    let report = validate(&doc);
    assert!(
        only_finding(&report).message.contains("execution.cost"),
        "{report}"
    );

    // An edge's cost must be what its path measures under the document's model.
    let mut doc = with_trace(document());
    let x = doc.execution.as_mut().expect("a trace");
    x.edge_cost = "duration:arm=0.5".into();
    let report = validate(&doc);
    assert!(
        only_finding(&report).message.contains("its path measures"),
        "{report}"
    );
    let mut doc = with_trace(document());
    doc.execution.as_mut().expect("a trace").edge_cost = "speed".into();
    assert!(
        only_finding(&validate(&doc))
            .message
            .contains("execution.edge_cost"),
        "bad model"
    );

    // A solved run's trace must end where the plan does.
    let mut doc = with_trace(document());
    let x = doc.execution.as_mut().expect("a trace");
    let last = x.trace.pop().expect("a last edge");
    x.cost -= last.cost;
    x.cost_after_plan = x.cost_after_plan.map(|c| c - last.cost);
    let report = validate(&doc);
    assert!(!report.ok, "{report}");
    assert!(
        report
            .findings
            .iter()
            .all(|f| f.message.starts_with("the executed trace's end")),
        "{report}"
    );
}

#[test]
fn the_floor_is_recorded_and_an_arm_through_it_is_found() {
    // On the floor at z = 0 the base stands on it (its box reaches down to z = 0): the
    // plan is valid, and the document says where the floor is.
    let mut on_floor = scene();
    on_floor.fixed.set_floor(Some(0.0));
    let json = recorded_in(&on_floor).to_json_pretty();
    let doc = Document::from_json(&json).expect("readable");
    assert_eq!(doc.world.floor, Some(ctask_plan::DocFloor { z: 0.0 }));
    let report = validate(&doc);
    assert!(report.ok, "{report}");
    // A document without the floor has none, as one from a world with `floor none`.
    assert_eq!(document().world.floor, None);
    // The floor at the arm's height: the arm (at z 0.48..0.52) is in it from the first
    // motion on, while the base below it stands on it and is no finding.
    let mut raised = doc.clone();
    raised.world.floor = Some(ctask_plan::DocFloor { z: 0.5 });
    let report = validate(&raised);
    assert!(!report.ok, "{report}");
    let f = &report.findings[0];
    assert_eq!(f.segment, Some(0), "{report}");
    assert!(
        f.message
            .starts_with("link `l1` (shape 0) touches the floor"),
        "{}",
        f.message
    );
    // Just above where the cube is put down (its bottom at 0.47, 1 cm lower than it was
    // carried), and below all the robot holds and moves: only the release is a finding.
    let mut sunk = doc;
    sunk.world.floor = Some(ctask_plan::DocFloor { z: 0.4705 });
    let report = validate(&sunk);
    let f = only_finding(&report);
    assert_eq!(f.segment, Some(5), "{report}");
    assert_eq!(f.message, "`cube` is released 0.0005 m below the floor");
}
