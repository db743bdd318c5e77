//! `ctask render PLAN -o OUT.svg`: the world of a plan from above and from the side, one
//! panel over the other on the same x scale, so that what lines up in x lines up in the
//! picture. Both panels keep metres square. Drawn: fixed objects and surfaces, regions
//! dashed, movable objects at the start (outlined) and the end (filled), the robot at the
//! start (light) and the end (dark), the base's footprints along its path, the tool frame's
//! path, and numbered markers where objects are grasped and placed; a legend and a scale
//! bar below and in the top panel.

use crate::error::RenderError;
use crate::geometry::{View, outline};
use crate::replay::{EventKind, Placed, Role, Scene, replay};
use crate::style::{self, FONT};
use ctask_plan::Document;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The width of the picture in pixels; the height follows from the world's proportions.
const WIDTH: u32 = 1200;
const MARGIN: u32 = 14;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 60;
const TITLE: u32 = 40;
const CAPTION: u32 = 26;
/// The farthest from the origin, in metres, that a point can be and still count for the
/// frame.
const MAX_COORD: f64 = 1e5;
/// The tallest a panel's plotting area grows, and the least it shrinks to.
const MAX_PANEL: f64 = 700.0;
const MIN_PANEL: f64 = 140.0;

pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(crate) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// What a panel shows besides the world and the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Layers {
    pub footprints: bool,
    pub markers: bool,
}

/// The picture of the plan `doc`, as SVG text.
pub fn render(doc: &Document) -> Result<String, RenderError> {
    let scene = replay(doc, &doc.segments)?;
    let state = if doc.solved {
        "solved".to_string()
    } else {
        "not solved: the deepest partial plan".to_string()
    };
    let title = format!(
        "{} ({}, seed {}): {}, {} segments",
        doc.task,
        doc.source,
        doc.seed,
        state,
        doc.segments.len()
    );
    draw(&scene, &title)
}

/// Extent of everything drawn in `view`: (min u, max u, min v, max v).
pub(crate) fn extent(scene: &Scene, view: View) -> (f64, f64, f64, f64) {
    let mut e = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    // Points farther out than any world ctask plans in (a joint value of 1e300 puts a link
    // there) are left out of the frame, so that the rest stays visible.
    let mut add = |(u, v): (f64, f64)| {
        if u.abs() <= MAX_COORD && v.abs() <= MAX_COORD {
            e = (e.0.min(u), e.1.max(u), e.2.min(v), e.3.max(v));
        }
    };
    for b in &scene.bodies {
        for p in [&b.start, &b.end] {
            outline(&b.shape, p, view).into_iter().for_each(&mut add);
        }
    }
    for (s, p) in scene.robot_start.iter().chain(&scene.robot_end) {
        outline(s, p, view).into_iter().for_each(&mut add);
    }
    for p in scene.base_path.iter().chain(&scene.tool_path) {
        add(view.project(p));
    }
    if !(e.0 <= e.1 && e.2 <= e.3) {
        return (-1.0, 1.0, -1.0, 1.0);
    }
    // A margin of 5 %, and at least 10 cm, around what is drawn.
    let pad = (0.05 * (e.1 - e.0).max(e.3 - e.2)).max(0.1);
    (e.0 - pad, e.1 + pad, e.2 - pad, e.3 + pad)
}

/// Ranges that keep metres square: `(u range, top v range, side v range, panel heights)`.
pub(crate) struct Frame {
    pub u: (f64, f64),
    pub top: (f64, f64),
    pub side: (f64, f64),
    pub top_px: u32,
    pub side_px: u32,
}

fn centred(lo: f64, hi: f64, len: f64) -> (f64, f64) {
    let c = 0.5 * (lo + hi);
    (c - 0.5 * len, c + 0.5 * len)
}

