//! Sweep and prune for a listed set of box pairs: the broad phase of self-collision on robots
//! with many links.
//!
//! Walking a list of pairs costs one box test per pair, quadratic in the links: a 1 000-link
//! chain has half a million pairs, and each check would spend milliseconds on boxes far
//! apart. The sweep sorts the boxes by their low end on one axis (the axis along which the
//! boxes spread most) and pairs each box only with the boxes that start before it ends, so a
//! check costs a sort and the pairs that overlap on that axis. A pair found by the sweep
//! counts only if it is in the list: the list is kept as, for each box, the sorted boxes it
//! is paired with, and as a bit matrix where that is small enough, so that the test of a
//! candidate pair is one memory read.

/// The largest bit matrix of listed pairs kept (bytes): 8 MiB, a matrix for 8 192 boxes.
const MAX_MATRIX_BYTES: usize = 8 << 20;

/// The listed pairs, arranged for the sweep.
#[derive(Clone, Debug, Default)]
pub(crate) struct PairSweep {
    /// For box `i`, its partners (the higher index of each pair) are
    /// `partners[starts[i]..starts[i + 1]]`, sorted by index.
    starts: Vec<u32>,
    /// Each partner with the position of its pair in the list.
    partners: Vec<(u32, u32)>,
    /// Bit `lo * n + hi` is set for each listed pair, when the matrix is small enough.
    matrix: Option<Vec<u64>>,
}

impl PairSweep {
    /// `pairs` over boxes `0..n`; pairs of a box with itself or with a box outside `0..n` are
    /// left out.
    pub(crate) fn new(n: usize, pairs: &[(u32, u32)]) -> Self {
        let mut counts = vec![0u32; n + 1];
        for &(i, j) in pairs {
            let (lo, hi) = (i.min(j) as usize, i.max(j) as usize);
            if lo != hi && hi < n {
                counts[lo + 1] += 1;
            }
        }
        for k in 1..=n {
            counts[k] += counts[k - 1];
        }
        let starts = counts.clone();
        let mut fill = counts;
        let mut partners = vec![(0, 0); starts[n] as usize];
        for (k, &(i, j)) in pairs.iter().enumerate() {
            let (lo, hi) = (i.min(j) as usize, i.max(j) as usize);
            if lo != hi && hi < n {
                partners[fill[lo] as usize] = (hi as u32, k as u32);
                fill[lo] += 1;
            }
        }
        for i in 0..n {
            partners[starts[i] as usize..starts[i + 1] as usize].sort_unstable();
        }
        let matrix = n
            .checked_mul(n)
            .filter(|&bits| bits / 8 <= MAX_MATRIX_BYTES)
            .map(|bits| {
                let mut m = vec![0u64; bits.div_ceil(64)];
                for lo in 0..n {
                    for &(hi, _) in &partners[starts[lo] as usize..starts[lo + 1] as usize] {
                        let bit = lo * n + hi as usize;
                        m[bit / 64] |= 1 << (bit % 64);
                    }
                }
                m
            });
        PairSweep {
            starts,
            partners,
            matrix,
        }
    }

    /// Whether the pair `(i, j)` is listed.
    #[inline]
    fn is_listed(&self, i: u32, j: u32) -> bool {
        match &self.matrix {
            Some(m) => {
                let n = self.starts.len() - 1;
                let bit = i.min(j) as usize * n + i.max(j) as usize;
                m[bit / 64] >> (bit % 64) & 1 == 1
            }
            None => self.position(i, j).is_some(),
        }
    }

    /// The position in the list of the pair `(i, j)`, if it is listed.
    #[inline]
    pub(crate) fn position(&self, i: u32, j: u32) -> Option<u32> {
        let (lo, hi) = (i.min(j) as usize, i.max(j));
        let range = self.starts[lo] as usize..self.starts[lo + 1] as usize;
        let partners = &self.partners[range];
        partners
            .binary_search_by_key(&hi, |&(p, _)| p)
            .ok()
            .map(|k| partners[k].1)
    }

