//! Ground-truth annotation files: `NAME.labels.csv` (`x,y,label`) and `NAME.landmarks.csv`
//! (`name,x,y`), in the outline's own coordinates.

use super::text::{coordinate, is_numeric, read_text, rows};
use crate::{Contour, Error, Result};
use nalgebra::Point2;
use std::path::Path;

/// Annotated points farther than this fraction of the outline's bounding-box diagonal from
/// the outline are rejected: they almost certainly belong to another shape or frame.
pub const MAX_ANNOTATION_DISTANCE: f64 = 0.05;

/// Reads `x,y,label` rows (header optional). Each point must lie near `outline`; an empty
/// `outline` checks nothing (for annotations read alone).
///
/// # Errors
/// [`Error::Input`] naming the file and line for unknown header columns, a missing column,
/// a bad coordinate, or a point far from `outline`; naming the file when it has no rows.
pub fn read_labels(path: &Path, outline: &Contour) -> Result<Vec<(Point2<f64>, String)>> {
    parse_labels(&read_text(path)?, path, outline)
}

/// Parses `x,y,label` text as [`read_labels`] does; `path` only names the source in errors.
///
/// # Errors
/// As [`read_labels`].
///
/// # Examples
///
/// ```
/// use contourmaps::{io::parse_labels, Contour};
/// let square = Contour::from_xy(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]);
/// let labels = parse_labels("x,y,label\n0,0,corner\n5,10,top\n", "a.labels.csv".as_ref(), &square).unwrap();
/// assert_eq!(labels[1].1, "top");
/// let far = parse_labels("50,50,away\n", "a.labels.csv".as_ref(), &square).unwrap_err();
/// assert!(far.to_string().starts_with("a.labels.csv:1: point (50, 50) lies"));
/// ```
pub fn parse_labels(
    text: &str,
    path: &Path,
    outline: &Contour,
) -> Result<Vec<(Point2<f64>, String)>> {
    let rows = table(text, path, &["x", "y", "label"], [0, 1])?;
    rows.into_iter()
        .map(|(line, f)| {
            let p = Point2::new(coordinate(path, line, f[0])?, coordinate(path, line, f[1])?);
            near_outline(path, line, p, outline)?;
            Ok((p, f[2].to_string()))
        })
        .collect()
}

/// Reads `name,x,y` rows (header optional); a landmark named twice is an error.
///
/// # Errors
/// As [`read_labels`].
pub fn read_landmarks(path: &Path, outline: &Contour) -> Result<Vec<(String, Point2<f64>)>> {
    parse_landmarks(&read_text(path)?, path, outline)
}

/// Parses `name,x,y` text as [`read_landmarks`] does; `path` only names the source in errors.
///
/// # Errors
/// As [`read_labels`].
pub fn parse_landmarks(
    text: &str,
    path: &Path,
    outline: &Contour,
) -> Result<Vec<(String, Point2<f64>)>> {
    let rows = table(text, path, &["name", "x", "y"], [1, 2])?;
    let mut out: Vec<(String, Point2<f64>)> = Vec::new();
    for (line, f) in rows {
        let p = Point2::new(coordinate(path, line, f[1])?, coordinate(path, line, f[2])?);
        near_outline(path, line, p, outline)?;
        if out.iter().any(|(name, _)| name == f[0]) {
            return Err(Error::input_at(
                path,
                line,
                format!("landmark {:?} is named twice", f[0]),
            ));
        }
        out.push((f[0].to_string(), p));
    }
    Ok(out)
}

/// The data rows of a three-column table whose optional header must be `columns`. A first
/// row is a header when it names one of `columns` or its `coordinates` fields are not
/// numbers.
fn table<'a>(
    text: &'a str,
    path: &Path,
    columns: &[&str],
    coordinates: [usize; 2],
) -> Result<Vec<(usize, Vec<&'a str>)>> {
    let mut out = Vec::new();
    for (k, row) in rows(text).into_iter().enumerate() {
        let lowered: Vec<String> = row.fields.iter().map(|f| f.to_lowercase()).collect();
        let numbers: Vec<&str> = coordinates
            .iter()
            .filter_map(|&c| row.fields.get(c).copied())
            .collect();
        let is_header = k == 0
            && (lowered.iter().any(|f| columns.contains(&f.as_str()))
                || (row.fields.len() == columns.len() && !is_numeric(&numbers)));
        if is_header {
            if lowered != columns {
                return Err(Error::input_at(
                    path,
                    row.line,
                    format!(
                        "unknown columns {:?}: expected {}",
                        row.fields.join(","),
                        columns.join(",")
                    ),
                ));
            }
            continue;
        }
        if row.fields.len() != columns.len() {
            return Err(Error::input_at(
                path,
                row.line,
                format!(
                    "expected {} columns {}, found {}",
                    columns.len(),
                    columns.join(","),
                    row.fields.len()
                ),
            ));
        }
        out.push((row.line, row.fields));
    }
    if out.is_empty() {
        return Err(Error::input(path, "no annotation rows"));
    }
    Ok(out)
}

fn near_outline(path: &Path, line: usize, p: Point2<f64>, outline: &Contour) -> Result<()> {
    if outline.is_empty() {
        return Ok(());
    }
    let distance = outline.distance_to(p);
    let limit = MAX_ANNOTATION_DISTANCE * outline.diameter();
    if distance > limit {
        return Err(Error::input_at(
            path,
            line,
            format!(
                "point ({}, {}) lies {distance:.3} from the outline, more than {:.0}% of its size ({limit:.3}); is it in the outline's coordinates?",
                p.x,
                p.y,
                100.0 * MAX_ANNOTATION_DISTANCE
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Contour {
        Contour::from_xy(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)])
    }

    fn write(name: &str, text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        (dir, path)
    }

    #[test]
    fn labels_and_landmarks_parse() {
        let (_d, p) = write("a.labels.csv", "x,y,label\n0,0,body\n10,5,wing\n");
        let l = read_labels(&p, &square()).unwrap();
        assert_eq!(l[1], (Point2::new(10.0, 5.0), "wing".to_string()));
        let (_d, p) = write("a.landmarks.csv", "nose 5 0\ntail,5,10\n");
        let m = read_landmarks(&p, &square()).unwrap();
        assert_eq!(m[1].0, "tail");
    }

    #[test]
    fn far_points_and_unknown_columns_are_rejected() {
        let (_d, p) = write("a.labels.csv", "x,y,label\n0,0,body\n50,50,wing\n");
        let e = read_labels(&p, &square()).unwrap_err().to_string();
        assert!(
            e.contains("a.labels.csv:3") && e.contains("from the outline"),
            "{e}"
        );
        let (_d, p) = write("a.landmarks.csv", "label,x,y\nnose,0,0\n");
        let e = read_landmarks(&p, &square()).unwrap_err().to_string();
        assert!(e.contains(":1") && e.contains("unknown columns"), "{e}");
        let e = parse_labels("u,v,w\n0,0,a\n", Path::new("b.labels.csv"), &square())
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("b.labels.csv:1: unknown columns \"u,v,w\""),
            "{e}"
        );
        // Read alone (an empty outline), a far point is kept.
        let alone = parse_labels(
            "50,50,away\n",
            Path::new("b.labels.csv"),
            &Contour::new(vec![]),
        );
        assert_eq!(alone.unwrap()[0].1, "away");
        let e = parse_landmarks("", Path::new("b.landmarks.csv"), &square()).unwrap_err();
        assert_eq!(e.to_string(), "b.landmarks.csv: no annotation rows");
    }
}
