//! The grounded task: facts, operators, an initial state and a goal, all by typed index.

use crate::lifted::index_type;
use crate::lifted::{ActionId, GroundAtom, ObjectId, PlanStep};
use crate::state::{StateBits, StateBitsMut};
use rustc_hash::FxHashMap;

index_type!(
    /// A fluent ground fact of a [`GroundTask`].
    FactId
);
index_type!(
    /// A ground operator of a [`GroundTask`].
    OpId
);

/// An effect that fires only when its condition holds in the state the operator is
/// applied in.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct CondEffect {
    pub pre: Vec<FactId>,
    pub neg_pre: Vec<FactId>,
    pub add: Vec<FactId>,
    pub del: Vec<FactId>,
}

/// A ground operator. Static preconditions are folded away during grounding.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Operator {
    pub action: ActionId,
    pub args: Vec<ObjectId>,
    pub pre: Vec<FactId>,
    pub neg_pre: Vec<FactId>,
    pub add: Vec<FactId>,
    pub del: Vec<FactId>,
    pub cond: Vec<CondEffect>,
    pub cost: u32,
}

impl Operator {
    /// The plan step this operator stands for.
    pub fn step(&self) -> PlanStep {
        PlanStep {
            action: self.action,
            args: self.args.clone(),
        }
    }
}

/// A ground axiom: `head` holds when every `pre` fact holds and no `neg_pre` fact does.
/// Axioms are evaluated stratum by stratum; a `neg_pre` fact is never derived in the
/// axiom's own stratum or above.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct GroundAxiom {
    pub head: FactId,
    pub pre: Vec<FactId>,
    pub neg_pre: Vec<FactId>,
    pub stratum: u32,
}

/// One way to satisfy the goal: a conjunction of fluent literals.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GoalConj {
    pub pos: Vec<FactId>,
    pub neg: Vec<FactId>,
}

/// A goal in disjunctive normal form. No alternatives at all means the goal is
/// unsatisfiable in every reachable state; one empty alternative means it always holds.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Goal {
    pub alternatives: Vec<GoalConj>,
}

impl Goal {
    /// True when `state` satisfies one of the alternatives.
    pub fn holds(&self, state: &[u64]) -> bool {
        self.alternatives
            .iter()
            .any(|c| c.pos.iter().all(|f| state.has(*f)) && c.neg.iter().all(|f| !state.has(*f)))
    }
}

/// Static facts the grounding assumed. Planning from another initial state is only
/// correct when that state agrees on them.
#[derive(Clone, Debug, Default)]
pub struct StaticFacts {
    pub atoms: Vec<GroundAtom>,
}

/// A grounded planning task over fluent facts.
#[derive(Clone, Debug)]
pub struct GroundTask {
    /// The fluent facts, indexed by [`FactId`].
    pub facts: Vec<GroundAtom>,
    pub fact_index: FxHashMap<GroundAtom, FactId>,
    pub ops: Vec<Operator>,
    pub init: Vec<u64>,
    pub goal: Goal,
    /// Static true facts (of predicates no action changes), folded into the operators.
    pub statics: StaticFacts,
    /// True when every type-consistent fluent atom is a fact, so that any initial state
    /// over the same objects and statics can be planned from.
    pub all_fluents: bool,
    /// The ground axioms, by stratum; empty without derived predicates.
    pub axioms: Vec<GroundAxiom>,
    /// Every fact an axiom derives, sorted: none of them is set by an operator.
    pub derived_facts: Vec<FactId>,
}

impl GroundTask {
    pub fn num_facts(&self) -> usize {
        self.facts.len()
    }

    /// The number of 64-bit words a state takes.
    pub fn words(&self) -> usize {
        self.facts.len().div_ceil(64).max(1)
    }

    /// The fact for a ground atom, if the grounding kept it.
    pub fn fact(&self, atom: &GroundAtom) -> Option<FactId> {
        self.fact_index.get(atom).copied()
    }

    pub fn op(&self, id: OpId) -> &Operator {
        &self.ops[id.idx()]
    }

    /// True when `op` is applicable in `state`.
    #[inline]
    pub fn applicable(&self, op: &Operator, state: &[u64]) -> bool {
        op.pre.iter().all(|f| state.has(*f)) && op.neg_pre.iter().all(|f| !state.has(*f))
    }

    /// Writes the successor of `state` under `op` into `out` (which must have
    /// [`GroundTask::words`] words). Conditions are evaluated on `state`; deletes are
    /// applied before adds, so an atom both added and deleted ends up true (PDDL semantics).
    pub fn apply_into(&self, op: &Operator, state: &[u64], out: &mut [u64]) {
        out.copy_from_slice(state);
        for f in &op.del {
            out.clear(*f);
        }
        let fired = |c: &CondEffect| {
            c.pre.iter().all(|f| state.has(*f)) && c.neg_pre.iter().all(|f| !state.has(*f))
        };
        for c in op.cond.iter().filter(|c| fired(c)) {
            for f in &c.del {
                out.clear(*f);
            }
        }
        for f in &op.add {
            out.set(*f);
        }
        for c in op.cond.iter().filter(|c| fired(c)) {
            for f in &c.add {
                out.set(*f);
            }
        }
        if !self.axioms.is_empty() {
            self.derive(out);
        }
    }

    /// Recomputes the derived facts of `state` from its other facts: all are cleared, then
    /// each stratum's axioms fire until none adds anything (the least fixpoint).
    pub fn derive(&self, state: &mut [u64]) {
        if self.axioms.is_empty() {
            return;
        }
        for f in &self.derived_facts {
            state.clear(*f);
        }
        let mut start = 0;
        while start < self.axioms.len() {
            let stratum = self.axioms[start].stratum;
            let end = start
                + self.axioms[start..]
                    .iter()
                    .position(|a| a.stratum != stratum)
                    .unwrap_or(self.axioms.len() - start);
            let layer = &self.axioms[start..end];
            loop {
                let mut changed = false;
                for a in layer {
                    if !state.has(a.head)
                        && a.pre.iter().all(|f| state.has(*f))
                        && a.neg_pre.iter().all(|f| !state.has(*f))
                    {
                        state.set(a.head);
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
            }
            start = end;
        }
    }

    /// The successor of `state` under `op` as a new vector.
    pub fn apply(&self, op: &Operator, state: &[u64]) -> Vec<u64> {
        let mut out = vec![0; state.len()];
        self.apply_into(op, state, &mut out);
        out
    }

    /// A state in which exactly the given fluent atoms hold.
    ///
    /// Atoms of static predicates must be among the statics the grounding assumed, and
    /// fluent atoms must be facts of this task; otherwise the task has to be ground again
    /// for this initial state and the offending atom is returned.
    pub fn state_from_atoms<'a>(
        &self,
        atoms: impl IntoIterator<Item = &'a GroundAtom>,
        is_static: impl Fn(&GroundAtom) -> bool,
    ) -> Result<Vec<u64>, GroundAtom> {
        let mut s = vec![0u64; self.words()];
        for a in atoms {
            if let Some(f) = self.fact(a) {
                s.set(f);
            } else if is_static(a) {
                if !self.statics.atoms.contains(a) {
                    return Err(a.clone());
                }
            } else {
                return Err(a.clone());
            }
        }
        self.derive(&mut s);
        Ok(s)
    }
}
