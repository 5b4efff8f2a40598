//! The morphometric plots: the Procrustes-aligned outlines superimposed with their mean
//! ([`OutlinesChart`]), and the shapes' scores on two principal components ([`ScatterChart`]).

use super::axes::{self, AxisLabels, Frame, LegendEntry, LABEL_SIZE, TITLE_SIZE};
use super::canvas::Image;
use super::outline::Placement;
use super::palette::{Color, BLACK, WHITE};
use super::surface::{draw_image, draw_svg, HAlign, Pen, Rect, Surface, TextStyle, VAlign};
use super::text;
use nalgebra::Point2;

/// Pixels above the drawing for the title, and per legend row.
const TITLE_ROW: f32 = 34.0;
const LEGEND_ROW: f32 = 22.0;

/// Closed outlines drawn on one another, thin and translucent, with a mean outline on top.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct OutlinesChart {
    /// The title.
    ///
    /// Default value: empty.
    pub title: String,
    /// The outlines, each a closed polyline, in the coordinates of [`OutlinesChart::mean`]
    /// (y down).
    ///
    /// Default value: none.
    pub outlines: Vec<Vec<Point2<f64>>>,
    /// Each outline's colour (drawn translucent).
    ///
    /// Default value: none.
    pub colors: Vec<Color>,
    /// The mean outline, drawn black and thick.
    ///
    /// Default value: none.
    pub mean: Vec<Point2<f64>>,
    /// Points of the mean to mark with a dot (anchors).
    ///
    /// Default value: none.
    pub marks: Vec<usize>,
    /// Legend entries (a class and its colour), shown with one for the mean.
    ///
    /// Default value: none.
    pub legend: Vec<(String, Color)>,
}

impl OutlinesChart {
    /// An empty chart with a title.
    pub fn new(title: impl Into<String>) -> Self {
        OutlinesChart {
            title: title.into(),
            ..Self::default()
        }
    }

    /// Adds an outline in `color`.
    pub fn with_outline(mut self, outline: Vec<Point2<f64>>, color: Color) -> Self {
        self.outlines.push(outline);
        self.colors.push(color);
        self
    }

    /// Sets the mean and the points of it to mark.
    pub fn with_mean(mut self, mean: Vec<Point2<f64>>, marks: Vec<usize>) -> Self {
        self.mean = mean;
        self.marks = marks;
        self
    }

    /// Sets the legend's class entries.
    pub fn with_legend(mut self, legend: Vec<(String, Color)>) -> Self {
        self.legend = legend;
        self
    }

    fn entries(&self) -> Vec<LegendEntry> {
        let mut entries: Vec<LegendEntry> = self
            .legend
            .iter()
            .map(|(label, color)| LegendEntry {
                label: label.clone(),
                color: *color,
                dashed: false,
                swatch: true,
            })
            .collect();
        entries.push(LegendEntry {
            label: "mean shape".into(),
            color: BLACK,
            dashed: false,
            swatch: false,
        });
        entries
    }

    /// Draws the chart into `bounds` of `surface`.
    pub fn draw(&self, surface: &mut dyn Surface, bounds: Rect) {
        let top = draw_title_and_legend(surface, bounds, &self.title, &self.entries());
        let area = Rect::new(bounds.x, top, bounds.width, bounds.bottom() - top);
        let all: Vec<Point2<f64>> = self
            .outlines
            .iter()
            .flatten()
            .chain(&self.mean)
            .copied()
            .collect();
        let placement = Placement::fit(&all, area, 16.0);
        let closed = |points: &[Point2<f64>]| -> Vec<(f32, f32)> {
            let mut px: Vec<(f32, f32)> = points.iter().map(|p| placement.to_pixel(p)).collect();
            if let Some(&first) = px.first() {
                px.push(first);
            }
            px
        };
        // Fainter the more outlines there are, so that where many agree reads darker.
        let alpha = (255.0 * (6.0 / self.outlines.len().max(1) as f64).clamp(0.12, 0.6)) as u8;
        for (outline, color) in self.outlines.iter().zip(&self.colors) {
            surface.polyline(&closed(outline), Pen::solid(color.with_alpha(alpha), 1.2));
        }
        surface.polyline(&closed(&self.mean), Pen::solid(BLACK, 2.6));
        for &k in &self.marks {
            if let Some(p) = self.mean.get(k) {
                surface.circle(
                    placement.to_pixel(p),
                    4.5,
                    Some(BLACK),
                    Some(Pen::solid(WHITE, 1.5)),
                );
            }
        }
    }

    /// The chart as a `width` × `height` raster.
    pub fn to_image(&self, width: u32, height: u32) -> Image {
        draw_image(width, height, |surface| {
            self.draw(surface, Rect::new(0.0, 0.0, width as f32, height as f32))
        })
    }

    /// The chart as an SVG document, as [`OutlinesChart::to_image`] draws it.
    pub fn to_svg(&self, width: u32, height: u32) -> String {
        draw_svg(width, height, |surface| {
            self.draw(surface, Rect::new(0.0, 0.0, width as f32, height as f32))
        })
    }
}

