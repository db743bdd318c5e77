//! The built-in geometric predicates and measures of the `.ctask` language (the list the
//! checker declares), evaluated on a state of a scene.
//!
//! Every predicate is a pure function of the scene and the state. Entities are placed as
//! [`Scene::entity_geometry`] places them (held objects follow their link); "centre" means
//! the origin of an entity's pose, "bottom" and "top" its lowest and highest points along
//! world z, and faces and footprints are those of [`super::extent`] (surfaces upright).
//! Entity refs must be of the scene (made by [`Scene::entity`]); any other ref panics, like
//! an index out of range.

use super::extent::{Face, Footprint, Side, extent_along, face};
use super::scene::{EntityRef, GeoState, Scene};
use ctask_geom::narrow;
use ctask_geom::shapes::Solid;
use ctask_geom::{HandId, Point3, Pose, Shape, Vector3};

/// How far an object's bottom may lie from its support's top (either way) and still rest
/// on it: contact up to the gap a placement leaves and small penetrations from rounding.
pub const REST_TOLERANCE: f64 = 0.01;
/// Shapes at most this far apart touch.
pub const TOUCH_TOLERANCE: f64 = 0.001;
/// How high above a surface's top the volume that `inside` gives the surface reaches.
pub const SURFACE_VOLUME_HEIGHT: f64 = 0.5;
/// The overhang `at_edge` asks for, as a fraction of the object's half-width across the edge.
pub const EDGE_OVERHANG_FRACTION: f64 = 0.25;

/// `x` rests on `y`: `x` is not held, its bottom lies within [`REST_TOLERANCE`] of the top
/// of `y`, and its centre lies over the footprint of the top face of `y` (boundary
/// included). An entity does not rest on itself.
pub fn resting_on(scene: &Scene, s: &GeoState, x: EntityRef, y: EntityRef) -> bool {
    Snapshot::new(scene, s).resting_on(x, y)
}

/// No movable object that is not held rests on `x` (see [`resting_on`]).
pub fn clear_above(scene: &Scene, s: &GeoState, x: EntityRef) -> bool {
    Snapshot::new(scene, s).clear_above(x)
}

/// `x` is a held movable object; with a hand, it is held by that hand's tool link. A hand
/// the robot does not have holds nothing.
pub fn attached(scene: &Scene, s: &GeoState, x: EntityRef, hand: Option<HandId>) -> bool {
    let EntityRef::Movable(i) = x else {
        return false;
    };
    let Some(Some(h)) = s.held.get(i) else {
        return false;
    };
    match hand {
        None => true,
        Some(hand) => hand_link(scene, hand) == Some(h.link),
    }
}

/// The hand holds nothing (without a hand: no object is held at all). A hand the robot does
/// not have is not reported empty, so a wrong id cannot make a condition true.
pub fn hand_empty(scene: &Scene, s: &GeoState, hand: Option<HandId>) -> bool {
    match hand {
        None => s.held.iter().all(Option::is_none),
        Some(hand) => match hand_link(scene, hand) {
            Some(link) => !s.held.iter().flatten().any(|h| h.link == link),
            None => false,
        },
    }
}

/// The centre of `x` lies in the container's volume: for a region or a movable object, its
/// shape (boundary included); for a fixed surface, the prism over its top face's footprint
/// from the top up to [`SURFACE_VOLUME_HEIGHT`] above it. Nothing is inside itself.
pub fn inside(scene: &Scene, s: &GeoState, x: EntityRef, container: EntityRef) -> bool {
    Snapshot::new(scene, s).inside(x, container)
}

/// `x` rests on `surface` (so its centre is over the footprint) and overhangs the edge of
/// the top face nearest the robot's base ([`Scene::base_position`]) by at least
/// [`EDGE_OVERHANG_FRACTION`] of its own half-width across that edge.
///
/// Precisely, in the frame of the surface's top face and seen from above: for a rectangular
/// footprint the edge is the side whose line the base lies farthest beyond (the nearest
/// side when the base is over the face; outside it, the side whose segment is nearest, and
/// past a corner, where two sides are equally near, the one the base is farther out of;
/// +x, −x, +y, −y first on exact ties), with its outward normal `n`; for a disc it is the
/// rim towards the base, `n` pointing from the disc's centre to the base (no edge when the
/// base is above the centre). With `[lo, hi]` the extent of `x` along `n`, the overhang is `hi`
/// minus the edge's offset along `n`, and it must be at least
/// `EDGE_OVERHANG_FRACTION * (hi - lo) / 2`.
pub fn at_edge(scene: &Scene, s: &GeoState, x: EntityRef, surface: EntityRef) -> bool {
    Snapshot::new(scene, s).at_edge(x, surface)
}

