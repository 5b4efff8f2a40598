//! Small files that would ask for far more time or memory than their size (issue 21): each
//! is generated here, and each is refused by a reader's budget, with an error naming the file
//! and the budget, before the work it bounds is done, so every test is quick.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use contourmaps::io::{contour_from_svg, SvgOptions};
use contourmaps::Error;

const NS: &str = r#"xmlns="http://www.w3.org/2000/svg""#;

fn svg(body: &str) -> String {
    format!(r#"<svg {NS} viewBox="0 0 100 100">{body}</svg>"#)
}

/// The problem the SVG reader reports for `data`, checking that it names the file.
fn refusal(data: &[u8], options: &SvgOptions) -> String {
    let path = Path::new("hostile.svg");
    match contour_from_svg(data, path, options) {
        Err(Error::Input {
            path: named,
            problem,
            ..
        }) => {
            assert_eq!(named, path);
            problem
        }
        other => panic!("expected an input error, got {other:?}"),
    }
}

/// A pseudo-random sequence in [0, 1), the same every run.
fn randoms(seed: u64) -> impl Iterator<Item = f64> {
    let mut state = seed;
    std::iter::repeat_with(move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    })
}

/// Runs `contourmaps run` on a folder of two good shapes and `name` (with `bytes`), with
/// `extra` arguments; returns whether it succeeded and its stderr. A failed run leaves no
/// output folder.
fn run_with(name: &str, bytes: &[u8], extra: &[&str]) -> (bool, String) {
    let dir = tempfile::tempdir().unwrap();
    for (k, good) in ["g1", "g2"].iter().enumerate() {
        let rect = format!(r#"<rect x="{}" y="10" width="50" height="30"/>"#, 10 + k);
        fs::write(dir.path().join(format!("{good}.svg")), svg(&rect)).unwrap();
    }
    fs::write(dir.path().join(name), bytes).unwrap();
    let out = tempfile::tempdir().unwrap();
    let target: PathBuf = out.path().join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_contourmaps"))
        .arg("run")
        .arg(dir.path())
        .arg("--out")
        .arg(&target)
        .args(["--points", "16", "--no-render"])
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    if !output.status.success() {
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!target.exists(), "a failed run left {}", target.display());
    }
    (output.status.success(), stderr)
}

#[test]
fn entity_expansion_is_refused_before_parsing() {
    // 22 KB: one 10,000-character entity referenced 4,000 times (132 s in the XML parser's
    // text copying before the budget).
    let text = format!(
        "<!DOCTYPE svg [<!ENTITY e \"{}\">]>{}",
        "x".repeat(10_000),
        svg(&format!(
            "<rect width=\"10\" height=\"10\"/><desc>{}</desc>",
            "&e;".repeat(4_000)
        ))
    );
    let problem = refusal(text.as_bytes(), &SvgOptions::default());
    assert!(problem.contains("copy more than 64 MiB"), "{problem}");
    // Text joined from many CDATA pieces copies as much, without any entity.
    let pieces = svg(&format!(
        "<desc>{}</desc>",
        "ab<![CDATA[c]]>".repeat(20_000)
    ));
    let problem = refusal(pieces.as_bytes(), &SvgOptions::default());
    assert!(problem.contains("text budget"), "{problem}");
    // So does one element with thousands of attributes, each compared with all before it.
    let attributes: String = (0..5000).map(|k| format!(" a{k}=\"\"")).collect();
    let wide = svg(&format!("<rect width=\"9\" height=\"9\"{attributes}/>"));
    let problem = refusal(wide.as_bytes(), &SvgOptions::default());
    assert!(problem.contains("5002 attributes"), "{problem}");
    // A few entities, as drawing programs write them, are fine.
    let fine = format!(
        "<!DOCTYPE svg [<!ENTITY w \"40\"><!ENTITY ns \"{}\">]><svg xmlns=\"&ns;\" \
         viewBox=\"0 0 100 100\"><rect width=\"&w;\" height=\"&w;\"/></svg>",
        "http://www.w3.org/2000/svg"
    );
    let outline = contour_from_svg(fine.as_bytes(), "fine.svg".as_ref(), &SvgOptions::default());
    assert!((outline.unwrap().signed_area() - 1600.0).abs() < 1e-3);
}

