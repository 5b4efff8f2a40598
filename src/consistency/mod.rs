//! The paper's consistency optimization (Algorithm 1): 3-cycle costs, the LP of Problem 2,
//! shortest paths under its costs, and composition along them, iterated.
//!
//! The optimizer knows nothing about curves: it sees maps between point sets and one metric per
//! shape, so maps from any method can be improved.

mod baselines;
mod by_shape;
pub mod consensus;
pub mod cycles;
pub mod lp;
pub mod paths;

pub use baselines::{improve, Method};

use crate::{ContourMap, Error, MapCollection, Metric, PairTable, Progress, Result};
use cycles::{mean_cost, triangle_costs, TriangleCost};
use lp::{solve_problem2, LpOptions, LpSolution};
pub use paths::PathTrees;
use rayon::prelude::*;
use std::borrow::Cow;

/// Settings of Algorithm 1.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ImproveOptions {
    /// Most rounds of LP + rerouting.
    ///
    /// Default value: 10.
    pub max_iterations: usize,
    /// Stop once the collection's consistency (mean C_γ) is below this.
    ///
    /// Default value: 1e-3 (a quarter of one point's spacing at 256 points).
    pub consistency_threshold: f64,
    /// The maps' sampling noise, in points' spacing (1/N of the perimeter each,
    /// [`point_spacing`]): a map whose LP cost (the error Problem 2 blames it for, Theorem 1)
    /// is within it keeps its place rather than take a shortest path. Rerouting such a map only
    /// trades a right map for a composition of right maps, whose small errors add up. A wrong
    /// map is blamed for far more (a landmark error of 0.05 is 13 points at 256). An edge's LP
    /// cost is at most the largest C_γ of its triangles, so a collection whose triangles are
    /// all within the noise is left as it is (`converged` after one LP), however a bound on
    /// the mean C_γ would judge it. 0 is the paper's Algorithm 1, which reroutes every map
    /// along its shortest path. Chosen on the tuning collections of docs/quality.md (1, 3, 5
    /// and 8 tried).
    ///
    /// Default value: 3.
    pub noise_tolerance: f64,
    /// A floor on the noise tolerance in perimeter units: a map whose LP cost is within this
    /// fraction of the perimeter also keeps its place, however many points there are; the
    /// tolerance is the larger of the two. [`ImproveOptions::noise_tolerance`] is in points,
    /// which get finer as their number grows, while the front end's resolution is a fixed
    /// fraction of the perimeter ([`crate::AlignOptions::smoothing`]); a floor keeps finer
    /// samplings from rerouting right maps that coarser ones keep. Off by default: on every
    /// family with truth measured at 64–512 points (docs/quality.md, collections left worse
    /// than their input) no floor turned a collection that ended worse than its DTW maps into
    /// one that did not, and each floor cost the planforms at the point counts where it acts:
    /// 0.02 (5 points at 256) took `data/airplanes` from 0.0035 to 0.0043 at 256 points, 3/256
    /// (3 points at 256, acting only above 256) from 0.0026 to 0.0033 at 512. 0 leaves the
    /// tolerance in points alone.
    ///
    /// Default value: 0 (off).
    pub noise_resolution: f64,
    /// Stop once a round lowers the consistency by less than this fraction of it: rerouting
    /// has stalled, and further rounds only trade a few maps back and forth (on 100 MPEG-7
    /// outlines, rounds 5 to 10 replaced 100–300 maps each and moved the consistency by 0.03%).
    /// 0 runs until no map changes or the iteration cap.
    ///
    /// Default value: 1e-3.
    pub stall_tolerance: f64,
    /// Path lengths within this (relative to the largest edge cost) count as equal, and then
    /// the path with fewer edges, the direct edge first, wins.
    ///
    /// Default value: 1e-9.
    pub path_tolerance: f64,
    /// How the LP of Problem 2 is solved.
    ///
    /// Default value: [`LpOptions::default`] (native interior point, all rows at once).
    pub lp: LpOptions,
    /// Subtract the collection's discretisation noise from every C_γ before the LP, as the
    /// paper's inequality (3) does with its (n − 1)ε term: the noise is the `q`-quantile of the
    /// triangle costs, and triangles at or below it drop out of the LP. `None` keeps the
    /// paper's Problem 2 exactly.
    ///
    /// Default value: `None`.
    pub noise_floor: Option<f64>,
    /// How the maps are improved: the paper's Algorithm 1, its variant that checks every
    /// reroute against the two-step routes, or a baseline.
    ///
    /// Default value: [`Method::Lp`] (the paper's).
    pub method: Method,
}

