//! Reading outlines and their annotations from files; [`load_collection`] reads a folder.
//!
//! A collection folder holds one outline file per shape, named by its stem, and optional
//! `NAME.labels.csv` / `NAME.landmarks.csv` annotations, recognised by their double suffix.
//! Other files are ignored; an outline or annotation file whose name is not valid UTF-8
//! cannot name a shape, so it is a bad file (an error, or with [`LoadOptions::skip_bad`] a
//! skipped one). Outline files, by extension (any case):
//!
//! | extension | reader | coordinates |
//! |---|---|---|
//! | `.svg`, `.svgz` | [`svg::read_svg`]: the outer boundary of what the drawing fills (of its strokes when nothing is filled) | the root `<svg>`'s user units, y down |
//! | `.csv`, `.txt` | [`read_polyline`]: `x,y` rows, closed implicitly, must not cross itself | as written |
//! | `.png`, `.gif`, `.bmp`, `.jpg`, `.jpeg` | [`silhouette::read_silhouette`]: the outer boundary of the largest foreground region (dark on light, light on dark with [`LoadOptions::invert`], or opaque on transparent) | pixels, y down, pixel centres at `(col + 0.5, row + 0.5)` |
//! | `.tps` | [`read_tps`] and [`tps_shapes`]: one shape per specimen, named by its `ID=` (else its `IMAGE=`), its outline its one curve (`CURVES=1` or `OUTLINES=1`), its landmarks `lm1`, `lm2`, … from `LM=` | tpsDig's, times `SCALE=`, y negated (tpsDig's y points up) |
//!
//! Every reader's errors name the file (and the line, for text formats) and say what is wrong.

mod annotations;
mod polyline;
mod silhouette;
mod simple;
mod svg;
mod sweep;
mod text;
mod tps;

pub use annotations::{
    parse_labels, parse_landmarks, read_labels, read_landmarks, MAX_ANNOTATION_DISTANCE,
};
pub use polyline::{outline_from_points, parse_polyline, read_polyline};
pub use silhouette::{contour_from_image, read_silhouette};
pub(crate) use simple::find_crossing;
pub use svg::{contour_from_svg, read_svg, SvgOptions};
pub use tps::{parse_tps, read_tps, tps_name, tps_shapes, write_tps, TpsSpecimen};

use crate::{Contour, Error, Result};
use nalgebra::Point2;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options for reading a collection.
#[derive(Debug, Clone, Default)]
#[non_exhaustive]
pub struct LoadOptions {
    /// How SVG files are flattened and cleaned.
    ///
    /// Default value: [`SvgOptions::default`].
    pub svg: SvgOptions,
    /// Leave out shapes whose files cannot be read, listing them in
    /// [`Collection::skipped`], instead of failing.
    ///
    /// Default value: false.
    pub skip_bad: bool,
    /// In silhouette images without transparency, take light pixels on a dark ground as the
    /// foreground instead of dark on light (see [`read_silhouette`]). Images with transparency
    /// always take what is opaque.
    ///
    /// Default value: false.
    pub invert: bool,
    /// Also read every subfolder, at any depth, taking the subfolder's path (e.g. `Bone`, or
    /// `birds/owls`) as each of its shapes' class ([`InputShape::class`]): the layout of
    /// datasets sorted by class, such as MPEG-7. Shapes are still named by their file stems,
    /// which must be unique over the whole tree. Hidden folders and contourmaps' own output
    /// folders are left out.
    ///
    /// Default value: false.
    pub recursive: bool,
}

impl LoadOptions {
    /// Sets [`LoadOptions::recursive`].
    pub fn with_recursive(mut self, value: bool) -> Self {
        self.recursive = value;
        self
    }

    /// Sets [`LoadOptions::svg`].
    pub fn with_svg(mut self, value: SvgOptions) -> Self {
        self.svg = value;
        self
    }

    /// Sets [`LoadOptions::skip_bad`].
    pub fn with_skip_bad(mut self, value: bool) -> Self {
        self.skip_bad = value;
        self
    }

