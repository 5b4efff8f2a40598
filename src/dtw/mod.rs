//! Cyclic dynamic time warping between two closed curves' feature signals.
//!
//! Both signals are sampled around closed curves, so there is no natural first sample: the
//! alignment pins sample 0 of `a` to every sample `s` of `b` in turn (equivalently, aligns `a`
//! with every rotation of `b`) and keeps the cheapest, exactly. Within one rotation the warping
//! path runs from (0, 0) to (N − 1, M − 1) with the symmetric step pattern
//! {(1, 0), (0, 1), (1, 1)}, each cell costing |a_i − b_j| (the L1 distance when the samples
//! are feature vectors, see [`Sample`]).
//!
//! A step penalty λ ([`CyclicDtw::with_step_penalty`]) adds λ to every cell of a path. A
//! path from (0, 0) to (N − 1, M − 1) with h horizontal or vertical steps has (N + M + h) / 2
//! cells, so this is the same as charging λ/2 for each step that is not diagonal: it keeps
//! the warp from stalling on one point while the other curve runs on (a degenerate warp that
//! squeezes a whole wing onto one point), and because it is a per-cell cost the exact
//! divide-and-conquer over rotations stays exact.
//!
//! The pair's two maps come from one path ([`Alignment::maps`]): each point is sent to the
//! middle of the run of points it is matched with, so m_AB and m_BA describe the same
//! alignment seen from both sides.

mod anchored;
mod brute;
mod cdtw;
mod pairs;

pub use anchored::{align_anchored, align_pairs_anchored, AnchorOrder, AnchoredAlignment};
pub use brute::align_cyclic_brute_force;
use cdtw::fill_run;
pub use cdtw::CyclicDtw;
pub use pairs::{align_pairs, all_pairs, PairwiseMaps};

use crate::ContourMap;

/// One sample of a signal DTW aligns, with the local cost of matching two samples.
///
/// Scalars (the paper's curvature) cost |a − b|; fixed-length feature vectors (curvature at
/// several scales, [`crate::features`]) cost the L1 distance Σ_d |a_d − b_d|, which for one
/// dimension is the same. The DTW code is generic over it, so the scalar case compiles to the
/// same loop as before.
pub trait Sample: Copy + Send + Sync {
    /// The cost of matching `self` with `other`: symmetric, ≥ 0, 0 for equal samples.
    fn cost(self, other: Self) -> f64;

    /// This sample as the mirrored outline has it, once that outline is read backwards to run
    /// counter-clockwise again (`--reflections`). Curvature is unchanged, which is the default;
    /// a signed quantity such as the turning function changes sign.
    #[inline(always)]
    fn mirrored(self) -> Self {
        self
    }
}

impl Sample for f64 {
    #[inline(always)]
    fn cost(self, other: Self) -> f64 {
        (self - other).abs()
    }
}

impl<const D: usize> Sample for [f64; D] {
    #[inline(always)]
    fn cost(self, other: Self) -> f64 {
        let mut total = 0.0;
        for d in 0..D {
            total += (self[d] - other[d]).abs();
        }
        total
    }
}

/// The best cyclic alignment of two signals.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    /// Sum of the cell costs (sample cost plus the step penalty) along the path divided by
    /// N + M: a mean cost per step that does not grow with the sampling.
    pub cost: f64,
    /// The rotation of `b` the path uses: cell `(i, j)` of the path matches `a[i]` with
    /// `b[(j + shift) mod M]`.
    pub shift: usize,
    /// Warping path cells `(i, j)` in the rotated frame, from (0, 0) to (N − 1, M − 1).
    pub path: Vec<(u32, u32)>,
    /// Length of `b`.
    pub target_len: usize,
}

impl Alignment {
    /// The maps m_AB (length N) and m_BA (length M) of this alignment: every point goes to the
    /// middle (rounded down) of the run of points the path matches it with.
    pub fn maps(&self) -> (ContourMap, ContourMap) {
        let n = self.path.last().map_or(0, |&(i, _)| i as usize + 1);
        let m = self.target_len;
        let mut a_lo = vec![u32::MAX; n];
        let mut a_hi = vec![0u32; n];
        let mut b_lo = vec![u32::MAX; m];
        let mut b_hi = vec![0u32; m];
        for &(i, j) in &self.path {
            let (i, j) = (i as usize, j as usize);
            a_lo[i] = a_lo[i].min(j as u32);
            a_hi[i] = a_hi[i].max(j as u32);
            b_lo[j] = b_lo[j].min(i as u32);
            b_hi[j] = b_hi[j].max(i as u32);
        }
        let shift = self.shift as u32;
        let forward = (0..n)
            .map(|i| ((a_lo[i] + a_hi[i]) / 2 + shift) % m as u32)
            .collect();
        let mut backward = vec![0u32; m];
        for j in 0..m {
            backward[(j + self.shift) % m] = (b_lo[j] + b_hi[j]) / 2;
        }
        (ContourMap::new(forward), ContourMap::new(backward))
    }
}

