//! Generates `data/airplanes/`: 20 airplane planforms (top views) as SVG files, each with
//! per-point part labels and six named landmarks, for testing correspondences end to end.
//!
//! ```text
//! cargo run --release --example make_airplanes -- data/airplanes
//! cargo run --release --example make_airplanes -- --seed 3 /tmp/planes/s3
//! ```
//!
//! `--seed S` (default 0, which gives `data/airplanes`) draws another collection of the same
//! 20 designs: every dimension, sweep, tip shape and pose is drawn anew, so fresh collections
//! of the same kind can be used as held-out sets (docs/quality.md).
//!
//! `--mix KIND:COUNT,...` writes a collection of one kind with a minority design instead
//! (docs/quality.md, shapes to check): COUNT planes of each KIND (`airliner`, `bizjet`,
//! `fighter`, `prop`, `glider`, `twinboom`), cycling through that kind's designs, each drawn
//! anew (its own stream, from the seed, the design and the round), e.g.
//!
//! ```text
//! cargo run --release --example make_airplanes -- --seed 4 --mix bizjet:12,twinboom:1 /tmp/mix/bizjet_twin_4
//! ```
//!
//! Each aircraft is built from parts in its own model frame (nose at the origin, tail towards
//! +y, the aircraft's left wing towards −x as seen from above): a fuselage path with Bézier
//! nose and tail cone, wings and stabilizers as polygons or paths (straight, rounded or
//! elliptical tips), engine pods, fairings and spinners as ellipses or rounded rectangles,
//! booms and pylons. The parts overlap, so the outline is their union. The SVG
//! draws them inside a `<g>` that rotates, scales and moves the aircraft (the pose), some
//! parts inside nested groups (a translation, a mirror for the left-hand copy), under a
//! `viewBox` that differs from the viewport, so reading a file back exercises transforms,
//! curve flattening and the union.
//!
//! The outline stored with each file is what [`read_svg`] returns for it. Labels come from
//! the part whose boundary (in model coordinates, mapped by the same pose) is nearest to each
//! outline point; landmarks are defined on the model and moved onto the nearest point of the
//! outline. The generator checks its own output: every outline point must lie on some part
//! and every landmark on the outline (not hidden under another part). Everything is
//! deterministic: one splitmix64 stream per aircraft.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use contourmaps::io::{read_svg, SvgOptions};
use contourmaps::Contour;
use nalgebra::{Point2, Vector2};

type P = Point2<f64>;

/// Points of the labels file, spaced equally along the outline.
const LABEL_POINTS: usize = 400;

fn p(x: f64, y: f64) -> P {
    P::new(x, y)
}

/// The mirror image across the aircraft's centre line.
fn mirror(q: P) -> P {
    p(-q.x, q.y)
}

#[path = "common/splitmix.rs"]
mod splitmix;
use splitmix::Rng;

/// The part classes of the labels file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Label {
    /// Fuselage, engine pods, pylons, booms.
    Body,
    /// Main wings and canards.
    Wing,
    /// Horizontal stabilizers and tail planes.
    Tail,
}

impl Label {
    fn name(self) -> &'static str {
        match self {
            Label::Body => "body",
            Label::Wing => "wing",
            Label::Tail => "tail",
        }
    }

    fn colour(self) -> &'static str {
        match self {
            Label::Body => "#c9ced6",
            Label::Wing => "#8d99a8",
            Label::Tail => "#6f7c8c",
        }
    }
}

/// One drawing command of a [`Curve`], ending at its last point.
#[derive(Debug, Clone, Copy)]
enum Seg {
    Line(P),
    Quad(P, P),
    Cubic(P, P, P),
}

impl Seg {
    fn end(self) -> P {
        match self {
            Seg::Line(e) | Seg::Quad(_, e) | Seg::Cubic(_, _, e) => e,
        }
    }
}

/// A closed path of lines and Bézier curves.
#[derive(Debug, Clone)]
struct Curve {
    start: P,
    segs: Vec<Seg>,
}

impl Curve {
    /// A left–right symmetric closed path from `right`, which runs from `start` on the centre
    /// line down the right-hand side: a straight edge joins its end to its mirror image and
    /// the mirrored segments, reversed, lead back to `start`.
    fn symmetric(start: P, right: Vec<Seg>) -> Curve {
        let mut segs = right.clone();
        let end = right.last().map_or(start, |s| s.end());
        if end.x.abs() > 1e-9 {
            segs.push(Seg::Line(mirror(end)));
        }
        for (k, seg) in right.iter().enumerate().rev() {
            let from = if k == 0 { start } else { right[k - 1].end() };
            segs.push(match *seg {
                Seg::Line(_) => Seg::Line(mirror(from)),
                Seg::Quad(c, _) => Seg::Quad(mirror(c), mirror(from)),
                Seg::Cubic(c1, c2, _) => Seg::Cubic(mirror(c2), mirror(c1), mirror(from)),
            });
        }
        Curve { start, segs }
    }

    /// The vertices, when every segment is a line.
    fn polygon(&self) -> Option<Vec<P>> {
        let mut points = vec![self.start];
        for seg in &self.segs {
            match seg {
                Seg::Line(e) => points.push(*e),
                _ => return None,
            }
        }
        if (points[points.len() - 1] - self.start).norm() < 1e-9 {
            points.pop();
        }
        Some(points)
    }

    /// Dense boundary polygon: curves sampled at 32 steps each.
    fn sample(&self) -> Vec<P> {
        let mut out = vec![self.start];
        let mut from = self.start;
        for seg in &self.segs {
            match *seg {
                Seg::Line(e) => out.push(e),
                Seg::Quad(c, e) => out.extend((1..=32).map(|k| {
                    let t = k as f64 / 32.0;
                    let u = 1.0 - t;
                    P::from(from.coords * u * u + c.coords * 2.0 * u * t + e.coords * t * t)
                })),
                Seg::Cubic(c1, c2, e) => out.extend((1..=32).map(|k| {
                    let t = k as f64 / 32.0;
                    let u = 1.0 - t;
                    P::from(
                        from.coords * u * u * u
                            + c1.coords * 3.0 * u * u * t
                            + c2.coords * 3.0 * u * t * t
                            + e.coords * t * t * t,
                    )
                })),
            }
            from = seg.end();
        }
        if out.len() > 1 && (out[out.len() - 1] - self.start).norm() < 1e-9 {
            out.pop(); // the closing point repeats the start
        }
        out
    }

