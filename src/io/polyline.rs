//! Polyline outlines: `x,y` per row (`.csv`, `.txt`), closed implicitly.

use super::text::{coordinate, is_numeric, read_text, rows};
use crate::{Contour, Error, Result};
use nalgebra::Point2;
use std::path::Path;

/// Reads a polyline file: one `x,y` pair per row, comma, semicolon, tab or space separated, an
/// optional header row (`x,y`), `#` comments. Repeated consecutive vertices and a closing
/// vertex equal to the first are dropped.
///
/// # Errors
/// [`Error::Input`] naming the file and line for a non-numeric or non-finite coordinate or a
/// row without two columns, naming the file for an empty file, the checks of
/// [`super::validate_outline`], and naming both edges (their vertices' lines and
/// coordinates) when the outline crosses or touches itself.
pub fn read_polyline(path: &Path) -> Result<Contour> {
    let text = read_text(path)?;
    parse_polyline(&text, path)
}

/// Parses polyline text; `path` only names the source in errors.
///
/// # Errors
/// As [`read_polyline`].
///
/// # Complexity
/// O(n log n) for n rows, in practice (see [`crate::Contour::is_simple`]).
///
/// # Examples
///
/// ```
/// use contourmaps::io::parse_polyline;
/// let square = parse_polyline("x,y\n0,0\n1,0\n1,1\n0,1\n0,0\n", "sq.csv".as_ref()).unwrap();
/// assert_eq!(square.len(), 4);
/// let bowtie = parse_polyline("0,0\n2,2\n2,0\n0,2\n", "bow.csv".as_ref()).unwrap_err();
/// assert_eq!(
///     bowtie.to_string(),
///     "bow.csv:1: the outline crosses itself: the edge from vertex 1 (0, 0) to vertex 2 (2, 2) \
///      on lines 1-2 meets the edge from vertex 3 (2, 0) to vertex 4 (0, 2) on lines 3-4 at (1, 1)"
/// );
/// ```
pub fn parse_polyline(text: &str, path: &Path) -> Result<Contour> {
    let rows = rows(text);
    if rows.is_empty() {
        let problem = if text.trim().is_empty() {
            "the file is empty, expected `x,y` rows"
        } else {
            "the file has only comments, expected `x,y` rows"
        };
        return Err(Error::input(path, problem));
    }
    let mut points = Vec::with_capacity(rows.len());
    let mut lines = Vec::with_capacity(rows.len());
    for (k, row) in rows.iter().enumerate() {
        if k == 0 && !is_numeric(&row.fields) {
            let names: Vec<String> = row.fields.iter().map(|f| f.to_lowercase()).collect();
            if names.len() >= 2 && names[0] == "x" && names[1] == "y" {
                continue;
            }
            return Err(Error::input_at(
                path,
                row.line,
                format!(
                    "expected a header `x,y` or two numbers, found {:?}",
                    row.fields.join(",")
                ),
            ));
        }
        if row.fields.len() != 2 {
            return Err(Error::input_at(
                path,
                row.line,
                format!("expected two columns x,y, found {}", row.fields.len()),
            ));
        }
        let x = coordinate(path, row.line, row.fields[0])?;
        let y = coordinate(path, row.line, row.fields[1])?;
        points.push(Point2::new(x, y));
        lines.push(row.line);
    }
    checked(points, lines, path)
}

/// An outline from points held in memory (say, a NumPy array), checked as [`parse_polyline`]
/// checks a file's rows: every coordinate finite, repeated vertices and a closing vertex equal
/// to the first dropped, no crossing, at least 3 distinct points enclosing an area. `source`
/// names the points in errors, and an error's line is the 1-based number of the point.
///
/// # Errors
/// [`Error::Input`] for a non-finite point, and as [`read_polyline`] otherwise.
///
/// # Examples
///
/// ```
/// use contourmaps::io::outline_from_points;
/// use nalgebra::Point2;
/// let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| Point2::new(x, y));
/// assert_eq!(outline_from_points(square.to_vec(), "a".as_ref()).unwrap().len(), 4);
/// let e = outline_from_points(square[..2].to_vec(), "a".as_ref()).unwrap_err();
/// assert_eq!(e.to_string(), "a: outline has 2 distinct point(s), need at least 3");
/// ```
pub fn outline_from_points(points: Vec<Point2<f64>>, source: &Path) -> Result<Contour> {
    if let Some(k) = points
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        let p = points[k];
        return Err(Error::input_at(
            source,
            k + 1,
            format!("point ({}, {}) is not finite", p.x, p.y),
        ));
    }
    let lines = (1..=points.len()).collect();
    checked(points, lines, source)
}

