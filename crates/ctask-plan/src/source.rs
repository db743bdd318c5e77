//! Rebuilding a URDF robot from the files its document names (`world.robot.source`): each
//! file is read again and compared with the SHA-256 the document recorded, the URDF's
//! collision meshes are resolved by the same rules as when it was planned (ctask-geom's
//! reader, on the recorded package path after the caller's folders), and the robot's link
//! shapes are replaced by the URDF's own, meshes as convex hulls whatever collision model
//! the plan used, except that a plan made on decomposed meshes gets the same decomposition
//! (deterministic: the same file gives the same parts). The validator replays the plan on
//! that robot too.
//!
//! A document is untrusted: its paths are checked before anything is opened, only regular
//! files are read and only up to a size, and the mesh paths it records are compared, never
//! opened (the meshes read are the ones the URDF names).

use crate::document::{DocFile, DocGeometry, DocRobot, DocRobotSource, pose_from_doc, pose_to_doc};
use ctask_geom::urdf::{self, FileSource, MeshBudget, PackagePath};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::Path;

/// The longest path a document may name (the common `PATH_MAX`).
pub const MAX_PATH_BYTES: usize = 4096;

/// The largest SRDF or spherized URDF read back.
const MAX_FILE_BYTES: usize = urdf::MAX_URDF_BYTES;

/// How far a joint's origin in the document may be from the URDF's (metres, radians).
const JOINT_TOLERANCE: f64 = 1e-9;

/// What re-reading a robot's files gave: the problems found, and the robot with the
/// URDF's own link shapes when the URDF could be read.
#[derive(Debug)]
pub struct FromFiles {
    pub findings: Vec<String>,
    pub robot: Option<DocRobot>,
}

/// Reads the files of `source` again (see the module documentation). `package_path` is
/// searched for `package://` URIs before the folders the document recorded.
pub fn from_files(robot: &DocRobot, source: &DocRobotSource, package_path: &[String]) -> FromFiles {
    let mut findings = Vec::new();
    let urdf_bytes = read_recorded("URDF", &source.urdf, &mut findings);
    if let Some(srdf) = &source.srdf {
        read_recorded("SRDF", srdf, &mut findings);
    }
    if let Some(spheres) = &source.spheres {
        read_recorded("spherized URDF", spheres, &mut findings);
    }
    let Some(bytes) = urdf_bytes else {
        return FromFiles {
            findings,
            robot: None,
        };
    };
    let Ok(text) = String::from_utf8(bytes) else {
        findings.push(format!(
            "the URDF `{}` is not UTF-8 text",
            shown(&source.urdf.path)
        ));
        return FromFiles {
            findings,
            robot: None,
        };
    };
    // Mesh paths are relative to the URDF's folder, and its parents' names are where a
    // `package://` package may be, as when the check read it.
    let folder = Path::new(&source.urdf.path)
        .parent()
        .map_or_else(std::path::PathBuf::new, Path::to_path_buf);
    let packages = PackagePath::new(package_path.to_vec())
        .then(&PackagePath::new(source.package_path.clone()));
    let mut budget = MeshBudget::ONE_ROBOT;
    let read = urdf::load(
        &text,
        &source.urdf.path,
        &packages,
        &mut FileSource { folder },
        &mut budget,
    );
    for p in &read.problems {
        findings.push(format!(
            "the URDF `{}`: {}",
            shown(&source.urdf.path),
            shown(&p.to_string())
        ));
    }
    let Some(u) = read.urdf else {
        return FromFiles {
            findings,
            robot: None,
        };
    };
    compare_meshes(&u, source, &mut findings);
    let decomposed = source.collision == crate::document::DocCollision::Decomposed;
    let rebuilt = with_urdf_shapes(robot, &u, decomposed, &mut findings);
    FromFiles {
        findings,
        robot: Some(rebuilt),
    }
}

/// Reads a recorded file and compares its hash; the bytes when it could be read.
fn read_recorded(what: &str, f: &DocFile, findings: &mut Vec<String>) -> Option<Vec<u8>> {
    if let Err(e) = check_path(&f.path) {
        findings.push(format!("the {what}'s recorded path {e}"));
        return None;
    }
    match read_regular(Path::new(&f.path), MAX_FILE_BYTES) {
        Err(e) => {
            findings.push(format!(
                "the {what} `{}` cannot be read ({e}); the document recorded SHA-256 {}",
                shown(&f.path),
                shown(&f.sha256)
            ));
            None
        }
        Ok(bytes) => {
            let now = urdf::sha256_hex(&bytes);
            if now != f.sha256 {
                findings.push(format!(
                    "the {what} `{}` has changed: its SHA-256 is {now}, the document recorded {}",
                    shown(&f.path),
                    shown(&f.sha256)
                ));
            }
            Some(bytes)
        }
    }
}

