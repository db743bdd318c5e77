//! Planning in a gate world with ctask-core's search. A state is a wall index (0 is the
//! start, left of wall 1) and a height. The hierarchy is a repetition of one primitive
//! action, the transition: from height p on wall i it draws q ~ U[p − c, p + c], clipped
//! to [0, 1], on wall i + 1, valid iff q lies in a gate there. The primitive keeps every
//! state open (each attempt from it draws another successor), and the repetition feeds
//! the states it reaches back in until one is on the last wall, so the policy chooses
//! among every state the search has reached, and one search iteration is one sampled
//! transition, as the specification counts them.

use crate::world::World;
use ctask_core::actions::{EdgeSolver, Primitive, Repetition};
use ctask_core::{
    Action, ActionTable, Cx, Domain, Policy, SearchBudget, SearchOutcome, Stats, TrajectoryGraph,
    find_path, policy,
};
use ctask_index::rng::SeededRng;
use std::cell::RefCell;
use std::rc::Rc;

/// The search's view of one world.
#[derive(Clone, Debug)]
pub struct Gates {
    pub world: World,
}

/// A point: on wall `wall` (0 is the start) at `height`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub wall: usize,
    pub height: f64,
}

impl Domain for Gates {
    type State = Point;
    /// The heights before and after a transition.
    type Traj = (f64, f64);

    fn cost(&self, traj: &(f64, f64)) -> f64 {
        (traj.1 - traj.0).abs()
    }
}

/// The transition of the specification. It tallies its attempts by the wall they start
/// from, so a trial can say where a policy spent its samples.
#[derive(Clone, Debug, Default)]
pub struct Transition {
    pub tally: Rc<RefCell<Vec<Attempts>>>,
    /// Every sampled transition in order, when `Some`: what a plan document lists.
    pub log: Option<Rc<RefCell<Vec<Sample>>>>,
}

/// One sampled transition: from `from` on wall `wall` (0 is the start) to `to` on the
/// next wall, and whether `to` lay in a gate there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub wall: usize,
    pub from: f64,
    pub to: f64,
    pub valid: bool,
}

/// The transitions tried from one wall, and how many of them were valid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Attempts {
    pub tried: u64,
    pub valid: u64,
}

impl EdgeSolver<Gates> for Transition {
    fn solve(
        &mut self,
        gates: &Gates,
        from: &Point,
        rng: &mut SeededRng,
        _: &mut Stats,
    ) -> Option<(Point, (f64, f64))> {
        let wall = gates.world.walls.get(from.wall)?;
        let c = gates.world.step;
        let q = rng.range(from.height - c, from.height + c).clamp(0.0, 1.0);
        let valid = wall.passes(q);
        let mut tally = self.tally.borrow_mut();
        if tally.len() <= from.wall {
            tally.resize(from.wall + 1, Attempts::default());
        }
        tally[from.wall].tried += 1;
        tally[from.wall].valid += u64::from(valid);
        if let Some(log) = &self.log {
            log.borrow_mut().push(Sample {
                wall: from.wall,
                from: from.height,
                to: q,
                valid,
            });
        }
        valid.then_some((
            Point {
                wall: from.wall + 1,
                height: q,
            },
            (from.height, q),
        ))
    }
}

/// The action hierarchy for a world of `walls` walls, over `transition`.
pub fn hierarchy(
    walls: usize,
    transition: Transition,
    table: &mut ActionTable,
) -> Repetition<Gates> {
    let mut transition = Primitive::new(table.register("gates/transition"), Box::new(transition));
    transition.keep_open = true;
    transition.max_tries = u32::MAX;
    Repetition::new(
        table.register("gates"),
        Box::new(transition),
        Box::new(move |_, p: &Point| p.wall == walls),
        u32::try_from(walls).unwrap_or(u32::MAX),
    )
}

/// One planning run in one world.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    pub solved: bool,
    /// Sampled transitions, valid or not.
    pub iterations: u64,
    /// The heights crossed, one per wall, when solved.
    pub path: Vec<f64>,
    /// Entry i: the transitions tried from wall i (0 is the start).
    pub attempts: Vec<Attempts>,
}

/// Plans in `world` with the policy called `policy_name` (one of [`policy::NAMES`]) for at
/// most `budget` iterations, drawing from `seed`.
pub fn run_trial(
    world: &World,
    policy_name: &str,
    budget: u64,
    seed: u64,
) -> Result<Trial, String> {
    let policy = policy::by_name(policy_name).ok_or_else(|| {
        format!(
            "unknown policy `{policy_name}` (known: {})",
            policy::NAMES.join(", ")
        )
    })?;
    Ok(run_trial_with(world, policy, budget, seed))
}

/// [`run_trial`] with a policy built by the caller (a decorated one, say).
pub fn run_trial_with(world: &World, policy: Box<dyn Policy>, budget: u64, seed: u64) -> Trial {
    run(world, policy, budget, seed, None)
}

