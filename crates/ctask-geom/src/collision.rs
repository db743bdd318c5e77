//! Collision checking of a robot (and the objects it carries) against a static world and
//! against itself, with a broad phase on axis-aligned boxes and distance queries.
//!
//! A [`CollisionModel`] is built once per robot and world; queries take the link poses from
//! forward kinematics and a [`CollisionWorkspace`] of preallocated buffers, so a check
//! allocates nothing. All shapes are closed sets: touching counts as collision.

use crate::fk::{step_frame, step_links};
use crate::narrow;
use crate::pose::{Frame, Pose, Vector3, pose_is_finite};
use crate::robot::{LinkId, Robot};
use crate::shapes::{Shape, ShapeError, Solid};
use crate::sweep::PairSweep;
use crate::world::{ObjectId, World};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};

/// Worlds with at most this many objects are scanned linearly: a packed array of boxes beats
/// walking a tree at these sizes, and the tree takes over where the scan would grow linearly.
const LINEAR_SCAN_MAX: usize = 16;

/// Self-collision pair lists longer than this are tested with a sweep over the geometry's
/// boxes instead of pair by pair (from about 24 links with every non-adjacent pair, where
/// the two cost the same: `cargo bench -p ctask-geom -- self_collision`).
const SWEEP_MIN_PAIRS: usize = 256;

/// Which robot geometry is checked against what.
#[derive(Clone, Debug, Default)]
pub struct CollisionConfig {
    /// Link pairs tested for self-collision. Pairs of a link with itself are ignored.
    pub self_pairs: Vec<(LinkId, LinkId)>,
}

/// The most links a robot's self-collision pairs are set up for, by `ctask run` and by
/// `ctask validate` alike. Links three or more joints apart are checked against each other,
/// so the pairs grow with the square of the links (two million at this size, where setting
/// them up and writing them into a plan takes a fraction of a second); real robots have tens
/// to a few hundred.
pub const MAX_ROBOT_LINKS: usize = 2048;

/// The most pairs of collision shapes a robot's self-collision check may test: links with
/// many shapes each multiply the pairs of their links (four million here, what
/// [`MAX_ROBOT_LINKS`] links of one shape come to).
pub const MAX_SHAPE_PAIRS: u64 = 1 << 22;

impl CollisionConfig {
    /// How many geometry pairs the listed link pairs stand for on `robot` (each distinct
    /// pair of links once): what a [`CollisionModel`] tests and holds for self-collision,
    /// counted without building it.
    pub fn geometry_pairs(&self, robot: &Robot) -> u64 {
        let n = robot.links().len();
        let mut links: Vec<(usize, usize)> = self
            .self_pairs
            .iter()
            .filter(|(a, b)| a != b && a.idx() < n && b.idx() < n)
            .map(|&(a, b)| (a.idx().min(b.idx()), a.idx().max(b.idx())))
            .collect();
        links.sort_unstable();
        links.dedup();
        let shapes = |l: usize| robot.links()[l].geometry.len() as u64;
        links.iter().map(|&(a, b)| shapes(a) * shapes(b)).sum()
    }

    /// Self-collision between every pair of links that are not joined by a joint: the usual
    /// default when adjacent links overlap at their joints by design.
    pub fn non_adjacent(robot: &Robot) -> Self {
        let n = robot.links().len();
        let mut self_pairs = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                let (la, lb) = (LinkId::from_idx(a), LinkId::from_idx(b));
                let adjacent = robot.joints().iter().any(|j| {
                    (j.parent == la && j.child == lb) || (j.parent == lb && j.child == la)
                });
                if !adjacent {
                    self_pairs.push((la, lb));
                }
            }
        }
        CollisionConfig { self_pairs }
    }
}

/// A part of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactPart {
    /// Geometry `index` (position in the link's geometry list) of a robot link.
    Link { link: LinkId, index: usize },
    /// An object carried by the robot.
    Attached(usize),
    /// A world obstacle.
    World(ObjectId),
    /// The world's floor.
    Floor,
}

/// The first colliding pair found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Contact {
    pub a: ContactPart,
    pub b: ContactPart,
}

/// An object rigidly attached to a link (a grasped cup): it moves with the link, collides
/// with the world and with every robot link except `touch_links` and the link it is on.
#[derive(Clone, Debug)]
pub struct Attachment {
    pub name: String,
    pub link: LinkId,
    pub shape: Shape,
    /// Pose of the object in the link frame.
    pub pose: Pose,
    pub touch_links: Vec<LinkId>,
}

#[derive(Clone, Debug)]
struct RobotGeom {
    link: LinkId,
    origin: Frame,
    /// The origin has no rotation: placing the geometry is a translation of the link frame.
    translation_only: bool,
    solid: Solid,
    part: ContactPart,
    /// The geometry stands on the floor and may touch it (a grounded link's).
    on_floor: bool,
}

