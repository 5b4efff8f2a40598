//! What outline morphometrics needs from a run's final maps: every shape's points put in one
//! reference shape's point order ([`Corresponded`]), their generalized Procrustes analysis and
//! PCA ([`procrustes`]), corresponded semilandmarks for TPS files ([`semilandmarks`]), and
//! labels and landmarks carried from the shapes that have them to those that do not
//! ([`propagate_labels`], [`propagate_landmarks`]).

mod procrustes;
mod propagate;

pub use procrustes::{
    procrustes, Pca, Procrustes, GPA_MAX_ITERATIONS, GPA_TOLERANCE, PCA_MAX_COMPONENTS,
};
pub use propagate::{
    circular_median, propagate_labels, propagate_landmarks, TransferredLabels, TransferredLandmark,
};

use crate::{ContourMap, Error, MapCollection, Result};
use nalgebra::Point2;
use rayon::prelude::*;
use std::borrow::Cow;

/// How the morphometric outputs of a run are made.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct MorphometricsOptions {
    /// The shape whose point order the others are put in (`corresponded/`); `None` takes the
    /// medoid under the final maps ([`Corresponded::medoid`]).
    ///
    /// Default value: `None`.
    pub reference: Option<String>,
    /// How many semilandmarks `semilandmarks.tps` carries after the anchors, evenly spaced
    /// along the reference's outline ([`semilandmarks`]); at most one per point, so a run of
    /// fewer points has fewer.
    ///
    /// Default value: 64.
    pub tps_points: usize,
}

impl Default for MorphometricsOptions {
    fn default() -> Self {
        MorphometricsOptions {
            reference: None,
            tps_points: 64,
        }
    }
}

impl MorphometricsOptions {
    /// Sets [`MorphometricsOptions::reference`].
    pub fn with_reference(mut self, value: Option<String>) -> Self {
        self.reference = value;
        self
    }

    /// Sets [`MorphometricsOptions::tps_points`].
    pub fn with_tps_points(mut self, value: usize) -> Self {
        self.tps_points = value;
        self
    }

    /// Checks the values are usable.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for an empty reference name.
    pub fn validate(&self) -> Result<()> {
        if self
            .reference
            .as_deref()
            .is_some_and(|r| r.trim().is_empty())
        {
            return Err(Error::InvalidOption {
                option: "MorphometricsOptions::reference",
                reason: "the reference name is empty".into(),
            });
        }
        Ok(())
    }
}

/// How the reference shape of [`Corresponded`] was chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Named by [`MorphometricsOptions::reference`].
    Given,
    /// The medoid ([`Corresponded::medoid`]), with each candidate's score: the sum of its
    /// full Procrustes distances to the judges, through its final maps.
    Medoid {
        /// Each shape's sum, in shape order (the reference's is the least); `None` for a
        /// shape that was not a candidate (past [`MEDOID_CANDIDATES`] shapes).
        scores: Vec<Option<f64>>,
        /// The shapes the sums run over.
        judges: Vec<usize>,
    },
}

/// Every shape's points reindexed to one reference shape's point order through the final maps:
/// row p of shape j is the point of j that the map from the reference sends point p to.
#[derive(Debug, Clone, PartialEq)]
pub struct Corresponded {
    /// The reference shape.
    pub reference: usize,
    /// How it was chosen.
    pub chosen_by: Reference,
    /// For each shape (in shape order), the reference's point count of points in its own
    /// coordinates: `points[j][p]` is shape j's point m_rj(p) (the reference's own points for
    /// j = r).
    pub points: Vec<Vec<Point2<f64>>>,
    /// For each shape, the reference's point index that each of its rows came from is the row
    /// index; this is the index of the shape's own point, m_rj(p).
    pub indices: Vec<Vec<u32>>,
    /// True for the shapes whose map from the reference reverses orientation (mirror images,
    /// with reflections): [`Corresponded::procrustes`] mirrors them before fitting.
    pub reflected: Vec<bool>,
}

/// A run's morphometric results ([`crate::RunResult::morphometrics`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Morphometrics {
    /// Every shape in the reference's point order.
    pub corresponded: Corresponded,
    /// Their generalized Procrustes analysis and PCA.
    pub procrustes: Procrustes,
}

/// The medoid of a large collection is judged against at most this many shapes, evenly spaced
/// in name order: its cost grows as the shapes times the judges, and a few hundred judges
/// already make the choice stable.
pub const MEDOID_JUDGES: usize = 128;

