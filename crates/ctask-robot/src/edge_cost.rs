//! What the executor pays for an edge of the trajectory tree (thesis §6.1): a motion's
//! joint-space path length, optionally weighted per group, or the time it takes when each
//! group moves at its own speed. Attach, detach and a set fact move nothing and cost nothing.
//!
//! The model is written `length`, `length:G=W,…` (group G's length counts W times; groups
//! not listed count once) or `duration:G=V,…` (group G moves V cost units per second, 1 when
//! not listed; a step between two waypoints takes its largest change of one variable over V,
//! since the group's joints move together and the slowest one sets the time). Lengths are
//! Euclidean in the group's variables and times use the largest change; both take wrapping
//! variables the short way.

use ctask_geom::Robot;
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};
use std::fmt;

/// How an edge's cost is measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum EdgeCost {
    /// Joint-space path length, every group alike.
    #[default]
    Length,
    /// Joint-space path length times the group's weight (1 for a group not listed).
    WeightedLength(BTreeMap<String, f64>),
    /// Seconds at the group's speed in cost units per second (1 for a group not listed).
    Duration(BTreeMap<String, f64>),
}

impl EdgeCost {
    /// Reads `length`, `length:G=W,…` or `duration:G=V,…`. Every factor must be a positive
    /// finite number and every group named once; the names are checked against a robot by
    /// [`EdgeCost::check_groups`].
    pub fn parse(spec: &str) -> Result<EdgeCost, String> {
        let (kind, rest) = match spec.split_once(':') {
            Some((k, r)) => (k.trim(), Some(r)),
            None => (spec.trim(), None),
        };
        let factors = |rest: &str, what: &str| -> Result<BTreeMap<String, f64>, String> {
            let mut map = BTreeMap::new();
            for part in rest.split(',').map(str::trim).filter(|p| !p.is_empty()) {
                let Some((g, v)) = part.split_once('=') else {
                    return Err(format!("`{part}` is not GROUP={what} (e.g. `base=2`)"));
                };
                let g = g.trim();
                let v: f64 = v
                    .trim()
                    .parse()
                    .map_err(|_| format!("the {what} of `{g}` is `{}`, not a number", v.trim()))?;
                if !(v.is_finite() && v > 0.0) {
                    return Err(format!(
                        "the {what} of `{g}` is {v}; it must be a positive number"
                    ));
                }
                if g.is_empty() {
                    return Err(format!("`{part}` names no group"));
                }
                if map.insert(g.to_string(), v).is_some() {
                    return Err(format!("group `{g}` is given twice"));
                }
            }
            if map.is_empty() {
                return Err(format!("`{spec}` gives no GROUP={what} after the colon"));
            }
            Ok(map)
        };
        match (kind, rest) {
            ("length", None) => Ok(EdgeCost::Length),
            ("length", Some(r)) => Ok(EdgeCost::WeightedLength(factors(r, "weight")?)),
            ("duration", None) => Ok(EdgeCost::Duration(BTreeMap::new())),
            ("duration", Some(r)) => Ok(EdgeCost::Duration(factors(r, "speed")?)),
            _ => Err(format!(
                "unknown edge cost `{spec}`: write `length`, `length:GROUP=WEIGHT,…` or `duration:GROUP=SPEED,…`"
            )),
        }
    }

    /// Every group the model names must be one of `robot`'s.
    pub fn check_groups(&self, robot: &Robot) -> Result<(), String> {
        let map = match self {
            EdgeCost::Length => return Ok(()),
            EdgeCost::WeightedLength(m) | EdgeCost::Duration(m) => m,
        };
        for g in map.keys() {
            if robot.group_by_name(g).is_none() {
                let known: Vec<&str> = robot.groups().iter().map(|g| g.name.as_str()).collect();
                return Err(format!(
                    "the edge cost names group `{g}`, but the robot's groups are {}",
                    known.join(", ")
                ));
            }
        }
        Ok(())
    }

