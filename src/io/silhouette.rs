//! Silhouette images: the outer boundary of the largest foreground region of a PNG, GIF, BMP
//! or JPEG, traced with sub-pixel accuracy.
//!
//! # Steps
//!
//! 1. The image is decoded (the first frame of an animated GIF) and every pixel gets a
//!    foreground level in `[0, 1]`:
//!    - with an alpha channel that has any transparent or translucent pixel, the level is the
//!      opacity and the threshold is `0.5`: opaque on transparent;
//!    - otherwise the level is the darkness, `1 − luminance` (Rec. 709 weights), and the
//!      threshold is Otsu's, which best separates the two classes of grey levels: dark on
//!      light. [`contour_from_image`]'s `invert` (the CLI's `--invert`) makes it the
//!      lightness, for light shapes on a dark ground. `invert` does not apply to images
//!      with transparency, whose foreground is always what is opaque.
//! 2. Pixels above the threshold are foreground. The largest 8-connected foreground
//!    component is kept (the first in row-major order on ties); the others are dropped.
//! 3. Its holes (background not 4-connected to the image border) are filled.
//! 4. The outer boundary is traced by marching squares on the levels, one vertex where each
//!    boundary edge between two pixel centres crosses the threshold, placed by linear
//!    interpolation between the two levels. Diagonal foreground neighbours count as joined,
//!    as the 8-connectivity of step 2 says, so the result is a single simple closed curve.
//!    An anti-aliased edge is thus found within a small fraction of a pixel, not as a
//!    staircase of pixel corners. The image is padded with one pixel of background (level 0)
//!    on every side, so a shape that touches the border is closed there, about on the
//!    image's edge (exactly on it for a fully dark, or opaque, border pixel).
//!
//! # Coordinates
//!
//! Pixel coordinates, x to the right and y down, with pixel `(col, row)` covering the unit
//! square `[col, col + 1] × [row, row + 1]`: its centre is `(col + 0.5, row + 0.5)`. This is
//! the frame of an SVG drawn with `viewBox="0 0 W H"` and rasterized at one user unit per
//! pixel (tiny-skia, resvg, browsers), so such an SVG and its rendering give nearly the same
//! outline (within a fraction of a pixel, minus the rounding of sharp corners). Annotation
//! files beside an image are in these coordinates.

use std::path::Path;

use image::{DynamicImage, ImageReader};
use nalgebra::Point2;

use crate::{Contour, Error, Result};

/// The smallest foreground component, in pixels, that can make an outline.
pub const MIN_FOREGROUND_PIXELS: usize = 3;

/// Reads the outline of the largest foreground region of the image file at `path`.
///
/// # Errors
///
/// [`Error::Io`] when the file cannot be read, and the errors of [`contour_from_image`].
pub fn read_silhouette(path: &Path, invert: bool) -> Result<Contour> {
    let data = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    contour_from_image(&data, path, invert)
}

/// Reads the outline of the largest foreground region of encoded image bytes (the format is
/// guessed from the content); `path` only names the input in error messages.
///
/// # Arguments
///
/// * `invert`: for images without transparency, take light pixels as foreground instead of
///   dark ones.
///
/// # Returns
///
/// The outer boundary of the largest 8-connected foreground component, holes filled,
/// counter-clockwise (positive shoelace area in the y-down pixel frame of the module docs).
///
/// # Errors
///
/// [`Error::Input`] naming `path` when the bytes are not a decodable PNG, GIF, BMP or JPEG,
/// when the image has more than 25 million pixels or more pixels per byte of the file than
/// 16,384 (2,048 for JPEG: a small file claiming a huge image is refused before it is
/// decoded), when it has no foreground or is all foreground, when the largest foreground
/// component has fewer than 3 pixels, or when its outline would have more than 2 million
/// vertices.
///
/// # Complexity
///
/// O(width × height) time and memory (about 20 bytes a pixel, at most 25 million pixels).
///
/// # Examples
///
/// ```
/// use contourmaps::io::contour_from_image;
/// // A black 4x2-pixel bar on a white 6x6 image, encoded as PNG.
/// let mut img = image::GrayImage::from_pixel(6, 6, image::Luma([255]));
/// for y in 2..4 { for x in 1..5 { img.put_pixel(x, y, image::Luma([0])); } }
/// let mut png = Vec::new();
/// img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
/// let outline = contour_from_image(&png, "bar.png".as_ref(), false).unwrap();
/// // The 4x2-pixel bar: its boundary runs halfway between foreground and background centres.
/// let (lo, hi) = outline.bounding_box().unwrap();
/// assert!((lo.x - 1.0).abs() < 1e-9 && (hi.x - 5.0).abs() < 1e-9);
/// assert!((lo.y - 2.0).abs() < 1e-9 && (hi.y - 4.0).abs() < 1e-9);
/// ```
pub fn contour_from_image(data: &[u8], path: &Path, invert: bool) -> Result<Contour> {
    let image = decode(data).map_err(|problem| Error::input(path, problem))?;
    let field = Levels::from_image(&image, invert);
    trace(&field).map_err(|problem| Error::input(path, problem))
}

