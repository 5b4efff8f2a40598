//! TPS files (Rohlf's tpsDig format), the exchange format of landmark morphometrics: read as a
//! collection's input, one shape per specimen, and written as a run's corresponded
//! semilandmarks (`semilandmarks.tps`).
//!
//! A TPS file is a list of specimens, each a block of lines that begins with `LM=n` and the n
//! landmarks' coordinates, one `x y` pair per line, followed by optional curves (`CURVES=c`,
//! then c times `POINTS=p` and p coordinate lines; tpsDig writes `OUTLINES=` the same way for
//! closed outlines) and `KEY=value` lines: `IMAGE=` (the picture digitized), `ID=`, `SCALE=`
//! (units per coordinate unit), `COMMENT=`, and others such as `VARIABLES=`, kept unread.
//! [`parse_tps`] returns the numbers exactly as written; what a collection makes of them is
//! [`tps_shapes`]'s business.

use super::text::read_text;
use crate::{Contour, Error, InputShape, Result};
use nalgebra::Point2;
use std::fmt::Write;
use std::path::Path;

/// One specimen of a TPS file, its numbers as written.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TpsSpecimen {
    /// The `LM=` landmarks, in order.
    pub landmarks: Vec<Point2<f64>>,
    /// The `CURVES=` (or `OUTLINES=`) curves, each its `POINTS=`, in order.
    pub curves: Vec<Vec<Point2<f64>>>,
    /// `IMAGE=`: the file name of the picture digitized.
    pub image: Option<String>,
    /// `ID=`.
    pub id: Option<String>,
    /// `SCALE=`: the length of one coordinate unit (e.g. mm per pixel).
    pub scale: Option<f64>,
    /// `COMMENT=`.
    pub comment: Option<String>,
    /// The 1-based line of the block's `LM=` (0 for a specimen made in memory).
    pub line: usize,
}

/// Reads a TPS file.
///
/// # Errors
/// As [`parse_tps`], and [`Error::Io`] when the file cannot be read.
pub fn read_tps(path: &Path) -> Result<Vec<TpsSpecimen>> {
    parse_tps(&read_text(path)?, path)
}

