//! `ctask graph FILE --format svg`: the action hierarchy a task compiles to, laid out in
//! layers by [`crate::layout`] (no Graphviz), each action a box with its name, its kind and
//! the line of the `.ctask` source it comes from, coloured by kind.

use crate::error::RenderError;
use crate::layout::layered;
use crate::style::{FONT, colour};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One action of the hierarchy, as plain data.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    /// What the action does (the last part of its path name).
    pub label: String,
    /// Its kind (`sequence`, `motion`, …).
    pub kind: String,
    /// Where it is written: file and line, when known.
    pub at: Option<String>,
    /// The index of its parent in the list.
    pub parent: Option<usize>,
}

/// The most actions drawn; a hierarchy larger than this is refused, since its boxes would
/// be too small to read.
pub const MAX_ACTIONS: usize = 5_000;

const CHAR_W: f64 = 7.2;
const BOX_H: i32 = 40;
const LAYER_H: i32 = 80;
const GAP: f64 = 16.0;
const MARGIN: i32 = 20;
const TITLE: i32 = 40;

/// The hierarchy `actions` of the task `title` as SVG text.
pub fn render(title: &str, actions: &[Action]) -> Result<String, RenderError> {
    if actions.len() > MAX_ACTIONS {
        return Err(RenderError::input(format!(
            "the hierarchy has {} actions; at most {MAX_ACTIONS} are drawn",
            actions.len()
        )));
    }
    let lines: Vec<(String, String)> = actions
        .iter()
        .map(|a| {
            let second = match &a.at {
                Some(at) => format!("[{}] {at}", a.kind),
                None => format!("[{}]", a.kind),
            };
            (a.label.clone(), second)
        })
        .collect();
    let width: Vec<f64> = lines
        .iter()
        .map(|(a, b)| a.chars().count().max(b.chars().count()) as f64 * CHAR_W + 16.0)
        .collect();
    let edges: Vec<(usize, usize)> = actions
        .iter()
        .enumerate()
        .filter_map(|(i, a)| a.parent.map(|p| (p, i)))
        .collect();
    let layout = layered(actions.len(), &edges, &width, GAP);
    let mut kinds: Vec<&str> = actions.iter().map(|a| a.kind.as_str()).collect();
    kinds.sort_unstable();
    kinds.dedup();
    let w = (layout.width.ceil() as i32 + 2 * MARGIN).max(480) as u32;
    let h = (TITLE + layout.layers.max(1) as i32 * LAYER_H + MARGIN) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        root.draw(&Text::new(
            title.to_string(),
            (MARGIN, 12),
            (FONT, 18).into_font(),
        ))?;
        let centre = |i: usize| -> (i32, i32) {
            (
                MARGIN + layout.x[i].round() as i32,
                TITLE + layout.layer[i] as i32 * LAYER_H + BOX_H / 2,
            )
        };
        for &(p, c) in &edges {
            let (px, py) = centre(p);
            let (cx, cy) = centre(c);
            root.draw(&PathElement::new(
                vec![(px, py + BOX_H / 2), (cx, cy - BOX_H / 2)],
                RGBColor(120, 120, 120).stroke_width(1),
            ))?;
        }
        for (i, (first, second)) in lines.iter().enumerate() {
            let (x, y) = centre(i);
            let half = (width[i] / 2.0).round() as i32;
            let k = kinds.binary_search(&actions[i].kind.as_str()).unwrap_or(0);
            let c = colour(k);
            let corners = [(x - half, y - BOX_H / 2), (x + half, y + BOX_H / 2)];
            root.draw(&Rectangle::new(corners, c.mix(0.15).filled()))?;
            root.draw(&Rectangle::new(corners, c.stroke_width(2)))?;
            root.draw(&Text::new(
                first.clone(),
                (x, y - 9),
                TextStyle::from((FONT, 13).into_font()).pos(Pos::new(HPos::Center, VPos::Center)),
            ))?;
            root.draw(&Text::new(
                second.clone(),
                (x, y + 9),
                (FONT, 11)
                    .into_font()
                    .color(&RGBColor(80, 80, 80))
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            ))?;
        }
        root.present()?;
    }
    Ok(svg)
}
