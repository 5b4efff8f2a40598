//! SVG outlines: the outer boundary of everything an SVG file paints, as one [`Contour`].
//!
//! The reader turns a drawing made of several overlapping filled parts (paths, rectangles,
//! circles, ellipses, polygons, `<use>` copies, nested groups with transforms, clip paths)
//! into the single closed curve that bounds what the drawing paints, which is what a shape
//! collection compares.
//!
//! # Steps
//!
//! 1. [usvg] parses the file (SVG 1.1 and most of SVG 2; gzipped `.svgz` too; an XML prolog
//!    and a DOCTYPE, internal entities included, are fine) and turns every basic shape and arc
//!    into lines and Bézier curves, with CSS (`style` attributes and `<style>` sheets),
//!    `<use>`, `<symbol>` and nested `<svg>` resolved.
//! 2. Every visible path with a fill is taken, with its absolute transform. Fills with zero
//!    opacity (or inside a group of zero opacity) count as invisible; any paint counts
//!    (colours, gradients, patterns, `currentColor`).
//! 3. Curves are flattened with lyon, to a tolerance relative to the drawing's size (see
//!    [`SvgOptions::tolerance`]).
//! 4. Each path's subpaths are resolved with that path's own fill rule (`nonzero` or
//!    `evenodd`) into simple polygons with holes, cut by the clip paths of the path and of
//!    its ancestors (each clip path is the union of its children with their `clip-rule`,
//!    itself cut by its own `clip-path`; intersections by [i_overlay]), then all paths are
//!    united.
//! 5. When that union has no area (line art drawn with `fill="none"` and a stroke, or
//!    paths whose only fill is degenerate), the strokes are outlined instead: tiny-skia's
//!    stroker turns each visible stroke into the region it paints (width, caps, joins,
//!    miter limit and dashes, in the path's own coordinates so that a transform scales the
//!    width too; when the dash patterns of all strokes would make more than 10,000 dashes
//!    together, every stroke is drawn solid),
//!    which is clipped the same way, and those regions are united. With
//!    [`SvgOptions::include_strokes`] strokes are added to the fills in any case.
//! 6. The largest connected part of the union is kept and its holes are dropped.
//!
//! # Coordinates
//!
//! Points are in the user units of the root `<svg>` element, that is in the coordinate system
//! its `viewBox` sets up, after every element's own `transform`; y points down, as in the
//! file. usvg 0.45 maps the `viewBox` onto the viewport (`width` × `height`, honouring
//! `preserveAspectRatio`) by wrapping the whole drawing in a group with that scale and
//! translation; the reader undoes that mapping, so `viewBox="-5 -5 10 10" width="500"` and
//! `viewBox="-5 -5 10 10" width="3cm"` give the same outline, with a point drawn at
//! `(-5, -5)` read as `(-5, -5)`. Without a `viewBox`, user units are the viewport's pixels
//! (also what the coordinates in the file say). These are the coordinates that annotation
//! files (`NAME.labels.csv`, `NAME.landmarks.csv`) next to an SVG are written in.
//!
//! # What is ignored
//!
//! - Strokes, while anything is filled (unless [`SvgOptions::include_strokes`]): a filled
//!   path's outline is its geometry, not widened by half its stroke.
//! - Text and images: a `<text>` element is skipped (the reader is built without fonts), and
//!   `<image>` references are never opened.
//! - Masks and filters: the geometry is taken unmasked and unfiltered, so a shape drawn
//!   through a mask counts whole.
//!
//! # Several parts
//!
//! The result is always one closed curve. When the union has separate parts, only the one
//! with the largest area is returned; the others are dropped, whether they are specks below
//! [`SvgOptions::speck_area`] or not. Holes (a window, the gap between a twin-boom aircraft's
//! booms) are always dropped: the outline is the outer boundary. Where two lobes of the
//! union meet at a single point, the outer boundary passes through that point twice: the
//! curve is closed and never crosses itself, but it may touch itself there (3 of 9,587
//! filled and line-art icons of Font Awesome, Bootstrap Icons and Tabler do).
//!
//! # Limits
//!
//! A hostile file of a few kilobytes could otherwise ask for more memory, stack or time than
//! there is, so the reader refuses, with an error naming the file and the budget, before
//! doing the work each bounds:
//!
//! - elements nested more than 1024 deep (usvg's limit; counted before parsing, as the XML
//!   parser recurses), more than 5 million XML nodes (usvg: 1 million after `<use>`
//!   expansion), more than 1,024 attributes on one element;
//! - entity references and text pieces that would make the XML parser copy more than 64 MiB
//!   (it copies a text node for every piece joined to it, so 4,000 references to one
//!   10,000-character entity took minutes);
//! - a `.svgz` that decompresses past [`SvgOptions::max_svgz_size`];
//! - a number beyond ±10⁹ in path data or a radius (usvg flattens arcs to an absolute
//!   tolerance, so a huge arc becomes billions of curves);
//! - more path segments than [`SvgOptions::max_segments`], with every `<use>` copy, clip
//!   path reference and marker expanded (an upper bound read from the XML, before usvg makes
//!   the copies), and again after flattening; and unions that would cut long edges into more
//!   than 4 × that many pieces;
//! - more crossings among the edges handed to the polygon unions than
//!   [`SvgOptions::max_crossings`] (counted by a sweep that stops at the budget);
//! - more than 10,000 clip regions.
//!
//! Dashes are limited without an error: past 10,000 dashes in all, strokes are drawn solid.
//! The budgets that a legitimate drawing could exceed are fields of [`SvgOptions`].

