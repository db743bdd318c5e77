//! The validator: rebuilds the robot and the world from the document alone and replays the
//! plan from `start`, checking every segment, then compares the result with `final` and
//! evaluates the goal check. It trusts nothing in the document and shares no code with the
//! planner's edge checks: the interpolation and the per-state test are here, and only the
//! geometric query itself is ctask-geom's `CollisionModel`.
//!
//! The replay stops at the first broken segment: every later state depends on it, so later
//! findings would mostly repeat the first one.
//!
//! A document with an executed trace (`execution`) has it replayed the same way, from
//! `start` with the same segment checks: each traversed edge must start where the robot
//! is and be collision-free, and the trace of a solved run must end in `final`.

use crate::document::{DocSegment, DocState, Document, FORMAT, pose_from_doc};
use crate::edge_cost::CostModel;
use crate::goal::Truth;
use crate::predicates::{FinalWorld, Placed};
use crate::rebuild::{Model, rebuild};
use ctask_geom::{
    Attachment, CollisionModel, CollisionWorkspace, ContactPart, JointKind, LinkId, Pose, VarLimit,
    World, forward_kinematics,
};
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::{PI, TAU};
use std::fmt;

/// How far a motion's first waypoint may be from the running configuration, and the
/// replayed final configuration from `final.q` (per variable; radians or metres).
pub const CONFIG_TOLERANCE: f64 = 1e-6;
/// How far replayed object poses may be from `final.objects` and from the world section
/// (metres for the position, radians for the rotation).
pub const POSE_TOLERANCE: f64 = 1e-6;
/// Slack on joint limits for rounding in the writer.
pub const LIMIT_SLACK: f64 = 1e-9;
/// The largest distance between the hand's tool frame and an object's centre at attach.
pub const ATTACH_REACH: f64 = 0.1;
/// The largest distance between a detach pose and where the hand holds the object (the
/// runtime may lower an object onto a support before releasing it).
pub const DETACH_OFFSET: f64 = 0.05;
/// The largest rotation between a detach pose and the held object's orientation.
pub const DETACH_ROTATION: f64 = 0.01;
/// The most interpolated states checked between two waypoints; more means the resolution
/// or the path is absurd, and is reported rather than ground through.
pub const MAX_STATES_PER_EDGE: u64 = 1_000_000;
/// The most interpolated states checked for one document (about five seconds of checks):
/// a plan of the thesis tasks needs a few ten thousand at its resolution.
pub const MAX_STATES_CHECKED: u64 = 5_000_000;

/// One problem found, with the segment it belongs to (its index in `segments`, from 0)
/// when there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    pub segment: Option<usize>,
    pub action: Option<String>,
    pub message: String,
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.segment, &self.action) {
            (Some(i), Some(a)) if !a.is_empty() => write!(f, "segment {i} ({a}): {}", self.message),
            (Some(i), _) => write!(f, "segment {i}: {}", self.message),
            (None, _) => write!(f, "{}", self.message),
        }
    }
}

/// How much was checked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Segments replayed without a finding.
    pub segments: usize,
    /// Edges of the executed trace replayed without a finding.
    pub executed: usize,
    /// Robot states tested for collision.
    pub states_checked: u64,
}

/// The verdict. `ok` is true exactly when there are no findings; `notes` are what the
/// validator could not decide or chose not to check (an `extern` goal, a replay cut short)
/// and do not make a plan invalid.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    pub ok: bool,
    pub findings: Vec<Finding>,
    pub notes: Vec<String>,
    pub checked: Counts,
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let executed = match self.checked.executed {
            0 => String::new(),
            n => format!(", {n} executed edge{}", plural(n as u64)),
        };
        let what = format!(
            "{} segment{}{executed}, {} state{} checked",
            self.checked.segments,
            plural(self.checked.segments as u64),
            self.checked.states_checked,
            plural(self.checked.states_checked)
        );
        if self.ok {
            writeln!(f, "plan is valid ({what})")?;
        } else {
            writeln!(
                f,
                "plan is invalid: {} finding{} ({what})",
                self.findings.len(),
                plural(self.findings.len() as u64)
            )?;
        }
        for x in &self.findings {
            writeln!(f, "{x}")?;
        }
        for n in &self.notes {
            writeln!(f, "note: {n}")?;
        }
        Ok(())
    }
}

fn plural(n: u64) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// The short-way difference `b - a` on the circle, in `[-pi, pi)`.
fn circle_diff(a: f64, b: f64) -> f64 {
    (b - a + PI).rem_euclid(TAU) - PI
}

