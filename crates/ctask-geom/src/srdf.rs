//! The SRDF reader: the semantic description that accompanies a URDF (MoveIt's format) as
//! plain data. It gives groups (joints, links, chains and subgroups), named group states,
//! end effectors, passive joints and the link pairs whose collisions are disabled, each with
//! the line and column of its element; then resolves them against a [`Urdf`].
//!
//! The XML is read by quick-xml's streaming reader, which does not recurse, so a deeply
//! nested file costs no stack. Elements the reader does not know are skipped, as MoveIt
//! skips them.

use crate::robot::{JointKind, LinkId, Robot};
use crate::urdf::Urdf;
use quick_xml::events::{BytesStart, Event};
use std::collections::{HashMap, HashSet};
use std::fmt;

/// Where an element starts in the SRDF text, 1-based; columns count bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct Loc {
    pub line: u32,
    pub column: u32,
}

impl fmt::Display for Loc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// What is wrong with an SRDF file, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SrdfError {
    pub at: Loc,
    pub message: String,
}

impl fmt::Display for SrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "SRDF {}: {}", self.at, self.message)
    }
}

impl std::error::Error for SrdfError {}

/// A chain of a group: every link from `base` down to `tip`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chain {
    pub base: String,
    pub tip: String,
    pub at: Loc,
}

/// A named set of joints and links, as the file lists it (see [`Srdf::group_parts`] for the
/// joints and links it stands for).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Group {
    pub name: String,
    pub at: Loc,
    pub joints: Vec<(String, Loc)>,
    pub links: Vec<(String, Loc)>,
    pub chains: Vec<Chain>,
    pub subgroups: Vec<(String, Loc)>,
}

/// A named configuration of a group: a value (several for multi-variable joints) per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupState {
    pub name: String,
    pub group: String,
    pub at: Loc,
    pub values: Vec<(String, Vec<f64>)>,
}

/// An end effector: the group that forms it and the link it hangs from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EndEffector {
    pub name: String,
    pub group: String,
    pub parent_link: String,
    pub parent_group: Option<String>,
    pub at: Loc,
}

/// Two links whose collisions are never checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DisabledPair {
    pub link1: String,
    pub link2: String,
    pub reason: Option<String>,
    pub at: Loc,
}

/// An SRDF file's content.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Srdf {
    pub name: String,
    pub groups: Vec<Group>,
    pub group_states: Vec<GroupState>,
    pub end_effectors: Vec<EndEffector>,
    pub passive_joints: Vec<(String, Loc)>,
    pub disabled_collisions: Vec<DisabledPair>,
}

/// The joints and links a group stands for, as indices into a [`Urdf`]'s joints and links,
/// each once, in the URDF's order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GroupParts {
    pub joints: Vec<usize>,
    pub links: Vec<usize>,
}

/// Byte offsets → lines and columns.
struct Lines(Vec<usize>);

impl Lines {
    fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        Lines(starts)
    }

    fn at(&self, offset: usize) -> Loc {
        let line = self.0.partition_point(|&s| s <= offset).max(1);
        let clamp = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        Loc {
            line: clamp(line),
            column: clamp(offset - self.0[line - 1] + 1),
        }
    }
}

/// The element the reader is inside of, where that decides what a child means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Open {
    Robot,
    Group(usize),
    State(usize),
    /// Any other element: its children are skipped.
    Other,
}

