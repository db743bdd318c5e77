//! Blame direction: a decorator that sends the search to whatever moves the thing a failure
//! was blamed on, and then back to what failed. When an attempt fails and its solver named
//! what was in the way ([`Attempt::blame`], a [`Tag`]: the robot domain names the object
//! the robot or what it holds touched), two directives follow:
//!
//! 1. *Move*: each choice among actions goes to an action that works on that tag
//!    ([`crate::Action::seek`]) and can work from the state the failed attempt started at
//!    (or its nearest ancestor that one can work from), so the object is moved from where
//!    the search stood when it found it in the way.
//! 2. *Retry*: when that action reaches a goal state ([`Policy::finished`]), each choice
//!    goes to the alternative holding the action that failed, from the state the move
//!    reached.
//!
//! While a directive holds, the search is kept on its branch: the state it works from moves
//! to each state a directed attempt reaches, every choice among actions prefers those that
//! can work from it (or its nearest ancestor), and every choice among states prefers it
//! ([`Policy::steer`]). A success of the failed action ends the directive, and so do
//! [`MAX_DIRECTED`] attempts (an action that cannot move the object does not hold the
//! search). A blamed failure of the retried action starts the next move at once; other
//! blamed failures during a move (a draw in a wide region that hit a neighbour) replace it
//! only when [`EVIDENCE`] of one action's failures in a row blame the same tag, and start
//! one at once when no directive holds. A choice where no option is the one sought is left
//! to the inner policy, and so is every choice without a directive: in a domain that blames
//! nothing (the gate world) the decorator is its inner policy, draw for draw.
//!
//! Table clearing is the case it is for: the slide of the plate fails because a glass
//! stands where the plate must go, and of the n glasses the policy could move next only
//! that one helps; once it is moved, the slide is what to try.

use super::{Attempt, OptionKey, Policy, Seek, Tag};
use crate::action::ActionId;
use crate::graph::StateId;
use ctask_index::rng::SeededRng;
use rustc_hash::FxHashMap;

/// Attempts one directive gets at most: enough for a move whose placement succeeds in
/// one draw of thirty (a crowded table), few enough that an object the action cannot move
/// does not hold the search for long.
pub const MAX_DIRECTED: u32 = 256;
/// Failures of one action in a row blamed on one tag that replace a move under way.
pub const EVIDENCE: u32 = 3;

/// How many ancestors of the directive's state a choice looks at for an option that can
/// work from one.
const NEAR: usize = 12;

#[derive(Clone, Copy, Debug)]
struct Directive {
    /// What the directed choices seek: a tag (a move) or the failed action (a retry).
    seek: Seek,
    /// The state the directed work goes on from.
    at: StateId,
    /// The action that failed, to retry once the move is done.
    failed: ActionId,
    /// The action the first choice of a move went to, whose goal ends the move.
    target: Option<ActionId>,
    left: u32,
}

#[derive(Debug)]
pub struct Directed<P> {
    pub inner: P,
    /// Each reached state's predecessor in the trajectory tree, from the attempts heard.
    parent: FxHashMap<StateId, StateId>,
    directive: Option<Directive>,
    /// Each action's last blamed tag and how many of its failures in a row blamed it
    /// (failures that blame nothing do not break a run; a success ends it).
    streak: FxHashMap<ActionId, (Tag, u32)>,
}

impl<P: Policy> Directed<P> {
    pub fn new(inner: P) -> Self {
        Directed {
            inner,
            parent: FxHashMap::default(),
            directive: None,
            streak: FxHashMap::default(),
        }
    }

    /// `s` and its ancestors, at most [`NEAR`] of them, nearest first.
    fn ancestors(&self, s: StateId) -> Vec<StateId> {
        let mut out = vec![s];
        let mut at = s;
        while out.len() <= NEAR
            && let Some(p) = self.parent.get(&at)
        {
            out.push(*p);
            at = *p;
        }
        out
    }

    fn blamed(&mut self, key: OptionKey, from: StateId, tag: Tag) {
        let streak = self.streak.entry(key.action).or_insert((tag, 0));
        if streak.0 != tag {
            *streak = (tag, 0);
        }
        streak.1 += 1;
        let persistent = streak.1 >= EVIDENCE;
        let now = match self.directive {
            None => true,
            // The retried action failed again: the next thing in its way.
            Some(d) if matches!(d.seek, Seek::Action(_)) && d.failed == key.action => true,
            Some(_) => persistent,
        };
        if now {
            self.streak.remove(&key.action);
            self.directive = Some(Directive {
                seek: Seek::Tag(tag),
                at: from,
                failed: key.action,
                target: None,
                left: MAX_DIRECTED,
            });
        }
    }
}

