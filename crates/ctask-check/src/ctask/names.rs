//! The name table of a check: every definition of the checked file and of the files it
//! imports (items, robot parts, world entities, classes, parameters, automaton states,
//! binding placeholders, the PDDL types, predicates, actions, constants, objects and
//! variables of each domain), every use of a name with the definition it refers to, the
//! scopes of local names, the PDDL regions and the strings naming other files.
//!
//! It is plain data for tools that ask what a name is (the editor's hover, definition,
//! symbols, completion and tokens; references and renaming read the same uses). Names
//! resolve as a reader of the program means them, also where the check reports an error:
//! a use gets the definition it most plausibly refers to, and nothing when it cannot be
//! placed (built-ins, names of a URDF file). Reporting unknown names is the checker's job.
//!
//! Every check builds it from the syntax trees it parsed, at O(1) hash lookups per use:
//! [`define`] records the definitions before the checker's passes, which declare the
//! top-level items in it and ask it what a top-level name denotes ([`Names::item`]) and
//! which world entity or class a name is ([`Names::entity`], [`Names::class_kinds`]);
//! [`resolve`] adds the uses (and, for the editor, the PDDL definitions) once the domain
//! pass has read the PDDL, and the passes over bodies ask it which parameter, placeholder
//! or automaton state a name refers to ([`Names::use_at`]) and which of them repeat a name
//! of their list ([`Names::repeats`]). Each robot's check declares the robot's parts as it
//! creates them (its URDF's joints and links included, which have no definition here) and
//! resolves the names inside the robot block through the table ([`Names::robot_joint`]
//! and its neighbours).

use ctask_syntax::ctask::ast::{self, CondKind, ExprKind, ItemKind};
use ctask_syntax::pddl::ast as pddl;
use ctask_syntax::pddl::hash::{FastMap, FastSet};
use ctask_syntax::{FileId, SourceMap, Span};

use crate::model::{EntityKind, GroupId, HandId, JointId, LinkId, RobotId};

ctask_index::index_type!(
    /// A definition in [`Names::defs`].
    DefId
);

/// What a name defines.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum DefKind {
    Robot,
    World,
    Domain,
    /// A `bind DOMAIN { … }` block (a symbol, not a name: it is never a resolution target).
    Binding,
    Action,
    Task,
    Predicate,
    Fact,
    Extern,
    Param,
    /// A placeholder of a binding entry (`x` in `predicate on(x, y) = …`).
    Placeholder,
    Base,
    Chain,
    Joint,
    Hand,
    Group,
    Config,
    Surface,
    Obstacle,
    Object,
    Region,
    /// A class tag (`as glass`): the first tag defines it.
    Class,
    State,
    PddlType,
    PddlPredicate,
    PddlAction,
    PddlConstant,
    PddlObject,
    PddlVariable,
}

impl DefKind {
    /// The word a hover or a symbol list shows for this kind.
    pub fn describe(self) -> &'static str {
        use DefKind::*;
        match self {
            Robot => "robot",
            World => "world",
            Domain => "PDDL domain",
            Binding => "binding",
            Action => "action",
            Task => "task",
            Predicate => "predicate",
            Fact => "fact",
            Extern => "extern",
            Param => "parameter",
            Placeholder => "binding placeholder",
            Base => "planar base",
            Chain => "chain",
            Joint => "joint",
            Hand => "hand",
            Group => "joint group",
            Config => "configuration",
            Surface => "surface",
            Obstacle => "obstacle",
            Object => "object",
            Region => "region",
            Class => "class",
            State => "automaton state",
            PddlType => "PDDL type",
            PddlPredicate => "PDDL predicate",
            PddlAction => "PDDL action",
            PddlConstant => "PDDL constant",
            PddlObject => "PDDL object",
            PddlVariable => "PDDL variable",
        }
    }

    /// Kinds whose definitions are local to a scope (parameters and the like).
    pub fn is_local(self) -> bool {
        matches!(
            self,
            DefKind::Param | DefKind::Placeholder | DefKind::PddlVariable | DefKind::State
        )
    }

    /// Kinds of names from PDDL, which are case-insensitive.
    pub fn is_pddl(self) -> bool {
        matches!(
            self,
            DefKind::PddlType
                | DefKind::PddlPredicate
                | DefKind::PddlAction
                | DefKind::PddlConstant
                | DefKind::PddlObject
                | DefKind::PddlVariable
        )
    }

    fn entity(k: ast::EntityKind) -> DefKind {
        match k {
            ast::EntityKind::Surface => DefKind::Surface,
            ast::EntityKind::Obstacle => DefKind::Obstacle,
            ast::EntityKind::Object => DefKind::Object,
            ast::EntityKind::Region => DefKind::Region,
        }
    }
}

/// One definition.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Def {
    pub name: String,
    pub kind: DefKind,
    /// The name where it is defined (its file is the file of the definition).
    pub name_span: Span,
    /// The whole definition.
    pub span: Span,
    /// A one-line signature: `action grasp(o: object)`, `(on ?x - block ?y - object)`.
    pub signature: String,
    /// The enclosing definition (a robot for its chains, a domain for its predicates).
    pub parent: Option<DefId>,
    /// For PDDL predicates and actions: the binding entry of the checked file that gives
    /// them meaning.
    pub binding: Option<String>,
    /// For a PDDL predicate: how many arguments it takes.
    pub arity: Option<usize>,
}

/// A name that refers to a definition: a use, or the definition's own name.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Occurrence {
    pub span: Span,
    pub def: DefId,
    /// True at the definition itself.
    pub is_def: bool,
}

/// A region of a file with the local names visible in it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scope {
    pub span: Span,
    pub defs: Vec<DefId>,
}

/// A string of the checked file naming another file (`import "…"`, `urdf "…"`,
/// `pddl file "…"`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileLink {
    pub span: Span,
    /// The path as the loader gave it (or as written, joined to the file's directory,
    /// when it could not be read or was not read).
    pub target: String,
}

/// Text holding PDDL of one domain: an inline block or the goal of a `plan` expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PddlRegion {
    pub span: Span,
    pub domain: Option<DefId>,
}

/// The table of definitions and occurrences of one check.
#[derive(Clone, Debug, Default)]
pub struct Names {
    pub defs: Vec<Def>,
    /// Occurrences in every file of the check, sorted by file and start.
    pub occurrences: Vec<Occurrence>,
    pub scopes: Vec<Scope>,
    pub file_links: Vec<FileLink>,
    pub pddl_regions: Vec<PddlRegion>,
    /// The global (non-local) definitions of each name.
    globals: FastMap<String, Global>,
    /// Definitions of each domain by lower-cased name.
    members: FastMap<(DefId, String), Vec<DefId>>,
    /// The first entity of each name in each world, by world.
    world_entities: FastMap<DefId, FastMap<String, DefId>>,
    /// The definition of each top-level item, by the span of its name.
    item_at: FastMap<Span, DefId>,
    /// Each parameter, placeholder or automaton state that repeats a name of its own
    /// list, with the first of that name, which its uses mean.
    repeats: FastMap<DefId, DefId>,
    /// The parts of each robot by name, by robot index in the model, as each robot's
    /// check declared them.
    robot_parts: Vec<RobotParts>,
}