impl RobotGeom {
    fn new(link: LinkId, origin: &Pose, solid: Solid, part: ContactPart) -> Self {
        RobotGeom {
            link,
            origin: Frame::from_pose(origin),
            translation_only: origin.rotation.angle() == 0.0,
            solid,
            part,
            on_floor: false,
        }
    }

    #[inline(always)]
    fn place(&self, link: &Frame) -> Frame {
        if self.translation_only {
            link.translated(&self.origin.pos)
        } else {
            link.mul(&self.origin)
        }
    }
}

/// Preallocated buffers for queries: link frames, then per robot geometry its world frame
/// and box.
#[derive(Clone, Debug)]
pub struct CollisionWorkspace {
    /// The link frames of the last [`CollisionModel::config_in_collision`] (only the links
    /// it reached before the first hit are current).
    pub link_frames: Vec<Frame>,
    geom_frames: Vec<Frame>,
    geom_boxes: Vec<[f64; 6]>,
    /// The sweep's order of the geometry.
    order: Vec<u32>,
}

/// Why a collision model could not be built or changed.
#[derive(Clone, Debug, PartialEq)]
pub enum CollisionError {
    Shape { name: String, error: ShapeError },
    NonFinitePose { name: String },
    UnknownLink(LinkId),
}

impl std::fmt::Display for CollisionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CollisionError::Shape { name, error } => write!(f, "`{name}`: {error}"),
            CollisionError::NonFinitePose { name } => write!(f, "`{name}` has a non-finite pose"),
            CollisionError::UnknownLink(l) => write!(f, "unknown link {}", l.0),
        }
    }
}

impl std::error::Error for CollisionError {}

/// The robot's geometry, the world's obstacles with their broad phase, and the pairs to test.
#[derive(Clone, Debug)]
pub struct CollisionModel {
    n_links: usize,
    geoms: Vec<RobotGeom>,
    /// Geometry pairs for self-collision, as indices into `geoms`.
    self_pairs: Vec<(u32, u32)>,
    /// The same pairs arranged for a sweep, when there are many.
    self_sweep: Option<PairSweep>,
    config: CollisionConfig,
    attachments: Vec<Attachment>,
    n_link_geoms: usize,
    /// For each link, the range of its geometry in `geoms`.
    link_geoms: Vec<(u32, u32)>,
    world_solids: Vec<Solid>,
    world_frames: Vec<Frame>,
    world_ids: Vec<ObjectId>,
    world_boxes: Vec<[f64; 6]>,
    world_bvh: Option<Bvh>,
    /// The floor's height: geometry that does not stand on it touches it when its lowest
    /// point is at or below it.
    floor: Option<f64>,
}

#[inline]
pub(crate) fn boxes_overlap(a: &[f64; 6], b: &[f64; 6]) -> bool {
    // Inclusive comparisons, matching the closed-set narrow phase.
    a[0] <= b[3] && b[0] <= a[3] && a[1] <= b[4] && b[1] <= a[4] && a[2] <= b[5] && b[2] <= a[5]
}

#[inline]
fn pack(lo: Vector3, hi: Vector3) -> [f64; 6] {
    [lo.x, lo.y, lo.z, hi.x, hi.y, hi.z]
}

/// Squared distance between two boxes (0 when they overlap).
#[inline]
fn box_gap_sq(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let mut s = 0.0;
    for k in 0..3 {
        let g = (a[k] - b[k + 3]).max(b[k] - a[k + 3]).max(0.0);
        s += g * g;
    }
    s
}

impl CollisionModel {
    pub fn new(robot: &Robot, world: &World, config: CollisionConfig) -> Self {
        let mut geoms = Vec::new();
        let mut link_geoms = Vec::with_capacity(robot.links().len());
        let grounded = robot.grounded_links();
        for (li, link) in robot.links().iter().enumerate() {
            let first = geoms.len() as u32;
            for (gi, g) in link.geometry.iter().enumerate() {
                let id = LinkId::from_idx(li);
                let mut geom = RobotGeom::new(
                    id,
                    &g.origin,
                    g.solid.clone(),
                    ContactPart::Link {
                        link: id,
                        index: gi,
                    },
                );
                geom.on_floor = grounded[li];
                geoms.push(geom);
            }
            link_geoms.push((first, geoms.len() as u32));
        }
        let n_link_geoms = geoms.len();
        let mut world_solids = Vec::new();
        let mut world_frames = Vec::new();
        let mut world_ids = Vec::new();
        let mut world_boxes = Vec::new();
        for (i, o) in world.objects().iter().enumerate() {
            let id = ObjectId::from_idx(i);
            let pose = world.object_pose(id);
            let (lo, hi) = o.solid.aabb(&pose);
            world_boxes.push(pack(lo, hi));
            world_solids.push(o.solid.clone());
            world_frames.push(Frame::from_pose(&pose));
            world_ids.push(id);
        }
        let world_bvh = (world_boxes.len() > LINEAR_SCAN_MAX).then(|| {
            let leaves: Vec<Aabb> = world_boxes
                .iter()
                .map(|b| {
                    Aabb::new(
                        parry3d_f64::math::Vector::new(b[0], b[1], b[2]),
                        parry3d_f64::math::Vector::new(b[3], b[4], b[5]),
                    )
                })
                .collect();
            Bvh::from_leaves(BvhBuildStrategy::default(), &leaves)
        });
        let mut m = CollisionModel {
            n_links: robot.links().len(),
            geoms,
            self_pairs: Vec::new(),
            self_sweep: None,
            config,
            attachments: Vec::new(),
            n_link_geoms,
            link_geoms,
            world_solids,
            world_frames,
            world_ids,
            world_boxes,
            world_bvh,
            floor: world.floor(),
        };
        m.rebuild_pairs();
        m
    }

