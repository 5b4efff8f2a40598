//! All-pairs shortest paths under the LP's edge costs, ties going to the direct edge.

use crate::{ContourMap, Error, MapCollection, Result};
use rayon::prelude::*;

/// No predecessor: the source itself, or a shape the source cannot reach.
const NONE: u32 = u32::MAX;

/// Shortest-path trees from every shape, over a graph with symmetric edge costs: one
/// predecessor per (source, target), n² × 4 bytes in all, from which any pair's path is read
/// in O(path length). This is how the final maps of a sparse map graph are kept: a map for
/// every pair, materialised only when asked for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PathTrees {
    n: usize,
    /// `predecessor[source * n + v]`: the shape before `v` on the path from `source`.
    predecessor: Vec<u32>,
}

impl PathTrees {
    /// Shortest paths from every shape to every other.
    ///
    /// `costs[i * n + j]` is the cost of the edge {i, j}, `f64::INFINITY` where there is no
    /// map. Among paths whose lengths agree within `tolerance`, the one with the fewest edges
    /// wins, so the direct edge wins every tie it is part of; remaining ties go to the lowest
    /// shape number, so the result is deterministic (and independent of the thread count: the
    /// sources run in parallel, each on its own).
    ///
    /// # Complexity
    /// O(n² + E) per source (Dijkstra with a linear scan for the next vertex, edges relaxed
    /// from adjacency lists), O(n³) in all; n² × 4 bytes.
    pub fn new(n: usize, costs: &[f64], tolerance: f64) -> PathTrees {
        let neighbours: Vec<Vec<(u32, f64)>> = (0..n)
            .map(|u| {
                (0..n)
                    .filter(|&v| v != u && costs[u * n + v].is_finite())
                    .map(|v| (v as u32, costs[u * n + v]))
                    .collect()
            })
            .collect();
        let mut predecessor = vec![NONE; n * n];
        predecessor
            .par_chunks_mut(n.max(1))
            .enumerate()
            .for_each(|(source, row)| dijkstra(&neighbours, source, tolerance, row));
        PathTrees { n, predecessor }
    }

    /// Number of shapes.
    pub fn shape_count(&self) -> usize {
        self.n
    }

    /// The shapes from `i` to `j` inclusive: `[i]` when `i == j`, empty when `j` cannot be
    /// reached from `i`.
    pub fn path(&self, i: usize, j: usize) -> Vec<usize> {
        let row = &self.predecessor[i * self.n..(i + 1) * self.n];
        if i != j && row[j] == NONE {
            return Vec::new();
        }
        let mut path = vec![j];
        let mut v = j;
        while v != i {
            v = row[v] as usize;
            path.push(v);
        }
        path.reverse();
        path
    }

    /// The map from `i` to `j` composed along [`PathTrees::path`] from `graph`'s maps (a map
    /// of the graph itself where the path is its edge).
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when `j` cannot be reached from `i`, or `graph` lacks a map of
    /// the path (trees not made from its costs).
    pub fn compose(&self, graph: &MapCollection, i: usize, j: usize) -> Result<ContourMap> {
        let path = self.path(i, j);
        match path.len() {
            0 => Err(Error::InvalidMaps(format!(
                "no path of maps from shape {i} to shape {j}: the map graph is not connected"
            ))),
            2 => graph
                .get(i, j)
                .cloned()
                .ok_or_else(|| Error::InvalidMaps(format!("no map from shape {i} to {j}"))),
            _ => graph.compose_path(&path),
        }
    }

    /// Every ordered pair's map ([`PathTrees::compose`]), in parallel: n(n − 1) maps, so only
    /// for collections whose complete set of maps fits in memory.
    ///
    /// # Errors
    /// As [`PathTrees::compose`].
    pub fn materialize(&self, graph: &MapCollection) -> Result<MapCollection> {
        let n = self.n;
        let maps: Vec<(usize, usize, Result<ContourMap>)> = (0..n * n)
            .into_par_iter()
            .filter(|k| k / n != k % n)
            .map(|k| (k / n, k % n, self.compose(graph, k / n, k % n)))
            .collect();
        let mut complete = MapCollection::new(graph.sizes().to_vec());
        for (i, j, map) in maps {
            complete.insert(i, j, map?)?;
        }
        Ok(complete)
    }

    /// True when every shape reaches every other.
    pub fn is_connected(&self) -> bool {
        (0..self.n).all(|i| (0..self.n).all(|j| i == j || self.predecessor[i * self.n + j] != NONE))
    }
}