impl<P: Policy> Policy for Directed<P> {
    fn name(&self) -> &'static str {
        "directed"
    }

    forward_choices!(|s| s.inner);

    fn feedback(&mut self, key: OptionKey, attempt: Attempt) {
        self.inner.feedback(key, attempt);
        if let Some(r) = attempt.reached
            && r != attempt.from
        {
            self.parent.entry(r).or_insert(attempt.from);
        }
        let on_branch = self
            .directive
            .is_some_and(|d| self.ancestors(d.at).contains(&attempt.from));
        if let Some(d) = self.directive.as_mut() {
            d.left = d.left.saturating_sub(1);
            // Work from the directive's state (or an ancestor of it) that reached a state
            // carries the directive on from there.
            if let Some(r) = attempt.reached
                && on_branch
            {
                d.at = r;
            }
            if d.left == 0 || (attempt.reached.is_some() && d.failed == key.action) {
                self.directive = None;
            }
        }
        match (attempt.reached, attempt.blame) {
            (Some(_), _) => {
                self.streak.remove(&key.action);
            }
            (None, Some(tag)) => self.blamed(key, attempt.from, tag),
            (None, None) => {}
        }
    }

    fn direct(
        &mut self,
        options: &[OptionKey],
        seek: &dyn Fn(usize, Seek) -> Option<ActionId>,
        rng: &mut SeededRng,
    ) -> Option<usize> {
        let d = self.directive?;
        let wanted: Vec<Option<ActionId>> = (0..options.len())
            .map(|i| {
                seek(i, d.seek).filter(|a| match (d.seek, d.target) {
                    (Seek::Tag(_), Some(t)) => *a == t,
                    _ => true,
                })
            })
            .collect();
        let near = self.ancestors(d.at);
        // First the sought options that can work from the directive's state or its nearest
        // ancestor, then any option that can.
        let mut found: Vec<usize> = Vec::new();
        'near: for only_wanted in [true, false] {
            for a in &near {
                found = (0..options.len())
                    .filter(|i| !only_wanted || wanted[*i].is_some())
                    .filter(|i| seek(*i, Seek::WorkAt(*a)).is_some())
                    .collect();
                if !found.is_empty() {
                    break 'near;
                }
            }
        }
        if found.is_empty() {
            return None;
        }
        let keys: Vec<OptionKey> = found.iter().map(|i| options[*i]).collect();
        let pick = found[self.inner.choose(&keys, rng)];
        if let (Seek::Tag(_), None, Some(a)) = (d.seek, d.target, wanted[pick])
            && let Some(d) = self.directive.as_mut()
        {
            d.target = Some(a);
        }
        Some(pick)
    }

    fn steer(
        &mut self,
        options: &[OptionKey],
        states: &[StateId],
        rng: &mut SeededRng,
    ) -> Option<usize> {
        let d = self.directive?;
        let best = self
            .ancestors(d.at)
            .into_iter()
            .find(|a| states.contains(a))?;
        let picked: Vec<usize> = (0..options.len()).filter(|i| states[*i] == best).collect();
        let keys: Vec<OptionKey> = picked.iter().map(|i| options[*i]).collect();
        let sub: Vec<StateId> = picked.iter().map(|i| states[*i]).collect();
        Some(picked[self.inner.choose_state(&keys, &sub, rng)])
    }

    fn finished(&mut self, action: ActionId, reached: StateId) {
        self.inner.finished(action, reached);
        if let Some(d) = self.directive.as_mut()
            && matches!(d.seek, Seek::Tag(_))
            && d.target == Some(action)
        {
            *d = Directive {
                seek: Seek::Action(d.failed),
                at: reached,
                failed: d.failed,
                target: None,
                left: MAX_DIRECTED,
            };
        }
    }

    fn focus(&self) -> f64 {
        self.inner.focus()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::testing::{Bench, Line, iteration_budget};
    use crate::actions::{EdgeSolver, Parallel, Primitive, Repetition, Tagged};
    use crate::policy::{Normalized, Tag};
    use crate::search::{SearchOutcome, find_path};
    use crate::stats::Stats;
    use crate::{Action, Policy};

    /// A number-line task shaped like table clearing: the state counts down a set of
    /// blockers (bit i set: blocker i still in the way). `clear(i)` removes blocker i;
    /// `finish` succeeds only when no blocker is left, and otherwise fails blaming the
    /// lowest one still in the way (when `blames`).
    struct Clear(u32);
    struct Finish {
        blames: bool,
    }

    impl EdgeSolver<Line> for Clear {
        fn solve(
            &mut self,
            _: &Line,
            from: &i64,
            _: &mut SeededRng,
            _: &mut Stats,
        ) -> Option<(i64, (i64, i64))> {
            let to = from & !(1 << self.0);
            Some((to, (*from, to)))
        }
    }

    impl EdgeSolver<Line> for Finish {
        fn solve(
            &mut self,
            _: &Line,
            from: &i64,
            _: &mut SeededRng,
            stats: &mut Stats,
        ) -> Option<(i64, (i64, i64))> {
            if *from & 0xffff == 0 {
                return Some((-1, (*from, -1)));
            }
            if self.blames {
                stats.blame(Tag(from.trailing_zeros()));
            }
            None
        }
    }

    /// `repeat until done { parallel { clear(0) … clear(n-1), finish } }` from a state
    /// with the blockers `blocked` set; the iterations the search took, or `None`.
    fn iterations(
        policy: Box<dyn Policy>,
        n: u32,
        blocked: i64,
        blames: bool,
        seed: u64,
    ) -> Option<u64> {
        let mut b = Bench::new(seed);
        b.policy = policy;
        let mut children: Vec<Box<dyn Action<Line>>> = (0..n)
            .map(|i| {
                let id = b.table.register(format!("clear{i}"));
                let p = Primitive::new(id, Box::new(Clear(i)));
                Box::new(Tagged::new(id, vec![Tag(i)], Box::new(p))) as Box<dyn Action<Line>>
            })
            .collect();
        let fin = b.table.register("finish");
        let mut f = Primitive::new(fin, Box::new(Finish { blames }));
        f.max_tries = EVIDENCE;
        children.push(Box::new(f));
        let par = Parallel::new(b.table.register("par"), children);
        let mut root = Repetition::new(
            b.table.register("rep"),
            Box::new(par),
            Box::new(|_, s: &i64| *s == -1),
            64,
        );
        let s = b.graph.add_start(blocked);
        let out = find_path(&mut root, s, &mut b.cx(), &iteration_budget(5000));
        matches!(out, SearchOutcome::Solved(_)).then_some(b.stats.iterations)
    }

    /// With blame, the directed policy clears exactly the blockers the failures name, one
    /// after another: each blocker costs one failed `finish` and one `clear`, far fewer
    /// iterations than normalized spends among twenty alternatives.
    #[test]
    fn blamed_failures_send_the_search_to_what_was_in_the_way() {
        let blocked = 0b1010_0100_1000_0010;
        let mut directed = 0;
        let mut plain = 0;
        for seed in 0..20 {
            directed += iterations(
                Box::new(Directed::new(Normalized::default())),
                20,
                blocked,
                true,
                seed,
            )
            .unwrap_or_else(|| panic!("directed solves seed {seed}"));
            plain += iterations(Box::new(Normalized::default()), 20, blocked, true, seed)
                .unwrap_or(5001);
        }
        // Five blockers, each a failed finish and a clear, once `finish` is first tried
        // (normalized picks it among 21 alternatives): a few dozen iterations a run.
        eprintln!("directed {directed}, normalized {plain}");
        assert!(
            directed <= 20 * 30,
            "directed took {directed} iterations in 20 runs"
        );
        assert!(
            directed * 4 < plain,
            "directed {directed}, normalized {plain}"
        );
    }

    /// Without blame the decorator is its inner policy, draw for draw.
    #[test]
    fn without_blame_it_chooses_as_its_inner_policy() {
        for seed in 0..10 {
            let a = iterations(
                Box::new(Directed::new(Normalized::default())),
                6,
                0b101101,
                false,
                seed,
            );
            let b = iterations(Box::new(Normalized::default()), 6, 0b101101, false, seed);
            assert_eq!(a, b, "seed {seed}");
        }
    }
}
