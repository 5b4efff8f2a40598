//! From SVG bytes to what the drawing paints: filled paths, stroked paths and the clip paths
//! that cut them, all in the root `<svg>`'s user units.

use i_overlay::core::fill_rule::FillRule;
use usvg::tiny_skia_path;

use super::budget;
use super::geometry::{subpaths, Affine, Subpath};
use super::SvgOptions;

/// A filled path in user units, with the fill rule that decides its inside and the clip
/// paths (indices into [`Drawing::clips`]) that all cut it.
#[derive(Debug, Clone)]
pub(super) struct Painted {
    pub(super) rule: FillRule,
    pub(super) subpaths: Vec<Subpath>,
    pub(super) clips: Vec<usize>,
}

/// A stroked path, kept in its own coordinates until the flattening tolerance is known.
#[derive(Debug, Clone)]
pub(super) struct Stroked {
    pub(super) data: tiny_skia_path::Path,
    pub(super) stroke: tiny_skia_path::Stroke,
    /// From the path's coordinates to user units.
    pub(super) transform: Affine,
    pub(super) clips: Vec<usize>,
    /// How many dashes its dash pattern makes (0 without one).
    pub(super) dashes: f64,
}

/// A clip path: the union of its (filled, possibly clipped) children, intersected with the
/// clip paths on the `<clipPath>` element itself.
#[derive(Debug, Clone)]
pub(super) struct Clip {
    pub(super) paths: Vec<Painted>,
    pub(super) clips: Vec<usize>,
}

/// Everything the drawing paints.
#[derive(Debug, Clone, Default)]
pub(super) struct Drawing {
    pub(super) fills: Vec<Painted>,
    pub(super) strokes: Vec<Stroked>,
    pub(super) clips: Vec<Clip>,
}

/// The most clip path instances (a clip path at one placement) a drawing may have: clip
/// paths whose children use clip paths whose children use clip paths… multiply, so a small
/// file could otherwise ask for more work than any real drawing.
pub(super) const MAX_CLIPS: usize = 10_000;

/// The clip paths met so far, each clip path at each placement once.
#[derive(Debug, Default)]
struct ClipTable {
    clips: Vec<Clip>,
    /// (the `usvg::ClipPath`'s address, its placement's bits) → index into `clips`.
    seen: std::collections::HashMap<(usize, [u64; 6]), usize>,
    /// Set when [`MAX_CLIPS`] was reached; later clip paths are left out.
    overflow: bool,
}

/// Parses SVG (or gzipped SVGZ) bytes into the visible fills and strokes, in user units,
/// within the budgets of `options` and of [`super::budget`].
pub(super) fn parse(data: &[u8], options: &SvgOptions) -> std::result::Result<Drawing, String> {
    let not_svg = |reason: &dyn std::fmt::Display| format!("not a readable SVG file: {reason}");
    if data.iter().all(u8::is_ascii_whitespace) {
        return Err("the file is empty, not an SVG".into());
    }
    let decompressed;
    let text = if data.starts_with(&[0x1f, 0x8b]) {
        decompressed = decompress(data, options.max_svgz_size)?;
        &decompressed[..]
    } else {
        data
    };
    let text = std::str::from_utf8(text).map_err(|e| not_svg(&e))?;
    check_nesting(text)?;
    budget::check_text(text)?;
    let xml_options = usvg::roxmltree::ParsingOptions {
        allow_dtd: true,
        // Far more than any drawing has; bounds the memory a hostile file can ask for.
        nodes_limit: 5_000_000,
    };
    let document = usvg::roxmltree::Document::parse_with_options(text, xml_options)
        .map_err(|e| not_svg(&e))?;
    check_magnitudes(&document)?;
    budget::check_segments(&document, options.max_segments as u64)?;
    let tree = usvg::Tree::from_xmltree(&document, &usvg_options()).map_err(|e| not_svg(&e))?;
    let to_user = viewbox_transform(document.root_element(), tree.size())
        .invert()
        .unwrap_or(Affine::IDENTITY);
    let mut fills = Vec::new();
    let mut strokes = Vec::new();
    let mut table = ClipTable::default();
    collect(
        tree.root(),
        &to_user,
        &[],
        &mut fills,
        Some(&mut strokes),
        &mut table,
    );
    if table.overflow {
        return Err(format!(
            "the SVG nests clip paths into more than {MAX_CLIPS} clip regions; simplify it"
        ));
    }
    // Dashes are counted over the whole drawing: a limit per stroke would let many strokes
    // of almost as many dashes each through.
    let dashes: f64 = strokes.iter().map(|s| s.dashes).sum();
    if dashes.is_nan() || dashes > MAX_DASHES {
        for stroke in &mut strokes {
            stroke.stroke.dash = None;
        }
    }
    Ok(Drawing {
        fills,
        strokes,
        clips: table.clips,
    })
}

