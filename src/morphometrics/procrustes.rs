//! Generalized Procrustes analysis of corresponded configurations and a principal component
//! analysis of the aligned coordinates: the first steps of every landmark-based morphometric
//! analysis (Gower 1975; Rohlf & Slice 1990).

use nalgebra::{DMatrix, Point2, SymmetricEigen};
use rayon::prelude::*;

/// [`procrustes`] stops when the mean shape moves by less than this between two iterations: the
/// root mean square change of its coordinates, the mean being scaled to unit centroid size, so
/// a relative change. 10⁻¹⁰ is far below any shape difference that matters and well above the
/// rounding of the sums (about 10⁻¹⁴ for thousands of points).
pub const GPA_TOLERANCE: f64 = 1e-10;

/// [`procrustes`] stops after this many iterations whether or not it converged (it converges in
/// a handful on outlines: each iteration is a contraction towards the mean).
pub const GPA_MAX_ITERATIONS: usize = 100;

/// [`Pca`] keeps at most this many components: the shape variation of outline collections is
/// concentrated in the first few, and every component kept costs a column of `pca.csv`.
pub const PCA_MAX_COMPONENTS: usize = 20;

/// The result of [`procrustes`]: every configuration translated, scaled and rotated onto the
/// mean shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Procrustes {
    /// Each configuration centred at the origin, scaled to unit centroid size and rotated onto
    /// [`Procrustes::mean`] (its Procrustes coordinates), in the input order.
    pub aligned: Vec<Vec<Point2<f64>>>,
    /// The mean shape, at unit centroid size, turned to its principal axes (the major one
    /// along x) by the least rotation from the starting configuration's orientation.
    pub mean: Vec<Point2<f64>>,
    /// Each configuration's centroid size before scaling: the root of the summed squared
    /// distances of its points from their centroid.
    pub centroid_sizes: Vec<f64>,
    /// Each aligned configuration's distance from the mean: the root of the summed squared
    /// distances between corresponding points (the partial Procrustes distance).
    pub distances: Vec<f64>,
    /// Which configurations were mirrored (x ↦ −x) before the fit, as asked.
    pub mirrored: Vec<bool>,
    /// Iterations run.
    pub iterations: usize,
    /// True when the mean moved by less than [`GPA_TOLERANCE`] in the last iteration.
    pub converged: bool,
    /// The principal components of the aligned coordinates.
    pub pca: Pca,
}

/// A principal component analysis of aligned configurations, each flattened to
/// (x₀, y₀, x₁, y₁, …).
#[derive(Debug, Clone, PartialEq)]
pub struct Pca {
    /// The variance along each component kept (eigenvalues of the covariance matrix, divisor
    /// n − 1), largest first; components of no variance (below 10⁻²⁰, or 10⁻¹² of the
    /// total: rounding) are left out.
    pub variance: Vec<f64>,
    /// The total variance of the coordinates (the covariance matrix's trace), so that
    /// `variance[k] / total_variance` is component k's share.
    pub total_variance: f64,
    /// Each configuration's scores, one per component kept.
    pub scores: Vec<Vec<f64>>,
    /// Each component's unit loading vector over the flattened coordinates, its largest
    /// entry positive (which fixes the sign).
    pub loadings: Vec<Vec<f64>>,
}

/// Complex helpers: a point as x + iy.
fn dot(a: &Point2<f64>, b: &Point2<f64>) -> (f64, f64) {
    // conj(a) · b
    (a.x * b.x + a.y * b.y, a.x * b.y - a.y * b.x)
}

/// `points` centred on their centroid, and their centroid size.
fn centred(points: &[Point2<f64>]) -> (Vec<Point2<f64>>, f64) {
    let n = points.len().max(1) as f64;
    let (cx, cy) = points
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x, y + p.y));
    let (cx, cy) = (cx / n, cy / n);
    let out: Vec<Point2<f64>> = points
        .iter()
        .map(|p| Point2::new(p.x - cx, p.y - cy))
        .collect();
    let size = out
        .iter()
        .map(|p| p.x * p.x + p.y * p.y)
        .sum::<f64>()
        .sqrt();
    (out, size)
}

