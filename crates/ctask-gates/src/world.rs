//! The worlds of the gate traversal specification: `walls` walls, each the unit interval
//! of heights cut into three gates and three gaps that alternate from height 0 upward (a
//! fair coin per wall decides which comes first), gate sizes `open` × Dirichlet(1, 1, 1)
//! and gap sizes (1 − `open`) × Dirichlet(1, 1, 1), and a start height p₀ ~ U[0, 1].
//!
//! Only feasible worlds are kept. Feasibility is decided exactly: the set of heights
//! reachable on a wall is a union of closed intervals, the reachable set of the previous
//! wall (the start point first) widened by the step `c`, clipped to [0, 1] and cut by the
//! wall's gates; the world is feasible iff the set on the last wall is not empty. The
//! generator draws again until a world is feasible and says how many it rejected, so the
//! infeasibility rate can be counted. World `i` of a sweep comes from [`world_seed`] of the
//! sweep's seed and `i` alone, so every policy sees the same worlds.

use ctask_index::rng::SeededRng;

/// Gates per wall (and as many gaps), as the thesis has them.
pub const GATES: usize = 3;
/// The fraction of each wall that is open.
pub const OPEN: f64 = 0.2;
/// Draws the generator makes for one world before it gives up: far more than any
/// specification with a positive step needs, and a bound for one that cannot be met.
pub const MAX_DRAWS: u32 = 1_000_000;

/// What a sweep's worlds are drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spec {
    pub walls: usize,
    /// The half-width `c` of a transition: from height p the next height is drawn from
    /// U[p − c, p + c], clipped to [0, 1].
    pub step: f64,
}

/// One interval of a wall, closed at both ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
    /// A gate (the point may pass) or a gap.
    pub open: bool,
}

/// A wall: its six intervals from height 0 to 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    pub intervals: Vec<Interval>,
}

impl Wall {
    pub fn gates(&self) -> impl Iterator<Item = &Interval> {
        self.intervals.iter().filter(|i| i.open)
    }

    /// Whether height `q` lies in a gate.
    pub fn passes(&self, q: f64) -> bool {
        self.gates().any(|g| g.lo <= q && q <= g.hi)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub start: f64,
    pub step: f64,
    pub walls: Vec<Wall>,
}

/// A feasible world and the infeasible draws rejected before it.
#[derive(Clone, Debug, PartialEq)]
pub struct Generated {
    pub world: World,
    pub rejected: u32,
}

/// The seed of world `index` of a sweep: a mix of the two (SplitMix64's finalizer), so
/// that neighbouring indices give unrelated worlds.
pub fn world_seed(sweep_seed: u64, index: u64) -> u64 {
    mix(sweep_seed ^ mix(index.wrapping_add(0x9E37_79B9_7F4A_7C15)))
}

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Spec {
    /// Draws worlds from `seed` until one is feasible. Refuses a specification without
    /// walls or with a step that is not a number at least 0, and one whose worlds are
    /// infeasible [`MAX_DRAWS`] times in a row.
    pub fn generate(&self, seed: u64) -> Result<Generated, String> {
        if self.walls == 0 {
            return Err("a gate world needs at least one wall".into());
        }
        if !(self.step >= 0.0 && self.step.is_finite()) {
            return Err(format!(
                "the step must be a number at least 0, not {}",
                self.step
            ));
        }
        let mut rng = SeededRng::new(seed);
        for rejected in 0..MAX_DRAWS {
            let world = self.draw(&mut rng);
            if world.feasible() {
                return Ok(Generated { world, rejected });
            }
        }
        Err(format!(
            "no feasible world with {} walls and step {} in {MAX_DRAWS} draws",
            self.walls, self.step
        ))
    }

    /// One world, feasible or not.
    fn draw(&self, rng: &mut SeededRng) -> World {
        let walls = (0..self.walls).map(|_| draw_wall(rng)).collect();
        World {
            start: rng.uniform(),
            step: self.step,
            walls,
        }
    }
}

/// Sizes of a Dirichlet(1, …, 1) draw scaled to `total`: normalized exponential draws.
fn dirichlet(rng: &mut SeededRng, total: f64) -> [f64; GATES] {
    let mut x = [0.0; GATES];
    for v in &mut x {
        *v = -(1.0 - rng.uniform()).ln();
    }
    let sum: f64 = x.iter().sum();
    x.map(|v| {
        if sum > 0.0 {
            total * v / sum
        } else {
            total / GATES as f64
        }
    })
}

fn draw_wall(rng: &mut SeededRng) -> Wall {
    let gate_first = rng.uniform() < 0.5;
    let gates = dirichlet(rng, OPEN);
    let gaps = dirichlet(rng, 1.0 - OPEN);
    let mut intervals = Vec::with_capacity(2 * GATES);
    let mut lo = 0.0;
    for k in 0..2 * GATES {
        let open = (k % 2 == 0) == gate_first;
        let size = if open { gates[k / 2] } else { gaps[k / 2] };
        // The last interval ends at 1 exactly, whatever the rounding of the sizes.
        let hi = if k + 1 == 2 * GATES { 1.0 } else { lo + size };
        intervals.push(Interval { lo, hi, open });
        lo = hi;
    }
    Wall { intervals }
}

impl World {
    /// The heights reachable on each wall, as sorted disjoint closed intervals.
    pub fn reachable(&self) -> Vec<Vec<(f64, f64)>> {
        let mut at = vec![(self.start, self.start)];
        let mut out = Vec::with_capacity(self.walls.len());
        for wall in &self.walls {
            let mut widened: Vec<(f64, f64)> = Vec::with_capacity(at.len());
            for &(lo, hi) in &at {
                let (lo, hi) = ((lo - self.step).max(0.0), (hi + self.step).min(1.0));
                match widened.last_mut() {
                    Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                    _ => widened.push((lo, hi)),
                }
            }
            let mut next = Vec::new();
            for g in wall.gates() {
                for &(lo, hi) in &widened {
                    let (lo, hi) = (lo.max(g.lo), hi.min(g.hi));
                    if lo <= hi {
                        next.push((lo, hi));
                    }
                }
            }
            next.sort_by(|a, b| a.0.total_cmp(&b.0));
            out.push(next.clone());
            at = next;
        }
        out
    }

