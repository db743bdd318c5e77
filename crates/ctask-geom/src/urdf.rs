//! The URDF reader: text → links (with their collision geometry and its origins) and joints
//! (kinds, axes, limits) as plain data, in tree order, with what is wrong as values; then
//! collision meshes, read through a [`MeshSource`] (the reader does no IO) and turned into
//! convex hulls. XML is parsed by urdf-rs. Visual geometry is never read. [`load`] does both;
//! [`FileSource`] and [`load_file`] are the only code of the crate that reads files.
//!
//! Mesh URIs resolve without a ROS installation: `package://NAME/rest` against each folder of
//! the package path ([`PackagePath`], the `ROS_PACKAGE_PATH` convention) first, then against
//! a folder named `NAME` that holds the URDF (or one of its parents) or stands beside one of
//! them, last against a parent whose `package.xml` names `NAME`. `rest` never climbs out of
//! the package (`..` past its start is refused before anything is read). `file://` and plain
//! paths are relative to the URDF's folder unless absolute.

use crate::decompose;
use crate::mesh::{self, MeshError, MeshFormat, TriMesh};
use crate::pose::{Point3, Pose, Vector3, pose_from_xyz_rpy};
use crate::robot::{JointKind, ModelError, Robot, RobotBuilder, VarLimit};
use crate::shapes::Shape;
use nalgebra::Unit;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

/// URDF files nested deeper than this are refused before the XML parser (which recurses)
/// sees them.
pub const MAX_URDF_DEPTH: usize = 64;

/// [`load_file`] reads URDF files up to this size.
pub const MAX_URDF_BYTES: usize = 64 << 20;

/// How far above the URDF's folder `package://` looks for its package.
const MAX_PACKAGE_LEVELS: usize = 64;

/// A URDF `origin`: a translation and fixed-axis roll, pitch and yaw.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Origin {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

impl Origin {
    pub fn pose(&self) -> Pose {
        pose_from_xyz_rpy(self.xyz, self.rpy)
    }
}

/// A collision element's geometry, in URDF's terms (full box sizes, cylinder and capsule
/// lengths along z).
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    Box {
        size: [f64; 3],
    },
    Cylinder {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    Capsule {
        radius: f64,
        length: f64,
    },
    /// A mesh file; `hull` is the convex hull of its vertices, scaled, once
    /// [`load_meshes`] has read it, `mesh` its vertices and triangles as read (unscaled,
    /// for [`Geometry::decomposed`]), and `file` where it was found and what it held.
    Mesh {
        filename: String,
        scale: [f64; 3],
        hull: Option<Arc<[Point3]>>,
        mesh: Option<Arc<TriMesh>>,
        file: Option<MeshFile>,
    },
}

/// The file a mesh URI was read from: its path (relative to the URDF's folder unless
/// absolute) and the SHA-256 of its bytes, so that a plan can name the exact file it was
/// planned with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshFile {
    pub path: String,
    pub sha256: String,
}

/// The SHA-256 of `bytes` as 64 lowercase hexadecimal digits: how a plan document names
/// the content of a robot file.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    use std::fmt::Write;
    let digest = Sha256::digest(bytes);
    let mut out = String::with_capacity(64);
    for b in digest {
        // Writing to a String cannot fail.
        let _ = write!(out, "{b:02x}");
    }
    out
}

impl Geometry {
    /// The collision shape; `None` for a mesh not (successfully) loaded.
    pub fn shape(&self) -> Option<Shape> {
        Some(match self {
            Geometry::Box { size } => Shape::cuboid(0.5 * size[0], 0.5 * size[1], 0.5 * size[2]),
            Geometry::Cylinder { radius, length } => Shape::cylinder(*radius, 0.5 * length),
            Geometry::Sphere { radius } => Shape::sphere(*radius),
            Geometry::Capsule { radius, length } => Shape::capsule(
                Point3::new(0.0, 0.0, -0.5 * length),
                Point3::new(0.0, 0.0, 0.5 * length),
                *radius,
            ),
            Geometry::Mesh { hull, .. } => Shape::ConvexMesh {
                points: hull.as_ref()?.to_vec(),
            },
        })
    }

