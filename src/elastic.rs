//! Elastic refinement of DTW maps: the square-root-velocity (SRVF) distance between the
//! outlines themselves, minimised over rotations and reparametrisations near the DTW path.
//!
//! DTW on curvature decides *which* points correspond (the start, the parts) well; between
//! features, where curvature is flat, it places points poorly. This module keeps DTW's
//! decision and moves each point to where the shapes' own geometry puts it, after Srivastava,
//! Klassen, Joshi and Jermyn, ["Shape analysis of elastic curves in Euclidean
//! spaces"](https://doi.org/10.1109/TPAMI.2010.184), IEEE TPAMI 33(7), 2011.
//!
//! # The distance
//!
//! Each outline is scaled to length 1 (translation does not enter: the SRVF only sees
//! derivatives). Its square-root velocity function is q(t) = c′(t) / √|c′(t)|, so ‖q‖² = 1,
//! and the elastic distance of two outlines is
//!
//! d(a, b)² = min over rotations O and reparametrisations γ of ∫ |q_a(t) − O q_b(γ(t)) √γ′(t)|² dt
//! = 2 − 2 max ∫ ⟨q_a(t), O q_b(γ(t))⟩ √γ′(t) dt.
//!
//! # Discretisation
//!
//! The outlines are the polygons through their points, point k at parameter k / N, so q is
//! constant on each edge: √N e_k with e_k = d_k / √|d_k| for the edge vector d_k (of the
//! unit-length polygon). A correspondence is a monotone path of *vertices* (i, j), point i of
//! `a` with point j of `b`, and γ is linear between consecutive vertices. One step
//! (Δi, Δj) of the path from (k, l) then contributes exactly
//!
//! √(Δi Δj) · Σ overlap(p, r) · ⟨e_{k+p}, O e_{l+r}⟩,
//!
//! where the sum runs over the pairs of edges (k + p of `a`, l + r of `b`) that the linear γ
//! lays over each other and `overlap` is the fraction of the step they share. So the score of
//! a path is the SRVF inner product of the two *polygons* under that piecewise-linear γ, with
//! no quadrature error: the discrete problem is the continuous one restricted to γ with
//! vertices on the sample grid. The steps are the coprime (Δi, Δj) with 1 ≤ Δi, Δj ≤ 3
//! (local slopes 1/3 … 3, the small-neighbourhood choice of the paper's dynamic programming),
//! plus (1, 0) and (0, 1), which score 0 (γ′ = 0: a stretch of one outline with no
//! counterpart, in the closure of the reparametrisations). With those two steps DTW's own path,
//! read as a γ, is one of the first pass's candidates.
//!
//! # The alternation
//!
//! Starting from the DTW maps of a pair (which fix the start and the parts):
//!
//! 1. the rotation is the orthogonal Procrustes solution on the points the DTW map matches
//!    (centred; scale does not change an angle);
//! 2. the path is the best one for that rotation, by dynamic programming over the *band*: the
//!    cells of the DTW path (as its two maps give them: each point's run of partners),
//!    widened by [`ElasticOptions::band`] of the target's points on either side in each row. The path is closed, so it is pinned at one vertex of the current
//!    path: the first pass at point 0, later passes alternately half-way round and back, so
//!    no point stays pinned to DTW's choice;
//! 3. the rotation becomes the best one for that path (the closed-form Procrustes solution of
//!    the score above); back to 2, [`ElasticOptions::alternations`] times in all.
//!
//! The current path always passes through the next pass's pin and lies in the band, so no
//! step makes the score worse. Within the band each pass is exact (the optimum over every
//! path through the pin). A pair matched with `--reflections` against the mirror image is
//! refined against that mirror image, so its rotation is improper exactly when DTW chose the
//! reflection; no other pair is ever reflected.
//!
//! Both maps come from the one path, γ and its inverse sampled at the points (a point that is
//! a vertex goes to its vertex, or the middle of a run of vertices; one between vertices to
//! the nearest point of the segment), so m_ba ∘ m_ab is the identity up to rounding.
//!
//! # Complexity
//! Per pair and pass, O(N · W) time and memory for the band's N + 1 rows of W cells, W =
//! 2 · ⌈band · M⌉ + 1 plus the width of DTW's runs, with a constant factor of 9 steps and 21
//! edge pairs per cell (the inner products are tabulated once per pass, O(N · W)); times
//! [`ElasticOptions::alternations`]. At a fixed band fraction W grows with M, so a pair costs
//! O(alternations · band · N · M): the same order as one linear DTW, with a factor
//! 2 · band · alternations = 0.4 on the number of cells by default, and far below the cyclic
//! DTW's O(N · M · log M) (figures in `benches/elastic.rs` and docs/elastic.md). The result
//! depends only on the pair, not on the thread count of [`refine_pairs`].

use crate::planar_fit::WarpBases;
use crate::{ContourMap, Error, MapCollection, PairTable, Progress, Result};
use nalgebra::{Point2, Vector2};
use rayon::prelude::*;
use std::sync::OnceLock;

/// How a pair's DTW maps are refined once the front end is chosen
/// ([`crate::AlignOptions::refine`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Refine {
    /// DTW's maps as they are.
    #[default]
    None,
    /// [`refine_pair`] on every aligned pair, with [`crate::AlignOptions::elastic`].
    Elastic,
}

impl Refine {
    /// Every refinement, in the CLI's order.
    pub const ALL: [Refine; 2] = [Refine::None, Refine::Elastic];

    /// The name the CLI and the outputs use.
    pub fn name(self) -> &'static str {
        match self {
            Refine::None => "none",
            Refine::Elastic => "elastic",
        }
    }
}

