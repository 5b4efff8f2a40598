//! Rendering: golden transfer pictures, plot geometry, the report's self-containment and
//! determinism.
//!
//! Golden images live in `tests/golden/NAME.png`; `UPDATE_GOLDEN=1 cargo test --test render`
//! rewrites them, and a mismatch writes an expected | diff | actual strip to
//! `target/golden-failures/NAME.png`.

use contourmaps::render::{
    self, draw_transfer, Color, Image, LineChart, MapView, Rect, RenderOptions, Series, ShapeView,
    Surface, TransferScene, UsageGraph,
};
use contourmaps::{resample, Contour, ContourMap};
use contourmaps::{
    AlignOptions, Collection, InputShape, NoProgress, RunOptions, RunResult, Staging,
};
use nalgebra::{Point2, Vector2};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest per-channel difference (of 255) that still counts as equal.
const CHANNEL_TOLERANCE: u8 = 8;
/// Largest share of pixels allowed to differ by more than that.
const PIXEL_TOLERANCE: f64 = 0.005;

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn channels(c: Color) -> [u8; 4] {
    [c.r, c.g, c.b, c.a]
}

fn differs(a: Color, b: Color) -> bool {
    channels(a)
        .iter()
        .zip(channels(b))
        .any(|(&x, y)| x.abs_diff(y) > CHANNEL_TOLERANCE)
}

/// Writes expected | diff | actual side by side for a failed comparison.
fn write_failure(name: &str, expected: &Image, actual: &Image) -> PathBuf {
    let (w, h) = (
        expected.width().max(actual.width()),
        expected.height().max(actual.height()),
    );
    let mut diff = Image::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let (e, a) = (expected.pixel(x, y), actual.pixel(x, y));
            let color = match (e, a) {
                (Some(e), Some(a)) if !differs(e, a) => Color::rgb(255, 255, 255).mix(e, 0.25),
                _ => Color::rgb(255, 0, 0),
            };
            diff.fill_rect(Rect::new(x as f32, y as f32, 1.0, 1.0), color);
        }
    }
    let mut strip = Image::new(3 * w + 8, h);
    strip.paste(expected, 0, 0);
    strip.paste(&diff, w as i32 + 4, 0);
    strip.paste(actual, 2 * w as i32 + 8, 0);
    let dir = manifest().join("target/golden-failures");
    std::fs::create_dir_all(&dir).expect("create target/golden-failures");
    let path = dir.join(format!("{name}.png"));
    std::fs::write(&path, strip.to_png()).expect("write failure strip");
    path
}

/// Compares `actual` with `tests/golden/NAME.png` (or rewrites it under `UPDATE_GOLDEN=1`).
fn check_golden(name: &str, actual: &Image) {
    let path = manifest().join("tests/golden").join(format!("{name}.png"));
    if std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v != "0") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual.to_png()).unwrap();
        return;
    }
    let bytes = std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run with UPDATE_GOLDEN=1 to create it",
            path.display()
        )
    });
    let expected = Image::from_png(&bytes).expect("golden file is a PNG");
    let same_size = expected.width() == actual.width() && expected.height() == actual.height();
    let mut bad = 0usize;
    if same_size {
        for y in 0..actual.height() {
            for x in 0..actual.width() {
                if differs(expected.pixel(x, y).unwrap(), actual.pixel(x, y).unwrap()) {
                    bad += 1;
                }
            }
        }
    }
    let total = (actual.width() * actual.height()) as f64;
    if !same_size || bad as f64 > PIXEL_TOLERANCE * total {
        let strip = write_failure(name, &expected, actual);
        panic!(
            "{name}: {bad} of {total} pixels differ (size {}x{} vs {}x{}); see {}",
            expected.width(),
            expected.height(),
            actual.width(),
            actual.height(),
            strip.display()
        );
    }
}

fn shift(len: usize, by: usize) -> ContourMap {
    ContourMap::new((0..len).map(|p| ((p + by) % len) as u32).collect())
}

