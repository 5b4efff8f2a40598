//! Axes: "nice" tick values, the data-to-pixel mapping of a plot area, frames with ticks and
//! numbers, axis titles and legends.

use super::palette::{Color, BLACK, DARK_GREY, LIGHT_GREY};
use super::surface::{HAlign, Pen, Rect, Surface, TextStyle, VAlign};
use super::text;

/// Font size of tick numbers, in pixels.
pub const TICK_SIZE: f32 = 11.0;
/// Font size of axis titles and legend entries, in pixels.
pub const LABEL_SIZE: f32 = 12.0;
/// Font size of plot titles, in pixels.
pub const TITLE_SIZE: f32 = 14.0;

/// A step of 1, 2, 2.5 or 5 × 10ᵏ that splits `span` into about `count` intervals.
pub fn nice_step(span: f64, count: usize) -> f64 {
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let raw = span / count.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    let fraction = raw / power;
    let nice = if fraction <= 1.0 {
        1.0
    } else if fraction <= 2.0 {
        2.0
    } else if fraction <= 2.5 {
        2.5
    } else if fraction <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * power
}

/// A range that holds `lo`..`hi` with ends on multiples of a nice step; a single value or an
/// empty range widens to a unit around it. `integer` keeps steps whole (iterations, counts).
pub fn nice_range(lo: f64, hi: f64, integer: bool) -> (f64, f64) {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() {
        (lo.min(hi), lo.max(hi))
    } else {
        (0.0, 1.0)
    };
    if hi - lo < 1e-12 * hi.abs().max(1.0) {
        if lo == 0.0 {
            hi = 1.0;
        } else {
            let pad = lo.abs() * 0.5;
            lo -= pad;
            hi += pad;
        }
    }
    let mut step = nice_step(hi - lo, 5);
    if integer {
        step = step.max(1.0).round();
    }
    (
        (lo / step + 1e-9).floor() * step,
        (hi / step - 1e-9).ceil() * step,
    )
}

/// Tick values within `lo..=hi`, about `count` of them, on multiples of a nice step.
pub fn ticks(lo: f64, hi: f64, count: usize, integer: bool) -> Vec<f64> {
    let mut step = nice_step(hi - lo, count);
    if integer {
        step = step.max(1.0).round();
    }
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick number with as many decimals as the step between ticks needs.
pub fn format_tick(value: f64, step: f64) -> String {
    if value == 0.0 {
        return "0".into();
    }
    let magnitude = value.abs();
    if !(1e-4..1e6).contains(&magnitude) {
        return format!("{value:.1e}");
    }
    let decimals = if step >= 1.0 || step <= 0.0 {
        0
    } else {
        let d = (-step.log10()).ceil() as usize;
        // 0.25 needs 2 decimals, although its step is above 0.1.
        let rounded = format!("{:.*}", d, step).parse::<f64>().unwrap_or(step);
        if (rounded - step).abs() > step * 1e-6 {
            d + 1
        } else {
            d
        }
    };
    format!("{value:.decimals$}")
}

/// A plot area: where in the picture it lies and which data ranges it shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// The plot area in pixels.
    pub area: Rect,
    /// The x range shown, left to right.
    pub x: (f64, f64),
    /// The y range shown, bottom to top.
    pub y: (f64, f64),
}

impl Frame {
    /// The pixel of data point (`x`, `y`).
    pub fn to_pixel(&self, x: f64, y: f64) -> (f32, f32) {
        let fx = (x - self.x.0) / (self.x.1 - self.x.0);
        let fy = (y - self.y.0) / (self.y.1 - self.y.0);
        (
            self.area.x + (fx as f32) * self.area.width,
            self.area.bottom() - (fy as f32) * self.area.height,
        )
    }
}

/// How the axes of a frame are labelled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLabels<'a> {
    /// The x axis title.
    pub x: &'a str,
    /// The y axis title.
    pub y: &'a str,
    /// Whole-number x ticks only.
    pub x_integer: bool,
    /// Whole-number y ticks only.
    pub y_integer: bool,
}

