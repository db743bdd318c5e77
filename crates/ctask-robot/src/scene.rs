//! The scene (what stays fixed during a search) and the state (what changes).

use super::edge_cost::EdgeCost;
use super::extent::{Side, face};
use ctask_core::action::Domain;
use ctask_geom::{
    Attachment, CollisionConfig, CollisionModel, JointKind, LinkId, ObjectId, Pose, Robot, Shape,
    Vector3, World, forward_kinematics,
};
use std::collections::BTreeSet;
use std::f64::consts::{PI, TAU};

/// An object the robot can move.
#[derive(Clone, Debug)]
pub struct Movable {
    pub name: String,
    pub shape: Shape,
}

/// A named volume without collision (a bin's inside, a drop zone), for `inside` and for
/// placing objects into.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub name: String,
    pub shape: Shape,
    /// The shape's pose in the world.
    pub pose: Pose,
}

/// How far planned motions keep the robot and what it holds from every object (10 µm): far
/// above the collision queries' numerical noise, far below the gap a released object rests
/// at ([`super::detach::REST_GAP`], 1 mm).
pub const PLANNING_CLEARANCE: f64 = 1e-5;

/// The tag the robot domain gives movable object `i` (its index among the scene's
/// movables): what a failure in collision with it blames, and what an action called on it
/// works on ([`ctask_core::policy::Tag`]).
pub fn object_tag(i: usize) -> ctask_core::policy::Tag {
    ctask_core::policy::Tag(u32::try_from(i).unwrap_or(u32::MAX))
}

/// Everything a search treats as fixed: the robot's model, fixed obstacles and surfaces,
/// the movable objects' shapes, the regions, the collision settings and the validation
/// resolution.
#[derive(Clone, Debug)]
pub struct Scene {
    pub robot: Robot,
    /// Obstacles and surfaces (never move).
    pub fixed: World,
    pub movables: Vec<Movable>,
    pub regions: Vec<Region>,
    pub collision: CollisionConfig,
    /// The largest joint-space step between checked states on an edge (radians or metres).
    pub max_step: f64,
    /// What an edge costs the executor (joint-space length unless a run says otherwise).
    pub edge_cost: EdgeCost,
    /// A second collision model of the same robot that every motion must also pass before
    /// it is accepted (`collision both`: the robot plans on spheres, the hulls check).
    pub hull_check: Option<HullCheck>,
}

/// The robot with other link shapes (the same links, joints and variables) and the link
/// pairs checked on them, which every planned motion is checked on edge by edge.
#[derive(Clone, Debug)]
pub struct HullCheck {
    pub robot: Robot,
    pub collision: CollisionConfig,
}

/// An entity of a scene that predicates and samplers name: a movable object (by index in
/// `Scene::movables`), a fixed obstacle or surface (an object of `Scene::fixed`), or a region
/// (by index in `Scene::regions`). Refs are made by [`Scene::entity`], so they are in range
/// for the scene that made them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EntityRef {
    Movable(usize),
    Fixed(ObjectId),
    Region(usize),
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

impl GeoState {
    /// The motion of `group` (its robot variables `vars`) along `path` to `end`: the state
    /// it leaves, the rest unchanged, and its segment.
    pub fn moved(
        &self,
        group: &str,
        vars: &[usize],
        end: &[f64],
        path: Vec<Vec<f64>>,
    ) -> (GeoState, Segment) {
        let mut to = self.clone();
        for (v, x) in vars.iter().zip(end) {
            to.q[*v] = *x;
        }
        let group = group.to_string();
        let vars = vars.to_vec();
        (to, Segment::Motion { group, vars, path })
    }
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

    /// A motion costs what the scene's [`EdgeCost`] says (by default its path length in
    /// joint space); attach, detach and a set fact move nothing and cost nothing.
    fn cost(&self, traj: &Segment) -> f64 {
        let Segment::Motion { group, vars, path } = traj else {
            return 0.0;
        };
        let limits = self.robot.var_limits();
        self.edge_cost.motion(group, vars, path, |v| {
            limits.get(v).is_some_and(|l| l.wraps)
        })
    }

