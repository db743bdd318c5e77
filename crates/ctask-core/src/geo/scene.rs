//! The scene (what stays fixed during a search) and the state (what changes).

use crate::action::Domain;
use ctask_geom::{
    Attachment, CollisionConfig, CollisionModel, LinkId, Pose, Robot, Shape, World,
    forward_kinematics,
};
use std::collections::BTreeSet;

/// An object the robot can move.
#[derive(Clone, Debug)]
pub struct Movable {
    pub name: String,
    pub shape: Shape,
}

/// Everything a search treats as fixed: the robot's model, fixed obstacles and surfaces,
/// the movable objects' shapes, the collision settings and the validation resolution.
#[derive(Clone, Debug)]
pub struct Scene {
    pub robot: Robot,
    /// Obstacles and surfaces (never move).
    pub fixed: World,
    pub movables: Vec<Movable>,
    pub collision: CollisionConfig,
    /// The largest joint-space step between checked states on an edge (radians or metres).
    pub max_step: f64,
}

/// An object held by a link, at a fixed pose in that link's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Held {
    pub link: LinkId,
    pub rel: Pose,
}

/// A configuration-space state: every robot variable, every movable object's pose (in the
/// world; for a held object, its pose when it was grasped until it is released), which
/// objects are held, and the discrete facts set by virtual actions.
#[derive(Clone, Debug, PartialEq)]
pub struct GeoState {
    pub q: Vec<f64>,
    pub objects: Vec<Pose>,
    pub held: Vec<Option<Held>>,
    pub facts: BTreeSet<String>,
}

/// What an edge of the trajectory graph does.
#[derive(Clone, Debug, PartialEq)]
pub enum Segment {
    /// A collision-free path of one joint group; waypoints list the group's variables.
    Motion {
        group: String,
        vars: Vec<usize>,
        path: Vec<Vec<f64>>,
    },
    /// `object` becomes rigidly attached to `link`.
    Attach { object: usize, link: LinkId },
    /// `object` is released at `pose`.
    Detach { object: usize, pose: Pose },
    /// A fact is set (or cleared).
    Fact { fact: String, value: bool },
}

impl Domain for Scene {
    type State = GeoState;
    type Traj = Segment;
}

impl Scene {
    /// The world pose of every movable object in `s` (held ones follow their link).
    pub fn object_poses(&self, s: &GeoState) -> Vec<Pose> {
        let mut links = vec![Pose::identity(); self.robot.links().len()];
        forward_kinematics(&self.robot, &s.q, &mut links);
        s.objects
            .iter()
            .zip(&s.held)
            .map(|(p, h)| match h {
                Some(h) => links[h.link.idx()] * h.rel,
                None => *p,
            })
            .collect()
    }

    /// The collision model of state `s`: fixed geometry, the movable objects that are not
    /// held at their poses, and the held ones attached to their links.
    pub fn collision_model(&self, s: &GeoState) -> Result<CollisionModel, String> {
        let mut w = self.fixed.clone();
        for (i, m) in self.movables.iter().enumerate() {
            if s.held[i].is_none() {
                w.add_object(m.name.clone(), m.shape.clone(), World::WORLD, s.objects[i])
                    .map_err(|e| format!("object `{}`: {e:?}", m.name))?;
            }
        }
        let mut model = CollisionModel::new(&self.robot, &w, self.collision.clone());
        for (i, h) in s.held.iter().enumerate() {
            if let Some(h) = h {
                let m = &self.movables[i];
                // A grasped object rests against the fingers: the links below the holding
                // link may touch it.
                let touch_links = self.descendants(h.link);
                model
                    .attach(Attachment {
                        name: m.name.clone(),
                        link: h.link,
                        shape: m.shape.clone(),
                        pose: h.rel,
                        touch_links,
                    })
                    .map_err(|e| format!("attaching `{}`: {e:?}", m.name))?;
            }
        }
        Ok(model)
    }

    /// Whether the robot in state `s` is collision-free.
    pub fn valid(&self, s: &GeoState) -> bool {
        match self.collision_model(s) {
            Ok(m) => {
                let mut ws = m.workspace();
                !m.config_in_collision(&self.robot, &s.q, &mut ws)
            }
            Err(_) => false,
        }
    }

    /// Every link below `link` in the kinematic tree.
    pub fn descendants(&self, link: LinkId) -> Vec<LinkId> {
        let mut out = Vec::new();
        let mut stack = vec![link];
        while let Some(l) = stack.pop() {
            for j in self.robot.joints().iter().filter(|j| j.parent == l) {
                out.push(j.child);
                stack.push(j.child);
            }
        }
        out
    }

