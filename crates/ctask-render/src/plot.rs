//! The plots of the experiment commands, as SVG through plotters. The experiments hand over
//! plain numbers (`Figure`, `Distributions`); this module decides only how they look.
//!
//! The strategy comparison has two panels, after thesis Figs. 5.3 and 5.4: the share of
//! trials solved within each iteration budget, on a logarithmic budget axis because the
//! strategies differ by orders of magnitude, and the mean iterations per trial with ±σ
//! error bars.
//!
//! The scaling plot (the table-clearing task with n glasses) has one panel on log-log
//! axes: every run as a faint dot, the median planning time per n with bars from p10 to
//! p90 (nearest rank; an unsolved run counts as slower than any solved one and is drawn as
//! a cross at the top), the least-squares fit t = a·n^b over the medians dashed, and a
//! slope-2 line through the first median dotted, the "no worse than quadratic" target.
//!
//! The interleaving comparison has one panel, after thesis Fig. 6.3: the distribution of
//! the execution cost after planning per traversal, a box over the quartiles with the
//! median, whiskers to the farthest trials within 1.5 interquartile ranges, the mean, and
//! every trial as a dot beside it, since thirty trials are few enough to show.

use crate::error::RenderError;
use crate::style::{FONT, colour};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// A strategy's numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub name: String,
    /// The success rate against the budget: the corners of a step function, budgets
    /// increasing from 1.
    pub success: Vec<(f64, f64)>,
    /// Mean and standard deviation of the iterations per trial.
    pub mean: f64,
    pub sigma: f64,
}

/// A strategy comparison: a title naming the sweep, the largest budget, one series per
/// strategy in the order of the legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub title: String,
    pub budget: u64,
    pub series: Vec<Series>,
}

const SIZE: (u32, u32) = (1280, 560);

/// The strategy comparison `fig` as SVG text.
pub fn strategies(fig: &Figure) -> Result<String, RenderError> {
    let mut svg = String::new();
    draw(fig, &mut svg).map_err(|e| RenderError::Draw(e.to_string()))?;
    Ok(svg)
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn draw(fig: &Figure, svg: &mut String) -> DrawResult {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&fig.title, (FONT, 24))?;
    let (left, right) = root.split_horizontally(SIZE.0 * 11 / 20);
    success_panel(fig, &left)?;
    iterations_panel(fig, &right)?;
    root.present()?;
    Ok(())
}

