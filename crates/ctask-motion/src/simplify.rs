//! Path simplification: drop vertices that can be skipped, shortcut between random points of
//! the path, and cut corners by pulling each vertex towards its neighbours, repeated while the
//! path keeps getting shorter. Every new edge is checked with the motion validator, so the
//! result is valid at the same resolution as the planner's edges.

use crate::space::StateSpace;
use crate::space_info::SpaceInfo;
use ctask_index::rng::SeededRng;

#[derive(Clone, Debug)]
pub struct SimplifyConfig {
    /// Rounds of (vertex reduction, shortcutting, smoothing) at most.
    pub max_rounds: usize,
    /// Random shortcut attempts per round, per path vertex.
    pub shortcuts_per_vertex: usize,
    /// Smoothing sweeps per round.
    pub smoothing_sweeps: usize,
    /// Stop when a round shortens the path by less than this fraction.
    pub min_improvement: f64,
}

impl Default for SimplifyConfig {
    fn default() -> Self {
        SimplifyConfig {
            max_rounds: 8,
            shortcuts_per_vertex: 8,
            smoothing_sweeps: 3,
            min_improvement: 1e-3,
        }
    }
}

pub fn path_length<S: StateSpace>(space: &S, path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// Greedy vertex reduction: from each kept vertex, jump to the farthest later vertex that a
/// valid straight edge reaches.
fn reduce_vertices<S: StateSpace>(si: &mut SpaceInfo<'_, S>, path: &mut Vec<Vec<f64>>) {
    if path.len() < 3 {
        return;
    }
    let mut out = vec![path[0].clone()];
    let mut i = 0;
    while i < path.len() - 1 {
        let mut next = i + 1;
        let mut j = path.len() - 1;
        while j > i + 1 {
            if si.check_motion_to_valid(&path[i], &path[j]) {
                next = j;
                break;
            }
            j -= 1;
        }
        out.push(path[next].clone());
        i = next;
    }
    *path = out;
}

/// The point a distance `s` along the path: its segment index and the state.
fn point_at<S: StateSpace>(
    space: &S,
    path: &[Vec<f64>],
    cum: &[f64],
    s: f64,
    out: &mut [f64],
) -> usize {
    let seg = cum
        .partition_point(|&c| c <= s)
        .saturating_sub(1)
        .min(path.len() - 2);
    let len = cum[seg + 1] - cum[seg];
    let t = if len > 0.0 {
        ((s - cum[seg]) / len).clamp(0.0, 1.0)
    } else {
        0.0
    };
    space.interpolate(&path[seg], &path[seg + 1], t, out);
    seg
}

/// Random shortcuts between points on two different segments: the two new points and the
/// three edges through them are all checked.
fn shortcut<S: StateSpace>(
    si: &mut SpaceInfo<'_, S>,
    path: &mut Vec<Vec<f64>>,
    attempts: usize,
    rng: &mut SeededRng,
) {
    let dim = si.space.dim();
    let mut a = vec![0.0; dim];
    let mut b = vec![0.0; dim];
    for _ in 0..attempts {
        if path.len() < 3 {
            return;
        }
        let mut cum = Vec::with_capacity(path.len());
        cum.push(0.0);
        for w in path.windows(2) {
            let last = *cum.last().expect("non-empty");
            cum.push(last + si.space.distance(&w[0], &w[1]));
        }
        let total = *cum.last().expect("non-empty");
        if total <= 0.0 {
            return;
        }
        let (mut s1, mut s2) = (rng.uniform() * total, rng.uniform() * total);
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let i = point_at(si.space, path, &cum, s1, &mut a);
        let j = point_at(si.space, path, &cum, s2, &mut b);
        if j <= i {
            continue;
        }
        // Old length between the two points versus the new straight edge.
        let old = (cum[i + 1] - s1) + (cum[j] - cum[i + 1]) + (s2 - cum[j]);
        let new = si.space.distance(&a, &b);
        if new >= old - 1e-12 {
            continue;
        }
        if !si.is_valid(&a)
            || !si.check_motion_to_valid(&path[i], &a)
            || !si.check_motion(&a, &b)
            || !si.check_motion_to_valid(&b, &path[j + 1])
        {
            continue;
        }
        let mut next = Vec::with_capacity(path.len());
        next.extend_from_slice(&path[..=i]);
        next.push(a.clone());
        next.push(b.clone());
        next.extend_from_slice(&path[j + 1..]);
        *path = next;
    }
}

/// Corner cutting: each interior vertex moves to the midpoint of its two edge midpoints when
/// that is shorter and both new edges are valid. Edges are subdivided first so corners can be
/// rounded finely; vertex reduction afterwards removes what turned out collinear.
fn smooth<S: StateSpace>(si: &mut SpaceInfo<'_, S>, path: &mut Vec<Vec<f64>>, sweeps: usize) {
    let dim = si.space.dim();
    let mut m1 = vec![0.0; dim];
    let mut m2 = vec![0.0; dim];
    let mut c = vec![0.0; dim];
    for _ in 0..sweeps {
        if path.len() < 3 {
            return;
        }
        // Split every edge at its midpoint where both halves pass the motion check on their
        // own (a half of a valid edge is checked at different states, so it needs its own
        // check to be valid at the same resolution).
        let mut sub = Vec::with_capacity(2 * path.len());
        for w in path.windows(2) {
            sub.push(w[0].clone());
            si.space.interpolate(&w[0], &w[1], 0.5, &mut m1);
            if si.check_motion(&w[0], &m1) && si.check_motion_to_valid(&m1, &w[1]) {
                sub.push(m1.clone());
            }
        }
        sub.push(path.last().expect("non-empty").clone());
        for i in 1..sub.len() - 1 {
            si.space.interpolate(&sub[i - 1], &sub[i], 0.5, &mut m1);
            si.space.interpolate(&sub[i], &sub[i + 1], 0.5, &mut m2);
            si.space.interpolate(&m1, &m2, 0.5, &mut c);
            let before =
                si.space.distance(&sub[i - 1], &sub[i]) + si.space.distance(&sub[i], &sub[i + 1]);
            let after = si.space.distance(&sub[i - 1], &c) + si.space.distance(&c, &sub[i + 1]);
            if after < before - 1e-12
                && si.check_motion(&sub[i - 1], &c)
                && si.check_motion_to_valid(&c, &sub[i + 1])
            {
                sub[i].copy_from_slice(&c);
            }
        }
        *path = sub;
    }
}

/// Drops consecutive duplicates (zero-length edges).
fn dedup<S: StateSpace>(space: &S, path: &mut Vec<Vec<f64>>) {
    path.dedup_by(|b, a| space.distance(a, b) == 0.0);
}

/// Shortens a valid path in place. The endpoints never move.
pub fn simplify<S: StateSpace>(
    si: &mut SpaceInfo<'_, S>,
    path: &mut Vec<Vec<f64>>,
    cfg: &SimplifyConfig,
    rng: &mut SeededRng,
) {
    dedup(si.space, path);
    let mut len = path_length(si.space, path);
    for _ in 0..cfg.max_rounds {
        if si.expired() {
            // Past the space's deadline no change can pass a check.
            break;
        }
        reduce_vertices(si, path);
        let attempts = cfg.shortcuts_per_vertex * path.len().max(4);
        shortcut(si, path, attempts, rng);
        smooth(si, path, cfg.smoothing_sweeps);
        reduce_vertices(si, path);
        dedup(si.space, path);
        let now = path_length(si.space, path);
        let gained = len - now;
        len = now;
        if gained <= cfg.min_improvement * now {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint_space::JointSpace;
    use crate::validity::FnChecker;

    #[test]
    fn straightens_a_zigzag_around_an_obstacle() {
        // A square obstacle [0.4, 0.6]^2 between (0, 0.5) and (1, 0.5).
        let space = JointSpace::new(&[[0.0, 1.0], [0.0, 1.0]], 0.005).expect("valid");
        let blocked = |s: &[f64]| (0.4..=0.6).contains(&s[0]) && (0.4..=0.6).contains(&s[1]);
        let mut c = FnChecker(|s: &[f64]| !blocked(s));
        let mut si = SpaceInfo::new(&space, &mut c);
        // A zigzag over the top of the obstacle.
        let mut path = vec![
            vec![0.0, 0.5],
            vec![0.1, 0.9],
            vec![0.3, 0.7],
            vec![0.5, 0.95],
            vec![0.7, 0.7],
            vec![0.9, 0.9],
            vec![1.0, 0.5],
        ];
        assert!(si.path_valid(&path));
        let before = path_length(&space, &path);
        simplify(
            &mut si,
            &mut path,
            &SimplifyConfig::default(),
            &mut SeededRng::new(1),
        );
        let after = path_length(&space, &path);
        assert!(si.path_valid(&path));
        assert_eq!(path.first(), Some(&vec![0.0, 0.5]));
        assert_eq!(path.last(), Some(&vec![1.0, 0.5]));
        // The shortest way over the top touches both upper corners:
        // 2 sqrt(0.4^2 + 0.1^2) + 0.2 = 1.0246.
        assert!(after < 1.1, "{before} -> {after}");
        assert!(after >= 1.024);
    }
}