/// A square of 32 points whose four sides carry labels 0–3, and the same square turned by 30°,
/// its start point on the same corner. The initial map is off by half a side, the final one is
/// right; landmarks sit on two opposite corners.
fn square_scene_image(width: u32, height: u32) -> Image {
    let square = resample(&Contour::regular_polygon(4, 1.0), 32);
    let turned = resample(
        &Contour::regular_polygon(4, 1.0).transformed(
            std::f64::consts::FRAC_PI_6,
            0.8,
            Vector2::new(3.0, 1.0),
        ),
        32,
    );
    let labels: Vec<u32> = (0..32).map(|p| p / 8).collect();
    let names: Vec<String> = ["right", "top", "left", "bottom"]
        .map(String::from)
        .to_vec();
    let marks: BTreeMap<String, u32> =
        [("corner A".to_string(), 0), ("corner C".to_string(), 16)].into();
    let (wrong_ts, wrong_st) = (shift(32, 4), shift(32, 28));
    let right = ContourMap::identity(32);
    let scene = TransferScene {
        source: ShapeView {
            name: "square",
            points: &square.points,
            labels: Some(&labels),
            landmarks: &marks,
        },
        target: ShapeView {
            name: "turned",
            points: &turned.points,
            labels: Some(&labels),
            landmarks: &marks,
        },
        label_names: &names,
        initial: MapView {
            target_to_source: &wrong_ts,
            source_to_target: &wrong_st,
            label_error: Some(0.5),
            landmark_error: Some(0.125),
        },
        last: MapView {
            target_to_source: &right,
            source_to_target: &right,
            label_error: Some(0.0),
            landmark_error: Some(0.0),
        },
    };
    draw_transfer(&scene, width, height)
}

fn ellipse(points: usize, a: f64, b: f64) -> Contour {
    Contour::from_xy(
        &(0..points)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / points as f64;
                (a * t.cos(), b * t.sin())
            })
            .collect::<Vec<_>>(),
    )
}

/// A circle whose two halves carry two labels, mapped to an ellipse first by the mirror map
/// (wrong) and then by the identity (right); with `labelled` false, no labels (hue ramp).
fn circle_scene_image(labelled: bool) -> Image {
    let circle = resample(&ellipse(64, 1.0, 1.0), 64);
    let oval = resample(&ellipse(64, 1.6, 0.9), 64);
    let labels: Vec<u32> = (0..64).map(|p| u32::from(p >= 32)).collect();
    let names = vec!["first half".to_string(), "second half".to_string()];
    let none = BTreeMap::new();
    let mirror = ContourMap::new((0..64).map(|p| ((64 - p) % 64) as u32).collect());
    let right = ContourMap::identity(64);
    let scene = TransferScene {
        source: ShapeView {
            name: "circle",
            points: &circle.points,
            labels: labelled.then_some(labels.as_slice()),
            landmarks: &none,
        },
        target: ShapeView {
            name: "oval",
            points: &oval.points,
            labels: labelled.then_some(labels.as_slice()),
            landmarks: &none,
        },
        label_names: &names,
        initial: MapView {
            target_to_source: &mirror,
            source_to_target: &mirror,
            label_error: labelled.then_some(0.97),
            landmark_error: None,
        },
        last: MapView {
            target_to_source: &right,
            source_to_target: &right,
            label_error: labelled.then_some(0.0),
            landmark_error: None,
        },
    };
    draw_transfer(&scene, 540, 210)
}

#[test]
fn golden_labelled_square_to_turned_square() {
    check_golden("square_transfer", &square_scene_image(540, 210));
}

#[test]
fn golden_two_label_circle() {
    check_golden("circle_transfer", &circle_scene_image(true));
}

#[test]
fn golden_unlabelled_circle_uses_hue_ramp() {
    check_golden("circle_index_transfer", &circle_scene_image(false));
}

#[test]
fn transfer_colours_follow_the_labels() {
    // The source panel's outline is in Okabe–Ito colours of its four labels, and the final
    // panel shows all four again while no pixel has the wrong palette.
    let image = square_scene_image(900, 320);
    let palette: Vec<Color> = (0..4).map(render::category).collect();
    let mut seen = [[false; 4]; 3];
    for y in 44..280 {
        for x in 0..900 {
            let c = image.pixel(x, y).unwrap();
            if let Some(k) = palette.iter().position(|&p| p == c) {
                seen[(x / 300) as usize][k] = true;
            }
        }
    }
    assert_eq!(seen, [[true; 4]; 3], "every panel shows all four labels");
}