impl Srdf {
    /// Reads SRDF text; the first problem found ends the reading.
    pub fn read(text: &str) -> Result<Srdf, SrdfError> {
        let lines = Lines::new(text);
        let mut reader = quick_xml::Reader::from_str(text);
        reader.config_mut().check_end_names = true;
        let mut srdf = Srdf::default();
        // What each open element means, and where it opened.
        let mut stack: Vec<(Open, Loc)> = Vec::new();
        let mut seen_robot = false;
        loop {
            let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
            let event = reader.read_event().map_err(|e| SrdfError {
                at: lines.at(usize::try_from(reader.error_position()).unwrap_or(0)),
                message: format!(
                    "the file is not well-formed XML: {}",
                    e.to_string().chars().take(200).collect::<String>()
                ),
            })?;
            // The element's `<`, past any whitespace the offset still counts.
            let at = lines.at(start + text[start.min(text.len())..].find('<').unwrap_or(0));
            match event {
                Event::Start(e) => {
                    let parent = stack.last().map(|&(o, _)| o);
                    let open = srdf.element(&e, at, parent, &mut seen_robot)?;
                    stack.push((open, at));
                }
                Event::Empty(e) => {
                    let parent = stack.last().map(|&(o, _)| o);
                    srdf.element(&e, at, parent, &mut seen_robot)?;
                }
                Event::End(_) => {
                    stack.pop();
                }
                Event::Eof => {
                    if let Some(&(_, at)) = stack.last() {
                        return Err(SrdfError {
                            at,
                            message: "the file ends before this element is closed".into(),
                        });
                    }
                    break;
                }
                _ => {}
            }
        }
        if !seen_robot {
            return Err(SrdfError {
                at: Loc { line: 1, column: 1 },
                message: "an SRDF file has a `robot` element at its top, this one has none".into(),
            });
        }
        Ok(srdf)
    }

    /// Takes in one element inside `parent`; what its children mean.
    fn element(
        &mut self,
        e: &BytesStart<'_>,
        at: Loc,
        parent: Option<Open>,
        seen_robot: &mut bool,
    ) -> Result<Open, SrdfError> {
        let tag = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
        let attrs = Attrs::of(e, &tag, at)?;
        Ok(match (parent, tag.as_str()) {
            (None, "robot") => {
                *seen_robot = true;
                self.name = attrs.get("name").unwrap_or_default().to_string();
                Open::Robot
            }
            (None, _) => {
                return Err(attrs.error(format!(
                    "an SRDF file has a `robot` element at its top, not `{tag}`"
                )));
            }
            (Some(Open::Robot), "group") => {
                self.groups.push(Group {
                    name: attrs.need("name")?,
                    at,
                    joints: vec![],
                    links: vec![],
                    chains: vec![],
                    subgroups: vec![],
                });
                Open::Group(self.groups.len() - 1)
            }
            (Some(Open::Group(g)), "joint") => {
                let name = attrs.need("name")?;
                self.groups[g].joints.push((name, at));
                Open::Other
            }
            (Some(Open::Group(g)), "link") => {
                let name = attrs.need("name")?;
                self.groups[g].links.push((name, at));
                Open::Other
            }
            (Some(Open::Group(g)), "chain") => {
                let chain = Chain {
                    base: attrs.need("base_link")?,
                    tip: attrs.need("tip_link")?,
                    at,
                };
                self.groups[g].chains.push(chain);
                Open::Other
            }
            (Some(Open::Group(g)), "group") => {
                let name = attrs.need("name")?;
                self.groups[g].subgroups.push((name, at));
                Open::Other
            }
            (Some(Open::Robot), "group_state") => {
                self.group_states.push(GroupState {
                    name: attrs.need("name")?,
                    group: attrs.need("group")?,
                    at,
                    values: vec![],
                });
                Open::State(self.group_states.len() - 1)
            }
            (Some(Open::State(s)), "joint") => {
                let name = attrs.need("name")?;
                let value = attrs.need("value")?;
                let values: Result<Vec<f64>, _> =
                    value.split_whitespace().map(str::parse::<f64>).collect();
                match values {
                    Ok(v) if !v.is_empty() && v.iter().all(|x| x.is_finite()) => {
                        self.group_states[s].values.push((name, v));
                    }
                    _ => {
                        return Err(attrs.error(format!(
                            "the value `{}` of joint `{name}` is not a list of finite numbers",
                            value.chars().take(60).collect::<String>()
                        )));
                    }
                }
                Open::Other
            }
            (Some(Open::Robot), "end_effector") => {
                self.end_effectors.push(EndEffector {
                    name: attrs.need("name")?,
                    group: attrs.need("group")?,
                    parent_link: attrs.need("parent_link")?,
                    parent_group: attrs.get("parent_group").map(str::to_string),
                    at,
                });
                Open::Other
            }
            (Some(Open::Robot), "passive_joint") => {
                self.passive_joints.push((attrs.need("name")?, at));
                Open::Other
            }
            (Some(Open::Robot), "disable_collisions") => {
                self.disabled_collisions.push(DisabledPair {
                    link1: attrs.need("link1")?,
                    link2: attrs.need("link2")?,
                    reason: attrs.get("reason").map(str::to_string),
                    at,
                });
                Open::Other
            }
            _ => Open::Other,
        })
    }

    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// The state `name` of `group`.
    pub fn group_state(&self, group: &str, name: &str) -> Option<&GroupState> {
        self.group_states
            .iter()
            .find(|s| s.group == group && s.name == name)
    }

