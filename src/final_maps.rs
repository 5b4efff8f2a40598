//! Reading a written run back: any pair's final map, from the files [`crate::write_run`]
//! wrote, without running anything again.

use crate::consistency::PathTrees;
use crate::interop::{read_graph_npy, read_maps};
use crate::{ContourMap, Error, MapCollection, PairTable, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The final maps of a run folder (`contourmaps run` or `improve`, or [`crate::write_run`]),
/// every pair's available: a complete collection's from `maps/final.*`; a sparse graph's own
/// maps from `maps/graph.npy` (or `maps/final.csv`), and any other pair composed along its
/// shortest path under `graph_costs.csv`'s edge costs with `summary.json`'s `path_tolerance`,
/// exactly as the run composed it ([`crate::Improvement::final_map`]).
///
/// ```no_run
/// use contourmaps::FinalMaps;
/// let run = FinalMaps::open("results".as_ref()).unwrap();
/// let (a, b) = (run.shape("bat-01").unwrap(), run.shape("bell-07").unwrap());
/// let map = run.map(a, b).unwrap(); // point p of bat-01 goes to map.apply(p) of bell-07
/// # let _ = map;
/// ```
#[derive(Debug, Clone)]
pub struct FinalMaps {
    names: Vec<String>,
    index: HashMap<String, usize>,
    /// Every pair's map (complete), or the graph's own.
    maps: MapCollection,
    /// For a sparse graph: its paths under the last edge costs.
    trees: Option<PathTrees>,
}

impl FinalMaps {
    /// Reads the run folder `dir`: `shapes.csv` (names and point counts) and the maps as
    /// described on the type.
    ///
    /// # Errors
    /// [`Error::Io`] when a file cannot be read, [`Error::Input`] naming the file (and line)
    /// for a malformed one or a folder that is not a run's output.
    ///
    /// # Complexity
    /// Reading the files: O(E · N) for the graph's E maps of N points (a few seconds for
    /// 200,000 maps from `maps/graph.npy`, the CSV being slower).
    pub fn open(dir: &Path) -> Result<FinalMaps> {
        let (names, sizes) = read_shapes(&dir.join("shapes.csv"))?;
        let index: HashMap<String, usize> = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let costs_path = dir.join("graph_costs.csv");
        let (maps, trees) = if costs_path.exists() {
            let costs = read_costs(&costs_path, &index, names.len())?;
            let tolerance = read_tolerance(&dir.join("summary.json"))?;
            let pairs: Vec<(usize, usize)> = costs.pairs().collect();
            let npy = dir.join("maps/graph.npy");
            let maps = if npy.exists() {
                read_graph_npy(&npy, &pairs, &sizes)?
            } else {
                let all = read_maps(&dir.join("maps/final.csv"), &names, &sizes)?;
                let mut graph = MapCollection::new(sizes.clone());
                for &(i, j) in &pairs {
                    let map = all.get(i, j).ok_or_else(|| {
                        Error::input(
                            dir.join("maps/final.csv"),
                            format!("no map {} → {} of graph_costs.csv", names[i], names[j]),
                        )
                    })?;
                    graph.insert(i, j, map.clone())?;
                }
                graph
            };
            (maps, Some(PathTrees::new(&costs, tolerance)))
        } else {
            let npy = dir.join("maps/final.npy");
            let path = if npy.exists() {
                npy
            } else {
                dir.join("maps/final.csv")
            };
            (read_maps(&path, &names, &sizes)?, None)
        };
        Ok(FinalMaps {
            names,
            index,
            maps,
            trees,
        })
    }

    /// The shapes' names, in shape order (sorted).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The shape called `name`.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] (`FinalMaps::shape`) for a name that is not a shape of the run.
    pub fn shape(&self, name: &str) -> Result<usize> {
        self.index
            .get(name)
            .copied()
            .ok_or_else(|| Error::InvalidOption {
                option: "FinalMaps::shape",
                reason: format!("no shape named {name:?} in this run"),
            })
    }

    /// The maps as read: every pair's for a complete collection, the graph's for a sparse one.
    pub fn stored(&self) -> &MapCollection {
        &self.maps
    }

    /// True when the run's final maps are a sparse graph's, other pairs composed on demand.
    pub fn is_sparse(&self) -> bool {
        self.trees.is_some()
    }

    /// The final map from shape `i` to shape `j` (`i ≠ j`).
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when the pair has no map and no path joins it.
    ///
    /// # Complexity
    /// A copy, or one search stopped at `j` and one composition ([`PathTrees::path`]).
    pub fn map(&self, i: usize, j: usize) -> Result<ContourMap> {
        match (self.maps.get(i, j), &self.trees) {
            (Some(map), _) => Ok(map.clone()),
            (None, Some(trees)) => trees.compose(&self.maps, i, j),
            (None, None) => Err(Error::InvalidMaps(format!(
                "no map from {} to {}",
                self.names[i], self.names[j]
            ))),
        }
    }

    /// The final maps from shape `i` to every other shape, in shape order.
    ///
    /// # Errors
    /// As [`FinalMaps::map`].
    ///
    /// # Complexity
    /// One whole search from `i` and n − 1 compositions.
    pub fn maps_from(&self, i: usize) -> Result<Vec<(usize, ContourMap)>> {
        let n = self.names.len();
        let tree = self.trees.as_ref().map(|t| t.tree(i));
        (0..n)
            .filter(|&j| j != i)
            .map(|j| {
                let map = match (self.maps.get(i, j), &tree) {
                    (Some(map), _) => Ok(map.clone()),
                    (None, Some(tree)) => tree.compose(&self.maps, j),
                    (None, None) => self.map(i, j),
                };
                Ok((j, map?))
            })
            .collect()
    }
}

/// `shapes.csv`'s names and point counts.
fn read_shapes(path: &Path) -> Result<(Vec<String>, Vec<usize>)> {
    let rows = read_csv(path, &["name", "points"])?;
    let mut names = Vec::new();
    let mut sizes = Vec::new();
    for (line, row) in rows {
        names.push(row[0].clone());
        sizes.push(
            row[1]
                .parse()
                .map_err(|_| Error::input_at(path, line, "points is not a count"))?,
        );
    }
    Ok((names, sizes))
}

/// `graph_costs.csv` as a table of edge costs.
fn read_costs(path: &Path, index: &HashMap<String, usize>, n: usize) -> Result<PairTable<f64>> {
    let mut costs = PairTable::new(n);
    for (line, row) in read_csv(path, &["source", "target", "cost"])? {
        let shape = |name: &str| {
            index
                .get(name)
                .copied()
                .ok_or_else(|| Error::input_at(path, line, format!("unknown shape {name:?}")))
        };
        let (i, j) = (shape(&row[0])?, shape(&row[1])?);
        let cost: f64 = row[2]
            .parse()
            .ok()
            .filter(|c: &f64| !c.is_nan())
            .ok_or_else(|| Error::input_at(path, line, "cost is not a number"))?;
        if i == j {
            return Err(Error::input_at(path, line, "a shape paired with itself"));
        }
        costs.insert(i, j, cost);
    }
    Ok(costs)
}

/// `summary.json`'s `path_tolerance`.
fn read_tolerance(path: &Path) -> Result<f64> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::input(path, format!("not JSON: {e}")))?;
    summary["path_tolerance"]
        .as_f64()
        .ok_or_else(|| Error::input(path, "no path_tolerance (not a sparse graph's run?)"))
}

