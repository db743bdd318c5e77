//! The Task Space Region sampler (thesis §3.2.2–3.2.4): a tool pose drawn from a region
//! placed in the start state's geometry, reached by IK. The pose action is a region of one
//! pose, the sampled pose set a region free in some coordinates. While the tool's link holds
//! an object, the region is the held object's (a place region describes where the object
//! goes); the tool's target follows from the grasp.

use crate::geo::reach::PoseRegion;
use crate::geo::sampler::GoalSampler;
use crate::geo::scene::{GeoState, Scene};
use crate::stats::Stats;
use ctask_geom::{IkConfig, SeededRng, ToolId, project_to_tsr, solve_ik};

/// Goal configurations whose tool frame lies in a pose region.
#[derive(Clone, Debug)]
pub struct TsrSampler {
    pub tool: ToolId,
    pub region: PoseRegion,
    pub ik: IkConfig,
}

/// How close to the region a projected tool pose must come (metres and radians mixed, as in
/// [`ctask_geom::Tsr::distance`]).
const PROJECTION_TOLERANCE: f64 = 1e-4;

impl GoalSampler for TsrSampler {
    fn sample(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        vars: &[usize],
        rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<Vec<f64>> {
        let mut tsr = self.region.tsr(scene, from)?;
        let tool = scene.robot.tool(self.tool);
        if let Some(h) = from.held.iter().flatten().find(|h| h.link == tool.link) {
            // object = link · rel and tool = link · offset, so tool = object · rel⁻¹ · offset.
            tsr.offset = tsr.offset * h.rel.inverse() * tool.offset;
        }
        stats.count("ik_calls", 1);
        // Exact IK to a pose drawn from the region suits arms with enough joints; an arm
        // that cannot match every drawn pose instead moves from a random configuration of
        // its group until its tool lies in the region.
        let pose = tsr.sample(rng);
        if let Ok(sol) = solve_ik(&scene.robot, self.tool, vars, &pose, &from.q, &self.ik, rng) {
            return Some(sol.q);
        }
        let limits = scene.robot.var_limits();
        let mut q = from.q.clone();
        for v in vars {
            let l = limits.get(*v)?;
            q[*v] = rng.range(l.lo, l.hi);
        }
        let d = project_to_tsr(
            &scene.robot,
            self.tool,
            vars,
            &tsr,
            &mut q,
            PROJECTION_TOLERANCE,
            &self.ik,
        )?;
        (d <= PROJECTION_TOLERANCE).then_some(q)
    }
}