/// Why a recorded path is not one to open: empty, too long, or holding a NUL byte.
fn check_path(p: &str) -> Result<(), String> {
    if p.is_empty() {
        return Err("is empty".into());
    }
    if p.len() > MAX_PATH_BYTES {
        return Err(format!(
            "is {} bytes long; a path holds at most {MAX_PATH_BYTES}",
            p.len()
        ));
    }
    if p.contains('\0') {
        return Err(format!("`{}` holds a NUL byte", shown(p)));
    }
    Ok(())
}

/// The bytes of the regular file at `path`, refused past `limit`: a device or a pipe
/// could be read forever.
fn read_regular(path: &Path, limit: usize) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file".into());
    }
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() > limit {
        return Err(format!("larger than {} MiB", limit >> 20));
    }
    Ok(bytes)
}

/// Every recorded mesh must be one the URDF names, read now with the same content, and
/// every mesh the URDF names must be recorded.
fn compare_meshes(u: &urdf::Urdf, source: &DocRobotSource, findings: &mut Vec<String>) {
    let now = u.mesh_files();
    let named: BTreeSet<&str> = u
        .links
        .iter()
        .flat_map(|l| &l.collisions)
        .filter_map(|c| match &c.geometry {
            urdf::Geometry::Mesh { filename, .. } => Some(filename.as_str()),
            _ => None,
        })
        .collect();
    let mut recorded = BTreeSet::new();
    for m in &source.meshes {
        recorded.insert(m.uri.as_str());
        if !named.contains(m.uri.as_str()) {
            findings.push(format!(
                "the document records the mesh `{}`, which the URDF does not name",
                shown(&m.uri)
            ));
            continue;
        }
        match now.get(&m.uri) {
            // The URDF's problems say why it was not read.
            None => findings.push(format!(
                "the mesh `{}` (read at `{}` when planned, SHA-256 {}) cannot be read now",
                shown(&m.uri),
                shown(&m.path),
                shown(&m.sha256)
            )),
            Some(f) if f.sha256 != m.sha256 => findings.push(format!(
                "the mesh `{}` has changed: at `{}` its SHA-256 is {}, the document recorded {} (read at `{}`)",
                shown(&m.uri),
                shown(&f.path),
                f.sha256,
                shown(&m.sha256),
                shown(&m.path)
            )),
            Some(_) => {}
        }
    }
    for uri in named.iter().filter(|u| !recorded.contains(*u)) {
        findings.push(format!(
            "the URDF names the mesh `{}`, which the document does not record",
            shown(uri)
        ));
    }
}

/// The document's robot with every link the URDF has given the URDF's collision shapes
/// (meshes as hulls, or as their convex parts when `decomposed`), and its joints compared
/// with the URDF's.
fn with_urdf_shapes(
    robot: &DocRobot,
    u: &urdf::Urdf,
    decomposed: bool,
    findings: &mut Vec<String>,
) -> DocRobot {
    let mut out = robot.clone();
    for l in &u.links {
        let Some(link) = out.links.iter_mut().find(|d| d.name == l.name) else {
            findings.push(format!(
                "the URDF has a link `{}`, which the document's robot does not",
                shown(&l.name)
            ));
            continue;
        };
        let mut geometry = Vec::with_capacity(l.collisions.len());
        for c in &l.collisions {
            // A mesh without a hull is among the URDF's problems already.
            let shapes = if decomposed {
                c.geometry.decomposed()
            } else {
                c.geometry.shape().into_iter().collect()
            };
            for shape in shapes {
                geometry.push(DocGeometry {
                    shape: crate::document::shape_to_doc(&shape),
                    origin: pose_to_doc(&c.origin.pose()),
                });
            }
        }
        link.geometry = geometry;
    }
    for j in &u.joints {
        let Some(d) = robot.joints.iter().find(|d| d.name == j.name) else {
            findings.push(format!(
                "the URDF has a joint `{}`, which the document's robot does not",
                shown(&j.name)
            ));
            continue;
        };
        let Ok(origin) = pose_from_doc(&d.origin) else {
            // The document's own check reports a malformed pose.
            continue;
        };
        let want = j.origin.pose();
        let dt = (origin.translation.vector - want.translation.vector).norm();
        let dr = origin.rotation.angle_to(&want.rotation);
        if !(dt <= JOINT_TOLERANCE && dr <= JOINT_TOLERANCE) {
            findings.push(format!(
                "joint `{}` is placed {dt:.3e} m and {dr:.3e} rad from where the URDF places it",
                shown(&j.name)
            ));
        }
    }
    out
}

/// A string from the document or a file, cut short for a message.
fn shown(s: &str) -> String {
    const MAX: usize = 200;
    if s.len() <= MAX {
        return s.to_string();
    }
    let mut end = MAX;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} bytes)", &s[..end], s.len())
}
