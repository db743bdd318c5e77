//! Reaching goal configurations (thesis §3.2.2–3.2.4): the pose action, the sampled pose
//! set action, the TSR action and the `poses GROUP from SAMPLER` actions are one
//! meta-action with different goal samplers ([`GoalSampler`]). For each start state it
//! generates intermediate goal states — configurations drawn by the sampler in that state's
//! geometry (a grasp follows the object to where it is in that state) that are free of
//! collisions — and delegates each (start, goal) edge to configuration planning. Each step
//! the policy chooses between growing the goal set of a start state and planning one of its
//! open edges, seeing each option's start state, and hears of every attempt
//! ([`ctask_core::Policy::feedback`]): a planned edge reaches its goal or fails, and a draw
//! that gives no goal is a failed attempt from the start. A draw that gives a goal reaches
//! no state yet, so it is not reported; the edge planned to it is.

use super::config_planning::{MotionSettings, plan_group};
use super::sampler::GoalSampler;
use super::scene::{GeoState, Scene, Segment};
use ctask_core::action::{Action, ActionId, Cx};
use ctask_core::graph::StateId;
use ctask_core::policy::{Attempt, OptionKey};
use ctask_geom::{Pose, Tsr};

/// What a region is placed relative to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrameRef {
    /// A fixed pose in the world (a surface's top, a bin).
    World(Pose),
    /// A movable object, wherever it is in the state.
    Object(usize),
}

/// A Task Space Region in a state's geometry: `bounds` (x, y, z, roll, pitch, yaw) around
/// `offset` in the frame. A single pose is a region with zero bounds; a grasp set is a
/// region free in yaw about the object's axis.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseRegion {
    pub frame: FrameRef,
    pub offset: Pose,
    pub bounds: [[f64; 2]; 6],
}

impl PoseRegion {
    pub fn tsr(&self, scene: &Scene, s: &GeoState) -> Option<Tsr> {
        let frame = match self.frame {
            FrameRef::World(p) => p,
            FrameRef::Object(i) => *scene.object_poses(s).get(i)?,
        };
        Tsr::new(frame, self.offset, self.bounds).ok()
    }
}

/// Settings of a reach action.
#[derive(Clone, Debug)]
pub struct ReachConfig {
    /// Goal states generated per start state at most (the `count` of the action).
    pub goals_per_start: usize,
    /// Planning attempts per (start, goal) edge.
    pub tries_per_edge: u32,
    /// Sampler draws per start state that may fail (no configuration, or one in collision)
    /// before the start is given up.
    pub max_generation_failures: u32,
    pub motion: MotionSettings,
}

impl Default for ReachConfig {
    fn default() -> Self {
        ReachConfig {
            goals_per_start: 8,
            tries_per_edge: 2,
            max_generation_failures: 40,
            motion: MotionSettings::default(),
        }
    }
}

#[derive(Debug)]
struct Goal {
    state: StateId,
    tries: u32,
    done: bool,
}

#[derive(Debug)]
struct Start {
    state: StateId,
    goals: Vec<Goal>,
    failures: u32,
}

/// The reach meta-action: goal configurations of the group `vars` from `sampler`, planned
/// to from each start state.
#[derive(Debug)]
pub struct Reach {
    id: ActionId,
    pub group: String,
    pub vars: Vec<usize>,
    pub sampler: Box<dyn GoalSampler>,
    pub config: ReachConfig,
    starts: Vec<Start>,
    /// What the last attempt's failure was blamed on, for the policy.
    blame: Option<ctask_core::policy::Tag>,
}

impl Reach {
    pub fn new(
        id: ActionId,
        group: String,
        vars: Vec<usize>,
        sampler: Box<dyn GoalSampler>,
        config: ReachConfig,
    ) -> Self {
        Reach {
            id,
            group,
            vars,
            sampler,
            config,
            starts: Vec::new(),
            blame: None,
        }
    }

    fn can_generate(&self, s: &Start) -> bool {
        s.goals.len() < self.config.goals_per_start
            && s.failures < self.config.max_generation_failures
    }

    fn open(&self, g: &Goal) -> bool {
        !g.done && g.tries < self.config.tries_per_edge
    }

    /// Whether the action can still work from start `s`: draw a goal for it, or plan to
    /// one of its open goals.
    fn works_from(&self, s: &Start) -> bool {
        self.can_generate(s) || s.goals.iter().any(|g| self.open(g))
    }

    /// Draws a goal configuration for the start state and keeps it if it is collision-free;
    /// says whether it did.
    fn generate(&mut self, si: usize, cx: &mut Cx<'_, Scene>) -> bool {
        let t0 = std::time::Instant::now();
        let kept = self.generate_inner(si, cx);
        cx.stats.add_time("sampling", t0.elapsed());
        kept
    }