fn success_panel(fig: &Figure, area: &DrawingArea<SVGBackend, Shift>) -> DrawResult {
    // A log axis needs a range of more than one point.
    let top = (fig.budget.max(2)) as f64;
    let mut chart = ChartBuilder::on(area)
        .margin(18)
        .x_label_area_size(50)
        .y_label_area_size(64)
        .caption("Success rate against the iteration budget", (FONT, 19))
        .build_cartesian_2d((1f64..top).log_scale(), 0f64..1.02)?;
    chart
        .configure_mesh()
        .x_desc("iteration budget")
        .y_desc("share of trials solved")
        .x_label_formatter(&|x| format!("{x}"))
        .y_label_formatter(&|y| format!("{y:.1}"))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    for (i, s) in fig.series.iter().enumerate() {
        let c = colour(i);
        chart
            .draw_series(LineSeries::new(
                s.success.iter().copied(),
                c.stroke_width(2),
            ))?
            .label(&s.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

fn iterations_panel(fig: &Figure, area: &DrawingArea<SVGBackend, Shift>) -> DrawResult {
    // A segmented range a..b holds the b − a + 1 segments a to b, one per strategy; a lone
    // strategy gets an empty segment on either side, which centres it.
    let (first, last) = match fig.series.len() {
        0 | 1 => (-1, 1),
        n => (0, n as i32 - 1),
    };
    // A trial costs between 0 and budget + 1 iterations: the bars stop at those bounds.
    let ceiling = fig.budget as f64 + 1.0;
    let high = fig
        .series
        .iter()
        .map(|s| (s.mean + s.sigma).min(ceiling))
        .fold(1.0, f64::max);
    let mut chart = ChartBuilder::on(area)
        .margin(18)
        .x_label_area_size(50)
        .y_label_area_size(72)
        .caption("Iterations per trial (mean ± σ)", (FONT, 19))
        .build_cartesian_2d((first..last).into_segmented(), 0f64..high * 1.08)?;
    let names: Vec<String> = fig.series.iter().map(|s| s.name.clone()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("strategy (an unsolved trial counts as budget + 1)")
        .y_desc("iterations")
        .y_label_formatter(&|y| format!("{y:.0}"))
        .x_labels(names.len().max(1))
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => usize::try_from(*i)
                .ok()
                .and_then(|i| names.get(i).cloned())
                .unwrap_or_default(),
            _ => String::new(),
        })
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    for (i, s) in fig.series.iter().enumerate() {
        let c = colour(i);
        let x = SegmentValue::CenterOf(i as i32);
        let low = (s.mean - s.sigma).max(0.0);
        // The bar marks the mean with a filled dot of half its width.
        chart.draw_series(std::iter::once(ErrorBar::new_vertical(
            x,
            low,
            s.mean,
            (s.mean + s.sigma).min(ceiling),
            c.filled().stroke_width(2),
            14,
        )))?;
    }
    Ok(())
}

/// One traversal's trials.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub name: String,
    pub values: Vec<f64>,
}

/// A comparison of distributions: a title naming the sweep, one sample per traversal in
/// the order of the axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Distributions {
    pub title: String,
    pub series: Vec<Sample>,
}

/// The comparison of distributions `fig` as SVG text.
pub fn distributions(fig: &Distributions) -> Result<String, RenderError> {
    let mut svg = String::new();
    draw_distributions(fig, &mut svg).map_err(|e| RenderError::Draw(e.to_string()))?;
    Ok(svg)
}

/// The quantile `p` of sorted `v` by linear interpolation between order statistics.
fn quantile(v: &[f64], p: f64) -> f64 {
    match v.len() {
        0 => 0.0,
        n => {
            let h = p * (n - 1) as f64;
            let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
            v[lo] + (h - lo as f64) * (v[hi] - v[lo])
        }
    }
}

