//! Nearest neighbours: an incremental bucket kd-tree over the coordinates that admit a
//! distance lower bound (non-wrapping ones), with the space's own metric at the leaves. Points
//! live in the caller's flat state array; the tree stores their ids.
//!
//! Splits happen when a bucket overflows, at the median of the coordinate with the widest
//! weighted spread, so the tree adapts to where a planner's states actually are.

use crate::space::StateSpace;

const BUCKET: usize = 16;

#[derive(Clone, Debug)]
enum Node {
    Leaf(Vec<u32>),
    Split {
        axis: usize,
        /// The lower-bound weight of `axis`, kept here so a query needs no lookup.
        weight: f64,
        value: f64,
        left: u32,
        right: u32,
    },
}

#[derive(Clone, Debug)]
pub struct KdTree {
    dim: usize,
    /// The coordinates the tree may split on, with their lower-bound weights.
    axes: Vec<(usize, f64)>,
    nodes: Vec<Node>,
    len: usize,
}

impl KdTree {
    pub fn new<S: StateSpace>(space: &S) -> Self {
        let axes = (0..space.dim())
            .filter_map(|k| space.axis_weight(k).map(|w| (k, w)))
            .collect();
        KdTree {
            dim: space.dim(),
            axes,
            nodes: vec![Node::Leaf(Vec::new())],
            len: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn clear(&mut self) {
        self.nodes.clear();
        self.nodes.push(Node::Leaf(Vec::new()));
        self.len = 0;
    }

    #[inline]
    fn coord(&self, states: &[f64], id: u32, k: usize) -> f64 {
        states[id as usize * self.dim + k]
    }

    /// Adds point `id` (its state is `states[id * dim ..]`).
    pub fn insert(&mut self, states: &[f64], id: u32) {
        self.len += 1;
        let mut n = 0usize;
        loop {
            match &self.nodes[n] {
                Node::Split {
                    axis,
                    value,
                    left,
                    right,
                    ..
                } => {
                    n = if self.coord(states, id, *axis) <= *value {
                        *left as usize
                    } else {
                        *right as usize
                    };
                }
                Node::Leaf(_) => break,
            }
        }
        let Node::Leaf(items) = &mut self.nodes[n] else {
            unreachable!("the descent stops at a leaf");
        };
        items.push(id);
        let len = items.len();
        // Retry splitting an unsplittable bucket (all points equal) only now and then.
        if len > BUCKET && len % BUCKET == 1 {
            self.split(states, n);
        }
    }

    fn split(&mut self, states: &[f64], n: usize) {
        let Node::Leaf(items) = &self.nodes[n] else {
            return;
        };
        let mut best: Option<(usize, f64)> = None;
        for &(k, w) in &self.axes {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &i in items {
                let v = self.coord(states, i, k);
                lo = lo.min(v);
                hi = hi.max(v);
            }
            let spread = w * (hi - lo);
            if spread > 0.0 && best.is_none_or(|(_, s)| spread > s) {
                best = Some((k, spread));
            }
        }
        let Some((axis, _)) = best else {
            return;
        };
        let weight = self.axes.iter().find(|a| a.0 == axis).map_or(0.0, |a| a.1);
        let mut vals: Vec<f64> = items.iter().map(|&i| self.coord(states, i, axis)).collect();
        let mid = vals.len() / 2;
        vals.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
        let mut value = vals[mid];
        let (mut left, mut right): (Vec<u32>, Vec<u32>) = items
            .iter()
            .partition(|&&i| self.coord(states, i, axis) <= value);
        if right.is_empty() || left.is_empty() {
            // Many equal values at the median: split halfway between the extremes instead,
            // which leaves both sides non-empty because the spread is positive.
            let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            value = 0.5 * (lo + hi);
            (left, right) = items
                .iter()
                .partition(|&&i| self.coord(states, i, axis) <= value);
        }
        let l = self.nodes.len() as u32;
        self.nodes.push(Node::Leaf(left));
        self.nodes.push(Node::Leaf(right));
        self.nodes[n] = Node::Split {
            axis,
            weight,
            value,
            left: l,
            right: l + 1,
        };
    }

    /// The nearest point to `q` and its distance.
    pub fn nearest<S: StateSpace>(
        &self,
        space: &S,
        states: &[f64],
        q: &[f64],
    ) -> Option<(u32, f64)> {
        let mut best = (f64::INFINITY, u32::MAX);
        self.search(0, space, states, q, &mut best);
        (best.1 != u32::MAX).then_some((best.1, best.0))
    }

    fn search<S: StateSpace, K: Keep>(
        &self,
        n: usize,
        space: &S,
        states: &[f64],
        q: &[f64],
        keep: &mut K,
    ) {
        match &self.nodes[n] {
            Node::Leaf(items) => {
                for &i in items {
                    let s = &states[i as usize * self.dim..(i as usize + 1) * self.dim];
                    keep.offer(space.distance(q, s), i);
                }
            }
            Node::Split {
                axis,
                weight,
                value,
                left,
                right,
            } => {
                let diff = q[*axis] - value;
                let (near, far) = if diff <= 0.0 {
                    (*left, *right)
                } else {
                    (*right, *left)
                };
                self.search(near as usize, space, states, q, keep);
                if weight * diff.abs() < keep.bound() {
                    self.search(far as usize, space, states, q, keep);
                }
            }
        }
    }

    /// The `k` nearest points to `q`, nearest first, into `out` (cleared first).
    pub fn k_nearest<S: StateSpace>(
        &self,
        space: &S,
        states: &[f64],
        q: &[f64],
        k: usize,
        out: &mut Vec<(f64, u32)>,
    ) {
        out.clear();
        if k > 0 {
            self.search(0, space, states, q, &mut KNearest { k, out });
        }
    }
}

/// What a search keeps of the points it meets: the distance a point or a subtree must beat to
/// matter, and each point met with its distance.
trait Keep {
    fn bound(&self) -> f64;
    fn offer(&mut self, d: f64, i: u32);
}

/// The nearest point met: its distance and id.
impl Keep for (f64, u32) {
    fn bound(&self) -> f64 {
        self.0
    }

    fn offer(&mut self, d: f64, i: u32) {
        if d < self.0 {
            *self = (d, i);
        }
    }
}

/// The `k` nearest points met, nearest first.
struct KNearest<'a> {
    k: usize,
    out: &'a mut Vec<(f64, u32)>,
}

impl Keep for KNearest<'_> {
    fn bound(&self) -> f64 {
        if self.out.len() < self.k {
            f64::INFINITY
        } else {
            self.out[self.out.len() - 1].0
        }
    }

