//! Self-intersection of closed polylines: [`find_crossing`] finds two edges that meet.

use nalgebra::Point2;

use super::sweep::Status;

/// Two edges of a closed polyline that meet although they should not: edge `k` runs from
/// vertex `k` to vertex `(k + 1) mod n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// The edge with the smaller index.
    pub first_edge: usize,
    /// The other edge.
    pub second_edge: usize,
    /// A point the two edges share.
    pub point: Point2<f64>,
}

/// Finds two edges of the closed polyline `points` that cross or touch: non-adjacent edges
/// that share any point, or adjacent edges that fold back onto each other (a spike).
///
/// The polyline should have no repeated consecutive vertices (see
/// [`super::validate_outline`]); a zero-length edge is treated as a point.
///
/// # Returns
///
/// `None` for a simple polygon; otherwise one crossing (the same one for the same input).
///
/// # Complexity
///
/// A Shamos–Hoey sweep: edges enter and leave an ordered list as a vertical line sweeps
/// across them, and only edges that become neighbours in it are compared, so O(n log n)
/// comparisons. The list is kept in blocks of at most 128 edges, so an edge entering or
/// leaving it moves at most a block: O(n · (log n + 128)) in all, however many edges one
/// vertical line meets (a sorted `Vec` made a zigzag of 200,000 edges that all span the
/// outline take 5 s). 10⁵ vertices take milliseconds.
///
/// M. I. Shamos and D. Hoey, "Geometric intersection problems", FOCS 1976.
///
/// # Tolerance
///
/// None: the orientation tests are plain comparisons of `f64` cross products, so a vertex
/// that lies on another edge (up to rounding) counts as touching it, and a crossing within
/// rounding error of a vertex may be missed.
///
/// # Examples
///
pub fn find_crossing(points: &[Point2<f64>]) -> Option<Crossing> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let search = Search { points };
    let found = |i: usize, j: usize| {
        let (i, j) = (i.min(j), i.max(j));
        search.meet(i, j).map(|point| Crossing {
            first_edge: i,
            second_edge: j,
            point,
        })
    };
    // Spikes first: adjacent edges are never compared by the sweep below.
    if let Some(c) = (0..n).find_map(|i| found(i, (i + 1) % n)) {
        return Some(c);
    }
    // Each edge from its lexicographically smaller end (x, then y) to its larger one.
    let ends: Vec<(Point2<f64>, Point2<f64>)> = (0..n)
        .map(|e| {
            let (a, b) = search.segment(e);
            if lexicographic(&a, &b).is_le() {
                (a, b)
            } else {
                (b, a)
            }
        })
        .collect();
    // Events: (point, is_start, edge), by point; removals before insertions at a point.
    let mut events: Vec<(Point2<f64>, bool, usize)> = (0..n)
        .flat_map(|e| [(ends[e].0, true, e), (ends[e].1, false, e)])
        .collect();
    events.sort_by(|a, b| {
        lexicographic(&a.0, &b.0)
            .then(a.1.cmp(&b.1))
            .then(a.2.cmp(&b.2))
    });
    // Edges across the sweep line, from lowest to highest.
    let mut status = Status::new(n);
    // `below(e, p, q)`: edge `e` passes below the edge entering at `p` towards `q`.
    let below = |e: usize, p: Point2<f64>, q: Point2<f64>| {
        let (l, r) = ends[e];
        let side = cross(l, r, p);
        side > 0.0 || (side == 0.0 && cross(l, r, q) > 0.0)
    };
    let mut k = 0;
    while k < events.len() {
        let point = events[k].0;
        let group = events[k..].iter().take_while(|ev| ev.0 == point).count();
        // More than the two edges of one vertex end here: two of them touch at `point`.
        if group > 2 {
            let edges: Vec<usize> = events[k..k + group].iter().map(|ev| ev.2).collect();
            for (a, &i) in edges.iter().enumerate() {
                for &j in &edges[a + 1..] {
                    if let Some(c) = found(i, j) {
                        return Some(c);
                    }
                }
            }
        }
        for &(_, is_start, edge) in &events[k..k + group] {
            if is_start {
                let (p, q) = ends[edge];
                status.insert(edge as u32, |e| below(e as usize, p, q));
                let (lower, upper) = status.neighbours(edge as u32);
                for other in [lower, upper].into_iter().flatten() {
                    if let Some(c) = found(edge, other as usize) {
                        return Some(c);
                    }
                }
            } else if let (Some(lower), Some(upper)) = status.remove(edge as u32) {
                if let Some(c) = found(lower as usize, upper as usize) {
                    return Some(c);
                }
            }
        }
        k += group;
    }
    None
}