    /// The collision shapes when meshes are decomposed: a mesh as the convex parts of its
    /// decomposition ([`crate::decompose`], scaled as the URDF says), any other geometry as
    /// [`Geometry::shape`]; nothing for a mesh not (successfully) loaded.
    pub fn decomposed(&self) -> Vec<Shape> {
        let Geometry::Mesh {
            scale,
            hull: Some(hull),
            mesh: Some(mesh),
            ..
        } = self
        else {
            return self.shape().into_iter().collect();
        };
        // A linear map keeps a part convex, so the parts of the unscaled mesh, scaled, are
        // the parts of the scaled mesh; a mesh with a hull always has them, and the hull
        // stands in should V-HACD give none.
        let parts = decompose::convex_parts(mesh).unwrap_or_else(|_| vec![hull.to_vec()]);
        let s = *scale;
        parts
            .into_iter()
            .map(|part| Shape::ConvexMesh {
                points: part
                    .iter()
                    .map(|p| Point3::new(p.x * s[0], p.y * s[1], p.z * s[2]))
                    .collect(),
            })
            .collect()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    pub origin: Origin,
    pub geometry: Geometry,
}

#[derive(Clone, Debug, PartialEq)]
pub struct UrdfLink {
    pub name: String,
    /// The index of the joint that places this link; `None` for the root.
    pub parent_joint: Option<usize>,
    pub collisions: Vec<Collision>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfJointKind {
    Fixed,
    Revolute,
    /// A revolute joint without limits: its range is one turn, −π..π.
    Continuous,
    Prismatic,
}

#[derive(Clone, Debug, PartialEq)]
pub struct UrdfJoint {
    pub name: String,
    pub kind: UrdfJointKind,
    /// Indices into [`Urdf::links`].
    pub parent: usize,
    pub child: usize,
    pub origin: Origin,
    /// The unit axis; `None` when the file gives a zero or non-finite one.
    pub axis: Option<[f64; 3]>,
    /// `(lower, upper)`: the file's limits for revolute and prismatic joints (−π..π when
    /// they are unusable, which is reported), −π..π for continuous ones, 0..0 when fixed.
    pub limits: (f64, f64),
    /// The joint this one follows (`<mimic joint="…"/>`); kept to be reported, not obeyed.
    pub mimic: Option<String>,
}

/// A URDF robot: `links[0]` is the root, and joints come parents first (depth first from
/// the root), so a joint's parent link is the root or the child of an earlier joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Urdf {
    pub name: String,
    pub links: Vec<UrdfLink>,
    pub joints: Vec<UrdfJoint>,
}

impl Urdf {
    /// The mesh files its collision elements were read from, by URI (each once, in URI
    /// order); a mesh not read is absent.
    pub fn mesh_files(&self) -> std::collections::BTreeMap<String, MeshFile> {
        let mut out = std::collections::BTreeMap::new();
        for c in self.links.iter().flat_map(|l| &l.collisions) {
            if let Geometry::Mesh {
                filename,
                file: Some(f),
                ..
            } = &c.geometry
            {
                out.entry(filename.clone()).or_insert_with(|| f.clone());
            }
        }
        out
    }
}

/// What stops a collision mesh from becoming a shape.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshProblem {
    /// The URI names no file (`package://` without a package or a path).
    BadUri,
    /// A URI scheme other than `package://` and `file://`.
    Scheme(String),
    /// A `package://` URI whose path climbs out of its package (`package://p/../../x`).
    OutsidePackage,
    /// None of the places the URI resolves to could be read: the paths tried (relative to
    /// the URDF's folder unless absolute) and the first place's error.
    Unread { tried: Vec<String>, error: String },
    /// The file is read but gives no hull.
    Mesh(MeshError),
    /// A scale that is zero or not finite.
    BadScale,
    /// Reading the mesh would exceed what one check reads in all (`what`: bytes, vertices
    /// or file reads).
    OverBudget { what: &'static str },
}

/// What is wrong with a URDF file. The first three leave no robot; the others leave one
/// with the part in question left out or replaced, as each says.
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfProblem {
    TooDeep,
    /// The XML parser's message, clipped.
    Parse(String),
    /// The number of links that are no joint's child, when it is not one.
    Roots(usize),
    /// A second joint onto a link (reported once; the joint is left out).
    TwoParents {
        link: String,
        first: String,
        second: String,
    },
    /// A joint kind ctask does not model (urdf-rs's name for it); the joint is made fixed.
    UnsupportedJoint {
        joint: String,
        kind: String,
    },
    /// Limits that are missing, not finite or inverted; −π..π is used.
    BadLimits {
        joint: String,
    },
    /// Some joints do not hang from the root.
    Unconnected,
    /// A collision mesh gives no shape; the link keeps its other shapes.
    Mesh {
        link: String,
        /// The index of the collision element among the link's.
        collision: usize,
        uri: String,
        problem: MeshProblem,
    },
}

impl UrdfProblem {
    /// The element the problem is about, as a path of elements (`robot/joint[@name='j']`).
    pub fn element(&self) -> Option<String> {
        match self {
            UrdfProblem::TooDeep | UrdfProblem::Parse(_) | UrdfProblem::Roots(_) => None,
            UrdfProblem::Unconnected => Some("robot/joint".into()),
            UrdfProblem::TwoParents { second: joint, .. }
            | UrdfProblem::UnsupportedJoint { joint, .. }
            | UrdfProblem::BadLimits { joint } => Some(format!("robot/joint[@name='{joint}']")),
            UrdfProblem::Mesh {
                link, collision, ..
            } => Some(format!(
                "robot/link[@name='{link}']/collision[{}]/geometry/mesh",
                collision + 1
            )),
        }
    }
}

impl fmt::Display for UrdfProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UrdfProblem::TooDeep => write!(
                f,
                "the URDF file nests elements deeper than {MAX_URDF_DEPTH} levels"
            ),
            UrdfProblem::Parse(m) => write!(f, "the URDF file does not parse: {m}"),
            UrdfProblem::Roots(n) => write!(
                f,
                "a URDF robot needs exactly one root link, this one has {n}"
            ),
            UrdfProblem::TwoParents {
                link,
                first,
                second,
            } => write!(
                f,
                "the URDF link `{link}` is the child of two joints (`{first}` and `{second}`); a robot's links and joints must form a tree"
            ),
            UrdfProblem::UnsupportedJoint { joint, kind } => write!(
                f,
                "the URDF joint `{joint}` is {kind}, which ctask does not support (revolute, continuous, prismatic and fixed are)"
            ),
            UrdfProblem::BadLimits { joint } => {
                write!(f, "the URDF joint `{joint}` has no usable limits")
            }
            UrdfProblem::Unconnected => {
                write!(f, "some URDF joints are not connected to the root link")
            }
            UrdfProblem::Mesh {
                link, uri, problem, ..
            } => {
                write!(f, "the collision mesh `{uri}` of the URDF link `{link}` ")?;
                match problem {
                    MeshProblem::BadUri => write!(f, "names no file"),
                    MeshProblem::OutsidePackage => write!(
                        f,
                        "leaves its package folder through `..`, so it is not read"
                    ),
                    MeshProblem::Scheme(s) => write!(
                        f,
                        "uses the scheme `{s}://`; ctask reads `package://`, `file://` and plain paths"
                    ),
                    MeshProblem::Unread { tried, error } if tried.len() == 1 => {
                        write!(f, "cannot be read: {error}")
                    }
                    MeshProblem::Unread { tried, error } => {
                        let shown: Vec<String> =
                            tried.iter().take(3).map(|t| format!("`{t}`")).collect();
                        let more = if tried.len() > 3 { ", …" } else { "" };
                        write!(
                            f,
                            "is not found beside or above the URDF file nor on the package path (tried {}{more}; {error})",
                            shown.join(", ")
                        )
                    }
                    MeshProblem::Mesh(e) => write!(f, "{e}"),
                    MeshProblem::BadScale => write!(f, "has a scale that is zero or not finite"),
                    MeshProblem::OverBudget { what } => write!(
                        f,
                        "would take the mesh {what} one check makes past their limit, so it is not read"
                    ),
                }
            }
        }
    }
}

