//! The tables of a run beside its maps and pairs: `iterations.csv`, `usage.csv`, `usage.dot`,
//! `confidence.csv`, `order.csv`, and with `--export-lp` the LPs themselves.

use super::{csv_bytes, opt, stats, Staging, Table};
use crate::consistency::consensus::disagreements;
use crate::consistency::lp::write_mps;
use crate::consistency::Method;
use crate::pipeline::RunResult;
use crate::{Error, PairTable, Result};

/// `iterations.csv`.
pub(super) fn write_iterations(result: &RunResult, staging: &Staging) -> Result<()> {
    staging.write("iterations.csv", &iterations_table(result).to_csv()?)
}

/// The table of `iterations.csv`: one row per collection Mᵏ and the LP solved on it,
/// `iteration,lp_objective,lp_constraints,consistency,maps_changed`, with the mean errors
/// when the collection has truth.
pub fn iterations_table(result: &RunResult) -> Table {
    let truth = result.has_truth();
    let mut header = vec![
        "iteration",
        "lp_objective",
        "lp_constraints",
        "consistency",
        "maps_changed",
    ];
    if truth {
        header.extend(["label_error_mean", "landmark_error_mean"]);
    }
    let rows = result
        .improvement
        .iterations
        .iter()
        .enumerate()
        .map(|(k, it)| {
            let mut row = vec![
                k.to_string(),
                it.lp.objective.to_string(),
                it.lp.constraints.to_string(),
                it.consistency.to_string(),
                it.maps_changed.to_string(),
            ];
            if truth {
                let acc = &result.accuracy[k];
                row.push(opt(stats(acc, |a| a.label).map(|s| s.mean)));
                row.push(opt(stats(acc, |a| a.landmark).map(|s| s.mean)));
            }
            row
        });
    Table::new(&header, rows)
}

/// `usage.csv` (how many final maps use each original map, the paper's Fig. 7c) and
/// `usage.dot`, the GraphViz graph of the 2n most used.
pub(super) fn write_usage(result: &RunResult, names: &[String], staging: &Staging) -> Result<()> {
    let (uses, _) = result.usage();
    let rows = uses
        .iter()
        .map(|((i, j), u)| vec![names[i].clone(), names[j].clone(), u.to_string()]);
    staging.write(
        "usage.csv",
        &csv_bytes(&["source", "target", "uses"], rows)?,
    )?;
    staging.write(
        "usage.dot",
        crate::structure::usage_dot(names, &uses, 2 * names.len()).as_bytes(),
    )
}

/// `confidence.csv`: a confidence per map that needs no truth, each map's disagreement with
/// its two-step routes ([`crate::consistency::consensus`]), before and after.
pub(super) fn write_confidence(
    result: &RunResult,
    names: &[String],
    staging: &Staging,
) -> Result<()> {
    let agree_initial = disagreements(&result.initial, &result.metrics);
    let agree_final = disagreements(&result.improvement.maps, &result.metrics);
    let rows = result.improvement.maps.pairs().map(|(i, j)| {
        let value = |table: &PairTable<f64>| table.get(i, j).copied().unwrap_or(0.0).to_string();
        vec![
            names[i].clone(),
            names[j].clone(),
            value(&agree_initial),
            value(&agree_final),
        ]
    });
    let header = [
        "source",
        "target",
        "disagreement_initial",
        "disagreement_final",
    ];
    staging.write("confidence.csv", &csv_bytes(&header, rows)?)
}

/// `shapes.csv`: one row per shape, `name,class,source,perimeter,points` (the class empty
/// outside a `--recursive` run, the source empty for shapes made in memory), then what the run
/// says about it ([`crate::assess_trust`]): `ambiguity` (the share of its alignments with a
/// second solution), `group` (1 the reference), `disagreement` (its final maps' median
/// distance to their two-step routes), `overturned` (the share of its maps the optimization
/// moved off their DTW maps), `cost_ratio` (its alignments' cost over the collection's
/// typical), `flagged` (true: check it) and `reason`.
pub(super) fn write_shapes(result: &RunResult, staging: &Staging) -> Result<()> {
    let rows = result
        .shapes
        .iter()
        .zip(&result.trust.shapes)
        .map(|(s, t)| {
            vec![
                s.name.clone(),
                s.class.clone().unwrap_or_default(),
                s.source.display().to_string(),
                s.shape.perimeter.to_string(),
                s.shape.len().to_string(),
                t.ambiguity.to_string(),
                t.group.to_string(),
                t.disagreement.to_string(),
                t.overturned.to_string(),
                t.cost_ratio.to_string(),
                t.flagged().to_string(),
                t.reason.clone(),
            ]
        });
    let header = [
        "name",
        "class",
        "source",
        "perimeter",
        "points",
        "ambiguity",
        "group",
        "disagreement",
        "overturned",
        "cost_ratio",
        "flagged",
        "reason",
    ];
    staging.write("shapes.csv", &csv_bytes(&header, rows)?)
}

/// `order.csv`: the shapes seriated by the original maps' distortion ([`RunResult::order`]).
pub(super) fn write_order(result: &RunResult, names: &[String], staging: &Staging) -> Result<()> {
    let rows = result
        .order
        .iter()
        .enumerate()
        .map(|(rank, &i)| vec![(rank + 1).to_string(), names[i].clone()]);
    staging.write("order.csv", &csv_bytes(&["rank", "name"], rows)?)
}

/// Checks that `method` solves the LPs that [`write_lps`] would write.
fn check_lp_export(method: Method) -> Result<()> {
    if method.solves_lp() {
        return Ok(());
    }
    Err(Error::InvalidOption {
        option: "ImproveOptions::method",
        reason: format!(
            "{} solves no LP to export; lp or lp-consensus does",
            method.name()
        ),
    })
}

/// Writes `lp/round-K.mps` for every row K of `iterations.csv`: the LP of Problem 2 solved on
/// Mᴷ, noise floor included, in free MPS ([`write_mps`]), to be solved by any LP solver and
/// checked against that row's `lp_objective`.
///
/// # Errors
/// [`Error::InvalidOption`] when the run's method solves no LP (a baseline), and [`Error::Io`]
/// on failure.
pub fn write_lps(result: &RunResult, staging: &Staging) -> Result<()> {
    check_lp_export(result.options.improve.method)?;
    for (k, iteration) in result.improvement.iterations.iter().enumerate() {
        let triangles = result.options.improve.lp_triangles(&iteration.triangles);
        staging.write_with(&format!("lp/round-{k}.mps"), |out| {
            write_mps(&triangles, out)
        })?;
    }
    Ok(())
}
