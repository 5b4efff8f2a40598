//! The feature signals cyclic DTW aligns: the paper's single-scale curvature, or curvature
//! at several scales, which tells a wing tip from a stabilizer tip when both bend alike up
//! close but not from afar.

use crate::curvature::curvature;
use crate::Shape;

/// How many scales [`Features::MultiScale`] uses. Two: a third at 16σ made maps worse on
/// every family of collections measured (docs/quality.md), since at that width curvature
/// describes the coarse shape, which non-rigid variation changes most.
pub const SCALES: usize = 2;

/// Each scale of [`Features::MultiScale`] is this many times the previous one.
pub const SCALE_STEP: f64 = 4.0;

/// Which signal DTW aligns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Features {
    /// Curvature smoothed at one scale (the paper; the default).
    #[default]
    Curvature,
    /// Curvature at [`SCALES`] scales σ and σ·[`SCALE_STEP`] (σ the smoothing), compared by
    /// the L1 distance. Unweighted: smoothing already shrinks the coarse channel, so the fine
    /// one still dominates and the coarse one breaks its ties (docs/quality.md: weighting the
    /// coarse channel by 0.5, 0.75, 1.5 or 2 instead made maps worse).
    MultiScale,
}

impl Features {
    /// The name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Features::Curvature => "curvature",
            Features::MultiScale => "multiscale",
        }
    }
}

/// A shape's feature signal, one sample per point.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// [`Features::Curvature`].
    Curvature(Vec<f64>),
    /// [`Features::MultiScale`], finest scale first.
    MultiScale(Vec<[f64; SCALES]>),
}

impl Signal {
    /// The signal of `shape` with curvature smoothing `smoothing` (a fraction of the
    /// perimeter, as in [`curvature()`]).
    pub fn of(shape: &Shape, features: Features, smoothing: f64) -> Signal {
        match features {
            Features::Curvature => Signal::Curvature(curvature(shape, smoothing)),
            Features::MultiScale => {
                let channels: Vec<Vec<f64>> = (0..SCALES)
                    .map(|k| curvature(shape, smoothing * SCALE_STEP.powi(k as i32)))
                    .collect();
                Signal::MultiScale(
                    (0..shape.len())
                        .map(|p| std::array::from_fn(|k| channels[k][p]))
                        .collect(),
                )
            }
        }
    }

    /// The finest-scale curvature (for a multi-scale signal, its first channel).
    pub fn curvature(&self) -> Vec<f64> {
        match self {
            Signal::Curvature(values) => values.clone(),
            Signal::MultiScale(values) => values.iter().map(|v| v[0]).collect(),
        }
    }

    /// The samples of a single-scale signal; `None` for a multi-scale one.
    pub fn as_curvature(&self) -> Option<&[f64]> {
        match self {
            Signal::Curvature(values) => Some(values),
            Signal::MultiScale(_) => None,
        }
    }

    /// The samples as multi-scale vectors: a single-scale signal repeats its value at every
    /// scale, so a collection mixing both kinds still compares like with like.
    pub fn to_multi_scale(&self) -> Vec<[f64; SCALES]> {
        match self {
            Signal::Curvature(values) => values.iter().map(|&v| [v; SCALES]).collect(),
            Signal::MultiScale(values) => values.clone(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        match self {
            Signal::Curvature(values) => values.len(),
            Signal::MultiScale(values) => values.len(),
        }
    }

    /// True when the signal has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    fn circle(n: usize, r: f64) -> Shape {
        let points: Vec<Point2<f64>> = (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                Point2::new(r * t.cos(), r * t.sin())
            })
            .collect();
        crate::resample(&crate::Contour::new(points), n)
    }

    #[test]
    fn a_circle_has_curvature_one_at_every_scale() {
        let Signal::MultiScale(values) = Signal::of(&circle(128, 3.0), Features::MultiScale, 0.01)
        else {
            panic!("multi-scale signal expected");
        };
        for v in values {
            assert!(v.iter().all(|&c| (c - 1.0).abs() < 1e-3), "{v:?}");
        }
    }

    #[test]
    fn single_scale_is_the_curvature() {
        let shape = circle(64, 1.0);
        let plain = Signal::of(&shape, Features::Curvature, 0.02);
        assert_eq!(plain.curvature(), curvature(&shape, 0.02));
        let multi = Signal::of(&shape, Features::MultiScale, 0.02);
        assert_eq!(multi.curvature(), curvature(&shape, 0.02));
        assert_eq!(multi.len(), 64);
    }

    #[test]
    fn the_coarse_channel_is_the_curvature_four_times_as_smooth() {
        // An ellipse, so that smoothing changes the curvature.
        let points: Vec<Point2<f64>> = (0..200)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / 200.0;
                Point2::new(3.0 * t.cos(), t.sin())
            })
            .collect();
        let shape = crate::resample(&crate::Contour::new(points), 128);
        let Signal::MultiScale(values) = Signal::of(&shape, Features::MultiScale, 0.01) else {
            panic!("multi-scale signal expected");
        };
        let fine = curvature(&shape, 0.01);
        let coarse = curvature(&shape, 0.04);
        assert!(fine.iter().zip(&coarse).any(|(f, c)| (f - c).abs() > 0.1));
        for (p, v) in values.iter().enumerate() {
            assert_eq!(*v, [fine[p], coarse[p]]);
        }
    }
}
