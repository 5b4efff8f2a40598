//! Anchors, corresponded outlines, TPS files and propagated annotations, through the library
//! and the binary: real TPS files from public morphometrics projects read number by number,
//! TPS written and read back, anchors mapped exactly by the final maps, refused when out of
//! order, and annotations carried to the shapes without them.

mod common;

use contourmaps::io::tps_shapes;
use contourmaps::{parse_tps, read_tps, write_tps, TpsSpecimen};
use nalgebra::Point2;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/tps")
        .join(name)
}

#[test]
fn momocs_outlines_read_as_written() {
    // MomX/Momocs tests/testthat/outlines.tps: two outlines of 200 points, CRLF line ends,
    // LM=0 and OUTLINES=1, no ID=.
    let path = fixture("momocs_outlines.tps");
    let specimens = read_tps(&path).unwrap();
    assert_eq!(specimens.len(), 2);
    let (a, b) = (&specimens[0], &specimens[1]);
    assert!(a.landmarks.is_empty() && b.landmarks.is_empty());
    assert_eq!(
        (a.curves.len(), a.curves[0].len(), b.curves[0].len()),
        (1, 200, 200)
    );
    // The file's first, second and last points of each, by hand.
    assert_eq!(a.curves[0][0], Point2::new(592.0, 1494.0));
    assert_eq!(a.curves[0][1], Point2::new(584.0, 1486.0));
    assert_eq!(a.curves[0][199], Point2::new(593.0, 1495.0));
    assert_eq!(b.curves[0][0], Point2::new(624.0, 1490.0));
    assert_eq!(b.curves[0][199], Point2::new(625.0, 1491.0));
    assert_eq!(
        a.image.as_deref(),
        Some("20070718-DSC_1663_877016399_oSILOorito.jpg")
    );
    assert_eq!(
        (a.id.clone(), a.scale, a.line, b.line),
        (None, None, 1, 205)
    );
    // As shapes: named by their image, y negated, no landmarks.
    let shapes = tps_shapes(&specimens, &path).unwrap();
    assert_eq!(shapes[1].name, "20070718-DSC_1665_877017785_oSILOorito");
    assert_eq!(shapes[0].contour.points()[0], Point2::new(592.0, -1494.0));
    assert_eq!(shapes[0].contour.len(), 200);
    assert!(shapes[0].landmarks.is_none());
}

#[test]
fn trilomorph_cephala_read_as_written() {
    // The first three specimens of ktch's TriloMorph cephala: 16 landmarks and four open
    // curves of 12, 20, 20 and 20 points each, SCALE= before ID=.
    let path = fixture("trilomorph_cephala.tps");
    let specimens = read_tps(&path).unwrap();
    assert_eq!(specimens.len(), 3);
    let ids: Vec<&str> = specimens.iter().filter_map(|s| s.id.as_deref()).collect();
    assert_eq!(ids, ["1020_Liu_1977", "1023_Liu_1977", "AMF27749"]);
    let lines: Vec<usize> = specimens.iter().map(|s| s.line).collect();
    assert_eq!(lines, [1, 97, 193]);
    let first = &specimens[0];
    assert_eq!(first.landmarks.len(), 16);
    assert_eq!(first.landmarks[0], Point2::new(3.671741, -0.849694));
    assert_eq!(first.landmarks[15], Point2::new(7.528259, -5.324934));
    let sizes: Vec<usize> = first.curves.iter().map(Vec::len).collect();
    assert_eq!(sizes, [12, 20, 20, 20]);
    assert_eq!(first.curves[3][19], Point2::new(7.280517, -4.202302));
    assert_eq!(first.scale, Some(0.0014));
    assert_eq!(specimens[2].scale, Some(0.012048));
    assert_eq!(specimens[2].curves[3][19], Point2::new(7.650602, -3.901272));
    // Four open curves are no outline: refused, naming the specimen and its line.
    let e = tps_shapes(&specimens, &path).unwrap_err().to_string();
    assert!(
        e.contains("trilomorph_cephala.tps:1: specimen 1020_Liu_1977 has 4 curves"),
        "{e}"
    );
}

