//! Accuracy of maps against ground truth (part labels, landmarks) and summary statistics.

use crate::{ContourMap, MapCollection, Metric, PairTable};
use nalgebra::Point2;
use std::collections::BTreeMap;

/// Ground truth on one shape's points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Truth {
    /// A label number per point (an index into the collection's label names), if labelled.
    pub labels: Option<Vec<u32>>,
    /// Named landmarks, each snapped to a point index, sorted by name.
    pub landmarks: BTreeMap<String, u32>,
}

impl Truth {
    /// Transfers annotations onto resampled `points`: each point takes the label of the nearest
    /// labelled point (label names are numbered by `label_names`, which gains any new name),
    /// and each landmark moves to the nearest point.
    pub fn from_annotations(
        points: &[Point2<f64>],
        labelled: Option<&[(Point2<f64>, String)]>,
        landmarks: Option<&[(String, Point2<f64>)]>,
        label_names: &mut Vec<String>,
    ) -> Truth {
        let nearest_point = |q: &Point2<f64>| -> u32 {
            let mut best = (0usize, f64::INFINITY);
            for (i, p) in points.iter().enumerate() {
                let d = (p - q).norm_squared();
                if d < best.1 {
                    best = (i, d);
                }
            }
            best.0 as u32
        };
        let labels = labelled.filter(|l| !l.is_empty()).map(|labelled| {
            let ids: Vec<u32> = labelled
                .iter()
                .map(
                    |(_, name)| match label_names.iter().position(|n| n == name) {
                        Some(id) => id as u32,
                        None => {
                            label_names.push(name.clone());
                            (label_names.len() - 1) as u32
                        }
                    },
                )
                .collect();
            points
                .iter()
                .map(|p| {
                    let mut best = (0usize, f64::INFINITY);
                    for (k, (q, _)) in labelled.iter().enumerate() {
                        let d = (p - q).norm_squared();
                        if d < best.1 {
                            best = (k, d);
                        }
                    }
                    ids[best.0]
                })
                .collect()
        });
        let landmarks = landmarks
            .unwrap_or_default()
            .iter()
            .map(|(name, q)| (name.clone(), nearest_point(q)))
            .collect();
        Truth { labels, landmarks }
    }

    /// The same truth without the landmarks named in `names` (the anchors of a run, which the
    /// maps are given and so cannot be judged by).
    pub fn without_landmarks(&self, names: &[String]) -> Truth {
        Truth {
            labels: self.labels.clone(),
            landmarks: self
                .landmarks
                .iter()
                .filter(|(name, _)| !names.contains(name))
                .map(|(name, &p)| (name.clone(), p))
                .collect(),
        }
    }

    /// True when the shape has labels or landmarks.
    pub fn is_some(&self) -> bool {
        self.labels.is_some() || !self.landmarks.is_empty()
    }
}

/// E_acc by labels: the fraction of points p of A with label_A(p) ≠ label_B(m_AB(p)).
pub fn label_error(map: &ContourMap, labels_a: &[u32], labels_b: &[u32]) -> f64 {
    let wrong = map
        .image()
        .iter()
        .zip(labels_a)
        .filter(|&(&q, &la)| labels_b[q as usize] != la)
        .count();
    wrong as f64 / map.len().max(1) as f64
}

/// E_acc by landmarks: the mean over landmarks named on both shapes of d_B(m_AB(ℓ_A), ℓ_B);
/// `None` when they share no landmark.
pub fn landmark_error(
    map: &ContourMap,
    landmarks_a: &BTreeMap<String, u32>,
    landmarks_b: &BTreeMap<String, u32>,
    metric_b: &Metric,
) -> Option<f64> {
    let errors: Vec<f64> = landmarks_a
        .iter()
        .filter_map(|(name, &la)| {
            landmarks_b
                .get(name)
                .map(|&lb| metric_b.distance(map.apply(la), lb))
        })
        .collect();
    (!errors.is_empty()).then(|| errors.iter().sum::<f64>() / errors.len() as f64)
}

