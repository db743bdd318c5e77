//! The plan viewer in a real browser: headless Chromium opens the page written for a small
//! fetch-and-place plan, with no network and no DevTools protocol. The page's own check
//! (its kinematics against ctask-geom's, its replay against the document, no console error,
//! no request) is read from the DOM Chromium dumps; screenshots at two times must show a
//! scene, and the robot in different places.

use ctask_plan::Document;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TEST: &str = "html_chromium";
/// How long one Chromium run may take before the test gives up on it.
const RUN_LIMIT: Duration = Duration::from_secs(60);
const WIDTH: u32 = 900;
const HEIGHT: u32 = 600;

/// Debian's headless shell of Chromium (the same engine without the browser's windows, and
/// much quicker to start), or else Chromium itself.
fn browser() -> Option<PathBuf> {
    let shell = std::env::var_os("PATH").and_then(|path| {
        std::env::split_paths(&path)
            .map(|d| d.join("chromium-headless-shell"))
            .find(|p| p.is_file())
    });
    shell.or_else(|| {
        ctask_testenv::program_or_skip(
            TEST,
            "chromium",
            "apt-get install chromium-headless-shell, or chromium",
        )
    })
}

fn fixture() -> Document {
    let text = include_str!("fixtures/fetch.json");
    Document::from_json(text).expect("the fixture is a plan document")
}

/// A scratch folder of this test, emptied first.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ctask-render-{TEST}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// Runs Chromium headless on `url` with `extra` flags and returns its standard output and
/// the lines of the page's console (Chromium logs them to standard error). The page is
/// given time to run its scripts (virtual time, so timers do not wait for the clock); WebGL
/// runs on the CPU (SwiftShader).
fn chromium(program: &Path, profile: &Path, url: &str, extra: &[String]) -> (String, Vec<String>) {
    // The output goes to files: a DOM dump is larger than a pipe holds, and a child that
    // blocks on a full pipe would never finish.
    let out_path = profile.with_extension("stdout");
    let err_path = profile.with_extension("stderr");
    let file = |p: &Path| std::fs::File::create(p).expect("an output file");
    let mut child = Command::new(program)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--no-first-run",
            "--disable-extensions",
            "--disable-background-networking",
            "--hide-scrollbars",
            "--virtual-time-budget=5000",
            "--enable-logging=stderr",
            "--v=0",
            &format!("--window-size={WIDTH},{HEIGHT}"),
            &format!("--user-data-dir={}", profile.display()),
        ])
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(file(&out_path))
        .stderr(file(&err_path))
        .spawn()
        .expect("chromium starts");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("waiting for chromium") {
            break status;
        }
        if start.elapsed() > RUN_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish on {url} within {RUN_LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let read =
        |p: &Path| String::from_utf8_lossy(&std::fs::read(p).expect("the output")).into_owned();
    let (stdout, stderr) = (read(&out_path), read(&err_path));
    assert!(
        status.success(),
        "chromium failed on {url}: {status}\n{stderr}"
    );
    let console = stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE"))
        .map(str::to_string)
        .collect();
    (stdout, console)
}

/// The text of the page's `#ctask-check` element in a DOM dump.
fn check_text(dom: &str) -> &str {
    let at = dom
        .find("id=\"ctask-check\"")
        .unwrap_or_else(|| panic!("the dump has no #ctask-check:\n{dom}"));
    let rest = &dom[at..];
    let open = rest.find('>').expect("the element's start tag ends") + 1;
    let close = rest.find("</pre>").expect("the element ends");
    &rest[open..close]
}

/// RGB pixels of a PNG screenshot.
fn pixels(path: &Path) -> Vec<[u8; 3]> {
    let file = std::fs::File::open(path).expect("the screenshot was written");
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a sized image")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    assert_eq!(
        (info.width, info.height),
        (WIDTH, HEIGHT),
        "screenshot size"
    );
    let step = info.color_type.samples();
    assert!(step >= 3, "a colour screenshot, got {:?}", info.color_type);
    buf[..info.buffer_size()]
        .chunks_exact(step)
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

fn differ(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(b).any(|(x, y)| x.abs_diff(y) > 24)
}

#[test]
fn the_viewer_loads_checks_itself_and_moves_the_robot() {
    let Some(program) = browser() else {
        return;
    };
    let dir = scratch();
    let page = dir.join("fetch.html");
    ctask_render::html::write(&fixture(), &page).expect("the fixture renders");
    let url = format!("file://{}", page.display());

    // The page's own verdict, at the middle of the plan.
    let (dom, console) = chromium(
        &program,
        &dir.join("check"),
        &format!("{url}#t=0.5"),
        &["--dump-dom".into()],
    );
    assert!(
        console.is_empty(),
        "the page wrote to its console:\n{}",
        console.join("\n")
    );
    let check = check_text(&dom);
    assert!(
        check.starts_with("ok\n"),
        "the page's check failed:\n{check}"
    );
    assert!(check.contains("segments 8"), "{check}");
    assert!(check.contains("webgl yes"), "{check}");

    // Screenshots of the scene alone at the start and at the end, taken side by side (each
    // browser with a profile of its own).
    let shot = |t: &str, name: &str| -> Vec<[u8; 3]> {
        let png = dir.join(format!("{name}.png"));
        let (_, console) = chromium(
            &program,
            &dir.join(name),
            &format!("{url}#t={t}&bare"),
            &[format!("--screenshot={}", png.display())],
        );
        assert!(
            console.is_empty(),
            "the page wrote to its console:\n{}",
            console.join("\n")
        );
        pixels(&png)
    };
    let (start, end) = std::thread::scope(|s| {
        let start = s.spawn(|| shot("0", "start"));
        let end = shot("1", "end");
        (start.join().expect("the start screenshot"), end)
    });
    for (name, image) in [("start", &start), ("end", &end)] {
        let background = image[0];
        let drawn = image.iter().filter(|p| differ(**p, background)).count();
        assert!(
            drawn * 20 > image.len(),
            "the {name} screenshot is nearly blank: {drawn} of {} pixels differ from the background",
            image.len()
        );
    }
    let moved = start
        .iter()
        .zip(&end)
        .filter(|(a, b)| differ(**a, **b))
        .count();
    assert!(
        moved * 200 > start.len(),
        "the robot did not move between t=0 and t=1: {moved} pixels differ"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
