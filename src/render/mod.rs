//! Drawing a run: label transfer pictures (paper Fig. 6c), plots as PNG and SVG (Figs. 6b, 7b,
//! 7c, 11) and a self-contained HTML report.
//!
//! Everything is drawn with tiny-skia and the DejaVu Sans font embedded in the binary, so the
//! pictures need no system fonts or libraries and the same run gives the same bytes on every
//! machine. This is the only module that works in `f32` pixels.
//!
//! [`render_run`] writes:
//!
//! | path | content |
//! |---|---|
//! | `plots/label_error_cumulative.{png,svg}` | sorted label errors of all maps, initial vs final (when labelled) |
//! | `plots/landmark_error_cumulative.{png,svg}` | the same for landmark errors (when there are landmarks) |
//! | `plots/consistency_cumulative.{png,svg}` | sorted C_γ of all triangles, first vs last iteration |
//! | `plots/label_error_matrix.{png,svg}` | label error per map, initial and final, one colour scale |
//! | `plots/landmark_error_matrix.{png,svg}` | the same for landmark errors |
//! | `plots/lp_costs.{png,svg}` | the first LP's edge costs |
//! | `plots/usage.{png,svg}` | how many final maps use each original map |
//! | `plots/usage_graph.{png,svg}` | the most-used original maps as a graph, shapes in seriated order ([`UsageGraph`]) |
//! | `plots/iterations.{png,svg}` | LP objective, consistency and mean errors per iteration |
//! | `plots/procrustes.{png,svg}` | the outlines in the reference's point order after Procrustes alignment, and their mean |
//! | `plots/pca.{png,svg}` | each shape's scores on the first two principal components, coloured by class |
//! | `transfer/SOURCE__TARGET.png` | label transfer for the chosen pairs ([`transfer`]); named by [`transfer_path`] |
//! | `report.html` | all of the above with the summary, iteration and pair tables |
//!
//! The pieces work on plain data too:
//!
//! ```
//! use contourmaps::render::{LineChart, Rect, Series, BACKGROUND, FINAL};
//! let chart = LineChart::new("diagonal", "x", "y")
//!     .with_x_range(0.0, 1.0)
//!     .with_y_range(0.0, 1.0)
//!     .with_series(Series::new("y = x", FINAL, vec![(0.0, 0.0), (1.0, 1.0)]));
//! let image = chart.to_image(320, 240);
//! let frame = chart.frame(Rect::new(0.0, 0.0, 320.0, 240.0));
//! let (x, y) = frame.to_pixel(0.9, 0.1); // far from the line and the grid
//! assert_eq!(image.pixel(x as u32, y as u32), Some(BACKGROUND));
//! assert_eq!(&image.to_png()[1..4], b"PNG");
//! ```

mod axes;
mod canvas;
mod figures;
pub mod graph;
mod matrix;
mod morpho;
mod outline;
mod pair;
mod palette;
mod plot;
mod report;
mod surface;
mod svg;
mod text;
pub mod transfer;

pub use axes::Frame;
pub use canvas::{Image, BACKGROUND};
pub use figures::{figures, Figure, MAX_PICTURE_SHAPES};
pub use graph::{GraphLayout, UsageGraph};
pub use matrix::MatrixChart;
pub use pair::draw_pair;
pub use palette::{category, hue, viridis, Color, FINAL, INITIAL, OKABE_ITO};
pub use plot::{cumulative, stack_image, stack_svg, LineChart, Series, CUMULATIVE_STEPS};
pub use surface::{HAlign, Pen, Rect, Surface, TextStyle, VAlign};
pub use svg::SvgDocument;
pub use transfer::{draw_transfer, MapView, ShapeView, TransferScene, TRANSFER_SIZE};

use report::{report_html, Picture};

use crate::eval::Accuracy;
use crate::output::Staging;
use crate::pipeline::RunResult;
use crate::{Error, PairTable, Progress, Result};

