//! The built-in samplers and planners, registered by the names the checker knows
//! (`ctask_check::ctask::builtins`).

use crate::registry::{Registry, SamplerArg, SamplerRequest};
use ctask_geom::IkConfig;
use ctask_robot::{
    Approach, EntityRef, GoalSampler, GraspSampler, MotionPlannerKind, PlacementSampler,
    RingSampler,
};

fn ik() -> IkConfig {
    // A few restarts per draw: a failed draw is cheap to replace with another one.
    IkConfig {
        restarts: 3,
        ..IkConfig::default()
    }
}

fn movable(e: EntityRef, what: &str) -> Result<usize, String> {
    match e {
        EntityRef::Movable(i) => Ok(i),
        _ => Err(format!("{what} must be a movable object")),
    }
}

fn ring(r: &SamplerRequest<'_>) -> Result<Box<dyn GoalSampler>, String> {
    let Some(SamplerArg::Entity(around)) = r.option("around") else {
        return Err("ring needs `around: ENTITY`".into());
    };
    let Some(SamplerArg::Range(lo, hi)) = r.option("radius") else {
        return Err("ring needs `radius: LO..HI`".into());
    };
    let facing = match r.option("facing") {
        Some(SamplerArg::Entity(e)) => *e,
        _ => *around,
    };
    if r.vars.len() != 3 {
        return Err("ring samples poses of a planar base; the group must be the base".into());
    }
    Ok(Box::new(RingSampler {
        around: *around,
        facing,
        radius: [*lo, *hi],
    }))
}

fn tool(r: &SamplerRequest<'_>, sampler: &str) -> Result<ctask_geom::ToolId, String> {
    r.tool
        .ok_or_else(|| format!("{sampler} places a hand, and the group moves no hand"))
}

fn grasps(r: &SamplerRequest<'_>) -> Result<Box<dyn GoalSampler>, String> {
    let object = movable(
        *r.entities.first().ok_or("grasps needs an object")?,
        "the object to grasp",
    )?;
    let approach = match r.option("approach") {
        None => Approach::Any,
        Some(SamplerArg::Word(w)) if w == "side" => Approach::Side,
        Some(SamplerArg::Word(w)) if w == "top" => Approach::Top,
        Some(SamplerArg::Word(w)) if w == "any" => Approach::Any,
        Some(other) => return Err(format!("unknown approach {other:?}")),
    };
    Ok(Box::new(GraspSampler {
        tool: tool(r, "grasps")?,
        object,
        approach,
        ik: ik(),
    }))
}

fn placements(r: &SamplerRequest<'_>) -> Result<Box<dyn GoalSampler>, String> {
    let (Some(o), Some(onto)) = (r.entities.first(), r.entities.get(1)) else {
        return Err("placements needs an object and a target".into());
    };
    Ok(Box::new(PlacementSampler {
        tool: tool(r, "placements")?,
        object: movable(*o, "the object to place")?,
        onto: *onto,
        ik: ik(),
    }))
}

pub fn register(r: &mut Registry) {
    r.sampler("ring", ring)
        .sampler("grasps", grasps)
        .sampler("placements", placements)
        .planner("birrt", MotionPlannerKind::RrtConnect)
        .planner("rrt", MotionPlannerKind::Rrt)
        .planner("prm", MotionPlannerKind::Prm)
        .planner("cbirrt", MotionPlannerKind::CbiRrt)
        .planner("direct", MotionPlannerKind::Direct);
}