/// Past this many shapes the medoid is chosen among this many candidates, evenly spaced in
/// name order. Scoring a shape of a sparse map graph takes a shortest-path search over the
/// whole graph (its maps to the judges are composed), so scoring every shape grows as n
/// times the graph: 3.9 s of writing 1,300 warped outlines (all scored), the largest part.
pub const MEDOID_CANDIDATES: usize = 2_000;

/// Every index below `n`, or past `most` that many evenly spaced: k · n / most.
fn evenly_spaced(n: usize, most: usize) -> Vec<usize> {
    if n <= most {
        (0..n).collect()
    } else {
        (0..most).map(|k| k * n / most).collect()
    }
}

/// The full Procrustes distance between `a` and `b` (point lists of equal length): √(1 − ρ²),
/// ρ the largest correlation over translations, scalings and proper rotations of `b` (with
/// `mirror`, of its mirror image); 0 for the same shape in another pose, 1 at most. `None` when
/// either degenerates to a point.
pub(crate) fn full_procrustes_distance(
    a: &[Point2<f64>],
    b: &[Point2<f64>],
    mirror: bool,
) -> Option<f64> {
    let unit = |points: &[Point2<f64>], flip: bool| -> Option<Vec<(f64, f64)>> {
        let n = points.len().max(1) as f64;
        let sign = if flip { -1.0 } else { 1.0 };
        let (mx, my) = points
            .iter()
            .fold((0.0, 0.0), |(x, y), p| (x + sign * p.x / n, y + p.y / n));
        let c: Vec<(f64, f64)> = points.iter().map(|p| (sign * p.x - mx, p.y - my)).collect();
        let norm = c.iter().map(|(x, y)| x * x + y * y).sum::<f64>().sqrt();
        (norm > 0.0 && norm.is_finite())
            .then(|| c.iter().map(|(x, y)| (x / norm, y / norm)).collect())
    };
    let (a, b) = (unit(a, false)?, unit(b, mirror)?);
    let (mut re, mut im) = (0.0, 0.0);
    for (&(ax, ay), &(bx, by)) in a.iter().zip(&b) {
        re += ax * bx + ay * by;
        im += ax * by - ay * bx;
    }
    Some((1.0 - (re * re + im * im)).max(0.0).sqrt())
}

impl Corresponded {
    /// Every shape put in the point order of `reference` (or of the medoid when `None`) through
    /// the maps `map(r, j)` (which must exist from the reference, or from every shape for the
    /// medoid, to every other shape).
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when a map is missing.
    ///
    /// # Panics
    /// When `reference` is not a shape, or a map's images are not points of its target.
    pub fn from_final_maps<'a>(
        points: &[&[Point2<f64>]],
        reference: Option<usize>,
        map: &(dyn Fn(usize, usize) -> Result<Cow<'a, ContourMap>> + Sync),
    ) -> Result<Corresponded> {
        let (reference, chosen_by) = match reference {
            Some(r) => (r, Reference::Given),
            None => {
                let (r, scores, judges) = Self::medoid(points, map)?;
                (r, Reference::Medoid { scores, judges })
            }
        };
        let n = points.len();
        let rows: Vec<(Vec<u32>, bool)> = (0..n)
            .into_par_iter()
            .map(|j| {
                if j == reference {
                    let own = (0..points[j].len() as u32).collect();
                    return Ok((own, false));
                }
                let m = map(reference, j)?;
                Ok((
                    m.image().to_vec(),
                    !m.preserves_orientation(points[j].len()),
                ))
            })
            .collect::<Result<_>>()?;
        let (indices, reflected): (Vec<Vec<u32>>, Vec<bool>) = rows.into_iter().unzip();
        let points = indices
            .iter()
            .enumerate()
            .map(|(j, image)| image.iter().map(|&q| points[j][q as usize]).collect())
            .collect();
        Ok(Corresponded {
            reference,
            chosen_by,
            points,
            indices,
            reflected,
        })
    }

    /// [`Corresponded::from_final_maps`] on a complete [`MapCollection`].
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when a map the choice needs is missing.
    pub fn from_maps(
        points: &[&[Point2<f64>]],
        maps: &MapCollection,
        reference: Option<usize>,
    ) -> Result<Corresponded> {
        let get = |i: usize, j: usize| {
            maps.get(i, j)
                .map(Cow::Borrowed)
                .ok_or_else(|| Error::InvalidMaps(format!("no map from shape {i} to {j}")))
        };
        Self::from_final_maps(points, reference, &get)
    }