    /// Sets [`LoadOptions::invert`].
    pub fn with_invert(mut self, value: bool) -> Self {
        self.invert = value;
        self
    }
}

/// One shape as read from its files.
#[derive(Debug, Clone)]
pub struct InputShape {
    /// The file stem.
    pub name: String,
    /// The subfolder the shape was read from, relative to the collection folder, with `/`
    /// between levels ([`LoadOptions::recursive`]); `None` at the top level.
    pub class: Option<String>,
    /// The outline file (empty for a shape made in memory).
    pub path: PathBuf,
    /// The outline, in the file's coordinates.
    pub contour: Contour,
    /// Labelled points from `NAME.labels.csv`.
    pub labels: Option<Vec<(Point2<f64>, String)>>,
    /// Named points from `NAME.landmarks.csv`.
    pub landmarks: Option<Vec<(String, Point2<f64>)>>,
}

impl InputShape {
    /// A shape made in memory: `contour` named `name`, without class, file or annotations.
    pub fn new(name: impl Into<String>, contour: Contour) -> InputShape {
        InputShape {
            name: name.into(),
            class: None,
            path: PathBuf::new(),
            contour,
            labels: None,
            landmarks: None,
        }
    }
}

/// The shapes of a folder, sorted by name.
#[derive(Debug, Clone)]
pub struct Collection {
    /// The folder read (empty for a collection made in memory).
    pub folder: PathBuf,
    /// The shapes, sorted by name.
    pub shapes: Vec<InputShape>,
    /// Shapes left out with [`LoadOptions::skip_bad`]: the file and the error message.
    pub skipped: Vec<(PathBuf, String)>,
}

impl Collection {
    /// A collection of shapes made in memory (or picked from another collection), sorted by
    /// name.
    ///
    /// # Panics
    /// When two shapes share a name (an internal error for shapes read from one folder, where
    /// [`load_collection`] refuses it).
    pub fn from_shapes(mut shapes: Vec<InputShape>) -> Collection {
        shapes.sort_by(|a, b| a.name.cmp(&b.name));
        assert!(
            shapes.windows(2).all(|w| w[0].name != w[1].name),
            "shape names are unique"
        );
        Collection {
            folder: PathBuf::new(),
            shapes,
            skipped: Vec::new(),
        }
    }

    /// `count` shapes taken class by class: the first shape (by name) of every class, then
    /// the second of every class, and so on, classes in name order (shapes without a class
    /// form one class). Any such subset mixes the classes, as a real collection would: what
    /// scale tests and benchmarks want of a subset.
    pub fn interleaved(&self, count: usize) -> Collection {
        let mut classes: BTreeMap<Option<&str>, Vec<&InputShape>> = BTreeMap::new();
        for shape in &self.shapes {
            classes
                .entry(shape.class.as_deref())
                .or_default()
                .push(shape);
        }
        let longest = classes.values().map(Vec::len).max().unwrap_or(0);
        let picked: Vec<InputShape> = (0..longest)
            .flat_map(|k| classes.values().filter_map(move |shapes| shapes.get(k)))
            .take(count)
            .map(|&shape| shape.clone())
            .collect();
        Collection {
            folder: self.folder.clone(),
            ..Collection::from_shapes(picked)
        }
    }
}

/// The kind of file a path is, by its (double) extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum FileKind {
    Svg,
    Polyline,
    Image,
    Tps,
    Labels,
    Landmarks,
}

fn classify(path: &Path) -> Option<(String, FileKind)> {
    let file = path.file_name()?.to_str()?;
    if file.starts_with('.') {
        return None;
    }
    let lower = file.to_lowercase();
    for (suffix, kind) in [
        (".labels.csv", FileKind::Labels),
        (".landmarks.csv", FileKind::Landmarks),
        (".svg", FileKind::Svg),
        (".svgz", FileKind::Svg),
        (".csv", FileKind::Polyline),
        (".txt", FileKind::Polyline),
        (".png", FileKind::Image),
        (".gif", FileKind::Image),
        (".bmp", FileKind::Image),
        (".jpg", FileKind::Image),
        (".jpeg", FileKind::Image),
        (".tps", FileKind::Tps),
    ] {
        if lower.ends_with(suffix) && lower.len() > suffix.len() {
            return Some((file[..file.len() - suffix.len()].to_string(), kind));
        }
    }
    None
}

