//! Anchored cyclic DTW: the warping path between two closed curves constrained to pass through
//! given pairs of points (landmarks that both shapes carry, `--anchors`), so that each anchor
//! of one curve is matched with its counterpart on the other, exactly.
//!
//! Cut at the anchors, a closed warping path falls apart into arcs, one between each anchor and
//! the next in the curves' cyclic order, and the cheapest closed path through all anchors is the
//! cheapest path of each arc, found by a linear DTW of the two stretches between the arc's
//! anchors (inclusive). The arcs must come in the same cyclic order on both curves; when they do
//! not, no monotone path passes through every anchor and the pair is refused
//! ([`AnchorOrder`]).
//!
//! The paths searched are the ones the unanchored search of [`super::align_cyclic`] searches,
//! with the anchors added as constraints: that search fixes point 0 of the source to the
//! first cell of the path, so its closed paths cross from the source's last point back to its
//! first by a diagonal step, and the arc that holds that crossing here forbids a vertical step
//! into the source's point 0 (unless the arc is one target point wide, where a vertical step is
//! the only way). So when the cheapest unanchored path already passes through every anchor it
//! is also the cheapest anchored one, and (but for ties between equally cheap paths) the maps
//! are the same.

use super::pairs::PairwiseMaps;
use super::{CyclicDtw, Sample};
use crate::{AlignOptions, ContourMap, MapCollection, PairTable, Progress};
use rayon::prelude::*;

/// The best closed warping path through a pair's anchors ([`align_anchored`]).
#[derive(Debug, Clone, PartialEq)]
pub struct AnchoredAlignment {
    /// Sum of the cell costs (sample cost plus the step penalty) along the closed path, each
    /// cell once, divided by N + M: the same measure as [`super::Alignment::cost`].
    pub cost: f64,
    /// The path's cells `(I, J)`, unrolled: source point I mod N is matched with target point
    /// J mod M. It starts at the first anchor (in the source's point order) and ends at that
    /// anchor's repeat one turn later, (I + N, J + M).
    pub cells: Vec<(u32, u32)>,
    /// The anchors the path passes through, as (source point, target point), in the source's
    /// point order.
    pub anchors: Vec<(u32, u32)>,
    /// Length N of the source.
    pub source_len: usize,
    /// Length M of the target.
    pub target_len: usize,
}

impl AnchoredAlignment {
    /// The maps m_AB (length N) and m_BA (length M) of this alignment: every point goes to the
    /// middle (rounded down) of the run of points the path matches it with, as
    /// [`super::Alignment::maps`] does, and every anchor to its counterpart (where two anchors
    /// share a point, the first in the source's point order wins).
    pub fn maps(&self) -> (ContourMap, ContourMap) {
        let (n, m) = (self.source_len as i64, self.target_len as i64);
        let (first_i, first_j) = self.cells[0];
        let (end_i, end_j) = (first_i as i64 + n, first_j as i64 + m);
        let mut a_lo = vec![i64::MAX; n as usize];
        let mut a_hi = vec![i64::MIN; n as usize];
        let mut b_lo = vec![i64::MAX; m as usize];
        let mut b_hi = vec![i64::MIN; m as usize];
        for &(i, j) in &self.cells {
            let (i, j) = (i as i64, j as i64);
            // Cells on the repeat of the first anchor's row (or column) belong to the run that
            // starts the path: one turn back, they join it.
            let (ri, rj) = if i >= end_i { (i - n, j - m) } else { (i, j) };
            let row = ri.rem_euclid(n) as usize;
            a_lo[row] = a_lo[row].min(rj);
            a_hi[row] = a_hi[row].max(rj);
            let (ci, cj) = if j >= end_j { (i - n, j - m) } else { (i, j) };
            let column = cj.rem_euclid(m) as usize;
            b_lo[column] = b_lo[column].min(ci);
            b_hi[column] = b_hi[column].max(ci);
        }
        let mut forward: Vec<u32> = (0..n as usize)
            .map(|i| (a_lo[i] + a_hi[i]).div_euclid(2).rem_euclid(m) as u32)
            .collect();
        let mut backward: Vec<u32> = (0..m as usize)
            .map(|j| (b_lo[j] + b_hi[j]).div_euclid(2).rem_euclid(n) as u32)
            .collect();
        for &(p, q) in self.anchors.iter().rev() {
            forward[p as usize] = q;
            backward[q as usize] = p;
        }
        (ContourMap::new(forward), ContourMap::new(backward))
    }
}

