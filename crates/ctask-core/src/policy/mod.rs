//! Edge-selection policies (thesis §2.2 item 2): which of the options an action has (a
//! child to step, a start state to extend) to work on next.

/// Forwards [`Policy::choose`], [`Policy::choose_state`] and
/// [`Policy::choose_state_indexed`] to an inner policy: `forward_choices!(|s| s.inner)`
/// inside a decorator's `impl Policy`.
macro_rules! forward_choices {
    (|$s:ident| $inner:expr) => {
        fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize {
            let $s = self;
            $inner.choose(options, rng)
        }

        fn choose_state(
            &mut self,
            options: &[OptionKey],
            states: &[StateId],
            rng: &mut SeededRng,
        ) -> usize {
            let $s = self;
            $inner.choose_state(options, states, rng)
        }

        fn choose_state_indexed(
            &mut self,
            options: &[OptionKey],
            states: &[StateId],
            option_of: &dyn Fn(StateId) -> Option<usize>,
            rng: &mut SeededRng,
        ) -> usize {
            let $s = self;
            $inner.choose_state_indexed(options, states, option_of, rng)
        }
    };
}

/// Forwards what a policy hears and is asked besides choosing ([`Policy::feedback`],
/// [`Policy::direct`], [`Policy::steer`], [`Policy::finished`]) to an inner policy.
macro_rules! forward_hearing {
    (|$s:ident| $inner:expr) => {
        fn feedback(&mut self, key: OptionKey, attempt: Attempt) {
            let $s = self;
            $inner.feedback(key, attempt);
        }

        fn direct(
            &mut self,
            options: &[OptionKey],
            seek: &dyn Fn(usize, Seek) -> Option<ActionId>,
            rng: &mut SeededRng,
        ) -> Option<usize> {
            let $s = self;
            $inner.direct(options, seek, rng)
        }

        fn steer(
            &mut self,
            options: &[OptionKey],
            states: &[StateId],
            rng: &mut SeededRng,
        ) -> Option<usize> {
            let $s = self;
            $inner.steer(options, states, rng)
        }

        fn finished(&mut self, action: ActionId, reached: StateId) {
            let $s = self;
            $inner.finished(action, reached);
        }
    };
}

pub mod backtracking;
pub mod descent;
pub mod directed;
pub mod focused;
pub mod mcts;
pub mod normalized;
pub mod random;

pub use backtracking::Backtracking;
pub use descent::MctsDescent;
pub use directed::Directed;
pub use focused::Focused;
pub use mcts::Mcts;
pub use normalized::Normalized;
pub use random::Random;

use crate::action::ActionId;
use crate::graph::StateId;
use ctask_index::rng::SeededRng;

#[cfg(test)]
pub(crate) mod testing {
    //! What the policies' tests share: states named by numbers, their options, attempts.

    use super::{Attempt, OptionKey, Policy};
    use crate::action::ActionId;
    use crate::graph::StateId;

    /// State `i`.
    pub fn s(i: u32) -> StateId {
        StateId::new(i as usize)
    }

    /// The option of action 0 that extends `state`.
    pub fn key(state: StateId) -> OptionKey {
        OptionKey {
            action: ActionId(0),
            item: state.index() as u64,
        }
    }

    /// Tells `p` of an attempt from state `from` that reached `reached`, blaming nothing.
    pub fn attempt(p: &mut dyn Policy, from: u32, reached: Option<u32>) {
        p.feedback(
            key(s(from)),
            Attempt {
                from: s(from),
                reached: reached.map(s),
                blame: None,
            },
        );
    }
}

/// One option of one action: `item` is the action's own name for it (a state id, a child
/// index, a pair of both).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct OptionKey {
    pub action: ActionId,
    pub item: u64,
}

/// An opaque name a domain gives to a thing its actions work on (the robot domain: a
/// movable object). A failed attempt may blame one ([`Attempt::blame`]: the object that
/// was in the way), and an action may say it works on one ([`crate::Action::seek`]), so
/// that a policy can send the search to the action that moves what was in the way without
/// knowing what either is.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct Tag(pub u32);