/// The decompressed bytes of a gzipped SVGZ, refused past `limit` bytes (read through the
/// limit, so a gzip bomb costs no more than `limit`).
fn decompress(data: &[u8], limit: usize) -> std::result::Result<Vec<u8>, String> {
    use std::io::Read;
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(data)
        .take(limit as u64 + 1)
        .read_to_end(&mut out)
        .map_err(|e| format!("not a readable SVG file: malformed gzip data ({e})"))?;
    if out.len() > limit {
        return Err(format!(
            "the .svgz decompresses to more than {limit} bytes (the reader's budget, \
             `max_svgz_size`); decompress it (gunzip) and read the .svg"
        ));
    }
    Ok(out)
}

/// The deepest element nesting accepted, usvg's own limit. roxmltree parses nested elements
/// by recursion, so a file nested some thousands deep would overflow the stack before usvg
/// could refuse it; [`check_nesting`] refuses it first.
pub(super) const MAX_NESTING: usize = 1024;

/// Rejects XML whose elements nest deeper than [`MAX_NESTING`], counting lexically (start
/// tags open, end tags and `/>` close; comments, CDATA, processing instructions and quoted
/// attribute values are skipped). Markup inside the DOCTYPE's entity values, which a
/// reference expands in place, adds its own depth: the depths of all entity values are added
/// to the document's, an upper bound whatever the references.
fn check_nesting(text: &str) -> std::result::Result<(), String> {
    let bytes = text.as_bytes();
    let skip_past = |from: usize, end: &[u8]| -> usize {
        bytes[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(bytes.len(), |p| from + p + end.len())
    };
    let (mut depth, mut deepest, mut entities) = (0usize, 0usize, 0usize);
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] != b'<' {
            k += 1;
            continue;
        }
        let rest = &bytes[k..];
        if rest.starts_with(b"<!--") {
            k = skip_past(k + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            k = skip_past(k + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            k = skip_past(k + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            // A declaration; quoted strings (entity values) may hold markup.
            let mut j = k + 2;
            let mut brackets = 0usize;
            while j < bytes.len() {
                match bytes[j] {
                    quote @ (b'"' | b'\'') => {
                        let end = bytes[j + 1..]
                            .iter()
                            .position(|&b| b == quote)
                            .map_or(bytes.len(), |p| j + 1 + p);
                        entities += lexical_depth(&text[j + 1..end.min(bytes.len())]);
                        j = end + 1;
                        continue;
                    }
                    b'[' => brackets += 1,
                    b']' => brackets = brackets.saturating_sub(1),
                    b'<' if bytes[j..].starts_with(b"<!--") => {
                        j = skip_past(j + 4, b"-->");
                        continue;
                    }
                    b'>' if brackets == 0 => break,
                    _ => {}
                }
                j += 1;
            }
            k = j + 1;
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            k += 2;
        } else {
            let (end, closed) = tag_end(bytes, k + 1);
            if !closed {
                depth += 1;
                deepest = deepest.max(depth);
            }
            k = end;
        }
        if deepest + entities > MAX_NESTING {
            return Err(format!(
                "the SVG's elements are nested more than {MAX_NESTING} deep"
            ));
        }
    }
    Ok(())
}

/// The end of the start tag whose name begins at `from` (just past its `>`), and whether
/// it closes itself (`/>`); quoted attribute values are skipped.
fn tag_end(bytes: &[u8], from: usize) -> (usize, bool) {
    let mut j = from;
    while j < bytes.len() {
        match bytes[j] {
            quote @ (b'"' | b'\'') => {
                j = bytes[j + 1..]
                    .iter()
                    .position(|&b| b == quote)
                    .map_or(bytes.len(), |p| j + 2 + p);
                continue;
            }
            b'>' => return (j + 1, j > from && bytes[j - 1] == b'/'),
            _ => j += 1,
        }
    }
    (bytes.len(), false)
}

/// The deepest nesting of the markup in an entity value (0 for plain text).
fn lexical_depth(value: &str) -> usize {
    let bytes = value.as_bytes();
    let (mut depth, mut deepest, mut k) = (0usize, 0usize, 0);
    while k < bytes.len() {
        if bytes[k] != b'<' {
            k += 1;
        } else if bytes[k..].starts_with(b"</") {
            depth = depth.saturating_sub(1);
            k += 2;
        } else if bytes[k..].starts_with(b"<!") || bytes[k..].starts_with(b"<?") {
            k += 2;
        } else {
            let (end, closed) = tag_end(bytes, k + 1);
            if !closed {
                depth += 1;
                deepest = deepest.max(depth);
            }
            k = end;
        }
    }
    deepest
}

/// The largest magnitude a number may have in path data and radii.
pub(super) const MAX_MAGNITUDE: f64 = 1e9;

/// Rejects documents whose path data (`d`) or radii (`r`, `rx`, `ry`) hold a number beyond
/// ±[`MAX_MAGNITUDE`]. No drawing has such coordinates, and usvg turns an arc into Béziers
/// to a fixed absolute tolerance, so an arc of radius 10⁵⁰ would take more memory than
/// exists (a fuzzer found it).
fn check_magnitudes(document: &usvg::roxmltree::Document) -> std::result::Result<(), String> {
    for node in document.descendants().filter(|n| n.is_element()) {
        for attribute in node.attributes() {
            if !matches!(attribute.name(), "d" | "r" | "rx" | "ry") {
                continue;
            }
            if let Some(value) = numbers(attribute.value()).find(|v| v.abs() > MAX_MAGNITUDE) {
                return Err(format!(
                    "the number {value:e} in the `{}` attribute of a <{}> is beyond ±{MAX_MAGNITUDE:e}, \
                     too large for a drawing's coordinates",
                    attribute.name(),
                    node.tag_name().name()
                ));
            }
        }
    }
    Ok(())
}

/// The numbers in `text` as an SVG number lexer sees them (`-1.5e3`, `.5`, `10`), skipping
/// everything else; digits that run together (`0111`, which a path parser may read as arc
/// flags and a number) count as one number, so the scan errs on the large side.
pub(super) fn numbers(text: &str) -> impl Iterator<Item = f64> + '_ {
    let bytes = text.as_bytes();
    let mut k = 0;
    std::iter::from_fn(move || {
        while k < bytes.len() {
            let start = k;
            let mut end = k;
            if matches!(bytes[end], b'+' | b'-') {
                end += 1;
            }
            let digits_from = end;
            while end < bytes.len() && bytes[end].is_ascii_digit() {
                end += 1;
            }
            if end < bytes.len() && bytes[end] == b'.' {
                end += 1;
                while end < bytes.len() && bytes[end].is_ascii_digit() {
                    end += 1;
                }
            }
            if end == digits_from || (end == digits_from + 1 && bytes[digits_from] == b'.') {
                k = start + 1;
                continue;
            }
            if end < bytes.len() && matches!(bytes[end], b'e' | b'E') {
                let mut e = end + 1;
                if e < bytes.len() && matches!(bytes[e], b'+' | b'-') {
                    e += 1;
                }
                let exponent_from = e;
                while e < bytes.len() && bytes[e].is_ascii_digit() {
                    e += 1;
                }
                if e > exponent_from {
                    end = e;
                }
            }
            k = end;
            if let Ok(value) = text[start..end].parse::<f64>() {
                return Some(value);
            }
        }
        None
    })
}

/// usvg's defaults, except that `<image>` references are never resolved: images are ignored,
/// so reading the files they name would only cost time and touch the disk for nothing.
fn usvg_options() -> usvg::Options<'static> {
    usvg::Options {
        image_href_resolver: usvg::ImageHrefResolver {
            resolve_data: Box::new(|_, _, _| None),
            resolve_string: Box::new(|_, _| None),
        },
        ..Default::default()
    }
}