/// The parts of one robot by name, as its check creates them (from its URDF, then from the
/// `.ctask` block): the first joint, link, chain, group and mounted hand of each name, and
/// the configurations of each group with where each is first defined. The robot's own check
/// resolves its chains, group members, mounts and configurations here, and a task's uses
/// resolve to its robot's groups, hands and configurations here.
#[derive(Clone, Debug, Default)]
struct RobotParts {
    joints: FastMap<String, JointId>,
    links: FastMap<String, LinkId>,
    /// Each chain's position in its robot's list of chains.
    chains: FastMap<String, usize>,
    groups: FastMap<String, GroupId>,
    hands: FastMap<String, HandId>,
    configs: FastMap<GroupId, FastMap<String, Span>>,
}

/// Records `name` as `id` unless the name is taken; returns what the name denotes.
fn first_of_name<I: Copy>(map: &mut FastMap<String, I>, name: &str, id: I) -> I {
    match map.get(name) {
        Some(&first) => first,
        None => {
            map.insert(name.to_string(), id);
            id
        }
    }
}

/// The global definitions of one name.
#[derive(Clone, Debug, Default)]
struct Global {
    /// The first definition of each kind the name has, in definition order: a use
    /// resolves by a short list of preferred kinds in one step per kind, however many
    /// definitions share its name.
    defs: Vec<DefId>,
    /// The item the name denotes for the checker: the first item of that name in the
    /// order the checker declares them (imported files first), whatever its kind; a later
    /// item of the name is a duplicate and denotes nothing.
    item: Option<Item>,
    /// The world entity the name denotes for the checker: the first of that name in the
    /// order the checker lowers worlds (imported files first).
    entity: Option<Entity>,
    /// The kinds of the entities tagged with the name as their class, one bit per kind
    /// (`cover::kind_bit`); zero when the name is no class.
    class_kinds: u8,
    /// Whether some robot has a hand of the name that the checker mounted (a hand on an
    /// unknown chain or link is not).
    hand: bool,
    /// When the name is a joint group's: the configurations some robot gives the first
    /// group of the name among its groups (the one `move NAME to CONFIG` means).
    configs: FastSet<String>,
    /// Whether some robot has a group of the name that no definition here makes (one of
    /// its SRDF file's).
    described_group: bool,
}

/// A world entity as the checker resolves names to it: its definition and the definition
/// of its class.
#[derive(Clone, Copy, Debug)]
struct Entity {
    def: DefId,
    class: Option<DefId>,
}

/// A top-level item as the checker resolves names to it: its definition, the checker's
/// kind (which tells the kinds of externs apart) and its index in the model's table of that
/// kind (for externs, in `Model::externs`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Item {
    pub def: DefId,
    pub kind: super::DefKind,
    pub index: usize,
}

impl Names {
    pub fn def(&self, id: DefId) -> &Def {
        &self.defs[id.idx()]
    }

    /// The occurrences in `file`, in order.
    pub fn occurrences_in(&self, file: FileId) -> &[Occurrence] {
        let lo = self.occurrences.partition_point(|x| x.span.file < file);
        let hi = self.occurrences.partition_point(|x| x.span.file <= file);
        &self.occurrences[lo..hi]
    }

    /// The occurrence in `file` whose span contains `offset` (a cursor just after a name
    /// counts).
    pub fn occurrence_at(&self, file: FileId, offset: usize) -> Option<&Occurrence> {
        let o = offset as u32;
        let occ = self.occurrences_in(file);
        let i = occ.partition_point(|x| x.span.start <= o);
        // The candidates are the occurrences starting at or before the cursor; prefer one
        // that contains it strictly, then one that ends right at it.
        let mut best: Option<&Occurrence> = None;
        for x in occ[..i].iter().rev().take(4) {
            if x.span.start <= o && o < x.span.end {
                return Some(x);
            }
            if x.span.end == o && best.is_none() {
                best = Some(x);
            }
        }
        best
    }

    /// The occurrences whose span is exactly `span` (a binary search: they are sorted).
    fn occurrences_at(&self, span: Span) -> &[Occurrence] {
        let key = (span.file, span.start, span.end);
        let lo = self
            .occurrences
            .partition_point(|x| (x.span.file, x.span.start, x.span.end) < key);
        let hi = lo
            + self.occurrences[lo..]
                .iter()
                .take_while(|x| x.span == span)
                .count();
        &self.occurrences[lo..hi]
    }

    /// The earlier definition of its list whose name the local definition `def` repeats.
    pub(crate) fn repeats(&self, def: DefId) -> Option<DefId> {
        self.repeats.get(&def).copied()
    }

    /// The definition the name used at `span` refers to.
    pub(crate) fn use_at(&self, span: Span) -> Option<DefId> {
        self.occurrences_at(span)
            .iter()
            .find(|o| !o.is_def)
            .map(|o| o.def)
    }

    /// The definition whose name is at `span`.
    pub(crate) fn def_at(&self, span: Span) -> Option<DefId> {
        self.occurrences_at(span)
            .iter()
            .find(|o| o.is_def)
            .map(|o| o.def)
    }