#[test]
fn gzip_bomb_is_read_through_a_limit() {
    // 4 MiB of comment, compressed to a few kilobytes; a 1 MiB budget stops it.
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    gz.write_all(svg("<rect width=\"10\" height=\"10\"/><!--").as_bytes())
        .unwrap();
    gz.write_all(&vec![b' '; 4 << 20]).unwrap();
    gz.write_all(b"--></svg>").unwrap();
    let bomb = gz.finish().unwrap();
    assert!(bomb.len() < 50_000, "{}", bomb.len());
    let options = SvgOptions::default().with_max_svgz_size(1 << 20);
    let problem = refusal(&bomb, &options);
    assert!(
        problem.contains("decompresses to more than 1048576 bytes")
            && problem.contains("max_svgz_size"),
        "{problem}"
    );
    // Within the budget it reads; the default budget is 64 MiB.
    let outline = contour_from_svg(&bomb, "ok.svgz".as_ref(), &SvgOptions::default()).unwrap();
    assert!((outline.signed_area() - 100.0).abs() < 1e-3);
    assert_eq!(SvgOptions::default().max_svgz_size, 64 << 20);
}

#[test]
fn dashes_are_counted_over_the_whole_drawing() {
    // 400 strokes of 10,000 dashes each: within the old per-stroke limit, 4 million dashes
    // in all (5.2 GB). Past 10,000 dashes in all, every stroke is drawn solid.
    let lines: String = (0..400)
        .map(|k| format!(r#"<path d="M0 {} H1000"/>"#, f64::from(k) * 0.25))
        .collect();
    let drawing = |dash: &str| {
        format!(
            r#"<svg {NS} viewBox="0 0 1000 100"><g fill="none" stroke="black" stroke-width="0.1" {dash}>{lines}</g></svg>"#
        )
    };
    let read = |text: String| {
        contour_from_svg(text.as_bytes(), "d.svg".as_ref(), &SvgOptions::default()).unwrap()
    };
    let dashed = read(drawing(r#"stroke-dasharray="0.05 0.05""#));
    let solid = read(drawing(""));
    assert_eq!(dashed.len(), solid.len());
    assert!((dashed.signed_area() - solid.signed_area()).abs() < 1e-6);
    // A few dashed strokes keep their dashes: the largest part is one 2-unit dash.
    let few = format!(
        r#"<svg {NS} viewBox="0 0 30 30"><g fill="none" stroke="black" stroke-width="2" stroke-dasharray="2 1"><path d="M0 10 H30"/><path d="M0 20 H30"/></g></svg>"#
    );
    assert!((read(few).signed_area() - 4.0).abs() < 1e-3);
}

#[test]
fn a_scribble_that_crosses_itself_everywhere_is_refused() {
    // 40 KB, stroked: 44 s and 1.2 GB in the union before the crossing budget.
    let mut r = randoms(1);
    let points: Vec<String> = (0..4000)
        .map(|_| {
            format!(
                "{:.1},{:.1}",
                r.next().unwrap() * 100.0,
                r.next().unwrap() * 100.0
            )
        })
        .collect();
    let scribble = svg(&format!(
        r#"<path d="M{}" fill="none" stroke="black" stroke-width="0.5"/>"#,
        points.join(" ")
    ));
    let (ok, stderr) = run_with("scribble.svg", scribble.as_bytes(), &[]);
    assert!(!ok);
    assert!(
        stderr.contains("scribble.svg: the SVG's outlines cross each other or themselves more than 250000 times")
            && stderr.contains("max_crossings"),
        "{stderr}"
    );
    // Filled, it crosses itself as often; a smaller budget stops a smaller one.
    let filled = svg(&format!(r#"<path d="M{}Z"/>"#, points[..300].join(" ")));
    let problem = refusal(
        filled.as_bytes(),
        &SvgOptions::default().with_max_crossings(1000),
    );
    assert!(problem.contains("more than 1000 times"), "{problem}");
    assert!(contour_from_svg(filled.as_bytes(), "f.svg".as_ref(), &SvgOptions::default()).is_ok());
}

#[test]
fn copies_and_markers_are_counted_before_usvg_makes_them() {
    // 9 KB: five nested groups of ten <use> of a 1,000-segment path, 10⁸ segments (minutes
    // and 7 GB before the budget).
    let mut r = randoms(2);
    let wiggle: String = (0..1000)
        .map(|k| format!(" L{} {:.0}", k, r.next().unwrap() * 9.0))
        .collect();
    let mut defs = format!(r#"<path id="l0" d="M0 0{wiggle}Z"/>"#);
    for k in 1..6 {
        defs += &format!(r#"<g id="l{k}">"#);
        for _ in 0..10 {
            defs += &format!(r##"<use href="#l{}" x="0.01"/>"##, k - 1);
        }
        defs += "</g>";
    }
    let copies = svg(&format!(r##"<defs>{defs}</defs><use href="#l5"/>"##));
    assert!(copies.len() < 12_000);
    let problem = refusal(copies.as_bytes(), &SvgOptions::default());
    assert!(
        problem.contains(
            "with every <use> copy and marker expanded, would have more than 2000000 segments"
        ),
        "{problem}"
    );
    // A marker of 1,000 segments at each of 2,000 vertices.
    let points: String = (0..2000)
        .map(|k| format!("{},{} ", k % 100, (k * 7) % 100))
        .collect();
    let markers = svg(&format!(
        r#"<defs><marker id="m"><path d="M0 0{wiggle}Z"/></marker></defs><polyline fill="none" stroke="black" marker-mid="url(#m)" points="{points}"/><rect width="50" height="50"/>"#
    ));
    let problem = refusal(markers.as_bytes(), &SvgOptions::default());
    assert!(problem.contains("max_segments"), "{problem}");
    // A budget of fewer segments than a plain drawing has refuses it too.
    let plain = svg(&format!(r#"<path d="M0 0{wiggle}Z"/>"#));
    let problem = refusal(
        plain.as_bytes(),
        &SvgOptions::default().with_max_segments(500),
    );
    assert!(problem.contains("more than 500 segments"), "{problem}");
    assert!(contour_from_svg(plain.as_bytes(), "p.svg".as_ref(), &SvgOptions::default()).is_ok());
}

#[test]
fn long_edges_that_the_union_would_cut_into_pieces_are_refused() {
    // 10,000 stripes the width of the drawing: 40,000 edges, which the union cuts at 128
    // columns each (40,000 stripes took 4 s and 1.6 GB); a budget of 500,000 segments lets
    // the unions handle 2 million pieces.
    let stripes: String = (0..10_000)
        .map(|k| {
            format!(
                r#"<rect y="{:.2}" width="1000" height="0.004"/>"#,
                f64::from(k) * 0.01
            )
        })
        .collect();
    let text = format!(r#"<svg {NS} viewBox="0 0 1000 100">{stripes}</svg>"#);
    let options = SvgOptions::default().with_max_segments(500_000);
    let problem = refusal(text.as_bytes(), &options);
    assert!(
        problem.contains("cut into more than 2000000 pieces"),
        "{problem}"
    );
}

#[test]
fn a_comb_silhouette_is_refused_by_its_outline_length() {
    // 1500 × 1500, one-pixel teeth under a solid back: 2.24 million boundary vertices (a
    // 5000 × 5000 comb, 32 KB as PNG, took 124 s and 2.2 GB in the tracer's hash map). A
    // one-pixel light margin keeps it off the image border (a region along most of the border
    // is refused as the ground before it is traced).
    let comb = |w: u32, h: u32| {
        image::GrayImage::from_fn(w, h, move |x, y| {
            let inside = (1..w - 1).contains(&x) && (1..h - 1).contains(&y);
            image::Luma([if inside && (y < 3 || x % 2 == 0) {
                0
            } else {
                255
            }])
        })
    };
    let image = comb(1500, 1500);
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let path = Path::new("comb.png");
    let err = contourmaps::io::contour_from_image(&png, path, false).unwrap_err();
    assert_eq!(
        err.to_string(),
        "comb.png: the silhouette's outline would have more than 2000000 vertices (the \
         tracer's budget); scale the image down or simplify the shape"
    );
    // A comb of 100 teeth traces: each tooth's two sides, the back and the bottoms.
    let image = comb(200, 300);
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let outline = contourmaps::io::contour_from_image(&png, path, false).unwrap();
    assert!(outline.len() > 100 * 2 * 290, "{}", outline.len());
}

#[test]
fn threads_are_bounded_by_the_machine() {
    let good = svg(r#"<rect x="5" y="5" width="40" height="20"/>"#);
    let (ok, stderr) = run_with("g3.svg", good.as_bytes(), &["--threads", "100000"]);
    assert!(!ok);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(
        stderr.trim(),
        format!(
            "error: --threads 100000: at most {} on this machine (4 per core, {cores} cores)",
            4 * cores
        )
    );
    let (ok, stderr) = run_with("g3.svg", good.as_bytes(), &["--threads", "2"]);
    assert!(ok, "{stderr}");
}