/// What [`read_urdf`] gives: the robot when the file has a usable tree, and its problems.
#[derive(Clone, Debug)]
pub struct UrdfRead {
    pub urdf: Option<Urdf>,
    pub problems: Vec<UrdfProblem>,
}

/// The deepest element nesting of an XML text, counted without parsing it.
fn nesting(text: &str) -> usize {
    let b = text.as_bytes();
    let (mut depth, mut max) = (0usize, 0usize);
    for i in 0..b.len() {
        if b[i] == b'<' {
            match b.get(i + 1) {
                Some(b'/') => depth = depth.saturating_sub(1),
                Some(b'?') | Some(b'!') => {}
                _ => {
                    depth += 1;
                    max = max.max(depth);
                }
            }
        } else if b[i] == b'>' && i > 0 && b[i - 1] == b'/' {
            depth = depth.saturating_sub(1);
        }
    }
    max
}

fn origin(p: &urdf_rs::Pose) -> Origin {
    Origin {
        xyz: p.xyz.0,
        rpy: p.rpy.0,
    }
}

fn collisions(l: &urdf_rs::Link) -> Vec<Collision> {
    l.collision
        .iter()
        .map(|c| Collision {
            origin: origin(&c.origin),
            geometry: match &c.geometry {
                urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
                urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
                    filename: filename.clone(),
                    scale: scale.as_ref().map_or([1.0; 3], |s| s.0),
                    hull: None,
                    mesh: None,
                    file: None,
                },
            },
        })
        .collect()
}

/// Reads URDF text into links and joints; meshes are named, not read ([`load_meshes`]).
pub fn read_urdf(text: &str) -> UrdfRead {
    let mut problems = Vec::new();
    let urdf = read_tree(text, &mut problems);
    UrdfRead { urdf, problems }
}

fn read_tree(text: &str, problems: &mut Vec<UrdfProblem>) -> Option<Urdf> {
    // The XML parser recurses over element nesting; refuse deep files before it runs.
    if nesting(text) > MAX_URDF_DEPTH {
        problems.push(UrdfProblem::TooDeep);
        return None;
    }
    let u = match urdf_rs::read_from_string(text) {
        Ok(u) => u,
        Err(e) => {
            problems.push(UrdfProblem::Parse(
                e.to_string().chars().take(300).collect(),
            ));
            return None;
        }
    };
    let is_child: std::collections::HashSet<&str> =
        u.joints.iter().map(|j| j.child.link.as_str()).collect();
    let roots: Vec<&urdf_rs::Link> = u
        .links
        .iter()
        .filter(|l| !is_child.contains(l.name.as_str()))
        .collect();
    if roots.len() != 1 {
        problems.push(UrdfProblem::Roots(roots.len()));
        return None;
    }
    // Looked up by name once each: a URDF of thousands of links must not cost a scan of
    // them per joint. The first link of a name is the one a joint names.
    let mut link_by_name: HashMap<&str, &urdf_rs::Link> = HashMap::new();
    for l in &u.links {
        link_by_name.entry(l.name.as_str()).or_insert(l);
    }
    let mut joints_from: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for j in &u.joints {
        joints_from
            .entry(j.parent.link.as_str())
            .or_default()
            .push(j);
    }
    let mut links = vec![UrdfLink {
        name: roots[0].name.clone(),
        parent_joint: None,
        collisions: collisions(roots[0]),
    }];
    let mut joints: Vec<UrdfJoint> = Vec::new();
    // The link of each name, the first one placed.
    let mut placed_links: HashMap<&str, usize> = HashMap::new();
    placed_links.insert(roots[0].name.as_str(), 0);
    // Joints depth first from the root, so that parents come first: the joints from one
    // link in file order, then the subtree of the last of them first (a stack).
    let mut frontier = vec![roots[0].name.as_str()];
    let mut placed = std::collections::HashSet::new();
    // The joint that placed each link, and whether a link had a second one.
    let mut child_of: HashMap<&str, &str> = HashMap::new();
    let mut two_parents = false;
    while let Some(parent) = frontier.pop() {
        for &j in joints_from.get(parent).map_or(&[][..], Vec::as_slice) {
            if !placed.insert(j.name.as_str()) {
                continue;
            }
            if let Some(first) = child_of.insert(j.child.link.as_str(), j.name.as_str()) {
                // A second joint onto a link closes a loop or gives it two parents: the
                // robot would not be a tree. Reported once, the joint left out.
                if !two_parents {
                    two_parents = true;
                    problems.push(UrdfProblem::TwoParents {
                        link: j.child.link.clone(),
                        first: first.to_string(),
                        second: j.name.clone(),
                    });
                }
                continue;
            }
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => UrdfJointKind::Revolute,
                urdf_rs::JointType::Continuous => UrdfJointKind::Continuous,
                urdf_rs::JointType::Prismatic => UrdfJointKind::Prismatic,
                urdf_rs::JointType::Fixed => UrdfJointKind::Fixed,
                ref other => {
                    problems.push(UrdfProblem::UnsupportedJoint {
                        joint: j.name.clone(),
                        kind: format!("{other:?}"),
                    });
                    UrdfJointKind::Fixed
                }
            };
            let limits = match kind {
                UrdfJointKind::Fixed => (0.0, 0.0),
                UrdfJointKind::Continuous => (-PI, PI),
                UrdfJointKind::Revolute | UrdfJointKind::Prismatic => {
                    let (lo, hi) = (j.limit.lower, j.limit.upper);
                    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
                        problems.push(UrdfProblem::BadLimits {
                            joint: j.name.clone(),
                        });
                        (-PI, PI)
                    } else {
                        (lo, hi)
                    }
                }
            };
            let a = j.axis.xyz.0;
            let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            let axis = (n > 1e-9 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n]);
            let parent_id = placed_links.get(parent).copied().unwrap_or(0);
            let child = links.len();
            placed_links.entry(j.child.link.as_str()).or_insert(child);
            links.push(UrdfLink {
                name: j.child.link.clone(),
                parent_joint: Some(joints.len()),
                collisions: link_by_name
                    .get(j.child.link.as_str())
                    .map(|l| collisions(l))
                    .unwrap_or_default(),
            });
            joints.push(UrdfJoint {
                name: j.name.clone(),
                kind,
                parent: parent_id,
                child,
                origin: origin(&j.origin),
                axis,
                limits,
                mimic: j.mimic.as_ref().map(|m| m.joint.clone()),
            });
            frontier.push(j.child.link.as_str());
        }
    }
    if placed.len() != u.joints.len() && !two_parents {
        problems.push(UrdfProblem::Unconnected);
    }
    Some(Urdf {
        name: u.name,
        links,
        joints,
    })
}

