//! The static world: named frames (a tree of fixed poses rooted at the world frame) and
//! objects, each a shape placed relative to a frame.

use crate::pose::{Pose, pose_is_finite};
use crate::robot::index_type;
use crate::shapes::{Shape, ShapeError, Solid};

index_type!(
    /// A frame of a [`World`]. `FrameId(0)` is the world frame itself.
    FrameId
);
index_type!(
    /// An object of a [`World`].
    ObjectId
);

#[derive(Clone, Debug)]
pub struct Frame {
    pub name: String,
    pub parent: FrameId,
    /// Pose relative to the parent frame (identity for the world frame).
    pub pose: Pose,
}

#[derive(Clone, Debug)]
pub struct WorldObject {
    pub name: String,
    pub shape: Shape,
    pub frame: FrameId,
    /// Pose of the shape relative to `frame`.
    pub pose: Pose,
    pub(crate) solid: Solid,
}

/// Why a world edit was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum WorldError {
    Shape { object: String, error: ShapeError },
    NonFinitePose { name: String },
    UnknownFrame { frame: FrameId },
}

impl std::fmt::Display for WorldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WorldError::Shape { object, error } => write!(f, "object `{object}`: {error}"),
            WorldError::NonFinitePose { name } => write!(f, "`{name}` has a non-finite pose"),
            WorldError::UnknownFrame { frame } => write!(f, "unknown frame {}", frame.0),
        }
    }
}

impl std::error::Error for WorldError {}

/// Frames and obstacles. Frames may only refer to frames added before them, so the frame
/// tree is acyclic by construction and world poses resolve in one pass.
///
/// A world may also have a floor: the ground plane at a height, below which nothing but the
/// links a robot stands on ([`crate::Robot::grounded_links`]) may reach. It is not an
/// object (it has no name and no shape), since it is infinite and only its height matters.
#[derive(Clone, Debug)]
pub struct World {
    frames: Vec<Frame>,
    objects: Vec<WorldObject>,
    floor: Option<f64>,
}

impl Default for World {
    fn default() -> Self {
        Self::new()
    }
}

impl World {
    pub fn new() -> Self {
        World {
            frames: vec![Frame {
                name: "world".into(),
                parent: FrameId(0),
                pose: Pose::identity(),
            }],
            objects: Vec::new(),
            floor: None,
        }
    }

    /// Gives the world a floor at height `z` (or none); a non-finite height is no floor.
    pub fn set_floor(&mut self, z: Option<f64>) {
        self.floor = z.filter(|z| z.is_finite());
    }

    /// The floor's height, when the world has one.
    pub fn floor(&self) -> Option<f64> {
        self.floor
    }

    pub const WORLD: FrameId = FrameId(0);

    pub fn add_frame(
        &mut self,
        name: impl Into<String>,
        parent: FrameId,
        pose: Pose,
    ) -> Result<FrameId, WorldError> {
        let name = name.into();
        if parent.idx() >= self.frames.len() {
            return Err(WorldError::UnknownFrame { frame: parent });
        }
        if !pose_is_finite(&pose) {
            return Err(WorldError::NonFinitePose { name });
        }
        self.frames.push(Frame { name, parent, pose });
        Ok(FrameId::from_idx(self.frames.len() - 1))
    }

    pub fn add_object(
        &mut self,
        name: impl Into<String>,
        shape: Shape,
        frame: FrameId,
        pose: Pose,
    ) -> Result<ObjectId, WorldError> {
        let name = name.into();
        if frame.idx() >= self.frames.len() {
            return Err(WorldError::UnknownFrame { frame });
        }
        if !pose_is_finite(&pose) {
            return Err(WorldError::NonFinitePose { name });
        }
        let solid = Solid::new(&shape).map_err(|error| WorldError::Shape {
            object: name.clone(),
            error,
        })?;
        self.objects.push(WorldObject {
            name,
            shape,
            frame,
            pose,
            solid,
        });
        Ok(ObjectId::from_idx(self.objects.len() - 1))
    }

    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    pub fn objects(&self) -> &[WorldObject] {
        &self.objects
    }

    /// The pose of a frame in the world frame.
    pub fn frame_pose(&self, id: FrameId) -> Pose {
        let mut pose = Pose::identity();
        let mut cur = id;
        while cur != World::WORLD {
            let f = &self.frames[cur.idx()];
            pose = f.pose * pose;
            cur = f.parent;
        }
        pose
    }

    /// The pose of an object's shape in the world frame.
    pub fn object_pose(&self, id: ObjectId) -> Pose {
        let o = &self.objects[id.idx()];
        self.frame_pose(o.frame) * o.pose
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Vector3;

    #[test]
    fn nested_frames_compose() {
        let mut w = World::new();
        let table = w
            .add_frame("table", World::WORLD, Pose::translation(1.0, 0.0, 0.5))
            .expect("valid frame");
        let corner = w
            .add_frame(
                "corner",
                table,
                Pose::new(
                    Vector3::new(0.0, 1.0, 0.0),
                    Vector3::z() * std::f64::consts::FRAC_PI_2,
                ),
            )
            .expect("valid frame");
        let cup = w
            .add_object(
                "cup",
                Shape::sphere(0.05),
                corner,
                Pose::translation(0.1, 0.0, 0.0),
            )
            .expect("valid object");
        let p = w.object_pose(cup).translation.vector;
        assert!((p - Vector3::new(1.0, 1.1, 0.5)).norm() < 1e-12, "{p}");
    }

    #[test]
    fn bad_objects_are_refused() {
        let mut w = World::new();
        assert!(matches!(
            w.add_object("x", Shape::sphere(-1.0), World::WORLD, Pose::identity()),
            Err(WorldError::Shape { .. })
        ));
        let nan = Pose::translation(f64::NAN, 0.0, 0.0);
        assert!(matches!(
            w.add_object("y", Shape::sphere(1.0), World::WORLD, nan),
            Err(WorldError::NonFinitePose { .. })
        ));
        assert!(w.add_frame("z", FrameId(9), Pose::identity()).is_err());
    }
}
