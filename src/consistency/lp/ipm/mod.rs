//! A dedicated interior-point solver for the covering LP of Problem 2.
//!
//! The LP is `minimize wᵀx subject to Ax ≥ b, x ≥ 0`, where every row of `A` holds three ones
//! (the three edges of a triangle) and `b > 0`. It has few variables (one per edge, n²/2 for a
//! complete collection) and many rows (one per triangle, up to n³/6), which is exactly the shape
//! a primal–dual interior-point method handles well when its Newton systems are reduced to the
//! *edge space*: with `D = Y S⁻¹` (row duals over row slacks) every step solves
//!
//! ```text
//! M dx = r,    M = Aᵀ D A + X⁻¹ Z,
//! ```
//!
//! a symmetric positive definite matrix of the size of the edge set. `M` is assembled by
//! scattering each row's 3 × 3 outer product (O(rows), never touching `A` as a matrix), and
//! factorised at most once per iteration with faer's blocked, parallel Cholesky; the
//! predictor, the corrector and the refinement steps all reuse that factor, so one iteration
//! costs at most one factorisation (about nv³/3 flops) plus a few O(rows + nv²) passes.
//!
//! The method is Mehrotra's predictor–corrector with up to two of Gondzio's centrality
//! correctors and separate primal and dual step lengths, started from a point that is primal
//! and dual feasible (x = 1 covers every row of the scaled problem; y is chosen so that
//! Aᵀy ≤ w/2), on a problem scaled so that max b = max w = 1. It stops when the relative duality
//! gap and both relative infeasibilities are below [`IpmOptions::tolerance`] (1e-9), or when
//! round-off stalls the gap within ten times that, so the objective agrees with the true
//! optimum to about that tolerance (measured: 1e-11 against Clarabel on DTW instances).
//!
//! No factor at first: in the first iterations the row weights are nearly uniform, and M
//! scaled to a unit diagonal is close to (n − 2)·I plus the adjacency of the edges' line
//! graph, whose eigenvalues (3n − 6, 2n − 6, n − 4) give a condition number of about 3. So
//! conjugate gradients in f64 preconditioned by M's diagonal alone solve it in tens of steps of
//! one pass over the rows each, against nv³/3 flops for a factorisation. They run while an
//! iteration needs fewer steps than half a factorisation's time (`normal::ROW_PASS_FLOPS`); at
//! n = 100 that is the first 7 of ~24 iterations.
//!
//! Mixed precision next: while the iterate is still far from the optimum, M is well
//! conditioned once scaled to a unit diagonal, so it is factorised in f32 (twice the flop rate
//! of f64, half the memory traffic) and the f32 factor only preconditions conjugate gradients
//! run in f64 against the exact M (from the rows, O(rows) per product). When the f32 factor
//! breaks down or CG needs more than `normal::MAX_CG` steps, M is factorised in f64 from then on.
//!
//! Late in the iteration the row weights spread over many orders of magnitude and M is
//! dominated by the few rows near activity (about one per variable: the optimum is a vertex).
//! Then the sparse f64 factor of those rows' part of M, with the other rows' weight moved onto
//! the diagonal, preconditions the same conjugate gradients ([`Normal::factor_partial`]); at
//! n = 100 it replaces every f64 factorisation and a few f32 ones, and a solve takes 5–8 s
//! instead of 8–14 s.
//!
//! Sparse map graphs (`--neighbors`) give an M whose Cholesky factor stays sparse; then M is
//! assembled on its fixed pattern and factorised by faer's supernodal sparse Cholesky in f64
//! instead (`SparseNormal`).
//!
//! The files beside this one: `normal/` holds the normal equations and how each iteration
//! solves them, one strategy a file (`jacobi.rs`: no factor, the diagonal; `single.rs`: the
//! f32 factor; `partial.rs`: the sparse factor of the dominant rows; `double.rs`: the f64
//! factor); `sparse.rs` the sparse Cholesky of M.
//!
//! Everything but the factorisations runs sequentially in a fixed order, the triangular solves
//! included (faer's parallel solve of one right-hand side splits its sums across threads: at
//! 630 variables it changed the last bits between one and two threads), and faer's Cholesky
//! partitions its work without splitting any dot product across threads, so the result is
//! bitwise the same for any rayon thread count.

// The iteration updates up to eight parallel arrays per index; indexed loops say that more
// plainly than nested zips.
#![allow(clippy::needless_range_loop)]

