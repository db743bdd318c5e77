//! Closed-form distances between points, segments and axis-aligned boxes. The collision
//! code uses them for capsule and sphere pairs, where they are exact and much cheaper than a
//! general convex query.

use crate::pose::{Point3, Vector3};

/// Squared distance from `p` to the segment `a`–`b`.
#[inline]
pub fn point_segment_dist_sq(p: &Point3, a: &Point3, b: &Point3) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t - p).norm_squared()
}

/// Squared distance between the segments `p1`–`q1` and `p2`–`q2`: the minimum of a convex
/// quadratic over the unit square, found by clamping the unconstrained minimiser one
/// parameter at a time and handling degenerate (point-like or parallel) segments.
pub fn segment_segment_dist_sq(p1: &Point3, q1: &Point3, p2: &Point3, q2: &Point3) -> f64 {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    const EPS: f64 = 1e-18;
    let (s, t);
    if a <= EPS && e <= EPS {
        return r.norm_squared();
    }
    if a <= EPS {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= EPS {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            // Parallel segments (denom 0): any s works for the line pair; start from 0 and
            // let the clamping below find the right t.
            let s0 = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            } else {
                t = t0;
                s = s0;
            }
        }
    }
    let c1 = p1 + d1 * s;
    let c2 = p2 + d2 * t;
    (c1 - c2).norm_squared()
}

/// Squared distance from `p` to the box `[-half, half]`.
#[inline]
pub fn point_box_dist_sq(p: &Vector3, half: &Vector3) -> f64 {
    let mut s = 0.0;
    for k in 0..3 {
        let e = (p[k].abs() - half[k]).max(0.0);
        s += e * e;
    }
    s
}

/// Squared distance from the segment `a`–`b` to the box `[-half, half]`.
///
/// Along the segment, the squared distance to the box is a convex piecewise quadratic in the
/// parameter `t`, with breaks where a coordinate crosses a face plane. On each piece the set of
/// coordinates outside the slab is fixed, so the piece's minimum has a closed form; the overall
/// minimum is the least of these.
pub fn segment_box_dist_sq(a: &Vector3, b: &Vector3, half: &Vector3) -> f64 {
    let d = b - a;
    let mut ts = [0.0_f64; 8];
    let mut n = 0;
    ts[n] = 0.0;
    n += 1;
    ts[n] = 1.0;
    n += 1;
    for k in 0..3 {
        if d[k] != 0.0 {
            for bound in [-half[k], half[k]] {
                let t = (bound - a[k]) / d[k];
                if t > 0.0 && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    let ts = &mut ts[..n];
    ts.sort_unstable_by(|x, y| x.total_cmp(y));
    let mut best = point_box_dist_sq(a, half).min(point_box_dist_sq(b, half));
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 <= t0 {
            continue;
        }
        let tm = 0.5 * (t0 + t1);
        // On this piece, coordinate k contributes (a_k + t d_k - target_k)^2 when outside.
        let mut num = 0.0;
        let mut den = 0.0;
        let mut outside = false;
        for k in 0..3 {
            let pk = a[k] + tm * d[k];
            let target = if pk < -half[k] {
                -half[k]
            } else if pk > half[k] {
                half[k]
            } else {
                continue;
            };
            outside = true;
            num += d[k] * (target - a[k]);
            den += d[k] * d[k];
        }
        if !outside {
            // Inside every slab on this piece: the segment meets the box.
            return 0.0;
        }
        // With den = 0 the outside coordinates do not move along the piece, so the distance
        // is constant on it and any point will do.
        let t = if den > 0.0 {
            (num / den).clamp(t0, t1)
        } else {
            t0
        };
        best = best.min(point_box_dist_sq(&(a + d * t), half));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point3 {
        Point3::new(x, y, z)
    }

    #[test]
    fn crossing_and_parallel_segments() {
        // Crossing at the origin, one above the other by 1.
        let d = segment_segment_dist_sq(
            &p(-1.0, 0.0, 0.0),
            &p(1.0, 0.0, 0.0),
            &p(0.0, -1.0, 1.0),
            &p(0.0, 1.0, 1.0),
        );
        assert!((d - 1.0).abs() < 1e-15);
        // Parallel, overlapping, 2 apart.
        let d = segment_segment_dist_sq(
            &p(0.0, 0.0, 0.0),
            &p(2.0, 0.0, 0.0),
            &p(1.0, 2.0, 0.0),
            &p(3.0, 2.0, 0.0),
        );
        assert!((d - 4.0).abs() < 1e-15);
        // Collinear, disjoint, gap 1.
        let d = segment_segment_dist_sq(
            &p(0.0, 0.0, 0.0),
            &p(1.0, 0.0, 0.0),
            &p(2.0, 0.0, 0.0),
            &p(3.0, 0.0, 0.0),
        );
        assert!((d - 1.0).abs() < 1e-15);
        // Degenerate segments are points.
        let d = segment_segment_dist_sq(
            &p(0.0, 0.0, 0.0),
            &p(0.0, 0.0, 0.0),
            &p(0.0, 3.0, 4.0),
            &p(0.0, 3.0, 4.0),
        );
        assert!((d - 25.0).abs() < 1e-12);
    }

    #[test]
    fn segment_box_cases() {
        let h = Vector3::new(1.0, 1.0, 1.0);
        // Through the box.
        assert_eq!(
            segment_box_dist_sq(
                &Vector3::new(-3.0, 0.0, 0.0),
                &Vector3::new(3.0, 0.0, 0.0),
                &h
            ),
            0.0
        );
        // Parallel to a face, 0.5 above it.
        let d = segment_box_dist_sq(
            &Vector3::new(-3.0, 0.0, 1.5),
            &Vector3::new(3.0, 0.0, 1.5),
            &h,
        );
        assert!((d - 0.25).abs() < 1e-15);
        // Passing an edge diagonally: closest point to the edge (x = 1, y = 1) line.
        let d = segment_box_dist_sq(
            &Vector3::new(3.0, 0.0, 0.0),
            &Vector3::new(0.0, 3.0, 0.0),
            &h,
        );
        let expect = {
            // Distance from (1,1) to the line x + y = 3 is 1/sqrt(2).
            0.5
        };
        assert!((d - expect).abs() < 1e-12, "{d}");
        // Touching a face exactly: distance zero (closed sets).
        let d = segment_box_dist_sq(
            &Vector3::new(1.0, -2.0, 0.0),
            &Vector3::new(1.0, 2.0, 0.0),
            &h,
        );
        assert_eq!(d, 0.0);
    }

    #[test]
    fn segment_box_matches_dense_sampling() {
        let mut rng = ctask_index::rng::SeededRng::new(3);
        let h = Vector3::new(0.3, 0.7, 0.2);
        for _ in 0..500 {
            let a = Vector3::new(
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            );
            let b = Vector3::new(
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            );
            let exact = segment_box_dist_sq(&a, &b, &h);
            let sampled = (0..=2000)
                .map(|i| point_box_dist_sq(&(a + (b - a) * (i as f64 / 2000.0)), &h))
                .fold(f64::INFINITY, f64::min);
            assert!(exact <= sampled + 1e-12);
            assert!(
                sampled - exact < 1e-3 * (1.0 + sampled),
                "{exact} vs {sampled}"
            );
        }
    }
}