/// The folders that hold ROS packages, searched for `package://NAME/…` before the URDF's own
/// folder and its parents (the `ROS_PACKAGE_PATH` convention: each folder is a package or
/// holds packages).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PackagePath {
    pub folders: Vec<String>,
}

impl PackagePath {
    pub fn new(folders: Vec<String>) -> Self {
        PackagePath {
            folders: folders.into_iter().filter(|f| !f.is_empty()).collect(),
        }
    }

    /// A `:`-separated list of folders, as `ROS_PACKAGE_PATH` holds it.
    pub fn parse(list: &str) -> Self {
        PackagePath::new(list.split(':').map(str::to_string).collect())
    }

    /// The process's package path: the folders a front end was given
    /// ([`PackagePath::set_given`], the `--package-path` flag), then those of the
    /// environment's `ROS_PACKAGE_PATH` (none when it is unset).
    pub fn from_env() -> Self {
        let given = GIVEN_FOLDERS.read().map(|g| g.clone()).unwrap_or_default();
        let ros = std::env::var("ROS_PACKAGE_PATH")
            .map(|p| PackagePath::parse(&p))
            .unwrap_or_default();
        PackagePath::new(given).then(&ros)
    }

    /// Sets the folders [`PackagePath::from_env`] puts before `ROS_PACKAGE_PATH`, for the
    /// whole process: a front end's `--package-path`, read by every URDF it loads.
    pub fn set_given(folders: Vec<String>) {
        if let Ok(mut g) = GIVEN_FOLDERS.write() {
            *g = folders;
        }
    }

    /// These folders followed by `other`'s.
    pub fn then(mut self, other: &PackagePath) -> Self {
        self.folders.extend(other.folders.iter().cloned());
        self
    }
}

/// The folders of [`PackagePath::set_given`].
static GIVEN_FOLDERS: std::sync::RwLock<Vec<String>> = std::sync::RwLock::new(Vec::new());

/// `rest` of a `package://NAME/rest` URI as a path inside the package: `.` and empty
/// components dropped and each `..` taking back the name before it. A `..` with nothing
/// before it would leave the package folder, so it is refused, and the URI is never read.
fn inside_package(rest: &str) -> Result<String, MeshProblem> {
    let mut parts: Vec<&str> = Vec::new();
    for c in rest.split('/') {
        match c {
            "" | "." => {}
            ".." => {
                parts.pop().ok_or(MeshProblem::OutsidePackage)?;
            }
            c => parts.push(c),
        }
    }
    if parts.is_empty() {
        return Err(MeshProblem::BadUri);
    }
    Ok(parts.join("/"))
}

/// The package name and the path inside it of a `package://` URI, `None` for other URIs.
fn package_uri(uri: &str) -> Option<Result<(&str, String), MeshProblem>> {
    let rest = uri.strip_prefix("package://")?;
    Some((|| {
        let (name, rest) = rest.split_once('/').ok_or(MeshProblem::BadUri)?;
        if name == "." || name == ".." {
            return Err(MeshProblem::OutsidePackage);
        }
        if name.is_empty() || rest.is_empty() || rest.ends_with('/') {
            return Err(MeshProblem::BadUri);
        }
        Ok((name, inside_package(rest)?))
    })())
}

/// The URDF's folder's components (of `urdf_path`, a path with `/` separators).
fn urdf_folders(urdf_path: &str) -> Vec<&str> {
    let dir = urdf_path.rsplit_once('/').map_or("", |(d, _)| d);
    dir.split('/')
        .filter(|c| !c.is_empty() && *c != ".")
        .collect()
}