impl Default for ImproveOptions {
    fn default() -> Self {
        ImproveOptions {
            max_iterations: 10,
            consistency_threshold: 1e-3,
            noise_tolerance: 3.0,
            noise_resolution: 0.0,
            stall_tolerance: 1e-3,
            path_tolerance: 1e-9,
            lp: LpOptions::default(),
            noise_floor: None,
            method: Method::default(),
        }
    }
}

impl ImproveOptions {
    /// Sets [`ImproveOptions::max_iterations`].
    pub fn with_max_iterations(mut self, value: usize) -> Self {
        self.max_iterations = value;
        self
    }

    /// Sets [`ImproveOptions::consistency_threshold`].
    pub fn with_consistency_threshold(mut self, value: f64) -> Self {
        self.consistency_threshold = value;
        self
    }

    /// Sets [`ImproveOptions::noise_tolerance`] (in points; 0: off).
    pub fn with_noise_tolerance(mut self, value: f64) -> Self {
        self.noise_tolerance = value;
        self
    }

    /// Sets [`ImproveOptions::noise_resolution`] (a fraction of the perimeter; 0: off).
    pub fn with_noise_resolution(mut self, value: f64) -> Self {
        self.noise_resolution = value;
        self
    }

    /// Sets [`ImproveOptions::stall_tolerance`].
    pub fn with_stall_tolerance(mut self, value: f64) -> Self {
        self.stall_tolerance = value;
        self
    }

    /// Sets [`ImproveOptions::noise_floor`] (a quantile in [0, 1)).
    pub fn with_noise_floor(mut self, value: Option<f64>) -> Self {
        self.noise_floor = value;
        self
    }

    /// Sets [`ImproveOptions::method`].
    pub fn with_method(mut self, value: Method) -> Self {
        self.method = value;
        self
    }

    /// Checks the values are usable.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for a consistency threshold, noise tolerance or path tolerance
    /// that is negative or not finite, a noise resolution outside [0, 0.5), a stall tolerance outside [0, 1), or a noise floor
    /// outside [0, 1).
    pub fn validate(&self) -> Result<()> {
        let invalid = |option, reason: String| Err(Error::InvalidOption { option, reason });
        let at_least_zero = |v: f64| v.is_finite() && v >= 0.0;
        if !at_least_zero(self.consistency_threshold) {
            return invalid(
                "ImproveOptions::consistency_threshold",
                format!("{} is not a finite value ≥ 0", self.consistency_threshold),
            );
        }
        if !at_least_zero(self.noise_tolerance) {
            return invalid(
                "ImproveOptions::noise_tolerance",
                format!("{} is not a number of points ≥ 0", self.noise_tolerance),
            );
        }
        if !(at_least_zero(self.noise_resolution) && self.noise_resolution < 0.5) {
            return invalid(
                "ImproveOptions::noise_resolution",
                format!(
                    "{} is not a fraction of the perimeter in [0, 0.5)",
                    self.noise_resolution
                ),
            );
        }
        if !at_least_zero(self.path_tolerance) {
            return invalid(
                "ImproveOptions::path_tolerance",
                format!("{} is not a finite value ≥ 0", self.path_tolerance),
            );
        }
        if !(0.0..1.0).contains(&self.stall_tolerance) {
            return invalid(
                "ImproveOptions::stall_tolerance",
                format!("{} is not a fraction in [0, 1)", self.stall_tolerance),
            );
        }
        if let Some(q) = self.noise_floor.filter(|q| !(0.0..1.0).contains(q)) {
            return invalid(
                "ImproveOptions::noise_floor",
                format!("{q} is not a quantile in [0, 1)"),
            );
        }
        Ok(())
    }

    /// Sets [`ImproveOptions::lp`].
    pub fn with_lp(mut self, value: LpOptions) -> Self {
        self.lp = value;
        self
    }

