//! Annotate a few shapes, get the rest: part labels and landmarks carried through the final
//! maps from the shapes that carry them to the shapes that do not.

use crate::{ContourMap, Metric, Result};
use rayon::prelude::*;
use std::borrow::Cow;
use std::collections::BTreeMap;

/// The labels [`propagate_labels`] gives one shape.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TransferredLabels {
    /// The shape.
    pub shape: usize,
    /// The winning label of each point.
    pub labels: Vec<u32>,
    /// How many labelled shapes voted for it, at each point.
    pub votes: Vec<u32>,
    /// How many labelled shapes voted.
    pub sources: usize,
}

/// A landmark [`propagate_landmarks`] gives one shape.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferredLandmark {
    /// The shape.
    pub shape: usize,
    /// The landmark's name.
    pub name: String,
    /// The point it falls on: the median of its images from the sources
    /// ([`circular_median`]).
    pub point: u32,
    /// How far the sources disagree: the mean arc-length distance, as a fraction of the
    /// perimeter, from their images to the median (0 when they all agree).
    pub spread: f64,
    /// How many shapes carried it.
    pub sources: usize,
}

/// The point of a closed curve nearest, in sum, to `points`: the q minimising Σ d(q, xᵢ) under
/// the curve's arc-length `metric`, a median on the circle that an outlying image moves only
/// by its vote, not by its distance. Of several such q (an even number of points leaves an
/// arc of them), the one of least Σ d(q, xᵢ)², then the first. Returns it and the mean
/// distance from `points` to it.
///
/// # Panics
/// When `points` is empty or holds an index outside the metric.
///
/// # Complexity
/// O(N · k) for N points on the curve and k given.
///
/// # Examples
/// ```
/// use contourmaps::{circular_median, Metric};
/// let metric = Metric::Uniform { len: 100 };
/// // Four images near point 1 and one far: the median stays with the four.
/// let (q, spread) = circular_median(&[98, 1, 2, 3, 50], &metric);
/// assert_eq!(q, 2);
/// assert!((spread - (0.04 + 0.01 + 0.0 + 0.01 + 0.48) / 5.0).abs() < 1e-12);
/// ```
pub fn circular_median(points: &[u32], metric: &Metric) -> (u32, f64) {
    assert!(!points.is_empty(), "at least one point");
    let mut best = (f64::INFINITY, f64::INFINITY, 0u32);
    for q in 0..metric.len() as u32 {
        let (mut sum, mut squares) = (0.0, 0.0);
        for &x in points {
            let d = metric.distance(q, x);
            sum += d;
            squares += d * d;
        }
        // Sums of the same terms in another order may differ in the last bit: compare with a
        // tolerance far below one point's spacing.
        let tolerance = 1e-12;
        if sum < best.0 - tolerance || (sum <= best.0 + tolerance && squares < best.1 - tolerance) {
            best = (sum, squares, q);
        }
    }
    (best.2, best.0 / points.len() as f64)
}

/// Part labels for every shape without them: at each point q of such a shape t, every
/// labelled shape s votes for the label of the point m_ts(q) the final map sends q to, and the
/// majority wins (ties to the lowest label number, the label first met in the collection).
/// `labels[s]` is shape s's labels, `None` where it has none; `map(t, s)` the final map. No
/// shape gets any when none is labelled.
///
/// # Errors
/// As `map`.
///
/// # Complexity
/// O(u · k · N) for u unlabelled and k labelled shapes of N points, in parallel over the
/// unlabelled shapes; the result does not depend on the thread count.
pub fn propagate_labels<'a>(
    labels: &[Option<&[u32]>],
    sizes: &[usize],
    map: &(dyn Fn(usize, usize) -> Result<Cow<'a, ContourMap>> + Sync),
) -> Result<Vec<TransferredLabels>> {
    let sources: Vec<usize> = (0..labels.len()).filter(|&s| labels[s].is_some()).collect();
    if sources.is_empty() {
        return Ok(Vec::new());
    }
    let count = sources
        .iter()
        .filter_map(|&s| labels[s])
        .flat_map(|l| l.iter().copied())
        .max()
        .map_or(0, |m| m as usize + 1);
    (0..labels.len())
        .into_par_iter()
        .filter(|&t| labels[t].is_none())
        .map(|t| {
            let mut tally = vec![vec![0u32; count]; sizes[t]];
            for &s in &sources {
                let source = labels[s].expect("a source is labelled");
                let m = map(t, s)?;
                for (q, &p) in m.image().iter().enumerate() {
                    tally[q][source[p as usize] as usize] += 1;
                }
            }
            let (labels, votes) = tally
                .iter()
                .map(|votes| {
                    let mut best = 0;
                    for (l, &v) in votes.iter().enumerate() {
                        if v > votes[best] {
                            best = l;
                        }
                    }
                    (best as u32, votes[best])
                })
                .unzip();
            Ok(TransferredLabels {
                shape: t,
                labels,
                votes,
                sources: sources.len(),
            })
        })
        .collect()
}

