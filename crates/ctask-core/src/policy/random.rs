//! The random policy: every option equally likely.

use super::{OptionKey, Policy};
use ctask_index::rng::SeededRng;

#[derive(Clone, Copy, Debug, Default)]
pub struct Random;

impl Policy for Random {
    fn name(&self) -> &'static str {
        "random"
    }

    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
        rng.below(options.len())
    }
}
