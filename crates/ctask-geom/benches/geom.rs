//! Microbenchmarks of the geometric hot path: forward kinematics and one collision check, on
//! a 7-link planar arm among boxes (the motion suite's arm7_shelves layout) and a 7-DOF
//! capsule arm over a table. Run with `cargo bench -p ctask-geom`.

use ctask_geom::fk::forward_frames;
use ctask_geom::pose::Frame;
use ctask_geom::{
    CollisionConfig, CollisionModel, JointKind, LinkId, PlanarChain, Point3, Pose, Robot,
    RobotBuilder, Shape, VarLimit, Vector3, World, forward_kinematics,
};
use ctask_index::rng::SeededRng;

fn main() {
    divan::main();
}

fn planar_arm() -> (Robot, CollisionModel) {
    let (n, len) = (7, 0.175);
    let mut b = RobotBuilder::new("arm7");
    b.link("base");
    let links = b.planar_chain(&PlanarChain {
        link: "l",
        joint: "j",
        parent: "base",
        origin: Pose::identity(),
        spacing: len,
        limits: vec![VarLimit::new(-3.2, 3.2); n],
    });
    for name in links {
        b.geometry(
            &name,
            Shape::cuboid(0.5 * len, 0.02, 0.5),
            Pose::translation(0.5 * len, 0.0, 0.0),
        );
    }
    let robot = b.build().expect("valid arm");
    let mut w = World::new();
    let boxes = [
        ([-2.0, -2.0], [2.0, -0.06]),
        ([0.55, -0.06], [1.6, 0.2]),
        ([0.55, 0.34], [1.6, 0.5]),
        ([-1.6, -0.06], [-0.45, 0.55]),
        ([-1.6, 0.69], [-0.45, 0.85]),
        ([-0.12, 0.75], [0.12, 2.0]),
    ];
    for (i, (lo, hi)) in boxes.iter().enumerate() {
        w.add_object(
            format!("b{i}"),
            Shape::cuboid(0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5),
            World::WORLD,
            Pose::translation(0.5 * (hi[0] + lo[0]), 0.5 * (hi[1] + lo[1]), 0.0),
        )
        .expect("valid box");
    }
    let mut pairs = Vec::new();
    for i in 1..=n {
        for j in i + 2..=n {
            pairs.push((LinkId::from_idx(i), LinkId::from_idx(j)));
        }
    }
    let model = CollisionModel::new(&robot, &w, CollisionConfig { self_pairs: pairs });
    (robot, model)
}

fn capsule_arm() -> (Robot, CollisionModel) {
    let axes = [
        Vector3::z_axis(),
        Vector3::y_axis(),
        Vector3::z_axis(),
        Vector3::y_axis(),
        Vector3::z_axis(),
        Vector3::y_axis(),
        Vector3::z_axis(),
    ];
    let offs = [0.0, 0.25, 0.2, 0.2, 0.2, 0.2, 0.08];
    let lens = [0.25, 0.2, 0.2, 0.2, 0.2, 0.08, 0.15];
    let radii = [0.06, 0.05, 0.05, 0.045, 0.045, 0.04, 0.03];
    let mut b = RobotBuilder::new("arm7_capsules");
    b.link("base");
    for i in 0..7 {
        let name = format!("l{i}");
        b.link(name.clone());
        b.geometry(
            &name,
            Shape::capsule(Point3::origin(), Point3::new(0.0, 0.0, lens[i]), radii[i]),
            Pose::identity(),
        );
        let parent = if i == 0 {
            "base".to_string()
        } else {
            format!("l{}", i - 1)
        };
        b.joint(
            format!("j{i}"),
            JointKind::Revolute { axis: axes[i] },
            &parent,
            &name,
            Pose::translation(0.0, 0.0, offs[i]),
            vec![VarLimit::new(-2.9, 2.9)],
        );
    }
    let robot = b.build().expect("valid arm");
    let mut w = World::new();
    w.add_object(
        "table",
        Shape::cuboid(0.4, 0.6, 0.02),
        World::WORLD,
        Pose::translation(0.6, 0.0, 0.3),
    )
    .expect("valid");
    w.add_object(
        "shelf",
        Shape::cuboid(0.2, 0.4, 0.02),
        World::WORLD,
        Pose::translation(-0.5, 0.3, 0.7),
    )
    .expect("valid");
    let model = CollisionModel::new(&robot, &w, CollisionConfig::non_adjacent(&robot));
    (robot, model)
}

/// The arm a benchmark names: `planar7` or `capsule7`.
fn arm(which: &str) -> (Robot, CollisionModel) {
    if which == "planar7" {
        planar_arm()
    } else {
        capsule_arm()
    }
}

/// Random configurations of which `valid` are collision-free (a mix, like a planner's checks).
fn configs(robot: &Robot, model: &CollisionModel, n: usize) -> Vec<Vec<f64>> {
    let mut rng = SeededRng::new(1);
    let mut ws = model.workspace();
    let mut out = Vec::new();
    // Bounded, so that a model with no free configuration fails loudly instead of hanging.
    for _ in 0..1_000_000 {
        if out.len() == n {
            break;
        }
        let q: Vec<f64> = robot
            .var_limits()
            .iter()
            .map(|l| rng.range(l.lo, l.hi))
            .collect();
        // Keep collision-free ones: the expensive case, where every pair is tested.
        if !model.config_in_collision(robot, &q, &mut ws) {
            out.push(q);
        }
    }
    assert_eq!(
        out.len(),
        n,
        "the benchmark model has collision-free configurations"
    );
    out
}

