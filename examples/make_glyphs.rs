//! Writes the outer outlines of letters of the embedded DejaVu Sans as base outlines for
//! `make_warped`, so that glyph collections with exact ground truth can be built the way the
//! MPEG-7 ones are: a family of real outlines, with straight strokes, corners and serif-free
//! terminals, that no choice of the project was made on.
//!
//! ```text
//! cargo run --release --example make_glyphs -- OUT [--letters ABCDEFGJKLMPQRTUVWY]
//! cargo run --release --example make_warped -- DIR --mpeg7 OUT --classes A,B,C --strength 0.7
//! ```
//!
//! Writes `OUT/L/L-01.csv` for each letter L, in the MPEG-7 files' format (`x,y` header, y
//! down): the glyph's largest contour (its outer boundary; holes and the dots of other
//! letters are dropped), with every Bézier segment flattened into 8 pieces. The default
//! letters leave out those with a half-turn symmetry (H, I, N, O, S, X, Z), whose maps no
//! curvature-based method can tell from their turned twins.

use ab_glyph::{Font, FontRef, OutlineCurve};
use nalgebra::Vector2;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Straight pieces per Bézier segment.
const PIECES: usize = 8;

/// The glyph's contours as closed polygons: a new contour starts wherever a curve does not
/// begin where the previous one ended.
fn contours(curves: &[OutlineCurve]) -> Vec<Vec<Vector2<f64>>> {
    let v = |p: ab_glyph::Point| Vector2::new(p.x as f64, p.y as f64);
    let pieces = |f: &dyn Fn(f64) -> Vector2<f64>| -> Vec<Vector2<f64>> {
        (1..=PIECES).map(|k| f(k as f64 / PIECES as f64)).collect()
    };
    let mut all: Vec<Vec<Vector2<f64>>> = Vec::new();
    let mut last: Option<Vector2<f64>> = None;
    for curve in curves {
        let (start, points) = match *curve {
            OutlineCurve::Line(a, b) => (v(a), vec![v(b)]),
            OutlineCurve::Quad(a, b, c) => {
                let (a, b, c) = (v(a), v(b), v(c));
                (
                    a,
                    pieces(&|t| {
                        a * ((1.0 - t) * (1.0 - t)) + b * (2.0 * (1.0 - t) * t) + c * (t * t)
                    }),
                )
            }
            OutlineCurve::Cubic(a, b, c, d) => {
                let (a, b, c, d) = (v(a), v(b), v(c), v(d));
                (
                    a,
                    pieces(&|t| {
                        let u = 1.0 - t;
                        a * (u * u * u)
                            + b * (3.0 * u * u * t)
                            + c * (3.0 * u * t * t)
                            + d * (t * t * t)
                    }),
                )
            }
        };
        if last.is_none_or(|p| (p - start).abs().sum() > 1e-3) {
            all.push(vec![start]);
        }
        let contour = all.last_mut().expect("a contour was started");
        contour.extend(&points);
        last = points.last().copied();
    }
    for contour in &mut all {
        // Closed: drop the end point where it repeats the start.
        if contour.len() > 1 && contour.first() == contour.last() {
            contour.pop();
        }
    }
    all
}

/// Twice the signed area of a polygon.
fn area(polygon: &[Vector2<f64>]) -> f64 {
    (0..polygon.len())
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            a.x * b.y - b.x * a.y
        })
        .sum()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = PathBuf::from(
        args.first()
            .filter(|a| !a.starts_with("--"))
            .expect("usage: make_glyphs OUT [--letters ABC]"),
    );
    let letters = args
        .iter()
        .position(|a| a == "--letters")
        .and_then(|i| args.get(i + 1).cloned())
        .unwrap_or_else(|| "ABCDEFGJKLMPQRTUVWY".into());
    let font = FontRef::try_from_slice(dejavu::sans::regular()).expect("DejaVu Sans parses");
    for letter in letters.chars() {
        let outline = font
            .outline(font.glyph_id(letter))
            .unwrap_or_else(|| panic!("{letter}: no outline in DejaVu Sans"));
        let outer = contours(&outline.curves)
            .into_iter()
            .max_by(|a, b| area(a).abs().total_cmp(&area(b).abs()))
            .unwrap_or_else(|| panic!("{letter}: an empty outline"));
        let mut text = String::from("x,y\n");
        for p in &outer {
            // Font units are y up; the MPEG-7 files, and so make_warped, are y down.
            writeln!(text, "{},{}", p.x, -p.y).expect("writing to a String");
        }
        let dir = out.join(letter.to_string());
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        let path = dir.join(format!("{letter}-01.csv"));
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        println!("{letter}: {} vertices in {}", outer.len(), path.display());
    }
}