    /// Expands the link pairs of the configuration (and the attachments' rules) into geometry
    /// pairs, once, so that a check only walks a flat list.
    fn rebuild_pairs(&mut self) {
        // Each listed link pair once, then the geometry of the two links pair by pair, in
        // the order of the geometry indices: the work follows the list, not the square of
        // the links.
        let mut links: Vec<(usize, usize)> = self
            .config
            .self_pairs
            .iter()
            .filter(|(a, b)| a != b && a.idx() < self.n_links && b.idx() < self.n_links)
            .map(|&(a, b)| (a.idx().min(b.idx()), a.idx().max(b.idx())))
            .collect();
        links.sort_unstable();
        links.dedup();
        let mut pairs = Vec::new();
        for (a, b) in links {
            let (a0, a1) = self.link_geoms[a];
            let (b0, b1) = self.link_geoms[b];
            for i in a0..a1 {
                for j in b0..b1 {
                    pairs.push((i.min(j), i.max(j)));
                }
            }
        }
        pairs.sort_unstable();
        for (k, att) in self.attachments.iter().enumerate() {
            let gi = self.n_link_geoms + k;
            for j in 0..self.n_link_geoms {
                let l = self.geoms[j].link;
                if l != att.link && !att.touch_links.contains(&l) {
                    pairs.push((j as u32, gi as u32));
                }
            }
        }
        // A link's shapes are a group of the sweep (never paired with each other); each
        // attachment is a group of its own.
        let groups: Vec<u32> = self.geoms[..self.n_link_geoms]
            .iter()
            .map(|g| g.link.idx() as u32)
            .collect();
        self.self_sweep = (pairs.len() > SWEEP_MIN_PAIRS)
            .then(|| PairSweep::grouped(self.geoms.len(), &pairs, &groups));
        self.self_pairs = pairs;
    }

    pub fn workspace(&self) -> CollisionWorkspace {
        CollisionWorkspace {
            link_frames: vec![Frame::identity(); self.n_links],
            geom_frames: vec![Frame::identity(); self.geoms.len()],
            geom_boxes: vec![[0.0; 6]; self.geoms.len()],
            order: Vec::with_capacity(self.geoms.len()),
        }
    }

    /// Number of world obstacles.
    pub fn world_len(&self) -> usize {
        self.world_solids.len()
    }

    /// Number of geometry pairs tested for self-collision.
    pub fn self_pair_count(&self) -> usize {
        self.self_pairs.len()
    }

    /// Attaches an object to a link; returns its index among the attachments.
    pub fn attach(&mut self, att: Attachment) -> Result<usize, CollisionError> {
        if att.link.idx() >= self.n_links {
            return Err(CollisionError::UnknownLink(att.link));
        }
        if !pose_is_finite(&att.pose) {
            return Err(CollisionError::NonFinitePose { name: att.name });
        }
        let solid = Solid::new(&att.shape).map_err(|error| CollisionError::Shape {
            name: att.name.clone(),
            error,
        })?;
        let k = self.attachments.len();
        self.geoms.push(RobotGeom::new(
            att.link,
            &att.pose,
            solid,
            ContactPart::Attached(k),
        ));
        self.attachments.push(att);
        self.rebuild_pairs();
        Ok(k)
    }

    /// Removes every attached object (a hand opened).
    pub fn detach_all(&mut self) {
        self.geoms.truncate(self.n_link_geoms);
        self.attachments.clear();
        self.rebuild_pairs();
    }

    pub fn attachments(&self) -> &[Attachment] {
        &self.attachments
    }

    /// A workspace made before an attach has too few slots; growing it keeps the query
    /// correct (and allocates only that once).
    #[inline]
    fn fit(&self, ws: &mut CollisionWorkspace) {
        if ws.geom_frames.len() < self.geoms.len() {
            ws.geom_frames.resize(self.geoms.len(), Frame::identity());
            ws.geom_boxes.resize(self.geoms.len(), [0.0; 6]);
        }
        if ws.link_frames.len() < self.n_links {
            ws.link_frames.resize(self.n_links, Frame::identity());
        }
    }

