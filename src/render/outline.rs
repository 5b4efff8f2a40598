//! Outlines: fitting a shape into a box (y down, as in its file), drawing it as a thick band
//! coloured point by point, and landmark markers.

use super::canvas::Image;
use super::palette::{Color, BLACK, WHITE};
use super::surface::{Pen, Rect, Surface};
use nalgebra::Point2;

/// A uniform scale and offset that put a shape's bounding box in the middle of a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    scale: f64,
    offset: (f64, f64),
}

impl Placement {
    /// The placement that fits `points` into `rect` less `padding` pixels on each side, keeping
    /// the aspect ratio and the files' y-down orientation.
    pub fn fit(points: &[Point2<f64>], rect: Rect, padding: f32) -> Placement {
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in points.iter().filter(|p| p.x.is_finite() && p.y.is_finite()) {
            lo = (lo.0.min(p.x), lo.1.min(p.y));
            hi = (hi.0.max(p.x), hi.1.max(p.y));
        }
        if !(lo.0.is_finite() && hi.0.is_finite()) {
            lo = (0.0, 0.0);
            hi = (1.0, 1.0);
        }
        let inner = rect.inset(padding, padding, padding, padding);
        let (w, h) = ((hi.0 - lo.0).max(1e-12), (hi.1 - lo.1).max(1e-12));
        let scale = (inner.width as f64 / w).min(inner.height as f64 / h);
        let (cx, cy) = inner.center();
        Placement {
            scale,
            offset: (
                cx as f64 - scale * (lo.0 + hi.0) / 2.0,
                cy as f64 - scale * (lo.1 + hi.1) / 2.0,
            ),
        }
    }

    /// The pixel of point `p`.
    pub fn to_pixel(self, p: &Point2<f64>) -> (f32, f32) {
        (
            (self.offset.0 + self.scale * p.x) as f32,
            (self.offset.1 + self.scale * p.y) as f32,
        )
    }
}

fn midpoint(a: (f32, f32), b: (f32, f32)) -> (f32, f32) {
    ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0)
}

/// Draws the closed outline through `points` (pixels) `width` px thick, the stretch around each
/// point (from the midpoint of its edge before to the midpoint of its edge after) in that
/// point's colour; consecutive points of one colour form one stroke.
///
/// # Panics
/// When `colors` is shorter than `points`.
pub fn draw_colored(
    surface: &mut dyn Surface,
    points: &[(f32, f32)],
    colors: &[Color],
    width: f32,
) {
    let n = points.len();
    if n == 0 {
        return;
    }
    let start = (0..n).find(|&k| colors[k] != colors[(k + n - 1) % n]);
    let Some(start) = start else {
        let mut closed = points.to_vec();
        closed.push(points[0]);
        surface.polyline(&closed, Pen::solid(colors[0], width));
        return;
    };
    let mut k = 0;
    while k < n {
        let first = (start + k) % n;
        let color = colors[first];
        let mut run = vec![midpoint(points[(first + n - 1) % n], points[first])];
        while k < n && colors[(start + k) % n] == color {
            run.push(points[(start + k) % n]);
            k += 1;
        }
        let last = (start + k - 1) % n;
        run.push(midpoint(points[last], points[(last + 1) % n]));
        surface.polyline(&run, Pen::solid(color, width));
    }
}

/// A true landmark: a black dot with a white ring.
pub fn landmark(surface: &mut dyn Surface, at: (f32, f32)) {
    surface.circle(at, 4.5, Some(BLACK), Some(Pen::solid(WHITE, 1.5)));
}

/// Where a map sends a landmark: a hollow ring joined to the true landmark by a dashed line.
pub fn predicted_landmark(surface: &mut dyn Surface, at: (f32, f32), truth: (f32, f32)) {
    surface.polyline(&[at, truth], Pen::dashed(BLACK, 1.2));
    surface.circle(
        at,
        5.0,
        Some(WHITE.with_alpha(160)),
        Some(Pen::solid(BLACK, 1.6)),
    );
}

/// A small picture of one outline, in `colors` (one per point) or dark grey.
pub fn thumbnail(points: &[Point2<f64>], colors: Option<&[Color]>, side: u32) -> Image {
    let mut image = Image::new(side, side);
    let rect = Rect::new(0.0, 0.0, side as f32, side as f32);
    let placement = Placement::fit(points, rect, 6.0);
    let px: Vec<(f32, f32)> = points.iter().map(|p| placement.to_pixel(p)).collect();
    let grey = vec![Color::rgb(70, 70, 70); points.len()];
    draw_colored(&mut image, &px, colors.unwrap_or(&grey), 2.5);
    image
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_centres_and_keeps_aspect() {
        let points = [Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)];
        let p = Placement::fit(&points, Rect::new(0.0, 0.0, 100.0, 100.0), 0.0);
        assert_eq!(p.to_pixel(&points[0]), (0.0, 25.0));
        assert_eq!(p.to_pixel(&points[1]), (100.0, 75.0));
    }
}
