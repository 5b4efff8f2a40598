//! Exact cyclic DTW in O(N · M · log M): divide and conquer over the rotations of `b`.
//!
//! Write `b` twice, `bb = b b`; rotation `s` is the linear DTW of `a` against `bb[s .. s + M]`,
//! a path from cell (0, s) to cell (N − 1, s + M − 1) of the N × 2M table. Optimal paths of
//! two rotations s < t can always be chosen so that, row by row, the path of `t` lies to the
//! right of the path of `s`: if they cross, the row-wise left and right envelopes are again
//! valid paths with the same endpoints and the same multiset of cells, so both stay optimal.
//! (This row-wise argument, not Maes' vertex-crossing one for edit distance, is what holds for
//! DTW's cell costs and its (1, 0), (0, 1), (1, 1) steps.) So the path of the middle rotation
//! can be searched between the paths of the outer two only: in row i, between the first column
//! of the left path and the last column of the right one, both inclusive. Starting from
//! rotation 0 and its copy M columns later and halving, each level of the recursion touches
//! O(N · M) cells, and there are log₂ M levels (Palazón-González and Marzal's CDTW, 2005).
//!
//! Only the best rotation is needed, so [`CyclicDtw::best_rotation`] searches the same tree by
//! branch and bound: the cheapest path through a range's band that may start at any of its
//! rotations and end at any of them bounds all of their costs from below, and a range whose
//! bound exceeds the best cost found so far is dropped. On MPEG-7 outlines at 256 points this
//! visits 435,000 cells a pair instead of 633,000, and fewer of them in rotations that need
//! their path walked back.

use super::Sample;

/// The smaller of two costs, as one machine instruction: costs are never NaN, so the
/// NaN handling of `f64::min` would only lengthen the loop's dependency chain.
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// One stretch of a row with both cells above available: cell k is
/// `min(diag[k], up[k], cell k − 1) + cost(a, costs[k])`, `before` being cell −1; writes the
/// cells to `out` and returns the last.
///
/// The recurrence is a chain of dependent min/add pairs. Rounding is monotone, so
/// fl(min(x, y) + c) = min(fl(x + c), fl(y + c)) exactly, and four cells at a time split into
/// the best way in from above (a chain of its own, independent of `before`) and `before`
/// carried along the row (four adds and one min on the critical path instead of four of
/// each); every value is the same, bit for bit, as the plain loop's.
#[inline(always)]
pub(super) fn fill_run<S: Sample>(
    ai: S,
    diag: &[f64],
    up: &[f64],
    costs: &[S],
    penalty: f64,
    mut before: f64,
    out: &mut [f64],
) -> f64 {
    let len = costs.len();
    let (diag, up, out) = (&diag[..len], &up[..len], &mut out[..len]);
    let mut k = 0;
    while k + 4 <= len {
        let c0 = ai.cost(costs[k]) + penalty;
        let c1 = ai.cost(costs[k + 1]) + penalty;
        let c2 = ai.cost(costs[k + 2]) + penalty;
        let c3 = ai.cost(costs[k + 3]) + penalty;
        let q0 = min(diag[k], up[k]) + c0;
        let q1 = min(min(diag[k + 1], up[k + 1]) + c1, q0 + c1);
        let q2 = min(min(diag[k + 2], up[k + 2]) + c2, q1 + c2);
        let q3 = min(min(diag[k + 3], up[k + 3]) + c3, q2 + c3);
        let b0 = before + c0;
        let b1 = b0 + c1;
        let b2 = b1 + c2;
        let b3 = b2 + c3;
        out[k] = min(q0, b0);
        out[k + 1] = min(q1, b1);
        out[k + 2] = min(q2, b2);
        before = min(q3, b3);
        out[k + 3] = before;
        k += 4;
    }
    while k < len {
        before = min(min(diag[k], up[k]), before) + (ai.cost(costs[k]) + penalty);
        out[k] = before;
        k += 1;
    }
    before
}