/// The shape name of a file of a `points/` folder ([`crate::interop::read_points_folder`]):
/// `NAME.csv` (any case), not hidden and not an annotation (`NAME.labels.csv`,
/// `NAME.landmarks.csv`); `None` for any other file.
///
/// # Errors
/// [`Error::Input`] for a `.csv` whose name is not UTF-8 (a shape name must be text).
pub(crate) fn points_file_name(path: &Path) -> Result<Option<String>> {
    let lossy = path
        .file_name()
        .map(|f| f.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if path.file_name().and_then(|f| f.to_str()).is_none() && lossy.ends_with(".csv") {
        return Err(Error::input(
            path,
            "the file name is not valid UTF-8, so it cannot name a shape; rename it",
        ));
    }
    Ok(match classify(path) {
        Some((name, FileKind::Polyline)) if lossy.ends_with(".csv") => Some(name),
        _ => None,
    })
}

/// Checks a truth folder (`improve --truth`, `eval --truth`) for shapes `names`: it must be
/// readable, and every annotation in it (`NAME.labels.csv`, `NAME.landmarks.csv`) must be for
/// one of the shapes, as in a collection folder ([`load_collection`]).
///
/// # Errors
/// [`Error::Io`] when the folder cannot be listed (it does not exist, say);
/// [`Error::Input`] for an annotation without a shape, or one whose name is not UTF-8.
pub fn check_truth_folder(folder: &Path, names: &[&str]) -> Result<()> {
    let entries = std::fs::read_dir(folder).map_err(|e| Error::io(folder, e))?;
    for entry in entries {
        let path = entry.map_err(|e| Error::io(folder, e))?.path();
        if !path.is_file() {
            continue;
        }
        if let Some(file) = path.file_name().filter(|f| f.to_str().is_none()) {
            let lossy = PathBuf::from(file.to_string_lossy().into_owned());
            if matches!(
                classify(&lossy),
                Some((_, FileKind::Labels | FileKind::Landmarks))
            ) {
                return Err(Error::input(
                    &path,
                    "the file name is not valid UTF-8, so it cannot name a shape; rename it",
                ));
            }
            continue;
        }
        if let Some((name, FileKind::Labels | FileKind::Landmarks)) = classify(&path) {
            if !names.contains(&name.as_str()) {
                return Err(Error::input(
                    &path,
                    format!("annotation for {name:?}, but the points have no shape {name:?}"),
                ));
            }
        }
    }
    Ok(())
}

/// The outline extensions, as error messages list them.
const OUTLINE_EXTENSIONS: &str =
    ".svg, .svgz, .csv, .txt, .png, .gif, .bmp, .jpg, .jpeg or a .tps specimen";

/// Reads one outline file, choosing the reader by extension (see the module docs).
///
/// # Errors
/// [`Error::Input`] for an unsupported extension or unusable content, [`Error::Io`] when the
/// file cannot be read.
pub fn read_outline(path: &Path, options: &LoadOptions) -> Result<Contour> {
    match classify(path).map(|(_, kind)| kind) {
        Some(FileKind::Svg) => validate_outline(svg::read_svg(path, &options.svg)?, path),
        Some(FileKind::Polyline) => read_polyline(path),
        Some(FileKind::Image) => {
            validate_outline(silhouette::read_silhouette(path, options.invert)?, path)
        }
        _ => Err(Error::input(
            path,
            format!("not an outline file (expected {OUTLINE_EXTENSIONS})"),
        )),
    }
}

/// The largest coordinate magnitude an outline may have.
///
/// # Tolerance
///
/// The pipeline squares lengths and multiplies coordinates (perimeters, areas, nearest
/// points), which overflows `f64` past about 10¹⁵⁴; outlines must lie within ±10¹⁵⁰.
pub const MAX_COORDINATE: f64 = 1e150;

/// The smallest extent (the larger side of the bounding box) an outline may have, unless all
/// its points coincide.
///
/// # Tolerance
///
/// Squared lengths underflow `f64` below about 10⁻¹⁵⁴ (a square 10⁻³⁰⁰ wide would measure
/// zero); outlines must span more than 10⁻¹⁵⁰.
pub const MIN_EXTENT: f64 = 1e-150;

/// Refuses points whose scale the pipeline's arithmetic cannot measure (see
/// [`MAX_COORDINATE`] and [`MIN_EXTENT`]); points that all coincide pass, for the caller to
/// report as too few.
pub(crate) fn check_scale(points: &[Point2<f64>], path: &Path) -> Result<()> {
    let Some((lo, hi)) = Contour::new(points.to_vec()).bounding_box() else {
        return Ok(());
    };
    let magnitude = [lo.x, lo.y, hi.x, hi.y]
        .iter()
        .fold(0.0f64, |m, c| m.max(c.abs()));
    if magnitude > MAX_COORDINATE {
        return Err(Error::input(
            path,
            format!(
                "the outline's coordinates reach {magnitude:e}, beyond the ±{MAX_COORDINATE:e} \
                 whose squares f64 can hold; rescale it"
            ),
        ));
    }
    // Halves first, so that the difference cannot overflow.
    let extent = 2.0 * (hi.x / 2.0 - lo.x / 2.0).max(hi.y / 2.0 - lo.y / 2.0);
    if extent > 0.0 && extent < MIN_EXTENT {
        return Err(Error::input(
            path,
            format!(
                "the outline spans only {extent:e}, below the {MIN_EXTENT:e} whose squares f64 \
                 can hold; rescale it"
            ),
        ));
    }
    Ok(())
}

/// Cleans an outline read from `path`: drops repeated consecutive vertices (and a closing
/// vertex equal to the first), then checks it encloses an area.
///
/// Distinctness and area are measured relative to the outline's size, so its units do not
/// matter within the scales the pipeline can measure ([`MAX_COORDINATE`], [`MIN_EXTENT`]).
///
/// # Errors
/// [`Error::Input`] when the outline lies beyond those scales, when fewer than 3 distinct
/// points remain or the area is zero.
pub fn validate_outline(contour: Contour, path: &Path) -> Result<Contour> {
    check_scale(contour.points(), path)?;
    let size = contour.diameter();
    let contour = contour.dedup(1e-12 * size.max(f64::MIN_POSITIVE));
    if contour.len() < 3 {
        return Err(Error::input(
            path,
            format!(
                "outline has {} distinct point(s), need at least 3",
                contour.len()
            ),
        ));
    }
    if contour.signed_area().abs() <= 1e-12 * size * size {
        return Err(Error::input(
            path,
            "outline has zero area (all points on a line)",
        ));
    }
    Ok(contour)
}

/// Reads every shape of a collection folder, with its annotations, sorted by name; with
/// [`LoadOptions::recursive`], of its subfolders too.
///
/// # Errors
/// [`Error::Io`] when a folder cannot be listed; [`Error::DuplicateName`] when two outline
/// files share a stem; [`Error::Input`] for an annotation without an outline or any unreadable
/// file (unless [`LoadOptions::skip_bad`]); [`Error::TooFewShapes`] below three shapes (saying
/// how many subfolders were not read).
pub fn load_collection(folder: &Path, options: &LoadOptions) -> Result<Collection> {
    let mut files = Vec::new();
    let subfolders = list_files(folder, None, options.recursive, &mut files)?;
    let mut outlines: BTreeMap<String, (PathBuf, Option<String>)> = BTreeMap::new();
    let mut labels: BTreeMap<String, PathBuf> = BTreeMap::new();
    let mut landmarks: BTreeMap<String, PathBuf> = BTreeMap::new();
    let mut seen: BTreeMap<(String, FileKind), PathBuf> = BTreeMap::new();
    let mut tps_files = Vec::new();
    let mut skipped = Vec::new();
    for (class, path) in files {
        if let Some(file) = path.file_name().filter(|f| f.to_str().is_none()) {
            // A shape's name must be text; an outline or annotation file whose name is not
            // is a bad file like any other, not one to pass over in silence.
            let lossy = PathBuf::from(file.to_string_lossy().into_owned());
            if classify(&lossy).is_some() {
                let e = Error::input(
                    &path,
                    "the file name is not valid UTF-8, so it cannot name a shape; rename it",
                );
                if !options.skip_bad {
                    return Err(e);
                }
                skipped.push((path, e.full_message()));
            }
            continue;
        }
        let Some((name, kind)) = classify(&path) else {
            continue;
        };
        if kind == FileKind::Tps {
            tps_files.push((class, path));
            continue;
        }
        let kind_key = match kind {
            FileKind::Svg | FileKind::Polyline | FileKind::Image => FileKind::Svg,
            other => other,
        };
        if let Some(first) = seen.get(&(name.clone(), kind_key)) {
            let (first, second) = if *first < path {
                (first.clone(), path)
            } else {
                (path, first.clone())
            };
            return Err(Error::DuplicateName {
                name,
                first,
                second,
            });
        }
        seen.insert((name.clone(), kind_key), path.clone());
        match kind {
            FileKind::Svg | FileKind::Polyline | FileKind::Image | FileKind::Tps => {
                outlines.insert(name, (path, class));
            }
            FileKind::Labels => {
                labels.insert(name, path);
            }
            FileKind::Landmarks => {
                landmarks.insert(name, path);
            }
        }
    }
    let mut shapes = Vec::new();
    // A TPS file holds many shapes, named from inside it (see tps_shapes).
    let mut from_tps: BTreeMap<String, InputShape> = BTreeMap::new();
    for (class, path) in tps_files {
        let read = read_tps(&path).and_then(|specimens| tps_shapes(&specimens, &path));
        let read = match read {
            Ok(read) => read,
            Err(e) if options.skip_bad => {
                skipped.push((path, e.full_message()));
                continue;
            }
            Err(e) => return Err(e),
        };
        for shape in read {
            let other = outlines
                .get(&shape.name)
                .map(|(p, _)| p.clone())
                .or_else(|| from_tps.get(&shape.name).map(|s| s.path.clone()));
            if let Some(first) = other {
                return Err(Error::DuplicateName {
                    name: shape.name,
                    first,
                    second: path.clone(),
                });
            }
            from_tps.insert(
                shape.name.clone(),
                InputShape {
                    class: class.clone(),
                    ..shape
                },
            );
        }
    }
    for (name, path) in labels.iter().chain(&landmarks) {
        if !outlines.contains_key(name) && !from_tps.contains_key(name) {
            return Err(Error::input(
                path,
                format!(
                    "annotation for {name:?}, but there is no outline file {name}.* ({OUTLINE_EXTENSIONS})"
                ),
            ));
        }
    }
    for (name, mut shape) in from_tps {
        let annotated = (|| -> Result<()> {
            if let Some(p) = labels.get(&name) {
                shape.labels = Some(read_labels(p, &shape.contour)?);
            }
            if let Some(p) = landmarks.get(&name) {
                shape.landmarks = Some(read_landmarks(p, &shape.contour)?);
            }
            Ok(())
        })();
        match annotated {
            Ok(()) => shapes.push(shape),
            Err(e) if options.skip_bad => skipped.push((shape.path.clone(), e.full_message())),
            Err(e) => return Err(e),
        }
    }
    for (name, (path, class)) in outlines {
        match read_shape(
            &name,
            &path,
            labels.get(&name),
            landmarks.get(&name),
            options,
        ) {
            Ok(shape) => shapes.push(InputShape { class, ..shape }),
            Err(e) if options.skip_bad => skipped.push((path, e.full_message())),
            Err(e) => return Err(e),
        }
    }
    // TPS specimens came first: back to name order.
    shapes.sort_by(|a, b| a.name.cmp(&b.name));
    if shapes.len() < 3 {
        return Err(Error::TooFewShapes {
            folder: folder.to_path_buf(),
            found: shapes.len(),
            unread_subfolders: subfolders,
        });
    }
    Ok(Collection {
        folder: folder.to_path_buf(),
        shapes,
        skipped,
    })
}

/// Appends the files under `root` (in `class`, a subfolder path, or at the top) to `files`,
/// with their class, in name order; recurses into subfolders when `recursive`, leaving out
/// hidden folders and contourmaps' output folders. Returns how many subfolders were not
/// read.
fn list_files(
    root: &Path,
    class: Option<&str>,
    recursive: bool,
    files: &mut Vec<(Option<String>, PathBuf)>,
) -> Result<usize> {
    let folder = class.map_or_else(|| root.to_path_buf(), |c| root.join(c));
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&folder)
        .map_err(|e| Error::io(&folder, e))?
        .map(|entry| entry.map(|e| e.path()).map_err(|e| Error::io(&folder, e)))
        .collect::<Result<_>>()?;
    entries.sort();
    let mut unread = 0;
    for path in entries {
        if path.is_file() {
            files.push((class.map(str::to_string), path));
            continue;
        }
        let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        let is_output = path.join(crate::output::MANIFEST).is_file();
        if !path.is_dir() || name.starts_with('.') || is_output {
            continue;
        }
        if recursive {
            let sub = class.map_or_else(|| name.to_string(), |c| format!("{c}/{name}"));
            unread += list_files(root, Some(&sub), recursive, files)?;
        } else {
            unread += 1;
        }
    }
    Ok(unread)
}