/// What `segment` costs under `m`: 0 for an edge that moves nothing, `None` for a motion
/// whose group or waypoints the segment checks refuse anyway.
fn edge_cost(model: &Model, m: &CostModel, segment: &DocSegment) -> Option<f64> {
    let DocSegment::Motion { group, path, .. } = segment else {
        return Some(0.0);
    };
    let robot = &model.robot;
    let g = robot.group_by_name(group)?;
    let all = robot.var_limits();
    let limits: Vec<VarLimit> = robot
        .group_vars(&g.joints)
        .iter()
        .map(|&v| all[v])
        .collect();
    if path.iter().any(|w| w.len() != limits.len()) {
        return None;
    }
    Some(m.motion(group, path, |i, a, b| var_diff(&limits[i], a, b)))
}

fn var_diff(limit: &VarLimit, a: f64, b: f64) -> f64 {
    if limit.wraps {
        circle_diff(a, b)
    } else {
        b - a
    }
}

/// How many interpolation steps the motion `a -> b` needs at `resolution`, by the rule the
/// resolution is defined with (the motion benchmark's): for a group that is exactly one
/// planar joint, the larger of the xy distance and the (short-way) yaw difference over the
/// step; for any other group, the Euclidean norm of the (short-way) difference over the
/// step; rounded up, at least one.
fn steps(limits: &[VarLimit], a: &[f64], b: &[f64], resolution: f64, planar: bool) -> f64 {
    if planar && a.len() == 3 && b.len() == 3 && limits.len() == 3 {
        let dxy = (b[0] - a[0]).hypot(b[1] - a[1]);
        let dth = var_diff(&limits[2], a[2], b[2]).abs();
        return (dxy / resolution)
            .ceil()
            .max((dth / resolution).ceil())
            .max(1.0);
    }
    let d2: f64 = limits
        .iter()
        .zip(a.iter().zip(b))
        .map(|(l, (x, y))| var_diff(l, *x, *y).powi(2))
        .sum();
    (d2.sqrt() / resolution).ceil().max(1.0)
}

/// How [`validate_with`] validates beyond the document itself.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// For a robot read from a URDF (`world.robot.source`): read its files again, compare
    /// their hashes, and replay the plan on the URDF's own shapes (meshes as hulls) too.
    pub rebuild: bool,
    /// Folders searched for `package://` URIs before the ones the document recorded.
    pub package_path: Vec<String>,
}

/// Validates a document on its own, reading no file; see the module documentation.
pub fn validate(doc: &Document) -> Report {
    validate_with(doc, &Options::default())
}

/// [`validate`], and with `options.rebuild` the robot rebuilt from its files as well.
pub fn validate_with(doc: &Document, options: &Options) -> Report {
    let mut v = Validator {
        doc,
        findings: Vec::new(),
        notes: Vec::new(),
        checked: Counts::default(),
        label: None,
        pass_base: 0,
    };
    v.run();
    if options.rebuild {
        v.replay_rebuilt(options);
    }
    Report {
        ok: v.findings.is_empty(),
        findings: v.findings,
        notes: v.notes,
        checked: v.checked,
    }
}

struct Validator<'a> {
    doc: &'a Document,
    findings: Vec<Finding>,
    notes: Vec<String>,
    checked: Counts,
    /// Which collision model a contact was found on, when the document says (a robot
    /// read from a URDF): it starts every contact finding.
    label: Option<String>,
    /// The states checked before the current replay began: each replay has the budget.
    pass_base: u64,
}

/// The replayed state: every variable, every movable object's world pose while it is free,
/// which link holds which object at which relative pose, and the facts.
#[derive(Clone, Debug)]
struct Running {
    q: Vec<f64>,
    poses: Vec<Pose>,
    held: Vec<Option<(LinkId, Pose)>>,
    facts: BTreeSet<String>,
}

