//! The traversal policies on synthetic trees, and the robot alongside Alg. 1 on the number
//! line.

use super::*;
use crate::action::{ActionId, Domain};
use crate::actions::testing::{Add, Bench, Line, iteration_budget};
use crate::actions::{Primitive, Repetition};
use crate::graph::{StateId, TrajectoryGraph};
use crate::search::{SearchOutcome, find_path};
use ctask_index::rng::SeededRng;

/// A synthetic tree: each trajectory carries its cost and whether it is reversible.
#[derive(Debug)]
struct Synth;

impl Domain for Synth {
    type State = u32;
    type Traj = (f64, bool);

    fn cost(&self, t: &(f64, bool)) -> f64 {
        t.0
    }

    fn reversible(&self, t: &(f64, bool)) -> bool {
        t.1
    }
}

type Graph = TrajectoryGraph<u32, (f64, bool)>;

fn grow(g: &mut Graph, from: StateId) -> StateId {
    g.add_reached(from, 0, ActionId(0), (1.0, true))
}

/// A tree of `n` nodes, each attached to a uniformly chosen earlier one.
fn random_tree(rng: &mut SeededRng, n: usize) -> (Graph, ExecTree) {
    let mut g = Graph::new();
    let root = g.add_start(0);
    let mut states = vec![root];
    for _ in 1..n {
        let from = states[rng.below(states.len())];
        states.push(grow(&mut g, from));
    }
    let mut tree = ExecTree::new(root);
    tree.update(&Synth, &g);
    (g, tree)
}

fn robot(start: StateId, traversal: &str, rate: f64) -> Interleaving<Synth> {
    Interleaving::new(
        start,
        by_name(traversal).expect("a valid name"),
        rate,
        Box::new(Simulated),
    )
}

#[test]
fn the_tree_keeps_the_first_trajectory_to_each_state_below_its_root() {
    let mut g = Graph::new();
    let root = g.add_start(0);
    let a = g.add_reached(root, 1, ActionId(0), (2.0, true));
    let b = g.add_reached(a, 2, ActionId(0), (0.5, false));
    let c = grow(&mut g, root);
    // A second trajectory to b, and a tree below another start, are not the robot's.
    g.add_trajectory(c, b, ActionId(0), (1.0, true));
    let other = g.add_start(9);
    grow(&mut g, other);
    let mut tree = ExecTree::new(root);
    tree.update(&Synth, &g);
    assert_eq!(tree.len(), 4);
    let nb = tree.node_of(b).expect("b is below the root");
    let na = tree.node_of(a).expect("a is below the root");
    assert_eq!(tree.node(nb).parent, Some(na));
    assert_eq!(tree.node(nb).root_cost, 2.5);
    assert!(!tree.node(nb).free && tree.node(na).free);
    assert_eq!(tree.node_of(other), None);
    assert_eq!(tree.deepest(), nb);
    // The root has two children and a one: three edges over two branching nodes.
    assert_eq!(tree.mean_branching(), 1.5);
    let nc = tree.node_of(c).expect("c is below the root");
    assert_eq!(tree.step_toward(nb, nc), Some((nb, false)));
    assert_eq!(tree.step_toward(ExecTree::ROOT, nb), Some((na, true)));
    assert_eq!(tree.distances_from(nb)[nc.idx()], 3.5);
    // Updating again adds nothing twice.
    tree.update(&Synth, &g);
    assert_eq!(tree.len(), 4);
}

#[test]
fn names_parse_and_bad_names_say_what_is_accepted() {
    for name in [
        "conservative",
        "greedy",
        "dynamic",
        "expected:1.5",
        "expected:1",
    ] {
        assert_eq!(by_name(name).expect(name).name(), name);
    }
    for bad in [
        "expected:0.5",
        "expected:x",
        "expected:",
        "expected:inf",
        "expected:NaN",
    ] {
        let e = by_name(bad).expect_err(bad);
        assert!(e.contains("at least 1"), "{e}");
    }
    let e = by_name("fast").expect_err("unknown");
    assert!(
        e.contains("unknown traversal `fast`") && e.contains("expected:B"),
        "{e}"
    );
}

