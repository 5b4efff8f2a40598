//! The shapes of a run: each outline resampled, its signal, and its ground truth on its points.

use crate::eval::Truth;
use crate::features::Signal;
use crate::io::Collection;
use crate::{resample, AlignOptions, Contour, Result, Shape};
use nalgebra::Point2;
use std::path::Path;

/// One shape ready for matching.
#[derive(Debug, Clone)]
pub struct PreparedShape {
    /// The shape's name (its file stem).
    pub name: String,
    /// The subfolder it was read from ([`crate::LoadOptions::recursive`]), if any.
    pub class: Option<String>,
    /// The file it was read from, relative to the collection folder (empty for a shape made
    /// in memory).
    pub source: std::path::PathBuf,
    /// The resampled outline.
    pub shape: Shape,
    /// The feature signal DTW aligns (scale-invariant curvature, at one or several scales, or
    /// with the turning function); under [`crate::Features::Auto`], the chosen front end's once
    /// [`crate::match_pairs`] has run.
    pub signal: Signal,
    /// Ground truth on the resampled points.
    pub truth: Truth,
}

impl PreparedShape {
    /// `contour` resampled to [`AlignOptions::points`] points with its signal, and no truth.
    pub fn new(name: String, contour: &Contour, options: &AlignOptions) -> PreparedShape {
        let shape = resample(contour, options.points);
        PreparedShape {
            signal: Signal::of(&shape, options.features, options.smoothing),
            name,
            class: None,
            source: std::path::PathBuf::new(),
            shape,
            truth: Truth::default(),
        }
    }
}

/// The shapes of a collection, prepared, and the names of their labels.
#[derive(Debug, Clone, Default)]
pub struct Prepared {
    /// The shapes, in the collection's (name) order.
    pub shapes: Vec<PreparedShape>,
    /// Label names, numbered as in [`Truth::labels`].
    pub label_names: Vec<String>,
}

/// Resamples each shape, computes its signal and moves its annotations onto its points.
///
/// # Complexity
/// O(V + N) per shape for V vertices and N points, plus the signal's smoothing.
pub fn prepare(collection: &Collection, options: &AlignOptions) -> Prepared {
    let mut label_names = Vec::new();
    let shapes = collection
        .shapes
        .iter()
        .map(|input| {
            let mut shape = PreparedShape::new(input.name.clone(), &input.contour, options);
            shape.class = input.class.clone();
            shape.source = input
                .path
                .strip_prefix(&collection.folder)
                .unwrap_or(&input.path)
                .to_path_buf();
            shape.truth = Truth::from_annotations(
                &shape.shape.points,
                input.labels.as_deref(),
                input.landmarks.as_deref(),
                &mut label_names,
            );
            shape
        })
        .collect();
    Prepared {
        shapes,
        label_names,
    }
}

/// Shapes given by their points (as in a `points/` folder), for improving or evaluating maps
/// computed elsewhere. The points are taken as equally spaced by arc length (as `run` and
/// `maps` write them), so the metric is uniform. When `truth` is given,
/// `truth/NAME.labels.csv` and `truth/NAME.landmarks.csv` are read where they exist.
///
/// # Errors
/// [`crate::Error::Io`] when `truth` cannot be listed; [`crate::Error::Input`] for an
/// unreadable annotation file or one without a shape.
pub fn shapes_from_points(
    points: Vec<(String, Vec<Point2<f64>>)>,
    truth: Option<&Path>,
) -> Result<Prepared> {
    if let Some(folder) = truth {
        let names: Vec<&str> = points.iter().map(|(name, _)| name.as_str()).collect();
        crate::io::check_truth_folder(folder, &names)?;
    }
    let mut label_names = Vec::new();
    let shapes = points
        .into_iter()
        .map(|(name, points)| {
            let contour = Contour::new(points.clone());
            let annotations = |suffix: &str| truth.map(|d| d.join(format!("{name}.{suffix}.csv")));
            let labels = annotations("labels")
                .filter(|p| p.is_file())
                .map(|p| crate::io::read_labels(&p, &contour))
                .transpose()?;
            let landmarks = annotations("landmarks")
                .filter(|p| p.is_file())
                .map(|p| crate::io::read_landmarks(&p, &contour))
                .transpose()?;
            let truth = Truth::from_annotations(
                &points,
                labels.as_deref(),
                landmarks.as_deref(),
                &mut label_names,
            );
            Ok(PreparedShape {
                name,
                class: None,
                source: std::path::PathBuf::new(),
                shape: Shape {
                    perimeter: contour.perimeter(),
                    points,
                },
                signal: Signal::Curvature(Vec::new()),
                truth,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Prepared {
        shapes,
        label_names,
    })
}
