//! The file system, as the analyses see it: imports, URDF and PDDL files are read relative
//! to the file that names them, as `ctask check` reads them. Text of the document being
//! analysed comes from the editor; the files it names come from disk, as saved.

pub use ctask_ide::FsLoader;
