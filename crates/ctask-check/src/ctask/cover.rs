//! What the PDDL types of a binding cover, and whether one entity type fits another.
//!
//! A PDDL type covers what its `type` line maps into it and everything its subtypes cover.
//! The covered sets are built once per binding, subtypes first. A type that adds nothing
//! of its own to what a single subtype covers shares that subtype's class list, so a long
//! chain of subtypes above one bound leaf holds a single list. Only a type that merges
//! lists of its own builds a new one, and the class entries built that way are counted
//! against [`COVER_BUDGET`]: a chain of thousands of types that each name a class of their
//! own covers a number of classes that grows with the square of its length.

use std::cmp::Reverse;
use std::sync::Arc;

use crate::model::{Classes, EntityKind, EntityType};

/// Class entries one check builds for the covered sets of all its bindings.
pub const COVER_BUDGET: usize = 1 << 22;

/// For each type (by index), what it covers, given its subtypes (`children`) and what its
/// own `type` line maps into it (`direct`, kinds sorted). `None` once more than `budget`
/// class entries would be built; `budget` is what is left afterwards.
pub fn covered_types(
    children: &[Vec<usize>],
    direct: &[EntityType],
    budget: &mut usize,
) -> Option<Vec<EntityType>> {
    let n = children.len();
    // Children before parents: a type is ready once all its subtypes are.
    let mut waiting: Vec<usize> = children.iter().map(Vec::len).collect();
    let mut parents: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (p, cs) in children.iter().enumerate() {
        for &c in cs {
            parents[c].push(p);
        }
    }
    let mut ready: Vec<usize> = (0..n).filter(|&t| waiting[t] == 0).collect();
    let mut covered: Vec<Option<EntityType>> = vec![None; n];
    let mut done = 0;
    while done < n {
        let t = match ready.pop() {
            Some(t) => t,
            // A cycle, which the lowering has already broken; should one remain, its types
            // take what their finished subtypes cover.
            None => match covered.iter().position(Option::is_none) {
                Some(t) => t,
                None => break,
            },
        };
        if covered[t].is_some() {
            continue;
        }
        let mut kinds = direct[t].kinds.clone();
        let mut lists: Vec<&Classes> = vec![&direct[t].classes];
        for &c in &children[t] {
            if let Some(ct) = &covered[c] {
                kinds.extend(ct.kinds.iter().copied());
                lists.push(&ct.classes);
            }
        }
        kinds.sort_by_key(|k| *k as u8);
        kinds.dedup();
        let classes = merge(lists, budget)?;
        covered[t] = Some(EntityType { kinds, classes });
        done += 1;
        for &p in &parents[t] {
            waiting[p] -= 1;
            if waiting[p] == 0 {
                ready.push(p);
            }
        }
    }
    Some(covered.into_iter().map(Option::unwrap_or_default).collect())
}

/// The union of `lists`. When one list holds all the others, it is shared; otherwise the
/// entries of the new list are taken from `budget`.
pub fn merge(mut lists: Vec<&Classes>, budget: &mut usize) -> Option<Classes> {
    lists.retain(|l| !l.is_empty());
    lists.sort_by_key(|l| Reverse(l.len()));
    lists.dedup_by(|a, b| a.same(b));
    let Some((&largest, rest)) = lists.split_first() else {
        return Some(Classes::default());
    };
    if rest.is_empty() {
        return Some(largest.clone());
    }
    // The smaller lists are gathered and sorted together, then merged into the largest:
    // many small subtypes (a flat hierarchy) cost a sort of their classes, a long list and
    // a short one a single merge.
    let small: usize = rest.iter().map(|l| l.len()).sum();
    let cost = largest.len() + small;
    if cost > *budget {
        return None;
    }
    *budget -= cost;
    let others: Vec<Arc<str>> = rest
        .iter()
        .flat_map(|l| l.names().iter().cloned())
        .collect();
    Some(largest.union(&Classes::new(others)))
}

/// A bit per entity kind, and one for a class no world gives a kind to.
pub type KindMask = u8;

/// The mask of a class no world declares: it fits only where it is named.
pub const UNDECLARED: KindMask = 1 << 4;

pub fn kind_bit(k: EntityKind) -> KindMask {
    1 << (k as u8)
}

pub fn kind_mask(kinds: &[EntityKind]) -> KindMask {
    kinds.iter().fold(0, |m, k| m | kind_bit(*k))
}

/// Lists shorter than this are compared class by class.
pub const SHORT: usize = 32;

/// How many classes of a long list have each kind mask (the kinds its entities are of in
/// all worlds).
pub type MaskCounts = [u32; 32];

/// True when every class of `sub` is one of `sup`'s classes or only ever of kinds `sup`
/// admits. `mask` gives a class's kinds; `counts` gives, for a long `sub`, how many of its
/// classes have each mask. The work is bounded by the shorter list: a long `sub` is
/// compared through `sup`'s classes, since every class it holds that `sup` admits by name
/// only must be among them.
pub fn classes_fit(
    sub: &Classes,
    sup: &Classes,
    sup_kinds: KindMask,
    mask: &dyn Fn(&str) -> KindMask,
    counts: &dyn Fn(&Classes) -> MaskCounts,
) -> bool {
    if sub.is_empty() || sub.same(sup) {
        return true;
    }
    let admitted = |m: KindMask| m & !sup_kinds == 0;
    if sub.len() <= SHORT || sub.len() <= sup.len() {
        return sub.iter().all(|c| admitted(mask(c)) || sup.contains(c));
    }
    let counts = counts(sub);
    let needed: u64 = (0..counts.len())
        .filter(|&m| !admitted(m as KindMask))
        .map(|m| u64::from(counts[m]))
        .sum();
    if needed == 0 {
        return true;
    }
    if needed > sup.len() as u64 {
        return false;
    }
    let found = sup
        .iter()
        .filter(|c| !admitted(mask(c)) && sub.contains(c))
        .count();
    found as u64 == needed
}

