//! `pairs.csv`: one row per ordered pair, as `run`, `maps` and `eval` write it.

use super::maps::{write_maps, write_points};
use super::{csv_bytes, opt, stats, Staging, Table};
use crate::eval::Accuracy;
use crate::pipeline::{Matching, PreparedShape, RunResult};
use crate::{Error, MapCollection, PairTable, Result};

/// `pairs.csv` of a run.
pub(super) fn write_pairs(result: &RunResult, staging: &Staging) -> Result<()> {
    staging.write("pairs.csv", &pairs_table(result).to_csv()?)
}

/// The table of `pairs.csv`: `source,target,dtw_cost,lp_cost,path`, then
/// `elastic_cost,refined` when the maps were refined ([`crate::Refine::Elastic`]) and, with
/// truth, the label and landmark errors of the initial and final maps, one row per final map.
/// With a sparse map graph, pairs outside it have no DTW map and no LP variable: their cost
/// cells are empty, and their path is the completion's.
pub fn pairs_table(result: &RunResult) -> Table {
    let names = &result.names();
    let truth = result.has_truth();
    let first = &result.accuracy[0];
    let last = result.accuracy.last().expect("at least M⁰ is evaluated");
    let first_lp = &result.improvement.iterations[0].lp;
    // Every pair's path when every pair has a final map here, else the graph's own.
    let paths = if result.completed.is_some() {
        result.improvement.expanded_paths()
    } else {
        result.improvement.graph_paths()
    };
    let mut header = vec!["source", "target", "dtw_cost", "lp_cost", "path"];
    let elastic = result.elastic_costs.as_ref().zip(result.refined.as_ref());
    if elastic.is_some() {
        header.extend(["elastic_cost", "refined"]);
    }
    if truth {
        header.extend([
            "label_error_initial",
            "label_error_final",
            "landmark_error_initial",
            "landmark_error_final",
        ]);
    }
    let rows = result.final_maps().pairs().map(|(i, j)| {
        let in_graph = result.initial.get(i, j).is_some();
        let path: Vec<&str> = paths
            .get(i, j)
            .map_or(&[][..], Vec::as_slice)
            .iter()
            .map(|&v| names[v].as_str())
            .collect();
        let mut row = vec![
            names[i].clone(),
            names[j].clone(),
            opt(result
                .alignment_costs
                .as_ref()
                .and_then(|c| c.get(i, j).copied())
                .filter(|_| in_graph)),
            opt(Some(first_lp.cost(i, j)).filter(|_| in_graph)),
            path.join(">"),
        ];
        if let Some((costs, refined)) = elastic {
            row.push(finite(costs.get(i, j).copied().filter(|_| in_graph)));
            row.push(flag(refined.get(i, j).copied().filter(|_| in_graph)));
        }
        if truth {
            let (a, b) = (first.get(i, j), last.get(i, j));
            row.extend([
                opt(a.and_then(|a| a.label)),
                opt(b.and_then(|b| b.label)),
                opt(a.and_then(|a| a.landmark)),
                opt(b.and_then(|b| b.landmark)),
            ]);
        }
        row
    });
    Table::new(&header, rows)
}

/// Writes the files of `contourmaps maps`: points, the initial maps, and `pairs.csv` with
/// `source,target,dtw_cost` (and `elastic_cost,refined` when the maps were refined).
///
/// # Errors
/// [`Error::Io`] when a file cannot be written.
pub fn write_matching(
    shapes: &[PreparedShape],
    matching: &Matching,
    staging: &Staging,
) -> Result<()> {
    let names: Vec<String> = shapes.iter().map(|s| s.name.clone()).collect();
    write_points(shapes, staging)?;
    write_maps(&matching.maps, &names, "initial", staging)?;
    let elastic = matching
        .elastic_costs
        .as_ref()
        .zip(matching.refined.as_ref());
    let rows = matching.maps.pairs().map(|(i, j)| {
        let mut row = vec![
            names[i].clone(),
            names[j].clone(),
            matching.costs[(i, j)].to_string(),
        ];
        if let Some((costs, refined)) = elastic {
            row.push(finite(costs.get(i, j).copied()));
            row.push(flag(refined.get(i, j).copied()));
        }
        row
    });
    let mut header = vec!["source", "target", "dtw_cost"];
    if elastic.is_some() {
        header.extend(["elastic_cost", "refined"]);
    }
    staging.write("pairs.csv", &csv_bytes(&header, rows)?)
}

/// A finite number as a CSV cell; empty when absent or not finite (a pair whose maps could
/// not be refined).
fn finite(value: Option<f64>) -> String {
    opt(value.filter(|v| v.is_finite()))
}

/// A yes/no cell, `true` or `false`; empty when absent.
fn flag(value: Option<bool>) -> String {
    value.map(|v| v.to_string()).unwrap_or_default()
}

/// Writes `pairs.csv` (`source,target,label_error,landmark_error`) and `summary.json` for
/// `contourmaps eval`.
///
/// # Errors
/// [`Error::Io`] when a file cannot be written.
pub fn write_eval(
    names: &[String],
    maps: &MapCollection,
    accuracy: &PairTable<Accuracy>,
    staging: &Staging,
) -> Result<()> {
    let rows = maps.pairs().map(|(i, j)| {
        let a = accuracy.get(i, j).copied().unwrap_or_default();
        vec![
            names[i].clone(),
            names[j].clone(),
            opt(a.label),
            opt(a.landmark),
        ]
    });
    staging.write(
        "pairs.csv",
        &csv_bytes(&["source", "target", "label_error", "landmark_error"], rows)?,
    )?;
    let summary = serde_json::json!({
        "shapes": names.len(),
        "maps": maps.len(),
        "label_error": stats(accuracy, |a| a.label),
        "landmark_error": stats(accuracy, |a| a.landmark),
    });
    let json = serde_json::to_vec_pretty(&summary)
        .map_err(|e| Error::InvalidMaps(format!("cannot format summary: {e}")))?;
    staging.write("summary.json", &json)
}
