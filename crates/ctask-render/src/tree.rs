//! `ctask render --tree PLAN -o tree.svg`: the trajectory tree a search grew (thesis Figs.
//! 5.1 and 6.1), from the `tree` a document written with `ctask run --tree` holds. States
//! are laid out in layers by depth ([`crate::layout`]); each edge is coloured by the action
//! that made it, an edge that was tried but never solved (a potential edge) is dashed red,
//! and the path to the plan's last state is bold. For a run that moved the robot while it
//! planned (`--execute`), the executed motion is drawn from above under the tree.

use crate::error::RenderError;
use crate::geometry::View;
use crate::layout::layered;
use crate::plan_view::{self, Entry, Layers, Swatch};
use crate::replay::replay;
use crate::style::{self, FONT, colour};
use ctask_plan::{DocSegment, Document};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde_json::Value;

/// One edge of the tree as the document writes it.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeEdge {
    pub from: usize,
    pub to: usize,
    pub action: String,
    /// A trajectory edge (true) or a potential edge that was never solved (false).
    pub solved: bool,
}

/// The most edges drawn, and the highest state number read.
pub const MAX_EDGES: usize = 200_000;

/// Reads the `tree` of a document, naming the first entry that is malformed.
pub fn edges(tree: &Value) -> Result<Vec<TreeEdge>, RenderError> {
    let list = tree
        .as_array()
        .ok_or_else(|| RenderError::input("the document's `tree` is not a list of edges"))?;
    if list.len() > MAX_EDGES {
        return Err(RenderError::input(format!(
            "the tree has {} edges; at most {MAX_EDGES} are drawn",
            list.len()
        )));
    }
    list.iter()
        .enumerate()
        .map(|(i, e)| {
            let bad = |what: &str| RenderError::input(format!("tree edge {i}: {what}"));
            let state = |k: &str| -> Result<usize, RenderError> {
                let v = e
                    .get(k)
                    .and_then(Value::as_u64)
                    .ok_or_else(|| bad(&format!("`{k}` is missing or not a state number")))?;
                usize::try_from(v)
                    .ok()
                    .filter(|&v| v < MAX_EDGES + 1)
                    .ok_or_else(|| bad(&format!("`{k}` is {v}, past the last state drawn")))
            };
            Ok(TreeEdge {
                from: state("from")?,
                to: state("to")?,
                action: e
                    .get("action")
                    .and_then(Value::as_str)
                    .ok_or_else(|| bad("`action` is missing or not text"))?
                    .to_string(),
                solved: e
                    .get("solved")
                    .and_then(Value::as_bool)
                    .ok_or_else(|| bad("`solved` is missing or not true/false"))?,
            })
        })
        .collect()
}

/// The last part of an action's path name: what the action itself does.
fn short(action: &str) -> &str {
    action.rsplit('/').next().unwrap_or(action)
}

/// The edges (indices into `edges`) from the root to the plan's last state: the newest
/// state reached by a trajectory edge of the last segment's action, followed up through
/// the trajectory edges into each state.
fn solution(edges: &[TreeEdge], parent: &[Option<usize>], last_action: Option<&str>) -> Vec<usize> {
    let Some(action) = last_action else {
        return Vec::new();
    };
    let Some(end) = edges
        .iter()
        .enumerate()
        .filter(|(_, e)| e.solved && e.action == action)
        .max_by_key(|(_, e)| e.to)
        .map(|(i, _)| i)
    else {
        return Vec::new();
    };
    let mut out = vec![end];
    let mut at = edges[end].from;
    // Each step goes to a lower depth, so the walk ends; the bound guards a malformed tree.
    while let Some(e) = parent[at] {
        if out.len() > edges.len() {
            break;
        }
        out.push(e);
        at = edges[e].from;
    }
    out.reverse();
    out
}

const NODE: f64 = 10.0;
const GAP: f64 = 6.0;
const LAYER_H: f64 = 46.0;
const MARGIN: i32 = 20;
const TITLE: u32 = 40;
const MAX_W: f64 = 3000.0;
const MAX_H: f64 = 2400.0;