/// The default [`ElasticOptions::band`]: 10% of the target's points on either side of the
/// DTW path (26 points at 256), chosen on data/airplanes, planforms 1–5 and the warped tuning
/// set among 0.03–0.15 (docs/elastic.md): planforms gain up to 0.15, warped outlines lose a
/// little of their gain past 0.05.
const DEFAULT_BAND: f64 = 0.1;

/// The default [`ElasticOptions::alternations`]: pinned at point 0, then half-way round, so
/// every point is free in one pass; a third pass changed the error by under 2%.
const DEFAULT_ALTERNATIONS: usize = 2;

/// σ of [`ElasticOptions::with_rotation_field`], a fraction of the points: 10%, the best of
/// 5%, 10% and 20% on glyphs and warped outlines (docs/elastic.md).
const FIELD_SIGMA: f64 = 0.1;

/// The limit of [`ElasticOptions::with_rotation_field`], in degrees: a warp of the families'
/// strengths turns an edge by up to about this much against the whole outline's rotation.
const FIELD_LIMIT_DEGREES: f64 = 30.0;

/// Passes of [`ElasticOptions::with_rotation_field`]: the first under one rotation, the
/// field from the second, each pinned elsewhere; 4 as measured.
const FIELD_ALTERNATIONS: usize = 4;

/// Settings of the elastic refinement ([`refine_pair`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ElasticOptions {
    /// Half-width of the band around the DTW path, as a fraction of the target's points: a
    /// refined point moves at most this far (plus at most 3 points between path vertices)
    /// from the run of points DTW matched it with; at least 2 points. From 0 to 0.5.
    ///
    /// Default value: 0.1 (26 points at 256).
    pub band: f64,
    /// Passes of (path, rotation), from 1 to 16. Each pins the closed path at a different
    /// vertex; the score never decreases from one to the next.
    ///
    /// Default value: 2.
    pub alternations: usize,
    /// Keep a pair's refined maps only where a smooth warp of the plane explains them at
    /// least as well as the DTW maps: their summed [`crate::front_end::warp_residual`] (both
    /// directions) is at most the DTW maps'; the pair keeps its DTW maps otherwise
    /// ([`refine_pairs`]). On outlines bent by a warp the elastic optimum, after one global
    /// rotation, can slide along smooth bends, and the residual tells those pairs; it keeps
    /// 85–95% of the refinements on the tuning families (docs/elastic.md). False keeps every
    /// refinement.
    ///
    /// Default value: true.
    pub warp_check: bool,
    /// The width of the *rotation field*, as a fraction of the source's points: 0 lays `b`
    /// on `a` by one rotation; above 0, from the second pass on, each edge of `a` is matched
    /// under its own rotation, the Procrustes angle of the previous path's edge pairs near it
    /// (weighted by a circular Gaussian of σ = this × N edges), so the match follows the
    /// bends that a warp turns one way here and another there. The score is then no longer
    /// the SRVF distance (`cost` stays the distance under the one rotation). From 0 to 0.5;
    /// [`ElasticOptions::with_rotation_field`] sets the measured setting.
    ///
    /// Default value: 0 (one rotation).
    pub field_sigma: f64,
    /// The rotation field's largest departure from the global rotation, in radians (each
    /// edge's angle is clamped to it), from 0 to π; no effect while
    /// [`ElasticOptions::field_sigma`] is 0.
    ///
    /// Default value: 0.
    pub field_limit: f64,
}

impl Default for ElasticOptions {
    fn default() -> Self {
        ElasticOptions {
            band: DEFAULT_BAND,
            alternations: DEFAULT_ALTERNATIONS,
            warp_check: true,
            field_sigma: 0.0,
            field_limit: 0.0,
        }
    }
}

impl ElasticOptions {
    /// Sets [`ElasticOptions::band`].
    pub fn with_band(mut self, value: f64) -> Self {
        self.band = value;
        self
    }

    /// Sets [`ElasticOptions::alternations`].
    pub fn with_alternations(mut self, value: usize) -> Self {
        self.alternations = value;
        self
    }

    /// Sets [`ElasticOptions::field_sigma`] and [`ElasticOptions::field_limit`] (radians).
    pub fn with_field(mut self, sigma: f64, limit: f64) -> Self {
        self.field_sigma = sigma;
        self.field_limit = limit;
        self
    }

    /// The rotation field as measured (`--refine elastic-field`): σ = 10% of the points,
    /// within ±30°, over 4 passes. Against
    /// one rotation it lowers the final right maps' error on warped outlines and glyphs
    /// (by 6–10%) and raises it a little on planforms, airplanes and font masters
    /// (docs/elastic.md, "How far from the truth"); it costs twice the time.
    pub fn with_rotation_field(self) -> Self {
        self.with_field(FIELD_SIGMA, FIELD_LIMIT_DEGREES.to_radians())
            .with_alternations(FIELD_ALTERNATIONS)
    }

    /// Sets [`ElasticOptions::warp_check`].
    pub fn with_warp_check(mut self, value: bool) -> Self {
        self.warp_check = value;
        self
    }

    /// Checks the values are usable.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for a band or a field σ outside [0, 0.5], a field limit
    /// outside [0, π] or alternations outside 1..=16.
    pub fn validate(&self) -> Result<()> {
        if !(0.0..=0.5).contains(&self.band) {
            return Err(Error::InvalidOption {
                option: "ElasticOptions::band",
                reason: format!("{} is outside 0..=0.5", self.band),
            });
        }
        if !(0.0..=0.5).contains(&self.field_sigma) {
            return Err(Error::InvalidOption {
                option: "ElasticOptions::field_sigma",
                reason: format!("{} is outside 0..=0.5", self.field_sigma),
            });
        }
        if !(0.0..=std::f64::consts::PI).contains(&self.field_limit) {
            return Err(Error::InvalidOption {
                option: "ElasticOptions::field_limit",
                reason: format!("{} is outside 0..=π", self.field_limit),
            });
        }
        if !(1..=16).contains(&self.alternations) {
            return Err(Error::InvalidOption {
                option: "ElasticOptions::alternations",
                reason: format!("{} is outside 1..=16", self.alternations),
            });
        }
        Ok(())
    }