    fn generate_inner(&mut self, si: usize, cx: &mut Cx<'_, Scene>) -> bool {
        let from = cx.graph.state(self.starts[si].state).clone();
        let scene = cx.domain;
        let q = self
            .sampler
            .sample(scene, &from, &self.vars, cx.rng, cx.stats)
            // A sampler that returns a configuration of the wrong length or with non-numbers
            // has failed this draw (as has every draw for variables the robot does not have).
            .filter(|q| {
                q.len() == from.q.len()
                    && q.iter().all(|v| v.is_finite())
                    && self.vars.iter().all(|v| *v < q.len())
            });
        // Only the group moves on the planned edge, so only its variables are taken from the
        // draw.
        if q.is_none() {
            cx.stats.count("goal_draws_failed", 1);
            cx.stats.failure(self.sampler.no_goal());
        }
        let goal = q
            .map(|q| {
                let mut g = from.clone();
                for v in &self.vars {
                    g.q[*v] = q[*v];
                }
                g
            })
            .filter(|g| match scene.invalid_reason(g) {
                None => true,
                Some((why, object)) => {
                    cx.stats.count("goal_draws_in_collision", 1);
                    cx.stats
                        .failure(format!("the goal configuration is in collision: {why}"));
                    if let Some(i) = object {
                        cx.stats.blame(super::scene::object_tag(i));
                    }
                    false
                }
            });
        match goal {
            Some(g) => {
                let (id, _) = cx.graph.add_intermediate(self.starts[si].state, g, self.id);
                self.starts[si].goals.push(Goal {
                    state: id,
                    tries: 0,
                    done: false,
                });
                true
            }
            None => {
                // A failed draw counts against the action, so that a run that cannot
                // generate goals says which action could not.
                self.blame = cx.stats.attempt(self.id, false);
                self.starts[si].failures += 1;
                false
            }
        }
    }

    /// Plans the edge from start `si` to its goal `gi`; gives the goal when it was reached.
    fn plan(
        &mut self,
        si: usize,
        gi: usize,
        cx: &mut Cx<'_, Scene>,
        out: &mut Vec<StateId>,
    ) -> Option<StateId> {
        let (from_id, goal_id) = (self.starts[si].state, self.starts[si].goals[gi].state);
        let from = cx.graph.state(from_id).clone();
        let target: Vec<f64> = self
            .vars
            .iter()
            .map(|v| cx.graph.state(goal_id).q[*v])
            .collect();
        let constraint = self.sampler.path_constraint(cx.domain, &from);
        let path = plan_group(
            cx.domain,
            &from,
            &self.vars,
            &target,
            &self.config.motion,
            constraint.as_ref(),
            cx.rng,
            cx.stats,
        );
        self.blame = cx.stats.attempt(self.id, path.is_some());
        let goal = &mut self.starts[si].goals[gi];
        goal.tries += 1;
        if let Some(path) = path {
            goal.done = true;
            cx.graph.add_trajectory(
                from_id,
                goal_id,
                self.id,
                Segment::Motion {
                    group: self.group.clone(),
                    vars: self.vars.clone(),
                    path,
                },
            );
            out.push(goal_id);
            return Some(goal_id);
        }
        None
    }
}

/// The option `item` encodes the start and, for planning options, the goal (+1; 0 means
/// "generate a goal").
fn item(start: usize, goal: Option<usize>) -> u64 {
    ((start as u64) << 32) | goal.map_or(0, |g| g as u64 + 1)
}

impl Action<Scene> for Reach {
    fn id(&self) -> ActionId {
        self.id
    }

    fn push_start(&mut self, state: StateId, _cx: &mut Cx<'_, Scene>) {
        self.starts.push(Start {
            state,
            goals: Vec::new(),
            failures: 0,
        });
    }