/// What [`crate::Action::seek`] looks for.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Seek {
    /// An action that works on the tag.
    Tag(Tag),
    /// The action itself.
    Action(ActionId),
    /// An action that could work on the state now (it is one of its open start states).
    WorkAt(StateId),
}

impl Seek {
    /// `Some(id)` when the action `id` is the one sought for itself (tags are a
    /// [`crate::actions::Tagged`]'s to answer, open states a leaf action's).
    pub fn here(self, id: ActionId) -> Option<ActionId> {
        (self == Seek::Action(id)).then_some(id)
    }
}

/// One attempt to extend a state: the state it started from, and the state it reached
/// (`None` when it failed). The reached states, each with the state it came from, are the
/// trajectory tree that learning policies keep.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Attempt {
    pub from: StateId,
    pub reached: Option<StateId>,
    /// What a failure was blamed on, when the solver could tell.
    pub blame: Option<Tag>,
}

impl Attempt {
    pub fn success(&self) -> bool {
        self.reached.is_some()
    }
}

/// Chooses among options. Every random draw comes from the search's one generator.
pub trait Policy {
    fn name(&self) -> &'static str;

    /// The index of the chosen option; `options` is never empty.
    fn choose(&mut self, options: &[OptionKey], rng: &mut SeededRng) -> usize;

    /// [`Policy::choose`] among options that are states to extend: `states[i]` is the
    /// state of `options[i]`. Policies that keep the trajectory tree choose by it; the
    /// others choose as among any options.
    fn choose_state(
        &mut self,
        options: &[OptionKey],
        _states: &[StateId],
        rng: &mut SeededRng,
    ) -> usize {
        self.choose(options, rng)
    }

    /// [`Policy::choose_state`] when the caller can also tell at once which option, if
    /// any, holds a state (`option_of`, the first such option): a policy that walks a tree
    /// of its own then asks only about the states it visits instead of reading every
    /// option. The others choose as [`Policy::choose_state`] does.
    fn choose_state_indexed(
        &mut self,
        options: &[OptionKey],
        states: &[StateId],
        _option_of: &dyn Fn(StateId) -> Option<usize>,
        rng: &mut SeededRng,
    ) -> usize {
        self.choose_state(options, states, rng)
    }

    /// Reports the attempt made on an option chosen by [`Policy::choose_state`]; every
    /// primitive action reports each of its attempts, so a learning policy serves every
    /// action kind.
    fn feedback(&mut self, _key: OptionKey, _attempt: Attempt) {}

    /// Asked before any other choice among options that are actions (the children of a
    /// sequence, a parallel, an automaton): `seek(i, what)` is what option `i`'s action
    /// answers to [`crate::Action::seek`]. `Some(i)` takes option `i` at once,
    /// depth focus included; `None` (what every policy but [`Directed`] says) leaves the
    /// choice to focus and [`Policy::choose`]. Must draw nothing from `rng` when it says
    /// `None`, so that the other policies keep their draws.
    fn direct(
        &mut self,
        _options: &[OptionKey],
        _seek: &dyn Fn(usize, Seek) -> Option<ActionId>,
        _rng: &mut SeededRng,
    ) -> Option<usize> {
        None
    }

    /// [`Policy::direct`] for options that are states to extend, asked before depth focus.
    fn steer(
        &mut self,
        _options: &[OptionKey],
        _states: &[StateId],
        _rng: &mut SeededRng,
    ) -> Option<usize> {
        None
    }

    /// A tagged action ([`crate::actions::Tagged`]) reached the goal state `reached`.
    fn finished(&mut self, _action: ActionId, _reached: StateId) {}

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
/// `states`, when given, holds the state of each option (see [`Policy::choose_state`]),
/// and which option holds a given state (see [`Policy::choose_state_indexed`]).
pub(crate) fn choose_focused(
    policy: &mut dyn Policy,
    keys: &[OptionKey],
    states: Option<StateOptions<'_>>,
    depths: impl Iterator<Item = Option<u32>>,
    rng: &mut SeededRng,
) -> usize {
    if let Some((states, _)) = states
        && let Some(i) = policy.steer(keys, states, rng)
    {
        return i;
    }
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
            let pick = match states {
                Some((states, _)) => {
                    let tied_states: Vec<StateId> = tied.iter().map(|&i| states[i]).collect();
                    policy.choose_state(&tied_keys, &tied_states, rng)
                }
                None => policy.choose(&tied_keys, rng),
            };
            return tied[pick];
        }
    }
    match states {
        Some((states, option_of)) => policy.choose_state_indexed(keys, states, option_of, rng),
        None => policy.choose(keys, rng),
    }
}