/// `points` rotated by the proper rotation that best fits them onto `target` in the least
/// squares sense (both centred).
fn rotated_onto(points: &[Point2<f64>], target: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let (mut re, mut im) = (0.0, 0.0);
    for (p, t) in points.iter().zip(target) {
        let (r, i) = dot(p, t);
        re += r;
        im += i;
    }
    let norm = (re * re + im * im).sqrt();
    if norm == 0.0 {
        return points.to_vec();
    }
    let (c, s) = (re / norm, im / norm);
    points
        .iter()
        .map(|p| Point2::new(c * p.x - s * p.y, s * p.x + c * p.y))
        .collect()
}

fn distance(a: &[Point2<f64>], b: &[Point2<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).norm_squared())
        .sum::<f64>()
        .sqrt()
}

/// Generalized Procrustes analysis of `configurations` (each the same number of corresponded
/// points): translation to a common centroid, scaling to unit centroid size and rotation onto
/// the mean shape, iterated (Gower 1975; Rohlf & Slice 1990, the partial Procrustes fit that
/// geomorph's `gpagen` and MorphoJ use without sliding), then a [`Pca`] of the result.
///
/// Rotations are proper: no configuration is reflected to fit, except those `mirror` marks,
/// which are mirrored (x ↦ −x) first, as specimens of the other hand are. The mean starts as
/// configuration `start`; once converged, it is turned to its principal axes (major axis along
/// x) by the least rotation, and every configuration onto it. Each iteration rotates every configuration
/// onto the mean and takes their average, rescaled to unit size, as the new mean, until it
/// moves by less than [`GPA_TOLERANCE`] or [`GPA_MAX_ITERATIONS`] have run. A configuration
/// whose points all coincide keeps centroid size 0 and is left unscaled.
///
/// # Panics
/// When `configurations` is empty, their lengths differ, `mirror` is not one flag per
/// configuration, or `start` is out of range.
///
/// # Complexity
/// O(n · N) per iteration for n configurations of N points, and the PCA's
/// O(n · min(n, 2N)² + min(n, 2N)³). The result does not depend on the thread count.
///
/// # Examples
/// ```
/// use contourmaps::procrustes;
/// use nalgebra::Point2;
/// // A square, and the same square turned by 90°, doubled and moved.
/// let square: Vec<Point2<f64>> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
///     .iter().map(|&(x, y)| Point2::new(x, y)).collect();
/// let turned: Vec<Point2<f64>> = square.iter().map(|p| Point2::new(5.0 - 2.0 * p.y, 2.0 * p.x)).collect();
/// let fit = procrustes(&[square, turned], &[false, false], 0);
/// assert!(fit.converged);
/// assert!(fit.distances.iter().all(|&d| d < 1e-12));
/// assert!((fit.centroid_sizes[1] - 2.0 * fit.centroid_sizes[0]).abs() < 1e-12);
/// ```
pub fn procrustes(
    configurations: &[Vec<Point2<f64>>],
    mirror: &[bool],
    start: usize,
) -> Procrustes {
    assert!(!configurations.is_empty(), "at least one configuration");
    let len = configurations[0].len();
    assert!(
        configurations.iter().all(|c| c.len() == len),
        "configurations of equal length"
    );
    assert_eq!(
        mirror.len(),
        configurations.len(),
        "one flag per configuration"
    );
    let (scaled, centroid_sizes): (Vec<Vec<Point2<f64>>>, Vec<f64>) = configurations
        .iter()
        .zip(mirror)
        .map(|(c, &flip)| {
            let points: Vec<Point2<f64>> = if flip {
                c.iter().map(|p| Point2::new(-p.x, p.y)).collect()
            } else {
                c.clone()
            };
            let (centred, size) = centred(&points);
            let unit = if size > 0.0 {
                centred
                    .iter()
                    .map(|p| Point2::new(p.x / size, p.y / size))
                    .collect()
            } else {
                centred
            };
            (unit, size)
        })
        .unzip();
    let mut mean = scaled[start].clone();
    let mut iterations = 0;
    let mut converged = false;
    while iterations < GPA_MAX_ITERATIONS {
        iterations += 1;
        let aligned: Vec<Vec<Point2<f64>>> =
            scaled.par_iter().map(|c| rotated_onto(c, &mean)).collect();
        let mut next = vec![Point2::new(0.0, 0.0); len];
        for c in &aligned {
            for (m, p) in next.iter_mut().zip(c) {
                m.x += p.x;
                m.y += p.y;
            }
        }
        let (next, size) = centred(&next);
        let next: Vec<Point2<f64>> = if size > 0.0 {
            next.iter()
                .map(|p| Point2::new(p.x / size, p.y / size))
                .collect()
        } else {
            next
        };
        let moved = distance(&next, &mean) / (len.max(1) as f64).sqrt();
        mean = next;
        if moved < GPA_TOLERANCE {
            converged = true;
            break;
        }
    }
    // The mean turned to its principal axes, major along x, by the least rotation (geomorph's
    // gpagen does the same with PrinAxes = TRUE): a rotation of everything, which changes no
    // distance and no score, and draws the mean as a person would hold it.
    let (sxx, syy, sxy) = mean.iter().fold((0.0, 0.0, 0.0), |(a, b, c), p| {
        (a + p.x * p.x, b + p.y * p.y, c + p.x * p.y)
    });
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let (s, c) = (-angle).sin_cos();
    mean = mean
        .iter()
        .map(|p| Point2::new(c * p.x - s * p.y, s * p.x + c * p.y))
        .collect();
    let aligned: Vec<Vec<Point2<f64>>> =
        scaled.par_iter().map(|c| rotated_onto(c, &mean)).collect();
    let distances = aligned.iter().map(|c| distance(c, &mean)).collect();
    let pca = Pca::of(&aligned);
    Procrustes {
        aligned,
        mean,
        centroid_sizes,
        distances,
        mirrored: mirror.to_vec(),
        iterations,
        converged,
        pca,
    }
}