/// The shapes of `a` and `b` are at most [`TOUCH_TOLERANCE`] apart (overlap counts), by the
/// narrow phase of `ctask_geom`. An entity does not touch itself; an invalid shape touches
/// nothing.
pub fn touching(scene: &Scene, s: &GeoState, a: EntityRef, b: EntityRef) -> bool {
    Snapshot::new(scene, s).touching(a, b)
}

/// The distance between the centres of `a` and `b`, in metres.
pub fn distance(scene: &Scene, s: &GeoState, a: EntityRef, b: EntityRef) -> f64 {
    Snapshot::new(scene, s).distance(a, b)
}

/// How far the bottom of `a` lies above the top of `b`, in metres (negative when it is lower).
pub fn height_above(scene: &Scene, s: &GeoState, a: EntityRef, b: EntityRef) -> f64 {
    Snapshot::new(scene, s).height_above(a, b)
}

/// The link a hand's tool frame is on (where the hand holds objects).
fn hand_link(scene: &Scene, hand: HandId) -> Option<ctask_geom::LinkId> {
    let h = scene.robot.hands().get(hand.idx())?;
    scene.robot.tools().get(h.tool.idx()).map(|t| t.link)
}

/// Whether a world point lies in a placed shape (boundary included), by the narrow phase's
/// distance to a point.
fn contains_point(shape: &Shape, pose: &Pose, p: &Point3) -> bool {
    let Ok(solid) = Solid::new(shape) else {
        return false;
    };
    let point = Solid::Ball { radius: 0.0 };
    narrow::distance(&solid, pose, &point, &Pose::translation(p.x, p.y, p.z)) <= 1e-9
}

/// A state with the movable objects' world poses computed once, for predicates that look
/// at several entities (and for conditions that evaluate many predicates).
#[derive(Debug)]
pub(crate) struct Snapshot<'a> {
    pub scene: &'a Scene,
    pub state: &'a GeoState,
    poses: Vec<Pose>,
}

impl<'a> Snapshot<'a> {
    pub fn new(scene: &'a Scene, state: &'a GeoState) -> Self {
        Snapshot {
            scene,
            state,
            poses: scene.object_poses(state),
        }
    }

    fn placed(&self, e: EntityRef) -> (&'a Shape, Pose) {
        self.scene.placed(&self.poses, e)
    }

    fn centre(&self, e: EntityRef) -> Vector3 {
        self.placed(e).1.translation.vector
    }

    fn z_range(&self, e: EntityRef) -> [f64; 2] {
        let (shape, pose) = self.placed(e);
        extent_along(shape, &pose, &Vector3::z())
    }

    fn top(&self, e: EntityRef) -> Face {
        let (shape, pose) = self.placed(e);
        face(shape, &pose, Side::Top)
    }

    fn held(&self, e: EntityRef) -> bool {
        matches!(e, EntityRef::Movable(i) if self.state.held.get(i).is_some_and(Option::is_some))
    }

    pub fn resting_on(&self, x: EntityRef, y: EntityRef) -> bool {
        if x == y || self.held(x) {
            return false;
        }
        let top = self.top(y);
        if (self.z_range(x)[0] - top.frame.translation.vector.z).abs() > REST_TOLERANCE {
            return false;
        }
        let c = top.frame.inverse() * Point3::from(self.centre(x));
        top.footprint.contains(c.x, c.y)
    }

    pub fn clear_above(&self, x: EntityRef) -> bool {
        (0..self.scene.movables.len()).all(|i| !self.resting_on(EntityRef::Movable(i), x))
    }

