//! Writes one generated shape with its ground truth, in the files a collection folder holds:
//! `NAME.csv` (the outline, from a chosen vertex), `NAME.labels.csv` (a part per vertex) and
//! `NAME.landmarks.csv`. Shared by the generators whose truth is exact (`make_warped`,
//! `make_font_morphs`), so that their collections read the same way. Included with `#[path]`.

use nalgebra::Point2;
use std::fmt::Write as _;
use std::path::Path;

/// Writes `name`'s three files into `folder`: the outline `vertices` re-started at vertex
/// `start`, vertex k labelled `part_{parts[k] + 1}`, and the named `landmarks`; coordinates
/// with four decimals.
pub fn write_shape(
    folder: &Path,
    name: &str,
    vertices: &[Point2<f64>],
    start: usize,
    parts: &[usize],
    landmarks: &[(String, Point2<f64>)],
) {
    let mut outline = String::from("x,y\n");
    for k in 0..vertices.len() {
        let p = vertices[(start + k) % vertices.len()];
        writeln!(outline, "{:.4},{:.4}", p.x, p.y).expect("string");
    }
    let mut labels = String::from("x,y,label\n");
    for (p, part) in vertices.iter().zip(parts) {
        writeln!(labels, "{:.4},{:.4},part_{}", p.x, p.y, part + 1).expect("string");
    }
    let mut named = String::from("name,x,y\n");
    for (landmark, p) in landmarks {
        writeln!(named, "{landmark},{:.4},{:.4}", p.x, p.y).expect("string");
    }
    for (suffix, text) in [
        (".csv", outline),
        (".labels.csv", labels),
        (".landmarks.csv", named),
    ] {
        let path = folder.join(format!("{name}{suffix}"));
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}
