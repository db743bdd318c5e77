//! PRM (Kavraki et al. 1996): a roadmap of valid states, each joined to its `k` nearest
//! neighbours by valid edges. The roadmap is kept between calls, so later queries in the same
//! world start from everything earlier ones learnt (the thesis' many start/goal pairs per
//! world). A query adds its starts and goals as nodes, grows the roadmap until a start and a
//! goal share a component, and returns the shortest roadmap path (Dijkstra).

use crate::nn::KdTree;
use crate::planner::{Planner, Problem, Solution, or_fail, usable_endpoints};
use crate::space::StateSpace;
use crate::space_info::SpaceInfo;
use crate::termination::Termination;
use ctask_index::rng::SeededRng;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

#[derive(Clone, Debug)]
pub struct PrmConfig {
    /// Neighbours each new node tries to connect to (OMPL's default is 10).
    pub k: usize,
}

impl Default for PrmConfig {
    fn default() -> Self {
        PrmConfig { k: 10 }
    }
}

#[derive(Clone, Debug)]
pub struct Prm {
    pub config: PrmConfig,
    dim: usize,
    states: Vec<f64>,
    adj: Vec<Vec<(u32, f64)>>,
    comp: Vec<u32>,
    nn: Option<KdTree>,
    neighbours: Vec<(f64, u32)>,
}

impl Prm {
    pub fn new(config: PrmConfig) -> Self {
        Prm {
            config,
            dim: 0,
            states: Vec::new(),
            adj: Vec::new(),
            comp: Vec::new(),
            nn: None,
            neighbours: Vec::new(),
        }
    }

    /// Number of roadmap nodes.
    pub fn roadmap_len(&self) -> usize {
        self.adj.len()
    }

    fn state(&self, i: u32) -> &[f64] {
        &self.states[i as usize * self.dim..(i as usize + 1) * self.dim]
    }

    fn find(&mut self, mut i: u32) -> u32 {
        while self.comp[i as usize] != i {
            let p = self.comp[i as usize];
            self.comp[i as usize] = self.comp[p as usize];
            i = p;
        }
        i
    }

    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.comp[ra.max(rb) as usize] = ra.min(rb);
        }
    }

    /// Adds a valid state and connects it to its nearest neighbours in other components
    /// (an edge inside a component cannot help a query, and skipping it saves checks).
    fn add_node<S: StateSpace>(&mut self, si: &mut SpaceInfo<'_, S>, s: &[f64]) -> u32 {
        let nn = self.nn.get_or_insert_with(|| KdTree::new(si.space));
        let mut neighbours = std::mem::take(&mut self.neighbours);
        nn.k_nearest(si.space, &self.states, s, self.config.k, &mut neighbours);
        let id = self.adj.len() as u32;
        self.states.extend_from_slice(s);
        self.adj.push(Vec::new());
        self.comp.push(id);
        if let Some(nn) = self.nn.as_mut() {
            nn.insert(&self.states, id);
        }
        si.stats.nodes += 1;
        for &(d, j) in &neighbours {
            if self.find(id) == self.find(j) {
                continue;
            }
            if si.check_motion_to_valid(self.state(j), s) {
                self.adj[id as usize].push((j, d));
                self.adj[j as usize].push((id, d));
                self.union(id, j);
            }
        }
        self.neighbours = neighbours;
        id
    }

    fn shortest_path(&self, from: &[u32], to: &[u32]) -> Option<(Vec<u32>, u32, u32)> {
        #[derive(PartialEq)]
        struct Item(f64, u32);
        impl Eq for Item {}
        impl PartialOrd for Item {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Item {
            fn cmp(&self, o: &Self) -> Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let n = self.adj.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut prev = vec![u32::MAX; n];
        let mut heap = BinaryHeap::new();
        for &s in from {
            dist[s as usize] = 0.0;
            heap.push(Item(0.0, s));
        }
        let mut is_goal = vec![false; n];
        for &g in to {
            is_goal[g as usize] = true;
        }
        while let Some(Item(d, u)) = heap.pop() {
            if d > dist[u as usize] {
                continue;
            }
            if is_goal[u as usize] {
                let mut path = vec![u];
                let mut c = u;
                while prev[c as usize] != u32::MAX {
                    c = prev[c as usize];
                    path.push(c);
                }
                path.reverse();
                return Some((path, c, u));
            }
            for &(v, w) in &self.adj[u as usize] {
                let nd = d + w;
                if nd < dist[v as usize] {
                    dist[v as usize] = nd;
                    prev[v as usize] = u;
                    heap.push(Item(nd, v));
                }
            }
        }
        None
    }
}

impl<S: StateSpace> Planner<S> for Prm {
    fn name(&self) -> &'static str {
        "prm"
    }

    fn solve(
        &mut self,
        si: &mut SpaceInfo<'_, S>,
        problem: &Problem,
        term: &Termination,
        rng: &mut SeededRng,
    ) -> Solution {
        let mut stop = term.start();
        let (starts, goals) = or_fail!(si, usable_endpoints(si, problem));
        if self.dim != si.space.dim() {
            // A roadmap from another space is useless here.
            <Prm as Planner<S>>::clear(self);
            self.dim = si.space.dim();
        }
        let start_nodes: Vec<u32> = starts
            .iter()
            .map(|&i| self.add_node(si, &problem.starts[i]))
            .collect();
        let goal_nodes: Vec<u32> = goals
            .iter()
            .map(|&i| self.add_node(si, &problem.goals[i]))
            .collect();
        let mut sample = vec![0.0; self.dim];
        loop {
            let connected = start_nodes
                .iter()
                .any(|&s| goal_nodes.iter().any(|&g| self.find(s) == self.find(g)));
            if connected {
                if let Some((nodes, s, g)) = self.shortest_path(&start_nodes, &goal_nodes) {
                    let path = nodes.iter().map(|&i| self.state(i).to_vec()).collect();
                    let si_idx = start_nodes.iter().position(|&x| x == s).map(|p| starts[p]);
                    let gi_idx = goal_nodes.iter().position(|&x| x == g).map(|p| goals[p]);
                    return Solution::found(si, &stop, path, si_idx, gi_idx);
                }
            }
            if stop.should_stop() {
                break;
            }
            si.stats.iterations += 1;
            si.space.sample_uniform(rng, &mut sample);
            if si.is_valid(&sample) {
                self.add_node(si, &sample);
            }
        }
        Solution::out_of_budget(si, &stop)
    }

    fn clear(&mut self) {
        self.states.clear();
        self.adj.clear();
        self.comp.clear();
        self.nn = None;
        self.dim = 0;
    }
}