/// What [`render_run`] draws.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct RenderOptions {
    /// How many pairs get a transfer picture, chosen by how much their error changed; besides
    /// them, one pair onto each shape flagged for checking. 0 draws only
    /// [`RenderOptions::pairs`].
    ///
    /// Default value: 12.
    pub transfer: usize,
    /// Pairs (source name, target name) that get a transfer picture as well.
    ///
    /// Default value: none.
    pub pairs: Vec<(String, String)>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            transfer: 12,
            pairs: Vec::new(),
        }
    }
}

impl RenderOptions {
    /// Sets [`RenderOptions::transfer`].
    pub fn with_transfer(mut self, value: usize) -> Self {
        self.transfer = value;
        self
    }

    /// Sets [`RenderOptions::pairs`].
    pub fn with_pairs(mut self, value: Vec<(String, String)>) -> Self {
        self.pairs = value;
        self
    }
}

/// How much the picture of source `s` and target `t` changed between the initial and the final
/// maps: the change of the label error of m_ts (what the picture colours), else of the landmark
/// error of m_st (what its dashed lines show), else the share of target points that m_ts sends
/// elsewhere.
fn change(result: &RunResult, s: usize, t: usize) -> f64 {
    let first = &result.accuracy[0];
    let last = result.accuracy.last().unwrap_or(first);
    let at = |table: &PairTable<Accuracy>, i, j| table.get(i, j).copied().unwrap_or_default();
    let (a, b) = (at(first, t, s), at(last, t, s));
    if let (Some(a), Some(b)) = (a.label, b.label) {
        return (a - b).abs();
    }
    let (a, b) = (at(first, s, t), at(last, s, t));
    if let (Some(a), Some(b)) = (a.landmark, b.landmark) {
        return (a - b).abs();
    }
    match (result.initial.get(t, s), result.improvement.maps.get(t, s)) {
        (Some(a), Some(b)) => {
            let moved = a
                .image()
                .iter()
                .zip(b.image())
                .filter(|(p, q)| p != q)
                .count();
            moved as f64 / a.len().max(1) as f64
        }
        _ => 0.0,
    }
}

/// The (source, target) pairs that get a transfer picture: the `options.transfer` pairs whose
/// error changed most (see [`transfer`]; ties by source then target name), then (unless
/// `options.transfer` is 0) one pair onto each shape flagged for checking ([`crate::Trust`])
/// that is not yet a target, then `options.pairs`, without repeats.
///
/// # Errors
/// [`Error::InvalidOption`] (`--pair`) when a requested pair names an unknown shape, the same
/// shape twice, or shapes without maps between them.
pub fn transfer_pairs(result: &RunResult, options: &RenderOptions) -> Result<Vec<(usize, usize)>> {
    // The pairs with maps both ways, initial and final (the graph's), in (s, t) order.
    let mut ranked: Vec<(f64, usize, usize)> = result
        .initial
        .pairs()
        .map(|(t, s)| (s, t))
        .filter(|&(s, t)| {
            result.initial.get(t, s).is_some() && result.improvement.maps.get(t, s).is_some()
        })
        .map(|(s, t)| (change(result, s, t), s, t))
        .collect();
    // Shapes are sorted by name, so index order is name order.
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    // Every flagged shape is shown, as the target of its pair that changed most (or, when
    // nothing changed, of its first), besides the pairs that changed most.
    let flagged: Vec<usize> = (0..result.shapes.len())
        .filter(|&k| result.trust.shapes.get(k).is_some_and(|t| t.flagged()))
        .collect();
    let mut pairs: Vec<(usize, usize)> = ranked
        .iter()
        .take(options.transfer)
        .map(|&(_, s, t)| (s, t))
        .collect();
    // `transfer` 0 asks for no chosen pictures, only `pairs`.
    for &k in flagged.iter().filter(|_| options.transfer > 0) {
        if pairs.iter().any(|&(_, t)| t == k) {
            continue;
        }
        if let Some(&(_, s, t)) = ranked.iter().find(|&&(_, _, t)| t == k) {
            pairs.push((s, t));
        }
    }
    let names: Vec<String> = result.shapes.iter().map(|s| s.name.clone()).collect();
    check_pair_names(&names, &options.pairs)?;
    let find = |name: &str| {
        names
            .iter()
            .position(|n| n == name)
            .expect("check_pair_names found it")
    };
    for (source, target) in &options.pairs {
        let (s, t) = (find(source), find(target));
        let has =
            |maps: &crate::MapCollection| maps.get(s, t).is_some() && maps.get(t, s).is_some();
        if !has(&result.initial) || !has(&result.improvement.maps) {
            return Err(Error::InvalidOption {
                option: "RenderOptions::pairs",
                reason: format!("the run has no maps between {source:?} and {target:?}"),
            });
        }
        if !pairs.contains(&(s, t)) {
            pairs.push((s, t));
        }
    }
    Ok(pairs)
}

