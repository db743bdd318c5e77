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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::ActionId;

    #[test]
    fn picks_every_option_and_repeats_with_the_seed() {
        let keys: Vec<OptionKey> = (0..3)
            .map(|i| OptionKey {
                action: ActionId(0),
                item: i,
            })
            .collect();
        let picks = |seed| {
            let mut rng = SeededRng::new(seed);
            (0..60)
                .map(|_| Random.choose(&keys, &mut rng))
                .collect::<Vec<usize>>()
        };
        let a = picks(4);
        assert_eq!(a, picks(4));
        for i in 0..keys.len() {
            assert!(a.contains(&i), "option {i} never picked");
        }
        assert!(a.iter().all(|&i| i < keys.len()));
    }
}
