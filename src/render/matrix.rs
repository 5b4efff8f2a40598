//! `MatrixChart`: n × n values per ordered pair (rows = source, columns = target) as coloured
//! cells, one or more panels side by side on a shared colour scale with a colour bar (paper
//! Figs. 7b, 7c and 11).

use super::axes::{self, LABEL_SIZE, TICK_SIZE, TITLE_SIZE};
use super::canvas::Image;
use super::palette::{viridis, BLACK, DARK_GREY, MISSING};
use super::surface::{draw_image, draw_svg, HAlign, Pen, Rect, Surface, TextStyle, VAlign};
use super::text;
use crate::PairTable;

/// Shapes up to this many get their names as tick labels; more get index ticks.
pub const MAX_NAMED: usize = 40;

/// Width of the class strips beside a matrix's labels, in pixels.
const CLASS_STRIP: f32 = 6.0;

/// A matrix plot: one or more n × n panels on one colour scale.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MatrixChart {
    /// The title above the panels.
    ///
    /// Default value: empty.
    pub title: String,
    /// The shape names, in row (and column) order.
    ///
    /// Default value: none.
    pub names: Vec<String>,
    /// Each panel's subtitle and values, for source `i` (row) and target `j` (column); cells
    /// without a value (the diagonal, pairs without truth) are drawn grey.
    ///
    /// Default value: none.
    pub panels: Vec<(String, PairTable<f64>)>,
    /// Each shape's class number (a [`super::category`] colour), drawn as a strip beside the
    /// row and column labels; empty when the shapes have no classes.
    ///
    /// Default value: none.
    pub classes: Vec<Option<usize>>,
    /// The colour bar's title.
    ///
    /// Default value: empty.
    pub scale_label: String,
    /// The colour scale's range; `None` runs from 0 (or the smallest value, if negative) to the
    /// largest value over all panels.
    ///
    /// Default value: `None`.
    pub range: Option<(f64, f64)>,
    /// Whole-number colour bar ticks (counts).
    ///
    /// Default value: false.
    pub integer: bool,
}

impl MatrixChart {
    /// A chart with a title, shape names and colour bar title, and no panels yet.
    pub fn new(
        title: impl Into<String>,
        names: Vec<String>,
        scale_label: impl Into<String>,
    ) -> Self {
        MatrixChart {
            title: title.into(),
            names,
            panels: Vec::new(),
            scale_label: scale_label.into(),
            range: None,
            integer: false,
            classes: Vec::new(),
        }
    }

    /// The width of the class strips: 0 without classes.
    fn strip(&self) -> f32 {
        if self.classes.iter().any(Option::is_some) {
            CLASS_STRIP
        } else {
            0.0
        }
    }

    /// Sets [`MatrixChart::classes`].
    pub fn with_classes(mut self, classes: Vec<Option<usize>>) -> Self {
        self.classes = classes;
        self
    }

    /// Adds a panel.
    pub fn with_panel(mut self, subtitle: impl Into<String>, values: PairTable<f64>) -> Self {
        self.panels.push((subtitle.into(), values));
        self
    }

    /// Sets [`MatrixChart::integer`].
    pub fn with_integer(mut self, value: bool) -> Self {
        self.integer = value;
        self
    }