/// The cheapest closed warping path of `a` against `b` through every anchor `(p, q)` (point p
/// of `a` matched with point q of `b`), each cell costing its sample cost plus `penalty` as in
/// [`CyclicDtw::with_step_penalty`]; `None` when the anchors lie in a different cyclic order on
/// the two curves.
///
/// Anchors are taken in the order of their points on `a` (anchors on the same point of `a` in
/// the order given); on `b` they must then follow each other going forward round the curve,
/// turning once in all. Two or fewer anchors are always in order.
///
/// # Panics
/// When `anchors` is empty, or an anchor is not a point of its curve.
///
/// # Complexity
/// O(N · M) time: one linear DTW per arc between consecutive anchors, and the arcs' rectangles
/// add up to at most (N + K) × (M + K) cells for K anchors. No search over rotations: the
/// anchors fix it.
///
/// # Examples
/// ```
/// use contourmaps::dtw::align_anchored;
/// // `b` is `a` started 2 samples later; the anchor matches a[1] with b[5].
/// let a = [0.0, 1.0, 5.0, 2.0, 3.0, 7.0];
/// let b = [5.0, 2.0, 3.0, 7.0, 0.0, 1.0];
/// let alignment = align_anchored(&a, &b, &[(1, 5)], 0.0).unwrap();
/// assert_eq!(alignment.cost, 0.0);
/// let (ab, _) = alignment.maps();
/// assert_eq!(ab.image(), &[4, 5, 0, 1, 2, 3]);
/// ```
pub fn align_anchored<S: Sample>(
    a: &[S],
    b: &[S],
    anchors: &[(u32, u32)],
    penalty: f64,
) -> Option<AnchoredAlignment> {
    let mut table = Vec::new();
    anchored_with(a, b, anchors, penalty, &mut table)
}

/// [`align_anchored`] with a reusable scratch table.
fn anchored_with<S: Sample>(
    a: &[S],
    b: &[S],
    anchors: &[(u32, u32)],
    penalty: f64,
    table: &mut Vec<f64>,
) -> Option<AnchoredAlignment> {
    let (n, m) = (a.len(), b.len());
    assert!(!anchors.is_empty(), "at least one anchor");
    assert!(
        anchors
            .iter()
            .all(|&(p, q)| (p as usize) < n && (q as usize) < m),
        "anchors are points of their curves"
    );
    let mut sorted = anchors.to_vec();
    sorted.sort_by_key(|&(p, _)| p);
    // Unrolled positions: on `a` the points themselves (sorted), on `b` each anchor the least
    // step forward from the one before; one turn must hold them all.
    let mut corners: Vec<(usize, usize)> = Vec::with_capacity(sorted.len() + 1);
    let (p0, q0) = (sorted[0].0 as usize, sorted[0].1 as usize);
    corners.push((p0, q0));
    for w in sorted.windows(2) {
        let step = (w[1].1 as usize + m - w[0].1 as usize) % m;
        let (_, last) = *corners.last().expect("one corner");
        corners.push((w[1].0 as usize, last + step));
    }
    if corners.last().expect("one corner").1 > q0 + m {
        return None;
    }
    corners.push((p0 + n, q0 + m));
    let mut cells: Vec<(u32, u32)> = Vec::with_capacity(n + m + sorted.len());
    let mut total = 0.0;
    for (k, arc) in corners.windows(2).enumerate() {
        let ((i0, j0), (i1, j1)) = (arc[0], arc[1]);
        // The unrolled row that is the source's point 0, if this arc enters it.
        let seam = (i0 / n + 1) * n;
        let seam = (seam <= i1 && j1 > j0).then_some(seam - i0);
        let (cost, path) = arc_path(a, b, (i0, j0), (i1, j1), seam, penalty, table);
        total += cost;
        if k > 0 {
            // The arc's first cell is the previous arc's last.
            total -= a[i0 % n].cost(b[j0 % m]) + penalty;
        }
        let skip = usize::from(k > 0);
        cells.extend(
            path.into_iter()
                .skip(skip)
                .map(|(r, c)| ((i0 + r) as u32, (j0 + c) as u32)),
        );
    }
    // The first anchor's cell was counted at both ends of the turn.
    total -= a[p0].cost(b[q0]) + penalty;
    Some(AnchoredAlignment {
        cost: total.max(0.0) / (n + m) as f64,
        cells,
        anchors: sorted,
        source_len: n,
        target_len: m,
    })
}