fn draw_distributions(fig: &Distributions, svg: &mut String) -> DrawResult {
    const BOX_SIZE: (u32, u32) = (960, 600);
    let root = SVGBackend::with_string(svg, BOX_SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&fig.title, (FONT, 22))?;
    let n = fig.series.len().max(1);
    // The costs of one task lie close together: the axis spans them, not zero to them, so
    // that the boxes are tall enough to compare.
    let all = || fig.series.iter().flat_map(|s| s.values.iter().copied());
    let (min, max) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let (min, max) = if min <= max { (min, max) } else { (0.0, 1.0) };
    let pad = ((max - min) * 0.08).max(1.0);
    let (low, high) = ((min - pad).max(0.0), max + pad);
    // Traversal i sits at x = i; a plain axis (not a segmented one) lets the dots stand
    // beside the box.
    let mut chart = ChartBuilder::on(&root)
        .margin(18)
        .x_label_area_size(70)
        .y_label_area_size(72)
        .caption(
            "Execution cost after planning per traversal (solved trials)",
            (FONT, 19),
        )
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), low..high)?;
    let names: Vec<String> = fig.series.iter().map(|s| s.name.clone()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("box: quartiles and median; whiskers: 1.5 IQR; ×: mean; dots: trials")
        .y_desc("cost after planning (rad and m of joint-space path)")
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                names.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| format!("{y:.1}"))
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 16))
        .draw()?;
    for (i, s) in fig.series.iter().enumerate() {
        let c = colour(i);
        let x = i as f64;
        let mut v = s.values.clone();
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            continue;
        }
        let (q1, med, q3) = (quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75));
        let reach = 1.5 * (q3 - q1);
        let bottom = v.iter().copied().find(|&y| y >= q1 - reach).unwrap_or(q1);
        let top = v
            .iter()
            .rev()
            .copied()
            .find(|&y| y <= q3 + reach)
            .unwrap_or(q3);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let (bx0, bx1) = (x - 0.28, x + 0.02);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(bx0, q1), (bx1, q3)],
            c.mix(0.25).filled(),
        )))?;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(bx0, q1), (bx1, q3)],
            c.stroke_width(2),
        )))?;
        let mid = (bx0 + bx1) / 2.0;
        let cap = 0.07;
        for seg in [
            vec![(bx0, med), (bx1, med)],
            vec![(mid, q3), (mid, top)],
            vec![(mid, q1), (mid, bottom)],
            vec![(mid - cap, top), (mid + cap, top)],
            vec![(mid - cap, bottom), (mid + cap, bottom)],
        ] {
            chart.draw_series(std::iter::once(PathElement::new(seg, c.stroke_width(2))))?;
        }
        chart.draw_series(std::iter::once(Cross::new(
            (mid, mean),
            6,
            BLACK.stroke_width(2),
        )))?;
        // The trials as dots to the right of the box, spread sideways by a fixed sequence
        // so that equal costs stay visible and the picture is the same on every run.
        chart.draw_series(v.iter().enumerate().map(|(j, &y)| {
            let spread = ((j as f64 * 0.618_034) % 1.0) * 0.22;
            Circle::new((x + 0.1 + spread, y), 4, c.mix(0.7).filled())
        }))?;
    }
    root.present()?;
    Ok(())
}

/// One run of a scaling sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    pub n: u64,
    /// The planning time in seconds; `None` for an unsolved run.
    pub seconds: Option<f64>,
}

/// A scaling sweep: a title, the runs, and a note for the x axis (what each n holds).
#[derive(Clone, Debug, PartialEq)]
pub struct Scaling {
    pub title: String,
    pub x_note: String,
    pub runs: Vec<Run>,
}