/// A `KEY=value` line's key (upper case) and value, trimmed.
fn key_value(line: &str) -> Option<(String, &str)> {
    let (key, value) = line.split_once('=')?;
    let key = key.trim();
    (!key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .then(|| (key.to_ascii_uppercase(), value.trim()))
}

/// Parses TPS text (see the module docs); `path` only names the source in errors. Blank lines
/// are skipped, keys are read in any case, coordinates may be separated by spaces, tabs or
/// commas.
///
/// # Errors
/// [`Error::Input`] naming the file and line for a block that does not begin with `LM=`, a
/// count that is not a whole number, fewer coordinate lines than a count announces, a
/// coordinate line without two finite numbers, 3D landmarks (`LM3=`), a `CURVES=` curve
/// without its `POINTS=`, or a `SCALE=` that is not a positive number; naming the file for a
/// file without any specimen.
///
/// # Examples
/// ```
/// use contourmaps::parse_tps;
/// let text = "LM=2\n1 2\n3 4\nCURVES=1\nPOINTS=3\n0 0\n1 0\n0 1\nIMAGE=a.jpg\nID=7\nSCALE=0.5\n";
/// let specimens = parse_tps(text, "a.tps".as_ref()).unwrap();
/// assert_eq!(specimens[0].landmarks[1].y, 4.0);
/// assert_eq!(specimens[0].curves[0].len(), 3);
/// assert_eq!((specimens[0].id.as_deref(), specimens[0].scale), (Some("7"), Some(0.5)));
/// ```
pub fn parse_tps(text: &str, path: &Path) -> Result<Vec<TpsSpecimen>> {
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim().trim_start_matches('\u{feff}')))
        .filter(|(_, l)| !l.is_empty())
        .collect();
    let mut at = 0;
    let mut specimens: Vec<TpsSpecimen> = Vec::new();
    let count = |line: usize, key: &str, value: &str| -> Result<usize> {
        value.parse::<usize>().map_err(|_| {
            Error::input_at(
                path,
                line,
                format!("{key}={value}: expected a whole number of points"),
            )
        })
    };
    let points = |at: &mut usize, n: usize, what: &str, from: usize| -> Result<Vec<Point2<f64>>> {
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let Some(&(line, content)) = lines.get(*at) else {
                return Err(Error::input_at(
                    path,
                    from,
                    format!("{what} announces {n} points, the file ends after {k}"),
                ));
            };
            let fields: Vec<&str> = content
                .split([' ', '\t', ','])
                .filter(|f| !f.is_empty())
                .collect();
            let numbers: Vec<f64> = fields
                .iter()
                .filter_map(|f| f.parse::<f64>().ok().filter(|v| v.is_finite()))
                .collect();
            if fields.len() != 2 || numbers.len() != 2 {
                let problem = if key_value(content).is_some() {
                    format!("{what} announces {n} points, found {k} before {content:?}")
                } else {
                    format!("expected two numbers `x y`, found {content:?}")
                };
                return Err(Error::input_at(path, line, problem));
            }
            out.push(Point2::new(numbers[0], numbers[1]));
            *at += 1;
        }
        Ok(out)
    };
    while at < lines.len() {
        let (line, content) = lines[at];
        let Some((key, value)) = key_value(content) else {
            return Err(Error::input_at(
                path,
                line,
                format!("expected a `KEY=value` line such as LM=, found {content:?}"),
            ));
        };
        at += 1;
        match key.as_str() {
            "LM" => {
                let n = count(line, "LM", value)?;
                let landmarks = points(&mut at, n, "LM=", line)?;
                specimens.push(TpsSpecimen {
                    landmarks,
                    line,
                    ..TpsSpecimen::default()
                });
            }
            "LM3" => {
                return Err(Error::input_at(
                    path,
                    line,
                    "LM3= holds 3D landmarks; contourmaps reads 2D outlines",
                ))
            }
            _ if specimens.is_empty() => {
                return Err(Error::input_at(
                    path,
                    line,
                    format!("{key}= before the first LM=: every specimen begins with LM="),
                ))
            }
            "CURVES" | "OUTLINES" => {
                let c = count(line, &key, value)?;
                for _ in 0..c {
                    let Some(&(pline, pcontent)) = lines.get(at) else {
                        return Err(Error::input_at(
                            path,
                            line,
                            format!("{key}={c}: the file ends before the curve's POINTS="),
                        ));
                    };
                    let p = match key_value(pcontent) {
                        Some((k, v)) if k == "POINTS" => count(pline, "POINTS", v)?,
                        _ => {
                            return Err(Error::input_at(
                                path,
                                pline,
                                format!(
                                    "expected POINTS= for a curve of {key}={c}, found {pcontent:?}"
                                ),
                            ))
                        }
                    };
                    at += 1;
                    let curve = points(&mut at, p, "POINTS=", pline)?;
                    specimens.last_mut().expect("a specimen").curves.push(curve);
                }
            }
            "POINTS" => {
                // A curve outside CURVES= (some tools write OUTLINES=1 once per file).
                let p = count(line, "POINTS", value)?;
                let curve = points(&mut at, p, "POINTS=", line)?;
                specimens.last_mut().expect("a specimen").curves.push(curve);
            }
            "IMAGE" => specimens.last_mut().expect("a specimen").image = Some(value.to_string()),
            "ID" => specimens.last_mut().expect("a specimen").id = Some(value.to_string()),
            "COMMENT" => {
                specimens.last_mut().expect("a specimen").comment = Some(value.to_string())
            }
            "SCALE" => {
                let scale = value
                    .parse::<f64>()
                    .ok()
                    .filter(|s| s.is_finite() && *s > 0.0);
                let Some(scale) = scale else {
                    return Err(Error::input_at(
                        path,
                        line,
                        format!("SCALE={value}: expected a positive number"),
                    ));
                };
                specimens.last_mut().expect("a specimen").scale = Some(scale);
            }
            _ => {}
        }
    }
    if specimens.is_empty() {
        return Err(Error::input(
            path,
            "no specimen: a TPS file begins with LM=",
        ));
    }
    Ok(specimens)
}

