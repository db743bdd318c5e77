//! Goal samplers: where the reach meta-action's goal configurations come from. A sampler
//! draws one configuration of a joint group per call, placed in the geometry of the start
//! state (a grasp follows the object to where it is in that state); the reach action checks
//! it for collisions and plans to it. The built-in samplers are in [`super::samplers`]; a
//! program embedding ctask may add its own (`extern sampler` in `.ctask`).

use super::config_planning::PathConstraint;
use super::scene::{GeoState, Scene};
use ctask_core::stats::Stats;
use ctask_geom::{IkConfig, Pose, ToolId, solve_ik};
use ctask_index::rng::SeededRng;

/// A generator of goal configurations for a joint group.
pub trait GoalSampler: std::fmt::Debug {
    /// A goal configuration (the full robot q) for the group `vars`, reached from `from`, or
    /// None when this draw failed.
    fn sample(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        vars: &[usize],
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<Vec<f64>>;

    /// What a constrained planner must hold along the way from `from` to a goal of this
    /// sampler, if anything (a TSR action's fixed coordinates).
    fn path_constraint(&self, _scene: &Scene, _from: &GeoState) -> Option<PathConstraint> {
        None
    }

    /// Why a draw gave nothing, in words, for failure reports.
    fn no_goal(&self) -> &'static str {
        "IK found no solution for a sampled pose"
    }
}

/// IK settings suited to goal sampling: a few restarts per draw, because a failed draw is
/// cheap to replace with another one.
pub fn sampler_ik() -> IkConfig {
    IkConfig {
        restarts: 3,
        ..IkConfig::default()
    }
}

/// A goal configuration whose tool frame is at `target`, by IK from `from`'s configuration
/// (counted as an IK call); `None` when IK does not converge.
#[allow(clippy::too_many_arguments)]
pub fn ik_to(
    scene: &Scene,
    tool: ToolId,
    vars: &[usize],
    target: &Pose,
    from: &GeoState,
    ik: &IkConfig,
    rng: &mut SeededRng,
    stats: &mut Stats,
) -> Option<Vec<f64>> {
    stats.count("ik_calls", 1);
    solve_ik(&scene.robot, tool, vars, target, &from.q, ik, rng)
        .ok()
        .map(|sol| sol.q)
}
