//! The normalized policy: an option is chosen with probability proportional to
//! 1 / (1 + the number of times it was chosen before), which favours options not tried
//! yet and spreads the search over all of them. It counts choices only: whether the work
//! on an option succeeded or failed does not change its weight.

use super::{OptionKey, Policy};
use ctask_index::rng::SeededRng;
use rustc_hash::FxHashMap;

#[derive(Clone, Debug, Default)]
pub struct Normalized {
    chosen: FxHashMap<OptionKey, u64>,
}

impl Normalized {
    pub fn times_chosen(&self, key: OptionKey) -> u64 {
        self.chosen.get(&key).copied().unwrap_or(0)
    }
}

impl Policy for Normalized {
    fn name(&self) -> &'static str {
        "normalized"
    }

    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
        let w: Vec<f64> = options
            .iter()
            .map(|k| 1.0 / (1.0 + self.times_chosen(*k) as f64))
            .collect();
        let total: f64 = w.iter().sum();
        let mut x = rng.uniform() * total;
        let mut pick = options.len() - 1;
        for (i, wi) in w.iter().enumerate() {
            if x < *wi {
                pick = i;
                break;
            }
            x -= wi;
        }
        *self.chosen.entry(options[pick]).or_default() += 1;
        pick
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::ActionId;

    #[test]
    fn frequency_follows_the_inverse_count_weights() {
        // Two options, one already chosen 3 times: weights 1/4 and 1: the fresh option is
        // picked about 4/5 of the time on the first draw.
        let keys = [
            OptionKey {
                action: ActionId(0),
                item: 0,
            },
            OptionKey {
                action: ActionId(0),
                item: 1,
            },
        ];
        let mut fresh = 0;
        for seed in 0..2000 {
            let mut p = Normalized::default();
            p.chosen.insert(keys[0], 3);
            let mut rng = SeededRng::new(seed);
            if p.choose(&keys, &mut rng) == 1 {
                fresh += 1;
            }
        }
        let share = fresh as f64 / 2000.0;
        assert!((share - 0.8).abs() < 0.04, "share {share}");
    }

    #[test]
    fn repeated_choices_spread_over_options() {
        let keys: Vec<OptionKey> = (0..4)
            .map(|i| OptionKey {
                action: ActionId(1),
                item: i,
            })
            .collect();
        let mut p = Normalized::default();
        let mut rng = SeededRng::new(7);
        for _ in 0..400 {
            p.choose(&keys, &mut rng);
        }
        // Self-balancing: no option gets far more than its share.
        for k in &keys {
            let n = p.times_chosen(*k);
            assert!((70..=130).contains(&n), "{k:?} chosen {n} times");
        }
    }
}