/// Linear DTW of the stretch `a[i0 ..= i1]` against `b[j0 ..= j1]` (unrolled indices, taken
/// modulo the lengths) from its first cell to its last, with no vertical step into local row
/// `seam`; the path's total cost and its cells in local coordinates. Ties go to the diagonal,
/// then to the step that advances in `a`, as in [`super::linear_path`].
fn arc_path<S: Sample>(
    a: &[S],
    b: &[S],
    (i0, j0): (usize, usize),
    (i1, j1): (usize, usize),
    seam: Option<usize>,
    penalty: f64,
    table: &mut Vec<f64>,
) -> (f64, Vec<(usize, usize)>) {
    let (n, m) = (a.len(), b.len());
    let (h, w) = (i1 - i0 + 1, j1 - j0 + 1);
    if table.len() < h * w {
        table.resize(h * w, 0.0);
    }
    let table = &mut table[..h * w];
    let row: Vec<S> = (0..h).map(|r| a[(i0 + r) % n]).collect();
    let column: Vec<S> = (0..w).map(|c| b[(j0 + c) % m]).collect();
    let blocked = |r: usize| seam == Some(r);
    for r in 0..h {
        for c in 0..w {
            let cell = row[r].cost(column[c]) + penalty;
            let best = if r == 0 && c == 0 {
                0.0
            } else {
                let up = if r > 0 && !blocked(r) {
                    table[(r - 1) * w + c]
                } else {
                    f64::INFINITY
                };
                let left = if c > 0 {
                    table[r * w + c - 1]
                } else {
                    f64::INFINITY
                };
                let diagonal = if r > 0 && c > 0 {
                    table[(r - 1) * w + c - 1]
                } else {
                    f64::INFINITY
                };
                diagonal.min(up).min(left)
            };
            table[r * w + c] = best + cell;
        }
    }
    let mut path = Vec::with_capacity(h + w);
    let (mut r, mut c) = (h - 1, w - 1);
    path.push((r, c));
    while r > 0 || c > 0 {
        (r, c) = if r == 0 {
            (0, c - 1)
        } else if c == 0 {
            (r - 1, 0)
        } else {
            let diagonal = table[(r - 1) * w + c - 1];
            let up = if blocked(r) {
                f64::INFINITY
            } else {
                table[(r - 1) * w + c]
            };
            let left = table[r * w + c - 1];
            if diagonal <= up && diagonal <= left {
                (r - 1, c - 1)
            } else if up <= left {
                (r - 1, c)
            } else {
                (r, c - 1)
            }
        };
        path.push((r, c));
    }
    path.reverse();
    (table[h * w - 1], path)
}

/// A pair whose shared anchors lie in a different cyclic order on its two shapes (with
/// reflections, in neither orientation), so no warping path passes through them all.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AnchorOrder {
    /// The pair (i < j).
    pub pair: (usize, usize),
    /// The anchors both shapes carry, as indices into the anchor list.
    pub anchors: Vec<usize>,
}