#[test]
fn rendering_is_deterministic() {
    assert_eq!(
        square_scene_image(540, 210).to_png(),
        square_scene_image(540, 210).to_png()
    );
    assert_eq!(
        circle_scene_image(false).to_png(),
        circle_scene_image(false).to_png()
    );
}

fn near(image: &Image, at: (f32, f32), color: Color, radius: i64, tolerance: u8) -> bool {
    let (cx, cy) = (at.0.floor() as i64, at.1.floor() as i64);
    (-radius..=radius).any(|dy| {
        (-radius..=radius).any(|dx| {
            image
                .pixel((cx + dx) as u32, (cy + dy) as u32)
                .is_some_and(|p| {
                    channels(p)
                        .iter()
                        .zip(channels(color))
                        .all(|(&a, b)| a.abs_diff(b) <= tolerance)
                })
        })
    })
}

#[test]
fn a_legend_too_wide_for_one_row_wraps_inside_the_chart() {
    let mut chart = LineChart::new("Seven long series", "x", "y");
    for k in 0..7 {
        let label = format!("configuration number {k} + step penalty 2");
        chart = chart.with_series(Series::new(label, render::category(k), vec![(0.0, 0.0)]));
    }
    let (w, h) = (900, 400);
    let image = chart.to_image(w, h);
    let frame = chart.frame(Rect::new(0.0, 0.0, w as f32, h as f32));
    let ink = |x: u32, y: u32| image.pixel(x, y) != Some(render::BACKGROUND);
    // Below the title and above the plot area: the legend, whose ink stays 4 pixels inside
    // the chart, in more than one row (the plot area moved down to make room).
    let band = 34..frame.area.y as u32 - 2;
    let columns: Vec<u32> = (0..w)
        .filter(|&x| band.clone().any(|y| ink(x, y)))
        .collect();
    let (first, last) = (columns[0], *columns.last().unwrap());
    assert!(
        first >= 4 && last < w - 4,
        "legend ink from {first} to {last}"
    );
    let rows = band
        .filter(|&y| (0..w).any(|x| ink(x, y)))
        .fold((0, None), |(count, previous), y| match previous {
            Some(p) if y == p + 1 => (count, Some(y)),
            _ => (count + 1, Some(y)),
        })
        .0;
    assert!(rows >= 2, "{rows} rows of legend ink");
    // Every series' colour shows up in the legend.
    for k in 0..7 {
        let colour = render::category(k);
        assert!(
            (0..w).any(|x| (34..frame.area.y as u32).any(|y| image.pixel(x, y) == Some(colour))),
            "series {k} in the legend"
        );
    }
}

#[test]
fn line_plot_puts_known_points_at_expected_pixels() {
    let red = Color::hex(0xD55E00);
    let chart = LineChart::new("A known diagonal", "x value", "y value")
        .with_x_range(0.0, 1.0)
        .with_y_range(0.0, 1.0)
        .with_series(Series::new("diagonal", red, vec![(0.0, 0.0), (1.0, 1.0)]));
    let (w, h) = (400, 300);
    let image = chart.to_image(w, h);
    let frame = chart.frame(Rect::new(0.0, 0.0, w as f32, h as f32));
    // The corners of the data range are the corners of the plot area.
    assert_eq!(
        frame.to_pixel(0.0, 0.0),
        (frame.area.x, frame.area.bottom())
    );
    assert_eq!(frame.to_pixel(1.0, 1.0), (frame.area.right(), frame.area.y));
    for t in [0.1, 0.5, 0.7, 0.9] {
        assert!(
            near(&image, frame.to_pixel(t, t), red, 1, 12),
            "series colour at ({t}, {t})"
        );
    }
    // Away from the line and from the grid (ticks at multiples of 0.2): background.
    for (x, y) in [(0.3, 0.7), (0.9, 0.1), (0.1, 0.5)] {
        let (px, py) = frame.to_pixel(x, y);
        assert_eq!(
            image.pixel(px as u32, py as u32),
            Some(render::BACKGROUND),
            "background at ({x}, {y})"
        );
    }
    // The title is drawn: ink in the band above the plot area.
    let ink = |x0: u32, x1: u32, y0: u32, y1: u32| {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| image.pixel(x, y) != Some(render::BACKGROUND))
            .count()
    };
    assert!(ink(0, w, 0, frame.area.y as u32 - 2) > 150, "title has ink");
    // Tick numbers left of the plot area and the x axis title below it.
    assert!(
        ink(
            0,
            frame.area.x as u32 - 6,
            frame.area.y as u32,
            frame.area.bottom() as u32
        ) > 150
    );
    assert!(ink(0, w, frame.area.bottom() as u32 + 6, h) > 150);
    // The SVG twin draws the same line at the same coordinates.
    let svg = render::stack_svg(std::slice::from_ref(&chart), w, h);
    let (x0, y0) = frame.to_pixel(0.0, 0.0);
    assert!(
        svg.contains(&format!("<polyline points=\"{x0},{y0} ")),
        "{svg}"
    );
    assert!(svg.contains(">A known diagonal</text>"));
}