/// Landmarks for every shape that lacks some: each landmark name carried by some shapes goes
/// to each shape t without it at the median ([`circular_median`], under t's `metrics`) of its
/// images m_st(ℓ_s) from the shapes s that carry it. `landmarks[s]` is shape s's landmarks,
/// `map(s, t)` the final map. Sorted by shape, then name.
///
/// # Errors
/// As `map`.
///
/// # Complexity
/// O(u · k · N) for u landmarks to place and k sources each, in parallel over the shapes.
pub fn propagate_landmarks<'a>(
    landmarks: &[&BTreeMap<String, u32>],
    metrics: &[Metric],
    map: &(dyn Fn(usize, usize) -> Result<Cow<'a, ContourMap>> + Sync),
) -> Result<Vec<TransferredLandmark>> {
    let mut names: Vec<&String> = landmarks.iter().flat_map(|l| l.keys()).collect();
    names.sort();
    names.dedup();
    let per_shape: Vec<Vec<TransferredLandmark>> = (0..landmarks.len())
        .into_par_iter()
        .map(|t| {
            names
                .iter()
                .filter(|name| !landmarks[t].contains_key(**name))
                .map(|&name| {
                    let images: Vec<u32> = (0..landmarks.len())
                        .filter_map(|s| landmarks[s].get(name).map(|&p| (s, p)))
                        .map(|(s, p)| Ok(map(s, t)?.apply(p)))
                        .collect::<Result<_>>()?;
                    let (point, spread) = circular_median(&images, &metrics[t]);
                    Ok(TransferredLandmark {
                        shape: t,
                        name: name.clone(),
                        point,
                        spread,
                        sources: images.len(),
                    })
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<_>>()?;
    Ok(per_shape.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Error, MapCollection};

    /// Three shapes of 8 points: shape 1 is shape 0 shifted by 2, shape 2 the identity of 0
    /// except that point 5 goes astray.
    fn maps() -> MapCollection {
        let mut maps = MapCollection::new(vec![8; 3]);
        let shift = |k: u32| ContourMap::new((0..8).map(|p| (p + k) % 8).collect());
        maps.insert(0, 1, shift(2)).unwrap();
        maps.insert(1, 0, shift(6)).unwrap();
        maps.insert(0, 2, ContourMap::identity(8)).unwrap();
        maps.insert(2, 0, ContourMap::new(vec![0, 1, 2, 3, 4, 0, 6, 7]))
            .unwrap();
        maps.insert(1, 2, shift(6)).unwrap();
        maps.insert(2, 1, ContourMap::new(vec![2, 3, 4, 5, 6, 2, 0, 1]))
            .unwrap();
        maps
    }

    fn get<'a>(
        maps: &'a MapCollection,
    ) -> impl Fn(usize, usize) -> Result<Cow<'a, ContourMap>> + Sync + 'a {
        move |i, j| {
            maps.get(i, j)
                .map(Cow::Borrowed)
                .ok_or_else(|| Error::InvalidMaps("missing".into()))
        }
    }

    #[test]
    fn labels_go_by_majority() {
        let maps = maps();
        let l0: Vec<u32> = vec![0, 0, 0, 0, 1, 1, 1, 1];
        let l1: Vec<u32> = vec![1, 1, 0, 0, 0, 0, 1, 1]; // shape 0's labels, shifted by 2
        let out = propagate_labels(&[Some(&l0), Some(&l1), None], &[8; 3], &get(&maps)).unwrap();
        assert_eq!(out.len(), 1);
        let t = &out[0];
        assert_eq!((t.shape, t.sources), (2, 2));
        // Point 5 of shape 2 goes to point 0 of shape 0 (label 0) and to point 2 of shape 1
        // (label 0): both vote 0. Everything else agrees with shape 0.
        assert_eq!(t.labels, vec![0, 0, 0, 0, 1, 0, 1, 1]);
        assert_eq!(t.votes, vec![2; 8]);
        // A tie (one vote each) goes to the lower label.
        let l1_wrong: Vec<u32> = vec![1; 8];
        let tie =
            propagate_labels(&[Some(&l0), Some(&l1_wrong), None], &[8; 3], &get(&maps)).unwrap();
        assert_eq!(tie[0].labels[0], 0);
        assert_eq!(tie[0].votes[0], 1);
        assert!(propagate_labels(&[None, None, None], &[8; 3], &get(&maps))
            .unwrap()
            .is_empty());
    }

    #[test]
    fn landmarks_go_to_the_median_image() {
        let maps = maps();
        let nose0: BTreeMap<String, u32> = [("nose".to_string(), 3)].into();
        let nose1: BTreeMap<String, u32> = [("nose".to_string(), 5)].into();
        let none = BTreeMap::new();
        let metrics = vec![Metric::Uniform { len: 8 }; 3];
        let out = propagate_landmarks(&[&nose0, &nose1, &none], &metrics, &get(&maps)).unwrap();
        assert_eq!(out.len(), 1);
        // Both images of the nose on shape 2 are point 3 (0 → 2 is the identity; 1 → 2 shifts
        // 5 back by 2).
        assert_eq!((out[0].shape, out[0].point, out[0].spread), (2, 3, 0.0));
        assert_eq!(out[0].sources, 2);
    }

    #[test]
    fn the_median_of_two_is_the_middle_of_their_arc() {
        let metric = Metric::Uniform { len: 10 };
        assert_eq!(circular_median(&[8, 2], &metric), (0, 0.2));
        assert_eq!(circular_median(&[4], &metric), (4, 0.0));
    }
}
