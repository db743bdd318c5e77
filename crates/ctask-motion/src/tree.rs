//! A search tree for the RRT family: states in one flat array, parent links, the root each
//! node grew from, and a kd-tree for nearest-neighbour queries.

use crate::nn::KdTree;
use crate::space::StateSpace;

pub(crate) const NO_PARENT: u32 = u32::MAX;

#[derive(Clone, Debug)]
pub(crate) struct Tree {
    dim: usize,
    pub states: Vec<f64>,
    pub parent: Vec<u32>,
    /// For each node, the index (into the problem's start or goal set) of its root.
    pub root: Vec<u32>,
    nn: KdTree,
}

impl Tree {
    pub fn new<S: StateSpace>(space: &S) -> Self {
        Tree {
            dim: space.dim(),
            states: Vec::new(),
            parent: Vec::new(),
            root: Vec::new(),
            nn: KdTree::new(space),
        }
    }

    /// A tree whose roots are the states `set[i]` for each `i` of `usable`.
    pub fn rooted<S: StateSpace>(space: &S, set: &[Vec<f64>], usable: &[usize]) -> Self {
        let mut tree = Tree::new(space);
        for &i in usable {
            tree.add_root(&set[i], i);
        }
        tree
    }

    #[inline]
    pub fn state(&self, i: u32) -> &[f64] {
        &self.states[i as usize * self.dim..(i as usize + 1) * self.dim]
    }

    pub fn add_root(&mut self, s: &[f64], root: usize) -> u32 {
        self.push(s, NO_PARENT, root as u32)
    }

    pub fn add(&mut self, s: &[f64], parent: u32) -> u32 {
        let root = self.root[parent as usize];
        self.push(s, parent, root)
    }

    fn push(&mut self, s: &[f64], parent: u32, root: u32) -> u32 {
        let id = self.parent.len() as u32;
        self.states.extend_from_slice(s);
        self.parent.push(parent);
        self.root.push(root);
        self.nn.insert(&self.states, id);
        id
    }

    #[inline]
    pub fn nearest<S: StateSpace>(&self, space: &S, q: &[f64]) -> (u32, f64) {
        self.nn
            .nearest(space, &self.states, q)
            .expect("trees always hold at least their roots")
    }

    /// States from node `i` up to its root, `i` first.
    pub fn branch(&self, mut i: u32) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        loop {
            out.push(self.state(i).to_vec());
            let p = self.parent[i as usize];
            if p == NO_PARENT {
                return out;
            }
            i = p;
        }
    }
}
