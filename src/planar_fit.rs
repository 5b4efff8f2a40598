//! How well a smooth map of the plane explains a correspondence: the extrinsic check that
//! [`crate::features::Features::Auto`] uses to choose a front end.
//!
//! DTW sees only each outline's own signal, but the outlines of a collection also lie in the
//! plane, and two outlines of one kind of object are, to a good approximation, related by a
//! smooth deformation of it: a right map sends nose to nose and wing tips to wing tips, and a
//! cubic polynomial in (x, y) carries one set of matched points onto the other nearly
//! exactly; a wrong map (nose to tail, one arm to another) folds the plane, and no such
//! polynomial follows it. The residual of the best fit, over the spread of the target
//! points, measures that and needs no truth.
//!
//! The space of polynomials of total degree ≤ [`WARP_DEGREE`] is closed under affine changes
//! of coordinates, so the residual does not depend on where either outline lies, how it is
//! turned or how large it is; and it sums over every point, so it does not depend on where
//! the outlines start.

use crate::{ContourMap, MapCollection};
use nalgebra::{DMatrix, Point2};
use rayon::prelude::*;

/// Total degree of the polynomial warp fitted to a map: quadratic warps missed the bends of
/// limbs, and quartic ones chose front ends no better on the tuning collections
/// (docs/quality.md).
pub const WARP_DEGREE: usize = 3;

/// The residual of the best polynomial warp (total degree [`WARP_DEGREE`]) from the points
/// of `source` onto their images under `map` on `target`, over the spread of those images:
/// 0 when a polynomial warp carries every point onto its image exactly (any similarity or
/// affine map does), near 1 when none explains more than their mean.
///
/// A map that sends every point to one place has no spread to explain and gets 1. A half-turn
/// along a round outline is close to a point reflection, which an affine map explains: the
/// residual tells maps that fold the plane, not the symmetric ambiguities of docs/quality.md.
///
/// # Complexity
/// O(N · D²) for N points and D = (d + 1)(d + 2)/2 monomials (10 at degree 3).
///
/// # Panics
/// When `map` does not have one image per point of `source` or an image is not a point of
/// `target`.
pub fn warp_residual(source: &[Point2<f64>], target: &[Point2<f64>], map: &ContourMap) -> f64 {
    WarpBasis::of(source).residual(target, rms_radius(target), map)
}

/// The mean [`warp_residual`] over every map of `maps` (both directions of each pair), with
/// `points[i]` the points of shape i. 1 when there are no maps.
///
/// Each shape's basis of warps is computed once and serves all its maps. The maps are fitted
/// in parallel and summed in a fixed order, so the result does not depend on the number of
/// threads.
pub fn mean_warp_residual(points: &[&[Point2<f64>]], maps: &MapCollection) -> f64 {
    let bases = WarpBases::of(points);
    let pairs: Vec<(usize, usize)> = maps.pairs().collect();
    let residuals: Vec<f64> = pairs
        .par_iter()
        .map(|&(i, j)| bases.residual(i, j, maps.get(i, j).expect("a listed pair has a map")))
        .collect();
    if residuals.is_empty() {
        1.0
    } else {
        residuals.iter().sum::<f64>() / residuals.len() as f64
    }
}

/// Every shape's basis of warps, computed once (in parallel) for all the maps between them.
pub(crate) struct WarpBases<'a> {
    points: &'a [&'a [Point2<f64>]],
    bases: Vec<WarpBasis>,
    radii: Vec<f64>,
}

impl<'a> WarpBases<'a> {
    /// The bases of the shapes whose points are `points[i]`.
    pub(crate) fn of(points: &'a [&'a [Point2<f64>]]) -> Self {
        WarpBases {
            points,
            bases: points.par_iter().map(|p| WarpBasis::of(p)).collect(),
            radii: points.iter().map(|p| rms_radius(p)).collect(),
        }
    }

    /// [`warp_residual`] of `map` from shape `i` to shape `j`.
    pub(crate) fn residual(&self, i: usize, j: usize, map: &ContourMap) -> f64 {
        self.bases[i].residual(self.points[j], self.radii[j], map)
    }
}