    /// Calls `visit(i, j)` for every listed pair whose boxes overlap (closed boxes,
    /// `[lo x, lo y, lo z, hi x, hi y, hi z]`), in the sweep's order, until `visit` returns
    /// true; returns whether it did. `order` is scratch space. [`PairSweep::position`] tells
    /// where a pair is in the list.
    pub(crate) fn overlaps(
        &self,
        boxes: &[[f64; 6]],
        order: &mut Vec<u32>,
        mut visit: impl FnMut(usize, usize) -> bool,
    ) -> bool {
        let n = self.starts.len().saturating_sub(1).min(boxes.len());
        let axis = widest_axis(&boxes[..n]);
        order.clear();
        order.extend(0..n as u32);
        order
            .sort_unstable_by(|&a, &b| boxes[a as usize][axis].total_cmp(&boxes[b as usize][axis]));
        for (k, &a) in order.iter().enumerate() {
            let ba = &boxes[a as usize];
            for &b in &order[k + 1..] {
                let bb = &boxes[b as usize];
                // Sorted by the low end: every later box starts past this one's end.
                if !(bb[axis] <= ba[axis + 3]) {
                    break;
                }
                let overlap = ba[0] <= bb[3]
                    && bb[0] <= ba[3]
                    && ba[1] <= bb[4]
                    && bb[1] <= ba[4]
                    && ba[2] <= bb[5]
                    && bb[2] <= ba[5];
                if !overlap {
                    continue;
                }
                if self.is_listed(a, b) && visit(a as usize, b as usize) {
                    return true;
                }
            }
        }
        false
    }
}

/// The axis along which the boxes' low ends spread most.
fn widest_axis(boxes: &[[f64; 6]]) -> usize {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for b in boxes {
        for k in 0..3 {
            lo[k] = lo[k].min(b[k]);
            hi[k] = hi[k].max(b[k]);
        }
    }
    let spread = |k: usize| hi[k] - lo[k];
    let mut best = 0;
    for k in 1..3 {
        if spread(k) > spread(best) {
            best = k;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SeededRng;

    fn overlap(a: &[f64; 6], b: &[f64; 6]) -> bool {
        (0..3).all(|k| a[k] <= b[k + 3] && b[k] <= a[k + 3])
    }

    #[test]
    fn finds_exactly_the_listed_overlapping_pairs() {
        let mut rng = SeededRng::new(7);
        for round in 0..20 {
            let n = 5 + round * 7;
            let boxes: Vec<[f64; 6]> = (0..n)
                .map(|_| {
                    let c = [rng.uniform(), rng.uniform() * 0.3, rng.uniform() * 2.0];
                    let h = 0.05 + 0.1 * rng.uniform();
                    [c[0] - h, c[1] - h, c[2] - h, c[0] + h, c[1] + h, c[2] + h]
                })
                .collect();
            let mut pairs = Vec::new();
            for i in 0..n as u32 {
                for j in i + 1..n as u32 {
                    if rng.uniform() < 0.6 {
                        // Either order, as a caller may list them.
                        pairs.push(if rng.uniform() < 0.5 { (i, j) } else { (j, i) });
                    }
                }
            }
            // A pair of a box with itself and one outside the boxes are ignored.
            pairs.push((0, 0));
            pairs.push((1, n as u32 + 3));
            let mut sweep = PairSweep::new(n, &pairs);
            if round % 2 == 1 {
                // The list alone, as for robots too large for the matrix.
                sweep.matrix = None;
            }
            let mut want: Vec<u32> = pairs
                .iter()
                .enumerate()
                .filter(|&(_, &(i, j))| {
                    i != j
                        && (i as usize) < n
                        && (j as usize) < n
                        && overlap(&boxes[i as usize], &boxes[j as usize])
                })
                .map(|(k, _)| k as u32)
                .collect();
            let mut got = Vec::new();
            let mut order = Vec::new();
            let stopped = sweep.overlaps(&boxes, &mut order, |i, j| {
                let pos = sweep.position(i as u32, j as u32).expect("a listed pair");
                let (a, b) = pairs[pos as usize];
                assert_eq!((i.min(j), i.max(j)), (a.min(b) as usize, a.max(b) as usize));
                got.push(pos);
                false
            });
            assert!(!stopped);
            want.sort_unstable();
            got.sort_unstable();
            assert_eq!(got, want, "round {round}");
            if !want.is_empty() {
                let mut seen = 0;
                assert!(sweep.overlaps(&boxes, &mut order, |_, _| {
                    seen += 1;
                    true
                }));
                assert_eq!(seen, 1, "stops at the first pair the visitor takes");
            }
        }
    }

    #[test]
    fn touching_boxes_overlap_and_the_axis_follows_the_spread() {
        // Unit boxes along z, each touching the next: the sweep runs on z.
        let boxes: Vec<[f64; 6]> = (0..4)
            .map(|k| {
                let z = k as f64;
                [0.0, 0.0, z, 1.0, 1.0, z + 1.0]
            })
            .collect();
        assert_eq!(widest_axis(&boxes), 2);
        let pairs = [(0, 1), (0, 2), (1, 3), (2, 3)];
        let sweep = PairSweep::new(4, &pairs);
        let mut got = Vec::new();
        sweep.overlaps(&boxes, &mut Vec::new(), |i, j| {
            got.push(sweep.position(i as u32, j as u32).expect("listed"));
            false
        });
        got.sort_unstable();
        assert_eq!(got, vec![0, 3]);
    }
}