    /// The joints and links that the group `name` stands for in `urdf`: its joints with
    /// their child links, its links with their parent joints, every link of its chains with
    /// its parent joint, and its subgroups' parts (as MoveIt reads a group).
    pub fn group_parts(&self, name: &str, urdf: &Urdf) -> Result<GroupParts, SrdfError> {
        let index = UrdfIndex::new(urdf);
        let mut joints = HashSet::new();
        let mut links = HashSet::new();
        let group = self.group(name).ok_or_else(|| SrdfError {
            at: Loc::default(),
            message: format!("the SRDF has no group `{name}`"),
        })?;
        self.collect(group, &index, &mut Vec::new(), &mut joints, &mut links)?;
        let mut parts = GroupParts {
            joints: joints.into_iter().collect(),
            links: links.into_iter().collect(),
        };
        parts.joints.sort_unstable();
        parts.links.sort_unstable();
        Ok(parts)
    }

    fn collect(
        &self,
        group: &Group,
        index: &UrdfIndex<'_>,
        visiting: &mut Vec<String>,
        joints: &mut HashSet<usize>,
        links: &mut HashSet<usize>,
    ) -> Result<(), SrdfError> {
        let at = group.at;
        if visiting.contains(&group.name) {
            return Err(SrdfError {
                at,
                message: format!(
                    "the group `{}` contains itself through its subgroups ({})",
                    group.name,
                    visiting.join(" → ")
                ),
            });
        }
        visiting.push(group.name.clone());
        let urdf = index.urdf;
        for (j, at) in &group.joints {
            let j = index.joint(j, *at)?;
            joints.insert(j);
            links.insert(urdf.joints[j].child);
        }
        for (l, at) in &group.links {
            let l = index.link(l, *at)?;
            links.insert(l);
            joints.extend(urdf.links[l].parent_joint);
        }
        for c in &group.chains {
            let base = index.link(&c.base, c.at)?;
            let mut l = index.link(&c.tip, c.at)?;
            // Up from the tip: the tree has no cycles, so this ends at the base or the root.
            loop {
                links.insert(l);
                joints.extend(urdf.links[l].parent_joint);
                if l == base {
                    break;
                }
                match urdf.links[l].parent_joint {
                    Some(j) => l = urdf.joints[j].parent,
                    None => {
                        return Err(SrdfError {
                            at: c.at,
                            message: format!(
                                "the chain's tip `{}` does not hang below its base `{}`",
                                c.tip, c.base
                            ),
                        });
                    }
                }
            }
        }
        for (s, at) in &group.subgroups {
            let sub = self.group(s).ok_or_else(|| SrdfError {
                at: *at,
                message: format!("the SRDF has no group `{s}`"),
            })?;
            self.collect(sub, index, visiting, joints, links)?;
        }
        visiting.pop();
        Ok(())
    }

    /// Everything in the file that names a part of `urdf` (or another group) checked
    /// against it: group members, chains, states and their joints, end effectors and
    /// disabled pairs. Every problem is given, in file order.
    pub fn check(&self, urdf: &Urdf) -> Vec<SrdfError> {
        let index = UrdfIndex::new(urdf);
        let mut problems = Vec::new();
        for g in &self.groups {
            if let Err(e) = self.group_parts(&g.name, urdf) {
                problems.push(e);
            }
        }
        for s in &self.group_states {
            if self.group(&s.group).is_none() {
                problems.push(SrdfError {
                    at: s.at,
                    message: format!(
                        "the state `{}` is of an unknown group `{}`",
                        s.name, s.group
                    ),
                });
            }
            for (j, _) in &s.values {
                if let Err(e) = index.joint(j, s.at) {
                    problems.push(e);
                }
            }
        }
        for e in &self.end_effectors {
            if self.group(&e.group).is_none() {
                problems.push(SrdfError {
                    at: e.at,
                    message: format!(
                        "the end effector `{}` names an unknown group `{}`",
                        e.name, e.group
                    ),
                });
            }
            if let Err(p) = index.link(&e.parent_link, e.at) {
                problems.push(p);
            }
        }
        for p in &self.disabled_collisions {
            for l in [&p.link1, &p.link2] {
                if let Err(e) = index.link(l, p.at) {
                    problems.push(e);
                }
            }
        }
        problems.sort_by_key(|e| e.at);
        problems
    }