    /// SVG path data, with absolute or relative commands; `H`/`V` for axis-parallel lines and
    /// implicit repeats (a command letter is left out when it repeats the previous one).
    fn to_path_data(&self, relative: bool) -> String {
        let r = |q: P| p(round(q.x), round(q.y));
        let mut d = format!("M{} {}", num(r(self.start).x), num(r(self.start).y));
        let mut current = r(self.start);
        let mut last = ' ';
        let mut emit = |d: &mut String, letter: char, values: &[f64]| {
            let letter = if relative {
                letter.to_ascii_lowercase()
            } else {
                letter
            };
            if letter != last {
                d.push(letter);
            } else {
                d.push(' ');
            }
            last = letter;
            let text: Vec<String> = values.iter().map(|&v| num(v)).collect();
            d.push_str(&text.join(" "));
        };
        for seg in &self.segs {
            let end = r(seg.end());
            let o = if relative { current } else { p(0.0, 0.0) };
            let rel = |q: P| [q.x - o.x, q.y - o.y];
            match *seg {
                Seg::Line(_) if end.x == current.x => emit(&mut d, 'V', &[end.y - o.y]),
                Seg::Line(_) if end.y == current.y => emit(&mut d, 'H', &[end.x - o.x]),
                Seg::Line(_) => emit(&mut d, 'L', &rel(end)),
                Seg::Quad(c, _) => emit(&mut d, 'Q', &[rel(r(c)), rel(end)].concat()),
                Seg::Cubic(c1, c2, _) => {
                    emit(&mut d, 'C', &[rel(r(c1)), rel(r(c2)), rel(end)].concat())
                }
            }
            current = end;
        }
        d.push('Z');
        d
    }
}

