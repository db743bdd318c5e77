//! Forward kinematics: the world pose of every link for a configuration, in one pass over the
//! topologically sorted joints. Writes into a caller-provided slice, so the hot path (one call
//! per validity check) allocates nothing.

use crate::pose::{Frame, Pose, Vector3};
use crate::robot::{Joint, JointKind, Robot, ToolId};
use nalgebra::{Translation3, UnitQuaternion};

/// A joint compiled for [`forward_frames`]: the origin as a matrix frame, and the motion in
/// the cheapest form that is exact for it.
#[derive(Clone, Debug)]
pub(crate) struct FkStep {
    parent: usize,
    child: usize,
    var: usize,
    origin: Frame,
    /// The origin has no rotation, so composing it is a translation only.
    origin_translation_only: bool,
    motion: Motion,
}

#[derive(Clone, Debug)]
enum Motion {
    None,
    /// Rotation about a coordinate axis (`axis` 0, 1, 2 for x, y, z; `sign` ±1): only two
    /// columns of the rotation mix.
    Principal {
        axis: usize,
        sign: f64,
    },
    General(nalgebra::Unit<Vector3>),
    Slide(Vector3),
    Planar,
}

impl FkStep {
    pub(crate) fn new(j: &Joint) -> Self {
        let motion = match &j.kind {
            JointKind::Fixed => Motion::None,
            JointKind::Revolute { axis } => {
                let a = axis.into_inner();
                match (0..3).find(|&k| {
                    (a[k].abs() - 1.0).abs() < 1e-15 && (0..3).all(|m| m == k || a[m] == 0.0)
                }) {
                    Some(k) => Motion::Principal {
                        axis: k,
                        sign: a[k].signum(),
                    },
                    None => Motion::General(*axis),
                }
            }
            JointKind::Prismatic { axis } => Motion::Slide(axis.into_inner()),
            JointKind::Planar => Motion::Planar,
        };
        FkStep {
            parent: j.parent.idx(),
            child: j.child.idx(),
            var: j.first_var,
            origin: Frame::from_pose(&j.origin),
            origin_translation_only: j.origin.rotation.angle() == 0.0,
            motion,
        }
    }

    /// The child's frame from the parent's. Built from column values rather than updated in
    /// place: narrow scalar stores followed by wide loads of the same frame stall the store
    /// buffer, and this runs once per joint per validity check.
    #[inline(always)]
    fn apply(&self, parent: &Frame, q: &[f64]) -> Frame {
        let f = if self.origin_translation_only {
            parent.translated(&self.origin.pos)
        } else {
            parent.mul(&self.origin)
        };
        match &self.motion {
            Motion::None => f,
            Motion::Principal { axis, sign } => rotated(&f, *axis, sign * q[self.var]),
            Motion::General(axis) => Frame {
                rot: f.rot * nalgebra::Rotation3::from_axis_angle(axis, q[self.var]).into_inner(),
                pos: f.pos,
            },
            Motion::Slide(axis) => Frame {
                rot: f.rot,
                pos: f.pos + f.rot * (axis * q[self.var]),
            },
            Motion::Planar => {
                let moved = Frame {
                    rot: f.rot,
                    pos: f.pos + f.rot * Vector3::new(q[self.var], q[self.var + 1], 0.0),
                };
                rotated(&moved, 2, q[self.var + 2])
            }
        }
    }
}