mod budget;
mod crossings;
mod geometry;
mod tree;

use std::path::Path;

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::simplify::SimplifyShape;
use i_overlay::float::single::SingleFloatOverlay;
use nalgebra::Point2;

use crate::{Contour, Error, Result};
use budget::Work;
use geometry::{bounds, flatten, ring_area, subpaths, Xy};
use tree::{Drawing, Painted, Stroked};

/// Options for reading SVG outlines.
///
/// ```
/// use contourmaps::io::SvgOptions;
/// let options = SvgOptions::default().with_tolerance(1e-3);
/// assert_eq!(options.tolerance, 1e-3);
/// assert_eq!(options.speck_area, 0.01);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SvgOptions {
    /// Flattening tolerance, as a fraction of the diagonal of the bounding box of all filled
    /// geometry (control points included, after transforms).
    ///
    /// # Tolerance
    ///
    /// The largest distance between a curve and the polyline that replaces it. With the
    /// default, a circle that is the whole drawing becomes a 64-gon. Values below `1e-6`
    /// are raised to it (usvg stores coordinates in `f32`, so finer flattening adds only
    /// noise); zero, negative and non-finite values are an error.
    ///
    /// Default value: `5e-4`.
    pub tolerance: f64,
    /// Separate parts with less than this fraction of the largest part's area are specks,
    /// dropped silently.
    ///
    /// Only the largest part is returned in any case (see the module docs), so this decides
    /// only which dropped parts count as specks rather than as real pieces of the drawing.
    ///
    /// Default value: `0.01`.
    pub speck_area: f64,
    /// Add the regions that strokes paint to the filled ones even when something is filled
    /// (without it, strokes count only when nothing is filled; see the module docs).
    ///
    /// Default value: false.
    pub include_strokes: bool,
    /// The most bytes a gzipped `.svgz` may decompress to.
    ///
    /// # Budget
    ///
    /// Decompression reads through this limit and stops past it, so a gzip bomb (1 MB that
    /// decompresses to a gigabyte) costs no more than this; a plain `.svg` is not limited
    /// (its size is the file's own). Past it, the error suggests decompressing the file.
    ///
    /// Default value: 64 MiB.
    pub max_svgz_size: usize,
    /// The most path segments the drawing may have, counted twice: the segments of its
    /// paths with every `<use>` copy and marker expanded, before usvg makes those copies (an
    /// upper bound from the XML, see the module docs), and then the line segments of all
    /// fills, stroke outlines and clip paths after flattening.
    ///
    /// # Budget
    ///
    /// Time and memory grow with segments (usvg's copies, the flattening, the unions): a 9 KB
    /// file of nested `<use>` copies asked for 10⁸ and took minutes and 7 GB. A detailed map
    /// or an engraving can need more than the default; no icon or outline comes near. The
    /// unions may also cut long edges into at most 4 × this many pieces in all (see the
    /// module docs).
    ///
    /// Default value: 2,000,000.
    pub max_segments: usize,
    /// The most crossings the polygon edges handed to the union may have, counted over the
    /// whole file before each union (edges that only touch or overlap do not count).
    ///
    /// # Budget
    ///
    /// The union splits every edge at every crossing, so its time and memory grow with them:
    /// a 40 KB stroked scribble whose line crosses itself everywhere (millions of crossings)
    /// took 44 s and 1.2 GB (filled, 4.9 s and 290 MB). The count stops at
    /// the budget, so refusing costs a fraction of a second. Overlapping filled parts cross a
    /// few times each; drawings of many overlapping strokes (line art read through its
    /// strokes) cross most.
    ///
    /// Default value: 250,000.
    pub max_crossings: usize,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions {
            tolerance: 5e-4,
            speck_area: 0.01,
            include_strokes: false,
            max_svgz_size: 64 << 20,
            max_segments: 2_000_000,
            max_crossings: 250_000,
        }
    }
}