/// Rounds to the 4 decimals written to files.
fn round(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// A number as written to SVG: at most 4 decimals, no trailing zeros, no `-0`.
fn num(v: f64) -> String {
    let text = format!("{:.4}", round(v));
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

/// The geometry of a part, in the part's own frame.
#[derive(Debug, Clone)]
enum Shape {
    /// `<path>`, absolute or relative commands.
    Path(Curve, bool),
    /// `<polygon>`.
    Polygon(Vec<P>),
    /// `<ellipse>` centred at the part's origin.
    Ellipse { rx: f64, ry: f64 },
    /// `<rect>` with rounded corners, centred at the part's origin.
    RoundedRect { half: Vector2<f64>, radius: f64 },
}

impl Shape {
    fn element(&self) -> String {
        match self {
            Shape::Path(curve, relative) => {
                format!(r#"<path d="{}"/>"#, curve.to_path_data(*relative))
            }
            Shape::Polygon(points) => {
                let list: Vec<String> = points
                    .iter()
                    .map(|q| format!("{},{}", num(q.x), num(q.y)))
                    .collect();
                format!(r#"<polygon points="{}"/>"#, list.join(" "))
            }
            Shape::Ellipse { rx, ry } => format!(
                r#"<ellipse cx="0" cy="0" rx="{}" ry="{}"/>"#,
                num(*rx),
                num(*ry)
            ),
            Shape::RoundedRect { half, radius } => format!(
                r#"<rect x="{}" y="{}" width="{}" height="{}" rx="{}"/>"#,
                num(-half.x),
                num(-half.y),
                num(2.0 * half.x),
                num(2.0 * half.y),
                num(*radius)
            ),
        }
    }

    /// Dense boundary polygon in the part's frame.
    fn boundary(&self) -> Vec<P> {
        let arc = |centre: P, rx: f64, ry: f64, from: f64, steps: usize| {
            (0..=steps).map(move |k| {
                let t = from + std::f64::consts::FRAC_PI_2 * k as f64 / steps as f64;
                p(centre.x + rx * t.cos(), centre.y + ry * t.sin())
            })
        };
        match self {
            Shape::Path(curve, _) => curve.sample(),
            Shape::Polygon(points) => points.clone(),
            Shape::Ellipse { rx, ry } => (0..4)
                .flat_map(|q| {
                    arc(
                        p(0.0, 0.0),
                        *rx,
                        *ry,
                        q as f64 * std::f64::consts::FRAC_PI_2,
                        45,
                    )
                    .skip(1)
                })
                .collect(),
            Shape::RoundedRect { half, radius } => {
                let r = radius.min(half.x).min(half.y);
                let (a, b) = (half.x - r, half.y - r);
                [(a, b), (-a, b), (-a, -b), (a, -b)]
                    .iter()
                    .enumerate()
                    .flat_map(|(q, &(x, y))| {
                        arc(p(x, y), r, r, q as f64 * std::f64::consts::FRAC_PI_2, 12)
                    })
                    .collect()
            }
        }
    }
}

/// A labelled part placed at `offset`, drawn once more mirrored when `mirrored`.
#[derive(Debug, Clone)]
struct Part {
    id: &'static str,
    label: Label,
    shape: Shape,
    offset: Vector2<f64>,
    mirrored: bool,
}

impl Part {
    fn new(id: &'static str, label: Label, shape: Shape) -> Part {
        Part {
            id,
            label,
            shape,
            offset: Vector2::zeros(),
            mirrored: false,
        }
    }

    fn at(mut self, x: f64, y: f64) -> Part {
        self.offset = Vector2::new(x, y);
        self
    }

    fn pair(mut self) -> Part {
        self.mirrored = true;
        self
    }

    /// The part's boundaries in model coordinates: one, or two for a mirrored pair.
    fn boundaries(&self) -> Vec<Vec<P>> {
        let placed: Vec<P> = self
            .shape
            .boundary()
            .iter()
            .map(|q| q + self.offset)
            .collect();
        let mut out = vec![placed.clone()];
        if self.mirrored {
            out.push(placed.into_iter().map(mirror).collect());
        }
        out
    }

    fn svg(&self, out: &mut String) {
        let element = self.shape.element();
        let (dx, dy) = (num(self.offset.x), num(self.offset.y));
        let moved = self.offset.norm() > 0.0;
        let open = |transform: String| {
            if transform.is_empty() {
                String::from("<g>")
            } else {
                format!(r#"<g transform="{transform}">"#)
            }
        };
        // Glass is darker than paint; the reader sees only that both are filled.
        let fill = if self.id == "canopy" {
            "#34465a"
        } else {
            self.label.colour()
        };
        let _ = write!(out, r#"    <g id="{}" fill="{fill}">"#, self.id);
        let right = if moved {
            format!("translate({dx} {dy})")
        } else {
            String::new()
        };
        let _ = write!(out, "{}{element}</g>", open(right));
        if self.mirrored {
            let left = if moved {
                format!("scale(-1 1) translate({dx} {dy})")
            } else {
                "scale(-1 1)".into()
            };
            let _ = write!(out, "{}{element}</g>", open(left));
        }
        out.push_str("</g>\n");
    }
}

/// A wing or stabilizer: straight leading edge, straight or kinked trailing edge.
#[derive(Debug, Clone, Copy)]
struct Planform {
    /// Leading edge at the root (on the centre line).
    y_root: f64,
    semi_span: f64,
    /// Ignored with a kink, whose chord sets the root chord.
    root_chord: f64,
    tip_chord: f64,
    sweep_deg: f64,
    /// `(x, chord)`: the trailing edge runs straight across from the kink to the root.
    kink: Option<(f64, f64)>,
    /// How far a rounded tip bulges out, as a fraction of the tip chord; 0: a straight tip.
    tip_round: f64,
    /// `(le, te)`: an elliptical outer wing instead, whose leading and trailing edges curve
    /// into the tip from these fractions of the span.
    elliptic: Option<(f64, f64)>,
}

impl Planform {
    fn new(y_root: f64, semi_span: f64, root_chord: f64, tip_chord: f64, sweep_deg: f64) -> Self {
        Planform {
            y_root,
            semi_span,
            root_chord,
            tip_chord,
            sweep_deg,
            kink: None,
            tip_round: 0.0,
            elliptic: None,
        }
    }

    fn rounded(mut self, tip_round: f64) -> Self {
        self.tip_round = tip_round;
        self
    }

    fn elliptical(mut self, le_from: f64, te_from: f64) -> Self {
        self.elliptic = Some((le_from, te_from));
        self
    }

    fn le_y(&self, x: f64) -> f64 {
        self.y_root + x * self.sweep_deg.to_radians().tan()
    }

    fn root_te(&self) -> f64 {
        match self.kink {
            Some((x, chord)) => self.le_y(x) + chord,
            None => self.y_root + self.root_chord,
        }
    }

    /// Trailing edge at span station `x` (right half).
    fn te_y(&self, x: f64) -> f64 {
        let tip = self.le_y(self.semi_span) + self.tip_chord;
        match self.kink {
            Some((xk, chord)) if x > xk => {
                let kink = self.le_y(xk) + chord;
                kink + (tip - kink) * (x - xk) / (self.semi_span - xk)
            }
            Some(_) => self.root_te(),
            None => self.root_te() + (tip - self.root_te()) * x / self.semi_span,
        }
    }

    /// The middle of the right tip: the outermost point (the apex of a rounded tip).
    fn tip(&self) -> P {
        let s = self.semi_span;
        let bulge = match self.elliptic {
            Some(_) => 0.0,
            None => 0.75 * self.tip_round * self.tip_chord,
        };
        p(s + bulge, self.le_y(s) + 0.5 * self.tip_chord)
    }

    /// Leading edge from `x_le`, over the tip and back to the trailing edge at `x_te`, as
    /// two cubics that meet at the tip with a tangent along the chord: an elliptical tip.
    fn elliptic_tip(&self, x_le: f64, x_te: f64) -> [Seg; 3] {
        let s = self.semi_span;
        let apex = self.tip();
        let on_le = |x: f64| p(x, self.le_y(x));
        let on_te = |x: f64| p(x, self.te_y(x));
        let (le_ctrl, te_ctrl) = (x_le + 0.55 * (s - x_le), x_te + 0.55 * (s - x_te));
        [
            Seg::Line(on_le(x_le)),
            Seg::Cubic(
                on_le(le_ctrl),
                p(s, self.le_y(s) + 0.2 * self.tip_chord),
                apex,
            ),
            Seg::Cubic(
                p(s, apex.y + 0.3 * self.tip_chord),
                on_te(te_ctrl),
                on_te(x_te),
            ),
        ]
    }

    /// From the root leading edge over the right tip to the root trailing edge.
    fn right_half(&self) -> Vec<Seg> {
        let s = self.semi_span;
        let (le, te) = (p(s, self.le_y(s)), p(s, self.le_y(s) + self.tip_chord));
        let bulge = Vector2::new(self.tip_round * self.tip_chord, 0.0);
        let mut segs = match self.elliptic {
            Some((le_from, te_from)) => self.elliptic_tip(le_from * s, te_from * s).to_vec(),
            None if self.tip_round > 0.0 => {
                vec![Seg::Line(le), Seg::Cubic(le + bulge, te + bulge, te)]
            }
            None => vec![Seg::Line(le), Seg::Line(te)],
        };
        match (self.kink, self.elliptic) {
            (Some((x, _)), Some((_, te_from))) if x >= te_from * s => {}
            (Some((x, chord)), _) => segs.push(Seg::Line(p(x, self.le_y(x) + chord))),
            _ => {}
        }
        segs.push(Seg::Line(p(0.0, self.root_te())));
        segs
    }

    /// Both halves as one closed path across the centre line.
    fn full(&self) -> Curve {
        Curve::symmetric(p(0.0, self.y_root), self.right_half())
    }

    /// The right half only, its root edge moved `overlap` past the centre line so that the
    /// mirrored halves overlap rather than touch.
    fn half(&self, overlap: f64) -> Curve {
        let mut segs = self.right_half();
        segs.push(Seg::Line(p(-overlap, self.root_te())));
        Curve {
            start: p(-overlap, self.y_root),
            segs,
        }
    }

    /// One shape across the centre line or a mirrored pair of halves, as polygons where the
    /// tips are straight and paths otherwise: varied on purpose.
    fn part(&self, id: &'static str, label: Label, style: u64) -> Part {
        let shape = |curve: Curve, relative: bool| match curve.polygon() {
            Some(points) if style % 4 < 2 => Shape::Polygon(points),
            _ => Shape::Path(curve, relative),
        };
        if style % 3 == 1 {
            Part::new(id, label, shape(self.half(0.5), style.is_multiple_of(2))).pair()
        } else {
            Part::new(id, label, shape(self.full(), !style.is_multiple_of(2)))
        }
    }
}

/// Fuselage proportions; the nose is at the origin and the tail cone ends at `y = length`.
#[derive(Debug, Clone, Copy)]
struct Fuselage {
    length: f64,
    half_width: f64,
    nose_length: f64,
    /// 0: pointed (a corner at the tip), 1: round.
    nose_round: f64,
    tail_length: f64,
    tail_half_width: f64,
}

impl Fuselage {
    fn nose(&self) -> Seg {
        let (w, n, k) = (self.half_width, self.nose_length, self.nose_round);
        Seg::Cubic(
            p(w * (0.15 + 0.45 * k), n * 0.15 * (1.0 - k)),
            p(w, n * (0.6 - 0.2 * k)),
            p(w, n),
        )
    }

    fn curve(&self) -> Curve {
        let (w, l, t) = (self.half_width, self.length, self.tail_length);
        let right = vec![
            self.nose(),
            Seg::Line(p(w, l - t)),
            Seg::Quad(p(w, l - 0.35 * t), p(self.tail_half_width, l)),
        ];
        Curve::symmetric(p(0.0, 0.0), right)
    }

    fn part(&self, relative: bool) -> Part {
        Part::new("fuselage", Label::Body, Shape::Path(self.curve(), relative))
    }
}

/// A glider's pod-and-boom fuselage.
fn glider_fuselage(
    w: f64,
    nose: f64,
    pod: f64,
    taper: f64,
    boom: f64,
    length: f64,
    relative: bool,
) -> Part {
    let body = Fuselage {
        length,
        half_width: w,
        nose_length: nose,
        nose_round: 0.8,
        tail_length: 0.0,
        tail_half_width: boom,
    };
    let y = nose + pod;
    let right = vec![
        body.nose(),
        Seg::Line(p(w, y)),
        Seg::Cubic(
            p(w, y + 0.5 * taper),
            p(boom, y + 0.5 * taper),
            p(boom, y + taper),
        ),
        Seg::Line(p(boom, length)),
    ];
    let curve = Curve::symmetric(p(0.0, 0.0), right);
    Part::new("fuselage", Label::Body, Shape::Path(curve, relative))
}

/// A canopy or window drawn over the fuselage: never on the outline, but a real drawing has
/// one, and it must not disturb the union.
fn canopy(y: f64, half_width: f64, half_length: f64) -> Part {
    Part::new(
        "canopy",
        Label::Body,
        Shape::Ellipse {
            rx: half_width,
            ry: half_length,
        },
    )
    .at(0.0, y)
}

/// An aircraft in its model frame.
struct Airplane {
    kind: &'static str,
    description: String,
    parts: Vec<Part>,
    /// The right wing's outermost point; the left one is its mirror image.
    wing_tip: P,
    /// The right stabilizer's outermost point.
    stab_tip: P,
}

fn engine_pod(rng: &mut Rng, radius: f64, length: f64) -> Shape {
    if rng.chance(0.5) {
        Shape::Ellipse {
            rx: radius,
            ry: 0.5 * length,
        }
    } else {
        Shape::RoundedRect {
            half: Vector2::new(radius, 0.5 * length),
            radius: radius * 0.9,
        }
    }
}

/// An axis-aligned ellipse part centred at `(x, y)`, mirrored when `x` is off the centre line.
fn ellipse(id: &'static str, label: Label, (x, y): (f64, f64), rx: f64, ry: f64) -> Part {
    let part = Part::new(id, label, Shape::Ellipse { rx, ry }).at(x, y);
    if x.abs() > 0.0 {
        part.pair()
    } else {
        part
    }
}

/// "T-tail" or "conventional tail", for descriptions.
fn tail_kind(t_tail: bool) -> &'static str {
    if t_tail {
        "T-tail"
    } else {
        "conventional tail"
    }
}

fn airliner(rng: &mut Rng, engines: usize) -> Airplane {
    let body = Fuselage {
        length: 100.0,
        half_width: rng.range(4.3, 6.0),
        nose_length: rng.range(7.0, 10.0),
        nose_round: rng.range(0.75, 1.0),
        tail_length: rng.range(22.0, 28.0),
        tail_half_width: rng.range(0.6, 1.2),
    };
    let s = rng.range(41.0, 50.0);
    let mut wing = Planform::new(
        rng.range(33.0, 40.0),
        s,
        0.0,
        rng.range(3.0, 4.5),
        rng.range(25.0, 37.0),
    )
    .rounded(rng.range(0.3, 0.8));
    let kink_x = s * rng.range(0.3, 0.37);
    wing.kink = Some((kink_x, rng.range(9.0, 12.0)));
    let stab = Planform::new(
        rng.range(79.0, 83.0),
        rng.range(14.0, 18.0),
        rng.range(8.5, 11.0),
        rng.range(3.0, 4.0),
        rng.range(29.0, 37.0),
    )
    .rounded(rng.range(0.2, 0.5));
    let style = rng.next_u64();
    let root_chord = wing.root_te() - wing.y_root;
    let mut parts = vec![
        body.part(style.is_multiple_of(2)),
        wing.part("wing", Label::Wing, style),
        stab.part("stabilizer", Label::Tail, style >> 8),
        // The wing-to-body fairing bulges out of the fuselage around the wing root.
        ellipse(
            "fairing",
            Label::Body,
            (0.0, wing.y_root + 0.5 * root_chord),
            body.half_width * 1.2,
            0.62 * root_chord,
        ),
    ];
    let (radius, length) = if engines == 4 {
        (rng.range(1.8, 2.3), rng.range(7.5, 9.0))
    } else {
        (rng.range(2.6, 3.3), rng.range(9.0, 11.0))
    };
    let stations: Vec<f64> = if engines == 4 {
        vec![s * rng.range(0.3, 0.36), s * rng.range(0.58, 0.66)]
    } else {
        vec![(s * rng.range(0.3, 0.37)).max(body.half_width + radius + 3.0)]
    };
    for (&x, id) in stations.iter().zip(["engines_inner", "engines_outer"]) {
        let y = wing.le_y(x) - 0.1 * length;
        parts.push(
            Part::new(id, Label::Body, engine_pod(rng, radius, length))
                .at(x, y)
                .pair(),
        );
    }
    // Flap-track fairings ("canoes") stick out behind the trailing edge.
    let canoe = rng.range(1.8, 2.4);
    for (k, id) in ["canoes_inner", "canoes_middle", "canoes_outer"]
        .into_iter()
        .enumerate()
    {
        let x = kink_x + (s - kink_x) * (0.12 + 0.25 * k as f64);
        parts.push(ellipse(
            id,
            Label::Wing,
            (x, wing.te_y(x) + 0.1 * canoe),
            0.8,
            canoe,
        ));
    }
    Airplane {
        kind: "airliner",
        description: format!(
            "{engines}-engine airliner, {:.0}° swept wing",
            wing.sweep_deg
        ),
        wing_tip: wing.tip(),
        stab_tip: stab.tip(),
        parts,
    }
}

fn bizjet(rng: &mut Rng, t_tail: bool) -> Airplane {
    let body = Fuselage {
        length: 100.0,
        half_width: rng.range(5.0, 6.2),
        nose_length: rng.range(10.0, 14.0),
        nose_round: rng.range(0.35, 0.65),
        tail_length: rng.range(28.0, 34.0),
        tail_half_width: rng.range(0.8, 1.4),
    };
    let wing = Planform::new(
        rng.range(38.0, 45.0),
        rng.range(38.0, 49.0),
        rng.range(15.0, 19.0),
        rng.range(4.0, 5.5),
        rng.range(14.0, 34.0),
    )
    .rounded(rng.range(0.4, 1.0));
    let stab = if t_tail {
        Planform::new(
            rng.range(92.5, 95.0),
            rng.range(15.0, 19.0),
            rng.range(9.0, 12.0),
            rng.range(4.0, 5.0),
            rng.range(25.0, 35.0),
        )
    } else {
        Planform::new(
            rng.range(84.0, 87.0),
            rng.range(14.0, 17.0),
            rng.range(8.0, 10.0),
            rng.range(3.5, 4.5),
            rng.range(22.0, 32.0),
        )
    }
    .rounded(rng.range(0.3, 0.7));
    let style = rng.next_u64();
    let (radius, length) = (rng.range(2.8, 3.5), rng.range(15.0, 19.0));
    let y = rng.range(70.0, 74.0);
    let x = body_half_width(&body, y) + rng.range(1.5, 2.5) + radius;
    let pylon = Shape::Polygon(vec![
        p(0.0, -0.2 * length),
        p(x, -0.25 * length),
        p(x, 0.1 * length),
        p(0.0, 0.15 * length),
    ]);
    let parts = vec![
        body.part(!style.is_multiple_of(2)),
        wing.part("wing", Label::Wing, style),
        stab.part("stabilizer", Label::Tail, style >> 8),
        ellipse(
            "fairing",
            Label::Body,
            (0.0, wing.y_root + 0.55 * wing.root_chord),
            body.half_width * 1.15,
            0.6 * wing.root_chord,
        ),
        Part::new("pylons", Label::Body, pylon).at(0.0, y).pair(),
        Part::new("engines", Label::Body, engine_pod(rng, radius, length))
            .at(x, y)
            .pair(),
        canopy(body.nose_length + 1.0, body.half_width * 0.6, 3.0),
    ];
    Airplane {
        kind: "bizjet",
        description: format!(
            "business jet, {:.0}° swept wing, rear engines, {}",
            wing.sweep_deg,
            if t_tail { "T-tail" } else { "cruciform tail" }
        ),
        wing_tip: wing.tip(),
        stab_tip: stab.tip(),
        parts,
    }
}

fn fighter(rng: &mut Rng, canards: bool) -> Airplane {
    let w = rng.range(4.5, 6.0);
    let body = Fuselage {
        length: 100.0,
        half_width: w,
        nose_length: rng.range(22.0, 30.0),
        nose_round: rng.range(0.0, 0.2),
        tail_length: rng.range(10.0, 14.0),
        tail_half_width: w * rng.range(0.55, 0.75),
    };
    let sweep = rng.range(50.0, 60.0);
    let tip_chord = rng.range(3.0, 5.5);
    let y_root = rng.range(32.0, 37.0);
    let root_chord = rng.range(36.0, 42.0);
    // Trailing edge swept back by `te_sweep` (negative: forward); the span follows.
    let te_sweep = rng.range(-6.0, 3.0).to_radians().tan();
    let s = (root_chord - tip_chord) / (sweep.to_radians().tan() - te_sweep);
    let wing = Planform::new(y_root, s, root_chord, tip_chord, sweep).rounded(rng.range(0.0, 0.4));
    let stab_root = wing.root_te().max(wing.te_y(s)) + rng.range(5.0, 8.0);
    let stab = Planform::new(
        stab_root.min(86.0),
        rng.range(11.0, 14.0),
        rng.range(9.0, 12.0),
        rng.range(2.5, 3.5),
        rng.range(45.0, 55.0),
    )
    .rounded(rng.range(0.0, 0.5));
    let style = rng.next_u64();
    let mut parts = vec![
        body.part(style.is_multiple_of(2)),
        wing.part("wing", Label::Wing, style),
        stab.part("stabilizer", Label::Tail, style >> 8),
        canopy(body.nose_length * 0.9, w * 0.55, 6.0),
    ];
    // Side intakes, and the afterburner nozzle just behind the fuselage.
    let nozzle = Shape::RoundedRect {
        half: Vector2::new(body.tail_half_width * 0.9, 2.0),
        radius: 1.2,
    };
    parts.push(Part::new("nozzle", Label::Body, nozzle).at(0.0, body.length));
    {
        let half = Vector2::new(w * 0.35, rng.range(8.0, 11.0));
        let intake = Shape::RoundedRect {
            half,
            radius: w * 0.3,
        };
        parts.push(
            Part::new("intakes", Label::Body, intake)
                .at(w + half.x * 0.6, y_root - 2.0)
                .pair(),
        );
    }
    if canards {
        let canard = Planform::new(
            body.nose_length * rng.range(0.85, 0.95),
            rng.range(10.0, 13.0),
            rng.range(9.0, 11.0),
            rng.range(1.5, 2.5),
            rng.range(45.0, 55.0),
        );
        parts.push(
            canard
                .rounded(0.3)
                .part("canards", Label::Wing, style >> 16),
        );
    }
    Airplane {
        kind: "fighter",
        description: format!(
            "delta-wing fighter, {sweep:.0}° leading edge, tailplane{}",
            if canards { ", canards" } else { "" }
        ),
        wing_tip: wing.tip(),
        stab_tip: stab.tip(),
        parts,
    }
}

fn propeller(rng: &mut Rng, twin: bool, t_tail: bool) -> Airplane {
    let body = Fuselage {
        length: 100.0,
        half_width: rng.range(5.5, 7.5),
        nose_length: rng.range(8.0, 12.0),
        nose_round: 1.0,
        tail_length: rng.range(40.0, 50.0),
        tail_half_width: rng.range(0.8, 1.5),
    };
    let root_chord = rng.range(14.0, 18.0);
    let wing = Planform::new(
        rng.range(22.0, 30.0),
        rng.range(50.0, 66.0),
        root_chord,
        root_chord * rng.range(0.55, 1.0),
        rng.range(0.0, 4.0),
    );
    // Singles get rounded elliptical tips; twins square-ish or rounded ones.
    let wing = if twin && rng.chance(0.5) {
        wing.rounded(rng.range(0.3, 0.7))
    } else {
        wing.elliptical(rng.range(0.85, 0.92), rng.range(0.7, 0.85))
    };
    let stab_root_chord = rng.range(10.0, 12.0);
    let stab_y = if t_tail {
        rng.range(91.5, 94.0)
    } else {
        rng.range(84.0, 87.0)
    };
    let stab = Planform::new(
        stab_y,
        rng.range(16.0, 21.0),
        stab_root_chord,
        stab_root_chord * rng.range(0.6, 0.8),
        rng.range(3.0, 12.0),
    )
    .elliptical(rng.range(0.65, 0.8), rng.range(0.45, 0.6));
    let style = rng.next_u64();
    let mut parts = vec![
        body.part(!style.is_multiple_of(2)),
        wing.part("wing", Label::Wing, style),
        stab.part("stabilizer", Label::Tail, style >> 8),
        // Wing-root fillets, and the spinner in front of the cowling.
        ellipse(
            "fillet",
            Label::Body,
            (0.0, wing.y_root + 0.5 * root_chord),
            body.half_width * 1.12,
            0.62 * root_chord,
        ),
        canopy(body.nose_length + 8.0, body.half_width * 0.65, 6.0),
    ];
    if twin {
        let x = wing.semi_span * rng.range(0.26, 0.32);
        let front = wing.le_y(x) - rng.range(12.0, 16.0);
        let back = wing.te_y(x) + rng.range(2.0, 6.0);
        let half = Vector2::new(rng.range(3.0, 4.0), 0.5 * (back - front));
        let nacelle = Shape::RoundedRect {
            half,
            radius: half.x,
        };
        parts.push(
            Part::new("nacelles", Label::Body, nacelle)
                .at(x, 0.5 * (front + back))
                .pair(),
        );
        parts.push(ellipse(
            "spinners",
            Label::Body,
            (x, front),
            0.45 * half.x,
            0.6 * half.x,
        ));
    } else {
        // A radial engine's cowling, wider than the fuselage, and its spinner.
        let cowling = (0.0, 0.75 * body.nose_length);
        let (rx, ry) = (1.12 * body.half_width, 0.8 * body.nose_length);
        parts.push(ellipse("cowling", Label::Body, cowling, rx, ry));
        let spinner = 0.3 * body.half_width;
        parts.push(ellipse(
            "spinner",
            Label::Body,
            (0.0, 0.0),
            spinner,
            spinner,
        ));
    }
    Airplane {
        kind: "prop",
        description: format!(
            "{} propeller plane, straight wing, {}",
            if twin { "twin-engine" } else { "single-engine" },
            tail_kind(t_tail)
        ),
        wing_tip: wing.tip(),
        stab_tip: stab.tip(),
        parts,
    }
}

fn glider(rng: &mut Rng, t_tail: bool) -> Airplane {
    let w = rng.range(4.0, 5.0);
    let boom = rng.range(1.2, 1.7);
    let style = rng.next_u64();
    let fuselage = glider_fuselage(
        w,
        rng.range(7.0, 9.0),
        rng.range(18.0, 24.0),
        rng.range(10.0, 14.0),
        boom,
        100.0,
        style.is_multiple_of(2),
    );
    let s = rng.range(95.0, 120.0);
    let mut wing = Planform::new(
        rng.range(24.0, 30.0),
        s,
        0.0,
        rng.range(2.8, 3.8),
        rng.range(-1.0, 2.0),
    );
    // A constant-chord inner panel, then an elliptical outer wing.
    let kink = rng.range(0.35, 0.5);
    wing.kink = Some((s * kink, rng.range(7.0, 9.0)));
    wing.elliptic = Some((rng.range(0.75, 0.85), kink));
    let stab_y = if t_tail {
        rng.range(95.0, 97.0)
    } else {
        rng.range(90.0, 92.0)
    };
    let stab = Planform::new(
        stab_y,
        rng.range(12.0, 16.0),
        rng.range(5.5, 7.0),
        rng.range(3.0, 3.8),
        rng.range(2.0, 10.0),
    )
    .elliptical(rng.range(0.4, 0.6), rng.range(0.2, 0.4));
    let mut parts = vec![
        fuselage,
        wing.part("wing", Label::Wing, style),
        stab.part("stabilizer", Label::Tail, style >> 8),
        ellipse(
            "fillet",
            Label::Body,
            (0.0, wing.y_root + 4.0),
            w * 1.1,
            6.0,
        ),
        canopy(13.0, w * 0.6, 6.0),
    ];
    if t_tail {
        // The fairing where the stabilizer sits on the fin.
        let chord = stab.root_chord;
        parts.push(ellipse(
            "bullet",
            Label::Tail,
            (0.0, stab_y + 0.6 * chord),
            1.0,
            0.6 * chord + 1.0,
        ));
    }
    Airplane {
        kind: "glider",
        description: format!(
            "glider, span {:.1} × length, {}",
            2.0 * s / 100.0,
            tail_kind(t_tail)
        ),
        wing_tip: wing.tip(),
        stab_tip: stab.tip(),
        parts,
    }
}

fn twin_boom(rng: &mut Rng) -> Airplane {
    let pod = Fuselage {
        length: rng.range(50.0, 60.0),
        half_width: rng.range(6.0, 7.5),
        nose_length: rng.range(8.0, 12.0),
        nose_round: rng.range(0.6, 1.0),
        tail_length: rng.range(12.0, 18.0),
        tail_half_width: rng.range(1.5, 2.5),
    };
    let wing = Planform::new(
        rng.range(26.0, 33.0),
        rng.range(50.0, 66.0),
        rng.range(14.0, 17.0),
        rng.range(6.0, 8.0),
        rng.range(0.0, 5.0),
    )
    .rounded(rng.range(0.3, 0.6));
    let boom_x = rng.range(17.0, 24.0);
    let boom_w = rng.range(2.5, 3.5);
    let tail_chord = rng.range(8.0, 10.0);
    let tail_span = boom_x + boom_w + rng.range(3.0, 6.0);
    let tail = Planform::new(100.0 - tail_chord, tail_span, tail_chord, tail_chord, 0.0)
        .rounded(rng.range(0.2, 0.5));
    let front = wing.le_y(boom_x) - rng.range(10.0, 18.0);
    let back = 100.0 + rng.range(1.0, 3.0);
    let half = Vector2::new(boom_w, 0.5 * (back - front));
    let boom = Shape::RoundedRect {
        half,
        radius: boom_w,
    };
    let style = rng.next_u64();
    let parts = vec![
        pod.part(style.is_multiple_of(2)),
        wing.part("wing", Label::Wing, style),
        tail.part("tailplane", Label::Tail, style >> 8),
        Part::new("booms", Label::Body, boom)
            .at(boom_x, 0.5 * (front + back))
            .pair(),
        ellipse(
            "spinners",
            Label::Body,
            (boom_x, front),
            0.6 * boom_w,
            0.8 * boom_w,
        ),
        canopy(pod.nose_length + 3.0, pod.half_width * 0.6, 5.0),
    ];
    Airplane {
        kind: "twinboom",
        description: "twin-boom aircraft: central pod, two booms joined by the tail plane".into(),
        wing_tip: wing.tip(),
        stab_tip: tail.tip(),
        parts,
    }
}

/// Half-width of a fuselage at station `y`, from its sampled boundary.
fn body_half_width(body: &Fuselage, y: f64) -> f64 {
    let outline = body.curve().sample();
    crossings(&outline, |q| q.y - y)
        .into_iter()
        .map(|q| q.x.abs())
        .fold(0.0, f64::max)
}

/// Points where a closed polygon's edges cross the zero level of `level`.
fn crossings(polygon: &[P], level: impl Fn(P) -> f64) -> Vec<P> {
    let n = polygon.len();
    (0..n)
        .filter_map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            let (la, lb) = (level(a), level(b));
            if la == 0.0 {
                Some(a)
            } else if la * lb < 0.0 {
                Some(a + (b - a) * (la / (la - lb)))
            } else {
                None
            }
        })
        .collect()
}

/// Rotation, scale and translation from model coordinates to the SVG's user units, in the
/// rounded values written to the file.
struct Pose {
    angle_deg: f64,
    scale: f64,
    /// Model point that lands on `target`.
    centre: P,
    target: P,
}

impl Pose {
    fn apply(&self, q: P) -> P {
        let (sin, cos) = self.angle_deg.to_radians().sin_cos();
        let v = (q - self.centre) * self.scale;
        p(
            self.target.x + cos * v.x - sin * v.y,
            self.target.y + sin * v.x + cos * v.y,
        )
    }

    fn transform(&self) -> String {
        format!(
            "translate({} {}) rotate({}) scale({}) translate({} {})",
            num(self.target.x),
            num(self.target.y),
            num(self.angle_deg),
            num(self.scale),
            num(-self.centre.x),
            num(-self.centre.y)
        )
    }
}

/// Writes the SVG text of `plane` under `pose`.
fn svg_text(name: &str, plane: &Airplane, pose: &Pose, variant: usize) -> String {
    let points: Vec<P> = plane
        .parts
        .iter()
        .flat_map(|part| part.boundaries())
        .flatten()
        .map(|q| pose.apply(q))
        .collect();
    let outline = Contour::new(points);
    let (lo, hi) = outline.bounding_box().expect("parts have points");
    let pad = 0.06 * (hi - lo).norm();
    let (x, y) = ((lo.x - pad).floor(), (lo.y - pad).floor());
    let (w, h) = ((hi.x + pad).ceil() - x, (hi.y + pad).ceil() - y);
    // Three ways to size the viewport, so that the reader's viewBox handling is exercised.
    let size = match variant % 3 {
        0 => format!(
            r#" width="{}" height="{}""#,
            num(800.0 * w / w.max(h)),
            num(800.0 * h / w.max(h))
        ),
        1 => String::new(),
        _ => r#" width="16cm" height="12cm" preserveAspectRatio="xMidYMid meet""#.into(),
    };
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" viewBox="{} {} {} {}"{size}>"#,
        num(x),
        num(y),
        num(w),
        num(h)
    );
    let _ = writeln!(
        out,
        "  <title>{name}: {}, top view</title>",
        plane.description
    );
    let _ = writeln!(
        out,
        r#"  <g id="aircraft" transform="{}" stroke="none">"#,
        pose.transform()
    );
    let mut parts: Vec<&Part> = plane.parts.iter().collect();
    // Pods and wings underneath, the fuselage and canopy on top, as an artist layers them.
    parts.sort_by_key(|part| match (part.id, part.label) {
        ("canopy", _) => 3,
        ("fuselage", _) => 2,
        (_, Label::Body) => 0,
        _ => 1,
    });
    for part in parts {
        part.svg(&mut out);
    }
    // A stroke-only panel line: the reader ignores strokes.
    let _ = writeln!(
        out,
        r##"    <path d="M0 3 V97" fill="none" stroke="#5a6470" stroke-width="0.4"/>"##
    );
    out.push_str("  </g>\n</svg>\n");
    out
}

/// `n` points equally spaced along the closed outline, starting at its first vertex.
fn resample(contour: &Contour, n: usize) -> Vec<P> {
    let points = contour.points();
    let step = contour.perimeter() / n as f64;
    let mut out = Vec::with_capacity(n);
    let (mut edge, mut walked) = (0, 0.0);
    for k in 0..n {
        let target = k as f64 * step;
        loop {
            let (a, b) = (
                points[edge % points.len()],
                points[(edge + 1) % points.len()],
            );
            let length = (b - a).norm();
            if walked + length >= target || edge + 1 >= points.len() {
                let t = if length > 0.0 {
                    ((target - walked) / length).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                out.push(a + (b - a) * t);
                break;
            }
            walked += length;
            edge += 1;
        }
    }
    out
}

/// The point of the closed outline nearest to `q`.
fn closest_point(contour: &Contour, q: P) -> P {
    contour
        .edges()
        .map(|(a, b)| {
            let ab = b - a;
            let t = if ab.norm_squared() > 0.0 {
                ((q - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            a + ab * t
        })
        .min_by(|x, y| (x - q).norm().total_cmp(&(y - q).norm()))
        .expect("outline has edges")
}

/// Nose and tail on the centre line: the extremes of every part's crossing of `x = 0`.
fn centre_line_ends(plane: &Airplane) -> (P, P) {
    let ys: Vec<f64> = plane
        .parts
        .iter()
        .flat_map(|part| part.boundaries())
        .flat_map(|b| crossings(&b, |q| q.x))
        .map(|q| q.y)
        .collect();
    let front = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let back = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (p(0.0, front), p(0.0, back))
}

/// Writes `NAME.svg`, reads it back and writes `NAME.labels.csv` and `NAME.landmarks.csv`.
fn write_shape(
    dir: &Path,
    name: &str,
    plane: &Airplane,
    pose: &Pose,
    variant: usize,
) -> std::io::Result<()> {
    let svg_path = dir.join(format!("{name}.svg"));
    std::fs::write(&svg_path, svg_text(name, plane, pose, variant))?;
    let outline = read_svg(&svg_path, &SvgOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let diameter = outline.diameter();

    let boundaries: Vec<(Label, Contour)> = plane
        .parts
        .iter()
        .flat_map(|part| part.boundaries().into_iter().map(move |b| (part.label, b)))
        .map(|(label, b)| {
            (
                label,
                Contour::new(b.into_iter().map(|q| pose.apply(q)).collect()),
            )
        })
        .collect();
    let mut labels = String::from("x,y,label\n");
    let mut seen = Vec::new();
    for q in resample(&outline, LABEL_POINTS) {
        let (label, distance) = boundaries
            .iter()
            .map(|(label, b)| (*label, b.distance_to(q)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("parts");
        assert!(
            distance < 2e-3 * diameter,
            "{name}: outline point {q} is on no part"
        );
        if !seen.contains(&label) {
            seen.push(label);
        }
        let _ = writeln!(labels, "{},{},{}", fixed(q.x), fixed(q.y), label.name());
    }
    assert_eq!(seen.len(), 3, "{name}: labels {seen:?}");
    std::fs::write(dir.join(format!("{name}.labels.csv")), labels)?;

    let (nose, tail) = centre_line_ends(plane);
    let landmarks = [
        ("nose", nose),
        ("wingtip_left", mirror(plane.wing_tip)),
        ("wingtip_right", plane.wing_tip),
        ("stab_left", mirror(plane.stab_tip)),
        ("stab_right", plane.stab_tip),
        ("tail", tail),
    ];
    let mut rows = String::from("name,x,y\n");
    for (landmark, model) in landmarks {
        let exact = pose.apply(model);
        let on = closest_point(&outline, exact);
        assert!(
            (on - exact).norm() < 2e-3 * diameter,
            "{name}: {landmark} is hidden"
        );
        let _ = writeln!(rows, "{landmark},{},{}", fixed(on.x), fixed(on.y));
    }
    std::fs::write(dir.join(format!("{name}.landmarks.csv")), rows)
}

/// Four decimals, as the annotation files store coordinates.
fn fixed(v: f64) -> String {
    let text = format!("{v:.4}");
    if text == "-0.0000" {
        "0.0000".into()
    } else {
        text
    }
}

/// Builds one aircraft from its random stream.
type Design = fn(&mut Rng) -> Airplane;

/// The 20 designs: (kind, builder), numbered per kind in this order.
fn designs() -> [(&'static str, Design); 20] {
    [
        ("airliner", |r| airliner(r, 2)),
        ("airliner", |r| airliner(r, 4)),
        ("airliner", |r| airliner(r, 2)),
        ("airliner", |r| airliner(r, 4)),
        ("bizjet", |r| bizjet(r, true)),
        ("bizjet", |r| bizjet(r, false)),
        ("bizjet", |r| bizjet(r, true)),
        ("fighter", |r| fighter(r, false)),
        ("fighter", |r| fighter(r, true)),
        ("fighter", |r| fighter(r, false)),
        ("fighter", |r| fighter(r, true)),
        ("prop", |r| propeller(r, false, false)),
        ("prop", |r| propeller(r, true, true)),
        ("prop", |r| propeller(r, false, true)),
        ("prop", |r| propeller(r, true, false)),
        ("glider", |r| glider(r, true)),
        ("glider", |r| glider(r, false)),
        ("glider", |r| glider(r, true)),
        ("twinboom", twin_boom),
        ("twinboom", twin_boom),
    ]
}

/// A pose: any angle, a size of 150 to 500 units, anywhere in a few hundred units.
fn random_pose(rng: &mut Rng, plane: &Airplane) -> Pose {
    let points: Vec<P> = plane
        .parts
        .iter()
        .flat_map(|part| part.boundaries())
        .flatten()
        .collect();
    let (lo, hi) = Contour::new(points)
        .bounding_box()
        .expect("parts have points");
    let size = (hi.x - lo.x).max(hi.y - lo.y);
    let centre = p(round((lo.x + hi.x) / 2.0), round((lo.y + hi.y) / 2.0));
    Pose {
        angle_deg: round(rng.range(0.0, 360.0)),
        scale: round(rng.range(150.0, 500.0) / size),
        centre,
        target: p(
            round(rng.range(-300.0, 700.0)),
            round(rng.range(-300.0, 700.0)),
        ),
    }
}

/// `README.md` of the generated folder, with one table row per shape.
fn readme(rows: &[(String, String)], seed: u64, mixed: Option<&str>) -> String {
    let mut out = String::from(
        r#"# airplanes: 20 synthetic aircraft planforms

Top views of airliners, business jets, delta-wing fighters, propeller planes, gliders and
twin-boom aircraft. Each is drawn as a realistic SVG: a fuselage `<path>` with a Bézier nose
and tail cone, wings and stabilizers as polygons or paths, engines as `<ellipse>` or rounded
`<rect>`, all overlapping, some in nested groups (a translation, a mirror for the left-hand
copy), inside a `<g transform="translate(..) rotate(..) scale(..)">` that poses the aircraft
at a random angle, size and position, under a `viewBox` that differs from the viewport. A
stroke-only panel line is drawn over each fuselage; readers must ignore it.

Made by `examples/make_airplanes.rs` (deterministic: a seeded splitmix64 stream per shape);
regenerate with

```
cargo run --release --example make_airplanes -- SEED_ARG data/airplanes
```

## Files

- `NAME.svg`: the drawing. Its outline is what `contourmaps::io::read_svg` returns: the
  outer boundary of the union of the filled parts, in the root `<svg>`'s user units (viewBox
  coordinates, y down). Twin-boom aircraft enclose a hole between pod, booms, wing and tail
  plane, which the outline drops.
- `NAME.labels.csv`: `x,y,label`, 400 points equally spaced along that outline (from its first
  vertex, in its counter-clockwise order), each labelled `body` (fuselage, engine pods, pylons,
  booms), `wing` (main wings, canards) or `tail` (horizontal stabilizers, tail plane) after the
  part whose boundary it lies on.
- `NAME.landmarks.csv`: `name,x,y` rows `nose` (front tip of the fuselage), `wingtip_left` and
  `wingtip_right` (middle of each wing's tip; left is the aircraft's own left, port),
  `stab_left` and `stab_right` (middle of each horizontal stabilizer's or tail plane's tip),
  `tail` (rearmost point of the outline on the centre line: the tail cone, or the tail plane
  where a T-tail or a twin-boom tail plane sits behind it), each moved onto the nearest point
  of the outline.

Coordinates have 4 decimals.

## Shapes

| name | type |
|---|---|
"#,
    );
    for (name, description) in rows {
        let _ = writeln!(out, "| `{name}` | {description} |");
    }
    let arguments = match (seed, mixed) {
        (0, None) => "data/airplanes".to_string(),
        (_, None) => format!("--seed {seed} DIR"),
        (_, Some(spec)) => format!("--seed {seed} --mix {spec} DIR"),
    };
    out.replace("SEED_ARG data/airplanes", &arguments).replacen(
        "# airplanes: 20 synthetic",
        &format!("# airplanes: {} synthetic", rows.len()),
        1,
    )
}

/// The planes `--mix` asks for: (design index, round) for COUNT planes of each kind, cycling
/// through the kind's designs in [`designs`] order.
fn mix(spec: &str) -> Vec<(usize, u64)> {
    let all = designs();
    let mut planes = Vec::new();
    for part in spec.split(',') {
        let (kind, count) = part
            .split_once(':')
            .and_then(|(k, c)| Some((k, c.parse::<usize>().ok()?)))
            .unwrap_or_else(|| panic!("--mix KIND:COUNT,...: {part:?}"));
        let of_kind: Vec<usize> = (0..all.len()).filter(|&d| all[d].0 == kind).collect();
        assert!(!of_kind.is_empty(), "--mix: no design of kind {kind:?}");
        for k in 0..count {
            planes.push((of_kind[k % of_kind.len()], (k / of_kind.len()) as u64));
        }
    }
    planes
}

fn main() -> std::io::Result<()> {
    let mut dir = PathBuf::from("data/airplanes");
    let mut seed = 0u64;
    let mut mixed: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--seed" => {
                seed = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--seed N (a whole number)")
            }
            "--mix" => mixed = Some(args.next().expect("--mix KIND:COUNT,...")),
            _ => dir = PathBuf::from(arg),
        }
    }
    std::fs::create_dir_all(&dir)?;
    let all = designs();
    // Every design once (the default), or the mix: (design, round); a round > 0 draws the
    // design again from a stream of its own.
    let planes: Vec<(usize, u64)> = match &mixed {
        Some(spec) => mix(spec),
        None => (0..all.len()).map(|d| (d, 0)).collect(),
    };
    let mut counts = std::collections::BTreeMap::new();
    let mut rows = Vec::new();
    for (index, &(design, round)) in planes.iter().enumerate() {
        let (kind, build) = all[design];
        let count = counts.entry(kind).or_insert(0);
        *count += 1;
        let name = format!("{kind}_{count:02}");
        let mut rng = Rng(0x5eed_0000 + design as u64 + (seed << 32) + (round << 56));
        let plane = build(&mut rng);
        debug_assert_eq!(plane.kind, kind);
        let pose = random_pose(&mut rng, &plane);
        write_shape(&dir, &name, &plane, &pose, index)?;
        rows.push((name.clone(), plane.description.clone()));
        println!("{name}: {}", plane.description);
    }
    std::fs::write(dir.join("README.md"), readme(&rows, seed, mixed.as_deref()))
}