/// The checks shared by [`parse_polyline`] and [`outline_from_points`], on finite points
/// with the line (or point number) of each.
fn checked(points: Vec<Point2<f64>>, lines: Vec<usize>, path: &Path) -> Result<Contour> {
    super::check_scale(&points, path)?;
    let (points, lines) = dedup(points, lines);
    let contour = Contour::new(points);
    // Points on one line are a zero-area outline (validate_outline's message), not a
    // crossing; a figure eight, whose signed area may be zero too, is a crossing. Points
    // that only lie near one line, but whose area validate_outline accepts (thin spikes
    // 10¹² long: a fuzzer found them), are checked like any others.
    let size = contour.diameter();
    let flat = || collinear(contour.points()) && contour.signed_area().abs() <= 1e-12 * size * size;
    let crossing = if contour.len() >= 3 && !flat() {
        super::find_crossing(contour.points())
    } else {
        None
    };
    if let Some(crossing) = crossing {
        let n = contour.len();
        let describe = |edge: usize| {
            let (a, b) = (edge, (edge + 1) % n);
            let (p, q) = (contour.points()[a], contour.points()[b]);
            format!(
                "the edge from vertex {} ({}, {}) to vertex {} ({}, {}) on lines {}-{}",
                a + 1,
                p.x,
                p.y,
                b + 1,
                q.x,
                q.y,
                lines[a],
                lines[b]
            )
        };
        return Err(Error::input_at(
            path,
            lines[crossing.first_edge],
            format!(
                "the outline crosses itself: {} meets {} at ({}, {})",
                describe(crossing.first_edge),
                describe(crossing.second_edge),
                crossing.point.x,
                crossing.point.y
            ),
        ));
    }
    let validated = super::validate_outline(contour, path)?;
    debug_assert_eq!(validated.len(), lines.len());
    Ok(validated)
}

/// True when every point lies on the line through the first point and the point farthest
/// from it, to the relative tolerance of [`super::validate_outline`]'s area test.
fn collinear(points: &[Point2<f64>]) -> bool {
    let origin = points[0];
    let far = points
        .iter()
        .copied()
        .max_by(|a, b| (a - origin).norm().total_cmp(&(b - origin).norm()))
        .unwrap_or(origin);
    let axis = far - origin;
    let size2 = axis.norm_squared();
    points.iter().all(|p| {
        let v = p - origin;
        (axis.x * v.y - axis.y * v.x).abs() <= 1e-12 * size2
    })
}

/// Drops vertices equal (within the tolerance of [`super::validate_outline`]) to the one
/// before, and closing vertices equal to the first, keeping each vertex's line number.
fn dedup(points: Vec<Point2<f64>>, lines: Vec<usize>) -> (Vec<Point2<f64>>, Vec<usize>) {
    let tolerance = 1e-12
        * Contour::new(points.clone())
            .diameter()
            .max(f64::MIN_POSITIVE);
    let mut kept: Vec<Point2<f64>> = Vec::with_capacity(points.len());
    let mut kept_lines = Vec::with_capacity(points.len());
    for (p, line) in points.into_iter().zip(lines) {
        if kept.last().is_none_or(|q| (p - q).norm() > tolerance) {
            kept.push(p);
            kept_lines.push(line);
        }
    }
    while kept.len() > 1 && (kept[0] - kept[kept.len() - 1]).norm() <= tolerance {
        kept.pop();
        kept_lines.pop();
    }
    (kept, kept_lines)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_comments_separators_and_closing_point() {
        let text = "# a square\nx,y\n0,0\n1 0\n1;1\n0\t1 # last\n0,0\n";
        let c = parse_polyline(text, Path::new("sq.csv")).unwrap();
        assert_eq!(c.len(), 4);
        assert!((c.signed_area().abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn points_in_memory_are_checked_like_rows() {
        let p = |xy: &[(f64, f64)]| xy.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        let source = Path::new("shape a");
        let e = outline_from_points(p(&[(0.0, 0.0), (1.0, f64::NAN), (0.0, 1.0)]), source);
        assert_eq!(
            e.unwrap_err().to_string(),
            "shape a:2: point (1, NaN) is not finite"
        );
        let e = outline_from_points(p(&[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)]), source);
        assert!(
            e.unwrap_err()
                .to_string()
                .starts_with("shape a:1: the outline crosses itself"),
            "crossing"
        );
        let e = outline_from_points(p(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]), source);
        assert!(e.unwrap_err().to_string().contains("zero area"));
        // The closing repeat is dropped, as from a file.
        let square = p(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)]);
        assert_eq!(outline_from_points(square, source).unwrap().len(), 4);
    }

    #[test]
    fn bad_rows_name_the_line() {
        let e = parse_polyline("0,0\n1,0\n1,abc\n", Path::new("p.csv")).unwrap_err();
        assert_eq!(e.to_string(), "p.csv:3: coordinate \"abc\" is not a number");
        let e = parse_polyline("0,0\n1,NaN\n0,1\n", Path::new("p.csv")).unwrap_err();
        assert!(e.to_string().starts_with("p.csv:2: "), "{e}");
        let e = parse_polyline("0,0,0\n", Path::new("p.csv")).unwrap_err();
        assert!(e.to_string().contains("two columns"), "{e}");
        let e = parse_polyline(" \n\n", Path::new("p.csv")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "p.csv: the file is empty, expected `x,y` rows"
        );
        let e = parse_polyline("# nothing\n", Path::new("p.csv")).unwrap_err();
        assert!(e.to_string().contains("only comments"), "{e}");
    }

    #[test]
    fn crossing_names_lines_after_repeats_and_the_closing_edge() {
        // Line 1 is a header, line 3 repeats line 2; the closing edge (lines 6-2) crosses
        // the edge on lines 4-5.
        let text = "x,y\n0,0\n0,0\n4,0\n0,4\n4,4\n";
        let e = parse_polyline(text, Path::new("z.csv"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("z.csv:4: the outline crosses itself"), "{e}");
        assert!(
            e.contains("vertex 2 (4, 0) to vertex 3 (0, 4) on lines 4-5"),
            "{e}"
        );
        assert!(
            e.contains("vertex 4 (4, 4) to vertex 1 (0, 0) on lines 6-2"),
            "{e}"
        );
        assert!(e.ends_with("at (2, 2)"), "{e}");
    }
}