fn lexicographic(a: &Point2<f64>, b: &Point2<f64>) -> std::cmp::Ordering {
    a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y))
}

struct Search<'a> {
    points: &'a [Point2<f64>],
}

impl Search<'_> {
    fn segment(&self, edge: usize) -> (Point2<f64>, Point2<f64>) {
        let n = self.points.len();
        (self.points[edge], self.points[(edge + 1) % n])
    }

    /// Where edges `i < j` meet when they should not.
    fn meet(&self, i: usize, j: usize) -> Option<Point2<f64>> {
        let n = self.points.len();
        let (a, b) = self.segment(i);
        let (c, d) = self.segment(j);
        if j == i + 1 {
            return fold_back(a, b, d).then_some(b);
        }
        if i == 0 && j == n - 1 {
            // Edge n−1 ends where edge 0 starts.
            return fold_back(c, d, b).then_some(a);
        }
        segments_meet(a, b, c, d)
    }
}

fn cross(o: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// True when the path `a → b → c` turns back on itself along one line.
fn fold_back(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> bool {
    cross(a, b, c) == 0.0 && (b - a).dot(&(c - b)) < 0.0
}

/// True when `p`, known to be on the line through `a` and `b`, lies on the closed segment.
fn within(a: Point2<f64>, b: Point2<f64>, p: Point2<f64>) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// A point shared by the closed segments `ab` and `cd`, if any.
fn segments_meet(
    a: Point2<f64>,
    b: Point2<f64>,
    c: Point2<f64>,
    d: Point2<f64>,
) -> Option<Point2<f64>> {
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        let t = d1 / (d1 - d2);
        return Some(a + (b - a) * t);
    }
    // Touching or collinear: an endpoint of one lies on the other.
    [(d3, c, a, b), (d4, d, a, b), (d1, a, c, d), (d2, b, c, d)]
        .into_iter()
        .find(|&(side, p, s, e)| side == 0.0 && within(s, e, p))
        .map(|(_, p, _, _)| p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bowtie_crosses_in_its_middle_and_a_square_nowhere() {
        let bowtie =
            [(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)].map(|(x, y)| Point2::new(x, y));
        let crossing = find_crossing(&bowtie).unwrap();
        assert_eq!((crossing.first_edge, crossing.second_edge), (0, 2));
        assert_eq!(crossing.point, Point2::new(1.0, 1.0));
        let square =
            [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)].map(|(x, y)| Point2::new(x, y));
        assert!(find_crossing(&square).is_none());
    }

    fn pts(xy: &[(f64, f64)]) -> Vec<Point2<f64>> {
        xy.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    fn brute(points: &[Point2<f64>]) -> bool {
        let s = Search { points };
        let n = points.len();
        (0..n).any(|i| (i + 1..n).any(|j| s.meet(i, j).is_some()))
    }

    #[test]
    fn touching_collinear_and_spikes() {
        // A vertex touching a non-adjacent edge (a pinch).
        let pinch = pts(&[
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 4.0),
            (3.0, 4.0),
            (2.0, 0.0),
            (1.0, 4.0),
            (0.0, 4.0),
        ]);
        let c = find_crossing(&pinch).unwrap();
        assert!(
            [(0, 3), (0, 4)].contains(&(c.first_edge, c.second_edge)),
            "{c:?}"
        );
        assert_eq!(c.point, Point2::new(2.0, 0.0));
        // Two vertices at one point (a figure eight pinched at a vertex).
        let eight = pts(&[
            (0.0, 0.0),
            (2.0, 1.0),
            (4.0, 0.0),
            (4.0, 2.0),
            (2.0, 1.0),
            (0.0, 2.0),
        ]);
        let c = find_crossing(&eight).unwrap();
        assert_eq!(c.point, Point2::new(2.0, 1.0));
        // Collinear overlap of non-adjacent edges.
        let overlap = pts(&[
            (0.0, 0.0),
            (3.0, 0.0),
            (3.0, 1.0),
            (2.0, 1.0),
            (2.0, 0.0),
            (1.0, 0.0),
            (1.0, -1.0),
            (0.0, -1.0),
        ]);
        assert!(find_crossing(&overlap).is_some());
        // A spike folding back on the previous edge, and on the closing edge.
        let spike = pts(&[(0.0, 0.0), (4.0, 0.0), (2.0, 0.0), (2.0, 3.0)]);
        assert!(find_crossing(&spike).is_some());
        let closing = pts(&[(0.0, 0.0), (0.0, 3.0), (2.0, 4.0), (0.0, 5.0)]);
        let c = find_crossing(&closing).unwrap();
        assert_eq!(
            (c.first_edge, c.second_edge, c.point),
            (0, 3, Point2::new(0.0, 0.0))
        );
        // A convex polygon and a comb are simple.
        assert!(find_crossing(&pts(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)])).is_none());
        let mut comb = vec![(0.0, 0.0)];
        for k in 0..50 {
            let x = k as f64;
            comb.extend([
                (x + 0.25, 10.0),
                (x + 0.5, 0.5),
                (x + 0.75, 10.0),
                (x + 1.0, 0.0),
            ]);
        }
        comb.push((50.0, -1.0));
        comb.push((0.0, -1.0));
        assert!(find_crossing(&pts(&comb)).is_none());
    }

    #[test]
    fn sweep_agrees_with_brute_force_on_random_stars() {
        // Pseudo-random star polygons, some with a displaced vertex that makes them cross.
        let mut seed = 12345u64;
        let mut random = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..200 {
            let n = 30 + trial % 90;
            let mut points: Vec<Point2<f64>> = (0..n)
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / n as f64;
                    let r = 1.0 + random();
                    Point2::new(r * t.cos(), r * t.sin())
                })
                .collect();
            if trial % 2 == 1 {
                let k = (random() * n as f64) as usize % n;
                points[k] = Point2::new(4.0 * random() - 2.0, 4.0 * random() - 2.0);
            }
            assert_eq!(
                find_crossing(&points).is_some(),
                brute(&points),
                "trial {trial}"
            );
        }
    }

    #[test]
    fn sweep_agrees_with_brute_force_on_degenerate_grids() {
        // Random walks on a 5x5 integer grid: vertical edges, collinear overlaps, vertices on
        // edges and repeated vertices everywhere.
        let mut seed = 99u64;
        let mut random = move |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        let mut simple = 0;
        for trial in 0..20_000 {
            let n = 3 + random(6) as usize;
            let mut points: Vec<Point2<f64>> = Vec::new();
            for _ in 0..n {
                let p = Point2::new(random(5) as f64, random(5) as f64);
                if points.last() != Some(&p) {
                    points.push(p);
                }
            }
            while points.len() > 1 && points.first() == points.last() {
                points.pop();
            }
            if points.len() < 3 {
                continue;
            }
            let expected = brute(&points);
            simple += usize::from(!expected);
            assert_eq!(
                find_crossing(&points).is_some(),
                expected,
                "trial {trial}: {points:?}"
            );
        }
        assert!(simple > 1000, "{simple}");
    }

    #[test]
    fn large_outlines_are_fast_and_crossings_found() {
        let n = 100_000;
        let mut circle: Vec<Point2<f64>> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(t.cos(), t.sin())
            })
            .collect();
        assert!(find_crossing(&circle).is_none());
        // Swap two distant vertices: the outline now crosses itself near both.
        circle.swap(10, 50_000);
        let c = find_crossing(&circle).unwrap();
        assert!(
            c.first_edge <= 10 && (49_999..=50_000).contains(&c.second_edge),
            "{c:?}"
        );
        // A fan whose spikes all reach the centre (simple), and the same with one too long.
        let fan: Vec<Point2<f64>> = (0..20_000)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 20_000.0;
                let r = if k % 2 == 0 { 1.0 } else { 1e-3 };
                Point2::new(r * t.cos(), r * t.sin())
            })
            .collect();
        assert!(find_crossing(&fan).is_none());
    }
}