impl Validator<'_> {
    fn top(&mut self, message: String) {
        self.findings.push(Finding {
            segment: None,
            action: None,
            message,
        });
    }

    /// Reads the robot's files again and replays the plan on the URDF's own shapes.
    fn replay_rebuilt(&mut self, options: &Options) {
        let doc = self.doc;
        let Some(source) = &doc.world.robot.source else {
            return;
        };
        let got = crate::source::from_files(&doc.world.robot, source, &options.package_path);
        for f in got.findings {
            self.top(f);
        }
        let Some(robot) = got.robot else {
            self.notes.push(
                "the plan was not replayed on the URDF's own shapes: the URDF could not be read"
                    .into(),
            );
            return;
        };
        let mut model = match rebuild(&robot, &doc.world.objects) {
            Ok(m) => m,
            Err(errors) => {
                for e in errors {
                    self.top(format!("the robot rebuilt from its URDF: {e}"));
                }
                return;
            }
        };
        let res = doc.stats.resolution;
        if model.var_names != doc.joints
            || !(res.is_finite() && res > 0.0)
            || doc.start.q.len() != model.robot.n_vars()
        {
            // The replay on the document's robot has reported why.
            return;
        }
        // As when planning, link pairs that touch in the start configuration on these
        // shapes are overlaps of the model, not collisions (the document's pairs were
        // chosen on its own shapes, which may be spheres).
        let links = link_poses(&model, &doc.start.q);
        let probe = CollisionModel::new(&model.robot, &World::new(), model.collision.clone());
        let mut ws = probe.workspace();
        let touching: BTreeSet<(LinkId, LinkId)> = probe
            .self_contacts(&links, &mut ws)
            .into_iter()
            .flat_map(|(a, b)| [(a, b), (b, a)])
            .collect();
        model.collision.self_pairs.retain(|p| !touching.contains(p));
        let meshes = source.collision.meshes();
        self.label = Some(format!("on the {meshes} rebuilt from the URDF"));
        self.pass_base = self.checked.states_checked;
        let Some(mut state) = self.start(&model) else {
            return;
        };
        let mut replayed = 0;
        for (i, seg) in doc.segments.iter().enumerate() {
            if let Err(message) = self.segment(&model, &mut state, seg) {
                let f = Finding {
                    segment: Some(i),
                    action: Some(seg.action().to_string()),
                    message,
                };
                // A problem of the plan itself, not of the shapes, is reported once.
                if !self.findings.contains(&f) {
                    self.findings.push(f);
                }
                self.notes.push(format!(
                    "the replay on the {meshes} rebuilt from the URDF stopped at segment {i}"
                ));
                return;
            }
            replayed += 1;
        }
        self.notes.push(format!(
            "the robot was rebuilt from its URDF ({} collision model when planned) and {replayed} segment{} replayed on the URDF's own shapes, meshes as {meshes}",
            source.collision.name(),
            plural(replayed as u64)
        ));
    }

    fn run(&mut self) {
        let doc = self.doc;
        if let Some(s) = &doc.world.robot.source {
            let shapes = match s.collision {
                crate::document::DocCollision::Spheres => "spheres",
                c => c.meshes(),
            };
            self.label = Some(format!("on the document's {shapes}"));
        }
        if doc.format != FORMAT {
            self.top(format!(
                "the format is `{}`; this validator checks `{FORMAT}`",
                doc.format
            ));
        }
        let res = doc.stats.resolution;
        let resolution_ok = res.is_finite() && res > 0.0;
        if !resolution_ok {
            self.top(format!(
                "stats.resolution is {res}; it must be a positive number of radians or metres"
            ));
        }
        if doc.solved && !doc.goal.satisfied {
            self.top("the run is marked solved but goal.satisfied is false".into());
        }
        let mut model = match rebuild(&doc.world.robot, &doc.world.objects) {
            Ok(m) => m,
            Err(errors) => {
                for e in errors {
                    self.top(e);
                }
                self.notes.push(
                    "nothing was replayed: the robot or the world could not be rebuilt".into(),
                );
                return;
            }
        };
        model.fixed.set_floor(doc.world.floor.map(|f| f.z));
        if !self.check_names(&model) || !resolution_ok {
            self.notes.push(
                "nothing was replayed: the document's variables do not match its robot".into(),
            );
            return;
        }
        let Some(mut state) = self.start(&model) else {
            self.notes
                .push("nothing was replayed: the start state is malformed".into());
            return;
        };
        let start = state.clone();
        let mut replayed = true;
        for (i, seg) in doc.segments.iter().enumerate() {
            if let Err(message) = self.segment(&model, &mut state, seg) {
                self.findings.push(Finding {
                    segment: Some(i),
                    action: Some(seg.action().to_string()),
                    message,
                });
                self.notes.push(format!(
                    "the replay stopped at segment {i}; the segments after it, the final state and the goal were not checked"
                ));
                replayed = false;
                break;
            }
            self.checked.segments += 1;
        }
        if replayed {
            self.compare_final(&model, &state, "final");
            self.goal(&model, &state);
        }
        self.execution(&model, start);
    }

    /// Replays the executed trace from the start: the same checks as the plan's segments,
    /// then, for a solved run, the robot must have ended where the plan does. Its costs
    /// must be numbers that add up.
    fn execution(&mut self, model: &Model, mut state: Running) {
        let Some(x) = &self.doc.execution else {
            return;
        };
        let sum: f64 = x.trace.iter().map(|t| t.cost).sum();
        let after: f64 = x
            .trace
            .iter()
            .filter(|t| t.after_plan)
            .map(|t| t.cost)
            .sum();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
        if !(x.rate.is_finite() && x.rate >= 0.0) {
            self.top(format!(
                "execution.rate is {}; it must be a non-negative number",
                x.rate
            ));
        }
        if x.trace
            .iter()
            .any(|t| !(t.cost.is_finite() && t.cost >= 0.0))
        {
            self.top("execution: an edge's cost is not a non-negative number".into());
        } else if !close(sum, x.cost) {
            self.top(format!(
                "execution.cost is {} but the trace's edges cost {sum}",
                x.cost
            ));
        }
        // The motion after planning is the edges started after it and what was left of
        // the edge the robot was on when the plan was complete.
        let on_edge = x
            .trace
            .iter()
            .rev()
            .find(|t| !t.after_plan)
            .map_or(0.0, |t| t.cost);
        if let Some(c) = x.cost_after_plan
            && !(c + 1e-9 >= after && c <= after + on_edge + 1e-9)
        {
            self.top(format!(
                "execution.cost_after_plan is {c} but the trace's edges after planning cost {after}, and the edge before them {on_edge}"
            ));
        }
        if let Some(k) = x
            .trace
            .windows(2)
            .position(|w| w[0].after_plan && !w[1].after_plan)
        {
            self.top(format!(
                "executed edge {} is marked as during planning but follows edges after it",
                k + 1
            ));
        }
        match CostModel::read(&x.edge_cost) {
            Err(e) => self.top(format!("execution.edge_cost: {e}")),
            Ok(m) => {
                for (k, t) in x.trace.iter().enumerate() {
                    if let Some(c) = edge_cost(model, &m, &t.segment)
                        && t.cost.is_finite()
                        && !((t.cost - c).abs() <= 1e-6 * (1.0 + c.abs()))
                    {
                        self.top(format!(
                            "executed edge {k} ({}): its cost is {} but its path measures {c} under `{}`",
                            t.segment.action(),
                            t.cost,
                            x.edge_cost
                        ));
                        break;
                    }
                }
            }
        }
        for (k, t) in x.trace.iter().enumerate() {
            if let Err(message) = self.segment(model, &mut state, &t.segment) {
                self.top(format!(
                    "executed edge {k} ({}, {}): {message}",
                    t.segment.action(),
                    if t.forward { "forward" } else { "back" }
                ));
                self.notes.push(format!(
                    "the replay of the executed trace stopped at edge {k}"
                ));
                return;
            }
            self.checked.executed += 1;
        }
        if self.doc.solved {
            self.compare_final(model, &state, "the executed trace's end");
        }
    }

    /// `joints` and `groups` must name the rebuilt robot's variables exactly.
    fn check_names(&mut self, model: &Model) -> bool {
        let robot = &model.robot;
        let vars = &model.var_names;
        let mut ok = true;
        if self.doc.joints != *vars {
            self.top(format!(
                "`joints` lists [{}], but the robot's variables in configuration order are [{}]",
                self.doc.joints.join(", "),
                vars.join(", ")
            ));
            ok = false;
        }
        let groups: BTreeMap<String, Vec<String>> = robot
            .groups()
            .iter()
            .map(|g| {
                let names = robot
                    .group_vars(&g.joints)
                    .into_iter()
                    .map(|v| vars[v].clone())
                    .collect();
                (g.name.clone(), names)
            })
            .collect();
        if self.doc.groups != groups {
            self.top(format!(
                "`groups` does not match the robot's groups: the robot has {groups:?}, the document lists {:?}",
                self.doc.groups
            ));
            ok = false;
        }
        ok
    }

    /// Checks a configuration's length, numbers and limits.
    fn check_q(model: &Model, q: &[f64]) -> Result<(), String> {
        let n = model.robot.n_vars();
        if q.len() != n {
            return Err(format!(
                "q has {} values, the robot has {n} variables",
                q.len()
            ));
        }
        let names = &model.var_names;
        let limits = model.robot.var_limits();
        for (k, x) in q.iter().enumerate() {
            check_value(&names[k], &limits[k], *x)?;
        }
        Ok(())
    }

    fn start(&mut self, model: &Model) -> Option<Running> {
        let s = &self.doc.start;
        let bad = |v: &mut Self, m: String| v.top(format!("start: {m}"));
        if let Err(e) = Self::check_q(model, &s.q) {
            bad(self, e);
            return None;
        }
        let mut ok = true;
        for name in s.objects.keys() {
            if let Err(e) = model.movable(name) {
                bad(self, format!("`objects` lists `{name}`: {e}"));
                ok = false;
            }
        }
        // A movable object's start pose is in the world section; `start.objects` may repeat
        // it and must then agree.
        let mut poses = Vec::with_capacity(model.movables.len());
        for &b in &model.movables {
            let body = &model.bodies[b];
            if let Some(p) = s.objects.get(&body.name) {
                match pose_from_doc(p) {
                    Ok(p) => {
                        if let Some(d) = pose_mismatch(&p, &body.pose) {
                            bad(
                                self,
                                format!(
                                    "`{}` is at a different pose than the world section gives ({d})",
                                    body.name
                                ),
                            );
                            ok = false;
                        }
                    }
                    Err(e) => {
                        bad(self, format!("the pose of `{}`: {e}", body.name));
                        ok = false;
                    }
                }
            }
            poses.push(body.pose);
        }
        let links = link_poses(model, &s.q);
        let mut held = vec![None; model.movables.len()];
        for (object, link) in &s.attached {
            let i = match model.movable(object) {
                Ok(i) => i,
                Err(e) => {
                    bad(self, format!("`attached` lists `{object}`: {e}"));
                    ok = false;
                    continue;
                }
            };
            let Some(l) = model.robot.link_by_name(link) else {
                bad(
                    self,
                    format!("`{object}` is attached to `{link}`, which is not a link"),
                );
                ok = false;
                continue;
            };
            held[i] = Some((l, links[l.idx()].inverse() * poses[i]));
        }
        ok.then(|| Running {
            q: s.q.clone(),
            poses,
            held,
            facts: s.facts.iter().cloned().collect(),
        })
    }

    fn segment(&mut self, model: &Model, st: &mut Running, seg: &DocSegment) -> Result<(), String> {
        match seg {
            DocSegment::Motion { group, path, .. } => self.motion(model, st, group, path),
            DocSegment::Attach { object, link, .. } => attach(model, st, object, link),
            DocSegment::Detach { object, pose, .. } => {
                let i = model.movable(object)?;
                let Some((link, rel)) = st.held[i] else {
                    return Err(format!("`{object}` is not held, so it cannot be detached"));
                };
                let pose = pose_from_doc(pose).map_err(|e| format!("the detach pose: {e}"))?;
                let carried = link_poses(model, &st.q)[link.idx()] * rel;
                let d = (pose.translation.vector - carried.translation.vector).norm();
                let link_name = &model.robot.link(link).name;
                if d > DETACH_OFFSET {
                    return Err(format!(
                        "the detach pose is {d:.3} m from where link `{link_name}` holds {object} (at most {DETACH_OFFSET} m)"
                    ));
                }
                let angle = pose.rotation.angle_to(&carried.rotation);
                if angle > DETACH_ROTATION {
                    return Err(format!(
                        "the detach pose is turned {angle:.3} rad from how link `{link_name}` holds {object} (at most {DETACH_ROTATION} rad)"
                    ));
                }
                if let Some(floor) = model.fixed.floor() {
                    let body = &model.bodies[model.movables[i]];
                    let bottom = body.solid.aabb(&pose).0.z;
                    if bottom < floor {
                        return Err(format!(
                            "`{object}` is released {:.4} m below the floor",
                            floor - bottom
                        ));
                    }
                }
                st.held[i] = None;
                st.poses[i] = pose;
                Ok(())
            }
            DocSegment::Fact { fact, value, .. } => {
                if *value {
                    st.facts.insert(fact.clone());
                } else {
                    st.facts.remove(fact);
                }
                Ok(())
            }
        }
    }

    fn motion(
        &mut self,
        model: &Model,
        st: &mut Running,
        group: &str,
        path: &[Vec<f64>],
    ) -> Result<(), String> {
        let robot = &model.robot;
        let Some(g) = robot.group_by_name(group) else {
            let known: Vec<&str> = robot.groups().iter().map(|g| g.name.as_str()).collect();
            return Err(format!(
                "unknown group `{group}` (the robot's groups: {})",
                known.join(", ")
            ));
        };
        let vars = robot.group_vars(&g.joints);
        let planar = matches!(&g.joints[..], [j] if robot.joint(*j).kind == JointKind::Planar);
        let names = &model.var_names;
        let all_limits = robot.var_limits();
        let limits: Vec<VarLimit> = vars.iter().map(|&v| all_limits[v]).collect();
        if path.is_empty() {
            return Err("the motion has no waypoints".into());
        }
        for (k, w) in path.iter().enumerate() {
            if w.len() != vars.len() {
                return Err(format!(
                    "waypoint {k} has {} values, group `{group}` has {} variables",
                    w.len(),
                    vars.len()
                ));
            }
            for (i, x) in w.iter().enumerate() {
                check_value(&names[vars[i]], &limits[i], *x)
                    .map_err(|e| format!("waypoint {k}: {e}"))?;
            }
        }
        for (i, &v) in vars.iter().enumerate() {
            let d = var_diff(&limits[i], st.q[v], path[0][i]);
            if d.abs() > CONFIG_TOLERANCE {
                return Err(format!(
                    "waypoint 0 puts `{}` at {} but the plan has it at {} (off by {:.3e}, at most {CONFIG_TOLERANCE:e})",
                    names[v],
                    path[0][i],
                    st.q[v],
                    d.abs()
                ));
            }
        }
        let resolution = self.doc.stats.resolution;
        let mut checker = StateChecker::new(model, st)?;
        let mut q = st.q.clone();
        let label = self.label.clone();
        let mut check = |q: &[f64], at: String, checked: &mut u64| -> Result<(), String> {
            *checked += 1;
            match (checker.contact(q), &label) {
                (None, _) => Ok(()),
                (Some(c), None) => Err(format!("{c} {at}")),
                (Some(c), Some(l)) => Err(format!("{l}, {c} {at}")),
            }
        };
        // The states each pair of waypoints needs, all counted before any is checked.
        let mut counts = Vec::with_capacity(path.len() - 1);
        let mut total = self.checked.states_checked - self.pass_base;
        for k in 0..path.len() - 1 {
            let n = steps(&limits, &path[k], &path[k + 1], resolution, planar);
            if n > MAX_STATES_PER_EDGE as f64 {
                return Err(format!(
                    "waypoints {k} and {} are {n:.3e} steps of {resolution} apart; the validator checks at most {MAX_STATES_PER_EDGE} per pair",
                    k + 1
                ));
            }
            total += n as u64;
            if total > MAX_STATES_CHECKED {
                return Err(format!(
                    "the plan needs more than {MAX_STATES_CHECKED} interpolated states at a resolution of {resolution}, more than the validator checks (reached between waypoints {k} and {})",
                    k + 1
                ));
            }
            counts.push(n as u64);
        }
        // The start of the motion, then every interpolated state up to each waypoint.
        check(&q, "at waypoint 0".into(), &mut self.checked.states_checked)?;
        for k in 0..path.len() - 1 {
            let (a, b) = (&path[k], &path[k + 1]);
            let n = counts[k];
            for j in 1..=n {
                let t = j as f64 / n as f64;
                for (i, &v) in vars.iter().enumerate() {
                    q[v] = a[i] + t * var_diff(&limits[i], a[i], b[i]);
                }
                check(
                    &q,
                    format!(
                        "between waypoints {k} and {} at t = {t:.3} (state {j} of {n})",
                        k + 1
                    ),
                    &mut self.checked.states_checked,
                )?;
            }
        }
        let last = &path[path.len() - 1];
        for (i, &v) in vars.iter().enumerate() {
            st.q[v] = last[i];
        }
        Ok(())
    }

    /// Compares the replayed state with `final`; findings start with `label`.
    fn compare_final(&mut self, model: &Model, st: &Running, label: &str) {
        let f: &DocState = &self.doc.final_state;
        let names = &model.var_names;
        let limits = model.robot.var_limits();
        let bad = |v: &mut Self, m: String| v.top(format!("{label}: {m}"));
        if f.q.len() != st.q.len() {
            bad(
                self,
                format!(
                    "q has {} values, the robot has {} variables",
                    f.q.len(),
                    st.q.len()
                ),
            );
        } else {
            for k in 0..st.q.len() {
                let d = var_diff(&limits[k], st.q[k], f.q[k]);
                if d.is_nan() || d.abs() > CONFIG_TOLERANCE {
                    bad(
                        self,
                        format!(
                            "`{}` is {} after the replay but the document says {}",
                            names[k], st.q[k], f.q[k]
                        ),
                    );
                }
            }
        }
        let attached = attached_names(model, st);
        if f.attached != attached {
            bad(
                self,
                format!(
                    "after the replay the held objects are {attached:?}, the document says {:?}",
                    f.attached
                ),
            );
        }
        let poses = current_poses(model, st);
        for (i, p) in poses.iter().enumerate() {
            let name = model.movable_name(i);
            match f.objects.get(name).map(pose_from_doc) {
                None => bad(self, format!("`objects` has no pose for `{name}`")),
                Some(Err(e)) => bad(self, format!("the pose of `{name}`: {e}")),
                Some(Ok(q)) => {
                    if let Some(d) = pose_mismatch(p, &q) {
                        bad(
                            self,
                            format!("`{name}` is not where the replay leaves it ({d})"),
                        );
                    }
                }
            }
        }
        for name in f.objects.keys() {
            if let Err(e) = model.movable(name) {
                bad(self, format!("`objects` lists `{name}`: {e}"));
            }
        }
        let facts: BTreeSet<String> = f.facts.iter().cloned().collect();
        if facts != st.facts {
            let missing: Vec<&String> = st.facts.difference(&facts).collect();
            let extra: Vec<&String> = facts.difference(&st.facts).collect();
            bad(
                self,
                format!(
                    "the facts differ from the replay's: missing {missing:?}, not set by the plan {extra:?}"
                ),
            );
        }
    }

    fn goal(&mut self, model: &Model, st: &Running) {
        let goal = &self.doc.goal;
        let Some(check) = &goal.check else {
            return;
        };
        let poses = current_poses(model, st);
        let mut bodies: Vec<Placed<'_>> = model
            .bodies
            .iter()
            .map(|b| Placed {
                body: b,
                pose: b.pose,
            })
            .collect();
        for (i, &b) in model.movables.iter().enumerate() {
            bodies[b].pose = poses[i];
        }
        let robot = &model.robot;
        // The robot's base: the link the first planar joint moves, else the root link.
        let base_link = robot
            .joints()
            .iter()
            .find(|j| j.kind == ctask_geom::JointKind::Planar)
            .map_or(robot.root(), |j| j.child);
        let base = link_poses(model, &st.q)[base_link.idx()].translation.vector;
        let hands = robot
            .hands()
            .iter()
            .map(|h| {
                let link = robot.tool(h.tool).link;
                (h.name.clone(), robot.link(link).name.clone())
            })
            .collect();
        let world = FinalWorld {
            bodies,
            attached: attached_names(model, st),
            hands,
            facts: &st.facts,
            base,
        };
        match check.evaluate(&world) {
            Err(e) => self.top(format!("goal check: {e}")),
            Ok(Truth::True) => {
                if !goal.satisfied {
                    self.notes.push(format!(
                        "the goal check holds on the final state although goal.satisfied is false: {}",
                        goal.expr
                    ));
                }
            }
            Ok(Truth::False) => {
                if self.doc.solved || goal.satisfied {
                    self.top(format!(
                        "the run is marked solved but the goal check is false on the final state: {}",
                        goal.expr
                    ));
                } else {
                    self.notes.push(
                        "the goal check is false on the final state (the run is unsolved)".into(),
                    );
                }
            }
            Ok(Truth::Unknown(why)) => self
                .notes
                .push(format!("the goal check could not be decided: {why}")),
        }
    }
}