    /// The triangle costs that Problem 2 is given under these options: `triangles` as they
    /// are, or, with a [`ImproveOptions::noise_floor`] at quantile q, each less the q-quantile
    /// of all of them (at least 0).
    pub fn lp_triangles<'a>(&self, triangles: &'a [TriangleCost]) -> Cow<'a, [TriangleCost]> {
        let Some(q) = self.noise_floor else {
            return Cow::Borrowed(triangles);
        };
        let mut costs: Vec<f64> = triangles.iter().map(|t| t.cost).collect();
        costs.sort_by(f64::total_cmp);
        let floor = if costs.is_empty() {
            0.0
        } else {
            crate::eval::percentile(&costs, q.clamp(0.0, 1.0))
        };
        Cow::Owned(
            triangles
                .iter()
                .map(|t| TriangleCost {
                    shapes: t.shapes,
                    cost: (t.cost - floor).max(0.0),
                })
                .collect(),
        )
    }
}

/// Why Algorithm 1 stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// Rerouting along the shortest paths would change no map (checked first).
    Converged,
    /// The consistency fell below [`ImproveOptions::consistency_threshold`].
    Consistent,
    /// [`ImproveOptions::max_iterations`] rounds ran.
    IterationCap,
    /// The last round lowered the consistency by less than
    /// [`ImproveOptions::stall_tolerance`] of it.
    Stalled,
    /// A baseline method that reroutes once ([`Method`]).
    SinglePass,
}

impl StopReason {
    /// The reason as written in `summary.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::Converged => "converged",
            StopReason::Consistent => "consistency below threshold",
            StopReason::IterationCap => "iteration cap",
            StopReason::Stalled => "consistency stalled",
            StopReason::SinglePass => "single pass",
        }
    }
}

/// One row of Algorithm 1's history: the collection Mᵏ and the LP solved on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    /// The C_γ of Mᵏ's triangles.
    pub triangles: Vec<TriangleCost>,
    /// Mean C_γ over all triangles of Mᵏ.
    pub consistency: f64,
    /// Problem 2 on Mᵏ.
    pub lp: LpSolution,
    /// For each pair of Mᵏ, the path in Mᵏ whose composition became m^{k+1}_ij; empty when
    /// this was the last row.
    pub paths: PairTable<Vec<usize>>,
    /// How many maps of M^{k+1} differ from Mᵏ's (0 on the last row).
    pub maps_changed: usize,
}

/// The result of [`improve`].
#[derive(Debug, Clone, PartialEq)]
pub struct Improvement {
    /// The final collection M̂, on the input's map graph (every pair for a complete input).
    pub maps: MapCollection,
    /// One row per collection M⁰ … M̂.
    pub iterations: Vec<Iteration>,
    /// Why the loop ended.
    pub stop: StopReason,
    /// For an input without a map for every pair (a sparse map graph): every pair's path
    /// through M̂ under the last row's edge costs, ties as in rerouting. A pair without a map
    /// in M̂ gets the composition along its path ([`Improvement::final_map`]): the maps of
    /// the whole collection, kept as the graph's maps and costs (memory in proportion to its
    /// edges) and materialised on demand. `None` for a complete input.
    pub completion: Option<PathTrees>,
}

/// `path` (shapes of M̂) with each edge replaced by its own expanded path in `through`.
fn expand(path: &[usize], through: &PairTable<Vec<usize>>) -> Vec<usize> {
    let mut full = vec![path[0]];
    for edge in path.windows(2) {
        full.extend_from_slice(&through[(edge[0], edge[1])][1..]);
    }
    full
}

impl Improvement {
    /// For each map of M̂ (the graph's pairs), its path expanded into original maps: the
    /// shapes from `i` to `j` whose original maps, composed, give m̂_ij.
    ///
    /// # Complexity
    /// O(rounds · E · path length) for E maps: no pair outside the graph is visited.
    pub fn graph_paths(&self) -> PairTable<Vec<usize>> {
        // The original maps' own one-edge paths, then each round's paths through them.
        let mut expanded: PairTable<Vec<usize>> = self.maps.table().map(|(i, j), _| vec![i, j]);
        for iteration in self.iterations.iter().filter(|it| !it.paths.is_empty()) {
            expanded = iteration.paths.par_map(|_, path| expand(path, &expanded));
        }
        expanded
    }

