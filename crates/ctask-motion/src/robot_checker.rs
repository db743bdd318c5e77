//! The geometric validity checker: a joint group's state is written into a full robot
//! configuration (the other joints held at a rest configuration), then forward kinematics and
//! ctask-geom's collision model decide. Also the state space of a joint group, and a
//! [`Constraint`] that keeps a tool in a Task Space Region.

use crate::cbirrt::Constraint;
use crate::joint_space::{JointSpace, SpaceError};
use crate::se2_space::Se2Space;
use crate::space::AnySpace;
use crate::validity::ValidityChecker;
use ctask_geom::ik::project_to_tsr;
use ctask_geom::{
    CollisionModel, CollisionWorkspace, IkConfig, JointKind, Pose, Robot, ToolId, Tsr, VarLimit,
};

/// Checks group states of `robot` against `model`.
#[derive(Debug)]
pub struct RobotChecker<'a> {
    robot: &'a Robot,
    model: &'a CollisionModel,
    ws: CollisionWorkspace,
    q: Vec<f64>,
    vars: Vec<usize>,
    limits: Vec<VarLimit>,
}

impl<'a> RobotChecker<'a> {
    /// `vars` are the robot variables the planning state holds, in order; `rest` is the full
    /// configuration the other variables keep.
    pub fn new(
        robot: &'a Robot,
        model: &'a CollisionModel,
        vars: Vec<usize>,
        rest: Vec<f64>,
    ) -> Result<Self, String> {
        if rest.len() != robot.n_vars() {
            return Err(format!(
                "the rest configuration needs {} values, got {}",
                robot.n_vars(),
                rest.len()
            ));
        }
        if let Some(v) = vars.iter().find(|&&v| v >= robot.n_vars()) {
            return Err(format!("variable {v} is out of range"));
        }
        let all = robot.var_limits();
        Ok(RobotChecker {
            robot,
            model,
            ws: model.workspace(),
            q: rest,
            limits: vars.iter().map(|&v| all[v]).collect(),
            vars,
        })
    }
}

impl ValidityChecker for RobotChecker<'_> {
    #[inline]
    fn is_valid(&mut self, s: &[f64]) -> bool {
        if s.len() != self.vars.len() {
            return false;
        }
        for (k, (&v, l)) in s.iter().zip(&self.limits).enumerate() {
            // Outside the joint limits or NaN: invalid, whatever the geometry says.
            if !(if l.wraps {
                v.is_finite()
            } else {
                l.contains(v)
            }) {
                return false;
            }
            self.q[self.vars[k]] = v;
        }
        !self
            .model
            .config_in_collision(self.robot, &self.q, &mut self.ws)
    }
}

/// The state space of a joint group given by its robot variables: SE(2) when the group is
/// exactly a planar (mobile base) joint, a joint box otherwise (with continuous joints
/// wrapping).
pub fn group_space(
    robot: &Robot,
    vars: &[usize],
    max_step: f64,
    max_step_theta: f64,
) -> Result<AnySpace, SpaceError> {
    if vars.len() == 3 {
        let j = robot.joint(robot.var_joint(vars[0]));
        if j.kind == JointKind::Planar && vars == [j.first_var, j.first_var + 1, j.first_var + 2] {
            return Ok(AnySpace::Se2(Se2Space::new(
                [j.limits[0].lo, j.limits[0].hi],
                [j.limits[1].lo, j.limits[1].hi],
                max_step,
                max_step_theta,
            )?));
        }
    }
    let all = robot.var_limits();
    let bounds: Vec<[f64; 2]> = vars.iter().map(|&v| [all[v].lo, all[v].hi]).collect();
    let wraps: Vec<bool> = vars.iter().map(|&v| all[v].wraps).collect();
    Ok(AnySpace::Joint(JointSpace::with_wraps(
        &bounds, &wraps, max_step,
    )?))
}

/// Keeps a tool inside a TSR while the group moves (CBiRRT's path constraint).
#[derive(Debug)]
pub struct TsrConstraint<'a> {
    pub robot: &'a Robot,
    pub tool: ToolId,
    pub vars: Vec<usize>,
    pub tsr: Tsr,
    pub rest: Vec<f64>,
    pub ik: IkConfig,
    pub tol: f64,
    link_poses: Vec<Pose>,
}

impl<'a> TsrConstraint<'a> {
    pub fn new(
        robot: &'a Robot,
        tool: ToolId,
        vars: Vec<usize>,
        tsr: Tsr,
        rest: Vec<f64>,
        tol: f64,
    ) -> Self {
        TsrConstraint {
            robot,
            tool,
            vars,
            tsr,
            rest,
            ik: IkConfig {
                max_iterations: 50,
                ..IkConfig::default()
            },
            tol,
            link_poses: vec![Pose::identity(); robot.links().len()],
        }
    }

    fn full(&self, s: &[f64]) -> Vec<f64> {
        let mut q = self.rest.clone();
        for (k, &v) in self.vars.iter().enumerate() {
            q[v] = s[k];
        }
        q
    }
}

impl Constraint for TsrConstraint<'_> {
    fn distance(&mut self, s: &[f64]) -> f64 {
        let q = self.full(s);
        ctask_geom::forward_kinematics(self.robot, &q, &mut self.link_poses);
        self.tsr.distance(&ctask_geom::tool_pose(
            self.robot,
            &self.link_poses,
            self.tool,
        ))
    }

    fn project(&mut self, s: &mut [f64]) -> bool {
        let mut q = self.full(s);
        let group: Vec<usize> = self.vars.clone();
        match project_to_tsr(
            self.robot, self.tool, &group, &self.tsr, &mut q, self.tol, &self.ik,
        ) {
            Some(_) => {
                for (k, &v) in self.vars.iter().enumerate() {
                    s[k] = q[v];
                }
                true
            }
            None => false,
        }
    }

    fn tolerance(&self) -> f64 {
        self.tol
    }
}
