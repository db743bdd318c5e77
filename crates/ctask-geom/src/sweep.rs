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
//!
//! Boxes come in groups (a link's shapes) whose members are never paired with each other.
//! A group of many boxes that overlap one another would make the sweep walk every pair of
//! them only to find none listed; when some group is that large, the sweep runs on the
//! groups' bounding boxes first and then, for each pair of groups that overlap and have a
//! listed pair, pairs the members of one with the members of the other only.

use crate::collision::boxes_overlap;

/// The largest bit matrix of listed pairs kept (bytes): 8 MiB, a matrix for 8 192 boxes.
const MAX_MATRIX_BYTES: usize = 8 << 20;

/// Groups are swept first when one holds more boxes than this.
const GROUP_MIN_BOXES: usize = 16;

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
    /// The groups, when some group is large enough to sweep them first.
    groups: Option<Box<Groups>>,
}

/// Boxes by group, and the pairs of groups that have a listed pair between them.
#[derive(Clone, Debug)]
struct Groups {
    /// The group of each box.
    of: Vec<u32>,
    /// The members of group `g` are `members[starts[g]..starts[g + 1]]`.
    starts: Vec<u32>,
    /// The listed pairs of groups, swept like boxes.
    pairs: PairSweep,
}

impl PairSweep {
    /// `pairs` over boxes `0..n`; pairs of a box with itself or with a box outside `0..n` are
    /// left out. `group[i]` is the group of box `i` (a box past the end of `group` is a group
    /// of its own); groups are swept first when one is large and no listed pair lies within
    /// one group.
    pub(crate) fn grouped(n: usize, pairs: &[(u32, u32)], group: &[u32]) -> Self {
        let mut sweep = PairSweep::new(n, pairs);
        sweep.groups = Groups::new(n, pairs, group).map(Box::new);
        sweep
    }

    /// Whether the groups are swept first.
    #[cfg(test)]
    pub(crate) fn is_grouped(&self) -> bool {
        self.groups.is_some()
    }

    /// `pairs` over boxes `0..n`, without groups: see [`PairSweep::grouped`].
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
            groups: None,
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
    /// `[lo x, lo y, lo z, hi x, hi y, hi z]`), each pair once, until `visit` returns true;
    /// returns whether it did. `order` is scratch space. [`PairSweep::position`] tells where
    /// a pair is in the list.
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
        match &self.groups {
            None => self.sweep_sorted(boxes, order, axis, &mut visit),
            Some(groups) => groups.overlaps(self, boxes, order, axis, &mut visit),
        }
    }

    /// The sweep over boxes already in `order` (sorted by their low end on `axis`).
    fn sweep_sorted(
        &self,
        boxes: &[[f64; 6]],
        order: &[u32],
        axis: usize,
        visit: &mut impl FnMut(usize, usize) -> bool,
    ) -> bool {
        let mut later = order.iter().enumerate();
        later.any(|(k, &a)| self.scan(boxes, a, &order[k + 1..], axis, visit))
    }

    /// Pairs box `a` with `candidates`, sorted by their low end on `axis` and none starting
    /// before `a`, up to the first that starts past `a`'s end.
    #[inline]
    fn scan(
        &self,
        boxes: &[[f64; 6]],
        a: u32,
        candidates: &[u32],
        axis: usize,
        visit: &mut impl FnMut(usize, usize) -> bool,
    ) -> bool {
        let ba = &boxes[a as usize];
        for &b in candidates {
            let bb = &boxes[b as usize];
            // Sorted by the low end: every later box starts past this one's end.
            if !(bb[axis] <= ba[axis + 3]) {
                break;
            }
            if boxes_overlap(ba, bb) && self.is_listed(a, b) && visit(a as usize, b as usize) {
                return true;
            }
        }
        false
    }
}

