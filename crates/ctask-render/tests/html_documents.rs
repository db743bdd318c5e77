//! The plan viewer on good and hostile documents: a good one becomes one self-contained page;
//! a document that cannot be drawn (too large, numbers that are not finite, shapes the format
//! does not know, fields missing, names that refer to nothing) ends in an error that says
//! why, and no page is left behind.

use ctask_plan::{DocSegment, DocShape, Document};
use ctask_render::html;
use serde_json::Value;
use std::path::PathBuf;

const FIXTURE: &str = include_str!("fixtures/fetch.json");

fn fixture() -> Document {
    Document::from_json(FIXTURE).expect("the fixture is a plan document")
}

fn fixture_json() -> Value {
    serde_json::from_str(FIXTURE).expect("the fixture is JSON")
}

/// The error of rendering `doc`.
fn refused(doc: &Document) -> String {
    match html::render(doc) {
        Ok(_) => panic!("the document was drawn"),
        Err(e) => e.to_string(),
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ctask-render-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

#[test]
fn a_plan_becomes_one_page_that_fetches_nothing() {
    let page = html::render(&fixture()).expect("the fixture renders");
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert!(page.contains("Content-Security-Policy\" content=\"default-src 'none';"));
    // Every script is inline: no element loads anything by URL.
    for attr in ["src=", "href="] {
        assert!(!page.contains(&format!("<script {attr}")), "{attr}");
        assert!(!page.contains(&format!("<link {attr}")), "{attr}");
    }
    assert_eq!(page.matches("<script").count(), 5);
    assert_eq!(page.matches("</script>").count(), 5);
    assert!(page.contains("<title>ctask plan: fetch (fetch.ctask)</title>"));
    // The data holds the world, the robot's links and the plan's actions.
    for name in [
        "table_a",
        "goal_zone",
        "\"hand\"",
        "fetch/pick(glass)/attach",
    ] {
        assert!(page.contains(name), "{name}");
    }
}

#[test]
fn the_timeline_follows_the_segments_and_hulls_become_triangles() {
    let page = html::render(&fixture()).expect("the fixture renders");
    let data = page
        .split("<script type=\"application/json\" id=\"ctask-plan\">")
        .nth(1)
        .and_then(|rest| rest.split("</script>").next())
        .expect("the page embeds its data");
    let view: Value = serde_json::from_str(data).expect("the data is JSON");
    let segments = view["segments"].as_array().expect("segments");
    assert_eq!(segments.len(), 8);
    let mut t = 0.0;
    for s in segments {
        assert_eq!(s["t0"].as_f64(), Some(t), "{s}");
        let t1 = s["t1"].as_f64().expect("an end");
        assert!(t1 > t, "{s}");
        t = t1;
    }
    assert_eq!(view["duration"].as_f64(), Some(t));
    assert_eq!(
        segments[2]["hierarchy"],
        serde_json::json!(["fetch", "pick(glass)", "attach"])
    );
    // The base's last motion turns from +pi/2 to -3.0 rad the short way (through pi): 1.71
    // rad, not 4.57.
    let times = segments[4]["times"].as_array().expect("waypoint times");
    let turn = times[2].as_f64().unwrap() - times[1].as_f64().unwrap();
    let expected = (0.7f64.powi(2)
        + 0.6f64.powi(2)
        + (2.0 * std::f64::consts::PI - 3.0 - std::f64::consts::FRAC_PI_2).powi(2))
    .sqrt();
    assert!((turn - expected).abs() < 1e-9, "{turn} vs {expected}");
    let hand = &view["robot"]["links"][4];
    assert_eq!(hand["name"], "hand");
    let hull = &hand["shapes"][0]["shape"];
    assert_eq!(hull["type"], "hull");
    // A box with a point on top: 9 vertices, 14 triangles (the top face becomes 4).
    assert_eq!(hull["vertices"].as_array().map(Vec::len), Some(9));
    assert_eq!(hull["triangles"].as_array().map(Vec::len), Some(14));
}

#[test]
fn names_cannot_break_out_of_the_page() {
    let mut doc = fixture();
    doc.task = "</script><script>alert(1)</script>".into();
    if let DocSegment::Motion { action, .. } = &mut doc.segments[0] {
        *action = "t/</SCRIPT><!-- x".into();
    }
    let page = html::render(&doc).expect("odd names are still names");
    assert_eq!(page.matches("</script>").count(), 5);
    assert!(!page.to_ascii_lowercase().contains("</script><script>alert"));
    assert!(page.contains("&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;"));
    assert!(page.contains("\\u003c/SCRIPT>\\u003c!-- x"));
}

#[test]
fn numbers_that_are_not_finite_are_refused_by_name() {
    let mut doc = fixture();
    doc.world.objects[2].pose[0] = f64::NAN;
    let e = refused(&doc);
    assert!(
        e.contains("object `glass`") && e.contains("not a finite number"),
        "{e}"
    );

    let mut doc = fixture();
    if let DocSegment::Motion { path, .. } = &mut doc.segments[1] {
        path[1][1] = f64::INFINITY;
    }
    let e = refused(&doc);
    assert!(
        e.contains("segment 1 (fetch/pick(glass)/reach)") && e.contains("not a finite number"),
        "{e}"
    );

    let mut doc = fixture();
    doc.start.q[3] = f64::NAN;
    assert!(refused(&doc).contains("start.q value 3"));

    let mut doc = fixture();
    doc.world.robot.joints[1].origin[6] = f64::NAN;
    let e = refused(&doc);
    assert!(
        e.contains("robot `mm` is malformed") && e.contains("shoulder"),
        "{e}"
    );

    let mut doc = fixture();
    doc.world.objects[0].shape = DocShape::Box {
        half_extents: [0.1, f64::NAN, 0.1],
    };
    let e = refused(&doc);
    assert!(e.contains("fixed object `table_a`"), "{e}");
}

#[test]
fn shapes_the_format_does_not_know_and_missing_fields_are_refused_on_reading() {
    let mut v = fixture_json();
    v["world"]["objects"][0]["shape"] = serde_json::json!({ "torus": { "r": 1.0 } });
    let e = Document::from_json(&v.to_string()).expect_err("a torus is no shape of the format");
    assert!(
        e.contains("does not match the ctask-plan/1 format") && e.contains("torus"),
        "{e}"
    );

    for field in ["joints", "world", "segments"] {
        let mut v = fixture_json();
        v.as_object_mut().expect("an object").remove(field);
        let e = Document::from_json(&v.to_string()).expect_err("a missing field");
        assert!(e.contains(&format!("missing field `{field}`")), "{e}");
    }
    // JSON has no NaN: a writer that wrote one wrote text that is not JSON.
    let text = FIXTURE.replace(
        "[1.7, 0.0, 0.32, 1, 0, 0, 0]",
        "[NaN, 0.0, 0.32, 1, 0, 0, 0]",
    );
    let e = Document::from_json(&text).expect_err("NaN is not JSON");
    assert!(e.contains("is not valid JSON"), "{e}");
}

#[test]
fn names_that_refer_to_nothing_are_refused() {
    let mut doc = fixture();
    if let DocSegment::Attach { link, .. } = &mut doc.segments[2] {
        *link = "paw".into();
    }
    let e = refused(&doc);
    assert!(e.contains("`paw`, which is not a link of the robot"), "{e}");

    let mut doc = fixture();
    if let DocSegment::Detach { object, .. } = &mut doc.segments[6] {
        *object = "table_b".into();
    }
    let e = refused(&doc);
    assert!(
        e.contains("`table_b`, a fixed object, not a movable object"),
        "{e}"
    );

    let mut doc = fixture();
    if let DocSegment::Motion { group, .. } = &mut doc.segments[0] {
        *group = "legs".into();
    }
    assert!(refused(&doc).contains("group `legs`"));

    let mut doc = fixture();
    if let DocSegment::Motion { path, .. } = &mut doc.segments[0] {
        path[1].pop();
    }
    let e = refused(&doc);
    assert!(
        e.contains("waypoint 1, has 2 values, where 3 are expected"),
        "{e}"
    );

    let mut doc = fixture();
    doc.joints.swap(0, 1);
    assert!(refused(&doc).contains("`joints` lists [base.y, base.x"));

    let mut doc = fixture();
    doc.format = "ctask-plan/9".into();
    assert!(refused(&doc).contains("format `ctask-plan/9`"));
}

/// A 100 MB document (one motion of millions of waypoints) is read, and then refused by
/// the viewer with its size; writing it leaves no file behind and an older page untouched.
#[test]
fn a_100_mb_document_is_refused_and_leaves_no_file() {
    let mut v = fixture_json();
    let row = "[0.1234567890123, 0.1234567890123, 0.1234567890123]";
    let rows = 100_000_000 / (row.len() + 1);
    let mut path = String::with_capacity(rows * (row.len() + 1) + 2);
    path.push('[');
    for k in 0..rows {
        if k > 0 {
            path.push(',');
        }
        path.push_str(row);
    }
    path.push(']');
    v["segments"][0]["path"] = Value::Null;
    let text = v
        .to_string()
        .replacen("\"path\":null", &format!("\"path\":{path}"), 1);
    drop(path);
    assert!(text.len() > 100_000_000, "{} bytes", text.len());
    let doc = Document::from_json(&text).expect("a large document is still a document");
    drop(text);

    let waypoints: usize = doc
        .segments
        .iter()
        .map(|s| match s {
            DocSegment::Motion { path, .. } => path.len(),
            _ => 0,
        })
        .sum();
    assert!(waypoints > rows);

    let dir = scratch("large");
    let page = dir.join("plan.html");
    let e = html::write(&doc, &page)
        .expect_err("too large to draw")
        .to_string();
    assert!(
        e.contains(&format!("{waypoints} waypoints"))
            && e.contains(&format!("at most {}", html::MAX_WAYPOINTS)),
        "{e}"
    );
    let left: Vec<_> = std::fs::read_dir(&dir).expect("the folder").collect();
    assert!(left.is_empty(), "{left:?}");

    std::fs::write(&page, "an older page").expect("a file");
    html::write(&doc, &page).expect_err("still too large");
    assert_eq!(
        std::fs::read_to_string(&page).expect("the file"),
        "an older page"
    );
    assert_eq!(std::fs::read_dir(&dir).expect("the folder").count(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_page_is_written_whole_or_not_at_all() {
    let dir = scratch("write");
    let page = dir.join("plan.html");
    html::write(&fixture(), &page).expect("written");
    let text = std::fs::read_to_string(&page).expect("the page");
    assert_eq!(text, html::render(&fixture()).expect("renders"));
    assert_eq!(std::fs::read_dir(&dir).expect("the folder").count(), 1);
    let e = html::write(&fixture(), &dir.join("missing/plan.html")).expect_err("no folder");
    assert!(e.to_string().contains("cannot write"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unsolved_plan_without_segments_is_still_drawn() {
    let mut doc = fixture();
    doc.solved = false;
    doc.goal.satisfied = false;
    doc.segments.clear();
    doc.final_state = doc.start.clone();
    let page = html::render(&doc).expect("an empty plan is drawn");
    assert!(page.contains("\"duration\":0.0"));
}
