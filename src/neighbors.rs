//! Sparse map graphs: which pairs of a large collection get a DTW map.
//!
//! A complete collection needs n(n − 1)/2 alignments and an LP over as many edges; past a few
//! hundred shapes neither fits a laptop. With `--neighbors K` each shape is matched only with
//! its K nearest neighbours under a cheap shape descriptor, and Algorithm 1 runs on the
//! triangles of that graph; every other pair gets the composition along its shortest path
//! ([`crate::consistency::Improvement::completion`]).

use crate::Shape;

/// Harmonics of the centroid-distance signature kept in the [`descriptor`].
pub const HARMONICS: usize = 16;

/// A descriptor of an outline that does not depend on where its points start, on rotation,
/// scale or mirroring: the magnitudes of harmonics 1 to [`HARMONICS`] of the distance from
/// the centroid to each (equally spaced) point, over its mean (the classic Fourier descriptor
/// of shape retrieval). Two outlines close under it have similar proportions and bumps, so
/// their DTW map is worth computing.
///
/// # Complexity
/// O(N · [`HARMONICS`]).
pub fn descriptor(shape: &Shape) -> Descriptor {
    let n = shape.points.len();
    if n == 0 {
        return [0.0; HARMONICS];
    }
    let centroid = shape
        .points
        .iter()
        .fold(nalgebra::Vector2::zeros(), |s, p| s + p.coords)
        / n as f64;
    let radius: Vec<f64> = shape
        .points
        .iter()
        .map(|p| (p.coords - centroid).norm())
        .collect();
    let mean = radius.iter().sum::<f64>() / n as f64;
    let scale = if mean > 0.0 { mean * n as f64 } else { 1.0 };
    std::array::from_fn(|index| {
        let k = index + 1;
        let (re, im) = radius
            .iter()
            .enumerate()
            .fold((0.0, 0.0), |(re, im), (t, &r)| {
                let angle = std::f64::consts::TAU * (k * t) as f64 / n as f64;
                (re + r * angle.cos(), im - r * angle.sin())
            });
        re.hypot(im) / scale
    })
}

/// A descriptor as the k-d tree stores it.
pub type Descriptor = [f64; HARMONICS];