mod normal;
mod sparse;

pub(crate) use sparse::normal_fill;

use crate::{Error, Result};
use normal::{Normal, RESIDUAL_OVER_MU};

/// Settings of the interior-point method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct IpmOptions {
    /// Stop when the relative duality gap and the relative primal and dual infeasibilities are
    /// all below this.
    pub tolerance: f64,
    /// Give up (with an error) after this many iterations.
    pub max_iterations: usize,
    /// Most Gondzio centrality correctors per iteration.
    pub correctors: usize,
    /// Factorise M sparsely when that pays ([`sparse::SparseNormal::worth_it`]); false always
    /// factorises it dense (for tests comparing the two).
    pub allow_sparse: bool,
    /// Late in the iteration, precondition with the sparse factor of M's dominant rows
    /// ([`Normal::factor_partial`]) when it pays; false always uses dense factors (for tests
    /// comparing the two).
    pub allow_partial: bool,
    /// Early in the iteration, solve the dense normal equations by conjugate gradients
    /// preconditioned by their diagonal, without factorising, while that is cheaper
    /// ([`Normal::factor`]); false always factorises (for tests comparing the two).
    pub allow_jacobi: bool,
    /// Most memory the dense normal equations may take (M in f64 and in f32: 12 bytes an
    /// entry); a larger LP fails with advice to use a sparse graph instead of failing to
    /// allocate. The default, 16 GB, is about 36,500 variables, the complete graph of 270
    /// shapes, where every interior-point iteration would factorise for 2–4 minutes on 2 cores
    /// (0.3 s in f32 and 0.6 s in f64 at 4,950 variables, growing as the cube).
    pub dense_limit_bytes: f64,
    /// From this many variables on, a sparse M's factor is ordered by nested dissection where
    /// that takes fewer flops than AMD ([`sparse::NESTED_DISSECTION_MIN_VARIABLES`]; lower
    /// in tests).
    pub nested_dissection_from: usize,
}

impl Default for IpmOptions {
    fn default() -> Self {
        IpmOptions {
            tolerance: 1e-9,
            max_iterations: 100,
            correctors: 2,
            allow_sparse: true,
            allow_partial: true,
            allow_jacobi: true,
            dense_limit_bytes: 16e9,
            nested_dissection_from: sparse::NESTED_DISSECTION_MIN_VARIABLES,
        }
    }
}

/// What the interior-point method returns.
#[derive(Debug, Clone)]
pub(crate) struct IpmSolution {
    /// The primal optimum x (in the problem's own units, not clipped).
    pub x: Vec<f64>,
    /// Row duals y at the optimum (in the problem's own units).
    #[allow(dead_code)]
    pub y: Vec<f64>,
    /// Interior-point iterations (at most one Cholesky factorisation each).
    #[allow(dead_code)]
    pub iterations: usize,
    /// Whether M was factorised sparsely.
    #[allow(dead_code)]
    pub sparse: bool,
    /// Iterations preconditioned by the partial factor of M's dominant rows.
    #[allow(dead_code)]
    pub partials: usize,
    /// Iterations preconditioned by M's diagonal alone.
    #[allow(dead_code)]
    pub jacobis: usize,
    /// Whether the sparse factor was in nested-dissection order.
    #[allow(dead_code)]
    pub nested_dissection: bool,
}

/// The scaled LP, with its rows' edges sorted increasingly.
struct Scaled {
    /// Objective weights over max w.
    w: Vec<f64>,
    /// Each row's three edges, increasing.
    rows: Vec<[u32; 3]>,
    /// Right-hand sides over max b.
    b: Vec<f64>,
}

impl Scaled {
    /// out = A v (one sum of three entries per row).
    fn mul(&self, v: &[f64], out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.rows) {
            *o = v[r[0] as usize] + v[r[1] as usize] + v[r[2] as usize];
        }
    }

    /// out = diag(M) = diag + Σ_rows d_γ over each edge's rows, summed from `diag` in row
    /// order (the f32, partial and Jacobi paths all scale by it).
    fn m_diagonal(&self, d: &[f64], diag: &[f64], out: &mut [f64]) {
        out.copy_from_slice(diag);
        for (&d, r) in d.iter().zip(&self.rows) {
            for &e in r {
                out[e as usize] += d;
            }
        }
    }

    /// out = Aᵀ u (each row's value scattered onto its three edges, in row order).
    fn mul_t(&self, u: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (&u, r) in u.iter().zip(&self.rows) {
            for &e in r {
                out[e as usize] += u;
            }
        }
    }
}