/// Exact cyclic DTW of `a` against every rotation of `b`.
///
/// # Arguments
/// * `a`, `b` — feature signals around two closed curves (e.g. [`crate::curvature()`]), any
///   lengths N, M ≥ 1.
///
/// # Returns
/// The cheapest [`Alignment`] over all M rotations (the smallest rotation on ties).
///
/// # Complexity
/// O(N · M · log M) time at worst by divide and conquer over rotations, with ranges of
/// rotations that a lower bound rules out dropped unsearched ([`CyclicDtw::best_rotation`]),
/// plus one O(N · M) linear DTW to trace the winner's path. [`align_cyclic_brute_force`] gives
/// the same cost in O(N · M²) and serves as the test oracle.
///
/// # Examples
/// ```
/// use contourmaps::dtw::align_cyclic;
/// let a = [0.0, 1.0, 5.0, 2.0, 3.0, 7.0];
/// let b = [5.0, 2.0, 3.0, 7.0, 0.0, 1.0]; // `a` started 2 samples later
/// let alignment = align_cyclic(&a, &b);
/// assert_eq!(alignment.cost, 0.0);
/// assert_eq!(alignment.shift, 4);
/// ```
pub fn align_cyclic<S: Sample>(a: &[S], b: &[S]) -> Alignment {
    CyclicDtw::new().align(a, b)
}

impl CyclicDtw {
    /// [`align_cyclic`] with these buffers (reuse one per thread to avoid reallocating).
    pub fn align<S: Sample>(&mut self, a: &[S], b: &[S]) -> Alignment {
        let shift = self.best_rotation(a, b).0;
        let penalty = self.penalty();
        alignment_for(a, b, shift, penalty, self.linear_table())
    }

    /// The alignment of `a` with rotation `shift` of `b` (taken modulo M), whatever its cost:
    /// a second solution of [`CyclicDtw::rotation_costs`] traced as a path.
    ///
    /// # Complexity
    /// One linear DTW, O(N · M).
    pub fn align_at<S: Sample>(&mut self, a: &[S], b: &[S], shift: usize) -> Alignment {
        let penalty = self.penalty();
        alignment_for(a, b, shift % b.len().max(1), penalty, self.linear_table())
    }
}

/// The first rotation of least cost.
fn first_cheapest(costs: &[f64]) -> usize {
    let mut best = 0;
    for (s, &c) in costs.iter().enumerate() {
        if c < costs[best] {
            best = s;
        }
    }
    best
}

/// The alignment of `a` with rotation `shift` of `b`, traced by a full linear DTW in `table`.
fn alignment_for<S: Sample>(
    a: &[S],
    b: &[S],
    shift: usize,
    penalty: f64,
    table: &mut Vec<f64>,
) -> Alignment {
    let m = b.len();
    let rotated: Vec<S> = (0..m).map(|j| b[(j + shift) % m]).collect();
    let (total, path) = linear_path(a, &rotated, penalty, table);
    Alignment {
        cost: total / (a.len() + m) as f64,
        shift,
        path,
        target_len: m,
    }
}