/// Checks requested transfer pairs against the shape names, before any work is done.
///
/// # Errors
/// [`Error::InvalidOption`] (`RenderOptions::pairs`) when a pair names an unknown shape or the
/// same shape twice.
pub fn check_pair_names(names: &[String], pairs: &[(String, String)]) -> Result<()> {
    for (source, target) in pairs {
        for name in [source, target] {
            if !names.contains(name) {
                return Err(Error::InvalidOption {
                    option: "RenderOptions::pairs",
                    reason: format!("no shape named {name:?}"),
                });
            }
        }
        if source == target {
            return Err(Error::InvalidOption {
                option: "RenderOptions::pairs",
                reason: format!("{source:?} is both source and target"),
            });
        }
    }
    Ok(())
}

/// The path of the transfer picture from shape `s` to shape `t` of `names` (sorted).
///
/// `transfer/SOURCE__TARGET.png` where that names one pair only: where neither name holds
/// `__`, the source does not end with `_` and the target does not start with one, so `__`
/// occurs once and marks the split. Otherwise (`a__b` → `c` and `a` → `b__c` would both be
/// `a__b__c.png`) the shapes' positions in name order, from 1, follow:
/// `transfer/a__b__c.1-3.png`. Such a name has `__` at least twice, so it is never a plain
/// pair's, and the positions tell it from every other.
pub fn transfer_path(names: &[String], s: usize, t: usize) -> String {
    let joined = format!("{}__{}", names[s], names[t]);
    let splits = joined.as_bytes().windows(2).filter(|w| w == b"__").count();
    if splits == 1 {
        format!("transfer/{joined}.png")
    } else {
        format!("transfer/{joined}.{}-{}.png", s + 1, t + 1)
    }
}

/// The transfer picture of source `s` and target `t`.
///
/// # Panics
/// When `s` or `t` is not a shape of the run, or a map between them is missing.
pub fn transfer_image(result: &RunResult, s: usize, t: usize) -> Image {
    let view = |k: usize| {
        let shape = &result.shapes[k];
        ShapeView {
            name: &shape.name,
            points: &shape.shape.points,
            labels: shape.truth.labels.as_deref(),
            landmarks: &shape.truth.landmarks,
        }
    };
    let first = &result.accuracy[0];
    let last = result.accuracy.last().unwrap_or(first);
    fn map<'a>(
        maps: &'a crate::MapCollection,
        accuracy: &PairTable<Accuracy>,
        s: usize,
        t: usize,
    ) -> MapView<'a> {
        MapView {
            target_to_source: maps.get(t, s).expect("the pair has maps"),
            source_to_target: maps.get(s, t).expect("the pair has maps"),
            label_error: accuracy.get(t, s).and_then(|a| a.label),
            landmark_error: accuracy.get(s, t).and_then(|a| a.landmark),
        }
    }
    let scene = TransferScene {
        source: view(s),
        target: view(t),
        label_names: &result.label_names,
        initial: map(&result.initial, first, s, t),
        last: map(&result.improvement.maps, last, s, t),
    };
    draw_transfer(&scene, TRANSFER_SIZE.0, TRANSFER_SIZE.1)
}