impl SvgOptions {
    /// Sets [`SvgOptions::tolerance`].
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// Sets [`SvgOptions::speck_area`].
    pub fn with_speck_area(mut self, speck_area: f64) -> Self {
        self.speck_area = speck_area;
        self
    }

    /// Sets [`SvgOptions::include_strokes`].
    pub fn with_include_strokes(mut self, include_strokes: bool) -> Self {
        self.include_strokes = include_strokes;
        self
    }

    /// Sets [`SvgOptions::max_svgz_size`].
    pub fn with_max_svgz_size(mut self, value: usize) -> Self {
        self.max_svgz_size = value;
        self
    }

    /// Sets [`SvgOptions::max_segments`].
    pub fn with_max_segments(mut self, value: usize) -> Self {
        self.max_segments = value;
        self
    }

    /// Sets [`SvgOptions::max_crossings`].
    pub fn with_max_crossings(mut self, value: usize) -> Self {
        self.max_crossings = value;
        self
    }
}

/// Reads the outline of the shape the SVG file at `path` paints.
///
/// # Returns
///
/// The outer boundary of the largest filled part (of the largest stroked part when nothing
/// is filled), counter-clockwise (positive shoelace area in the file's y-down coordinates),
/// without repeated vertices, in the root `<svg>`'s user units (see the module docs).
///
/// # Errors
///
/// [`Error::Io`] when the file cannot be read, and the errors of [`contour_from_svg`].
pub fn read_svg(path: &Path, options: &SvgOptions) -> Result<Contour> {
    let data = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    contour_from_svg(&data, path, options)
}

/// Reads the outline of the shape that SVG (or gzipped SVGZ) bytes paint; `path` only names
/// the input in error messages.
///
/// # Returns
///
/// As [`read_svg`].
///
/// # Errors
///
/// [`Error::Input`] when the bytes are empty or not SVG (with usvg's reason), when nothing
/// is filled or stroked with any area, or when the outline has fewer than 3 distinct points;
/// [`Error::InvalidOption`] when `options.tolerance` is not a positive number.
///
/// # Examples
///
/// ```
/// use contourmaps::io::{contour_from_svg, SvgOptions};
/// let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">
///     <rect x="1" y="2" width="4" height="3"/></svg>"#;
/// let outline = contour_from_svg(svg, "rect.svg".as_ref(), &SvgOptions::default()).unwrap();
/// assert_eq!(outline.len(), 4);
/// assert!((outline.signed_area() - 12.0).abs() < 1e-4);
/// // Line art: nothing is filled, so the 2-unit-wide stroke is outlined.
/// let line = br#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">
///     <path d="M1 5 H9" fill="none" stroke="black" stroke-width="2"/></svg>"#;
/// let outline = contour_from_svg(line, "line.svg".as_ref(), &SvgOptions::default()).unwrap();
/// assert!((outline.signed_area() - 16.0).abs() < 1e-3);
/// ```
pub fn contour_from_svg(data: &[u8], path: &Path, options: &SvgOptions) -> Result<Contour> {
    if !(options.tolerance > 0.0 && options.tolerance.is_finite()) {
        return Err(Error::InvalidOption {
            option: "SvgOptions::tolerance",
            reason: format!("must be a positive number, got {}", options.tolerance),
        });
    }
    outline(data, options).map_err(|problem| Error::input(path, problem))
}