    /// Every use of a definition (its own name excluded), in file and source order.
    pub fn uses_of(&self, def: DefId) -> impl Iterator<Item = &Occurrence> + '_ {
        self.occurrences
            .iter()
            .filter(move |o| o.def == def && !o.is_def)
    }

    /// The first global definition of `name` of kind `kind`.
    pub fn global(&self, name: &str, kind: DefKind) -> Option<DefId> {
        self.globals
            .get(name)?
            .defs
            .iter()
            .copied()
            .find(|d| self.defs[d.idx()].kind == kind)
    }

    /// Every global definition (for completion).
    pub fn all_globals(&self) -> impl Iterator<Item = DefId> + '_ {
        self.defs
            .iter()
            .enumerate()
            .filter(|(_, d)| !d.kind.is_local() && d.kind != DefKind::Binding)
            .map(|(i, _)| DefId::from_idx(i))
    }

    /// The definitions of a domain (predicates, types, actions, constants).
    pub fn domain_members(&self, domain: DefId) -> impl Iterator<Item = DefId> + '_ {
        self.defs
            .iter()
            .enumerate()
            .filter(move |(_, d)| d.parent == Some(domain) && !d.kind.is_local())
            .map(|(i, _)| DefId::from_idx(i))
    }

    /// The local definitions visible at `offset` of `file`, innermost scope first.
    pub fn locals_at(&self, file: FileId, offset: usize) -> Vec<DefId> {
        let o = offset as u32;
        let mut scopes: Vec<&Scope> = self
            .scopes
            .iter()
            .filter(|s| s.span.file == file && s.span.start <= o && o <= s.span.end)
            .collect();
        scopes.sort_by_key(|s| std::cmp::Reverse(s.span.start));
        scopes.iter().flat_map(|s| s.defs.iter().copied()).collect()
    }

    /// The PDDL region of `file` containing `offset`, innermost (a goal inside nothing
    /// else) first.
    pub fn pddl_region_at(&self, file: FileId, offset: usize) -> Option<PddlRegion> {
        let o = offset as u32;
        self.pddl_regions
            .iter()
            .filter(|r| r.span.file == file && r.span.start <= o && o <= r.span.end)
            .min_by_key(|r| r.span.len())
            .copied()
    }

    fn add(&mut self, def: Def, global: bool) -> DefId {
        let id = DefId::from_idx(self.defs.len());
        if global {
            let first = &mut self.globals.entry(def.name.clone()).or_default().defs;
            if !first.iter().any(|d| self.defs[d.idx()].kind == def.kind) {
                first.push(id);
            }
        }
        if let Some(p) = def.parent {
            match self.defs[p.idx()].kind {
                DefKind::Domain => self
                    .members
                    .entry((p, def.name.to_ascii_lowercase()))
                    .or_default()
                    .push(id),
                DefKind::World => {
                    let entities = self.world_entities.entry(p).or_default();
                    entities.entry(def.name.clone()).or_insert(id);
                }
                _ => {}
            }
        }
        self.defs.push(def);
        id
    }

    /// The item the top-level name `name` denotes (see [`Names::declare_item`]).
    pub(crate) fn item(&self, name: &str) -> Option<Item> {
        self.globals.get(name)?.item
    }

    /// The definition of the top-level item whose name is at `name_span`.
    pub(crate) fn item_def(&self, name_span: Span) -> Option<DefId> {
        self.item_at.get(&name_span).copied()
    }

    /// Makes `name` denote `item`, unless it already denotes an earlier item, which is
    /// returned (the new one is then a duplicate).
    pub(crate) fn declare_item(&mut self, name: &str, item: Item) -> Result<(), Item> {
        // An item's definition is global, so its name has an entry.
        let slot = match self.globals.get_mut(name) {
            Some(g) => &mut g.item,
            None => &mut self.globals.entry(name.to_string()).or_default().item,
        };
        match slot {
            Some(first) => Err(*first),
            None => {
                *slot = Some(item);
                Ok(())
            }
        }
    }

    /// Every top-level name with the item it denotes, in no particular order.
    pub(crate) fn items(&self) -> impl Iterator<Item = (&str, Item)> + '_ {
        self.globals
            .iter()
            .filter_map(|(n, g)| Some((n.as_str(), g.item?)))
    }

    /// The kind and class of the world entity `name` denotes for the checker (the first of
    /// that name in the order the checker lowers worlds, imported files first).
    pub(crate) fn entity(&self, name: &str) -> Option<(EntityKind, Option<&str>)> {
        let e = self.globals.get(name)?.entity?;
        let kind = match self.defs[e.def.idx()].kind {
            DefKind::Surface => EntityKind::Surface,
            DefKind::Obstacle => EntityKind::Obstacle,
            DefKind::Region => EntityKind::Region,
            _ => EntityKind::Object,
        };
        Some((kind, e.class.map(|c| self.defs[c.idx()].name.as_str())))
    }

    /// The first entity named `name` in the world `world`.
    pub(crate) fn world_entity(&self, world: DefId, name: &str) -> Option<DefId> {
        self.world_entities.get(&world)?.get(name).copied()
    }

    /// Records that the checker mounted a hand named `name` (defined, so it has an entry).
    pub(crate) fn declare_hand(&mut self, name: &str) {
        if let Some(g) = self.globals.get_mut(name) {
            g.hand = true;
        }
    }

    /// Records that a robot has the configuration `config` of its first group named
    /// `group` (a chain, group or base, so defined and with an entry).
    pub(crate) fn declare_config(&mut self, group: &str, config: &str) {
        if let Some(g) = self.globals.get_mut(group)
            && !g.configs.contains(config)
        {
            g.configs.insert(config.to_string());
        }
    }

    /// Whether some robot has the configuration `config` of its first group named `group`.
    pub(crate) fn is_config(&self, group: &str, config: &str) -> bool {
        self.globals
            .get(group)
            .is_some_and(|g| g.configs.contains(config))
    }

    /// Opens the table of parts of the next robot of the model, which its check fills.
    pub(crate) fn open_robot(&mut self) -> RobotId {
        self.robot_parts.push(RobotParts::default());
        RobotId::from_idx(self.robot_parts.len() - 1)
    }

    fn parts_mut(&mut self, robot: RobotId) -> &mut RobotParts {
        &mut self.robot_parts[robot.idx()]
    }

    fn parts(&self, robot: RobotId) -> Option<&RobotParts> {
        self.robot_parts.get(robot.idx())
    }

    /// Declares a joint of `robot`; returns the joint the name denotes (the first of it).
    pub(crate) fn declare_joint(&mut self, robot: RobotId, name: &str, id: JointId) -> JointId {
        first_of_name(&mut self.parts_mut(robot).joints, name, id)
    }

    /// Declares a link of `robot`; returns the link the name denotes (the first of it).
    pub(crate) fn declare_link(&mut self, robot: RobotId, name: &str, id: LinkId) -> LinkId {
        first_of_name(&mut self.parts_mut(robot).links, name, id)
    }

    /// Declares the chain at position `i` of `robot`'s chains.
    pub(crate) fn declare_chain(&mut self, robot: RobotId, name: &str, i: usize) -> usize {
        first_of_name(&mut self.parts_mut(robot).chains, name, i)
    }

    /// Declares a group of `robot`; returns the group the name denotes (the first of it).
    pub(crate) fn declare_group(&mut self, robot: RobotId, name: &str, id: GroupId) -> GroupId {
        first_of_name(&mut self.parts_mut(robot).groups, name, id)
    }

    /// Declares a mounted hand of `robot`; returns the hand the name denotes.
    pub(crate) fn declare_robot_hand(&mut self, robot: RobotId, name: &str, id: HandId) -> HandId {
        first_of_name(&mut self.parts_mut(robot).hands, name, id)
    }

    /// Declares the configuration `name` of `robot`'s group `group`, defined at `span`;
    /// returns where the configuration of that name is first defined.
    pub(crate) fn declare_robot_config(
        &mut self,
        robot: RobotId,
        group: GroupId,
        name: &str,
        span: Span,
    ) -> Span {
        let configs = self.parts_mut(robot).configs.entry(group).or_default();
        first_of_name(configs, name, span)
    }

    /// The joint `name` of the robot `robot`.
    pub(crate) fn robot_joint(&self, robot: RobotId, name: &str) -> Option<JointId> {
        self.parts(robot)?.joints.get(name).copied()
    }

    /// The link `name` of the robot `robot`.
    pub(crate) fn robot_link(&self, robot: RobotId, name: &str) -> Option<LinkId> {
        self.parts(robot)?.links.get(name).copied()
    }

    /// The position of the chain `name` among the robot `robot`'s chains.
    pub(crate) fn robot_chain(&self, robot: RobotId, name: &str) -> Option<usize> {
        self.parts(robot)?.chains.get(name).copied()
    }

    /// The hand `name` of the robot `robot`.
    pub(crate) fn robot_hand(&self, robot: RobotId, name: &str) -> Option<HandId> {
        self.parts(robot)?.hands.get(name).copied()
    }

    /// Where the configuration `name` of the robot's group `group` is first defined.
    pub(crate) fn robot_config(&self, robot: RobotId, group: GroupId, name: &str) -> Option<Span> {
        self.parts(robot)?.configs.get(&group)?.get(name).copied()
    }

    /// The group `name` of the robot `robot` (the first group of that name).
    pub(crate) fn robot_group(&self, robot: RobotId, name: &str) -> Option<GroupId> {
        self.parts(robot)?.groups.get(name).copied()
    }

    /// Whether the robot `robot` has a mounted hand `name`.
    pub(crate) fn robot_has_hand(&self, robot: RobotId, name: &str) -> bool {
        self.robot_hand(robot, name).is_some()
    }

    /// Whether the group `group` of the robot `robot` has the configuration `name`.
    pub(crate) fn robot_has_config(&self, robot: RobotId, group: GroupId, name: &str) -> bool {
        self.robot_config(robot, group, name).is_some()
    }

    /// Whether some robot has a hand `name` that the checker mounted.
    pub(crate) fn is_hand(&self, name: &str) -> bool {
        self.globals.get(name).is_some_and(|g| g.hand)
    }

    /// Every name of a mounted hand of any robot, in no particular order (for "did you
    /// mean").
    pub(crate) fn hand_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.globals
            .iter()
            .filter(|(_, g)| g.hand)
            .map(|(n, _)| n.as_str())
    }

    /// Whether some robot has a joint group `name` (a chain, a group or its base).
    pub(crate) fn is_group(&self, name: &str) -> bool {
        self.globals.get(name).is_some_and(|g| self.names_group(g))
    }

    /// Whether a global name is a joint group: described by an SRDF file or defined as one.
    fn names_group(&self, g: &Global) -> bool {
        g.described_group
            || g.defs
                .iter()
                .any(|d| GROUP_KINDS.contains(&self.defs[d.idx()].kind))
    }

    /// Records a joint group a robot's SRDF file describes, which has no definition here.
    pub(crate) fn declare_described_group(&mut self, name: &str) {
        self.globals
            .entry(name.to_string())
            .or_default()
            .described_group = true;
    }

    /// Every name of a joint group of any robot, in no particular order (for "did you
    /// mean").
    pub(crate) fn group_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.globals
            .iter()
            .filter(|(_, g)| self.names_group(g))
            .map(|(n, _)| n.as_str())
    }

    /// The kinds of the entities of any world tagged with the class `name`, one bit per
    /// kind; `None` when no entity is.
    pub(crate) fn class_kinds(&self, name: &str) -> Option<u8> {
        Some(self.globals.get(name)?.class_kinds).filter(|&m| m != 0)
    }

    /// Every name of a world entity, in no particular order (for "did you mean").
    pub(crate) fn entity_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.globals
            .iter()
            .filter(|(_, g)| g.entity.is_some())
            .map(|(n, _)| n.as_str())
    }

    /// Every class name, in no particular order (for "did you mean").
    pub(crate) fn class_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.globals
            .iter()
            .filter(|(_, g)| g.class_kinds != 0)
            .map(|(n, _)| n.as_str())
    }

    fn member(&self, domain: DefId, name: &str, kind: DefKind) -> Option<DefId> {
        self.members
            .get(&(domain, name.to_ascii_lowercase()))?
            .iter()
            .copied()
            .find(|d| self.defs[d.idx()].kind == kind)
    }
}

