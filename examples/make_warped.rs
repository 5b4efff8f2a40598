//! Collections with exact ground truth built from real outlines: each collection is one
//! MPEG-7 outline bent by smooth random warps, so every point of every shape has a known
//! counterpart on every other.
//!
//! ```text
//! cargo run --release --example make_warped -- OUT [--classes apple,bat,...] [--count 16]
//!     [--strength 0.5] [--seed 1] [--mpeg7 data/mpeg7]
//! ```
//!
//! Writes `OUT/CLASS/CLASS_NN.csv` (polyline), `CLASS_NN.labels.csv` and
//! `CLASS_NN.landmarks.csv` for each class. A shape is the class's `-01` outline, densified to
//! 400 vertices, then moved by x ↦ x + Σ_k a_k exp(−|x − c_k|² / 2σ_k²) (four Gaussian
//! bumps, σ_k between 0.15 and 0.4 of the outline's diagonal, |a_k| up to `strength` × σ_k √e,
//! so that `strength` bounds each bump's displacement gradient and a bump alone cannot fold
//! the plane below 1; warps whose outline crosses itself are drawn again), then by a random
//! similarity (any rotation, scale 0.5–2) and re-started at a random vertex. The landmarks
//! are the images of eight base vertices equally spaced in arc length from the leftmost one;
//! the labels split the outline into four parts of two landmark intervals each. Because the
//! warp is a map of the plane, the truth is exact, not annotated.

use contourmaps::Contour;
use nalgebra::Point2;
use std::path::{Path, PathBuf};

/// Vertices of each warped outline.
const VERTICES: usize = 400;
/// Landmarks per outline, equally spaced in the base outline's arc length.
const LANDMARKS: usize = 8;
/// Labelled parts, each spanning `LANDMARKS / PARTS` landmark intervals.
const PARTS: usize = 4;
/// Gaussian bumps per warp.
const BUMPS: usize = 4;

#[path = "common/truth.rs"]
mod truth;
use truth::write_shape;
#[path = "common/splitmix.rs"]
mod splitmix;
use splitmix::Rng;
#[path = "common/warp.rs"]
mod warp;
use warp::{bounds, densify, Warp};

fn read_mpeg7(path: &Path) -> Vec<Point2<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut it = l
                .split(',')
                .map(|v| v.trim().parse::<f64>().expect("number"));
            // The files are y down; flip so the outlines stand upright with y up.
            Point2::new(it.next().expect("x"), -it.next().expect("y"))
        })
        .collect()
}

fn write_class(
    base: &[Point2<f64>],
    class: &str,
    out: &Path,
    count: usize,
    strength: f64,
    rng: &mut Rng,
) {
    let folder = out.join(class);
    std::fs::create_dir_all(&folder).expect("output folder");
    // Start the base at its leftmost vertex so landmark 0 means the same in every class.
    let leftmost = (0..base.len())
        .min_by(|&a, &b| base[a].x.total_cmp(&base[b].x))
        .expect("non-empty");
    let mut base = base.to_vec();
    base.rotate_left(leftmost);
    let base = densify(&base, VERTICES);
    let (lo, hi) = bounds(&base);
    let mut written = 0;
    let mut attempts = 0;
    while written < count {
        attempts += 1;
        assert!(
            attempts < 100 * count,
            "{class}: warps keep crossing; lower --strength"
        );
        let warp = Warp::random(rng, lo, hi, strength, BUMPS);
        let angle = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
        let scale = 2f64.powf(rng.range(-1.0, 1.0));
        let (sin, cos) = angle.sin_cos();
        let place = |p: Point2<f64>| {
            let q = warp.apply(p);
            Point2::new(
                scale * (cos * q.x - sin * q.y) + 500.0,
                scale * (sin * q.x + cos * q.y) + 500.0,
            )
        };
        let warped: Vec<Point2<f64>> = base.iter().map(|&p| place(p)).collect();
        if !Contour::new(warped.clone()).is_simple() {
            continue;
        }
        written += 1;
        let start = (rng.unit() * VERTICES as f64) as usize % VERTICES;
        let name = format!("{class}_{written:02}");
        let parts: Vec<usize> = (0..VERTICES).map(|k| k * PARTS / VERTICES).collect();
        let landmarks: Vec<(String, Point2<f64>)> = (0..LANDMARKS)
            .map(|l| (format!("l{}", l + 1), warped[l * VERTICES / LANDMARKS]))
            .collect();
        write_shape(&folder, &name, &warped, start, &parts, &landmarks);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let out =
        PathBuf::from(args.first().filter(|a| !a.starts_with("--")).expect(
            "usage: make_warped OUT [--classes a,b] [--count 16] [--strength 0.5] [--seed 1]",
        ));
    let mpeg7 = value("--mpeg7")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/mpeg7"));
    let classes = value("--classes").unwrap_or_else(|| "apple,bat,beetle,bell".into());
    let count: usize = value("--count").map_or(16, |v| v.parse().expect("--count"));
    let strength: f64 = value("--strength").map_or(0.5, |v| v.parse().expect("--strength"));
    let seed: u64 = value("--seed").map_or(1, |v| v.parse().expect("--seed"));
    for (c, class) in classes.split(',').enumerate() {
        let base = read_mpeg7(&mpeg7.join(class).join(format!("{class}-01.csv")));
        let mut rng = Rng(seed.wrapping_mul(1_000_003).wrapping_add(c as u64));
        write_class(&base, class, &out, count, strength, &mut rng);
        println!("{class}: {count} shapes in {}", out.join(class).display());
    }
}