#[test]
fn expected_with_b_1_moves_as_greedy_does() {
    let mut rng = SeededRng::new(61);
    let mut compared = 0;
    for _ in 0..200 {
        let n = 2 + rng.below(30);
        let (_, tree) = random_tree(&mut rng, n);
        let deepest = tree.node(tree.deepest()).depth;
        if tree.nodes().filter(|(_, x)| x.depth == deepest).count() > 1 {
            continue;
        }
        for (at, _) in tree.nodes() {
            let g = Greedy.target(&tree, at);
            let e = Expected::new(1.0).target(&tree, at);
            assert_eq!(
                tree.step_toward(at, g),
                tree.step_toward(at, e),
                "{tree:?} at {at:?}"
            );
            compared += 1;
        }
    }
    assert!(compared > 500, "{compared}");
}

#[test]
fn between_equally_deep_paths_b_1_stays_where_it_reaches_both() {
    // §6.1.2's case against greedy: two paths of two edges from the root.
    let mut g = Graph::new();
    let root = g.add_start(0);
    for _ in 0..2 {
        let x = grow(&mut g, root);
        grow(&mut g, x);
    }
    let mut tree = ExecTree::new(root);
    tree.update(&Synth, &g);
    assert_eq!(
        Expected::new(1.0).target(&tree, ExecTree::ROOT),
        ExecTree::ROOT
    );
    assert_ne!(Greedy.target(&tree, ExecTree::ROOT), ExecTree::ROOT);
}

#[test]
fn a_large_b_waits_at_the_root_as_conservative_does() {
    let mut rng = SeededRng::new(62);
    for _ in 0..200 {
        let n = 1 + rng.below(40);
        let (_, tree) = random_tree(&mut rng, n);
        let root = ExecTree::ROOT;
        assert_eq!(Conservative.target(&tree, root), root);
        assert_eq!(Expected::new(1e9).target(&tree, root), root, "{tree:?}");
    }
}

#[test]
fn dynamic_sets_b_to_the_mean_branching_factor() {
    let mut rng = SeededRng::new(63);
    for _ in 0..100 {
        let n = 1 + rng.below(30);
        let (_, tree) = random_tree(&mut rng, n);
        let b = tree.mean_branching();
        for (at, _) in tree.nodes() {
            assert_eq!(
                Dynamic.target(&tree, at),
                Expected::new(b).target(&tree, at)
            );
        }
    }
    // A chain has B = 1: dynamic heads for its end.
    let mut g = Graph::new();
    let root = g.add_start(0);
    let end = (0..4).fold(root, |at, _| grow(&mut g, at));
    let mut tree = ExecTree::new(root);
    tree.update(&Synth, &g);
    assert_eq!(tree.mean_branching(), 1.0);
    assert_eq!(
        Some(Dynamic.target(&tree, ExecTree::ROOT)),
        tree.node_of(end)
    );
}

/// §6.1.2: k + 1 paths of n edges, the robot at the end of one of them (greedy), and the
/// plan of n + 1 edges completed below one of them at random: k/(k+1)(2n+1) + 1/(k+1)
/// traversals after planning in expectation. Every placement of the plan is enumerated, so
/// the mean is exact.
#[test]
fn greedy_after_planning_meets_the_closed_form() {
    for k in 1..=4u32 {
        for n in 1..=4u32 {
            let mut total = 0.0;
            for j in 0..=k {
                let mut g = Graph::new();
                let root = g.add_start(0);
                let mut r = robot(root, "greedy", 1e9);
                let mut leaves = vec![root; (k + 1) as usize];
                for _ in 0..n {
                    for leaf in &mut leaves {
                        *leaf = grow(&mut g, *leaf);
                        r.advance(&Synth, &g);
                    }
                }
                let goal = grow(&mut g, leaves[j as usize]);
                r.advance(&Synth, &g);
                let after = r
                    .finish(&Synth, &g, goal)
                    .expect("the goal is below the root");
                let traversals = r.motion().iter().filter(|m| m.after_plan).count();
                assert_eq!(after, traversals as f64);
                total += after;
            }
            let (k, n) = (f64::from(k), f64::from(n));
            let closed = k / (k + 1.0) * (2.0 * n + 1.0) + 1.0 / (k + 1.0);
            let mean = total / (k + 1.0);
            assert!(
                (mean - closed).abs() < 1e-12,
                "k={k} n={n}: {mean} vs {closed}"
            );
        }
    }
}

