//! Pictures of the documents ctask writes. Every renderer reads plain data (a plan
//! document, a trajectory tree, a hierarchy, an experiment's numbers) and returns the text
//! of one file: an SVG picture, drawn through plotters' SVG backend, or the self-contained
//! HTML page of the 3-D plan viewer ([`html`]). The CLI decides where it goes;
//! [`write_atomic`] writes it whole or not at all.

mod error;
pub mod gates;
mod geometry;
pub mod hierarchy;
pub mod html;
pub mod layout;
pub mod plan_view;
pub mod plot;
pub mod replay;
mod style;
pub mod tree;

pub use error::RenderError;

/// The largest document `ctask render` reads. A plan document of a long search with its
/// tree runs to a few megabytes; past this size a picture would hold more than anyone can
/// see, and reading it would cost seconds.
pub const MAX_DOCUMENT_BYTES: u64 = 64 << 20;

/// Writes `bytes` to a temporary file in `path`'s directory and renames it to `path`, so
/// that a reader never sees half a picture and a failure leaves nothing behind.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> Result<(), String> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .ok_or_else(|| format!("`{}` names no file", path.display()))?;
    let tmp = dir.join(format!(".{file}.{}.tmp", std::process::id()));
    let written = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot write `{}`: {e}", path.display())
    })
}