    pub fn movable(&self, name: &str) -> Option<usize> {
        self.movables.iter().position(|m| m.name == name)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use ctask_geom::{JointKind, RobotBuilder, VarLimit, Vector3};

    fn nalgebra_unit(v: Vector3) -> nalgebra::Unit<Vector3> {
        nalgebra::Unit::new_normalize(v)
    }

    /// A planar two-link arm (revolute about z, links along x) on a fixed base at the
    /// origin, with a two-finger prismatic hand, above a table; a cube lies on the table.
    pub fn arm_scene() -> (Scene, GeoState) {
        let mut b = RobotBuilder::new("arm");
        let link = |len: f64| Shape::Box {
            half_extents: Vector3::new(len / 2.0, 0.02, 0.02),
        };
        let at_x = |x: f64| Pose::translation(x, 0.0, 0.0);
        b.link("base").link("l1").link("l2").link("finger");
        b.geometry("l1", link(0.4), at_x(0.2));
        b.geometry("l2", link(0.3), at_x(0.15));
        b.geometry(
            "finger",
            Shape::Box {
                half_extents: Vector3::new(0.01, 0.01, 0.01),
            },
            Pose::identity(),
        );
        let rev = |axis: Vector3| JointKind::Revolute {
            axis: nalgebra_unit(axis),
        };
        b.joint(
            "j1",
            rev(Vector3::z()),
            "base",
            "l1",
            Pose::translation(0.0, 0.0, 0.5),
            vec![VarLimit::new(-3.0, 3.0)],
        );
        b.joint(
            "j2",
            rev(Vector3::z()),
            "l1",
            "l2",
            at_x(0.4),
            vec![VarLimit::new(-2.5, 2.5)],
        );
        b.joint(
            "f",
            JointKind::Prismatic {
                axis: nalgebra_unit(Vector3::y()),
            },
            "l2",
            "finger",
            at_x(0.3),
            vec![VarLimit::new(0.0, 0.04)],
        );
        b.tool("tcp", "l2", at_x(0.3));
        b.hand("hand", &["f"], "tcp");
        b.group("arm", &["j1", "j2"]);
        b.group("hand", &["f"]);
        let robot = b.build().expect("the test robot is well-formed");
        let mut fixed = World::new();
        fixed
            .add_object(
                "table",
                Shape::Box {
                    half_extents: Vector3::new(0.3, 0.3, 0.02),
                },
                World::WORLD,
                Pose::translation(0.0, -0.6, 0.2),
            )
            .expect("table");
        // A post the arm must go around when it swings from +x to -x through +y.
        fixed
            .add_object(
                "post",
                Shape::Box {
                    half_extents: Vector3::new(0.05, 0.05, 0.5),
                },
                World::WORLD,
                Pose::translation(0.0, 0.55, 0.5),
            )
            .expect("post");
        let collision = CollisionConfig::default();
        let scene = Scene {
            robot,
            fixed,
            movables: vec![Movable {
                name: "cube".into(),
                shape: Shape::Box {
                    half_extents: Vector3::new(0.02, 0.02, 0.02),
                },
            }],
            collision,
            max_step: 0.01,
        };
        let start = GeoState {
            q: vec![0.0, 0.0, 0.0],
            objects: vec![Pose::translation(0.1, -0.6, 0.24)],
            held: vec![None],
            facts: BTreeSet::new(),
        };
        (scene, start)
    }

    #[test]
    fn held_objects_follow_their_link() {
        let (scene, mut s) = arm_scene();
        let tcp = scene.robot.tool_by_name("tcp").expect("tcp");
        let link = scene.robot.tool(tcp).link;
        s.held[0] = Some(Held {
            link,
            rel: Pose::translation(0.3, 0.0, 0.0),
        });
        s.q[0] = std::f64::consts::FRAC_PI_2;
        let p = scene.object_poses(&s)[0];
        // Base at z 0.5; after a quarter turn of j1 both links point along +y: the second
        // link's frame is 0.4 out, the held point 0.3 further.
        assert!(
            (p.translation.vector - Vector3::new(0.0, 0.7, 0.5)).norm() < 1e-9,
            "{p:?}"
        );
        assert!(scene.valid(&GeoState {
            q: vec![0.0, 0.0, 0.0],
            ..s.clone()
        }));
    }

    #[test]
    fn the_start_is_valid_and_hitting_the_post_is_not() {
        let (scene, s) = arm_scene();
        assert!(scene.valid(&s));
        let mut hit = s.clone();
        hit.q[0] = std::f64::consts::FRAC_PI_2;
        assert!(!scene.valid(&hit));
    }
}