#[test]
fn an_irreversible_edge_waits_for_the_plan_below_it() {
    let mut g = Graph::new();
    let root = g.add_start(0);
    let a = grow(&mut g, root);
    let b = g.add_reached(a, 0, ActionId(0), (1.0, false));
    let c = grow(&mut g, b);
    grow(&mut g, root);
    for traversal in ["greedy", "expected:1", "dynamic"] {
        let mut r = robot(root, traversal, 0.7);
        let mut g = g.clone();
        for _ in 0..20 {
            r.advance(&Synth, &g);
        }
        // Those that head for the deepest node go as far as the edge and wait there.
        let waits_at = if traversal == "dynamic" { root } else { a };
        let waits_at = r.tree().node_of(waits_at).expect("in the tree");
        assert_eq!(r.place(), Place::At(waits_at), "{traversal}");
        assert!(r.motion().iter().all(|m| m.to != b), "{traversal}");
        let goal = grow(&mut g, c);
        r.advance(&Synth, &g);
        let rest = 4.0 - r.tree().node(waits_at).root_cost;
        assert_eq!(r.finish(&Synth, &g, goal), Some(rest), "{traversal}");
        let past = r
            .motion()
            .iter()
            .find(|m| m.to == b)
            .expect("the plan crosses it");
        assert!(past.after_plan && past.forward);
    }
}

/// A branching search on the number line: a repetition of a step that fails half the
/// time and keeps its states open, so states gain several children.
fn branching(b: &mut Bench) -> Repetition<Line> {
    let step = b.table.register("step");
    let mut prim: Primitive<Line> = Primitive::new(
        step,
        Box::new(Add {
            delta: 1,
            p: 0.5,
            limit: 100,
        }),
    );
    prim.keep_open = true;
    Repetition::new(
        b.table.register("rep"),
        Box::new(prim),
        Box::new(|_, s| *s >= 8),
        100,
    )
}

/// The outcome, iterations and states of a search, and the robot's motion when one ran.
fn plan(seed: u64, traversal: Option<&str>) -> (SearchOutcome, u64, usize, Vec<Motion>, f64) {
    let mut b = Bench::new(seed);
    let mut root = branching(&mut b);
    let s = b.graph.add_start(0);
    let Some(traversal) = traversal else {
        let out = find_path(&mut root, s, &mut b.cx(), &iteration_budget(5000));
        return (
            out,
            b.stats.iterations,
            b.graph.num_states(),
            Vec::new(),
            0.0,
        );
    };
    let mut r: Interleaving<Line> = Interleaving::new(
        s,
        by_name(traversal).expect("a valid name"),
        0.5,
        Box::new(Simulated),
    );
    let out = find_path_interleaved(
        &mut root,
        s,
        &mut b.cx(),
        &iteration_budget(5000),
        &mut r,
        &mut |_| {},
    );
    if let SearchOutcome::Solved(goal) = out {
        // The executed motion is continuous: from the start, each edge where the last
        // ended, and the last at the goal.
        let mut at = s;
        for m in r.motion() {
            assert_eq!(m.from, at, "{traversal}: {:?}", r.motion());
            at = m.to;
        }
        assert_eq!(at, goal);
        assert_eq!(r.cost_after_plan().map(|c| c >= 0.0), Some(true));
        let during: f64 = r
            .motion()
            .iter()
            .filter(|m| !m.after_plan)
            .map(|m| m.cost)
            .sum();
        // The edge in progress when planning ended is counted in full before the plan
        // and what was left of it after.
        assert!(r.travelled() <= during + r.cost_after_plan().unwrap_or(0.0) + 1e-9);
    }
    (
        out,
        b.stats.iterations,
        b.graph.num_states(),
        r.motion().to_vec(),
        r.cost_after_plan().unwrap_or(f64::NAN),
    )
}