/// The whole pipeline, with problems as plain text for [`contour_from_svg`] to wrap.
fn outline(data: &[u8], options: &SvgOptions) -> std::result::Result<Contour, String> {
    let drawing = tree::parse(data, options)?;
    let mut work = Work::new(options.max_segments as u64, options.max_crossings as u64);
    let overflow = "the SVG's coordinates overflow after transforms";
    let mut union: Vec<Vec<Vec<Xy>>> = Vec::new();
    let mut diagonal = 0.0f64;
    if let Some(size) = diagonal_of(&drawing.fills, 0.0) {
        let size = size.ok_or(overflow)?;
        union = paint(
            &drawing,
            &drawing.fills,
            options.tolerance.max(1e-6) * size,
            &mut work,
        )?;
        diagonal = size;
    }
    let filled = largest_part(&union, options.speck_area).is_some();
    if !filled || options.include_strokes {
        let margin = drawing
            .strokes
            .iter()
            .map(|s| f64::from(s.stroke.width) * s.transform.max_scale())
            .fold(0.0, f64::max);
        let centrelines: Vec<Painted> = drawing
            .strokes
            .iter()
            .map(|s| Painted {
                rule: FillRule::NonZero,
                subpaths: subpaths(&s.data, &s.transform),
                clips: Vec::new(),
            })
            .collect();
        if let Some(size) = diagonal_of(&centrelines, margin) {
            let size = size.ok_or(overflow)?;
            let tolerance = options.tolerance.max(1e-6) * size;
            let outlines: Vec<Painted> = drawing
                .strokes
                .iter()
                .filter_map(|s| stroke_region(s, tolerance))
                .collect();
            let strokes = paint(&drawing, &outlines, tolerance, &mut work)?;
            union = if filled {
                let pieces: Vec<Vec<Xy>> = union.into_iter().chain(strokes).flatten().collect();
                work.before_union(&slices(&pieces))?;
                pieces.simplify_shape(FillRule::NonZero)
            } else {
                strokes
            };
            diagonal = diagonal.max(size);
        }
    }
    let (outer, _) = largest_part(&union, options.speck_area).ok_or(
        "the SVG has no filled area, and no stroke to outline instead \
         (only empty, invisible or clipped-away shapes; text and images are ignored)",
    )?;
    let points: Vec<Point2<f64>> = outer.iter().map(|&[x, y]| Point2::new(x, y)).collect();
    let contour = Contour::new(points).dedup(1e-9 * diagonal);
    if contour.len() < 3 {
        return Err(format!(
            "the outline has {} distinct points, need at least 3",
            contour.len()
        ));
    }
    Ok(contour.to_counter_clockwise())
}

/// Diagonal of the bounding box of every point of `paths` (control points included), grown
/// by `margin` on each side: `None` when there are no points or the box is a single point,
/// `Some(None)` when a point or the result is not finite.
fn diagonal_of(paths: &[Painted], margin: f64) -> Option<Option<f64>> {
    let (lo, hi, finite) = bounds(paths.iter().flat_map(|p| &p.subpaths));
    if lo[0] > hi[0] {
        return None;
    }
    let diagonal = (hi[0] - lo[0] + 2.0 * margin).hypot(hi[1] - lo[1] + 2.0 * margin);
    if !finite || !diagonal.is_finite() {
        return Some(None);
    }
    (diagonal > 0.0).then_some(Some(diagonal))
}