    /// The band's half-width in points for a target of `target_len` points.
    pub fn half_width(&self, target_len: usize) -> usize {
        ((self.band.max(0.0) * target_len as f64).ceil() as usize).max(2)
    }
}

/// The refined alignment of one pair.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticAlignment {
    /// The elastic distance of the unit-length outlines under this alignment,
    /// √(2 − 2 · score) (0 for congruent outlines, at most 2).
    pub cost: f64,
    /// The rotation (radians, counter-clockwise) applied to `b` (to its mirror image when
    /// `reflected`) to lay it on `a`.
    pub rotation: f64,
    /// Whether `b` was matched as its mirror image (the maps reverse orientation).
    pub reflected: bool,
    /// Vertex `(k, l)` of [`ElasticAlignment::path`] matches point `(k + source_shift) mod N`
    /// of `a`.
    pub source_shift: usize,
    /// ... with point `(l + target_shift) mod M` of `b` (of its mirror image, read backwards so
    /// it runs counter-clockwise, when `reflected`: point q there is point M − 1 − q of `b`).
    pub target_shift: usize,
    /// The path's vertices, from (0, 0) to (N, M), each step one of the module's steps.
    pub path: Vec<(u32, u32)>,
    /// N, the points of `a`.
    pub source_len: usize,
    /// M, the points of `b`.
    pub target_len: usize,
}

impl ElasticAlignment {
    /// The maps m_ab (length N) and m_ba (length M) of this alignment.
    pub fn maps(&self) -> (ContourMap, ContourMap) {
        let (n, m) = (self.source_len, self.target_len);
        let forward = sample(&self.path, n, |&(k, l)| (k, l));
        let backward = sample(&self.path, m, |&(k, l)| (l, k));
        let mut ab = vec![0u32; n];
        for (k, &l) in forward.iter().enumerate() {
            let q = (l as usize + self.target_shift) % m;
            let q = if self.reflected { m - 1 - q } else { q };
            ab[(k + self.source_shift) % n] = q as u32;
        }
        let mut ba = vec![0u32; m];
        for (l, &k) in backward.iter().enumerate() {
            let q = (l + self.target_shift) % m;
            let q = if self.reflected { m - 1 - q } else { q };
            ba[q] = ((k as usize + self.source_shift) % n) as u32;
        }
        (ContourMap::new(ab), ContourMap::new(ba))
    }
}

/// γ sampled at the rows 0..len of a vertex path (as `(row, column)` by `key`): a row with
/// vertices goes to the middle of their columns (rounded down), a row between two vertices to
/// the nearest column of the segment (halves rounded up).
fn sample(path: &[(u32, u32)], len: usize, key: impl Fn(&(u32, u32)) -> (u32, u32)) -> Vec<u32> {
    let mut lo = vec![u32::MAX; len];
    let mut hi = vec![0u32; len];
    let mut out = vec![0u32; len];
    for &v in path {
        let (r, c) = key(&v);
        if (r as usize) < len {
            lo[r as usize] = lo[r as usize].min(c);
            hi[r as usize] = hi[r as usize].max(c);
        }
    }
    for pair in path.windows(2) {
        let ((r0, c0), (r1, c1)) = (key(&pair[0]), key(&pair[1]));
        for r in r0 + 1..r1.min(len as u32) {
            let (num, den) = ((r - r0) * (c1 - c0), r1 - r0);
            out[r as usize] = c0 + (2 * num + den) / (2 * den);
        }
    }
    for r in 0..len {
        if lo[r] != u32::MAX {
            out[r] = (lo[r] + hi[r]) / 2;
        }
    }
    out
}

/// One step of the path: (Δi, Δj) and the edge pairs it lays over each other, as
/// `(p, r, weight)` with weight √(Δi Δj) · overlap.
struct Step {
    di: usize,
    dj: i64,
    terms: Vec<(usize, i64, f64)>,
}

/// The largest Δi or Δj of a step.
const MAX_STEP: usize = 3;

/// The module's steps, the diagonal first (it wins ties), then by growing size.
fn steps() -> &'static [Step] {
    static STEPS: OnceLock<Vec<Step>> = OnceLock::new();
    STEPS.get_or_init(|| {
        let mut pairs = vec![(1, 1), (1, 0), (0, 1)];
        for total in 3..=2 * MAX_STEP {
            for di in 1..=MAX_STEP {
                let dj = total.saturating_sub(di);
                if (1..=MAX_STEP).contains(&dj) && gcd(di, dj) == 1 && (di, dj) != (1, 1) {
                    pairs.push((di, dj));
                }
            }
        }
        pairs
            .into_iter()
            .map(|(di, dj)| Step {
                di,
                dj: dj as i64,
                terms: overlaps(di, dj),
            })
            .collect()
    })
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The edge pairs of a (Δi, Δj) step: edge p of `a` covers [p/Δi, (p+1)/Δi] of the step,
/// edge r of `b` [r/Δj, (r+1)/Δj]; each pair's weight is √(Δi Δj) times their common length.
fn overlaps(di: usize, dj: usize) -> Vec<(usize, i64, f64)> {
    if di == 0 || dj == 0 {
        return Vec::new();
    }
    let scale = ((di * dj) as f64).sqrt();
    // Breakpoints in units of 1 / (Δi Δj) of the step.
    let mut cuts: Vec<usize> = (0..=di).map(|p| p * dj).collect();
    cuts.extend((0..=dj).map(|r| r * di));
    cuts.sort_unstable();
    cuts.dedup();
    cuts.windows(2)
        .map(|w| {
            let mid2 = w[0] + w[1]; // twice the midpoint, in units of 1 / (Δi Δj)
            let p = mid2 / (2 * dj);
            let r = mid2 / (2 * di);
            (p, r as i64, scale * (w[1] - w[0]) as f64 / (di * dj) as f64)
        })
        .collect()
}

