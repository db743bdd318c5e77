//! A fixed set of axis-aligned boxes, asked which of them overlap a query box: a scan for a
//! few boxes, a bounding volume hierarchy (parry's) for more, so that a query costs about
//! the logarithm of the boxes plus the answers.

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};

/// Sets of at most this many boxes are scanned.
const SCAN_MAX: usize = 16;

/// Boxes as `[lo x, lo y, lo z, hi x, hi y, hi z]`, closed: touching counts as overlapping.
#[derive(Clone, Debug)]
pub struct BoxTree {
    boxes: Vec<[f64; 6]>,
    bvh: Option<Bvh>,
}

fn aabb(b: &[f64; 6]) -> Aabb {
    Aabb::new(Vector::new(b[0], b[1], b[2]), Vector::new(b[3], b[4], b[5]))
}

fn overlap(a: &[f64; 6], b: &[f64; 6]) -> bool {
    (0..3).all(|k| a[k] <= b[k + 3] && b[k] <= a[k + 3])
}

impl BoxTree {
    pub fn new(boxes: Vec<[f64; 6]>) -> Self {
        let bvh = (boxes.len() > SCAN_MAX).then(|| {
            let leaves: Vec<Aabb> = boxes.iter().map(aabb).collect();
            Bvh::from_leaves(BvhBuildStrategy::default(), &leaves)
        });
        BoxTree { boxes, bvh }
    }

    /// The indices of the boxes that overlap `q`, in increasing order.
    pub fn overlapping(&self, q: &[f64; 6]) -> Vec<usize> {
        let mut out: Vec<usize> = match &self.bvh {
            None => (0..self.boxes.len()).collect(),
            Some(bvh) => bvh.intersect_aabb(&aabb(q)).map(|i| i as usize).collect(),
        };
        // The tree's boxes may be a rounding wider than the boxes: the exact test decides.
        out.retain(|&i| overlap(&self.boxes[i], q));
        out.sort_unstable();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ctask_index::rng::SeededRng;

    #[test]
    fn the_tree_answers_as_a_scan_does() {
        let mut rng = SeededRng::new(3);
        for n in [0, 1, 5, 16, 17, 200, 2000] {
            let boxes: Vec<[f64; 6]> = (0..n)
                .map(|_| {
                    let c = [
                        rng.range(0.0, 10.0),
                        rng.range(0.0, 10.0),
                        rng.range(0.0, 1.0),
                    ];
                    let h = [
                        rng.range(0.0, 0.5),
                        rng.range(0.0, 0.5),
                        rng.range(0.0, 0.05),
                    ];
                    [
                        c[0] - h[0],
                        c[1] - h[1],
                        c[2] - h[2],
                        c[0] + h[0],
                        c[1] + h[1],
                        c[2] + h[2],
                    ]
                })
                .collect();
            let tree = BoxTree::new(boxes.clone());
            for _ in 0..200 {
                let p = [
                    rng.range(0.0, 10.0),
                    rng.range(0.0, 10.0),
                    rng.range(0.0, 1.0),
                ];
                let q = [p[0], p[1], p[2], p[0], p[1], p[2]];
                let want: Vec<usize> = (0..n).filter(|&i| overlap(&boxes[i], &q)).collect();
                assert_eq!(tree.overlapping(&q), want, "{n} boxes");
            }
            // A box that only touches another's face overlaps it.
            if let Some(b) = boxes.first() {
                let q = [b[3], b[1], b[2], b[3] + 1.0, b[4], b[5]];
                assert!(tree.overlapping(&q).contains(&0));
            }
        }
    }
}