    fn offer(&mut self, d: f64, i: u32) {
        if d < self.bound() {
            let pos = self.out.partition_point(|e| e.0 <= d);
            self.out.insert(pos, (d, i));
            self.out.truncate(self.k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint_space::JointSpace;
    use crate::se2_space::Se2Space;
    use ctask_index::rng::SeededRng;

    fn brute<S: StateSpace>(space: &S, states: &[f64], q: &[f64]) -> (u32, f64) {
        let d = space.dim();
        (0..states.len() / d)
            .map(|i| (i as u32, space.distance(q, &states[i * d..(i + 1) * d])))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("non-empty")
    }

    fn check<S: StateSpace>(space: &S, n: usize, seed: u64) {
        let mut rng = SeededRng::new(seed);
        let d = space.dim();
        let mut states = Vec::new();
        let mut tree = KdTree::new(space);
        let mut s = vec![0.0; d];
        for i in 0..n {
            space.sample_uniform(&mut rng, &mut s);
            // Clustered points and exact duplicates stress the split rules.
            if i % 7 == 0 && i > 0 {
                let j = rng.below(i);
                s.copy_from_slice(&states[j * d..(j + 1) * d]);
            }
            states.extend_from_slice(&s);
            tree.insert(&states, i as u32);
        }
        let mut out = Vec::new();
        for _ in 0..200 {
            space.sample_uniform(&mut rng, &mut s);
            let (_, bd) = brute(space, &states, &s);
            let (_, td) = tree.nearest(space, &states, &s).expect("non-empty");
            assert_eq!(bd, td);
            tree.k_nearest(space, &states, &s, 5, &mut out);
            let mut all: Vec<f64> = (0..n)
                .map(|i| space.distance(&s, &states[i * d..(i + 1) * d]))
                .collect();
            all.sort_by(|a, b| a.total_cmp(b));
            let got: Vec<f64> = out.iter().map(|e| e.0).collect();
            assert_eq!(got, all[..5].to_vec());
        }
    }

    #[test]
    fn matches_brute_force_in_joint_space() {
        let space = JointSpace::new(&[[-3.0, 3.0]; 7], 0.01).expect("valid");
        check(&space, 3000, 1);
    }

    #[test]
    fn matches_brute_force_in_se2_with_wrapping_heading() {
        let space = Se2Space::new([0.0, 4.0], [0.0, 4.0], 0.01, 0.05).expect("valid");
        check(&space, 3000, 2);
    }

    #[test]
    fn all_wrapping_space_falls_back_to_one_bucket() {
        let space = JointSpace::with_wraps(&[[-3.2, 3.2]; 2], &[true, true], 0.01).expect("valid");
        check(&space, 300, 3);
    }
}
