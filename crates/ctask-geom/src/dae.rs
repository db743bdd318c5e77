//! COLLADA (`.dae`) collision meshes, read through the `mesh-loader` crate: its scene's
//! meshes (placed by their nodes, in the file's units) merged into one triangle mesh.
//!
//! The file is screened first, in one streaming pass, for what that reader would trust:
//! every `count` it reserves memory for must fit the file's bytes (a 200-byte file may not
//! announce four billion floats), a primitive's indices (`count` × corners × inputs) too,
//! nesting is bounded (its scene graph is read recursively), and a name array inside a
//! geometry, which it cannot read, is refused rather than handed to it.

use crate::mesh::{MAX_MESH_TRIANGLES, MeshError, MeshPos, TriMesh, Welder};
use crate::pose::Point3;
use quick_xml::events::{BytesStart, Event};

/// Elements nested deeper than this are refused before the COLLADA reader sees them.
pub const MAX_DAE_DEPTH: usize = 256;

/// The largest input `offset` of a primitive: real files interleave a handful of inputs.
const MAX_INPUT_OFFSET: u64 = 255;

/// The vertices and triangles of a COLLADA file, at most `max_vertices` vertices (counted
/// as the file's primitives name them, before welding) and [`MAX_MESH_TRIANGLES`] triangles.
pub(crate) fn dae_mesh(bytes: &[u8], max_vertices: usize) -> Result<TriMesh, MeshError> {
    let text = std::str::from_utf8(bytes).map_err(|e| MeshError::Collada {
        at: Some(line_of(bytes, e.valid_up_to())),
        message: "is not UTF-8 text".into(),
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    screen(text)?;
    // The reader's own invariants are its business; one it breaks on a file that passed
    // the screen is a file it cannot read, not a reason to stop ctask.
    let scene = crate::contained::contained(|| mesh_loader::collada::from_str(text))
        .ok_or_else(|| MeshError::Collada {
            at: None,
            message: "cannot be read by the COLLADA reader".into(),
        })?
        .map_err(|e| MeshError::Collada {
            at: None,
            message: format!(
                "is refused by the COLLADA reader: {}",
                e.to_string().chars().take(200).collect::<String>()
            ),
        })?;
    let mut welder = Welder::default();
    let mut triangles = Vec::new();
    let mut read = 0usize;
    for m in &scene.meshes {
        if read + m.vertices.len() > max_vertices {
            return Err(MeshError::TooManyVertices { max: max_vertices });
        }
        let mut index = Vec::with_capacity(m.vertices.len());
        for (i, v) in m.vertices.iter().enumerate() {
            if v.iter().any(|c| !c.is_finite()) {
                return Err(MeshError::NonFinite {
                    at: MeshPos::Vertex(read + i),
                });
            }
            index.push(welder.add(Point3::new(v[0].into(), v[1].into(), v[2].into())));
        }
        read += m.vertices.len();
        for f in &m.faces {
            if triangles.len() == MAX_MESH_TRIANGLES {
                return Err(MeshError::TooManyTriangles {
                    max: MAX_MESH_TRIANGLES,
                });
            }
            let corner = |k: u32| index.get(k as usize).copied();
            match (corner(f[0]), corner(f[1]), corner(f[2])) {
                (Some(a), Some(b), Some(c)) => triangles.push([a, b, c]),
                _ => {
                    return Err(MeshError::Collada {
                        at: None,
                        message: "has a triangle naming a vertex it does not have".into(),
                    });
                }
            }
        }
    }
    Ok(TriMesh {
        vertices: welder.vertices,
        triangles,
    })
}

/// The line of byte `offset`.
fn line_of(bytes: &[u8], offset: usize) -> MeshPos {
    let upto = &bytes[..offset.min(bytes.len())];
    MeshPos::Line(upto.iter().filter(|&&b| b == b'\n').count() + 1)
}

/// The primitive element being screened: how many it announces, of how many corners each
/// (`None` for a polylist, whose `vcount` gives them), and its inputs' stride.
struct Primitive {
    count: u64,
    corners: Option<u64>,
    stride: u64,
    /// The corners a polylist's `vcount` adds up to.
    vcount_sum: u64,
}

/// Checks that the COLLADA reader can be trusted with `text` (see the module
/// documentation).
fn screen(text: &str) -> Result<(), MeshError> {
    let bytes = text.as_bytes();
    // An entry of an array or a list takes a digit and a separator.
    let most = (bytes.len() as u64) / 2 + 1;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut stack: Vec<Vec<u8>> = Vec::new();
    let mut primitive: Option<Primitive> = None;
    loop {
        let pos = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let at = line_of(bytes, pos);
        let err = |message: String| MeshError::Collada {
            at: Some(at),
            message,
        };
        let event = reader.read_event().map_err(|e| {
            err(format!(
                "is not well-formed XML: {}",
                e.to_string().chars().take(200).collect::<String>()
            ))
        })?;
        match &event {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.local_name().as_ref().to_vec();
                let count = attribute(e, b"count", &err)?;
                if let Some(c) = count
                    && c > most
                {
                    return Err(err(format!(
                        "announces {c} entries in `{}`, more than its {} bytes hold",
                        String::from_utf8_lossy(&name),
                        bytes.len()
                    )));
                }
                let corners = match name.as_slice() {
                    b"triangles" => Some(Some(3)),
                    b"lines" => Some(Some(2)),
                    b"polylist" => Some(None),
                    _ => None,
                };
                if let Some(corners) = corners {
                    primitive = Some(Primitive {
                        count: count.unwrap_or(0),
                        corners,
                        stride: 0,
                        vcount_sum: 0,
                    });
                }
                if name == b"input"
                    && let Some(p) = &mut primitive
                    && let Some(offset) = attribute(e, b"offset", &err)?
                {
                    if offset > MAX_INPUT_OFFSET {
                        return Err(err(format!(
                            "has an input at offset {offset}; ctask reads offsets up to {MAX_INPUT_OFFSET}"
                        )));
                    }
                    p.stride = p.stride.max(offset + 1);
                }
                if matches!(event, Event::Start(_)) {
                    if stack.len() == MAX_DAE_DEPTH {
                        return Err(err(format!("nests elements deeper than {MAX_DAE_DEPTH}")));
                    }
                    stack.push(name);
                }
            }
            Event::Text(t) => {
                let inside = |tag: &[u8]| stack.last().is_some_and(|n| n == tag);
                let content = String::from_utf8_lossy(t);
                if (inside(b"Name_array") || inside(b"IDREF_array"))
                    && !content.trim().is_empty()
                    && stack.iter().any(|n| n == b"library_geometries")
                {
                    return Err(err(
                        "has a name array in a geometry, which the COLLADA reader cannot read"
                            .into(),
                    ));
                }
                if inside(b"vcount")
                    && let Some(p) = &mut primitive
                {
                    for v in content.split_ascii_whitespace() {
                        let v: u64 = v
                            .parse()
                            .map_err(|_| err(format!("has a vcount entry `{v}`")))?;
                        p.vcount_sum = p.vcount_sum.saturating_add(v);
                    }
                }
            }
            Event::End(e) => {
                let name = e.local_name();
                if matches!(name.as_ref(), b"triangles" | b"lines" | b"polylist")
                    && let Some(p) = primitive.take()
                {
                    let corners = p
                        .corners
                        .map_or(p.vcount_sum, |c| p.count.saturating_mul(c));
                    let indices = corners.saturating_mul(p.stride.max(1));
                    if indices > most {
                        return Err(err(format!(
                            "announces {indices} indices in `{}`, more than its {} bytes hold",
                            String::from_utf8_lossy(name.as_ref()),
                            bytes.len()
                        )));
                    }
                }
                stack.pop();
            }
            Event::Eof => {
                return match stack.last() {
                    Some(open) => Err(err(format!(
                        "is not well-formed XML: it ends before `{}` is closed",
                        String::from_utf8_lossy(open)
                    ))),
                    None => Ok(()),
                };
            }
            _ => {}
        }
    }
}

/// An attribute's value as a number; `None` when the element lacks it.
fn attribute(
    e: &BytesStart<'_>,
    key: &[u8],
    err: &dyn Fn(String) -> MeshError,
) -> Result<Option<u64>, MeshError> {
    let Some(a) = e
        .try_get_attribute(key)
        .map_err(|x| err(format!("has attributes that do not parse: {x}")))?
    else {
        return Ok(None);
    };
    let value = String::from_utf8_lossy(&a.value);
    value.trim().parse().map(Some).map_err(|_| {
        err(format!(
            "has {}=\"{}\", which is not a count",
            String::from_utf8_lossy(key),
            value.chars().take(40).collect::<String>()
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{MeshFormat, read_mesh};

    /// A COLLADA file of one unit cube (in `unit` metres), its six faces as `primitive`
    /// (`triangles` or `polylist`).
    fn cube(unit: f64, polylist: bool) -> String {
        let positions = "0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1";
        let quads = crate::decompose::tests::BOX_FACES;
        let primitive = if polylist {
            let p: Vec<String> = quads.iter().flatten().map(|i| i.to_string()).collect();
            format!(
                r##"<polylist count="6"><input semantic="VERTEX" source="#v" offset="0"/><vcount>4 4 4 4 4 4</vcount><p>{}</p></polylist>"##,
                p.join(" ")
            )
        } else {
            let p: Vec<String> = quads
                .iter()
                .flat_map(|q| [q[0], q[1], q[2], q[0], q[2], q[3]])
                .map(|i| i.to_string())
                .collect();
            format!(
                r##"<triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>{}</p></triangles>"##,
                p.join(" ")
            )
        };
        format!(
            r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="unit" meter="{unit}"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="p">
          <float_array id="pa" count="24">{positions}</float_array>
          <technique_common>
            <accessor source="#pa" count="8" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
        {primitive}
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="n"><instance_geometry url="#cube"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"##
        )
    }

    #[test]
    fn a_box_reads_as_eight_vertices_and_twelve_triangles() {
        for polylist in [false, true] {
            let m =
                read_mesh(MeshFormat::Dae, cube(1.0, polylist).as_bytes(), 1000).expect("a box");
            assert_eq!(m.vertices.len(), 8, "polylist {polylist}");
            assert_eq!(m.triangles.len(), 12, "polylist {polylist}");
            let hull = crate::mesh::convex_hull(m.vertices).expect("a volume");
            assert_eq!(hull.len(), 8);
        }
        // In centimetres: the file's unit scales it.
        let m = read_mesh(MeshFormat::Dae, cube(0.01, false).as_bytes(), 1000).expect("a box");
        let far = m
            .vertices
            .iter()
            .map(|p| p.coords.amax())
            .fold(0.0, f64::max);
        assert!((far - 0.01).abs() < 1e-6, "{far}");
    }

    #[test]
    fn hostile_dae_files_are_errors() {
        let good = cube(1.0, false);
        let read = |t: &str| read_mesh(MeshFormat::Dae, t.as_bytes(), 1000);
        // Truncated anywhere: never a panic, always an error.
        for cut in (0..good.len()).step_by(37) {
            let Some(t) = good.get(..cut) else { continue };
            assert!(read(t).is_err(), "cut at {cut}");
        }
        // Counts past what the bytes hold, before the reader reserves memory for them.
        let huge = good.replace(r#"count="24""#, r#"count="4000000000""#);
        assert!(matches!(
            read(&huge),
            Err(MeshError::Collada {
                at: Some(MeshPos::Line(8)),
                ..
            })
        ));
        let many = good.replace(r#"<triangles count="12""#, r#"<triangles count="200""#);
        assert!(
            read(&many)
                .expect_err("too many triangles")
                .to_string()
                .contains("indices"),
        );
        let offset = good.replace(r#"offset="0""#, r#"offset="99999""#);
        assert!(read(&offset).is_err());
        let vcount = cube(1.0, true).replace("4 4 4 4 4 4", "4 4 4 4 4 4000000000");
        assert!(read(&vcount).is_err());
        // A name array in a geometry.
        let names = good.replace(
            r#"<float_array id="pa" count="24">"#,
            r#"<Name_array id="na" count="1">x</Name_array><float_array id="pa" count="24">"#,
        );
        assert!(read(&names).is_err());
        // Deep nesting, NaN, a count that is not a number, not UTF-8.
        let deep = format!("<COLLADA>{}", "<node>".repeat(MAX_DAE_DEPTH + 1));
        assert!(read(&deep).is_err());
        let nan = good.replace("0 0 0 1 0 0", "NaN 0 0 1 0 0");
        assert!(read(&nan).is_err());
        assert!(read(&good.replace(r#"count="8""#, r#"count="-1""#)).is_err());
        assert!(read_mesh(MeshFormat::Dae, b"<COLLADA>\xff</COLLADA>", 1000).is_err());
        // More vertices than allowed.
        assert_eq!(
            read_mesh(MeshFormat::Dae, good.as_bytes(), 10),
            Err(MeshError::TooManyVertices { max: 10 })
        );
    }
}
