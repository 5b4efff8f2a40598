//! `summary.json`: a run's headline numbers, the options it used, and its timings.

use super::{stats, Staging};
use crate::eval::{Accuracy, Stats};
use crate::pipeline::{AccuracyPairs, RunResult, UsageSources};
use crate::{Error, Result};
use serde::Serialize;
use std::time::Instant;

/// A shape a run left out (`--skip-bad`).
#[derive(Debug, Clone, Serialize)]
pub struct SkippedShape {
    /// The file.
    pub file: String,
    /// Why it was left out.
    pub error: String,
}

#[derive(Serialize)]
struct Before<T> {
    initial: T,
    #[serde(rename = "final")]
    last: T,
}

#[derive(Serialize)]
struct Summary<'a> {
    shapes: usize,
    points: usize,
    iterations: usize,
    lp_solves: usize,
    stop_reason: &'a str,
    method: &'a str,
    lp_solver: &'a str,
    /// Unordered pairs aligned by DTW: every pair, or the `--neighbors` graph's.
    matched_pairs: usize,
    /// Ordered pairs whose final map is in `maps/final.*`: every pair, except for a sparse
    /// graph past the completion limit.
    final_maps: usize,
    /// Which ordered pairs the final errors are over: `"all"`, or `{"sampled": K}` for a fixed
    /// random sample of K pairs when a sparse graph's final maps are not all materialised.
    accuracy_pairs: serde_json::Value,
    /// Which source shapes `usage.csv` counts the final maps of: `"all"`, or `{"sampled": K}`
    /// for a fixed random sample of K sources past [`crate::USAGE_SAMPLE`] shapes of a sparse
    /// graph (the counts scaled by n / K).
    usage_sources: serde_json::Value,
    /// For a sparse graph, the absolute path-length tolerance its final paths were found
    /// under (`ImproveOptions::path_tolerance` × the largest edge cost of `graph_costs.csv`).
    #[serde(skip_serializing_if = "Option::is_none")]
    path_tolerance: Option<f64>,
    /// Under `--refine elastic`, the unordered pairs whose maps are the refined ones.
    #[serde(skip_serializing_if = "Option::is_none")]
    refined_pairs: Option<usize>,
    consistency: Before<f64>,
    label_error: Option<Before<Stats>>,
    landmark_error: Option<Before<Stats>>,
    /// With anchors only: which, how many matched pairs shared one, and the landmarks
    /// `landmark_error` is measured on (the others).
    #[serde(skip_serializing_if = "Option::is_none")]
    anchors: Option<Anchors>,
    options: serde_json::Value,
    /// The front end the DTW maps came from, and under `--features auto` every candidate's
    /// mean warp residual; null for maps given to `improve`.
    front_end: serde_json::Value,
    /// How many shapes `shapes.csv` flags for checking (`flagged` true).
    shapes_to_check: usize,
    /// What the run warns about the collection (all outlines congruent); empty when nothing.
    warnings: Vec<String>,
    skipped: &'a [SkippedShape],
    timings: Timings,
}

#[derive(Serialize)]
struct Anchors {
    names: Vec<String>,
    /// Unordered matched pairs whose two shapes share at least one anchor.
    anchored_pairs: usize,
    /// The landmarks `landmark_error` is measured on: every landmark name but the anchors.
    landmark_error_on: Vec<String>,
}

/// The anchors of a run and what its landmark error is measured on; `None` without anchors.
fn anchors(result: &RunResult) -> Option<Anchors> {
    let names = &result.options.align.anchors;
    if names.is_empty() {
        return None;
    }
    let carries = |i: usize, name: &String| result.shapes[i].truth.landmarks.contains_key(name);
    let anchored_pairs = result
        .initial
        .pairs()
        .filter(|&(i, j)| i < j && names.iter().any(|a| carries(i, a) && carries(j, a)))
        .count();
    let mut on: Vec<String> = result
        .shapes
        .iter()
        .flat_map(|s| s.truth.landmarks.keys())
        .filter(|name| !names.contains(name))
        .cloned()
        .collect();
    on.sort();
    on.dedup();
    Some(Anchors {
        names: names.clone(),
        anchored_pairs,
        landmark_error_on: on,
    })
}