    pub fn inside(&self, x: EntityRef, container: EntityRef) -> bool {
        if x == container {
            return false;
        }
        let c = Point3::from(self.centre(x));
        match container {
            EntityRef::Region(_) | EntityRef::Movable(_) => {
                let (shape, pose) = self.placed(container);
                contains_point(shape, &pose, &c)
            }
            EntityRef::Fixed(_) => {
                let top = self.top(container);
                let local = top.frame.inverse() * c;
                (0.0..=SURFACE_VOLUME_HEIGHT).contains(&local.z)
                    && top.footprint.contains(local.x, local.y)
            }
        }
    }

    pub fn at_edge(&self, x: EntityRef, surface: EntityRef) -> bool {
        if !self.resting_on(x, surface) {
            return false;
        }
        let top = self.top(surface);
        let base = top.frame.inverse() * Point3::from(self.scene.base_position(self.state));
        let Some((n, offset)) = nearest_edge(&top.footprint, base.x, base.y) else {
            return false;
        };
        let n_world = top.frame.rotation * Vector3::new(n[0], n[1], 0.0);
        let edge = top.frame.translation.vector.dot(&n_world) + offset;
        let (shape, pose) = self.placed(x);
        let [lo, hi] = extent_along(shape, &pose, &n_world);
        hi - edge >= EDGE_OVERHANG_FRACTION * 0.5 * (hi - lo)
    }

    pub fn touching(&self, a: EntityRef, b: EntityRef) -> bool {
        if a == b {
            return false;
        }
        let ((sa, pa), (sb, pb)) = (self.placed(a), self.placed(b));
        match (Solid::new(sa), Solid::new(sb)) {
            (Ok(a), Ok(b)) => narrow::distance(&a, &pa, &b, &pb) <= TOUCH_TOLERANCE,
            _ => false,
        }
    }

    pub fn distance(&self, a: EntityRef, b: EntityRef) -> f64 {
        (self.centre(a) - self.centre(b)).norm()
    }

    pub fn height_above(&self, a: EntityRef, b: EntityRef) -> f64 {
        self.z_range(a)[0] - self.z_range(b)[1]
    }
}

