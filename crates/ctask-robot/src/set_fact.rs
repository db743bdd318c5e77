//! Set fact (a virtual action): a discrete fact of the state is set or cleared, for
//! mechanisms and bookkeeping the planner does not plan geometrically.

use super::scene::{GeoState, Scene, Segment};
use ctask_core::actions::EdgeSolver;
use ctask_core::stats::Stats;
use ctask_index::rng::SeededRng;

#[derive(Clone, Debug)]
pub struct SetFact {
    pub fact: String,
    pub value: bool,
}

impl EdgeSolver<Scene> for SetFact {
    fn solve(
        &mut self,
        _scene: &Scene,
        from: &GeoState,
        _rng: &mut SeededRng,
        _stats: &mut Stats,
    ) -> Option<(GeoState, Segment)> {
        let mut to = from.clone();
        if self.value {
            to.facts.insert(self.fact.clone());
        } else {
            to.facts.remove(&self.fact);
        }
        Some((
            to,
            Segment::Fact {
                fact: self.fact.clone(),
                value: self.value,
            },
        ))
    }

    fn deterministic(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::tests::arm_scene;

    #[test]
    fn sets_and_clears() {
        let (scene, start) = arm_scene();
        let (on, _) = SetFact {
            fact: "(door-open d)".into(),
            value: true,
        }
        .solve(
            &scene,
            &start,
            &mut SeededRng::new(0),
            &mut Stats::default(),
        )
        .expect("always");
        assert!(on.facts.contains("(door-open d)"));
        let (off, _) = SetFact {
            fact: "(door-open d)".into(),
            value: false,
        }
        .solve(&scene, &on, &mut SeededRng::new(0), &mut Stats::default())
        .expect("always");
        assert!(off.facts.is_empty());
    }
}