    /// Places robot geometry `i` from its link's frame and computes its box.
    #[inline]
    fn place_one(&self, i: usize, ws: &mut CollisionWorkspace) {
        let link = ws.link_frames[self.geoms[i].link.idx()];
        self.place_from(i, &link, ws);
    }

    /// [`CollisionModel::place_one`] with the link frame given by value: the hot path passes
    /// the frame forward kinematics just computed, which avoids reloading it from memory
    /// right after it was stored (a store-forwarding stall on every check).
    #[inline(always)]
    fn place_from(&self, i: usize, link: &Frame, ws: &mut CollisionWorkspace) {
        let g = &self.geoms[i];
        let f = g.place(link);
        let (lo, hi) = g.solid.aabb_frame(&f);
        ws.geom_frames[i] = f;
        ws.geom_boxes[i] = pack(lo, hi);
    }

    fn load_poses(&self, link_poses: &[Pose], ws: &mut CollisionWorkspace) {
        self.fit(ws);
        for (f, p) in ws.link_frames.iter_mut().zip(link_poses) {
            *f = Frame::from_pose(p);
        }
        for i in 0..self.geoms.len() {
            self.place_one(i, ws);
        }
    }

    /// The first world obstacle that robot geometry `i` (already placed) touches.
    #[inline(always)]
    fn world_hit(&self, i: usize, ws: &CollisionWorkspace) -> Option<usize> {
        let bb = &ws.geom_boxes[i];
        let g = &self.geoms[i];
        let f = &ws.geom_frames[i];
        let test = |o: usize| {
            boxes_overlap(bb, &self.world_boxes[o])
                && narrow::intersects_frames(
                    &g.solid,
                    f,
                    &self.world_solids[o],
                    &self.world_frames[o],
                )
        };
        match &self.world_bvh {
            None => (0..self.world_solids.len()).find(|&o| test(o)),
            Some(bvh) => {
                let q = Aabb::new(
                    parry3d_f64::math::Vector::new(bb[0], bb[1], bb[2]),
                    parry3d_f64::math::Vector::new(bb[3], bb[4], bb[5]),
                );
                bvh.intersect_aabb(&q)
                    .map(|o| o as usize)
                    .find(|&o| test(o))
            }
        }
    }

    /// Whether placed robot geometry `i` reaches the floor. Every solid's box is exact in z
    /// (its lowest point is the box's bottom), so the box alone decides.
    #[inline(always)]
    fn floor_hit(&self, i: usize, ws: &CollisionWorkspace) -> bool {
        self.floor
            .is_some_and(|z| !self.geoms[i].on_floor && ws.geom_boxes[i][2] <= z)
    }

    /// Whether placed robot geometry `i` touches the floor or a world obstacle.
    #[inline(always)]
    fn hits_world(&self, i: usize, ws: &CollisionWorkspace) -> bool {
        self.floor_hit(i, ws) || self.world_hit(i, ws).is_some()
    }

    /// Whether placed robot geometry `i` and `j` touch.
    #[inline(always)]
    fn pair_touches(&self, i: usize, j: usize, ws: &CollisionWorkspace) -> bool {
        boxes_overlap(&ws.geom_boxes[i], &ws.geom_boxes[j])
            && narrow::intersects_frames(
                &self.geoms[i].solid,
                &ws.geom_frames[i],
                &self.geoms[j].solid,
                &ws.geom_frames[j],
            )
    }

    /// The first self-collision pair (in the order of the pair list) that touches.
    fn self_hit(&self, ws: &mut CollisionWorkspace) -> Option<(usize, usize)> {
        let Some(sweep) = &self.self_sweep else {
            return self
                .self_pairs
                .iter()
                .map(|&(i, j)| (i as usize, j as usize))
                .find(|&(i, j)| self.pair_touches(i, j, ws));
        };
        let mut order = std::mem::take(&mut ws.order);
        let mut first: Option<u32> = None;
        sweep.overlaps(&ws.geom_boxes, &mut order, |i, j| {
            if let Some(pos) = sweep.position(i as u32, j as u32)
                && first.is_none_or(|f| pos < f)
                && self.pair_touches(i, j, ws)
            {
                first = Some(pos);
            }
            false
        });
        ws.order = order;
        first.map(|pos| {
            let (i, j) = self.self_pairs[pos as usize];
            (i as usize, j as usize)
        })
    }

    /// Whether any self-collision pair touches.
    #[inline]
    fn self_touches(&self, ws: &mut CollisionWorkspace) -> bool {
        let Some(sweep) = &self.self_sweep else {
            return self
                .self_pairs
                .iter()
                .any(|&(i, j)| self.pair_touches(i as usize, j as usize, ws));
        };
        let mut order = std::mem::take(&mut ws.order);
        let hit = sweep.overlaps(&ws.geom_boxes, &mut order, |i, j| {
            self.pair_touches(i, j, ws)
        });
        ws.order = order;
        hit
    }