#[derive(Serialize)]
struct Timings {
    #[serde(flatten)]
    stages: crate::pipeline::Timings,
    write: f64,
}

/// Writes `summary.json`; `started` is when writing the run began (its `write` timing).
pub(super) fn write_summary(
    result: &RunResult,
    skipped: &[SkippedShape],
    started: Instant,
    staging: &Staging,
) -> Result<()> {
    let json = summary_json(result, skipped, started.elapsed().as_secs_f64())?;
    staging.write("summary.json", json.as_bytes())
}

/// The text of `summary.json` (pretty-printed JSON): counts, stop reason, accuracy, options,
/// the front end, the files `skipped` left out, and the timings, with `write_seconds` as the
/// time spent writing the run.
///
/// # Errors
/// [`Error::InvalidMaps`] when a value cannot be formatted (never for a result of
/// [`crate::run`]).
pub fn summary_json(
    result: &RunResult,
    skipped: &[SkippedShape],
    write_seconds: f64,
) -> Result<String> {
    let improvement = &result.improvement;
    let first = &result.accuracy[0];
    let last = result.final_accuracy();
    let both = |pick: fn(&Accuracy) -> Option<f64>| {
        Some(Before {
            initial: stats(first, pick)?,
            last: stats(last, pick)?,
        })
    };
    let (align, improve) = (&result.options.align, &result.options.improve);
    let summary = Summary {
        shapes: result.shapes.len(),
        points: result.shapes.first().map_or(0, |s| s.shape.len()),
        iterations: improvement.iterations.len() - 1,
        stop_reason: improvement.stop.as_str(),
        method: improve.method.name(),
        lp_solver: improve.lp.solver.name(),
        lp_solves: improvement.iterations.len(),
        matched_pairs: result.initial.len() / 2,
        final_maps: result.final_maps().len(),
        accuracy_pairs: match result.accuracy_pairs {
            AccuracyPairs::All => serde_json::json!("all"),
            AccuracyPairs::Sampled(k) => serde_json::json!({ "sampled": k }),
        },
        usage_sources: match result.usage_sources() {
            UsageSources::All => serde_json::json!("all"),
            UsageSources::Sampled(k) => serde_json::json!({ "sampled": k }),
        },
        path_tolerance: improvement.completion.as_ref().map(|t| t.tolerance()),
        refined_pairs: result
            .refined
            .as_ref()
            .map(|r| r.values().filter(|&&r| r).count() / 2),
        consistency: Before {
            initial: improvement.iterations[0].consistency,
            last: improvement.iterations.last().expect("one row").consistency,
        },
        label_error: both(|a| a.label),
        landmark_error: both(|a| a.landmark),
        anchors: anchors(result),
        options: serde_json::json!({
            "smoothing": align.smoothing,
            "features": align.features.name(),
            "step_penalty": align.step_penalty,
            "reflections": align.reflections,
            "refine": match (align.refine, align.elastic.field_sigma > 0.0) {
                (crate::Refine::Elastic, true) => "elastic-field",
                (refine, _) => refine.name(),
            },
            "neighbors": result.options.neighbors,
            "max_iterations": improve.max_iterations,
            "consistency_threshold": improve.consistency_threshold,
            "noise_tolerance": improve.noise_tolerance,
            "noise_resolution": improve.noise_resolution,
            "stall_tolerance": improve.stall_tolerance,
            "noise_floor": improve.noise_floor,
            "lp_generation": improve.lp.generation,
        }),
        front_end: result
            .front_end
            .as_ref()
            .map_or(serde_json::Value::Null, |f| {
                serde_json::json!({
                    "features": f.features.name(),
                    "self_ambiguous": f.self_ambiguous,
                    "scored_pairs": f.scored_pairs,
                    "candidates": f.candidates.iter().map(|c| serde_json::json!({
                        "features": c.features.name(),
                        "warp_residual": c.residual,
                    })).collect::<Vec<_>>(),
                })
            }),
        shapes_to_check: result.trust.flagged_count(),
        warnings: result.trust.warning().into_iter().collect(),
        skipped,
        timings: Timings {
            stages: result.timings,
            write: write_seconds,
        },
    };
    serde_json::to_string_pretty(&summary)
        .map_err(|e| Error::InvalidMaps(format!("cannot format summary: {e}")))
}