    /// For each ordered pair with a final map, its path expanded into original maps: the
    /// shapes from `i` to `j` whose original maps, composed, give m̂_ij
    /// ([`Improvement::final_map`]). A sparse graph's other pairs get their completion's path;
    /// a pair no path reaches has none.
    ///
    /// # Complexity
    /// [`Improvement::graph_paths`], and for a sparse graph one whole search per shape and
    /// memory for n² paths: for collections within [`crate::RunOptions::complete_limit`].
    pub fn expanded_paths(&self) -> PairTable<Vec<usize>> {
        let mut expanded = self.graph_paths();
        let Some(trees) = &self.completion else {
            return expanded;
        };
        let rows = self.off_graph_rows(trees, |tree, j| {
            let path = tree.path(j);
            (!path.is_empty()).then(|| expand(&path, &expanded))
        });
        for (i, row) in rows.into_iter().enumerate() {
            for (j, path) in row {
                expanded.insert(i, j, path);
            }
        }
        expanded
    }

    /// For each source shape i (one row each, in parallel), `each(tree, j)` for every target j
    /// without a map of M̂, from i's whole shortest-path tree in `trees`; `None` leaves j out.
    fn off_graph_rows<T: Send>(
        &self,
        trees: &PathTrees,
        each: impl Fn(&paths::Tree, usize) -> Option<T> + Sync,
    ) -> Vec<Vec<(usize, T)>> {
        let n = self.maps.shape_count();
        let table = self.maps.table();
        (0..n)
            .into_par_iter()
            .map_init(
                || trees.searcher(),
                |searcher, i| {
                    let tree = searcher.tree(i);
                    (0..n)
                        .filter(|&j| j != i && !table.contains(i, j))
                        .filter_map(|j| each(&tree, j).map(|value| (j, value)))
                        .collect()
                },
            )
            .collect()
    }

    /// The final map from `i` to `j` (`i ≠ j`): M̂'s own, or, for a pair without one, the
    /// composition of M̂'s maps along the pair's path in [`Improvement::completion`].
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when the pair has no map and no path (a disconnected graph).
    ///
    /// # Complexity
    /// A copy of M̂'s map, or one search stopped at `j` ([`PathTrees::path`]) and the
    /// composition along its path.
    pub fn final_map(&self, i: usize, j: usize) -> Result<ContourMap> {
        match (self.maps.get(i, j), &self.completion) {
            (Some(map), _) => Ok(map.clone()),
            (None, Some(trees)) => trees.compose(&self.maps, i, j),
            (None, None) => Err(Error::InvalidMaps(format!("no map from shape {i} to {j}"))),
        }
    }

    /// Every ordered pair's final map ([`Improvement::final_map`]) in one collection: M̂
    /// itself for a complete input, n(n − 1) maps in memory for a sparse one.
    ///
    /// # Errors
    /// As [`Improvement::final_map`].
    ///
    /// # Complexity
    /// For a sparse graph one whole search per shape, in parallel, and n(n − 1) · N images.
    pub fn complete_maps(&self) -> Result<MapCollection> {
        let Some(trees) = &self.completion else {
            return Ok(self.maps.clone());
        };
        let rows = self.off_graph_rows(trees, |tree, j| Some(tree.compose(&self.maps, j)));
        let mut complete = self.maps.clone();
        for (i, row) in rows.into_iter().enumerate() {
            for (j, map) in row {
                complete.insert(i, j, map?)?;
            }
        }
        Ok(complete)
    }