/// The rows of a CSV file (with its line numbers), the columns `wanted` picked by header.
fn read_csv(path: &Path, wanted: &[&str]) -> Result<Vec<(usize, Vec<String>)>> {
    let fail = |e: csv::Error| {
        let file: PathBuf = path.to_path_buf();
        match e.position() {
            Some(p) => Error::input_at(file, p.line() as usize, e.to_string()),
            None => match e.into_kind() {
                csv::ErrorKind::Io(io) => Error::io(path, io),
                other => Error::input(path, format!("{other:?}")),
            },
        }
    };
    let mut reader = csv::Reader::from_path(path).map_err(fail)?;
    let headers = reader.headers().map_err(fail)?.clone();
    let columns: Vec<usize> = wanted
        .iter()
        .map(|w| {
            headers
                .iter()
                .position(|h| h == *w)
                .ok_or_else(|| Error::input_at(path, 1, format!("no column {w:?}")))
        })
        .collect::<Result<_>>()?;
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(fail)?;
        let line = k + 2;
        let row = columns
            .iter()
            .map(|&c| {
                record
                    .get(c)
                    .map(str::to_string)
                    .ok_or_else(|| Error::input_at(path, line, "missing a column"))
            })
            .collect::<Result<_>>()?;
        rows.push((line, row));
    }
    Ok(rows)
}
