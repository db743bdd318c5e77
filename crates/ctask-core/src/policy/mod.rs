//! Edge-selection policies (thesis §2.2 item 2): which of the options an action has (a
//! child to step, a start state to extend) to work on next.

pub mod focused;
pub mod normalized;
pub mod random;

pub use focused::Focused;
pub use normalized::Normalized;
pub use random::Random;

use crate::action::ActionId;
use ctask_index::rng::SeededRng;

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
    /// configuration, [`Policy::choose`] deciding only among equally deep ones (see
    /// [`Focused`]).
    fn focus(&self) -> f64 {
        0.0
    }
}

/// Chooses one of `keys` (never empty; `depths` gives each option's deepest configuration):
/// with probability `policy.focus()` among the deepest options only, otherwise among all;
/// either way the policy picks. Among equally deep options the policy decides too: the
/// alternatives of a parallel often hold the same configurations (an `any` over n objects
/// gives each the same start states), and a fixed tie-break would give every focused step
/// to the same one.
pub(crate) fn choose_focused(
    policy: &mut dyn Policy,
    keys: &[OptionKey],
    depths: impl Iterator<Item = Option<u32>>,
    rng: &mut SeededRng,
) -> usize {
    let focus = policy.focus();
    if focus > 0.0 && rng.uniform() < focus {
        let depths: Vec<Option<u32>> = depths.collect();
        if let Some(deepest) = depths.iter().flatten().max().copied() {
            let tied: Vec<usize> = (0..keys.len())
                .filter(|&i| depths.get(i).copied().flatten() == Some(deepest))
                .collect();
            if tied.len() == 1 {
                return tied[0];
            }
            let tied_keys: Vec<OptionKey> = tied.iter().map(|&i| keys[i]).collect();
            return tied[policy.choose(&tied_keys, rng)];
        }
    }
    policy.choose(keys, rng)
}

/// Builds a policy by name: `random` or `normalized`.
pub fn by_name(name: &str) -> Option<Box<dyn Policy>> {
    match name {
        "random" => Some(Box::new(Random)),
        "normalized" => Some(Box::new(Normalized::default())),
        _ => None,
    }
}
