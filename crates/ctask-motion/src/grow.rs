//! Growing the search trees of the RRT family: one tree a step towards a state ([`grow`],
//! shared by RRT and RRT-Connect), and two trees towards each other ([`bidirectional`], the
//! loop RRT-Connect and CBiRRT share; they differ only in how one extension moves).

use crate::planner::Solution;
use crate::space::StateSpace;
use crate::space_info::SpaceInfo;
use crate::termination::Stopper;
use crate::tree::Tree;
use ctask_index::rng::SeededRng;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Grow {
    Trapped,
    Advanced(u32),
    Reached(u32),
}

/// Extends `tree` from its nearest node one step (at most `range`) towards `target`.
/// `buf` receives the new state.
pub(crate) fn grow<S: StateSpace>(
    si: &mut SpaceInfo<'_, S>,
    tree: &mut Tree,
    target: &[f64],
    range: f64,
    buf: &mut [f64],
) -> Grow {
    let (near, d) = tree.nearest(si.space, target);
    if d == 0.0 {
        // The target is already a node of this tree.
        return Grow::Reached(near);
    }
    let reach = d <= range;
    if reach {
        buf.copy_from_slice(target);
    } else {
        si.space
            .interpolate(tree.state(near), target, range / d, buf);
    }
    if !si.check_motion(tree.state(near), buf) {
        return Grow::Trapped;
    }
    let id = tree.add(buf, near);
    si.stats.nodes += 1;
    if reach {
        Grow::Reached(id)
    } else {
        Grow::Advanced(id)
    }
}

/// What an extension of a bidirectional search is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Phase {
    /// Towards a uniform sample: the extension answers the last node it added, if any.
    Explore,
    /// Towards the node the other tree just added: the extension answers the node that
    /// reaches it, or nothing when it falls short.
    Connect,
}

/// Grows `starts` (the tree rooted at the start set) and `goals` (at the goal set) towards
/// each other until they meet or `stop` says so. Each iteration extends one tree towards a
/// uniform sample and then connects the other to the new node; the trees swap roles every
/// iteration. `extend` moves one tree towards a state, as its planner moves.
pub(crate) fn bidirectional<S: StateSpace>(
    si: &mut SpaceInfo<'_, S>,
    stop: &mut Stopper<'_>,
    rng: &mut SeededRng,
    mut starts: Tree,
    mut goals: Tree,
    mut extend: impl FnMut(&mut SpaceInfo<'_, S>, &mut Tree, &[f64], Phase) -> Option<u32>,
) -> Solution {
    let dim = si.space.dim();
    let mut sample = vec![0.0; dim];
    let mut target = vec![0.0; dim];
    let mut start_turn = true;
    while !stop.should_stop() {
        si.stats.iterations += 1;
        si.space.sample_uniform(rng, &mut sample);
        let (t1, t2) = if start_turn {
            (&mut starts, &mut goals)
        } else {
            (&mut goals, &mut starts)
        };
        if let Some(a) = extend(si, t1, &sample, Phase::Explore) {
            target.copy_from_slice(t1.state(a));
            if let Some(b) = extend(si, t2, &target, Phase::Connect) {
                let (sa, sb) = if start_turn { (a, b) } else { (b, a) };
                let mut path = starts.branch(sa);
                path.reverse();
                // The connection state is in both trees; keep it once.
                let mut tail = goals.branch(sb);
                if tail
                    .first()
                    .is_some_and(|s| si.space.distance(s, path.last().expect("non-empty")) == 0.0)
                {
                    tail.remove(0);
                }
                path.extend(tail);
                let start_index = starts.root[sa as usize] as usize;
                let goal_index = goals.root[sb as usize] as usize;
                return Solution::found(si, stop, path, Some(start_index), Some(goal_index));
            }
        }
        start_turn = !start_turn;
    }
    Solution::out_of_budget(si, stop)
}
