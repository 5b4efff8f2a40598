//! The structure of a collection read from its maps: the graph of the most-used original maps
//! (the paper's Fig. 7c) and a seriation of the shapes (`order.csv`), which for a morph
//! sequence recovers the frame order.
//!
//! # Why the order is not read off the usage counts alone
//!
//! The paper (section 5.3) recovers the elephant-to-horse morph's order from usage because
//! its initial maps degrade with frame distance: the LP makes maps between remote frames
//! expensive, so the final maps between them are composed through neighbouring frames and the
//! most-used maps form the chain of frames. Curvature DTW on 2D outlines is better behaved:
//! on `data/morph` and on morphs between MPEG-7 outlines, maps between remote frames are about
//! as good as between neighbours, the LP's costs are small and nearly flat, and the shortest
//! paths settle on a tree through a few hub frames. Measured on `data/morph` and on 71 linear
//! morphs between MPEG-7 outlines of different classes (12–20 frames; the `survey` of
//! `tests/morph_order.rs`), the maximum spanning tree of the usage graph — this module's
//! earlier `order.csv` — never was a chain (every tree had a shape of degree 3 or more,
//! `data/morph`'s one of degree 7), only about half of its edges joined neighbouring frames, and
//! it recovered none of the 72 orders. In a prototype on the first 28 morphs, spectral
//! seriation of the usage counts, of the first LP's costs c_e or of each edge's mean cycle error
//! recovered none either.
//!
//! What does grow steadily with frame distance is how much each *original* map has to distort
//! to match its two shapes. [`map_distances`] measures that for every map, and [`seriate`]
//! orders the shapes by spectral seriation of those distances (the Fiedler vector of a
//! similarity Laplacian, refined by local search). `data/morph` comes back in frame order at
//! 32 to 256 points; of the 71 MPEG-7 morphs, 62 at 64 points, 69 at 96 (the other two with
//! one adjacent pair near an end swapped) and all 71 at 128 and 256. In the paper's regime the same measure sees what usage relies on: a bad map between
//! remote frames misaligns features, so its distortion is large too. Usage stays in the
//! output as the paper's Fig. 7c (`usage.csv`, `usage.dot`, `plots/usage_graph.png`).

use crate::curvature::{curvature, DEFAULT_SMOOTHING};
use crate::{MapCollection, PairTable, Shape};
use nalgebra::{DMatrix, Point2, SymmetricEigen};
use petgraph::dot::{Config, Dot};
use petgraph::graph::UnGraph;
use rayon::prelude::*;

/// The shapes' points centred on their mean and scaled to unit norm, as complex numbers
/// (re, im); `None` for a shape whose points all coincide.
fn normalised(points: &[Point2<f64>]) -> Option<Vec<(f64, f64)>> {
    let n = points.len().max(1) as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x / n, y + p.y / n));
    let centred: Vec<(f64, f64)> = points.iter().map(|p| (p.x - mx, p.y - my)).collect();
    let norm = centred
        .iter()
        .map(|(x, y)| x * x + y * y)
        .sum::<f64>()
        .sqrt();
    (norm > 0.0 && norm.is_finite())
        .then(|| centred.iter().map(|(x, y)| (x / norm, y / norm)).collect())
}

/// The full Procrustes distance between `a` (normalised) and the points `b[image[p]]`:
/// √(1 − ρ²) where ρ is the largest correlation over similarity transforms, mirror images
/// included (orientation-reversing maps of `--reflections` pair a shape with a mirror image).
/// 0 when the map matches the two point sets up to a similarity transform, 1 at most.
fn procrustes(a: &[(f64, f64)], b: &[Point2<f64>], image: &[u32]) -> Option<f64> {
    let matched: Vec<Point2<f64>> = image.iter().map(|&q| b[q as usize]).collect();
    let w = normalised(&matched)?;
    // Σ conj(a) w (rotations) and Σ a w (rotations after a reflection).
    let (mut re, mut im, mut re_m, mut im_m) = (0.0, 0.0, 0.0, 0.0);
    for (&(ax, ay), &(wx, wy)) in a.iter().zip(&w) {
        re += ax * wx + ay * wy;
        im += ax * wy - ay * wx;
        re_m += ax * wx - ay * wy;
        im_m += ax * wy + ay * wx;
    }
    let rho2 = (re * re + im * im).max(re_m * re_m + im_m * im_m);
    Some((1.0 - rho2).max(0.0).sqrt())
}