/// Accuracy of one map, for whichever kinds of truth both shapes have.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Accuracy {
    /// E_acc by labels, when both shapes are labelled: the fraction of points of A whose image
    /// carries another label.
    pub label: Option<f64>,
    /// E_acc by landmarks, when they share a landmark: the mean arc-length distance (a
    /// fraction of the perimeter) between where the map sends each landmark and its
    /// counterpart.
    pub landmark: Option<f64>,
}

/// [`Accuracy`] of every map of `maps`, in parallel (the result does not depend on the thread
/// count).
pub fn evaluate(maps: &MapCollection, truth: &[Truth], metrics: &[Metric]) -> PairTable<Accuracy> {
    maps.par_map(|(i, j), map| Accuracy {
        label: match (&truth[i].labels, &truth[j].labels) {
            (Some(a), Some(b)) => Some(label_error(map, a, b)),
            _ => None,
        },
        landmark: landmark_error(map, &truth[i].landmarks, &truth[j].landmarks, &metrics[j]),
    })
}

/// Mean, median and 60th percentile of a list of errors.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stats {
    /// Arithmetic mean.
    pub mean: f64,
    /// 50th percentile.
    pub median: f64,
    /// 60th percentile (the paper's Fig. 6b quotes it).
    pub p60: f64,
    /// Fraction of values below 0.05.
    pub below_0_05: f64,
}

impl Stats {
    /// Statistics of `values`; `None` when empty.
    pub fn of(values: &[f64]) -> Option<Stats> {
        if values.is_empty() {
            return None;
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        Some(Stats {
            mean: sorted.iter().sum::<f64>() / sorted.len() as f64,
            median: percentile(&sorted, 0.5),
            p60: percentile(&sorted, 0.6),
            below_0_05: sorted.iter().filter(|&&v| v < 0.05).count() as f64 / sorted.len() as f64,
        })
    }
}

/// The `q`-quantile of sorted values, linearly interpolated between order statistics (as
/// NumPy's default `percentile`).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let position = q * (sorted.len() - 1) as f64;
    let lo = position.floor() as usize;
    let hi = position.ceil() as usize;
    sorted[lo] + (sorted[hi] - sorted[lo]) * (position - lo as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_and_landmark_errors_by_hand() {
        let map = ContourMap::new(vec![0, 0, 3, 2]);
        let a = [0, 0, 1, 1];
        let b = [0, 1, 1, 0];
        // Point 2 → 3 (label 0 ≠ 1) is wrong; the others are right.
        assert_eq!(label_error(&map, &a, &b), 0.25);
        let la: BTreeMap<String, u32> = [("nose".into(), 2), ("tail".into(), 1)].into();
        let lb: BTreeMap<String, u32> = [("nose".into(), 2), ("fin".into(), 0)].into();
        let metric = Metric::Uniform { len: 4 };
        assert_eq!(landmark_error(&map, &la, &lb, &metric), Some(0.25));
        assert_eq!(landmark_error(&map, &lb, &BTreeMap::new(), &metric), None);
    }

    #[test]
    fn stats_match_numpy() {
        // numpy.percentile([1, 2, 3, 4, 10], [50, 60]) == [3.0, 3.4]
        let s = Stats::of(&[4.0, 1.0, 10.0, 3.0, 2.0]).unwrap();
        assert_eq!(s.median, 3.0);
        assert!((s.p60 - 3.4).abs() < 1e-12);
        assert_eq!(s.mean, 4.0);
        assert!(Stats::of(&[]).is_none());
    }

    #[test]
    fn annotations_snap_to_nearest_points() {
        let points = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
        ];
        let labelled = vec![
            (Point2::new(0.0, 0.1), "a".to_string()),
            (Point2::new(1.0, 0.6), "b".to_string()),
        ];
        let marks = vec![("top".to_string(), Point2::new(0.2, 1.1))];
        let mut names = vec!["b".to_string()];
        let t = Truth::from_annotations(&points, Some(&labelled), Some(&marks), &mut names);
        assert_eq!(names, vec!["b", "a"]);
        assert_eq!(t.labels, Some(vec![1, 0, 0, 1]));
        assert_eq!(t.landmarks["top"], 3);
    }
}
