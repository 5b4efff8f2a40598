//! Silhouette images against the polygons they were drawn from: an anti-aliased rendering
//! (tiny-skia) reads back within a fraction of a pixel, and an SVG of the same polygon in
//! the same pixel frame gives the same outline.

use std::io::Cursor;
use std::path::Path;

use contourmaps::io::{contour_from_image, read_silhouette};
use contourmaps::io::{contour_from_svg, SvgOptions};
use contourmaps::io::{load_collection, read_outline, LoadOptions};
use contourmaps::Contour;
use image::{DynamicImage, ImageFormat};
use nalgebra::{Point2, Vector2};

const SIZE: u32 = 240;

/// A smooth blob about 200 px across, centred in the image, as a 256-gon.
fn blob() -> Contour {
    Contour::new(
        (0..256)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 256.0;
                let r = 85.0 + 12.0 * (3.0 * t).cos() + 6.0 * (5.0 * t + 1.0).sin();
                Point2::new(120.0 + r * t.cos(), 120.0 + r * t.sin())
            })
            .collect(),
    )
}

/// A 150-px square turned by 30°: straight edges at an angle and 90° corners.
fn tilted_square() -> Contour {
    Contour::from_xy(&[(-75.0, -75.0), (75.0, -75.0), (75.0, 75.0), (-75.0, 75.0)]).transformed(
        30f64.to_radians(),
        1.0,
        Vector2::new(120.0, 120.0),
    )
}

/// `polygon` filled with anti-aliasing, as 8-bit RGBA: `ink` on `paper` (both opaque), or
/// opaque ink on a transparent ground when `paper` is `None`.
fn render(polygon: &Contour, ink: [u8; 3], paper: Option<[u8; 3]>) -> DynamicImage {
    let mut pixmap = tiny_skia::Pixmap::new(SIZE, SIZE).unwrap();
    if let Some([r, g, b]) = paper {
        pixmap.fill(tiny_skia::Color::from_rgba8(r, g, b, 255));
    }
    let mut builder = tiny_skia::PathBuilder::new();
    for (k, p) in polygon.points().iter().enumerate() {
        let (x, y) = (p.x as f32, p.y as f32);
        if k == 0 {
            builder.move_to(x, y);
        } else {
            builder.line_to(x, y);
        }
    }
    builder.close();
    let mut paint = tiny_skia::Paint::default();
    paint.set_color_rgba8(ink[0], ink[1], ink[2], 255);
    paint.anti_alias = true;
    pixmap.fill_path(
        &builder.finish().unwrap(),
        &paint,
        tiny_skia::FillRule::Winding,
        tiny_skia::Transform::identity(),
        None,
    );
    // tiny-skia stores premultiplied colour; demultiply for an ordinary RGBA image.
    let data: Vec<u8> = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue(), c.alpha()]
        })
        .collect();
    DynamicImage::ImageRgba8(image::RgbaImage::from_raw(SIZE, SIZE, data).unwrap())
}

fn encode(image: &DynamicImage, format: ImageFormat) -> Vec<u8> {
    let mut bytes = Vec::new();
    image
        .write_to(&mut Cursor::new(&mut bytes), format)
        .unwrap();
    bytes
}

fn png_of(polygon: &Contour) -> Vec<u8> {
    let opaque = render(polygon, [0, 0, 0], Some([255, 255, 255]));
    encode(
        &DynamicImage::ImageLuma8(opaque.to_luma8()),
        ImageFormat::Png,
    )
}

/// Points every `step` along the closed polyline, vertices included.
fn samples(c: &Contour, step: f64) -> Vec<Point2<f64>> {
    c.edges()
        .flat_map(|(a, b)| {
            let n = ((b - a).norm() / step).ceil().max(1.0) as usize;
            (0..n).map(move |k| a + (b - a) * (k as f64 / n as f64))
        })
        .collect()
}