/// The union of the regions that `paths` paint, each cut by its clip paths, as i_overlay
/// shapes (outer boundary first, then holes).
fn paint(
    drawing: &Drawing,
    paths: &[Painted],
    tolerance: f64,
    work: &mut Work,
) -> std::result::Result<Vec<Vec<Vec<Xy>>>, String> {
    let mut cache = vec![None; drawing.clips.len()];
    let mut pieces: Vec<Vec<Xy>> = Vec::new();
    for path in paths {
        pieces.extend(clipped_region(path, drawing, tolerance, &mut cache, work)?);
    }
    if pieces.is_empty() {
        return Ok(Vec::new());
    }
    // i_overlay orients outer boundaries one way and holes the other, so the nonzero rule
    // over all pieces fills exactly the union of the paths' regions.
    work.before_union(&slices(&pieces))?;
    Ok(pieces.simplify_shape(FillRule::NonZero))
}

/// The rings as slices, for [`Work::before_union`].
fn slices(rings: &[Vec<Xy>]) -> Vec<&[Xy]> {
    rings.iter().map(Vec::as_slice).collect()
}

/// Clip regions computed so far, by index into [`Drawing::clips`].
type ClipCache = Vec<Option<Vec<Vec<Xy>>>>;

/// The region `path` paints, cut by its clip paths, as oriented contours.
fn clipped_region(
    path: &Painted,
    drawing: &Drawing,
    tolerance: f64,
    cache: &mut ClipCache,
    work: &mut Work,
) -> std::result::Result<Vec<Vec<Xy>>, String> {
    let region: Vec<Vec<Xy>> = fill_region(path, tolerance, work)?
        .into_iter()
        .flatten()
        .collect();
    cut(region, &path.clips, drawing, tolerance, cache, work)
}

/// `region` intersected with each of the clip paths `clips`.
fn cut(
    mut region: Vec<Vec<Xy>>,
    clips: &[usize],
    drawing: &Drawing,
    tolerance: f64,
    cache: &mut ClipCache,
    work: &mut Work,
) -> std::result::Result<Vec<Vec<Xy>>, String> {
    for &clip in clips {
        if region.is_empty() {
            break;
        }
        let mask = clip_region(clip, drawing, tolerance, cache, work)?;
        region = if mask.is_empty() {
            Vec::new()
        } else {
            let rings: Vec<&[Xy]> = region.iter().chain(&mask).map(Vec::as_slice).collect();
            work.before_union(&rings)?;
            region
                .overlay(&mask, OverlayRule::Intersect, FillRule::NonZero)
                .into_iter()
                .flatten()
                .collect()
        };
    }
    Ok(region)
}

/// The region of clip path `index`, computed once. A clip path only refers to clip paths
/// added before it (see `tree::add_clip`), so the recursion ends.
fn clip_region(
    index: usize,
    drawing: &Drawing,
    tolerance: f64,
    cache: &mut ClipCache,
    work: &mut Work,
) -> std::result::Result<Vec<Vec<Xy>>, String> {
    if let Some(region) = &cache[index] {
        return Ok(region.clone());
    }
    let clip = &drawing.clips[index];
    let mut pieces: Vec<Vec<Xy>> = Vec::new();
    for path in &clip.paths {
        pieces.extend(clipped_region(path, drawing, tolerance, cache, work)?);
    }
    let union: Vec<Vec<Xy>> = if pieces.is_empty() {
        Vec::new()
    } else {
        work.before_union(&slices(&pieces))?;
        pieces
            .simplify_shape(FillRule::NonZero)
            .into_iter()
            .flatten()
            .collect()
    };
    let region = cut(union, &clip.clips, drawing, tolerance, cache, work)?;
    cache[index] = Some(region.clone());
    Ok(region)
}