/// A variable's value must be a number within its limits (any number for a wrapping one).
fn check_value(name: &str, limit: &VarLimit, x: f64) -> Result<(), String> {
    if !x.is_finite() {
        return Err(format!("`{name}` is {x}, not a finite number"));
    }
    if !limit.wraps && (x < limit.lo - LIMIT_SLACK || x > limit.hi + LIMIT_SLACK) {
        return Err(format!(
            "`{name}` is {x}, outside its limits [{}, {}]",
            limit.lo, limit.hi
        ));
    }
    Ok(())
}

/// How two poses differ, if by more than [`POSE_TOLERANCE`].
fn pose_mismatch(a: &Pose, b: &Pose) -> Option<String> {
    let d = (a.translation.vector - b.translation.vector).norm();
    let r = a.rotation.angle_to(&b.rotation);
    // Written so that NaN counts as a mismatch.
    (!(d <= POSE_TOLERANCE && r <= POSE_TOLERANCE))
        .then(|| format!("{d:.3e} m and {r:.3e} rad apart, at most {POSE_TOLERANCE:e}"))
}

fn link_poses(model: &Model, q: &[f64]) -> Vec<Pose> {
    let mut links = vec![Pose::identity(); model.robot.links().len()];
    forward_kinematics(&model.robot, q, &mut links);
    links
}

