//! A layered drawing of a directed graph (after Sugiyama, Tagawa and Toda): every node gets
//! a layer one below its deepest parent, the order within each layer is improved by
//! barycentre sweeps that keep whichever order crosses fewest edges, and each node is
//! placed over the middle of its children without overlapping its left neighbour. The
//! hierarchy of `ctask graph` and the trajectory tree are trees, for which the first order
//! (depth-first) already has no crossing; the sweeps matter for graphs with shared children.
//! Edges that skip layers get no bend points; both of ctask's graphs have none.

/// Where each node goes: its layer (0 at the top) and the x of its centre (from 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub layer: Vec<usize>,
    pub x: Vec<f64>,
    /// The number of layers.
    pub layers: usize,
    /// The width of the whole drawing.
    pub width: f64,
}

/// How many balancing passes, each down and up, the x coordinates get.
const BALANCE: usize = 3;

/// How many barycentre sweeps, each down and up, the ordering gets.
const SWEEPS: usize = 4;

/// Lays out `n` nodes joined by `edges` (parent, child), node `i` being `width[i]` wide,
/// with at least `gap` between neighbours of a layer. Edges out of range are ignored; a
/// cycle is broken at its lowest-numbered node.
pub fn layered(n: usize, edges: &[(usize, usize)], width: &[f64], gap: f64) -> Layout {
    let edges: Vec<(usize, usize)> = edges
        .iter()
        .copied()
        .filter(|&(a, b)| a < n && b < n && a != b)
        .collect();
    let mut children = vec![Vec::new(); n];
    let mut parents = vec![Vec::new(); n];
    for &(a, b) in &edges {
        children[a].push(b);
        parents[b].push(a);
    }
    let layer = layers(n, &children, &parents);
    let layers = layer.iter().max().map_or(0, |m| m + 1);
    let mut order = first_order(n, &children, &parents, &layer, layers);
    let mut best = (crossings(&order, &layer, &edges), order.clone());
    for _ in 0..SWEEPS {
        sweep(&mut order, &parents, &layer, true);
        sweep(&mut order, &children, &layer, false);
        let c = crossings(&order, &layer, &edges);
        if c < best.0 {
            best = (c, order.clone());
        }
    }
    let order = best.1;
    let mut x = place(&order, &children, width, gap);
    for _ in 0..BALANCE {
        balance(&order, &parents, width, gap, &mut x);
        balance_up(&order, &children, width, gap, &mut x);
    }
    let left = (0..n)
        .map(|i| x[i] - width[i] / 2.0)
        .fold(f64::INFINITY, f64::min);
    let left = if left.is_finite() { left } else { 0.0 };
    let x: Vec<f64> = x.iter().map(|v| v - left).collect();
    let total = (0..n).map(|i| x[i] + width[i] / 2.0).fold(0.0, f64::max);
    Layout {
        layer,
        x,
        layers,
        width: total,
    }
}

/// Longest-path layering in topological order (Kahn's algorithm); when only nodes on a
/// cycle are left, the lowest-numbered one is taken as if its remaining parents were not
/// there.
fn layers(n: usize, children: &[Vec<usize>], parents: &[Vec<usize>]) -> Vec<usize> {
    let mut missing: Vec<usize> = parents.iter().map(Vec::len).collect();
    let mut layer = vec![0usize; n];
    let mut done = vec![false; n];
    let mut queue: std::collections::VecDeque<usize> =
        (0..n).filter(|&i| missing[i] == 0).collect();
    let mut next_forced = 0;
    let mut finished = 0;
    while finished < n {
        let v = match queue.pop_front() {
            Some(v) => v,
            None => {
                while done[next_forced] {
                    next_forced += 1;
                }
                next_forced
            }
        };
        if done[v] {
            continue;
        }
        done[v] = true;
        finished += 1;
        layer[v] = parents[v]
            .iter()
            .filter(|&&p| done[p])
            .map(|&p| layer[p] + 1)
            .max()
            .unwrap_or(0);
        for &c in &children[v] {
            missing[c] = missing[c].saturating_sub(1);
            if missing[c] == 0 && !done[c] {
                queue.push_back(c);
            }
        }
    }
    layer
}

/// Each layer's nodes in depth-first order from the roots, children in edge order: a tree
/// drawn this way has no crossing.
fn first_order(
    n: usize,
    children: &[Vec<usize>],
    parents: &[Vec<usize>],
    layer: &[usize],
    layers: usize,
) -> Vec<Vec<usize>> {
    let mut order = vec![Vec::new(); layers];
    let mut seen = vec![false; n];
    let roots = (0..n).filter(|&i| parents[i].is_empty()).chain(0..n);
    for r in roots {
        if seen[r] {
            continue;
        }
        let mut stack = vec![r];
        while let Some(v) = stack.pop() {
            if seen[v] {
                continue;
            }
            seen[v] = true;
            order[layer[v]].push(v);
            stack.extend(children[v].iter().rev().filter(|&&c| !seen[c]));
        }
    }
    order
}

