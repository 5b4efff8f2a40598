//! Counting where the edges of polygons cross, up to a limit: what decides how much work the
//! polygon union (i_overlay) will do, counted before it is asked to.
//!
//! i_overlay splits every edge at every crossing, so its time and memory grow with the number
//! of crossings: a 40 KB scribble whose one path crosses itself millions of times took a
//! minute and more than a gigabyte. [`count_crossings`] finds them with a Bentley–Ottmann
//! sweep that stops as soon as the count passes the limit, so refusing such a drawing costs
//! O((n + limit) · (log n + B)) for n edges (B, the status blocks' size, is a constant).
//!
//! J. L. Bentley and T. A. Ottmann, "Algorithms for reporting and counting geometric
//! intersections", IEEE Trans. Computers, 1979.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet};

use super::geometry::Xy;
use crate::io::sweep::Status;

/// The number of proper crossings among the edges of `rings` (each ring closed implicitly):
/// pairs of edges whose interiors cross at one point. Edges that only touch, share an end or
/// overlap along a line are not counted (they add no work of that kind).
///
/// # Returns
///
/// The count, or a number above `limit` as soon as the count passes it (the sweep stops
/// there).
///
/// # Tolerance
///
/// None: orientations are plain `f64` cross products. Where several edges cross at one point
/// or an edge passes through a crossing, rounding may make the sweep miss or double a few
/// crossings; the count is a measure of work, not a topology.
pub(super) fn count_crossings<'a>(rings: impl IntoIterator<Item = &'a [Xy]>, limit: u64) -> u64 {
    let segments = segments(rings);
    if segments.len() <= SMALL {
        // Few edges: testing every pair is cheaper than sweeping.
        let mut count = 0;
        for (i, s) in segments.iter().enumerate() {
            for t in &segments[i + 1..] {
                count += u64::from(proper_crossing(s, t).is_some());
            }
        }
        return count.min(limit.saturating_add(1));
    }
    Sweep::new(&segments, limit).run()
}

/// Up to this many edges, every pair is tested.
const SMALL: usize = 48;

/// An edge from its lexicographically smaller end (x, then y) to its larger one.
#[derive(Debug, Clone, Copy)]
struct Segment {
    from: Xy,
    to: Xy,
}

fn segments<'a>(rings: impl IntoIterator<Item = &'a [Xy]>) -> Vec<Segment> {
    let mut out = Vec::new();
    for ring in rings {
        let n = ring.len();
        if n < 2 {
            continue;
        }
        for k in 0..n {
            let (a, b) = (ring[k], ring[(k + 1) % n]);
            if a == b || !a.iter().chain(&b).all(|c| c.is_finite()) {
                continue;
            }
            let (from, to) = if lexicographic(a, b).is_le() {
                (a, b)
            } else {
                (b, a)
            };
            out.push(Segment { from, to });
        }
    }
    out
}

fn lexicographic(a: Xy, b: Xy) -> std::cmp::Ordering {
    a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1]))
}

/// Twice the signed area of the triangle `o, a, b`: positive when `b` is left of `o → a`.
fn orient(o: Xy, a: Xy, b: Xy) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Where the interiors of `s` and `t` cross, if they do.
fn proper_crossing(s: &Segment, t: &Segment) -> Option<Xy> {
    let (d1, d2) = (orient(t.from, t.to, s.from), orient(t.from, t.to, s.to));
    let (d3, d4) = (orient(s.from, s.to, t.from), orient(s.from, s.to, t.to));
    let opposite = |a: f64, b: f64| (a > 0.0 && b < 0.0) || (a < 0.0 && b > 0.0);
    if !(opposite(d1, d2) && opposite(d3, d4)) {
        return None;
    }
    let u = d1 / (d1 - d2);
    Some([
        s.from[0] + (s.to[0] - s.from[0]) * u,
        s.from[1] + (s.to[1] - s.from[1]) * u,
    ])
}

/// Event kinds, in the order they are handled at one point: edges leave the sweep, cross,
/// then enter it.
const END: u8 = 0;
const CROSS: u8 = 1;
const START: u8 = 2;

/// A sweep event at `point`: an edge's end or start (`a`), or the crossing of `a` and `b`.
#[derive(Debug, Clone, Copy)]
struct Event {
    point: Xy,
    kind: u8,
    a: u32,
    b: u32,
}

