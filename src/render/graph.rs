//! `UsageGraph`: the graph of the most-used original maps (`plots/usage_graph.{png,svg}`, the
//! drawing of `usage.dot`). The shapes sit on a circle in seriated order (`order.csv`),
//! clockwise from a gap at the top, each drawn as its outline in a ring with its name outside;
//! each of the most-used pairs of maps is a chord whose width and darkness grow with its use
//! count.
//!
//! Read it as the paper's Fig. 7c turned into a picture: where the final maps compose
//! through neighbouring frames, the heavy edges run around the rim between neighbours; where
//! a few hub shapes carry the collection, heavy chords cross the circle to them.

use super::axes::{LABEL_SIZE, TITLE_SIZE};
use super::canvas::Image;
use super::matrix::MAX_NAMED;
use super::palette::{Color, DARK_GREY, WHITE};
use super::surface::{draw_image, draw_svg, HAlign, Pen, Rect, Surface, TextStyle, VAlign};
use super::text;
use nalgebra::Point2;

/// The colour of the least-used edge drawn.
pub const EDGE_LIGHT: Color = Color::hex(0xB7CFE6);
/// The colour of the most-used edge.
pub const EDGE_DARK: Color = Color::hex(0x08306B);
/// The width in pixels of the least-used edge; the most-used is [`EDGE_MAX_WIDTH`].
pub const EDGE_MIN_WIDTH: f32 = 2.0;
/// The width in pixels of the most-used edge.
pub const EDGE_MAX_WIDTH: f32 = 8.0;

/// A drawing of the usage graph.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct UsageGraph {
    /// The title above the drawing.
    ///
    /// Default value: empty.
    pub title: String,
    /// The shape names, by shape index.
    ///
    /// Default value: none.
    pub names: Vec<String>,
    /// The shapes in the order they are placed around the circle, clockwise from a gap at the
    /// top: a permutation of `0..names.len()`.
    ///
    /// Default value: index order.
    pub order: Vec<usize>,
    /// The edges `(i, j, uses)`, shape indices and a positive count.
    ///
    /// Default value: none.
    pub edges: Vec<(usize, usize, usize)>,
    /// Each shape's outline (any units, y down), drawn inside its node; empty for plain nodes.
    ///
    /// Default value: none.
    pub outlines: Vec<Vec<Point2<f64>>>,
    /// Each shape's class number (a [`super::category`] colour for its node's ring); empty
    /// when the shapes have no classes.
    ///
    /// Default value: none.
    pub classes: Vec<Option<usize>>,
}

/// Where [`UsageGraph::draw`] puts things, in pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphLayout {
    /// The centre of each shape's node, by shape index.
    pub centers: Vec<(f32, f32)>,
    /// The radius of every node.
    pub node_radius: f32,
    /// The centre of the circle the nodes sit on.
    pub center: (f32, f32),
    /// Its radius.
    pub radius: f32,
}

impl UsageGraph {
    /// A graph of `names.len()` shapes in index order, with `edges` and no outlines.
    pub fn new(
        title: impl Into<String>,
        names: Vec<String>,
        edges: Vec<(usize, usize, usize)>,
    ) -> Self {
        UsageGraph {
            title: title.into(),
            order: (0..names.len()).collect(),
            names,
            edges,
            outlines: Vec::new(),
            classes: Vec::new(),
        }
    }

    /// Sets [`UsageGraph::classes`].
    pub fn with_classes(mut self, classes: Vec<Option<usize>>) -> Self {
        self.classes = classes;
        self
    }

    /// Sets [`UsageGraph::order`].
    ///
    /// # Panics
    /// When `order` is not a permutation of the shape indices.
    pub fn with_order(mut self, order: Vec<usize>) -> Self {
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert!(
            sorted.iter().copied().eq(0..self.names.len()),
            "the order is a permutation of the shapes"
        );
        self.order = order;
        self
    }

    /// Sets [`UsageGraph::outlines`].
    pub fn with_outlines(mut self, outlines: Vec<Vec<Point2<f64>>>) -> Self {
        self.outlines = outlines;
        self
    }

    fn named(&self) -> bool {
        self.names.len() <= MAX_NAMED
    }

    fn label(&self, shape: usize) -> String {
        if self.named() {
            self.names[shape].clone()
        } else {
            shape.to_string()
        }
    }

    fn label_size(&self) -> f32 {
        match self.names.len() {
            0..=12 => 12.0,
            13..=24 => 10.5,
            _ => 9.0,
        }
    }

