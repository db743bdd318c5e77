//! A robot read from its URDF, end to end as a user meets it: the plan document names the
//! files it was planned with, `ctask validate` reads them again and replays the plan on
//! the meshes' hulls, and `--package-path` finds a package kept elsewhere. Every test works
//! on its own copy of `examples/robots/panda` (or of a small robot it writes), so that it
//! can change the files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::*;

fn ctask(dir: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ctask"));
    c.current_dir(dir);
    c
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("a folder");
    for e in std::fs::read_dir(from).expect("a folder to copy") {
        let e = e.expect("an entry");
        let target = to.join(e.file_name());
        if e.file_type().expect("a type").is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).expect("a copy");
        }
    }
}

/// A fresh folder holding the Panda example and its robot files.
fn panda_copy(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("ctask-robots-cli-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&example("robots/panda"), &dir.join("robots/panda"));
    for f in ["panda_pick_place.ctask", "panda_pick_place_both.ctask"] {
        std::fs::copy(example(f), dir.join(f)).expect("the example");
    }
    dir
}

/// Plans `file` in `dir` with seed 1 and returns the document's path.
fn plan(dir: &Path, file: &str) -> PathBuf {
    let o = ctask(dir)
        .args([
            "run",
            file,
            "--seed",
            "1",
            "--no-timing",
            "-q",
            "-o",
            "plan.json",
        ])
        .output()
        .expect("runs");
    assert_exit(&o, 0, "ctask run");
    dir.join("plan.json")
}

fn validate(dir: &Path, plan: &Path, extra: &[&str]) -> Output {
    ctask(dir)
        .arg("validate")
        .args(extra)
        .arg(plan)
        .output()
        .expect("runs")
}

fn read(plan: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(plan).expect("the plan")).expect("JSON")
}

fn write(plan: &Path, doc: &serde_json::Value) {
    std::fs::write(plan, serde_json::to_vec(doc).expect("JSON")).expect("written");
}

#[test]
fn a_solved_panda_plan_names_its_files_and_validates_with_the_robot_rebuilt() {
    let dir = panda_copy("solved");
    let p = plan(&dir, "panda_pick_place.ctask");
    let first = std::fs::read(&p).expect("the plan");
    let doc = read(&p);
    let source = &doc["world"]["robot"]["source"];
    assert_eq!(source["urdf"]["written"], "robots/panda/panda.urdf");
    // Recorded paths are absolute, so that the plan validates from any folder.
    let abs = |rel: &str| std::path::absolute(dir.join(rel)).expect("a path");
    assert_eq!(
        source["urdf"]["path"].as_str().map(PathBuf::from),
        Some(abs("robots/panda/panda.urdf"))
    );
    assert_eq!(
        source["srdf"]["path"].as_str().map(PathBuf::from),
        Some(abs("robots/panda/panda.srdf"))
    );
    assert_eq!(source["collision"], "hulls");
    let meshes = source["meshes"].as_array().expect("meshes");
    // The Panda's collision meshes, each once, in URI order.
    assert_eq!(meshes.len(), 10, "{meshes:?}");
    let uris: Vec<&str> = meshes.iter().filter_map(|m| m["uri"].as_str()).collect();
    let mut sorted = uris.clone();
    sorted.sort_unstable();
    assert_eq!(uris, sorted);
    for m in meshes {
        let h = m["sha256"].as_str().expect("a hash");
        assert!(
            h.len() == 64 && h.bytes().all(|b| b.is_ascii_hexdigit()),
            "{h}"
        );
    }
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 0, "ctask validate");
    assert!(
        text(&v).contains("rebuilt from its URDF (hulls collision model when planned)"),
        "{}",
        text(&v)
    );
    // From another folder the robot is rebuilt from the same files.
    let elsewhere = validate(
        &dir.join("robots"),
        &std::path::absolute(&p).expect("a path"),
        &[],
    );
    assert_exit(&elsewhere, 0, "ctask validate from another folder");
    // The same seed writes the same bytes.
    plan(&dir, "panda_pick_place.ctask");
    assert_eq!(std::fs::read(&p).expect("the plan"), first);
}