/// The median of the finite values of `values`, or `None` when there are none.
fn median(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    (!finite.is_empty()).then(|| finite[finite.len() / 2])
}

/// Each shape's curvature and normalised points, computed once, to score maps by how far
/// they carry points to other curvatures and to another shape ([`map_distances`]).
struct Misfits<'a> {
    points: &'a [&'a [Point2<f64>]],
    maps: &'a MapCollection,
    kappa: Vec<Vec<f64>>,
    centred: Vec<Option<Vec<(f64, f64)>>>,
}

impl<'a> Misfits<'a> {
    fn new(points: &'a [&'a [Point2<f64>]], maps: &'a MapCollection) -> Self {
        let kappa = points
            .iter()
            .map(|p| {
                curvature(
                    &Shape {
                        points: p.to_vec(),
                        perimeter: 0.0,
                    },
                    DEFAULT_SMOOTHING,
                )
            })
            .collect();
        let centred = points.iter().map(|p| normalised(p)).collect();
        Misfits {
            points,
            maps,
            kappa,
            centred,
        }
    }

    /// m_ij's mean curvature misfit and its shape misfit after the best similarity; `None`
    /// without a map, for an empty one, or when a shape degenerates.
    fn score(&self, i: usize, j: usize) -> Option<(f64, f64)> {
        let image = self.maps.get(i, j)?.image();
        if image.is_empty() {
            return None;
        }
        let misfit = image
            .iter()
            .zip(&self.kappa[i])
            .map(|(&q, k)| (k - self.kappa[j][q as usize]).abs())
            .sum::<f64>()
            / image.len() as f64;
        let shape = procrustes(self.centred[i].as_ref()?, self.points[j], image)?;
        Some((misfit, shape))
    }
}