    /// The first contact for the given link poses, world contacts first.
    pub fn first_contact(
        &self,
        link_poses: &[Pose],
        ws: &mut CollisionWorkspace,
    ) -> Option<Contact> {
        self.load_poses(link_poses, ws);
        for i in 0..self.geoms.len() {
            if self.floor_hit(i, ws) {
                return Some(Contact {
                    a: self.geoms[i].part,
                    b: ContactPart::Floor,
                });
            }
            if let Some(o) = self.world_hit(i, ws) {
                return Some(Contact {
                    a: self.geoms[i].part,
                    b: ContactPart::World(self.world_ids[o]),
                });
            }
        }
        self.self_hit(ws).map(|(i, j)| Contact {
            a: self.geoms[i].part,
            b: self.geoms[j].part,
        })
    }

    /// Every pair of links among the self-collision pairs that touch at these link poses
    /// (each pair once, in the order of the pairs): one pass, for finding the pairs that a
    /// robot's model makes overlap by design.
    pub fn self_contacts(
        &self,
        link_poses: &[Pose],
        ws: &mut CollisionWorkspace,
    ) -> Vec<(LinkId, LinkId)> {
        self.load_poses(link_poses, ws);
        let mut out: Vec<(LinkId, LinkId)> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for &(i, j) in &self.self_pairs {
            let (i, j) = (i as usize, j as usize);
            let touch = boxes_overlap(&ws.geom_boxes[i], &ws.geom_boxes[j])
                && narrow::intersects_frames(
                    &self.geoms[i].solid,
                    &ws.geom_frames[i],
                    &self.geoms[j].solid,
                    &ws.geom_frames[j],
                );
            if !touch {
                continue;
            }
            if let (ContactPart::Link { link: a, .. }, ContactPart::Link { link: b, .. }) =
                (self.geoms[i].part, self.geoms[j].part)
                && seen.insert((a, b))
            {
                out.push((a, b));
            }
        }
        out
    }

    /// Whether the robot at these link poses touches the world or itself.
    pub fn in_collision(&self, link_poses: &[Pose], ws: &mut CollisionWorkspace) -> bool {
        self.load_poses(link_poses, ws);
        (0..self.geoms.len()).any(|i| self.hits_world(i, ws)) || self.self_touches(ws)
    }

    /// Whether configuration `q` of `robot` touches the world or itself: forward kinematics
    /// link by link, each link's geometry tested against the world as soon as its frame is
    /// known (so a hit near the root skips the rest of the chain), then self-collision.
    #[inline]
    pub fn config_in_collision(
        &self,
        robot: &Robot,
        q: &[f64],
        ws: &mut CollisionWorkspace,
    ) -> bool {
        self.fit(ws);
        let root = robot.root().idx();
        let mut prev = Frame::from_pose(&robot.base_pose);
        let mut prev_link = root;
        ws.link_frames[root] = prev;
        for i in self.link_geoms[root].0 as usize..self.link_geoms[root].1 as usize {
            self.place_from(i, &prev, ws);
            if self.hits_world(i, ws) {
                return true;
            }
        }
        for step in 0..robot.joints().len() {
            let (parent, child) = step_links(robot, step);
            // In a chain the parent is the link just computed: use it from registers.
            let pf = if parent == prev_link {
                prev
            } else {
                ws.link_frames[parent]
            };
            let f = step_frame(robot, step, &pf, q);
            ws.link_frames[child] = f;
            let (a, b) = self.link_geoms[child];
            for i in a as usize..b as usize {
                self.place_from(i, &f, ws);
                if self.hits_world(i, ws) {
                    return true;
                }
            }
            prev = f;
            prev_link = child;
        }
        for i in self.n_link_geoms..self.geoms.len() {
            self.place_one(i, ws);
            if self.hits_world(i, ws) {
                return true;
            }
        }
        self.self_touches(ws)
    }

    /// The smallest distance between robot geometry (and attachments) and the world, its
    /// floor included; 0 when they touch, infinity for an empty world. Pairs whose boxes are farther apart than the
    /// best distance so far are skipped.
    pub fn world_distance(&self, link_poses: &[Pose], ws: &mut CollisionWorkspace) -> f64 {
        self.load_poses(link_poses, ws);
        let mut best = f64::INFINITY;
        for (i, g) in self.geoms.iter().enumerate() {
            if let Some(z) = self.floor
                && !g.on_floor
            {
                best = best.min((ws.geom_boxes[i][2] - z).max(0.0));
                if best <= 0.0 {
                    return 0.0;
                }
            }
            for o in 0..self.world_solids.len() {
                if box_gap_sq(&ws.geom_boxes[i], &self.world_boxes[o]) >= best * best {
                    continue;
                }
                let d = narrow::distance_frames(
                    &g.solid,
                    &ws.geom_frames[i],
                    &self.world_solids[o],
                    &self.world_frames[o],
                );
                best = best.min(d);
                if best <= 0.0 {
                    return 0.0;
                }
            }
        }
        best
    }

