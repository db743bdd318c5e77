//! The file system, as the analyses see it: imports, URDF and PDDL files are read relative
//! to the file that names them, as `ctask check` reads them.

use ctask_ide::SourceLoader;

/// Reads files from disk. Text of the document being analysed comes from the editor; the
/// files it names come from disk, as saved.
#[derive(Debug, Default)]
pub struct FsLoader;

impl SourceLoader for FsLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        let full = std::path::Path::new(from)
            .parent()
            .unwrap_or_else(|| std::path::Path::new(""))
            .join(path);
        match std::fs::read(&full) {
            Ok(b) => Ok((full.display().to_string(), b)),
            Err(e) => Err(e.to_string()),
        }
    }
}