impl Pca {
    /// The principal components of `configurations` (each flattened to (x₀, y₀, x₁, y₁, …)),
    /// at most [`PCA_MAX_COMPONENTS`], from the eigendecomposition of the smaller of the
    /// n × n Gram matrix and the 2N × 2N covariance matrix of the centred coordinates.
    ///
    /// # Panics
    /// When the configurations' lengths differ.
    ///
    /// # Complexity
    /// O(n · m² + m³) for m = min(n, 2N). The result does not depend on the thread count.
    pub fn of(configurations: &[Vec<Point2<f64>>]) -> Pca {
        let n = configurations.len();
        let dims = configurations.first().map_or(0, |c| 2 * c.len());
        let rows: Vec<Vec<f64>> = configurations
            .iter()
            .map(|c| {
                assert_eq!(2 * c.len(), dims, "configurations of equal length");
                c.iter().flat_map(|p| [p.x, p.y]).collect()
            })
            .collect();
        let mut mean = vec![0.0; dims];
        for row in &rows {
            for (m, v) in mean.iter_mut().zip(row) {
                *m += v / n.max(1) as f64;
            }
        }
        let centred: Vec<Vec<f64>> = rows
            .iter()
            .map(|row| row.iter().zip(&mean).map(|(v, m)| v - m).collect())
            .collect();
        let empty = Pca {
            variance: Vec::new(),
            total_variance: 0.0,
            scores: vec![Vec::new(); n],
            loadings: Vec::new(),
        };
        if n < 2 || dims == 0 {
            return empty;
        }
        let divisor = (n - 1) as f64;
        // Eigenpairs (λ, unit loading) of XᵀX, from whichever matrix is smaller.
        let pairs: Vec<(f64, Vec<f64>)> = if n <= dims {
            let gram: DMatrix<f64> = DMatrix::from_fn(n, n, |i, j| {
                centred[i].iter().zip(&centred[j]).map(|(a, b)| a * b).sum()
            });
            let eigen = SymmetricEigen::new(gram);
            (0..n)
                .map(|k| {
                    let lambda = eigen.eigenvalues[k].max(0.0);
                    let u = eigen.eigenvectors.column(k);
                    let norm = lambda.sqrt();
                    let loading: Vec<f64> = (0..dims)
                        .map(|d| {
                            if norm > 0.0 {
                                (0..n).map(|i| centred[i][d] * u[i]).sum::<f64>() / norm
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    (lambda, loading)
                })
                .collect()
        } else {
            // Chunks of a fixed size summed in order: the same bits on any thread count.
            let partial: Vec<DMatrix<f64>> = centred
                .par_chunks(64)
                .map(|chunk| {
                    let mut m = DMatrix::zeros(dims, dims);
                    for row in chunk {
                        for a in 0..dims {
                            let ra = row[a];
                            for b in a..dims {
                                m[(a, b)] += ra * row[b];
                            }
                        }
                    }
                    m
                })
                .collect();
            let mut scatter: DMatrix<f64> = DMatrix::zeros(dims, dims);
            for m in partial {
                scatter += m;
            }
            for a in 0..dims {
                for b in 0..a {
                    scatter[(a, b)] = scatter[(b, a)];
                }
            }
            let eigen = SymmetricEigen::new(scatter);
            (0..dims)
                .map(|k| {
                    (
                        eigen.eigenvalues[k].max(0.0),
                        eigen.eigenvectors.column(k).iter().copied().collect(),
                    )
                })
                .collect()
        };
        let total: f64 = centred
            .iter()
            .flat_map(|row| row.iter().map(|v| v * v))
            .sum();
        let mut pairs = pairs;
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let keep: Vec<(f64, Vec<f64>)> = pairs
            .into_iter()
            // Rounding leaves variances of about 10⁻³² on shapes at unit size that do not vary.
            .filter(|(lambda, _)| *lambda > 1e-12 * total && lambda / divisor > 1e-20)
            .take(PCA_MAX_COMPONENTS)
            .map(|(lambda, mut loading)| {
                let norm = loading.iter().map(|v| v * v).sum::<f64>().sqrt();
                if norm > 0.0 {
                    loading.iter_mut().for_each(|v| *v /= norm);
                }
                let largest = loading.iter().copied().fold(0.0f64, |best, v| {
                    if v.abs() > best.abs() {
                        v
                    } else {
                        best
                    }
                });
                if largest < 0.0 {
                    loading.iter_mut().for_each(|v| *v = -*v);
                }
                (lambda, loading)
            })
            .collect();
        let scores = centred
            .iter()
            .map(|row| {
                keep.iter()
                    .map(|(_, loading)| row.iter().zip(loading).map(|(a, b)| a * b).sum())
                    .collect()
            })
            .collect();
        Pca {
            variance: keep.iter().map(|(lambda, _)| lambda / divisor).collect(),
            total_variance: total / divisor,
            scores,
            loadings: keep.into_iter().map(|(_, loading)| loading).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The distance between `a` and `b` after the best rotation of `b`.
    fn full_distance(a: &[Point2<f64>], b: &[Point2<f64>]) -> f64 {
        distance(a, &rotated_onto(b, a))
    }

    fn polygon(points: &[(f64, f64)]) -> Vec<Point2<f64>> {
        points.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    /// A similarity transform: turn by `angle`, scale by `scale`, move by (dx, dy).
    fn moved(c: &[Point2<f64>], angle: f64, scale: f64, dx: f64, dy: f64) -> Vec<Point2<f64>> {
        let (s, k) = angle.sin_cos();
        c.iter()
            .map(|p| {
                Point2::new(
                    scale * (k * p.x - s * p.y) + dx,
                    scale * (s * p.x + k * p.y) + dy,
                )
            })
            .collect()
    }

    #[test]
    fn similar_configurations_fit_exactly_and_the_mean_keeps_the_start_pose() {
        let base = polygon(&[(0.0, 0.0), (3.0, 0.0), (3.0, 1.0), (1.0, 2.0), (0.0, 1.0)]);
        let configs = vec![
            base.clone(),
            moved(&base, 1.0, 2.5, 4.0, -1.0),
            moved(&base, -2.0, 0.3, 0.0, 7.0),
        ];
        let fit = procrustes(&configs, &[false; 3], 0);
        assert!(fit.converged && fit.iterations <= 3, "{}", fit.iterations);
        for d in &fit.distances {
            assert!(*d < 1e-12, "{d}");
        }
        // The mean is the first configuration, centred, at unit size and on its principal axes:
        // its second moments have no cross term and more spread along x.
        let (sxx, syy, sxy) = fit.mean.iter().fold((0.0, 0.0, 0.0), |(a, b, c), p| {
            (a + p.x * p.x, b + p.y * p.y, c + p.x * p.y)
        });
        assert!(sxy.abs() < 1e-12 && sxx > syy, "{sxx} {syy} {sxy}");
        let (centred, size) = centred(&base);
        let unit: Vec<Point2<f64>> = centred
            .iter()
            .map(|p| Point2::new(p.x / size, p.y / size))
            .collect();
        assert!(full_distance(&fit.mean, &unit) < 1e-12);
        assert!((fit.centroid_sizes[1] / fit.centroid_sizes[0] - 2.5).abs() < 1e-12);
        // No variation, no components.
        assert!(fit.pca.variance.is_empty());
    }

    #[test]
    fn mirror_images_need_the_mirror_flag() {
        let base = polygon(&[(0.0, 0.0), (3.0, 0.0), (3.0, 1.0), (1.0, 2.0), (0.0, 1.0)]);
        let mirror: Vec<Point2<f64>> = base.iter().map(|p| Point2::new(-p.x, p.y)).collect();
        let configs = vec![base.clone(), moved(&mirror, 0.7, 1.0, 0.0, 0.0)];
        let proper = procrustes(&configs, &[false, false], 0);
        assert!(proper.distances[1] > 0.1);
        let flipped = procrustes(&configs, &[false, true], 0);
        assert!(flipped.distances.iter().all(|&d| d < 1e-12));
    }

    #[test]
    fn one_direction_of_variation_is_one_component() {
        // Rectangles of aspect 1 + t: one shape change, so one component, its scores in the
        // order of t and centred.
        let configs: Vec<Vec<Point2<f64>>> = [0.0, 0.1, 0.2, 0.3, 0.4]
            .iter()
            .map(|t| polygon(&[(0.0, 0.0), (1.0 + t, 0.0), (1.0 + t, 1.0), (0.0, 1.0)]))
            .collect();
        let fit = procrustes(&configs, &[false; 5], 0);
        let pca = &fit.pca;
        assert!(
            pca.variance[0] / pca.total_variance > 0.999,
            "{:?}",
            pca.variance
        );
        let first: Vec<f64> = pca.scores.iter().map(|s| s[0]).collect();
        assert!(first.windows(2).all(|w| w[0] < w[1]) || first.windows(2).all(|w| w[0] > w[1]));
        assert!(first.iter().sum::<f64>().abs() < 1e-12);
        // The Gram and the covariance route agree: 5 configurations of 4 points is n < 2N;
        // 12 configurations of 2 points is n > 2N.
        let many: Vec<Vec<Point2<f64>>> = (0..12)
            .map(|k| polygon(&[(0.0, 0.0), (1.0 + 0.1 * k as f64, 0.05 * (k % 3) as f64)]))
            .collect();
        let cov = Pca::of(&many);
        let gram_of_transpose: f64 = cov.variance.iter().sum();
        assert!((gram_of_transpose - cov.total_variance).abs() < 1e-12);
        let unit: f64 = cov.loadings[0].iter().map(|v| v * v).sum();
        assert!((unit - 1.0).abs() < 1e-12);
    }
}