/// [`choose_focused`] among options that are actions, the policy first asked to direct
/// the choice ([`Policy::direct`]); `seek(i, what)` asks option `i`'s action.
pub(crate) fn choose_action(
    policy: &mut dyn Policy,
    keys: &[OptionKey],
    seek: &dyn Fn(usize, Seek) -> Option<ActionId>,
    depths: impl Iterator<Item = Option<u32>>,
    rng: &mut SeededRng,
) -> usize {
    match policy.direct(keys, seek, rng) {
        Some(i) if i < keys.len() => i,
        _ => choose_focused(policy, keys, None, depths, rng),
    }
}

/// The state of each option, and the first option holding a given state.
pub(crate) type StateOptions<'a> = (&'a [StateId], &'a dyn Fn(StateId) -> Option<usize>);

/// The names [`by_name`] knows, in the order a listing shows them.
pub const NAMES: [&str; 6] = [
    "random",
    "normalized",
    "backtracking",
    "mcts",
    "mcts-descent",
    "directed",
];

/// Builds a policy by name: one of [`NAMES`].
pub fn by_name(name: &str) -> Option<Box<dyn Policy>> {
    match name {
        "random" => Some(Box::new(Random)),
        "normalized" => Some(Box::new(Normalized::default())),
        "backtracking" => Some(Box::new(Backtracking::default())),
        "mcts" => Some(Box::new(Mcts::default())),
        "mcts-descent" => Some(Box::new(MctsDescent::default())),
        "directed" => Some(Box::new(Directed::new(Normalized::default()))),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `random` and `normalized` choose on a fixed stream of options exactly as they did
    /// before the policies could see states, through both entry points, so the same seed
    /// still gives the same plan.
    #[test]
    fn random_and_normalized_keep_their_draws() {
        let expected: [(&str, [usize; 40]); 2] = [
            (
                "random",
                [
                    0, 0, 2, 2, 0, 0, 1, 1, 2, 0, 0, 1, 0, 3, 1, 0, 0, 2, 3, 1, 0, 1, 1, 0, 0, 0,
                    0, 2, 0, 0, 0, 1, 2, 2, 0, 0, 0, 2, 0, 0,
                ],
            ),
            (
                "normalized",
                [
                    0, 0, 2, 2, 1, 0, 1, 2, 2, 0, 0, 1, 0, 3, 1, 0, 0, 1, 3, 1, 0, 1, 1, 0, 0, 0,
                    0, 2, 0, 0, 0, 1, 2, 2, 0, 0, 0, 2, 0, 0,
                ],
            ),
        ];
        for as_states in [false, true] {
            for (name, picks) in &expected {
                let mut p = by_name(name).expect("a policy");
                let mut rng = SeededRng::new(2024);
                let got: Vec<usize> = (0..40u64)
                    .map(|round| {
                        let n = 1 + (round % 5) as usize;
                        let keys: Vec<OptionKey> = (0..n)
                            .map(|i| OptionKey {
                                action: ActionId((i % 2) as u32),
                                item: (round + i as u64) % 7,
                            })
                            .collect();
                        if as_states {
                            let states: Vec<StateId> =
                                keys.iter().map(|k| StateId::new(k.item as usize)).collect();
                            p.choose_state(&keys, &states, &mut rng)
                        } else {
                            p.choose(&keys, &mut rng)
                        }
                    })
                    .collect();
                assert_eq!(&got[..], &picks[..], "{name}");
                assert_eq!(rng.next_u64(), 7379057662399572911, "{name}");
            }
        }
    }

    #[test]
    fn every_listed_name_builds_its_policy() {
        for name in NAMES {
            assert_eq!(by_name(name).map(|p| p.name()), Some(name));
        }
        assert!(by_name("greedy").is_none());
    }
}
