//! Writing a run's results as the contract's files (docs/outputs.md), into a [`Staging`]
//! folder that is moved into place only when complete and never at the cost of a user's
//! files.
//!
//! [`write_run`] writes every table of a run, one function per file; [`write_matching`],
//! [`write_eval`] and [`write_compare`] those of the other commands. Rows are sorted by
//! shape name, so the same run gives the same bytes whatever the thread count (only
//! `summary.json`'s `timings` measure the run).

mod compare;
mod maps;
mod morphometrics;
mod pairs;
mod run_tables;
mod staging;
mod summary;

pub use compare::write_compare;
pub use maps::{write_maps, write_points};
pub use pairs::{write_eval, write_matching};
pub use run_tables::write_lps;
pub use staging::{Staging, MANIFEST};
pub use summary::SkippedShape;

use crate::eval::{Accuracy, Stats};
use crate::pipeline::RunResult;
use crate::{Error, PairTable, Progress, Result};

/// Writes every table of a run into `staging`: `shapes.csv`, points, maps, for a sparse graph
/// `graph_costs.csv` and `maps/graph.npy` (what any pair's final map is composed from, see
/// [`crate::FinalMaps`]), `pairs.csv`, `iterations.csv`, `usage.csv`, `usage.dot`,
/// `confidence.csv`, `order.csv`, the morphometric files (`corresponded/`,
/// `semilandmarks.tps`, and `transferred/` when only some shapes are annotated) and
/// `summary.json` (which lists `skipped`, the files a `--skip-bad` run left out). `progress`
/// advances once per table.
///
/// # Errors
/// [`Error::Io`] when a file cannot be written; [`Error::InvalidOption`] for a reference
/// ([`crate::MorphometricsOptions::reference`]) that names no shape.
pub fn write_run(
    result: &RunResult,
    staging: &Staging,
    skipped: &[SkippedShape],
    progress: &dyn Progress,
) -> Result<()> {
    let started = std::time::Instant::now();
    let names = result.names();
    let steps: [&dyn Fn() -> Result<()>; 19] = [
        &|| run_tables::write_shapes(result, staging),
        &|| maps::write_points(&result.shapes, staging),
        &|| maps::write_maps(&result.initial, &names, "initial", staging),
        &|| maps::write_maps(result.final_maps(), &names, "final", staging),
        &|| maps::write_graph(result, &names, staging),
        &|| pairs::write_pairs(result, &names, staging),
        &|| run_tables::write_iterations(result, staging),
        &|| run_tables::write_usage(result, &names, staging),
        &|| run_tables::write_confidence(result, &names, staging),
        &|| run_tables::write_order(result, &names, staging),
        &|| morphometrics::write_corresponded(result, staging),
        &|| morphometrics::write_aligned(result, staging),
        &|| morphometrics::write_mean(result, staging),
        &|| morphometrics::write_pca(result, staging),
        &|| morphometrics::write_procrustes(result, staging),
        &|| morphometrics::write_semilandmarks(result, staging),
        &|| morphometrics::write_transferred_labels(result, staging),
        &|| morphometrics::write_transferred_landmarks(result, staging),
        &|| summary::write_summary(result, skipped, started, staging),
    ];
    progress.start(
        &format!("writing tables ({} maps)", result.final_maps().len()),
        steps.len() as u64,
    );
    for step in steps {
        step()?;
        progress.advance(1);
    }
    progress.finish();
    Ok(())
}

/// A CSV document built in memory, quoted by the csv crate wherever a field needs it.
fn csv_bytes(header: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> Result<Vec<u8>> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let fail = |e: csv::Error| Error::InvalidMaps(format!("cannot format CSV: {e}"));
    writer.write_record(header).map_err(fail)?;
    for row in rows {
        writer.write_record(&row).map_err(fail)?;
    }
    writer
        .into_inner()
        .map_err(|e| Error::InvalidMaps(format!("cannot format CSV: {e}")))
}

/// An optional number as a CSV cell: empty when absent.
fn opt(value: Option<f64>) -> String {
    value.map(|v| v.to_string()).unwrap_or_default()
}

/// The statistics of one kind of error over a table of accuracies.
fn stats(accuracy: &PairTable<Accuracy>, pick: impl Fn(&Accuracy) -> Option<f64>) -> Option<Stats> {
    Stats::of(&accuracy.values().filter_map(pick).collect::<Vec<_>>())
}