/// One barycentre sweep: each layer (from the top when `down`, else from the bottom) is
/// sorted by the mean position of its neighbours in the layer before; a node without such
/// neighbours keeps its place. The sort is stable, so ties keep their order.
fn sweep(order: &mut [Vec<usize>], neighbours: &[Vec<usize>], layer: &[usize], down: bool) {
    let n = neighbours.len();
    let mut pos = vec![0.0f64; n];
    let layers: Vec<usize> = if down {
        (0..order.len()).collect()
    } else {
        (0..order.len()).rev().collect()
    };
    for (k, &l) in layers.iter().enumerate() {
        if k > 0 {
            let prev = layers[k - 1];
            let keys: Vec<(f64, usize)> = order[l]
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let near: Vec<f64> = neighbours[v]
                        .iter()
                        .filter(|&&u| layer[u] == prev)
                        .map(|&u| pos[u])
                        .collect();
                    let key = if near.is_empty() {
                        i as f64
                    } else {
                        near.iter().sum::<f64>() / near.len() as f64
                    };
                    (key, v)
                })
                .collect();
            let mut keys = keys;
            keys.sort_by(|a, b| a.0.total_cmp(&b.0));
            order[l] = keys.into_iter().map(|(_, v)| v).collect();
        }
        for (i, &v) in order[l].iter().enumerate() {
            pos[v] = i as f64;
        }
    }
}

/// Edge crossings between adjacent layers: the inversions among the edges' lower ends once
/// they are sorted by their upper ends, counted with a Fenwick tree.
pub fn crossings(order: &[Vec<usize>], layer: &[usize], edges: &[(usize, usize)]) -> u64 {
    let n = layer.len();
    let mut pos = vec![0usize; n];
    for l in order {
        for (i, &v) in l.iter().enumerate() {
            pos[v] = i;
        }
    }
    let mut by_layer: Vec<Vec<(usize, usize)>> = vec![Vec::new(); order.len()];
    for &(a, b) in edges {
        let (a, b) = if layer[a] < layer[b] { (a, b) } else { (b, a) };
        if layer[b] == layer[a] + 1 {
            by_layer[layer[a]].push((pos[a], pos[b]));
        }
    }
    let mut total = 0u64;
    for (l, mut es) in by_layer.into_iter().enumerate() {
        let Some(below) = order.get(l + 1) else {
            continue;
        };
        es.sort_unstable();
        let mut tree = vec![0u64; below.len() + 1];
        for (seen, &(_, b)) in es.iter().enumerate() {
            // Edges seen so far whose lower end is right of b cross this one.
            let mut i = b + 1;
            let mut not_right = 0;
            while i > 0 {
                not_right += tree[i];
                i &= i - 1;
            }
            total += seen as u64 - not_right;
            let mut i = b + 1;
            while i < tree.len() {
                tree[i] += 1;
                i += i & i.wrapping_neg();
            }
        }
    }
    total
}

/// x coordinates from the bottom layer up: a node sits over the mean of its children's
/// centres, pushed right where it would overlap its left neighbour.
fn place(order: &[Vec<usize>], children: &[Vec<usize>], width: &[f64], gap: f64) -> Vec<f64> {
    let n = width.len();
    let mut x = vec![0.0f64; n];
    let mut placed = vec![false; n];
    for l in order.iter().rev() {
        let mut right = f64::NEG_INFINITY;
        for &v in l {
            let least = if right.is_finite() {
                right + gap + width[v] / 2.0
            } else {
                width[v] / 2.0
            };
            let below: Vec<f64> = children[v]
                .iter()
                .filter(|&&c| placed[c])
                .map(|&c| x[c])
                .collect();
            let want = if below.is_empty() {
                least
            } else {
                (below.iter().sum::<f64>() / below.len() as f64).max(least)
            };
            x[v] = want;
            placed[v] = true;
            right = want + width[v] / 2.0;
        }
    }
    x
}