#[test]
fn matrix_cells_use_the_shared_scale() {
    let names: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
    let values = |v: f64| contourmaps::PairTable::complete(3, |_, _| v);
    let chart = render::MatrixChart::new("two panels", names, "error")
        .with_panel("low", values(0.0))
        .with_panel("high", values(1.0));
    let image = chart.to_image(700, 400);
    let count = |c: Color| {
        (0..400)
            .flat_map(|y| (0..700).map(move |x| (x, y)))
            .filter(|&(x, y)| image.pixel(x, y) == Some(c))
            .count()
    };
    // The low panel is all the scale's low end, the high panel its high end.
    assert!(count(render::viridis(0.0)) > 2000);
    assert!(count(render::viridis(1.0)) > 2000);
}

/// Four labelled star shapes with a landmark each, as a collection.
fn small_collection() -> Collection {
    let shapes = (0..4)
        .map(|s| {
            let radii: Vec<f64> = (0..24)
                .map(|k| {
                    1.0 + 0.4 * ((k * (s + 2)) as f64 * 0.7).sin()
                        + 0.15 * s as f64 * (k % 3) as f64
                })
                .collect();
            let xy: Vec<(f64, f64)> = radii
                .iter()
                .enumerate()
                .map(|(k, r)| {
                    let t = std::f64::consts::TAU * k as f64 / 24.0;
                    (r * t.cos(), -r * t.sin())
                })
                .collect();
            let contour = Contour::from_xy(&xy);
            let labels = xy
                .iter()
                .enumerate()
                .map(|(k, &(x, y))| {
                    let part = ["head", "body", "tail"][k * 3 / 24];
                    (Point2::new(x, y), part.to_string())
                })
                .collect();
            InputShape {
                labels: Some(labels),
                landmarks: Some(vec![("tip".into(), Point2::new(xy[0].0, xy[0].1))]),
                ..InputShape::new(format!("star_{s}"), contour)
            }
        })
        .collect();
    Collection::from_shapes(shapes)
}

fn render_to(dir: &Path, result: &RunResult, options: &RenderOptions) -> Vec<String> {
    let staging = Staging::new(dir, &[]).unwrap();
    let written = render::render_run(result, options, &staging, &NoProgress).unwrap();
    staging.commit().unwrap();
    written
}

