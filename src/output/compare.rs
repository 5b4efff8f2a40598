//! `compare.csv` (one row per method on the same DTW maps) and its `summary.json`.

use super::{csv_bytes, opt, stats, Staging};
use crate::pipeline::Comparison;
use crate::{Error, Result};

/// Writes `compare.csv`: one row per method with its final accuracy and consistency, the
/// same bytes on every run; and `summary.json` with the methods and their seconds (the
/// `timings` object, which measures the run, as in `contourmaps run`'s `summary.json`).
///
/// # Errors
/// [`crate::Error::Io`] when a file cannot be written.
pub fn write_compare(comparisons: &[Comparison], staging: &Staging) -> Result<()> {
    let rows = comparisons.iter().map(|c| {
        let last = c.result.accuracy.last().expect("at least M⁰ is evaluated");
        let label = stats(last, |a| a.label);
        let landmark = stats(last, |a| a.landmark);
        let consistency = c
            .result
            .improvement
            .iterations
            .last()
            .expect("one row")
            .consistency;
        vec![
            c.method.name().to_string(),
            opt(label.map(|s| s.mean)),
            opt(label.map(|s| s.median)),
            opt(label.map(|s| s.p60)),
            opt(landmark.map(|s| s.mean)),
            opt(landmark.map(|s| s.median)),
            consistency.to_string(),
        ]
    });
    let header = [
        "method",
        "label_error_mean",
        "label_error_median",
        "label_error_p60",
        "landmark_error_mean",
        "landmark_error_median",
        "consistency",
    ];
    staging.write("compare.csv", &csv_bytes(&header, rows)?)?;
    let timings: serde_json::Map<String, serde_json::Value> = comparisons
        .iter()
        .map(|c| (c.method.name().to_string(), serde_json::json!(c.seconds)))
        .collect();
    let summary = serde_json::json!({
        "shapes": comparisons.first().map_or(0, |c| c.result.shapes.len()),
        "methods": comparisons.iter().map(|c| c.method.name()).collect::<Vec<_>>(),
        "timings": timings,
    });
    let json = serde_json::to_vec_pretty(&summary)
        .map_err(|e| Error::InvalidMaps(format!("cannot format summary: {e}")))?;
    staging.write("summary.json", &json)
}