/// How far apart the shapes are as their maps see them: `d[(i, j)]`, symmetric, 0 on the
/// diagonal, from the maps m_ij and m_ji of `maps` (use the original maps: see the module
/// docs).
///
/// Each map is scored twice, both scores scale-free:
/// * its curvature misfit: the mean over the points p of shape i of |κ_i(p) − κ_j(m_ij(p))|,
///   κ the scale-free curvature of [`curvature()`] at the default smoothing (1% of the
///   perimeter; fixed, so that `run` and `improve` on the same maps agree) — what cyclic DTW
///   minimises, so for DTW maps about their `dtw_cost`, but defined for maps from anywhere;
/// * its shape misfit: the full Procrustes distance between shape i's points and the points of
///   shape j they map to (mirror images allowed), which grows with how much the outlines
///   differ once the map has put their parts in correspondence.
///
/// Each score is averaged over m_ij and m_ji and divided by its median over all pairs, and
/// `d` is the sum of the two. Either alone orders most morphs; together they agree with the
/// frame order where each alone slips (in a prototype on the 71 MPEG-7 morphs of the module
/// docs at 96 points, the Fiedler order of curvature alone recovered 51, of Procrustes alone
/// 61, of the sum 68, and 69 after the local search). A pair without maps, or whose shapes
/// degenerate to a point, gets an infinite distance.
///
/// # Panics
/// When `points.len()` is not `maps.shape_count()`, or a map's images are not points of its
/// target.
///
/// # Complexity
/// O(n² N) for n shapes of N points.
pub fn map_distances(points: &[&[Point2<f64>]], maps: &MapCollection) -> DMatrix<f64> {
    let n = points.len();
    assert_eq!(n, maps.shape_count(), "one point list per shape");
    let misfits = Misfits::new(points, maps);
    let score = |i: usize, j: usize| misfits.score(i, j);
    let mut curv = DMatrix::from_element(n, n, f64::INFINITY);
    let mut shape = DMatrix::from_element(n, n, f64::INFINITY);
    for i in 0..n {
        curv[(i, i)] = 0.0;
        shape[(i, i)] = 0.0;
        for j in i + 1..n {
            if let (Some(a), Some(b)) = (score(i, j), score(j, i)) {
                let (c, s) = (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
                curv[(i, j)] = c;
                curv[(j, i)] = c;
                shape[(i, j)] = s;
                shape[(j, i)] = s;
            }
        }
    }
    let scale = |m: &DMatrix<f64>| {
        let mut off: Vec<f64> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .map(|(i, j)| m[(i, j)])
            .collect();
        match median(&mut off) {
            Some(v) if v > 0.0 => 1.0 / v,
            // All (or most) maps are perfect: the score carries no order; let the other decide.
            _ => 0.0,
        }
    };
    let (a, b) = (scale(&curv), scale(&shape));
    DMatrix::from_fn(n, n, |i, j| {
        let (c, s) = (curv[(i, j)], shape[(i, j)]);
        if c.is_finite() && s.is_finite() {
            a * c + b * s
        } else {
            f64::INFINITY
        }
    })
}

/// The 2-SUM objective Σ_ij s_ij (pos_i − pos_j)² of `order` (positions in `order`).
fn two_sum(similarity: &DMatrix<f64>, order: &[usize]) -> f64 {
    let mut total = 0.0;
    for (p, &a) in order.iter().enumerate() {
        for (q, &b) in order.iter().enumerate().skip(p + 1) {
            let gap = (q - p) as f64;
            total += similarity[(a, b)] * gap * gap;
        }
    }
    total
}

/// Most shapes for which [`seriate`] refines the spectral order by local search: each move
/// costs O(n³), and a collection that is no sequence (hundreds of mixed shapes) can take many
/// moves; beyond this the Fiedler order is kept as it is.
pub const REFINE_MAX_SHAPES: usize = 300;

/// Local search on the 2-SUM objective: repeatedly reverses the segment of `order` whose
/// reversal lowers it most (by more than a relative 1e-12), until none does.
///
/// Reversing [a, b) moves position p to c − p (c = a + b − 1) and keeps the distances within
/// the segment, so it changes the objective by Σ_{p ∈ [a,b)} (c − 2p) Σ_{q ∉ [a,b)} s_pq (c − 2q).
/// With per-position prefix sums of s_pq and of s_pq · q, each inner sum is O(1), a candidate
/// O(b − a), and a move O(n³) (1,300 shapes: a second or two).
fn refine(similarity: &DMatrix<f64>, order: &mut [usize]) {
    let n = order.len();
    let tolerance = 1e-12 * two_sum(similarity, order).max(f64::MIN_POSITIVE);
    let width = n + 1;
    // sums[p][q] = Σ_{q' < q} s(p, q'), weighted[p][q] the same with weight q', by position.
    let mut sums = vec![0.0; n * width];
    let mut weighted = vec![0.0; n * width];
    // Each accepted move lowers the objective, so the loop ends; the cap is a safeguard.
    for _ in 0..n * n {
        for p in 0..n {
            let (row, row_weighted) = (&mut sums[p * width..], &mut weighted[p * width..]);
            for q in 0..n {
                let s = similarity[(order[p], order[q])];
                row[q + 1] = row[q] + s;
                row_weighted[q + 1] = row_weighted[q] + s * q as f64;
            }
        }
        let mut best = (-tolerance, 0, 0);
        for a in 0..n {
            for b in a + 2..=n {
                let c = (a + b - 1) as f64;
                let mut delta = 0.0;
                for p in a..b {
                    let (row, row_weighted) = (&sums[p * width..], &weighted[p * width..]);
                    let outside = row[a] + row[n] - row[b];
                    let outside_weighted = row_weighted[a] + row_weighted[n] - row_weighted[b];
                    delta += (c - 2.0 * p as f64) * (c * outside - 2.0 * outside_weighted);
                }
                if delta < best.0 {
                    best = (delta, a, b);
                }
            }
        }
        if best.2 == 0 {
            break;
        }
        order[best.1..best.2].reverse();
    }
}

/// The shapes in seriated order from a symmetric distance matrix such as
/// [`map_distances`]'s: spectral seriation, then local search.
///
/// 1. Similarities s_ij = exp(−(d_ij/σ)²), σ the lower quartile of the finite off-diagonal
///    distances, so each shape is tied mostly to its few nearest (in the prototype of
///    [`map_distances`], σ at the 15th, 25th and 35th percentiles recovered 67, 69 and 69 of
///    71 morphs; wider kernels let remote frames pull the ends inward), 0 for an infinite
///    distance.
/// 2. The Fiedler vector of the Laplacian diag(Σ_j s_ij) − S (the eigenvector of its second
///    smallest eigenvalue) orders the shapes: it is the continuous relaxation of the 2-SUM
///    problem, minimise Σ_ij s_ij (pos_i − pos_j)², which puts similar shapes close. Unlike a
///    spanning tree's longest path it uses every pair, so one misleading pair cannot cut the
///    sequence.
/// 3. Segment reversals that lower the 2-SUM objective are applied, best first, until none
///    does (fixes an end pair the relaxation leaves swapped); up to [`REFINE_MAX_SHAPES`]
///    shapes.
/// 4. The order is read from the end with the lower shape index, so a morph comes back in
///    frame order or reversed, and the answer does not depend on the eigenvector's sign.
///
/// Deterministic: the same matrix gives the same order (the eigen decomposition and the
/// search run in a fixed order; equal Fiedler entries are ordered by shape index). Fewer than
/// three shapes, or no finite positive distance, give the shapes in index order.
///
/// # Panics
/// When `distances` is not square.
///
/// # Complexity
/// O(n³) for the eigen decomposition plus O(n³) per local-search move (a few moves on a
/// sequence; 20 shapes take well under a millisecond), the search only up to
/// [`REFINE_MAX_SHAPES`] shapes.
pub fn seriate(distances: &DMatrix<f64>) -> Vec<usize> {
    let n = distances.nrows();
    assert_eq!(n, distances.ncols(), "a square distance matrix");
    let identity: Vec<usize> = (0..n).collect();
    if n < 3 {
        return identity;
    }
    let sym = |i: usize, j: usize| 0.5 * (distances[(i, j)] + distances[(j, i)]);
    let mut off: Vec<f64> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .map(|(i, j)| sym(i, j))
        .filter(|d| d.is_finite())
        .collect();
    off.sort_by(f64::total_cmp);
    let Some(&largest) = off.last() else {
        return identity;
    };
    if largest <= 0.0 {
        return identity;
    }
    let mut sigma = off[(off.len() - 1) / 4];
    if sigma <= 0.0 {
        sigma = largest;
    }
    let similarity = DMatrix::from_fn(n, n, |i, j| {
        let d = sym(i, j);
        if i == j || !d.is_finite() {
            0.0
        } else {
            (-(d / sigma).powi(2)).exp()
        }
    });
    let laplacian = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            similarity.row(i).sum()
        } else {
            -similarity[(i, j)]
        }
    });
    let eigen = SymmetricEigen::new(laplacian);
    let mut by_value: Vec<usize> = (0..n).collect();
    by_value.sort_by(|&a, &b| {
        eigen.eigenvalues[a]
            .total_cmp(&eigen.eigenvalues[b])
            .then(a.cmp(&b))
    });
    let fiedler = eigen.eigenvectors.column(by_value[1]);
    let mut order = identity;
    order.sort_by(|&a, &b| fiedler[a].total_cmp(&fiedler[b]).then(a.cmp(&b)));
    if order[0] > order[n - 1] {
        order.reverse();
    }
    if n <= REFINE_MAX_SHAPES {
        refine(&similarity, &mut order);
    }
    if order[0] > order[n - 1] {
        order.reverse();
    }
    order
}