pub(crate) fn frame(scene: &Scene, width: u32) -> Frame {
    let (u0, u1, y0, y1) = extent(scene, View::Top);
    let (s0, s1, z0, z1) = extent(scene, View::Side);
    let (u0, u1) = (u0.min(s0), u1.max(s1));
    let pw = f64::from(width - 2 * MARGIN - Y_LABELS);
    // Pixels per metre: the widest the panels allow.
    let s = (pw / (u1 - u0))
        .min(MAX_PANEL / (y1 - y0))
        .min(MAX_PANEL / (z1 - z0));
    let top_px = ((y1 - y0) * s).max(MIN_PANEL);
    let side_px = ((z1 - z0) * s).max(MIN_PANEL);
    Frame {
        u: centred(u0, u1, pw / s),
        top: centred(y0, y1, top_px / s),
        side: centred(z0, z1, side_px / s),
        top_px: top_px.round() as u32,
        side_px: side_px.round() as u32,
    }
}

fn draw(scene: &Scene, title: &str) -> Result<String, RenderError> {
    let f = frame(scene, WIDTH);
    let legend = legend_entries(scene);
    let legend_h = legend_height(&legend, WIDTH);
    let top_h = f.top_px + 2 * MARGIN + X_LABELS + CAPTION;
    let side_h = f.side_px + 2 * MARGIN + X_LABELS + CAPTION;
    let height = TITLE + top_h + side_h + legend_h;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, rest) = root.split_vertically(TITLE);
        head.draw(&Text::new(
            title.to_string(),
            (MARGIN as i32, 10),
            (FONT, 20).into_font(),
        ))?;
        let (top, rest) = rest.split_vertically(top_h);
        let (side, foot) = rest.split_vertically(side_h);
        let layers = Layers {
            footprints: true,
            markers: true,
        };
        let mut chart = panel(&top, "From above", "x (m)", "y (m)", f.u, f.top)?;
        draw_view(&mut chart, scene, View::Top, layers)?;
        scale_bar(&mut chart, f.u, f.top)?;
        let mut chart = panel(
            &side,
            "From the side (looking along +y)",
            "x (m)",
            "z (m)",
            f.u,
            f.side,
        )?;
        draw_view(&mut chart, scene, View::Side, layers)?;
        draw_legend(&foot, &legend)?;
        root.present()?;
    }
    Ok(svg)
}

/// A panel with its caption and metre axes.
pub(crate) fn panel<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    x_desc: &str,
    y_desc: &str,
    u: (f64, f64),
    v: (f64, f64),
) -> Result<Chart<'a, 'b>, RenderError> {
    area.draw(&Text::new(
        caption.to_string(),
        ((MARGIN + Y_LABELS) as i32, 6),
        (FONT, 17).into_font(),
    ))?;
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_top(MARGIN + CAPTION)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(u.0..u.1, v.0..v.1)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(225, 225, 225))
        .x_label_formatter(&|x| format!("{x:.1}"))
        .y_label_formatter(&|y| format!("{y:.1}"))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()?;
    Ok(chart)
}

/// Whether a point is near enough to be drawn: plotters' pixel arithmetic overflows on
/// coordinates far outside the frame, and nothing that far out could be seen.
fn near(&(u, v): &(f64, f64)) -> bool {
    u.abs() <= MAX_COORD && v.abs() <= MAX_COORD
}

fn polygon(chart: &mut Chart, pts: Vec<(f64, f64)>, style: ShapeStyle) -> Result<(), RenderError> {
    if pts.len() >= 3 && pts.iter().all(near) {
        chart.draw_series(std::iter::once(Polygon::new(pts, style)))?;
    }
    Ok(())
}

/// `pts` closed by its first point again, when there is one and every point is near.
fn ring(mut pts: Vec<(f64, f64)>) -> Option<Vec<(f64, f64)>> {
    let first = *pts.first().filter(|_| pts.iter().all(near))?;
    pts.push(first);
    Some(pts)
}

