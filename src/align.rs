//! Aligning outlines: the options of the matching stage, and [`align`], which matches two
//! outlines in one call.

use crate::features::Features;
use crate::pipeline::{match_pairs, PreparedShape};
use crate::{Contour, ContourMap, ElasticOptions, Error, NoProgress, Refine, Result};
use nalgebra::Point2;

/// Fewest points per shape an alignment accepts: fewer cannot describe an outline's parts.
pub(crate) const MIN_POINTS: usize = 8;
/// Most points per shape an alignment accepts: DTW tables grow with the square of it.
pub(crate) const MAX_POINTS: usize = 8192;
/// The default DTW step penalty: chosen on 24 warped MPEG-7 collections and confirmed on 48
/// held-out ones (docs/quality.md).
pub(crate) const DEFAULT_STEP_PENALTY: f64 = 2.0;

/// How outlines are matched: resampling, the signal DTW aligns, and the DTW's own settings.
///
/// The same options serve [`align`] (two outlines) and a whole collection
/// ([`crate::RunOptions::align`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AlignOptions {
    /// Points per shape after arc-length resampling, from 8 to 8192.
    ///
    /// Default value: 256.
    pub points: usize,
    /// Curvature smoothing σ as a fraction of the perimeter (see [`crate::curvature()`]),
    /// from 0 to 0.25.
    ///
    /// # Tolerance
    /// Relative to the perimeter, so the same outline smooths alike at any point count.
    ///
    /// Default value: 0.01.
    pub smoothing: f64,
    /// The signal DTW aligns.
    ///
    /// Default value: [`Features::Auto`] (the paper's curvature unless another front end's
    /// maps are clearly better explained by a smooth warp of the plane).
    pub features: Features,
    /// Under [`Features::Auto`], the most pairs the candidates are scored on: past it, on a
    /// fixed random sample of this many ([`crate::auto_sample`]), the other pairs aligned
    /// with the chosen front end only. At least 1.
    ///
    /// Default value: [`crate::AUTO_SAMPLE`] (20,000).
    pub auto_sample: usize,
    /// DTW step penalty λ, in the signal's units (curvature · perimeter / 2π): every cell of
    /// a warping path costs λ more, λ/2 per non-diagonal step (see [`crate::dtw`]). 0 is the
    /// paper's plain DTW.
    ///
    /// Default value: 2.
    pub step_penalty: f64,
    /// Also match each target's mirror image, keeping the cheaper orientation; maps may then
    /// reverse orientation.
    ///
    /// Default value: false.
    pub reflections: bool,
    /// Landmark names (as in `NAME.landmarks.csv`) that are fixed correspondences: between two
    /// shapes that both carry some of them, the warping path passes through each shared pair,
    /// so every anchor is mapped exactly onto its counterpart ([`crate::dtw::align_anchored`]);
    /// pairs that share none are aligned as without anchors. Used by [`crate::match_pairs`] and
    /// [`crate::run`], where shapes carry landmarks; [`align`] has none, so it ignores them.
    ///
    /// Default value: none.
    pub anchors: Vec<String>,
    /// How each pair's DTW maps are refined once the front end is chosen:
    /// [`Refine::Elastic`] moves every point to where the outlines' own shape puts it (the
    /// square-root-velocity distance after the best rotation, in a band around the DTW path;
    /// [`crate::refine_pair`]). The front-end choice is made on the DTW maps either way.
    ///
    /// Default value: [`Refine::None`].
    pub refine: Refine,
    /// The elastic refinement's settings, used under [`Refine::Elastic`].
    ///
    /// Default value: [`ElasticOptions::default`].
    pub elastic: ElasticOptions,
}

impl Default for AlignOptions {
    fn default() -> Self {
        AlignOptions {
            points: 256,
            smoothing: crate::curvature::DEFAULT_SMOOTHING,
            features: Features::default(),
            auto_sample: crate::AUTO_SAMPLE,
            step_penalty: DEFAULT_STEP_PENALTY,
            reflections: false,
            anchors: Vec::new(),
            refine: Refine::default(),
            elastic: ElasticOptions::default(),
        }
    }
}

