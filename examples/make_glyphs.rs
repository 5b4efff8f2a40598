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
//! letters are dropped), every Bézier segment sampled at 8 equal steps of its parameter
//! (lyon's, as the SVG reader uses). The default letters leave out those with a half-turn
//! symmetry (H, I, N, O, S, X, Z), whose maps no curvature-based method can tell from their
//! turned twins.

use ab_glyph::{Font, FontRef, OutlineCurve};
use lyon_path::geom::{point, CubicBezierSegment, Point, QuadraticBezierSegment};
use nalgebra::Vector2;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Straight pieces per Bézier segment.
const PIECES: usize = 8;

/// The glyph's contours as closed polygons: a new contour starts wherever a curve does not
/// begin where the previous one ended.
fn contours(curves: &[OutlineCurve]) -> Vec<Vec<Vector2<f64>>> {
    let p = |q: ab_glyph::Point| point(q.x as f64, q.y as f64);
    let v = |q: Point<f64>| Vector2::new(q.x, q.y);
    let pieces = |sample: &dyn Fn(f64) -> Point<f64>| -> Vec<Vector2<f64>> {
        (1..=PIECES)
            .map(|k| v(sample(k as f64 / PIECES as f64)))
            .collect()
    };
    let mut all: Vec<Vec<Vector2<f64>>> = Vec::new();
    let mut last: Option<Vector2<f64>> = None;
    for curve in curves {
        let (from, points) = match *curve {
            OutlineCurve::Line(a, b) => (p(a), vec![v(p(b))]),
            OutlineCurve::Quad(a, b, c) => {
                let segment = QuadraticBezierSegment {
                    from: p(a),
                    ctrl: p(b),
                    to: p(c),
                };
                (segment.from, pieces(&|t| segment.sample(t)))
            }
            OutlineCurve::Cubic(a, b, c, d) => {
                let segment = CubicBezierSegment {
                    from: p(a),
                    ctrl1: p(b),
                    ctrl2: p(c),
                    to: p(d),
                };
                (segment.from, pieces(&|t| segment.sample(t)))
            }
        };
        let start = v(from);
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