/// `(sin x, cos x)` without a libm call: every joint of every validity check needs one, and
/// libm's `sincos` was a fifth of a planar-arm check. The angle is reduced by multiples of
/// pi/2 with pi/2 split into three parts of at most 33 significant bits (so each product with
/// the quotient is exact for |x| < 1e5), then the Taylor series of sin and cos on
/// [-pi/4, pi/4] through x^17 and x^18, whose truncation error is below 1e-19. The result is
/// within a few ulps of libm; other inputs (huge, infinite, NaN) go to libm.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    const P1: f64 = 1.5707963267341256;
    const P2: f64 = 6.077100506303966e-11;
    const P3: f64 = 2.0222662487959506e-21;
    // Adding and subtracting 1.5 * 2^52 rounds to the nearest integer with plain adds (no
    // rounding instruction is guaranteed on baseline x86-64).
    const ROUND: f64 = 6755399441055744.0;
    if !(x.abs() <= 1.0e5) {
        return x.sin_cos();
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let r2 = r * r;
    let sp = -1.0 / 6.0
        + r2 * (1.0 / 120.0
            + r2 * (-1.0 / 5040.0
                + r2 * (1.0 / 362880.0
                    + r2 * (-1.0 / 39916800.0
                        + r2 * (1.0 / 6227020800.0
                            + r2 * (-1.0 / 1307674368000.0 + r2 * (1.0 / 355687428096000.0)))))));
    let cp = 1.0 / 24.0
        + r2 * (-1.0 / 720.0
            + r2 * (1.0 / 40320.0
                + r2 * (-1.0 / 3628800.0
                    + r2 * (1.0 / 479001600.0
                        + r2 * (-1.0 / 87178291200.0
                            + r2 * (1.0 / 20922789888000.0 + r2 * (-1.0 / 6402373705728000.0)))))));
    let s = r + r * r2 * sp;
    let c = 1.0 - 0.5 * r2 + r2 * r2 * cp;
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `f * R_axis(angle)`: rotating about coordinate axis `axis` mixes the other two columns.
#[inline(always)]
fn rotated(f: &Frame, axis: usize, angle: f64) -> Frame {
    let (s, c) = sin_cos(angle);
    let c0 = f.rot.column(0).into_owned();
    let c1 = f.rot.column(1).into_owned();
    let c2 = f.rot.column(2).into_owned();
    let cols = match axis {
        0 => [c0, c1 * c + c2 * s, c2 * c - c1 * s],
        1 => [c0 * c - c2 * s, c1, c2 * c + c0 * s],
        _ => [c0 * c + c1 * s, c1 * c - c0 * s, c2],
    };
    Frame {
        rot: crate::pose::Matrix3::from_columns(&cols),
        pos: f.pos,
    }
}

/// Forward kinematics in matrix frames, the form collision checking uses. Same contract as
/// [`forward_kinematics`].
#[inline]
pub fn forward_frames(robot: &Robot, q: &[f64], out: &mut [Frame]) {
    debug_assert_eq!(q.len(), robot.n_vars(), "configuration length");
    debug_assert_eq!(out.len(), robot.links().len(), "output length");
    out[robot.root().idx()] = Frame::from_pose(&robot.base_pose);
    for st in &robot.steps {
        out[st.child] = st.apply(&out[st.parent], q);
    }
}

/// The parent and child link of joint `step` (in topological order).
#[inline]
pub(crate) fn step_links(robot: &Robot, step: usize) -> (usize, usize) {
    let st = &robot.steps[step];
    (st.parent, st.child)
}

/// The child frame of joint `step` given its parent's frame, for callers that test each link
/// as soon as its frame is known and keep the previous frame in registers.
#[inline(always)]
pub(crate) fn step_frame(robot: &Robot, step: usize, parent: &Frame, q: &[f64]) -> Frame {
    robot.steps[step].apply(parent, q)
}

/// The motion a joint applies for its variables `q` (as many as the joint has).
#[inline]
pub fn joint_motion(kind: &JointKind, q: &[f64]) -> Pose {
    match kind {
        JointKind::Fixed => Pose::identity(),
        JointKind::Revolute { axis } => Pose::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(axis, q[0]),
        ),
        JointKind::Prismatic { axis } => Pose::from_parts(
            Translation3::from(axis.into_inner() * q[0]),
            UnitQuaternion::identity(),
        ),
        JointKind::Planar => Pose::from_parts(
            Translation3::new(q[0], q[1], 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[2]),
        ),
    }
}