/// The PDDL of one domain item: its `.ctask` definition and the PDDL trees read for it
/// (none when its text could not be read).
#[derive(Clone, Copy, Debug)]
pub(crate) struct DomainTrees<'a> {
    pub item: &'a ast::Domain,
    pub domain: Option<&'a pddl::Domain>,
    pub problems: &'a [pddl::Problem],
}

/// Starts the table of a check with the definitions of its `.ctask` items and what they
/// contain (robot parts, entities, classes): `modules` are its syntax trees, the checked
/// file first. The checker declares its items in it ([`Names::declare_item`]) and asks it
/// what a top-level name denotes; [`resolve`] completes it once the check has read the PDDL.
pub(crate) fn define<'a>(sources: &'a SourceMap, modules: &'a [(FileId, ast::Module)]) -> Names {
    let mut b = Builder::new(sources, Names::default());
    // Definitions first, so that a use before its definition still resolves.
    for (_, m) in modules {
        for item in &m.items {
            b.define_item(item);
        }
    }
    b.ix
}

/// Completes the table [`define`] started: `domains` are the PDDL of each domain item,
/// `file_links` the strings of the checked file naming files, as far as the check resolved
/// them; adds the PDDL definitions and every use.
pub(crate) fn resolve<'a>(
    names: Names,
    sources: &'a SourceMap,
    modules: &'a [(FileId, ast::Module)],
    domains: &[DomainTrees<'a>],
    file_links: Vec<FileLink>,
) -> Names {
    let root = modules.first().map_or(FileId(0), |(f, _)| *f);
    let mut b = Builder::new(sources, names);
    b.ix.file_links = file_links;
    for d in domains {
        b.define_pddl(d);
    }
    for (f, m) in modules {
        b.in_root = *f == root;
        for item in &m.items {
            b.refs_item(item);
        }
    }
    for d in domains {
        b.refs_pddl(d);
    }
    b.ix.occurrences
        .sort_by_key(|o| (o.span.file, o.span.start, o.span.end));
    b.ix.occurrences
        .dedup_by(|a, b| a.span == b.span && a.def == b.def);
    b.ix
}

/// Collapses whitespace runs and clips, for one-line signatures.
fn one_line(s: &str) -> String {
    const MAX: usize = 160;
    let mut out = String::new();
    for w in s.split_whitespace() {
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(w);
        if out.len() > MAX {
            let mut cut = MAX;
            while !out.is_char_boundary(cut) {
                cut -= 1;
            }
            out.truncate(cut);
            out.push('…');
            break;
        }
    }
    out
}

struct Builder<'a> {
    sources: &'a SourceMap,
    ix: Names,
    /// The local definitions of each open scope, innermost last.
    scope_defs: Vec<Vec<DefId>>,
    /// The open local definitions of each name, the innermost (the latest) last.
    locals: FastMap<&'a str, Vec<DefId>>,
    /// Whether the item being read is in the checked file (only its bindings annotate the
    /// PDDL names they bind).
    in_root: bool,
}

/// Kinds a name in a value position may mean, in order of preference.
const VALUE_KINDS: &[DefKind] = &[
    DefKind::Object,
    DefKind::Surface,
    DefKind::Region,
    DefKind::Obstacle,
    DefKind::Class,
    DefKind::Config,
    DefKind::Hand,
    DefKind::Chain,
    DefKind::Group,
    DefKind::Base,
    DefKind::Joint,
    DefKind::Robot,
    DefKind::World,
];
const GROUP_KINDS: &[DefKind] = &[DefKind::Chain, DefKind::Group, DefKind::Base];
const ENTITY_KINDS: &[DefKind] = &[
    DefKind::Object,
    DefKind::Surface,
    DefKind::Region,
    DefKind::Obstacle,
];

impl<'a> Builder<'a> {
    /// A builder adding to the table `ix`, outside any scope.
    fn new(sources: &'a SourceMap, ix: Names) -> Self {
        Builder {
            sources,
            ix,
            scope_defs: Vec::new(),
            locals: FastMap::default(),
            in_root: false,
        }
    }

