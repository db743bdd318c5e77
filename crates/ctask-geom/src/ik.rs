//! Inverse kinematics for a tool pose: damped least squares on the analytic Jacobian, with
//! joint limits and random restarts, and the same iteration used to project a configuration
//! onto a Task Space Region (CBiRRT's constraint projection). Failure is reported with the
//! best error reached, never hidden.

use crate::fk::{forward_kinematics, joint_frame, tool_pose};
use crate::pose::{Pose, Vector3, pose_is_finite};
use crate::robot::{JointKind, Robot, ToolId, VarLimit};
use crate::tsr::Tsr;
use ctask_index::rng::SeededRng;
use nalgebra::{Matrix6, Vector6};

/// Settings of the solver.
#[derive(Clone, Debug)]
pub struct IkConfig {
    /// Iterations per start configuration.
    pub max_iterations: usize,
    /// Random start configurations tried after the given seed configuration fails.
    pub restarts: usize,
    pub position_tolerance: f64,
    pub orientation_tolerance: f64,
    /// The damping λ of `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`; it keeps steps bounded near singularities.
    pub damping: f64,
    /// Largest joint step (Euclidean norm over the group) per iteration.
    pub max_step: f64,
}

impl Default for IkConfig {
    fn default() -> Self {
        IkConfig {
            max_iterations: 150,
            restarts: 30,
            position_tolerance: 1e-4,
            orientation_tolerance: 1e-3,
            damping: 0.05,
            max_step: 0.3,
        }
    }
}

/// A configuration that reaches the target within tolerance.
#[derive(Clone, Debug)]
pub struct IkSolution {
    /// The full configuration (variables outside the group keep their seed values).
    pub q: Vec<f64>,
    pub position_error: f64,
    pub orientation_error: f64,
    /// 0 when the seed configuration converged, else the restart that did.
    pub restart: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub enum IkError {
    /// The target pose is not finite.
    InvalidTarget,
    /// The seed configuration has the wrong length or non-finite values.
    BadSeed { expected: usize, got: usize },
    /// A group variable index is out of range, or the group is empty.
    BadGroup,
    /// No start configuration converged; the best errors reached are reported.
    NoSolution {
        position_error: f64,
        orientation_error: f64,
    },
}

impl std::fmt::Display for IkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IkError::InvalidTarget => write!(f, "the IK target pose is not finite"),
            IkError::BadSeed { expected, got } => write!(
                f,
                "the IK seed must have {expected} finite values, got {got} values"
            ),
            IkError::BadGroup => write!(f, "the IK joint group is empty or out of range"),
            IkError::NoSolution {
                position_error,
                orientation_error,
            } => write!(
                f,
                "no IK solution within budget (best: {position_error:.3e} m, {orientation_error:.3e} rad)"
            ),
        }
    }
}

impl std::error::Error for IkError {}

/// Writes the 6-row Jacobian of the tool pose (linear velocity on top, angular below, both in
/// the world frame) with respect to the variables `vars`, one column per variable, into `out`.
pub fn tool_jacobian(
    robot: &Robot,
    link_poses: &[Pose],
    tool: ToolId,
    vars: &[usize],
    out: &mut [Vector6<f64>],
) {
    let tp = tool_pose(robot, link_poses, tool).translation.vector;
    let tool_link = robot.tool(tool).link;
    let chain = robot.chain_to(tool_link);
    for (col, &v) in out.iter_mut().zip(vars) {
        *col = Vector6::zeros();
        let jid = robot.var_joint(v);
        if !chain.contains(&jid) {
            continue;
        }
        let j = robot.joint(jid);
        let f = joint_frame(robot, link_poses, jid);
        let k = v - j.first_var;
        let (lin, ang) = match &j.kind {
            JointKind::Fixed => (Vector3::zeros(), Vector3::zeros()),
            JointKind::Revolute { axis } => {
                let a = f.rotation * axis.into_inner();
                (a.cross(&(tp - f.translation.vector)), a)
            }
            JointKind::Prismatic { axis } => (f.rotation * axis.into_inner(), Vector3::zeros()),
            JointKind::Planar => {
                match k {
                    0 => (f.rotation * Vector3::x(), Vector3::zeros()),
                    1 => (f.rotation * Vector3::y(), Vector3::zeros()),
                    _ => {
                        // Yaw turns about the base's own position, which the child link frame
                        // carries.
                        let a = f.rotation * Vector3::z();
                        let c = link_poses[j.child.idx()].translation.vector;
                        (a.cross(&(tp - c)), a)
                    }
                }
            }
        };
        col.fixed_rows_mut::<3>(0).copy_from(&lin);
        col.fixed_rows_mut::<3>(3).copy_from(&ang);
    }
}