#[divan::bench(args = ["planar7", "capsule7"])]
fn fk_frames(bencher: divan::Bencher, which: &str) {
    let (robot, model) = arm(which);
    let qs = configs(&robot, &model, 64);
    let mut out = vec![Frame::identity(); robot.links().len()];
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 1) % qs.len();
        forward_frames(&robot, divan::black_box(&qs[k]), &mut out);
        out[robot.links().len() - 1].pos.x
    });
}

#[divan::bench(args = ["planar7", "capsule7"])]
fn fk_poses(bencher: divan::Bencher, which: &str) {
    let (robot, model) = arm(which);
    let qs = configs(&robot, &model, 64);
    let mut out = vec![Pose::identity(); robot.links().len()];
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 1) % qs.len();
        forward_kinematics(&robot, divan::black_box(&qs[k]), &mut out);
        out[robot.links().len() - 1].translation.vector.x
    });
}

/// One full validity check (FK + world + self collision) of a collision-free configuration.
#[divan::bench(args = ["planar7", "capsule7"])]
fn collision_check(bencher: divan::Bencher, which: &str) {
    let (robot, model) = arm(which);
    let qs = configs(&robot, &model, 64);
    let mut ws = model.workspace();
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 1) % qs.len();
        model.config_in_collision(&robot, divan::black_box(&qs[k]), &mut ws)
    });
}

/// A snake of `n` unit capsules in a plane, every non-adjacent pair tested for
/// self-collision, at nearly straight collision-free configurations: the self-collision
/// broad phase dominates (a sweep past `SWEEP_MIN_PAIRS` pairs, the pair list below).
fn snake(n: usize) -> (Robot, CollisionModel, Vec<Vec<f64>>) {
    lumpy_snake(n, 0)
}

/// The snake with `lump` more spheres on its middle link, overlapping one another along the
/// link's capsule (a link modelled by many small shapes).
fn lumpy_snake(n: usize, lump: usize) -> (Robot, CollisionModel, Vec<Vec<f64>>) {
    let mut b = RobotBuilder::new("snake");
    b.link("base");
    let links = b.planar_chain(&PlanarChain {
        link: "l",
        joint: "j",
        parent: "base",
        origin: Pose::identity(),
        spacing: 1.0,
        limits: vec![VarLimit::new(-0.1, 0.1); n],
    });
    for (i, name) in links.iter().enumerate() {
        b.geometry(
            name,
            Shape::capsule(Point3::origin(), Point3::new(1.0, 0.0, 0.0), 0.1),
            Pose::identity(),
        );
        if i == n / 2 {
            for k in 0..lump {
                let x = (k as f64 + 0.5) / lump as f64;
                b.geometry(name, Shape::sphere(0.09), Pose::translation(x, 0.0, 0.0));
            }
        }
    }
    let robot = b.build().expect("valid snake");
    let model = CollisionModel::new(&robot, &World::new(), CollisionConfig::non_adjacent(&robot));
    let qs = configs(&robot, &model, 16);
    (robot, model, qs)
}

#[divan::bench(args = [10, 20, 30, 40, 60, 100, 1000])]
fn self_collision_snake(bencher: divan::Bencher, n: usize) {
    let (robot, model, qs) = snake(n);
    let mut ws = model.workspace();
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 1) % qs.len();
        model.config_in_collision(&robot, divan::black_box(&qs[k]), &mut ws)
    });
}

/// A 30-link snake whose middle link carries `lump` overlapping spheres: every pair of them
/// overlaps and none is tested.
#[divan::bench(args = [0, 100, 1000, 4000])]
fn self_collision_lumpy(bencher: divan::Bencher, lump: usize) {
    let (robot, model, qs) = lumpy_snake(30, lump);
    let mut ws = model.workspace();
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 1) % qs.len();
        model.config_in_collision(&robot, divan::black_box(&qs[k]), &mut ws)
    });
}

/// Calibration: the eight `sin_cos` calls a planar-arm FK needs, alone.
#[divan::bench]
fn sincos_x8(bencher: divan::Bencher) {
    let mut rng = SeededRng::new(2);
    let qs: Vec<f64> = (0..64).map(|_| rng.range(-3.2, 3.2)).collect();
    let mut k = 0;
    bencher.bench_local(|| {
        k = (k + 8) % 56;
        let mut acc = 0.0;
        for q in &qs[k..k + 8] {
            let (s, c) = divan::black_box(*q).sin_cos();
            acc += s * c;
        }
        acc
    });
}

/// Loading the Panda as a `.ctask` robot or the motion suite does: the URDF, its 11
/// collision meshes into convex hulls, and the SRDF with its self-collision pairs. Skipped
/// without the shared robot descriptions.
#[divan::bench]
fn load_panda(bencher: divan::Bencher) {
    use ctask_geom::srdf::Srdf;
    use ctask_geom::urdf::{PackagePath, load_file};
    use ctask_geom::{MeshBudget, UrdfOptions, robot_from_urdf};
    let Some(dir) = ctask_testenv::shared_or_skip(module_path!(), "robots/panda") else {
        return;
    };
    bencher.bench(|| {
        let read = load_file(
            &dir.join("panda.urdf"),
            &PackagePath::default(),
            &mut MeshBudget::ONE_ROBOT.clone(),
        )
        .expect("the URDF is there");
        assert!(read.problems.is_empty());
        let robot =
            robot_from_urdf(&read.urdf.expect("a tree"), &UrdfOptions::default()).expect("a robot");
        let text = std::fs::read_to_string(dir.join("panda.srdf")).expect("the SRDF is there");
        let srdf = Srdf::read(&text).expect("the SRDF reads");
        divan::black_box(srdf.self_pairs(&robot));
    });
}