/// [`run_trial_with`], and every sampled transition in order.
pub fn run_logged(
    world: &World,
    policy: Box<dyn Policy>,
    budget: u64,
    seed: u64,
) -> (Trial, Vec<Sample>) {
    let log = Rc::new(RefCell::new(Vec::new()));
    let trial = run(world, policy, budget, seed, Some(Rc::clone(&log)));
    (trial, log.take())
}

fn run(
    world: &World,
    mut policy: Box<dyn Policy>,
    budget: u64,
    seed: u64,
    log: Option<Rc<RefCell<Vec<Sample>>>>,
) -> Trial {
    if world.walls.is_empty() {
        return Trial {
            solved: true,
            iterations: 0,
            path: Vec::new(),
            attempts: Vec::new(),
        };
    }
    let gates = Gates {
        world: world.clone(),
    };
    let mut table = ActionTable::new();
    let transition = Transition {
        log,
        ..Transition::default()
    };
    let tally = Rc::clone(&transition.tally);
    let mut root = hierarchy(world.walls.len(), transition, &mut table);
    let mut graph = TrajectoryGraph::new();
    let start = graph.add_start(Point {
        wall: 0,
        height: world.start,
    });
    let mut rng = SeededRng::new(seed);
    let mut stats = Stats::default();
    let mut cx = Cx {
        domain: &gates,
        graph: &mut graph,
        rng: &mut rng,
        policy: policy.as_mut(),
        stats: &mut stats,
    };
    let budget = SearchBudget {
        max_iterations: Some(budget),
        ..Default::default()
    };
    let outcome = find_path(&mut root as &mut dyn Action<Gates>, start, &mut cx, &budget);
    let path = match outcome {
        SearchOutcome::Solved(goal) => graph
            .path_to(goal)
            .iter()
            .map(|e| graph.state(graph.endpoints(*e).1).height)
            .collect(),
        SearchOutcome::Stopped(_) => Vec::new(),
    };
    Trial {
        solved: matches!(outcome, SearchOutcome::Solved(_)),
        iterations: stats.iterations,
        path,
        attempts: tally.take(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Interval, Spec, Wall, world_seed};

    /// Walls open in the middle third, the start in the middle: any policy gets through.
    fn easy(walls: usize) -> World {
        let wall = Wall {
            intervals: vec![
                Interval {
                    lo: 0.0,
                    hi: 0.35,
                    open: false,
                },
                Interval {
                    lo: 0.35,
                    hi: 0.65,
                    open: true,
                },
                Interval {
                    lo: 0.65,
                    hi: 1.0,
                    open: false,
                },
            ],
        };
        World {
            start: 0.5,
            step: 0.3,
            walls: vec![wall; walls],
        }
    }

    #[test]
    fn every_policy_solves_an_easy_world_with_a_valid_path() {
        let world = easy(4);
        for name in policy::NAMES {
            let t = run_trial(&world, name, 2000, 3).expect("a known policy");
            assert!(t.solved, "{name}: {t:?}");
            assert_eq!(t.path.len(), 4, "{name}");
            let mut p = world.start;
            for (q, wall) in t.path.iter().zip(&world.walls) {
                assert!(
                    wall.passes(*q) && (q - p).abs() <= world.step,
                    "{name}: {t:?}"
                );
                p = *q;
            }
            assert!(t.iterations >= 4);
            let tried: u64 = t.attempts.iter().map(|a| a.tried).sum();
            assert_eq!(tried, t.iterations, "{name}: one iteration, one transition");
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_trial() {
        let spec = Spec {
            walls: 3,
            step: 0.3,
        };
        let world = spec.generate(world_seed(11, 0)).expect("feasible").world;
        for name in policy::NAMES {
            let a = run_trial(&world, name, 10_000, 5).expect("a known policy");
            assert_eq!(
                a,
                run_trial(&world, name, 10_000, 5).expect("a known policy")
            );
        }
    }

    /// The gate world blames no failure on anything, so `directed` is `normalized` there,
    /// draw for draw.
    #[test]
    fn without_blame_directed_is_normalized() {
        let spec = Spec {
            walls: 5,
            step: 0.3,
        };
        for i in 0..5 {
            let world = spec.generate(world_seed(3, i)).expect("feasible").world;
            let a = run_trial(&world, "directed", 5_000, i).expect("a known policy");
            let b = run_trial(&world, "normalized", 5_000, i).expect("a known policy");
            assert_eq!(
                (a.solved, a.iterations, a.path),
                (b.solved, b.iterations, b.path)
            );
        }
    }

    #[test]
    fn the_budget_binds_and_an_unknown_policy_is_refused() {
        let mut world = easy(2);
        world.walls[1].intervals[1].open = false;
        let t = run_trial(&world, "normalized", 50, 1).expect("a known policy");
        assert_eq!((t.solved, t.iterations), (false, 50));
        assert!(run_trial(&world, "greedy", 50, 1).is_err());
    }
}
