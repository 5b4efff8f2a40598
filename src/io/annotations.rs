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
    let mut near = Nearness::new(outline);
    rows.into_iter()
        .map(|(line, f)| {
            let p = Point2::new(coordinate(path, line, f[0])?, coordinate(path, line, f[1])?);
            near.check(path, line, p)?;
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
    let mut near = Nearness::new(outline);
    let mut names = std::collections::HashSet::new();
    let mut out: Vec<(String, Point2<f64>)> = Vec::new();
    for (line, f) in rows {
        let p = Point2::new(coordinate(path, line, f[1])?, coordinate(path, line, f[2])?);
        near.check(path, line, p)?;
        if !names.insert(f[0]) {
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

/// The most point-to-edge distances one annotation file may take to check against its
/// outline.
///
/// # Budget
///
/// Each point is compared with the outline's edges near it only (a grid of about as many
/// cells as the outline has edges, searched outwards from the point's cell), and the search
/// stops at the first edge close enough, so a real file takes a few distances a point;
/// 100,000 labels on a 100,000-vertex outline took more than half a minute when every point
/// was compared with every edge. Only points crowded beside a dense tangle of edges that
/// they do not touch could spend this.
pub const MAX_ANNOTATION_WORK: u64 = 100_000_000;

/// Checks annotation points against an outline: within [`MAX_ANNOTATION_DISTANCE`] of its
/// size, looking only at the edges that pass through the cells around each point.
struct Nearness<'a> {
    outline: &'a Contour,
    limit: f64,
    /// The grid: square cells of side `side` from `origin`, `columns` × `rows`; the edges
    /// through cell c (sampled every `side` along each edge) are
    /// `edges[starts[c]..starts[c + 1]]`.
    origin: Point2<f64>,
    side: f64,
    columns: usize,
    rows: usize,
    starts: Vec<usize>,
    edges: Vec<u32>,
    /// Rings of cells around a point's cell that can hold an edge within `limit`.
    reach: i64,
    work: u64,
}

impl<'a> Nearness<'a> {
    fn new(outline: &'a Contour) -> Nearness<'a> {
        let limit = MAX_ANNOTATION_DISTANCE * outline.diameter();
        let mut near = Nearness {
            outline,
            limit,
            origin: Point2::origin(),
            side: 0.0,
            columns: 0,
            rows: 0,
            starts: vec![0],
            edges: Vec::new(),
            reach: 0,
            work: 0,
        };
        let Some((lo, hi)) = outline.bounding_box() else {
            return near;
        };
        let n = outline.len().max(1) as f64;
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        // About one cell per edge, no more samples than four per edge, and cells no larger
        // than the limit (nor smaller than 1/64 of it).
        let side = (w * h / n)
            .sqrt()
            .max(outline.perimeter() / (4.0 * n))
            .max(limit / 64.0)
            .min(limit);
        if !(side > 0.0 && side.is_finite()) {
            // A degenerate outline: every point is compared with every edge.
            return near;
        }
        near.origin = lo;
        near.side = side;
        near.columns = (w / side).floor() as usize + 1;
        near.rows = (h / side).floor() as usize + 1;
        near.reach = (limit / side).ceil() as i64 + 2;
        let cells = near.columns * near.rows;
        let mut samples: Vec<(usize, u32)> = Vec::new();
        for (k, (a, b)) in outline.edges().enumerate() {
            let steps = ((b - a).norm() / side).ceil().max(1.0) as usize;
            let mut last = usize::MAX;
            for s in 0..=steps {
                let q = a + (b - a) * (s as f64 / steps as f64);
                if let Some((x, y)) = near.coordinates(q) {
                    let cell =
                        near.clamp(y, near.rows) * near.columns + near.clamp(x, near.columns);
                    if cell != last {
                        samples.push((cell, k as u32));
                        last = cell;
                    }
                }
            }
        }
        let mut counts = vec![0usize; cells + 1];
        for &(cell, _) in &samples {
            counts[cell + 1] += 1;
        }
        for c in 0..cells {
            counts[c + 1] += counts[c];
        }
        let mut edges = vec![0u32; samples.len()];
        let mut fill = counts.clone();
        for (cell, k) in samples {
            edges[fill[cell]] = k;
            fill[cell] += 1;
        }
        near.starts = counts;
        near.edges = edges;
        near
    }

    fn clamp(&self, c: i64, n: usize) -> usize {
        c.clamp(0, n as i64 - 1) as usize
    }

    /// The cell coordinates of `p`, `None` far outside (or not finite).
    fn coordinates(&self, p: Point2<f64>) -> Option<(i64, i64)> {
        let x = (p.x - self.origin.x) / self.side;
        let y = (p.y - self.origin.y) / self.side;
        (x.abs() < 1e9 && y.abs() < 1e9).then(|| (x.floor() as i64, y.floor() as i64))
    }

    /// Whether an edge lies within the limit of `p`, searching the cells ring by ring out
    /// from `p`'s: an edge within the limit has its nearest point at most `limit / side`
    /// cells away and a sample within one more cell of that point.
    fn near(&mut self, p: Point2<f64>) -> bool {
        let Some((cx, cy)) = self.coordinates(p) else {
            return false;
        };
        let points = self.outline.points();
        let n = points.len();
        for ring in 0..=self.reach {
            for y in cy - ring..=cy + ring {
                if y < 0 || y >= self.rows as i64 {
                    continue;
                }
                let edge_row = y == cy - ring || y == cy + ring;
                let mut x = cx - ring;
                while x <= cx + ring {
                    if x >= 0 && x < self.columns as i64 {
                        let cell = y as usize * self.columns + x as usize;
                        for &k in &self.edges[self.starts[cell]..self.starts[cell + 1]] {
                            let (a, b) = (points[k as usize], points[(k as usize + 1) % n]);
                            self.work += 1;
                            if segment_distance(p, a, b) <= self.limit {
                                return true;
                            }
                        }
                    }
                    // Inside a ring's middle rows only its two ends are new cells.
                    x += if edge_row || ring == 0 { 1 } else { 2 * ring };
                }
            }
        }
        false
    }

    fn check(&mut self, path: &Path, line: usize, p: Point2<f64>) -> Result<()> {
        if self.outline.is_empty() {
            // Annotations read alone: nothing to check against.
            return Ok(());
        }
        if self.columns > 0 && self.near(p) {
            return self.within_budget(path);
        }
        let distance = self.outline.distance_to(p);
        self.work += self.outline.len() as u64;
        if distance > self.limit {
            return Err(Error::input_at(
                path,
                line,
                format!(
                    "point ({}, {}) lies {distance:.3} from the outline, more than {:.0}% of its size ({:.3}); is it in the outline's coordinates?",
                    p.x,
                    p.y,
                    100.0 * MAX_ANNOTATION_DISTANCE,
                    self.limit
                ),
            ));
        }
        self.within_budget(path)
    }

    fn within_budget(&self, path: &Path) -> Result<()> {
        if self.work > MAX_ANNOTATION_WORK {
            return Err(Error::input(
                path,
                format!(
                    "checking the annotations against the outline would take more than \
                     {MAX_ANNOTATION_WORK} point-to-edge distances (the reader's budget: \
                     points crowded beside a dense tangle of the outline's edges)"
                ),
            ));
        }
        Ok(())
    }
}

/// The distance from `p` to the segment `ab`.
fn segment_distance(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm()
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
    fn the_grid_agrees_with_every_edge() {
        let mut seed = 5u64;
        let mut random = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..40 {
            // A star of 10 to 2000 vertices, some spikes long.
            let n = 10 + trial * 50;
            let points: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / n as f64;
                    let r = if random() < 0.05 {
                        5.0
                    } else {
                        1.0 + 0.1 * random()
                    };
                    (r * t.cos(), r * t.sin())
                })
                .collect();
            let outline = Contour::from_xy(&points);
            let limit = MAX_ANNOTATION_DISTANCE * outline.diameter();
            let mut near = Nearness::new(&outline);
            for _ in 0..200 {
                let p = Point2::new(12.0 * random() - 6.0, 12.0 * random() - 6.0);
                let expected = outline.distance_to(p) <= limit;
                let found = near.check(Path::new("t.csv"), 1, p).is_ok();
                assert_eq!(found, expected, "trial {trial}, {p:?}");
            }
        }
    }

    #[test]
    fn many_points_on_a_dense_outline_are_checked_quickly() {
        // 100,000 labels on a 100,000-vertex circle: the grid finds each point's edge at
        // once (comparing every point with every edge took more than half a minute).
        let n = 100_000;
        let xy: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                (100.0 * t.cos(), 100.0 * t.sin())
            })
            .collect();
        let outline = Contour::from_xy(&xy);
        let text: String = xy
            .iter()
            .enumerate()
            .map(|(k, (x, y))| format!("{x},{y},l{}\n", k % 5))
            .collect();
        let labels = parse_labels(&text, Path::new("c.labels.csv"), &outline).unwrap();
        assert_eq!(labels.len(), n);
        let text: String = xy
            .iter()
            .enumerate()
            .map(|(k, (x, y))| format!("m{k},{x},{y}\n"))
            .collect();
        let landmarks = parse_landmarks(&text, Path::new("c.landmarks.csv"), &outline).unwrap();
        assert_eq!(landmarks.len(), n);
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