/// Most shapes whose order is found from the dense n × n matrices ([`map_distances`],
/// [`seriate`]): their full eigendecomposition takes O(n³) time and n² memory (1,300 shapes:
/// seconds and 40 MB; 10,400: hours and 2.6 GB). Past it, [`sparse_order`] finds the same
/// Fiedler vector on the map graph's own pairs by Lanczos iteration.
pub const DENSE_ORDER_MAX_SHAPES: usize = 1500;

/// The order of `order.csv`: [`seriate`] of [`map_distances`] on the original maps `initial`
/// between shapes with points `points` (one list per shape, in shape order), or past
/// [`DENSE_ORDER_MAX_SHAPES`] shapes [`sparse_order`].
pub fn collection_order(points: &[&[Point2<f64>]], initial: &MapCollection) -> Vec<usize> {
    if points.len() > DENSE_ORDER_MAX_SHAPES {
        return sparse_order(points, initial);
    }
    seriate(&map_distances(points, initial))
}

/// The seriation of [`seriate`] on the pairs of `maps` alone: the same distances as
/// [`map_distances`] (pairs without maps are infinitely far, so their similarity is 0), the
/// same σ and similarities, and the Fiedler vector of the sparse Laplacian by Lanczos
/// iteration ([`fiedler_vector`]) instead of a dense eigendecomposition; no local search (it
/// runs only up to [`REFINE_MAX_SHAPES`] shapes). The order agrees with [`seriate`]'s up to
/// the eigensolver's round-off and convergence: equal where the second eigenvalue is well
/// separated.
///
/// # Panics
/// As [`map_distances`].
///
/// # Complexity
/// O(E · N) for the distances of E maps, then O(restarts · (m · E + m² · n)) for Lanczos with
/// m = [`LANCZOS_STEPS`] vectors: memory O(E + m · n), never n².
pub fn sparse_order(points: &[&[Point2<f64>]], maps: &MapCollection) -> Vec<usize> {
    let n = points.len();
    assert_eq!(n, maps.shape_count(), "one point list per shape");
    let identity: Vec<usize> = (0..n).collect();
    if n < 3 {
        return identity;
    }
    let pairs: Vec<(usize, usize)> = maps.pairs().filter(|&(i, j)| i < j).collect();
    let scored: Vec<(usize, usize, f64, f64)> = pair_scores(points, maps, &pairs);
    let scale = |pick: fn(&(usize, usize, f64, f64)) -> f64| {
        let mut values: Vec<f64> = scored.iter().map(pick).collect();
        match median(&mut values) {
            Some(v) if v > 0.0 => 1.0 / v,
            _ => 0.0,
        }
    };
    let (a, b) = (scale(|t| t.2), scale(|t| t.3));
    let distances: Vec<(usize, usize, f64)> = scored
        .iter()
        .map(|&(i, j, c, s)| (i, j, a * c + b * s))
        .filter(|t| t.2.is_finite())
        .collect();
    let mut off: Vec<f64> = distances.iter().map(|t| t.2).collect();
    off.sort_by(f64::total_cmp);
    let Some(&largest) = off.last() else {
        return identity;
    };
    if largest <= 0.0 {
        return identity;
    }
    let mut sigma = off[(off.len() - 1) / 4];
    if sigma <= 0.0 {
        sigma = largest;
    }
    let mut adjacency: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
    for &(i, j, d) in &distances {
        let w = (-(d / sigma).powi(2)).exp();
        adjacency[i].push((j as u32, w));
        adjacency[j].push((i as u32, w));
    }
    let fiedler = fiedler_vector(&adjacency);
    let mut order = identity;
    order.sort_by(|&a, &b| fiedler[a].total_cmp(&fiedler[b]).then(a.cmp(&b)));
    if order[0] > order[n - 1] {
        order.reverse();
    }
    order
}