/// Writes the world pose of every link (indexed by `LinkId`) into `out`.
///
/// `q` must hold `robot.n_vars()` values and `out` `robot.links().len()` poses; both are
/// sized by the caller from the same robot, so a mismatch is a programming error.
#[inline]
pub fn forward_kinematics(robot: &Robot, q: &[f64], out: &mut [Pose]) {
    debug_assert_eq!(q.len(), robot.n_vars(), "configuration length");
    debug_assert_eq!(out.len(), robot.links().len(), "output length");
    out[robot.root().idx()] = robot.base_pose;
    for j in robot.joints() {
        let parent = out[j.parent.idx()];
        let dof = j.kind.dof();
        out[j.child.idx()] = if dof == 0 {
            parent * j.origin
        } else {
            parent * j.origin * joint_motion(&j.kind, &q[j.first_var..j.first_var + dof])
        };
    }
}

/// Forward kinematics for many configurations at once: `qs` holds them back to back and
/// `out` receives `robot.links().len()` poses per configuration.
pub fn forward_kinematics_batch(robot: &Robot, qs: &[f64], out: &mut [Pose]) {
    let n = robot.n_vars().max(1);
    let l = robot.links().len();
    for (q, o) in qs.chunks_exact(n).zip(out.chunks_exact_mut(l)) {
        forward_kinematics(robot, &q[..robot.n_vars()], o);
    }
}

/// The world pose of a tool frame, given the link poses from [`forward_kinematics`].
#[inline]
pub fn tool_pose(robot: &Robot, link_poses: &[Pose], tool: ToolId) -> Pose {
    let t = robot.tool(tool);
    link_poses[t.link.idx()] * t.offset
}

