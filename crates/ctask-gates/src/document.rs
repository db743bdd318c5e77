//! The plan document of a run in a gate world (`"format": "ctask-gates/1"`): the world as
//! it was generated, how it was searched, the heights crossed (one per wall) and every
//! sampled transition with its validity, so that [`crate::check`] can re-check it without
//! the generator or the search.

use crate::domain::{Sample, Trial};
use crate::world::World;
use serde::{Deserialize, Serialize};

pub const FORMAT: &str = "ctask-gates/1";

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GateDocument {
    pub format: String,
    pub source: String,
    pub task: String,
    /// The seed the world was drawn from.
    pub world_seed: u64,
    /// The search's seed.
    pub seed: u64,
    pub policy: String,
    pub focus: f64,
    /// The half-width `c` of a transition.
    pub step: f64,
    pub start: f64,
    pub walls: Vec<DocWall>,
    pub budget: u64,
    pub iterations: u64,
    pub solved: bool,
    /// Entry i: the height crossed on wall i + 1; empty when unsolved.
    pub crossings: Vec<f64>,
    pub transitions: Vec<DocTransition>,
}

/// A wall as its gates, each `[lo, hi]` (closed); the rest of the wall is closed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocWall {
    pub gates: Vec<[f64; 2]>,
}

/// A sampled transition from `from` on wall `wall` (0 is the start) to `to` on wall
/// `wall + 1`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DocTransition {
    pub wall: usize,
    pub from: f64,
    pub to: f64,
    pub valid: bool,
}

/// What a run was, besides the world and the trial.
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    pub source: String,
    pub task: String,
    pub world_seed: u64,
    pub seed: u64,
    pub policy: String,
    pub focus: f64,
    pub budget: u64,
}

pub fn document(world: &World, info: RunInfo, trial: &Trial, samples: &[Sample]) -> GateDocument {
    GateDocument {
        format: FORMAT.into(),
        source: info.source,
        task: info.task,
        world_seed: info.world_seed,
        seed: info.seed,
        policy: info.policy,
        focus: info.focus,
        step: world.step,
        start: world.start,
        walls: world
            .walls
            .iter()
            .map(|w| DocWall {
                gates: w.gates().map(|g| [g.lo, g.hi]).collect(),
            })
            .collect(),
        budget: info.budget,
        iterations: trial.iterations,
        solved: trial.solved,
        crossings: trial.path.clone(),
        transitions: samples
            .iter()
            .map(|s| DocTransition {
                wall: s.wall,
                from: s.from,
                to: s.to,
                valid: s.valid,
            })
            .collect(),
    }
}

impl GateDocument {
    pub fn to_json_pretty(&self) -> String {
        // The document holds only numbers, strings and lists: it always serializes.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    pub fn from_json(text: &str) -> Result<GateDocument, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }
}
