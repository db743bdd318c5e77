//! The MotionBenchMaker suite (`mbm-suite/1`, see `../shared/benchmarks/mbm/README.md`): real
//! arms (the Panda, the UR5) in real scenes, planned as VAMP plans them so that times compare.
//! Each robot is loaded twice through ctask-geom's URDF reader: from its spherized URDF (the
//! spheres planning checks) and from its URDF with collision meshes as convex hulls (the
//! model every final path is checked against as well). Self-collision is tested between the
//! link pairs the SRDF does not disable, read body by body as VAMP reads it
//! ([`Srdf::self_pairs_by_body`]). Obstacles are spheres, boxes and cylinders in the
//! robot's base frame.
//!
//! Robot files are read here, relative to the suite file, through ctask-geom's `load_file`.

use crate::joint_space::JointSpace;
use crate::robot_checker::RobotChecker;
use crate::space::AnySpace;
use crate::suite::SuiteError;
use ctask_geom::srdf::Srdf;
use ctask_geom::urdf::{PackagePath, load_file};
use ctask_geom::{
    CollisionConfig, CollisionModel, MeshBudget, Pose, Robot, Shape, UrdfOptions, World,
    pose_from_quaternion, robot_from_urdf,
};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The motion check's resolution: states at most 1/32 rad apart (VAMP's, for both robots).
pub const MBM_RESOLUTION: f64 = 1.0 / 32.0;

/// Which of a robot's two collision models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// The spheres of the spherized URDF: what the suite plans with.
    Spheres,
    /// The convex hulls of the URDF's collision meshes.
    Hulls,
}

/// One robot of the suite, loaded.
#[derive(Debug)]
pub struct MbmRobot {
    pub name: String,
    pub spheres: Robot,
    pub hulls: Robot,
    pub sphere_pairs: CollisionConfig,
    pub hull_pairs: CollisionConfig,
    /// The robot variables the planned joints move, in the suite's order (the same in both
    /// models, which share their joints).
    pub vars: Vec<usize>,
    pub space: AnySpace,
    /// RRT-Connect's range: 1.0 for the Panda, 1.5 for the UR5, as VAMP runs them.
    pub range: f64,
}

impl MbmRobot {
    pub fn robot(&self, model: Model) -> &Robot {
        match model {
            Model::Spheres => &self.spheres,
            Model::Hulls => &self.hulls,
        }
    }
}

/// One problem: a start, the goals any of which solves it, and the scene.
#[derive(Debug)]
pub struct MbmProblem {
    pub id: String,
    pub scene: String,
    /// Index into [`MbmSuite::robots`].
    pub robot: usize,
    pub world: World,
    pub start: Vec<f64>,
    pub goals: Vec<Vec<f64>>,
}

#[derive(Debug)]
pub struct MbmSuite {
    pub robots: Vec<MbmRobot>,
    pub problems: Vec<MbmProblem>,
}

impl MbmSuite {
    /// The collision model of `p`'s robot in its scene.
    pub fn model(&self, p: &MbmProblem, model: Model) -> CollisionModel {
        let r = &self.robots[p.robot];
        let pairs = match model {
            Model::Spheres => &r.sphere_pairs,
            Model::Hulls => &r.hull_pairs,
        };
        CollisionModel::new(r.robot(model), &p.world, pairs.clone())
    }

    /// A validity checker of `p` on `model` (built by [`MbmSuite::model`]).
    pub fn checker<'a>(
        &'a self,
        p: &MbmProblem,
        which: Model,
        model: &'a CollisionModel,
    ) -> RobotChecker<'a> {
        let r = &self.robots[p.robot];
        let robot = r.robot(which);
        RobotChecker::new(robot, model, r.vars.clone(), robot.neutral())
            .expect("the suite's variables are the robot's own")
    }
}

#[derive(Deserialize)]
struct RawFile {
    format: String,
    robots: BTreeMap<String, RawRobot>,
}

#[derive(Deserialize)]
struct RawRobot {
    urdf: String,
    spherized_urdf: String,
    srdf: String,
    joints: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Scenes in file order, so that rows come out as the file lists them.
    problems: serde_json::Map<String, serde_json::Value>,
}

#[derive(Deserialize)]
struct RawProblem {
    id: String,
    start: Vec<f64>,
    goals: Vec<Vec<f64>>,
    obstacles: Vec<RawObstacle>,
}

#[derive(Deserialize)]
struct RawObstacle {
    name: String,
    #[serde(rename = "type")]
    kind: String,
    position: [f64; 3],
    orientation_quat_xyzw: [f64; 4],
    radius: Option<f64>,
    half_extents: Option<[f64; 3]>,
    length: Option<f64>,
}

/// Whether `text` is a suite file of this format (so a caller can tell it from the other).
pub fn is_mbm_suite(text: &str) -> bool {
    #[derive(Deserialize)]
    struct Head {
        format: String,
    }
    serde_json::from_str::<Head>(text).is_ok_and(|h| h.format == "mbm-suite/1")
}

/// Parses a suite file's text and loads its robots, whose paths are relative to `dir` (the
/// folder of the suite file).
pub fn load_suite(text: &str, dir: &Path) -> Result<MbmSuite, SuiteError> {
    let raw: RawFile = serde_json::from_str(text).map_err(SuiteError::Json)?;
    if raw.format != "mbm-suite/1" {
        return Err(SuiteError::Format(format!(
            "format `{}` is not `mbm-suite/1`",
            raw.format
        )));
    }
    let mut suite = MbmSuite {
        robots: Vec::new(),
        problems: Vec::new(),
    };
    for (name, r) in raw.robots {
        let robot = load_robot(&name, &r, dir)?;
        let index = suite.robots.len();
        for (scene, problems) in &r.problems {
            let problems: Vec<RawProblem> =
                serde_json::from_value(problems.clone()).map_err(SuiteError::Json)?;
            for p in problems {
                suite.problems.push(problem(p, scene, index, &robot)?);
            }
        }
        suite.robots.push(robot);
    }
    Ok(suite)
}