    /// The final maps ([`Improvement::final_map`]) of `pairs` (ordered pairs of distinct
    /// shapes), in one collection: each source searched once for all of its pairs, in
    /// parallel.
    ///
    /// # Errors
    /// As [`Improvement::final_map`], and [`Error::InvalidMaps`] for a pair that is not two
    /// distinct shapes of the collection.
    ///
    /// # Complexity
    /// One search per source of `pairs`, stopped at its farthest target, and one composition
    /// per pair: memory for `pairs` maps only.
    pub fn final_maps_of(&self, pairs: &[(usize, usize)]) -> Result<MapCollection> {
        let n = self.maps.shape_count();
        if let Some(&(i, j)) = pairs.iter().find(|&&(i, j)| i == j || i >= n || j >= n) {
            return Err(Error::InvalidMaps(format!(
                "({i}, {j}) is not a pair of distinct shapes among {n}"
            )));
        }
        let mut targets: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(i, j) in pairs {
            targets[i].push(j);
        }
        let rows: Vec<Vec<(usize, Result<ContourMap>)>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let mut wanted = targets[i].clone();
                wanted.sort_unstable();
                wanted.dedup();
                let (own, composed): (Vec<usize>, Vec<usize>) = wanted
                    .into_iter()
                    .partition(|&j| self.maps.get(i, j).is_some());
                let mut out: Vec<(usize, Result<ContourMap>)> = own
                    .into_iter()
                    .map(|j| (j, Ok(self.maps.get(i, j).expect("own map").clone())))
                    .collect();
                match (&self.completion, composed.is_empty()) {
                    (_, true) => {}
                    (Some(trees), false) => {
                        let paths = trees.searcher().paths(i, &composed);
                        out.extend(composed.iter().zip(&paths).map(|(&j, path)| {
                            let map = if path.is_empty() {
                                Err(Error::InvalidMaps(format!(
                                    "no path of maps from shape {i} to shape {j}: the map graph \
                                     is not connected"
                                )))
                            } else {
                                self.maps.compose_path(path)
                            };
                            (j, map)
                        }));
                    }
                    (None, false) => out.extend(composed.iter().map(|&j| {
                        (
                            j,
                            Err(Error::InvalidMaps(format!("no map from shape {i} to {j}"))),
                        )
                    })),
                }
                out
            })
            .collect();
        let mut maps = MapCollection::new(self.maps.sizes().to_vec());
        for (i, row) in rows.into_iter().enumerate() {
            for (j, map) in row {
                maps.insert(i, j, map?)?;
            }
        }
        Ok(maps)
    }

    /// Builds the result of Algorithm 1 or a baseline. A sparse graph's maps are completed
    /// along `trees` when given (the paths under the last row's costs), else along shortest
    /// paths under the last row's edge costs (lengths within `tolerance` × the largest cost
    /// tie).
    fn new(
        maps: MapCollection,
        iterations: Vec<Iteration>,
        stop: StopReason,
        trees: Option<PathTrees>,
        tolerance: f64,
    ) -> Improvement {
        let completion = (!maps.is_complete()).then(|| {
            trees.unwrap_or_else(|| {
                let lp = &iterations
                    .last()
                    .expect("an improvement has at least one iteration")
                    .lp;
                path_trees(&maps, lp, tolerance)
            })
        });
        Improvement {
            maps,
            iterations,
            stop,
            completion,
        }
    }

    /// For each original map m_ij, how many final maps (of ordered pairs of distinct shapes)
    /// use it in their expanded path (the paper's Fig. 7c): M̂'s own maps, and for a sparse
    /// graph every other pair's composition along its path.
    ///
    /// # Complexity
    /// O(E · path length) for M̂'s maps; for a sparse graph one whole search per shape, each
    /// followed by one pass over its tree that adds, for each original map in the expansion
    /// of a tree edge, the number of pairs below that edge (a pair counts a map once, at the
    /// edge nearest the source that uses it): O(n · (E log E + n · edge expansion)) time and
    /// O(E) memory per thread, no path of a pair outside the graph written out.
    pub fn usage(&self) -> PairTable<usize> {
        let n = self.maps.shape_count();
        self.usage_from(&(0..n).collect::<Vec<_>>())
    }

    /// [`Improvement::usage`] counted over the final maps from the shapes `sources` only (a
    /// shape listed twice counts twice): for a sparse graph, one whole search per source.
    pub fn usage_from(&self, sources: &[usize]) -> PairTable<usize> {
        let graph = self.graph_paths();
        let n = self.maps.shape_count();
        // The original maps, numbered in row-major order, and each map of M̂'s expansion into
        // them.
        let mut next = 0u32;
        let number: PairTable<u32> = self.maps.table().map(|_, _| {
            next += 1;
            next - 1
        });
        let lists: PairTable<Vec<u32>> = graph.map(|_, path| {
            path.windows(2)
                .map(|e| {
                    *number
                        .get(e[0], e[1])
                        .expect("expanded paths run through original maps")
                })
                .collect()
        });
        let m = next as usize;
        let counts = sources
            .par_iter()
            .fold(
                || UsageCount::new(n, m, self.completion.as_ref()),
                |mut count, &i| {
                    count.source(i, &lists);
                    count
                },
            )
            .map(|count| count.counts)
            .reduce(
                || vec![0; m],
                |mut a, b| {
                    a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
                    a
                },
            );
        number.map(|_, &k| counts[k as usize])
    }
}