/// The SRVF of a closed polygon, one vector per edge: e_k = d_k / √(|d_k| L) for the edge
/// d_k = p_{k+1} − p_k and the perimeter L, so Σ |e_k|² = 1; `None` for zero length.
fn edge_srvf(points: &[Point2<f64>]) -> Option<Vec<Vector2<f64>>> {
    let n = points.len();
    let edges: Vec<Vector2<f64>> = (0..n).map(|k| points[(k + 1) % n] - points[k]).collect();
    let length: f64 = edges.iter().map(|d| d.norm()).sum();
    if !(length.is_finite() && length > 0.0) {
        return None;
    }
    Some(
        edges
            .into_iter()
            .map(|d| {
                let norm = d.norm();
                if norm > 0.0 {
                    d / (norm * length).sqrt()
                } else {
                    Vector2::zeros()
                }
            })
            .collect(),
    )
}

/// Edge `lifted mod len` of an SRVF: edges are numbered on round the closed curve.
fn edge(e: &[Vector2<f64>], lifted: i64) -> Vector2<f64> {
    e[lifted.rem_euclid(e.len() as i64) as usize]
}

/// The angle θ maximising Σ w ⟨x, R(θ) y⟩ over the pairs, and that maximum.
fn procrustes(pairs: impl Iterator<Item = (Vector2<f64>, Vector2<f64>, f64)>) -> (f64, f64) {
    let (mut c, mut s) = (0.0, 0.0);
    for (x, y, w) in pairs {
        c += w * x.dot(&y);
        s += w * (x.y * y.x - x.x * y.y);
    }
    (s.atan2(c), c.hypot(s))
}

