//! Edge-selection policies (thesis §2.2 item 2): which of the options an action has (a
//! child to step, a start state to extend) to work on next.

pub mod focused;
pub mod normalized;
pub mod random;

pub use focused::Focused;
pub use normalized::Normalized;
pub use random::Random;

use crate::action::ActionId;
use ctask_geom::rng::SeededRng;

/// One option of one action: `item` is the action's own name for it (a state id, a child
/// index, a pair of both).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct OptionKey {
    pub action: ActionId,
    pub item: u64,
}

/// Chooses among options. Every random draw comes from the search's one generator.
pub trait Policy {
    fn name(&self) -> &'static str;

    /// The index of the chosen option; `options` is never empty.
    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize;

    /// Reports whether working on an option succeeded (policies that learn use it).
    fn feedback(&mut self, _key: OptionKey, _success: bool) {}

    /// The probability that an action gives a step to the option holding its deepest
    /// configuration instead of asking [`Policy::choose`] (see [`Focused`]).
    fn focus(&self) -> f64 {
        0.0
    }
}

/// With probability `cx.policy.focus()`, the index (into `depths`) of the deepest option;
/// ties go to the later option. `None` means: let the policy choose.
pub(crate) fn focus_pick(
    focus: f64,
    depths: impl Iterator<Item = Option<u32>>,
    rng: &mut SeededRng,
) -> Option<usize> {
    if !(focus > 0.0 && rng.uniform() < focus) {
        return None;
    }
    depths
        .enumerate()
        .filter_map(|(i, d)| d.map(|d| (d, i)))
        .max()
        .map(|(_, i)| i)
}

/// Builds a policy by name: `random` or `normalized`.
pub fn by_name(name: &str) -> Option<Box<dyn Policy>> {
    match name {
        "random" => Some(Box::new(Random)),
        "normalized" => Some(Box::new(Normalized::default())),
        _ => None,
    }
}