#[test]
fn the_robot_changes_nothing_in_the_search_and_the_same_seed_moves_it_the_same() {
    let mut moved_before_the_plan = 0;
    let mut reversed = 0;
    for seed in 0..8 {
        let (out, iterations, states, _, _) = plan(seed, None);
        assert!(matches!(out, SearchOutcome::Solved(_)), "{out:?}");
        for traversal in ["conservative", "greedy", "expected:1.5", "dynamic"] {
            let run = plan(seed, Some(traversal));
            assert_eq!(
                (run.0.clone(), run.1, run.2),
                (out.clone(), iterations, states)
            );
            let again = plan(seed, Some(traversal));
            assert_eq!(run.3, again.3);
            assert_eq!(run.4.to_bits(), again.4.to_bits());
            let before = run.3.iter().filter(|m| !m.after_plan).count();
            if traversal == "conservative" {
                assert_eq!(before, 0, "conservative waits for the plan");
            }
            moved_before_the_plan += before;
            reversed += run.3.iter().filter(|m| !m.forward).count();
        }
    }
    // The runs exercise what they check: motion during planning, and backing up.
    assert!(
        moved_before_the_plan > 0 && reversed > 0,
        "{moved_before_the_plan} {reversed}"
    );
}

/// An executor that writes down when the runtime starts and ends each edge.
#[derive(Debug)]
struct Recorder(std::rc::Rc<std::cell::RefCell<Vec<(bool, Motion)>>>);

impl Executor<Synth> for Recorder {
    fn begin(&mut self, motion: &Motion, traj: &(f64, bool)) {
        assert_eq!(
            traj.0, motion.cost,
            "the runtime hands over the edge's trajectory"
        );
        self.0.borrow_mut().push((true, motion.clone()));
    }

    fn end(&mut self, motion: &Motion) {
        self.0.borrow_mut().push((false, motion.clone()));
    }
}

#[test]
fn the_executor_hears_each_edge_start_and_end_in_order() {
    let mut g = Graph::new();
    let root = g.add_start(0);
    let log = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    let mut r: Interleaving<Synth> =
        Interleaving::new(root, Box::new(Greedy), 0.4, Box::new(Recorder(log.clone())));
    let x = g.add_reached(root, 0, ActionId(0), (1.0, true));
    r.advance(&Synth, &g);
    // Two branches: the robot heads down the first, then back when the second is deeper.
    let y = grow(&mut g, x);
    for _ in 0..4 {
        r.advance(&Synth, &g);
    }
    let z = grow(&mut g, root);
    let z2 = grow(&mut g, z);
    let z3 = grow(&mut g, z2);
    for _ in 0..3 {
        r.advance(&Synth, &g);
    }
    // Mid-edge: started but not yet ended.
    assert!(matches!(r.place(), Place::On { .. }), "{:?}", r.place());
    let goal = grow(&mut g, z3);
    r.advance(&Synth, &g);
    r.finish(&Synth, &g, goal);
    let log = log.borrow();
    assert_eq!(log.len(), 2 * r.motion().len());
    for (i, m) in r.motion().iter().enumerate() {
        assert_eq!((log[2 * i].0, &log[2 * i].1), (true, m));
        assert_eq!((log[2 * i + 1].0, &log[2 * i + 1].1), (false, m));
    }
    let visited: Vec<StateId> = r.motion().iter().map(|m| m.to).collect();
    assert_eq!(visited, [x, y, x, root, z, z2, z3, goal]);
    // The robot reached y in the sixth iteration, turned back in the seventh, and in the
    // ninth, the one that found the goal, passed x and went a fifth of the way to the
    // root: after planning it has the rest of that edge and four edges to the goal.
    assert!((r.cost_after_plan().expect("finished") - 4.8).abs() < 1e-9);
}
