//! Collision meshes: the vertices and triangles of an OBJ, STL (binary or ASCII) or COLLADA
//! file (`dae.rs`), read within limits, and their convex hull (parry's), which is the shape a mesh becomes
//! unless it is decomposed (`decompose.rs`). The reader takes bytes and does no IO; every
//! error says where in the file it is.

use crate::convert::point_to_parry;
use crate::pose::Point3;
use std::fmt;

/// The largest mesh file read, in bytes: a robot's collision meshes are tens of kilobytes to
/// a few megabytes (the finest in the shared robots is 2 MB).
pub const MAX_MESH_BYTES: usize = 16 << 20;

/// The most vertices read from one mesh: a binary STL of [`MAX_MESH_BYTES`] holds about a
/// million (three per triangle, most of them repeated).
pub const MAX_MESH_VERTICES: usize = 1 << 20;

/// The mesh file formats read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    Obj,
    Stl,
    Dae,
}

impl MeshFormat {
    /// The format a file name's extension names, in any letter case.
    pub fn of(path: &str) -> Option<Self> {
        let ext = path.rsplit_once('.')?.1;
        if ext.eq_ignore_ascii_case("obj") {
            Some(MeshFormat::Obj)
        } else if ext.eq_ignore_ascii_case("stl") {
            Some(MeshFormat::Stl)
        } else if ext.eq_ignore_ascii_case("dae") {
            Some(MeshFormat::Dae)
        } else {
            None
        }
    }
}

/// Where in a mesh file something is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshPos {
    /// A line of a text file, from 1.
    Line(usize),
    /// A byte offset of a binary file.
    Byte(usize),
    /// A vertex of the meshes a COLLADA file's scene holds, from 0, in the order read.
    Vertex(usize),
}

impl fmt::Display for MeshPos {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshPos::Line(n) => write!(f, "line {n}"),
            MeshPos::Byte(n) => write!(f, "byte {n}"),
            MeshPos::Vertex(n) => write!(f, "vertex {n}"),
        }
    }
}

/// Why a mesh file gives no shape.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// The file name has no extension ctask reads.
    Format,
    /// The file is larger than the limit.
    TooLarge { bytes: usize, max: usize },
    /// The file holds more vertices than the limit.
    TooManyVertices { max: usize },
    /// The file holds more triangles than the limit.
    TooManyTriangles { max: usize },
    /// A face names a vertex the file does not have (`index` as written).
    BadIndex { at: MeshPos, index: i64 },
    /// A vertex line lacks its numbers.
    Syntax { at: MeshPos, message: &'static str },
    /// A binary STL announces more triangles than its bytes hold.
    Truncated { triangles: u64, bytes: usize },
    /// A coordinate is infinite or not a number.
    NonFinite { at: MeshPos },
    /// A COLLADA file its reader refuses or cannot be trusted with, and where, when known.
    Collada {
        at: Option<MeshPos>,
        message: String,
    },
    /// The file has no triangles (STL) or no vertices (OBJ).
    Empty,
    /// The vertices do not span a volume, so they have no convex hull.
    Degenerate { vertices: usize },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::Format => write!(f, "is neither OBJ, STL nor COLLADA (by its extension)"),
            MeshError::Collada {
                at: Some(at),
                message,
            } => write!(f, "{message} (at {at})"),
            MeshError::Collada { at: None, message } => write!(f, "{message}"),
            MeshError::TooLarge { bytes, max } => write!(
                f,
                "is larger than {} MiB ({bytes} bytes or more)",
                max >> 20
            ),
            MeshError::TooManyVertices { max } => {
                write!(f, "has more than {max} vertices")
            }
            MeshError::TooManyTriangles { max } => {
                write!(f, "has more than {max} triangles")
            }
            MeshError::BadIndex { at, index } => write!(
                f,
                "is broken at {at}: a face names vertex {index}, which the file does not have"
            ),
            MeshError::Syntax { at, message } => write!(f, "is broken at {at}: {message}"),
            MeshError::Truncated { triangles, bytes } => write!(
                f,
                "announces {triangles} triangles, but its {bytes} bytes hold fewer"
            ),
            MeshError::NonFinite { at } => {
                write!(f, "has a coordinate that is not a finite number at {at}")
            }
            MeshError::Empty => write!(f, "has no triangles"),
            MeshError::Degenerate { vertices } => {
                write!(f, "is flat: its {vertices} vertices do not span a volume")
            }
        }
    }
}

impl std::error::Error for MeshError {}