/// A number as TPS files write it: the shortest decimal that reads back to the same `f64`.
fn number(value: f64) -> String {
    // -0 reads back as 0 and would only puzzle a reader.
    if value == 0.0 {
        "0".to_string()
    } else {
        value.to_string()
    }
}

/// `specimens` as TPS text, each block `LM=`, its landmarks, `CURVES=` with each curve's
/// `POINTS=` (when it has curves), then `IMAGE=`, `ID=`, `COMMENT=`, `SCALE=` where set, the
/// numbers as given: [`parse_tps`] reads it back to the same values.
///
/// # Examples
/// ```
/// use contourmaps::{write_tps, TpsSpecimen};
/// use nalgebra::Point2;
/// let specimen = TpsSpecimen {
///     landmarks: vec![Point2::new(1.5, -2.0)],
///     id: Some("a".into()),
///     ..TpsSpecimen::default()
/// };
/// assert_eq!(write_tps(&[specimen]), "LM=1\n1.5 -2\nID=a\n");
/// ```
pub fn write_tps(specimens: &[TpsSpecimen]) -> String {
    let mut out = String::new();
    let push = |out: &mut String, points: &[Point2<f64>]| {
        for p in points {
            let _ = writeln!(out, "{} {}", number(p.x), number(p.y));
        }
    };
    for s in specimens {
        let _ = writeln!(out, "LM={}", s.landmarks.len());
        push(&mut out, &s.landmarks);
        if !s.curves.is_empty() {
            let _ = writeln!(out, "CURVES={}", s.curves.len());
            for curve in &s.curves {
                let _ = writeln!(out, "POINTS={}", curve.len());
                push(&mut out, curve);
            }
        }
        for (key, value) in [("IMAGE", &s.image), ("ID", &s.id), ("COMMENT", &s.comment)] {
            if let Some(value) = value {
                let _ = writeln!(out, "{key}={}", value.replace(['\n', '\r'], " "));
            }
        }
        if let Some(scale) = s.scale {
            let _ = writeln!(out, "SCALE={}", number(scale));
        }
    }
    out
}

/// A name usable as a file stem: letters, digits, `.`, `_` and `-` kept, anything else `_`, no
/// leading dot.
fn stem_safe(text: &str) -> String {
    let mut name: String = text
        .trim()
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if name.starts_with('.') {
        name.replace_range(..1, "_");
    }
    name
}

/// The name of specimen `k` (0-based) of a TPS file with stem `stem`: its `ID=`, else its
/// `IMAGE=` without the extension, else `STEM-K` (K from 1), characters unsafe in file names
/// replaced by `_`.
pub fn tps_name(specimen: &TpsSpecimen, stem: &str, k: usize) -> String {
    let from = |text: &str| Some(stem_safe(text)).filter(|n| !n.is_empty());
    specimen
        .id
        .as_deref()
        .and_then(from)
        .or_else(|| {
            specimen.image.as_deref().and_then(|image| {
                let base = image.rsplit(['/', '\\']).next().unwrap_or(image);
                let base = base.rsplit_once('.').map_or(base, |(b, _)| b);
                from(base)
            })
        })
        .unwrap_or_else(|| format!("{}-{}", stem_safe(stem), k + 1))
}