#[test]
fn a_plan_through_the_shelf_with_its_hulls_shrunk_is_caught_on_the_rebuilt_hulls() {
    let dir = panda_copy("shrunk");
    let p = plan(&dir, "panda_pick_place.ctask");
    let doc = read(&p);
    // Every link's hull shrunk towards its origin: the document's own geometry no longer
    // touches anything.
    let mut shrunk = doc.clone();
    for l in shrunk["world"]["robot"]["links"]
        .as_array_mut()
        .expect("links")
    {
        for g in l["geometry"].as_array_mut().expect("shapes") {
            if let Some(points) = g["shape"]["convex_mesh"]["points"].as_array_mut() {
                for p in points
                    .iter_mut()
                    .flat_map(|p| p.as_array_mut().expect("xyz"))
                {
                    *p = serde_json::json!(p.as_f64().expect("a number") * 1e-3);
                }
            }
        }
    }
    // Before the grasp, the shoulder raised or lowered until the wrist's mesh enters a
    // board of the shelf, which only the hulls read from the URDF's meshes show.
    let caught = [0.1, -0.4, 0.15, -0.3, 0.2, -0.5]
        .iter()
        .find_map(|&delta| {
            let mut d = shrunk.clone();
            let path = d["segments"][0]["path"].as_array_mut().expect("a motion");
            let mut q = path[path.len() - 1].clone();
            q[1] = serde_json::json!(q[1].as_f64().expect("a number") + delta);
            let at = path.len() - 1;
            path.insert(at, q);
            write(&p, &d);
            let alone = validate(&dir, &p, &["--no-rebuild"]);
            let rebuilt = validate(&dir, &p, &[]);
            let t = text(&rebuilt);
            (alone.status.code() == Some(0)
                && t.contains("on the hulls rebuilt from the URDF, link `panda_")
                && t.contains("touches fixed object `shelf_"))
            .then_some(rebuilt)
        });
    let rebuilt = caught.expect("a shoulder angle that passes the shrunk hulls through the shelf");
    assert_exit(&rebuilt, 1, "ctask validate");
    assert!(text(&rebuilt).contains("segment 0 ("), "{}", text(&rebuilt));
}

#[test]
fn a_mesh_changed_on_disk_is_named_with_both_hashes() {
    let dir = panda_copy("mesh");
    let p = plan(&dir, "panda_pick_place.ctask");
    let doc = read(&p);
    let link5 = doc["world"]["robot"]["source"]["meshes"]
        .as_array()
        .expect("meshes")
        .iter()
        .find(|m| m["uri"].as_str().is_some_and(|u| u.ends_with("link5.obj")))
        .expect("link5's mesh")
        .clone();
    let mesh = dir.join("robots/panda/meshes/collision/link5.obj");
    let mut bytes = std::fs::read(&mesh).expect("the mesh");
    bytes.extend_from_slice(b"v 0 0 0\n");
    std::fs::write(&mesh, &bytes).expect("changed");
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 1, "ctask validate");
    let t = text(&v);
    let recorded = link5["sha256"].as_str().expect("a hash");
    let now = sha256_of(&bytes);
    assert!(
        t.contains("the mesh `package://meshes/collision/link5.obj` has changed"),
        "{t}"
    );
    assert!(t.contains(recorded) && t.contains(&now), "{t}");
    // Without the rebuild the document alone is valid.
    assert_exit(
        &validate(&dir, &p, &["--no-rebuild"]),
        0,
        "ctask validate --no-rebuild",
    );
}