    /// Whether some sequence of transitions passes every wall.
    pub fn feasible(&self) -> bool {
        self.reachable().last().is_some_and(|r| !r.is_empty())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: Spec = Spec {
        walls: 3,
        step: 0.3,
    };

    #[test]
    fn walls_alternate_six_intervals_covering_the_unit_interval() {
        let mut firsts = [0; 2];
        for seed in 0..200 {
            let w = SPEC.generate(seed).expect("feasible").world;
            assert!((0.0..=1.0).contains(&w.start));
            assert_eq!(w.walls.len(), 3);
            for wall in &w.walls {
                let iv = &wall.intervals;
                assert_eq!(iv.len(), 6);
                assert_eq!((iv[0].lo, iv[5].hi), (0.0, 1.0));
                for k in 0..6 {
                    assert!(iv[k].lo <= iv[k].hi);
                    if k > 0 {
                        assert_eq!(iv[k].lo, iv[k - 1].hi);
                        assert_ne!(iv[k].open, iv[k - 1].open);
                    }
                }
                let open: f64 = wall.gates().map(|g| g.hi - g.lo).sum();
                assert!((open - OPEN).abs() < 1e-9, "open {open}");
                assert_eq!(wall.gates().count(), 3);
                firsts[usize::from(iv[0].open)] += 1;
            }
        }
        // The coin comes up both ways, about equally often.
        assert!(
            firsts.iter().all(|&n| (240..=360).contains(&n)),
            "{firsts:?}"
        );
    }

    /// Brute force on a grid: a grid path is a real path, so grid-feasible worlds must be
    /// feasible; and a world still feasible with every gate narrowed and the step shortened
    /// by more than the grid spacing has a grid path, so it must be grid-feasible.
    #[test]
    fn feasibility_agrees_with_a_grid_search() {
        let n = 4000usize;
        let grid = |w: &World| {
            let h = |i: usize| i as f64 / n as f64;
            let mut at: Vec<f64> = vec![w.start];
            for wall in &w.walls {
                // `at` is sorted: the first height not below q − c decides.
                let near = |q: f64| {
                    let i = at.partition_point(|p| *p < q - w.step);
                    at.get(i).is_some_and(|p| (q - p).abs() <= w.step)
                };
                let next: Vec<f64> = (0..=n)
                    .map(h)
                    .filter(|q| wall.passes(*q) && near(*q))
                    .collect();
                at = next;
            }
            !at.is_empty()
        };
        let margin = 2.0 / n as f64;
        let narrowed = |w: &World| World {
            start: w.start,
            step: w.step - margin,
            walls: w
                .walls
                .iter()
                .map(|wall| Wall {
                    intervals: wall
                        .intervals
                        .iter()
                        .map(|i| Interval {
                            lo: i.lo + margin,
                            hi: i.hi - margin,
                            open: i.open && i.hi - i.lo > 2.0 * margin,
                        })
                        .collect(),
                })
                .collect(),
        };
        let spec = Spec {
            walls: 3,
            step: 0.15,
        };
        let (mut feasible, mut infeasible) = (0, 0);
        let mut rng = SeededRng::new(5);
        for _ in 0..300 {
            let w = spec.draw(&mut rng);
            let exact = w.feasible();
            let by_grid = grid(&w);
            if by_grid {
                assert!(exact, "{w:?}");
            }
            if narrowed(&w).feasible() {
                assert!(by_grid, "{w:?}");
            }
            if exact {
                feasible += 1
            } else {
                infeasible += 1
            }
        }
        assert!(feasible > 20 && infeasible > 20, "{feasible} {infeasible}");
    }

    #[test]
    fn a_world_comes_from_its_seed_alone() {
        let a = SPEC.generate(world_seed(7, 3)).expect("feasible");
        let b = SPEC.generate(world_seed(7, 3)).expect("feasible");
        assert_eq!(a, b);
        assert_ne!(
            a.world,
            SPEC.generate(world_seed(7, 4)).expect("feasible").world
        );
        assert_ne!(
            a.world,
            SPEC.generate(world_seed(8, 3)).expect("feasible").world
        );
    }

    #[test]
    fn generated_worlds_are_feasible_and_rejections_are_counted() {
        let spec = Spec {
            walls: 8,
            step: 0.1,
        };
        let rejected: u32 = (0..50)
            .map(|i| {
                let g = spec.generate(world_seed(1, i)).expect("feasible");
                assert!(g.world.feasible());
                g.rejected
            })
            .sum();
        assert!(rejected > 0);
    }

    #[test]
    fn a_specification_that_cannot_be_met_is_refused() {
        assert!(
            Spec {
                walls: 0,
                step: 0.3
            }
            .generate(1)
            .is_err()
        );
        assert!(
            Spec {
                walls: 2,
                step: f64::NAN
            }
            .generate(1)
            .is_err()
        );
        assert!(
            Spec {
                walls: 2,
                step: -1.0
            }
            .generate(1)
            .is_err()
        );
    }
}