/// Every movable object's world pose: a held one where its link carries it.
fn current_poses(model: &Model, st: &Running) -> Vec<Pose> {
    let links = link_poses(model, &st.q);
    st.poses
        .iter()
        .zip(&st.held)
        .map(|(p, h)| match h {
            Some((l, rel)) => links[l.idx()] * rel,
            None => *p,
        })
        .collect()
}

fn attached_names(model: &Model, st: &Running) -> BTreeMap<String, String> {
    st.held
        .iter()
        .enumerate()
        .filter_map(|(i, h)| {
            h.map(|(l, _)| {
                (
                    model.movable_name(i).to_string(),
                    model.robot.link(l).name.clone(),
                )
            })
        })
        .collect()
}

/// Attach: the object must be free and the hand's tool frame close to its centre; it then
/// stays at its current pose relative to the link.
fn attach(model: &Model, st: &mut Running, object: &str, link: &str) -> Result<(), String> {
    let robot = &model.robot;
    let i = model.movable(object)?;
    if let Some((l, _)) = st.held[i] {
        return Err(format!(
            "`{object}` is already held by link `{}`",
            robot.link(l).name
        ));
    }
    let Some(l) = robot.link_by_name(link) else {
        return Err(format!("there is no link `{link}`"));
    };
    // The hands whose tool is on this link grasp; failing that, any tool frame on it.
    let mut tools: Vec<_> = robot
        .hands()
        .iter()
        .map(|h| h.tool)
        .filter(|&t| robot.tool(t).link == l)
        .collect();
    let hand = !tools.is_empty();
    if !hand {
        tools = (0..robot.tools().len())
            .map(ctask_geom::ToolId::from_idx)
            .filter(|&t| robot.tool(t).link == l)
            .collect();
    }
    if tools.is_empty() {
        return Err(format!(
            "link `{link}` carries no tool frame, so there is nothing to grasp with"
        ));
    }
    let links = link_poses(model, &st.q);
    let centre = st.poses[i].translation.vector;
    let d = tools
        .iter()
        .map(|&t| (ctask_geom::tool_pose(robot, &links, t).translation.vector - centre).norm())
        .fold(f64::INFINITY, f64::min);
    if d.is_nan() || d > ATTACH_REACH {
        let frame = if hand {
            "the hand's tool frame".to_string()
        } else {
            format!("the tool frame on link `{link}`")
        };
        return Err(format!(
            "{frame} is {d:.3} m from {object} (at most {ATTACH_REACH} m)"
        ));
    }
    st.held[i] = Some((l, links[l.idx()].inverse() * st.poses[i]));
    Ok(())
}

