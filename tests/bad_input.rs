//! Every kind of bad input the contract lists, through the library and the real binary: the
//! error names the file (and line) and the problem, the exit status is non-zero, nothing
//! panics and no output folder is left behind. Inputs that fuzzing found are at the end.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use contourmaps::io::{contour_from_svg, SvgOptions};
use contourmaps::io::{parse_labels, parse_landmarks, parse_polyline, read_outline, LoadOptions};
use contourmaps::Contour;

const NS: &str = r#"xmlns="http://www.w3.org/2000/svg""#;

/// A folder with three good polylines (`a`, `b`, `c`) and whatever the test adds.
struct Collection {
    dir: tempfile::TempDir,
}

impl Collection {
    fn new() -> Collection {
        let dir = tempfile::tempdir().unwrap();
        for (k, name) in ["a", "b", "c"].iter().enumerate() {
            let text: String = (0..24)
                .map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / 24.0;
                    let r = 3.0 + (k as f64 + 1.0) * 0.2 * (3.0 * t).cos();
                    format!("{},{}\n", r * t.cos(), r * t.sin())
                })
                .collect();
            fs::write(dir.path().join(format!("{name}.csv")), text).unwrap();
        }
        Collection { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn add(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let path = self.path(name);
        fs::write(&path, bytes).unwrap();
        path
    }

    fn remove(&self, name: &str) {
        fs::remove_file(self.path(name)).unwrap();
    }

    /// Runs `contourmaps run` on the folder into a fresh output folder.
    fn run(&self, extra: &[&str]) -> Run {
        let out = tempfile::tempdir().unwrap();
        let target = out.path().join("out");
        let output = Command::new(env!("CARGO_BIN_EXE_contourmaps"))
            .arg("run")
            .arg(self.dir.path())
            .arg("--out")
            .arg(&target)
            .args(["--points", "16", "--no-render"])
            .args(extra)
            .output()
            .unwrap();
        Run {
            success: output.status.success(),
            stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
            target,
            _out: out,
        }
    }

    /// Runs the binary, expects it to fail cleanly, and returns its stderr.
    fn fails(&self, extra: &[&str]) -> String {
        let run = self.run(extra);
        run.assert_clean_failure();
        run.stderr
    }
}

struct Run {
    success: bool,
    stderr: String,
    target: PathBuf,
    _out: tempfile::TempDir,
}

impl Run {
    fn assert_clean_failure(&self) {
        assert!(!self.success, "the run succeeded:\n{}", self.stderr);
        assert!(!self.stderr.contains("panicked"), "{}", self.stderr);
        assert!(
            self.stderr.starts_with("error: "),
            "no one-line reason: {}",
            self.stderr
        );
        assert!(
            !self.target.exists(),
            "a failed run left {}",
            self.target.display()
        );
        // Nor a staging folder beside it.
        let parent = self.target.parent().unwrap();
        let left: Vec<_> = fs::read_dir(parent).unwrap().collect();
        assert!(left.is_empty(), "a failed run left {left:?}");
    }
}

/// Asserts that `message` names `file` and contains every one of `problem`.
fn assert_names(message: &str, file: &Path, problem: &[&str]) {
    let name = file.file_name().unwrap().to_str().unwrap();
    assert!(message.contains(name), "{name} not named in: {message}");
    for p in problem {
        assert!(message.contains(p), "{p:?} not in: {message}");
    }
}

fn png(image: image::DynamicImage) -> Vec<u8> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .unwrap();
    bytes
}

fn grey_png(w: u32, h: u32, f: impl Fn(u32, u32) -> u8) -> Vec<u8> {
    png(image::DynamicImage::ImageLuma8(image::GrayImage::from_fn(
        w,
        h,
        |x, y| image::Luma([f(x, y)]),
    )))
}

#[test]
fn empty_files() {
    let c = Collection::new();
    for (name, problem) in [
        ("d.csv", "the file is empty"),
        ("d.svg", "the file is empty, not an SVG"),
        ("d.png", "the file is empty, not an image"),
    ] {
        let path = c.add(name, "");
        let err = c.fails(&[]);
        assert_names(&err, &path, &[problem]);
        let err = read_outline(&path, &LoadOptions::default()).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("{}: {problem}", path.display()) + suffix(name)
        );
        c.remove(name);
    }
    fn suffix(name: &str) -> &'static str {
        if name.ends_with(".csv") {
            ", expected `x,y` rows"
        } else {
            ""
        }
    }
}

