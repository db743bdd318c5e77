//! URDF loading (through urdf-rs) into the same [`Robot`] model: links with box, cylinder,
//! sphere, capsule and mesh collision geometry (a mesh becomes the convex hull of its
//! vertices), and fixed, revolute, continuous, prismatic and planar joints. Mesh files are
//! read through a [`MeshSource`], so the loader itself does no IO.

use crate::pose::{Point3, Pose, Vector3, pose_from_xyz_rpy};
use crate::robot::{JointKind, ModelError, Robot, RobotBuilder, VarLimit};
use crate::shapes::Shape;
use nalgebra::Unit;
use std::path::PathBuf;

/// Supplies the vertices of a mesh file named in a URDF.
pub trait MeshSource {
    fn vertices(&mut self, filename: &str) -> Result<Vec<Point3>, String>;
}

/// A source that has no meshes: every mesh reference is an error.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoMeshes;

impl MeshSource for NoMeshes {
    fn vertices(&mut self, filename: &str) -> Result<Vec<Point3>, String> {
        Err(format!("no mesh source was given for `{filename}`"))
    }
}

/// Reads OBJ and STL (ASCII or binary) files relative to a directory; `package://` and
/// `file://` prefixes are stripped.
#[derive(Clone, Debug)]
pub struct MeshFiles {
    pub base_dir: PathBuf,
}

impl MeshSource for MeshFiles {
    fn vertices(&mut self, filename: &str) -> Result<Vec<Point3>, String> {
        let rel = filename
            .strip_prefix("package://")
            .or_else(|| filename.strip_prefix("file://"))
            .unwrap_or(filename);
        let path = self.base_dir.join(rel);
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let lower = rel.to_ascii_lowercase();
        if lower.ends_with(".obj") {
            let text = String::from_utf8_lossy(&bytes);
            obj_vertices(&text)
        } else if lower.ends_with(".stl") {
            stl_vertices(&bytes)
        } else {
            Err(format!("`{rel}`: only OBJ and STL meshes are supported"))
        }
    }
}

/// The `v x y z` vertices of a Wavefront OBJ text.
pub fn obj_vertices(text: &str) -> Result<Vec<Point3>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        if it.next() != Some("v") {
            continue;
        }
        let mut c = [0.0; 3];
        for v in &mut c {
            *v = it
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| format!("OBJ line {}: a vertex needs three numbers", n + 1))?;
        }
        out.push(Point3::new(c[0], c[1], c[2]));
    }
    Ok(out)
}

/// The vertices of an STL file, ASCII (`vertex x y z`) or binary.
pub fn stl_vertices(bytes: &[u8]) -> Result<Vec<Point3>, String> {
    let looks_ascii = bytes.starts_with(b"solid") && bytes.windows(6).any(|w| w == b"vertex");
    if looks_ascii {
        let text = String::from_utf8_lossy(bytes);
        let mut out = Vec::new();
        for line in text.lines() {
            let mut it = line.split_whitespace();
            if it.next() != Some("vertex") {
                continue;
            }
            let mut c = [0.0; 3];
            for v in &mut c {
                *v = it
                    .next()
                    .and_then(|s| s.parse().ok())
                    .ok_or("STL: a vertex needs three numbers")?;
            }
            out.push(Point3::new(c[0], c[1], c[2]));
        }
        return Ok(out);
    }
    // Binary: 80-byte header, u32 triangle count, 50 bytes per triangle (normal, 3 vertices,
    // attribute count).
    if bytes.len() < 84 {
        return Err("STL: file too short".into());
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    if bytes.len() < 84 + 50 * n {
        return Err(format!(
            "STL: {n} triangles announced but the file is shorter"
        ));
    }
    let f =
        |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64;
    let mut out = Vec::with_capacity(3 * n);
    for t in 0..n {
        let base = 84 + 50 * t + 12;
        for v in 0..3 {
            let o = base + 12 * v;
            out.push(Point3::new(f(o), f(o + 4), f(o + 8)));
        }
    }
    Ok(out)
}

/// Options of the loader.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Put the URDF's root link on a planar mobile base (x, y, yaw) joined to a new root link
    /// `world`, so that the base can be planned like any other joint group.
    pub mobile_base: bool,
}

#[derive(Debug)]
pub enum UrdfError {
    /// The text is not a URDF robot (the parser's own message).
    Parse(String),
    Mesh {
        link: String,
        message: String,
    },
    Unsupported {
        joint: String,
        kind: String,
    },
    BadAxis {
        joint: String,
    },
    Model(ModelError),
}

impl std::fmt::Display for UrdfError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfError::Parse(m) => write!(f, "URDF: {m}"),
            UrdfError::Mesh { link, message } => write!(f, "URDF link `{link}`: mesh: {message}"),
            UrdfError::Unsupported { joint, kind } => {
                write!(f, "URDF joint `{joint}`: {kind} joints are not supported")
            }
            UrdfError::BadAxis { joint } => {
                write!(f, "URDF joint `{joint}`: zero or non-finite axis")
            }
            UrdfError::Model(e) => write!(f, "URDF: {e}"),
        }
    }
}

impl std::error::Error for UrdfError {}

fn pose(p: &urdf_rs::Pose) -> Pose {
    pose_from_xyz_rpy(p.xyz.0, p.rpy.0)
}