/// The most pixels an image may have: tracing takes about 20 bytes per pixel.
pub const MAX_PIXELS: u64 = 25_000_000;

/// The most pixels a PNG, GIF or BMP may have per byte of its file.
///
/// # Budget
///
/// Reading costs time and memory per pixel (about 0.1 µs and 20 bytes), whatever the file's
/// size, so a small file that claims many pixels is a bomb: the fuzzer made a 723-byte JPEG
/// of 65517 × 246 pixels (a truncated stream the decoder fills in) that took 4 s to read.
/// The best compression real images reach is far below this: a 1-bit PNG of a blank page
/// about 8,000 pixels a byte, GIF's LZW about 3,000, BMP's run lengths 127.
pub const MAX_PIXELS_PER_BYTE: u64 = 16_384;

/// The most pixels a JPEG may have per byte of its file.
///
/// # Budget
///
/// A JPEG spends a few bits on every 8 × 8 block even where the image is flat, so real
/// JPEGs have at most a few hundred pixels a byte (see [`MAX_PIXELS_PER_BYTE`]).
pub const MAX_JPEG_PIXELS_PER_BYTE: u64 = 2_048;

fn decode(data: &[u8]) -> std::result::Result<DynamicImage, String> {
    if data.is_empty() {
        return Err("the file is empty, not an image".into());
    }
    let reader = || {
        ImageReader::new(std::io::Cursor::new(data))
            .with_guessed_format()
            .map_err(|e| format!("not a decodable image: {e}"))
    };
    if reader()?.format().is_none() {
        return Err(
            "not a decodable image: unknown format (expected PNG, GIF, BMP or JPEG)".into(),
        );
    }
    let (width, height) = reader()?
        .into_dimensions()
        .map_err(|e| format!("not a decodable image: {e}"))?;
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(format!(
            "the image is {width} x {height} pixels, more than the {} megapixels a silhouette may have; scale it down",
            MAX_PIXELS / 1_000_000
        ));
    }
    let format = reader()?.format();
    let per_byte = if format == Some(image::ImageFormat::Jpeg) {
        MAX_JPEG_PIXELS_PER_BYTE
    } else {
        MAX_PIXELS_PER_BYTE
    };
    if u64::from(width) * u64::from(height) > per_byte * data.len() as u64 {
        return Err(format!(
            "the image claims {width} x {height} pixels from only {} bytes, more than the {per_byte} \
             pixels per byte that any real image of its format compresses to; is it truncated?",
            data.len()
        ));
    }
    let mut reader = reader()?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(512 << 20);
    reader.limits(limits);
    reader
        .decode()
        .map_err(|e| format!("not a decodable image: {e}"))
}

/// Foreground levels in `[0, 1]`, row-major, with the threshold above which a pixel is
/// foreground.
struct Levels {
    width: usize,
    height: usize,
    level: Vec<f32>,
    threshold: f32,
    /// Which rule chose the foreground, for error messages.
    rule: &'static str,
}