impl AlignOptions {
    /// Sets [`AlignOptions::points`].
    pub fn with_points(mut self, value: usize) -> Self {
        self.points = value;
        self
    }

    /// Sets [`AlignOptions::smoothing`].
    pub fn with_smoothing(mut self, value: f64) -> Self {
        self.smoothing = value;
        self
    }

    /// Sets [`AlignOptions::features`].
    pub fn with_features(mut self, value: Features) -> Self {
        self.features = value;
        self
    }

    /// Sets [`AlignOptions::auto_sample`].
    pub fn with_auto_sample(mut self, value: usize) -> Self {
        self.auto_sample = value;
        self
    }

    /// Sets [`AlignOptions::step_penalty`].
    pub fn with_step_penalty(mut self, value: f64) -> Self {
        self.step_penalty = value;
        self
    }

    /// Sets [`AlignOptions::reflections`].
    pub fn with_reflections(mut self, value: bool) -> Self {
        self.reflections = value;
        self
    }

    /// Sets [`AlignOptions::anchors`].
    pub fn with_anchors(mut self, value: Vec<String>) -> Self {
        self.anchors = value;
        self
    }

    /// Sets [`AlignOptions::refine`].
    pub fn with_refine(mut self, value: Refine) -> Self {
        self.refine = value;
        self
    }

    /// Sets [`AlignOptions::elastic`].
    pub fn with_elastic(mut self, value: ElasticOptions) -> Self {
        self.elastic = value;
        self
    }

    /// Checks the values are usable.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for points outside 8..=8192, a smoothing outside [0, 0.25], an
    /// auto sample of 0 pairs, a negative or infinite step penalty, an anchor name that is empty, holds a comma or is
    /// given twice, anchors under [`Refine::Elastic`] (the refinement would move them), or
    /// elastic settings that fail [`ElasticOptions::validate`].
    pub fn validate(&self) -> Result<()> {
        for (k, name) in self.anchors.iter().enumerate() {
            let problem = if name.trim().is_empty() {
                Some("an anchor name is empty".to_string())
            } else if name.contains(',') {
                Some(format!("anchor name {name:?} holds a comma"))
            } else if self.anchors[..k].contains(name) {
                Some(format!("anchor {name:?} is given twice"))
            } else {
                None
            };
            if let Some(reason) = problem {
                return Err(Error::InvalidOption {
                    option: "AlignOptions::anchors",
                    reason,
                });
            }
        }
        if !(MIN_POINTS..=MAX_POINTS).contains(&self.points) {
            return Err(Error::InvalidOption {
                option: "AlignOptions::points",
                reason: format!("{} is outside {MIN_POINTS}..={MAX_POINTS}", self.points),
            });
        }
        if self.auto_sample == 0 {
            return Err(Error::InvalidOption {
                option: "AlignOptions::auto_sample",
                reason: "0 pairs cannot score a front end".to_string(),
            });
        }
        if !(self.step_penalty.is_finite() && self.step_penalty >= 0.0) {
            return Err(Error::InvalidOption {
                option: "AlignOptions::step_penalty",
                reason: format!("{} is not a finite value ≥ 0", self.step_penalty),
            });
        }
        if !(0.0..=0.25).contains(&self.smoothing) {
            return Err(Error::InvalidOption {
                option: "AlignOptions::smoothing",
                reason: format!("{} is outside 0..=0.25", self.smoothing),
            });
        }
        if !self.anchors.is_empty() && self.refine != Refine::None {
            // The refinement moves every point, anchors included: the anchors would no longer
            // be exact.
            return Err(Error::InvalidOption {
                option: "AlignOptions::refine",
                reason: "the elastic refinement moves every point, anchors included, so it \
                         cannot be combined with AlignOptions::anchors; refine none keeps them \
                         exact"
                    .into(),
            });
        }
        self.elastic.validate()
    }
}