/// Ranges of more than M / `WIDEST_BOUNDED` rotations are split without a lower bound: their
/// bound, a whole band's work, is seldom above the best cost yet. Measured on 780 pairs of
/// MPEG-7 outlines at 256 points: ranges of 128 rotations were pruned 4% of the times they were
/// bounded, of 64 12%, of 32 27%, of 16 43%; bounding only ranges of at most 16 took the
/// search from 547,000 to 435,000 cells a pair (0.93 to 0.85 ms).
const WIDEST_BOUNDED: usize = 16;

/// First and last column of a path in each row of the doubled table, and its cost.
struct RowBounds {
    first: Vec<u32>,
    last: Vec<u32>,
    cost: f64,
}

/// Reusable buffers for cyclic DTW: one flat table and its row offsets, so aligning a pair
/// allocates nothing per cell.
#[derive(Default)]
pub struct CyclicDtw {
    penalty: f64,
    table: Vec<f64>,
    offset: Vec<usize>,
    low: Vec<usize>,
    high: Vec<usize>,
    /// The full N × M table that traces the best rotation's path.
    linear: Vec<f64>,
}

impl CyclicDtw {
    /// Fresh buffers (they grow to fit the largest pair aligned).
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `penalty` to the cost of every cell of a path (see [`crate::dtw`]): λ/2 per
    /// horizontal or vertical step. 0 is plain DTW.
    pub fn with_step_penalty(mut self, penalty: f64) -> Self {
        self.penalty = penalty;
        self
    }

    /// The step penalty.
    pub fn penalty(&self) -> f64 {
        self.penalty
    }

    /// Scratch space of [`super::linear_path`].
    pub(super) fn linear_table(&mut self) -> &mut Vec<f64> {
        &mut self.linear
    }

    /// The cost of the best linear alignment of `a` against every rotation of `b`:
    /// `costs[s]` is the total (unnormalised) DTW cost of rotation `s`.
    pub fn rotation_costs<S: Sample>(&mut self, a: &[S], b: &[S]) -> Vec<f64> {
        let m = b.len();
        let doubled: Vec<S> = b.iter().chain(b).copied().collect();
        let bb = &doubled[..];
        let n = a.len();
        let mut costs = vec![f64::INFINITY; m];
        let first = self.constrained(a, bb, 0, &vec![0; n], &vec![(m - 1) as u32; n]);
        costs[0] = first.cost;
        if m > 1 {
            let shifted = RowBounds {
                first: first.first.iter().map(|&c| c + m as u32).collect(),
                last: first.last.iter().map(|&c| c + m as u32).collect(),
                cost: first.cost,
            };
            self.recurse(a, bb, (0, &first), (m, &shifted), &mut costs);
        }
        costs
    }

    /// The first rotation of least cost and that cost: the divide and conquer of
    /// [`CyclicDtw::rotation_costs`], branch and bound. Before a range of rotations is split,
    /// the cheapest path through its band that may start at any of its rotations and end at any
    /// of them bounds all of their costs from below; a range whose bound
    /// exceeds the best cost found so far cannot hold the answer and is dropped whole, and of
    /// two halves the one with the lower bound is searched first. A rotation as cheap as the
    /// answer is never dropped (its bound is at most its cost), so the result is exactly the
    /// one of the full search.
    pub fn best_rotation<S: Sample>(&mut self, a: &[S], b: &[S]) -> (usize, f64) {
        let m = b.len();
        let doubled: Vec<S> = b.iter().chain(b).copied().collect();
        let bb = &doubled[..];
        let n = a.len();
        let first = self.constrained(a, bb, 0, &vec![0; n], &vec![(m - 1) as u32; n]);
        let mut best = (first.cost, 0);
        if m > 1 {
            let shifted = RowBounds {
                first: first.first.iter().map(|&c| c + m as u32).collect(),
                last: first.last.iter().map(|&c| c + m as u32).collect(),
                cost: first.cost,
            };
            self.search(
                a,
                bb,
                (0, &first),
                (m, &shifted),
                f64::NEG_INFINITY,
                &mut best,
            );
        }
        (best.1, best.0)
    }