    /// The link pairs of `robot` tested for self-collision: every pair of distinct links
    /// with collision geometry, except those the file disables. A disabled pair naming a
    /// link the robot lacks disables nothing ([`Srdf::check`] reports it).
    pub fn self_pairs(&self, robot: &Robot) -> Vec<(LinkId, LinkId)> {
        let each_alone: Vec<usize> = (0..robot.links().len()).collect();
        self.pairs_between_bodies(robot, &each_alone)
    }

    /// The link pairs of `robot` tested for self-collision as pinocchio (and so VAMP, whose
    /// checkers are generated through it) reads an SRDF: links joined by fixed joints form
    /// one rigid body and are never tested against each other, and a disabled pair of links
    /// disables every pair between their two bodies. Where a spherized model gives a link
    /// spheres that always overlap another link's body, this is the reading under which the
    /// suite's start states are free.
    pub fn self_pairs_by_body(&self, robot: &Robot) -> Vec<(LinkId, LinkId)> {
        let n = robot.links().len();
        // The body of each link: the nearest link at or above it whose joint moves.
        let mut body: Vec<usize> = (0..n).collect();
        for (l, b) in body.iter_mut().enumerate() {
            let mut at = LinkId::from_idx(l);
            while let Some(j) = robot.link(at).parent_joint {
                let joint = robot.joint(j);
                if joint.kind != JointKind::Fixed {
                    break;
                }
                at = joint.parent;
            }
            *b = at.idx();
        }
        self.pairs_between_bodies(robot, &body)
    }

    /// The pairs of distinct links of `robot` with collision geometry whose bodies (`body`
    /// of each link index) differ and are not disabled by a pair of links of the file.
    fn pairs_between_bodies(&self, robot: &Robot, body: &[usize]) -> Vec<(LinkId, LinkId)> {
        let by_name: HashMap<&str, usize> = robot
            .links()
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let disabled: HashSet<(usize, usize)> = self
            .disabled_collisions
            .iter()
            .filter_map(|p| {
                let a = body[*by_name.get(p.link1.as_str())?];
                let b = body[*by_name.get(p.link2.as_str())?];
                Some((a.min(b), a.max(b)))
            })
            .collect();
        let shaped: Vec<usize> = (0..robot.links().len())
            .filter(|&l| !robot.links()[l].geometry.is_empty())
            .collect();
        let mut pairs = Vec::new();
        for (k, &a) in shaped.iter().enumerate() {
            for &b in &shaped[k + 1..] {
                let (ba, bb) = (body[a].min(body[b]), body[a].max(body[b]));
                if ba != bb && !disabled.contains(&(ba, bb)) {
                    pairs.push((LinkId::from_idx(a), LinkId::from_idx(b)));
                }
            }
        }
        pairs
    }
}

/// A URDF's joints and links by name.
struct UrdfIndex<'a> {
    urdf: &'a Urdf,
    joints: HashMap<&'a str, usize>,
    links: HashMap<&'a str, usize>,
}

impl<'a> UrdfIndex<'a> {
    fn new(urdf: &'a Urdf) -> Self {
        let mut links = HashMap::new();
        for (i, l) in urdf.links.iter().enumerate() {
            links.entry(l.name.as_str()).or_insert(i);
        }
        let mut joints = HashMap::new();
        for (i, j) in urdf.joints.iter().enumerate() {
            joints.entry(j.name.as_str()).or_insert(i);
        }
        UrdfIndex {
            urdf,
            joints,
            links,
        }
    }

    fn joint(&self, name: &str, at: Loc) -> Result<usize, SrdfError> {
        self.joints.get(name).copied().ok_or_else(|| SrdfError {
            at,
            message: format!("the URDF robot `{}` has no joint `{name}`", self.urdf.name),
        })
    }