    fn step(&mut self, cx: &mut Cx<'_, Scene>, out: &mut Vec<StateId>) -> bool {
        let mut options: Vec<(usize, Option<usize>)> = Vec::new();
        for (si, s) in self.starts.iter().enumerate() {
            if self.can_generate(s) {
                options.push((si, None));
            }
            for (gi, g) in s.goals.iter().enumerate() {
                if self.open(g) {
                    options.push((si, Some(gi)));
                }
            }
        }
        if options.is_empty() {
            return false;
        }
        let keys_of = |options: &[(usize, Option<usize>)]| -> (Vec<OptionKey>, Vec<StateId>) {
            options
                .iter()
                .map(|(si, g)| {
                    let key = OptionKey {
                        action: self.id,
                        item: item(*si, *g),
                    };
                    (key, self.starts[*si].state)
                })
                .unzip()
        };
        let (mut keys, mut states) = keys_of(&options);
        let pick = match cx.policy.steer(&keys, &states, cx.rng) {
            Some(pick) if pick < options.len() => pick,
            _ => {
                // With focus, the policy chooses among the options of the deepest start.
                let depth = |si: usize| cx.graph.node(self.starts[si].state).depth;
                let focus = cx.policy.focus();
                if focus > 0.0
                    && cx.rng.uniform() < focus
                    && let Some(d) = options.iter().map(|(si, _)| depth(*si)).max()
                {
                    options.retain(|(si, _)| depth(*si) == d);
                    (keys, states) = keys_of(&options);
                }
                cx.policy.choose_state(&keys, &states, cx.rng)
            }
        };
        let (si, gi) = options[pick];
        let from = self.starts[si].state;
        self.blame = None;
        let reached = match gi {
            None if self.generate(si, cx) => return true,
            None => None,
            Some(gi) => self.plan(si, gi, cx, out),
        };
        let blame = self.blame.take();
        cx.policy.feedback(
            keys[pick],
            Attempt {
                from,
                reached,
                blame,
            },
        );
        true
    }

    fn deepest_work(&self, graph: &ctask_core::TrajectoryGraph<GeoState, Segment>) -> Option<u32> {
        self.starts
            .iter()
            .filter(|s| self.works_from(s))
            .map(|s| graph.node(s.state).depth)
            .max()
    }

    fn has_work(&self) -> bool {
        self.starts.iter().any(|s| self.works_from(s))
    }

    fn seek(&self, what: ctask_core::policy::Seek) -> Option<ActionId> {
        match what {
            ctask_core::policy::Seek::WorkAt(at) => self
                .starts
                .iter()
                .any(|s| s.state == at && self.works_from(s))
                .then_some(self.id),
            _ => what.here(self.id),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::sampler_ik;
    use crate::samplers::TsrSampler;
    use crate::scene::tests::arm_scene;
    use ctask_core::graph::TrajectoryGraph;
    use ctask_core::policy::Normalized;
    use ctask_core::search::{SearchBudget, SearchOutcome, find_path};
    use ctask_core::stats::Stats;
    use ctask_geom::{forward_kinematics, tool_pose};
    use ctask_index::rng::SeededRng;

    fn run(
        region: PoseRegion,
        seed: u64,
    ) -> (Scene, TrajectoryGraph<GeoState, Segment>, SearchOutcome) {
        let (scene, graph, out, _) = run_with(region, seed, &mut Normalized::default());
        (scene, graph, out)
    }

    fn run_with(
        region: PoseRegion,
        seed: u64,
        policy: &mut dyn ctask_core::Policy,
    ) -> (
        Scene,
        TrajectoryGraph<GeoState, Segment>,
        SearchOutcome,
        Stats,
    ) {
        let (scene, start) = arm_scene();
        let tool = scene.robot.tool_by_name("tcp").expect("tcp");
        let sampler = TsrSampler {
            tool,
            region,
            ik: sampler_ik(),
            hold: [false; 6],
        };
        let mut reach = Reach::new(
            ActionId(0),
            "arm".into(),
            vec![0, 1],
            Box::new(sampler),
            ReachConfig::default(),
        );
        let mut graph = TrajectoryGraph::new();
        let s = graph.add_start(start);
        let mut rng = SeededRng::new(seed);
        let mut stats = Stats::default();
        let out = {
            let mut cx = Cx {
                domain: &scene,
                graph: &mut graph,
                rng: &mut rng,
                policy,
                stats: &mut stats,
            };
            find_path(
                &mut reach,
                s,
                &mut cx,
                &SearchBudget {
                    max_iterations: Some(200),
                    ..Default::default()
                },
            )
        };
        (scene, graph, out, stats)
    }

    /// Tool position within 4 cm (in x, y) of a point 10 cm above the cube, any yaw.
    fn above_the_cube() -> PoseRegion {
        PoseRegion {
            frame: FrameRef::Object(0),
            offset: Pose::translation(0.0, 0.0, 0.26),
            bounds: [
                [-0.04, 0.04],
                [-0.04, 0.04],
                [0.0, 0.0],
                [0.0, 0.0],
                [0.0, 0.0],
                [-3.2, 3.2],
            ],
        }
    }

    /// `normalized`, recording what it hears.
    #[derive(Default)]
    struct Recorder {
        inner: Normalized,
        heard: Vec<Attempt>,
    }

    impl ctask_core::Policy for Recorder {
        fn name(&self) -> &'static str {
            "recorder"
        }
        fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
            self.inner.choose(options, rng)
        }
        fn feedback(&mut self, _: OptionKey, attempt: Attempt) {
            self.heard.push(attempt);
        }
    }