impl PartialEq for Event {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}

impl Eq for Event {}

impl PartialOrd for Event {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Event {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        lexicographic(self.point, other.point)
            .then(self.kind.cmp(&other.kind))
            .then(self.a.cmp(&other.a))
            .then(self.b.cmp(&other.b))
    }
}

struct Sweep<'a> {
    segments: &'a [Segment],
    limit: u64,
    /// The edges' starts and ends, sorted; `next` is the first not handled yet.
    ends: Vec<Event>,
    next: usize,
    /// Crossings found and not handled yet.
    events: BinaryHeap<Reverse<Event>>,
    status: Status,
    /// Whether each edge is in the status now.
    active: Vec<bool>,
    /// Pairs found crossing (each counted once).
    found: HashSet<(u32, u32)>,
}

impl<'a> Sweep<'a> {
    fn new(segments: &'a [Segment], limit: u64) -> Self {
        let mut ends: Vec<Event> = segments
            .iter()
            .enumerate()
            .flat_map(|(k, s)| {
                let k = k as u32;
                [
                    Event {
                        point: s.from,
                        kind: START,
                        a: k,
                        b: k,
                    },
                    Event {
                        point: s.to,
                        kind: END,
                        a: k,
                        b: k,
                    },
                ]
            })
            .collect();
        ends.sort_unstable();
        Sweep {
            segments,
            limit,
            ends,
            next: 0,
            events: BinaryHeap::new(),
            status: Status::new(segments.len()),
            active: vec![false; segments.len()],
            found: HashSet::new(),
        }
    }

    fn count(&self) -> u64 {
        self.found.len() as u64
    }

    /// The next event: the earlier of the next start or end and the next crossing.
    fn pop(&mut self) -> Option<Event> {
        let end = self.ends.get(self.next).copied();
        match (end, self.events.peek()) {
            (Some(e), Some(Reverse(c))) if *c < e => self.events.pop().map(|Reverse(c)| c),
            (Some(e), _) => {
                self.next += 1;
                Some(e)
            }
            (None, _) => self.events.pop().map(|Reverse(c)| c),
        }
    }

    fn run(mut self) -> u64 {
        while let Some(event) = self.pop() {
            match event.kind {
                START => {
                    self.insert(event.a, event.point);
                    self.check_around(event.a, event.point);
                }
                END => {
                    if self.active[event.a as usize] {
                        let (below, above) = self.status.remove(event.a);
                        self.active[event.a as usize] = false;
                        if let (Some(below), Some(above)) = (below, above) {
                            self.check(below, above, event.point);
                        }
                    }
                }
                _ => {
                    // Both re-enter the sweep just past the crossing, the one that runs below
                    // there first and the other right above it; this also mends an order that
                    // rounding left wrong.
                    let (a, b) = (event.a, event.b);
                    if !(self.active[a as usize] && self.active[b as usize]) {
                        continue;
                    }
                    let (sa, sb) = (self.segments[a as usize], self.segments[b as usize]);
                    let (lower, upper) = if orient(sa.from, sa.to, sb.to) > 0.0 {
                        (a, b)
                    } else {
                        (b, a)
                    };
                    self.status.remove(a);
                    self.status.remove(b);
                    self.insert(lower, event.point);
                    self.status.insert_above(upper, lower);
                    self.active[upper as usize] = true;
                    self.check_around(lower, event.point);
                    self.check_around(upper, event.point);
                }
            }
            if self.count() > self.limit {
                break;
            }
        }
        self.count()
    }

    /// Puts edge `s` into the status where it runs just past the point `at` of its line.
    fn insert(&mut self, s: u32, at: Xy) {
        let segments = self.segments;
        let new = segments[s as usize];
        // `e` passes below `at` (or through it and below `s`'s direction from it).
        let below = |e: u32| {
            let e = &segments[e as usize];
            let side = orient(e.from, e.to, at);
            side > 0.0 || (side == 0.0 && orient(e.from, e.to, new.to) > 0.0)
        };
        self.status.insert(s, below);
        self.active[s as usize] = true;
    }

    /// Checks `s` against its neighbours in the status.
    fn check_around(&mut self, s: u32, now: Xy) {
        let (below, above) = self.status.neighbours(s);
        for other in [below, above].into_iter().flatten() {
            self.check(s, other, now);
        }
    }