#[test]
fn real_tps_files_survive_a_write_and_read() {
    for name in ["momocs_outlines.tps", "trilomorph_cephala.tps"] {
        let path = fixture(name);
        let specimens = read_tps(&path).unwrap();
        let written = write_tps(&specimens);
        let back = parse_tps(&written, Path::new(name)).unwrap();
        assert_eq!(back, specimens, "{name}");
    }
}

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_contourmaps"))
}

/// `contourmaps run IN --out OUT --points 48 EXTRA…`: its stderr, and whether it succeeded.
fn run(input: &Path, out: &Path, extra: &[&str]) -> (bool, String) {
    let output = binary()
        .args([
            "run",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--points", "48", "--no-render"])
        .args(extra)
        .output()
        .unwrap();
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// Rows of a CSV file without its header, split at commas.
fn rows(path: &Path) -> Vec<Vec<String>> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn a_tps_collection_runs_as_its_polylines_do() {
    // The six stars as polylines, and the same outlines (y negated, as tpsDig's y points up)
    // as one TPS file with their landmarks: the runs' points and maps are the same.
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("csv");
    fs::create_dir(&csv).unwrap();
    common::write_stars(&csv);
    let mut specimens = Vec::new();
    for s in 0..6 {
        let name = format!("star{s}");
        let outline = contourmaps::io::read_polyline(&csv.join(format!("{name}.csv"))).unwrap();
        let flip = |p: &Point2<f64>| Point2::new(p.x, -p.y);
        specimens.push(TpsSpecimen {
            landmarks: vec![flip(&outline.points()[0]), flip(&outline.points()[20])],
            curves: vec![outline.points().iter().map(flip).collect()],
            id: Some(name),
            ..TpsSpecimen::default()
        });
    }
    let tps = tmp.path().join("tps");
    fs::create_dir(&tps).unwrap();
    fs::write(tps.join("stars.tps"), write_tps(&specimens)).unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    assert!(run(&csv, &a, &[]).0);
    let (ok, stderr) = run(&tps, &b, &[]);
    assert!(ok, "{stderr}");
    for s in 0..6 {
        let file = format!("points/star{s}.csv");
        assert_eq!(
            fs::read(a.join(&file)).unwrap(),
            fs::read(b.join(&file)).unwrap()
        );
    }
    assert_eq!(
        fs::read(a.join("maps/final.csv")).unwrap(),
        fs::read(b.join("maps/final.csv")).unwrap()
    );
    // The TPS landmarks are lm1 and lm2; the stars' own are tip and rear, at the same points.
    let shapes = rows(&b.join("shapes.csv"));
    assert_eq!(shapes[0][2], "stars.tps");
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(b.join("summary.json")).unwrap()).unwrap();
    let reference: serde_json::Value =
        serde_json::from_slice(&fs::read(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["landmark_error"]["final"]["mean"],
        reference["landmark_error"]["final"]["mean"]
    );
}

#[test]
fn anchored_runs_write_semilandmarks_and_corresponded_outlines() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    fs::create_dir(&input).unwrap();
    common::write_stars(&input);
    let out = tmp.path().join("out");
    let (ok, stderr) = run(
        &input,
        &out,
        &[
            "--anchors",
            "tip",
            "--tps-points",
            "10",
            "--reference",
            "star2",
        ],
    );
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains("anchors tip: landmark error on the 1 other landmark"),
        "{stderr}"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["anchors"]["names"], serde_json::json!(["tip"]));
    assert_eq!(summary["anchors"]["anchored_pairs"], 15);
    assert_eq!(
        summary["anchors"]["landmark_error_on"],
        serde_json::json!(["rear"])
    );
    // Every final map sends the tip to the tip: the anchored maps do, and so do their
    // compositions.
    let tips: Vec<usize> = (0..6)
        .map(|s| {
            let points = rows(&out.join(format!("points/star{s}.csv")));
            let landmarks =
                fs::read_to_string(input.join(format!("star{s}.landmarks.csv"))).unwrap();
            let tip: Vec<f64> = landmarks
                .lines()
                .nth(1)
                .unwrap()
                .split(',')
                .skip(1)
                .map(|v| v.parse().unwrap())
                .collect();
            (0..points.len())
                .min_by(|&i, &j| {
                    let d = |k: usize| {
                        let x: f64 = points[k][0].parse().unwrap();
                        let y: f64 = points[k][1].parse().unwrap();
                        (x - tip[0]).powi(2) + (y - tip[1]).powi(2)
                    };
                    d(i).total_cmp(&d(j))
                })
                .unwrap()
        })
        .collect();
    for row in rows(&out.join("maps/final.csv")) {
        let s: usize = row[0][4..].parse().unwrap();
        let t: usize = row[1][4..].parse().unwrap();
        if row[2].parse::<usize>().unwrap() == tips[s] {
            assert_eq!(row[3].parse::<usize>().unwrap(), tips[t], "{row:?}");
        }
    }
    // semilandmarks.tps: per star the tip, then ten semilandmarks, y negated, ID= its name.
    let specimens = read_tps(&out.join("semilandmarks.tps")).unwrap();
    assert_eq!(specimens.len(), 6);
    let corresponded = rows(&out.join("corresponded/corresponded.csv"));
    assert_eq!(corresponded.len(), 6 * 48);
    let semis = contourmaps::semilandmarks(48, 10, tips[2]);
    for (s, specimen) in specimens.iter().enumerate() {
        assert_eq!(specimen.id.as_deref(), Some(format!("star{s}").as_str()));
        assert_eq!(specimen.landmarks.len(), 11);
        let points = rows(&out.join(format!("points/star{s}.csv")));
        let number = |text: &str| text.parse::<f64>().unwrap();
        let tip = &points[tips[s]];
        assert_eq!(specimen.landmarks[0].x, number(&tip[0]));
        assert_eq!(-specimen.landmarks[0].y, number(&tip[1]));
        for (k, &p) in semis.iter().enumerate() {
            let row = &corresponded[s * 48 + p];
            assert_eq!(row[0], format!("star{s}"));
            assert_eq!(specimen.landmarks[1 + k].x, number(&row[2]));
            assert_eq!(-specimen.landmarks[1 + k].y, number(&row[3]));
        }
    }
    // The reference's own rows are its points in order; the .npy holds the same numbers.
    for (p, row) in corresponded[2 * 48..3 * 48].iter().enumerate() {
        assert_eq!(row[1], p.to_string());
    }
    let npy = fs::read(out.join("corresponded/corresponded.npy")).unwrap();
    let header_len = u16::from_le_bytes([npy[8], npy[9]]) as usize;
    let header = std::str::from_utf8(&npy[10..10 + header_len]).unwrap();
    assert!(
        header.contains("'descr': '<f8'") && header.contains("'shape': (6, 48, 2)"),
        "{header}"
    );
    let value =
        |k: usize| f64::from_le_bytes(npy[10 + header_len + 8 * k..][..8].try_into().unwrap());
    assert_eq!(value(0).to_string(), corresponded[0][2]);
    assert_eq!(
        value(2 * 48 * 6 - 1).to_string(),
        corresponded[6 * 48 - 1][3]
    );
    let info: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("corresponded/summary.json")).unwrap()).unwrap();
    assert_eq!(info["reference"], "star2");
    assert_eq!(info["gpa_converged"], true);
    let pca = rows(&out.join("corresponded/pca.csv"));
    assert_eq!(
        (pca[0][0].as_str(), pca[1][0].as_str()),
        ("variance", "share")
    );
    assert_eq!(pca.len(), 2 + 6);
    let shares: f64 = pca[1][2..].iter().map(|v| v.parse::<f64>().unwrap()).sum();
    assert!(shares > 0.999 && shares <= 1.0 + 1e-9, "{shares}");
    assert_eq!(rows(&out.join("corresponded/mean.csv")).len(), 48);
}

