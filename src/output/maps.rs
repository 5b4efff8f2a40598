//! `points/NAME.csv` and `maps/STEM.csv` / `.npy`.

use super::{csv_bytes, Staging};
use crate::interop::{write_graph_npy, write_maps_csv, write_maps_npy};
use crate::pipeline::{PreparedShape, RunResult};
use crate::{MapCollection, Result};

/// Writes `points/NAME.csv` (`x,y`, the row index being the point index maps use) for every
/// shape.
///
/// # Errors
/// [`crate::Error::Io`] when a file cannot be written.
pub fn write_points(shapes: &[PreparedShape], staging: &Staging) -> Result<()> {
    for shape in shapes {
        let rows = shape
            .shape
            .points
            .iter()
            .map(|p| vec![p.x.to_string(), p.y.to_string()]);
        staging.write(
            &format!("points/{}.csv", shape.name),
            &csv_bytes(&["x", "y"], rows)?,
        )?;
    }
    Ok(())
}

/// Writes `maps/STEM.csv` (`source,target,point,image`) and, when every shape has the same
/// number of points and every pair a map, `maps/STEM.npy`; both streamed, so a large
/// collection's maps are never held as text.
///
/// # Errors
/// [`crate::Error::Io`] when a file cannot be written.
pub fn write_maps(
    maps: &MapCollection,
    names: &[String],
    stem: &str,
    staging: &Staging,
) -> Result<()> {
    staging.write_with(&format!("maps/{stem}.csv"), |out| {
        write_maps_csv(maps, names, out)
    })?;
    let square = maps.is_complete() && maps.sizes().windows(2).all(|w| w[0] == w[1]);
    if square && !maps.is_empty() {
        staging.write_with(&format!("maps/{stem}.npy"), |out| {
            write_maps_npy(maps, out).map(|_| ())
        })?;
    }
    Ok(())
}

/// For a sparse map graph, what any pair's final map is composed from: `graph_costs.csv`
/// (`source,target,cost`, each ordered pair of the graph with the edge cost its final paths
/// ran on, exact to the last bit, `inf` for an edge no path may use) and, when every shape has the same number of points,
/// `maps/graph.npy` (the graph's final maps, one row per row of `graph_costs.csv`). Nothing
/// for a complete collection, whose final maps are all in `maps/final.*`.
///
/// # Errors
/// [`crate::Error::Io`] when a file cannot be written.
pub(super) fn write_graph(result: &RunResult, names: &[String], staging: &Staging) -> Result<()> {
    let Some(trees) = &result.improvement.completion else {
        return Ok(());
    };
    // One row per map of the graph, in the order of maps/graph.npy's rows; an edge no path
    // may use (an infinite cost) reads `inf`.
    let costs = trees.edge_costs();
    let rows = result.improvement.maps.pairs().map(|(i, j)| {
        let cost = costs.get(i, j).copied().unwrap_or(f64::INFINITY);
        vec![names[i].clone(), names[j].clone(), cost.to_string()]
    });
    staging.write(
        "graph_costs.csv",
        &csv_bytes(&["source", "target", "cost"], rows)?,
    )?;
    let maps = &result.improvement.maps;
    if maps.sizes().windows(2).all(|w| w[0] == w[1]) && !maps.is_empty() {
        staging.write_with("maps/graph.npy", |out| {
            write_graph_npy(maps, out).map(|_| ())
        })?;
    }
    Ok(())
}
