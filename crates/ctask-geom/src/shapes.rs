//! Shapes as plain data ([`Shape`]) and their prepared, validated form for collision
//! ([`Solid`]): box, cylinder, sphere, capsule and convex mesh (the convex hull of points).

use crate::convert::{point_to_parry, pose_to_parry};
use crate::pose::{Frame, Point3, Pose, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::shape::{ConvexPolyhedron, Cylinder};
use std::fmt;

/// A collision shape in its own frame. Boxes and spheres are centred on the origin, cylinders
/// run along the local z axis (the URDF convention), capsules are the set of points within
/// `radius` of the segment `a`–`b`.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Box { half_extents: Vector3 },
    Cylinder { radius: f64, half_height: f64 },
    Sphere { radius: f64 },
    Capsule { a: Point3, b: Point3, radius: f64 },
    ConvexMesh { points: Vec<Point3> },
}

/// Why a shape cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeError {
    /// A size is zero, negative or not a number.
    NonPositiveSize { what: &'static str, value: f64 },
    /// A coordinate is infinite or not a number.
    NonFinite { what: &'static str },
    /// The points of a convex mesh do not span a volume (fewer than four, or all coplanar).
    DegenerateHull { points: usize },
    /// A convex mesh of more points than [`crate::mesh::MAX_MESH_VERTICES`], whose hull
    /// would cost seconds.
    TooManyPoints { points: usize },
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapeError::NonPositiveSize { what, value } => {
                write!(f, "{what} must be a positive finite number, got {value}")
            }
            ShapeError::NonFinite { what } => write!(f, "{what} is not finite"),
            ShapeError::DegenerateHull { points } => write!(
                f,
                "a convex mesh needs at least four points that are not coplanar ({points} given)"
            ),
            ShapeError::TooManyPoints { points } => write!(
                f,
                "a convex mesh has at most {} points ({points} given)",
                crate::mesh::MAX_MESH_VERTICES
            ),
        }
    }
}

impl std::error::Error for ShapeError {}

fn positive(what: &'static str, value: f64) -> Result<(), ShapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ShapeError::NonPositiveSize { what, value })
    }
}

fn finite_point(what: &'static str, p: &Point3) -> Result<(), ShapeError> {
    if p.coords.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ShapeError::NonFinite { what })
    }
}

impl Shape {
    /// The shape grown by `by` on every side (a convex mesh: every point moved `by` away
    /// from the points' centroid, which grows it by about `by`). For a clearance kept in
    /// planning, well above the floating-point noise of the collision queries.
    pub fn grown(&self, by: f64) -> Shape {
        match self {
            Shape::Box { half_extents } => Shape::Box {
                half_extents: half_extents.add_scalar(by),
            },
            Shape::Cylinder {
                radius,
                half_height,
            } => Shape::Cylinder {
                radius: radius + by,
                half_height: half_height + by,
            },
            Shape::Sphere { radius } => Shape::Sphere {
                radius: radius + by,
            },
            Shape::Capsule { a, b, radius } => Shape::Capsule {
                a: *a,
                b: *b,
                radius: radius + by,
            },
            Shape::ConvexMesh { points } => {
                let n = points.len().max(1) as f64;
                let centre = points.iter().fold(Vector3::zeros(), |c, p| c + p.coords) / n;
                Shape::ConvexMesh {
                    points: points
                        .iter()
                        .map(|p| {
                            let d = p.coords - centre;
                            let len = d.norm();
                            if len > 0.0 { p + d * (by / len) } else { *p }
                        })
                        .collect(),
                }
            }
        }
    }

    pub fn cuboid(hx: f64, hy: f64, hz: f64) -> Self {
        Shape::Box {
            half_extents: Vector3::new(hx, hy, hz),
        }
    }

    pub fn sphere(radius: f64) -> Self {
        Shape::Sphere { radius }
    }

    /// A capsule along the segment `a`–`b`.
    pub fn capsule(a: Point3, b: Point3, radius: f64) -> Self {
        Shape::Capsule { a, b, radius }
    }

    pub fn cylinder(radius: f64, half_height: f64) -> Self {
        Shape::Cylinder {
            radius,
            half_height,
        }
    }