fn rotate(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// The band: lifted columns `lo[i] ..= hi[i]` of `b` allowed for point i of `a`, i = 0..=N
/// (row N is row 0 a turn later).
struct Band {
    lo: Vec<i64>,
    hi: Vec<i64>,
}

impl Band {
    /// The cells of the path behind the monotone maps `forward` (N images) and `backward`
    /// (M images), widened by `half` columns; `None` when `forward` does not go once round.
    fn around(forward: &[u32], backward: &[u32], half: usize) -> Option<Band> {
        let (n, m) = (forward.len(), backward.len());
        let mi = m as i64;
        let mut lifted = Vec::with_capacity(n);
        let mut at = forward[0] as i64;
        for i in 0..n {
            if i > 0 {
                at += (forward[i] as i64 - forward[i - 1] as i64).rem_euclid(mi);
            }
            lifted.push(at);
        }
        let turn =
            lifted[n - 1] - lifted[0] + (forward[0] as i64 - forward[n - 1] as i64).rem_euclid(mi);
        if turn != mi {
            return None;
        }
        let mut lo = lifted.clone();
        let mut hi = lifted.clone();
        for (j, &i) in backward.iter().enumerate() {
            let i = i as usize;
            if i >= n {
                return None;
            }
            let offset = (j as i64 - forward[i] as i64).rem_euclid(mi);
            let offset = if offset * 2 >= mi {
                offset - mi
            } else {
                offset
            };
            let column = lifted[i] + offset;
            lo[i] = lo[i].min(column);
            hi[i] = hi[i].max(column);
        }
        // Monotone (as the path is), also across row N = row 0 + M, still holding every
        // image of `forward`: the DP's edge table relies on it.
        for i in 1..n {
            lo[i] = lo[i].max(lo[i - 1]);
        }
        lo.push(lo[0] + mi);
        for i in (0..n).rev() {
            lo[i] = lo[i].min(lo[i + 1]);
        }
        hi.push(hi[0] + mi);
        for _ in 0..2 {
            // Twice: the first pass may lower row 0, which row N repeats.
            hi[n] = hi[0] + mi;
            for i in (0..n).rev() {
                hi[i] = hi[i].min(hi[i + 1]);
            }
        }
        let half = half as i64;
        let lo: Vec<i64> = lo.into_iter().map(|c| c - half).collect();
        let hi: Vec<i64> = hi.into_iter().map(|c| c + half).collect();
        debug_assert!((0..n).all(|i| lo[i] <= lo[i + 1] && hi[i] <= hi[i + 1]));
        debug_assert!((0..n).all(|i| lo[i] <= lifted[i] && lifted[i] <= hi[i]));
        Some(Band { lo, hi })
    }
}

/// One pass's result: the path in the band's frame (row i of `a`, lifted column of `b`),
/// pinned at `(row, column)`, and its score.
struct Pass {
    row: usize,
    column: i64,
    vertices: Vec<(usize, i64)>,
}

/// Scratch space of the dynamic programming, reused across passes and pairs.
#[derive(Default)]
struct Scratch {
    score: Vec<f64>,
    back: Vec<u8>,
    start: Vec<usize>,
    lo: Vec<i64>,
    hi: Vec<i64>,
    gram: Vec<f64>,
    gram_start: Vec<usize>,
    columns: Vec<Vector2<f64>>,
    candidates: Vec<f64>,
}

/// The best path through the band pinned at vertex `(row, column)` for `b` rotated by
/// `angle`: the rows are renumbered to start at `row`, the DP runs from (0, column) to
/// (N, column + M). `None` when no path fits the band.
fn best_path(
    ea: &[Vector2<f64>],
    eb: &[Vector2<f64>],
    band: &Band,
    (row, column): (usize, i64),
    angle: f64,
    local: Option<&[f64]>,
    scratch: &mut Scratch,
) -> Option<Pass> {
    let (n, m) = (ea.len(), eb.len());
    let mi = m as i64;
    let Scratch {
        score,
        back,
        start,
        lo,
        hi,
        gram,
        gram_start,
        columns,
        candidates,
    } = scratch;
    lo.clear();
    hi.clear();
    start.clear();
    let mut cells = 0usize;
    for k in 0..=n {
        let i = row + k;
        let (l, h) = if i >= n {
            (band.lo[i - n] + mi, band.hi[i - n] + mi)
        } else {
            (band.lo[i], band.hi[i])
        };
        lo.push(l);
        hi.push(h.max(l - 1));
        start.push(cells);
        cells += (hi[k] - lo[k] + 1) as usize;
    }
    if column < lo[0] || column > hi[0] {
        return None;
    }
    // The edge pairs a step into row k, column c can lay over each other are those of rows
    // k − 3 … k − 1 and columns c − 3 … c − 1; the band being monotone, edge row k′ needs
    // columns lo[k′] − 3 … hi[k′] + 2 only. Their inner products, once per pass.
    let pad = MAX_STEP as i64;
    let first = lo[0] - pad;
    let last = hi[n] + pad;
    columns.clear();
    columns.extend((first..=last).map(|c| rotate(edge(eb, c), angle)));
    gram_start.clear();
    gram.clear();
    for k in 0..n {
        gram_start.push(gram.len());
        let e = ea[(row + k) % n];
        let e = local.map_or(e, |d| rotate(e, -d[(row + k) % n]));
        let from = (lo[k] - pad - first) as usize;
        let to = (hi[k] + pad - 1 - first) as usize;
        gram.extend(columns[from..=to].iter().map(|c| e.dot(c)));
    }
    score.clear();
    score.resize(cells, f64::NEG_INFINITY);
    back.clear();
    back.resize(cells, u8::MAX);
    score[(column - lo[0]) as usize] = 0.0;
    let steps = steps();
    for k in 0..=n {
        let (row_lo, row_hi, here) = (lo[k], hi[k], start[k]);
        // Steps from earlier rows, one at a time over the whole row (the same order on every
        // cell, so ties go to the earlier step); a cell's edge pairs sit at fixed offsets
        // from its column in the edge table.
        for (s, step) in steps
            .iter()
            .enumerate()
            .filter(|(_, s)| s.di > 0 && s.di <= k)
        {
            let pk = k - step.di;
            let from = row_lo.max(lo[pk] + step.dj);
            let to = row_hi.min(hi[pk] + step.dj);
            if from > to {
                continue;
            }
            // All the row's candidates through this step, then keep the better.
            let prev = (start[pk] as i64 - lo[pk] - step.dj + from) as usize;
            let width = (to - from + 1) as usize;
            candidates.clear();
            candidates.extend_from_slice(&score[prev..prev + width]);
            for &(p, r, w) in &step.terms {
                let edge_row = pk + p;
                let at = gram_start[edge_row] as i64 - (lo[edge_row] - pad) + r - step.dj + from;
                let products = &gram[at as usize..at as usize + width];
                for (value, g) in candidates.iter_mut().zip(products) {
                    *value += w * g;
                }
            }
            let cell = here + (from - row_lo) as usize;
            let cells = score[cell..cell + width].iter_mut();
            for ((best, arg), &value) in cells.zip(&mut back[cell..cell + width]).zip(&*candidates)
            {
                if value > *best {
                    *best = value;
                    *arg = s as u8;
                }
            }
        }
        // Then (0, 1), along the row.
        let flat = steps
            .iter()
            .position(|s| s.di == 0)
            .expect("the steps include (0, 1)");
        for c in row_lo + 1..=row_hi {
            let cell = here + (c - row_lo) as usize;
            if score[cell - 1] > score[cell] {
                score[cell] = score[cell - 1];
                back[cell] = flat as u8;
            }
        }
    }
    let end = column + mi;
    if end < lo[n] || end > hi[n] || score[start[n] + (end - lo[n]) as usize] == f64::NEG_INFINITY {
        return None;
    }
    let mut vertices = vec![(n, end)];
    let (mut k, mut c) = (n, end);
    while (k, c) != (0, column) {
        let step = &steps[back[start[k] + (c - lo[k]) as usize] as usize];
        k -= step.di;
        c -= step.dj;
        vertices.push((k, c));
    }
    vertices.reverse();
    Some(Pass {
        row,
        column,
        vertices,
    })
}

/// The edge pairs a path lays over each other, as `(edge of a, edge of b, weight)` with both
/// edges lifted (the band's frame); the path in the pinned frame of `pass`.
fn path_terms(pass: &Pass) -> impl Iterator<Item = (i64, i64, f64)> + '_ {
    let steps = steps();
    pass.vertices.windows(2).flat_map(move |w| {
        let ((k0, c0), (k1, c1)) = (w[0], w[1]);
        let step = steps
            .iter()
            .find(|s| s.di == k1 - k0 && s.dj == c1 - c0)
            .expect("a path's steps are the module's");
        step.terms
            .iter()
            .map(move |&(p, r, weight)| ((pass.row + k0 + p) as i64, c0 + r, weight))
    })
}

