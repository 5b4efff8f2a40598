//! The plots of a run (`plots/*`): which ones it has and what data goes into each.

use super::axes::nice_range;
use super::canvas::Image;
use super::graph::UsageGraph;
use super::matrix::MatrixChart;
use super::palette::{self, FINAL, INITIAL};
use super::plot::{cumulative, stack_image, stack_svg, LineChart, Series};
use crate::eval::{Accuracy, Stats};
use crate::pipeline::RunResult;
use crate::PairTable;

/// A plot ready to draw at its size.
#[derive(Debug, Clone)]
pub enum Figure {
    /// Line charts stacked top to bottom.
    Lines(Vec<LineChart>, u32, u32),
    /// A matrix chart.
    Matrix(MatrixChart, u32, u32),
    /// A drawing of the usage graph.
    Graph(UsageGraph, u32, u32),
}

impl Figure {
    /// The figure as a raster.
    pub fn to_image(&self) -> Image {
        match self {
            Figure::Lines(charts, w, h) => stack_image(charts, *w, *h),
            Figure::Matrix(chart, w, h) => chart.to_image(*w, *h),
            Figure::Graph(graph, w, h) => graph.to_image(*w, *h),
        }
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        match self {
            Figure::Lines(charts, w, h) => stack_svg(charts, *w, *h),
            Figure::Matrix(chart, w, h) => chart.to_svg(*w, *h),
            Figure::Graph(graph, w, h) => graph.to_svg(*w, *h),
        }
    }
}

/// Line plots' size in pixels.
const LINE_SIZE: (u32, u32) = (640, 480);

/// The usage graph's size in pixels.
const GRAPH_SIZE: (u32, u32) = (720, 760);

/// Which error of an [`Accuracy`] a plot shows.
#[derive(Clone, Copy)]
struct Kind {
    file: &'static str,
    title: &'static str,
    axis: &'static str,
    short: &'static str,
    pick: fn(&Accuracy) -> Option<f64>,
}

const KINDS: [Kind; 2] = [
    Kind {
        file: "label_error",
        title: "Label error",
        axis: "label error (fraction of points)",
        short: "label error",
        pick: |a| a.label,
    },
    Kind {
        file: "landmark_error",
        title: "Landmark error",
        axis: "landmark error (fraction of perimeter)",
        short: "landmark error",
        pick: |a| a.landmark,
    },
];

fn median(values: &[f64]) -> String {
    Stats::of(values).map_or("–".into(), |s| format!("{:.3}", s.median))
}

/// The before/after pair of cumulative curves of paper Fig. 6b.
fn cumulative_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    first: &[f64],
    last: &[f64],
) -> LineChart {
    let top = first.iter().chain(last).copied().fold(0.0, f64::max);
    let (_, hi) = nice_range(0.0, top, false);
    LineChart::new(title, x_label, y_label)
        .with_x_range(0.0, 1.0)
        .with_y_range(0.0, hi)
        .with_series(
            Series::new(
                format!("initial maps (median {})", median(first)),
                INITIAL,
                cumulative(first),
            )
            .dashed(),
        )
        .with_series(Series::new(
            format!("final maps (median {})", median(last)),
            FINAL,
            cumulative(last),
        ))
}

/// The size of a matrix figure with `panels` panels for `n` shapes: cells of about 12 px,
/// panels between 260 and 480 px.
fn matrix_size(n: usize, panels: usize) -> (u32, u32) {
    let side = (n as u32 * 12).clamp(260, 480);
    let margin = if n <= super::matrix::MAX_NAMED {
        150
    } else {
        70
    };
    let w = panels as u32 * (side + margin) + (panels as u32 - 1) * 24 + 130;
    (w, side + margin + 74)
}

/// Most shapes for which the per-pair matrices, the usage graph and the report's thumbnails
/// and pair table are drawn: past it a cell or a node is below a pixel and the report would
/// hold one row per map; the cumulative and per-iteration plots are drawn at any size.
pub const MAX_PICTURE_SHAPES: usize = 300;