/// The Euclidean distance between two descriptors, summed in index order (the value every
/// comparison of [`neighbor_graph`] uses, whatever the tree computed).
fn distance(a: &Descriptor, b: &Descriptor) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The pairs {i, j}, i < j, of the K-nearest-neighbour graph of `descriptors` (Euclidean
/// distance; i and j are joined when either is among the other's `k` nearest, ties to the
/// lower shape number), plus, when that graph falls apart, the shortest bridges that join its
/// components (Borůvka's rounds on the components: each joined to its nearest other
/// component by the closest pair), so that the graph is connected and every pair has a path.
/// Increasing order.
///
/// The K nearest come from a k-d tree (kiddo's immutable tree), exactly: each shape's K + 1
/// nearest by the tree, then every shape within the K-th distance (inflated by 10⁻⁹ against
/// the tree's own rounding), sorted by [`distance`] and shape number, so ties fall as a full
/// sort would put them. The edges added for connectivity are those of the minimum spanning
/// forest of the candidate graph's components; when the K-nearest graph holds the Euclidean
/// minimum spanning tree (true of the MPEG-7 collections of docs/performance.md), the graph is
/// the K-nearest graph plus that tree, as an all-pairs construction would give.
///
/// # Complexity
/// O(n (log n + K) · d) expected for n descriptors of d values, plus, for a candidate graph
/// with several components, one nearest-outside search per shape per Borůvka round
/// (O(log components) rounds). Memory O(n K).
pub fn neighbor_graph(descriptors: &[Descriptor], k: usize) -> Vec<(usize, usize)> {
    use kiddo::immutable::float::kdtree::ImmutableKdTree;
    use kiddo::SquaredEuclidean;
    use rayon::prelude::*;
    use std::num::NonZero;
    let n = descriptors.len();
    if n < 2 || k == 0 {
        return Vec::new();
    }
    let tree: ImmutableKdTree<f64, u32, HARMONICS, 32> =
        ImmutableKdTree::new_from_slice(descriptors);
    // Shape i's nearest others by (distance, shape), the first `count` of them.
    let nearest = |i: usize, count: usize| -> Vec<(f64, usize)> {
        let q = &descriptors[i];
        let wanted = NonZero::new((count + 1).min(n)).expect("at least one");
        let found = tree.nearest_n::<SquaredEuclidean>(q, wanted);
        let reach = found
            .iter()
            .filter(|f| f.item as usize != i)
            .map(|f| distance(q, &descriptors[f.item as usize]))
            .fold(0.0, f64::max);
        // Everything the tree puts within the farthest found, with a margin for its rounding.
        let radius = reach * reach * (1.0 + 1e-9) + f64::MIN_POSITIVE;
        let mut all: Vec<(f64, usize)> = tree
            .within_unsorted::<SquaredEuclidean>(q, radius)
            .iter()
            .map(|f| f.item as usize)
            .filter(|&j| j != i)
            .map(|j| (distance(q, &descriptors[j]), j))
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(count);
        all
    };
    let lists: Vec<Vec<(f64, usize)>> = (0..n).into_par_iter().map(|i| nearest(i, k)).collect();
    let mut edges: Vec<(usize, usize)> = lists
        .iter()
        .enumerate()
        .flat_map(|(i, list)| list.iter().map(move |&(_, j)| (i.min(j), i.max(j))))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    // Components of the candidate graph, then Borůvka rounds over them.
    let mut sets = UnionFind::new(n);
    for &(i, j) in &edges {
        sets.union(i, j);
    }
    while sets.count > 1 {
        let component: Vec<usize> = (0..n).map(|i| sets.find(i)).collect();
        // Each shape's nearest shape of another component: doubling the search until one is
        // found (the lists above first).
        let outside: Vec<Option<(f64, usize, usize)>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let first = |list: &[(f64, usize)]| {
                    list.iter()
                        .find(|&&(_, j)| component[j] != component[i])
                        .map(|&(d, j)| (d, i.min(j), i.max(j)))
                };
                if let Some(found) = first(&lists[i]) {
                    return Some(found);
                }
                let mut count = (2 * k).max(8);
                loop {
                    let list = nearest(i, count.min(n - 1));
                    if let Some(found) = first(&list) {
                        return Some(found);
                    }
                    if count >= n - 1 {
                        return None;
                    }
                    count *= 2;
                }
            })
            .collect();
        let mut best: Vec<Option<(f64, usize, usize)>> = vec![None; n];
        for (i, found) in outside.into_iter().enumerate() {
            let Some(found) = found else { continue };
            let slot = &mut best[component[i]];
            let closer = slot.is_none_or(|b| {
                found
                    .0
                    .total_cmp(&b.0)
                    .then((found.1, found.2).cmp(&(b.1, b.2)))
                    .is_lt()
            });
            if closer {
                *slot = Some(found);
            }
        }
        let before = sets.count;
        for (_, i, j) in best.into_iter().flatten() {
            if sets.union(i, j) {
                edges.push((i, j));
            }
        }
        if sets.count == before {
            break;
        }
    }
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// Disjoint sets of shapes (union by size, path halving).
struct UnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
    count: usize,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
            size: vec![1; n],
            count: n,
        }
    }

    fn find(&mut self, mut v: usize) -> usize {
        while self.parent[v] != v {
            self.parent[v] = self.parent[self.parent[v]];
            v = self.parent[v];
        }
        v
    }

    /// Joins the sets of `a` and `b`; false when they were one already.
    fn union(&mut self, a: usize, b: usize) -> bool {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return false;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a;
        self.size[a] += self.size[b];
        self.count -= 1;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{resample, Contour};
    use nalgebra::Point2;

    fn ellipse(a: f64, b: f64, turn: f64, start: usize) -> Shape {
        let points: Vec<Point2<f64>> = (0..200)
            .map(|t| {
                let s = std::f64::consts::TAU * ((t + start) % 200) as f64 / 200.0;
                let (x, y) = (a * s.cos(), b * s.sin());
                Point2::new(
                    x * turn.cos() - y * turn.sin(),
                    x * turn.sin() + y * turn.cos(),
                )
            })
            .collect();
        resample(&Contour::new(points), 64)
    }

    #[test]
    fn descriptor_ignores_start_rotation_and_scale() {
        let a = descriptor(&ellipse(2.0, 1.0, 0.0, 0));
        let b = descriptor(&ellipse(6.0, 3.0, 1.1, 37));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-3, "{a:?} vs {b:?}");
        }
        // A circle has no harmonics; an ellipse has a strong second one.
        let circle = descriptor(&ellipse(1.0, 1.0, 0.0, 0));
        assert!(circle.iter().all(|&v| v < 1e-3), "{circle:?}");
        assert!(a[1] > 0.1);
    }

    #[test]
    fn graph_joins_nearest_and_stays_connected() {
        // Two tight clusters far apart: 1-NN joins within clusters only, the spanning tree
        // adds the one bridge between them.
        let d: Vec<Descriptor> = [0.0, 0.1, 0.25, 10.0, 10.2, 10.3]
            .iter()
            .map(|&x| {
                let mut v = [0.0; HARMONICS];
                v[3] = x;
                v
            })
            .collect();
        let edges = neighbor_graph(&d, 1);
        assert_eq!(edges, vec![(0, 1), (1, 2), (2, 3), (3, 4), (4, 5)]);
        // k ≥ n − 1 gives every pair.
        assert_eq!(neighbor_graph(&d, 5).len(), 15);
    }

    /// The graph as it was built from all pairs: every shape's K nearest by a full sort, and
    /// Prim's minimum spanning tree of all the distances.
    fn all_pairs_graph(descriptors: &[Descriptor], k: usize) -> [Vec<(usize, usize)>; 2] {
        let n = descriptors.len();
        let d = |a: usize, b: usize| distance(&descriptors[a], &descriptors[b]);
        let mut knn = Vec::new();
        for i in 0..n {
            let mut others: Vec<(f64, usize)> =
                (0..n).filter(|&j| j != i).map(|j| (d(i, j), j)).collect();
            others.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            knn.extend(others.iter().take(k).map(|&(_, j)| (i.min(j), i.max(j))));
        }
        knn.sort_unstable();
        knn.dedup();
        let mut tree = Vec::new();
        let mut in_tree = vec![false; n];
        let mut best = vec![(f64::INFINITY, 0usize); n];
        best[0].0 = 0.0;
        for _ in 0..n {
            let u = (0..n)
                .filter(|&v| !in_tree[v])
                .min_by(|&a, &b| best[a].0.total_cmp(&best[b].0).then(a.cmp(&b)))
                .unwrap();
            in_tree[u] = true;
            if u != best[u].1 {
                tree.push((u.min(best[u].1), u.max(best[u].1)));
            }
            for v in (0..n).filter(|&v| !in_tree[v]) {
                if d(u, v) < best[v].0 {
                    best[v] = (d(u, v), u);
                }
            }
        }
        [knn, tree]
    }

    #[test]
    fn the_tree_finds_the_nearest_of_a_full_sort_ties_included() {
        // Clustered random descriptors on a coarse grid (many exact ties and duplicates), the
        // clusters far enough apart that the K nearest do not join them.
        let mut state = 0x1234_5678_9ABC_DEF1u64;
        let mut next = move |m: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % m
        };
        for (n, k, clusters) in [(60, 3, 1), (150, 5, 4), (200, 2, 9), (120, 4, 1)] {
            let centres: Vec<Descriptor> = (0..clusters)
                .map(|_| std::array::from_fn(|_| 40.0 * next(10) as f64))
                .collect();
            let d: Vec<Descriptor> = (0..n)
                .map(|_| {
                    let c = &centres[next(clusters as u64) as usize];
                    std::array::from_fn(|t| c[t] + 0.25 * next(5) as f64)
                })
                .collect();
            let graph = neighbor_graph(&d, k);
            let [knn, tree] = all_pairs_graph(&d, k);
            // The K nearest of the full sort, ties and all, and then only bridges: one fewer
            // than the K-nearest graph's components, making it connected.
            assert!(knn.iter().all(|e| graph.contains(e)), "n = {n}");
            let mut parts = UnionFind::new(n);
            for &(a, b) in &knn {
                parts.union(a, b);
            }
            assert_eq!(graph.len() - knn.len(), parts.count - 1, "n = {n}");
            let mut sets = UnionFind::new(n);
            for &(a, b) in &graph {
                sets.union(a, b);
            }
            assert_eq!(sets.count, 1, "n = {n}: the graph is connected");
            if tree.iter().all(|e| knn.contains(e)) {
                assert_eq!(graph, knn, "n = {n}: the all-pairs graph");
            }
        }
    }
}