    /// Sets [`MatrixChart::range`].
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }

    /// The colour scale: the given range, or 0 (or the minimum) to the maximum value.
    pub fn scale(&self) -> (f64, f64) {
        if let Some(range) = self.range {
            return range;
        }
        let values = self
            .panels
            .iter()
            .flat_map(|(_, v)| v.values().copied())
            .filter(|v| v.is_finite());
        let (lo, hi) = values.fold((0.0_f64, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if hi.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (lo, lo + 1.0)
        }
    }

    /// Draws the chart onto a `width` × `height` surface.
    pub fn draw(&self, surface: &mut dyn Surface, width: f32, height: f32) {
        let n = self.names.len();
        let panels = self.panels.len().max(1) as f32;
        let named = n <= MAX_NAMED;
        let mut name_size: f32 = match n {
            0..=12 => 11.0,
            13..=24 => 9.0,
            _ => 8.0,
        };
        let names_width = |size: f32| {
            self.names
                .iter()
                .map(|s| text::width(s, size, false))
                .fold(0.0, f32::max)
                .min(110.0)
        };
        let colorbar = 110.0;
        let gap = 24.0;
        let top = 40.0 + 24.0;
        let (mut margin, mut side) = (0.0, 0.0);
        for _ in 0..3 {
            let labels = if named { names_width(name_size) } else { 24.0 };
            margin = labels + 10.0 + 22.0 + self.strip();
            side = ((width - colorbar - 10.0 - panels * margin - (panels - 1.0) * gap) / panels)
                .min(height - top - margin - 8.0)
                .max(10.0);
            let cell = side / n.max(1) as f32;
            if !named || cell >= name_size * 1.1 {
                break;
            }
            name_size = (cell * 0.9).max(5.0);
        }
        let title_size = text::fit_size(&self.title, TITLE_SIZE, 9.0, width - 16.0, true);
        surface.text(
            (width / 2.0, 10.0),
            &self.title,
            TextStyle::new(title_size)
                .bold()
                .anchored(HAlign::Center, VAlign::Top),
        );
        let (lo, hi) = self.scale();
        let total = panels * (margin + side) + (panels - 1.0) * gap + colorbar;
        let mut x = ((width - total) / 2.0).max(0.0);
        for (subtitle, values) in &self.panels {
            let area = Rect::new(x + margin, top, side, side);
            self.draw_panel(surface, area, subtitle, values, (lo, hi), name_size, named);
            x += margin + side + gap;
        }
        let bar = Rect::new(x - gap + 20.0, top, 16.0, side);
        self.draw_colorbar(surface, bar, (lo, hi));
    }

    #[allow(clippy::too_many_arguments)]
    fn draw_panel(
        &self,
        surface: &mut dyn Surface,
        area: Rect,
        subtitle: &str,
        values: &PairTable<f64>,
        (lo, hi): (f64, f64),
        name_size: f32,
        named: bool,
    ) {
        let n = self.names.len();
        let cell = area.width / n.max(1) as f32;
        surface.text(
            (area.x + area.width / 2.0, area.y - 6.0),
            subtitle,
            TextStyle::new(LABEL_SIZE)
                .bold()
                .anchored(HAlign::Center, VAlign::Bottom),
        );
        for i in 0..n {
            for j in 0..n {
                let color = match values.get(i, j).copied() {
                    Some(v) if v.is_finite() => viridis((v - lo) / (hi - lo)),
                    _ => MISSING,
                };
                let r = Rect::new(
                    area.x + j as f32 * cell,
                    area.y + i as f32 * cell,
                    cell,
                    cell,
                );
                surface.fill_rect(Rect::new(r.x, r.y, r.width + 0.01, r.height + 0.01), color);
            }
        }
        surface.stroke_rect(area, Pen::solid(BLACK, 1.0));
        // The class strips, between the cells and the labels.
        let strip = self.strip();
        for (k, class) in self.classes.iter().enumerate().take(n) {
            if let Some(class) = class {
                let color = super::category(*class);
                let at = k as f32 * cell;
                surface.fill_rect(
                    Rect::new(area.x - strip, area.y + at, strip - 1.0, cell + 0.01),
                    color,
                );
                surface.fill_rect(
                    Rect::new(area.x + at, area.bottom() + 1.0, cell + 0.01, strip - 1.0),
                    color,
                );
            }
        }
        let tick = TextStyle::new(name_size).colored(DARK_GREY);
        let mut labels_extent: f32 = 0.0;
        if named {
            for (k, name) in self.names.iter().enumerate() {
                let name = text::truncate(name, name_size, 110.0, false);
                labels_extent = labels_extent.max(text::width(&name, name_size, false));
                let c = (k as f32 + 0.5) * cell;
                surface.text(
                    (area.x - 4.0 - strip, area.y + c),
                    &name,
                    tick.anchored(HAlign::Right, VAlign::Middle),
                );
                surface.text(
                    (area.x + c, area.bottom() + 4.0 + strip),
                    &name,
                    tick.anchored(HAlign::Right, VAlign::Middle).vertical(),
                );
            }
        } else {
            let style = TextStyle::new(TICK_SIZE).colored(DARK_GREY);
            for t in axes::ticks(0.0, (n - 1) as f64, 8, true) {
                let c = (t as f32 + 0.5) * cell;
                let label = format!("{}", t as usize);
                labels_extent = labels_extent.max(text::width(&label, TICK_SIZE, false));
                surface.text(
                    (area.x - 4.0 - strip, area.y + c),
                    &label,
                    style.anchored(HAlign::Right, VAlign::Middle),
                );
                surface.text(
                    (area.x + c, area.bottom() + 4.0 + strip),
                    &label,
                    style.anchored(HAlign::Center, VAlign::Top),
                );
            }
            labels_extent = labels_extent.max(14.0);
        }
        labels_extent += strip;
        let axis_title = TextStyle::new(LABEL_SIZE);
        surface.text(
            (
                area.x + area.width / 2.0,
                area.bottom() + labels_extent + 8.0,
            ),
            "target",
            axis_title.anchored(HAlign::Center, VAlign::Top),
        );
        surface.text(
            (area.x - labels_extent - 8.0, area.y + area.height / 2.0),
            "source",
            axis_title
                .anchored(HAlign::Center, VAlign::Bottom)
                .vertical(),
        );
    }

    fn draw_colorbar(&self, surface: &mut dyn Surface, bar: Rect, (lo, hi): (f64, f64)) {
        let steps = 128;
        for k in 0..steps {
            let t = (k as f64 + 0.5) / steps as f64;
            let y0 = bar.bottom() - (k + 1) as f32 * bar.height / steps as f32;
            surface.fill_rect(
                Rect::new(bar.x, y0, bar.width, bar.height / steps as f32 + 0.01),
                viridis(t),
            );
        }
        surface.stroke_rect(bar, Pen::solid(BLACK, 1.0));
        let ticks = axes::ticks(lo, hi, 5, self.integer);
        let step = ticks.get(1).map_or(1.0, |b| b - ticks[0]);
        let mut widest: f32 = 0.0;
        for t in ticks {
            let y = bar.bottom() - ((t - lo) / (hi - lo)) as f32 * bar.height;
            surface.polyline(
                &[(bar.right(), y), (bar.right() + 4.0, y)],
                Pen::solid(BLACK, 1.0),
            );
            let label = axes::format_tick(t, step);
            widest = widest.max(text::width(&label, TICK_SIZE, false));
            surface.text(
                (bar.right() + 7.0, y),
                &label,
                TextStyle::new(TICK_SIZE)
                    .colored(DARK_GREY)
                    .anchored(HAlign::Left, VAlign::Middle),
            );
        }
        surface.text(
            (bar.right() + 12.0 + widest, bar.y + bar.height / 2.0),
            &self.scale_label,
            TextStyle::new(LABEL_SIZE)
                .anchored(HAlign::Center, VAlign::Top)
                .vertical(),
        );
    }

    /// The chart as a `width` × `height` raster.
    pub fn to_image(&self, width: u32, height: u32) -> Image {
        draw_image(width, height, |surface| {
            self.draw(surface, width as f32, height as f32)
        })
    }

    /// The chart as an SVG document, drawn as [`MatrixChart::to_image`] draws it.
    pub fn to_svg(&self, width: u32, height: u32) -> String {
        draw_svg(width, height, |surface| {
            self.draw(surface, width as f32, height as f32)
        })
    }
}