/// Buffers of one solve, allocated once.
struct Work {
    /// x, z: per variable; s, y: per row.
    x: Vec<f64>,
    z: Vec<f64>,
    s: Vec<f64>,
    y: Vec<f64>,
    /// Residuals: r_p = b − Ax + s (rows), r_d = w − Aᵀy − z (variables).
    rp: Vec<f64>,
    rd: Vec<f64>,
    /// D = y / s (rows) and X⁻¹Z (variables): the weights of `M`.
    d: Vec<f64>,
    diag: Vec<f64>,
    /// The affine (predictor) direction, then the combined direction.
    dx: Vec<f64>,
    ds: Vec<f64>,
    dy: Vec<f64>,
    dz: Vec<f64>,
    ax: Vec<f64>,
    az: Vec<f64>,
    ay: Vec<f64>,
    as_: Vec<f64>,
    /// Complementarity right-hand sides of the Newton system.
    rxz: Vec<f64>,
    rsy: Vec<f64>,
    /// Scratch per row and per variable.
    row_tmp: Vec<f64>,
    var_tmp: Vec<f64>,
    rhs: Vec<f64>,
}

/// The correction Gondzio's corrector adds to a complementarity product `v` that a trial step
/// would leave outside [0.1, 10] × `target`.
fn centring(v: f64, target: f64) -> f64 {
    if v < 0.1 * target {
        0.1 * target - v
    } else if v > 10.0 * target {
        (10.0 * target - v).max(-10.0 * target)
    } else {
        0.0
    }
}

impl Work {
    /// The largest primal and dual steps along (dx, ds) and (dz, dy) that keep x, s, z, y ≥ 0.
    fn max_steps(&self) -> (f64, f64) {
        (
            max_step(&self.x, &self.dx).min(max_step(&self.s, &self.ds)),
            max_step(&self.z, &self.dz).min(max_step(&self.y, &self.dy)),
        )
    }
}

