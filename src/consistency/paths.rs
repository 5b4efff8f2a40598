//! Shortest paths under the LP's edge costs, ties going to the direct edge, found on demand by
//! searches that stop as soon as they have settled what was asked.
//!
//! Algorithm 1 needs, each round, the shortest path between the two ends of each map of the
//! graph, and the output needs, for a sparse graph, a path for any other pair it is asked
//! about. Neither needs a table over all n² pairs: [`PathTrees`] keeps the graph's edge costs
//! (memory in proportion to its edges) and runs, for each question, the search that the full
//! shortest-path tree from the question's source would run, stopped once the asked targets are
//! settled.

use super::by_shape::ByShape;
use crate::{ContourMap, Error, MapCollection, PairTable, Result};
use std::collections::{BTreeSet, VecDeque};
use std::ops::Bound::{Excluded, Included, Unbounded};

/// No predecessor: the source itself, or a shape the source has not reached.
const NONE: u32 = u32::MAX;

/// Shortest paths between the shapes of a graph with symmetric edge costs, each path found when
/// asked for. This is how the final maps of a sparse map graph are kept: the graph's maps and
/// its last edge costs, from which any pair's map is composed along its path.
///
/// # The search, and why stopping early changes nothing
///
/// The path from `i` is defined by one deterministic search from `i`: Dijkstra's algorithm in
/// which each step settles, among the reached and unsettled shapes, the one a scan in
/// increasing shape number keeps when it replaces its pick `u` by `v` only if `v` is *better*:
/// shorter by more than the tolerance, or no longer than `u` plus the tolerance and with fewer
/// edges. Each settled shape relaxes its edges in increasing shape number, with the same test.
/// (This is the search that filled an n × n table of predecessors before; its paths are the
/// same.)
///
/// * **Early stop.** The path to `j` is read from predecessors of shapes settled no later than
///   `j`, and a settled shape's predecessor never changes. Every step up to `j`'s settling
///   depends only on the steps before it, so a search that stops once `j` (or the last of
///   several targets) is settled has made exactly the same steps as one that goes on through
///   the whole graph: same predecessors, same path, same lengths to the last bit. This covers
///   every case, the complete graph included; the stopping point is at most the edge's own
///   cost away (the direct edge reaches `j` at that length), which is what bounds a reroute
///   of the map `(i, j)`.
/// * **Ordered sets instead of the scan.** The scan's pick is found without looking at every
///   shape. The reached shapes are kept ordered by (length, shape). Take the shortest, `L` its
///   length, and keep taking the next while it is within the tolerance of `L` (then `L` grows
///   to it): the *cluster*. Every shape `o` left out is longer than `L + tolerance` and its
///   length less the tolerance is above `L` (both tested as the floating-point expressions of
///   the test itself). Then each cluster member is better than `o` (shorter by more than the
///   tolerance), and `o` is better than none of them (longer than each plus the tolerance).
///   So in the scan, the first cluster member replaces whatever outsider was picked before it,
///   and from then on no outsider replaces a cluster member: the scan's pick is the pick of
///   the same scan over the cluster alone, in increasing shape number. A cluster whose lengths
///   all lie within the tolerance of each other (the usual kind: one shape, or a plateau of
///   near-zero costs) needs no scan either: there *better* means fewer edges, so the pick is
///   its fewest-edge, lowest-numbered shape, kept in a second order ([`Searcher`]).
///
/// `tests` check these paths against the O(n³) table on random complete and sparse graphs with
/// ties.
#[derive(Debug, Clone, PartialEq)]
pub struct PathTrees {
    /// `neighbours[u]`: each edge `(v, cost)` from `u` with a finite cost, increasing `v`.
    neighbours: Vec<Vec<(u32, f64)>>,
    tolerance: f64,
}

impl PathTrees {
    /// The shortest paths of the graph whose edge {i, j} costs `costs[(i, j)]` (and the same
    /// under `(j, i)`); pairs without a value (or with an infinite one) are no edges. Among
    /// paths whose lengths agree within `tolerance`, the one with the fewest edges wins, so
    /// the direct edge wins every tie it is part of; remaining ties go to the lowest shape
    /// number (see the type's docs), so the result is deterministic.
    ///
    /// # Complexity
    /// O(E) time and memory for E edges: nothing is searched until asked.
    pub fn new(costs: &PairTable<f64>, tolerance: f64) -> PathTrees {
        let neighbours = (0..costs.shape_count())
            .map(|u| {
                costs
                    .row(u)
                    .filter(|(_, c)| c.is_finite())
                    .map(|(v, &c)| (v as u32, c))
                    .collect()
            })
            .collect();
        PathTrees {
            neighbours,
            tolerance,
        }
    }

