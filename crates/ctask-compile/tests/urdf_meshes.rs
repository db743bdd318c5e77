//! A real arm read from URDF, whose links are collision meshes only (the Franka Panda of
//! `../shared/robots`): a post stands where the straight motion between two
//! configurations would sweep the hand, so `ctask run` must route around it, and the
//! validator must refuse a plan that moves straight through it.

use ctask_check::ctask::{FsLoader, check};
use ctask_compile::document::document;
use ctask_compile::{Registry, RunOptions, run};
use ctask_geom::{CollisionModel, Shape};
use ctask_syntax::{SourceMap, has_errors};
use std::path::PathBuf;

/// The shared robot descriptions, or `None` when they are absent (see `ctask-testenv`).
fn shared_robots() -> Option<PathBuf> {
    ctask_testenv::shared_or_skip(module_path!(), "robots")
}

/// Two configurations of the Panda's ready pose, turned either way about the first joint,
/// and a post between them in front of the arm whose top the fingers would sweep through.
fn program(urdf: &str) -> String {
    format!(
        r#"
robot panda = urdf "{urdf}" {{
  group arm = [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  config left: arm = [-0.8, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  config right: arm = [0.8, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
}}
world cell {{
  robot panda at (0, 0)
  obstacle post: box(0.06, 0.06, 0.5) at (0.32, 0.0, 0.25)
}}
task swing in cell = sequence {{
  move arm to left via birrt
  move arm to right via birrt
}}
"#
    )
}

#[test]
fn a_panda_routes_around_a_post_its_mesh_links_would_hit_and_a_straight_plan_is_refused() {
    let Some(robots) = shared_robots() else {
        return;
    };
    let urdf = robots.join("panda/panda.urdf");
    let src = program(&urdf.display().to_string());
    let mut sources = SourceMap::new();
    let checked = check(&mut sources, "panda.ctask", src.as_bytes(), &mut FsLoader);
    assert!(
        !has_errors(&checked.diagnostics),
        "{:?}",
        checked.diagnostics
    );
    let model = checked.model;
    let task = model.task("swing").expect("the task");
    let world = ctask_compile::task_world(&model, task).expect("the scene builds");
    let robot = &world.scene.robot;
    // Every shape of the arm is a mesh hull: nothing else could touch the post.
    let shapes: Vec<&Shape> = robot
        .links()
        .iter()
        .flat_map(|l| l.geometry.iter().map(|g| &g.shape))
        .collect();
    assert!(shapes.len() >= 10, "{} shapes", shapes.len());
    assert!(
        shapes.iter().all(|s| matches!(s, Shape::ConvexMesh { .. })),
        "only hulls"
    );
    // Both ends are free, and the straight motion between them hits the post.
    let cm = CollisionModel::new(robot, &world.scene.fixed, world.scene.collision.clone());
    let mut ws = cm.workspace();
    let mut left = vec![-0.8, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let mut right = left.clone();
    right[0] = 0.8;
    let blocked = (0..=100).any(|i| {
        let mut q = left.clone();
        q[0] = -0.8 + 1.6 * f64::from(i) / 100.0;
        cm.config_in_collision(robot, &q, &mut ws)
    });
    assert!(!cm.config_in_collision(robot, &left, &mut ws));
    assert!(!cm.config_in_collision(robot, &right, &mut ws));
    assert!(blocked, "the straight swing passes through the post");

    let opts = RunOptions {
        seed: 1,
        timeout_s: None,
        max_iterations: Some(20_000),
        ..RunOptions::default()
    };
    let report = run(
        &model,
        "swing",
        Registry::with_builtins(),
        &opts,
        &mut |_| {},
    )
    .unwrap_or_else(|e| panic!("{}", e.message));
    let doc = document(&report, "panda.ctask", "swing", 1, false, false);
    // Routed around the post (a lifted hand clears it), and the validator agrees.
    assert!(report.solved, "{:?} {:?}", report.stopped, report.failing);
    let v = ctask_plan::validate(&doc);
    assert!(v.ok, "{v}");
    // The same plan with the swing made straight: the validator finds the post.
    let mut straight = doc.clone();
    let last = straight
        .segments
        .iter_mut()
        .rev()
        .find_map(|s| match s {
            ctask_plan::DocSegment::Motion { path, .. } => Some(path),
            _ => None,
        })
        .expect("a motion");
    left.truncate(7);
    right.truncate(7);
    *last = vec![left, right];
    straight.final_state.q = last[1].clone();
    let v = ctask_plan::validate(&straight);
    assert!(!v.ok, "a swing through the post is refused");
    assert!(v.to_string().contains("post"), "{v}");
}
