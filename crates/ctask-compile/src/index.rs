//! The names a task's actions and conditions look up, indexed once per task: a generated
//! program may use one entity, group or configuration hundreds of thousands of times, and
//! a world may hold thousands of each.

use ctask_check::model::{self, GroupId, HandId, Model, Task};
use ctask_robot::{EntityRef, Scene};
use std::collections::HashMap;

/// Names of the task's world and robot.
#[derive(Debug, Default)]
pub struct NameIndex {
    /// The runtime scene's entities (movables first, then fixed objects, then regions, as
    /// `Scene::entity` takes them).
    pub entities: HashMap<String, EntityRef>,
    /// The runtime robot's hands.
    pub scene_hands: HashMap<String, ctask_geom::HandId>,
    /// The model world's entities, by index.
    pub model_entities: HashMap<String, model::EntityId>,
    /// The model robot's groups, hands and configurations (the first of each name).
    pub groups: HashMap<String, GroupId>,
    pub hands: HashMap<String, HandId>,
    /// The first hand on each group.
    pub group_hand: HashMap<GroupId, usize>,
    pub configs: HashMap<(GroupId, String), usize>,
}

impl NameIndex {
    pub fn new(model: &Model, task: &Task, scene: &Scene) -> Self {
        let mut ix = NameIndex::default();
        // The first entity of a name wins, as in the scans this replaces.
        for (i, m) in scene.movables.iter().enumerate() {
            ix.entities
                .entry(m.name.clone())
                .or_insert(EntityRef::Movable(i));
        }
        for (i, o) in scene.fixed.objects().iter().enumerate() {
            ix.entities
                .entry(o.name.clone())
                .or_insert(EntityRef::Fixed(ctask_geom::ObjectId::from_idx(i)));
        }
        for (i, r) in scene.regions.iter().enumerate() {
            ix.entities
                .entry(r.name.clone())
                .or_insert(EntityRef::Region(i));
        }
        for (i, h) in scene.robot.hands().iter().enumerate() {
            ix.scene_hands
                .entry(h.name.clone())
                .or_insert(ctask_geom::HandId::from_idx(i));
        }
        if let Some(sc) = model.worlds[task.world.idx()].scene() {
            for (i, e) in sc.entities.iter().enumerate() {
                ix.model_entities
                    .entry(e.name.clone())
                    .or_insert(model::EntityId::from_idx(i));
            }
        }
        if let Some(r) = task.robot.map(|r| &model.robots[r.idx()]) {
            for (i, g) in r.groups.iter().enumerate() {
                ix.groups
                    .entry(g.name.clone())
                    .or_insert(GroupId::from_idx(i));
            }
            for (i, h) in r.hands.iter().enumerate() {
                ix.hands
                    .entry(h.name.clone())
                    .or_insert(HandId::from_idx(i));
                if let Some(g) = h.group {
                    ix.group_hand.entry(g).or_insert(i);
                }
            }
            for (i, c) in r.configs.iter().enumerate() {
                ix.configs.entry((c.group, c.name.clone())).or_insert(i);
            }
        }
        ix
    }
}