/// The collision model of one motion's situation: the fixed world, the free objects at
/// their poses, the held ones attached to their links.
struct StateChecker<'a> {
    model: &'a Model,
    collision: CollisionModel,
    /// The name and kind of every object in the collision world, by its id there.
    world_names: Vec<String>,
    ws: CollisionWorkspace,
    links: Vec<Pose>,
}

impl<'a> StateChecker<'a> {
    fn new(model: &'a Model, st: &Running) -> Result<Self, String> {
        let mut world: World = model.fixed.clone();
        let mut world_names: Vec<String> = world
            .objects()
            .iter()
            .map(|o| format!("fixed object `{}`", o.name))
            .collect();
        for (i, &b) in model.movables.iter().enumerate() {
            if st.held[i].is_none() {
                let body = &model.bodies[b];
                world
                    .add_object(
                        body.name.clone(),
                        body.shape.clone(),
                        World::WORLD,
                        st.poses[i],
                    )
                    .map_err(|e| format!("placing `{}`: {e}", body.name))?;
                world_names.push(format!("object `{}`", body.name));
            }
        }
        let robot = &model.robot;
        let mut collision = CollisionModel::new(robot, &world, model.collision.clone());
        for (i, h) in st.held.iter().enumerate() {
            if let Some((link, rel)) = h {
                let body = &model.bodies[model.movables[i]];
                // A grasped object rests against the fingers: the links below the holding
                // link may touch it (the holding link itself is exempt in CollisionModel).
                collision
                    .attach(Attachment {
                        name: body.name.clone(),
                        link: *link,
                        shape: body.shape.clone(),
                        pose: *rel,
                        touch_links: descendants(model, *link),
                    })
                    .map_err(|e| format!("attaching `{}`: {e}", body.name))?;
            }
        }
        let ws = collision.workspace();
        Ok(StateChecker {
            model,
            collision,
            world_names,
            ws,
            links: vec![Pose::identity(); robot.links().len()],
        })
    }