    /// Number of shapes.
    pub fn shape_count(&self) -> usize {
        self.neighbours.len()
    }

    /// Path lengths within this count as equal (an absolute length).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The edge costs the paths run on: every edge with a finite cost, both directions.
    pub fn edge_costs(&self) -> PairTable<f64> {
        let mut costs = PairTable::new(self.shape_count());
        for (u, row) in self.neighbours.iter().enumerate() {
            for &(v, c) in row {
                costs.insert(u, v as usize, c);
            }
        }
        costs
    }

    /// A reusable search over this graph, for many questions in a row (one per thread).
    pub fn searcher(&self) -> Searcher<'_> {
        Searcher::new(self)
    }

    /// The shapes from `i` to `j` inclusive: `[i]` when `i == j`, empty when `j` cannot be
    /// reached from `i`.
    ///
    /// # Complexity
    /// One search from `i`, stopped once `j` is settled: O(B log B) for the B shapes and
    /// their edges closer to `i` than `j` is (more where lengths tie within the tolerance).
    pub fn path(&self, i: usize, j: usize) -> Vec<usize> {
        self.searcher().paths(i, &[j]).pop().unwrap_or_default()
    }

    /// The shortest-path tree from `i`: every shape's path from `i`, from one whole search.
    ///
    /// # Complexity
    /// O(E log E) time, O(n) memory.
    pub fn tree(&self, i: usize) -> Tree {
        self.searcher().tree(i)
    }

    /// The map from `i` to `j` composed along [`PathTrees::path`] from `graph`'s maps (a map
    /// of the graph itself where the path is its edge).
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when `j` cannot be reached from `i`, or `graph` lacks a map of
    /// the path (costs not of its graph).
    pub fn compose(&self, graph: &MapCollection, i: usize, j: usize) -> Result<ContourMap> {
        compose_along(graph, &self.path(i, j), i, j)
    }

    /// True when every shape reaches every other.
    ///
    /// # Complexity
    /// O(E): two breadth-first searches from shape 0, along the edges and against them.
    pub fn is_connected(&self) -> bool {
        let n = self.shape_count();
        if n <= 1 {
            return true;
        }
        let mut reverse: Vec<Vec<u32>> = vec![Vec::new(); n];
        for (u, row) in self.neighbours.iter().enumerate() {
            for &(v, _) in row {
                reverse[v as usize].push(u as u32);
            }
        }
        let forward: Vec<Vec<u32>> = self
            .neighbours
            .iter()
            .map(|row| row.iter().map(|&(v, _)| v).collect())
            .collect();
        reaches_all(&forward) && reaches_all(&reverse)
    }
}

/// True when a breadth-first search from shape 0 along `edges` reaches every shape.
fn reaches_all(edges: &[Vec<u32>]) -> bool {
    let mut seen = vec![false; edges.len()];
    let mut queue = VecDeque::from([0u32]);
    seen[0] = true;
    let mut count = 1;
    while let Some(u) = queue.pop_front() {
        for &v in &edges[u as usize] {
            if !seen[v as usize] {
                seen[v as usize] = true;
                count += 1;
                queue.push_back(v);
            }
        }
    }
    count == edges.len()
}

/// The composition of `graph`'s maps along `path` from `i` to `j`.
fn compose_along(graph: &MapCollection, path: &[usize], i: usize, j: usize) -> Result<ContourMap> {
    match path.len() {
        0 => Err(Error::InvalidMaps(format!(
            "no path of maps from shape {i} to shape {j}: the map graph is not connected"
        ))),
        2 => graph
            .get(i, j)
            .cloned()
            .ok_or_else(|| Error::InvalidMaps(format!("no map from shape {i} to {j}"))),
        _ => graph.compose_path(path),
    }
}