/// The Hausdorff distance between two closed polylines, to within 0.01.
fn hausdorff(a: &Contour, b: &Contour) -> f64 {
    let one_way = |from: &Contour, to: &Contour| {
        samples(from, 0.01)
            .into_iter()
            .map(|p| to.distance_to(p))
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}

#[test]
fn png_of_a_polygon_reads_back_within_half_a_pixel() {
    // Measured: 0.19 px on the blob, 0.32 px on the square (its corners are cut).
    for (name, polygon, tolerance) in [
        ("blob", blob(), 0.3),
        ("tilted square", tilted_square(), 0.5),
    ] {
        let outline = contour_from_image(&png_of(&polygon), Path::new("p.png"), false).unwrap();
        let distance = hausdorff(&outline, &polygon);
        assert!(
            distance <= tolerance,
            "{name}: Hausdorff distance {distance} px"
        );
        assert!(outline.is_counter_clockwise());
        let area = (outline.signed_area() / polygon.signed_area() - 1.0).abs();
        assert!(area < 5e-3, "{name}: area off by {area}");
    }
}

#[test]
fn svg_and_png_of_one_shape_give_the_same_outline() {
    let polygon = blob();
    let points: Vec<String> = polygon
        .points()
        .iter()
        .map(|p| format!("{},{}", p.x, p.y))
        .collect();
    let svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {SIZE} {SIZE}" width="{SIZE}" height="{SIZE}"><polygon points="{}"/></svg>"#,
        points.join(" ")
    );
    let from_svg =
        contour_from_svg(svg.as_bytes(), Path::new("b.svg"), &SvgOptions::default()).unwrap();
    let from_png = contour_from_image(&png_of(&polygon), Path::new("b.png"), false).unwrap();
    let distance = hausdorff(&from_svg, &from_png);
    assert!(distance <= 0.5, "Hausdorff distance {distance} px");
}

#[test]
fn alpha_and_inverted_images_and_every_format() {
    let polygon = blob();
    // White ink on a transparent ground: opacity decides.
    let transparent = render(&polygon, [255, 255, 255], None);
    let outline = contour_from_image(
        &encode(&transparent, ImageFormat::Png),
        Path::new("a.png"),
        false,
    )
    .unwrap();
    assert!(hausdorff(&outline, &polygon) <= 0.5);
    // Light on dark needs `invert`.
    let light = render(&polygon, [230, 230, 230], Some([20, 20, 20]));
    let bytes = encode(&DynamicImage::ImageRgb8(light.to_rgb8()), ImageFormat::Png);
    let outline = contour_from_image(&bytes, Path::new("l.png"), true).unwrap();
    assert!(hausdorff(&outline, &polygon) <= 0.5);
    // Other formats; JPEG's compression noise moves the edge a little more.
    let dark =
        DynamicImage::ImageRgb8(render(&polygon, [0, 0, 0], Some([255, 255, 255])).to_rgb8());
    for (format, tolerance) in [
        (ImageFormat::Bmp, 0.5),
        (ImageFormat::Gif, 0.5),
        (ImageFormat::Jpeg, 1.0),
    ] {
        let outline = contour_from_image(&encode(&dark, format), Path::new("x"), false).unwrap();
        let distance = hausdorff(&outline, &polygon);
        assert!(distance <= tolerance, "{format:?}: {distance}");
    }
}

#[test]
fn images_in_a_collection_with_invert() {
    let dir = tempfile::tempdir().unwrap();
    let polygon = blob();
    let light =
        DynamicImage::ImageRgb8(render(&polygon, [255, 255, 255], Some([0, 0, 0])).to_rgb8());
    for (k, ext) in ["png", "gif", "bmp", "jpg", "jpeg"].iter().enumerate() {
        let format = ImageFormat::from_extension(ext).unwrap();
        std::fs::write(
            dir.path().join(format!("s{k}.{ext}")),
            encode(&light, format),
        )
        .unwrap();
    }
    let options = LoadOptions::default().with_invert(true);
    let collection = load_collection(dir.path(), &options).unwrap();
    assert_eq!(collection.shapes.len(), 5);
    for shape in &collection.shapes {
        let distance = hausdorff(&shape.contour, &polygon);
        assert!(distance <= 1.0, "{}: {distance}", shape.path.display());
    }
    // Without `invert` the black ground would be the shape, the whole image: refused as an
    // outline along the image border, naming the file and suggesting --invert.
    let png = dir.path().join("s0.png");
    let error = read_outline(&png, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(error.contains("s0.png"), "{error}");
    assert!(error.contains("image border"), "{error}");
    assert!(error.contains("--invert"), "{error}");
    assert_eq!(
        read_silhouette(&png, true).unwrap(),
        collection.shapes[0].contour
    );
}

#[test]
fn big_images_trace_quickly_and_stay_simple() {
    // 2000x2000 pixels, a shape ~1900 px across: one outline of several thousand vertices,
    // with no self-intersection.
    let n = 2000u32;
    let img = image::GrayImage::from_fn(n, n, |x, y| {
        let (dx, dy) = (x as f64 - 1000.0, y as f64 - 1000.0);
        let t = dy.atan2(dx);
        let r = 900.0 + 50.0 * (7.0 * t).cos();
        image::Luma([if dx.hypot(dy) < r { 0 } else { 255 }])
    });
    let bytes = encode(&DynamicImage::ImageLuma8(img), ImageFormat::Png);
    let outline = contour_from_image(&bytes, Path::new("big.png"), false).unwrap();
    assert!(outline.len() > 5000, "{}", outline.len());
    assert!(outline.is_simple());
}