/// The most triangles read from one mesh: a binary STL of [`MAX_MESH_BYTES`] holds about
/// 335 000, and an OBJ polygon of many corners becomes as many triangles less two.
pub const MAX_MESH_TRIANGLES: usize = 1 << 20;

/// A triangle mesh as read: its distinct vertices and the triangles over them (indices
/// into `vertices`). An OBJ file of vertices only (a point cloud) has no triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<Point3>,
    pub triangles: Vec<[u32; 3]>,
}

/// Reads a mesh file into vertices and triangles. At most `max_vertices` vertices are read
/// (counted as the file writes them, before an STL's repeated corners are welded) and at
/// most [`MAX_MESH_TRIANGLES`] triangles; a larger file is an error, found before they are
/// stored.
pub fn read_mesh(
    format: MeshFormat,
    bytes: &[u8],
    max_vertices: usize,
) -> Result<TriMesh, MeshError> {
    if bytes.len() > MAX_MESH_BYTES {
        return Err(MeshError::TooLarge {
            bytes: bytes.len(),
            max: MAX_MESH_BYTES,
        });
    }
    let m = match format {
        MeshFormat::Obj => obj_mesh(bytes, max_vertices)?,
        MeshFormat::Stl => stl_mesh(bytes, max_vertices)?,
        MeshFormat::Dae => crate::dae::dae_mesh(bytes, max_vertices)?,
    };
    if m.vertices.is_empty() {
        return Err(MeshError::Empty);
    }
    Ok(m)
}

/// Three numbers after a keyword on a text line.
fn three(mut it: std::str::SplitAsciiWhitespace<'_>, at: MeshPos) -> Result<Point3, MeshError> {
    let mut c = [0.0; 3];
    for v in &mut c {
        *v = it
            .next()
            .and_then(|s| s.parse::<f64>().ok())
            .ok_or(MeshError::Syntax {
                at,
                message: "a vertex needs three numbers",
            })?;
    }
    if c.iter().any(|v| !v.is_finite()) {
        return Err(MeshError::NonFinite { at });
    }
    Ok(Point3::new(c[0], c[1], c[2]))
}

/// Adds the polygon `corners` to `triangles` as a fan around its first corner.
fn fan(corners: &[u32], triangles: &mut Vec<[u32; 3]>) -> Result<(), MeshError> {
    for w in corners.windows(2).skip(1) {
        if triangles.len() == MAX_MESH_TRIANGLES {
            return Err(MeshError::TooManyTriangles {
                max: MAX_MESH_TRIANGLES,
            });
        }
        triangles.push([corners[0], w[0], w[1]]);
    }
    Ok(())
}

/// Gives each distinct vertex one index, in the order vertices first appear, so that the
/// triangles of a file that repeats every corner (STL) share them. Coordinates are compared
/// exactly (`-0` as `0`).
#[derive(Default)]
pub(crate) struct Welder {
    index: std::collections::HashMap<[u64; 3], u32>,
    pub(crate) vertices: Vec<Point3>,
}

impl Welder {
    pub(crate) fn add(&mut self, p: Point3) -> u32 {
        let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
        *self.index.entry(key).or_insert_with(|| {
            self.vertices.push(p);
            // At most `MAX_MESH_VERTICES` vertices are added, far below `u32::MAX`.
            (self.vertices.len() - 1) as u32
        })
    }
}