/// A whole search from one shape ([`PathTrees::tree`]): every reached shape's predecessor,
/// and the order they were settled in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tree {
    source: usize,
    /// `predecessor[v]`: the shape before `v` on its path ([`NONE`] for the source and for
    /// shapes not reached).
    predecessor: Vec<u32>,
    /// The reached shapes, the source first, in the order the search settled them: every
    /// shape comes after its predecessor.
    settled: Vec<u32>,
}

impl Tree {
    /// The shape the paths start from.
    pub fn source(&self) -> usize {
        self.source
    }

    /// The shape before `v` on its path; `None` for the source and for shapes not reached.
    pub fn predecessor(&self, v: usize) -> Option<usize> {
        let p = self.predecessor[v];
        (p != NONE).then_some(p as usize)
    }

    /// The reached shapes, the source first, each after its predecessor.
    pub fn settled(&self) -> impl Iterator<Item = usize> + '_ {
        self.settled.iter().map(|&v| v as usize)
    }

    /// The shapes from the source to `j` inclusive; empty when `j` was not reached.
    pub fn path(&self, j: usize) -> Vec<usize> {
        if j != self.source && self.predecessor[j] == NONE {
            return Vec::new();
        }
        let mut path = vec![j];
        let mut v = j;
        while v != self.source {
            v = self.predecessor[v] as usize;
            path.push(v);
        }
        path.reverse();
        path
    }

    /// The map from the source to `j` composed along [`Tree::path`] from `graph`'s maps.
    ///
    /// # Errors
    /// As [`PathTrees::compose`].
    pub fn compose(&self, graph: &MapCollection, j: usize) -> Result<ContourMap> {
        compose_along(graph, &self.path(j), self.source, j)
    }
}

/// A frontier shape as kept in length order: its length's [`key`] and its number.
type Entry = (u64, u32);

/// A length as a key that orders like [`f64::total_cmp`].
fn key(length: f64) -> u64 {
    let bits = length.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// The search of [`PathTrees`] with its working memory, reset between questions in time
/// proportional to what the last one touched.
///
/// The reached, unsettled shapes (the frontier) are kept by (length, shape); those within the
/// tolerance of the shortest, the window, also by (edges, shape). When the cluster of the
/// type's docs is the window and spans at most the tolerance (the common case: lengths that
/// differ by less than the tolerance, as on a plateau of near-zero costs), every member is
/// as short as every other within the tolerance and none shorter by more, so *better* is
/// "fewer edges" alone and the scan's pick is the window's fewest-edge, lowest-numbered shape:
/// the first of the second order, found in O(log) instead of a pass over the cluster. Any
/// other cluster is scanned as the docs say, but from one replacement to the next: its end is
/// the first *break* (a frontier shape apart from the one before it in length order, kept in
/// a set), and the next replacement is the first shape after the current pick, in shape
/// order, within the cluster and better than the pick, found by a segment tree over shape
/// numbers that keeps each subtree's shortest length and fewest edges and skips every subtree
/// those rule out: a descent per replacement instead of a sort of the cluster (on warped
/// copies, where the LP's rounded zeros chain ties wider than the tolerance, clusters held
/// about 400 shapes).
#[derive(Debug)]
pub struct Searcher<'a> {
    trees: &'a PathTrees,
    length: Vec<f64>,
    hops: Vec<u32>,
    predecessor: Vec<u32>,
    done: Vec<bool>,
    target: Vec<bool>,
    /// In the window (`by_hops`).
    windowed: Vec<bool>,
    touched: Vec<u32>,
    settled: Vec<u32>,
    /// The frontier by (length key, shape).
    by_length: BTreeSet<Entry>,
    /// The window by (edges, shape).
    by_hops: BTreeSet<(u32, u32)>,
    /// The frontier shapes (by length, shape) that are apart from the one before them (see
    /// `select`): the first of them ends the cluster.
    breaks: BTreeSet<Entry>,
    /// The frontier by shape number, for the scan over a general cluster.
    by_shape: ByShape,
    /// The window's bound: the shortest frontier length plus the tolerance, as of the last
    /// selection (it never decreases: nothing is reached shorter than the shape last settled).
    bound: f64,
}

