//! `LineChart`: series of (x, y) points on axes with a title and a legend, drawn to a PNG or
//! an SVG; several charts can share one picture, stacked.

use super::axes::{self, AxisLabels, Frame, LegendEntry, TITLE_SIZE};
use super::canvas::Image;
use super::palette::Color;
use super::surface::{HAlign, Pen, Rect, Surface, TextStyle, VAlign};
use super::svg::SvgDocument;
use super::text;

/// One series of a [`LineChart`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend text.
    pub label: String,
    /// The points, joined in order.
    pub points: Vec<(f64, f64)>,
    /// The line colour.
    pub color: Color,
    /// Drawn dashed.
    pub dashed: bool,
    /// A dot on every point (for short series such as iterations).
    pub markers: bool,
}

impl Series {
    /// A solid series without markers.
    pub fn new(label: impl Into<String>, color: Color, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            color,
            dashed: false,
            markers: false,
        }
    }

    /// Drawn dashed.
    pub fn dashed(mut self) -> Series {
        self.dashed = true;
        self
    }

    /// With a dot on every point.
    pub fn with_markers(mut self) -> Series {
        self.markers = true;
        self
    }
}

/// The cumulative-error curve of paper Fig. 6b: the `k`-th smallest of `errors` drawn as a step
/// from x = (k − 1)/m to x = k/m, so y at x is the error below which a fraction x of the maps lie.
pub fn cumulative(errors: &[f64]) -> Vec<(f64, f64)> {
    let mut sorted: Vec<f64> = errors.iter().copied().filter(|e| e.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    let m = sorted.len() as f64;
    if sorted.len() > CUMULATIVE_STEPS {
        // One step per value would be more steps than pixels: the curve at evenly spaced
        // fractions instead, ends included.
        return (0..=CUMULATIVE_STEPS)
            .map(|s| {
                let k = (s * (sorted.len() - 1)) / CUMULATIVE_STEPS;
                (k as f64 / (m - 1.0), sorted[k])
            })
            .collect();
    }
    let mut points = Vec::with_capacity(2 * sorted.len());
    for (k, &e) in sorted.iter().enumerate() {
        points.push((k as f64 / m, e));
        points.push(((k + 1) as f64 / m, e));
    }
    points
}

/// Most values [`cumulative`] draws as steps; more are sampled at this many fractions.
pub const CUMULATIVE_STEPS: usize = 4096;

/// A line plot: title, axes with ticks and numbers, axis titles, a legend when there are several
/// series.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct LineChart {
    /// The title above the plot.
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
    /// The x range shown; `None` fits the data with nice ends.
    ///
    /// Default value: `None`.
    pub x_range: Option<(f64, f64)>,
    /// The y range shown; `None` fits the data with nice ends.
    ///
    /// Default value: `None`.
    pub y_range: Option<(f64, f64)>,
    /// Whole-number x ticks only (iterations).
    ///
    /// Default value: false.
    pub x_integer: bool,
    /// The series, drawn in order.
    ///
    /// Default value: none.
    pub series: Vec<Series>,
}

/// Pixels between a chart's bounds and its plot area: left, top (without legend), right, bottom.
const MARGINS: (f32, f32, f32, f32) = (78.0, 38.0, 22.0, 52.0);
/// Extra top margin when a legend row is drawn.
const LEGEND_ROW: f32 = 22.0;