#[test]
fn anchors_out_of_order_name_both_files() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    fs::create_dir(&input).unwrap();
    common::write_stars(&input);
    // Three landmarks a, b, c in outline order on every star but star4, where b and c swap.
    for s in 0..6 {
        let outline = contourmaps::io::read_polyline(&input.join(format!("star{s}.csv"))).unwrap();
        let p = |k: usize| outline.points()[k];
        let (b, c) = if s == 4 { (26, 13) } else { (13, 26) };
        let text = format!(
            "name,x,y\na,{},{}\nb,{},{}\nc,{},{}\n",
            p(0).x,
            p(0).y,
            p(b).x,
            p(b).y,
            p(c).x,
            p(c).y
        );
        fs::write(input.join(format!("star{s}.landmarks.csv")), text).unwrap();
    }
    let (ok, stderr) = run(&input, &tmp.path().join("out"), &["--anchors", "a,b,c"]);
    assert!(!ok);
    assert!(
        stderr.contains("star0.csv and star4.csv: anchors a, b, c lie in a different order"),
        "{stderr}"
    );
    // Two of them are always in order.
    let (ok, stderr) = run(&input, &tmp.path().join("two"), &["--anchors", "a,b"]);
    assert!(ok, "{stderr}");
    // An anchor no shape has, and a reference no shape is, are refused.
    let (ok, stderr) = run(&input, &tmp.path().join("x"), &["--anchors", "nose"]);
    assert!(
        !ok && stderr.contains("invalid --anchors: no shape has a landmark named \"nose\""),
        "{stderr}"
    );
    let (ok, stderr) = run(&input, &tmp.path().join("y"), &["--reference", "star9"]);
    assert!(
        !ok && stderr.contains("invalid --reference: no shape named \"star9\""),
        "{stderr}"
    );
    // The elastic refinement would move the anchors: refused, in flags.
    let (ok, stderr) = run(
        &input,
        &tmp.path().join("z"),
        &["--anchors", "a", "--refine", "elastic"],
    );
    assert!(
        !ok && stderr.contains("invalid --refine: the elastic refinement moves every point")
            && stderr.contains("cannot be combined with --anchors"),
        "{stderr}"
    );
}