/// Largest α ≤ 1 with v + α dv ≥ 0.
fn max_step(v: &[f64], dv: &[f64]) -> f64 {
    v.iter()
        .zip(dv)
        .filter(|(_, &d)| d < 0.0)
        .map(|(&v, &d)| -v / d)
        .fold(1.0, f64::min)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm_inf(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Solves `minimize wᵀx s.t. x_a + x_b + x_c ≥ b_γ for every row γ = ([a, b, c], b_γ), x ≥ 0`
/// with `b_γ > 0` and `w > 0`.
///
/// # Errors
/// [`Error::Lp`] when the iteration limit is reached or the normal equations break down.
pub(crate) fn solve(
    weights: &[f64],
    rows: &[([usize; 3], f64)],
    options: &IpmOptions,
) -> Result<IpmSolution> {
    let nv = weights.len();
    let m = rows.len();
    if m == 0 {
        return Ok(IpmSolution {
            x: vec![0.0; nv],
            y: Vec::new(),
            iterations: 0,
            sparse: false,
            partials: 0,
            jacobis: 0,
            nested_dissection: false,
        });
    }
    let w_scale = weights.iter().copied().fold(0.0, f64::max);
    let b_scale = rows.iter().map(|r| r.1).fold(0.0, f64::max);
    if !(w_scale > 0.0 && b_scale > 0.0 && w_scale.is_finite() && b_scale.is_finite()) {
        return Err(Error::Lp(
            "weights and right-hand sides must be positive".into(),
        ));
    }
    let lp = Scaled {
        w: weights.iter().map(|w| w / w_scale).collect(),
        rows: rows
            .iter()
            .map(|(r, _)| {
                let mut r = r.map(|e| e as u32);
                r.sort_unstable();
                r
            })
            .collect(),
        b: rows.iter().map(|r| r.1 / b_scale).collect(),
    };
    let mut k = Work {
        x: vec![1.0; nv],
        z: vec![0.0; nv],
        s: vec![0.0; m],
        y: vec![0.0; m],
        rp: vec![0.0; m],
        rd: vec![0.0; nv],
        d: vec![0.0; m],
        diag: vec![0.0; nv],
        dx: vec![0.0; nv],
        ds: vec![0.0; m],
        dy: vec![0.0; m],
        dz: vec![0.0; nv],
        ax: vec![0.0; nv],
        az: vec![0.0; nv],
        ay: vec![0.0; m],
        as_: vec![0.0; m],
        rxz: vec![0.0; nv],
        rsy: vec![0.0; m],
        row_tmp: vec![0.0; m],
        var_tmp: vec![0.0; nv],
        rhs: vec![0.0; nv],
    };
    start(&lp, &mut k);
    let mut normal = Normal::new(&lp, options)?;
    let total = (nv + m) as f64;
    let mut previous_gap = f64::INFINITY;
    for iteration in 0..options.max_iterations {
        // Residuals and the stopping test.
        lp.mul(&k.x, &mut k.row_tmp);
        for r in 0..m {
            k.rp[r] = lp.b[r] - k.row_tmp[r] + k.s[r];
        }
        lp.mul_t(&k.y, &mut k.var_tmp);
        for e in 0..nv {
            k.rd[e] = lp.w[e] - k.var_tmp[e] - k.z[e];
        }
        let primal = dot(&lp.w, &k.x);
        let dual = dot(&lp.b, &k.y);
        let mu = (dot(&k.x, &k.z) + dot(&k.s, &k.y)) / total;
        let gap = (primal - dual).abs() / primal.abs().max(dual.abs()).max(1e-300);
        let pinf = norm_inf(&k.rp) / (1.0 + 1.0);
        let dinf = norm_inf(&k.rd) / (1.0 + 1.0);
        // Near the optimum round-off can stall the gap just above the tolerance (seen on
        // DTW instances: seven more f64 factorisations at a gap of 3.3e-9); within ten times
        // the tolerance, a step that no longer halves the gap ends the solve.
        let feasible = pinf <= options.tolerance && dinf <= options.tolerance;
        let stalled = gap <= 10.0 * options.tolerance && gap > 0.5 * previous_gap;
        previous_gap = gap;
        let solution = |k: &Work, normal: &Normal| IpmSolution {
            x: k.x.iter().map(|x| x * b_scale).collect(),
            y: k.y.iter().map(|y| y * w_scale).collect(),
            iterations: iteration,
            sparse: normal.sparse.is_some(),
            partials: normal.partials,
            jacobis: normal.jacobis,
            nested_dissection: normal.sparse.as_ref().is_some_and(|s| s.nested_dissection),
        };
        if feasible && (gap <= options.tolerance || stalled) {
            return Ok(solution(&k, &normal));
        }
        if let Err(error) = newton_step(&lp, &mut k, &mut normal, mu, options) {
            // Far into the iteration M's condition grows as 1/μ; should a Newton system break
            // down there (seen once, at 138,000 variables, a gap of 2e-7), the iterate in hand
            // is kept when it is feasible and within NEAR_OPTIMAL_GAP of the optimum.
            if feasible && gap <= NEAR_OPTIMAL_GAP {
                return Ok(solution(&k, &normal));
            }
            return Err(error);
        }
    }
    Err(Error::Lp(format!(
        "interior point: no convergence in {} iterations",
        options.max_iterations
    )))
}

/// A relative duality gap at which a feasible iterate is kept as the optimum should the next
/// Newton system break down ([`solve`]): the LP's costs are then right to about 1e-6 of their
/// scale, where the paths that use them tie within 1e-9 of the largest cost.
const NEAR_OPTIMAL_GAP: f64 = 1e-6;

/// One iteration of Mehrotra's predictor-corrector with Gondzio's correctors from the iterate
/// in `k`, at complementarity `mu`: factorises M, finds the direction and takes the step.
///
/// # Errors
/// [`Error::Lp`] when M cannot be factorised or a direction is not finite; the iterate is then
/// left as it was.
fn newton_step(
    lp: &Scaled,
    k: &mut Work,
    normal: &mut Normal,
    mu: f64,
    options: &IpmOptions,
) -> Result<()> {
    let (nv, m) = (lp.w.len(), lp.b.len());
    let total = (nv + m) as f64;
    // Normal matrix.
    for r in 0..m {
        k.d[r] = k.y[r] / k.s[r];
    }
    for e in 0..nv {
        k.diag[e] = k.z[e] / k.x[e];
    }
    normal.factor(lp, &k.d, &k.diag)?;

    // Predictor: the affine-scaling direction.
    for e in 0..nv {
        k.rxz[e] = -k.x[e] * k.z[e];
    }
    for r in 0..m {
        k.rsy[r] = -k.s[r] * k.y[r];
    }
    direction(lp, k, normal, mu, false)?;
    let alpha_p = max_step(&k.x, &k.ax).min(max_step(&k.s, &k.as_));
    let alpha_d = max_step(&k.z, &k.az).min(max_step(&k.y, &k.ay));
    let mut mu_aff = 0.0;
    for e in 0..nv {
        mu_aff += (k.x[e] + alpha_p * k.ax[e]) * (k.z[e] + alpha_d * k.az[e]);
    }
    for r in 0..m {
        mu_aff += (k.s[r] + alpha_p * k.as_[r]) * (k.y[r] + alpha_d * k.ay[r]);
    }
    mu_aff /= total;
    let sigma = (mu_aff / mu).powi(3).min(1.0);

    // Corrector: centring plus the second-order term of the predictor.
    for e in 0..nv {
        k.rxz[e] = sigma * mu - k.x[e] * k.z[e] - k.ax[e] * k.az[e];
    }
    for r in 0..m {
        k.rsy[r] = sigma * mu - k.s[r] * k.y[r] - k.as_[r] * k.ay[r];
    }
    direction(lp, k, normal, mu, true)?;
    let (mut alpha_p, mut alpha_d) = k.max_steps();
    // Gondzio's centrality correctors: aim at a somewhat longer step, push the products
    // that step would leave far outside [0.1, 10] σμ back into that box, and keep the
    // corrected direction while it lengthens the step. Each costs one solve with the
    // factor already at hand.
    for _ in 0..options.correctors {
        if alpha_p.min(alpha_d) >= 1.0 {
            break;
        }
        let trial_p = (1.5 * alpha_p + 0.2).min(1.0);
        let trial_d = (1.5 * alpha_d + 0.2).min(1.0);
        let target = sigma * mu;
        k.ax.copy_from_slice(&k.dx);
        k.az.copy_from_slice(&k.dz);
        k.as_.copy_from_slice(&k.ds);
        k.ay.copy_from_slice(&k.dy);
        for e in 0..nv {
            let v = (k.x[e] + trial_p * k.dx[e]) * (k.z[e] + trial_d * k.dz[e]);
            k.rxz[e] += centring(v, target);
        }
        for r in 0..m {
            let v = (k.s[r] + trial_p * k.ds[r]) * (k.y[r] + trial_d * k.dy[r]);
            k.rsy[r] += centring(v, target);
        }
        direction(lp, k, normal, mu, true)?;
        let (p, d) = k.max_steps();
        if p + d >= alpha_p + alpha_d + 0.02 {
            (alpha_p, alpha_d) = (p, d);
        } else {
            k.dx.copy_from_slice(&k.ax);
            k.dz.copy_from_slice(&k.az);
            k.ds.copy_from_slice(&k.as_);
            k.dy.copy_from_slice(&k.ay);
            break;
        }
    }
    let eta = 0.995f64.max(1.0 - mu).min(0.9999);
    let alpha_p = (eta * alpha_p).min(1.0);
    let alpha_d = (eta * alpha_d).min(1.0);
    for e in 0..nv {
        k.x[e] += alpha_p * k.dx[e];
        k.z[e] += alpha_d * k.dz[e];
    }
    for r in 0..m {
        k.s[r] += alpha_p * k.ds[r];
        k.y[r] += alpha_d * k.dy[r];
    }
    Ok(())
}

/// A primal and dual feasible interior start: x = 1 covers every scaled row (b ≤ 1 < 3) with
/// slack; y_γ = min over its edges of w_e / (2 · rows through e), so Aᵀy ≤ w/2 and z ≥ w/2.
fn start(lp: &Scaled, k: &mut Work) {
    let nv = lp.w.len();
    let mut degree = vec![0.0f64; nv];
    for r in &lp.rows {
        for &e in r {
            degree[e as usize] += 1.0;
        }
    }
    k.x.fill(1.0);
    lp.mul(&k.x, &mut k.row_tmp);
    for (r, row) in lp.rows.iter().enumerate() {
        k.s[r] = k.row_tmp[r] - lp.b[r];
        k.y[r] = row
            .iter()
            .map(|&e| lp.w[e as usize] / (2.0 * degree[e as usize]))
            .fold(f64::INFINITY, f64::min);
    }
    lp.mul_t(&k.y, &mut k.var_tmp);
    for e in 0..nv {
        k.z[e] = lp.w[e] - k.var_tmp[e];
    }
}

/// Solves the Newton system for the right-hand sides `k.rp`, `k.rd`, `k.rxz`, `k.rsy` with the
/// current factor; writes the direction to (ax, as_, ay, az), or to (dx, ds, dy, dz) when
/// `combined`.
///
/// Eliminating dz = X⁻¹(r_xz − Z dx) and dy = D(r_p − A dx) + S⁻¹ r_sy leaves
/// M dx = Aᵀ(D r_p + S⁻¹ r_sy) + X⁻¹ r_xz − r_d. The other blocks are recovered so that the
/// primal (ds = A dx − r_p), row-complementarity and dual (dz = r_d − Aᵀdy) equations hold
/// exactly whatever the error of dx; that error, a residual ρ of the normal equations, then
/// shows only in X dz + Z dx = r_xz − Xρ, which is why [`Normal::solve`] measures ρ weighted by
/// x and only to a fraction of μ: an inexact direction costs centrality, never feasibility.
fn direction(
    lp: &Scaled,
    k: &mut Work,
    normal: &mut Normal,
    mu: f64,
    combined: bool,
) -> Result<()> {
    let m = lp.rows.len();
    let nv = lp.w.len();
    for r in 0..m {
        k.row_tmp[r] = k.d[r] * k.rp[r] + k.rsy[r] / k.s[r];
    }
    lp.mul_t(&k.row_tmp, &mut k.rhs);
    for e in 0..nv {
        k.rhs[e] += k.rxz[e] / k.x[e] - k.rd[e];
    }
    let (dx, ds, dy, dz) = if combined {
        (&mut k.dx, &mut k.ds, &mut k.dy, &mut k.dz)
    } else {
        (&mut k.ax, &mut k.as_, &mut k.ay, &mut k.az)
    };
    normal.solve(lp, &k.d, &k.diag, &k.rhs, &k.x, RESIDUAL_OVER_MU * mu, dx)?;
    lp.mul(dx, &mut k.row_tmp);
    for r in 0..m {
        ds[r] = k.row_tmp[r] - k.rp[r];
        dy[r] = (k.rsy[r] - k.y[r] * ds[r]) / k.s[r];
    }
    lp.mul_t(dy, &mut k.var_tmp);
    for e in 0..nv {
        dz[e] = k.rd[e] - k.var_tmp[e];
    }
    let finite = |v: &[f64]| v.iter().all(|v| v.is_finite());
    if finite(dx) && finite(ds) && finite(dy) && finite(dz) {
        Ok(())
    } else {
        Err(Error::Lp(
            "interior point: the Newton direction broke down".into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pseudo-random numbers in [0, 1) (xorshift64), reproducible from `seed`.
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The default solve on a pool of `threads` threads.
    fn on_threads(threads: usize, w: &[f64], rows: &[([usize; 3], f64)]) -> IpmSolution {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| solve(w, rows, &IpmOptions::default()).unwrap())
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// A band of shapes around a ring, each joined to the next `width`: edges {i, i + d},
    /// triangles {i, i + a, i + b} for 0 < a < b ≤ width, with pseudo-random C_γ; the kind of
    /// local map graph a K-nearest-neighbour collection gives. Returns (weights, rows).
    fn ring(n: usize, width: usize, seed: u64) -> (Vec<f64>, Vec<([usize; 3], f64)>) {
        let mut next = uniform(seed);
        let edge = |i: usize, d: usize| i * width + d - 1;
        let mut rows = Vec::new();
        for i in 0..n {
            for a in 1..=width {
                for b in a + 1..=width {
                    let ja = (i + a) % n;
                    rows.push(([edge(i, a), edge(i, b), edge(ja, b - a)], 0.05 + next()));
                }
            }
        }
        (inverse_row_sums(&rows, n * width), rows)
    }

    /// `x` satisfies every row (to 1e-7) and its objective is within 1e-8 of `reference`'s.
    fn assert_feasible_at_the_optimum(
        w: &[f64],
        rows: &[([usize; 3], f64)],
        x: &[f64],
        reference: &[f64],
    ) {
        let objective = |x: &[f64]| w.iter().zip(x).map(|(w, x)| w * x).sum::<f64>();
        let (a, b) = (objective(x), objective(reference));
        assert!(((a - b) / b).abs() < 1e-8, "{a} vs {b}");
        for (r, c) in rows {
            let lhs: f64 = r.iter().map(|&e| x[e]).sum();
            assert!(lhs >= c - 1e-7, "row {r:?}: {lhs} < {c}");
        }
    }

    #[test]
    fn sparse_and_dense_factorisations_reach_the_same_optimum() {
        let (w, rows) = ring(300, 5, 7);
        let sparse = solve(&w, &rows, &IpmOptions::default()).unwrap();
        let dense_options = IpmOptions {
            allow_sparse: false,
            ..IpmOptions::default()
        };
        let dense = solve(&w, &rows, &dense_options).unwrap();
        assert!(sparse.sparse && !dense.sparse);
        assert_feasible_at_the_optimum(&w, &rows, &sparse.x, &dense.x);
    }

    #[test]
    fn sparse_factorisation_gives_the_same_bits_on_one_or_two_threads() {
        let (w, rows) = ring(250, 5, 3);
        let (one, two) = (on_threads(1, &w, &rows), on_threads(2, &w, &rows));
        assert!(one.sparse);
        assert!(same_bits(&one.x, &two.x));
    }

    /// Σ of the C_γ of the rows each of `nv` edges is in.
    fn row_sums(rows: &[([usize; 3], f64)], nv: usize) -> Vec<f64> {
        let mut sums = vec![0.0; nv];
        for (r, c) in rows {
            for &e in r {
                sums[e] += c;
            }
        }
        sums
    }

    /// The weights of these test LPs: 1 over each edge's [`row_sums`].
    fn inverse_row_sums(rows: &[([usize; 3], f64)], nv: usize) -> Vec<f64> {
        row_sums(rows, nv).iter().map(|s| 1.0 / s).collect()
    }

    /// Shapes on a `side`³ three-dimensional torus, each joined to its neighbours along the
    /// axes and across the faces of its cells, the four triangles of every face square, with
    /// pseudo-random C_γ: a map graph with the geometry of a space (as descriptors of many
    /// dimensions give), where nested dissection orders M with less fill than AMD
    /// (2.0 · 10⁸ flops against 4.6 · 10⁸ at side 10).
    fn torus(side: usize, seed: u64) -> (Vec<f64>, Vec<([usize; 3], f64)>) {
        let mut next = uniform(seed);
        let at = |p: [usize; 3]| ((p[2] % side) * side + p[1] % side) * side + p[0] % side;
        let mut edges = std::collections::BTreeMap::new();
        let mut edge = |a: usize, b: usize| {
            let key = (a.min(b), a.max(b));
            let count = edges.len();
            *edges.entry(key).or_insert(count)
        };
        let mut rows = Vec::new();
        for z in 0..side {
            for y in 0..side {
                for x in 0..side {
                    for (u, v) in [(0, 1), (0, 2), (1, 2)] {
                        let corner = |du: usize, dv: usize| {
                            let mut p = [x, y, z];
                            p[u] += du;
                            p[v] += dv;
                            at(p)
                        };
                        let square = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                        for skip in 0..4 {
                            let t: Vec<usize> =
                                (0..4).filter(|&k| k != skip).map(|k| square[k]).collect();
                            let r = [edge(t[0], t[1]), edge(t[0], t[2]), edge(t[1], t[2])];
                            rows.push((r, 0.05 + next()));
                        }
                    }
                }
            }
        }
        (inverse_row_sums(&rows, edges.len()), rows)
    }

    #[test]
    fn nested_dissection_orders_a_plane_like_graph_and_reaches_the_amd_optimum() {
        let (w, rows) = torus(10, 5);
        let with = IpmOptions {
            nested_dissection_from: 0,
            ..IpmOptions::default()
        };
        let on = |threads: usize, options: &IpmOptions| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| solve(&w, &rows, options).unwrap())
        };
        let (nd, nd_two) = (on(1, &with), on(2, &with));
        let amd = on(2, &IpmOptions::default());
        assert!(nd.sparse && nd.nested_dissection && !amd.nested_dissection);
        assert!(same_bits(&nd.x, &nd_two.x));
        assert_feasible_at_the_optimum(&w, &rows, &nd.x, &amd.x);
    }

    /// Every triangle of a complete graph of `n` shapes, with pseudo-random C_γ: the dense
    /// LP of a complete collection. Returns (weights, rows).
    fn complete(n: usize, seed: u64) -> (Vec<f64>, Vec<([usize; 3], f64)>) {
        let mut next = uniform(seed);
        let edge = |i: usize, j: usize| i * n + j;
        let mut rows = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    rows.push(([edge(i, j), edge(j, k), edge(i, k)], 0.01 + next()));
                }
            }
        }
        let sums = row_sums(&rows, n * n);
        let used: Vec<usize> = (0..n * n).filter(|&e| sums[e] > 0.0).collect();
        let mut index = vec![0; n * n];
        for (v, &e) in used.iter().enumerate() {
            index[e] = v;
        }
        let rows = rows
            .into_iter()
            .map(|(r, c)| (r.map(|e| index[e]), c))
            .collect();
        (used.iter().map(|&e| 1.0 / sums[e]).collect(), rows)
    }

    /// `with` has `without`'s objective within 1e-8 relative and satisfies every row within
    /// 1e-7 × max C_γ.
    fn assert_same_optimum(
        w: &[f64],
        rows: &[([usize; 3], f64)],
        with: &IpmSolution,
        without: &IpmSolution,
    ) {
        let objective = |x: &[f64]| w.iter().zip(x).map(|(w, x)| w * x).sum::<f64>();
        let (a, b) = (objective(&with.x), objective(&without.x));
        assert!(((a - b) / b).abs() < 1e-8, "{a} vs {b}");
        let max_c = rows.iter().map(|r| r.1).fold(0.0, f64::max);
        for (r, c) in rows {
            let lhs: f64 = r.iter().map(|&e| with.x[e]).sum();
            assert!(lhs >= c - 1e-7 * max_c, "row {r:?}: {lhs} < {c}");
        }
    }

    #[test]
    fn partial_preconditioning_reaches_the_dense_optimum() {
        let (w, rows) = complete(40, 5);
        let with = solve(&w, &rows, &IpmOptions::default()).unwrap();
        let dense_options = IpmOptions {
            allow_partial: false,
            ..IpmOptions::default()
        };
        let without = solve(&w, &rows, &dense_options).unwrap();
        assert!(with.partials > 0 && without.partials == 0);
        assert_same_optimum(&w, &rows, &with, &without);
    }

    #[test]
    fn partial_preconditioning_gives_the_same_bits_on_one_or_two_threads() {
        let (w, rows) = complete(36, 9);
        let (one, two) = (on_threads(1, &w, &rows), on_threads(2, &w, &rows));
        assert!(one.partials > 0);
        assert!(same_bits(&one.x, &two.x));
    }

    #[test]
    fn diagonal_preconditioning_reaches_the_factorised_optimum() {
        // 1,225 variables and 19,600 rows: a solve may take 24 Jacobi steps.
        let (w, rows) = complete(50, 2);
        let with = solve(&w, &rows, &IpmOptions::default()).unwrap();
        let factorised = IpmOptions {
            allow_jacobi: false,
            ..IpmOptions::default()
        };
        let without = solve(&w, &rows, &factorised).unwrap();
        assert!(with.jacobis > 0 && without.jacobis == 0);
        assert_same_optimum(&w, &rows, &with, &without);
    }

    #[test]
    fn diagonal_then_factorised_iterations_give_the_same_bits_on_one_or_two_threads() {
        let (w, rows) = complete(50, 4);
        let (one, two) = (on_threads(1, &w, &rows), on_threads(2, &w, &rows));
        assert!(one.jacobis > 0 && one.jacobis < one.iterations);
        assert!(same_bits(&one.x, &two.x));
    }

    #[test]
    fn a_dense_lp_past_the_memory_limit_fails_with_advice() {
        // 300 variables: M in f64 and f32 takes 300² · 12 = 1.08 MB.
        let (w, rows) = ring(60, 5, 1);
        let options = IpmOptions {
            dense_limit_bytes: 1e6,
            ..IpmOptions::default()
        };
        let message = solve(&w, &rows, &options).unwrap_err().to_string();
        assert!(message.contains("300 variables"), "{message}");
        assert!(message.contains("RunOptions::neighbors"), "{message}");
        let options = IpmOptions {
            dense_limit_bytes: 1.1e6,
            ..IpmOptions::default()
        };
        assert!(solve(&w, &rows, &options).is_ok());
    }

    #[test]
    fn small_or_dense_problems_stay_dense() {
        // Below the size threshold the dense factorisation is always used.
        let (w, rows) = ring(60, 5, 1);
        assert!(!solve(&w, &rows, &IpmOptions::default()).unwrap().sparse);
    }
}
