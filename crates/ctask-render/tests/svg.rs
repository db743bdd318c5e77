//! The pictures as a reader sees them: each SVG parses as XML and holds the elements its
//! document calls for, one test per kind of element; documents that cannot be drawn give
//! an error that names what is wrong. The plan documents in `tests/data` were written by
//! `ctask run examples/pick_place.ctask --tree --no-timing` (with `--execute` for the
//! second).

use ctask_plan::{DocSegment, Document};
use ctask_render::{RenderError, gates, hierarchy, plan_view, tree};

fn doc(name: &str) -> Document {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("the test document is readable");
    Document::from_json(&text).expect("the test document is a plan document")
}

/// Every element of `svg` named `tag` whose attribute `attr` is `value`.
fn count(svg: &roxmltree::Document, tag: &str, attr: &str, value: &str) -> usize {
    svg.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute(attr) == Some(value))
        .count()
}

fn texts(svg: &roxmltree::Document) -> Vec<String> {
    svg.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect()
}

fn parse(text: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(text).expect("the SVG is well-formed XML")
}

fn plan_svg() -> String {
    plan_view::render(&doc("pick_place_tree.json")).expect("the plan draws")
}

#[test]
fn the_plan_view_draws_every_object_in_both_panels() {
    let text = plan_svg();
    let svg = parse(&text);
    assert_eq!(svg.root_element().tag_name().name(), "svg");
    let t = texts(&svg);
    for name in ["glass", "table_a", "table_b", "wall", "From above"] {
        assert!(t.iter().any(|x| x == name), "no text `{name}`");
    }
    // Both tables are surfaces (the glass stands on each in turn), the wall is fixed,
    // and the glass is filled where it ends, once per panel.
    assert_eq!(count(&svg, "polygon", "fill", "#C4A06E"), 4);
    assert_eq!(count(&svg, "polygon", "fill", "#969696"), 2);
    assert_eq!(count(&svg, "polygon", "fill", "#D55E00"), 2);
    // The glass at the start, outlined.
    assert_eq!(count(&svg, "polyline", "stroke", "#D55E00"), 2);
}

#[test]
fn the_plan_view_draws_the_base_and_tool_paths() {
    let text = plan_svg();
    let svg = parse(&text);
    let long = |colour: &str| {
        svg.descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(colour))
            .map(|n| n.attribute("points").unwrap_or("").split(' ').count())
            .max()
            .unwrap_or(0)
    };
    assert!(long("#009E73") > 50, "the tool frame path");
    assert!(long("#282828") > 20, "the base path");
}

#[test]
fn the_plan_view_numbers_the_grasp_and_the_place() {
    let text = plan_svg();
    let svg = parse(&text);
    // One marker per panel and one in the legend, for each event.
    assert_eq!(count(&svg, "circle", "fill", "#CC79A7"), 3);
    assert_eq!(count(&svg, "circle", "fill", "#E69F00"), 3);
    let t = texts(&svg);
    assert!(t.iter().filter(|x| *x == "1").count() >= 3);
    assert!(t.iter().filter(|x| *x == "2").count() >= 3);
}

#[test]
fn the_plan_view_has_a_legend_and_a_scale_bar() {
    let text = plan_svg();
    let t = texts(&parse(&text));
    for entry in [
        "Legend",
        "fixed object",
        "surface",
        "object at the start",
        "object at the end",
        "robot at the start",
        "robot at the end",
        "base path and footprints",
        "tool frame path",
        "grasp glass",
        "place glass",
        "1 m",
    ] {
        assert!(t.iter().any(|x| x == entry), "no legend entry `{entry}`");
    }
}

#[test]
fn the_same_document_draws_the_same_bytes() {
    assert_eq!(plan_svg(), plan_svg());
}