impl<'a> Searcher<'a> {
    fn new(trees: &'a PathTrees) -> Searcher<'a> {
        let n = trees.shape_count();
        Searcher {
            trees,
            length: vec![f64::INFINITY; n],
            hops: vec![u32::MAX; n],
            predecessor: vec![NONE; n],
            done: vec![false; n],
            target: vec![false; n],
            windowed: vec![false; n],
            touched: Vec::new(),
            settled: Vec::new(),
            by_length: BTreeSet::new(),
            by_hops: BTreeSet::new(),
            breaks: BTreeSet::new(),
            by_shape: ByShape::new(n),
            bound: f64::NEG_INFINITY,
        }
    }

    /// (l, h) beats (best_l, best_h): shorter beyond the tolerance, or as short within it with
    /// fewer edges.
    fn better(&self, l: f64, h: u32, best_l: f64, best_h: u32) -> bool {
        let tolerance = self.trees.tolerance;
        l < best_l - tolerance || (l <= best_l + tolerance && h < best_h)
    }

    fn reset(&mut self) {
        for &v in &self.touched {
            let v = v as usize;
            self.by_shape.clear(v);
            self.length[v] = f64::INFINITY;
            self.hops[v] = u32::MAX;
            self.predecessor[v] = NONE;
            self.done[v] = false;
            self.target[v] = false;
            self.windowed[v] = false;
        }
        self.touched.clear();
        self.settled.clear();
        self.by_length.clear();
        self.by_hops.clear();
        self.breaks.clear();
        self.bound = f64::NEG_INFINITY;
    }

    fn touch(&mut self, v: usize) {
        if self.length[v] == f64::INFINITY && !self.target[v] && !self.done[v] {
            self.touched.push(v as u32);
        }
    }

    /// Lengths `e` and `top` of consecutive frontier shapes (`e` after `top`) that end a
    /// cluster between them: each shape up to `top` is better than `e`, and `e` better than
    /// none of them (both as the floating-point expressions of *better*).
    fn apart(&self, e: f64, top: f64) -> bool {
        let tolerance = self.trees.tolerance;
        e > top + tolerance && e - tolerance > top
    }

    /// Marks the frontier entry `entry` as a break or not, after `before` in length order.
    fn mark(&mut self, entry: Entry, before: Option<Entry>) {
        let length = |(_, v): Entry| self.length[v as usize];
        if before.is_some_and(|b| self.apart(length(entry), length(b))) {
            self.breaks.insert(entry);
        } else {
            self.breaks.remove(&entry);
        }
    }

    /// The frontier entries before and after `entry` in length order.
    fn around(&self, entry: Entry) -> (Option<Entry>, Option<Entry>) {
        let before = self.by_length.range(..entry).next_back().copied();
        let after = self
            .by_length
            .range((Excluded(entry), Unbounded))
            .next()
            .copied();
        (before, after)
    }

    /// Takes `v` off the frontier (and the window).
    fn unlink(&mut self, v: usize) {
        if self.length[v].is_finite() {
            let entry = (key(self.length[v]), v as u32);
            if self.by_length.remove(&entry) {
                self.breaks.remove(&entry);
                self.by_shape.clear(v);
                let (before, after) = self.around(entry);
                if let Some(after) = after {
                    self.mark(after, before);
                }
            }
        }
        if self.windowed[v] {
            self.by_hops.remove(&(self.hops[v], v as u32));
            self.windowed[v] = false;
        }
    }

    /// Puts `v` on the frontier at (l, h) (and in the window if within its bound).
    fn link(&mut self, v: usize, l: f64, h: u32) {
        self.length[v] = l;
        self.hops[v] = h;
        let entry = (key(l), v as u32);
        self.by_length.insert(entry);
        self.by_shape.set(v, l, h);
        let (before, after) = self.around(entry);
        self.mark(entry, before);
        if let Some(after) = after {
            self.mark(after, Some(entry));
        }
        if l <= self.bound {
            self.by_hops.insert((h, v as u32));
            self.windowed[v] = true;
        }
    }

    /// The next shape to settle: the scan's pick (see [`PathTrees`] and the type's docs).
    fn select(&mut self) -> Option<usize> {
        let &(_, first) = self.by_length.first()?;
        let shortest = self.length[first as usize];
        let tolerance = self.trees.tolerance;
        let bound = shortest + tolerance;
        if bound > self.bound {
            let admitted: Vec<u32> = self
                .by_length
                .range((
                    Excluded((key(self.bound), u32::MAX)),
                    Included((key(bound), u32::MAX)),
                ))
                .map(|&(_, v)| v)
                .collect();
            for v in admitted {
                let v = v as usize;
                if !self.windowed[v] {
                    self.by_hops.insert((self.hops[v], v as u32));
                    self.windowed[v] = true;
                }
            }
            self.bound = bound;
        }
        let top = self
            .by_length
            .range(..=(key(bound), u32::MAX))
            .next_back()
            .map(|&(_, v)| self.length[v as usize])
            .expect("the shortest is in the window");
        let next = self
            .by_length
            .range((Excluded((key(bound), u32::MAX)), Unbounded))
            .next()
            .map(|&(_, v)| self.length[v as usize]);
        let narrow = shortest >= top - tolerance && next.is_none_or(|e| self.apart(e, top));
        if narrow {
            let &(_, u) = self.by_hops.first().expect("the window is not empty");
            return Some(u as usize);
        }
        // The general cluster: every frontier shape chained to the shortest by gaps within the
        // tolerance, up to the first break; its lengths are those up to the last before it.
        let top = match self.breaks.first() {
            Some(&entry) => self.by_length.range(..entry).next_back(),
            None => self.by_length.last(),
        }
        .map(|&(_, v)| self.length[v as usize])
        .expect("the frontier is not empty");
        // The scan over the cluster in shape order, from one replacement to the next.
        let mut u = self
            .by_shape
            .first_within(0, top)
            .expect("the shortest is in the cluster");
        while let Some(v) = self.by_shape.first_better(
            u,
            self.length[u] - tolerance,
            (self.length[u] + tolerance).min(top),
            self.hops[u],
        ) {
            u = v;
        }
        Some(u)
    }

    /// Searches from `source` until `remaining` marked targets are settled (all reachable
    /// shapes when `None`).
    fn search(&mut self, source: usize, mut remaining: Option<usize>) {
        let trees = self.trees;
        self.touch(source);
        self.link(source, 0.0, 0);
        if remaining == Some(0) {
            return;
        }
        while let Some(u) = self.select() {
            self.unlink(u);
            self.done[u] = true;
            self.settled.push(u as u32);
            if self.target[u] {
                if let Some(left) = remaining.as_mut() {
                    *left -= 1;
                    if *left == 0 {
                        return;
                    }
                }
            }
            let (length, hops) = (self.length[u], self.hops[u]);
            for &(v, c) in &trees.neighbours[u] {
                let v = v as usize;
                if self.done[v] {
                    continue;
                }
                let (l, h) = (length + c, hops + 1);
                if self.better(l, h, self.length[v], self.hops[v]) {
                    self.touch(v);
                    self.unlink(v);
                    self.predecessor[v] = u as u32;
                    self.link(v, l, h);
                }
            }
        }
    }

    /// The path from `source` to `j` as the last search left it.
    fn read_path(&self, source: usize, j: usize) -> Vec<usize> {
        if j == source {
            return vec![j];
        }
        if !self.done[j] {
            return Vec::new();
        }
        let mut path = vec![j];
        let mut v = j;
        while v != source {
            v = self.predecessor[v] as usize;
            path.push(v);
        }
        path.reverse();
        path
    }

    /// The paths from `source` to each of `targets`, in their order ([`PathTrees::path`]
    /// each), from one search stopped once the last of them is settled.
    pub fn paths(&mut self, source: usize, targets: &[usize]) -> Vec<Vec<usize>> {
        self.reset();
        let mut count = 0;
        for &j in targets {
            if j != source && !self.target[j] {
                self.touch(j);
                self.target[j] = true;
                count += 1;
            }
        }
        self.search(source, Some(count));
        let paths = targets.iter().map(|&j| self.read_path(source, j)).collect();
        self.reset();
        paths
    }

    /// [`PathTrees::tree`].
    pub fn tree(&mut self, source: usize) -> Tree {
        self.reset();
        self.search(source, None);
        let mut predecessor = vec![NONE; self.trees.shape_count()];
        for &v in &self.settled {
            predecessor[v as usize] = self.predecessor[v as usize];
        }
        let tree = Tree {
            source,
            predecessor,
            settled: self.settled.clone(),
        };
        self.reset();
        tree
    }
}

/// Every path of [`PathTrees::new`] written out: the shape numbers from `i` to `j` inclusive,
/// for every pair `(i, j)` of distinct shapes that a path connects.
///
/// # Complexity
/// n whole searches, and memory for n² paths: for small collections and tests.
pub fn shortest_paths(costs: &PairTable<f64>, tolerance: f64) -> PairTable<Vec<usize>> {
    let trees = PathTrees::new(costs, tolerance);
    let n = costs.shape_count();
    let mut searcher = trees.searcher();
    let mut paths = PairTable::new(n);
    for i in 0..n {
        let tree = searcher.tree(i);
        for j in (0..n).filter(|&j| j != i) {
            let path = tree.path(j);
            if !path.is_empty() {
                paths.insert(i, j, path);
            }
        }
    }
    paths
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The n × n table of predecessors these paths used to come from: one Dijkstra per source
    /// with a linear scan for the next shape, run to the end (the definition in the docs of
    /// [`PathTrees`], verbatim).
    fn reference(costs: &PairTable<f64>, tolerance: f64) -> Vec<Vec<u32>> {
        let n = costs.shape_count();
        let neighbours: Vec<Vec<(u32, f64)>> = (0..n)
            .map(|u| {
                costs
                    .row(u)
                    .filter(|(_, c)| c.is_finite())
                    .map(|(v, &c)| (v as u32, c))
                    .collect()
            })
            .collect();
        let better = |l: f64, h: usize, best_l: f64, best_h: usize| {
            l < best_l - tolerance || (l <= best_l + tolerance && h < best_h)
        };
        (0..n)
            .map(|source| {
                let mut predecessor = vec![NONE; n];
                let mut length = vec![f64::INFINITY; n];
                let mut hops = vec![usize::MAX; n];
                let mut done = vec![false; n];
                length[source] = 0.0;
                hops[source] = 0;
                for _ in 0..n {
                    let mut u = None;
                    for v in 0..n {
                        if !done[v]
                            && length[v].is_finite()
                            && u.is_none_or(|u: usize| {
                                better(length[v], hops[v], length[u], hops[u])
                            })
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
                predecessor
            })
            .collect()
    }

    fn reference_path(table: &[Vec<u32>], i: usize, j: usize) -> Vec<usize> {
        if i != j && table[i][j] == NONE {
            return Vec::new();
        }
        let mut path = vec![j];
        let mut v = j;
        while v != i {
            v = table[i][v] as usize;
            path.push(v);
        }
        path.reverse();
        path
    }

    /// xorshift64: a deterministic stream of numbers for random graphs.
    fn stream(mut state: u64) -> impl FnMut(u64) -> u64 {
        move |m| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % m
        }
    }

    /// Symmetric costs on `n` shapes: each pair an edge with probability `density`/100, costs
    /// drawn from a few values (many exact ties), some of them 0, some one tolerance apart.
    fn random_graph(n: usize, density: u64, seed: u64, tolerance: f64) -> PairTable<f64> {
        let mut next = stream(seed);
        let mut costs = PairTable::new(n);
        for i in 0..n {
            for j in i + 1..n {
                if next(100) >= density {
                    continue;
                }
                // Exact ties, ties within the tolerance, and chains of near-ties wider than it.
                let c = match next(8) {
                    0 => 0.0,
                    1 => 0.25,
                    2 => 0.25 + 0.6 * tolerance,
                    3 => 0.25 + 1.3 * tolerance,
                    4 => 0.5,
                    5 => 0.5 - 0.3 * tolerance,
                    6 => 0.1 * tolerance * next(4) as f64,
                    _ => next(1000) as f64 / 1000.0,
                };
                costs.insert(i, j, c);
                costs.insert(j, i, c);
            }
        }
        costs
    }

    #[test]
    fn stopped_searches_give_the_paths_of_the_whole_table() {
        for (seed, n, density) in [(1, 12, 100), (2, 25, 100), (3, 30, 20), (4, 40, 8)] {
            for tolerance in [0.0f64, 1e-9, 0.02] {
                let costs = random_graph(n, density, seed, tolerance.max(1e-9));
                let table = reference(&costs, tolerance);
                let trees = PathTrees::new(&costs, tolerance);
                let mut searcher = trees.searcher();
                for i in 0..n {
                    let tree = trees.tree(i);
                    for j in 0..n {
                        let expected = reference_path(&table, i, j);
                        assert_eq!(trees.path(i, j), expected, "{seed}: {i} → {j}");
                        assert_eq!(tree.path(j), expected, "{seed}: tree {i} → {j}");
                    }
                    // Several targets at once, out of order and repeated.
                    let targets: Vec<usize> = (0..n).rev().step_by(3).chain([1, 1]).collect();
                    let paths = searcher.paths(i, &targets);
                    for (&j, path) in targets.iter().zip(&paths) {
                        assert_eq!(path, &reference_path(&table, i, j));
                    }
                }
                let mut expected = PairTable::new(n);
                for i in 0..n {
                    for j in (0..n).filter(|&j| j != i) {
                        let path = reference_path(&table, i, j);
                        if !path.is_empty() {
                            expected.insert(i, j, path);
                        }
                    }
                }
                assert_eq!(shortest_paths(&costs, tolerance), expected);
            }
        }
    }

    fn complete(n: usize, edges: &[(usize, usize, f64)], default: f64) -> PairTable<f64> {
        let mut c = PairTable::complete(n, |_, _| default);
        for &(a, b, w) in edges {
            c.insert(a, b, w);
            c.insert(b, a, w);
        }
        c
    }

    #[test]
    fn expensive_edge_is_bypassed() {
        let costs = complete(4, &[(0, 3, 1.0)], 0.1);
        let paths = shortest_paths(&costs, 1e-9);
        assert_eq!(paths[(0, 3)], vec![0, 1, 3]);
        assert_eq!(paths[(3, 0)], vec![3, 1, 0]);
        assert_eq!(paths[(1, 2)], vec![1, 2]);
        assert_eq!(PathTrees::new(&costs, 1e-9).path(1, 1), vec![1]);
    }

    #[test]
    fn ties_go_to_the_direct_edge() {
        // 0–2 costs exactly 0–1–2; within tolerance too.
        let costs = complete(3, &[(0, 1, 0.5), (1, 2, 0.5), (0, 2, 1.0 + 1e-12)], 0.0);
        let paths = shortest_paths(&costs, 1e-9);
        assert_eq!(paths[(0, 2)], vec![0, 2]);
        let zero = PairTable::complete(3, |_, _| 0.0);
        assert!(shortest_paths(&zero, 1e-9).values().all(|p| p.len() <= 2));
    }

    #[test]
    fn missing_edges_are_not_used() {
        let mut costs = complete(3, &[], 1.0);
        costs.remove(0, 2);
        costs.insert(2, 0, f64::INFINITY);
        let paths = shortest_paths(&costs, 1e-9);
        assert_eq!(paths[(0, 2)], vec![0, 1, 2]);
        assert!(PathTrees::new(&costs, 1e-9).is_connected());
    }

    #[test]
    fn a_chain_reaches_every_pair_and_a_split_graph_does_not() {
        // 0 – 1 – 2 – 3, nothing else.
        let mut costs = PairTable::new(4);
        for (a, b) in [(0, 1), (1, 2), (2, 3)] {
            costs.insert(a, b, 1.0);
            costs.insert(b, a, 1.0);
        }
        let trees = PathTrees::new(&costs, 1e-9);
        assert_eq!(trees.path(0, 3), vec![0, 1, 2, 3]);
        assert_eq!(trees.path(3, 1), vec![3, 2, 1]);
        assert_eq!(trees.path(2, 2), vec![2]);
        assert!(trees.is_connected());
        assert_eq!(trees.edge_costs(), costs);
        let tree = trees.tree(1);
        assert_eq!(tree.settled().collect::<Vec<_>>(), [1, 0, 2, 3]);
        assert_eq!(tree.predecessor(3), Some(2));
        assert_eq!(tree.predecessor(1), None);
        costs.remove(1, 2);
        costs.remove(2, 1);
        let split = PathTrees::new(&costs, 1e-9);
        assert!(split.path(0, 3).is_empty());
        assert!(split.tree(0).path(3).is_empty());
        assert!(!split.is_connected());
    }
}