/// Lanczos vectors per restart of [`fiedler_vector`].
pub const LANCZOS_STEPS: usize = 80;
/// Most restarts of [`fiedler_vector`].
const LANCZOS_RESTARTS: usize = 40;

/// The eigenvector of the second smallest eigenvalue of the Laplacian D − W of the symmetric
/// weighted graph `adjacency` (each edge listed from both ends): the largest eigenvector,
/// orthogonal to the constant vector, of c·I − (D − W) with c twice the largest degree (so
/// the shifted matrix is positive semidefinite, Gershgorin), found by Lanczos iteration with
/// full reorthogonalisation, restarted from the last Ritz vector until its residual is below
/// 1e-10 · c or after [`LANCZOS_RESTARTS`] restarts. Deterministic: a fixed start vector and a
/// sequential order of operations.
fn fiedler_vector(adjacency: &[Vec<(u32, f64)>]) -> Vec<f64> {
    let n = adjacency.len();
    let degree: Vec<f64> = adjacency
        .iter()
        .map(|row| row.iter().map(|&(_, w)| w).sum())
        .collect();
    let shift = 2.0 * degree.iter().copied().fold(0.0, f64::max) + f64::MIN_POSITIVE;
    let apply = |x: &[f64], out: &mut [f64]| {
        for (i, row) in adjacency.iter().enumerate() {
            let neighbours: f64 = row.iter().map(|&(j, w)| w * x[j as usize]).sum();
            out[i] = (shift - degree[i]) * x[i] + neighbours;
        }
    };
    let constant = 1.0 / (n as f64).sqrt();
    // Project out the constant vector (the Laplacian's null space), twice for round-off.
    let deflate = |x: &mut [f64]| {
        for _ in 0..2 {
            let along = x.iter().sum::<f64>() * constant;
            x.iter_mut().for_each(|v| *v -= along * constant);
        }
    };
    let normalise = |x: &mut [f64]| -> f64 {
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm > 0.0 {
            x.iter_mut().for_each(|v| *v /= norm);
        }
        norm
    };
    // A fixed pseudo-random start (splitmix64), so no eigenvector is missed by symmetry.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut x: Vec<f64> = (0..n)
        .map(|_| {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (z ^ (z >> 31)) as f64 / u64::MAX as f64 - 0.5
        })
        .collect();
    let steps = LANCZOS_STEPS.min(n - 1);
    let mut w = vec![0.0; n];
    for _ in 0..LANCZOS_RESTARTS {
        deflate(&mut x);
        if normalise(&mut x) == 0.0 {
            break;
        }
        let mut basis: Vec<Vec<f64>> = vec![x.clone()];
        let (mut alpha, mut beta) = (Vec::new(), Vec::new());
        for k in 0..steps {
            apply(&basis[k], &mut w);
            deflate(&mut w);
            // Full reorthogonalisation, twice ("twice is enough").
            for pass in 0..2 {
                for (t, v) in basis.iter().enumerate() {
                    let dot: f64 = w.iter().zip(v).map(|(a, b)| a * b).sum();
                    if pass == 0 && t == k {
                        alpha.push(dot);
                    }
                    w.iter_mut().zip(v).for_each(|(a, b)| *a -= dot * b);
                }
            }
            let norm = normalise(&mut w);
            if k + 1 == steps || norm <= 1e-12 * shift {
                beta.push(norm);
                break;
            }
            beta.push(norm);
            basis.push(w.clone());
        }
        let m = alpha.len();
        let t = DMatrix::from_fn(m, m, |i, j| {
            if i == j {
                alpha[i]
            } else if i + 1 == j {
                beta[i]
            } else if j + 1 == i {
                beta[j]
            } else {
                0.0
            }
        });
        let eigen = SymmetricEigen::new(t);
        let top = (0..m)
            .max_by(|&a, &b| {
                eigen.eigenvalues[a]
                    .total_cmp(&eigen.eigenvalues[b])
                    .then(b.cmp(&a))
            })
            .expect("at least one Lanczos step");
        let y = eigen.eigenvectors.column(top);
        x = vec![0.0; n];
        for (k, v) in basis.iter().enumerate() {
            x.iter_mut().zip(v).for_each(|(a, b)| *a += y[k] * b);
        }
        let residual = (beta[m - 1] * y[m - 1]).abs();
        if residual <= 1e-10 * shift {
            break;
        }
    }
    deflate(&mut x);
    normalise(&mut x);
    x
}

