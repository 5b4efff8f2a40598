//! The picture of one pair's correspondence ([`crate::align`]): the first outline coloured by
//! point index, the second coloured through the map, so that matching parts share a colour.

use super::canvas::Image;
use super::outline::{self, Placement};
use super::palette::{self, DARK_GREY, LIGHT_GREY};
use super::surface::{HAlign, Pen, Rect, Surface, TextStyle, VAlign};
use crate::PairAlignment;

/// Draws `pair` on a `width` × `height` picture: outline A (named `names.0`) in a hue ramp
/// of its point index on the left, outline B (`names.1`) on the right, each of its points in
/// the colour of the point of A that `map_ba` sends it to (colours are pulled back, so every
/// point of B gets one).
pub fn draw_pair(pair: &PairAlignment, names: (&str, &str), width: u32, height: u32) -> Image {
    let mut image = Image::new(width, height);
    let (w, h) = (width as f32, height as f32);
    let panel = w / 2.0;
    let band = (panel / 60.0).clamp(2.5, 6.0);
    let n = pair.points_a.len().max(1);
    let colors: Vec<_> = (0..n).map(|p| palette::hue(p as f64 / n as f64)).collect();
    let pulled: Vec<_> = pair
        .map_ba
        .image()
        .iter()
        .map(|&p| colors[p as usize])
        .collect();
    let sides = [
        (names.0, &pair.points_a, colors, "coloured by point index"),
        (names.1, &pair.points_b, pulled, "coloured through the map"),
    ];
    for (k, (name, points, colors, caption)) in sides.into_iter().enumerate() {
        let x = panel * k as f32;
        let centre = x + panel / 2.0;
        let bold = TextStyle::new(13.0).bold();
        image.text(
            (centre, 8.0),
            name,
            bold.anchored(HAlign::Center, VAlign::Top),
        );
        let grey = TextStyle::new(11.0).colored(DARK_GREY);
        image.text(
            (centre, 27.0),
            caption,
            grey.anchored(HAlign::Center, VAlign::Top),
        );
        if k > 0 {
            image.polyline(&[(x, 8.0), (x, h - 8.0)], Pen::solid(LIGHT_GREY, 1.0));
        }
        let area = Rect::new(x, 44.0, panel, (h - 52.0).max(1.0));
        let placement = Placement::fit(points, area, band + 6.0);
        let px: Vec<(f32, f32)> = points.iter().map(|p| placement.to_pixel(p)).collect();
        outline::draw_colored(&mut image, &px, &colors, band);
    }
    image
}