impl Groups {
    /// The groups of `group` over boxes `0..n`, when one is large and no listed pair lies
    /// within a group.
    fn new(n: usize, pairs: &[(u32, u32)], group: &[u32]) -> Option<Self> {
        let mut next = group.iter().copied().max().map_or(0, |g| g as usize + 1);
        let of: Vec<u32> = (0..n)
            .map(|i| match group.get(i) {
                Some(&g) => g,
                None => {
                    next += 1;
                    (next - 1) as u32
                }
            })
            .collect();
        let count = next;
        let mut starts = vec![0u32; count + 1];
        for &g in &of {
            starts[g as usize + 1] += 1;
        }
        let largest = starts.iter().copied().max().unwrap_or(0) as usize;
        if largest <= GROUP_MIN_BOXES {
            return None;
        }
        for g in 0..count {
            starts[g + 1] += starts[g];
        }
        let mut group_pairs = Vec::new();
        for &(i, j) in pairs {
            let (i, j) = (i as usize, j as usize);
            if i == j || i >= n || j >= n {
                continue;
            }
            let (gi, gj) = (of[i], of[j]);
            if gi == gj {
                return None;
            }
            group_pairs.push((gi.min(gj), gi.max(gj)));
        }
        group_pairs.sort_unstable();
        group_pairs.dedup();
        Some(Groups {
            of,
            starts,
            pairs: PairSweep::new(count, &group_pairs),
        })
    }

    /// The sweep over the groups' boxes, then over the members of each pair of groups that
    /// overlap; `order` holds the boxes sorted by their low end on `axis`.
    fn overlaps(
        &self,
        sweep: &PairSweep,
        boxes: &[[f64; 6]],
        order: &[u32],
        axis: usize,
        visit: &mut impl FnMut(usize, usize) -> bool,
    ) -> bool {
        let count = self.starts.len() - 1;
        // Each group's members in the order of the sweep, and the box around them.
        let mut members = vec![0u32; order.len()];
        let mut fill: Vec<u32> = self.starts[..count].to_vec();
        let mut group_boxes = vec![EMPTY; count];
        for &i in order {
            let g = self.of[i as usize] as usize;
            members[fill[g] as usize] = i;
            fill[g] += 1;
            let (gb, b) = (&mut group_boxes[g], &boxes[i as usize]);
            for k in 0..3 {
                gb[k] = gb[k].min(b[k]);
                gb[k + 3] = gb[k + 3].max(b[k + 3]);
            }
        }
        let of_group = |g: usize| &members[self.starts[g] as usize..self.starts[g + 1] as usize];
        // The groups are swept on the boxes' axis (the group level has no groups itself).
        let mut group_order: Vec<u32> = (0..count as u32).collect();
        group_order.sort_unstable_by(|&g, &h| {
            group_boxes[g as usize][axis].total_cmp(&group_boxes[h as usize][axis])
        });
        self.pairs
            .sweep_sorted(&group_boxes, &group_order, axis, &mut |g, h| {
                cross(sweep, boxes, of_group(g), of_group(h), axis, visit)
            })
    }
}

/// A box no other box overlaps: the bounds of a group before its members are added.
const EMPTY: [f64; 6] = [
    f64::INFINITY,
    f64::INFINITY,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NEG_INFINITY,
    f64::NEG_INFINITY,
];