/// One point of a [`ScatterChart`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterPoint {
    /// Its coordinates.
    pub x: f64,
    /// Its coordinates.
    pub y: f64,
    /// Its fill colour.
    pub color: Color,
    /// A name written beside it (empty for none).
    pub label: String,
}

/// Points on axes of equal scale (a unit is as long across as up), each a coloured dot with an
/// optional name beside it.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct ScatterChart {
    /// The title.
    ///
    /// Default value: empty.
    pub title: String,
    /// The x axis title.
    ///
    /// Default value: empty.
    pub x_label: String,
    /// The y axis title.
    ///
    /// Default value: empty.
    pub y_label: String,
    /// The points.
    ///
    /// Default value: none.
    pub points: Vec<ScatterPoint>,
    /// Legend entries (a class and its colour); none draws no legend.
    ///
    /// Default value: none.
    pub legend: Vec<(String, Color)>,
}

/// Pixels between a scatter chart's bounds (below the title and legend) and its plot area.
const MARGINS: (f32, f32, f32, f32) = (84.0, 8.0, 24.0, 52.0);

impl ScatterChart {
    /// An empty chart with a title and axis titles.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        ScatterChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// Adds a point.
    pub fn with_point(mut self, point: ScatterPoint) -> Self {
        self.points.push(point);
        self
    }

    /// Sets the legend's entries.
    pub fn with_legend(mut self, legend: Vec<(String, Color)>) -> Self {
        self.legend = legend;
        self
    }

    fn entries(&self) -> Vec<LegendEntry> {
        self.legend
            .iter()
            .map(|(label, color)| LegendEntry {
                label: label.clone(),
                color: *color,
                dashed: false,
                swatch: true,
            })
            .collect()
    }

    /// Where the plot area lies when the chart is drawn into `bounds`, and what it shows: the
    /// points' ranges with a margin, widened along one axis so that both have the same scale.
    pub fn frame(&self, bounds: Rect) -> Frame {
        let legend_rows = axes::legend_rows(&self.entries(), bounds.width - 16.0).len();
        let top = TITLE_ROW + LEGEND_ROW * legend_rows as f32;
        let (left, inner_top, right, bottom) = MARGINS;
        let area = bounds.inset(left, top + inner_top, right, bottom);
        let range = |pick: fn(&ScatterPoint) -> f64| {
            let (lo, hi) = self
                .points
                .iter()
                .map(pick)
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            if lo.is_finite() {
                (lo, hi)
            } else {
                (-1.0, 1.0)
            }
        };
        let (x, y) = (range(|p| p.x), range(|p| p.y));
        let span = (x.1 - x.0).max(y.1 - y.0).max(1e-12);
        let pad = 0.08 * span;
        let (w, h) = (area.width.max(1.0) as f64, area.height.max(1.0) as f64);
        let per_pixel = ((x.1 - x.0 + 2.0 * pad) / w).max((y.1 - y.0 + 2.0 * pad) / h);
        let centre = ((x.0 + x.1) / 2.0, (y.0 + y.1) / 2.0);
        Frame {
            area,
            x: (
                centre.0 - per_pixel * w / 2.0,
                centre.0 + per_pixel * w / 2.0,
            ),
            y: (
                centre.1 - per_pixel * h / 2.0,
                centre.1 + per_pixel * h / 2.0,
            ),
        }
    }

    /// Draws the chart into `bounds` of `surface`.
    pub fn draw(&self, surface: &mut dyn Surface, bounds: Rect) {
        draw_title_and_legend(surface, bounds, &self.title, &self.entries());
        let frame = self.frame(bounds);
        axes::draw_axes(
            surface,
            &frame,
            AxisLabels {
                x: &self.x_label,
                y: &self.y_label,
                x_integer: false,
                y_integer: false,
            },
        );
        // The axes through the origin, where the mean shape scores.
        let axis = Pen::dashed(Color::rgb(150, 150, 150), 1.0);
        let (ox, oy) = frame.to_pixel(0.0, 0.0);
        let area = frame.area;
        if (area.x..=area.right()).contains(&ox) {
            surface.polyline(&[(ox, area.y), (ox, area.bottom())], axis);
        }
        if (area.y..=area.bottom()).contains(&oy) {
            surface.polyline(&[(area.x, oy), (area.right(), oy)], axis);
        }
        let style = TextStyle::new(9.5)
            .colored(Color::rgb(60, 60, 60))
            .anchored(HAlign::Left, VAlign::Middle);
        for p in &self.points {
            let at = frame.to_pixel(p.x, p.y);
            surface.circle(at, 4.5, Some(p.color), Some(Pen::solid(BLACK, 0.8)));
        }
        // Names right of their dots, else left, above or below, else not at all: never on
        // another name or dot.
        let mut placed: Vec<Rect> = self
            .points
            .iter()
            .map(|p| {
                let (x, y) = frame.to_pixel(p.x, p.y);
                Rect::new(x - 5.0, y - 5.0, 10.0, 10.0)
            })
            .collect();
        let (ascent, descent) = text::metrics(style.size, false);
        let height = ascent - descent;
        for p in self.points.iter().filter(|p| !p.label.is_empty()) {
            let at = frame.to_pixel(p.x, p.y);
            let width = text::width(&p.label, style.size, false);
            let candidates = [
                (at.0 + 7.0, at.1, HAlign::Left),
                (at.0 - 7.0, at.1, HAlign::Right),
                (at.0, at.1 - 11.0, HAlign::Center),
                (at.0, at.1 + 11.0, HAlign::Center),
            ];
            let rect_of = |(x, y, h): (f32, f32, HAlign)| {
                let left = match h {
                    HAlign::Left => x,
                    HAlign::Right => x - width,
                    HAlign::Center => x - width / 2.0,
                };
                Rect::new(left, y - height / 2.0, width, height)
            };
            let overlaps = |a: &Rect, b: &Rect| {
                a.x < b.right() && b.x < a.right() && a.y < b.bottom() && b.y < a.bottom()
            };
            let free = candidates.into_iter().find(|&c| {
                let r = rect_of(c);
                r.x >= bounds.x
                    && r.right() <= bounds.right()
                    && !placed.iter().any(|q| overlaps(q, &r))
            });
            if let Some(c) = free {
                placed.push(rect_of(c));
                surface.text((c.0, c.1), &p.label, style.anchored(c.2, VAlign::Middle));
            }
        }
    }