/// The pose of a joint's frame before its own motion (parent link pose times origin): the
/// frame its axis is expressed in.
#[inline]
pub fn joint_frame(robot: &Robot, link_poses: &[Pose], joint: crate::robot::JointId) -> Pose {
    let j = robot.joint(joint);
    link_poses[j.parent.idx()] * j.origin
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{RobotBuilder, VarLimit};
    use std::f64::consts::FRAC_PI_2;

    /// A two-link planar arm on a mobile base, with a fixed tool.
    pub(crate) fn base_arm() -> Robot {
        let mut b = RobotBuilder::new("base_arm");
        b.link("world")
            .link("base")
            .link("l1")
            .link("l2")
            .link("flange");
        b.joint(
            "base",
            JointKind::Planar,
            "world",
            "base",
            Pose::identity(),
            VarLimit::planar(5.0),
        );
        let z = JointKind::Revolute {
            axis: Vector3::z_axis(),
        };
        b.joint(
            "j1",
            z.clone(),
            "base",
            "l1",
            Pose::identity(),
            vec![VarLimit::new(-3.0, 3.0)],
        );
        b.joint(
            "j2",
            z,
            "l1",
            "l2",
            Pose::translation(1.0, 0.0, 0.0),
            vec![VarLimit::new(-3.0, 3.0)],
        );
        b.joint(
            "tip",
            JointKind::Fixed,
            "l2",
            "flange",
            Pose::translation(1.0, 0.0, 0.0),
            vec![],
        );
        b.tool("tcp", "flange", Pose::translation(0.0, 0.0, 0.1));
        b.build().expect("valid test robot")
    }

    #[test]
    fn planar_arm_known_configurations() {
        let r = base_arm();
        let mut out = vec![Pose::identity(); r.links().len()];
        let flange = r.link_by_name("flange").expect("exists").idx();
        forward_kinematics(&r, &[0.0, 0.0, 0.0, 0.0, 0.0], &mut out);
        assert!((out[flange].translation.vector - Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-12);
        forward_kinematics(&r, &[0.0, 0.0, 0.0, FRAC_PI_2, 0.0], &mut out);
        assert!((out[flange].translation.vector - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-12);
        forward_kinematics(&r, &[0.0, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2], &mut out);
        assert!((out[flange].translation.vector - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-12);
        // Base moved to (1, 2) and turned a quarter: the arm now points along +y from there.
        forward_kinematics(&r, &[1.0, 2.0, FRAC_PI_2, 0.0, 0.0], &mut out);
        assert!((out[flange].translation.vector - Vector3::new(1.0, 4.0, 0.0)).norm() < 1e-12);
        let tcp = tool_pose(&r, &out, r.tool_by_name("tcp").expect("exists"));
        assert!((tcp.translation.vector - Vector3::new(1.0, 4.0, 0.1)).norm() < 1e-12);
    }

    #[test]
    fn matrix_frames_agree_with_quaternion_poses() {
        use crate::robot::RobotBuilder;
        let mut b = RobotBuilder::new("mixed");
        for l in ["a", "b", "c", "d", "e", "f"] {
            b.link(l);
        }
        let tilted = Pose::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.3, -0.2, 0.5));
        let general = nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5));
        b.joint(
            "p",
            JointKind::Planar,
            "a",
            "b",
            tilted,
            VarLimit::planar(5.0),
        );
        b.joint(
            "x",
            JointKind::Revolute {
                axis: -Vector3::x_axis(),
            },
            "b",
            "c",
            Pose::translation(0.0, 0.0, 0.4),
            vec![VarLimit::new(-3.0, 3.0)],
        );
        b.joint(
            "g",
            JointKind::Revolute { axis: general },
            "c",
            "d",
            tilted,
            vec![VarLimit::new(-3.0, 3.0)],
        );
        b.joint(
            "s",
            JointKind::Prismatic { axis: general },
            "d",
            "e",
            Pose::identity(),
            vec![VarLimit::new(0.0, 1.0)],
        );
        b.joint(
            "y",
            JointKind::Revolute {
                axis: Vector3::y_axis(),
            },
            "e",
            "f",
            tilted,
            vec![VarLimit::new(-3.0, 3.0)],
        );
        b.base_pose(Pose::new(
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 0.0, 0.7),
        ));
        let r = b.build().expect("valid");
        let mut rng = ctask_index::rng::SeededRng::new(8);
        let mut poses = vec![Pose::identity(); r.links().len()];
        let mut frames = vec![Frame::identity(); r.links().len()];
        for _ in 0..100 {
            let q: Vec<f64> = (0..r.n_vars()).map(|_| rng.range(-2.0, 2.0)).collect();
            forward_kinematics(&r, &q, &mut poses);
            forward_frames(&r, &q, &mut frames);
            for (p, f) in poses.iter().zip(&frames) {
                let pf = Frame::from_pose(p);
                assert!((pf.rot - f.rot).norm() < 1e-12 && (pf.pos - f.pos).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn sin_cos_matches_libm() {
        let mut rng = ctask_index::rng::SeededRng::new(12);
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let x = if i % 2 == 0 {
                rng.range(-7.0, 7.0)
            } else {
                rng.range(-1e4, 1e4)
            };
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            worst = worst.max((s - ls).abs()).max((c - lc).abs());
        }
        assert!(worst < 1e-15, "worst difference {worst:e}");
        // Exact quadrant points and the libm fallbacks.
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!((sin_cos(std::f64::consts::FRAC_PI_2).0 - 1.0).abs() < 1e-16);
        assert!(sin_cos(f64::NAN).0.is_nan());
        let (s, c) = sin_cos(1e9);
        assert_eq!((s, c), 1e9f64.sin_cos());
    }

    #[test]
    fn prismatic_and_batch() {
        let mut b = RobotBuilder::new("slider");
        b.link("a").link("b");
        b.joint(
            "p",
            JointKind::Prismatic {
                axis: Vector3::y_axis(),
            },
            "a",
            "b",
            Pose::translation(0.0, 0.0, 1.0),
            vec![VarLimit::new(0.0, 1.0)],
        );
        let r = b.build().expect("valid");
        let mut out = vec![Pose::identity(); 2 * 2];
        forward_kinematics_batch(&r, &[0.25, 0.75], &mut out);
        assert!((out[1].translation.vector - Vector3::new(0.0, 0.25, 1.0)).norm() < 1e-12);
        assert!((out[3].translation.vector - Vector3::new(0.0, 0.75, 1.0)).norm() < 1e-12);
    }
}