fn closed(chart: &mut Chart, pts: Vec<(f64, f64)>, style: ShapeStyle) -> Result<(), RenderError> {
    if let Some(pts) = ring(pts) {
        chart.draw_series(std::iter::once(PathElement::new(pts, style)))?;
    }
    Ok(())
}

fn dashed(chart: &mut Chart, pts: Vec<(f64, f64)>, style: ShapeStyle) -> Result<(), RenderError> {
    if let Some(pts) = ring(pts) {
        chart.draw_series(std::iter::once(DashedPathElement::new(pts, 6, 4, style)))?;
    }
    Ok(())
}

fn robot(
    chart: &mut Chart,
    shapes: &[Placed],
    view: View,
    c: RGBColor,
    alpha: f64,
) -> Result<(), RenderError> {
    for (s, p) in shapes {
        let o = outline(s, p, view);
        polygon(chart, o.clone(), c.mix(alpha).filled())?;
        closed(chart, o, c.stroke_width(1))?;
    }
    Ok(())
}

/// Draws the world, the robot, the paths and the markers of `scene` in `view`.
pub(crate) fn draw_view(
    chart: &mut Chart,
    scene: &Scene,
    view: View,
    layers: Layers,
) -> Result<(), RenderError> {
    // The floor, seen from the side, is a line across the panel where it is in view.
    if let (View::Side, Some(z)) = (view, scene.floor) {
        let (u, v) = (chart.x_range(), chart.y_range());
        if v.contains(&z) {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(u.start, z), (u.end, z)],
                style::FIXED.stroke_width(2),
            )))?;
        }
    }
    for b in &scene.bodies {
        let o = outline(&b.shape, &b.start, view);
        match b.role {
            Role::Region => dashed(chart, o, style::REGION.stroke_width(2))?,
            Role::Fixed | Role::Surface => {
                let c = if b.role == Role::Fixed {
                    style::FIXED
                } else {
                    style::SURFACE
                };
                polygon(chart, o.clone(), c.mix(0.55).filled())?;
                closed(chart, o, c.stroke_width(1))?;
            }
            Role::Movable => {}
        }
    }
    if layers.footprints && view == View::Top {
        for f in &scene.footprints {
            for (s, p) in f {
                closed(
                    chart,
                    outline(s, p, view),
                    style::BASE_PATH.mix(0.35).stroke_width(1),
                )?;
            }
        }
    }
    path(
        chart,
        &scene.base_path,
        view,
        style::BASE_PATH.stroke_width(2),
    )?;
    robot(chart, &scene.robot_start, view, style::ROBOT_START, 0.25)?;
    robot(chart, &scene.robot_end, view, style::ROBOT_END, 0.45)?;
    for b in scene.bodies.iter().filter(|b| b.role == Role::Movable) {
        closed(
            chart,
            outline(&b.shape, &b.start, view),
            style::MOVABLE.stroke_width(2),
        )?;
        let o = outline(&b.shape, &b.end, view);
        polygon(chart, o.clone(), style::MOVABLE.filled())?;
        closed(chart, o, BLACK.stroke_width(1))?;
    }
    path(
        chart,
        &scene.tool_path,
        view,
        style::TOOL_PATH.stroke_width(2),
    )?;
    if view == View::Top {
        for b in &scene.bodies {
            let c = b.start.translation.vector;
            if !near(&(c.x, c.y)) {
                continue;
            }
            chart.draw_series(std::iter::once(Text::new(
                b.name.clone(),
                (c.x, c.y),
                (FONT, 12)
                    .into_font()
                    .color(&RGBColor(60, 60, 60))
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            )))?;
        }
    }
    if layers.markers {
        for e in &scene.events {
            let c = match e.kind {
                EventKind::Grasp => style::GRASP,
                EventKind::Place => style::PLACE,
            };
            // The marker stands up and to the right of the spot, on a short leader, so
            // that the object under it stays visible.
            let at = view.project(&e.at);
            if !near(&at) {
                continue;
            }
            let marker = EmptyElement::at(at)
                + PathElement::new(vec![(0, 0), (12, -12)], BLACK.stroke_width(1))
                + Circle::new((0, 0), 2, BLACK.filled())
                + Circle::new((18, -18), 10, c.filled())
                + Circle::new((18, -18), 10, BLACK.stroke_width(1))
                + Text::new(
                    e.number.to_string(),
                    (18, -18),
                    (FONT, 13)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                );
            chart.draw_series(std::iter::once(marker))?;
        }
    }
    Ok(())
}