    /// The smallest distance between the self-collision pairs; infinity when there are none.
    pub fn self_distance(&self, link_poses: &[Pose], ws: &mut CollisionWorkspace) -> f64 {
        self.load_poses(link_poses, ws);
        let mut best = f64::INFINITY;
        for &(i, j) in &self.self_pairs {
            let (i, j) = (i as usize, j as usize);
            if box_gap_sq(&ws.geom_boxes[i], &ws.geom_boxes[j]) >= best * best {
                continue;
            }
            best = best.min(narrow::distance_frames(
                &self.geoms[i].solid,
                &ws.geom_frames[i],
                &self.geoms[j].solid,
                &ws.geom_frames[j],
            ));
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fk::forward_kinematics;
    use crate::pose::Point3;
    use crate::robot::{JointKind, PlanarChain, RobotBuilder, VarLimit};

    /// A three-link arm of unit-length capsules (radius 0.25) turning about z at the origin.
    fn arm() -> Robot {
        let mut b = RobotBuilder::new("arm");
        let cap = Shape::capsule(Point3::origin(), Point3::new(1.0, 0.0, 0.0), 0.25);
        b.link("base").link("l1").link("l2").link("l3");
        b.geometry("l1", cap.clone(), Pose::identity());
        b.geometry("l2", cap.clone(), Pose::identity());
        b.geometry("l3", cap, Pose::identity());
        let z = JointKind::Revolute {
            axis: Vector3::z_axis(),
        };
        let lim = vec![VarLimit::new(-3.2, 3.2)];
        b.joint("j1", z.clone(), "base", "l1", Pose::identity(), lim.clone());
        b.joint(
            "j2",
            z.clone(),
            "l1",
            "l2",
            Pose::translation(1.0, 0.0, 0.0),
            lim.clone(),
        );
        b.joint("j3", z, "l2", "l3", Pose::translation(1.0, 0.0, 0.0), lim);
        b.build().expect("valid arm")
    }

    fn wall_at(x: f64) -> World {
        let mut w = World::new();
        w.add_object(
            "wall",
            Shape::cuboid(0.5, 2.0, 0.5),
            World::WORLD,
            Pose::translation(x, 0.0, 0.0),
        )
        .expect("valid box");
        w
    }

    #[test]
    fn robot_against_world_and_itself() {
        let r = arm();
        // Stretched out, the tip's end cap reaches x = 3.25; the wall's face is at x - 0.5.
        // All these numbers are exact in binary, so "touching" is exactly touching.
        let touching = CollisionModel::new(&r, &wall_at(3.75), CollisionConfig::non_adjacent(&r));
        assert_eq!(
            touching.self_pair_count(),
            1,
            "only l1-l3 are non-adjacent with geometry"
        );
        let mut ws = touching.workspace();
        assert!(touching.config_in_collision(&r, &[0.0, 0.0, 0.0], &mut ws));
        let mut fk = vec![Pose::identity(); r.links().len()];
        crate::fk::forward_kinematics(&r, &[0.0, 0.0, 0.0], &mut fk);
        let c = touching.first_contact(&fk, &mut ws).expect("a contact");
        assert_eq!(c.b, ContactPart::World(ObjectId(0)));
        let apart =
            CollisionModel::new(&r, &wall_at(3.75 + 1e-9), CollisionConfig::non_adjacent(&r));
        assert!(!apart.config_in_collision(&r, &[0.0, 0.0, 0.0], &mut ws));
        let m = apart;
        // Folded back onto itself: l3 crosses l1.
        assert!(m.config_in_collision(&r, &[0.0, 2.8, 2.8], &mut ws));
        forward_kinematics(&r, &[0.0, 2.8, 2.8], &mut fk);
        let c = m.first_contact(&fk, &mut ws).expect("self contact");
        assert!(matches!(c.b, ContactPart::Link { .. }));
        assert_eq!(m.self_distance(&fk, &mut ws), 0.0);
        // Folded up out of the wall's reach.
        forward_kinematics(&r, &[1.5, 0.5, 0.5], &mut fk);
        assert!(!m.in_collision(&fk, &mut ws));
        assert!(m.world_distance(&fk, &mut ws) > 0.0);
        assert!(m.self_distance(&fk, &mut ws) > 0.0);
    }

    #[test]
    fn the_floor_stops_all_but_what_stands_on_it() {
        // The arm turns in the plane z = 0 with capsules of radius 0.25: below a floor at
        // z = -0.25 it touches it, above a floor at -0.3 it is free.
        let mut b = RobotBuilder::new("arm");
        let cap = Shape::capsule(Point3::origin(), Point3::new(1.0, 0.0, 0.0), 0.25);
        b.link("base").link("plate").link("l1");
        // The base and the plate fixed to it reach far below every floor here.
        b.geometry("base", Shape::sphere(1.0), Pose::identity());
        b.geometry("plate", Shape::cuboid(0.5, 0.5, 2.0), Pose::identity());
        b.geometry("l1", cap, Pose::translation(0.5, 0.0, 0.0));
        let z = JointKind::Revolute {
            axis: Vector3::z_axis(),
        };
        b.joint(
            "fix",
            JointKind::Fixed,
            "base",
            "plate",
            Pose::identity(),
            vec![],
        );
        let lim = vec![VarLimit::new(-3.2, 3.2)];
        b.joint("j1", z, "plate", "l1", Pose::identity(), lim);
        let r = b.build().expect("valid arm");
        assert_eq!(r.grounded_links(), vec![true, true, false]);
        let q = [0.0];
        let mut fk = vec![Pose::identity(); r.links().len()];
        forward_kinematics(&r, &q, &mut fk);
        for (floor, touches) in [(-0.25, true), (-0.3, false)] {
            let mut w = World::new();
            w.set_floor(Some(floor));
            let m = CollisionModel::new(&r, &w, CollisionConfig::default());
            let mut ws = m.workspace();
            assert_eq!(m.config_in_collision(&r, &q, &mut ws), touches, "{floor}");
            assert_eq!(m.in_collision(&fk, &mut ws), touches, "{floor}");
            let c = m.first_contact(&fk, &mut ws);
            assert_eq!(c.map(|c| c.b), touches.then_some(ContactPart::Floor));
            let d = m.world_distance(&fk, &mut ws);
            assert!((d - if touches { 0.0 } else { 0.05 }).abs() < 1e-12, "{d}");
        }
        // A carried object hanging below the floor touches it, whatever it hangs from.
        let mut w = World::new();
        w.set_floor(Some(-0.3));
        let mut m = CollisionModel::new(&r, &w, CollisionConfig::default());
        m.attach(Attachment {
            name: "box".into(),
            link: LinkId(0),
            shape: Shape::cuboid(0.1, 0.1, 0.1),
            pose: Pose::translation(0.0, 3.0, -0.25),
            touch_links: vec![],
        })
        .expect("valid attachment");
        let mut ws = m.workspace();
        assert!(m.config_in_collision(&r, &q, &mut ws));
        // A planar base slides on the floor: its link stands on it.
        let mut b = RobotBuilder::new("cart");
        b.link("world").link("body");
        b.geometry("body", Shape::cuboid(0.5, 0.5, 0.5), Pose::identity());
        b.joint(
            "base",
            JointKind::Planar,
            "world",
            "body",
            Pose::identity(),
            VarLimit::planar(5.0),
        );
        let cart = b.build().expect("valid cart");
        let mut w = World::new();
        w.set_floor(Some(0.0));
        let m = CollisionModel::new(&cart, &w, CollisionConfig::default());
        let mut ws = m.workspace();
        assert!(!m.config_in_collision(&cart, &[1.0, 2.0, 0.5], &mut ws));
    }

    #[test]
    fn attached_object_moves_with_the_link() {
        let r = arm();
        let mut w = World::new();
        w.add_object(
            "post",
            Shape::cuboid(0.1, 0.1, 1.0),
            World::WORLD,
            Pose::translation(1.0, 2.5, 0.0),
        )
        .expect("valid");
        let mut m = CollisionModel::new(&r, &w, CollisionConfig::default());
        let mut ws = m.workspace();
        // Pointing straight up along y, beside the post at x = 1.
        let q = [std::f64::consts::FRAC_PI_2, 0.0, 0.0];
        assert!(!m.config_in_collision(&r, &q, &mut ws));
        let l3 = r.link_by_name("l3").expect("exists");
        m.attach(Attachment {
            name: "stick".into(),
            link: l3,
            shape: Shape::cuboid(0.3, 0.02, 0.02),
            pose: Pose::translation(1.2, 0.0, 0.0),
            touch_links: vec![],
        })
        .expect("valid attachment");
        // The stick continues the arm upwards (y in [2.9, 3.5]): clear of the post.
        assert!(!m.config_in_collision(&r, &q, &mut ws));
        m.detach_all();
        m.attach(Attachment {
            name: "cross bar".into(),
            link: l3,
            shape: Shape::cuboid(0.02, 1.0, 0.02),
            pose: Pose::translation(0.5, 0.0, 0.0),
            touch_links: vec![],
        })
        .expect("valid attachment");
        // Across the arm at y = 2.5 it spans x in [-1, 1] and reaches the post.
        let mut fk = vec![Pose::identity(); r.links().len()];
        forward_kinematics(&r, &q, &mut fk);
        let c = m.first_contact(&fk, &mut ws);
        assert!(
            matches!(
                c,
                Some(Contact {
                    a: ContactPart::Attached(0),
                    b: ContactPart::World(_)
                })
            ),
            "{c:?}"
        );
        assert!(
            m.attach(Attachment {
                name: "bad".into(),
                link: l3,
                shape: Shape::sphere(0.0),
                pose: Pose::identity(),
                touch_links: vec![],
            })
            .is_err()
        );
    }

    /// A planar snake of `n` unit-length capsule links: folds onto itself for most angles.
    fn snake(n: usize) -> Robot {
        lumpy_snake(n, 0)
    }

    /// A snake whose middle link carries `lump` more spheres along its capsule, overlapping
    /// one another.
    fn lumpy_snake(n: usize, lump: usize) -> Robot {
        let mut b = RobotBuilder::new("snake");
        b.link("base");
        let links = b.planar_chain(&PlanarChain {
            link: "l",
            joint: "j",
            parent: "base",
            origin: Pose::identity(),
            spacing: 1.0,
            limits: vec![VarLimit::new(-3.2, 3.2); n],
        });
        for (i, name) in links.iter().enumerate() {
            b.geometry(
                name,
                Shape::capsule(Point3::origin(), Point3::new(1.0, 0.0, 0.0), 0.1),
                Pose::identity(),
            );
            if i == n / 2 {
                for k in 0..lump {
                    let x = (k as f64 + 0.5) / lump as f64;
                    b.geometry(name, Shape::sphere(0.12), Pose::translation(x, 0.0, 0.0));
                }
            }
        }
        b.build().expect("valid snake")
    }

    #[test]
    fn the_self_collision_sweep_agrees_with_the_pair_list() {
        sweep_agrees_with_the_pair_list(snake(50), false);
    }

    #[test]
    fn the_sweep_by_links_agrees_with_the_pair_list() {
        sweep_agrees_with_the_pair_list(lumpy_snake(50, 40), true);
    }

    fn sweep_agrees_with_the_pair_list(r: Robot, by_links: bool) {
        let mut m = CollisionModel::new(&r, &World::new(), CollisionConfig::non_adjacent(&r));
        assert!(m.self_pair_count() > SWEEP_MIN_PAIRS);
        let tip = r.link_by_name("l49").expect("exists");
        m.attach(Attachment {
            name: "rod".into(),
            link: tip,
            shape: Shape::cuboid(0.5, 0.05, 0.05),
            pose: Pose::translation(1.5, 0.0, 0.0),
            touch_links: vec![],
        })
        .expect("valid attachment");
        assert!(m.self_sweep.is_some());
        assert_eq!(
            m.self_sweep.as_ref().is_some_and(|s| s.is_grouped()),
            by_links
        );
        let mut listed = m.clone();
        listed.self_sweep = None;
        let mut rng = ctask_index::rng::SeededRng::new(11);
        let mut ws = m.workspace();
        let mut fk = vec![Pose::identity(); r.links().len()];
        let (mut hits, mut misses) = (0, 0);
        for round in 0..400 {
            // From nearly straight (no contact) to curled past a full turn (contacts).
            let curl = 0.3 * (round % 20) as f64 / 20.0;
            let q: Vec<f64> = (0..50).map(|_| curl + rng.range(-0.05, 0.05)).collect();
            forward_kinematics(&r, &q, &mut fk);
            let swept = m.in_collision(&fk, &mut ws);
            assert_eq!(swept, listed.in_collision(&fk, &mut ws), "{q:?}");
            assert_eq!(swept, m.config_in_collision(&r, &q, &mut ws));
            assert_eq!(
                m.first_contact(&fk, &mut ws),
                listed.first_contact(&fk, &mut ws),
                "the same first pair of the list"
            );
            if swept { hits += 1 } else { misses += 1 }
        }
        assert!(hits > 20 && misses > 20, "{hits} hits, {misses} misses");
    }

    #[test]
    fn many_objects_use_the_tree_and_agree_with_the_scan() {
        let r = arm();
        let mut w = World::new();
        let mut rng = ctask_index::rng::SeededRng::new(5);
        for i in 0..60 {
            let p = Pose::translation(
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                rng.range(-0.3, 0.3),
            );
            w.add_object(
                format!("b{i}"),
                Shape::cuboid(0.1, 0.1, 0.1),
                World::WORLD,
                p,
            )
            .expect("valid");
        }
        let m = CollisionModel::new(&r, &w, CollisionConfig::default());
        assert!(m.world_bvh.is_some());
        let mut ws = m.workspace();
        let mut fk = vec![Pose::identity(); r.links().len()];
        for _ in 0..500 {
            let q = [
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
            ];
            forward_kinematics(&r, &q, &mut fk);
            let fast = m.in_collision(&fk, &mut ws);
            // Brute force over every pair, no broad phase.
            let mut slow = false;
            for g in &m.geoms {
                let f = g.place(&Frame::from_pose(&fk[g.link.idx()]));
                for o in 0..m.world_solids.len() {
                    slow |= narrow::intersects_frames(
                        &g.solid,
                        &f,
                        &m.world_solids[o],
                        &m.world_frames[o],
                    );
                }
            }
            assert_eq!(fast, m.config_in_collision(&r, &q, &mut ws));
            assert_eq!(fast, slow, "q = {q:?}");
        }
    }
}