    /// Searches the rotations strictly between `lo` and `hi`, whose costs are at least
    /// `bound`, updating `best` (cost, rotation) with the first rotation of least cost.
    fn search<S: Sample>(
        &mut self,
        a: &[S],
        bb: &[S],
        (lo, left): (usize, &RowBounds),
        (hi, right): (usize, &RowBounds),
        bound: f64,
        best: &mut (f64, usize),
    ) {
        if hi - lo < 2 || bound > best.0 {
            return;
        }
        let mid = (lo + hi) / 2;
        let path = self.constrained(a, bb, mid, &left.first, &right.last);
        if path.cost < best.0 || (path.cost == best.0 && mid < best.1) {
            *best = (path.cost, mid);
        }
        let bound_of = |this: &mut Self, from: usize, to: usize, l: &RowBounds, r: &RowBounds| {
            if to - from < 2 {
                f64::INFINITY
            } else if (to - from) * WIDEST_BOUNDED > bb.len() / 2 {
                f64::NEG_INFINITY
            } else {
                this.lower_bound(a, bb, (from + 1, to - 1), &l.first, &r.last)
            }
        };
        let below = bound_of(self, lo, mid, left, &path);
        let above = bound_of(self, mid, hi, &path, right);
        if below <= above {
            self.search(a, bb, (lo, left), (mid, &path), below, best);
            self.search(a, bb, (mid, &path), (hi, right), above, best);
        } else {
            self.search(a, bb, (mid, &path), (hi, right), above, best);
            self.search(a, bb, (lo, left), (mid, &path), below, best);
        }
    }

    fn recurse<S: Sample>(
        &mut self,
        a: &[S],
        bb: &[S],
        (lo, left): (usize, &RowBounds),
        (hi, right): (usize, &RowBounds),
        costs: &mut [f64],
    ) {
        if hi - lo < 2 {
            return;
        }
        let mid = (lo + hi) / 2;
        let path = self.constrained(a, bb, mid, &left.first, &right.last);
        costs[mid] = path.cost;
        self.recurse(a, bb, (lo, left), (mid, &path), costs);
        self.recurse(a, bb, (mid, &path), (hi, right), costs);
    }

    /// Linear DTW of `a` against `bb` (the target written twice) from (0, start) to
    /// (N − 1, start + M − 1), row i restricted to columns `left[i] ..= right[i]`; returns the
    /// optimal path's row bounds and cost.
    fn constrained<S: Sample>(
        &mut self,
        a: &[S],
        bb: &[S],
        start: usize,
        left: &[u32],
        right: &[u32],
    ) -> RowBounds {
        self.fill(a, bb, (start, start), left, right);
        self.backtrack(a.len(), start + bb.len() / 2 - 1)
    }

    /// A lower bound on the cost of every rotation in `starts` (inclusive) whose optimal path
    /// lies in the band `left ..= right`: the cheapest path through the band that may start
    /// at any (0, s) and end at any (N − 1, t + M − 1) with s, t in `starts`, ignoring that
    /// t must equal s. Each rotation's own path is one of those paths, and rounding is
    /// monotone, so the bound holds in floating point too.
    fn lower_bound<S: Sample>(
        &mut self,
        a: &[S],
        bb: &[S],
        starts: (usize, usize),
        left: &[u32],
        right: &[u32],
    ) -> f64 {
        self.fill(a, bb, starts, left, right);
        let m = bb.len() / 2;
        let last = a.len() - 1;
        let (lo, hi, off) = (self.low[last], self.high[last], self.offset[last]);
        let (from, to) = ((starts.0 + m - 1).max(lo), (starts.1 + m - 1).min(hi));
        self.table[off + from - lo..=off + to - lo]
            .iter()
            .copied()
            .fold(f64::INFINITY, min)
    }