#[test]
fn annotations_of_some_shapes_are_carried_to_the_others() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    fs::create_dir(&input).unwrap();
    common::write_stars(&input);
    for s in 3..6 {
        fs::remove_file(input.join(format!("star{s}.labels.csv"))).unwrap();
        fs::remove_file(input.join(format!("star{s}.landmarks.csv"))).unwrap();
    }
    let out = tmp.path().join("out");
    let (ok, stderr) = run(&input, &out, &[]);
    assert!(ok, "{stderr}");
    let labels = fs::read_to_string(out.join("transferred/labels.csv")).unwrap();
    assert_eq!(
        labels.lines().next().unwrap(),
        "shape,point,x,y,label,votes"
    );
    let rows: Vec<Vec<&str>> = labels
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3 * 48);
    assert_eq!((rows[0][0], rows[0][1]), ("star3", "0"));
    for row in &rows {
        assert!(["front", "side", "back"].contains(&row[4]), "{row:?}");
        let votes: u32 = row[5].parse().unwrap();
        assert!((1..=3).contains(&votes));
    }
    // The stars are alike, so the three labelled ones agree nearly everywhere.
    // (How right they are is measured in examples/propagation.rs: these stars are nearly
    // half-turn symmetric, so their maps may take the half turn.)
    let landmarks = fs::read_to_string(out.join("transferred/landmarks.csv")).unwrap();
    let marks: Vec<Vec<&str>> = landmarks
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(landmarks.lines().next().unwrap(), "shape,name,x,y,spread");
    let names: Vec<(&str, &str)> = marks.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(
        names,
        [
            ("star3", "rear"),
            ("star3", "tip"),
            ("star4", "rear"),
            ("star4", "tip"),
            ("star5", "rear"),
            ("star5", "tip")
        ]
    );
    for row in &marks {
        let spread: f64 = row[4].parse().unwrap();
        assert!((0.0..=0.5).contains(&spread), "{row:?}");
    }
    // A fully annotated run carries nothing.
    let full = tmp.path().join("full");
    fs::create_dir(&full).unwrap();
    common::write_stars(&full);
    let out = tmp.path().join("out_full");
    assert!(run(&full, &out, &[]).0);
    assert!(!out.join("transferred").exists());
}