    /// The first contact at configuration `q`, described by the parts' names.
    fn contact(&mut self, q: &[f64]) -> Option<String> {
        forward_kinematics(&self.model.robot, q, &mut self.links);
        let c = self.collision.first_contact(&self.links, &mut self.ws)?;
        Some(format!("{} touches {}", self.part(c.a), self.part(c.b)))
    }

    fn part(&self, p: ContactPart) -> String {
        match p {
            ContactPart::Link { link, index } => format!(
                "link `{}` (shape {index})",
                self.model.robot.link(link).name
            ),
            ContactPart::Attached(k) => match self.collision.attachments().get(k) {
                Some(a) => format!("held object `{}`", a.name),
                None => format!("held object #{k}"),
            },
            ContactPart::Floor => "the floor".to_string(),
            ContactPart::World(id) => self
                .world_names
                .get(id.idx())
                .cloned()
                .unwrap_or_else(|| format!("world object #{}", id.idx())),
        }
    }
}

/// Every link below `link` in the kinematic tree.
fn descendants(model: &Model, link: LinkId) -> Vec<LinkId> {
    let mut out = Vec::new();
    let mut stack = vec![link];
    while let Some(l) = stack.pop() {
        for j in model.robot.joints().iter().filter(|j| j.parent == l) {
            out.push(j.child);
            stack.push(j.child);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_variables_interpolate_the_short_way() {
        let wrap = VarLimit::angle();
        let plain = VarLimit::new(-4.0, 4.0);
        assert!((circle_diff(3.0, -3.0) - (TAU - 6.0)).abs() < 1e-12);
        assert!((circle_diff(-3.0, 3.0) + (TAU - 6.0)).abs() < 1e-12);
        // 0.283 rad the short way: 29 steps of 0.01, not 600.
        assert_eq!(steps(&[wrap], &[3.0], &[-3.0], 0.01, false), 29.0);
        assert_eq!(steps(&[plain], &[3.0], &[-3.0], 0.01, false), 600.0);
        assert_eq!(
            steps(&[plain, plain], &[0.0, 0.0], &[0.0, 0.0], 0.01, false),
            1.0
        );
        assert_eq!(
            steps(&[plain, plain], &[0.0, 0.0], &[0.03, 0.04], 0.01, false),
            5.0
        );
    }

    #[test]
    fn values_outside_limits_or_not_numbers_are_refused() {
        let l = VarLimit::new(-1.0, 1.0);
        assert!(check_value("j", &l, 1.0).is_ok());
        assert!(check_value("j", &l, 1.0 + 1e-10).is_ok());
        assert!(check_value("j", &l, 1.1).is_err());
        assert!(check_value("j", &l, f64::NAN).is_err());
        assert!(check_value("yaw", &VarLimit::angle(), 7.0).is_ok());
        assert!(check_value("yaw", &VarLimit::angle(), f64::INFINITY).is_err());
    }
}