    /// Fills the band's table for paths starting at any (0, s), s in `starts` (inclusive),
    /// and ending by column `starts.1 + M − 1`.
    fn fill<S: Sample>(
        &mut self,
        a: &[S],
        bb: &[S],
        starts: (usize, usize),
        left: &[u32],
        right: &[u32],
    ) {
        let n = a.len();
        let m = bb.len() / 2;
        let (start, end) = (starts.0, starts.1 + m - 1);
        self.offset.clear();
        self.low.clear();
        self.high.clear();
        let mut size = 0;
        for i in 0..n {
            let lo = (left[i] as usize).max(start);
            let hi = (right[i] as usize).min(end);
            self.offset.push(size);
            self.low.push(lo);
            self.high.push(hi);
            size += hi + 1 - lo.min(hi + 1);
        }
        // Every cell is written before it is read, so the buffer only grows and is never
        // cleared: refilling it per rotation would cost as much as a third of the search.
        if self.table.len() < size {
            self.table.resize(size, 0.0);
        }
        let penalty = self.penalty;
        let table = &mut self.table;
        for (i, &ai) in a.iter().enumerate() {
            let (lo, hi, off) = (self.low[i], self.high[i], self.offset[i]);
            if i == 0 {
                // A path may start at every column up to starts.1 (and costs are ≥ 0, so
                // starting there beats arriving from the left), then runs along the row.
                let mut acc = 0.0;
                for j in lo..=hi {
                    if j <= starts.1 {
                        acc = 0.0;
                    }
                    acc += ai.cost(bb[j]) + penalty;
                    table[off + j - lo] = acc;
                }
                continue;
            }
            let (plo, phi, poff) = (self.low[i - 1], self.high[i - 1], self.offset[i - 1]);
            // Row bounds only move right as i grows (both come from monotone paths), so
            // plo ≤ lo and phi ≤ hi: the row splits into a stretch with both cells above
            // available and a tail reached only from the left.
            let (done, rest) = table.split_at_mut(off);
            let prev = &done[poff..poff + (phi + 1 - plo)];
            let cur = &mut rest[..hi + 1 - lo];
            let cell = |j: usize| ai.cost(bb[j]) + penalty;
            let above = |j: usize| {
                if j <= phi {
                    prev[j - plo]
                } else {
                    f64::INFINITY
                }
            };
            let mut before = min(
                above(lo),
                if lo > plo {
                    above(lo - 1)
                } else {
                    f64::INFINITY
                },
            ) + cell(lo);
            cur[0] = before;
            let overlap_end = phi.min(hi);
            if lo < overlap_end {
                let diag = &prev[lo - plo..overlap_end - plo];
                let up = &prev[lo + 1 - plo..=overlap_end - plo];
                let costs = &bb[lo + 1..=overlap_end];
                before = fill_run(ai, diag, up, costs, penalty, before, &mut cur[1..]);
            }
            let mut j = overlap_end.max(lo) + 1;
            if j <= hi && j == phi + 1 {
                before = min(before, prev[phi - plo]) + cell(j);
                cur[j - lo] = before;
                j += 1;
            }
            while j <= hi {
                before += cell(j);
                cur[j - lo] = before;
                j += 1;
            }
        }
    }

    /// Walks the optimal path back from (N − 1, end), ties going to the diagonal, then up.
    fn backtrack(&self, n: usize, end: usize) -> RowBounds {
        let value = |i: usize, j: usize| -> f64 {
            if j < self.low[i] || j > self.high[i] {
                f64::INFINITY
            } else {
                self.table[self.offset[i] + j - self.low[i]]
            }
        };
        let mut first = vec![0u32; n];
        let mut last = vec![0u32; n];
        let (mut i, mut j) = (n - 1, end);
        let cost = value(i, j);
        last[i] = j as u32;
        first[i] = j as u32;
        while i > 0 || j > self.low[0] {
            let (ni, nj) = if i == 0 {
                (0, j - 1)
            } else {
                let diagonal = if j > 0 {
                    value(i - 1, j - 1)
                } else {
                    f64::INFINITY
                };
                let up = value(i - 1, j);
                let left = if j > 0 {
                    value(i, j - 1)
                } else {
                    f64::INFINITY
                };
                if diagonal <= up && diagonal <= left {
                    (i - 1, j - 1)
                } else if up <= left {
                    (i - 1, j)
                } else {
                    (i, j - 1)
                }
            };
            if ni != i {
                last[ni] = nj as u32;
            }
            first[ni] = nj as u32;
            (i, j) = (ni, nj);
        }
        RowBounds { first, last, cost }
    }
}