    /// The node positions on a `width` × `height` drawing.
    pub fn layout(&self, width: f32, height: f32) -> GraphLayout {
        let n = self.names.len().max(1);
        let size = self.label_size();
        let widest = (0..self.names.len())
            .map(|k| {
                text::width(
                    &text::truncate(&self.label(k), size, 110.0, false),
                    size,
                    false,
                )
            })
            .fold(0.0, f32::max);
        let (top, bottom) = (44.0, height - 58.0);
        let center = (width / 2.0, (top + bottom) / 2.0);
        let mut node_radius: f32 = 20.0;
        let mut radius: f32 = 10.0;
        for _ in 0..3 {
            let horizontal = width / 2.0 - widest - node_radius - 14.0;
            let vertical = (bottom - top) / 2.0 - node_radius - size - 8.0;
            radius = horizontal.min(vertical).max(10.0);
            node_radius = (std::f32::consts::PI * radius / n as f32 * 0.42).clamp(5.0, 28.0);
        }
        let centers = (0..self.names.len())
            .map(|shape| {
                let rank = self.order.iter().position(|&s| s == shape).unwrap_or(shape);
                // n + 1 slots: the empty one at the top marks where the order starts
                // (clockwise after it) and ends.
                let angle = -std::f32::consts::FRAC_PI_2
                    + std::f32::consts::TAU * (rank + 1) as f32 / (n + 1) as f32;
                (
                    center.0 + radius * angle.cos(),
                    center.1 + radius * angle.sin(),
                )
            })
            .collect();
        GraphLayout {
            centers,
            node_radius,
            center,
            radius,
        }
    }

    /// The largest use count of the edges (at least 1).
    fn max_uses(&self) -> usize {
        self.edges.iter().map(|e| e.2).max().unwrap_or(1).max(1)
    }

    /// The smallest use count of the edges.
    fn min_uses(&self) -> usize {
        self.edges.iter().map(|e| e.2).min().unwrap_or(0)
    }