    /// The medoid under the final maps: the shape r that minimises Σ_j D(r, j), D the full
    /// Procrustes distance between r's points and the points of shape j that the map m_rj
    /// sends them to (mirror images allowed where the map reverses orientation), so the shape
    /// that the maps distort least on the way to the others. The sum runs over every other
    /// shape, or past [`MEDOID_JUDGES`] shapes over that many evenly spaced in shape (name)
    /// order; r runs over every shape, or past [`MEDOID_CANDIDATES`] over that many evenly
    /// spaced; ties go to the first shape. Returns the medoid, every shape's sum (`None` for a
    /// shape that was no candidate) and the judges.
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when a map is missing.
    ///
    /// # Complexity
    /// O(C · J · N) for C candidates, J judges and N points, in parallel over the candidates,
    /// plus whatever `map` costs (for a sparse graph, one search per candidate and thread).
    pub fn medoid<'a>(
        points: &[&[Point2<f64>]],
        map: &(dyn Fn(usize, usize) -> Result<Cow<'a, ContourMap>> + Sync),
    ) -> Result<(usize, Vec<Option<f64>>, Vec<usize>)> {
        let n = points.len();
        let judges = evenly_spaced(n, MEDOID_JUDGES);
        let candidates = evenly_spaced(n, MEDOID_CANDIDATES);
        let sums: Vec<f64> = candidates
            .par_iter()
            .map(|&r| {
                judges
                    .iter()
                    .filter(|&&j| j != r)
                    .map(|&j| {
                        let m = map(r, j)?;
                        let image: Vec<Point2<f64>> =
                            m.image().iter().map(|&q| points[j][q as usize]).collect();
                        let mirror = !m.preserves_orientation(points[j].len());
                        Ok(full_procrustes_distance(points[r], &image, mirror).unwrap_or(1.0))
                    })
                    .sum::<Result<f64>>()
            })
            .collect::<Result<_>>()?;
        let mut best = 0;
        for (k, &s) in sums.iter().enumerate() {
            if s < sums[best] {
                best = k;
            }
        }
        let mut scores = vec![None; n];
        for (&r, &s) in candidates.iter().zip(&sums) {
            scores[r] = Some(s);
        }
        Ok((candidates[best], scores, judges))
    }

    /// The generalized Procrustes analysis of the corresponded configurations, the mean in the
    /// reference's orientation, mirror images (see [`Corresponded::reflected`]) mirrored
    /// first.
    pub fn procrustes(&self) -> Procrustes {
        procrustes(&self.points, &self.reflected, self.reference)
    }
}