/// Writes the plots, the transfer pictures and `report.html` of a run (see the module docs for
/// the list) into `staging`, and returns the paths written, relative to it, in writing order.
///
/// The output depends only on `result` and `options`: the same run gives the same bytes.
///
/// # Errors
/// [`Error::InvalidOption`] for a requested pair that is not in the run, [`Error::Io`] when a
/// file cannot be written.
///
/// # Panics
/// When `result` has no evaluated collection or no iteration row (a result of
/// [`crate::pipeline::run`] always has both).
///
/// # Complexity
/// A few milliseconds per picture (0.15 s for 20 shapes, 31 files); the matrices and the pair
/// table grow with the maps, and past [`MAX_PICTURE_SHAPES`] shapes are left out, the
/// cumulative curves sampled at [`CUMULATIVE_STEPS`] fractions.
pub fn render_run(
    result: &RunResult,
    options: &RenderOptions,
    staging: &Staging,
    progress: &dyn Progress,
) -> Result<Vec<String>> {
    let pairs = transfer_pairs(result, options)?;
    let figures = figures(result);
    progress.start(
        &format!(
            "drawing ({} plots, {} label transfers, report)",
            figures.len(),
            pairs.len()
        ),
        (figures.len() + pairs.len() + 1) as u64,
    );
    let mut written = Vec::new();
    let mut plots = Vec::new();
    for (stem, figure) in figures {
        let png = figure.to_image().to_png();
        let path = format!("plots/{stem}.png");
        staging.write(&path, &png)?;
        written.push(path.clone());
        let svg_path = format!("plots/{stem}.svg");
        staging.write(&svg_path, figure.to_svg().as_bytes())?;
        written.push(svg_path.clone());
        plots.push(Picture {
            caption: format!("Vector copy: {svg_path}."),
            path,
            png,
        });
        progress.advance(1);
    }
    let mut transfers = Vec::new();
    let names: Vec<String> = result.shapes.iter().map(|s| s.name.clone()).collect();
    for (s, t) in pairs {
        let (source, target) = (&result.shapes[s].name, &result.shapes[t].name);
        let path = transfer_path(&names, s, t);
        let png = transfer_image(result, s, t).to_png();
        staging.write(&path, &png)?;
        written.push(path.clone());
        transfers.push(Picture {
            path,
            caption: format!("{source} → {target}"),
            png,
        });
        progress.advance(1);
    }
    let html = report_html(result, &plots, &transfers);
    staging.write("report.html", html.as_bytes())?;
    written.push("report.html".into());
    progress.advance(1);
    progress.finish();
    Ok(written)
}

/// The cumulative-accuracy chart of `contourmaps compare`: one curve per method, of the
/// landmark error when the collection has landmarks, else of the label error; `None` without
/// truth.
pub fn compare_chart(comparisons: &[crate::pipeline::Comparison]) -> Option<LineChart> {
    let has_landmarks = comparisons
        .first()?
        .result
        .accuracy
        .last()?
        .values()
        .any(|a| a.landmark.is_some());
    let pick = |a: &crate::eval::Accuracy| if has_landmarks { a.landmark } else { a.label };
    let what = if has_landmarks {
        "landmark error"
    } else {
        "label error"
    };
    let mut top: f64 = 0.0;
    let mut chart = LineChart::new(
        format!("{what} of the final maps, by method"),
        "fraction of maps",
        what,
    )
    .with_x_range(0.0, 1.0);
    for (k, c) in comparisons.iter().enumerate() {
        let errors: Vec<f64> = c
            .result
            .accuracy
            .last()?
            .values()
            .filter_map(pick)
            .collect();
        if errors.is_empty() {
            return None;
        }
        top = errors.iter().copied().fold(top, f64::max);
        chart = chart.with_series(Series::new(
            c.method.name(),
            category(k),
            cumulative(&errors),
        ));
    }
    Some(chart.with_y_range(0.0, top.max(1e-3) * 1.05))
}