    /// Checks sizes and coordinates; every constructor of [`Solid`] calls this first.
    pub fn validate(&self) -> Result<(), ShapeError> {
        match self {
            Shape::Box { half_extents } => {
                positive("box half extent x", half_extents.x)?;
                positive("box half extent y", half_extents.y)?;
                positive("box half extent z", half_extents.z)
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => {
                positive("cylinder radius", *radius)?;
                positive("cylinder half height", *half_height)
            }
            Shape::Sphere { radius } => positive("sphere radius", *radius),
            Shape::Capsule { a, b, radius } => {
                finite_point("capsule end a", a)?;
                finite_point("capsule end b", b)?;
                positive("capsule radius", *radius)
            }
            Shape::ConvexMesh { points } => {
                if points.len() > crate::mesh::MAX_MESH_VERTICES {
                    return Err(ShapeError::TooManyPoints {
                        points: points.len(),
                    });
                }
                for p in points {
                    finite_point("convex mesh point", p)?;
                }
                if spans_volume(points) {
                    Ok(())
                } else {
                    Err(ShapeError::DegenerateHull {
                        points: points.len(),
                    })
                }
            }
        }
    }
}

/// Whether the points contain four that are not coplanar, relative to the points' own scale
/// (so that tiny meshes are not rejected and huge flat ones are).
pub(crate) fn spans_volume(points: &[Point3]) -> bool {
    if points.len() < 4 {
        return false;
    }
    let p0 = points[0];
    let scale = points
        .iter()
        .map(|p| (p - p0).norm())
        .fold(0.0_f64, f64::max);
    if scale <= 0.0 {
        return false;
    }
    let tol = 1e-9 * scale;
    let Some(p1) = points.iter().find(|p| (*p - p0).norm() > tol) else {
        return false;
    };
    let u = (p1 - p0).normalize();
    let Some(n) = points
        .iter()
        .map(|p| u.cross(&(p - p0)))
        .find(|c| c.norm() > tol)
    else {
        return false;
    };
    let n = n.normalize();
    points.iter().any(|p| n.dot(&(p - p0)).abs() > tol)
}

/// A validated shape prepared for collision queries, in its own frame. The cylinder is stored
/// in parry's convention (along y) together with the fixed rotation that maps it onto our z.
#[derive(Clone, Debug)]
pub enum Solid {
    Cuboid { half: Vector3 },
    Ball { radius: f64 },
    Capsule { a: Point3, b: Point3, radius: f64 },
    Cylinder { shape: Cylinder, fix: Pose },
    Convex { shape: Box<ConvexPolyhedron> },
}

impl Solid {
    pub fn new(shape: &Shape) -> Result<Self, ShapeError> {
        shape.validate()?;
        Ok(match shape {
            Shape::Box { half_extents } => Solid::Cuboid {
                half: *half_extents,
            },
            Shape::Sphere { radius } => Solid::Ball { radius: *radius },
            Shape::Capsule { a, b, radius } => Solid::Capsule {
                a: *a,
                b: *b,
                radius: *radius,
            },
            Shape::Cylinder {
                radius,
                half_height,
            } => Solid::Cylinder {
                shape: Cylinder::new(*half_height, *radius),
                // A quarter turn about x maps parry's y axis onto our z axis.
                fix: Pose::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2),
            },
            Shape::ConvexMesh { points } => {
                let pts: Vec<_> = points.iter().map(point_to_parry).collect();
                let hull =
                    ConvexPolyhedron::from_convex_hull(&pts).ok_or(ShapeError::DegenerateHull {
                        points: points.len(),
                    })?;
                Solid::Convex {
                    shape: Box::new(hull),
                }
            }
        })
    }

    /// The axis-aligned bounding box of the solid placed at `pose`, as `(min, max)`.
    pub fn aabb(&self, pose: &Pose) -> (Vector3, Vector3) {
        self.aabb_frame(&Frame::from_pose(pose))
    }