/// The SHA-256 of `bytes`, by the `sha256sum` of the system when there is one, else the
/// hash the finding names is only checked to be there.
fn sha256_of(bytes: &[u8]) -> String {
    use std::io::Write;
    let child = Command::new("sha256sum")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn();
    let Ok(mut child) = child else {
        return String::new();
    };
    child
        .stdin
        .take()
        .expect("a pipe")
        .write_all(bytes)
        .expect("written");
    let out = child.wait_with_output().expect("sha256sum");
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .next()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn a_missing_srdf_is_a_finding() {
    let dir = panda_copy("srdf");
    let p = plan(&dir, "panda_pick_place.ctask");
    std::fs::remove_file(dir.join("robots/panda/panda.srdf")).expect("removed");
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 1, "ctask validate");
    let t = text(&v);
    assert!(t.contains("robots/panda/panda.srdf` cannot be read"), "{t}");
    assert!(t.contains("the document recorded SHA-256"), "{t}");
}

#[test]
fn a_hostile_source_is_a_clear_finding_never_a_crash() {
    let dir = panda_copy("hostile");
    let p = plan(&dir, "panda_pick_place.ctask");
    let doc = read(&p);
    let cases: [(&str, serde_json::Value, &str); 5] = [
        (
            "a path out of the folder",
            serde_json::json!("../../../../../../../../../../etc/passwd"),
            "has changed",
        ),
        (
            "a device",
            serde_json::json!("/dev/zero"),
            "not a regular file",
        ),
        (
            "a long path",
            serde_json::json!("a".repeat(100_000)),
            "bytes long",
        ),
        ("a NUL byte", serde_json::json!("x\u{0}y"), "NUL byte"),
        ("no path", serde_json::json!(""), "is empty"),
    ];
    for (what, path, says) in cases {
        let mut d = doc.clone();
        d["world"]["robot"]["source"]["urdf"]["path"] = path;
        write(&p, &d);
        let v = validate(&dir, &p, &[]);
        assert_exit(&v, 1, what);
        assert!(text(&v).contains(says), "{what}: {}", text(&v));
    }
    // A mesh the document records but the URDF does not name is never opened.
    let mut d = doc.clone();
    d["world"]["robot"]["source"]["meshes"][0]["uri"] =
        serde_json::json!("package://meshes/../../../../etc/passwd");
    write(&p, &d);
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 1, "an escaping mesh");
    assert!(
        text(&v).contains("which the URDF does not name"),
        "{}",
        text(&v)
    );
    // A URDF that is not UTF-8.
    std::fs::write(dir.join("bad.urdf"), b"<robot name=\"\xff\"/>").expect("written");
    let mut d = doc.clone();
    d["world"]["robot"]["source"]["urdf"]["path"] = serde_json::json!("bad.urdf");
    write(&p, &d);
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 1, "a URDF not UTF-8");
    assert!(text(&v).contains("is not UTF-8 text"), "{}", text(&v));
    // A document whose path is not UTF-8 is not a document.
    let mut bytes = serde_json::to_vec(&doc).expect("JSON");
    let at = bytes
        .windows(9)
        .position(|w| w == b"panda.srd")
        .expect("the SRDF's path");
    bytes[at] = 0xff;
    std::fs::write(&p, &bytes).expect("written");
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 2, "a document not UTF-8");
    assert!(text(&v).contains("is not UTF-8"), "{}", text(&v));
}

#[test]
fn a_billion_character_path_is_refused_before_anything_is_opened() {
    let dir = panda_copy("billion");
    let p = plan(&dir, "panda_pick_place.ctask");
    let mut doc = ctask::read_document(&p).expect("the plan");
    let source = doc.world.robot.source.as_mut().expect("a source");
    source.urdf.path = "a".repeat(1_000_000_000);
    let options = ctask::ValidateOptions {
        rebuild: true,
        package_path: Vec::new(),
    };
    let report = ctask::validate_with(&doc, &options);
    assert!(!report.ok);
    let all = report.to_string();
    assert!(
        all.contains("is 1000000000 bytes long; a path holds at most 4096"),
        "{}",
        &all[..all.len().min(2000)]
    );
    // The message shows the path cut short, not a gigabyte of it.
    assert!(all.len() < 10_000, "{} bytes", all.len());
}