/// The curvature and shape misfits ([`map_distances`]) of each pair `(i, j)` of `pairs` whose
/// two maps exist and score: `(i, j, curvature, shape)`, each averaged over m_ij and m_ji.
fn pair_scores(
    points: &[&[Point2<f64>]],
    maps: &MapCollection,
    pairs: &[(usize, usize)],
) -> Vec<(usize, usize, f64, f64)> {
    let misfits = Misfits::new(points, maps);
    let score = |i: usize, j: usize| misfits.score(i, j);
    pairs
        .par_iter()
        .filter_map(|&(i, j)| {
            let (a, b) = (score(i, j)?, score(j, i)?);
            Some((i, j, 0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1)))
        })
        .collect()
}

/// The `keep` heaviest edges of the symmetric usage graph (weight uses(m_ij) + uses(m_ji)),
/// heaviest first, ties by shape order: `(i, j, weight)` with i < j; edges of weight 0 are left
/// out. These are the edges of [`usage_dot`] and of the drawing `plots/usage_graph.png`.
pub fn usage_edges(uses: &PairTable<usize>, keep: usize) -> Vec<(usize, usize, usize)> {
    let mut edges: Vec<(usize, usize, usize)> = uses
        .iter()
        .filter(|&((i, j), _)| i < j)
        .map(|((i, j), &w)| (i, j, w + uses.get(j, i).copied().unwrap_or(0)))
        .filter(|&(_, _, w)| w > 0)
        .collect();
    edges.sort_by(|a, b| b.2.cmp(&a.2).then((a.0, a.1).cmp(&(b.0, b.1))));
    edges.truncate(keep);
    edges
}