/// The region a stroke paints, as a nonzero-filled path in user units; `None` when tiny-skia
/// finds nothing to stroke.
///
/// # Tolerance
///
/// tiny-skia approximates offset curves within a quarter of `1 / resolution_scale` in the
/// path's own units; the scale is chosen so that this is `tolerance` in user units.
fn stroke_region(stroked: &Stroked, tolerance: f64) -> Option<Painted> {
    let scale = stroked.transform.max_scale();
    let resolution = (scale / (4.0 * tolerance)) as f32;
    if !(resolution.is_finite() && resolution > 0.0) {
        return None;
    }
    let dashed;
    let data = match &stroked.stroke.dash {
        Some(dash) => {
            dashed = stroked.data.dash(dash, resolution)?;
            &dashed
        }
        None => &stroked.data,
    };
    let outline = data.stroke(&stroked.stroke, resolution)?;
    Some(Painted {
        rule: FillRule::NonZero,
        subpaths: subpaths(&outline, &stroked.transform),
        clips: stroked.clips.clone(),
    })
}

/// The region a path fills, as i_overlay shapes (outer boundary first, then holes).
fn fill_region(
    fill: &Painted,
    tolerance: f64,
    work: &mut Work,
) -> std::result::Result<Vec<Vec<Vec<Xy>>>, String> {
    let mut rings: Vec<Vec<Xy>> = Vec::new();
    for subpath in &fill.subpaths {
        let ring = flatten(subpath, tolerance);
        work.flattened(ring.len())?;
        if ring.len() >= 3 {
            rings.push(ring);
        }
    }
    if rings.is_empty() {
        return Ok(Vec::new());
    }
    work.before_union(&slices(&rings))?;
    Ok(rings.simplify_shape(fill.rule))
}