#[test]
fn a_package_found_only_on_the_package_path_checks_runs_and_validates() {
    let dir = panda_copy("package");
    // The meshes move into a package `panda_meshes` of a folder of packages elsewhere.
    let pkgs = dir.join("elsewhere");
    let pkg = pkgs.join("panda_meshes");
    std::fs::create_dir_all(&pkg).expect("a folder");
    std::fs::rename(dir.join("robots/panda/meshes"), pkg.join("meshes")).expect("moved");
    let urdf = dir.join("robots/panda/panda.urdf");
    let t = std::fs::read_to_string(&urdf).expect("the URDF");
    std::fs::write(
        &urdf,
        t.replace("package://meshes/", "package://panda_meshes/meshes/"),
    )
    .expect("written");
    let check = |extra: &[&str]| {
        ctask(&dir)
            .arg("check")
            .args(extra)
            .arg("panda_pick_place.ctask")
            .output()
            .expect("runs")
    };
    let without = check(&[]);
    assert_exit(&without, 1, "ctask check without the package path");
    assert!(
        text(&without).contains("package://panda_meshes/meshes/collision/link0.obj"),
        "{}",
        text(&without)
    );
    let flag = pkgs.display().to_string();
    assert_exit(
        &check(&["--package-path", &flag]),
        0,
        "ctask check --package-path",
    );
    let o = ctask(&dir)
        .args([
            "run",
            "panda_pick_place.ctask",
            "--seed",
            "1",
            "--no-timing",
            "-q",
        ])
        .args(["--package-path", &flag, "-o", "plan.json"])
        .output()
        .expect("runs");
    assert_exit(&o, 0, "ctask run --package-path");
    let p = dir.join("plan.json");
    let doc = read(&p);
    let source = &doc["world"]["robot"]["source"];
    assert_eq!(source["package_path"][0], serde_json::json!(flag));
    assert!(
        source["meshes"][0]["path"]
            .as_str()
            .is_some_and(|m| m.starts_with(&flag)),
        "{source}"
    );
    // The validator finds the package where the document recorded it.
    assert_exit(&validate(&dir, &p, &[]), 0, "ctask validate");
}

#[test]
fn collision_both_plans_on_spheres_and_the_plan_validates_on_the_hulls() {
    let dir = panda_copy("both");
    let p = plan(&dir, "panda_pick_place_both.ctask");
    let doc = read(&p);
    let robot = &doc["world"]["robot"];
    assert_eq!(robot["source"]["collision"], "both");
    assert_eq!(
        robot["source"]["spheres"]["path"]
            .as_str()
            .map(PathBuf::from),
        Some(std::path::absolute(dir.join("robots/panda/panda_spherized.urdf")).expect("a path"))
    );
    // The document holds the hulls, which the validator checks.
    assert!(robot["links"][0]["geometry"][0]["shape"]["convex_mesh"].is_object());
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 0, "ctask validate");
    assert!(
        text(&v).contains("(both collision model when planned)"),
        "{}",
        text(&v)
    );
}