/// Every plot a run has, with the file stem it is written under (`plots/STEM.png`); past
/// [`MAX_PICTURE_SHAPES`] shapes only the cumulative and per-iteration ones.
pub fn figures(result: &RunResult) -> Vec<(&'static str, Figure)> {
    let n = result.shapes.len();
    let names: Vec<String> = result.shapes.iter().map(|s| s.name.clone()).collect();
    let first = &result.accuracy[0];
    let last = result.accuracy.last().unwrap_or(first);
    let iterations = &result.improvement.iterations;
    let mut out = Vec::new();

    for kind in KINDS {
        let a: Vec<f64> = first.values().filter_map(kind.pick).collect();
        let b: Vec<f64> = last.values().filter_map(kind.pick).collect();
        if a.is_empty() {
            continue;
        }
        let title = format!(
            "{} of all maps, initial vs final (cf. paper Fig. 6b)",
            kind.title
        );
        let chart = cumulative_chart(&title, "fraction of maps", kind.axis, &a, &b);
        out.push((
            match kind.file {
                "label_error" => "label_error_cumulative",
                _ => "landmark_error_cumulative",
            },
            Figure::Lines(vec![chart], LINE_SIZE.0, LINE_SIZE.1),
        ));
    }

    if let (Some(start), Some(end)) = (iterations.first(), iterations.last()) {
        let a: Vec<f64> = start.triangles.iter().map(|t| t.cost).collect();
        let b: Vec<f64> = end.triangles.iter().map(|t| t.cost).collect();
        let chart = cumulative_chart(
            "Cycle consistency of all triangles, initial vs final",
            "fraction of triangles",
            "cycle error C_γ (fraction of perimeter)",
            &a,
            &b,
        );
        out.push((
            "consistency_cumulative",
            Figure::Lines(vec![chart], LINE_SIZE.0, LINE_SIZE.1),
        ));
    }

    // A panel's values: the pairs where `value` gives one.
    fn panel<T>(table: &PairTable<T>, value: impl Fn(&T) -> Option<f64>) -> PairTable<f64> {
        let mut out = PairTable::new(table.shape_count());
        for ((i, j), v) in table.iter() {
            if let Some(v) = value(v) {
                out.insert(i, j, v);
            }
        }
        out
    }
    if n > MAX_PICTURE_SHAPES {
        // Past this, one cell per pair and one node per shape are smaller than a pixel: the
        // matrices and the usage graph are left out (their data are in pairs.csv, usage.csv
        // and usage.dot).
        out.push(iterations_figure(result));
        return out;
    }
    for kind in KINDS {
        if !first.values().any(|a| (kind.pick)(a).is_some()) {
            continue;
        }
        let title = format!(
            "{} of each map m_ij, shared colour scale (cf. paper Fig. 11)",
            kind.title
        );
        let chart = MatrixChart::new(title, names.clone(), kind.short)
            .with_panel("initial maps", panel(first, kind.pick))
            .with_panel("final maps", panel(last, kind.pick));
        let (w, h) = matrix_size(n, 2);
        out.push((
            match kind.file {
                "label_error" => "label_error_matrix",
                _ => "landmark_error_matrix",
            },
            Figure::Matrix(chart, w, h),
        ));
    }

    if let Some(start) = iterations.first() {
        let chart = MatrixChart::new(
            "Edge costs c_e of the first LP (cf. paper Fig. 7b)",
            names.clone(),
            "LP cost c_e",
        )
        .with_panel(
            "first LP",
            result.initial.table().map(|(i, j), _| start.lp.cost(i, j)),
        );
        let (w, h) = matrix_size(n, 1);
        out.push(("lp_costs", Figure::Matrix(chart, w, h)));
    }

    let usage = result.improvement.usage();
    let chart = MatrixChart::new(
        "Uses of each original map by the final maps (cf. paper Fig. 7c)",
        names.clone(),
        "final maps using it",
    )
    .with_integer(true)
    .with_panel("original map m_ij", usage.map(|_, &u| u as f64));
    let (w, h) = matrix_size(n, 1);
    out.push(("usage", Figure::Matrix(chart, w, h)));

    // The drawing of `usage.dot`: the same 2n edges, the shapes in the order of `order.csv`.
    let points: Vec<&[nalgebra::Point2<f64>]> = result
        .shapes
        .iter()
        .map(|s| s.shape.points.as_slice())
        .collect();
    let graph = UsageGraph::new(
        "Most-used original maps (usage.dot; cf. paper Fig. 7c)",
        names,
        crate::structure::usage_edges(&usage, 2 * n),
    )
    .with_order(result.order.clone())
    .with_outlines(points.iter().map(|p| p.to_vec()).collect());
    out.push((
        "usage_graph",
        Figure::Graph(graph, GRAPH_SIZE.0, GRAPH_SIZE.1),
    ));

    out.push(iterations_figure(result));
    out
}

/// The figure of LP objective, consistency and mean errors per iteration.
fn iterations_figure(result: &RunResult) -> (&'static str, Figure) {
    let iterations = &result.improvement.iterations;
    let rows: Vec<f64> = (0..iterations.len()).map(|k| k as f64).collect();
    let objective = LineChart::new(
        "LP objective Σ w_e c_e per iteration",
        "iteration",
        "LP objective",
    )
    .with_x_integer(true)
    .with_series(
        Series::new(
            "LP objective",
            palette::OKABE_ITO[2],
            rows.iter()
                .zip(iterations)
                .map(|(&k, it)| (k, it.lp.objective))
                .collect(),
        )
        .with_markers(),
    );
    let mut quality = LineChart::new(
        "Consistency and accuracy per iteration",
        "iteration",
        "mean error",
    )
    .with_x_integer(true)
    .with_series(
        Series::new(
            "consistency (mean C_γ)",
            palette::OKABE_ITO[5],
            rows.iter()
                .zip(iterations)
                .map(|(&k, it)| (k, it.consistency))
                .collect(),
        )
        .with_markers(),
    );
    for (kind, color) in KINDS.iter().zip([FINAL, palette::OKABE_ITO[1]]) {
        let means: Vec<(f64, f64)> = result
            .accuracy
            .iter()
            .enumerate()
            .filter_map(|(k, acc)| {
                let values: Vec<f64> = acc.values().filter_map(kind.pick).collect();
                Stats::of(&values).map(|s| (k as f64, s.mean))
            })
            .collect();
        if !means.is_empty() {
            quality = quality.with_series(
                Series::new(format!("mean {}", kind.short), color, means)
                    .dashed()
                    .with_markers(),
            );
        }
    }
    let top = quality
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0, f64::max);
    let quality = quality.with_y_range(0.0, nice_range(0.0, top, false).1);
    let x_hi = nice_range(0.0, (iterations.len().max(2) - 1) as f64, true).1;
    let objective = objective.with_x_range(0.0, x_hi);
    let quality = quality.with_x_range(0.0, x_hi);
    (
        "iterations",
        Figure::Lines(vec![objective, quality], LINE_SIZE.0, 640),
    )
}
