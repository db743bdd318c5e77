//! Detach (a virtual action): a held object is released where the hand holds it; with a
//! support it is first lowered onto the support's top as it is in this state (the gap left
//! for collision-free placing closes, to [`REST_GAP`]), provided the drop is small and it
//! does not end below the world's floor.

use super::extent::extent_along;
use super::scene::{EntityRef, GeoState, Scene, Segment};
use ctask_core::actions::EdgeSolver;
use ctask_core::stats::Stats;
use ctask_index::rng::SeededRng;

/// How far above its support a released object rests: objects do not start a motion in
/// contact with what they stand on.
pub const REST_GAP: f64 = 0.001;

#[derive(Clone, Debug)]
pub struct DetachSolver {
    pub object: usize,
    /// What the object is put down on, if anything.
    pub onto: Option<EntityRef>,
    /// The largest drop allowed onto the support, in metres.
    pub max_drop: f64,
}

impl EdgeSolver<Scene> for DetachSolver {
    fn solve(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        _rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        if from.held.get(self.object)?.is_none() {
            stats.failure("the object is not held");
            return None;
        }
        let mut pose = scene.object_poses(from)[self.object];
        if let Some(onto) = self.onto {
            let (shape, at) = scene.entity_geometry(from, onto);
            let top = extent_along(&shape, &at, &ctask_geom::Vector3::z())[1];
            let own = &scene.movables.get(self.object)?.shape;
            let bottom = extent_along(own, &pose, &ctask_geom::Vector3::z())[0];
            let drop = bottom - (top + REST_GAP);
            if !(-REST_GAP..=self.max_drop).contains(&drop) {
                stats.failure(if drop < 0.0 {
                    format!(
                        "the object's bottom is {:.3} m below the support's top",
                        -drop
                    )
                } else {
                    format!(
                        "the object would drop {drop:.3} m onto the support (at most {:.3} m)",
                        self.max_drop
                    )
                });
                return None;
            }
            pose.translation.vector.z -= drop;
        }
        // An object may rest on the floor but never below it (on a surface sunk into it).
        if let Some(floor) = scene.fixed.floor() {
            let own = &scene.movables.get(self.object)?.shape;
            let bottom = extent_along(own, &pose, &ctask_geom::Vector3::z())[0];
            if bottom < floor {
                stats.failure(format!(
                    "the object would rest {:.3} m below the floor",
                    floor - bottom
                ));
                return None;
            }
        }
        let mut to = from.clone();
        to.held[self.object] = None;
        to.objects[self.object] = pose;
        Some((
            to,
            Segment::Detach {
                object: self.object,
                pose,
            },
        ))
    }

    fn deterministic(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attach::AttachSolver;
    use crate::scene::tests::arm_scene;

    #[test]
    fn attach_then_detach_moves_the_object_with_the_hand() {
        let (scene, mut start) = arm_scene();
        let tool = scene.robot.tool_by_name("tcp").expect("tcp");
        // Put the cube at the tool frame: (0.7, 0, 0.5).
        start.objects[0] = ctask_geom::Pose::translation(0.7, 0.0, 0.5);
        let mut rng = SeededRng::new(0);
        let mut stats = Stats::default();
        let far = AttachSolver {
            object: 0,
            tool,
            reach: 0.01,
        }
        .solve(
            &scene,
            &GeoState {
                objects: vec![ctask_geom::Pose::translation(0.0, 0.0, 0.0)],
                ..start.clone()
            },
            &mut rng,
            &mut stats,
        );
        assert!(far.is_none(), "no grasping at a distance");
        let (held, seg) = AttachSolver {
            object: 0,
            tool,
            reach: 0.01,
        }
        .solve(&scene, &start, &mut rng, &mut stats)
        .expect("in reach");
        assert!(matches!(seg, Segment::Attach { object: 0, .. }));
        // Swing the arm a quarter turn: the cube follows to (0, 0.7, 0.5).
        let mut moved = held.clone();
        moved.q[0] = -std::f64::consts::FRAC_PI_2;
        let (released, _) = DetachSolver {
            object: 0,
            onto: None,
            max_drop: 0.0,
        }
        .solve(&scene, &moved, &mut rng, &mut stats)
        .expect("held");
        let p = released.objects[0].translation.vector;
        assert!(
            (p - ctask_geom::Vector3::new(0.0, -0.7, 0.5)).norm() < 1e-9,
            "{p:?}"
        );
        assert!(released.held[0].is_none());
        // Lowering onto the table below (top at 0.22, the cube's bottom at 0.48): allowed
        // when the drop is within the limit, and the cube then rests just above the top.
        let table = scene.entity("table").expect("the table");
        let lowered = DetachSolver {
            object: 0,
            onto: Some(table),
            max_drop: 0.3,
        }
        .solve(&scene, &moved, &mut rng, &mut stats)
        .expect("a drop of 0.26 m is allowed");
        let z = lowered.0.objects[0].translation.vector.z;
        assert!((z - (0.22 + REST_GAP + 0.02)).abs() < 1e-9, "{z}");
        assert!(
            DetachSolver {
                object: 0,
                onto: Some(table),
                max_drop: 0.02,
            }
            .solve(&scene, &moved, &mut rng, &mut stats)
            .is_none()
        );
    }
}
