//! The picture of a gate-world document (`ctask-gates/1`, thesis Fig. 5.2): the walls left
//! to right with their gates open, every sampled transition (valid ones blue, ones that hit
//! a wall red) and the heights the solution crossed, bold.

use crate::error::RenderError;
use crate::plan_view::{Entry, Swatch, draw_legend, legend_height};
use crate::style::{self, FONT};
use ctask_gates::GateDocument;
use plotters::prelude::*;

/// The most transitions drawn.
pub const MAX_TRANSITIONS: usize = 500_000;

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 640;

/// The world and search of `doc` as SVG text.
pub fn render(doc: &GateDocument) -> Result<String, RenderError> {
    if doc.transitions.len() > MAX_TRANSITIONS {
        return Err(RenderError::input(format!(
            "the document has {} transitions; at most {MAX_TRANSITIONS} are drawn",
            doc.transitions.len()
        )));
    }
    let walls = doc.walls.len();
    // Heights live in [0, 1]; far outside it a value is a broken document, and the axis
    // could not be drawn.
    let finite = |what: &str, v: f64| {
        if v.is_finite() && v.abs() <= 1e6 {
            Ok(v)
        } else {
            Err(RenderError::input(format!("{what} is {v}, not a height")))
        }
    };
    finite("the start height", doc.start)?;
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 1.0;
    for (i, t) in doc.transitions.iter().enumerate() {
        if t.wall >= walls {
            return Err(RenderError::input(format!(
                "transition {i} leaves wall {}, but the world has {walls} walls",
                t.wall
            )));
        }
        for v in [t.from, t.to] {
            lo = lo.min(finite(&format!("a height of transition {i}"), v)?);
            hi = hi.max(v);
        }
    }
    for (i, w) in doc.walls.iter().enumerate() {
        for g in &w.gates {
            finite(&format!("a gate of wall {}", i + 1), g[0])?;
            finite(&format!("a gate of wall {}", i + 1), g[1])?;
        }
    }
    for &c in &doc.crossings {
        finite("a crossing", c)?;
    }
    let legend: Vec<Entry> = vec![
        (Swatch::Line(style::FIXED, 5), "wall".into()),
        (Swatch::Line(style::TOOL_PATH, 5), "gate".into()),
        (
            Swatch::Line(style::ROBOT_END, 1),
            "sampled transition".into(),
        ),
        (
            Swatch::Line(style::FAILED, 1),
            "transition into a wall".into(),
        ),
        (Swatch::Line(BLACK, 3), "the solution's crossings".into()),
    ];
    let legend_h = legend_height(&legend, WIDTH);
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT + legend_h)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, foot) = root.split_vertically(HEIGHT);
        let title = format!(
            "Gate world ({} walls, step {}, world seed {}): {} with {}, {} transitions in {} iterations",
            walls,
            doc.step,
            doc.world_seed,
            if doc.solved { "solved" } else { "not solved" },
            doc.policy,
            doc.transitions.len(),
            doc.iterations
        );
        let mut chart = ChartBuilder::on(&top)
            .margin(16)
            .caption(title, (FONT, 17))
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(-0.2f64..walls as f64 + 0.2, lo - 0.02..hi + 0.02)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .light_line_style(WHITE)
            .x_desc("wall (0: the start)")
            .y_desc("height")
            .x_labels(walls + 1)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .draw()?;
        for (i, w) in doc.walls.iter().enumerate() {
            let x = (i + 1) as f64;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, 0.0), (x, 1.0)],
                style::FIXED.stroke_width(5),
            )))?;
            chart.draw_series(w.gates.iter().map(|g| {
                PathElement::new(vec![(x, g[0]), (x, g[1])], style::TOOL_PATH.stroke_width(5))
            }))?;
        }
        chart.draw_series(doc.transitions.iter().map(|t| {
            let c = if t.valid {
                style::ROBOT_END
            } else {
                style::FAILED
            };
            PathElement::new(
                vec![(t.wall as f64, t.from), ((t.wall + 1) as f64, t.to)],
                c.mix(0.35).stroke_width(1),
            )
        }))?;
        if !doc.crossings.is_empty() {
            let path: Vec<(f64, f64)> = std::iter::once((0.0, doc.start))
                .chain(
                    doc.crossings
                        .iter()
                        .enumerate()
                        .map(|(i, &c)| ((i + 1) as f64, c)),
                )
                .collect();
            chart.draw_series(std::iter::once(PathElement::new(
                path,
                BLACK.stroke_width(3),
            )))?;
        }
        chart.draw_series(std::iter::once(Circle::new(
            (0.0, doc.start),
            5,
            BLACK.filled(),
        )))?;
        draw_legend(&foot, &legend)?;
        root.present()?;
    }
    Ok(svg)
}