/// The paths a mesh URI may name, in the order they are tried: relative to the URDF's
/// folder (the folder of `urdf_path`, a path with `/` separators) unless absolute.
/// `package_path` is the list of folders that hold packages (`ROS_PACKAGE_PATH`), tried
/// first; then the URDF's folder and its parents, each the package when it has the
/// package's name, or the folder holding the package beside it. (A parent whose
/// `package.xml` names the package is tried by [`load_meshes`] when none of these is read.)
pub fn mesh_candidates(
    uri: &str,
    urdf_path: &str,
    package_path: &[String],
) -> Result<Vec<String>, MeshProblem> {
    if let Some(parsed) = package_uri(uri) {
        let (name, rest) = parsed?;
        let mut out = Vec::new();
        for p in package_path.iter().filter(|p| !p.is_empty()) {
            let p = p.trim_end_matches('/');
            if p.rsplit('/').next() == Some(name) {
                out.push(format!("{p}/{rest}"));
            }
            out.push(format!("{p}/{name}/{rest}"));
        }
        let names = urdf_folders(urdf_path);
        // Level k is the URDF's folder's k-th parent: the package when it has the name,
        // or the folder holding the package beside it.
        for k in 0..=names.len().min(MAX_PACKAGE_LEVELS) {
            let up = "../".repeat(k);
            let named = k < names.len() && names[names.len() - 1 - k] == name;
            if named {
                out.push(format!("{up}{rest}"));
            }
            out.push(format!("{up}{name}/{rest}"));
        }
        return Ok(out);
    }
    let path = uri.strip_prefix("file://").unwrap_or(uri);
    if let Some((scheme, _)) = path.split_once("://") {
        return Err(MeshProblem::Scheme(scheme.chars().take(40).collect()));
    }
    if path.is_empty() || path.ends_with('/') {
        return Err(MeshProblem::BadUri);
    }
    Ok(vec![path.to_string()])
}

/// A `package.xml` larger than this is not a package manifest ctask reads.
const MAX_PACKAGE_XML_BYTES: usize = 1 << 20;

/// The package name a `package.xml` declares (its `<name>` element).
fn package_xml_name(bytes: &[u8]) -> Option<String> {
    if bytes.len() > MAX_PACKAGE_XML_BYTES {
        return None;
    }
    let text = std::str::from_utf8(bytes).ok()?;
    let start = text.find("<name>")? + "<name>".len();
    let len = text[start..].find("</name>")?;
    Some(text[start..start + len].trim().to_string())
}

/// Reads mesh files for [`load_meshes`].
pub trait MeshSource {
    /// The bytes of the file at `path` (relative to the URDF's folder unless absolute).
    fn read(&mut self, path: &str) -> Result<Vec<u8>, String>;
}

/// What the meshes of one check may take in all: bytes read, vertices kept, and files
/// read or looked for (a `package://` URI may be looked for in dozens of places, and a
/// URDF may name thousands of missing files). Each mesh is further bounded by
/// [`mesh::MAX_MESH_BYTES`] and [`mesh::MAX_MESH_VERTICES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshBudget {
    pub bytes: usize,
    pub vertices: usize,
    pub reads: usize,
}

impl MeshBudget {
    /// What loading one robot on its own may read: enough for the meshes of any real arm.
    pub const ONE_ROBOT: MeshBudget = MeshBudget {
        bytes: 64 << 20,
        vertices: 4 << 20,
        reads: 1000,
    };
}

/// Mesh files on disk, relative to a folder (the URDF's) unless absolute: the source the
/// front ends read through. A file is read up to one byte past [`mesh::MAX_MESH_BYTES`],
/// so that a larger one is refused without being read whole.
#[derive(Clone, Debug)]
pub struct FileSource {
    pub folder: std::path::PathBuf,
}

impl MeshSource for FileSource {
    fn read(&mut self, path: &str) -> Result<Vec<u8>, String> {
        use std::io::Read;
        let file = std::fs::File::open(self.folder.join(path)).map_err(|e| e.to_string())?;
        let mut bytes = Vec::new();
        file.take(mesh::MAX_MESH_BYTES as u64 + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| e.to_string())?;
        Ok(bytes)
    }
}

/// Reads URDF text and its collision meshes (through `source`, resolving `package://`
/// against `packages` and then the folders of `urdf_path`): the one way ctask loads a URDF
/// robot. The robot is there when the file has a usable tree; every problem is listed.
pub fn load(
    text: &str,
    urdf_path: &str,
    packages: &PackagePath,
    source: &mut dyn MeshSource,
    budget: &mut MeshBudget,
) -> UrdfRead {
    let mut read = read_urdf(text);
    if let Some(u) = &mut read.urdf {
        let problems = load_meshes(u, urdf_path, &packages.folders, source, budget);
        read.problems.extend(problems);
    }
    read
}

/// [`load`] on a file and the meshes beside it on disk. Only reading the URDF file itself
/// is an error here; what is wrong with its content is in the result.
pub fn load_file(
    path: &std::path::Path,
    packages: &PackagePath,
    budget: &mut MeshBudget,
) -> Result<UrdfRead, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut text = String::new();
    file.take(MAX_URDF_BYTES as u64 + 1)
        .read_to_string(&mut text)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    if text.len() > MAX_URDF_BYTES {
        return Err(format!(
            "{}: the URDF file is larger than {} MiB",
            path.display(),
            MAX_URDF_BYTES >> 20
        ));
    }
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let folder = path
        .parent()
        .map_or_else(std::path::PathBuf::new, std::path::Path::to_path_buf);
    Ok(load(
        &text,
        &name,
        packages,
        &mut FileSource { folder },
        budget,
    ))
}