/// The map from the root `<svg>`'s user units to usvg's canvas, computed as usvg 0.45 does
/// (`ViewBox::to_transform`): identity without a valid `viewBox`.
fn viewbox_transform(svg: usvg::roxmltree::Node, size: usvg::Size) -> Affine {
    let view_box = svg
        .attribute("viewBox")
        .and_then(|s| s.parse::<svgtypes::ViewBox>().ok())
        .filter(|v| v.w > 0.0 && v.h > 0.0 && [v.x, v.y, v.w, v.h].iter().all(|c| c.is_finite()));
    let Some(vb) = view_box else {
        return Affine::IDENTITY;
    };
    let aspect: svgtypes::AspectRatio = svg
        .attribute("preserveAspectRatio")
        .and_then(|s| s.parse().ok())
        .unwrap_or_default();
    let (width, height) = (f64::from(size.width()), f64::from(size.height()));
    let (mut sx, mut sy) = (width / vb.w, height / vb.h);
    if aspect.align != svgtypes::Align::None {
        let s = if aspect.slice { sx.max(sy) } else { sx.min(sy) };
        (sx, sy) = (s, s);
    }
    // Free space left over on each axis, distributed by the alignment.
    let (free_x, free_y) = (width - vb.w * sx, height - vb.h * sy);
    use svgtypes::Align;
    let (fx, fy) = match aspect.align {
        Align::None | Align::XMinYMin => (0.0, 0.0),
        Align::XMidYMin => (0.5, 0.0),
        Align::XMaxYMin => (1.0, 0.0),
        Align::XMinYMid => (0.0, 0.5),
        Align::XMidYMid => (0.5, 0.5),
        Align::XMaxYMid => (1.0, 0.5),
        Align::XMinYMax => (0.0, 1.0),
        Align::XMidYMax => (0.5, 1.0),
        Align::XMaxYMax => (1.0, 1.0),
    };
    Affine([
        sx,
        0.0,
        0.0,
        sy,
        -vb.x * sx + fx * free_x,
        -vb.y * sy + fy * free_y,
    ])
}