/// The reference's points that carry [`MorphometricsOptions::tps_points`] semilandmarks: `count`
/// points evenly spaced along its outline (its points are equally spaced by arc length, so
/// evenly spaced indices), the k-th at (start + (k + ½) · N / count) rounded down, half a step
/// past `start` (the first anchor, or point 0), so that none falls on the anchor itself. At
/// most N.
///
/// # Examples
/// ```
/// use contourmaps::semilandmarks;
/// assert_eq!(semilandmarks(8, 4, 0), vec![1, 3, 5, 7]);
/// assert_eq!(semilandmarks(8, 2, 5), vec![7, 3]);
/// assert_eq!(semilandmarks(4, 10, 0).len(), 4);
/// ```
pub fn semilandmarks(points: usize, count: usize, start: usize) -> Vec<usize> {
    let count = count.min(points);
    (0..count)
        .map(|k| (start + ((2 * k + 1) * points) / (2 * count)) % points.max(1))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn past_the_candidate_limit_the_medoid_is_the_best_of_evenly_spaced_candidates() {
        // Shape j bends a circle by a third harmonic of amplitude j / n: the shapes' distances
        // grow with the difference of their amplitudes, so the middle amplitude (shape n / 2,
        // itself a candidate) is the medoid of the whole collection and of the candidates.
        let (n, len) = (MEDOID_CANDIDATES + 500, 12);
        let shapes: Vec<Vec<Point2<f64>>> = (0..n)
            .map(|j| {
                let a = 0.2 * j as f64 / n as f64;
                (0..len)
                    .map(|k| {
                        let t = std::f64::consts::TAU * k as f64 / len as f64;
                        let r = 1.0 + a * (3.0 * t).cos();
                        Point2::new(r * t.cos(), r * t.sin())
                    })
                    .collect()
            })
            .collect();
        let points: Vec<&[Point2<f64>]> = shapes.iter().map(Vec::as_slice).collect();
        let identity = ContourMap::new((0..len as u32).collect());
        let map = |_: usize, _: usize| Ok(Cow::Borrowed(&identity));
        let (medoid, scores, judges) = Corresponded::medoid(&points, &map).unwrap();
        assert_eq!(judges.len(), MEDOID_JUDGES);
        let candidates: Vec<usize> = (0..n).filter(|&r| scores[r].is_some()).collect();
        assert_eq!(candidates, evenly_spaced(n, MEDOID_CANDIDATES));
        assert!(scores[4].is_none() && scores[5].is_some());
        assert_eq!(medoid, n / 2);
        let best = candidates
            .iter()
            .map(|&r| scores[r].unwrap())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(scores[medoid], Some(best));
    }

    fn ellipse(n: usize, a: f64, b: f64, start: usize) -> Vec<Point2<f64>> {
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * ((k + start) % n) as f64 / n as f64;
                Point2::new(a * t.cos(), b * t.sin())
            })
            .collect()
    }

    #[test]
    fn shapes_are_put_in_the_reference_order_and_the_medoid_is_the_middle_one() {
        // Ellipses of aspect 1.2, 1.5, 1.8, each started elsewhere; the maps are the true
        // shifts. The middle one is nearest the other two.
        let n = 32;
        let starts = [0usize, 5, 11];
        let shapes: Vec<Vec<Point2<f64>>> = [(1.2, 1.0), (1.5, 1.0), (1.8, 1.0)]
            .iter()
            .zip(starts)
            .map(|(&(a, b), s)| ellipse(n, a, b, s))
            .collect();
        let mut maps = MapCollection::new(vec![n; 3]);
        for i in 0..3 {
            for j in 0..3 {
                if i != j {
                    // Point p of i is angle p + s_i, point q of j angle q + s_j.
                    let image = (0..n)
                        .map(|p| ((p + starts[i] + n - starts[j]) % n) as u32)
                        .collect();
                    maps.insert(i, j, ContourMap::new(image)).unwrap();
                }
            }
        }
        let points: Vec<&[Point2<f64>]> = shapes.iter().map(Vec::as_slice).collect();
        let c = Corresponded::from_maps(&points, &maps, None).unwrap();
        assert_eq!(c.reference, 1);
        let Reference::Medoid { scores, .. } = &c.chosen_by else {
            panic!("the medoid was chosen");
        };
        let scores: Vec<f64> = scores
            .iter()
            .map(|s| s.expect("every shape a candidate"))
            .collect();
        assert!(scores[1] < scores[0] && scores[1] < scores[2]);
        // Row p of every shape is at the reference's angle of point p.
        for (j, rows) in c.points.iter().enumerate() {
            let (a, _) = [(1.2, 1.0), (1.5, 1.0), (1.8, 1.0)][j];
            for (p, q) in rows.iter().enumerate() {
                let t = std::f64::consts::TAU * ((p + starts[1]) % n) as f64 / n as f64;
                assert!((q.x - a * t.cos()).abs() < 1e-12 && (q.y - t.sin()).abs() < 1e-12);
            }
        }
        assert!(c.reflected.iter().all(|&r| !r));
        let fit = c.procrustes();
        assert!(fit.converged);
        assert_eq!(fit.aligned.len(), 3);
        // Given reference: shape 0's order.
        let given = Corresponded::from_maps(&points, &maps, Some(0)).unwrap();
        assert_eq!(given.chosen_by, Reference::Given);
        assert_eq!(
            given.indices[2][0],
            ((starts[0] + n - starts[2]) % n) as u32
        );
    }

    #[test]
    fn full_procrustes_distance_by_hand() {
        let square = vec![
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
        ];
        let turned: Vec<Point2<f64>> = square
            .iter()
            .map(|p| Point2::new(-3.0 * p.y, 3.0 * p.x))
            .collect();
        assert!(full_procrustes_distance(&square, &turned, false).unwrap() < 1e-12);
        // A 2 × 1 rectangle against the unit square: ρ² = 0.9 (by hand: the unit vectors'
        // correlation is 3/√10), so D = √0.1.
        let wide: Vec<Point2<f64>> = square.iter().map(|p| Point2::new(2.0 * p.x, p.y)).collect();
        let d = full_procrustes_distance(&square, &wide, false).unwrap();
        assert!((d - 0.1f64.sqrt()).abs() < 1e-12, "{d}");
        let point = vec![Point2::new(1.0, 1.0); 4];
        assert_eq!(full_procrustes_distance(&square, &point, false), None);
    }
}
