//! contourmaps: dense, consistent point-to-point correspondences across a collection of
//! closed 2D outlines, after Nguyen, Ben-Chen, Welnicka, Ye and Guibas, "An Optimization
//! Approach to Improving Collections of Shape Maps" (SGP 2011).
//!
//! # Two outlines
//!
//! [`align()`] resamples two outlines, describes them by curvature (or a richer signal,
//! [`Features`]) and matches them by exact cyclic dynamic time warping:
//!
//! ```
//! use contourmaps::{align, AlignOptions, Contour};
//! // An L of perimeter 8, and the same L started at its second corner, 2 along.
//! let l = Contour::from_xy(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)]);
//! let pair = align(&l, &l.rotate_start(1), &AlignOptions::default().with_points(32)).unwrap();
//! // 32 points, 4 per unit of length: point 8 of the first is point 0 of the second.
//! assert_eq!(pair.map_ab.apply(8), 0);
//! assert_eq!(pair.map_ba.apply(0), 8);
//! ```
//!
//! # A collection
//!
//! A run is five stages, each one call with its own options:
//!
//! 1. [`load_collection`] reads a folder of outlines (SVG, polylines, silhouette images) and
//!    their annotations ([`LoadOptions`]);
//! 2. [`prepare`] resamples every shape and computes its signal ([`AlignOptions`]);
//! 3. [`neighbor_pairs`] picks the pairs to match (all, or a sparse graph), and [`match_pairs`]
//!    aligns them by cyclic DTW (and, with [`Refine::Elastic`], refines each pair's maps on
//!    the outlines themselves, [`refine_pair`]);
//! 4. [`improve`] runs Algorithm 1 (3-cycle costs, the LP of Problem 2, shortest paths,
//!    composition) to replace bad maps by compositions of good ones ([`ImproveOptions`]);
//! 5. [`evaluate`] measures accuracy against labels and landmarks.
//!
//! [`run`] does all five ([`RunOptions`] holds each stage's options), and [`write_run`] and
//! [`render::render_run`] write the command line's files and pictures.
//!
//! ```
//! use contourmaps::{run, Contour, Collection, InputShape, NoProgress, RunOptions};
//! // Three wobbly stars, each started at a different vertex.
//! let star = |phase: f64, start: usize| {
//!     let points: Vec<(f64, f64)> = (0..40)
//!         .map(|k| {
//!             let t = k as f64 / 40.0 * std::f64::consts::TAU;
//!             let r = 3.0 + (3.0 * t).cos() + 0.2 * (5.0 * t + phase).sin();
//!             (r * t.cos(), r * t.sin())
//!         })
//!         .collect();
//!     Contour::from_xy(&points).rotate_start(start)
//! };
//! let shapes = (0..3)
//!     .map(|s| InputShape::new(format!("star{s}"), star(s as f64, 5 * s)))
//!     .collect();
//! let collection = Collection::from_shapes(shapes);
//! let result = run(&collection, &RunOptions::default(), &NoProgress).unwrap();
//! let last = result.improvement.iterations.last().unwrap();
//! assert!(last.consistency <= result.improvement.iterations[0].consistency);
//! ```
//!
//! The optimizer knows nothing about curves: it sees point sets, a [`Metric`] per shape and
//! maps, so maps from any method can be improved ([`improve`], [`run_on_maps`]).
//!
//! The namespaces [`dtw`], [`io`], [`consistency`], [`features`], [`front_end`], [`output`]
//! and [`render`] hold the stages' parts, for those who need one alone.

mod align;
mod collection;
pub mod consistency;
mod contour;
mod curvature;
pub mod dtw;
mod elastic;
mod error;
mod eval;
pub mod features;
mod final_maps;
pub mod front_end;
mod interop;
pub mod io;
mod map;
mod metric;
mod morphometrics;
mod neighbors;
pub mod output;
mod pairs;
mod pipeline;
mod planar_fit;
mod progress;
pub mod render;
mod resample;
mod structure;
mod trust;

pub use align::{align, AlignOptions, PairAlignment};
pub use collection::MapCollection;
pub use consistency::{improve, ImproveOptions, Improvement, Iteration, Method, StopReason};
pub use contour::Contour;
pub use curvature::{curvature, curvature_per_length};
pub use elastic::{
    refine_pair, refine_pairs, ElasticAlignment, ElasticOptions, Refine, Refinement,
};
pub use error::{Error, Result};
pub use eval::{evaluate, Accuracy, Stats, Truth};
pub use features::Features;
pub use final_maps::FinalMaps;
pub use interop::{check_improvable, read_maps, read_points_folder, write_maps_csv};
pub use io::{
    load_collection, parse_tps, read_outline, read_tps, write_tps, Collection, InputShape,
    LoadOptions, TpsSpecimen,
};
pub use map::ContourMap;
pub use metric::Metric;
pub use morphometrics::{
    circular_median, procrustes, propagate_labels, propagate_landmarks, semilandmarks,
    Corresponded, Morphometrics, MorphometricsOptions, Pca, Procrustes, Reference,
    TransferredLabels, TransferredLandmark, GPA_MAX_ITERATIONS, GPA_TOLERANCE, MEDOID_CANDIDATES,
    MEDOID_JUDGES, PCA_MAX_COMPONENTS,
};
pub use output::{write_run, Staging};
pub use pairs::PairTable;
pub use pipeline::{
    accuracy_sample, auto_sample, compare, match_pairs, neighbor_pairs, prepare, run, run_on_maps,
    shapes_from_points, usage_sample, AccuracyPairs, Comparison, Matching, Prepared, PreparedShape,
    RunOptions, RunResult, Timings, UsageSources, ACCURACY_SAMPLE, AUTO_SAMPLE,
    DEFAULT_COMPLETE_LIMIT, USAGE_SAMPLE,
};
pub use progress::{NoProgress, Progress};
pub use resample::{resample, Shape};
pub use trust::{
    assess_trust, settling_landmark, Flag, SecondSolution, ShapeTrust, Trust, TrustOptions,
    CONGRUENT_EXCESS, MAX_SYMMETRY_ORDERS, OVERTURNED,
};

/// The README's Rust example, compiled and run as a doctest so that it cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