#[test]
fn report_inlines_every_picture_and_links_nothing() {
    let result = contourmaps::run(
        &small_collection(),
        &RunOptions::default().with_align(AlignOptions::default().with_points(32)),
        &NoProgress,
    )
    .unwrap();
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("out");
    let options = RenderOptions::default()
        .with_transfer(2)
        .with_pairs(vec![("star_3".into(), "star_0".into())]);
    let written = render_to(&out, &result, &options);
    for expected in [
        "plots/label_error_cumulative.png",
        "plots/landmark_error_cumulative.svg",
        "plots/consistency_cumulative.png",
        "plots/label_error_matrix.png",
        "plots/landmark_error_matrix.png",
        "plots/lp_costs.svg",
        "plots/usage.png",
        "plots/usage_graph.png",
        "plots/usage_graph.svg",
        "plots/iterations.svg",
        "transfer/star_3__star_0.png",
        "report.html",
    ] {
        assert!(
            written.iter().any(|w| w == expected),
            "{expected} in {written:?}"
        );
    }
    // The two pairs whose error changed most, one onto each flagged shape not already a target
    // of those, plus the requested one unless it is one of them.
    let top =
        contourmaps::render::transfer_pairs(&result, &RenderOptions::default().with_transfer(2))
            .unwrap();
    let flagged: Vec<usize> = (0..result.shapes.len())
        .filter(|&k| result.trust.shapes[k].flagged())
        .collect();
    assert!(top.len() >= 2 && top.len() <= 2 + flagged.len(), "{top:?}");
    assert!(flagged.iter().all(|&k| top.iter().any(|&(_, t)| t == k)));
    let requested = (3, 0);
    assert_eq!(result.shapes[3].name, "star_3");
    assert_eq!(
        written
            .iter()
            .filter(|w| w.starts_with("transfer/"))
            .count(),
        top.len() + usize::from(!top.contains(&requested))
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    use base64::Engine;
    for path in &written {
        assert!(out.join(path).is_file(), "{path} exists");
        let inlined = match path.strip_suffix(".svg") {
            Some(stem) => format!("{stem}.png"), // the vector twin of an inlined PNG
            None => path.clone(),
        };
        if inlined.ends_with(".png") {
            let bytes = std::fs::read(out.join(&inlined)).unwrap();
            let encoded = base64::engine::general_purpose::STANDARD.encode(bytes);
            assert!(
                html.contains(&encoded),
                "{inlined} is inlined in the report"
            );
            assert!(html.contains(&inlined), "{inlined} is named in the report");
        }
    }
    assert!(
        !html.contains("http"),
        "the report references nothing outside itself"
    );
    assert!(html.contains("class=\"sortable\"") && html.contains("addEventListener"));
    assert!(html.contains("star_0&gt;") || html.contains("<td>star_0</td>"));
    for path in written.iter().filter(|p| p.ends_with(".svg")) {
        let svg = std::fs::read_to_string(out.join(path)).unwrap();
        assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));
        let tree = usvg::Tree::from_str(&svg, &usvg::Options::default());
        assert!(tree.is_ok(), "{path} parses as SVG: {:?}", tree.err());
    }

    // The same run renders to the same bytes.
    let again = temp.path().join("again");
    assert_eq!(render_to(&again, &result, &options), written);
    for path in &written {
        assert_eq!(
            std::fs::read(out.join(path)).unwrap(),
            std::fs::read(again.join(path)).unwrap(),
            "{path} is reproducible"
        );
    }

    // Unknown names in requested pairs are refused.
    let bad = RenderOptions::default().with_pairs(vec![("star_0".into(), "nope".into())]);
    let staging = Staging::new(&temp.path().join("bad"), &[]).unwrap();
    assert!(render::render_run(&result, &bad, &staging, &NoProgress).is_err());
}