    /// The chart as a `width` × `height` raster.
    pub fn to_image(&self, width: u32, height: u32) -> Image {
        draw_image(width, height, |surface| {
            self.draw(surface, Rect::new(0.0, 0.0, width as f32, height as f32))
        })
    }

    /// The chart as an SVG document, as [`ScatterChart::to_image`] draws it.
    pub fn to_svg(&self, width: u32, height: u32) -> String {
        draw_svg(width, height, |surface| {
            self.draw(surface, Rect::new(0.0, 0.0, width as f32, height as f32))
        })
    }
}

/// Draws a title and legend rows at the top of `bounds`; returns where the drawing below them
/// starts.
fn draw_title_and_legend(
    surface: &mut dyn Surface,
    bounds: Rect,
    title: &str,
    entries: &[LegendEntry],
) -> f32 {
    let size = text::fit_size(title, TITLE_SIZE, 9.0, bounds.width - 16.0, true);
    surface.text(
        (bounds.x + bounds.width / 2.0, bounds.y + 10.0),
        title,
        TextStyle::new(size)
            .bold()
            .anchored(HAlign::Center, VAlign::Top),
    );
    let rows = axes::legend_rows(entries, bounds.width - 16.0);
    for (k, row) in rows.iter().enumerate() {
        axes::draw_legend(
            surface,
            row,
            bounds.x + bounds.width / 2.0,
            bounds.y + TITLE_ROW + LABEL_SIZE / 2.0 + LEGEND_ROW * k as f32,
            bounds.width - 16.0,
        );
    }
    bounds.y + TITLE_ROW + LEGEND_ROW * rows.len() as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::palette::OKABE_ITO;

    #[test]
    fn scatter_axes_have_equal_scale_and_hold_every_point() {
        let chart = ScatterChart::new("t", "x", "y")
            .with_point(ScatterPoint {
                x: -2.0,
                y: 0.1,
                color: OKABE_ITO[0],
                label: "a".into(),
            })
            .with_point(ScatterPoint {
                x: 3.0,
                y: -0.2,
                color: OKABE_ITO[1],
                label: String::new(),
            });
        let frame = chart.frame(Rect::new(0.0, 0.0, 600.0, 500.0));
        let sx = (frame.x.1 - frame.x.0) / frame.area.width as f64;
        let sy = (frame.y.1 - frame.y.0) / frame.area.height as f64;
        assert!((sx - sy).abs() < 1e-9 * sx);
        assert!(frame.x.0 < -2.0 && frame.x.1 > 3.0 && frame.y.0 < -0.2 && frame.y.1 > 0.1);
        // The first point's dot is drawn in its colour.
        let image = chart.to_image(600, 500);
        let (px, py) = frame.to_pixel(-2.0, 0.1);
        assert_eq!(image.pixel(px as u32, py as u32), Some(OKABE_ITO[0]));
    }

    #[test]
    fn outlines_draw_the_mean_on_top() {
        let square: Vec<Point2<f64>> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect();
        let chart = OutlinesChart::new("t")
            .with_outline(square.clone(), OKABE_ITO[2])
            .with_mean(square, vec![]);
        let image = chart.to_image(300, 300);
        // The middle of the square's bottom edge is black (the mean over the outline).
        let svg = chart.to_svg(300, 300);
        assert!(svg.contains("stroke-opacity"));
        let dark = (0..300)
            .filter(|&y| image.pixel(150, y).is_some_and(|c| c.r < 40 && c.g < 40))
            .count();
        assert!(dark >= 4, "{dark}");
    }
}