/// An orthonormal basis of the polynomial warps' values at one outline's points (the
/// column space of its design matrix): the best warp of any images is their projection on it.
struct WarpBasis {
    /// N × r, r ≤ D: the left singular vectors of the design matrix whose singular values
    /// are not negligible, so that a degenerate outline still projects exactly.
    basis: DMatrix<f64>,
}

impl WarpBasis {
    fn of(source: &[Point2<f64>]) -> WarpBasis {
        let (from, _) = normalised(source);
        let monomials = (WARP_DEGREE + 1) * (WARP_DEGREE + 2) / 2;
        let design = DMatrix::from_fn(from.len(), monomials, |row, column| {
            let (i, j) = exponents(column);
            from[row].x.powi(i as i32) * from[row].y.powi(j as i32)
        });
        let svd = design.svd(true, false);
        let u = svd.u.expect("left singular vectors were asked for");
        let largest = svd.singular_values.max();
        let kept: Vec<usize> = (0..svd.singular_values.len())
            .filter(|&k| svd.singular_values[k] > 1e-12 * largest)
            .collect();
        WarpBasis {
            basis: u.select_columns(&kept),
        }
    }

    /// [`warp_residual`] of `map` onto `target`, whose root-mean-square radius is
    /// `target_radius`.
    fn residual(&self, target: &[Point2<f64>], target_radius: f64, map: &ContourMap) -> f64 {
        assert_eq!(map.len(), self.basis.nrows(), "one image per source point");
        let images: Vec<Point2<f64>> = map.image().iter().map(|&q| target[q as usize]).collect();
        let (to, radius) = normalised(&images);
        if radius <= 1e-9 * target_radius {
            return 1.0;
        }
        let spread: f64 = to.iter().map(|p| p.coords.norm_squared()).sum();
        let goal = DMatrix::from_fn(to.len(), 2, |row, column| to[row][column]);
        let fitted = &self.basis * (self.basis.transpose() * &goal);
        ((goal - fitted).norm_squared() / spread).min(1.0)
    }
}

/// The exponents (i, j) of the monomial xⁱyʲ in column `column`, by total degree.
fn exponents(column: usize) -> (usize, usize) {
    let mut k = column;
    for degree in 0..=WARP_DEGREE {
        if k <= degree {
            return (degree - k, k);
        }
        k -= degree + 1;
    }
    unreachable!("column {column} is beyond degree {WARP_DEGREE}")
}

/// The centroid of the points and their root-mean-square distance from it.
fn centre_and_radius(points: &[Point2<f64>]) -> (nalgebra::Vector2<f64>, f64) {
    let n = points.len().max(1) as f64;
    let centre = points
        .iter()
        .fold(nalgebra::Vector2::zeros(), |s, p| s + p.coords)
        / n;
    let radius = (points
        .iter()
        .map(|p| (p.coords - centre).norm_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    (centre, radius)
}

fn rms_radius(points: &[Point2<f64>]) -> f64 {
    centre_and_radius(points).1
}

/// The points moved to their centroid and scaled to a mean squared radius of 1, so that the
/// monomials are of order 1 whatever the outline's size; and their root-mean-square radius
/// before scaling.
fn normalised(points: &[Point2<f64>]) -> (Vec<Point2<f64>>, f64) {
    let (centre, radius) = centre_and_radius(points);
    let scale = if radius > 0.0 { 1.0 / radius } else { 1.0 };
    let moved = points
        .iter()
        .map(|p| Point2::from((p.coords - centre) * scale))
        .collect();
    (moved, radius)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponents_cover_every_monomial_once() {
        let all: Vec<_> = (0..10).map(exponents).collect();
        assert_eq!(all[0], (0, 0));
        assert_eq!(&all[1..3], &[(1, 0), (0, 1)]);
        assert_eq!(all[9], (0, 3));
        let mut sorted = all.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 10);
        assert!(all.iter().all(|&(i, j)| i + j <= WARP_DEGREE));
    }
}
