//! Attach (a virtual action, thesis §2.2 item 4): the object becomes rigidly attached to
//! the hand's link, at the pose it has relative to that link now. It is refused when the
//! object is farther than `reach` from the tool frame, so a plan cannot grasp at a distance.

use super::scene::{GeoState, Held, Scene, Segment};
use ctask_core::actions::EdgeSolver;
use ctask_core::stats::Stats;
use ctask_geom::{Pose, ToolId, forward_kinematics, tool_pose};
use ctask_index::rng::SeededRng;

#[derive(Clone, Debug)]
pub struct AttachSolver {
    pub object: usize,
    pub tool: ToolId,
    pub reach: f64,
}

impl EdgeSolver<Scene> for AttachSolver {
    fn solve(
        &mut self,
        scene: &Scene,
        from: &GeoState,
        _rng: &mut SeededRng,
        stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        if from.held.get(self.object)?.is_some() || from.held.iter().any(Option::is_some) {
            stats.failure("the hand already holds an object");
            return None;
        }
        let mut links = vec![Pose::identity(); scene.robot.links().len()];
        forward_kinematics(&scene.robot, &from.q, &mut links);
        let tcp = tool_pose(&scene.robot, &links, self.tool);
        let obj = from.objects[self.object];
        let gap = (obj.translation.vector - tcp.translation.vector).norm();
        if gap > self.reach {
            stats.failure(format!(
                "the tool frame is {gap:.3} m from the object's centre (at most {:.3} m to attach)",
                self.reach
            ));
            return None;
        }
        let link = scene.robot.tool(self.tool).link;
        let mut to = from.clone();
        to.held[self.object] = Some(Held {
            link,
            rel: links[link.idx()].inverse() * obj,
        });
        Some((
            to,
            Segment::Attach {
                object: self.object,
                link,
            },
        ))
    }

    fn deterministic(&self) -> bool {
        true
    }
}