/// The outer boundary of the largest part, with its area; `None` when no part has area.
///
/// Parts are measured by their outer boundary, holes included, so a ring-shaped part is as
/// large as the disc it outlines: the returned curve is an outer boundary either way.
fn largest_part(shapes: &[Vec<Vec<Xy>>], speck_area: f64) -> Option<(&[Xy], f64)> {
    let mut parts: Vec<(&[Xy], f64)> = shapes
        .iter()
        .filter_map(|shape| shape.first())
        .map(|outer| (outer.as_slice(), ring_area(outer)))
        .filter(|(_, area)| *area > 0.0 && area.is_finite())
        .collect();
    let largest = parts.iter().map(|(_, a)| *a).fold(0.0, f64::max);
    // Specks go first; what remains besides the largest part is dropped as well (module docs).
    parts.retain(|(_, area)| *area >= speck_area * largest);
    parts.into_iter().max_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const NS: &str = r#"xmlns="http://www.w3.org/2000/svg""#;

    fn read(body: &str, root: &str) -> Result<Contour> {
        let svg = format!("<svg {NS} {root}>{body}</svg>");
        contour_from_svg(
            svg.as_bytes(),
            Path::new("test.svg"),
            &SvgOptions::default(),
        )
    }

    fn outline_of(body: &str) -> Contour {
        read(body, r#"width="100" height="100""#).unwrap()
    }

    /// True when `contour` has a vertex within `tol` of every point of `expected`.
    fn has_vertices(contour: &Contour, expected: &[(f64, f64)], tol: f64) -> bool {
        expected.iter().all(|&(x, y)| {
            let p = Point2::new(x, y);
            contour.points().iter().any(|q| (q - p).norm() < tol)
        })
    }

    fn extremes(contour: &Contour) -> [f64; 4] {
        let (lo, hi) = contour.bounding_box().unwrap();
        [lo.x, lo.y, hi.x, hi.y]
    }

    fn assert_close(actual: f64, expected: f64, tol: f64) {
        assert!(
            (actual - expected).abs() <= tol,
            "{actual} differs from {expected} by more than {tol}"
        );
    }

    #[test]
    fn rect_in_transformed_group_gives_its_corners() {
        // scale(2) then translate(10, 20): the rect x 1..4, y 2..4 lands on x 12..18, y 24..28.
        let c = outline_of(
            r#"<g transform="translate(10 20) scale(2)"><rect x="1" y="2" width="3" height="2"/></g>"#,
        );
        assert_eq!(c.len(), 4);
        assert!(has_vertices(
            &c,
            &[(12.0, 24.0), (18.0, 24.0), (18.0, 28.0), (12.0, 28.0)],
            1e-4
        ));
        assert!(c.is_counter_clockwise());
        assert_close(c.signed_area(), 24.0, 1e-3);
    }

    #[test]
    fn circle_points_lie_at_the_radius() {
        let c = outline_of(r#"<circle cx="50" cy="40" r="30"/>"#);
        let centre = Point2::new(50.0, 40.0);
        // Tolerance: 5e-4 of the 84.9 diagonal is 0.042; chords fall inside the circle.
        for p in c.points() {
            assert_close((p - centre).norm(), 30.0, 0.05);
        }
        assert!(c.len() > 40);
        assert_close(c.signed_area(), PI * 900.0, PI * 900.0 * 2e-3);
    }

    #[test]
    fn arcs_and_implicit_relative_repeats() {
        // From (10, 40), `l` with two implicit repeats goes to (30,40), (30,60), (10,60); the
        // arc is the half circle of radius 10 about (10, 50) from (10,60) up to (10,40),
        // bulging out to x = 0 (sweep flag 1: increasing angle, clockwise on a y-down screen).
        let c = outline_of(r#"<path d="M10 40 l 20 0 0 20 -20 0 A 10 10 0 0 1 10 40 z"/>"#);
        let [x0, y0, x1, y1] = extremes(&c);
        assert_close(x0, 0.0, 0.05);
        assert_close(y0, 40.0, 1e-4);
        assert_close(x1, 30.0, 1e-4);
        assert_close(y1, 60.0, 1e-4);
        assert_close(c.signed_area(), 400.0 + PI * 50.0, 0.5);
    }

    #[test]
    fn quadratic_and_cubic_with_smooth_repeats() {
        // q and t: a parabola-bounded lens; s repeats a cubic's reflected control point.
        let c = outline_of(r#"<path d="M0 50 q 25 -40 50 0 t 50 0 L100 80 L0 80 z"/>"#);
        let [_, y0, _, y1] = extremes(&c);
        // The first quadratic peaks at y = 50 - 40/2 = 30; the smooth one dips to 70.
        assert_close(y0, 30.0, 0.05);
        assert_close(y1, 80.0, 1e-4);
        let lens = outline_of(r#"<path d="M0 50 C 0 0 50 0 50 50 S 100 100 100 50 V 90 H 0 Z"/>"#);
        let [_, top, _, _] = extremes(&lens);
        assert_close(top, 12.5, 0.05);
    }

    #[test]
    fn polygon_keeps_its_vertices() {
        let c = outline_of(r#"<polygon points="10,10 90,10 50,70"/>"#);
        assert_eq!(c.len(), 3);
        assert!(has_vertices(
            &c,
            &[(10.0, 10.0), (90.0, 10.0), (50.0, 70.0)],
            1e-4
        ));
        assert_close(c.signed_area(), 0.5 * 80.0 * 60.0, 1e-2);
    }

    #[test]
    fn evenodd_hole_and_speck_are_dropped() {
        let c = outline_of(
            r#"<path fill-rule="evenodd" d="M10 10 H90 V90 H10 Z M30 30 H70 V70 H30 Z"/>
               <rect x="95" y="95" width="2" height="2"/>"#,
        );
        assert_eq!(c.len(), 4);
        assert_close(c.signed_area(), 6400.0, 1e-2);
        assert!(has_vertices(&c, &[(10.0, 10.0), (90.0, 90.0)], 1e-4));
    }

    #[test]
    fn nonzero_same_direction_inner_square_is_not_a_hole() {
        let c = outline_of(r#"<path d="M10 10 H90 V90 H10 Z M30 30 H70 V70 H30 Z"/>"#);
        assert_close(c.signed_area(), 6400.0, 1e-2);
    }

    #[test]
    fn overlapping_rects_unite() {
        let c = outline_of(
            r#"<rect x="0" y="0" width="20" height="10" fill="red"/>
               <rect x="10" y="5" width="20" height="10" fill="blue"/>"#,
        );
        assert_eq!(c.len(), 8);
        assert_close(c.signed_area(), 200.0 + 200.0 - 50.0, 1e-2);
    }

    #[test]
    fn largest_of_separate_parts_is_kept() {
        let c =
            outline_of(r#"<rect width="10" height="10"/><rect x="20" width="20" height="10"/>"#);
        assert_close(c.signed_area(), 200.0, 1e-2);
        assert!(has_vertices(&c, &[(20.0, 0.0), (40.0, 10.0)], 1e-4));
    }

    #[test]
    fn viewbox_coordinates_are_user_units() {
        // The viewport is 10x larger than the viewBox and shifted: usvg's canvas would put the
        // rect at (200, 200)..(400, 300); the reader reports the file's own numbers.
        let rect = r#"<rect x="-10" y="-10" width="20" height="10"/>"#;
        for root in [
            r#"viewBox="-30 -30 60 60" width="600" height="600""#,
            r#"viewBox="-30 -30 60 60" width="5cm" height="3cm" preserveAspectRatio="xMaxYMin slice""#,
            r#"viewBox="-30 -30 60 60""#,
        ] {
            let c = read(rect, root).unwrap();
            assert!(
                has_vertices(&c, &[(-10.0, -10.0), (10.0, 0.0)], 1e-3),
                "{root}"
            );
        }
        // A nested <svg> with its own viewBox is an ordinary transform (2x here).
        let nested = r#"<svg x="5" y="5" width="20" height="20" viewBox="0 0 10 10"><rect width="10" height="10"/></svg>"#;
        let c = read(nested, r#"viewBox="0 0 100 100" width="50" height="50""#).unwrap();
        assert!(has_vertices(&c, &[(5.0, 5.0), (25.0, 25.0)], 1e-3));
    }

    #[test]
    fn unfilled_and_invisible_paths_are_ignored() {
        let c = outline_of(
            r#"<rect x="10" y="10" width="10" height="10"/>
               <path d="M0 0 H100 V100 H0 Z" fill="none" stroke="black" stroke-width="5"/>
               <rect width="90" height="90" fill-opacity="0"/>
               <rect width="90" height="90" visibility="hidden"/>
               <g opacity="0"><rect width="80" height="80"/></g>"#,
        );
        assert_close(c.signed_area(), 100.0, 1e-3);
    }

    #[test]
    fn clockwise_input_comes_out_counter_clockwise_without_repeats() {
        let c = outline_of(r#"<path d="M0 0 L0 10 L0 10 L10 10 L10 0 Z"/>"#);
        assert!(c.is_counter_clockwise());
        assert_eq!(c.len(), 4);
    }

    #[test]
    fn bad_input_is_an_error_naming_the_problem() {
        let err = |data: &[u8]| {
            contour_from_svg(data, Path::new("bad.svg"), &SvgOptions::default())
                .unwrap_err()
                .to_string()
        };
        assert!(err(b"\x00\xffgarbage").contains("not a readable SVG"));
        assert!(err(b"<svg").contains("not a readable SVG"));
        assert!(err(b"").contains("bad.svg"));
        let hidden =
            format!(r#"<svg {NS}><path d="M0 0 L10 10" stroke="black" stroke-opacity="0"/></svg>"#);
        assert!(err(hidden.as_bytes()).contains("no filled area"));
        assert!(err(b" \n").ends_with("bad.svg: the file is empty, not an SVG"));
        let flat = format!(r#"<svg {NS}><path d="M0 0 L10 10 L20 20 Z"/></svg>"#);
        assert!(err(flat.as_bytes()).contains("no filled area"));
        let empty = format!(r#"<svg {NS} width="10" height="10"></svg>"#);
        assert!(err(empty.as_bytes()).contains("no filled area"));
        let options = SvgOptions::default().with_tolerance(0.0);
        let svg = format!(r#"<svg {NS}><rect width="1" height="1"/></svg>"#);
        assert!(contour_from_svg(svg.as_bytes(), Path::new("x.svg"), &options).is_err());
    }
}
