//! The plan viewer: one self-contained HTML file with a 3-D view of the robot and its world
//! (three.js, inlined), the robot moving along the plan with a time slider, play/pause and
//! speed, the segment being played and the actions of the hierarchy it belongs to.
//!
//! The page poses the robot itself: it interpolates the configuration between waypoints
//! (linearly, wrapping variables the short way, as the plan's motions are checked) and runs
//! forward kinematics over the joint tree. Sending configurations rather than link poses
//! keeps the page small and the motion between waypoints exact at any time on the slider;
//! the page checks its kinematics against ctask-geom's at the start and the end, and its
//! replay of attachments against the document's final object poses, and writes the verdict
//! into the page (`#ctask-check`), where a test reads it.
//!
//! No request leaves the page: its Content-Security-Policy allows no source but its own
//! inline scripts and the `blob:` URLs it makes of the inlined three.js modules.

mod scene;

pub use scene::{MAX_HULL_POINTS, MAX_OBJECTS, MAX_SEGMENTS, MAX_WAYPOINTS};

use ctask_plan::Document;
use std::fmt;
use std::path::Path;

/// The largest page the viewer writes.
pub const MAX_PAGE_BYTES: usize = 64 << 20;

const TEMPLATE: &str = include_str!("page.html");
const STYLE: &str = include_str!("viewer.css");
const VIEWER: &str = include_str!("viewer.js");
const THREE_CORE: &str = include_str!("../../vendor/three/three.core.min.js");
const THREE_MODULE: &str = include_str!("../../vendor/three/three.module.min.js");
const ORBIT_CONTROLS: &str = include_str!("../../vendor/three/OrbitControls.js");

/// Why a document could not be drawn or written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    message: String,
}

impl Error {
    pub(crate) fn new(message: impl Into<String>) -> Self {
        Error {
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// The viewer page for `doc`, or why the document cannot be drawn (a malformed robot, a
/// number that is not finite, a name that refers to nothing, more than the viewer draws).
pub fn render(doc: &Document) -> Result<String, Error> {
    let view = scene::view(doc)?;
    let data = serde_json::to_string(&view)
        .map_err(|e| Error::new(format!("the viewer's data cannot be written: {e}")))?;
    // Inside a script element only `</script` would end the text early; escaping every `<`
    // keeps the JSON what it was.
    let data = data.replace('<', "\\u003c");
    let size = TEMPLATE.len()
        + STYLE.len()
        + VIEWER.len()
        + THREE_CORE.len()
        + THREE_MODULE.len()
        + ORBIT_CONTROLS.len()
        + data.len();
    if size > MAX_PAGE_BYTES {
        return Err(Error::new(format!(
            "the page would take {} MB; the viewer writes at most {} MB",
            size >> 20,
            MAX_PAGE_BYTES >> 20
        )));
    }
    let title = escape_text(&format!("ctask plan: {} ({})", doc.task, doc.source));
    fill(
        TEMPLATE,
        &[
            ("TITLE", &title),
            ("STYLE", STYLE),
            ("DATA", &data),
            ("THREE_CORE", THREE_CORE),
            ("THREE_MODULE", THREE_MODULE),
            ("ORBIT_CONTROLS", ORBIT_CONTROLS),
            ("VIEWER", VIEWER),
        ],
    )
}

/// Renders `doc` and writes the page to `path`. The page is written to a temporary file
/// beside `path` and renamed over it, so that a failure leaves no half-written page behind
/// (and an older page at `path` untouched).
pub fn write(doc: &Document, path: &Path) -> Result<(), Error> {
    let page = render(doc)?;
    crate::write_atomic(path, page.as_bytes()).map_err(Error::new)
}

/// Replaces each `{{NAME}}` of the template by its text. Only the template is scanned, so
/// inserted text that happens to hold braces is left alone.
fn fill(template: &str, parts: &[(&str, &str)]) -> Result<String, Error> {
    let mut out =
        String::with_capacity(template.len() + parts.iter().map(|p| p.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        let close = after
            .find("}}")
            .ok_or_else(|| Error::new("the page template has an unclosed `{{`"))?;
        let name = &after[..close];
        let text = parts
            .iter()
            .find(|p| p.0 == name)
            .ok_or_else(|| Error::new(format!("the page template names no part `{name}`")))?;
        out.push_str(text.1);
        rest = &after[close + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Text for an HTML element's content.
fn escape_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The inlined scripts are raw text inside `<script>` elements: none may hold a closing
    /// tag or a comment opener, which would end or change that text.
    #[test]
    fn inlined_scripts_cannot_end_their_script_element() {
        for (name, text) in [
            ("three.core.min.js", THREE_CORE),
            ("three.module.min.js", THREE_MODULE),
            ("OrbitControls.js", ORBIT_CONTROLS),
            ("viewer.js", VIEWER),
        ] {
            let lower = text.to_ascii_lowercase();
            assert!(!lower.contains("</script"), "{name} holds `</script`");
            assert!(!lower.contains("<!--"), "{name} holds `<!--`");
        }
    }

    /// The page loads the modules from `blob:` URLs, rewriting the specifiers by which they
    /// import each other; an update of the vendored files must keep them.
    #[test]
    fn the_module_specifiers_the_viewer_rewrites_are_there() {
        assert_eq!(THREE_MODULE.matches("\"./three.core.min.js\"").count(), 2);
        assert!(!THREE_CORE.contains("from\""), "the core imports nothing");
        assert_eq!(ORBIT_CONTROLS.matches("from 'three';").count(), 1);
        assert!(VIEWER.contains("\"./three.core.min.js\""));
        assert!(VIEWER.contains("from 'three';"));
    }

    #[test]
    fn the_template_is_filled_once_per_name() {
        let page = fill("a{{X}}b{{Y}}c", &[("X", "{{Y}}"), ("Y", "2")]).expect("known names");
        assert_eq!(page, "a{{Y}}b2c");
        assert!(fill("{{Z}}", &[]).is_err());
        assert!(fill("{{X", &[("X", "")]).is_err());
    }
}