/// Reads the collision meshes of `urdf` through `source` into convex hulls (scaled as the
/// URDF says), drawing on `budget`. A mesh file named several times is read once. Each
/// mesh that gives no hull is a problem, and its collision element keeps `hull: None`.
pub fn load_meshes(
    urdf: &mut Urdf,
    urdf_path: &str,
    package_path: &[String],
    source: &mut dyn MeshSource,
    budget: &mut MeshBudget,
) -> Vec<UrdfProblem> {
    let mut problems = Vec::new();
    // Unscaled hulls and content hashes by the path that was read, and the path each URI
    // was found at.
    let mut hulls: Hulls = HashMap::new();
    let mut found: HashMap<String, Result<String, MeshProblem>> = HashMap::new();
    // The package each folder's `package.xml` names (`None`: none read), by folder.
    let mut manifests: HashMap<String, Option<String>> = HashMap::new();
    for link in &mut urdf.links {
        for (i, c) in link.collisions.iter_mut().enumerate() {
            let Geometry::Mesh {
                filename,
                scale,
                hull,
                mesh,
                file,
            } = &mut c.geometry
            else {
                continue;
            };
            let got = if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
                Err(MeshProblem::BadScale)
            } else {
                let path = match found.get(filename.as_str()) {
                    Some(p) => p.clone(),
                    None => {
                        let p = read_mesh(
                            filename,
                            urdf_path,
                            package_path,
                            source,
                            budget,
                            &mut hulls,
                            &mut manifests,
                        );
                        found.insert(filename.clone(), p.clone());
                        p
                    }
                };
                path.and_then(|p| {
                    let (h, sha256) = hulls
                        .get(&p)
                        .expect("read_mesh records a hull for every path it returns");
                    *file = Some(MeshFile {
                        path: p,
                        sha256: sha256.clone(),
                    });
                    h.clone()
                })
                .map(|(h, m)| {
                    let s = *scale;
                    let h = h
                        .iter()
                        .map(|p| Point3::new(p.x * s[0], p.y * s[1], p.z * s[2]))
                        .collect::<Arc<[Point3]>>();
                    (h, m)
                })
            };
            match got {
                Ok((h, m)) => {
                    *hull = Some(h);
                    *mesh = Some(m);
                }
                Err(problem) => problems.push(UrdfProblem::Mesh {
                    link: link.name.clone(),
                    collision: i,
                    uri: filename.clone(),
                    problem,
                }),
            }
        }
    }
    problems
}

/// The meshes read so far: by path, the unscaled hull and mesh (or why there are none) and
/// the SHA-256 of the file's bytes.
type Hulls = HashMap<String, (Result<(Arc<[Point3]>, Arc<TriMesh>), MeshProblem>, String)>;

/// Finds and reads the mesh `uri` into `hulls`; the path it was read at.
fn read_mesh(
    uri: &str,
    urdf_path: &str,
    package_path: &[String],
    source: &mut dyn MeshSource,
    budget: &mut MeshBudget,
    hulls: &mut Hulls,
    manifests: &mut HashMap<String, Option<String>>,
) -> Result<String, MeshProblem> {
    let mut tried = mesh_candidates(uri, urdf_path, package_path)?;
    let format = MeshFormat::of(uri).ok_or(MeshProblem::Mesh(MeshError::Format))?;
    let mut first_error = None;
    for path in &tried {
        if let Some(found) = read_at(path, format, source, budget, hulls, &mut first_error)? {
            return Ok(found);
        }
    }
    // Last, the URDF's folder and its parents whose `package.xml` names the package, for
    // packages kept in a folder of another name (a checkout, a copy).
    if let Some(Ok((name, rest))) = package_uri(uri) {
        let folders = urdf_folders(urdf_path);
        for k in 0..=folders.len().min(MAX_PACKAGE_LEVELS) {
            let up = "../".repeat(k);
            let declared = match manifests.get(&up) {
                Some(d) => d.clone(),
                None => {
                    if budget.reads == 0 {
                        return Err(MeshProblem::OverBudget { what: "file reads" });
                    }
                    budget.reads -= 1;
                    let d = source
                        .read(&format!("{up}package.xml"))
                        .ok()
                        .and_then(|b| package_xml_name(&b));
                    manifests.insert(up.clone(), d.clone());
                    d
                }
            };
            if declared.as_deref() == Some(name) {
                let path = format!("{up}{rest}");
                tried.push(path.clone());
                if let Some(found) =
                    read_at(&path, format, source, budget, hulls, &mut first_error)?
                {
                    return Ok(found);
                }
            }
        }
    }
    Err(MeshProblem::Unread {
        error: first_error.unwrap_or_default(),
        tried,
    })
}

/// Reads the mesh at `path` into `hulls` unless it is there; `None` when it cannot be read.
fn read_at(
    path: &str,
    format: MeshFormat,
    source: &mut dyn MeshSource,
    budget: &mut MeshBudget,
    hulls: &mut Hulls,
    first_error: &mut Option<String>,
) -> Result<Option<String>, MeshProblem> {
    if hulls.contains_key(path) {
        return Ok(Some(path.to_string()));
    }
    if budget.reads == 0 {
        return Err(MeshProblem::OverBudget { what: "file reads" });
    }
    budget.reads -= 1;
    match source.read(path) {
        Ok(bytes) => {
            let hull = hull_of(format, &bytes, budget);
            hulls.insert(path.to_string(), (hull, sha256_hex(&bytes)));
            Ok(Some(path.to_string()))
        }
        Err(e) => {
            first_error.get_or_insert(e);
            Ok(None)
        }
    }
}

fn hull_of(
    format: MeshFormat,
    bytes: &[u8],
    budget: &mut MeshBudget,
) -> Result<(Arc<[Point3]>, Arc<TriMesh>), MeshProblem> {
    // A file past the per-mesh limit is refused by the reader and costs no budget.
    if bytes.len() <= mesh::MAX_MESH_BYTES {
        if bytes.len() > budget.bytes {
            return Err(MeshProblem::OverBudget { what: "bytes" });
        }
        budget.bytes -= bytes.len();
    }
    let max = mesh::MAX_MESH_VERTICES.min(budget.vertices);
    let m = match mesh::read_mesh(format, bytes, max) {
        Err(MeshError::TooManyVertices { .. }) if max < mesh::MAX_MESH_VERTICES => {
            return Err(MeshProblem::OverBudget { what: "vertices" });
        }
        r => r.map_err(MeshProblem::Mesh)?,
    };
    budget.vertices -= m.vertices.len();
    let hull = mesh::convex_hull(m.vertices.clone()).map_err(MeshProblem::Mesh)?;
    Ok((hull.into(), Arc::new(m)))
}