/// Cyclic DTW between the given unordered `pairs` (i < j) of `signals`, in parallel, each
/// pair that shares anchors constrained through them ([`align_anchored`]), every other pair
/// aligned exactly as [`super::align_pairs`] aligns it.
///
/// `anchors[s][k]` is the point of shape s that anchor k falls on, `None` where the shape
/// lacks it. With [`AlignOptions::reflections`] a pair is also aligned against the target's
/// mirror image, through the same anchors, and the cheaper orientation kept (straight wins
/// ties); an orientation in which the anchors are out of order is not a candidate.
/// `progress` advances by one per pair.
///
/// # Errors
/// [`AnchorOrder`] for the first pair (in the order given) whose anchors are out of order in
/// every orientation tried.
///
/// # Panics
/// When a pair is not of two distinct shapes with `i < j < signals.len()`, or `anchors` does
/// not hold one list per shape.
///
/// # Complexity
/// One anchored alignment, O(N · M), per pair with anchors (two with reflections); others as
/// [`super::align_pairs`]. The result does not depend on the number of threads.
pub fn align_pairs_anchored<S: Sample>(
    signals: &[Vec<S>],
    anchors: &[Vec<Option<u32>>],
    pairs: &[(usize, usize)],
    options: &AlignOptions,
    progress: &dyn Progress,
) -> Result<PairwiseMaps, AnchorOrder> {
    let n = signals.len();
    assert_eq!(anchors.len(), n, "one anchor list per shape");
    assert!(
        pairs.iter().all(|&(i, j)| i < j && j < n),
        "pairs (i, j) with i < j < n"
    );
    type Aligned = Result<(f64, (ContourMap, ContourMap)), AnchorOrder>;
    let aligned: Vec<Aligned> = pairs
        .par_iter()
        .map_init(
            || {
                (
                    CyclicDtw::new().with_step_penalty(options.step_penalty),
                    Vec::new(),
                )
            },
            |(dtw, table), &(i, j)| {
                let shared: Vec<usize> = (0..anchors[i].len().min(anchors[j].len()))
                    .filter(|&k| anchors[i][k].is_some() && anchors[j][k].is_some())
                    .collect();
                let result = if shared.is_empty() {
                    Ok(unanchored(
                        dtw,
                        &signals[i],
                        &signals[j],
                        options.reflections,
                    ))
                } else {
                    let points: Vec<(u32, u32)> = shared
                        .iter()
                        .map(|&k| (anchors[i][k].unwrap_or(0), anchors[j][k].unwrap_or(0)))
                        .collect();
                    anchored(table, &signals[i], &signals[j], &points, options).ok_or(AnchorOrder {
                        pair: (i, j),
                        anchors: shared,
                    })
                };
                progress.advance(1);
                result
            },
        )
        .collect();
    let mut maps = MapCollection::new(signals.iter().map(Vec::len).collect());
    let mut costs = PairTable::new(n);
    for (&(i, j), result) in pairs.iter().zip(aligned) {
        let (cost, (forward, backward)) = result?;
        costs.insert(i, j, cost);
        costs.insert(j, i, cost);
        maps.insert(i, j, forward)
            .expect("an alignment's maps fit its shapes");
        maps.insert(j, i, backward)
            .expect("an alignment's maps fit its shapes");
    }
    Ok(PairwiseMaps { maps, costs })
}

/// A pair without shared anchors, as [`super::align_pairs`] aligns it.
fn unanchored<S: Sample>(
    dtw: &mut CyclicDtw,
    a: &[S],
    b: &[S],
    reflections: bool,
) -> (f64, (ContourMap, ContourMap)) {
    let straight = dtw.align(a, b);
    if reflections {
        let reversed: Vec<S> = b.iter().rev().map(|s| s.mirrored()).collect();
        let mirrored = dtw.align(a, &reversed);
        if mirrored.cost < straight.cost {
            return (mirrored.cost, unmirror(mirrored.maps(), b.len()));
        }
    }
    (straight.cost, straight.maps())
}

/// A pair through its shared anchors `points` (source point, target point); `None` when they
/// are out of order in every orientation tried.
fn anchored<S: Sample>(
    table: &mut Vec<f64>,
    a: &[S],
    b: &[S],
    points: &[(u32, u32)],
    options: &AlignOptions,
) -> Option<(f64, (ContourMap, ContourMap))> {
    let penalty = options.step_penalty;
    let straight = anchored_with(a, b, points, penalty, table);
    let mirrored = if options.reflections {
        let m = b.len() as u32;
        let reversed: Vec<S> = b.iter().rev().map(|s| s.mirrored()).collect();
        let flipped: Vec<(u32, u32)> = points.iter().map(|&(p, q)| (p, m - 1 - q)).collect();
        anchored_with(a, &reversed, &flipped, penalty, table)
    } else {
        None
    };
    match (straight, mirrored) {
        (Some(s), Some(r)) if r.cost < s.cost => Some((r.cost, unmirror(r.maps(), b.len()))),
        (Some(s), _) => Some((s.cost, s.maps())),
        (None, Some(r)) => Some((r.cost, unmirror(r.maps(), b.len()))),
        (None, None) => None,
    }
}