    /// The cost of driving `group` along `path`, whose waypoints hold the group's variables
    /// in order (`vars[i]` is the robot variable at position i; `wraps(v)` whether variable v
    /// wraps at ±π).
    pub fn motion(
        &self,
        group: &str,
        vars: &[usize],
        path: &[Vec<f64>],
        wraps: impl Fn(usize) -> bool,
    ) -> f64 {
        let step = |a: &[f64], b: &[f64], i: usize| {
            let d = b[i] - a[i];
            if wraps(vars[i]) {
                (d + PI).rem_euclid(TAU) - PI
            } else {
                d
            }
        };
        // A waypoint shorter than the group (never written by the planners) counts only
        // the variables it has.
        let n = vars.len().min(path.iter().map(Vec::len).min().unwrap_or(0));
        let length = |w: &[Vec<f64>]| -> f64 {
            (0..n)
                .map(|i| step(&w[0], &w[1], i).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let largest = |w: &[Vec<f64>]| -> f64 {
            (0..n)
                .map(|i| step(&w[0], &w[1], i).abs())
                .fold(0.0, f64::max)
        };
        match self {
            EdgeCost::Length => path.windows(2).map(length).sum(),
            EdgeCost::WeightedLength(w) => {
                w.get(group).copied().unwrap_or(1.0) * path.windows(2).map(length).sum::<f64>()
            }
            EdgeCost::Duration(s) => {
                path.windows(2).map(largest).sum::<f64>() / s.get(group).copied().unwrap_or(1.0)
            }
        }
    }
}

/// Written as [`EdgeCost::parse`] reads it, so a document records the model it was
/// measured with.
impl fmt::Display for EdgeCost {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |m: &BTreeMap<String, f64>| {
            m.iter()
                .map(|(g, v)| format!("{g}={v}"))
                .collect::<Vec<_>>()
                .join(",")
        };
        match self {
            EdgeCost::Length => write!(f, "length"),
            EdgeCost::WeightedLength(m) => write!(f, "length:{}", list(m)),
            EdgeCost::Duration(m) if m.is_empty() => write!(f, "duration"),
            EdgeCost::Duration(m) => write!(f, "duration:{}", list(m)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> Vec<Vec<f64>> {
        // Variables 0 and 1 belong to the group; variable 2 is another group's.
        vec![
            vec![0.0, 0.0, 5.0],
            vec![3.0, 4.0, 9.0],
            vec![3.0, 4.0, 0.0],
        ]
    }

    #[test]
    fn length_is_euclidean_in_the_groups_variables() {
        let c = EdgeCost::Length.motion("arm", &[0, 1], &path(), |_| false);
        assert_eq!(c, 5.0);
    }

    #[test]
    fn a_weight_scales_its_group_and_no_other() {
        let m = EdgeCost::parse("length:arm=2,base=10").unwrap();
        assert_eq!(m.motion("arm", &[0, 1], &path(), |_| false), 10.0);
        assert_eq!(
            EdgeCost::parse("length:base=10")
                .unwrap()
                .motion("arm", &[0, 1], &path(), |_| false),
            5.0
        );
    }

    #[test]
    fn a_duration_is_the_slowest_variable_over_the_speed() {
        let m = EdgeCost::parse("duration:arm=0.5").unwrap();
        // The step changes variable 0 by 3 and variable 1 by 4: 4 units at 0.5 per second.
        assert_eq!(m.motion("arm", &[0, 1], &path(), |_| false), 8.0);
        assert_eq!(
            EdgeCost::parse("duration")
                .unwrap()
                .motion("arm", &[0, 1], &path(), |_| false),
            4.0
        );
    }

    #[test]
    fn wrapping_variables_go_the_short_way() {
        let p = vec![vec![0.0, 3.0], vec![0.0, -3.0]];
        // Position 1 is robot variable 7, the one that wraps.
        let c = EdgeCost::Length.motion("base", &[2, 7], &p, |v| v == 7);
        assert!((c - (TAU - 6.0)).abs() < 1e-12, "{c}");
    }

    #[test]
    fn the_written_form_reads_back() {
        for s in [
            "length",
            "length:arm=2,base=0.5",
            "duration",
            "duration:base=0.25",
        ] {
            assert_eq!(EdgeCost::parse(s).unwrap().to_string(), s);
        }
    }

    #[test]
    fn bad_specifications_are_refused_with_a_reason() {
        for (s, part) in [
            ("speed", "unknown edge cost"),
            ("length:", "gives no"),
            ("length:arm", "not GROUP=weight"),
            ("length:arm=x", "not a number"),
            ("duration:arm=0", "positive"),
            ("duration:arm=inf", "positive"),
            ("duration:arm=-1", "positive"),
            ("length:arm=1,arm=2", "twice"),
            ("length:=2", "names no group"),
        ] {
            let e = EdgeCost::parse(s).unwrap_err();
            assert!(e.contains(part), "{s}: {e}");
        }
    }
}