/// The shapes of a TPS file as a collection reads them (from [`read_tps`]): one per specimen,
/// named by [`tps_name`], its outline its one `CURVES=` or `OUTLINES=` curve, its landmarks the
/// `LM=` points named `lm1`, `lm2`, … that lie on the outline (within
/// [`super::MAX_ANNOTATION_DISTANCE`] of its size; landmarks inside the outline have no place on
/// it and are left out). Coordinates are multiplied by the specimen's `SCALE=` when it has one
/// (as geomorph's `readland.tps` does) and y is negated: tpsDig's y axis points up, and
/// contourmaps', as in SVG and images, down. So pictures show specimens the right way up, and
/// `semilandmarks.tps`, written with the same conventions, reads back to the same numbers.
///
/// # Errors
/// [`Error::Input`] naming the file and the specimen's line for a specimen without exactly one
/// curve, or whose curve fails [`super::validate_outline`] or crosses itself.
pub fn tps_shapes(specimens: &[TpsSpecimen], path: &Path) -> Result<Vec<InputShape>> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    specimens
        .iter()
        .enumerate()
        .map(|(k, specimen)| {
            let name = tps_name(specimen, &stem, k);
            let fail = |problem: String| Error::input_at(path, specimen.line, problem);
            let curve = match specimen.curves.as_slice() {
                [curve] => curve,
                [] => {
                    return Err(fail(format!(
                        "specimen {name} has no outline: contourmaps needs one closed curve per \
                         specimen (CURVES=1 or OUTLINES=1 with its POINTS=), and this one has \
                         only its {} LM= landmarks",
                        specimen.landmarks.len()
                    )))
                }
                many => {
                    return Err(fail(format!(
                        "specimen {name} has {} curves; contourmaps reads a specimen's outline \
                         from a single closed curve (CURVES=1 or OUTLINES=1)",
                        many.len()
                    )))
                }
            };
            let scale = specimen.scale.unwrap_or(1.0);
            let to_plane = |p: &Point2<f64>| Point2::new(scale * p.x, -scale * p.y);
            let contour = Contour::new(curve.iter().map(to_plane).collect());
            let contour = contour.dedup(1e-12 * contour.diameter().max(f64::MIN_POSITIVE));
            let contour = super::validate_outline(contour, path)
                .map_err(|e| fail(format!("specimen {name}: {}", problem_of(&e))))?;
            if !contour.is_simple() {
                return Err(fail(format!("specimen {name}: the outline crosses itself")));
            }
            let limit = super::MAX_ANNOTATION_DISTANCE * contour.diameter();
            let landmarks: Vec<(String, Point2<f64>)> = specimen
                .landmarks
                .iter()
                .enumerate()
                .map(|(k, p)| (format!("lm{}", k + 1), to_plane(p)))
                .filter(|(_, p)| contour.distance_to(*p) <= limit)
                .collect();
            let mut shape = InputShape::new(name, contour);
            shape.path = path.to_path_buf();
            shape.landmarks = (!landmarks.is_empty()).then_some(landmarks);
            Ok(shape)
        })
        .collect()
}

