//! The file system, as the analyses see it: imports, URDF and PDDL files are read relative
//! to the file that names them, as `ctask check` reads them. Text of the document being
//! analysed comes from the editor, and so does the text of every file it reads that is open
//! in the editor (unsaved changes included); other files come from disk, as saved.

use std::collections::HashMap;
use std::sync::Arc;

use ctask_ide::{FsLoader, SourceLoader};

/// The texts of open documents by path, over the file system.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    pub texts: Arc<HashMap<String, String>>,
}

impl SourceLoader for Overlay {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        if let Some(full) = FsLoader.resolve(from, path)
            && let Some(text) = self.texts.get(&full)
        {
            return Ok((full, text.clone().into_bytes()));
        }
        FsLoader.load(from, path)
    }

    fn resolve(&mut self, from: &str, path: &str) -> Option<String> {
        FsLoader.resolve(from, path)
    }

    fn package_path(&mut self) -> Vec<String> {
        FsLoader.package_path()
    }
}