/// One thread's share of [`Improvement::usage`].
struct UsageCount<'a> {
    counts: Vec<usize>,
    /// The last final map that counted each original map, so a path through it twice counts
    /// once.
    seen: Vec<u64>,
    stamp: u64,
    /// For the tree pass: how many tree edges on the way down use each original map.
    active: Vec<u32>,
    searcher: Option<paths::Searcher<'a>>,
    /// Per shape: the pairs below it in the tree that are not maps of M̂; its first child
    /// and next sibling in the tree; whether it is a neighbour of the source.
    below: Vec<usize>,
    first_child: Vec<u32>,
    next_sibling: Vec<u32>,
    neighbour: Vec<bool>,
}

impl<'a> UsageCount<'a> {
    fn new(n: usize, maps: usize, completion: Option<&'a PathTrees>) -> Self {
        let tree_arrays = if completion.is_some() { n } else { 0 };
        UsageCount {
            counts: vec![0; maps],
            seen: vec![u64::MAX; maps],
            stamp: 0,
            active: vec![0; if completion.is_some() { maps } else { 0 }],
            searcher: completion.map(PathTrees::searcher),
            below: vec![0; tree_arrays],
            first_child: vec![u32::MAX; tree_arrays],
            next_sibling: vec![u32::MAX; tree_arrays],
            neighbour: vec![false; tree_arrays],
        }
    }

    /// Counts the uses by the final maps from shape `i`.
    fn source(&mut self, i: usize, lists: &PairTable<Vec<u32>>) {
        for (_, list) in lists.row(i) {
            self.stamp += 1;
            for &e in list {
                let e = e as usize;
                if self.seen[e] != self.stamp {
                    self.seen[e] = self.stamp;
                    self.counts[e] += 1;
                }
            }
        }
        let Some(searcher) = self.searcher.as_mut() else {
            return;
        };
        let tree = searcher.tree(i);
        for (j, _) in lists.row(i) {
            self.neighbour[j] = true;
        }
        let settled: Vec<usize> = tree.settled().collect();
        for &v in settled.iter().rev() {
            if v != i && !self.neighbour[v] {
                self.below[v] += 1;
            }
            if let Some(p) = tree.predecessor(v) {
                self.below[p] += self.below[v];
                self.next_sibling[v] = self.first_child[p];
                self.first_child[p] = v as u32;
            }
        }
        // Depth first from the source: entering v from its predecessor p, each original map
        // of m̂_pv's expansion not already used above counts once for every pair below v.
        let mut stack: Vec<(usize, bool)> = vec![(i, false)];
        while let Some((v, leaving)) = stack.pop() {
            if let Some(p) = tree.predecessor(v) {
                let list = &lists[(p, v)];
                if leaving {
                    for &e in list {
                        self.active[e as usize] -= 1;
                    }
                    continue;
                }
                for &e in list {
                    let e = e as usize;
                    if self.active[e] == 0 {
                        self.counts[e] += self.below[v];
                    }
                    self.active[e] += 1;
                }
                stack.push((v, true));
            }
            let mut child = self.first_child[v];
            while child != u32::MAX {
                if self.below[child as usize] > 0 {
                    stack.push((child as usize, false));
                }
                child = self.next_sibling[child as usize];
            }
        }
        for &v in &settled {
            self.below[v] = 0;
            self.first_child[v] = u32::MAX;
            self.next_sibling[v] = u32::MAX;
        }
        for (j, _) in lists.row(i) {
            self.neighbour[j] = false;
        }
    }
}