impl LineChart {
    /// A chart with a title and axis titles and no series yet.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..LineChart::default()
        }
    }

    /// Adds a series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Sets [`LineChart::x_range`].
    pub fn with_x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Sets [`LineChart::y_range`].
    pub fn with_y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Sets [`LineChart::x_integer`].
    pub fn with_x_integer(mut self, value: bool) -> Self {
        self.x_integer = value;
        self
    }

    fn data_range(&self, pick: impl Fn(&(f64, f64)) -> f64, integer: bool) -> (f64, f64) {
        let values = self.series.iter().flat_map(|s| s.points.iter().map(&pick));
        let (lo, hi) = values
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        axes::nice_range(lo, hi, integer)
    }

    /// The legend's entries, one per series; none for a single series.
    fn legend(&self) -> Vec<LegendEntry> {
        if self.series.len() < 2 {
            return Vec::new();
        }
        self.series
            .iter()
            .map(|s| LegendEntry {
                label: s.label.clone(),
                color: s.color,
                dashed: s.dashed,
                swatch: false,
            })
            .collect()
    }

    /// Where the plot area lies when the chart is drawn into `bounds`, and what it shows.
    pub fn frame(&self, bounds: Rect) -> Frame {
        let (left, mut top, right, bottom) = MARGINS;
        let legend = self.legend();
        top += LEGEND_ROW * axes::legend_rows(&legend, bounds.width - 16.0).len() as f32;
        Frame {
            area: bounds.inset(left, top, right, bottom),
            x: self
                .x_range
                .unwrap_or_else(|| self.data_range(|p| p.0, self.x_integer)),
            y: self
                .y_range
                .unwrap_or_else(|| self.data_range(|p| p.1, false)),
        }
    }

    /// Draws the chart into `bounds` of `surface`.
    pub fn draw(&self, surface: &mut dyn Surface, bounds: Rect) {
        let frame = self.frame(bounds);
        let title_size = text::fit_size(&self.title, TITLE_SIZE, 9.0, bounds.width - 16.0, true);
        surface.text(
            (bounds.x + bounds.width / 2.0, bounds.y + 10.0),
            &self.title,
            TextStyle::new(title_size)
                .bold()
                .anchored(HAlign::Center, VAlign::Top),
        );
        let legend = self.legend();
        for (k, row) in axes::legend_rows(&legend, bounds.width - 16.0)
            .into_iter()
            .enumerate()
        {
            // Centred over the plot area, unless the row is wider than that: then over the
            // whole chart, so that it stays inside it.
            let center = if axes::legend_width(row) <= frame.area.width {
                frame.area.x + frame.area.width / 2.0
            } else {
                bounds.x + bounds.width / 2.0
            };
            axes::draw_legend(
                surface,
                row,
                center,
                bounds.y + MARGINS.1 + 4.0 + LEGEND_ROW * k as f32,
                bounds.width - 16.0,
            );
        }
        axes::draw_axes(
            surface,
            &frame,
            AxisLabels {
                x: &self.x_label,
                y: &self.y_label,
                x_integer: self.x_integer,
                y_integer: false,
            },
        );
        for series in &self.series {
            let points: Vec<(f32, f32)> = series
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&(x, y)| frame.to_pixel(x, y))
                .collect();
            let pen = Pen {
                color: series.color,
                width: 2.5,
                dashed: series.dashed,
            };
            surface.polyline(&points, pen);
            if series.markers {
                for &p in &points {
                    surface.circle(p, 3.5, Some(series.color), None);
                }
            }
        }
    }

    /// The chart alone as a `width` × `height` raster.
    pub fn to_image(&self, width: u32, height: u32) -> Image {
        stack_image(std::slice::from_ref(self), width, height)
    }
}

fn stack_bounds(count: usize, width: u32, height: u32) -> impl Iterator<Item = Rect> {
    let h = height as f32 / count.max(1) as f32;
    (0..count).map(move |k| Rect::new(0.0, k as f32 * h, width as f32, h))
}

/// `charts` stacked top to bottom in one raster, each `height / charts.len()` tall.
pub fn stack_image(charts: &[LineChart], width: u32, height: u32) -> Image {
    let mut image = Image::new(width, height);
    for (chart, bounds) in charts.iter().zip(stack_bounds(charts.len(), width, height)) {
        chart.draw(&mut image, bounds);
    }
    image
}

/// `charts` stacked top to bottom in one SVG document, as [`stack_image`] draws them.
pub fn stack_svg(charts: &[LineChart], width: u32, height: u32) -> String {
    let mut doc = SvgDocument::new(width, height);
    for (chart, bounds) in charts.iter().zip(stack_bounds(charts.len(), width, height)) {
        chart.draw(&mut doc, bounds);
    }
    doc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cumulative_steps_through_sorted_errors() {
        let c = cumulative(&[0.5, 0.1]);
        assert_eq!(c, vec![(0.0, 0.1), (0.5, 0.1), (0.5, 0.5), (1.0, 0.5)]);
        assert!(cumulative(&[]).is_empty());
    }
}