/// Renders a real collection (`RENDER_DIR`, default `data/airplanes`) into `RENDER_OUT`
/// (default `/tmp/render_check`) for a person to look at:
/// `cargo test --test render -- --ignored --nocapture`.
#[test]
#[ignore]
fn render_real_collection() {
    let folder = std::env::var_os("RENDER_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| manifest().join("data/airplanes"));
    let out = std::env::var_os("RENDER_OUT")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/tmp/render_check"));
    let collection = contourmaps::io::load_collection(&folder, &Default::default()).unwrap();
    let points = std::env::var("RENDER_POINTS")
        .ok()
        .and_then(|p| p.parse().ok())
        .unwrap_or(128);
    let started = std::time::Instant::now();
    let result = contourmaps::run(
        &collection,
        &RunOptions::default().with_align(AlignOptions::default().with_points(points)),
        &NoProgress,
    )
    .unwrap();
    println!("pipeline: {:.2} s", started.elapsed().as_secs_f64());
    let started = std::time::Instant::now();
    if out.join("report.html").is_file() {
        std::fs::remove_dir_all(&out).unwrap(); // an earlier check's pictures
    }
    let written = render_to(&out, &result, &RenderOptions::default());
    println!(
        "render_run: {:.2} s for {} files ({} shapes)",
        started.elapsed().as_secs_f64(),
        written.len(),
        result.shapes.len()
    );
}

/// Draws a 60-shape matrix (index ticks instead of names) and a 30-shape one into `/tmp`.
#[test]
#[ignore]
fn render_large_matrices() {
    for n in [30, 60] {
        let names: Vec<String> = (0..n).map(|k| format!("shape_number_{k:03}")).collect();
        let values = contourmaps::PairTable::complete(n, |i, j| {
            (((i * n + j) * 7919) % 1000) as f64 / 1000.0
        });
        let chart = render::MatrixChart::new(format!("{n} shapes"), names, "value")
            .with_panel("initial", values.clone())
            .with_panel("final", values);
        let figure = render::Figure::Matrix(chart, 1200, 700);
        std::fs::write(format!("/tmp/matrix_{n}.png"), figure.to_image().to_png()).unwrap();
    }
}

/// The usage graph: nodes on a circle in the given order, an edge drawn where (and only
/// where) the graph has one, darker for the heavier edge; the same graph draws the same pixels.
#[test]
fn usage_graph_draws_its_edges() {
    let names: Vec<String> = (0..6).map(|k| format!("shape_{k}")).collect();
    let graph = UsageGraph::new("usage", names, vec![(0, 1, 10), (0, 3, 2)])
        .with_order(vec![0, 1, 2, 3, 4, 5]);
    let (w, h) = (600, 640);
    let image = graph.to_image(w, h);
    assert_eq!(image, graph.to_image(w, h));
    let layout = graph.layout(w as f32, h as f32);
    let at = |(x, y): (f32, f32)| image.pixel(x.round() as u32, y.round() as u32).unwrap();
    let middle = |i: usize, j: usize| {
        let (a, b) = (layout.centers[i], layout.centers[j]);
        ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0)
    };
    let white = Color::rgb(255, 255, 255);
    // The darkest pixel within 2 px of a point: the middle of a line however it is rounded.
    let darkest = |(x, y): (f32, f32)| {
        let (x, y) = (x.round() as i32, y.round() as i32);
        (-2..=2)
            .flat_map(|dy| (-2..=2).map(move |dx| (x + dx, y + dy)))
            .map(|(x, y)| image.pixel(x as u32, y as u32).unwrap())
            .min_by_key(|c| c.r as u32 + c.g as u32 + c.b as u32)
            .unwrap()
    };
    let heavy = darkest(middle(0, 1));
    let light = darkest(middle(0, 3));
    assert!(!differs(heavy, render::graph::EDGE_DARK), "{heavy:?}");
    assert!(!differs(light, render::graph::EDGE_LIGHT), "{light:?}");
    // No edge between neighbours 1–2 or 4–5.
    assert_eq!(at(middle(1, 2)), white);
    assert_eq!(at(middle(4, 5)), white);
    // Each node is a white disc in a grey ring, over the edges that end at it.
    for (k, &c) in layout.centers.iter().enumerate() {
        assert_eq!(at(c), white, "node {k}");
        let ring = at((c.0, c.1 - layout.node_radius));
        assert!(differs(ring, white), "node {k} ring");
    }
    // The vector copy has the same two edges.
    let svg = graph.to_svg(w, h);
    assert!(usvg::Tree::from_str(&svg, &usvg::Options::default()).is_ok());
    let dark = format!("stroke=\"{}\"", render::graph::EDGE_DARK.to_css());
    assert_eq!(
        svg.matches(&dark).count(),
        2,
        "one edge and its legend sample"
    );
}

#[test]
fn classes_colour_the_matrix_strips_and_the_graph_rings() {
    let names: Vec<String> = ["a1", "a2", "b1"].map(String::from).to_vec();
    let values = contourmaps::PairTable::complete(3, |_, _| 0.5);
    let plain = render::MatrixChart::new("classes", names.clone(), "error")
        .with_panel("maps", values.clone());
    let classed = plain.clone().with_classes(vec![Some(0), Some(0), Some(1)]);
    let count = |image: &Image, c: Color| {
        (0..image.height())
            .flat_map(|y| (0..image.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| image.pixel(x, y) == Some(c))
            .count()
    };
    let (a, b) = (render::category(0), render::category(1));
    let without = plain.to_image(500, 400);
    let with = classed.to_image(500, 400);
    assert_eq!((count(&without, a), count(&without, b)), (0, 0));
    // Two shapes of class 0, one of class 1: the first strips are about twice as long.
    let (na, nb) = (count(&with, a), count(&with, b));
    assert!(nb > 100 && na > 3 * nb / 2, "{na} {nb}");
    let graph = render::UsageGraph::new("graph", names, vec![(0, 1, 3), (1, 2, 1)]);
    let ringed = graph.clone().with_classes(vec![Some(0), Some(0), Some(1)]);
    assert_eq!(count(&graph.to_image(400, 400), b), 0);
    assert!(count(&ringed.to_image(400, 400), b) > 50);
}