fn input_error(r: Result<String, RenderError>) -> String {
    match r {
        Err(RenderError::Input(m)) => m,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn a_nan_pose_or_configuration_is_an_error_naming_it() {
    let mut d = doc("pick_place_tree.json");
    d.world.objects[0].pose[1] = f64::NAN;
    let m = input_error(plan_view::render(&d));
    assert!(
        m.contains(&d.world.objects[0].name) && m.contains("finite"),
        "{m}"
    );

    let mut d = doc("pick_place_tree.json");
    d.start.q[0] = f64::INFINITY;
    assert!(input_error(plan_view::render(&d)).contains("start.q"));

    let mut d = doc("pick_place_tree.json");
    if let DocSegment::Motion { path, .. } = &mut d.segments[0] {
        path[1][0] = f64::NAN;
    }
    assert!(input_error(plan_view::render(&d)).contains("segment 0"));
}

#[test]
fn a_configuration_far_outside_the_world_still_draws_the_world() {
    let mut d = doc("pick_place_tree.json");
    if let DocSegment::Motion { path, .. } = &mut d.segments[0] {
        let last = path.len() - 1;
        path[last][0] = 1e300;
    }
    let text = plan_view::render(&d).expect("draws");
    let t = texts(&parse(&text));
    assert!(t.iter().any(|x| x == "table_a"));
}

#[test]
fn a_document_inconsistent_with_its_robot_is_an_error() {
    let mut d = doc("pick_place_tree.json");
    d.start.q.pop();
    assert!(input_error(plan_view::render(&d)).contains("start.q has"));

    let mut d = doc("pick_place_tree.json");
    if let DocSegment::Motion { group, .. } = &mut d.segments[0] {
        *group = "nowhere".into();
    }
    assert!(input_error(plan_view::render(&d)).contains("no group `nowhere`"));

    let mut d = doc("pick_place_tree.json");
    d.world.robot.joints[0].parent = "missing".into();
    assert!(input_error(plan_view::render(&d)).contains("cannot be rebuilt"));
}

#[test]
fn the_tree_colours_actions_dashes_unsolved_edges_and_bolds_the_solution() {
    let d = doc("pick_place_tree.json");
    let text = tree::render(&d).expect("the tree draws");
    let svg = parse(&text);
    let edges = d
        .tree
        .as_ref()
        .and_then(|t| t.as_array())
        .map_or(0, Vec::len);
    let unsolved = d
        .tree
        .as_ref()
        .and_then(|t| t.as_array())
        .map_or(0, |a| a.iter().filter(|e| e["solved"] == false).count());
    assert!(unsolved > 0, "the test tree has unsolved edges");
    // A dashed edge is drawn as several short lines; the legend's swatch is one more.
    assert!(count(&svg, "polyline", "stroke", "#C81E1E") > unsolved);
    let bold = svg
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("5"))
        .count();
    // The plan's nine segments come from nine edges, and the legend shows one bold line.
    assert_eq!(bold, 9 + 1);
    let t = texts(&svg);
    assert!(t.iter().any(|x| x == "attach glass"));
    assert!(t.iter().any(|x| x.contains(&format!("{edges} edges"))));
}

#[test]
fn an_interleaved_run_shows_the_executed_motion() {
    let d = doc("pick_place_execute.json");
    assert!(d.execution.is_some());
    let text = tree::render(&d).expect("the tree draws");
    let t = texts(&parse(&text));
    assert!(t.iter().any(|x| x == "Executed while planning, from above"));
    assert!(t.iter().any(|x| x == "executed tool frame path"));
}

#[test]
fn a_document_without_a_tree_or_with_a_broken_one_is_an_error() {
    let mut d = doc("pick_place_tree.json");
    d.tree = None;
    assert!(input_error(tree::render(&d)).contains("--tree"));
    d.tree = Some(serde_json::json!([{"from": 0, "to": "one", "action": "a", "solved": true}]));
    assert!(input_error(tree::render(&d)).contains("tree edge 0"));
}

#[test]
fn the_hierarchy_draws_one_box_per_action_with_its_line() {
    let actions: Vec<hierarchy::Action> = [
        ("task", None),
        ("sequence", Some(0)),
        ("reach", Some(1)),
        ("grasp", Some(1)),
    ]
    .iter()
    .enumerate()
    .map(|(i, (label, parent))| hierarchy::Action {
        label: label.to_string(),
        kind: if i == 1 { "sequence" } else { "motion" }.into(),
        at: Some(format!("t.ctask:{}", i + 1)),
        parent: *parent,
    })
    .collect();
    let text = hierarchy::render("the hierarchy", &actions).expect("draws");
    let svg = parse(&text);
    let boxes = svg
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") != Some("#FFFFFF"))
        .count();
    // A filled box and its frame per action.
    assert_eq!(boxes, 2 * actions.len());
    let t = texts(&svg);
    assert!(t.iter().any(|x| x == "[sequence] t.ctask:2"));
    assert!(t.iter().any(|x| x == "grasp"));
    // Parent to child: three edges.
    assert_eq!(count(&svg, "polyline", "stroke", "#787878"), 3);
}

#[test]
fn a_gate_world_draws_walls_gates_and_every_transition() {
    use ctask_gates::document::{DocTransition, DocWall, GateDocument};
    let d = GateDocument {
        format: "ctask-gates/1".into(),
        source: "g.ctask".into(),
        task: "cross".into(),
        world_seed: 1,
        seed: 1,
        policy: "normalized".into(),
        focus: 0.5,
        step: 0.3,
        start: 0.5,
        walls: vec![
            DocWall {
                gates: vec![[0.4, 0.6]],
            },
            DocWall {
                gates: vec![[0.1, 0.2], [0.7, 0.8]],
            },
        ],
        budget: 10,
        iterations: 3,
        solved: true,
        crossings: vec![0.5, 0.75],
        transitions: vec![
            DocTransition {
                wall: 0,
                from: 0.5,
                to: 0.9,
                valid: false,
            },
            DocTransition {
                wall: 0,
                from: 0.5,
                to: 0.5,
                valid: true,
            },
            DocTransition {
                wall: 1,
                from: 0.5,
                to: 0.75,
                valid: true,
            },
        ],
    };
    let text = gates::render(&d).expect("draws");
    let svg = parse(&text);
    assert_eq!(
        count(&svg, "polyline", "stroke", "#969696"),
        2 + 1,
        "two walls and the legend"
    );
    assert_eq!(
        count(&svg, "polyline", "stroke", "#009E73"),
        3 + 1,
        "three gates and the legend"
    );
    assert_eq!(count(&svg, "polyline", "stroke", "#C81E1E"), 1 + 1);
    assert_eq!(count(&svg, "polyline", "stroke", "#0072B2"), 2 + 1);
    let mut bad = d.clone();
    bad.transitions[0].wall = 5;
    assert!(input_error(gates::render(&bad)).contains("transition 0"));
}
