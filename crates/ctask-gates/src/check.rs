//! Re-checks a gate plan document on its own: nothing here is shared with the generator or
//! the search that wrote it. A solved document must cross every wall once, each crossing
//! within a gate of its wall and within the step of the height before it (the start
//! first); every listed transition must say truly whether it lands in a gate, stay within
//! the step, and start from the start or from a height an earlier valid transition
//! reached; and the transitions must be as many as the iterations.

use crate::document::{FORMAT, GateDocument};

/// What the check found: empty when the document holds.
pub fn check(doc: &GateDocument) -> Vec<String> {
    let mut problems = Vec::new();
    if doc.format != FORMAT {
        problems.push(format!("the format is `{}`, not `{FORMAT}`", doc.format));
        return problems;
    }
    if !(doc.step.is_finite() && doc.step >= 0.0) {
        problems.push(format!("the step {} is not a number at least 0", doc.step));
        return problems;
    }
    let in_gate = |wall: usize, q: f64| {
        doc.walls
            .get(wall)
            .is_some_and(|w| w.gates.iter().any(|[lo, hi]| *lo <= q && q <= *hi))
    };
    let near = |p: f64, q: f64| (q - p).abs() <= doc.step && (0.0..=1.0).contains(&q);
    if doc.solved {
        if doc.crossings.len() != doc.walls.len() {
            problems.push(format!(
                "{} crossings for {} walls",
                doc.crossings.len(),
                doc.walls.len()
            ));
        }
        let mut p = doc.start;
        for (i, &q) in doc.crossings.iter().enumerate() {
            if !in_gate(i, q) {
                problems.push(format!(
                    "crossing {} at {q} is in no gate of wall {}",
                    i + 1,
                    i + 1
                ));
            }
            if !near(p, q) {
                problems.push(format!(
                    "crossing {} at {q} is more than the step {} from {p}",
                    i + 1,
                    doc.step
                ));
            }
            p = q;
        }
    } else if !doc.crossings.is_empty() {
        problems.push("an unsolved document lists crossings".into());
    }
    if doc.transitions.len() as u64 != doc.iterations {
        problems.push(format!(
            "{} transitions for {} iterations",
            doc.transitions.len(),
            doc.iterations
        ));
    }
    // The heights reached so far on each wall, the start on wall 0.
    let mut reached: Vec<Vec<f64>> = vec![Vec::new(); doc.walls.len() + 1];
    reached[0].push(doc.start);
    for (k, t) in doc.transitions.iter().enumerate() {
        if t.wall >= doc.walls.len() {
            problems.push(format!("transition {k} starts beyond the last wall"));
            continue;
        }
        if !reached[t.wall].contains(&t.from) {
            problems.push(format!(
                "transition {k} starts at {} on wall {}, which no earlier transition reached",
                t.from, t.wall
            ));
        }
        if !near(t.from, t.to) {
            problems.push(format!("transition {k} moves further than the step"));
        }
        if in_gate(t.wall, t.to) != t.valid {
            problems.push(format!(
                "transition {k} to {} on wall {} is marked {} but is {}",
                t.to,
                t.wall + 1,
                if t.valid { "valid" } else { "invalid" },
                if t.valid { "in no gate" } else { "in a gate" }
            ));
        }
        if t.valid {
            reached[t.wall + 1].push(t.to);
        }
        if problems.len() >= 20 {
            break;
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::{RunInfo, document};
    use crate::world::{Spec, world_seed};

    fn doc() -> GateDocument {
        let world = Spec {
            walls: 3,
            step: 0.3,
        }
        .generate(world_seed(2, 0))
        .expect("feasible")
        .world;
        let policy = ctask_core::policy::by_name("normalized").expect("a policy");
        let (trial, samples) = crate::run_logged(&world, policy, 10_000, 1);
        let info = RunInfo {
            source: "t.ctask".into(),
            task: "t".into(),
            world_seed: 2,
            seed: 1,
            policy: "normalized".into(),
            focus: 0.0,
            budget: 10_000,
        };
        document(&world, info, &trial, &samples)
    }

    #[test]
    fn a_written_document_checks_and_survives_json() {
        let d = doc();
        assert!(d.solved);
        assert_eq!(d.crossings.len(), 3);
        assert_eq!(check(&d), Vec::<String>::new());
        let back = GateDocument::from_json(&d.to_json_pretty()).expect("JSON");
        assert_eq!(check(&back), Vec::<String>::new());
    }

    #[test]
    fn corruptions_are_named() {
        let mut d = doc();
        d.crossings[1] = 2.0;
        assert!(check(&d).iter().any(|p| p.contains("crossing 2")));
        let mut d = doc();
        d.crossings.pop();
        assert!(
            check(&d)
                .iter()
                .any(|p| p.contains("2 crossings for 3 walls"))
        );
        let mut d = doc();
        d.transitions[0].valid = !d.transitions[0].valid;
        assert!(check(&d).iter().any(|p| p.contains("transition 0")));
        let mut d = doc();
        d.step = 0.01;
        assert!(!check(&d).is_empty());
    }
}
