//! `Surface`: the few drawing operations every picture uses, so one drawing routine writes
//! both a PNG ([`crate::render::Image`]) and an SVG ([`crate::render::SvgDocument`]).

use super::palette::Color;

/// A rectangle in pixels, y down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: f32,
    /// Top edge.
    pub y: f32,
    /// Width.
    pub width: f32,
    /// Height.
    pub height: f32,
}

impl Rect {
    /// The rectangle with top-left corner (`x`, `y`) and the given size.
    pub const fn new(x: f32, y: f32, width: f32, height: f32) -> Rect {
        Rect {
            x,
            y,
            width,
            height,
        }
    }

    /// Right edge.
    pub fn right(&self) -> f32 {
        self.x + self.width
    }

    /// Bottom edge.
    pub fn bottom(&self) -> f32 {
        self.y + self.height
    }

    /// The centre point.
    pub fn center(&self) -> (f32, f32) {
        (self.x + self.width / 2.0, self.y + self.height / 2.0)
    }

    /// The rectangle shrunk by `left`, `top`, `right` and `bottom` pixels (never below zero size).
    pub fn inset(&self, left: f32, top: f32, right: f32, bottom: f32) -> Rect {
        Rect::new(
            self.x + left,
            self.y + top,
            (self.width - left - right).max(0.0),
            (self.height - top - bottom).max(0.0),
        )
    }
}

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pen {
    /// The line colour.
    pub color: Color,
    /// The line width in pixels.
    pub width: f32,
    /// Dashed (dash and gap of 3 line widths) instead of solid.
    pub dashed: bool,
}

impl Pen {
    /// A solid line.
    pub const fn solid(color: Color, width: f32) -> Pen {
        Pen {
            color,
            width,
            dashed: false,
        }
    }

    /// A dashed line.
    pub const fn dashed(color: Color, width: f32) -> Pen {
        Pen {
            color,
            width,
            dashed: true,
        }
    }
}

/// Where text sits horizontally relative to its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HAlign {
    /// The anchor is the text's left end.
    Left,
    /// The anchor is the text's middle.
    Center,
    /// The anchor is the text's right end.
    Right,
}

/// Where text sits vertically relative to its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VAlign {
    /// The anchor is at the font's ascent (the top of tall letters).
    Top,
    /// The anchor is halfway between ascent and descent.
    Middle,
    /// The anchor is on the baseline.
    Baseline,
    /// The anchor is at the font's descent.
    Bottom,
}

/// How text is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextStyle {
    /// The font size (em) in pixels.
    pub size: f32,
    /// The text colour.
    pub color: Color,
    /// Bold instead of regular.
    pub bold: bool,
    /// Horizontal placement.
    pub h: HAlign,
    /// Vertical placement.
    pub v: VAlign,
    /// Turned 90° counter-clockwise (read from bottom to top), as y-axis titles are.
    pub vertical: bool,
}

impl TextStyle {
    /// Black regular text of `size` px, left-aligned on its baseline.
    pub const fn new(size: f32) -> TextStyle {
        TextStyle {
            size,
            color: super::palette::BLACK,
            bold: false,
            h: HAlign::Left,
            v: VAlign::Baseline,
            vertical: false,
        }
    }

    /// Sets the placement.
    pub const fn anchored(mut self, h: HAlign, v: VAlign) -> TextStyle {
        self.h = h;
        self.v = v;
        self
    }

    /// Bold.
    pub const fn bold(mut self) -> TextStyle {
        self.bold = true;
        self
    }

    /// Sets the colour.
    pub const fn colored(mut self, color: Color) -> TextStyle {
        self.color = color;
        self
    }

    /// Turned 90° counter-clockwise.
    pub const fn vertical(mut self) -> TextStyle {
        self.vertical = true;
        self
    }
}

/// Something to draw on: a raster image or a vector document. Coordinates are pixels, y down.
pub trait Surface {
    /// Fills `rect` with `color`, edges snapped to whole pixels on rasters (so adjacent cells
    /// of a matrix leave no seams).
    fn fill_rect(&mut self, rect: Rect, color: Color);

    /// Draws the outline of `rect`.
    fn stroke_rect(&mut self, rect: Rect, pen: Pen);

    /// Draws an open polyline through `points` with round joins and caps.
    fn polyline(&mut self, points: &[(f32, f32)], pen: Pen);

    /// Draws a circle, filled and/or outlined.
    fn circle(
        &mut self,
        center: (f32, f32),
        radius: f32,
        fill: Option<Color>,
        outline: Option<Pen>,
    );

    /// Draws one line of `text` anchored at `at`.
    fn text(&mut self, at: (f32, f32), text: &str, style: TextStyle);
}

/// A `width` × `height` raster drawn by `draw`: each chart's `to_image`, from the routine that
/// also draws its SVG.
pub(crate) fn draw_image(
    width: u32,
    height: u32,
    draw: impl FnOnce(&mut dyn Surface),
) -> super::Image {
    let mut image = super::Image::new(width, height);
    draw(&mut image);
    image
}

/// A `width` × `height` SVG document drawn by `draw`: each chart's `to_svg`.
pub(crate) fn draw_svg(width: u32, height: u32, draw: impl FnOnce(&mut dyn Surface)) -> String {
    let mut doc = super::SvgDocument::new(width, height);
    draw(&mut doc);
    doc.finish()
}