/// The correspondence between two outlines found by [`align`].
#[derive(Debug, Clone, PartialEq)]
pub struct PairAlignment {
    /// For each point of `points_a`, the index of its counterpart in `points_b`.
    pub map_ab: ContourMap,
    /// For each point of `points_b`, the index of its counterpart in `points_a`.
    pub map_ba: ContourMap,
    /// The alignment's DTW cost (a mean cost per step of the warping path).
    pub cost: f64,
    /// Under [`Refine::Elastic`], the pair's elastic distance after the refinement
    /// ([`crate::ElasticAlignment::cost`]; NaN when the maps could not be refined); `None`
    /// without refinement.
    pub elastic_cost: Option<f64>,
    /// `a` resampled: the points `map_ab` maps from and `map_ba` maps to.
    pub points_a: Vec<Point2<f64>>,
    /// `b` resampled.
    pub points_b: Vec<Point2<f64>>,
    /// True when the maps reverse orientation (only with [`AlignOptions::reflections`]).
    pub reflected: bool,
    /// The front end the maps came from (under [`Features::Auto`], the one chosen for this
    /// pair).
    pub features: Features,
}

/// Aligns two outlines in one call: resamples both to [`AlignOptions::points`] points,
/// computes their signals and matches them by exact cyclic DTW; both maps come from one
/// warping path.
///
/// This is the matching stage of a collection run on a collection of two; under
/// [`Features::Auto`] the front end is chosen for this pair alone, and under
/// [`Refine::Elastic`] the maps are then refined ([`crate::refine_pair`]).
///
/// # Errors
/// [`Error::InvalidOption`] for options that fail [`AlignOptions::validate`].
///
/// # Complexity
/// O(N² log N) for N points per front end tried (Maes' divide and conquer over rotations),
/// plus O(band · N²) for the refinement.
///
/// # Examples
/// ```
/// use contourmaps::{align, AlignOptions, Contour};
/// // An ellipse and the same ellipse turned, doubled and started elsewhere.
/// let ellipse: Vec<(f64, f64)> = (0..60)
///     .map(|k| {
///         let t = k as f64 / 60.0 * std::f64::consts::TAU;
///         (3.0 * t.cos(), t.sin() + 0.3 * (3.0 * t).sin())
///     })
///     .collect();
/// let a = Contour::from_xy(&ellipse);
/// let b = a
///     .transformed(0.5, 2.0, nalgebra::Vector2::new(1.0, -4.0))
///     .rotate_start(15);
/// let pair = align(&a, &b, &AlignOptions::default().with_points(60)).unwrap();
/// // Point 15 of `a` is point 0 of `b`.
/// assert_eq!(pair.map_ab.apply(15), 0);
/// assert_eq!(pair.map_ba.apply(0), 15);
/// ```
pub fn align(a: &Contour, b: &Contour, options: &AlignOptions) -> Result<PairAlignment> {
    options.validate()?;
    let mut shapes = [a, b].map(|c| PreparedShape::new(String::new(), c, options));
    let matching = match_pairs(&mut shapes, &[(0, 1)], options, &NoProgress)?;
    let map_ab = matching
        .maps
        .get(0, 1)
        .expect("the pair was aligned")
        .clone();
    let map_ba = matching
        .maps
        .get(1, 0)
        .expect("the pair was aligned")
        .clone();
    let [a, b] = shapes;
    Ok(PairAlignment {
        reflected: !map_ab.preserves_orientation(b.shape.len()),
        cost: matching.costs[(0, 1)],
        elastic_cost: matching
            .elastic_costs
            .as_ref()
            .and_then(|c| c.get(0, 1).copied()),
        map_ab,
        map_ba,
        points_a: a.shape.points,
        points_b: b.shape.points,
        features: matching.front_end.features,
    })
}