/// Linear DTW with its optimal path (each cell costing its sample cost plus `penalty`), ties
/// broken towards the diagonal step, then the step that advances in `a`, so the path is
/// deterministic. `table` is scratch space (every cell is written before it is read).
pub(crate) fn linear_path<S: Sample>(
    a: &[S],
    b: &[S],
    penalty: f64,
    table: &mut Vec<f64>,
) -> (f64, Vec<(u32, u32)>) {
    let (n, m) = (a.len(), b.len());
    if table.len() < n * m {
        table.resize(n * m, 0.0);
    }
    let table = &mut table[..n * m];
    let mut left = 0.0;
    for (j, &bj) in b.iter().enumerate() {
        left += a[0].cost(bj) + penalty;
        table[j] = left;
    }
    for i in 1..n {
        let (done, rest) = table.split_at_mut(i * m);
        let (above, row) = (&done[(i - 1) * m..], &mut rest[..m]);
        row[0] = above[0] + (a[i].cost(b[0]) + penalty);
        // The same recurrence as the rotation search's, with the same exact split of its
        // min/add chain.
        fill_run(
            a[i],
            &above[..m - 1],
            &above[1..],
            &b[1..],
            penalty,
            row[0],
            &mut row[1..],
        );
    }
    let mut path = Vec::with_capacity(n + m);
    let (mut i, mut j) = (n - 1, m - 1);
    path.push((i as u32, j as u32));
    while i > 0 || j > 0 {
        (i, j) = if i == 0 {
            (0, j - 1)
        } else if j == 0 {
            (i - 1, 0)
        } else {
            let diagonal = table[(i - 1) * m + j - 1];
            let up = table[(i - 1) * m + j];
            let left = table[i * m + j - 1];
            if diagonal <= up && diagonal <= left {
                (i - 1, j - 1)
            } else if up <= left {
                (i - 1, j)
            } else {
                (i, j - 1)
            }
        };
        path.push((i as u32, j as u32));
    }
    path.reverse();
    (table[n * m - 1], path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every monotone path from (0,0) to (n−1,m−1), by recursion: the definition itself.
    fn brute_force_linear(a: &[f64], b: &[f64]) -> f64 {
        fn go(a: &[f64], b: &[f64], i: usize, j: usize) -> f64 {
            let here = (a[i] - b[j]).abs();
            if i + 1 == a.len() && j + 1 == b.len() {
                return here;
            }
            let mut best = f64::INFINITY;
            if i + 1 < a.len() {
                best = best.min(go(a, b, i + 1, j));
            }
            if j + 1 < b.len() {
                best = best.min(go(a, b, i, j + 1));
            }
            if i + 1 < a.len() && j + 1 < b.len() {
                best = best.min(go(a, b, i + 1, j + 1));
            }
            here + best
        }
        go(a, b, 0, 0)
    }

    fn rotated(b: &[f64], s: usize) -> Vec<f64> {
        (0..b.len()).map(|j| b[(j + s) % b.len()]).collect()
    }

    #[test]
    fn cyclic_equals_brute_force_over_shifts_and_paths() {
        let cases: [(&[f64], &[f64]); 3] = [
            (&[0.0, 2.0, 1.0, 3.0], &[1.0, 1.0, 3.0, 0.0, 2.0]),
            (&[5.0, 1.0, 0.0], &[0.0, 4.0, 1.0, 1.0, 0.5, 2.0]),
            (&[1.0, -1.0, 2.0, 0.0, 0.0, 3.0], &[2.0, 0.0, 1.0]),
        ];
        for (a, b) in cases {
            let expected = (0..b.len())
                .map(|s| brute_force_linear(a, &rotated(b, s)))
                .fold(f64::INFINITY, f64::min);
            let got = align_cyclic(a, b);
            let oracle = align_cyclic_brute_force(a, b, 0.0);
            assert!((got.cost - oracle.cost).abs() < 1e-12);
            assert!((got.cost * (a.len() + b.len()) as f64 - expected).abs() < 1e-12);
            // The path is valid: monotone unit steps from corner to corner, and its cost matches.
            let path_cost: f64 = got
                .path
                .iter()
                .map(|&(i, j)| (a[i as usize] - b[(j as usize + got.shift) % b.len()]).abs())
                .sum();
            assert!((path_cost - expected).abs() < 1e-12);
            assert_eq!(got.path[0], (0, 0));
            assert_eq!(
                *got.path.last().unwrap(),
                (a.len() as u32 - 1, b.len() as u32 - 1)
            );
            for w in got.path.windows(2) {
                let (di, dj) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                assert!(di <= 1 && dj <= 1 && di + dj >= 1);
            }
        }
    }

    #[test]
    fn shift_of_itself_is_recovered_exactly() {
        let a: Vec<f64> = (0..40)
            .map(|i| ((i * 7 % 13) as f64).sin() + i as f64 * 0.01)
            .collect();
        for s in [0, 1, 17, 39] {
            let b = rotated(&a, s);
            let al = align_cyclic(&a, &b);
            assert_eq!(al.cost, 0.0);
            // a[i] = b[i − s]: rotation (M − s) mod M lines b up with a.
            assert_eq!(al.shift, (40 - s) % 40);
            let (ab, ba) = al.maps();
            for i in 0..40u32 {
                assert_eq!(ab.apply(i), (i + 40 - s as u32) % 40);
                assert_eq!(ba.apply(ab.apply(i)), i);
            }
        }
    }

    #[test]
    fn maps_take_the_middle_of_runs() {
        // a has one sample where b has three equal ones: that sample maps to the middle one.
        let a = [0.0, 9.0, 0.0, 0.0];
        let b = [0.0, 9.0, 9.0, 9.0, 0.0, 0.0];
        let al = align_cyclic(&a, &b);
        assert_eq!(al.shift, 0);
        let (ab, ba) = al.maps();
        assert_eq!(ab.apply(1), 2);
        assert_eq!((ba.apply(1), ba.apply(2), ba.apply(3)), (1, 1, 1));
    }
}
