//! The outline of a placed shape as seen from above or from the side. Every shape ctask
//! knows is convex, so its outline in a view is the convex hull of its projected points;
//! round shapes are sampled densely enough that the hull reads as round.

use ctask_geom::{Point3, Pose, Shape};

/// A view of the world: from above (x right, y up) or from the side (x right, z up,
/// looking along +y).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    Top,
    Side,
}

impl View {
    pub fn project(self, p: &Point3) -> (f64, f64) {
        match self {
            View::Top => (p.x, p.y),
            View::Side => (p.x, p.z),
        }
    }
}

/// Points around a circle of radius `r` in the plane z = `z`.
fn ring(r: f64, z: f64, n: usize, out: &mut Vec<Point3>) {
    for i in 0..n {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        out.push(Point3::new(r * a.cos(), r * a.sin(), z));
    }
}

/// Points on a sphere of radius `r` around `c`: rings of latitude, poles included.
fn ball(c: &Point3, r: f64, out: &mut Vec<Point3>) {
    const RINGS: usize = 12;
    for k in 0..=RINGS {
        let t = std::f64::consts::PI * k as f64 / RINGS as f64;
        let start = out.len();
        ring(r * t.sin(), r * t.cos(), 24, out);
        for p in &mut out[start..] {
            *p += c.coords;
        }
    }
}

/// Points of `shape` in its own frame whose convex hull is the shape (or, for round
/// shapes, close to it).
fn points(shape: &Shape) -> Vec<Point3> {
    let mut out = Vec::new();
    match shape {
        Shape::Box { half_extents: h } => {
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        out.push(Point3::new(sx * h.x, sy * h.y, sz * h.z));
                    }
                }
            }
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            ring(*radius, -half_height, 48, &mut out);
            ring(*radius, *half_height, 48, &mut out);
        }
        Shape::Sphere { radius } => ball(&Point3::origin(), *radius, &mut out),
        Shape::Capsule { a, b, radius } => {
            ball(a, *radius, &mut out);
            ball(b, *radius, &mut out);
        }
        Shape::ConvexMesh { points } => out.extend(points.iter().copied()),
    }
    out
}

/// The outline of `shape` placed at `pose`, as a counter-clockwise polygon in the view's
/// plane; empty when a point is not finite (the caller has checked poses, so only a
/// degenerate shape gets here).
pub fn outline(shape: &Shape, pose: &Pose, view: View) -> Vec<(f64, f64)> {
    let projected: Vec<(f64, f64)> = points(shape)
        .iter()
        .map(|p| view.project(&(pose * p)))
        .collect();
    if projected
        .iter()
        .any(|(x, y)| !x.is_finite() || !y.is_finite())
    {
        return Vec::new();
    }
    hull(projected)
}

/// The convex hull of finite points (Andrew's monotone chain), counter-clockwise.
pub fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_seen_from_above_is_its_footprint_and_from_the_side_its_height() {
        let shape = Shape::cuboid(0.5, 0.25, 0.1);
        let pose = ctask_geom::pose_from_xyz_rpy([1.0, 2.0, 0.3], [0.0, 0.0, 0.0]);
        let top = outline(&shape, &pose, View::Top);
        assert_eq!(top.len(), 4);
        let xs: Vec<f64> = top.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = top.iter().map(|p| p.1).collect();
        assert!((xs.iter().cloned().fold(f64::MIN, f64::max) - 1.5).abs() < 1e-12);
        assert!((ys.iter().cloned().fold(f64::MAX, f64::min) - 1.75).abs() < 1e-12);
        let side = outline(&shape, &pose, View::Side);
        let zs: Vec<f64> = side.iter().map(|p| p.1).collect();
        assert!((zs.iter().cloned().fold(f64::MIN, f64::max) - 0.4).abs() < 1e-12);
    }

    #[test]
    fn a_cylinder_from_above_is_round() {
        let shape = Shape::cylinder(0.1, 0.5);
        let top = outline(&shape, &Pose::identity(), View::Top);
        assert!(top.len() >= 40);
        for (x, y) in top {
            assert!(((x * x + y * y).sqrt() - 0.1).abs() < 1e-9);
        }
    }

    #[test]
    fn the_hull_drops_inner_points() {
        let h = hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.2),
            (1.0, 1.0),
            (0.0, 1.0),
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.2)));
    }
}