#[test]
fn not_an_svg() {
    let c = Collection::new();
    for (k, bytes) in [
        &b"hello, world"[..],
        b"<html><body>not svg</body></html>",
        b"<svg xmlns='http://www.w3.org/2000/svg'><rect",
        b"\x00\x01\x02\xff\xfe",
    ]
    .iter()
    .enumerate()
    {
        let path = c.add(&format!("d{k}.svg"), bytes);
        let err = c.fails(&[]);
        assert_names(&err, &path, &["not a readable SVG file"]);
        c.remove(&format!("d{k}.svg"));
    }
}

#[test]
fn svg_with_no_filled_area() {
    let c = Collection::new();
    for body in [
        "",
        r#"<rect width="0" height="10"/>"#,
        r#"<path d="M0 0 L10 10 L20 20 Z"/>"#,
        r#"<rect width="10" height="10" fill="none"/>"#,
        r#"<rect width="10" height="10" opacity="0"/>"#,
        r#"<text x="0" y="10">text is ignored</text>"#,
    ] {
        let path = c.add(
            "d.svg",
            format!(r#"<svg {NS} width="20" height="20">{body}</svg>"#),
        );
        let err = c.fails(&[]);
        assert_names(&err, &path, &["the SVG has no filled area"]);
    }
}

#[test]
fn fewer_than_three_distinct_points() {
    let c = Collection::new();
    for text in ["0,0\n", "0,0\n1,1\n", "0,0\n1,1\n1,1\n0,0\n"] {
        let path = c.add("d.csv", text);
        let err = c.fails(&[]);
        assert_names(&err, &path, &["distinct point(s), need at least 3"]);
    }
}

#[test]
fn zero_area() {
    let c = Collection::new();
    let path = c.add("d.csv", "x,y\n0,0\n1,1\n2,2\n3,3\n");
    let err = c.fails(&[]);
    assert_names(&err, &path, &["outline has zero area"]);
}

#[test]
fn nan_inf_and_non_numeric_coordinates() {
    let c = Collection::new();
    for (text, line, problem) in [
        (
            "0,0\n1,NaN\n0,1\n",
            2,
            "coordinate \"NaN\" is not a finite number",
        ),
        (
            "0,0\n1,0\ninf,1\n",
            3,
            "coordinate \"inf\" is not a finite number",
        ),
        ("0,0\n1,0\n-Infinity,1\n", 3, "is not a finite number"),
        (
            "0,0\n1,0\n1e999,1\n",
            3,
            "coordinate \"1e999\" is not a finite number",
        ),
        (
            "x,y\n0,0\n1,zero\n0,1\n",
            3,
            "coordinate \"zero\" is not a number",
        ),
        ("0,0\n1,0\n1\n", 3, "expected two columns x,y, found 1"),
        (
            "lat,lon\n0,0\n",
            1,
            "expected a header `x,y` or two numbers",
        ),
    ] {
        let path = c.add("d.csv", text);
        let err = c.fails(&[]);
        assert_names(&err, &path, &[&format!("d.csv:{line}: "), problem]);
    }
}

#[test]
fn image_with_no_foreground_or_all_foreground() {
    let c = Collection::new();
    let cases: [(Vec<u8>, &str); 5] = [
        (grey_png(30, 20, |_, _| 255), "the image has no foreground"),
        (grey_png(30, 20, |_, _| 0), "the image is all foreground"),
        (grey_png(30, 20, |_, _| 128), "the image has no foreground"),
        (
            png(image::DynamicImage::ImageRgba8(image::RgbaImage::new(8, 8))),
            "the image has no foreground (opaque on transparent",
        ),
        (
            grey_png(30, 20, |x, y| if x == 3 && y < 2 { 0 } else { 255 }),
            "the largest foreground region has 2 pixel(s), need at least 3",
        ),
    ];
    for (bytes, problem) in cases {
        let path = c.add("d.png", bytes);
        let err = c.fails(&[]);
        assert_names(&err, &path, &[problem]);
    }
    let path = c.add("d.png", b"\x89PNG\r\n\x1a\nnot really");
    let err = c.fails(&[]);
    assert_names(&err, &path, &["not a decodable image"]);
    c.remove("d.png");
    let path = c.add("e.jpg", b"plain text");
    let err = c.fails(&[]);
    assert_names(&err, &path, &["not a decodable image"]);
    c.remove("e.jpg");
    // A BMP header that claims 10000 x 10000 pixels, and no pixels.
    let mut bmp = b"BM".to_vec();
    for v in [54u32, 0, 54, 40, 10_000, 10_000] {
        bmp.extend(v.to_le_bytes());
    }
    bmp.extend(1u16.to_le_bytes());
    bmp.extend(24u16.to_le_bytes());
    for v in [0u32, 0, 2835, 2835, 0, 0] {
        bmp.extend(v.to_le_bytes());
    }
    let path = c.add("huge.bmp", bmp);
    let err = c.fails(&[]);
    assert_names(
        &err,
        &path,
        &["the image is 10000 x 10000 pixels, more than the 25 megapixels"],
    );
}

#[test]
fn annotations_far_from_the_outline_or_with_unknown_columns() {
    let c = Collection::new();
    let labels = c.add("a.labels.csv", "x,y,label\n3.6,0,tip\n40,40,far\n");
    let err = c.fails(&[]);
    assert_names(
        &err,
        &labels,
        &["a.labels.csv:3: point (40, 40) lies", "from the outline"],
    );
    c.add("a.labels.csv", "x,y,part\n3.6,0,tip\n");
    let err = c.fails(&[]);
    assert_names(
        &err,
        &labels,
        &["a.labels.csv:1: unknown columns \"x,y,part\": expected x,y,label"],
    );
    c.remove("a.labels.csv");
    let landmarks = c.add("b.landmarks.csv", "id,px,py\ntip,3.8,0\n");
    let err = c.fails(&[]);
    assert_names(&err, &landmarks, &[":1: unknown columns \"id,px,py\""]);
    c.add("b.landmarks.csv", "name,x,y\ntip,3.8,0\ntip,3.8,0\n");
    let err = c.fails(&[]);
    assert_names(&err, &landmarks, &[":3: landmark \"tip\" is named twice"]);
    c.remove("b.landmarks.csv");
    let orphan = c.add("z.labels.csv", "x,y,label\n0,0,a\n");
    let err = c.fails(&[]);
    assert_names(&err, &orphan, &["there is no outline file z.*"]);
}

#[test]
fn two_shapes_with_one_stem() {
    let c = Collection::new();
    c.add(
        "a.svg",
        format!(r#"<svg {NS}><rect width="5" height="5"/></svg>"#),
    );
    let err = c.fails(&[]);
    assert!(
        err.contains("two shape files named \"a\"")
            && err.contains("a.csv")
            && err.contains("a.svg"),
        "{err}"
    );
    c.remove("a.svg");
    c.add("a.PNG", grey_png(9, 9, |x, _| if x < 5 { 0 } else { 255 }));
    let err = c.fails(&[]);
    assert!(err.contains("two shape files named \"a\""), "{err}");
}

#[test]
fn fewer_than_three_shapes() {
    let c = Collection::new();
    c.remove("c.csv");
    let err = c.fails(&[]);
    assert!(err.contains("found 2 shapes, need at least 3"), "{err}");
    assert!(err.contains(c.dir.path().to_str().unwrap()), "{err}");
    // With --skip-bad, the bad shape does not count.
    c.add("c.csv", "0,0\n1,1\n");
    let err = c.fails(&["--skip-bad"]);
    assert!(err.contains("found 2 shapes, need at least 3"), "{err}");
}

#[test]
fn unwritable_output_folder() {
    let c = Collection::new();
    // /proc refuses new folders even to root.
    let output = Command::new(env!("CARGO_BIN_EXE_contourmaps"))
        .arg("run")
        .arg(c.dir.path())
        .args([
            "--out",
            "/proc/forbidden/x",
            "--points",
            "16",
            "--no-render",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.starts_with("error: ") && err.contains("/proc/forbidden"),
        "{err}"
    );
    // An output path that is a file, not a folder.
    let file = c.add("notes.md", "not an output folder");
    let output = Command::new(env!("CARGO_BIN_EXE_contourmaps"))
        .arg("run")
        .arg(c.dir.path())
        .arg("--out")
        .arg(file.join("x"))
        .args(["--points", "16", "--no-render"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        err.starts_with("error: ") && err.contains("notes.md"),
        "{err}"
    );
}

#[test]
fn points_out_of_range() {
    let c = Collection::new();
    for points in ["4", "7", "100000000"] {
        let err = c.fails(&["--points", points]);
        assert!(err.contains("--points"), "{points}: {err}");
    }
}

#[test]
fn skip_bad_lists_the_left_out_shapes_in_the_summary() {
    let c = Collection::new();
    c.add("d.csv", "0,0\n1,NaN\n");
    c.add("e.svg", "not svg");
    c.add("f.png", grey_png(9, 9, |_, _| 255));
    c.add("g.csv", "0,0\n4,4\n4,0\n0,4\n");
    let run = c.run(&["--skip-bad"]);
    assert!(run.success, "{}", run.stderr);
    for name in ["d.csv", "e.svg", "f.png", "g.csv"] {
        assert!(
            run.stderr.contains(name),
            "{name} not reported: {}",
            run.stderr
        );
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(run.target.join("summary.json")).unwrap()).unwrap();
    let text = summary.to_string();
    for (name, problem) in [
        ("d.csv", "not a finite number"),
        ("e.svg", "not a readable SVG"),
        ("f.png", "no foreground"),
        ("g.csv", "crosses itself"),
    ] {
        assert!(
            text.contains(name) && text.contains(problem),
            "{name}: {text}"
        );
    }
    assert_eq!(summary["shapes"], 3, "{text}");
    assert_eq!(
        summary["skipped"].as_array().map(Vec::len),
        Some(4),
        "{text}"
    );
}

#[test]
fn self_intersecting_polyline_names_the_crossing() {
    let c = Collection::new();
    // A figure eight: the edge on lines 3-4 crosses the one on lines 5-6 at (1, 1).
    let path = c.add("d.csv", "x,y\n# a bow tie\n0,0\n2,2\n2,0\n0,2\n");
    let err = c.fails(&[]);
    assert_names(
        &err,
        &path,
        &[
            "d.csv:3: the outline crosses itself",
            "the edge from vertex 1 (0, 0) to vertex 2 (2, 2) on lines 3-4",
            "meets the edge from vertex 3 (2, 0) to vertex 4 (0, 2) on lines 5-6 at (1, 1)",
        ],
    );
    // A spike that folds back on itself is a crossing too.
    let err = parse_polyline("0,0\n4,0\n2,0\n2,3\n", Path::new("s.csv")).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("s.csv:1: the outline crosses itself"),
        "{err}"
    );
}

/// A square outline for the annotation parsers.
fn square() -> Contour {
    Contour::from_xy(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)])
}

#[test]
fn annotation_parsers_reject_without_panicking() {
    for text in [
        "",
        "\n\n",
        "#",
        "x,y,label\n",
        "1,2\n",
        "a,b,c,d\n",
        "1,2,3\n4,5\n",
    ] {
        assert!(
            parse_labels(text, Path::new("l.csv"), &square()).is_err(),
            "{text:?}"
        );
        assert!(
            parse_landmarks(text, Path::new("m.csv"), &square()).is_err(),
            "{text:?}"
        );
    }
}

#[test]
fn svg_reader_rejects_without_panicking() {
    for svg in [
        format!(r#"<svg {NS}><rect width="1e38" height="1e38" transform="scale(1e38)"/></svg>"#),
        format!(r#"<svg {NS} viewBox="0 0 0 0"><rect width="5" height="5"/></svg>"#),
        format!(r#"<svg {NS}><path d="M0 0 L1e-30 0 L0 1e-30 Z"/></svg>"#),
        format!(r#"<svg {NS}><path d="M NaN 0 L 1 1 Z"/></svg>"#),
        format!(r#"<svg {NS}><path d="M0 0 L10 0" stroke="black" stroke-width="1e30"/></svg>"#),
    ] {
        let _ = contour_from_svg(svg.as_bytes(), Path::new("x.svg"), &SvgOptions::default());
    }
}

/// Squares 10²⁰⁰ and 10⁻³⁰⁰ wide were refused as "1 distinct point(s)": distinctness was
/// measured in squared lengths that overflow or underflow. Within ±10¹⁵⁰ and spans above
/// 10⁻¹⁵⁰ any scale reads; beyond, the error says so.
#[test]
fn huge_and_tiny_outlines_are_measured_at_their_own_scale() {
    let square = |s: f64| format!("0,0\n{s:e},0\n{s:e},{s:e}\n0,{s:e}\n");
    for s in [1e140, 1e-140] {
        let c = parse_polyline(&square(s), Path::new("s.csv")).unwrap();
        assert_eq!(c.len(), 4, "{s:e}");
    }
    let err = parse_polyline(&square(1e200), Path::new("big.csv")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "big.csv: the outline's coordinates reach 1e200, beyond the ±1e150 whose squares f64 \
         can hold; rescale it"
    );
    let err = parse_polyline(&square(1e-300), Path::new("tiny.csv")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "tiny.csv: the outline spans only 1e-300, below the 1e-150 whose squares f64 can \
         hold; rescale it"
    );
    let c = Collection::new();
    let path = c.add("d.csv", square(1e-300));
    assert_names(&c.fails(&[]), &path, &["spans only 1e-300"]);
}

/// A `.npy` header whose shape has a dimension that is not a number was read with that
/// dimension dropped; two CSV rows giving one point two images were read, the last winning.
#[test]
fn maps_files_that_say_two_things_are_refused() {
    use contourmaps::read_maps;
    let dir = tempfile::tempdir().unwrap();
    let names: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
    let npy = |shape: &str| {
        let mut header =
            format!("{{'descr': '<i4', 'fortran_order': False, 'shape': ({shape}), }}");
        while (10 + header.len() + 1) % 64 != 0 {
            header.push(' ');
        }
        header.push('\n');
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
        bytes.extend_from_slice(header.as_bytes());
        bytes.extend(std::iter::repeat_n(0u8, 4 * 27));
        bytes
    };
    let path = dir.path().join("m.npy");
    fs::write(&path, npy("3, x3, 3, 3")).unwrap();
    let err = read_maps(&path, &names, &[3, 3, 3])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains(
            "m.npy: not a usable .npy map array: the shape (3, x3, 3, 3) has a dimension \"x3\""
        ),
        "{err}"
    );
    // A one-dimensional tuple's trailing comma is Python's, not a dimension.
    fs::write(&path, npy("27,")).unwrap();
    let err = read_maps(&path, &names, &[3, 3, 3])
        .unwrap_err()
        .to_string();
    assert!(err.contains("shape [27], expected [3, 3, 3]"), "{err}");
    let path = dir.path().join("m.csv");
    let mut rows = String::from("source,target,point,image\n");
    for (s, t) in [("a", "b"), ("b", "a")] {
        for p in 0..3 {
            rows += &format!("{s},{t},{p},{p}\n");
        }
    }
    rows += "a,b,1,2\n";
    fs::write(&path, rows).unwrap();
    let err = read_maps(&path, &names, &[3, 3, 3])
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        format!(
            "{}:8: point 1 of map a → b already has the image 1 (line 3); a map gives each \
             point one image",
            path.display()
        )
    );
}

#[test]
fn non_finite_and_negative_numeric_options_are_refused() {
    let c = Collection::new();
    for (flag, value) in [
        ("--threshold", "nan"),
        ("--threshold", "inf"),
        ("--threshold", "-1"),
        ("--noise-tolerance", "nan"),
        ("--stall-tolerance", "nan"),
        ("--noise-floor", "nan"),
        ("--smoothing", "nan"),
        ("--step-penalty", "nan"),
    ] {
        let err = c.fails(&[&format!("{flag}={value}")]);
        assert!(err.contains(flag), "{flag} {value}: {err}");
    }
}

/// A file whose name is not UTF-8 cannot name a shape: it is a bad file, listed as skipped
/// with --skip-bad, not passed over in silence.
#[cfg(unix)]
#[test]
fn a_file_name_that_is_not_utf8_is_reported() {
    use std::os::unix::ffi::OsStrExt;
    let c = Collection::new();
    let name = std::ffi::OsStr::from_bytes(b"bad\xff.csv");
    fs::write(c.dir.path().join(name), "0,0\n1,0\n0,1\n").unwrap();
    let err = c.fails(&[]);
    assert!(
        err.contains("bad\u{fffd}.csv: the file name is not valid UTF-8"),
        "{err}"
    );
    let run = c.run(&["--skip-bad"]);
    assert!(run.success, "{}", run.stderr);
    assert!(run.stderr.contains("skipped"), "{}", run.stderr);
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(run.target.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["shapes"], 3);
    let skipped = summary["skipped"].to_string();
    assert!(skipped.contains("not valid UTF-8"), "{skipped}");
    // Other files are still ignored, whatever their names.
    fs::remove_file(c.dir.path().join(name)).unwrap();
    fs::write(
        c.dir
            .path()
            .join(std::ffi::OsStr::from_bytes(b"notes\xff.md")),
        "",
    )
    .unwrap();
    assert!(c.run(&[]).success);
}

/// The points and maps of a run, with `eval` and `improve` on them.
struct Exported {
    _tmp: tempfile::TempDir,
    run: PathBuf,
    out: PathBuf,
}

impl Exported {
    fn new() -> Exported {
        let c = Collection::new();
        let run = c.run(&[]);
        assert!(run.success, "{}", run.stderr);
        let tmp = tempfile::tempdir().unwrap();
        let kept = tmp.path().join("run");
        fs::rename(&run.target, &kept).unwrap();
        Exported {
            out: tmp.path().join("out"),
            run: kept,
            _tmp: tmp,
        }
    }

    fn command(&self, command: &str, truth: Option<&Path>, extra: &[&str]) -> (bool, String) {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_contourmaps"));
        cmd.arg(command)
            .arg("--points")
            .arg(self.run.join("points"))
            .arg("--maps")
            .arg(self.run.join("maps/final.csv"))
            .arg("--out")
            .arg(&self.out)
            .args(extra);
        if let Some(truth) = truth {
            cmd.arg("--truth").arg(truth);
        }
        let output = cmd.output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(!stderr.contains("panicked"), "{stderr}");
        if !output.status.success() {
            assert!(!self.out.exists(), "a failed {command} left its output");
        }
        (output.status.success(), stderr)
    }
}

#[test]
fn eval_truth_is_read_like_a_collection_folder() {
    let e = Exported::new();
    // A folder that does not exist is that, not "no NAME.labels.csv".
    let missing = e.run.join("no-such-folder");
    let (ok, err) = e.command("eval", Some(&missing), &[]);
    assert!(!ok);
    assert!(
        err.starts_with("error: cannot access") && err.contains("no-such-folder"),
        "{err}"
    );
    // An annotation without a shape is an error, as in `run`.
    let truth = e.run.join("truth");
    fs::create_dir(&truth).unwrap();
    fs::write(truth.join("a.landmarks.csv"), "name,x,y\ntip,3.2,0\n").unwrap();
    fs::write(truth.join("zz.landmarks.csv"), "name,x,y\ntip,3.2,0\n").unwrap();
    let (ok, err) = e.command("eval", Some(&truth), &[]);
    assert!(!ok);
    assert!(
        err.contains(
            "zz.landmarks.csv: annotation for \"zz\", but the points have no shape \"zz\""
        ),
        "{err}"
    );
    fs::remove_file(truth.join("zz.landmarks.csv")).unwrap();
    let (ok, err) = e.command("eval", Some(&truth), &[]);
    assert!(ok, "{err}");
}

/// Annotations beside the points (as a collection folder, or another tool's output, holds
/// them) are annotations, not outlines.
#[test]
fn points_folders_carry_their_annotations() {
    let e = Exported::new();
    let points = e.run.join("points");
    fs::write(points.join("a.landmarks.csv"), "name,x,y\ntip,3.2,0\n").unwrap();
    fs::write(points.join("b.labels.csv"), "x,y,label\n3.4,0,tip\n").unwrap();
    fs::write(points.join(".hidden.csv"), "not a shape").unwrap();
    let (ok, err) = e.command("improve", None, &["--no-render"]);
    assert!(ok, "{err}");
    fs::remove_dir_all(&e.out).unwrap();
    let (ok, err) = e.command("eval", Some(&points), &[]);
    assert!(ok, "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(e.out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["shapes"], 3);
}

/// A `--pair` naming no shape was reported only when pictures were drawn, so never with
/// --no-render; it is checked before any work now.
#[test]
fn an_unknown_pair_is_refused_before_any_work() {
    let c = Collection::new();
    let err = c.fails(&["--pair", "a,zz"]);
    assert_eq!(err.trim(), "error: invalid --pair: no shape named \"zz\"");
    let err = c.fails(&["--pair", "b,b"]);
    assert_eq!(
        err.trim(),
        "error: invalid --pair: \"b\" is both source and target"
    );
    let e = Exported::new();
    let (ok, err) = e.command("improve", None, &["--no-render", "--pair", "zz,a"]);
    assert!(!ok);
    assert_eq!(err.trim(), "error: invalid --pair: no shape named \"zz\"");
}

// Inputs found by fuzzing (fuzz/, `cargo +nightly fuzz run svg`), as regression tests.

/// fuzz/svg, out of memory: an arc whose end point is 10⁵⁷ away (the digits after a flag
/// run together into one number) made usvg split it into billions of Béziers.
#[test]
fn fuzz_svg_arc_with_a_huge_radius_is_rejected() {
    let artifact = r#"<svg xmlidth="24" height="24" viewBox="0 0 24 24" fall="none" stroke="currentColor" stroke-width="!" strononzerocap="round" stroke-linejoin="round"><path stroke="none" d="M0 0h24v24H0z" fill="none"/><path d="M3 12a9 9 0 1 0 18 0a9 9 0 1 0 -18 0111111111111111111111111111111111111111111111111111111111matrix(11111111111111111111111111111111111111111111111111111111111111"/><path d="M75 16.5l2 -3l2 3m-2 -3v-23l -1m-6 0l3 0" stroke-dasharray="2 1" stroke-miterlimit="1"/><polyline points="1,1 5,5 1,9" troke-linejoin="miter"/><line x1="0" y1="0" x2="24" y2="0" strroke-linecap="square"/></svg>"#;
    let err = contour_from_svg(
        artifact.as_bytes(),
        Path::new("oom.svg"),
        &SvgOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.starts_with("oom.svg: the number 1.1111") && err.contains("beyond ±1e9"),
        "{err}"
    );
    for svg in [
        format!(r#"<svg {NS}><path d="M0 0 A1e300 1e300 0 0 1 1 0 Z"/></svg>"#),
        format!(r#"<svg {NS}><circle r="3e38"/></svg>"#),
        format!(r#"<svg {NS}><rect width="10" height="10" rx="-1e20"/></svg>"#),
    ] {
        let err = contour_from_svg(svg.as_bytes(), Path::new("big.svg"), &SvgOptions::default())
            .unwrap_err()
            .to_string();
        assert!(err.contains("beyond ±1e9"), "{err}");
    }
}

/// Found by probing after fuzzing: roxmltree parses nested elements by recursion, so 5000
/// nested groups overflowed the (2 MiB) test thread's stack, an abort rather than an error.
#[test]
fn deep_nesting_and_long_use_chains_are_errors() {
    let n = 5000;
    let deep = format!(
        r#"<svg {NS}>{}<rect width="1" height="1"/>{}</svg>"#,
        "<g>".repeat(n),
        "</g>".repeat(n)
    );
    let err = contour_from_svg(
        deep.as_bytes(),
        Path::new("deep.svg"),
        &SvgOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        err,
        "deep.svg: the SVG's elements are nested more than 1024 deep"
    );
    // A chain of 2000 <use> each of the one before: usvg's own depth limit.
    let mut defs = String::from(r#"<rect id="u0" width="1" height="1"/>"#);
    for k in 1..2000 {
        defs += &format!(r##"<use id="u{k}" href="#u{}" x="1"/>"##, k - 1);
    }
    let chain = format!(r##"<svg {NS}><defs>{defs}</defs><use href="#u1999"/></svg>"##);
    let err = contour_from_svg(
        chain.as_bytes(),
        Path::new("chain.svg"),
        &SvgOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.starts_with("chain.svg: not a readable SVG file"),
        "{err}"
    );
}

/// The self-intersection check rejects no real outline: all 1300 MPEG-7 polylines beside the
/// project (simple rings, as their README says) still read.
#[test]
fn crossing_check_accepts_every_mpeg7_outline() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/mpeg7");
    let Ok(classes) = fs::read_dir(&root) else {
        eprintln!("skipped: no {}", root.display());
        return;
    };
    let mut read = 0;
    for class in classes.flatten().filter(|e| e.path().is_dir()) {
        for file in fs::read_dir(class.path()).unwrap().flatten() {
            let text = fs::read_to_string(file.path()).unwrap();
            parse_polyline(&text, &file.path()).unwrap_or_else(|e| panic!("{e}"));
            read += 1;
        }
    }
    assert_eq!(read, 1300);
}

/// fuzz/svg, slow (0.6 s, where tiny-skia allows a hundred times more dashes): a
/// 31100-unit stroke dashed every 3 units made ten thousand dashes to unite.
#[test]
fn fuzz_svg_many_dashes_are_drawn_solid() {
    let svg = format!(
        r#"<svg {NS} viewBox="0 0 24 24"><path d="M10 16.5l2 31100" fill="none" stroke="black" stroke-width="2" stroke-dasharray="2 1"/></svg>"#
    );
    let c = contour_from_svg(
        svg.as_bytes(),
        Path::new("dash.svg"),
        &SvgOptions::default(),
    )
    .unwrap();
    // One solid stroke 2 wide and about 31100 long, not a 2 x 2 dash.
    assert!(c.signed_area() > 60_000.0, "{}", c.signed_area());
    // A few dashes are still dashes.
    let svg = format!(
        r#"<svg {NS} viewBox="0 0 24 24"><path d="M0 10 H30" fill="none" stroke="black" stroke-width="2" stroke-dasharray="2 1"/></svg>"#
    );
    let c = contour_from_svg(
        svg.as_bytes(),
        Path::new("dash.svg"),
        &SvgOptions::default(),
    )
    .unwrap();
    assert!((c.signed_area() - 4.0).abs() < 1e-3, "{}", c.signed_area());
}

/// fuzz/polyline, an accepted outline that crosses itself: all its points lie within 10⁻¹²
/// of one line (relative to its length, 2.7·10¹²), so the crossing check was skipped as for
/// a straight line, while its area (spikes 2 wide and 2.7·10¹² long) passed the zero-area
/// check; an edge repeated twice went through.
#[test]
fn fuzz_polyline_thin_spikes_are_checked_for_crossings() {
    let text =
        "0,9\n2,2666666666665\n2,0\n0,2\n2,2666666666665\n2,0\n\n\n0,2\n2,2666666666665\n2,2\n";
    let err = parse_polyline(text, Path::new("spikes.csv")).unwrap_err();
    assert!(
        err.to_string()
            .contains("spikes.csv:3: the outline crosses itself"),
        "{err}"
    );
    // Points on one line are still a zero-area outline, not a crossing; one or two points
    // are too few.
    let err = parse_polyline("0,0\n1,1\n3,3\n2,2\n", Path::new("line.csv")).unwrap_err();
    assert!(err.to_string().contains("zero area"), "{err}");
    for few in ["x,y\n", "0,0\n", "0,0\n1,1\n", "1,1\n1,1\n"] {
        let err = parse_polyline(few, Path::new("few.csv")).unwrap_err();
        assert!(err.to_string().contains("distinct point(s)"), "{err}");
    }
}

/// fuzz/image, slow (4 s a read, a timeout in the fuzzer, which reads twice): a truncated
/// 723-byte JPEG that claims 65517 × 246 pixels, which the decoder fills in. Reading costs
/// time per pixel, so an image may claim only so many pixels per byte of its file.
#[test]
fn fuzz_image_a_tiny_jpeg_of_sixteen_megapixels_is_refused() {
    let hex: String = [
        "ffd8ffe000104a46494600010200000100010000ffc000110800f6ffed03011100021101031101ffdb00430008060607",
        "0605080707070909080a0c140d0c0b0b0c1912130f141d1a1f1e1d1c20242e1c1a2720222c231c1c2837292c30313434",
        "341f27393d38323c2e333432ffdb0043010909090c0b0c180d0d1831211c32323221323232c6cdcdcdcdcdcdcd323232",
        "323232323232323232323232323232323232323232323232323232323232323232ffc4001f0000010501010101010100",
        "000000000000000102070a0904050803060bffc400b5100002010303020403050504040000017d01f5fc000411051221",
        "31410613516107227114328191a1082342b1c11552d1f02433627282090a161718191a25262728292a3435363738393a",
        "434445464748494a535455565758595a636465666768696a737475767778797a838460868788898a9293949596979899",
        "9aa2a3a4a5a6a7a8a9aab2b3b4b5b6b7b8b9bac2c3c4c5c6c7c8c9cad2d3d4d5d6d7d8d9dae1e2e3e4e5e6e7e8e9eaf1",
        "f2f3f4f5f6f7f8f9faffc4001f0100030101010101010101010000000000000102030405060708090a0bffc400b51100",
        "020102040403040705040400010277000102031104052131061241510761711322328108144291a1b1c109233352f015",
        "6272d10a162434e125f11718191a262728292a35363738393a434445464748494a535455565758595a63646566676869",
        "6a737475767778797a82838485868788898a92939495969798999aa2a3a4a5a6a7a8a9aab2b3b4b5b6b7b8b9bac2c3c4",
        "c5c6c7c8c9cad2d3d4d5d6d7d8d9dae2e3e4e5e6e7e8e9eaf2f3f4f5f6f7f8f9faffda000c03010002110311003f007f",
        "8e7e2febfe08f1aeade1fd32db4a6b1b3f29a05b98a56601a38d8a02ae060166201c00381d00a000000100010000ff5d",
        "2354b85459ef6ca1b8916304286740c40c927193eb401a94019da271a7320fba971711a0ecaab338551e8000001d80a0",
        "323232",
    ]
    .concat();
    let jpeg: Vec<u8> = (0..hex.len())
        .step_by(2)
        .map(|k| u8::from_str_radix(&hex[k..k + 2], 16).unwrap())
        .collect();
    assert_eq!(jpeg.len(), 723);
    let err = contourmaps::io::contour_from_image(&jpeg, Path::new("t.jpg"), false)
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "t.jpg: the image claims 65517 x 246 pixels from only 723 bytes, more than the 2048 \
         pixels per byte that any real image of its format compresses to; is it truncated?"
    );
    // A real silhouette compresses far less: a 3000 × 3000 PNG with one disc reads.
    let disc = grey_png(3000, 3000, |x, y| {
        let (dx, dy) = (f64::from(x) - 1500.0, f64::from(y) - 1500.0);
        if dx.hypot(dy) < 1000.0 {
            0
        } else {
            255
        }
    });
    assert!(disc.len() as u64 * 16_384 > 9_000_000, "{}", disc.len());
}
