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
pub fn descriptor(shape: &Shape) -> Vec<f64> {
    let n = shape.points.len();
    if n == 0 {
        return vec![0.0; HARMONICS];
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
    (1..=HARMONICS)
        .map(|k| {
            let (re, im) = radius
                .iter()
                .enumerate()
                .fold((0.0, 0.0), |(re, im), (t, &r)| {
                    let angle = std::f64::consts::TAU * (k * t) as f64 / n as f64;
                    (re + r * angle.cos(), im - r * angle.sin())
                });
            re.hypot(im) / scale
        })
        .collect()
}

/// The pairs {i, j}, i < j, of the K-nearest-neighbour graph of `descriptors` (Euclidean
/// distance; i and j are joined when either is among the other's `k` nearest, ties to the
/// lower shape number), plus the edges of the minimum spanning tree of all descriptor
/// distances, so that the graph is connected and every pair has a path. Increasing order.
///
/// # Complexity
/// O(n² · (d + log n)) for n descriptors of d values.
pub fn neighbor_graph(descriptors: &[Vec<f64>], k: usize) -> Vec<(usize, usize)> {
    let n = descriptors.len();
    let distance = |a: usize, b: usize| -> f64 {
        descriptors[a]
            .iter()
            .zip(&descriptors[b])
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    };
    let mut joined = vec![false; n * n];
    let mut join = |a: usize, b: usize| {
        joined[a.min(b) * n + a.max(b)] = true;
    };
    for i in 0..n {
        let mut others: Vec<(f64, usize)> = (0..n)
            .filter(|&j| j != i)
            .map(|j| (distance(i, j), j))
            .collect();
        others.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(_, j) in others.iter().take(k) {
            join(i, j);
        }
    }
    // Prim's algorithm on the complete graph of descriptor distances.
    let mut in_tree = vec![false; n];
    let mut best = vec![(f64::INFINITY, 0usize); n];
    if n > 0 {
        best[0].0 = 0.0;
    }
    for _ in 0..n {
        let u = (0..n)
            .filter(|&v| !in_tree[v])
            .min_by(|&a, &b| best[a].0.total_cmp(&best[b].0).then(a.cmp(&b)))
            .expect("a vertex is left");
        in_tree[u] = true;
        if u != best[u].1 {
            join(u, best[u].1);
        }
        for v in (0..n).filter(|&v| !in_tree[v]) {
            let d = distance(u, v);
            if d < best[v].0 {
                best[v] = (d, u);
            }
        }
    }
    (0..n * n)
        .filter(|&e| joined[e])
        .map(|e| (e / n, e % n))
        .collect()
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
        let d: Vec<Vec<f64>> = [0.0, 0.1, 0.25, 10.0, 10.2, 10.3]
            .iter()
            .map(|&x| vec![x])
            .collect();
        let edges = neighbor_graph(&d, 1);
        assert_eq!(edges, vec![(0, 1), (1, 2), (2, 3), (3, 4), (4, 5)]);
        // k ≥ n − 1 gives every pair.
        assert_eq!(neighbor_graph(&d, 5).len(), 15);
    }
}