impl Levels {
    fn from_image(image: &DynamicImage, invert: bool) -> Levels {
        let (width, height) = (image.width() as usize, image.height() as usize);
        let pixels = image.to_luma_alpha16();
        let translucent = image.color().has_alpha() && pixels.pixels().any(|p| p.0[1] < u16::MAX);
        let max = f32::from(u16::MAX);
        if translucent {
            let level = pixels.pixels().map(|p| f32::from(p.0[1]) / max).collect();
            return Levels {
                width,
                height,
                level,
                threshold: 0.5,
                rule: "opaque on transparent",
            };
        }
        let level: Vec<f32> = pixels
            .pixels()
            .map(|p| {
                let light = f32::from(p.0[0]) / max;
                if invert {
                    light
                } else {
                    1.0 - light
                }
            })
            .collect();
        let threshold = otsu(&level);
        Levels {
            width,
            height,
            level,
            threshold,
            rule: if invert {
                "light on dark"
            } else {
                "dark on light"
            },
        }
    }
}

/// Otsu's threshold on 256 bins of `levels`: the boundary between two bins that maximizes
/// the between-class variance, the middle of the best run of bins on ties (so a two-tone
/// image splits halfway). A single-bin histogram gets `0.5`.
fn otsu(levels: &[f32]) -> f32 {
    let mut histogram = [0u64; 256];
    for &v in levels {
        histogram[(v * 255.0).round().clamp(0.0, 255.0) as usize] += 1;
    }
    let total = levels.len() as f64;
    let sum: f64 = (0..256).map(|k| k as f64 * histogram[k] as f64).sum();
    let (mut below, mut below_sum) = (0.0, 0.0);
    let mut best = (f64::NEG_INFINITY, 0usize, 0usize);
    // Threshold k: bins 0..=k are background.
    for (k, &count) in histogram.iter().enumerate().take(255) {
        below += count as f64;
        below_sum += k as f64 * count as f64;
        let above = total - below;
        if below == 0.0 || above == 0.0 {
            continue;
        }
        let (mean_below, mean_above) = (below_sum / below, (sum - below_sum) / above);
        let variance = below * above * (mean_below - mean_above).powi(2);
        // Relative tie tolerance: the sums are exact integers below 2^53 for any real image.
        if variance > best.0 * (1.0 + 1e-12) {
            best = (variance, k, k);
        } else if (variance - best.0).abs() <= 1e-12 * best.0 {
            best.2 = k;
        }
    }
    if best.0 == f64::NEG_INFINITY {
        return 0.5;
    }
    ((best.1 + best.2) as f32 * 0.5 + 0.5) / 255.0
}

/// Steps 2 to 4 of the module docs.
fn trace(field: &Levels) -> std::result::Result<Contour, String> {
    let (w, h) = (field.width, field.height);
    let foreground: Vec<bool> = field.level.iter().map(|&v| v > field.threshold).collect();
    let count = foreground.iter().filter(|&&f| f).count();
    if count == 0 {
        return Err(format!(
            "the image has no foreground ({}, threshold {:.3}): is it blank, or does it need --invert?",
            field.rule, field.threshold
        ));
    }
    if count == w * h {
        return Err(format!(
            "the image is all foreground ({}, threshold {:.3}): is it a flat colour, or does it need --invert?",
            field.rule, field.threshold
        ));
    }
    let component = largest_component(&foreground, w, h);
    let size = component.iter().filter(|&&c| c).count();
    if size < MIN_FOREGROUND_PIXELS {
        return Err(format!(
            "the largest foreground region has {size} pixel(s), need at least {MIN_FOREGROUND_PIXELS}"
        ));
    }
    let border = border_share(&component, w, h);
    if border >= MAX_BORDER_SHARE {
        let hint = match field.rule {
            "light on dark" => "is the shape dark on a light ground? then read it without --invert",
            "dark on light" => "is the shape light on a dark ground? then read it with --invert",
            _ => {
                "the opaque pixels reach the border: crop the image or make its ground transparent"
            }
        };
        return Err(format!(
            "the outline runs along the image border ({:.0}% of the border's pixels are \
             foreground, {}, threshold {:.3}): the ground was taken for the shape; {hint}",
            100.0 * border,
            field.rule,
            field.threshold
        ));
    }
    // The padded grid: one background pixel around the image.
    let (pw, ph) = (w + 2, h + 2);
    let mut region = vec![false; pw * ph];
    let mut value = vec![0f32; pw * ph];
    for y in 0..h {
        for x in 0..w {
            let (k, pk) = (y * w + x, (y + 1) * pw + x + 1);
            region[pk] = component[k];
            // Foreground outside the component (never 8-adjacent to it) counts as background.
            value[pk] = if component[k] || !foreground[k] {
                field.level[k]
            } else {
                0.0
            };
        }
    }
    fill_holes(&mut region, &mut value, pw, ph);
    let ring = march(&region, &value, field.threshold, pw, ph)?;
    let contour = Contour::new(ring).dedup(1e-9);
    if contour.len() < 3 || contour.signed_area().abs() <= 0.0 {
        return Err("the foreground region has no area".into());
    }
    Ok(contour.to_counter_clockwise())
}