#[test]
fn collision_both_needs_a_spherized_file_of_the_robots_links() {
    let dir = panda_copy("both-check");
    let file = dir.join("panda_pick_place_both.ctask");
    let t = std::fs::read_to_string(&file).expect("the example");
    let check = |text: &str| {
        std::fs::write(&file, text).expect("written");
        ctask(&dir)
            .args(["check", "panda_pick_place_both.ctask"])
            .output()
            .expect("runs")
    };
    let missing = check(&t.replace("panda_spherized.urdf", "nowhere.urdf"));
    assert_exit(&missing, 1, "a missing spherized URDF");
    assert!(
        text(&missing).contains("cannot read the URDF file"),
        "{}",
        text(&missing)
    );
    let no_file = check(&t.replace(
        "collision both \"robots/panda/panda_spherized.urdf\"",
        "collision both",
    ));
    assert_exit(&no_file, 1, "no spherized URDF");
    assert!(
        text(&no_file).contains("`collision both` names the spherized URDF file"),
        "{}",
        text(&no_file)
    );
    // A spherized file whose links are not the robot's.
    let spheres = dir.join("robots/panda/panda_spherized.urdf");
    let s = std::fs::read_to_string(&spheres).expect("the spheres");
    std::fs::write(&spheres, s.replace("\"panda_link5\"", "\"panda_link5b\"")).expect("written");
    let other = check(&t);
    assert_exit(&other, 1, "a spherized URDF of other links");
    let o = text(&other);
    assert!(
        o.contains("has a link `panda_link5b`, which the robot does not have"),
        "{o}"
    );
    assert!(o.contains("has no link `panda_link5`"), "{o}");
}

/// A folder holding a fork that slides up a post standing between its prongs: a URDF whose
/// one mesh, a U of three boxes, is concave, and a `.ctask` file planning it with
/// `collision KIND`.
fn fork_copy(name: &str, kind: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("ctask-robots-cli-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a folder");
    // The bar at x = 0, the prongs along x at |y| from 0.1 to 0.2: a gap of 0.2 m.
    let boxes = [
        ([0.0, -0.2, -0.02], [0.05, 0.2, 0.02]),
        ([0.05, 0.1, -0.02], [0.5, 0.2, 0.02]),
        ([0.05, -0.2, -0.02], [0.5, -0.1, 0.02]),
    ];
    let faces = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut obj = String::new();
    for (b, (lo, hi)) in boxes.iter().enumerate() {
        for i in 0..8 {
            let c = |k: usize| if i >> k & 1 == 1 { hi[k] } else { lo[k] };
            obj.push_str(&format!("v {} {} {}\n", c(0), c(1), c(2)));
        }
        for f in faces {
            let corners: Vec<String> = f.iter().map(|x| (8 * b + x + 1).to_string()).collect();
            obj.push_str(&format!("f {}\n", corners.join(" ")));
        }
    }
    std::fs::write(dir.join("fork.obj"), obj).expect("written");
    std::fs::write(
        dir.join("fork.urdf"),
        r#"<robot name="fork">
  <link name="base"/>
  <link name="carriage"/>
  <link name="fork"><collision><geometry><mesh filename="fork.obj"/></geometry></collision></link>
  <joint name="lift" type="prismatic">
    <parent link="base"/><child link="carriage"/><axis xyz="0 0 1"/>
    <limit lower="0.1" upper="0.9" effort="1" velocity="1"/>
  </joint>
  <joint name="turn" type="revolute">
    <parent link="carriage"/><child link="fork"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>"#,
    )
    .expect("written");
    std::fs::write(
        dir.join("fork.ctask"),
        format!(
            r#"robot fork from urdf "fork.urdf" {{
  group arm = [lift, turn]
  config low: arm = [0.2, 0.0]
  config high: arm = [0.8, 0.0]
  collision {kind}
}}

world post_world {{
  robot fork at (0, 0, 0) yaw 0 config low
  obstacle post: box(0.04, 0.04, 1.0) at (0.3, 0, 0.5)
}}

task up in post_world = move arm to high
"#
        ),
    )
    .expect("written");
    dir
}