/// The edge of a footprint nearest the face-frame point `(bx, by)`: its outward unit normal
/// and its offset from the face's centre along that normal (see [`at_edge`]).
fn nearest_edge(fp: &Footprint, bx: f64, by: f64) -> Option<([f64; 2], f64)> {
    match *fp {
        Footprint::Rect { half: [hx, hy] } => {
            // The side whose line the point lies farthest beyond. Over the face that is the
            // nearest side; outside it, the side whose segment is nearest, and of the two
            // sides that are equally near past a corner, the one the point is farther out of.
            let sides = [
                ([1.0, 0.0], hx),
                ([-1.0, 0.0], hx),
                ([0.0, 1.0], hy),
                ([0.0, -1.0], hy),
            ];
            let beyond = |(n, offset): &([f64; 2], f64)| n[0] * bx + n[1] * by - offset;
            let mut best = sides[0];
            for side in &sides[1..] {
                if beyond(side) > beyond(&best) {
                    best = *side;
                }
            }
            Some(best)
        }
        Footprint::Disc { radius } => {
            let r = bx.hypot(by);
            (r > 1e-9).then(|| ([bx / r, by / r], radius))
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::scene::tests::arm_scene;
    use crate::scene::{Held, Movable, Region};
    use ctask_geom::World;

    /// The arm scene (table top at z 0.22 centred on (0, -0.6), 0.6 × 0.6; robot base at the
    /// origin) with a second cube and a cylinder on the table, a bin region beside it, and
    /// a thin plate lying on the table.
    pub fn table_scene() -> (Scene, GeoState) {
        let (mut scene, mut s) = arm_scene();
        scene.movables.push(Movable {
            name: "cube2".into(),
            shape: Shape::cuboid(0.02, 0.02, 0.02),
        });
        scene.movables.push(Movable {
            name: "can".into(),
            shape: Shape::cylinder(0.03, 0.06),
        });
        scene.regions.push(Region {
            name: "bin".into(),
            shape: Shape::cuboid(0.1, 0.1, 0.1),
            pose: Pose::translation(0.6, -0.6, 0.1),
        });
        // cube (0) at (0.1, -0.6) on the table; cube2 (1) stacked on it; can (2) elsewhere.
        s.objects.push(Pose::translation(0.1, -0.6, 0.28));
        s.objects.push(Pose::translation(-0.15, -0.5, 0.28));
        s.held.extend([None, None]);
        (scene, s)
    }

    /// The entity of `scene` named `name`.
    pub(crate) fn e(scene: &Scene, name: &str) -> EntityRef {
        scene.entity(name).expect("a test entity")
    }

    /// The entities of `scene` with these names.
    pub(crate) fn entities<const N: usize>(scene: &Scene, names: [&str; N]) -> [EntityRef; N] {
        names.map(|name| e(scene, name))
    }

    #[test]
    fn entities_resolve_by_name_in_kind_order() {
        let (scene, s) = table_scene();
        assert_eq!(scene.entity("cube"), Some(EntityRef::Movable(0)));
        assert_eq!(
            scene.entity("table"),
            Some(EntityRef::Fixed(ctask_geom::ObjectId(0)))
        );
        assert_eq!(scene.entity("bin"), Some(EntityRef::Region(0)));
        assert_eq!(scene.entity("nothing"), None);
        assert_eq!(scene.entity_name(e(&scene, "post")), "post");
        assert_eq!(scene.entity_name(EntityRef::Region(7)), "?");
        let (shape, pose) = scene.entity_geometry(&s, e(&scene, "can"));
        assert_eq!(shape, Shape::cylinder(0.03, 0.06));
        assert_eq!(pose, Pose::translation(-0.15, -0.5, 0.28));
        let top = scene.top_pose(&s, e(&scene, "table"));
        assert!((top.translation.vector - Vector3::new(0.0, -0.6, 0.22)).norm() < 1e-12);
        assert_eq!(scene.base_position(&s), Vector3::zeros());
    }

    #[test]
    fn resting_on_needs_contact_footprint_and_no_hand() {
        let (scene, mut s) = table_scene();
        let [cube, cube2, can, table] = entities(&scene, ["cube", "cube2", "can", "table"]);
        assert!(resting_on(&scene, &s, cube, table));
        assert!(resting_on(&scene, &s, cube2, cube));
        assert!(resting_on(&scene, &s, can, table));
        assert!(
            !resting_on(&scene, &s, cube2, table),
            "stacked, not on the table"
        );
        assert!(!resting_on(&scene, &s, cube, cube));
        // Within a centimetre of the top either way; not beyond.
        s.objects[2].translation.vector.z = 0.28 + 0.009;
        assert!(resting_on(&scene, &s, can, table));
        s.objects[2].translation.vector.z = 0.28 - 0.009;
        assert!(resting_on(&scene, &s, can, table));
        s.objects[2].translation.vector.z = 0.28 + 0.011;
        assert!(!resting_on(&scene, &s, can, table));
        // The centre must be over the table (its edge is at x = -0.3).
        s.objects[2] = Pose::translation(-0.3, -0.5, 0.28);
        assert!(resting_on(&scene, &s, can, table));
        s.objects[2] = Pose::translation(-0.301, -0.5, 0.28);
        assert!(!resting_on(&scene, &s, can, table));
        // A held object rests on nothing, even where it would.
        s.objects[2] = Pose::translation(-0.15, -0.5, 0.28);
        s.held[2] = Some(Held {
            link: scene.robot.root(),
            rel: s.objects[2],
        });
        assert!(!resting_on(&scene, &s, can, table));
    }

    #[test]
    fn resting_on_a_turned_table_uses_its_rectangle() {
        let (mut scene, mut s) = table_scene();
        let mut fixed = World::new();
        // A long narrow bench turned a quarter: it runs along y now.
        fixed
            .add_object(
                "bench",
                Shape::cuboid(0.5, 0.1, 0.02),
                World::WORLD,
                Pose::new(
                    Vector3::new(2.0, 0.0, 0.2),
                    Vector3::z() * std::f64::consts::FRAC_PI_2,
                ),
            )
            .expect("bench");
        scene.fixed = fixed;
        let bench = e(&scene, "bench");
        s.objects[2] = Pose::translation(2.0, 0.45, 0.28);
        assert!(resting_on(&scene, &s, e(&scene, "can"), bench));
        s.objects[2] = Pose::translation(2.2, 0.0, 0.28);
        assert!(!resting_on(&scene, &s, e(&scene, "can"), bench));
    }

    #[test]
    fn clear_above_ignores_held_objects() {
        let (scene, mut s) = table_scene();
        let (cube, cube2, can) = (e(&scene, "cube"), e(&scene, "cube2"), e(&scene, "can"));
        assert!(!clear_above(&scene, &s, cube));
        assert!(clear_above(&scene, &s, cube2));
        assert!(clear_above(&scene, &s, can));
        assert!(!clear_above(&scene, &s, e(&scene, "table")));
        s.held[1] = Some(Held {
            link: scene.robot.root(),
            rel: s.objects[1],
        });
        assert!(clear_above(&scene, &s, cube));
    }

    #[test]
    fn attached_and_hand_empty_follow_the_hand_link() {
        let (scene, mut s) = table_scene();
        let hand = HandId(0);
        let cube = e(&scene, "cube");
        assert!(hand_empty(&scene, &s, None) && hand_empty(&scene, &s, Some(hand)));
        assert!(!attached(&scene, &s, cube, None));
        let tcp_link = scene.robot.tool(scene.robot.hands()[0].tool).link;
        s.held[0] = Some(Held {
            link: tcp_link,
            rel: Pose::identity(),
        });
        assert!(attached(&scene, &s, cube, None));
        assert!(attached(&scene, &s, cube, Some(hand)));
        assert!(!hand_empty(&scene, &s, None) && !hand_empty(&scene, &s, Some(hand)));
        assert!(!attached(&scene, &s, e(&scene, "table"), None));
        // Held by another link: attached, but not by the hand, which stays empty.
        s.held[0] = Some(Held {
            link: scene.robot.root(),
            rel: Pose::identity(),
        });
        assert!(attached(&scene, &s, cube, None));
        assert!(!attached(&scene, &s, cube, Some(hand)));
        assert!(hand_empty(&scene, &s, Some(hand)));
        assert!(!hand_empty(&scene, &s, Some(HandId(5))));
        assert!(!attached(&scene, &s, cube, Some(HandId(5))));
    }

    #[test]
    fn inside_regions_objects_and_over_surfaces() {
        let (scene, mut s) = table_scene();
        let [cube, can, bin, table] = entities(&scene, ["cube", "can", "bin", "table"]);
        assert!(inside(&scene, &s, cube, table), "just above the table");
        assert!(!inside(&scene, &s, cube, bin));
        s.objects[0] = Pose::translation(0.69, -0.6, 0.05);
        assert!(inside(&scene, &s, cube, bin));
        s.objects[0] = Pose::translation(0.71, -0.6, 0.05);
        assert!(!inside(&scene, &s, cube, bin));
        // Over the table: from its top up to half a metre above, within the footprint.
        s.objects[0] = Pose::translation(0.1, -0.6, 0.71);
        assert!(inside(&scene, &s, cube, table));
        s.objects[0] = Pose::translation(0.1, -0.6, 0.73);
        assert!(!inside(&scene, &s, cube, table));
        s.objects[0] = Pose::translation(0.1, -0.6, 0.21);
        assert!(!inside(&scene, &s, cube, table), "below the top");
        // Inside a movable object's shape (the can's cylinder).
        s.objects[0] = Pose::translation(-0.15, -0.48, 0.33);
        assert!(inside(&scene, &s, cube, can));
        s.objects[0] = Pose::translation(-0.15, -0.46, 0.33);
        assert!(!inside(&scene, &s, cube, can));
        assert!(!inside(&scene, &s, can, can));
    }

    #[test]
    fn inside_a_convex_mesh_region() {
        let (mut scene, mut s) = table_scene();
        scene.regions[0].shape = Shape::ConvexMesh {
            points: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(0.2, 0.0, 0.0),
                Point3::new(0.0, 0.2, 0.0),
                Point3::new(0.0, 0.0, 0.2),
            ],
        };
        scene.regions[0].pose = Pose::translation(1.0, 0.0, 0.0);
        let (cube, bin) = (e(&scene, "cube"), e(&scene, "bin"));
        s.objects[0] = Pose::translation(1.05, 0.05, 0.05);
        assert!(inside(&scene, &s, cube, bin));
        s.objects[0] = Pose::translation(1.1, 0.1, 0.1);
        assert!(!inside(&scene, &s, cube, bin));
    }

    #[test]
    fn at_edge_overhangs_the_side_nearest_the_robot() {
        let (scene, mut s) = table_scene();
        let (can, table) = (e(&scene, "can"), e(&scene, "table"));
        // The robot stands at the origin, so the table's near edge is its +y side (y = -0.3).
        // The can is 6 cm wide: a quarter of its 3 cm half-width is 7.5 mm of overhang.
        s.objects[2] = Pose::translation(0.0, -0.3 - 0.03 + 0.0076, 0.28);
        assert!(at_edge(&scene, &s, can, table));
        s.objects[2] = Pose::translation(0.0, -0.3 - 0.03 + 0.0074, 0.28);
        assert!(!at_edge(&scene, &s, can, table));
        // Overhanging the far edge instead does not count.
        s.objects[2] = Pose::translation(0.0, -0.9 + 0.01, 0.28);
        assert!(resting_on(&scene, &s, can, table));
        assert!(!at_edge(&scene, &s, can, table));
        // Nor does hanging off so far that the centre leaves the table.
        s.objects[2] = Pose::translation(0.0, -0.29, 0.28);
        assert!(!at_edge(&scene, &s, can, table));
    }

    #[test]
    fn nearest_edge_of_a_rectangle_and_a_disc() {
        let fp = Footprint::Rect { half: [1.0, 0.5] };
        assert_eq!(nearest_edge(&fp, 3.0, 0.0), Some(([1.0, 0.0], 1.0)));
        assert_eq!(nearest_edge(&fp, 0.5, -2.0), Some(([0.0, -1.0], 0.5)));
        // Past a corner: the side the point is farther out of.
        assert_eq!(nearest_edge(&fp, -1.5, 2.0), Some(([0.0, 1.0], 0.5)));
        assert_eq!(nearest_edge(&fp, -2.5, 1.0), Some(([-1.0, 0.0], 1.0)));
        // Over the face: the nearest side.
        assert_eq!(nearest_edge(&fp, 0.9, 0.2), Some(([1.0, 0.0], 1.0)));
        let disc = Footprint::Disc { radius: 0.4 };
        assert_eq!(nearest_edge(&disc, 0.0, -2.0), Some(([0.0, -1.0], 0.4)));
        assert_eq!(nearest_edge(&disc, 0.0, 0.0), None);
    }

    #[test]
    fn touching_distance_and_height() {
        let (scene, mut s) = table_scene();
        let [cube, cube2, can, table, post] =
            entities(&scene, ["cube", "cube2", "can", "table", "post"]);
        assert!(touching(&scene, &s, cube, table));
        assert!(touching(&scene, &s, cube, cube2));
        assert!(!touching(&scene, &s, cube2, table));
        assert!(!touching(&scene, &s, cube, cube));
        assert!(!touching(&scene, &s, can, post));
        // A millimetre of gap still touches, two do not.
        s.objects[2].translation.vector.z += 0.0009;
        assert!(touching(&scene, &s, can, table));
        s.objects[2].translation.vector.z += 0.0011;
        assert!(!touching(&scene, &s, can, table));
        assert!((distance(&scene, &s, cube, cube2) - 0.04).abs() < 1e-12);
        assert!((height_above(&scene, &s, cube2, table) - 0.04).abs() < 1e-12);
        assert!((height_above(&scene, &s, cube, table)).abs() < 1e-12);
        assert!((height_above(&scene, &s, table, cube) + 0.08).abs() < 1e-12);
        // A held object is measured where its link carries it.
        let tcp = scene.robot.tool(scene.robot.hands()[0].tool).link;
        s.held[0] = Some(Held {
            link: tcp,
            rel: Pose::identity(),
        });
        let (_, p) = scene.entity_geometry(&s, cube);
        assert!((p.translation.vector - Vector3::new(0.4, 0.0, 0.5)).norm() < 1e-12);
        assert!((distance(&scene, &s, cube, post) - (0.4f64.hypot(0.55))).abs() < 1e-12);
    }
}