    /// A motion can be driven back along its path; an attach, a detach or a set fact
    /// changes the world and is not undone by running it backwards.
    fn reversible(&self, traj: &Segment) -> bool {
        matches!(traj, Segment::Motion { .. })
    }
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
    ///
    /// Every object in it is grown by [`PLANNING_CLEARANCE`] (the floor raised by as much), so what the planners accept
    /// keeps that clearance: the collision queries resolve distances to about 10⁻⁷ m, and a
    /// configuration a few hundred nanometres from contact could pass one query and fail
    /// another (the plan validator's, on its own code path). Predicates and placements use
    /// the true shapes.
    pub fn collision_model(&self, s: &GeoState) -> Result<CollisionModel, String> {
        self.collision_model_of(&self.robot, &self.collision, s)
    }

    /// [`Scene::collision_model`] for `robot` (the scene's, or the one of its hull check)
    /// with its own checked pairs.
    fn collision_model_of(
        &self,
        robot: &Robot,
        collision: &CollisionConfig,
        s: &GeoState,
    ) -> Result<CollisionModel, String> {
        let mut w = World::new();
        w.set_floor(self.fixed.floor().map(|z| z + PLANNING_CLEARANCE));
        for f in &self.fixed.frames()[1..] {
            w.add_frame(f.name.clone(), f.parent, f.pose)
                .map_err(|e| format!("frame `{}`: {e:?}", f.name))?;
        }
        for o in self.fixed.objects() {
            w.add_object(
                o.name.clone(),
                o.shape.grown(PLANNING_CLEARANCE),
                o.frame,
                o.pose,
            )
            .map_err(|e| format!("object `{}`: {e:?}", o.name))?;
        }
        for (i, m) in self.movables.iter().enumerate() {
            if s.held[i].is_none() {
                w.add_object(
                    m.name.clone(),
                    m.shape.grown(PLANNING_CLEARANCE),
                    World::WORLD,
                    s.objects[i],
                )
                .map_err(|e| format!("object `{}`: {e:?}", m.name))?;
            }
        }
        let mut model = CollisionModel::new(robot, &w, collision.clone());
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

    /// Why the robot in state `s` is not collision-free, in words ("link `j4` touches
    /// `shelf`", "the held `cup` touches `table`"); `None` when it is.
    pub fn collision_text(&self, s: &GeoState) -> Option<String> {
        let model = match self.collision_model(s) {
            Ok(m) => m,
            Err(e) => return Some(e),
        };
        self.contact_text(&model, s)
    }

    /// [`Scene::valid`], saying why not: `Some((reason, object))` when `s` is in collision,
    /// `object` the movable object (not held) that the robot or what it holds touches, if
    /// the first contact is with one: what would have to move.
    pub fn invalid_reason(&self, s: &GeoState) -> Option<(String, Option<usize>)> {
        let model = match self.collision_model(s) {
            Ok(m) => m,
            Err(e) => return Some((e, None)),
        };
        let mut ws = model.workspace();
        if !model.config_in_collision(&self.robot, &s.q, &mut ws) {
            return None;
        }
        Some(
            self.contact_of(&self.robot, &model, s)
                .unwrap_or_else(|| ("the robot is in collision".to_string(), None)),
        )
    }

    /// Whether the motion of variables `vars` along `path`, from state `from`, passes the
    /// hull check (always, without one): every waypoint and the states between them at
    /// most `max_step` apart, wrapping variables the short way. The reason names the
    /// first contact and where it is.
    pub fn hull_check_motion(
        &self,
        from: &GeoState,
        vars: &[usize],
        path: &[Vec<f64>],
    ) -> Result<(), String> {
        let Some(check) = &self.hull_check else {
            return Ok(());
        };
        let model = self.collision_model_of(&check.robot, &check.collision, from)?;
        let mut ws = model.workspace();
        let limits = check.robot.var_limits();
        let mut s = from.clone();
        let mut test = |s: &GeoState, at: String| -> Result<(), String> {
            if !model.config_in_collision(&check.robot, &s.q, &mut ws) {
                return Ok(());
            }
            let why = self
                .contact_text_of(&check.robot, &model, s)
                .unwrap_or_else(|| "the robot is in collision".to_string());
            Err(format!("on the hulls, {why} {at}"))
        };
        let diff = |v: usize, a: f64, b: f64| {
            if limits.get(v).is_some_and(|l| l.wraps) {
                (b - a + PI).rem_euclid(TAU) - PI
            } else {
                b - a
            }
        };
        if let Some(first) = path.first() {
            for (&v, x) in vars.iter().zip(first) {
                s.q[v] = *x;
            }
            test(&s, "at waypoint 0".into())?;
        }
        for (k, w) in path.windows(2).enumerate() {
            let d2: f64 = vars
                .iter()
                .zip(w[0].iter().zip(&w[1]))
                .map(|(&v, (a, b))| diff(v, *a, *b).powi(2))
                .sum();
            // A step count beyond any real path means a broken one: refuse it, unchecked.
            let n = (d2.sqrt() / self.max_step).ceil().max(1.0);
            if !n.is_finite() || n > 1e7 {
                return Err(format!("waypoints {k} and {} are too far apart", k + 1));
            }
            let n = n as u64;
            for j in 1..=n {
                let t = j as f64 / n as f64;
                for (i, &v) in vars.iter().enumerate() {
                    s.q[v] = w[0][i] + t * diff(v, w[0][i], w[1][i]);
                }
                test(&s, format!("between waypoints {k} and {}", k + 1))?;
            }
        }
        Ok(())
    }

    /// The first contact of the robot in state `s` under `model`, in words.
    fn contact_text(&self, model: &CollisionModel, s: &GeoState) -> Option<String> {
        self.contact_text_of(&self.robot, model, s)
    }

    /// [`Scene::contact_text`] for `robot`, the scene's or its hull check's.
    fn contact_text_of(
        &self,
        robot: &Robot,
        model: &CollisionModel,
        s: &GeoState,
    ) -> Option<String> {
        self.contact_of(robot, model, s).map(|(text, _)| text)
    }

    /// The first contact in words, and the movable object not held in it, if any.
    fn contact_of(
        &self,
        robot: &Robot,
        model: &CollisionModel,
        s: &GeoState,
    ) -> Option<(String, Option<usize>)> {
        let mut links = vec![ctask_geom::Pose::identity(); robot.links().len()];
        ctask_geom::forward_kinematics(robot, &s.q, &mut links);
        let mut ws = model.workspace();
        let c = model.first_contact(&links, &mut ws)?;
        // The collision world lists the fixed geometry, then the objects not held: an
        // object's name, and its index among the movables when it is one.
        let world_object = |o: ctask_geom::ObjectId| -> (String, Option<usize>) {
            let fixed = self.fixed.objects().len();
            if o.idx() < fixed {
                return (self.fixed.objects()[o.idx()].name.clone(), None);
            }
            self.movables
                .iter()
                .zip(&s.held)
                .enumerate()
                .filter(|(_, (_, h))| h.is_none())
                .nth(o.idx() - fixed)
                .map_or_else(
                    || ("?".to_string(), None),
                    |(i, (m, _))| (m.name.clone(), Some(i)),
                )
        };
        let part = |p: ctask_geom::ContactPart| match p {
            ctask_geom::ContactPart::Link { link, .. } => {
                format!("link `{}`", robot.link(link).name)
            }
            ctask_geom::ContactPart::Attached(i) => match model.attachments().get(i) {
                Some(a) => format!("the held `{}`", a.name),
                None => "a held object".to_string(),
            },
            ctask_geom::ContactPart::Floor => "the floor".to_string(),
            ctask_geom::ContactPart::World(o) => format!("`{}`", world_object(o).0),
        };
        let movable = [c.a, c.b].into_iter().find_map(|p| match p {
            ctask_geom::ContactPart::World(o) => world_object(o).1,
            _ => None,
        });
        Some((format!("{} touches {}", part(c.a), part(c.b)), movable))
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

    /// The entity called `name`: a movable object first, then a fixed world object, then a
    /// region (names are unique across kinds in a checked world, so the order only matters
    /// for hand-built scenes).
    pub fn entity(&self, name: &str) -> Option<EntityRef> {
        if let Some(i) = self.movable(name) {
            return Some(EntityRef::Movable(i));
        }
        if let Some(o) = self.fixed.objects().iter().position(|o| o.name == name) {
            return Some(EntityRef::Fixed(ObjectId::from_idx(o)));
        }
        self.regions
            .iter()
            .position(|r| r.name == name)
            .map(EntityRef::Region)
    }

    /// The name of an entity (`"?"` for a ref that is not of this scene, as reports use it).
    pub fn entity_name(&self, e: EntityRef) -> &str {
        match e {
            EntityRef::Movable(i) => self.movables.get(i).map(|m| m.name.as_str()),
            EntityRef::Fixed(o) => self.fixed.objects().get(o.idx()).map(|o| o.name.as_str()),
            EntityRef::Region(i) => self.regions.get(i).map(|r| r.name.as_str()),
        }
        .unwrap_or("?")
    }

    /// The shape of an entity and its world pose in state `s` (a held object follows its
    /// link).
    ///
    /// Panics when `e` is not of this scene: refs come from [`Scene::entity`].
    pub fn entity_geometry(&self, s: &GeoState, e: EntityRef) -> (Shape, Pose) {
        let (shape, pose) = self.placed(&self.object_poses(s), e);
        (shape.clone(), pose)
    }

    /// [`Scene::entity_geometry`] with the movable objects' world poses already computed (by
    /// [`Scene::object_poses`]), so that predicates over many entities run forward
    /// kinematics once.
    pub(crate) fn placed<'a>(&'a self, object_poses: &[Pose], e: EntityRef) -> (&'a Shape, Pose) {
        match e {
            EntityRef::Movable(i) => (&self.movables[i].shape, object_poses[i]),
            EntityRef::Fixed(o) => (
                &self.fixed.objects()[o.idx()].shape,
                self.fixed.object_pose(o),
            ),
            EntityRef::Region(i) => (&self.regions[i].shape, self.regions[i].pose),
        }
    }

    /// The centre of an entity's top face in state `s`: at the shape's highest point along
    /// world z, above the middle of its outline, turned by the entity's yaw. For an upright
    /// (yaw-only) pose of a centred shape this is `pose * (0, 0, half_height)`.
    pub fn top_pose(&self, s: &GeoState, e: EntityRef) -> Pose {
        let (shape, pose) = self.placed(&self.object_poses(s), e);
        face(shape, &pose, Side::Top).frame
    }

    /// The world position of the robot's base in `s`: the link a planar (mobile base) joint
    /// moves, for the first such joint, and otherwise the root link.
    pub fn base_position(&self, s: &GeoState) -> Vector3 {
        let mut links = vec![Pose::identity(); self.robot.links().len()];
        forward_kinematics(&self.robot, &s.q, &mut links);
        let base = self
            .robot
            .joints()
            .iter()
            .find(|j| j.kind == JointKind::Planar)
            .map_or(self.robot.root(), |j| j.child);
        links[base.idx()].translation.vector
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use ctask_geom::{JointKind, RobotBuilder, VarLimit, Vector3};

    /// One call of `solver` from `start`, with the generator seeded by `seed`.
    pub fn solve_once(
        solver: &mut impl ctask_core::actions::EdgeSolver<Scene>,
        scene: &Scene,
        start: &GeoState,
        seed: u64,
    ) -> Option<(GeoState, Segment)> {
        let mut stats = ctask_core::stats::Stats::default();
        solver.solve(
            scene,
            start,
            &mut ctask_index::rng::SeededRng::new(seed),
            &mut stats,
        )
    }

    fn nalgebra_unit(v: Vector3) -> nalgebra::Unit<Vector3> {
        nalgebra::Unit::new_normalize(v)
    }

    /// A planar two-link arm (revolute about z, links along x) on a fixed base at the
    /// origin, with a two-finger prismatic hand, above a table; a cube lies on the table.
    pub fn arm_scene() -> (Scene, GeoState) {
        arm_scene_with(arm_robot(0.4))
    }

    /// The arm of [`arm_scene`] with a first link `l1` shapes long (its joint stays 0.4 out).
    pub fn arm_robot(l1: f64) -> Robot {
        let mut b = RobotBuilder::new("arm");
        let link = |len: f64| Shape::Box {
            half_extents: Vector3::new(len / 2.0, 0.02, 0.02),
        };
        let at_x = |x: f64| Pose::translation(x, 0.0, 0.0);
        b.link("base").link("l1").link("l2").link("finger");
        b.geometry("l1", link(l1), at_x(l1 / 2.0));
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
        b.build().expect("the test robot is well-formed")
    }

    pub fn arm_scene_with(robot: Robot) -> (Scene, GeoState) {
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
            regions: Vec::new(),
            collision,
            max_step: 0.01,
            edge_cost: crate::EdgeCost::default(),
            hull_check: None,
        };
        let start = GeoState {
            q: vec![0.0, 0.0, 0.0],
            objects: vec![Pose::translation(0.1, -0.6, 0.24)],
            held: vec![None],
            facts: BTreeSet::new(),
        };
        (scene, start)
    }

    /// The arm (link `l1` spans z 0.48–0.52 at q = 0) above the cube: a gap smaller than
    /// the planning clearance counts as contact for planning, a larger one does not.
    #[test]
    fn planning_keeps_the_clearance() {
        let (scene, mut s) = arm_scene();
        let below_arm = |gap: f64| Pose::translation(0.2, 0.0, 0.48 - 0.02 - gap);
        s.objects[0] = below_arm(PLANNING_CLEARANCE / 2.0);
        assert!(!scene.valid(&s), "half the clearance is too close");
        s.objects[0] = below_arm(PLANNING_CLEARANCE * 2.0);
        assert!(scene.valid(&s), "twice the clearance is far enough");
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
    fn motions_cost_their_joint_space_length_and_only_motions_reverse() {
        let (scene, _) = arm_scene();
        let motion = Segment::Motion {
            group: "arm".into(),
            vars: vec![0, 1],
            path: vec![vec![0.0, 0.0], vec![0.3, 0.4], vec![0.3, 1.4]],
        };
        assert!((scene.cost(&motion) - 1.5).abs() < 1e-12);
        assert!(scene.reversible(&motion));
        let attach = Segment::Attach {
            object: 0,
            link: LinkId::from_idx(2),
        };
        let fact = Segment::Fact {
            fact: "done".into(),
            value: true,
        };
        let detach = Segment::Detach {
            object: 0,
            pose: Pose::identity(),
        };
        for seg in [attach, fact, detach] {
            assert_eq!(scene.cost(&seg), 0.0);
            assert!(!scene.reversible(&seg), "{seg:?}");
        }
    }

    #[test]
    fn a_wrapping_variable_costs_the_short_way_round() {
        let mut b = RobotBuilder::new("base");
        b.link("world").link("base");
        b.joint(
            "b",
            JointKind::Planar,
            "world",
            "base",
            Pose::identity(),
            VarLimit::planar(5.0),
        );
        b.group("base", &["b"]);
        let robot = b.build().expect("a planar base is well-formed");
        let (mut scene, _) = arm_scene();
        scene.robot = robot;
        let turn = Segment::Motion {
            group: "base".into(),
            vars: vec![0, 1, 2],
            path: vec![vec![0.0, 0.0, 3.0], vec![0.0, 0.0, -3.0]],
        };
        assert!((scene.cost(&turn) - (TAU - 6.0)).abs() < 1e-12);
    }

    /// A contact names the movable object to blame (its index), a fixed one nothing: a
    /// post cannot be moved out of the way.
    #[test]
    fn a_collision_blames_the_movable_object_it_touches() {
        let (scene, s) = arm_scene();
        assert_eq!(scene.invalid_reason(&s), None);
        let mut on_cube = s.clone();
        on_cube.objects[0] = Pose::translation(0.2, 0.0, 0.5);
        let (why, blamed) = scene.invalid_reason(&on_cube).expect("in collision");
        assert_eq!(blamed, Some(0), "{why}");
        assert!(why.contains("`cube`"), "{why}");
        assert_eq!(object_tag(0), ctask_core::policy::Tag(0));
        let mut on_post = s.clone();
        on_post.q[0] = std::f64::consts::FRAC_PI_2;
        let (why, blamed) = scene.invalid_reason(&on_post).expect("in collision");
        assert_eq!(blamed, None, "{why}");
        assert!(why.contains("`post`"), "{why}");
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