/// [`PathTrees::new`], every path written out: `paths[i * n + j]` holds the shape numbers from
/// `i` to `j` inclusive (`[i]` on the diagonal, empty when `j` cannot be reached).
pub fn shortest_paths(n: usize, costs: &[f64], tolerance: f64) -> Vec<Vec<usize>> {
    let trees = PathTrees::new(n, costs, tolerance);
    (0..n * n).map(|k| trees.path(k / n, k % n)).collect()
}

/// Fills `predecessor` with the shortest-path tree from `source`, (length, edge count) compared
/// lexicographically and lengths within `tolerance` counted as equal.
fn dijkstra(
    neighbours: &[Vec<(u32, f64)>],
    source: usize,
    tolerance: f64,
    predecessor: &mut [u32],
) {
    let n = neighbours.len();
    let mut length = vec![f64::INFINITY; n];
    let mut hops = vec![usize::MAX; n];
    let mut done = vec![false; n];
    length[source] = 0.0;
    hops[source] = 0;
    let better = |l: f64, h: usize, best_l: f64, best_h: usize| {
        l < best_l - tolerance || (l <= best_l + tolerance && h < best_h)
    };
    for _ in 0..n {
        let mut u = None;
        for v in 0..n {
            if !done[v]
                && length[v].is_finite()
                && u.is_none_or(|u: usize| better(length[v], hops[v], length[u], hops[u]))
            {
                u = Some(v);
            }
        }
        let Some(u) = u else { break };
        done[u] = true;
        for &(v, c) in &neighbours[u] {
            let v = v as usize;
            if done[v] {
                continue;
            }
            let (l, h) = (length[u] + c, hops[u] + 1);
            if better(l, h, length[v], hops[v]) {
                length[v] = l;
                hops[v] = h;
                predecessor[v] = u as u32;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn complete(n: usize, edges: &[(usize, usize, f64)], default: f64) -> Vec<f64> {
        let mut c = vec![default; n * n];
        for &(a, b, w) in edges {
            c[a * n + b] = w;
            c[b * n + a] = w;
        }
        c
    }

    #[test]
    fn expensive_edge_is_bypassed() {
        let costs = complete(4, &[(0, 3, 1.0)], 0.1);
        let paths = shortest_paths(4, &costs, 1e-9);
        assert_eq!(paths[3], vec![0, 1, 3]);
        assert_eq!(paths[3 * 4], vec![3, 1, 0]);
        assert_eq!(paths[4 + 2], vec![1, 2]);
        assert_eq!(paths[5], vec![1]);
    }

    #[test]
    fn ties_go_to_the_direct_edge() {
        // 0–2 costs exactly 0–1–2; within tolerance too.
        let costs = complete(3, &[(0, 1, 0.5), (1, 2, 0.5), (0, 2, 1.0 + 1e-12)], 0.0);
        let paths = shortest_paths(3, &costs, 1e-9);
        assert_eq!(paths[2], vec![0, 2]);
        let zero = vec![0.0; 9];
        assert!(shortest_paths(3, &zero, 1e-9).iter().all(|p| p.len() <= 2));
    }

    #[test]
    fn missing_edges_are_not_used() {
        let mut costs = complete(3, &[], 1.0);
        costs[2] = f64::INFINITY;
        costs[6] = f64::INFINITY;
        let paths = shortest_paths(3, &costs, 1e-9);
        assert_eq!(paths[2], vec![0, 1, 2]);
        assert!(PathTrees::new(3, &costs, 1e-9).is_connected());
    }

    #[test]
    fn a_chain_reaches_every_pair_and_a_split_graph_does_not() {
        // 0 – 1 – 2 – 3, nothing else.
        let mut costs = vec![f64::INFINITY; 16];
        for (a, b) in [(0, 1), (1, 2), (2, 3)] {
            costs[a * 4 + b] = 1.0;
            costs[b * 4 + a] = 1.0;
        }
        let trees = PathTrees::new(4, &costs, 1e-9);
        assert_eq!(trees.path(0, 3), vec![0, 1, 2, 3]);
        assert_eq!(trees.path(3, 1), vec![3, 2, 1]);
        assert_eq!(trees.path(2, 2), vec![2]);
        assert!(trees.is_connected());
        costs[6] = f64::INFINITY;
        costs[9] = f64::INFINITY;
        let split = PathTrees::new(4, &costs, 1e-9);
        assert!(split.path(0, 3).is_empty());
        assert!(!split.is_connected());
    }
}