    fn text(&self, s: Span) -> &'a str {
        let t = &self.sources.get(s.file).text;
        t.get(s.range()).unwrap_or("")
    }

    fn kind(&self, d: DefId) -> DefKind {
        self.ix.defs[d.idx()].kind
    }

    /// Defines the entity `e` of `world`, and its class at the first entity tagged with it.
    fn define_entity(&mut self, e: &ast::EntityDef, sig: String, world: DefId) {
        let name = e.name.text.as_str();
        let def = self.def(
            name,
            DefKind::entity(e.kind),
            e.name.span,
            e.span,
            sig,
            Some(world),
        );
        let class = e.class.as_ref().map(|c| {
            let d = match self.ix.global(&c.text, DefKind::Class) {
                Some(d) => d,
                None => {
                    let sig = format!("class {} (entities tagged `as {}`)", c.text, c.text);
                    self.def(&c.text, DefKind::Class, c.span, c.span, sig, None)
                }
            };
            // A definition just made global has an entry.
            if let Some(g) = self.ix.globals.get_mut(c.text.as_str()) {
                g.class_kinds |= super::cover::kind_bit(e.kind);
            }
            d
        });
        // The checker lowers the worlds of imported files first, and the modules come here
        // the checked file first: an entity in another file than the one the name denotes
        // so far comes earlier in the checker's order, and one in the same file later.
        let defs = &self.ix.defs;
        if let Some(g) = self.ix.globals.get_mut(name)
            && g.entity
                .is_none_or(|s| defs[s.def.idx()].name_span.file != e.name.span.file)
        {
            g.entity = Some(Entity { def, class });
        }
    }

    fn def(
        &mut self,
        name: &str,
        kind: DefKind,
        name_span: Span,
        span: Span,
        signature: String,
        parent: Option<DefId>,
    ) -> DefId {
        let global = !kind.is_local() && kind != DefKind::Binding;
        let id = self.ix.add(
            Def {
                name: name.to_string(),
                kind,
                name_span,
                span,
                signature,
                parent,
                binding: None,
                arity: None,
            },
            global,
        );
        self.occ(name_span, id, true);
        if matches!(
            kind,
            DefKind::Robot
                | DefKind::World
                | DefKind::Domain
                | DefKind::Action
                | DefKind::Task
                | DefKind::Predicate
                | DefKind::Fact
                | DefKind::Extern
        ) {
            self.ix.item_at.insert(name_span, id);
        }
        id
    }

    fn occ(&mut self, span: Span, def: DefId, is_def: bool) {
        self.ix.occurrences.push(Occurrence { span, def, is_def });
    }

    fn local(&mut self, name: &'a str, kind: DefKind, span: Span, signature: String) -> DefId {
        let id = self.def(name, kind, span, span, signature, None);
        if let Some(s) = self.scope_defs.last_mut() {
            let open = self.locals.entry(name).or_default();
            // A parameter, placeholder or state written twice in one list means its first
            // declaration, as the checker lowers it (the second is reported). A scope's
            // definitions come one after another, so an open one of at least the scope's
            // first index is of this scope.
            let repeated = open
                .last()
                .zip(s.first())
                .filter(|(last, first)| {
                    matches!(kind, DefKind::Param | DefKind::Placeholder | DefKind::State)
                        && last.idx() >= first.idx()
                })
                .map(|(last, _)| *last);
            s.push(id);
            match repeated {
                Some(first) => {
                    self.ix.repeats.insert(id, first);
                }
                None => open.push(id),
            }
        }
        id
    }

    fn push_scope(&mut self) {
        self.scope_defs.push(Vec::new());
    }

    fn pop_scope(&mut self, span: Span) {
        let defs = self.scope_defs.pop().unwrap_or_default();
        if self.scope_defs.is_empty() {
            // Past an item's outermost scope no local name is visible.
            self.locals.clear();
        } else {
            // The scope's names were pushed last, so each is the last of its name's list
            // (unless it repeated a name of the scope, and was not pushed).
            for d in &defs {
                let name = self.ix.defs[d.idx()].name.as_str();
                if let Some(v) = self.locals.get_mut(name)
                    && v.last() == Some(d)
                {
                    v.pop();
                }
            }
        }
        if !defs.is_empty() {
            self.ix.scopes.push(Scope { span, defs });
        }
    }

    fn lookup_local(&self, name: &str) -> Option<DefId> {
        self.locals.get(name)?.last().copied()
    }

    /// Resolves a name in a value position: local names first (an automaton state is not
    /// a value, so a parameter of its name is still seen), then globals of the preferred
    /// kinds in order, then any global of that name.
    fn resolve(&self, name: &str, prefer: &[DefKind]) -> Option<DefId> {
        let local = self.locals.get(name).and_then(|v| {
            v.iter()
                .rev()
                .copied()
                .find(|d| self.kind(*d) != DefKind::State)
        });
        if let Some(d) = local {
            return Some(d);
        }
        // The first definition of a name is the first of its kind. One hash lookup: a
        // generated body may use one name a million times.
        let defs = &self.ix.globals.get(name)?.defs;
        self.first_of(defs, prefer)
            .or_else(|| defs.first().copied())
    }

    /// The first of `defs` of the first of `kinds` that has one.
    fn first_of(&self, defs: &[DefId], kinds: &[DefKind]) -> Option<DefId> {
        kinds
            .iter()
            .find_map(|k| defs.iter().copied().find(|d| self.kind(*d) == *k))
    }

    fn use_name(&mut self, id: &'a ast::Ident, prefer: &[DefKind]) -> Option<DefId> {
        let d = self.resolve(&id.text, prefer)?;
        self.occ(id.span, d, false);
        Some(d)
    }

    /// A name that must be of one of these kinds (no fallback to other kinds).
    fn use_strict(&mut self, id: &'a ast::Ident, kinds: &[DefKind]) -> Option<DefId> {
        let d = self
            .lookup_local(&id.text)
            .filter(|d| kinds.contains(&self.kind(*d)))
            .or_else(|| self.first_of(&self.ix.globals.get(id.text.as_str())?.defs, kinds))?;
        self.occ(id.span, d, false);
        Some(d)
    }

    fn domain_of(&self, name: &str) -> Option<DefId> {
        self.ix.global(name, DefKind::Domain)
    }

    // ----- definitions -----

    /// A definition named by `name`, spanning `span`.
    fn def_ident(
        &mut self,
        name: &ast::Ident,
        kind: DefKind,
        span: Span,
        sig: String,
        parent: Option<DefId>,
    ) -> DefId {
        self.def(&name.text, kind, name.span, span, sig, parent)
    }

    /// A definition of a PDDL domain or problem, named by `name`.
    fn def_pddl(
        &mut self,
        name: &pddl::Name,
        kind: DefKind,
        span: Span,
        sig: String,
        domain: DefId,
    ) -> DefId {
        self.def(&name.text, kind, name.span, span, sig, Some(domain))
    }

    fn define_item(&mut self, item: &'a ast::Item) {
        match &item.kind {
            ItemKind::Import(_) => {}
            ItemKind::Robot(r) => {
                let head = match &r.urdf {
                    Some(u) => format!("robot {} = urdf {:?}", r.name.text, u.value),
                    None => format!("robot {}", r.name.text),
                };
                let robot = self.def_ident(&r.name, DefKind::Robot, item.span, head, None);
                for p in &r.parts {
                    self.define_robot_part(robot, p);
                }
            }
            ItemKind::World(w) => {
                let sig = match &w.kind {
                    ast::WorldKind::Gates(..) => format!("world {} = gate_traversal", w.name.text),
                    ast::WorldKind::Scene(_) => format!("world {}", w.name.text),
                };
                let world = self.def_ident(&w.name, DefKind::World, item.span, sig, None);
                if let ast::WorldKind::Scene(parts) = &w.kind {
                    for p in parts {
                        if let ast::WorldPart::Entity(e) = p {
                            let sig = one_line(self.text(e.span));
                            self.define_entity(e, sig, world);
                        }
                    }
                }
            }
            ItemKind::Domain(d) => {
                let sig = match &d.source {
                    ast::DomainSource::Inline(_) => {
                        format!("domain {} = pddl {{ … }}", d.name.text)
                    }
                    ast::DomainSource::File(f) => {
                        format!("domain {} = pddl file {:?}", d.name.text, f.value)
                    }
                };
                self.def_ident(&d.name, DefKind::Domain, item.span, sig, None);
            }
            ItemKind::Bind(b) => {
                let sig = format!("bind {}", b.domain.text);
                self.def_ident(&b.domain, DefKind::Binding, item.span, sig, None);
            }
            ItemKind::Predicate(p) => {
                let sig = format!("predicate {}({})", p.name.text, params_sig(&p.params));
                self.def_ident(&p.name, DefKind::Predicate, item.span, sig, None);
            }
            ItemKind::Fact(f) => {
                let sig = format!("fact {}({})", f.name.text, params_sig(&f.params));
                self.def_ident(&f.name, DefKind::Fact, item.span, sig, None);
            }
            ItemKind::Extern(e) => {
                let sig = match e.kind {
                    ast::ExternKind::Planner => format!("extern planner {}", e.name.text),
                    k => format!(
                        "extern {} {}({})",
                        k.as_str(),
                        e.name.text,
                        params_sig(&e.params)
                    ),
                };
                self.def_ident(&e.name, DefKind::Extern, item.span, sig, None);
            }
            ItemKind::Action(a) => {
                let sig = format!("action {}({})", a.name.text, params_sig(&a.params));
                self.def_ident(&a.name, DefKind::Action, item.span, sig, None);
            }
            ItemKind::Task(t) => {
                let sig = format!("task {} in {}", t.name.text, t.world.text);
                self.def_ident(&t.name, DefKind::Task, item.span, sig, None);
            }
        }
    }

    fn define_robot_part(&mut self, robot: DefId, p: &'a ast::RobotPart) {
        match p {
            ast::RobotPart::Base(_, span) => {
                // `base` is the keyword that starts the part; it is also the group's name.
                let name_span = Span::new(span.file, span.start as usize, span.start as usize + 4);
                let sig = one_line(self.text(*span));
                self.def("base", DefKind::Base, name_span, *span, sig, Some(robot));
            }
            ast::RobotPart::Chain(c) => {
                let sig = format!(
                    "chain {} from {} ({} joints)",
                    c.name.text,
                    c.from.text,
                    c.joints.len()
                );
                let chain = self.def_ident(&c.name, DefKind::Chain, c.span, sig, Some(robot));
                for j in &c.joints {
                    let sig = one_line(self.text(j.span));
                    self.def_ident(&j.name, DefKind::Joint, j.span, sig, Some(chain));
                }
            }
            ast::RobotPart::Hand(h) => {
                let sig = one_line(self.text(h.span));
                self.def_ident(&h.name, DefKind::Hand, h.span, sig, Some(robot));
            }
            ast::RobotPart::Group(name, _, span) => {
                let sig = one_line(self.text(*span));
                self.def_ident(name, DefKind::Group, *span, sig, Some(robot));
            }
            ast::RobotPart::Config(c) => {
                let sig = one_line(self.text(c.span));
                self.def_ident(&c.name, DefKind::Config, c.span, sig, Some(robot));
            }
            ast::RobotPart::Collision(_) => {}
        }
    }

    fn define_pddl(&mut self, d: &DomainTrees<'a>) {
        let Some(&domain) = self.ix.item_at.get(&d.item.name.span) else {
            return;
        };
        if let Some(dom) = d.domain {
            for t in &dom.types {
                let sig = format!("(:types {})", typed_sig(t));
                self.def_pddl(&t.name, DefKind::PddlType, t.name.span, sig, domain);
            }
            for c in &dom.constants {
                let sig = format!("(:constants {})", typed_sig(c));
                self.def_pddl(&c.name, DefKind::PddlConstant, c.name.span, sig, domain);
            }
            for p in &dom.predicates {
                let sig = one_line(self.text(p.span));
                let id = self.def_pddl(&p.name, DefKind::PddlPredicate, p.span, sig, domain);
                self.ix.defs[id.idx()].arity = Some(p.params.len());
            }
            for a in &dom.actions {
                let params: Vec<String> = a.params.iter().map(typed_sig).collect();
                let sig = format!(
                    "(:action {} :parameters ({}))",
                    a.name.text,
                    params.join(" ")
                );
                let id = self.def_pddl(&a.name, DefKind::PddlAction, a.span, sig, domain);
                self.ix.defs[id.idx()].arity = Some(a.params.len());
            }
        }
        for p in d.problems {
            for o in &p.objects {
                let sig = format!("(:objects {})", typed_sig(o));
                self.def_pddl(&o.name, DefKind::PddlObject, o.name.span, sig, domain);
            }
        }
    }

    // ----- references: PDDL -----

    fn refs_pddl(&mut self, d: &DomainTrees<'a>) {
        let Some(&domain) = self.ix.item_at.get(&d.item.name.span) else {
            return;
        };
        if let ast::DomainSource::Inline(span) = d.item.source {
            self.ix.pddl_regions.push(PddlRegion {
                span,
                domain: Some(domain),
            });
        }
        if let Some(dom) = d.domain {
            for t in &dom.types {
                self.pddl_type_refs(domain, &t.ty);
            }
            for c in &dom.constants {
                self.pddl_type_refs(domain, &c.ty);
            }
            for p in &dom.predicates {
                self.push_scope();
                self.pddl_params(domain, &p.params);
                self.pop_scope(p.span);
            }
            for a in &dom.actions {
                self.push_scope();
                self.pddl_params(domain, &a.params);
                if let Some(g) = &a.precondition {
                    self.pddl_gd(domain, g);
                }
                if let Some(e) = &a.effect {
                    self.pddl_eff(domain, e);
                }
                self.pop_scope(a.span);
            }
        }
        for p in d.problems {
            for o in &p.objects {
                self.pddl_type_refs(domain, &o.ty);
            }
            for a in &p.init {
                self.pddl_atom(domain, a);
            }
            if let Some(g) = &p.goal {
                self.pddl_gd(domain, g);
            }
        }
    }

    fn pddl_type_refs(&mut self, domain: DefId, ty: &'a pddl::TypeSpec) {
        let names: &'a [pddl::Name] = match ty {
            pddl::TypeSpec::Implicit => &[],
            pddl::TypeSpec::Name(n) => std::slice::from_ref(n),
            pddl::TypeSpec::Either(ns, _) => ns,
        };
        for n in names {
            if let Some(t) = self.ix.member(domain, &n.text, DefKind::PddlType) {
                self.occ(n.span, t, false);
            }
        }
    }

    fn pddl_params(&mut self, domain: DefId, params: &'a [pddl::Typed]) {
        for p in params {
            self.pddl_type_refs(domain, &p.ty);
            let sig = typed_sig(p);
            self.local(&p.name.text, DefKind::PddlVariable, p.name.span, sig);
        }
    }

    fn pddl_term(&mut self, domain: DefId, t: &'a pddl::Term) {
        match t {
            pddl::Term::Var(n) => {
                if let Some(d) = self.lookup_local(&n.text) {
                    self.occ(n.span, d, false);
                }
            }
            pddl::Term::Name(n) => {
                let d = self
                    .ix
                    .member(domain, &n.text, DefKind::PddlConstant)
                    .or_else(|| self.ix.member(domain, &n.text, DefKind::PddlObject))
                    .or_else(|| {
                        // A goal inside a `.ctask` task names world entities as written.
                        let src = self.text(n.span).to_string();
                        self.resolve(&src, ENTITY_KINDS)
                            .filter(|d| ENTITY_KINDS.contains(&self.ix.defs[d.idx()].kind))
                    });
                if let Some(d) = d {
                    self.occ(n.span, d, false);
                }
            }
        }
    }

    fn pddl_atom(&mut self, domain: DefId, a: &'a pddl::AtomAst) {
        if let Some(p) = self.ix.member(domain, &a.pred.text, DefKind::PddlPredicate) {
            self.occ(a.pred.span, p, false);
        }
        for t in &a.args {
            self.pddl_term(domain, t);
        }
    }

    fn pddl_gd(&mut self, domain: DefId, g: &'a pddl::Gd) {
        match &g.kind {
            pddl::GdKind::Atom(a) => self.pddl_atom(domain, a),
            pddl::GdKind::Equals(a, b) => {
                self.pddl_term(domain, a);
                self.pddl_term(domain, b);
            }
            pddl::GdKind::And(gs) | pddl::GdKind::Or(gs) => {
                for g in gs {
                    self.pddl_gd(domain, g);
                }
            }
            pddl::GdKind::Not(g) => self.pddl_gd(domain, g),
            pddl::GdKind::Imply(a, b) => {
                self.pddl_gd(domain, a);
                self.pddl_gd(domain, b);
            }
            pddl::GdKind::Exists(vs, g) | pddl::GdKind::Forall(vs, g) => {
                self.push_scope();
                self.pddl_params(domain, vs);
                self.pddl_gd(domain, g);
                self.pop_scope(g.span);
            }
            pddl::GdKind::Error => {}
        }
    }

    fn pddl_eff(&mut self, domain: DefId, e: &'a pddl::Eff) {
        match &e.kind {
            pddl::EffKind::And(es) => {
                for e in es {
                    self.pddl_eff(domain, e);
                }
            }
            pddl::EffKind::Add(a) | pddl::EffKind::Delete(a) => self.pddl_atom(domain, a),
            pddl::EffKind::Forall(vs, e) => {
                self.push_scope();
                self.pddl_params(domain, vs);
                self.pddl_eff(domain, e);
                self.pop_scope(e.span);
            }
            pddl::EffKind::When(g, e) => {
                self.pddl_gd(domain, g);
                self.pddl_eff(domain, e);
            }
            // Function terms are not in the table of names.
            pddl::EffKind::Increase(..) | pddl::EffKind::Error => {}
        }
    }

    // ----- references: .ctask -----

    fn refs_item(&mut self, item: &'a ast::Item) {
        match &item.kind {
            ItemKind::Import(_) => {}
            ItemKind::Robot(r) => {
                for p in &r.parts {
                    match p {
                        ast::RobotPart::Base(fields, _) => self.fields(fields),
                        ast::RobotPart::Chain(c) => {
                            self.use_strict(
                                &c.from,
                                &[DefKind::Chain, DefKind::Joint, DefKind::Base],
                            );
                        }
                        ast::RobotPart::Hand(h) => {
                            self.use_strict(
                                &h.on,
                                &[DefKind::Chain, DefKind::Group, DefKind::Joint],
                            );
                            for f in h.fingers.iter().flat_map(|(f, _)| f) {
                                self.use_strict(f, &[DefKind::Joint]);
                            }
                        }
                        ast::RobotPart::Group(_, members, _) => {
                            for m in members {
                                self.use_strict(m, &[DefKind::Joint]);
                            }
                        }
                        ast::RobotPart::Config(c) => {
                            self.use_strict(&c.group, GROUP_KINDS);
                        }
                        ast::RobotPart::Collision(_) => {}
                    }
                }
            }
            ItemKind::World(w) => match &w.kind {
                ast::WorldKind::Gates(fields, _) => self.fields(fields),
                ast::WorldKind::Scene(parts) => {
                    for p in parts {
                        match p {
                            ast::WorldPart::Robot(r, _, config, _) => {
                                self.use_strict(r, &[DefKind::Robot]);
                                if let Some(c) = config {
                                    self.use_strict(c, &[DefKind::Config]);
                                }
                            }
                            ast::WorldPart::NoFloor(_) => {}
                            ast::WorldPart::Entity(e) => {
                                self.shape(&e.shape);
                                if let ast::Placement::On(s, _) = &e.placement {
                                    self.use_strict(
                                        s,
                                        &[DefKind::Surface, DefKind::Object, DefKind::Region],
                                    );
                                }
                                if let Some(c) = &e.class {
                                    self.use_strict(c, &[DefKind::Class]);
                                }
                            }
                        }
                    }
                }
            },
            ItemKind::Domain(_) => {}
            ItemKind::Bind(b) => self.bind(b),
            ItemKind::Predicate(p) => {
                self.push_scope();
                self.params(&p.params);
                self.cond(&p.body);
                self.pop_scope(item.span);
            }
            ItemKind::Fact(f) => {
                self.push_scope();
                self.params(&f.params);
                self.pop_scope(item.span);
            }
            ItemKind::Extern(e) => {
                self.push_scope();
                self.params(&e.params);
                self.pop_scope(item.span);
            }
            ItemKind::Action(a) => {
                self.push_scope();
                self.params(&a.params);
                self.expr(&a.body);
                self.pop_scope(item.span);
            }
            ItemKind::Task(t) => {
                self.use_strict(&t.world, &[DefKind::World]);
                self.expr(&t.body);
                if let Some(g) = &t.goal {
                    self.cond(g);
                }
            }
        }
    }

    fn bind(&mut self, b: &'a ast::Bind) {
        let domain = self.domain_of(&b.domain.text);
        if let Some(d) = domain {
            self.occ(b.domain.span, d, false);
        }
        for t in &b.types {
            if let Some(d) = domain
                && let Some(ty) = self.ix.member(d, &t.pddl_type.text, DefKind::PddlType)
            {
                self.occ(t.pddl_type.span, ty, false);
            }
            for s in &t.selectors {
                match s {
                    ast::Selector::Name(n) => {
                        self.use_strict(
                            n,
                            &[
                                DefKind::Class,
                                DefKind::Object,
                                DefKind::Surface,
                                DefKind::Region,
                                DefKind::Obstacle,
                            ],
                        );
                    }
                    ast::Selector::Set(ns, _) => {
                        for n in ns {
                            self.use_strict(n, ENTITY_KINDS);
                        }
                    }
                }
            }
        }
        for p in &b.predicates {
            let kind = DefKind::PddlPredicate;
            self.enter_binding(domain, kind, &p.name, &p.params, p.span);
            self.cond(&p.body);
            self.pop_scope(p.span);
        }
        for a in &b.actions {
            self.enter_binding(domain, DefKind::PddlAction, &a.name, &a.params, a.span);
            self.expr(&a.body);
            if let Some(c) = &a.cost {
                self.cost(c);
            }
            self.pop_scope(a.span);
        }
    }

    /// Enters the binding at `span` of the member `name` of kind `kind` of `domain`: records
    /// the use of the member and, in the root file, the binding's text on it, and opens a
    /// scope with the placeholders `params`.
    fn enter_binding(
        &mut self,
        domain: Option<DefId>,
        kind: DefKind,
        name: &'a ast::Ident,
        params: &'a [ast::Ident],
        span: Span,
    ) {
        if let Some(t) = domain.and_then(|d| self.ix.member(d, &name.text, kind)) {
            self.occ(name.span, t, false);
            if self.in_root {
                let text = one_line(self.text(span));
                self.ix.defs[t.idx()].binding = Some(text);
            }
        }
        self.push_scope();
        for (i, x) in params.iter().enumerate() {
            let sig = format!("{} (argument {} of {})", x.text, i + 1, name.text);
            self.local(&x.text, DefKind::Placeholder, x.span, sig);
        }
    }

    /// The placeholders an action binding's cost measures.
    fn cost(&mut self, c: &'a ast::CostExpr) {
        match c {
            ast::CostExpr::Number(_) => {}
            ast::CostExpr::Name(n) => {
                self.use_strict(n, &[DefKind::Placeholder]);
            }
            ast::CostExpr::Call { args, .. } => args.iter().for_each(|a| self.cost(a)),
            ast::CostExpr::Binary { lhs, rhs, .. } => {
                self.cost(lhs);
                self.cost(rhs);
            }
        }
    }

    fn params(&mut self, params: &'a [ast::Param]) {
        for p in params {
            let types: Vec<&str> = p.types.iter().map(|t| t.text.as_str()).collect();
            let sig = format!("{}: {}", p.name.text, types.join(" | "));
            self.local(&p.name.text, DefKind::Param, p.name.span, sig);
            for t in &p.types {
                self.use_strict(t, &[DefKind::Class]);
            }
        }
    }

    fn fields(&mut self, fields: &'a [ast::Field]) {
        for f in fields {
            self.value(&f.value);
        }
    }

    fn shape(&mut self, s: &'a ast::Shape) {
        for a in &s.args {
            self.value(&a.value);
        }
    }

    fn args(&mut self, args: &'a [ast::Arg]) {
        for a in args {
            self.value(&a.value);
        }
    }

    fn value(&mut self, v: &'a ast::Value) {
        match v {
            ast::Value::Path(p) => {
                self.use_name(p.head(), VALUE_KINDS);
            }
            ast::Value::Any(a, span) => {
                self.use_name(&a.kind, &[DefKind::Class]);
                if let Some(f) = &a.filter {
                    // In the filter the kind's name stands for the entity chosen.
                    self.push_scope();
                    let sig = format!("{}: {}", a.kind.text, a.kind.text);
                    self.local(&a.kind.text, DefKind::Param, a.kind.span, sig);
                    self.cond(f);
                    self.pop_scope(*span);
                }
            }
            ast::Value::Shape(s) => self.shape(s),
            _ => {}
        }
    }

    fn opts(&mut self, o: &'a ast::Opts) {
        if let Some(v) = &o.via {
            self.use_strict(v, &[DefKind::Extern]);
        }
    }

    fn call(&mut self, c: &'a ast::Call, prefer: &[DefKind]) {
        self.use_strict(&c.name, prefer);
        self.args(&c.args);
    }

    fn expr(&mut self, e: &'a ast::Expr) {
        match &e.kind {
            ExprKind::Sequence(es) | ExprKind::Parallel(es) | ExprKind::Checkpoint(es) => {
                for e in es {
                    self.expr(e);
                }
            }
            ExprKind::Repeat(c, es) => {
                self.cond(c);
                for e in es {
                    self.expr(e);
                }
            }
            ExprKind::Move(m) => {
                self.use_strict(&m.group, GROUP_KINDS);
                if let ast::MoveTarget::Named(c) = &m.target {
                    self.use_strict(c, &[DefKind::Config]);
                }
                self.opts(&m.opts);
            }
            ExprKind::Pose(p) => {
                self.use_strict(&p.group, GROUP_KINDS);
                if let Some(f) = &p.frame {
                    self.use_name(f.head(), VALUE_KINDS);
                }
                self.opts(&p.opts);
            }
            ExprKind::Poses(g, c, o) => {
                self.use_strict(g, GROUP_KINDS);
                self.call(c, &[DefKind::Extern]);
                self.opts(o);
            }
            ExprKind::Tsr(g, fields, o) => {
                self.use_strict(g, GROUP_KINDS);
                self.fields(fields);
                self.opts(o);
            }
            ExprKind::Hand(h, _) => {
                if let Some(h) = h {
                    self.use_strict(h, &[DefKind::Hand]);
                }
            }
            ExprKind::Relative(r) => {
                self.use_strict(&r.group, GROUP_KINDS);
            }
            ExprKind::Attach(o, h) => {
                self.use_name(o.head(), VALUE_KINDS);
                self.use_strict(h, &[DefKind::Hand]);
            }
            ExprKind::Detach(o, onto) => {
                self.use_name(o.head(), VALUE_KINDS);
                if let Some(s) = onto {
                    self.use_name(s.head(), VALUE_KINDS);
                }
            }
            ExprKind::Set(_, c) => self.call(c, &[DefKind::Fact]),
            ExprKind::Plan(d, goal) => {
                let domain = self.use_strict(d, &[DefKind::Domain]);
                self.ix.pddl_regions.push(PddlRegion {
                    span: goal.span,
                    domain,
                });
                if let Some(d) = domain {
                    self.pddl_gd(d, &goal.gd);
                }
            }
            ExprKind::Automaton(a) => {
                self.push_scope();
                for s in &a.states {
                    let sig = format!("state {} ({} branches)", s.name.text, s.branches.len());
                    self.local(&s.name.text, DefKind::State, s.name.span, sig);
                }
                // A name only accepted is a state without actions, defined where it is
                // first accepted.
                for n in &a.accepts {
                    let first = self.scope_defs.last().and_then(|s| s.first().copied());
                    let open = self.lookup_local(&n.text).filter(|d| {
                        self.kind(*d) == DefKind::State && first.is_some_and(|f| d.idx() >= f.idx())
                    });
                    if open.is_none() {
                        let sig = format!("state {} (accepting)", n.text);
                        self.local(&n.text, DefKind::State, n.span, sig);
                    }
                }
                for n in a.starts.iter().chain(&a.accepts) {
                    self.use_strict(n, &[DefKind::State]);
                }
                for s in &a.states {
                    for b in &s.branches {
                        self.expr(&b.action);
                        for t in &b.transitions {
                            self.use_strict(&t.target, &[DefKind::State]);
                            if let Some(g) = &t.guard {
                                self.cond(g);
                            }
                        }
                    }
                }
                self.pop_scope(e.span);
            }
            ExprKind::Traverse => {}
            ExprKind::Call(c) => self.call(c, &[DefKind::Action]),
        }
    }

    fn cond(&mut self, c: &'a ast::Cond) {
        match &c.kind {
            CondKind::True | CondKind::False => {}
            CondKind::Pred(p) => self.pred_call(p),
            CondKind::Compare(p, _, _) => self.pred_call(p),
            CondKind::Not(c) => self.cond(c),
            CondKind::And(cs) | CondKind::Or(cs) => {
                for c in cs {
                    self.cond(c);
                }
            }
            CondKind::Quant(q) => {
                self.use_strict(&q.kind, &[DefKind::Class]);
                self.push_scope();
                let sig = format!("{}: {}", q.var.text, q.kind.text);
                self.local(&q.var.text, DefKind::Param, q.var.span, sig);
                self.cond(&q.body);
                self.pop_scope(c.span);
            }
        }
    }

    fn pred_call(&mut self, p: &'a ast::PredCall) {
        let parts = p.name.parts();
        if parts.len() >= 2
            && let Some(d) = self.domain_of(&parts[0].text)
        {
            self.occ(parts[0].span, d, false);
            if let Some(pred) = self.ix.member(d, &parts[1].text, DefKind::PddlPredicate) {
                self.occ(parts[1].span, pred, false);
            }
        } else {
            self.use_strict(
                p.name.head(),
                &[DefKind::Predicate, DefKind::Fact, DefKind::Extern],
            );
        }
        self.args(&p.args);
    }
}

fn params_sig(params: &[ast::Param]) -> String {
    params
        .iter()
        .map(|p| {
            let types: Vec<&str> = p.types.iter().map(|t| t.text.as_str()).collect();
            format!("{}: {}", p.name.text, types.join(" | "))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn typed_sig(t: &pddl::Typed) -> String {
    match &t.ty {
        pddl::TypeSpec::Implicit => t.name.text.to_string(),
        pddl::TypeSpec::Name(n) => format!("{} - {}", t.name.text, n.text),
        pddl::TypeSpec::Either(ns, _) => format!(
            "{} - (either {})",
            t.name.text,
            ns.iter()
                .map(|n| n.text.as_str())
                .collect::<Vec<_>>()
                .join(" ")
        ),
    }
}