#[test]
fn collision_decomposed_plans_between_the_prongs_and_validates_on_the_same_parts() {
    // The fork's hull holds the post: its start is in collision.
    let hulls = fork_copy("fork-hulls", "hulls");
    let o = ctask(&hulls)
        .args(["run", "fork.ctask", "--seed", "1", "-q", "-o", "plan.json"])
        .output()
        .expect("runs");
    assert_exit(&o, 1, "ctask run on the hull");
    assert!(
        text(&o).contains("start configuration is in collision: link `fork` touches `post`"),
        "{}",
        text(&o)
    );
    let dir = fork_copy("fork", "decomposed");
    assert_exit(
        &ctask(&dir)
            .args(["check", "fork.ctask"])
            .output()
            .expect("runs"),
        0,
        "ctask check",
    );
    let p = plan(&dir, "fork.ctask");
    let first = std::fs::read(&p).expect("the plan");
    let doc = read(&p);
    let robot = &doc["world"]["robot"];
    assert_eq!(robot["source"]["collision"], "decomposed");
    let fork = robot["links"]
        .as_array()
        .expect("links")
        .iter()
        .find(|l| l["name"] == "fork")
        .expect("the fork");
    let parts = fork["geometry"].as_array().expect("shapes");
    assert!(parts.len() > 1, "{parts:?}");
    assert!(parts.iter().all(|g| g["shape"]["convex_mesh"].is_object()));
    let v = validate(&dir, &p, &[]);
    assert_exit(&v, 0, "ctask validate");
    assert!(
        text(&v).contains("(decomposed collision model when planned)")
            && text(&v).contains("meshes as convex parts"),
        "{}",
        text(&v)
    );
    // The same seed writes the same bytes: the same file gives the same parts.
    plan(&dir, "fork.ctask");
    assert_eq!(std::fs::read(&p).expect("the plan"), first);
    // Halfway up, the fork turned 0.6 rad: a prong crosses the post.
    let turned = |mut d: serde_json::Value| {
        let path = d["segments"][0]["path"].as_array_mut().expect("a motion");
        path.insert(1, serde_json::json!([0.5, 0.6]));
        d
    };
    write(&p, &turned(doc.clone()));
    let caught = validate(&dir, &p, &["--no-rebuild"]);
    assert_exit(&caught, 1, "ctask validate of a turned fork");
    assert!(
        text(&caught).contains("on the document's convex parts, link `fork`")
            && text(&caught).contains("touches fixed object `post`"),
        "{}",
        text(&caught)
    );
    // The document's parts shrunk to nothing: only the parts rebuilt from the URDF see
    // the prong cross the post.
    let mut shrunk = turned(doc);
    for g in shrunk["world"]["robot"]["links"]
        .as_array_mut()
        .expect("links")
        .iter_mut()
        .flat_map(|l| l["geometry"].as_array_mut().expect("shapes"))
    {
        for c in g["shape"]["convex_mesh"]["points"]
            .as_array_mut()
            .expect("points")
            .iter_mut()
            .flat_map(|p| p.as_array_mut().expect("xyz"))
        {
            *c = serde_json::json!(c.as_f64().expect("a number") * 1e-3);
        }
    }
    write(&p, &shrunk);
    assert_exit(
        &validate(&dir, &p, &["--no-rebuild"]),
        0,
        "ctask validate --no-rebuild of shrunk parts",
    );
    let rebuilt = validate(&dir, &p, &[]);
    assert_exit(&rebuilt, 1, "ctask validate of shrunk parts");
    assert!(
        text(&rebuilt).contains("on the convex parts rebuilt from the URDF, link `fork`"),
        "{}",
        text(&rebuilt)
    );
}

#[test]
fn collision_decomposed_names_no_file_and_wants_a_urdf() {
    let dir = fork_copy("fork-check", "decomposed \"fork.urdf\"");
    let o = ctask(&dir)
        .args(["check", "fork.ctask"])
        .output()
        .expect("runs");
    assert_exit(&o, 1, "collision decomposed with a file");
    assert!(
        text(&o).contains("`collision decomposed` takes the robot's own meshes and names no file"),
        "{}",
        text(&o)
    );
    std::fs::write(
        dir.join("inline.ctask"),
        "robot r { collision decomposed }\n",
    )
    .expect("written");
    let o = ctask(&dir)
        .args(["check", "inline.ctask"])
        .output()
        .expect("runs");
    assert!(
        text(&o).contains("`collision decomposed` decomposes the collision meshes of a URDF"),
        "{}",
        text(&o)
    );
}