/// Walks a render tree (or a clip path's subtree) and appends every visible filled path to
/// `fills` and, unless `strokes` is `None` (inside a clip path), every visible stroke to
/// `strokes`, mapped by `base` after their absolute transform; `clips` are the clip paths of
/// the enclosing groups, and new ones are appended to `table`.
///
/// A group's clip path is in the group's coordinates, its own `transform` included (as resvg
/// draws it), followed by the `<clipPath>`'s `transform`; the clip path's content has
/// absolute transforms relative to the clip path (usvg's "subroots").
fn collect(
    group: &usvg::Group,
    base: &Affine,
    clips: &[usize],
    fills: &mut Vec<Painted>,
    mut strokes: Option<&mut Vec<Stroked>>,
    table: &mut ClipTable,
) {
    if group.opacity().get() <= 0.0 {
        return;
    }
    let mut clips = clips.to_vec();
    if let Some(clip) = group.clip_path() {
        let at = base.after(&Affine::from_usvg(group.abs_transform()));
        match add_clip(clip, &at, table) {
            Some(index) => clips.push(index),
            None => return,
        }
    }
    for node in group.children() {
        match node {
            usvg::Node::Group(child) => {
                collect(child, base, &clips, fills, strokes.as_deref_mut(), table)
            }
            usvg::Node::Path(path) => {
                if !path.is_visible() {
                    continue;
                }
                let transform = base.after(&Affine::from_usvg(path.abs_transform()));
                if let Some(fill) = path.fill().filter(|f| f.opacity().get() > 0.0) {
                    let rule = match fill.rule() {
                        usvg::FillRule::NonZero => FillRule::NonZero,
                        usvg::FillRule::EvenOdd => FillRule::EvenOdd,
                    };
                    fills.push(Painted {
                        rule,
                        subpaths: subpaths(path.data(), &transform),
                        clips: clips.clone(),
                    });
                }
                let stroke = path.stroke().filter(|s| s.opacity().get() > 0.0);
                if let (Some(stroke), Some(out)) = (stroke, strokes.as_deref_mut()) {
                    let mut tiny = stroke.to_tiny_skia();
                    let mut dashes = 0.0;
                    if let Some(pattern) = stroke.dasharray() {
                        let period: f64 = pattern.iter().map(|&d| f64::from(d)).sum();
                        dashes = length(path.data()) / period * (pattern.len() / 2) as f64;
                        if !(dashes.is_finite() && dashes <= MAX_DASHES) {
                            tiny.dash = None;
                            dashes = 0.0;
                        }
                    }
                    out.push(Stroked {
                        data: path.data().clone(),
                        stroke: tiny,
                        transform,
                        clips: clips.clone(),
                        dashes,
                    });
                }
            }
            _ => {}
        }
    }
}