/// Each edge of `a`'s departure from the global rotation `angle` under the rotation field
/// ([`ElasticOptions::field_sigma`]): the Procrustes
/// angle of the path's edge pairs near it (a circular Gaussian of σ = field_sigma · N edges),
/// clamped to ±field_limit.
fn rotation_field(
    ea: &[Vector2<f64>],
    eb: &[Vector2<f64>],
    pass: &Pass,
    angle: f64,
    options: &ElasticOptions,
) -> Vec<f64> {
    let n = ea.len();
    let (mut c, mut s) = (vec![0.0; n], vec![0.0; n]);
    for (i, j, w) in path_terms(pass) {
        let (x, y) = (edge(ea, i), edge(eb, j));
        let k = i.rem_euclid(n as i64) as usize;
        c[k] += w * x.dot(&y);
        s[k] += w * (x.y * y.x - x.x * y.y);
    }
    let sigma = (options.field_sigma * n as f64).max(0.5);
    let reach = ((3.0 * sigma).ceil() as usize).min(n / 2);
    let kernel: Vec<f64> = (0..=reach)
        .map(|d| (-(d as f64).powi(2) / (2.0 * sigma * sigma)).exp())
        .collect();
    (0..n)
        .map(|k| {
            let (mut cs, mut ss) = (0.0, 0.0);
            for d in -(reach as i64)..=reach as i64 {
                let at = (k as i64 + d).rem_euclid(n as i64) as usize;
                let w = kernel[d.unsigned_abs() as usize];
                cs += w * c[at];
                ss += w * s[at];
            }
            let theta = ss.atan2(cs) - angle;
            let theta = (theta + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            theta.clamp(-options.field_limit, options.field_limit)
        })
        .collect()
}

/// Refines one pair's DTW maps elastically (the method: `docs/elastic.md`).
///
/// # Arguments
/// * `a`, `b` — the two outlines' points (closed, any lengths N, M ≥ 3; the pipeline's are
///   equally spaced by arc length and counter-clockwise).
/// * `forward`, `backward` — the pair's DTW maps m_ab and m_ba, as
///   [`crate::dtw::Alignment::maps`] gives them (monotone, once round).
/// * `reflected` — whether the maps reverse orientation (DTW matched `b`'s mirror image).
///
/// # Returns
/// The refined alignment, or `None` when the maps are not one monotone alignment of that
/// orientation or an outline has zero length (then the DTW maps are best kept).
///
/// # Complexity
/// Per pass O(N · W) time and memory for a band of W cells per row (W about
/// 2 · ⌈band · M⌉ + 1), times [`ElasticOptions::alternations`]: O(alternations · band · N · M)
/// at a fixed band fraction (figures in docs/elastic.md).
pub fn refine_pair(
    a: &[Point2<f64>],
    b: &[Point2<f64>],
    forward: &ContourMap,
    backward: &ContourMap,
    reflected: bool,
    options: &ElasticOptions,
) -> Option<ElasticAlignment> {
    refine_with(
        a,
        b,
        forward,
        backward,
        reflected,
        options,
        &mut Scratch::default(),
    )
}

fn refine_with(
    a: &[Point2<f64>],
    b: &[Point2<f64>],
    forward: &ContourMap,
    backward: &ContourMap,
    reflected: bool,
    options: &ElasticOptions,
    scratch: &mut Scratch,
) -> Option<ElasticAlignment> {
    let (n, m) = (a.len(), b.len());
    if n < 3 || m < 3 || forward.len() != n || backward.len() != m {
        return None;
    }
    if forward.image().iter().any(|&q| q as usize >= m)
        || backward.image().iter().any(|&p| p as usize >= n)
    {
        return None;
    }
    // Against a mirror image, work on it: x ↦ −x, read backwards to run counter-clockwise.
    let (b, forward, backward): (Vec<Point2<f64>>, Vec<u32>, Vec<u32>) = if reflected {
        let last = m as u32 - 1;
        (
            (0..m)
                .map(|q| {
                    let p = b[m - 1 - q];
                    Point2::new(-p.x, p.y)
                })
                .collect(),
            forward.image().iter().map(|&q| last - q).collect(),
            (0..m).map(|q| backward.image()[m - 1 - q]).collect(),
        )
    } else {
        (
            b.to_vec(),
            forward.image().to_vec(),
            backward.image().to_vec(),
        )
    };
    let ea = edge_srvf(a)?;
    let eb = edge_srvf(&b)?;
    let band = Band::around(&forward, &backward, options.half_width(m))?;
    // The first rotation: Procrustes on the centred points DTW matches.
    let centre =
        |p: &[Point2<f64>]| p.iter().map(|q| q.coords).sum::<Vector2<f64>>() / p.len() as f64;
    let (ca, cb) = (centre(a), centre(&b));
    let (mut angle, _) =
        procrustes((0..n).map(|i| (a[i].coords - ca, b[forward[i] as usize].coords - cb, 1.0)));
    let mut pin = (0usize, forward[0] as i64);
    let mut result: Option<(Pass, f64)> = None;
    let mut local: Option<Vec<f64>> = None;
    for pass_number in 0..options.alternations.max(1) {
        let Some(pass) = best_path(&ea, &eb, &band, pin, angle, local.as_deref(), scratch) else {
            break;
        };
        let (next_angle, score) =
            procrustes(path_terms(&pass).map(|(i, j, w)| (edge(&ea, i), edge(&eb, j), w)));
        angle = next_angle;
        if options.field_sigma > 0.0 {
            local = Some(rotation_field(&ea, &eb, &pass, angle, options));
        }
        // The next pin: the first vertex at or after the next target row, cyclically.
        let target = if pass_number % 2 == 0 { n / 2 } else { 0 };
        let &(k, c) = pass
            .vertices
            .iter()
            .min_by_key(|&&(k, _)| (pass.row + k + n - target) % n)
            .expect("a path has vertices");
        let i = pass.row + k;
        pin = if i >= n {
            (i - n, c - m as i64)
        } else {
            (i, c)
        };
        result = Some((pass, score));
    }
    let (pass, score) = result?;
    let mi = m as i64;
    let target_shift = pass.column.rem_euclid(mi) as usize;
    let path = pass
        .vertices
        .iter()
        .map(|&(k, c)| (k as u32, (c - pass.column) as u32))
        .collect();
    Some(ElasticAlignment {
        cost: (2.0 - 2.0 * score).max(0.0).sqrt(),
        rotation: angle,
        reflected,
        source_shift: pass.row,
        target_shift,
        path,
        source_len: n,
        target_len: m,
    })
}

/// The elastic refinement of a collection's maps ([`refine_pairs`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// The maps: each pair's refined maps where they were kept, its input maps elsewhere.
    pub maps: MapCollection,
    /// Each aligned pair's elastic distance after the refinement
    /// ([`ElasticAlignment::cost`]), the same both ways, whether or not its refined maps were
    /// kept; NaN for a pair whose maps could not be refined.
    pub costs: PairTable<f64>,
    /// Whether each aligned pair's maps are the refined ones (false where
    /// [`ElasticOptions::warp_check`] kept the input maps, or the maps could not be refined).
    pub refined: PairTable<bool>,
}