/// Algorithm 1: improves `maps` by replacing maps that the LP finds costly with compositions
/// of cheaper ones, until no map changes, the collection is consistent, or the iteration cap;
/// with `consensus`, a reroute is kept only when it agrees better with the two-step routes.
/// See [`improve`] for the arguments.
///
/// # Complexity
/// Per iteration, for a graph of E maps and T triangles (n³/6 for a complete one): 6 · N
/// lookups per triangle, one LP, one search per shape stopped at its farthest rerouted map
/// ([`reroute`]), and one composition per rerouted map; with `consensus`, 4 N lookups more
/// per rerouted map and common neighbour of its two shapes. No table over all n² pairs.
fn algorithm1(
    maps: &MapCollection,
    metrics: &[Metric],
    options: &ImproveOptions,
    consensus: bool,
    progress: &dyn Progress,
) -> Result<Improvement> {
    let n = maps.shape_count();
    let noise = (options.noise_tolerance * point_spacing(maps)).max(options.noise_resolution);
    let keep = (noise > 0.0).then_some(noise);
    let mut current = maps.clone();
    let mut iterations = Vec::new();
    loop {
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        let k = iterations.len();
        progress.iterate(k, &current);
        if k > 0 {
            progress.advance(1);
        }
        let triangles = triangle_costs(&current, metrics);
        let consistency = mean_cost(&triangles);
        let lp = solve_problem2(n, &options.lp_triangles(&triangles), &options.lp)?;
        let mut row = Iteration {
            triangles,
            consistency,
            lp,
            paths: PairTable::new(n),
            maps_changed: 0,
        };
        let weights = graph_costs(&current, |i, j| row.lp.cost(i, j));
        let (trees, mut paths, mut next, mut changed) =
            reroute(&current, &weights, options.path_tolerance, keep)?;
        if consensus {
            for (i, j) in consensus::rejected_reroutes(&current, &next, metrics) {
                next.insert(i, j, current.get(i, j).expect("pair has a map").clone())?;
                paths.insert(i, j, vec![i, j]);
                changed -= 1;
            }
        }
        let stalled = iterations.last().is_some_and(|previous: &Iteration| {
            consistency > (1.0 - options.stall_tolerance) * previous.consistency
        });
        let stop = if changed == 0 {
            Some(StopReason::Converged)
        } else if consistency < options.consistency_threshold {
            Some(StopReason::Consistent)
        } else if stalled {
            Some(StopReason::Stalled)
        } else if k == options.max_iterations {
            Some(StopReason::IterationCap)
        } else {
            None
        };
        if let Some(stop) = stop {
            iterations.push(row);
            return Ok(Improvement::new(
                current,
                iterations,
                stop,
                Some(trees),
                options.path_tolerance,
            ));
        }
        row.paths = paths;
        row.maps_changed = changed;
        iterations.push(row);
        current = next;
    }
}

/// The mean spacing of consecutive points in the metrics' units: the mean over the shapes of
/// 1/N, since the metrics measure fractions of the perimeter and N points on a closed outline
/// are 1/N of it apart on average, however they are spread.
pub fn point_spacing(maps: &MapCollection) -> f64 {
    let n = maps.shape_count();
    (0..n)
        .map(|i| 1.0 / maps.size(i).max(1) as f64)
        .sum::<f64>()
        / n.max(1) as f64
}

/// Checks that `maps` has both directions of every edge it has, and `metrics` fit its shapes.
/// (A sparse graph is fine: only its own triangles enter the LP, and its maps are rerouted
/// along paths within it.)
fn check_inputs(maps: &MapCollection, metrics: &[Metric]) -> Result<()> {
    let n = maps.shape_count();
    if let Some((i, j)) = maps.pairs().find(|&(i, j)| maps.get(j, i).is_none()) {
        return Err(Error::InvalidMaps(format!(
            "the consistency optimization needs both directions of every map: \
             shape {i} maps to shape {j} but not back"
        )));
    }
    if metrics.len() != n || (0..n).any(|i| metrics[i].len() != maps.size(i)) {
        return Err(Error::InvalidMaps(
            "one metric per shape, on that shape's points, is needed".into(),
        ));
    }
    Ok(())
}

/// The edge weights shortest paths run on: `cost(i, j)` for every pair that has a map.
///
/// An edge of a sparse graph that lies in no triangle has no LP row: nothing checks its map,
/// and Problem 2 would leave its cost at 0, making it the cheapest way anywhere. It gets the
/// largest cost of any edge instead, so paths use unchecked maps only where nothing else
/// connects (a complete graph of three or more shapes has no such edge).
fn graph_costs(maps: &MapCollection, cost: impl Fn(usize, usize) -> f64) -> PairTable<f64> {
    let costs = maps.table().map(|(i, j), _| cost(i, j));
    if maps.is_complete() {
        return costs;
    }
    let mut checked = maps.table().map(|_, _| false);
    for [i, j, k] in cycles::triangles(maps) {
        for (a, b) in [(i, j), (j, k), (i, k)] {
            *checked.get_mut(a, b).expect("triangle edges have maps") = true;
            *checked.get_mut(b, a).expect("triangle edges have maps") = true;
        }
    }
    let largest = largest_finite(&costs);
    costs.map(|(i, j), &c| if checked[(i, j)] { c } else { largest })
}

fn largest_finite(costs: &PairTable<f64>) -> f64 {
    costs
        .values()
        .cloned()
        .filter(|c| c.is_finite())
        .fold(0.0, f64::max)
}