/// Options of [`robot_from_urdf`].
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Put the URDF's root link on a planar mobile base (x, y, yaw) joined to a new root link
    /// `world`, so that the base can be planned like any other joint group.
    pub mobile_base: bool,
}

/// Why [`robot_from_urdf`] gives no robot.
#[derive(Debug)]
pub enum UrdfError {
    /// A moving joint without a usable axis.
    BadAxis {
        joint: String,
    },
    /// A mesh collision element without its hull (not loaded, or it failed).
    NoHull {
        link: String,
    },
    Model(ModelError),
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UrdfError::BadAxis { joint } => {
                write!(f, "URDF joint `{joint}`: zero or non-finite axis")
            }
            UrdfError::NoHull { link } => write!(f, "URDF link `{link}`: a mesh has no hull"),
            UrdfError::Model(e) => write!(f, "URDF: {e}"),
        }
    }
}

impl std::error::Error for UrdfError {}

/// A ctask-geom [`Robot`] of a URDF read by [`read_urdf`] (meshes loaded by
/// [`load_meshes`]), for callers that take URDF robots as they are; continuous joints wrap.
pub fn robot_from_urdf(u: &Urdf, options: &UrdfOptions) -> Result<Robot, UrdfError> {
    let mut b = RobotBuilder::new(u.name.clone());
    for l in &u.links {
        b.link(l.name.clone());
        for c in &l.collisions {
            let s = c.geometry.shape().ok_or_else(|| UrdfError::NoHull {
                link: l.name.clone(),
            })?;
            b.geometry(&l.name, s, c.origin.pose());
        }
    }
    for j in &u.joints {
        let axis = || {
            j.axis
                .map(|a| Unit::new_unchecked(Vector3::from(a)))
                .ok_or_else(|| UrdfError::BadAxis {
                    joint: j.name.clone(),
                })
        };
        let limit = VarLimit::new(j.limits.0, j.limits.1);
        let (kind, limits) = match j.kind {
            UrdfJointKind::Fixed => (JointKind::Fixed, vec![]),
            UrdfJointKind::Revolute => (JointKind::Revolute { axis: axis()? }, vec![limit]),
            UrdfJointKind::Continuous => (
                JointKind::Revolute { axis: axis()? },
                vec![VarLimit::angle()],
            ),
            UrdfJointKind::Prismatic => (JointKind::Prismatic { axis: axis()? }, vec![limit]),
        };
        b.joint(
            j.name.clone(),
            kind,
            &u.links[j.parent].name,
            &u.links[j.child].name,
            j.origin.pose(),
            limits,
        );
    }
    if options.mobile_base {
        b.link("world");
        // Bounds on x and y are the planner's business (its state space); the model only needs
        // finite ones, so a generous default is used.
        b.joint(
            "base",
            JointKind::Planar,
            "world",
            &u.links[0].name,
            Pose::identity(),
            VarLimit::planar(100.0),
        );
    }
    b.build().map_err(UrdfError::Model)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problems(text: &str) -> Vec<UrdfProblem> {
        read_urdf(text).problems
    }

    #[test]
    fn bad_urdf_is_a_problem_not_a_panic() {
        assert!(matches!(&problems("<robot")[..], [UrdfProblem::Parse(_)]));
        let deep = format!("<robot name=\"r\">{}", "<a>".repeat(100));
        assert_eq!(problems(&deep), [UrdfProblem::TooDeep]);
        let floating = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#;
        assert_eq!(
            problems(floating),
            [UrdfProblem::UnsupportedJoint {
                joint: "j".into(),
                kind: "Floating".into()
            }]
        );
        let inverted = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
            <limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>"#;
        let r = read_urdf(inverted);
        assert_eq!(r.problems, [UrdfProblem::BadLimits { joint: "j".into() }]);
        assert_eq!(r.urdf.expect("a tree").joints[0].limits, (-PI, PI));
        let zero_axis = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        let u = read_urdf(zero_axis).urdf.expect("a tree");
        assert_eq!(u.joints[0].axis, None);
        assert!(matches!(
            robot_from_urdf(&u, &UrdfOptions::default()),
            Err(UrdfError::BadAxis { .. })
        ));
        let two_roots = r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#;
        assert_eq!(problems(two_roots), [UrdfProblem::Roots(2)]);
    }

    #[test]
    fn the_content_hash_is_sha256_in_lowercase_hex() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    /// Mesh files held in memory.
    struct Memory(HashMap<String, Vec<u8>>);

    impl MeshSource for Memory {
        fn read(&mut self, path: &str) -> Result<Vec<u8>, String> {
            self.0
                .get(path)
                .cloned()
                .ok_or_else(|| "no such file".into())
        }
    }

    #[test]
    fn meshes_draw_on_one_budget_and_a_file_named_twice_is_read_once() {
        let text = r#"<robot name="r"><link name="a">
            <collision><geometry><mesh filename="t.obj"/></geometry></collision>
            <collision><geometry><mesh filename="t.obj" scale="2 2 2"/></geometry></collision>
            </link><link name="b"><collision><geometry><mesh filename="u.obj"/></geometry></collision></link>
            <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
        let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n".to_vec();
        let files = [("t.obj", obj.clone()), ("u.obj", obj.clone())];
        let mut source = Memory(files.map(|(n, b)| (n.to_string(), b)).into());
        let mut u = read_urdf(text).urdf.expect("a tree");
        let mut budget = MeshBudget {
            bytes: 1000,
            vertices: 6,
            reads: 10,
        };
        let problems = load_meshes(&mut u, "r.urdf", &[], &mut source, &mut budget);
        // `t.obj` is read once for both elements; `u.obj` is read, but its vertices would
        // pass six.
        assert_eq!(budget.vertices, 2);
        assert_eq!(budget.bytes, 1000 - 2 * obj.len());
        assert_eq!(budget.reads, 8);
        assert!(matches!(
            &problems[..],
            [UrdfProblem::Mesh { link, problem: MeshProblem::OverBudget { what: "vertices", .. }, .. }]
                if link == "b"
        ));
        let shape = u.links[0].collisions[1].geometry.shape().expect("a hull");
        let Shape::ConvexMesh { points } = shape else {
            panic!("a mesh is a convex mesh")
        };
        assert!(points.iter().any(|p| p.x == 2.0), "scaled");
        // Both files were read and are named by their content, `t.obj` once for two URIs'
        // worth of elements, `u.obj` although its hull was refused.
        let files = u.mesh_files();
        assert_eq!(files.keys().collect::<Vec<_>>(), ["t.obj", "u.obj"]);
        assert_eq!(files["t.obj"].path, "t.obj");
        assert_eq!(files["t.obj"].sha256, sha256_hex(&obj));
        // With no file reads left, nothing is looked for.
        let mut u = read_urdf(text).urdf.expect("a tree");
        budget.reads = 0;
        let problems = load_meshes(&mut u, "r.urdf", &[], &mut source, &mut budget);
        assert_eq!(problems.len(), 3);
        assert!(problems.iter().all(|p| matches!(
            p,
            UrdfProblem::Mesh {
                problem: MeshProblem::OverBudget { what: "file reads" },
                ..
            }
        )));
    }

    #[test]
    fn a_package_xml_names_a_package_kept_in_a_folder_of_another_name() {
        let text = r#"<robot name="r"><link name="a">
            <collision><geometry><mesh filename="package://desc/m/t.obj"/></geometry></collision>
            </link></robot>"#;
        let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n".to_vec();
        let manifest = b"<package><name> desc </name></package>".to_vec();
        let files = [("../package.xml", manifest), ("../m/t.obj", obj)];
        let mut source = Memory(files.map(|(n, b)| (n.to_string(), b)).into());
        let read = load(
            text,
            "checkout/urdf/r.urdf",
            &PackagePath::default(),
            &mut source,
            &mut MeshBudget::ONE_ROBOT.clone(),
        );
        assert_eq!(read.problems, []);
        // Reading outside the package is refused before any file is looked for.
        let text = text.replace("desc/m/t.obj", "desc/../../../etc/t.obj");
        let mut budget = MeshBudget::ONE_ROBOT;
        let read = load(
            &text,
            "r.urdf",
            &PackagePath::default(),
            &mut source,
            &mut budget,
        );
        assert!(matches!(
            &read.problems[..],
            [p @ UrdfProblem::Mesh { problem: MeshProblem::OutsidePackage, .. }]
                if p.to_string().contains("leaves its package folder")
        ));
        assert_eq!(budget.reads, MeshBudget::ONE_ROBOT.reads);
    }

    #[test]
    fn package_path_lists_parse_like_ros_package_path() {
        assert_eq!(
            PackagePath::parse("/a::/b/").folders,
            ["/a".to_string(), "/b/".to_string()]
        );
    }

    #[test]
    fn problems_name_their_element() {
        let p = UrdfProblem::Mesh {
            link: "l".into(),
            collision: 0,
            uri: "m.stl".into(),
            problem: MeshProblem::BadScale,
        };
        assert_eq!(
            p.element().as_deref(),
            Some("robot/link[@name='l']/collision[1]/geometry/mesh")
        );
        assert_eq!(
            p.to_string(),
            "the collision mesh `m.stl` of the URDF link `l` has a scale that is zero or not finite"
        );
    }

    #[test]
    fn package_uris_look_on_the_package_path_then_in_and_beside_the_urdf_folder_and_its_parents() {
        let c = mesh_candidates(
            "package://desc/meshes/./x/../a.stl",
            "/ws/src/desc/urdf/r.urdf",
            &["/opt/ros/share".to_string(), "/x/desc".to_string()],
        )
        .expect("a package URI");
        assert_eq!(
            c,
            [
                "/opt/ros/share/desc/meshes/a.stl",
                "/x/desc/meshes/a.stl",
                "/x/desc/desc/meshes/a.stl",
                "desc/meshes/a.stl",
                "../meshes/a.stl",
                "../desc/meshes/a.stl",
                "../../desc/meshes/a.stl",
                "../../../desc/meshes/a.stl",
                "../../../../desc/meshes/a.stl",
            ]
        );
        for escaping in [
            "package://desc/../../etc/passwd.stl",
            "package://desc/meshes/../../x.stl",
            "package://../etc/x.stl",
        ] {
            assert_eq!(
                mesh_candidates(escaping, "r.urdf", &[]),
                Err(MeshProblem::OutsidePackage),
                "{escaping}"
            );
        }
        assert_eq!(
            mesh_candidates("file:///m/a.obj", "r.urdf", &[]).expect("a path"),
            ["/m/a.obj"]
        );
        assert_eq!(
            mesh_candidates("meshes/a.obj", "r.urdf", &[]).expect("a path"),
            ["meshes/a.obj"]
        );
        assert_eq!(
            mesh_candidates("http://x/a.obj", "r.urdf", &[]),
            Err(MeshProblem::Scheme("http".into()))
        );
        assert_eq!(
            mesh_candidates("package://desc", "r.urdf", &[]),
            Err(MeshProblem::BadUri)
        );
    }
}
