//! Every plot ctask draws, as SVG through plotters. The experiments hand over plain numbers
//! (`Figure`); this module decides only how they look.
//!
//! The strategy comparison has two panels, after thesis Figs. 5.3 and 5.4: the share of
//! trials solved within each iteration budget, on a logarithmic budget axis because the
//! strategies differ by orders of magnitude, and the mean iterations per trial with ±σ
//! error bars.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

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

/// Colours that stay apart for readers with the common colour-vision deficiencies (the
/// Okabe–Ito palette), in the order strategies are listed.
const COLOURS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

const FONT: &str = "sans-serif";
const SIZE: (u32, u32) = (1280, 560);

fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// Draws `fig` as an SVG file at `path`; the error names the file.
pub fn strategies(fig: &Figure, path: &Path) -> Result<(), String> {
    let mut svg = String::new();
    draw(fig, &mut svg).map_err(|e| format!("cannot draw `{}`: {e}", path.display()))?;
    std::fs::write(path, svg).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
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
}