/// A region that covers at least this share of the image's border pixels is the ground, not a
/// shape: a silhouette may touch the border where it was cropped, but not run along most of it
/// (light-on-dark images read without `--invert` trace the image frame).
const MAX_BORDER_SHARE: f64 = 0.5;

/// The share of the image's border pixels that `region` covers.
fn border_share(region: &[bool], w: usize, h: usize) -> f64 {
    let border: Vec<usize> = (0..w)
        .flat_map(|x| [x, (h - 1) * w + x])
        .chain((1..h.saturating_sub(1)).flat_map(|y| [y * w, y * w + w - 1]))
        .collect();
    let mut cells = border;
    cells.sort_unstable();
    cells.dedup();
    cells.iter().filter(|&&k| region[k]).count() as f64 / cells.len().max(1) as f64
}

/// The largest 8-connected component of `foreground` (first in row-major order on ties).
fn largest_component(foreground: &[bool], w: usize, h: usize) -> Vec<bool> {
    let mut label = vec![0u32; w * h];
    let mut best = (0usize, 0u32);
    let mut next = 0u32;
    let mut stack = Vec::new();
    for start in 0..w * h {
        if !foreground[start] || label[start] != 0 {
            continue;
        }
        next += 1;
        label[start] = next;
        stack.push(start);
        let mut size = 0;
        while let Some(k) = stack.pop() {
            size += 1;
            let (x, y) = (k % w, k / w);
            for ny in y.saturating_sub(1)..=(y + 1).min(h - 1) {
                for nx in x.saturating_sub(1)..=(x + 1).min(w - 1) {
                    let n = ny * w + nx;
                    if foreground[n] && label[n] == 0 {
                        label[n] = next;
                        stack.push(n);
                    }
                }
            }
        }
        if size > best.0 {
            best = (size, next);
        }
    }
    label.iter().map(|&l| l == best.1 && l != 0).collect()
}

/// Marks as region (level 1) every pixel of the padded grid that is not 4-connected to its
/// border through non-region pixels.
fn fill_holes(region: &mut [bool], value: &mut [f32], pw: usize, ph: usize) {
    let mut outside = vec![false; pw * ph];
    let mut stack = vec![0usize];
    outside[0] = true;
    while let Some(k) = stack.pop() {
        let (x, y) = (k % pw, k / pw);
        let neighbours = [
            (x > 0).then(|| k - 1),
            (x + 1 < pw).then(|| k + 1),
            (y > 0).then(|| k - pw),
            (y + 1 < ph).then(|| k + pw),
        ];
        for n in neighbours.into_iter().flatten() {
            if !region[n] && !outside[n] {
                outside[n] = true;
                stack.push(n);
            }
        }
    }
    for k in 0..pw * ph {
        if !outside[k] && !region[k] {
            region[k] = true;
            value[k] = 1.0;
        }
    }
}