/// Draws grid lines, the frame, ticks with numbers and the axis titles around `frame`.
pub fn draw_axes(surface: &mut dyn Surface, frame: &Frame, labels: AxisLabels) {
    let area = frame.area;
    let tick_style = TextStyle::new(TICK_SIZE).colored(DARK_GREY);
    let grid = Pen::solid(LIGHT_GREY, 1.0);
    let axis = Pen::solid(BLACK, 1.0);
    let x_ticks = ticks(frame.x.0, frame.x.1, 6, labels.x_integer);
    let x_step = x_ticks.get(1).map_or(1.0, |b| b - x_ticks[0]);
    for &t in &x_ticks {
        let (px, _) = frame.to_pixel(t, frame.y.0);
        surface.polyline(&[(px, area.y), (px, area.bottom())], grid);
        surface.polyline(&[(px, area.bottom()), (px, area.bottom() + 5.0)], axis);
        surface.text(
            (px, area.bottom() + 8.0),
            &format_tick(t, x_step),
            tick_style.anchored(HAlign::Center, VAlign::Top),
        );
    }
    let y_ticks = ticks(frame.y.0, frame.y.1, 6, labels.y_integer);
    let y_step = y_ticks.get(1).map_or(1.0, |b| b - y_ticks[0]);
    let mut widest: f32 = 0.0;
    for &t in &y_ticks {
        let (_, py) = frame.to_pixel(frame.x.0, t);
        surface.polyline(&[(area.x, py), (area.right(), py)], grid);
        surface.polyline(&[(area.x - 5.0, py), (area.x, py)], axis);
        let label = format_tick(t, y_step);
        widest = widest.max(text::width(&label, TICK_SIZE, false));
        surface.text(
            (area.x - 8.0, py),
            &label,
            tick_style.anchored(HAlign::Right, VAlign::Middle),
        );
    }
    surface.stroke_rect(area, axis);
    let title = TextStyle::new(LABEL_SIZE);
    let (cx, cy) = area.center();
    surface.text(
        (cx, area.bottom() + 28.0),
        labels.x,
        title.anchored(HAlign::Center, VAlign::Top),
    );
    surface.text(
        (area.x - widest - 16.0, cy),
        labels.y,
        title.anchored(HAlign::Center, VAlign::Bottom).vertical(),
    );
}

/// One legend entry: a line sample (solid or dashed) or a filled swatch, and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// The entry's text.
    pub label: String,
    /// The colour of its sample.
    pub color: Color,
    /// A dashed line sample (for a series drawn dashed).
    pub dashed: bool,
    /// A filled square instead of a line sample.
    pub swatch: bool,
}

/// Width in pixels of a row of legend entries at the full text size.
pub(crate) fn legend_width(entries: &[LegendEntry]) -> f32 {
    entries
        .iter()
        .map(|e| 30.0 + text::width(&e.label, LABEL_SIZE, false) + 18.0)
        .sum::<f32>()
        - 18.0
}

/// `entries` split, in order, into rows at most `max_width` wide at the full text size (an
/// entry wider than that alone gets a row, which [`draw_legend`] shrinks).
pub(crate) fn legend_rows(entries: &[LegendEntry], max_width: f32) -> Vec<&[LegendEntry]> {
    let mut rows = Vec::new();
    let mut start = 0;
    for end in 1..=entries.len() {
        if end - start > 1 && legend_width(&entries[start..end]) > max_width {
            rows.push(&entries[start..end - 1]);
            start = end - 1;
        }
    }
    if start < entries.len() {
        rows.push(&entries[start..]);
    }
    rows
}

/// Draws `entries` in one row centred on (`center_x`, `middle_y`), shrinking the text if the
/// row is wider than `max_width`.
pub fn draw_legend(
    surface: &mut dyn Surface,
    entries: &[LegendEntry],
    center_x: f32,
    middle_y: f32,
    max_width: f32,
) {
    if entries.is_empty() {
        return;
    }
    let full = legend_width(entries);
    let size = if full > max_width {
        (LABEL_SIZE * max_width / full).max(7.0)
    } else {
        LABEL_SIZE
    };
    let shrink = size / LABEL_SIZE;
    let mut x = center_x - full * shrink / 2.0;
    for entry in entries {
        if entry.swatch {
            surface.fill_rect(
                Rect::new(x + 6.0 * shrink, middle_y - 6.0, 12.0 * shrink, 12.0),
                entry.color,
            );
        } else {
            let pen = Pen {
                color: entry.color,
                width: 2.5,
                dashed: entry.dashed,
            };
            surface.polyline(&[(x, middle_y), (x + 24.0 * shrink, middle_y)], pen);
        }
        x += 30.0 * shrink;
        surface.text(
            (x, middle_y),
            &entry.label,
            TextStyle::new(size).anchored(HAlign::Left, VAlign::Middle),
        );
        x += text::width(&entry.label, size, false) + 18.0 * shrink;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ticks() {
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(10.0, 4), 2.5);
        assert_eq!(nice_range(0.013, 0.47, false), (0.0, 0.5));
        assert_eq!(nice_range(0.0, 0.0, false), (0.0, 1.0));
        assert_eq!(nice_range(0.0, 3.0, true), (0.0, 3.0));
        assert_eq!(
            ticks(0.0, 1.0, 5, false),
            vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]
        );
        assert_eq!(ticks(0.0, 2.0, 6, true), vec![0.0, 1.0, 2.0]);
        assert_eq!(format_tick(0.25, 0.25), "0.25");
        assert_eq!(format_tick(0.6000000000000001, 0.2), "0.6");
        assert_eq!(format_tick(3.0, 1.0), "3");
        assert_eq!(format_tick(2e-5, 1e-5), "2.0e-5");
    }

    #[test]
    fn frame_maps_corners() {
        let frame = Frame {
            area: Rect::new(10.0, 20.0, 100.0, 50.0),
            x: (0.0, 1.0),
            y: (0.0, 2.0),
        };
        assert_eq!(frame.to_pixel(0.0, 0.0), (10.0, 70.0));
        assert_eq!(frame.to_pixel(1.0, 2.0), (110.0, 20.0));
    }
}