/// The median, counting an unsolved run (infinite) as larger than any solved one.
fn median(v: &[f64]) -> f64 {
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The nearest-rank percentile of sorted `v`: the smallest value with at least `p` % of
/// the values at or below it.
fn nearest_rank(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let k = ((p / 100.0 * v.len() as f64).ceil() as usize).max(1);
    v[k.min(v.len()) - 1]
}

/// The least-squares fit of log t = log a + b log n; `None` for fewer than two distinct n.
pub fn fit_power(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let k = points.len() as f64;
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().map(|&(n, t)| (n.ln(), t.ln())).unzip();
    let (mx, my) = (xs.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    if points.len() < 2 || sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let b = sxy / sxx;
    Some(((my - b * mx).exp(), b))
}

/// The scaling sweep `fig` as SVG text; the error says when there is nothing to draw.
pub fn scaling(fig: &Scaling) -> Result<String, RenderError> {
    let mut ns: Vec<u64> = fig.runs.iter().map(|r| r.n).filter(|&n| n > 0).collect();
    ns.sort_unstable();
    ns.dedup();
    let solved: Vec<f64> = fig
        .runs
        .iter()
        .filter_map(|r| r.seconds)
        .filter(|t| t.is_finite() && *t > 0.0)
        .collect();
    if ns.is_empty() || solved.is_empty() {
        return Err(RenderError::Input(
            "the table has no solved run with a positive n and planning time to plot".into(),
        ));
    }
    let mut svg = String::new();
    draw_scaling(fig, &ns, &solved, &mut svg).map_err(|e| RenderError::Draw(e.to_string()))?;
    Ok(svg)
}

fn draw_scaling(fig: &Scaling, ns: &[u64], solved: &[f64], svg: &mut String) -> DrawResult {
    let top = solved.iter().copied().fold(0.0, f64::max) * 2.5;
    let low = solved.iter().copied().fold(f64::INFINITY, f64::min) / 1.6;
    let (n0, n1) = (ns[0] as f64, ns[ns.len() - 1] as f64);
    let root = SVGBackend::with_string(svg, (1020, 624)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .margin(18)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .caption(&fig.title, (FONT, 19))
        .build_cartesian_2d(
            // The axis is labelled at the n the sweep ran, not at a log scale's own ticks.
            (n0 / 1.25..n1 * 1.25)
                .log_scale()
                .with_key_points(ns.iter().map(|&n| n as f64).collect()),
            (low..top * 1.3).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc(&fig.x_note)
        .y_desc("planning time per run (s, log scale)")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y}"))
        .light_line_style(WHITE)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .draw()?;
    let blue = colour(0);
    let mut medians = Vec::new();
    let mut first = true;
    let mut first_fail = true;
    for &n in ns {
        let mut ts: Vec<f64> = fig
            .runs
            .iter()
            .filter(|r| r.n == n)
            .map(|r| r.seconds.filter(|t| t.is_finite()).unwrap_or(f64::INFINITY))
            .collect();
        ts.sort_by(f64::total_cmp);
        let k = ts.len();
        // Every run, spread a little sideways so that equal times stay visible.
        let x = |j: usize| n as f64 * (0.06 * (j as f64 / (k.max(2) - 1) as f64 - 0.5)).exp();
        let dots = chart.draw_series(
            ts.iter()
                .enumerate()
                .filter(|(_, t)| t.is_finite())
                .map(|(j, &t)| Circle::new((x(j), t), 3, blue.mix(0.45).filled())),
        )?;
        if first {
            dots.label("one run")
                .legend(move |(x, y)| Circle::new((x + 12, y), 3, blue.mix(0.45).filled()));
        }
        if ts.iter().any(|t| t.is_infinite()) {
            let fails =
                chart.draw_series(ts.iter().enumerate().filter(|(_, t)| t.is_infinite()).map(
                    |(j, _)| Cross::new((x(j), top), 5, crate::style::FAILED.stroke_width(2)),
                ))?;
            if first_fail {
                fails
                    .label("unsolved run (drawn at the top)")
                    .legend(|(x, y)| {
                        Cross::new((x + 12, y), 5, crate::style::FAILED.stroke_width(2))
                    });
                first_fail = false;
            }
        }
        first = false;
        let m = median(&ts);
        let (lo, hi) = (nearest_rank(&ts, 10.0), nearest_rank(&ts, 90.0).min(top));
        if m.is_finite() {
            chart.draw_series(std::iter::once(ErrorBar::new_vertical(
                n as f64,
                lo,
                m,
                hi,
                blue.filled().stroke_width(2),
                10,
            )))?;
            medians.push((n as f64, m));
        }
    }
    chart
        .draw_series(LineSeries::new(
            medians.iter().copied(),
            blue.stroke_width(2),
        ))?
        .label("median planning time, bars p10–p90")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], blue.stroke_width(2)));
    let grid: Vec<f64> = (0..=50)
        .map(|j| n0 * (n1 / n0).powf(j as f64 / 50.0))
        .collect();
    if let Some((a, b)) = fit_power(&medians) {
        let orange = colour(1);
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                grid.iter().map(|&g| (g, a * g.powf(b))).collect::<Vec<_>>(),
                8,
                5,
                orange.stroke_width(2),
            )))?
            .label(format!(
                "least-squares fit of the medians: {a:.3} s · n^{b:.2}"
            ))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], orange.stroke_width(2))
            });
    }
    if let Some(&(m0, t0)) = medians.first() {
        let grey = RGBColor(90, 90, 90);
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                // Only the part inside the axes: plotters would flatten the rest onto
                // the top edge.
                grid.iter()
                    .map(|&g| (g, t0 * (g / m0).powi(2)))
                    .filter(|&(_, t)| t <= top * 1.3)
                    .collect::<Vec<_>>(),
                2,
                4,
                grey.stroke_width(2),
            )))?
            .label("slope 2 (quadratic) through the first median")
            .legend(move |(x, y)| {
                DashedPathElement::new(vec![(x, y), (x + 24, y)], 2, 4, grey.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_svg_names_the_title_and_every_series() {
        let fig = Figure {
            title: "a sweep".into(),
            budget: 100,
            series: ["random", "mcts"]
                .iter()
                .map(|n| Series {
                    name: n.to_string(),
                    success: vec![(1.0, 0.0), (10.0, 0.5), (100.0, 1.0)],
                    mean: 20.0,
                    sigma: 30.0,
                })
                .collect(),
        };
        let mut svg = String::new();
        draw(&fig, &mut svg).expect("draws");
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        // plotters writes each text on a line of its own.
        let lines: Vec<&str> = svg.lines().map(str::trim).collect();
        for text in ["a sweep", "random", "mcts", "iteration budget"] {
            assert!(lines.contains(&text), "{text}");
        }
    }

    #[test]
    fn the_fit_recovers_a_power_law_and_the_percentiles_are_nearest_rank() {
        let pts: Vec<(f64, f64)> = [1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|&n| (n, 0.3 * n * n))
            .collect();
        let (a, b) = fit_power(&pts).expect("four points");
        assert!((a - 0.3).abs() < 1e-9 && (b - 2.0).abs() < 1e-9);
        assert!(fit_power(&[(2.0, 1.0)]).is_none());
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(nearest_rank(&v, 90.0), 18.0);
        assert_eq!(nearest_rank(&v, 10.0), 2.0);
        assert_eq!(median(&[1.0, 3.0, f64::INFINITY]), 3.0);
        assert!(median(&[1.0, f64::INFINITY]).is_infinite());
    }

    #[test]
    fn the_scaling_plot_names_its_series_and_refuses_an_empty_table() {
        let runs: Vec<Run> = [1u64, 2, 4, 8]
            .iter()
            .flat_map(|&n| {
                (0..5).map(move |s| Run {
                    n,
                    seconds: (s != 4 || n != 8).then_some(0.1 * n as f64 + 0.01 * s as f64),
                })
            })
            .collect();
        let fig = Scaling {
            title: "table clearing".into(),
            x_note: "glasses".into(),
            runs,
        };
        let svg = scaling(&fig).expect("draws");
        let lines: Vec<&str> = svg.lines().map(str::trim).collect();
        for text in [
            "table clearing",
            "one run",
            "unsolved run (drawn at the top)",
            "glasses",
        ] {
            assert!(lines.contains(&text), "{text}");
        }
        assert!(svg.contains("least-squares fit of the medians"));
        let empty = Scaling {
            runs: vec![Run {
                n: 1,
                seconds: None,
            }],
            ..fig
        };
        assert!(scaling(&empty).is_err());
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.25), 2.0);
        assert_eq!(quantile(&[1.0, 2.0], 0.5), 1.5);
        assert_eq!(quantile(&[], 0.5), 0.0);
    }

    #[test]
    fn the_distribution_svg_names_every_traversal() {
        let fig = Distributions {
            title: "an interleaving sweep".into(),
            series: ["conservative", "greedy", "expected:1.5", "dynamic"]
                .iter()
                .map(|n| Sample {
                    name: n.to_string(),
                    values: vec![40.0, 45.0, 50.0, 61.0],
                })
                .collect(),
        };
        let mut svg = String::new();
        draw_distributions(&fig, &mut svg).expect("draws");
        let lines: Vec<&str> = svg.lines().map(str::trim).collect();
        for text in [
            "an interleaving sweep",
            "conservative",
            "greedy",
            "expected:1.5",
            "dynamic",
        ] {
            assert!(lines.contains(&text), "{text}");
        }
    }
}
