//! Writing a run's results as the contract's files (docs/outputs.md), into a [`Staging`]
//! folder that is moved into place only when complete and never at the cost of a user's
//! files.
//!
//! [`write_run`] writes every table of a run, one function per file; [`write_run_folder`]
//! writes everything `contourmaps run` writes (tables, pictures, LPs) and moves it into place;
//! [`write_matching`], [`write_eval`] and [`write_compare`] write the other commands' tables.
//! Rows are sorted by shape name, so the same run gives the same bytes whatever the thread
//! count (only `summary.json`'s `timings` measure the run). [`pairs_table`],
//! [`iterations_table`] and [`summary_json`] give the content of those files without writing
//! them.

mod compare;
mod maps;
mod morphometrics;
mod pairs;
mod run_tables;
mod staging;
mod summary;

pub use compare::write_compare;
pub use maps::{write_maps, write_points};
pub use pairs::{pairs_table, write_eval, write_matching};
pub use run_tables::{iterations_table, write_lps};
pub use staging::{Staging, MANIFEST};
pub use summary::{summary_json, SkippedShape};

use crate::eval::{Accuracy, Stats};
use crate::pipeline::RunResult;
use crate::render::{render_run, RenderOptions};
use crate::{Error, PairTable, Progress, Result};

/// A table as a run writes it to CSV: the header and the rows, every cell as written (a
/// missing value is an empty cell; numbers in Rust's shortest form that reads back to the
/// same value).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Table {
    /// The column names.
    pub header: Vec<String>,
    /// The rows, each with one cell per column.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    fn new(header: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> Table {
        Table {
            header: header.iter().map(|h| h.to_string()).collect(),
            rows: rows.into_iter().collect(),
        }
    }

    /// The table as CSV bytes, quoted wherever a field needs it.
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when the CSV writer fails (never in memory).
    pub fn to_csv(&self) -> Result<Vec<u8>> {
        let header: Vec<&str> = self.header.iter().map(String::as_str).collect();
        csv_bytes(&header, self.rows.iter().cloned())
    }
}

/// What [`write_run_folder`] writes beside the tables.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct OutputOptions {
    /// The pictures (plots, label transfers, `report.html`) and what they show; `None` writes
    /// the tables only (`--no-render`).
    ///
    /// Default value: `Some(RenderOptions::default())`.
    pub render: Option<RenderOptions>,
    /// Also write each round's LP as `lp/round-K.mps` ([`write_lps`], `--export-lp`).
    ///
    /// Default value: false.
    pub export_lp: bool,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            render: Some(RenderOptions::default()),
            export_lp: false,
        }
    }
}

impl OutputOptions {
    /// Sets [`OutputOptions::render`].
    pub fn with_render(mut self, value: Option<RenderOptions>) -> Self {
        self.render = value;
        self
    }

    /// Sets [`OutputOptions::export_lp`].
    pub fn with_export_lp(mut self, value: bool) -> Self {
        self.export_lp = value;
        self
    }
}

/// Writes everything `contourmaps run` (and `improve`) writes for `result` into `staging`,
/// then moves it into place ([`Staging::commit`]): the tables ([`write_run`], listing
/// `skipped` in `summary.json`), with [`OutputOptions::export_lp`] the LPs ([`write_lps`]),
/// and with [`OutputOptions::render`] the pictures ([`render_run`]).
///
/// # Errors
/// [`Error::InvalidOption`] for an LP export of a method that solves none, or a picture of a
/// pair the run does not have; [`Error::Io`] when a file cannot be written; as
/// [`Staging::commit`].
pub fn write_run_folder(
    result: &RunResult,
    staging: Staging,
    skipped: &[SkippedShape],
    options: &OutputOptions,
    progress: &dyn Progress,
) -> Result<()> {
    write_run(result, &staging, skipped, progress)?;
    if options.export_lp {
        write_lps(result, &staging)?;
    }
    if let Some(render) = &options.render {
        render_run(result, render, &staging, progress)?;
    }
    staging.commit()
}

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
        &|| pairs::write_pairs(result, staging),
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