/// The error twist that moves `from` towards `to`: position difference and the rotation
/// vector of `to · from⁻¹`, both in the world frame.
fn pose_error(from: &Pose, to: &Pose) -> (Vector3, Vector3) {
    let dp = to.translation.vector - from.translation.vector;
    let dr = (to.rotation * from.rotation.inverse()).scaled_axis();
    (dp, dr)
}

fn clamp_var(l: &VarLimit, v: f64) -> f64 {
    if l.wraps {
        let span = l.hi - l.lo;
        l.lo + (v - l.lo).rem_euclid(span)
    } else {
        v.clamp(l.lo, l.hi)
    }
}

/// One damped least-squares step towards `target`; returns the errors before the step.
fn dls_step(
    robot: &Robot,
    tool: ToolId,
    vars: &[usize],
    limits: &[VarLimit],
    target: &Pose,
    q: &mut [f64],
    link_poses: &mut [Pose],
    jac: &mut [Vector6<f64>],
    cfg: &IkConfig,
) -> (f64, f64) {
    forward_kinematics(robot, q, link_poses);
    let cur = tool_pose(robot, link_poses, tool);
    let (dp, dr) = pose_error(&cur, target);
    let (ep, eo) = (dp.norm(), dr.norm());
    if ep <= cfg.position_tolerance && eo <= cfg.orientation_tolerance {
        return (ep, eo);
    }
    tool_jacobian(robot, link_poses, tool, vars, jac);
    let mut e = Vector6::zeros();
    e.fixed_rows_mut::<3>(0).copy_from(&dp);
    e.fixed_rows_mut::<3>(3).copy_from(&dr);
    let mut a = Matrix6::identity() * (cfg.damping * cfg.damping);
    for c in jac.iter() {
        a += c * c.transpose();
    }
    let Some(ch) = a.cholesky() else {
        return (ep, eo);
    };
    let y = ch.solve(&e);
    let mut norm2 = 0.0;
    for c in jac.iter() {
        let s = c.dot(&y);
        norm2 += s * s;
    }
    let scale = if norm2.sqrt() > cfg.max_step {
        cfg.max_step / norm2.sqrt()
    } else {
        1.0
    };
    for (c, &v) in jac.iter().zip(vars) {
        q[v] = clamp_var(&limits[v], q[v] + scale * c.dot(&y));
    }
    (ep, eo)
}

/// Solves for a configuration placing `tool` at `target`, moving only the variables `vars`.
/// Starts from `seed`, then from random configurations of the group drawn from `rng`.
pub fn solve_ik(
    robot: &Robot,
    tool: ToolId,
    vars: &[usize],
    target: &Pose,
    seed: &[f64],
    cfg: &IkConfig,
    rng: &mut SeededRng,
) -> Result<IkSolution, IkError> {
    if !pose_is_finite(target) {
        return Err(IkError::InvalidTarget);
    }
    if seed.len() != robot.n_vars() || !seed.iter().all(|v| v.is_finite()) {
        return Err(IkError::BadSeed {
            expected: robot.n_vars(),
            got: seed.len(),
        });
    }
    if vars.is_empty()
        || vars.iter().any(|&v| v >= robot.n_vars())
        || tool.idx() >= robot.tools().len()
    {
        return Err(IkError::BadGroup);
    }
    let limits = robot.var_limits();
    let mut link_poses = vec![Pose::identity(); robot.links().len()];
    let mut jac = vec![Vector6::zeros(); vars.len()];
    let mut best = (f64::INFINITY, f64::INFINITY);
    let mut q = seed.to_vec();
    for restart in 0..=cfg.restarts {
        if restart > 0 {
            q.copy_from_slice(seed);
            for &v in vars {
                q[v] = rng.range(limits[v].lo, limits[v].hi);
            }
        } else {
            for &v in vars {
                q[v] = clamp_var(&limits[v], q[v]);
            }
        }
        for _ in 0..cfg.max_iterations {
            let (ep, eo) = dls_step(
                robot,
                tool,
                vars,
                &limits,
                target,
                &mut q,
                &mut link_poses,
                &mut jac,
                cfg,
            );
            if ep + eo < best.0 + best.1 {
                best = (ep, eo);
            }
            if ep <= cfg.position_tolerance && eo <= cfg.orientation_tolerance {
                return Ok(IkSolution {
                    q,
                    position_error: ep,
                    orientation_error: eo,
                    restart,
                });
            }
        }
    }
    Err(IkError::NoSolution {
        position_error: best.0,
        orientation_error: best.1,
    })
}