/// A Wavefront OBJ file: its `v x y z` vertices and `f` faces (polygons fanned into
/// triangles). A face corner is `v`, `v/vt`, `v//vn` or `v/vt/vn`, `v` counting from 1 or,
/// when negative, back from the last vertex read; normals, textures and the rest are not
/// needed for collision.
fn obj_mesh(bytes: &[u8], max_vertices: usize) -> Result<TriMesh, MeshError> {
    // Bytes that are not UTF-8 are replaced, which only matters inside comments and names.
    let text = String::from_utf8_lossy(bytes);
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut corners = Vec::new();
    // The largest vertex number a face names before that vertex is read, and its line:
    // checked once every vertex is read.
    let mut ahead: Option<(u64, usize)> = None;
    for (n, line) in text.lines().enumerate() {
        let at = MeshPos::Line(n + 1);
        let mut it = line.split_ascii_whitespace();
        match it.next() {
            Some("v") => {
                if vertices.len() == max_vertices {
                    return Err(MeshError::TooManyVertices { max: max_vertices });
                }
                vertices.push(three(it, at)?);
            }
            Some("f") => {
                corners.clear();
                for c in it {
                    let v = c.split('/').next().unwrap_or_default();
                    let bad = MeshError::Syntax {
                        at,
                        message: "a face corner needs a vertex number",
                    };
                    let k: i64 = v.parse().map_err(|_| bad.clone())?;
                    let read = vertices.len() as i64;
                    let index = match k {
                        0 => return Err(bad),
                        k if k < 0 && read + k < 0 => {
                            return Err(MeshError::BadIndex { at, index: k });
                        }
                        k if k < 0 => read + k,
                        k => {
                            if k > read && ahead.is_none_or(|(a, _)| a < k as u64) {
                                ahead = Some((k as u64, n + 1));
                            }
                            k - 1
                        }
                    };
                    if index > i64::from(u32::MAX) {
                        return Err(MeshError::BadIndex { at, index: k });
                    }
                    corners.push(index as u32);
                }
                if corners.len() < 3 {
                    return Err(MeshError::Syntax {
                        at,
                        message: "a face needs three corners",
                    });
                }
                fan(&corners, &mut triangles)?;
            }
            _ => {}
        }
    }
    if let Some((k, line)) = ahead
        && k > vertices.len() as u64
    {
        return Err(MeshError::BadIndex {
            at: MeshPos::Line(line),
            index: k as i64,
        });
    }
    Ok(TriMesh {
        vertices,
        triangles,
    })
}

/// An ASCII STL file: `vertex x y z` lines, each `outer loop … endloop` a facet (fanned
/// when it has more than three corners), vertices welded.
fn ascii_stl_mesh(bytes: &[u8], max_vertices: usize) -> Result<TriMesh, MeshError> {
    let text = String::from_utf8_lossy(bytes);
    let mut welder = Welder::default();
    let mut triangles = Vec::new();
    let mut corners = Vec::new();
    let mut read = 0;
    for (n, line) in text.lines().enumerate() {
        let mut it = line.split_ascii_whitespace();
        match it.next() {
            Some("vertex") => {
                if read == max_vertices {
                    return Err(MeshError::TooManyVertices { max: max_vertices });
                }
                read += 1;
                corners.push(welder.add(three(it, MeshPos::Line(n + 1))?));
            }
            Some("endloop") => {
                fan(&corners, &mut triangles)?;
                corners.clear();
            }
            _ => {}
        }
    }
    Ok(TriMesh {
        vertices: welder.vertices,
        triangles,
    })
}

/// An STL file. A binary STL is an 80-byte header, a little-endian `u32` triangle count and
/// 50 bytes per triangle (normal, three vertices, attribute); a file whose size matches its
/// count is binary even when its header starts with `solid`, as some exporters write. Any
/// other file starting with `solid` is ASCII. Vertices are welded.
fn stl_mesh(bytes: &[u8], max_vertices: usize) -> Result<TriMesh, MeshError> {
    let count = (bytes.len() >= 84).then(|| {
        u64::from(u32::from_le_bytes([
            bytes[80], bytes[81], bytes[82], bytes[83],
        ]))
    });
    let binary_size = count.map(|n| 84 + 50 * n);
    if binary_size != Some(bytes.len() as u64) && bytes.starts_with(b"solid") {
        return ascii_stl_mesh(bytes, max_vertices);
    }
    let Some(n) = count else {
        return Err(MeshError::Syntax {
            at: MeshPos::Byte(bytes.len()),
            message: "a binary STL needs an 84-byte header",
        });
    };
    if 84 + 50 * n > bytes.len() as u64 {
        return Err(MeshError::Truncated {
            triangles: n,
            bytes: bytes.len(),
        });
    }
    // The count fits the bytes, so it is below 2^32 / 50 and 3 n is a usize.
    let n = n as usize;
    if 3 * n > max_vertices {
        return Err(MeshError::TooManyVertices { max: max_vertices });
    }
    if n > MAX_MESH_TRIANGLES {
        return Err(MeshError::TooManyTriangles {
            max: MAX_MESH_TRIANGLES,
        });
    }
    let f = |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
    let mut welder = Welder::default();
    let mut triangles = Vec::with_capacity(n);
    for t in 0..n {
        let mut tri = [0; 3];
        for (v, corner) in tri.iter_mut().enumerate() {
            let o = 84 + 50 * t + 12 + 12 * v;
            let c = [f(o), f(o + 4), f(o + 8)];
            if c.iter().any(|x| !x.is_finite()) {
                return Err(MeshError::NonFinite {
                    at: MeshPos::Byte(o),
                });
            }
            *corner = welder.add(Point3::new(c[0].into(), c[1].into(), c[2].into()));
        }
        triangles.push(tri);
    }
    Ok(TriMesh {
        vertices: welder.vertices,
        triangles,
    })
}