/// Moves each node towards the mean x of its `neighbours` (parents on the way down,
/// children on the way up) as far as its neighbours in the layer leave room: first every
/// node that wants to go right, from the right end, then every one that wants to go left,
/// from the left end, so that no move is blocked by a node that is about to move away.
fn shift(
    order: &[Vec<usize>],
    neighbours: &[Vec<usize>],
    width: &[f64],
    gap: f64,
    x: &mut [f64],
    l: usize,
) {
    let row = &order[l];
    let want: Vec<Option<f64>> = row
        .iter()
        .map(|&v| {
            let near = &neighbours[v];
            (!near.is_empty()).then(|| near.iter().map(|&u| x[u]).sum::<f64>() / near.len() as f64)
        })
        .collect();
    for i in (0..row.len()).rev() {
        let v = row[i];
        if let Some(w) = want[i].filter(|&w| w > x[v]) {
            let limit = row.get(i + 1).map_or(f64::INFINITY, |&r| {
                x[r] - width[r] / 2.0 - gap - width[v] / 2.0
            });
            x[v] = w.min(limit).max(x[v]);
        }
    }
    for i in 0..row.len() {
        let v = row[i];
        if let Some(w) = want[i].filter(|&w| w < x[v]) {
            let limit = i.checked_sub(1).map_or(f64::NEG_INFINITY, |k| {
                let r = row[k];
                x[r] + width[r] / 2.0 + gap + width[v] / 2.0
            });
            x[v] = w.max(limit).min(x[v]);
        }
    }
}

fn balance(order: &[Vec<usize>], parents: &[Vec<usize>], width: &[f64], gap: f64, x: &mut [f64]) {
    for l in 1..order.len() {
        shift(order, parents, width, gap, x, l);
    }
}

fn balance_up(
    order: &[Vec<usize>],
    children: &[Vec<usize>],
    width: &[f64],
    gap: f64,
    x: &mut [f64],
) {
    for l in (0..order.len().saturating_sub(1)).rev() {
        shift(order, children, width, gap, x, l);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tree_gets_layers_by_depth_and_parents_over_their_children() {
        // 0 → 1, 2; 1 → 3, 4.
        let edges = [(0, 1), (0, 2), (1, 3), (1, 4)];
        let l = layered(5, &edges, &[1.0; 5], 1.0);
        assert_eq!(l.layer, vec![0, 1, 1, 2, 2]);
        assert_eq!(l.layers, 3);
        assert!((l.x[1] - (l.x[3] + l.x[4]) / 2.0).abs() < 1e-12);
        assert!(l.x[3] < l.x[4]);
        assert!(l.x[1] < l.x[2]);
    }

    #[test]
    fn a_lone_child_sits_under_its_parent_when_there_is_room() {
        // 0 → 1, 2, 3; 1 → 4 (narrow), 3 → 5 (narrow): 5 belongs under 3, far right.
        let edges = [(0, 1), (0, 2), (0, 3), (1, 4), (3, 5)];
        let l = layered(6, &edges, &[4.0, 4.0, 4.0, 4.0, 1.0, 1.0], 1.0);
        assert!((l.x[5] - l.x[3]).abs() < 1e-9, "{:?}", l.x);
        assert!((l.x[4] - l.x[1]).abs() < 1e-9, "{:?}", l.x);
    }

    #[test]
    fn nodes_of_a_layer_never_overlap() {
        let edges: Vec<(usize, usize)> = (1..30).map(|i| ((i - 1) / 3, i)).collect();
        let w: Vec<f64> = (0..30).map(|i| 1.0 + (i % 4) as f64).collect();
        let l = layered(30, &edges, &w, 0.5);
        for a in 0..30 {
            for b in 0..30 {
                if a != b && l.layer[a] == l.layer[b] {
                    let apart = (l.x[a] - l.x[b]).abs();
                    assert!(apart + 1e-9 >= (w[a] + w[b]) / 2.0 + 0.5, "{a} {b}");
                }
            }
        }
    }

    #[test]
    fn crossings_are_counted_and_the_sweeps_remove_them() {
        // Two parents, two children, wired across: 0 → 3, 1 → 2.
        let layer = vec![0, 0, 1, 1];
        let edges = [(0, 3), (1, 2)];
        assert_eq!(crossings(&[vec![0, 1], vec![2, 3]], &layer, &edges), 1);
        assert_eq!(crossings(&[vec![0, 1], vec![3, 2]], &layer, &edges), 0);
        let l = layered(4, &edges, &[1.0; 4], 1.0);
        assert!(l.x[0] < l.x[1]);
        assert!(l.x[3] < l.x[2], "{:?}", l.x);
    }

    #[test]
    fn a_cycle_still_gets_a_layout() {
        let l = layered(3, &[(0, 1), (1, 2), (2, 0)], &[1.0; 3], 1.0);
        assert_eq!(l.layer.len(), 3);
        assert!(l.x.iter().all(|x| x.is_finite()));
    }
}