    /// Counts the crossing of `a` and `b` (once) and schedules its event.
    fn check(&mut self, a: u32, b: u32, now: Xy) {
        if self.count() > self.limit {
            return;
        }
        let key = (a.min(b), a.max(b));
        if self.found.contains(&key) {
            return;
        }
        let Some(mut point) =
            proper_crossing(&self.segments[a as usize], &self.segments[b as usize])
        else {
            return;
        };
        // Rounding may put the crossing a hair behind the sweep: handle it now.
        if lexicographic(point, now).is_lt() {
            point = now;
        }
        self.found.insert(key);
        self.events.push(Reverse(Event {
            point,
            kind: CROSS,
            a: key.0,
            b: key.1,
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(rings: &[Vec<Xy>]) -> u64 {
        let s = segments(rings.iter().map(Vec::as_slice));
        let mut count = 0;
        for i in 0..s.len() {
            for j in i + 1..s.len() {
                count += u64::from(proper_crossing(&s[i], &s[j]).is_some());
            }
        }
        count
    }

    fn random(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn simple_shapes_have_no_crossings_and_a_bowtie_one() {
        let square = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(count_crossings([square.as_slice()], 10), 0);
        let bowtie = vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
        assert_eq!(count_crossings([bowtie.as_slice()], 10), 1);
        // Two overlapping squares cross twice; one sharing an edge with the first, never.
        let shifted = [[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]];
        let beside = [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]];
        assert_eq!(count_crossings([&square[..], &shifted[..]], 10), 2);
        assert_eq!(count_crossings([&square[..], &beside[..]], 10), 0);
        // A grid of 6 vertical and 6 horizontal bars: 36 bar crossings, 4 edge crossings each.
        let bars: Vec<Vec<Xy>> = (0..6)
            .flat_map(|k| {
                let x = 1.0 + 2.0 * k as f64;
                [
                    vec![[x, 0.0], [x + 1.0, 0.0], [x + 1.0, 13.0], [x, 13.0]],
                    vec![[0.0, x], [13.0, x], [13.0, x + 1.0], [0.0, x + 1.0]],
                ]
            })
            .collect();
        assert_eq!(count_crossings(bars.iter().map(Vec::as_slice), 1000), 144);
        assert_eq!(brute(&bars), 144);
    }

    #[test]
    fn sweep_agrees_with_brute_force_on_random_polygons() {
        let mut seed = 7u64;
        for trial in 0..300 {
            let rings: Vec<Vec<Xy>> = (0..1 + trial % 4)
                .map(|_| {
                    let n = 3 + (random(&mut seed) * 40.0) as usize;
                    (0..n)
                        .map(|_| [random(&mut seed) * 10.0, random(&mut seed) * 10.0])
                        .collect()
                })
                .collect();
            let expected = brute(&rings);
            let found = count_crossings(rings.iter().map(Vec::as_slice), u64::MAX - 1);
            assert_eq!(found, expected, "trial {trial}");
        }
    }

    #[test]
    fn grids_with_shared_points_and_vertical_edges_do_not_panic() {
        // Integer grids: vertical edges, collinear overlaps, many edges through one point.
        let mut seed = 11u64;
        for _ in 0..2000 {
            let n = 3 + (random(&mut seed) * 12.0) as usize;
            let ring: Vec<Xy> = (0..n)
                .map(|_| {
                    [
                        (random(&mut seed) * 4.0).floor(),
                        (random(&mut seed) * 4.0).floor(),
                    ]
                })
                .collect();
            let found = count_crossings([ring.as_slice()], 1_000);
            assert!(found <= 2 * brute(std::slice::from_ref(&ring)) + 2);
        }
    }

    #[test]
    fn the_count_stops_past_the_limit() {
        // A scribble of 400 random points: thousands of crossings.
        let mut seed = 3u64;
        let scribble: Vec<Xy> = (0..400)
            .map(|_| [random(&mut seed), random(&mut seed)])
            .collect();
        let all = brute(std::slice::from_ref(&scribble));
        assert!(all > 5_000, "{all}");
        assert_eq!(count_crossings([scribble.as_slice()], u64::MAX - 1), all);
        assert_eq!(count_crossings([scribble.as_slice()], 100), 101);
    }
}