/// Maps found against the target read backwards, turned back into indices of the target.
fn unmirror((forward, backward): (ContourMap, ContourMap), len: usize) -> (ContourMap, ContourMap) {
    let m = len as u32;
    let forward = ContourMap::new(forward.image().iter().map(|&q| m - 1 - q).collect());
    let backward = ContourMap::new((0..m).map(|q| backward.apply(m - 1 - q)).collect());
    (forward, backward)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dtw::{align_cyclic, align_pairs, all_pairs};
    use crate::NoProgress;

    /// A deterministic pseudo-random signal.
    fn noise(len: usize, seed: u64) -> Vec<f64> {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..len)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0
            })
            .collect()
    }

    /// The cheapest path of one arc by brute force: every monotone path from corner to corner,
    /// by recursion, with no vertical step into row `seam`.
    fn brute_arc(a: &[f64], b: &[f64], seam: Option<usize>) -> f64 {
        fn go(a: &[f64], b: &[f64], seam: Option<usize>, i: usize, j: usize) -> f64 {
            let here = (a[i] - b[j]).abs();
            if i + 1 == a.len() && j + 1 == b.len() {
                return here;
            }
            let mut best = f64::INFINITY;
            if i + 1 < a.len() && seam != Some(i + 1) {
                best = best.min(go(a, b, seam, i + 1, j));
            }
            if j + 1 < b.len() {
                best = best.min(go(a, b, seam, i, j + 1));
            }
            if i + 1 < a.len() && j + 1 < b.len() {
                best = best.min(go(a, b, seam, i + 1, j + 1));
            }
            here + best
        }
        go(a, b, seam, 0, 0)
    }

    #[test]
    fn anchors_are_mapped_exactly_both_ways() {
        let a = noise(40, 1);
        let b = noise(47, 2);
        let anchors = [(3, 40), (15, 2), (30, 20)];
        let alignment = align_anchored(&a, &b, &anchors, 0.5).unwrap();
        let (ab, ba) = alignment.maps();
        for &(p, q) in &anchors {
            assert_eq!(ab.apply(p), q);
            assert_eq!(ba.apply(q), p);
        }
        assert!(ab.preserves_orientation(47) && ba.preserves_orientation(40));
        // The path is a closed monotone path of unit steps through every anchor.
        let cells = &alignment.cells;
        assert_eq!(cells[0], (3, 40));
        assert_eq!(*cells.last().unwrap(), (3 + 40, 40 + 47));
        for w in cells.windows(2) {
            let (di, dj) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            assert!(di <= 1 && dj <= 1 && di + dj >= 1);
        }
        for &(p, q) in &anchors {
            assert!(cells
                .iter()
                .any(|&(i, j)| i as usize % 40 == p as usize && j as usize % 47 == q as usize));
        }
    }

    #[test]
    fn the_cost_is_each_arcs_optimum() {
        // Two anchors split both curves into two arcs: a[1..=5] against b[6..=9] b[0..=2], and
        // a[5..=8] a[0..=1] against b[2..=6], which enters point 0 of `a` (its local row 4) and
        // may not do so by a vertical step.
        let a = noise(9, 3);
        let b = noise(8, 4);
        let alignment = align_anchored(&a, &b, &[(1, 6), (5, 2)], 0.0).unwrap();
        let first = brute_arc(&a[1..=5], &[&b[6..], &b[..=2]].concat(), None);
        let second = brute_arc(&[&a[5..], &a[..=1]].concat(), &b[2..=6], Some(4));
        let expected = first + second - (a[1] - b[6]).abs() - (a[5] - b[2]).abs();
        let total = alignment.cost * 17.0;
        assert!((total - expected).abs() < 1e-9, "{total} vs {expected}");
        let cells = &alignment.cells;
        let path_cost: f64 = cells[..cells.len() - 1]
            .iter()
            .map(|&(i, j)| (a[i as usize % 9] - b[j as usize % 8]).abs())
            .sum();
        assert!((path_cost - total).abs() < 1e-9);
        // One anchor on point 0 of `a`: the seam is the anchor's repeat, entered diagonally or
        // from the left only.
        let at_zero = align_anchored(&a, &b, &[(0, 3)], 0.0).unwrap();
        let b3: Vec<f64> = (0..=8).map(|k| b[(3 + k) % 8]).collect();
        let closed = brute_arc(&[&a[..], &a[..1]].concat(), &b3, Some(9)) - (a[0] - b[3]).abs();
        assert!((at_zero.cost * 17.0 - closed).abs() < 1e-9);
    }

    /// A sample costing the squared difference: unlike the L1 cost, it has no ties between
    /// different paths (with L1, a path may pass above or below two samples that both lie
    /// between two others at the same cost), so optimal paths are unique.
    #[derive(Clone, Copy)]
    struct Squared(f64);

    impl Sample for Squared {
        fn cost(self, other: Self) -> f64 {
            (self.0 - other.0) * (self.0 - other.0)
        }
    }

    #[test]
    fn one_anchor_the_unanchored_map_already_satisfies_changes_nothing() {
        for seed in 0..20 {
            let a: Vec<Squared> = noise(31, 10 + seed).into_iter().map(Squared).collect();
            let b: Vec<Squared> = noise(37, 50 + seed).into_iter().map(Squared).collect();
            for penalty in [0.0, 0.3] {
                let free = CyclicDtw::new().with_step_penalty(penalty).align(&a, &b);
                let (ab, ba) = free.maps();
                let mut checked = 0;
                for p in 0..31u32 {
                    let q = ab.apply(p);
                    if ba.apply(q) != p {
                        continue;
                    }
                    let anchored = align_anchored(&a, &b, &[(p, q)], penalty).unwrap();
                    assert!(
                        (anchored.cost - free.cost).abs() < 1e-12,
                        "seed {seed}, anchor ({p}, {q}): {} vs {}",
                        anchored.cost,
                        free.cost
                    );
                    assert_eq!(anchored.maps(), (ab.clone(), ba.clone()), "seed {seed}");
                    checked += 1;
                }
                assert!(checked > 0, "seed {seed} had no anchor to check");
            }
        }
        // With the L1 cost the optimum is the same; only ties between equally cheap paths may be
        // broken the other way.
        let a = noise(31, 11);
        let b = noise(37, 51);
        let free = align_cyclic(&a, &b);
        let (ab, ba) = free.maps();
        for p in (0..31u32).filter(|&p| ba.apply(ab.apply(p)) == p) {
            let anchored = align_anchored(&a, &b, &[(p, ab.apply(p))], 0.0).unwrap();
            assert!((anchored.cost - free.cost).abs() < 1e-12);
        }
    }

    #[test]
    fn out_of_order_anchors_are_refused() {
        let a = noise(30, 5);
        let b = noise(30, 6);
        // On `a` the anchors come 0, 1, 2; on `b` 0, 2, 1.
        assert!(align_anchored(&a, &b, &[(2, 2), (12, 22), (22, 12)], 0.0).is_none());
        // Any two anchors are in order; so are three turning once.
        assert!(align_anchored(&a, &b, &[(2, 12), (12, 2)], 0.0).is_some());
        assert!(align_anchored(&a, &b, &[(2, 25), (12, 5), (22, 15)], 0.0).is_some());
    }

    #[test]
    fn reflections_take_the_orientation_the_anchors_allow() {
        let a = noise(24, 7);
        let b: Vec<f64> = a.iter().rev().copied().collect();
        let signals = vec![a.clone(), b, a.clone()];
        // Three anchors: point p of `a` is point 23 − p of its mirror image.
        let marks = |points: [u32; 3]| points.iter().map(|&p| Some(p)).collect::<Vec<_>>();
        let anchors = vec![marks([2, 9, 17]), marks([21, 14, 6]), marks([2, 9, 17])];
        let options = AlignOptions::default()
            .with_step_penalty(0.0)
            .with_reflections(true);
        let p =
            align_pairs_anchored(&signals, &anchors, &all_pairs(3), &options, &NoProgress).unwrap();
        let ab = p.maps.get(0, 1).unwrap();
        assert_eq!(p.costs[(0, 1)], 0.0);
        for i in 0..24u32 {
            assert_eq!(ab.apply(i), 23 - i);
        }
        // Without reflections the same anchors are out of order on the mirror image.
        let straight = AlignOptions::default().with_step_penalty(0.0);
        let refused =
            align_pairs_anchored(&signals, &anchors, &all_pairs(3), &straight, &NoProgress)
                .unwrap_err();
        assert_eq!(
            refused,
            AnchorOrder {
                pair: (0, 1),
                anchors: vec![0, 1, 2]
            }
        );
    }

    #[test]
    fn pairs_without_shared_anchors_are_aligned_as_before() {
        let signals: Vec<Vec<f64>> = (0..4).map(|s| noise(20 + s as usize, s)).collect();
        // Shape 3 alone has anchor 0, shapes 1 and 2 anchor 1.
        let anchors = vec![
            vec![None, None],
            vec![None, Some(4)],
            vec![None, Some(9)],
            vec![Some(3), None],
        ];
        for reflections in [false, true] {
            let options = AlignOptions::default().with_reflections(reflections);
            let pairs = all_pairs(4);
            let plain = align_pairs(&signals, &pairs, &options, &NoProgress);
            let with =
                align_pairs_anchored(&signals, &anchors, &pairs, &options, &NoProgress).unwrap();
            for &(i, j) in &pairs {
                if (i, j) == (1, 2) {
                    assert_eq!(with.maps.get(1, 2).unwrap().apply(4), 9);
                    continue;
                }
                assert_eq!(with.maps.get(i, j), plain.maps.get(i, j));
                assert_eq!(with.maps.get(j, i), plain.maps.get(j, i));
                assert_eq!(with.costs.get(i, j), plain.costs.get(i, j));
            }
        }
    }
}