fn shape(
    g: &urdf_rs::Geometry,
    link: &str,
    meshes: &mut dyn MeshSource,
) -> Result<Shape, UrdfError> {
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            Shape::cuboid(0.5 * size.0[0], 0.5 * size.0[1], 0.5 * size.0[2])
        }
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::cylinder(*radius, 0.5 * length),
        urdf_rs::Geometry::Capsule { radius, length } => Shape::capsule(
            Point3::new(0.0, 0.0, -0.5 * length),
            Point3::new(0.0, 0.0, 0.5 * length),
            *radius,
        ),
        urdf_rs::Geometry::Sphere { radius } => Shape::sphere(*radius),
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let s = scale.as_ref().map(|v| v.0).unwrap_or([1.0; 3]);
            let pts = meshes
                .vertices(filename)
                .map_err(|message| UrdfError::Mesh {
                    link: link.to_string(),
                    message,
                })?;
            Shape::ConvexMesh {
                points: pts
                    .into_iter()
                    .map(|p| Point3::new(p.x * s[0], p.y * s[1], p.z * s[2]))
                    .collect(),
            }
        }
    })
}

/// Builds a [`Robot`] from URDF text.
pub fn robot_from_urdf(
    text: &str,
    meshes: &mut dyn MeshSource,
    options: &UrdfOptions,
) -> Result<Robot, UrdfError> {
    let u = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Parse(e.to_string()))?;
    let mut b = RobotBuilder::new(u.name.clone());
    for l in &u.links {
        b.link(l.name.clone());
        for c in &l.collision {
            let s = shape(&c.geometry, &l.name, meshes)?;
            b.geometry(&l.name, s, pose(&c.origin));
        }
    }
    for j in &u.joints {
        let axis = || {
            Unit::try_new(Vector3::from(j.axis.xyz.0), 1e-9)
                .filter(|a| a.iter().all(|v| v.is_finite()))
                .ok_or_else(|| UrdfError::BadAxis {
                    joint: j.name.clone(),
                })
        };
        let limit = VarLimit::new(j.limit.lower, j.limit.upper);
        let (kind, limits) = match j.joint_type {
            urdf_rs::JointType::Fixed => (JointKind::Fixed, vec![]),
            urdf_rs::JointType::Revolute => (JointKind::Revolute { axis: axis()? }, vec![limit]),
            urdf_rs::JointType::Continuous => (
                JointKind::Revolute { axis: axis()? },
                vec![VarLimit::angle()],
            ),
            urdf_rs::JointType::Prismatic => (JointKind::Prismatic { axis: axis()? }, vec![limit]),
            ref other => {
                return Err(UrdfError::Unsupported {
                    joint: j.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                });
            }
        };
        b.joint(
            j.name.clone(),
            kind,
            &j.parent.link,
            &j.child.link,
            pose(&j.origin),
            limits,
        );
    }
    if options.mobile_base {
        // The URDF root is the link that is no joint's child.
        let root = u
            .links
            .iter()
            .find(|l| !u.joints.iter().any(|j| j.child.link == l.name))
            .map(|l| l.name.clone())
            .ok_or_else(|| {
                UrdfError::Model(ModelError::NotATree {
                    detail: "no root link".into(),
                })
            })?;
        b.link("world");
        // Bounds on x and y are the planner's business (its state space); the model only needs
        // finite ones, so a generous default is used.
        b.joint(
            "base",
            JointKind::Planar,
            "world",
            &root,
            Pose::identity(),
            vec![
                VarLimit::new(-100.0, 100.0),
                VarLimit::new(-100.0, 100.0),
                VarLimit::angle(),
            ],
        );
    }
    b.build().map_err(UrdfError::Model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_and_stl_vertices() {
        let v =
            obj_vertices("# cube\nv 0 0 0\nv 1 0 0\nvn 0 0 1\nv 0 1 0\nf 1 2 3\n").expect("valid");
        assert_eq!(v.len(), 3);
        assert!(obj_vertices("v 1 2\n").is_err());
        let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        assert_eq!(stl_vertices(ascii).expect("valid").len(), 3);
        let mut bin = vec![0u8; 84];
        bin[80] = 1;
        bin.extend_from_slice(&[0u8; 12]);
        for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 2.0]] {
            for c in v {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
        bin.extend_from_slice(&[0u8; 2]);
        let v = stl_vertices(&bin).expect("valid");
        assert_eq!(v[2], Point3::new(0.0, 0.0, 2.0));
        assert!(stl_vertices(&bin[..90]).is_err());
    }

    #[test]
    fn bad_urdf_is_an_error_not_a_panic() {
        assert!(matches!(
            robot_from_urdf("<robot", &mut NoMeshes, &UrdfOptions::default()),
            Err(UrdfError::Parse(_))
        ));
        let floating = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#;
        assert!(matches!(
            robot_from_urdf(floating, &mut NoMeshes, &UrdfOptions::default()),
            Err(UrdfError::Unsupported { .. })
        ));
        let inverted = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
            <limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>"#;
        assert!(matches!(
            robot_from_urdf(inverted, &mut NoMeshes, &UrdfOptions::default()),
            Err(UrdfError::Model(ModelError::BadLimits { .. }))
        ));
        let zero_axis = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        assert!(matches!(
            robot_from_urdf(zero_axis, &mut NoMeshes, &UrdfOptions::default()),
            Err(UrdfError::BadAxis { .. })
        ));
    }
}
