//! Detach (a virtual action): a held object is released where the hand holds it; with a
//! support height it is first lowered onto it (the gap left for collision-free placing
//! closes), provided the drop is small.

use super::scene::{GeoState, Scene, Segment};
use crate::actions::EdgeSolver;
use crate::stats::Stats;
use ctask_geom::SeededRng;

#[derive(Clone, Debug)]
pub struct DetachSolver {
    pub object: usize,
    /// The height the object's centre comes to rest at, and the largest drop allowed.
    pub rest_z: Option<(f64, f64)>,
}

impl EdgeSolver<Scene> for DetachSolver {
    fn solve(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        _rng: &mut SeededRng,
        _stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        from.held.get(self.object)?.as_ref()?;
        let mut pose = scene.object_poses(from)[self.object];
        if let Some((z, max_drop)) = self.rest_z {
            let drop = pose.translation.vector.z - z;
            if !(0.0..=max_drop).contains(&drop) {
                return None;
            }
            pose.translation.vector.z = z;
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
    use crate::geo::attach::AttachSolver;
    use crate::geo::scene::tests::arm_scene;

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
            rest_z: None,
        }
        .solve(&scene, &moved, &mut rng, &mut stats)
        .expect("held");
        let p = released.objects[0].translation.vector;
        assert!(
            (p - ctask_geom::Vector3::new(0.0, -0.7, 0.5)).norm() < 1e-9,
            "{p:?}"
        );
        assert!(released.held[0].is_none());
        // Lowering onto a support: allowed for a small drop only.
        assert!(
            DetachSolver {
                object: 0,
                rest_z: Some((0.49, 0.02))
            }
            .solve(&scene, &moved, &mut rng, &mut stats)
            .is_some()
        );
        assert!(
            DetachSolver {
                object: 0,
                rest_z: Some((0.2, 0.02))
            }
            .solve(&scene, &moved, &mut rng, &mut stats)
            .is_none()
        );
    }
}