fn path(
    chart: &mut Chart,
    pts: &[ctask_geom::Point3],
    view: View,
    style: ShapeStyle,
) -> Result<(), RenderError> {
    if pts.len() >= 2 {
        chart.draw_series(std::iter::once(PathElement::new(
            pts.iter()
                .map(|p| view.project(p))
                .filter(near)
                .collect::<Vec<_>>(),
            style,
        )))?;
    }
    Ok(())
}

/// A round length near a fifth of the panel's width: 1, 2 or 5 times a power of ten.
pub(crate) fn scale_length(width: f64) -> f64 {
    let target = width / 5.0;
    let p = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&l| l <= target)
        .unwrap_or(p)
}

pub(crate) fn scale_bar(
    chart: &mut Chart,
    u: (f64, f64),
    v: (f64, f64),
) -> Result<(), RenderError> {
    let len = scale_length(u.1 - u.0);
    let x0 = u.0 + 0.03 * (u.1 - u.0);
    let y0 = v.0 + 0.05 * (v.1 - v.0);
    let tick = 0.015 * (v.1 - v.0);
    let s = BLACK.stroke_width(3);
    chart.draw_series([
        PathElement::new(vec![(x0, y0), (x0 + len, y0)], s),
        PathElement::new(vec![(x0, y0 - tick), (x0, y0 + tick)], s),
        PathElement::new(vec![(x0 + len, y0 - tick), (x0 + len, y0 + tick)], s),
    ])?;
    let label = if len >= 1.0 {
        format!("{len} m")
    } else {
        format!("{} cm", (len * 100.0).round())
    };
    chart.draw_series(std::iter::once(Text::new(
        label,
        (x0 + 0.5 * len, y0 + tick),
        TextStyle::from((FONT, 13).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom)),
    )))?;
    Ok(())
}

/// How a legend entry's swatch looks.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Swatch {
    Fill(RGBColor, f64),
    Outline(RGBColor),
    Dashed(RGBColor),
    Line(RGBColor, u32),
    Marker(RGBColor, usize),
}

pub(crate) type Entry = (Swatch, String);

fn legend_entries(scene: &Scene) -> Vec<Entry> {
    let has = |r: Role| scene.bodies.iter().any(|b| b.role == r);
    let mut out: Vec<Entry> = Vec::new();
    let mut push = |on: bool, s: Swatch, t: &str| {
        if on {
            out.push((s, t.to_string()));
        }
    };
    push(
        has(Role::Fixed),
        Swatch::Fill(style::FIXED, 0.55),
        "fixed object",
    );
    push(
        has(Role::Surface),
        Swatch::Fill(style::SURFACE, 0.55),
        "surface",
    );
    push(has(Role::Region), Swatch::Dashed(style::REGION), "region");
    push(
        has(Role::Movable),
        Swatch::Outline(style::MOVABLE),
        "object at the start",
    );
    push(
        has(Role::Movable),
        Swatch::Fill(style::MOVABLE, 1.0),
        "object at the end",
    );
    push(
        true,
        Swatch::Fill(style::ROBOT_START, 0.25),
        "robot at the start",
    );
    push(
        true,
        Swatch::Fill(style::ROBOT_END, 0.45),
        "robot at the end",
    );
    push(
        !scene.base_path.is_empty(),
        Swatch::Line(style::BASE_PATH, 2),
        "base path and footprints",
    );
    push(
        !scene.tool_path.is_empty(),
        Swatch::Line(style::TOOL_PATH, 2),
        "tool frame path",
    );
    for e in &scene.events {
        let (c, what) = match e.kind {
            EventKind::Grasp => (style::GRASP, "grasp"),
            EventKind::Place => (style::PLACE, "place"),
        };
        out.push((Swatch::Marker(c, e.number), format!("{what} {}", e.object)));
    }
    out
}