/// The trajectory tree of `doc` as SVG text.
pub fn render(doc: &Document) -> Result<String, RenderError> {
    let tree = doc.tree.as_ref().ok_or_else(|| {
        RenderError::input("the document has no trajectory tree; write it with `ctask run --tree`")
    })?;
    let edges = edges(tree)?;
    let n = edges
        .iter()
        .map(|e| e.from.max(e.to) + 1)
        .max()
        .unwrap_or(1);
    // A state's place in the tree: the first trajectory edge into it, else the first edge.
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for pass_solved in [true, false] {
        for (i, e) in edges.iter().enumerate() {
            if e.solved == pass_solved && parent[e.to].is_none() && e.from != e.to {
                parent[e.to] = Some(i);
            }
        }
    }
    let tree_edges: Vec<(usize, usize)> = parent
        .iter()
        .flatten()
        .map(|&i| (edges[i].from, edges[i].to))
        .collect();
    let layout = layered(n, &tree_edges, &vec![NODE; n], GAP);
    let trajectory_parent: Vec<Option<usize>> = parent
        .iter()
        .map(|p| p.filter(|&i| edges[i].solved))
        .collect();
    let path = solution(
        &edges,
        &trajectory_parent,
        doc.segments.last().map(DocSegment::action),
    );
    let on_path: std::collections::BTreeSet<usize> = path.iter().copied().collect();

    let mut actions: Vec<&str> = Vec::new();
    for e in &edges {
        if !actions.contains(&e.action.as_str()) {
            actions.push(&e.action);
        }
    }
    let colour_of = |a: &str| colour(actions.iter().position(|x| *x == a).unwrap_or(0));

    // Small trees are spread out up to four times, large ones squeezed into the page.
    let sx = ((MAX_W - 2.0 * f64::from(MARGIN)) / layout.width.max(1.0)).min(4.0);
    let sy = (MAX_H / (layout.layers.max(1) as f64 * LAYER_H)).min(1.0);
    let tree_w = (layout.width * sx).ceil() as u32 + 2 * MARGIN as u32;
    let tree_h = (layout.layers.max(1) as f64 * LAYER_H * sy).ceil() as u32 + 2 * MARGIN as u32;

    let mut legend: Vec<Entry> = actions
        .iter()
        .map(|a| (Swatch::Line(colour_of(a), 2), short(a).to_string()))
        .collect();
    legend.push((
        Swatch::Line(style::FAILED, 2),
        "potential edge, never solved (dashed)".into(),
    ));
    legend.push((
        Swatch::Line(BLACK, 5),
        "bold: the path to the plan's last state".into(),
    ));

    let executed = match &doc.execution {
        Some(x) => {
            let segments: Vec<DocSegment> = x.trace.iter().map(|t| t.segment.clone()).collect();
            Some(replay(doc, &segments)?)
        }
        None => None,
    };
    if executed.is_some() {
        legend.push((
            Swatch::Line(style::TOOL_PATH, 2),
            "executed tool frame path".into(),
        ));
    }
    let width = tree_w.max(1000);
    let legend_h = plan_view::legend_height(&legend, width);
    let exec_frame = executed.as_ref().map(|s| plan_view::frame(s, width));
    let exec_h = exec_frame
        .as_ref()
        .map_or(0, |f| f.top_px + 2 * 14 + 40 + 26);
    let height = TITLE + tree_h + exec_h + legend_h;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, rest) = root.split_vertically(TITLE);
        let state = if doc.solved { "solved" } else { "not solved" };
        head.draw(&Text::new(
            format!(
                "Trajectory tree of {} ({}, seed {}): {n} states, {} edges, {state}",
                doc.task,
                doc.source,
                doc.seed,
                edges.len()
            ),
            (MARGIN, 10),
            (FONT, 18).into_font(),
        ))?;
        let (tree_area, rest) = rest.split_vertically(tree_h);
        let left = MARGIN + (width - tree_w) as i32 / 2;
        let at = |s: usize| -> (i32, i32) {
            (
                left + (layout.x[s] * sx).round() as i32,
                MARGIN + ((layout.layer[s] as f64 + 0.5) * LAYER_H * sy).round() as i32,
            )
        };
        // Unsolved edges first, so that solved ones are drawn over them.
        for e in edges.iter().filter(|e| !e.solved) {
            tree_area.draw(&DashedPathElement::new(
                vec![at(e.from), at(e.to)],
                4,
                3,
                style::FAILED.mix(0.8).stroke_width(1),
            ))?;
        }
        for (i, e) in edges.iter().enumerate().filter(|(_, e)| e.solved) {
            let w = if on_path.contains(&i) { 5 } else { 2 };
            tree_area.draw(&PathElement::new(
                vec![at(e.from), at(e.to)],
                colour_of(&e.action).stroke_width(w),
            ))?;
        }
        let radius = (3.0 * sx.clamp(0.4, 1.5)).round() as i32;
        for s in 0..n {
            tree_area.draw(&Circle::new(at(s), radius, BLACK.filled()))?;
        }
        if let Some(&last) = path.last() {
            let p = at(edges[last].to);
            tree_area.draw(&Circle::new(p, radius + 4, BLACK.stroke_width(2)))?;
            tree_area.draw(&Text::new(
                "end of plan".to_string(),
                (p.0 + radius + 8, p.1),
                TextStyle::from((FONT, 12).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
        let (exec_area, legend_area) = rest.split_vertically(exec_h);
        if let (Some(scene), Some(f)) = (&executed, &exec_frame) {
            let mut chart = plan_view::panel(
                &exec_area,
                "Executed while planning, from above",
                "x (m)",
                "y (m)",
                f.u,
                f.top,
            )?;
            plan_view::draw_view(
                &mut chart,
                scene,
                View::Top,
                Layers {
                    footprints: false,
                    markers: true,
                },
            )?;
            plan_view::scale_bar(&mut chart, f.u, f.top)?;
        }
        plan_view::draw_legend(&legend_area, &legend)?;
        root.present()?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn malformed_edges_are_named() {
        let bad =
            serde_json::json!([{"from": 0, "to": 1, "action": "a", "solved": true}, {"from": 0}]);
        let e = edges(&bad).expect_err("the second edge has no `to`");
        assert!(e.to_string().contains("tree edge 1"), "{e}");
        assert!(edges(&serde_json::json!({"from": 0})).is_err());
    }

    #[test]
    fn the_solution_follows_trajectory_edges_up_from_the_last_action() {
        let e = |from, to, action: &str, solved| TreeEdge {
            from,
            to,
            action: action.into(),
            solved,
        };
        let edges = vec![
            e(0, 1, "a", true),
            e(0, 2, "a", true),
            e(2, 3, "b", true),
            e(1, 4, "b", false),
        ];
        let parent = vec![None, Some(0), Some(1), Some(2), None];
        assert_eq!(solution(&edges, &parent, Some("b")), vec![1, 2]);
        assert!(solution(&edges, &parent, None).is_empty());
    }
}