impl Refinement {
    /// How many unordered pairs kept their refined maps.
    pub fn refined_pairs(&self) -> usize {
        self.refined.values().filter(|&&r| r).count() / 2
    }
}

/// One unordered pair's refinement: its elastic cost and, where the pair keeps them, its
/// refined maps both ways.
type RefinedPair = (f64, Option<(ContourMap, ContourMap)>);

/// [`refine_pair`] on every aligned pair of `maps`, in parallel: each unordered pair {i, j},
/// i < j, is refined once from m_ij and m_ji (against the mirror image where the maps reverse
/// orientation, which only [`crate::AlignOptions::reflections`] allows) and both maps come
/// from its path. Under [`ElasticOptions::warp_check`] a pair keeps its refined maps only
/// where their summed warp residual is at most that of its input maps; a pair whose maps
/// cannot be refined keeps them too. `points[i]` are shape i's points; `progress` advances by
/// one per unordered pair.
///
/// # Complexity
/// One [`refine_pair`] per unordered pair, plus four warp residuals (O(N) each, the shapes'
/// bases of warps computed once) under the check. The result does not depend on the thread
/// count.
pub fn refine_pairs(
    points: &[&[Point2<f64>]],
    maps: &MapCollection,
    options: &ElasticOptions,
    progress: &dyn Progress,
) -> Refinement {
    let pairs: Vec<(usize, usize)> = maps
        .pairs()
        .filter(|&(i, j)| i < j && maps.get(j, i).is_some())
        .collect();
    let bases = options.warp_check.then(|| WarpBases::of(points));
    let refined: Vec<Option<RefinedPair>> = pairs
        .par_iter()
        .map_init(Scratch::default, |scratch, &(i, j)| {
            let forward = maps.get(i, j).expect("listed pairs have maps");
            let backward = maps.get(j, i).expect("listed pairs have maps both ways");
            let reflected = !forward.preserves_orientation(points[j].len());
            let result = refine_with(
                points[i], points[j], forward, backward, reflected, options, scratch,
            )
            .map(|alignment| {
                let (ab, ba) = alignment.maps();
                let keep = bases.as_ref().is_none_or(|bases| {
                    let residual = |ab: &ContourMap, ba: &ContourMap| {
                        bases.residual(i, j, ab) + bases.residual(j, i, ba)
                    };
                    residual(&ab, &ba) <= residual(forward, backward)
                });
                (alignment.cost, keep.then_some((ab, ba)))
            });
            progress.advance(1);
            result
        })
        .collect();
    let mut out = maps.clone();
    let mut costs = PairTable::new(maps.shape_count());
    let mut kept = PairTable::new(maps.shape_count());
    for (&(i, j), result) in pairs.iter().zip(refined) {
        let (cost, maps) = result.unwrap_or((f64::NAN, None));
        let used = maps.is_some();
        if let Some((ab, ba)) = maps {
            out.insert(i, j, ab).expect("refined maps fit");
            out.insert(j, i, ba).expect("refined maps fit");
        }
        for (s, t) in [(i, j), (j, i)] {
            costs.insert(s, t, cost);
            kept.insert(s, t, used);
        }
    }
    Refinement {
        maps: out,
        costs,
        refined: kept,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_overlaps_cover_each_step_once() {
        for step in steps() {
            let total: f64 = step.terms.iter().map(|t| t.2).sum();
            let expected = if step.di == 0 || step.dj == 0 {
                0.0
            } else {
                ((step.di as i64 * step.dj) as f64).sqrt()
            };
            assert!((total - expected).abs() < 1e-12, "{} {}", step.di, step.dj);
            for &(p, r, _) in &step.terms {
                assert!(p < step.di && r < step.dj);
            }
        }
        assert_eq!(steps().len(), 9);
        // (2, 3): a's edges [0, 1/2], [1/2, 1]; b's [0, 1/3], [1/3, 2/3], [2/3, 1].
        let s = steps().iter().find(|s| s.di == 2 && s.dj == 3).unwrap();
        let w = 6f64.sqrt();
        let expected = [
            (0, 0, w / 3.0),
            (0, 1, w / 6.0),
            (1, 1, w / 6.0),
            (1, 2, w / 3.0),
        ];
        assert_eq!(s.terms.len(), 4);
        for (t, e) in s.terms.iter().zip(expected) {
            assert_eq!((t.0, t.1), (e.0, e.1));
            assert!((t.2 - e.2).abs() < 1e-12);
        }
    }

    #[test]
    fn srvf_of_a_polygon_has_unit_norm() {
        let square = [
            Point2::new(0.0, 0.0),
            Point2::new(3.0, 0.0),
            Point2::new(3.0, 1.0),
            Point2::new(0.0, 1.0),
        ];
        let e = edge_srvf(&square).unwrap();
        let norm: f64 = e.iter().map(|v| v.norm_squared()).sum();
        assert!((norm - 1.0).abs() < 1e-12);
        // Edge 1: d / √(|d| L) with d = (0, 1), L = 8; a turn on, the same edge.
        let v = edge(&e, 1);
        assert!(v.x.abs() < 1e-12 && (v.y - 1.0 / 8f64.sqrt()).abs() < 1e-12);
        assert_eq!(edge(&e, 5), v);
        assert_eq!(edge(&e, -3), v);
        assert!(edge_srvf(&[Point2::origin(); 4]).is_none());
    }

    #[test]
    fn procrustes_finds_a_known_rotation() {
        let xs = [
            Vector2::new(1.0, 0.0),
            Vector2::new(0.3, 2.0),
            Vector2::new(-1.0, 0.5),
        ];
        let (angle, _) = procrustes(xs.iter().map(|&x| (x, rotate(x, -0.7), 1.0)));
        assert!((angle - 0.7).abs() < 1e-12);
    }

    #[test]
    fn orientation_tells_reflection() {
        let straight = ContourMap::new(vec![3, 4, 5, 0, 1, 2]);
        let mirrored = ContourMap::new(vec![3, 2, 1, 0, 5, 4]);
        assert!(straight.preserves_orientation(6));
        assert!(!mirrored.preserves_orientation(6));
    }

    /// The score of one step from vertex (k, c) for `b` turned by `angle`, from the vectors.
    fn step_score(
        ea: &[Vector2<f64>],
        eb: &[Vector2<f64>],
        (k, c): (usize, i64),
        step: &Step,
        angle: f64,
    ) -> f64 {
        step.terms
            .iter()
            .map(|&(p, r, w)| w * ea[k + p].dot(&rotate(edge(eb, c + r), angle)))
            .sum()
    }

    #[test]
    fn each_pass_is_exact_within_its_band() {
        // Every path through the band from the pin, enumerated, against the DP.
        let n = 8;
        let wobble = |k: usize, f: f64| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            Point2::new(
                (1.0 + 0.3 * (3.0 * t + f).cos()) * t.cos(),
                (1.0 + 0.2 * (2.0 * t).sin()) * t.sin(),
            )
        };
        let a: Vec<Point2<f64>> = (0..n).map(|k| wobble(k, 0.0)).collect();
        let b: Vec<Point2<f64>> = (0..n).map(|k| wobble(k, 1.3)).collect();
        let (ea, eb) = (edge_srvf(&a).unwrap(), edge_srvf(&b).unwrap());
        let identity: Vec<u32> = (0..n as u32).collect();
        let band = Band::around(&identity, &identity, 2).unwrap();
        let angle = 0.3;
        fn search(
            at: (usize, i64),
            end: (usize, i64),
            band: &Band,
            score: &mut dyn FnMut((usize, i64), &Step) -> f64,
        ) -> f64 {
            if at == end {
                return 0.0;
            }
            let mut best = f64::NEG_INFINITY;
            for step in steps() {
                let next = (at.0 + step.di, at.1 + step.dj);
                if next.0 > end.0 || next.1 < band.lo[next.0] || next.1 > band.hi[next.0] {
                    continue;
                }
                let here = score(at, step);
                best = best.max(here + search(next, end, band, score));
            }
            best
        }
        for pin in [0i64, 1, -2] {
            let mut score = |at: (usize, i64), step: &Step| step_score(&ea, &eb, at, step, angle);
            let brute = search((0, pin), (n, pin + n as i64), &band, &mut score);
            let pass = best_path(
                &ea,
                &eb,
                &band,
                (0, pin),
                angle,
                None,
                &mut Scratch::default(),
            )
            .unwrap();
            let dp: f64 = pass
                .vertices
                .windows(2)
                .map(|w| {
                    let step = steps()
                        .iter()
                        .find(|s| s.di == w[1].0 - w[0].0 && s.dj == w[1].1 - w[0].1)
                        .unwrap();
                    step_score(&ea, &eb, w[0], step, angle)
                })
                .sum();
            assert!(brute.is_finite());
            assert!(
                (dp - brute).abs() < 1e-12,
                "pin {pin}: DP {dp}, every path {brute}"
            );
            assert!(pass
                .vertices
                .iter()
                .all(|&(k, c)| band.lo[k] <= c && c <= band.hi[k]));
        }
    }

    #[test]
    fn sampling_a_path_rounds_to_the_nearest_point() {
        // (0,0) → (2,1) → (3,3): row 1 lies half-way along the first step.
        let path = [(0, 0), (2, 1), (3, 3)];
        assert_eq!(sample(&path, 3, |&v| v), vec![0, 1, 1]);
        assert_eq!(sample(&path, 3, |&(k, l)| (l, k)), vec![0, 2, 3]);
    }
}