/// Loads a URDF for the suite: every problem of the file is an error here.
fn urdf_robot(name: &str, path: &Path) -> Result<Robot, SuiteError> {
    let err = |message: String| SuiteError::Problem {
        id: name.to_string(),
        message,
    };
    let read = load_file(
        path,
        &PackagePath::from_env(),
        &mut MeshBudget::ONE_ROBOT.clone(),
    )
    .map_err(err)?;
    if let Some(p) = read.problems.first() {
        return Err(err(format!("{}: {p}", path.display())));
    }
    let urdf = read
        .urdf
        .ok_or_else(|| err(format!("{}: no robot", path.display())))?;
    robot_from_urdf(&urdf, &UrdfOptions::default()).map_err(|e| err(e.to_string()))
}

fn load_robot(name: &str, r: &RawRobot, dir: &Path) -> Result<MbmRobot, SuiteError> {
    let err = |message: String| SuiteError::Problem {
        id: name.to_string(),
        message,
    };
    let spheres = urdf_robot(name, &dir.join(&r.spherized_urdf))?;
    let hulls = urdf_robot(name, &dir.join(&r.urdf))?;
    let srdf_path = dir.join(&r.srdf);
    let srdf_text = std::fs::read_to_string(&srdf_path)
        .map_err(|e| err(format!("{}: {e}", srdf_path.display())))?;
    let srdf = Srdf::read(&srdf_text).map_err(|e| err(format!("{}: {e}", srdf_path.display())))?;
    let n = r.joints.len();
    if r.lower.len() != n || r.upper.len() != n {
        return Err(err(format!("{n} joints need {n} lower and upper limits")));
    }
    let mut vars = Vec::with_capacity(n);
    for j in &r.joints {
        let var = |robot: &Robot| {
            robot
                .joint_by_name(j)
                .map(|id| robot.joint(id))
                .filter(|joint| joint.limits.len() == 1)
                .map(|joint| joint.first_var)
        };
        match (var(&spheres), var(&hulls)) {
            (Some(a), Some(b)) if a == b => vars.push(a),
            _ => {
                return Err(err(format!(
                    "`{j}` is not a one-variable joint at the same place in both URDFs"
                )));
            }
        }
    }
    if spheres.n_vars() != hulls.n_vars() {
        return Err(err("the two URDFs have different joints".into()));
    }
    let bounds: Vec<[f64; 2]> = r
        .lower
        .iter()
        .zip(&r.upper)
        .map(|(&l, &u)| [l, u])
        .collect();
    let space = AnySpace::Joint(
        JointSpace::with_wraps(&bounds, &vec![false; n], MBM_RESOLUTION)
            .map_err(|e| err(e.to_string()))?,
    );
    // VAMP's ranges per robot; the format does not carry them.
    let range = match name {
        "panda" => 1.0,
        "ur5" => 1.5,
        _ => {
            return Err(err(
                "the suite knows the range of `panda` and `ur5` only".into()
            ));
        }
    };
    Ok(MbmRobot {
        name: name.to_string(),
        sphere_pairs: CollisionConfig {
            self_pairs: srdf.self_pairs_by_body(&spheres),
        },
        hull_pairs: CollisionConfig {
            self_pairs: srdf.self_pairs_by_body(&hulls),
        },
        spheres,
        hulls,
        vars,
        space,
        range,
    })
}

fn problem(
    p: RawProblem,
    scene: &str,
    robot: usize,
    r: &MbmRobot,
) -> Result<MbmProblem, SuiteError> {
    let err = |message: String| SuiteError::Problem {
        id: p.id.clone(),
        message,
    };
    let n = r.vars.len();
    if p.start.len() != n || p.goals.is_empty() || p.goals.iter().any(|g| g.len() != n) {
        return Err(err(format!(
            "the start and each of one or more goals need {n} values"
        )));
    }
    let mut world = World::new();
    for o in &p.obstacles {
        let [x, y, z, w] = o.orientation_quat_xyzw;
        let pose: Pose = pose_from_quaternion(o.position, [w, x, y, z]);
        let need = |v: Option<f64>, what: &str| {
            v.ok_or_else(|| err(format!("the {} `{}` needs `{what}`", o.kind, o.name)))
        };
        let shape = match o.kind.as_str() {
            "sphere" => Shape::sphere(need(o.radius, "radius")?),
            "box" => {
                let h = o
                    .half_extents
                    .ok_or_else(|| err(format!("the box `{}` needs `half_extents`", o.name)))?;
                Shape::cuboid(h[0], h[1], h[2])
            }
            "cylinder" => {
                Shape::cylinder(need(o.radius, "radius")?, 0.5 * need(o.length, "length")?)
            }
            other => return Err(err(format!("unknown obstacle type `{other}`"))),
        };
        world
            .add_object(o.name.clone(), shape, World::WORLD, pose)
            .map_err(|e| err(format!("obstacle `{}`: {e}", o.name)))?;
    }
    Ok(MbmProblem {
        id: p.id,
        scene: scene.to_string(),
        robot,
        world,
        start: p.start,
        goals: p.goals,
    })
}