/// An input error's problem alone (without its file, which the caller names).
fn problem_of(error: &Error) -> String {
    match error {
        Error::Input { problem, .. } => problem.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_curves_and_keys() {
        let text = "lm=1\r\n\r\n5\t6\r\nOUTLINES=1\r\nPOINTS=3\r\n0 0\r\n4 0\r\n0 3\r\nVARIABLES=a=1\r\nid= x y \r\nLM=0\r\nIMAGE=dir/b.JPG\r\n";
        let s = parse_tps(text, Path::new("t.tps")).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].landmarks, vec![Point2::new(5.0, 6.0)]);
        assert_eq!(
            s[0].curves,
            vec![vec![
                Point2::new(0.0, 0.0),
                Point2::new(4.0, 0.0),
                Point2::new(0.0, 3.0)
            ]]
        );
        assert_eq!((s[0].id.as_deref(), s[0].line), (Some("x y"), 1));
        assert_eq!((s[1].image.as_deref(), s[1].line), (Some("dir/b.JPG"), 11));
        assert_eq!(tps_name(&s[0], "t", 0), "x_y");
        assert_eq!(tps_name(&s[1], "t", 1), "b");
        assert_eq!(tps_name(&TpsSpecimen::default(), "my file", 2), "my_file-3");
    }

    #[test]
    fn bad_blocks_name_the_line() {
        let e = |text: &str| parse_tps(text, Path::new("t.tps")).unwrap_err().to_string();
        assert_eq!(
            e("LM=2\n1 2\nID=a\n"),
            "t.tps:3: LM= announces 2 points, found 1 before \"ID=a\""
        );
        assert_eq!(
            e("LM=2\n1 2\n"),
            "t.tps:1: LM= announces 2 points, the file ends after 1"
        );
        assert_eq!(
            e("LM=1\n1 x\n"),
            "t.tps:2: expected two numbers `x y`, found \"1 x\""
        );
        assert_eq!(
            e("ID=3\nLM=0\n"),
            "t.tps:1: ID= before the first LM=: every specimen begins with LM="
        );
        assert_eq!(
            e("LM=one\n"),
            "t.tps:1: LM=one: expected a whole number of points"
        );
        assert_eq!(
            e("LM=0\nCURVES=1\n1 2\n"),
            "t.tps:3: expected POINTS= for a curve of CURVES=1, found \"1 2\""
        );
        assert_eq!(
            e("LM=0\nSCALE=0\n"),
            "t.tps:2: SCALE=0: expected a positive number"
        );
        assert_eq!(
            e("LM3=1\n1 2 3\n"),
            "t.tps:1: LM3= holds 3D landmarks; contourmaps reads 2D outlines"
        );
        assert_eq!(e("\n\n"), "t.tps: no specimen: a TPS file begins with LM=");
    }

    #[test]
    fn writing_and_reading_give_the_same_numbers() {
        let specimen = TpsSpecimen {
            landmarks: vec![Point2::new(0.1 + 0.2, -1e-7), Point2::new(12345.678, 0.0)],
            curves: vec![vec![Point2::new(1.0, 2.0), Point2::new(3.0, 4.5)]],
            image: Some("x.jpg".into()),
            id: Some("s1".into()),
            scale: Some(0.0125),
            comment: Some("two\nlines".into()),
            line: 1,
        };
        let text = write_tps(std::slice::from_ref(&specimen));
        assert!(
            text.starts_with(
                "LM=2\n0.30000000000000004 -0.0000001\n12345.678 0\nCURVES=1\nPOINTS=2\n"
            ),
            "{text}"
        );
        let back = parse_tps(&text, Path::new("w.tps")).unwrap();
        assert_eq!(back[0].comment.as_deref(), Some("two lines"));
        assert_eq!(
            TpsSpecimen {
                comment: specimen.comment.clone(),
                ..back[0].clone()
            },
            specimen
        );
    }

    #[test]
    fn shapes_need_one_curve_and_keep_landmarks_on_it() {
        let text = "LM=2\n0 0\n5 5\nCURVES=1\nPOINTS=4\n0 0\n10 0\n10 10\n0 10\nID=sq\nSCALE=2\nLM=1\n0 0\n";
        let specimens = parse_tps(text, Path::new("t.tps")).unwrap();
        let e = tps_shapes(&specimens, Path::new("t.tps"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("t.tps:12: specimen t-2 has no outline"),
            "{e}"
        );
        let shapes = tps_shapes(&specimens[..1], Path::new("t.tps")).unwrap();
        let square = &shapes[0];
        assert_eq!(square.name, "sq");
        // Scaled by 2, y negated; the landmark at the centre is not on the outline.
        assert_eq!(square.contour.points()[2], Point2::new(20.0, -20.0));
        assert_eq!(
            square.landmarks,
            Some(vec![("lm1".to_string(), Point2::new(0.0, 0.0))])
        );
    }
}
