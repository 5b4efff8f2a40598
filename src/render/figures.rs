//! The plots of a run (`plots/*`): which ones it has and what data goes into each.

use super::axes::nice_range;
use super::canvas::Image;
use super::graph::UsageGraph;
use super::matrix::MatrixChart;
use super::morpho::{OutlinesChart, ScatterChart, ScatterPoint};
use super::palette::{self, FINAL, INITIAL};
use super::plot::{cumulative, stack_image, stack_svg, LineChart, Series};
use crate::eval::{Accuracy, Stats};
use crate::pipeline::RunResult;
use crate::Morphometrics;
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
    /// Outlines superimposed with their mean.
    Outlines(OutlinesChart, u32, u32),
    /// A scatter plot.
    Scatter(ScatterChart, u32, u32),
}

impl Figure {
    /// The figure as a raster.
    pub fn to_image(&self) -> Image {
        match self {
            Figure::Lines(charts, w, h) => stack_image(charts, *w, *h),
            Figure::Matrix(chart, w, h) => chart.to_image(*w, *h),
            Figure::Graph(graph, w, h) => graph.to_image(*w, *h),
            Figure::Outlines(chart, w, h) => chart.to_image(*w, *h),
            Figure::Scatter(chart, w, h) => chart.to_image(*w, *h),
        }
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        match self {
            Figure::Lines(charts, w, h) => stack_svg(charts, *w, *h),
            Figure::Matrix(chart, w, h) => chart.to_svg(*w, *h),
            Figure::Graph(graph, w, h) => graph.to_svg(*w, *h),
            Figure::Outlines(chart, w, h) => chart.to_svg(*w, *h),
            Figure::Scatter(chart, w, h) => chart.to_svg(*w, *h),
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
    cumulative_file: &'static str,
    matrix_file: &'static str,
    title: &'static str,
    axis: &'static str,
    short: &'static str,
    pick: fn(&Accuracy) -> Option<f64>,
}

const KINDS: [Kind; 2] = [
    Kind {
        cumulative_file: "label_error_cumulative",
        matrix_file: "label_error_matrix",
        title: "Label error",
        axis: "label error (fraction of points)",
        short: "label error",
        pick: |a| a.label,
    },
    Kind {
        cumulative_file: "landmark_error_cumulative",
        matrix_file: "landmark_error_matrix",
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

/// Each shape's class as a number (classes numbered in name order), for colouring; empty when
/// no shape has a class.
fn class_numbers(result: &RunResult) -> Vec<Option<usize>> {
    let mut classes: Vec<&str> = result
        .shapes
        .iter()
        .filter_map(|s| s.class.as_deref())
        .collect();
    if classes.is_empty() {
        return Vec::new();
    }
    classes.sort_unstable();
    classes.dedup();
    result
        .shapes
        .iter()
        .map(|s| {
            s.class
                .as_deref()
                .and_then(|c| classes.binary_search(&c).ok())
        })
        .collect()
}

/// A panel's values: the pairs of `table` where `value` gives one.
fn panel<T>(table: &PairTable<T>, value: impl Fn(&T) -> Option<f64>) -> PairTable<f64> {
    let mut out = PairTable::new(table.shape_count());
    for ((i, j), v) in table.iter() {
        if let Some(v) = value(v) {
            out.insert(i, j, v);
        }
    }
    out
}

/// Most shapes for which the per-pair matrices, the usage graph and the report's thumbnails
/// and pair table are drawn: past it a cell or a node is below a pixel and the report would
/// hold one row per map; the cumulative and per-iteration plots are drawn at any size.
pub const MAX_PICTURE_SHAPES: usize = 300;

/// Every plot a run has, with the file stem it is written under (`plots/STEM.png`); past
/// [`MAX_PICTURE_SHAPES`] shapes only the cumulative and per-iteration ones (the matrices'
/// and the usage graph's data are in pairs.csv, usage.csv and usage.dot).
pub fn figures(result: &RunResult) -> Vec<(&'static str, Figure)> {
    let mut out = cumulative_errors(result);
    out.extend(consistency_curves(result));
    if result.shapes.len() <= MAX_PICTURE_SHAPES {
        out.extend(error_matrices(result));
        out.extend(lp_costs(result));
        out.push(("usage", usage_matrix(result)));
        out.push(("usage_graph", usage_graph(result)));
    }
    out.push(("iterations", iterations(result)));
    // No morphometric plots when they cannot be computed (final maps missing).
    if let Ok(morphometrics) = result.morphometrics() {
        out.push(("procrustes", procrustes_outlines(result, morphometrics)));
        out.extend(pca_scores(result, morphometrics).map(|f| ("pca", f)));
    }
    out
}

/// The sorted label and landmark errors of all maps, initial against final (paper Fig. 6b):
/// one figure per kind of truth the collection has.
fn cumulative_errors(result: &RunResult) -> Vec<(&'static str, Figure)> {
    let first = &result.accuracy[0];
    let last = result.accuracy.last().unwrap_or(first);
    KINDS
        .iter()
        .filter_map(|kind| {
            let a: Vec<f64> = first.values().filter_map(kind.pick).collect();
            let b: Vec<f64> = last.values().filter_map(kind.pick).collect();
            if a.is_empty() {
                return None;
            }
            let title = format!(
                "{} of all maps, initial vs final (cf. paper Fig. 6b)",
                kind.title
            );
            let chart = cumulative_chart(&title, "fraction of maps", kind.axis, &a, &b);
            Some((
                kind.cumulative_file,
                Figure::Lines(vec![chart], LINE_SIZE.0, LINE_SIZE.1),
            ))
        })
        .collect()
}

/// The sorted C_γ of all triangles, first against last iteration.
fn consistency_curves(result: &RunResult) -> Option<(&'static str, Figure)> {
    let iterations = &result.improvement.iterations;
    let (start, end) = (iterations.first()?, iterations.last()?);
    let a: Vec<f64> = start.triangles.iter().map(|t| t.cost).collect();
    let b: Vec<f64> = end.triangles.iter().map(|t| t.cost).collect();
    let chart = cumulative_chart(
        "Cycle consistency of all triangles, initial vs final",
        "fraction of triangles",
        "cycle error C_γ (fraction of perimeter)",
        &a,
        &b,
    );
    Some((
        "consistency_cumulative",
        Figure::Lines(vec![chart], LINE_SIZE.0, LINE_SIZE.1),
    ))
}

/// The error of each map m_ij, initial and final on one colour scale (paper Fig. 11), per
/// kind of truth; shapes coloured by class.
fn error_matrices(result: &RunResult) -> Vec<(&'static str, Figure)> {
    let n = result.shapes.len();
    let first = &result.accuracy[0];
    let last = result.accuracy.last().unwrap_or(first);
    KINDS
        .iter()
        .filter(|kind| first.values().any(|a| (kind.pick)(a).is_some()))
        .map(|kind| {
            let title = format!(
                "{} of each map m_ij, shared colour scale (cf. paper Fig. 11)",
                kind.title
            );
            let chart = MatrixChart::new(title, result.names(), kind.short)
                .with_classes(class_numbers(result))
                .with_panel("initial maps", panel(first, kind.pick))
                .with_panel("final maps", panel(last, kind.pick));
            let (w, h) = matrix_size(n, 2);
            (kind.matrix_file, Figure::Matrix(chart, w, h))
        })
        .collect()
}

/// The edge costs of the first LP (paper Fig. 7b).
fn lp_costs(result: &RunResult) -> Option<(&'static str, Figure)> {
    let start = result.improvement.iterations.first()?;
    let chart = MatrixChart::new(
        "Edge costs c_e of the first LP (cf. paper Fig. 7b)",
        result.names(),
        "LP cost c_e",
    )
    .with_classes(class_numbers(result))
    .with_panel(
        "first LP",
        result.initial.table().map(|(i, j), _| start.lp.cost(i, j)),
    );
    let (w, h) = matrix_size(result.shapes.len(), 1);
    Some(("lp_costs", Figure::Matrix(chart, w, h)))
}

/// How many final maps use each original map (paper Fig. 7c).
fn usage_matrix(result: &RunResult) -> Figure {
    let (usage, _) = result.usage();
    let chart = MatrixChart::new(
        "Uses of each original map by the final maps (cf. paper Fig. 7c)",
        result.names(),
        "final maps using it",
    )
    .with_integer(true)
    .with_classes(class_numbers(result))
    .with_panel("original map m_ij", usage.map(|_, &u| u as f64));
    let (w, h) = matrix_size(result.shapes.len(), 1);
    Figure::Matrix(chart, w, h)
}

/// The drawing of `usage.dot`: the same 2n edges, the shapes in the order of `order.csv`, each
/// node ringed in its class's colour.
fn usage_graph(result: &RunResult) -> Figure {
    let n = result.shapes.len();
    let (usage, _) = result.usage();
    let graph = UsageGraph::new(
        "Most-used original maps (usage.dot; cf. paper Fig. 7c)",
        result.names(),
        crate::structure::usage_edges(&usage, 2 * n),
    )
    .with_order(result.order.clone())
    .with_classes(class_numbers(result))
    .with_outlines(
        result
            .shapes
            .iter()
            .map(|s| s.shape.points.clone())
            .collect(),
    );
    Figure::Graph(graph, GRAPH_SIZE.0, GRAPH_SIZE.1)
}

/// The LP objective, and the consistency and mean errors, per iteration.
fn iterations(result: &RunResult) -> Figure {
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
    Figure::Lines(vec![objective, quality], LINE_SIZE.0, 640)
}

/// The size of the morphometric plots in pixels.
const MORPHO_SIZE: (u32, u32) = (640, 600);

/// Each shape's colour by class ([`class_numbers`]), [`FINAL`] for all when there are no
/// classes; and the legend of the classes.
fn class_colors(result: &RunResult) -> (Vec<palette::Color>, Vec<(String, palette::Color)>) {
    let numbers = class_numbers(result);
    let colors = (0..result.shapes.len())
        .map(|k| match numbers.get(k).copied().flatten() {
            Some(c) => palette::category(c),
            None => FINAL,
        })
        .collect();
    let mut classes: Vec<(usize, &str)> = numbers
        .iter()
        .zip(&result.shapes)
        .filter_map(|(c, s)| Some(((*c)?, s.class.as_deref()?)))
        .collect();
    classes.sort_unstable();
    classes.dedup();
    let legend = classes
        .into_iter()
        .map(|(c, name)| (name.to_string(), palette::category(c)))
        .collect();
    (colors, legend)
}

/// The aligned outlines of `corresponded/aligned.csv`, coloured by class, with their mean and
/// the reference's landmarks on it.
fn procrustes_outlines(result: &RunResult, morphometrics: &Morphometrics) -> Figure {
    let (corresponded, fit) = (&morphometrics.corresponded, &morphometrics.procrustes);
    let (colors, legend) = class_colors(result);
    let reference = &result.shapes[corresponded.reference];
    let marks: Vec<usize> = reference
        .truth
        .landmarks
        .values()
        .map(|&p| p as usize)
        .collect();
    let mut outlines = OutlinesChart::new(format!(
        "{} outlines after Procrustes alignment, and their mean (reference {})",
        result.shapes.len(),
        reference.name
    ))
    .with_mean(fit.mean.clone(), marks)
    .with_legend(legend);
    for (aligned, &color) in fit.aligned.iter().zip(&colors) {
        outlines = outlines.with_outline(aligned.clone(), color);
    }
    Figure::Outlines(outlines, MORPHO_SIZE.0, MORPHO_SIZE.1)
}

/// Each shape's PC1 and PC2 scores, coloured by class, named up to 40 shapes; none with fewer
/// than two components.
fn pca_scores(result: &RunResult, morphometrics: &Morphometrics) -> Option<Figure> {
    let pca = &morphometrics.procrustes.pca;
    if pca.variance.len() < 2 {
        return None;
    }
    let (colors, legend) = class_colors(result);
    let share = |k: usize| 100.0 * pca.variance[k] / pca.total_variance.max(f64::MIN_POSITIVE);
    let mut chart = ScatterChart::new(
        "Principal components of the Procrustes coordinates",
        format!("PC1 ({:.1}% of the variance)", share(0)),
        format!("PC2 ({:.1}%)", share(1)),
    )
    .with_legend(legend);
    let named = result.shapes.len() <= 40;
    for (k, scores) in pca.scores.iter().enumerate() {
        chart = chart.with_point(ScatterPoint {
            x: scores[0],
            y: scores[1],
            color: colors[k],
            label: if named {
                result.shapes[k].name.clone()
            } else {
                String::new()
            },
        });
    }
    Some(Figure::Scatter(chart, MORPHO_SIZE.0, MORPHO_SIZE.1))
}