/// GraphViz DOT of the most-used original maps: the `keep` heaviest edges of the symmetric
/// usage graph ([`usage_edges`]), labelled with their use counts.
pub fn usage_dot(names: &[String], uses: &PairTable<usize>, keep: usize) -> String {
    let mut graph = UnGraph::<&str, usize>::new_undirected();
    let nodes: Vec<_> = names
        .iter()
        .map(|name| graph.add_node(name.as_str()))
        .collect();
    for (i, j, w) in usage_edges(uses, keep) {
        graph.add_edge(nodes[i], nodes[j], w);
    }
    format!("{}", Dot::with_config(&graph, &[Config::GraphContentOnly]))
        .lines()
        .fold(String::from("graph usage {\n"), |acc, l| acc + l + "\n")
        + "}\n"
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ContourMap;

    /// Distances of points along a line at positions `perm[k] = k` … relabelled: shape
    /// `perm[k]` sits at k, with a little deterministic noise.
    fn line_distances(perm: &[usize]) -> DMatrix<f64> {
        let n = perm.len();
        let mut at = vec![0.0; n];
        for (k, &s) in perm.iter().enumerate() {
            at[s] = k as f64;
        }
        DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                0.0
            } else {
                let noise = 0.1 * (((i + j) * 7 % 5) as f64 / 5.0);
                (at[i] - at[j]).abs() + noise
            }
        })
    }

    fn is_order(order: &[usize], perm: &[usize]) -> bool {
        let reversed: Vec<usize> = perm.iter().rev().copied().collect();
        order == perm || order == reversed
    }

    #[test]
    fn a_line_of_shapes_is_put_back_in_order() {
        let perm = [3, 0, 5, 1, 4, 2, 6];
        let order = seriate(&line_distances(&perm));
        assert!(is_order(&order, &perm), "{order:?}");
        // Read from the end with the lower shape index.
        assert_eq!(order[0], 3);
    }

    #[test]
    fn saturated_distances_far_along_the_line_do_not_matter() {
        // Only near neighbours are told apart: every pair three or more apart is at the same
        // (large) distance, as when maps between remote frames are all equally poor.
        let perm = [7, 2, 9, 0, 4, 1, 8, 3, 6, 5];
        let d = line_distances(&perm).map(|v| v.min(2.5));
        let order = seriate(&d);
        assert!(is_order(&order, &perm), "{order:?}");
    }

    #[test]
    fn local_search_repairs_a_swapped_pair() {
        let s = DMatrix::from_fn(6, 6, |i, j| {
            if i == j {
                0.0
            } else {
                (-((i as f64 - j as f64).abs())).exp()
            }
        });
        let mut order = vec![1, 0, 2, 3, 4, 5];
        refine(&s, &mut order);
        assert!(is_order(&order, &[0, 1, 2, 3, 4, 5]), "{order:?}");
        assert!(two_sum(&s, &order) < two_sum(&s, &[1, 0, 2, 3, 4, 5]));
    }

    #[test]
    fn uninformative_distances_keep_index_order() {
        assert_eq!(seriate(&DMatrix::zeros(4, 4)), vec![0, 1, 2, 3]);
        assert_eq!(seriate(&DMatrix::from_element(2, 2, 1.0)), vec![0, 1]);
        assert_eq!(
            seriate(&DMatrix::from_element(3, 3, f64::INFINITY)),
            vec![0, 1, 2]
        );
    }

    /// A regular polygon with `n` vertices, stretched by `s` along x.
    fn ellipse(n: usize, s: f64) -> Vec<Point2<f64>> {
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(s * t.cos(), t.sin())
            })
            .collect()
    }

    #[test]
    fn map_distances_grow_with_shape_difference_and_ignore_pose() {
        let n = 32;
        let shapes: Vec<Vec<Point2<f64>>> =
            [1.0, 1.5, 2.5].iter().map(|&s| ellipse(n, s)).collect();
        // Shape 3: shape 0 rotated, scaled and moved, its points renumbered from point 5.
        let moved: Vec<Point2<f64>> = (0..n)
            .map(|k| {
                let p = shapes[0][(k + 5) % n];
                Point2::new(3.0 * p.y + 10.0, -3.0 * p.x - 4.0)
            })
            .collect();
        let mut all = shapes.clone();
        all.push(moved);
        // Point k of a shape sits at angle k (shifted by 5 for shape 3).
        let shift = |s: usize| if s == 3 { 5 } else { 0 };
        let collection = |skip: Option<(usize, usize)>| {
            let mut maps = MapCollection::new(vec![n; 4]);
            for i in 0..4 {
                for j in (0..4).filter(|&j| j != i) {
                    if skip == Some((i, j)) {
                        continue;
                    }
                    let image = (0..n)
                        .map(|k| ((k + shift(i) + n - shift(j)) % n) as u32)
                        .collect();
                    maps.insert(i, j, ContourMap::new(image)).unwrap();
                }
            }
            maps
        };
        let refs: Vec<&[Point2<f64>]> = all.iter().map(|p| p.as_slice()).collect();
        let d = map_distances(&refs, &collection(None));
        assert!(d[(0, 3)].abs() < 1e-6, "{}", d[(0, 3)]);
        assert!(d[(0, 1)] < d[(0, 2)], "{d}");
        assert!(d[(1, 2)] < d[(0, 2)], "{d}");
        assert_eq!(d, d.transpose());
        // A pair without maps is infinitely far.
        let d = map_distances(&refs, &collection(Some((2, 1))));
        assert!(d[(1, 2)].is_infinite() && d[(2, 1)].is_infinite());
        assert!(d[(0, 1)].is_finite());
    }

    #[test]
    fn the_sparse_fiedler_vector_orders_a_path() {
        // A path graph 0 – 1 – … – 49 with unit weights, its shapes renumbered: the Fiedler
        // vector is cos(π (k + ½) / n) along the path, monotone, so the order is the path.
        let n = 50;
        let perm: Vec<usize> = (0..n).map(|k| (k * 17 + 3) % n).collect();
        let mut adjacency: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        for k in 0..n - 1 {
            let (a, b) = (perm[k], perm[k + 1]);
            adjacency[a].push((b as u32, 1.0));
            adjacency[b].push((a as u32, 1.0));
        }
        let x = fiedler_vector(&adjacency);
        let along: Vec<f64> = perm.iter().map(|&s| x[s]).collect();
        let sign = along[0].signum();
        for (k, &value) in along.iter().enumerate() {
            let expected = (std::f64::consts::PI * (k as f64 + 0.5) / n as f64).cos();
            let scale = (2.0 / n as f64).sqrt();
            assert!((sign * value - scale * expected).abs() < 1e-6, "{k}");
        }
    }

    #[test]
    fn dot_lists_the_heaviest_edges() {
        let names: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let flat = [0, 3, 0, 2, 0, 1, 0, 1, 0];
        let uses = PairTable::complete(3, |i, j| flat[i * 3 + j]);
        let dot = usage_dot(&names, &uses, 1);
        assert!(dot.starts_with("graph usage {"), "{dot}");
        assert!(dot.contains("0 -- 1 [ label = \"5\" ]"), "{dot}");
        assert!(!dot.contains("1 -- 2"), "{dot}");
        assert_eq!(usage_edges(&uses, 5), vec![(0, 1, 5), (1, 2, 2)]);
    }
}