/// When the dash patterns of all strokes together would make more dashes than this, every
/// stroke is drawn solid: each dash becomes a polygon to unite, and dashed strokes outline
/// much as solid ones do.
///
/// # Budget
///
/// Counted over the whole drawing (the dashes of a stroke are its control polygon's length
/// over the pattern's period, times the dashes per period): 400 strokes of 10,000 dashes
/// each, 42 KB of SVG, took 5.2 GB and 26 s when the limit was per stroke.
pub(super) const MAX_DASHES: f64 = 10_000.0;

/// The length of the control polygon of `data`, an upper bound on its length.
fn length(data: &tiny_skia_path::Path) -> f64 {
    let points = data.points();
    points
        .windows(2)
        .map(|w| f64::from(w[0].distance(w[1])))
        .sum()
}

/// Adds `clip`, placed by `at` (user units from the clipped group's coordinates), and the
/// clip paths it is itself clipped by, to `table` unless it is there already; returns its
/// index, `None` past [`MAX_CLIPS`].
///
/// A clip path only refers to clip paths added before it, so regions can be computed in
/// index order without cycles (usvg rejects self-referencing clip paths).
fn add_clip(clip: &usvg::ClipPath, at: &Affine, table: &mut ClipTable) -> Option<usize> {
    let key = (
        clip as *const usvg::ClipPath as usize,
        at.0.map(f64::to_bits),
    );
    if let Some(&index) = table.seen.get(&key) {
        return Some(index);
    }
    if table.clips.len() >= MAX_CLIPS {
        table.overflow = true;
        return None;
    }
    let base = at.after(&Affine::from_usvg(clip.transform()));
    let mut paths = Vec::new();
    collect(clip.root(), &base, &[], &mut paths, None, table);
    let clips = match clip.clip_path() {
        Some(outer) => vec![add_clip(outer, at, table)?],
        None => Vec::new(),
    };
    table.clips.push(Clip { paths, clips });
    let index = table.clips.len() - 1;
    table.seen.insert(key, index);
    Some(index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_lexically() {
        let deep = |n: usize| format!("<svg>{}<rect/>{}</svg>", "<g>".repeat(n), "</g>".repeat(n));
        assert!(check_nesting(&deep(MAX_NESTING - 1)).is_ok());
        assert!(check_nesting(&deep(MAX_NESTING)).is_err());
        // Siblings, self-closing tags, comments, CDATA and quoted '>' do not nest.
        let flat = format!(
            "<?xml version='1.0'?><!-- <g> --><svg a='>' b=\"<g>\">{}<![CDATA[<g><g>]]></svg>",
            "<g></g><rect/><g x='/>'></g>".repeat(5000)
        );
        assert!(check_nesting(&flat).is_ok());
        // Markup in entity values counts.
        let entity = format!(
            "<!DOCTYPE svg [<!ENTITY e \"{}\">]><svg>&e;</svg>",
            "<g>".repeat(MAX_NESTING) + &"</g>".repeat(MAX_NESTING)
        );
        assert!(check_nesting(&entity).is_err());
        assert!(check_nesting("<!DOCTYPE svg [<!ENTITY ns 'http://x'>]><svg/>").is_ok());
    }

    #[test]
    fn numbers_are_lexed_as_svg_writes_them() {
        let found: Vec<f64> = numbers("M10-2.5e1 .5.5l1E+2,3 a9 9 0 1 0 -18 0111 e5 +.").collect();
        assert_eq!(
            found,
            [10.0, -25.0, 0.5, 0.5, 100.0, 3.0, 9.0, 9.0, 0.0, 1.0, 0.0, -18.0, 111.0, 5.0]
        );
    }
}
