//! Smooth warps of the plane (sums of Gaussian bumps) and the resampling the generators use,
//! shared by `make_warped` and the `scale` example. Included with `#[path]`.

use super::splitmix::Rng;
use nalgebra::{Point2, Vector2};

/// Bump widths, as fractions of the outline's diagonal.
const WIDTHS: (f64, f64) = (0.15, 0.4);

/// `count` points equally spaced in arc length along the closed polygon, from vertex 0.
pub fn densify(polygon: &[Point2<f64>], count: usize) -> Vec<Point2<f64>> {
    let n = polygon.len();
    let lengths: Vec<f64> = (0..n)
        .map(|i| (polygon[(i + 1) % n] - polygon[i]).norm())
        .collect();
    let total: f64 = lengths.iter().sum();
    let mut out = Vec::with_capacity(count);
    let (mut edge, mut start) = (0, 0.0);
    for k in 0..count {
        let s = total * k as f64 / count as f64;
        while start + lengths[edge] < s {
            start += lengths[edge];
            edge += 1;
        }
        let t = (s - start) / lengths[edge].max(f64::MIN_POSITIVE);
        out.push(polygon[edge] + (polygon[(edge + 1) % n] - polygon[edge]) * t);
    }
    out
}

/// A smooth warp of the plane: a sum of Gaussian bumps.
pub struct Warp {
    centres: Vec<Point2<f64>>,
    amplitudes: Vec<Vector2<f64>>,
    widths: Vec<f64>,
}

impl Warp {
    /// `bumps` Gaussian bumps in the box `lo`–`hi`, each bending the plane by at most
    /// `strength` in displacement gradient.
    pub fn random(
        rng: &mut Rng,
        lo: Point2<f64>,
        hi: Point2<f64>,
        strength: f64,
        bumps: usize,
    ) -> Self {
        let diagonal = (hi - lo).norm();
        let mut warp = Warp {
            centres: Vec::new(),
            amplitudes: Vec::new(),
            widths: Vec::new(),
        };
        for _ in 0..bumps {
            let width = diagonal * rng.range(WIDTHS.0, WIDTHS.1);
            // A bump's displacement gradient peaks at |a| / (σ √e).
            let size = strength * width * std::f64::consts::E.sqrt() * rng.range(0.3, 1.0);
            let angle = rng.range(0.0, std::f64::consts::TAU);
            warp.centres
                .push(Point2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y)));
            warp.amplitudes
                .push(Vector2::new(angle.cos(), angle.sin()) * size);
            warp.widths.push(width);
        }
        warp
    }

    /// Where the warp moves `p`.
    pub fn apply(&self, p: Point2<f64>) -> Point2<f64> {
        let shift: Vector2<f64> = (0..self.centres.len())
            .map(|k| {
                let spread = 2.0 * self.widths[k] * self.widths[k];
                self.amplitudes[k] * (-(p - self.centres[k]).norm_squared() / spread).exp()
            })
            .sum();
        p + shift
    }
}

/// The bounding box of `points`.
pub fn bounds(points: &[Point2<f64>]) -> (Point2<f64>, Point2<f64>) {
    points.iter().fold(
        (
            Point2::new(f64::MAX, f64::MAX),
            Point2::new(f64::MIN, f64::MIN),
        ),
        |(lo, hi), p| {
            (
                Point2::new(lo.x.min(p.x), lo.y.min(p.y)),
                Point2::new(hi.x.max(p.x), hi.y.max(p.y)),
            )
        },
    )
}
