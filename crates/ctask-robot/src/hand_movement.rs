//! Hand movement (thesis §3.2.5): the finger joints move straight to a target setting
//! (open or closed). The motion is checked against the fixed geometry only: closing on an
//! object is the point of the motion, so contact with movable objects is intended. Fingers
//! that have shapes of their own stop where they would first touch a movable object, so a
//! grasp closes to the object's width.

use super::scene::{GeoState, Scene, Segment};
use ctask_core::actions::EdgeSolver;
use ctask_core::stats::Stats;
use ctask_geom::CollisionModel;
use ctask_index::rng::SeededRng;

#[derive(Clone, Debug)]
pub struct HandMovement {
    pub group: String,
    pub vars: Vec<usize>,
    pub target: Vec<f64>,
    /// Stop short of the first contact with a movable object (closing on it).
    pub stop_at_contact: bool,
}

/// The finger step at which closing fingers look for contact: fine enough that the grasp
/// ends within a millimetre of the object.
const CONTACT_STEP: f64 = 0.0005;

impl EdgeSolver<Scene> for HandMovement {
    fn solve(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        _rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        if self.target.len() != self.vars.len() || self.target.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let start: Vec<f64> = self.vars.iter().map(|v| from.q[*v]).collect();
        let dist = start
            .iter()
            .zip(&self.target)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        let step = if self.stop_at_contact {
            CONTACT_STEP
        } else {
            scene.max_step
        };
        let n = ((dist / step).ceil() as usize).max(1);
        let model = CollisionModel::new(&scene.robot, &scene.fixed, scene.collision.clone());
        let mut ws = model.workspace();
        let full = if self.stop_at_contact {
            Some(scene.collision_model(from).ok()?)
        } else {
            None
        };
        let mut full_ws = full.as_ref().map(|m| m.workspace());
        let mut q = from.q.clone();
        let mut end = self.target.clone();
        for k in 1..=n {
            let t = k as f64 / n as f64;
            for (i, v) in self.vars.iter().enumerate() {
                q[*v] = start[i] + t * (self.target[i] - start[i]);
            }
            stats.count("collision_checks", 1);
            if model.config_in_collision(&scene.robot, &q, &mut ws) {
                return None;
            }
            if let (Some(m), Some(w)) = (&full, &mut full_ws) {
                stats.count("collision_checks", 1);
                if m.config_in_collision(&scene.robot, &q, w) {
                    // The fingers touch an object: the hand stays one step short of it.
                    if k == 1 {
                        return None;
                    }
                    let t = (k - 1) as f64 / n as f64;
                    for (i, e) in end.iter_mut().enumerate() {
                        *e = start[i] + t * (self.target[i] - start[i]);
                    }
                    break;
                }
            }
        }
        let path =
            crate::config_planning::hull_checked(scene, from, &self.vars, vec![start, end], stats)?;
        let end = path[1].clone();
        Some(from.moved(&self.group, &self.vars, &end, path))
    }

    fn deterministic(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::tests::{arm_scene, solve_once};

    #[test]
    fn opens_the_hand_in_one_straight_segment() {
        let (scene, start) = arm_scene();
        let mut h = HandMovement {
            group: "hand".into(),
            vars: vec![2],
            target: vec![0.04],
            stop_at_contact: false,
        };
        let (to, seg) = solve_once(&mut h, &scene, &start, 0).expect("free");
        assert_eq!(to.q[2], 0.04);
        assert_eq!(
            seg,
            Segment::Motion {
                group: "hand".into(),
                vars: vec![2],
                path: vec![vec![0.0], vec![0.04]]
            }
        );
        let mut bad = HandMovement {
            group: "hand".into(),
            vars: vec![2],
            target: vec![f64::NAN],
            stop_at_contact: false,
        };
        assert!(solve_once(&mut bad, &scene, &start, 0).is_none());
    }
}