    fn link(&self, name: &str, at: Loc) -> Result<usize, SrdfError> {
        self.links.get(name).copied().ok_or_else(|| SrdfError {
            at,
            message: format!("the URDF robot `{}` has no link `{name}`", self.urdf.name),
        })
    }
}

/// An element's attributes, unescaped.
struct Attrs {
    tag: String,
    at: Loc,
    values: Vec<(String, String)>,
}

impl Attrs {
    fn of(e: &BytesStart<'_>, tag: &str, at: Loc) -> Result<Attrs, SrdfError> {
        let mut values = Vec::new();
        for a in e.attributes() {
            let bad = |m: String| SrdfError {
                at,
                message: format!("the attributes of `{tag}` do not parse: {m}"),
            };
            let a = a.map_err(|e| bad(e.to_string()))?;
            let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
            let value = a.unescape_value().map_err(|e| bad(e.to_string()))?;
            values.push((key, value.into_owned()));
        }
        Ok(Attrs {
            tag: tag.to_string(),
            at,
            values,
        })
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn need(&self, key: &str) -> Result<String, SrdfError> {
        match self.get(key) {
            Some(v) if !v.is_empty() => Ok(v.to_string()),
            _ => Err(self.error(format!("`{}` needs the attribute `{key}`", self.tag))),
        }
    }

    fn error(&self, message: String) -> SrdfError {
        SrdfError {
            at: self.at,
            message,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::urdf::read_urdf;

    const URDF: &str = r#"<robot name="r">
        <link name="base"/><link name="a"/><link name="b"/><link name="f1"/><link name="f2"/>
        <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="jf1" type="prismatic"><parent link="b"/><child link="f1"/><axis xyz="0 1 0"/>
            <limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
        <joint name="jf2" type="fixed"><parent link="b"/><child link="f2"/></joint>
        </robot>"#;

    const SRDF: &str = r#"<?xml version="1.0"?>
<robot name="r">
  <group name="arm"><chain base_link="base" tip_link="b"/></group>
  <group name="hand"><link name="f1"/><joint name="jf2"/></group>
  <group name="all"><group name="arm"/><group name="hand"/></group>
  <group_state name="ready" group="arm"><joint name="ja" value="0.5"/><joint name="jb" value="-0.25"/></group_state>
  <end_effector name="eef" group="hand" parent_link="b" parent_group="arm"/>
  <passive_joint name="jf2"/>
  <disable_collisions link1="base" link2="a" reason="Adjacent"/>
  <disable_collisions link1="a" link2="b" reason="Adjacent"/>
  <virtual_joint name="v" type="fixed" parent_frame="world" child_link="base"/>
</robot>"#;

    fn urdf() -> Urdf {
        read_urdf(URDF).urdf.expect("a tree")
    }

    #[test]
    fn reads_groups_states_end_effectors_and_disabled_pairs_with_their_lines() {
        let s = Srdf::read(SRDF).expect("reads");
        assert_eq!(s.name, "r");
        assert_eq!(
            s.groups.iter().map(|g| g.name.as_str()).collect::<Vec<_>>(),
            ["arm", "hand", "all"]
        );
        assert_eq!(s.groups[0].at, Loc { line: 3, column: 3 });
        assert_eq!(s.groups[0].chains[0].base, "base");
        let ready = s.group_state("arm", "ready").expect("a state");
        assert_eq!(
            ready.values,
            [
                ("ja".to_string(), vec![0.5]),
                ("jb".to_string(), vec![-0.25])
            ]
        );
        assert_eq!(s.end_effectors[0].parent_group.as_deref(), Some("arm"));
        assert_eq!(s.passive_joints[0].0, "jf2");
        assert_eq!(s.disabled_collisions.len(), 2);
        assert_eq!(s.disabled_collisions[1].at.line, 10);
        assert_eq!(s.check(&urdf()), []);
    }

    #[test]
    fn groups_expand_chains_links_joints_and_subgroups() {
        let s = Srdf::read(SRDF).expect("reads");
        let u = urdf();
        let arm = s.group_parts("arm", &u).expect("a group");
        let names = |p: &GroupParts| {
            (
                p.joints
                    .iter()
                    .map(|&j| u.joints[j].name.as_str())
                    .collect::<Vec<_>>(),
                p.links
                    .iter()
                    .map(|&l| u.links[l].name.as_str())
                    .collect::<Vec<_>>(),
            )
        };
        assert_eq!(names(&arm), (vec!["ja", "jb"], vec!["base", "a", "b"]));
        let hand = s.group_parts("hand", &u).expect("a group");
        assert_eq!(names(&hand), (vec!["jf1", "jf2"], vec!["f1", "f2"]));
        let all = s.group_parts("all", &u).expect("a group");
        assert_eq!(all.joints.len(), 4);
        assert_eq!(all.links.len(), 5);
    }

    #[test]
    fn problems_are_located() {
        let err = |text: &str| Srdf::read(text).expect_err("a problem");
        let e = err("<robot name=\"r\">\n  <group>\n</group></robot>");
        assert_eq!(e.at, Loc { line: 2, column: 3 });
        assert_eq!(e.message, "`group` needs the attribute `name`");
        let e = err("<robot name=\"r\">\n <group name=\"g\"></robot>");
        assert_eq!(e.at.line, 2);
        assert!(e.message.contains("not well-formed"), "{e}");
        let e = err(
            "<robot name=\"r\"><group_state name=\"s\" group=\"g\">\n<joint name=\"j\" value=\"NaN\"/></group_state></robot>",
        );
        assert_eq!(e.at, Loc { line: 2, column: 1 });
        assert!(err("<srdf/>").message.contains("`robot`"));
        assert!(err("").message.contains("`robot`"));
        // Nesting costs no stack.
        let deep = format!("<robot name=\"r\">{}", "<a>".repeat(100_000));
        assert!(err(&deep).message.contains("before this element is closed"));

        let u = urdf();
        let s = Srdf::read(
            "<robot name=\"r\">\n<group name=\"g\"><chain base_link=\"b\" tip_link=\"a\"/></group>\n\
             <group name=\"x\"><group name=\"y\"/></group><group name=\"y\"><group name=\"x\"/></group>\n\
             <disable_collisions link1=\"a\" link2=\"nope\"/></robot>",
        )
        .expect("reads");
        let problems = s.check(&u);
        let lines: Vec<u32> = problems.iter().map(|p| p.at.line).collect();
        assert_eq!(lines, [2, 3, 3, 4], "{problems:?}");
        assert!(problems[0].message.contains("does not hang below"));
        assert!(problems[1].message.contains("contains itself"));
        assert!(problems[3].message.contains("no link `nope`"));
    }

    #[test]
    fn disabled_pairs_replace_the_default_pairs() {
        use crate::shapes::Shape;
        use crate::urdf::{UrdfOptions, robot_from_urdf};
        let mut u = urdf();
        for l in &mut u.links {
            l.collisions.push(crate::urdf::Collision {
                origin: Default::default(),
                geometry: crate::urdf::Geometry::Sphere { radius: 0.1 },
            });
        }
        let robot = robot_from_urdf(&u, &UrdfOptions::default()).expect("a robot");
        assert!(matches!(
            robot.links()[0].geometry[0].shape,
            Shape::Sphere { .. }
        ));
        let s = Srdf::read(SRDF).expect("reads");
        let pairs = s.self_pairs(&robot);
        let name = |l: LinkId| robot.link(l).name.as_str();
        let named: Vec<(&str, &str)> = pairs.iter().map(|&(a, b)| (name(a), name(b))).collect();
        // Ten pairs of five links, less the two disabled.
        assert_eq!(named.len(), 8);
        assert!(!named.contains(&("base", "a")) && !named.contains(&("a", "b")));
        assert!(named.contains(&("base", "b")) && named.contains(&("f1", "f2")));
        // By body: `f2` is fixed to `b`, so it is never tested against `b`, and the disabled
        // `a`–`b` disables `a`–`f2` as well.
        let by_body = s.self_pairs_by_body(&robot);
        let named: Vec<(&str, &str)> = by_body.iter().map(|&(a, b)| (name(a), name(b))).collect();
        assert_eq!(
            named,
            [
                ("base", "b"),
                ("base", "f1"),
                ("base", "f2"),
                ("a", "f1"),
                ("b", "f1"),
                ("f1", "f2")
            ]
        );
    }
}