/// Moves `q` (only the variables `vars`) until the tool pose lies in `tsr` within
/// `tolerance`, by damped least-squares steps towards the region's nearest pose. Returns the
/// final distance to the region, or `None` when the iteration budget ran out first.
pub fn project_to_tsr(
    robot: &Robot,
    tool: ToolId,
    vars: &[usize],
    tsr: &Tsr,
    q: &mut [f64],
    tolerance: f64,
    cfg: &IkConfig,
) -> Option<f64> {
    if q.len() != robot.n_vars() || !q.iter().all(|v| v.is_finite()) || vars.is_empty() {
        return None;
    }
    let limits = robot.var_limits();
    let mut link_poses = vec![Pose::identity(); robot.links().len()];
    let mut jac = vec![Vector6::zeros(); vars.len()];
    // The target moves with the pose, so the solver's own tolerances are replaced by the
    // region distance.
    let inner = IkConfig {
        position_tolerance: 0.0,
        orientation_tolerance: 0.0,
        ..cfg.clone()
    };
    for _ in 0..cfg.max_iterations {
        forward_kinematics(robot, q, &mut link_poses);
        let cur = tool_pose(robot, &link_poses, tool);
        let d = tsr.distance(&cur);
        if d <= tolerance {
            return Some(d);
        }
        let target = tsr.nearest_pose(&cur);
        dls_step(
            robot,
            tool,
            vars,
            &limits,
            &target,
            q,
            &mut link_poses,
            &mut jac,
            &inner,
        );
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{RobotBuilder, VarLimit};

    /// A 6-DOF spatial arm (yaw, pitch, pitch, roll, pitch, roll) with a tool 0.1 past the
    /// last joint.
    pub(crate) fn arm6() -> Robot {
        let mut b = RobotBuilder::new("arm6");
        for l in ["base", "l1", "l2", "l3", "l4", "l5", "l6"] {
            b.link(l);
        }
        let axes = [
            Vector3::z_axis(),
            Vector3::y_axis(),
            Vector3::y_axis(),
            Vector3::z_axis(),
            Vector3::y_axis(),
            Vector3::z_axis(),
        ];
        let offs = [0.0, 0.3, 0.4, 0.3, 0.1, 0.1];
        let names = ["l1", "l2", "l3", "l4", "l5", "l6"];
        let mut parent = "base";
        for i in 0..6 {
            b.joint(
                format!("j{i}"),
                JointKind::Revolute { axis: axes[i] },
                parent,
                names[i],
                Pose::translation(0.0, 0.0, offs[i]),
                vec![VarLimit::new(-2.9, 2.9)],
            );
            parent = names[i];
        }
        b.tool("tcp", "l6", Pose::translation(0.0, 0.0, 0.1));
        b.build().expect("valid arm")
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let r = arm6();
        let tool = r.tool_by_name("tcp").expect("exists");
        let vars: Vec<usize> = (0..6).collect();
        let q = [0.3, -0.5, 0.9, 0.2, -0.7, 0.4];
        let mut lp = vec![Pose::identity(); r.links().len()];
        forward_kinematics(&r, &q, &mut lp);
        let mut jac = vec![Vector6::zeros(); 6];
        tool_jacobian(&r, &lp, tool, &vars, &mut jac);
        let p0 = tool_pose(&r, &lp, tool);
        let h = 1e-6;
        for v in 0..6 {
            let mut q2 = q;
            q2[v] += h;
            forward_kinematics(&r, &q2, &mut lp);
            let p1 = tool_pose(&r, &lp, tool);
            let (dp, dr) = pose_error(&p0, &p1);
            let mut fd = Vector6::zeros();
            fd.fixed_rows_mut::<3>(0).copy_from(&(dp / h));
            fd.fixed_rows_mut::<3>(3).copy_from(&(dr / h));
            assert!(
                (fd - jac[v]).norm() < 1e-5,
                "column {v}: {fd} vs {}",
                jac[v]
            );
        }
    }

    #[test]
    fn ik_round_trips() {
        let r = arm6();
        let tool = r.tool_by_name("tcp").expect("exists");
        let vars: Vec<usize> = (0..6).collect();
        let mut rng = SeededRng::new(4);
        let mut lp = vec![Pose::identity(); r.links().len()];
        let cfg = IkConfig::default();
        for _ in 0..20 {
            let q: Vec<f64> = (0..6).map(|_| rng.range(-2.0, 2.0)).collect();
            forward_kinematics(&r, &q, &mut lp);
            let target = tool_pose(&r, &lp, tool);
            let sol = solve_ik(&r, tool, &vars, &target, &vec![0.0; 6], &cfg, &mut rng)
                .expect("a reachable target");
            forward_kinematics(&r, &sol.q, &mut lp);
            let got = tool_pose(&r, &lp, tool);
            assert!((got.translation.vector - target.translation.vector).norm() <= 1e-4);
            assert!(got.rotation.angle_to(&target.rotation) <= 1e-3);
            assert!(sol.q.iter().all(|v| v.abs() <= 2.9));
        }
    }

    #[test]
    fn unreachable_and_invalid_targets_fail_honestly() {
        let r = arm6();
        let tool = r.tool_by_name("tcp").expect("exists");
        let vars: Vec<usize> = (0..6).collect();
        let mut rng = SeededRng::new(1);
        let cfg = IkConfig {
            restarts: 3,
            ..IkConfig::default()
        };
        let far = Pose::translation(5.0, 0.0, 0.0);
        match solve_ik(&r, tool, &vars, &far, &[0.0; 6], &cfg, &mut rng) {
            Err(IkError::NoSolution { position_error, .. }) => assert!(position_error > 3.0),
            other => panic!("expected no solution, got {other:?}"),
        }
        let nan = Pose::translation(f64::NAN, 0.0, 0.0);
        assert_eq!(
            solve_ik(&r, tool, &vars, &nan, &[0.0; 6], &cfg, &mut rng).err(),
            Some(IkError::InvalidTarget)
        );
        assert!(matches!(
            solve_ik(&r, tool, &vars, &far, &[0.0; 5], &cfg, &mut rng),
            Err(IkError::BadSeed { .. })
        ));
        assert_eq!(
            solve_ik(&r, tool, &[9], &far, &[0.0; 6], &cfg, &mut rng).err(),
            Some(IkError::BadGroup)
        );
    }

    #[test]
    fn projection_reaches_the_region() {
        let r = arm6();
        let tool = r.tool_by_name("tcp").expect("exists");
        let vars: Vec<usize> = (0..6).collect();
        // Tool anywhere on a horizontal disc-like box at height 0.6, any yaw, pointing down
        // within 0.1 rad.
        let tsr = Tsr::new(
            Pose::new(
                Vector3::new(0.4, 0.0, 0.6),
                Vector3::x() * std::f64::consts::PI,
            ),
            Pose::identity(),
            [
                [-0.1, 0.1],
                [-0.1, 0.1],
                [0.0, 0.0],
                [-0.1, 0.1],
                [-0.1, 0.1],
                [-std::f64::consts::PI, std::f64::consts::PI],
            ],
        )
        .expect("valid");
        let mut q = vec![0.1, 0.4, 0.8, 0.0, 0.6, 0.0];
        let d = project_to_tsr(&r, tool, &vars, &tsr, &mut q, 1e-4, &IkConfig::default())
            .expect("projection converges");
        assert!(d <= 1e-4);
        let mut lp = vec![Pose::identity(); r.links().len()];
        forward_kinematics(&r, &q, &mut lp);
        assert!(tsr.distance(&tool_pose(&r, &lp, tool)) <= 1e-4);
    }
}