fn read_shape(
    name: &str,
    path: &Path,
    labels: Option<&PathBuf>,
    landmarks: Option<&PathBuf>,
    options: &LoadOptions,
) -> Result<InputShape> {
    let contour = read_outline(path, options)?;
    let labels = labels.map(|p| read_labels(p, &contour)).transpose()?;
    let landmarks = landmarks.map(|p| read_landmarks(p, &contour)).transpose()?;
    Ok(InputShape {
        name: name.to_string(),
        class: None,
        path: path.to_path_buf(),
        contour,
        labels,
        landmarks,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classify_by_double_suffix() {
        let c = |s: &str| classify(Path::new(s));
        assert_eq!(c("a.svg"), Some(("a".into(), FileKind::Svg)));
        assert_eq!(c("b.labels.csv"), Some(("b".into(), FileKind::Labels)));
        assert_eq!(
            c("b.landmarks.csv"),
            Some(("b".into(), FileKind::Landmarks))
        );
        assert_eq!(c("x.y.TXT"), Some(("x.y".into(), FileKind::Polyline)));
        assert_eq!(c("z.svgz"), Some(("z".into(), FileKind::Svg)));
        for image in ["p.png", "p.GIF", "p.bmp", "p.jpg", "p.JPEG"] {
            assert_eq!(c(image), Some(("p".into(), FileKind::Image)), "{image}");
        }
        assert_eq!(c(".png"), None);
        assert_eq!(c("README.md"), None);
        assert_eq!(c(".hidden.csv"), None);
    }

    #[test]
    fn degenerate_outlines_are_rejected() {
        let p = Path::new("line.csv");
        let line = Contour::from_xy(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]);
        assert!(validate_outline(line, p)
            .unwrap_err()
            .to_string()
            .contains("zero area"));
        let two = Contour::from_xy(&[(0.0, 0.0), (1.0, 1.0), (1.0, 1.0), (0.0, 0.0)]);
        let e = validate_outline(two, p).unwrap_err().to_string();
        assert_eq!(
            e,
            "line.csv: outline has 2 distinct point(s), need at least 3"
        );
    }
}