/// The most vertices a traced outline may have: one per boundary edge between a region
/// pixel and an outside one.
///
/// # Budget
///
/// The trace walks the boundary once, so time and memory grow with its length (16 bytes a
/// vertex, 32 MB at the limit), which in a 25-megapixel image can reach 50 million: a
/// 5000 × 5000 comb of one-pixel teeth (32 KB as PNG) would make 25 million vertices. A
/// silhouette's outline has some thousands; past this the image is refused, to be scaled
/// down.
pub const MAX_BOUNDARY: usize = 2_000_000;

/// Marching squares over the padded grid: the boundary of `region` as one ring, vertices
/// interpolated at `threshold` on the edges between a region sample and an outside one.
///
/// The cell with top-left sample `(i, j)` has corners TL, TR, BR, BL (in that cyclic order)
/// and edges top, right, bottom, left between consecutive corners. Each edge that goes from
/// a region corner to an outside one starts a segment, which ends at the next edge (forward
/// around the cell) that goes from outside back into the region. In a saddle this cuts off
/// each outside corner alone, which joins the two region corners (8-connectivity). Every
/// boundary edge of the grid starts one segment in one of its cells and ends one in the
/// other, so the segments link into closed rings; with one hole-free 8-connected region
/// there is exactly one.
///
/// The ring is walked from the boundary edge above the first region sample in row-major
/// order (the smallest boundary edge), cell to cell across each segment's end, so the walk
/// touches only the boundary: O(boundary) time and memory after the O(pixels) grids.
///
/// # Errors
///
/// When the ring would have more than [`MAX_BOUNDARY`] vertices.
fn march(
    region: &[bool],
    value: &[f32],
    threshold: f32,
    pw: usize,
    ph: usize,
) -> std::result::Result<Vec<Point2<f64>>, String> {
    let Some(first) = region.iter().position(|&r| r) else {
        return Ok(Vec::new());
    };
    // Grid edge ids: 2·k for the edge from sample k to its right neighbour, 2·k + 1 to the one
    // below. The edges of the cell with top-left sample k, top, right, bottom, left:
    let edges = |k: usize| [2 * k, 2 * (k + 1) + 1, 2 * (k + pw), 2 * k + 1];
    let vertex = |edge: usize| -> Point2<f64> {
        let a = edge / 2;
        let b = if edge.is_multiple_of(2) {
            a + 1
        } else {
            a + pw
        };
        let (inner, outer) = if region[a] { (a, b) } else { (b, a) };
        let (vi, vo) = (f64::from(value[inner]), f64::from(value[outer]));
        let t = f64::from(threshold);
        // vi > t ≥ vo for the component's own pixels; filled holes (level 1) are never on the
        // boundary. Clamp anyway, so a degenerate pair still gives a point on the edge.
        let s = if vi > vo {
            ((vi - t) / (vi - vo)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let centre = |k: usize| Point2::new((k % pw) as f64 - 0.5, (k / pw) as f64 - 0.5);
        let (pi, po) = (centre(inner), centre(outer));
        pi + (po - pi) * s
    };
    let broken = || "the traced boundary left the image (a bug; please report it)".to_string();
    // The sample above `first` is outside (row-major order), so the left edge of the cell
    // whose top-left sample it is goes from region (BL) to outside (TL): the ring starts there.
    let start_cell = first.checked_sub(pw).ok_or_else(broken)?;
    let (mut cell, mut e) = (start_cell, 3usize);
    let mut ring = Vec::new();
    loop {
        if ring.len() >= MAX_BOUNDARY {
            return Err(format!(
                "the silhouette's outline would have more than {MAX_BOUNDARY} vertices (the \
                 tracer's budget); scale the image down or simplify the shape"
            ));
        }
        ring.push(vertex(edges(cell)[e]));
        let (i, j) = (cell % pw, cell / pw);
        if i + 1 >= pw || j + 1 >= ph {
            return Err(broken());
        }
        let corners = [cell, cell + 1, cell + 1 + pw, cell + pw];
        let inside = corners.map(|c| region[c]);
        let end = (1..4)
            .map(|step| (e + step) % 4)
            .find(|&f| !inside[f] && inside[(f + 1) % 4])
            .ok_or_else(broken)?;
        // Across the end edge, in the neighbouring cell, it starts the next segment.
        (cell, e) = match end {
            0 => (cell.checked_sub(pw).ok_or_else(broken)?, 2),
            1 => (cell + 1, 3),
            2 => (cell + pw, 0),
            _ => (cell.checked_sub(1).ok_or_else(broken)?, 1),
        };
        if (cell, e) == (start_cell, 3) {
            return Ok(ring);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{GrayImage, ImageFormat, Luma, LumaA, Rgba, RgbaImage};

    fn encode(image: DynamicImage, format: ImageFormat) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(&mut std::io::Cursor::new(&mut bytes), format)
            .unwrap();
        bytes
    }

    fn grey(w: u32, h: u32, f: impl Fn(u32, u32) -> u8) -> DynamicImage {
        DynamicImage::ImageLuma8(GrayImage::from_fn(w, h, |x, y| Luma([f(x, y)])))
    }

    fn read(image: DynamicImage, invert: bool) -> Result<Contour> {
        contour_from_image(&encode(image, ImageFormat::Png), Path::new("t.png"), invert)
    }

    fn bounds(c: &Contour) -> [f64; 4] {
        let (lo, hi) = c.bounding_box().unwrap();
        [lo.x, lo.y, hi.x, hi.y]
    }

    #[test]
    fn binary_rectangle_boundary_is_halfway_between_centres() {
        let img = grey(10, 8, |x, y| {
            if (2..7).contains(&x) && (3..5).contains(&y) {
                0
            } else {
                255
            }
        });
        let c = read(img, false).unwrap();
        assert_eq!(bounds(&c), [2.0, 3.0, 7.0, 5.0]);
        assert!(c.is_counter_clockwise());
        // Corners are cut: the area is the 5x2 rectangle less four half-pixel triangles.
        assert!((c.signed_area() - (10.0 - 4.0 * 0.125)).abs() < 1e-9);
    }

    #[test]
    fn grey_levels_place_the_edge_between_pixels() {
        // A vertical edge: columns 0..3 black, column 3 at 25% darkness, the rest white.
        let img = grey(8, 6, |x, _| match x {
            0..=2 => 0,
            3 => 191,
            _ => 255,
        });
        let levels = Levels::from_image(&img, false);
        let t = f64::from(levels.threshold);
        let quarter = 1.0 - 191.0 / 255.0;
        assert!(t < 1.0 && t > quarter);
        let c = read(img, false).unwrap();
        let right = bounds(&c)[2];
        // From column 2's centre (2.5, level 1) to column 3's (3.5, level 0.25), the
        // threshold is crossed where linear interpolation says.
        let expected = 2.5 + (1.0 - t) / (1.0 - quarter);
        assert!((right - expected).abs() < 1e-6, "{right} vs {expected}");
        // It touches the left border: closed on it, halfway to the padding's centre.
        assert!((bounds(&c)[0] - (0.5 - (1.0 - t))).abs() < 1e-6);
    }

    #[test]
    fn largest_component_kept_holes_filled_diagonals_joined() {
        // A ring with a hole, a separate small blob, and a diagonal tail.
        let img = grey(20, 20, |x, y| {
            let ring = (3..12).contains(&x) && (3..12).contains(&y);
            let hole = (6..9).contains(&x) && (6..9).contains(&y);
            let blob = (15..18).contains(&x) && (15..18).contains(&y);
            let tail = x == y && (12..14).contains(&x);
            if (ring && !hole) || blob || tail {
                0
            } else {
                255
            }
        });
        let c = read(img, false).unwrap();
        let [x0, y0, x1, y1] = bounds(&c);
        assert_eq!([x0, y0], [3.0, 3.0]);
        // The tail's last pixel (13, 13) is joined diagonally; the blob (from 15) is not.
        assert!(
            (x1 - 14.0).abs() < 1e-9 && (y1 - 14.0).abs() < 1e-9,
            "{x1} {y1}"
        );
        // No hole: the ring's area is the full 9x9 square less cut corners, plus the tail.
        assert!(c.signed_area() > 80.0);
    }

    #[test]
    fn alpha_invert_and_formats() {
        let mut rgba = RgbaImage::from_pixel(12, 12, Rgba([255, 255, 255, 0]));
        for y in 4..8 {
            for x in 2..10 {
                rgba.put_pixel(x, y, Rgba([255, 255, 255, 255]));
            }
        }
        // White on transparent: alpha decides, whatever the colour.
        let c = read(DynamicImage::ImageRgba8(rgba), false).unwrap();
        assert_eq!(bounds(&c), [2.0, 4.0, 10.0, 8.0]);
        // Light on dark needs `invert`; without it the dark ground is the foreground.
        let light = |x: u32, y: u32| {
            if (2..10).contains(&x) && (4..8).contains(&y) {
                250
            } else {
                5
            }
        };
        let c = read(grey(12, 12, light), true).unwrap();
        let b = bounds(&c);
        assert!(
            b.iter()
                .zip([2.0, 4.0, 10.0, 8.0])
                .all(|(a, e)| (a - e).abs() < 0.02),
            "{b:?}"
        );
        // Read the other way, the dark ground runs along the whole border: refused, with the
        // flag that would fix it.
        let e = read(grey(12, 12, light), false).unwrap_err().to_string();
        assert!(
            e.contains("t.png")
                && e.contains("runs along the image border")
                && e.contains("with --invert"),
            "{e}"
        );
        let dark = |x: u32, y: u32| 255 - light(x, y);
        let e = read(grey(12, 12, dark), true).unwrap_err().to_string();
        assert!(e.contains("without --invert"), "{e}");
        // A shape cropped at one edge still reads.
        let cropped = |x: u32, y: u32| if x < 6 && (3..9).contains(&y) { 0 } else { 255 };
        assert!(read(grey(12, 12, cropped), false).is_ok());
        for format in [ImageFormat::Bmp, ImageFormat::Gif, ImageFormat::Jpeg] {
            let img = DynamicImage::ImageRgb8(grey(12, 12, |x, y| 255 - light(x, y)).to_rgb8());
            let c = contour_from_image(&encode(img, format), Path::new("t"), false).unwrap();
            let b = bounds(&c);
            assert!(
                (b[0] - 2.0).abs() < 0.3 && (b[3] - 8.0).abs() < 0.3,
                "{format:?} {b:?}"
            );
        }
    }

    #[test]
    fn bad_images_name_the_problem() {
        let err = |data: &[u8]| {
            contour_from_image(data, Path::new("bad.png"), false)
                .unwrap_err()
                .to_string()
        };
        assert_eq!(err(b""), "bad.png: the file is empty, not an image");
        assert!(err(b"<svg/>").contains("not a decodable image"));
        let mut png = encode(grey(4, 4, |_, _| 0), ImageFormat::Png);
        png.truncate(png.len() / 2);
        assert!(err(&png).contains("not a decodable image"));
        let white = encode(grey(9, 9, |_, _| 255), ImageFormat::Png);
        assert!(err(&white).contains("no foreground"));
        let black = encode(grey(9, 9, |_, _| 0), ImageFormat::Png);
        assert!(err(&black).contains("all foreground"));
        let dots = encode(
            grey(9, 9, |x, y| if x == 4 && y < 2 { 0 } else { 255 }),
            ImageFormat::Png,
        );
        assert!(
            err(&dots).contains("2 pixel(s), need at least 3"),
            "{}",
            err(&dots)
        );
        let clear =
            DynamicImage::ImageLumaA8(image::GrayAlphaImage::from_pixel(5, 5, LumaA([0, 0])));
        assert!(err(&encode(clear, ImageFormat::Png)).contains("no foreground"));
    }

    #[test]
    fn otsu_splits_two_tones_halfway() {
        assert!((otsu(&[0.0, 0.0, 1.0]) - 0.5).abs() < 1e-6);
        assert_eq!(otsu(&[0.3; 4]), 0.5);
        let t = otsu(&[0.1, 0.12, 0.1, 0.8, 0.82]);
        assert!(t > 0.12 && t < 0.8, "{t}");
    }
}
