//! The built-in goal samplers of `poses GROUP from SAMPLER(…)` and of the pose, pose set
//! and TSR actions, one file each.

pub mod grasps;
pub mod placements;
pub mod ring;
pub mod tsr;

pub use grasps::{Approach, GraspSampler};
pub use placements::{PLACE_CLEARANCE, PlacementSampler};
pub use ring::RingSampler;
pub use tsr::TsrSampler;

#[cfg(test)]
pub(crate) mod tests {
    use crate::scene::{GeoState, Movable, Region, Scene};
    use ctask_geom::{
        CollisionConfig, JointKind, Pose, RobotBuilder, Shape, VarLimit, Vector3, World,
    };
    use std::collections::BTreeSet;

    /// A six-joint arm (yaw, pitch, pitch, roll, pitch, roll; shoulder 0.3 m up, 0.4 m upper
    /// arm and forearm, tool 0.2 m past the wrist) with a one-finger hand, standing at the
    /// origin before a table (top at z 0.22, centred on (0.45, 0), 0.6 m square). On the
    /// table stand a bottle (a cylinder) and a box turned half a radian; a bin region
    /// (bottom at z 0.1) is to the robot's left.
    pub fn arm6_scene() -> (Scene, GeoState) {
        let mut b = RobotBuilder::new("arm6");
        let names = ["base", "l1", "l2", "l3", "l4", "l5", "l6"];
        for l in names {
            b.link(l);
        }
        b.link("finger");
        let axes = [
            Vector3::z_axis(),
            Vector3::y_axis(),
            Vector3::y_axis(),
            Vector3::z_axis(),
            Vector3::y_axis(),
            Vector3::z_axis(),
        ];
        let offsets = [0.0, 0.3, 0.4, 0.3, 0.1, 0.1];
        for i in 0..6 {
            b.joint(
                format!("j{i}"),
                JointKind::Revolute { axis: axes[i] },
                names[i],
                names[i + 1],
                Pose::translation(0.0, 0.0, offsets[i]),
                vec![VarLimit::new(-2.9, 2.9)],
            );
        }
        b.joint(
            "f",
            JointKind::Prismatic {
                axis: Vector3::y_axis(),
            },
            "l6",
            "finger",
            Pose::translation(0.0, 0.0, 0.1),
            vec![VarLimit::new(0.0, 0.04)],
        );
        b.tool("tcp", "l6", Pose::translation(0.0, 0.0, 0.1));
        b.hand("gripper", &["f"], "tcp");
        b.group("arm", &["j0", "j1", "j2", "j3", "j4", "j5"]);
        let robot = b.build().expect("the test arm is well-formed");
        let mut fixed = World::new();
        fixed
            .add_object(
                "table",
                Shape::cuboid(0.3, 0.3, 0.02),
                World::WORLD,
                Pose::translation(0.45, 0.0, 0.2),
            )
            .expect("table");
        let scene = Scene {
            robot,
            fixed,
            movables: vec![
                Movable {
                    name: "bottle".into(),
                    shape: Shape::cylinder(0.03, 0.06),
                },
                Movable {
                    name: "box".into(),
                    shape: Shape::cuboid(0.02, 0.02, 0.02),
                },
            ],
            regions: vec![Region {
                name: "bin".into(),
                shape: Shape::cuboid(0.1, 0.1, 0.1),
                pose: Pose::translation(0.0, 0.5, 0.2),
            }],
            collision: CollisionConfig::default(),
            max_step: 0.01,
            edge_cost: crate::EdgeCost::default(),
            hull_check: None,
        };
        let s = GeoState {
            q: vec![0.0, 0.3, 0.6, 0.0, 0.5, 0.0, 0.02],
            objects: vec![
                Pose::translation(0.4, 0.1, 0.28),
                Pose::new(Vector3::new(0.5, -0.1, 0.24), Vector3::z() * 0.5),
            ],
            held: vec![None, None],
            facts: BTreeSet::new(),
        };
        (scene, s)
    }
}