/// The [`MaskCounts`] of `classes`.
pub fn mask_counts(classes: &Classes, mask: &dyn Fn(&str) -> KindMask) -> MaskCounts {
    let mut counts = [0u32; 32];
    for c in classes.iter() {
        counts[usize::from(mask(c) & 31)] += 1;
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ty(kinds: &[EntityKind], classes: &[&str]) -> EntityType {
        EntityType {
            kinds: kinds.to_vec(),
            classes: Classes::new(classes.iter().map(|c| Arc::from(*c)).collect()),
        }
    }

    #[test]
    fn a_type_covers_its_subtypes() {
        // 0 = object; 1, 2 under 0; 3 under 1 and 2.
        let children = vec![vec![1, 2], vec![3], vec![3], vec![]];
        let direct = vec![
            ty(&[], &[]),
            ty(&[], &["cup"]),
            ty(&[EntityKind::Surface], &[]),
            ty(&[], &["glass", "bowl"]),
        ];
        let mut budget = 100;
        let c = covered_types(&children, &direct, &mut budget).unwrap();
        let names = |t: &EntityType| t.classes.iter().map(String::from).collect::<Vec<_>>();
        assert_eq!(names(&c[3]), ["bowl", "glass"]);
        assert_eq!(names(&c[1]), ["bowl", "cup", "glass"]);
        assert_eq!(names(&c[2]), ["bowl", "glass"]);
        assert_eq!(c[2].kinds, [EntityKind::Surface]);
        assert_eq!(names(&c[0]), ["bowl", "cup", "glass"]);
        assert_eq!(c[0].kinds, [EntityKind::Surface]);
        // Type 2 adds no class of its own, so it shares its subtype's list.
        assert!(c[2].classes.same(&c[3].classes));
        assert!(budget < 100);
    }

    #[test]
    fn a_chain_above_one_leaf_shares_one_list() {
        let n = 10_000;
        let children: Vec<Vec<usize>> = (0..n)
            .map(|i| if i + 1 < n { vec![i + 1] } else { vec![] })
            .collect();
        let mut direct = vec![EntityType::default(); n];
        direct[n - 1] = ty(&[], &["glass"]);
        let mut budget = 0;
        let c = covered_types(&children, &direct, &mut budget).unwrap();
        assert!(c.iter().all(|t| t.classes.same(&c[n - 1].classes)));
    }

    #[test]
    fn a_chain_of_classes_runs_out_of_budget() {
        let n = 3_000;
        let children: Vec<Vec<usize>> = (0..n)
            .map(|i| if i + 1 < n { vec![i + 1] } else { vec![] })
            .collect();
        let names: Vec<String> = (0..n).map(|i| format!("c{i}")).collect();
        let direct: Vec<EntityType> = names.iter().map(|c| ty(&[], &[c.as_str()])).collect();
        // About n²/2 entries are needed.
        let mut budget = n * n / 4;
        assert!(covered_types(&children, &direct, &mut budget).is_none());
        let mut budget = n * n;
        let c = covered_types(&children, &direct, &mut budget).unwrap();
        assert_eq!(c[0].classes.len(), n);
        assert_eq!(c[n - 1].classes.len(), 1);
    }

    #[test]
    fn long_and_short_lists_fit_alike() {
        // Classes c0..c99: even ones are objects, odd ones surfaces, c7 undeclared.
        let mask = |c: &str| -> KindMask {
            let i: usize = c[1..].parse().unwrap();
            if i == 7 {
                UNDECLARED
            } else if i % 2 == 0 {
                kind_bit(EntityKind::Object)
            } else {
                kind_bit(EntityKind::Surface)
            }
        };
        let counts = |c: &Classes| mask_counts(c, &mask);
        let all: Vec<String> = (0..100).map(|i| format!("c{i}")).collect();
        let refs: Vec<&str> = all.iter().map(String::as_str).collect();
        let long = ty(&[], &refs);
        let odd: Vec<&str> = refs
            .iter()
            .copied()
            .filter(|c| mask(c) != kind_bit(EntityKind::Object))
            .collect();
        let object = kind_bit(EntityKind::Object);
        let fits = |sub: &EntityType, sup: &EntityType, sk| {
            let fast = classes_fit(&sub.classes, &sup.classes, sk, &mask, &counts);
            let slow = sub
                .classes
                .iter()
                .all(|c| mask(c) & !sk == 0 || sup.classes.contains(c));
            assert_eq!(fast, slow);
            fast
        };
        // Objects admit the even classes; the odd ones and c7 must be named.
        assert!(fits(&long, &ty(&[], &odd), object));
        assert!(!fits(&long, &ty(&[], &odd[1..]), object));
        assert!(!fits(&long, &ty(&[], &["c1"]), object));
        assert!(fits(&long, &long, 0));
        assert!(!fits(&long, &ty(&[], &odd), 0));
        let surfaces = kind_mask(&[EntityKind::Object, EntityKind::Surface]);
        assert!(!fits(&long, &ty(&[], &[]), surfaces));
        assert!(fits(&long, &ty(&[], &["c7"]), surfaces));
        assert!(fits(&ty(&[], &["c2", "c7"]), &ty(&[], &["c7"]), object));
    }
}