/// Shortest paths through the pairs of `maps` that have a map, under the LP's edge costs
/// ([`graph_costs`]), lengths within `tolerance` × the largest cost tying.
fn path_trees(maps: &MapCollection, lp: &LpSolution, tolerance: f64) -> PathTrees {
    let weights = graph_costs(maps, |i, j| lp.cost(i, j));
    trees_on(&weights, tolerance)
}

/// [`path_trees`] on the graph's edge `weights`.
fn trees_on(weights: &PairTable<f64>, tolerance: f64) -> PathTrees {
    PathTrees::new(weights, tolerance * largest_finite(weights))
}

/// One rerouting step: shortest paths under the edge `weights` ([`graph_costs`]) through the
/// pairs that have maps, and every map replaced by the composition along its path, except
/// that a pair whose weight is at most `keep` keeps its own map. Returns the paths (to find
/// any pair's on demand), the path each pair took, the new collection and how many maps
/// changed.
///
/// # Complexity
/// One search per shape, stopped once every map from it that is rerouted has its path (the
/// path of m_ij is found before the search passes the edge's own cost; see [`PathTrees`]):
/// O(Σ_i B_i log B_i) for B_i the shapes and edges within that reach of i, never more than
/// O(n · E log E), and O(E) memory besides one O(n) search per thread. Then one composition
/// per rerouted map.
fn reroute(
    current: &MapCollection,
    weights: &PairTable<f64>,
    tolerance: f64,
    keep: Option<f64>,
) -> Result<(PathTrees, PairTable<Vec<usize>>, MapCollection, usize)> {
    let trees = trees_on(weights, tolerance);
    let n = current.shape_count();
    let table = current.table();
    let found: Vec<Vec<(usize, Vec<usize>)>> = (0..n)
        .into_par_iter()
        .map_init(
            || trees.searcher(),
            |searcher, i| {
                let targets: Vec<usize> = table
                    .row(i)
                    .map(|(j, _)| j)
                    .filter(|&j| !keep.is_some_and(|limit| weights[(i, j)] <= limit))
                    .collect();
                let paths = searcher.paths(i, &targets);
                targets.into_iter().zip(paths).collect()
            },
        )
        .collect();
    let mut paths = table.map(|(i, j), _| vec![i, j]);
    for (i, row) in found.into_iter().enumerate() {
        for (j, path) in row {
            paths.insert(i, j, path);
        }
    }
    let next = compose_all(current, &paths)?;
    let changed = current
        .pairs()
        .filter(|&(i, j)| current.get(i, j) != next.get(i, j))
        .count();
    Ok((trees, paths, next, changed))
}

/// m^{k+1}_ij = the composition of Mᵏ's maps along `paths[(i, j)]`, for every pair.
fn compose_all(current: &MapCollection, paths: &PairTable<Vec<usize>>) -> Result<MapCollection> {
    let composed = current.par_map(|(i, j), map| {
        let path = &paths[(i, j)];
        if path.len() == 2 {
            Ok(map.clone())
        } else {
            current.compose_path(path)
        }
    });
    let mut next = MapCollection::new(current.sizes().to_vec());
    for ((i, j), map) in composed.into_pairs() {
        next.insert(i, j, map?)?;
    }
    Ok(next)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_floor_subtracts_the_quantile() {
        let t = |cost| TriangleCost {
            shapes: [0, 1, 2],
            cost,
        };
        let triangles = [t(0.01), t(0.02), t(0.03), t(0.5), t(0.02)];
        // The median cost is 0.02: it and everything below drop to 0.
        let floor = |q| ImproveOptions::default().with_noise_floor(Some(q));
        let cut: Vec<f64> = floor(0.5)
            .lp_triangles(&triangles)
            .iter()
            .map(|t| t.cost)
            .collect();
        let expected = [0.0, 0.0, 0.01, 0.48, 0.0];
        for (c, e) in cut.iter().zip(expected) {
            assert!((c - e).abs() < 1e-12, "{cut:?}");
        }
        assert_eq!(floor(0.0).lp_triangles(&triangles)[3].cost, 0.49);
        // Without a floor the LP gets the costs themselves.
        let plain = ImproveOptions::default();
        assert!(matches!(plain.lp_triangles(&triangles), Cow::Borrowed(_)));
    }
}