    /// How an edge used `uses` times is drawn: darker and wider with the count, from the
    /// least-used edge drawn ([`EDGE_LIGHT`], [`EDGE_MIN_WIDTH`]) to the most-used
    /// ([`EDGE_DARK`], [`EDGE_MAX_WIDTH`]).
    pub fn edge_pen(&self, uses: usize) -> Pen {
        let (lo, hi) = (self.min_uses() as f64, self.max_uses() as f64);
        let t = if hi > lo {
            ((uses as f64 - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        Pen::solid(
            EDGE_LIGHT.mix(EDGE_DARK, t),
            EDGE_MIN_WIDTH + (EDGE_MAX_WIDTH - EDGE_MIN_WIDTH) * t as f32,
        )
    }

    /// Draws the graph onto a `width` × `height` surface.
    pub fn draw(&self, surface: &mut dyn Surface, width: f32, height: f32) {
        let title_size = text::fit_size(&self.title, TITLE_SIZE, 9.0, width - 16.0, true);
        surface.text(
            (width / 2.0, 10.0),
            &self.title,
            TextStyle::new(title_size)
                .bold()
                .anchored(HAlign::Center, VAlign::Top),
        );
        let layout = self.layout(width, height);
        let n = self.names.len();
        // Light edges first, so the heavy ones are drawn over them.
        let mut edges: Vec<&(usize, usize, usize)> = self
            .edges
            .iter()
            .filter(|e| e.0 < n && e.1 < n && e.0 != e.1)
            .collect();
        edges.sort_by_key(|e| (e.2, e.0, e.1));
        for &&(i, j, uses) in &edges {
            surface.polyline(&[layout.centers[i], layout.centers[j]], self.edge_pen(uses));
        }
        let size = self.label_size();
        let r = layout.node_radius;
        for shape in 0..n {
            let c = layout.centers[shape];
            let ring = match self.classes.get(shape).copied().flatten() {
                Some(class) => Pen::solid(super::category(class), 3.0),
                None => Pen::solid(DARK_GREY, 1.2),
            };
            surface.circle(c, r, Some(WHITE), Some(ring));
            if let Some(points) = self.outlines.get(shape).filter(|p| p.len() >= 3) {
                let side = r * 1.3;
                let rect = Rect::new(c.0 - side / 2.0, c.1 - side / 2.0, side, side);
                let placement = super::outline::Placement::fit(points, rect, 0.0);
                let mut px: Vec<(f32, f32)> =
                    points.iter().map(|p| placement.to_pixel(p)).collect();
                px.push(px[0]);
                surface.polyline(
                    &px,
                    Pen::solid(Color::rgb(60, 60, 60), (r / 14.0).clamp(0.8, 1.6)),
                );
            }
            let (dx, dy) = (c.0 - layout.center.0, c.1 - layout.center.1);
            let norm = (dx * dx + dy * dy).sqrt().max(1e-6);
            let (ux, uy) = (dx / norm, dy / norm);
            let at = (c.0 + ux * (r + 5.0), c.1 + uy * (r + 5.0));
            let h = if ux > 0.35 {
                HAlign::Left
            } else if ux < -0.35 {
                HAlign::Right
            } else {
                HAlign::Center
            };
            let v = if uy < -0.7 {
                VAlign::Bottom
            } else if uy > 0.7 {
                VAlign::Top
            } else {
                VAlign::Middle
            };
            let label = text::truncate(&self.label(shape), size, 110.0, false);
            surface.text(at, &label, TextStyle::new(size).anchored(h, v));
        }
        self.draw_legend(surface, width, height);
    }

    fn draw_legend(&self, surface: &mut dyn Surface, width: f32, height: f32) {
        let y = height - 40.0;
        let (lo, hi) = (self.min_uses(), self.max_uses());
        let mut samples = vec![lo, (lo + hi) / 2, hi];
        samples.dedup();
        let style = TextStyle::new(LABEL_SIZE).anchored(HAlign::Left, VAlign::Middle);
        let lead = if self.edges.is_empty() {
            "no original map is used by another pair's final map".to_string()
        } else {
            "final maps using the map (both directions):".to_string()
        };
        let labels: Vec<String> = if self.edges.is_empty() {
            Vec::new()
        } else {
            samples.iter().map(|u| u.to_string()).collect()
        };
        let total = text::width(&lead, LABEL_SIZE, false)
            + labels
                .iter()
                .map(|l| 12.0 + 34.0 + 6.0 + text::width(l, LABEL_SIZE, false))
                .sum::<f32>();
        let mut x = ((width - total) / 2.0).max(4.0);
        surface.text((x, y), &lead, style);
        x += text::width(&lead, LABEL_SIZE, false);
        for (uses, label) in samples.iter().zip(&labels) {
            x += 12.0;
            surface.polyline(&[(x, y), (x + 34.0, y)], self.edge_pen(*uses));
            x += 40.0;
            surface.text((x, y), label, style);
            x += text::width(label, LABEL_SIZE, false);
        }
        let note = format!(
            "shapes clockwise from the gap at the top in the order of order.csv; \
             edges: the {} most-used pairs of original maps",
            self.edges.len()
        );
        surface.text(
            (width / 2.0, height - 16.0),
            &note,
            TextStyle::new(text::fit_size(&note, 11.0, 7.0, width - 12.0, false))
                .colored(DARK_GREY)
                .anchored(HAlign::Center, VAlign::Middle),
        );
    }

    /// The drawing as a `width` × `height` raster.
    pub fn to_image(&self, width: u32, height: u32) -> Image {
        draw_image(width, height, |surface| {
            self.draw(surface, width as f32, height as f32)
        })
    }

    /// The drawing as an SVG document, drawn as [`UsageGraph::to_image`] draws it.
    pub fn to_svg(&self, width: u32, height: u32) -> String {
        draw_svg(width, height, |surface| {
            self.draw(surface, width as f32, height as f32)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heavier_edges_are_darker_and_wider() {
        let names: Vec<String> = (0..4).map(|k| format!("s{k}")).collect();
        let graph = UsageGraph::new("g", names, vec![(0, 1, 10), (1, 2, 4), (2, 3, 1)]);
        let (a, b, c) = (graph.edge_pen(10), graph.edge_pen(4), graph.edge_pen(1));
        assert_eq!(a.color, EDGE_DARK);
        assert_eq!(c.color, EDGE_LIGHT);
        assert!(a.width > b.width && b.width > c.width);
        let luminance = |p: Pen| p.color.r as u32 + p.color.g as u32 + p.color.b as u32;
        assert!(luminance(a) < luminance(b) && luminance(b) < luminance(c));
    }

    #[test]
    fn nodes_follow_the_order_clockwise_from_the_top() {
        let names: Vec<String> = (0..4).map(|k| format!("s{k}")).collect();
        let order = vec![2, 0, 3, 1];
        let graph = UsageGraph::new("g", names, Vec::new()).with_order(order.clone());
        let layout = graph.layout(600.0, 640.0);
        let (cx, cy) = layout.center;
        // Clockwise angle from the top (y down), in turns.
        let turn = |s: usize| {
            let (x, y) = layout.centers[s];
            let a = (x - cx).atan2(cy - y) / std::f32::consts::TAU;
            if a < 0.0 {
                a + 1.0
            } else {
                a
            }
        };
        for (rank, &s) in order.iter().enumerate() {
            assert!(
                (turn(s) - (rank + 1) as f32 / 5.0).abs() < 1e-4,
                "{s}: {}",
                turn(s)
            );
            let (x, y) = layout.centers[s];
            let r = ((x - cx).powi(2) + (y - cy).powi(2)).sqrt();
            assert!((r - layout.radius).abs() < 1e-3);
        }
    }
}