    /// [`Solid::aabb`] for a matrix frame (the collision hot path).
    #[inline(always)]
    pub fn aabb_frame(&self, f: &Frame) -> (Vector3, Vector3) {
        let c = f.pos;
        match self {
            Solid::Cuboid { half } => {
                let h = f.rot.abs() * half;
                (c - h, c + h)
            }
            Solid::Ball { radius } => {
                let h = Vector3::repeat(*radius);
                (c - h, c + h)
            }
            Solid::Capsule { a, b, radius } => {
                let wa = f.point(a);
                let wb = f.point(b);
                let h = Vector3::repeat(*radius);
                (wa.coords.inf(&wb.coords) - h, wa.coords.sup(&wb.coords) + h)
            }
            Solid::Cylinder { shape, .. } => {
                // Axis u (unit, our z), half height hh, radius r: per coordinate the extent is
                // hh |u_k| + r sqrt(1 - u_k^2).
                let u = f.rot.column(2).into_owned();
                let h = u.map(|uk| {
                    shape.half_height * uk.abs() + shape.radius * (1.0 - uk * uk).max(0.0).sqrt()
                });
                (c - h, c + h)
            }
            Solid::Convex { shape } => {
                let bb: Aabb = shape.aabb(&pose_to_parry(&f.to_pose()));
                (
                    Vector3::new(bb.mins.x, bb.mins.y, bb.mins.z),
                    Vector3::new(bb.maxs.x, bb.maxs.y, bb.maxs.z),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grown_shapes_reach_further_on_every_side() {
        let by = 1e-3;
        let g = Shape::cuboid(0.1, 0.2, 0.3).grown(by);
        assert_eq!(g, Shape::cuboid(0.101, 0.201, 0.301));
        let Shape::Cylinder {
            radius,
            half_height,
        } = (Shape::Cylinder {
            radius: 0.05,
            half_height: 0.1,
        })
        .grown(by)
        else {
            panic!("a cylinder")
        };
        assert!((radius - 0.051).abs() < 1e-12 && (half_height - 0.101).abs() < 1e-12);
        let mesh = Shape::ConvexMesh {
            points: vec![Point3::new(1.0, 0.0, 0.0), Point3::new(-1.0, 0.0, 0.0)],
        };
        let Shape::ConvexMesh { points } = mesh.grown(by) else {
            panic!("a mesh")
        };
        assert!((points[0].x - 1.001).abs() < 1e-12 && (points[1].x + 1.001).abs() < 1e-12);
    }

    #[test]
    fn degenerate_sizes_are_errors() {
        assert!(Solid::new(&Shape::cuboid(0.0, 1.0, 1.0)).is_err());
        assert!(Solid::new(&Shape::cuboid(1.0, -1.0, 1.0)).is_err());
        assert!(Solid::new(&Shape::sphere(f64::NAN)).is_err());
        assert!(Solid::new(&Shape::cylinder(1.0, 0.0)).is_err());
        assert!(
            Solid::new(&Shape::capsule(
                Point3::origin(),
                Point3::new(f64::INFINITY, 0.0, 0.0),
                0.1
            ))
            .is_err()
        );
        let flat = Shape::ConvexMesh {
            points: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(1.0, 1.0, 0.0),
            ],
        };
        assert!(matches!(
            Solid::new(&flat),
            Err(ShapeError::DegenerateHull { points: 4 })
        ));
        assert!(Solid::new(&Shape::ConvexMesh { points: vec![] }).is_err());
        let many = Shape::ConvexMesh {
            points: vec![Point3::origin(); crate::mesh::MAX_MESH_VERTICES + 1],
        };
        assert!(matches!(
            Solid::new(&many),
            Err(ShapeError::TooManyPoints { .. })
        ));
    }

    #[test]
    fn tetrahedron_hull_builds() {
        let tet = Shape::ConvexMesh {
            points: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
                Point3::new(0.1, 0.1, 0.1),
            ],
        };
        let s = Solid::new(&tet).expect("a tetrahedron spans a volume");
        let (lo, hi) = s.aabb(&Pose::identity());
        assert!((lo - Vector3::zeros()).norm() < 1e-12);
        assert!((hi - Vector3::repeat(1.0)).norm() < 1e-12);
    }

    #[test]
    fn cylinder_runs_along_z() {
        let s = Solid::new(&Shape::cylinder(0.1, 0.5)).expect("valid cylinder");
        let (lo, hi) = s.aabb(&Pose::identity());
        assert!((hi - Vector3::new(0.1, 0.1, 0.5)).norm() < 1e-12, "{hi}");
        assert!((lo + hi).norm() < 1e-12);
    }

    #[test]
    fn rotated_box_aabb() {
        let s = Solid::new(&Shape::cuboid(1.0, 0.5, 0.25)).expect("valid box");
        let p = Pose::rotation(Vector3::z() * std::f64::consts::FRAC_PI_2);
        let (_, hi) = s.aabb(&p);
        assert!((hi - Vector3::new(0.5, 1.0, 0.25)).norm() < 1e-12, "{hi}");
    }
}