/// The vertices of the convex hull of `points`, in a deterministic order. The points are
/// deduplicated first: a triangle mesh repeats each vertex for every triangle around it.
pub fn convex_hull(points: Vec<Point3>) -> Result<Vec<Point3>, MeshError> {
    convex_hull_triangles(points).map(|(vertices, _)| vertices)
}

/// The convex hull of `points` as [`convex_hull`]'s vertices and the triangles over them
/// (indices into the vertices), for drawing a hull.
pub fn convex_hull_triangles(
    mut points: Vec<Point3>,
) -> Result<(Vec<Point3>, Vec<[u32; 3]>), MeshError> {
    let key = |p: &Point3| p.coords.map(|c| (c + 0.0).to_bits());
    points.sort_unstable_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        (ka.x, ka.y, ka.z).cmp(&(kb.x, kb.y, kb.z))
    });
    points.dedup_by(|a, b| key(a) == key(b));
    let degenerate = MeshError::Degenerate {
        vertices: points.len(),
    };
    if !crate::shapes::spans_volume(&points) {
        return Err(degenerate);
    }
    let pts: Vec<_> = points.iter().map(point_to_parry).collect();
    let (vertices, triangles) =
        parry3d_f64::transformation::try_convex_hull(&pts).map_err(|_| degenerate)?;
    let vertices = vertices
        .into_iter()
        .map(|v| Point3::new(v.x, v.y, v.z))
        .collect();
    Ok((vertices, triangles))
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) use ctask_testenv::binary_stl;

    const TET: [[[f32; 3]; 3]; 4] = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]],
        [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
    ];

    #[test]
    fn formats_by_extension() {
        assert_eq!(MeshFormat::of("a/b.OBJ"), Some(MeshFormat::Obj));
        assert_eq!(MeshFormat::of("x.stl"), Some(MeshFormat::Stl));
        assert_eq!(MeshFormat::of("x.Dae"), Some(MeshFormat::Dae));
        assert_eq!(MeshFormat::of("x.ply"), None);
        assert_eq!(MeshFormat::of("stl"), None);
    }

    #[test]
    fn binary_stl_becomes_a_tetrahedron_hull() {
        let m = read_mesh(MeshFormat::Stl, &binary_stl(&TET), 100).expect("valid");
        // Twelve corners written, four distinct: welded.
        assert_eq!(m.vertices.len(), 4);
        assert_eq!(m.triangles.len(), 4);
        let hull = convex_hull(m.vertices).expect("a volume");
        assert_eq!(hull.len(), 4);
    }

    #[test]
    fn binary_stl_whose_header_says_solid_is_binary() {
        let mut b = binary_stl(&TET);
        b[..5].copy_from_slice(b"solid");
        assert_eq!(
            read_mesh(MeshFormat::Stl, &b, 100)
                .expect("valid")
                .triangles
                .len(),
            4
        );
    }

    #[test]
    fn ascii_stl_and_obj_vertices() {
        let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        assert_eq!(
            read_mesh(MeshFormat::Stl, ascii, 100).expect("valid"),
            TriMesh {
                vertices: vec![
                    Point3::new(0.0, 0.0, 0.0),
                    Point3::new(1.0, 0.0, 0.0),
                    Point3::new(0.0, 1.0, 0.0)
                ],
                triangles: vec![[0, 1, 2]],
            }
        );
        let obj = b"# cube\nv 0 0 0\nv 1 0 0\nvn 0 0 1\nv 0 1 0\nf 1 2 3\n";
        assert_eq!(
            read_mesh(MeshFormat::Obj, obj, 100)
                .expect("valid")
                .vertices
                .len(),
            3
        );
        assert_eq!(
            read_mesh(MeshFormat::Obj, b"v 0 0 0\nv 1 2\n", 100),
            Err(MeshError::Syntax {
                at: MeshPos::Line(2),
                message: "a vertex needs three numbers"
            })
        );
    }

    #[test]
    fn hostile_meshes_are_errors() {
        // A header claiming 2^32 - 1 triangles over no data: refused before any allocation.
        let mut claim = vec![0u8; 80];
        claim.extend_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(
            read_mesh(MeshFormat::Stl, &claim, MAX_MESH_VERTICES),
            Err(MeshError::Truncated {
                triangles: 4_294_967_295,
                ..
            })
        ));
        // Truncated in the middle of a triangle.
        let full = binary_stl(&TET);
        assert!(matches!(
            read_mesh(MeshFormat::Stl, &full[..full.len() - 10], 100),
            Err(MeshError::Truncated { triangles: 4, .. })
        ));
        assert!(read_mesh(MeshFormat::Stl, &full[..40], 100).is_err());
        // No triangles, no vertices.
        assert_eq!(
            read_mesh(MeshFormat::Stl, &binary_stl(&[]), 100),
            Err(MeshError::Empty)
        );
        assert_eq!(
            read_mesh(MeshFormat::Obj, b"# nothing\n", 100),
            Err(MeshError::Empty)
        );
        // NaN and infinite coordinates, binary and text.
        let mut nan = TET;
        nan[1][2][0] = f32::NAN;
        assert!(matches!(
            read_mesh(MeshFormat::Stl, &binary_stl(&nan), 100),
            Err(MeshError::NonFinite {
                at: MeshPos::Byte(_)
            })
        ));
        assert_eq!(
            read_mesh(MeshFormat::Obj, b"v 0 0 0\nv NaN 0 0\n", 100),
            Err(MeshError::NonFinite {
                at: MeshPos::Line(2)
            })
        );
        assert!(read_mesh(MeshFormat::Obj, b"v 1e999 0 0\n", 100).is_err());
        // More vertices than allowed, binary and text.
        assert_eq!(
            read_mesh(MeshFormat::Stl, &binary_stl(&TET), 11),
            Err(MeshError::TooManyVertices { max: 11 })
        );
        assert_eq!(
            read_mesh(MeshFormat::Obj, b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", 2),
            Err(MeshError::TooManyVertices { max: 2 })
        );
        // Too large to read at all.
        let huge = vec![b' '; MAX_MESH_BYTES + 1];
        assert!(matches!(
            read_mesh(MeshFormat::Obj, &huge, MAX_MESH_VERTICES),
            Err(MeshError::TooLarge { .. })
        ));
        // Flat: every vertex in one plane.
        let flat = read_mesh(MeshFormat::Stl, &binary_stl(&TET[..1]), 100)
            .expect("read")
            .vertices;
        assert_eq!(
            convex_hull(flat),
            Err(MeshError::Degenerate { vertices: 3 })
        );
    }

    #[test]
    fn obj_faces_are_fanned_with_relative_and_textured_corners() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n\
            f 1/1/1 2/2/2 3/3/3 4/4/4\nf -5//1 -4//1 -1//1\nf 2 3 5\n";
        let m = read_mesh(MeshFormat::Obj, obj, 100).expect("valid");
        assert_eq!(m.vertices.len(), 5);
        assert_eq!(
            m.triangles,
            vec![[0, 1, 2], [0, 2, 3], [0, 1, 4], [1, 2, 4]]
        );
    }

    #[test]
    fn broken_obj_faces_are_located_errors() {
        let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        let read = |faces: &str| read_mesh(MeshFormat::Obj, format!("{v}{faces}").as_bytes(), 100);
        assert_eq!(
            read("f 1 2 4\n"),
            Err(MeshError::BadIndex {
                at: MeshPos::Line(4),
                index: 4
            })
        );
        assert_eq!(
            read("f -4 1 2\n"),
            Err(MeshError::BadIndex {
                at: MeshPos::Line(4),
                index: -4
            })
        );
        assert!(matches!(
            read("\nf 0 1 2\n"),
            Err(MeshError::Syntax {
                at: MeshPos::Line(5),
                ..
            })
        ));
        assert!(matches!(read("f 1 2\n"), Err(MeshError::Syntax { .. })));
        assert!(matches!(read("f 1 x 2\n"), Err(MeshError::Syntax { .. })));
        assert!(matches!(
            read("f 1 2 99999999999999999999\n"),
            Err(MeshError::Syntax { .. })
        ));
        // A face may name a vertex written after it.
        assert_eq!(
            read_mesh(
                MeshFormat::Obj,
                b"f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
                100
            )
            .expect("valid")
            .triangles,
            vec![[0, 1, 2]]
        );
    }

    #[test]
    fn a_polygon_of_too_many_corners_is_refused() {
        let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
        for _ in 0..MAX_MESH_TRIANGLES + 2 {
            obj.push_str(" 1");
        }
        obj.push_str(" 2 3\n");
        assert_eq!(
            read_mesh(MeshFormat::Obj, obj.as_bytes(), 100),
            Err(MeshError::TooManyTriangles {
                max: MAX_MESH_TRIANGLES
            })
        );
    }
}
