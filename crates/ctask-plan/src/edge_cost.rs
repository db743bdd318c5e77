//! The executed trace's edge costs, recomputed from each motion's waypoints under the model
//! the document names (`execution.edge_cost`), so a trace whose costs were not measured as
//! it says is a finding. The validator reads the model itself; it shares no code with the
//! runtime's cost model.

use std::collections::BTreeMap;

/// A cost model as a document writes it.
#[derive(Clone, Debug, PartialEq)]
pub enum CostModel {
    /// Euclidean joint-space length times the group's factor (1 when not listed).
    Length(BTreeMap<String, f64>),
    /// Per step the largest variable change, over the group's speed (1 when not listed).
    Duration(BTreeMap<String, f64>),
}

impl CostModel {
    /// `length`, `length:G=W,…`, `duration` or `duration:G=V,…`, every factor a positive
    /// finite number.
    pub fn read(text: &str) -> Result<CostModel, String> {
        let (kind, list) = text.split_once(':').unwrap_or((text, ""));
        let mut factors = BTreeMap::new();
        for item in list.split(',').filter(|s| !s.is_empty()) {
            let (g, v) = item
                .split_once('=')
                .ok_or_else(|| format!("`{item}` in the edge cost `{text}` is not GROUP=NUMBER"))?;
            let v: f64 = v
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite() && *v > 0.0)
                .ok_or_else(|| {
                    format!("`{item}` in the edge cost `{text}` is not a positive number")
                })?;
            factors.insert(g.to_string(), v);
        }
        match kind {
            "length" => Ok(CostModel::Length(factors)),
            "duration" => Ok(CostModel::Duration(factors)),
            _ => Err(format!(
                "the edge cost `{text}` is none of `length`, `length:…`, `duration`, `duration:…`"
            )),
        }
    }

    /// The cost of `group` driven along `path`, whose consecutive differences per variable
    /// `diff(i, a, b)` gives (the short way for a wrapping variable).
    pub fn motion(
        &self,
        group: &str,
        path: &[Vec<f64>],
        diff: impl Fn(usize, f64, f64) -> f64,
    ) -> f64 {
        let steps = path.windows(2).map(|w| {
            w[0].iter()
                .zip(&w[1])
                .enumerate()
                .map(|(i, (a, b))| diff(i, *a, *b))
                .collect::<Vec<f64>>()
        });
        match self {
            CostModel::Length(f) => {
                let len: f64 = steps
                    .map(|d| d.iter().map(|x| x * x).sum::<f64>().sqrt())
                    .sum();
                len * f.get(group).copied().unwrap_or(1.0)
            }
            CostModel::Duration(f) => {
                let t: f64 = steps
                    .map(|d| d.iter().fold(0.0f64, |m, x| m.max(x.abs())))
                    .sum();
                t / f.get(group).copied().unwrap_or(1.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_models_measure_as_documented() {
        let path = vec![vec![0.0, 0.0], vec![3.0, 4.0]];
        let d = |_: usize, a: f64, b: f64| b - a;
        assert_eq!(
            CostModel::read("length").unwrap().motion("g", &path, d),
            5.0
        );
        assert_eq!(
            CostModel::read("length:g=3").unwrap().motion("g", &path, d),
            15.0
        );
        assert_eq!(
            CostModel::read("length:h=3").unwrap().motion("g", &path, d),
            5.0
        );
        assert_eq!(
            CostModel::read("duration:g=2")
                .unwrap()
                .motion("g", &path, d),
            2.0
        );
        assert_eq!(
            CostModel::read("duration").unwrap().motion("g", &path, d),
            4.0
        );
    }

    #[test]
    fn a_malformed_model_is_an_error() {
        for t in [
            "",
            "speed",
            "length:g",
            "length:g=0",
            "duration:g=nan",
            "length:g=-2",
        ] {
            assert!(CostModel::read(t).is_err(), "{t}");
        }
    }
}