    #[test]
    fn every_attempt_is_reported_to_the_policy() {
        let mut policy = Recorder::default();
        let (_, graph, out, stats) = run_with(above_the_cube(), 3, &mut policy);
        let SearchOutcome::Solved(g) = out else {
            panic!("{out:?}")
        };
        // Every attempt the action counts (failed draws and planned edges) is heard, and
        // the last one reached the goal.
        let counted = stats.per_action.get(&ActionId(0)).expect("attempts");
        assert_eq!(policy.heard.len() as u64, counted.attempts);
        assert_eq!(
            policy.heard.iter().filter(|a| a.success()).count() as u64,
            counted.successes
        );
        assert_eq!(policy.heard.last().and_then(|a| a.reached), Some(g));
        assert!(policy.heard.iter().all(|a| graph.node(a.from).reached));
    }

    #[test]
    fn the_learning_policies_reach_the_region_too() {
        for name in ["backtracking", "mcts"] {
            let mut policy = ctask_core::policy::by_name(name).expect("a policy");
            let (_, _, out, _) = run_with(above_the_cube(), 3, policy.as_mut());
            assert!(matches!(out, SearchOutcome::Solved(_)), "{name}: {out:?}");
        }
    }

    #[test]
    fn reaches_a_pose_region_placed_on_the_cube() {
        // The planar arm cannot change roll or pitch, which are identity here.
        let region = above_the_cube();
        let (scene, graph, out) = run(region.clone(), 3);
        let SearchOutcome::Solved(g) = out else {
            panic!("{out:?}")
        };
        let state = graph.state(g);
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        forward_kinematics(&scene.robot, &state.q, &mut links);
        let tcp = tool_pose(
            &scene.robot,
            &links,
            scene.robot.tool_by_name("tcp").expect("tcp"),
        );
        let tsr = region.tsr(&scene, state).expect("region");
        assert!(tsr.distance(&tcp) < 1e-3, "tool at {tcp:?}");
        assert_eq!(graph.path_to(g).len(), 1);
    }

    #[test]
    fn an_unreachable_region_runs_out_of_work_without_a_plan() {
        let region = PoseRegion {
            frame: FrameRef::World(Pose::translation(5.0, 5.0, 0.5)),
            offset: Pose::identity(),
            bounds: [[0.0, 0.0]; 6],
        };
        let (_, _, out) = run(region, 4);
        assert_eq!(
            out,
            SearchOutcome::Stopped(ctask_core::search::StopReason::NoWork)
        );
    }

    #[test]
    fn any_goal_sampler_plugs_in_a_grasp_sampler_on_a_spatial_arm() {
        let (scene, start) = crate::samplers::tests::arm6_scene();
        let tool = scene.robot.tool_by_name("tcp").expect("tcp");
        let sampler = crate::samplers::GraspSampler {
            tool,
            object: 0,
            approach: crate::samplers::Approach::Top,
            ik: sampler_ik(),
        };
        let vars: Vec<usize> = (0..6).collect();
        let mut reach = Reach::new(
            ActionId(0),
            "arm".into(),
            vars,
            Box::new(sampler),
            ReachConfig::default(),
        );
        let mut graph = TrajectoryGraph::new();
        let s = graph.add_start(start.clone());
        let (mut rng, mut policy, mut stats) =
            (SeededRng::new(6), Normalized::default(), Stats::default());
        let out = find_path(
            &mut reach,
            s,
            &mut Cx {
                domain: &scene,
                graph: &mut graph,
                rng: &mut rng,
                policy: &mut policy,
                stats: &mut stats,
            },
            &SearchBudget {
                max_iterations: Some(100),
                ..Default::default()
            },
        );
        let SearchOutcome::Solved(g) = out else {
            panic!("{out:?}")
        };
        let goal = graph.state(g);
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        forward_kinematics(&scene.robot, &goal.q, &mut links);
        let tcp = tool_pose(&scene.robot, &links, tool).translation.vector;
        // The bottle's top is at z 0.34; a top grasp closes 2 cm under it.
        let bottle = start.objects[0].translation.vector;
        assert!((tcp - ctask_geom::Vector3::new(bottle.x, bottle.y, 0.32)).norm() < 1e-3);
        assert_eq!(goal.q[6], start.q[6], "the finger stays");
        assert!(stats.counters["ik_calls"] > 0);
    }
}