const ENTRY_H: i32 = 24;

/// The width of a legend column: room for the longest label.
fn entry_width(entries: &[Entry]) -> i32 {
    let chars = entries
        .iter()
        .map(|(_, l)| l.chars().count())
        .max()
        .unwrap_or(0);
    (chars as i32 * 15 / 2 + 50).max(180)
}

pub(crate) fn legend_height(entries: &[Entry], width: u32) -> u32 {
    let per_row = ((width as i32 - 2 * MARGIN as i32) / entry_width(entries)).max(1) as usize;
    let rows = entries.len().div_ceil(per_row).max(1);
    (rows as i32 * ENTRY_H + 2 * MARGIN as i32 + 20) as u32
}

/// The legend: one swatch and label per entry, in rows, under the heading "Legend".
pub(crate) fn draw_legend(area: &Area, entries: &[Entry]) -> Result<(), RenderError> {
    let (w, _) = area.dim_in_pixel();
    let entry_w = entry_width(entries);
    let per_row = ((w as i32 - 2 * MARGIN as i32) / entry_w).max(1) as usize;
    let m = MARGIN as i32;
    area.draw(&Text::new(
        "Legend".to_string(),
        (m, 2),
        (FONT, 15).into_font(),
    ))?;
    for (i, (swatch, label)) in entries.iter().enumerate() {
        let x = m + (i % per_row) as i32 * entry_w;
        let y = 24 + (i / per_row) as i32 * ENTRY_H;
        let cy = y + 8;
        match *swatch {
            Swatch::Fill(c, a) => {
                area.draw(&Rectangle::new(
                    [(x, y), (x + 28, y + 16)],
                    c.mix(a).filled(),
                ))?;
                area.draw(&Rectangle::new(
                    [(x, y), (x + 28, y + 16)],
                    c.stroke_width(1),
                ))?;
            }
            Swatch::Outline(c) => {
                area.draw(&Rectangle::new(
                    [(x, y), (x + 28, y + 16)],
                    c.stroke_width(2),
                ))?;
            }
            Swatch::Dashed(c) => {
                area.draw(&DashedPathElement::new(
                    vec![(x, y), (x + 28, y), (x + 28, y + 16), (x, y + 16), (x, y)],
                    5,
                    3,
                    c.stroke_width(2),
                ))?;
            }
            Swatch::Line(c, wd) => {
                area.draw(&PathElement::new(
                    vec![(x, cy), (x + 28, cy)],
                    c.stroke_width(wd),
                ))?;
            }
            Swatch::Marker(c, n) => {
                area.draw(&Circle::new((x + 14, cy), 9, c.filled()))?;
                area.draw(&Circle::new((x + 14, cy), 9, BLACK.stroke_width(1)))?;
                area.draw(&Text::new(
                    n.to_string(),
                    (x + 14, cy),
                    TextStyle::from((FONT, 12).into_font())
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))?;
            }
        }
        area.draw(&Text::new(
            label.clone(),
            (x + 36, cy),
            TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_bar_is_a_round_length() {
        assert_eq!(scale_length(5.0), 1.0);
        assert_eq!(scale_length(12.0), 2.0);
        assert_eq!(scale_length(30.0), 5.0);
        assert!((scale_length(0.4) - 0.05).abs() < 1e-12);
    }
}