/// Every listed overlapping pair of a box of `a` with a box of `b`, both sorted by their low
/// end on `axis`: a pair is found from the box that starts first (from `a` on a tie).
fn cross(
    sweep: &PairSweep,
    boxes: &[[f64; 6]],
    a: &[u32],
    b: &[u32],
    axis: usize,
    visit: &mut impl FnMut(usize, usize) -> bool,
) -> bool {
    let lo = |i: u32| boxes[i as usize][axis];
    let mut half = |first: &[u32], second: &[u32], tie: bool| {
        first.iter().any(|&i| {
            // Partners start at or after this box (strictly after on the side that loses ties).
            let start = lo(i);
            let from =
                second.partition_point(|&j| if tie { lo(j) < start } else { lo(j) <= start });
            sweep.scan(boxes, i, &second[from..], axis, visit)
        })
    };
    half(a, b, true) || half(b, a, false)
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
    use ctask_index::rng::SeededRng;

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
            let mut want = brute_force(&boxes, &pairs);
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

    /// Every listed pair whose boxes overlap, as positions in the list, sorted.
    fn brute_force(boxes: &[[f64; 6]], pairs: &[(u32, u32)]) -> Vec<u32> {
        let n = boxes.len();
        pairs
            .iter()
            .enumerate()
            .filter(|&(_, &(i, j))| {
                i != j
                    && (i as usize) < n
                    && (j as usize) < n
                    && overlap(&boxes[i as usize], &boxes[j as usize])
            })
            .map(|(k, _)| k as u32)
            .collect()
    }

    #[test]
    fn grouped_boxes_give_the_same_pairs_as_the_flat_sweep() {
        let mut rng = SeededRng::new(11);
        for round in 0..30 {
            // A few groups, the first of many boxes piled into one spot, the rest spread.
            let groups = 2 + round % 7;
            let mut group = Vec::new();
            let mut boxes: Vec<[f64; 6]> = Vec::new();
            for g in 0..groups {
                let members = if g == 0 {
                    40 + round * 3
                } else {
                    1 + round % 5
                };
                let centre = [rng.uniform() * 2.0, rng.uniform(), rng.uniform() * 0.5];
                for _ in 0..members {
                    let spread = if g == 0 { 0.05 } else { 0.6 };
                    let c: Vec<f64> = centre.iter().map(|x| x + spread * rng.uniform()).collect();
                    let h = 0.05 + 0.3 * rng.uniform();
                    boxes.push([c[0] - h, c[1] - h, c[2] - h, c[0] + h, c[1] + h, c[2] + h]);
                    group.push(g as u32);
                }
            }
            // Boxes past the groups' list: groups of their own (attachments).
            let extra = round % 3;
            for _ in 0..extra {
                boxes.push([0.0, 0.0, 0.0, 2.0, 1.0, 0.5]);
            }
            let n = boxes.len();
            let mut pairs = Vec::new();
            for i in 0..n as u32 {
                for j in i + 1..n as u32 {
                    let same = (i as usize) < group.len()
                        && (j as usize) < group.len()
                        && group[i as usize] == group[j as usize];
                    if !same && rng.uniform() < 0.7 {
                        pairs.push(if rng.uniform() < 0.5 { (i, j) } else { (j, i) });
                    }
                }
            }
            let sweep = PairSweep::grouped(n, &pairs, &group);
            assert!(
                sweep.groups.is_some(),
                "round {round}: the first group is large"
            );
            let mut got = Vec::new();
            sweep.overlaps(&boxes, &mut Vec::new(), |i, j| {
                got.push(sweep.position(i as u32, j as u32).expect("a listed pair"));
                false
            });
            got.sort_unstable();
            let want = brute_force(&boxes, &pairs);
            let mut unique = got.clone();
            unique.dedup();
            assert_eq!(unique.len(), got.len(), "round {round}: each pair once");
            assert_eq!(got, want, "round {round}");
            if !want.is_empty() {
                let mut seen = 0;
                assert!(sweep.overlaps(&boxes, &mut Vec::new(), |_, _| {
                    seen += 1;
                    true
                }));
                assert_eq!(seen, 1, "stops at the first pair the visitor takes");
            }
        }
    }

    #[test]
    fn a_listed_pair_within_a_group_or_small_groups_keep_the_flat_sweep() {
        let boxes: Vec<[f64; 6]> = (0..40)
            .map(|k| {
                let x = k as f64 * 0.01;
                [x, 0.0, 0.0, x + 1.0, 1.0, 1.0]
            })
            .collect();
        let group: Vec<u32> = (0..40).map(|k| (k >= 20) as u32).collect();
        // A pair inside group 0: the groups cannot be swept first.
        let pairs = vec![(0, 1), (0, 30), (25, 5)];
        let sweep = PairSweep::grouped(40, &pairs, &group);
        assert!(sweep.groups.is_none());
        let mut got = Vec::new();
        sweep.overlaps(&boxes, &mut Vec::new(), |i, j| {
            got.push(sweep.position(i as u32, j as u32).expect("listed"));
            false
        });
        got.sort_unstable();
        assert_eq!(got, vec![0, 1, 2]);
        // Groups of at most GROUP_MIN_BOXES boxes: no group level either.
        let small: Vec<u32> = (0..40).map(|k| k / GROUP_MIN_BOXES as u32).collect();
        assert!(PairSweep::grouped(40, &[(0, 39)], &small).groups.is_none());
        let large: Vec<u32> = (0..40).map(|k| (k > GROUP_MIN_BOXES) as u32).collect();
        assert!(PairSweep::grouped(40, &[(0, 39)], &large).groups.is_some());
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
