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
//! iteration needs fewer steps than half a factorisation's time ([`ROW_PASS_FLOPS`]); at
//! n = 100 that is the first 7 of ~24 iterations.
//!
//! Mixed precision next: while the iterate is still far from the optimum, M is well
//! conditioned once scaled to a unit diagonal, so it is factorised in f32 (twice the flop rate
//! of f64, half the memory traffic) and the f32 factor only preconditions conjugate gradients
//! run in f64 against the exact M (from the rows, O(rows) per product). When the f32 factor
//! breaks down or CG needs more than [`MAX_CG`] steps, M is factorised in f64 from then on.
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
//! instead ([`SparseNormal`]).
//!
//! Everything but the factorisations runs sequentially in a fixed order, the triangular solves
//! included (faer's parallel solve of one right-hand side splits its sums across threads: at
//! 630 variables it changed the last bits between one and two threads), and faer's Cholesky
//! partitions its work without splitting any dot product across threads, so the result is
//! bitwise the same for any rayon thread count.

// The iteration updates up to eight parallel arrays per index; indexed loops say that more
// plainly than nested zips.
#![allow(clippy::needless_range_loop)]

use crate::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, Mat, MatMut, Par, Side};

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
    /// Factorise M sparsely when that pays ([`SparseNormal::worth_it`]); false always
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

/// How the normal equations are solved this iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Factor {
    /// `l64` holds the f64 Cholesky factor of M: solve plus iterative refinement.
    Double,
    /// `l32` holds the f32 Cholesky factor of the Jacobi-scaled M: preconditioned conjugate
    /// gradients in f64.
    Single,
    /// `partial` holds the sparse f64 factor of M's dominant rows: preconditioned conjugate
    /// gradients in f64.
    Partial,
    /// No factor: conjugate gradients in f64 preconditioned by M's diagonal (`scale` holds
    /// diag(M)^(-1/2)).
    Jacobi,
}

/// The normal matrix, its factor, and the buffers of solving with it.
struct Normal {
    /// Lower triangle of `M`, then (in [`Factor::Double`] mode) its Cholesky factor in place.
    /// Allocated when first needed, as is `l32`: at n = 100 the f64 factor never is, and
    /// it would take 196 MB (3.2 GB at n = 200).
    l64: Mat<f64>,
    /// The f32 Cholesky factor of S M S, S = diag(M)^(-1/2), in [`Factor::Single`] mode.
    l32: Mat<f32>,
    /// S.
    scale: Vec<f64>,
    /// M's sparse factorisation, when M is sparse enough to gain from it (then `l64` and
    /// `l32` stay empty and every iteration factorises in f64).
    sparse: Option<SparseNormal>,
    mode: Factor,
    /// Whether the diagonal preconditioner is still tried (cleared once an iteration's
    /// solves need more than half of [`Normal::jacobi_budget`] steps), the steps one
    /// factorisation costs, and the PCG count when this iteration's matrix was formed.
    try_jacobi: bool,
    jacobi_budget: usize,
    cg_at_factor: usize,
    /// Whether f32 factors are still worth trying (cleared once PCG fails to converge: M only
    /// gets worse conditioned as the iteration proceeds).
    try_single: bool,
    /// The sparse factor of the dominant rows' part of M ([`Normal::factor_partial`]), and
    /// whether it is tried (every iteration, unless M itself is factorised sparsely or
    /// [`IpmOptions::allow_partial`] is off: it only gets better as the iteration converges).
    partial: Option<SparseNormal>,
    try_partial: bool,
    /// The dominant rows, their weights, and the diagonal that makes the partial matrix's
    /// diagonal M's.
    kept_rows: Vec<[u32; 3]>,
    kept_d: Vec<f64>,
    kept_diag: Vec<f64>,
    par: Par,
    mem: MemBuffer,
    /// PCG and refinement buffers.
    r: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    z32: Vec<f32>,
    rows: Vec<f64>,
    /// Statistics: diagonal preconditioners, f32, partial and f64 factorisations, PCG
    /// iterations.
    pub jacobis: usize,
    pub singles: usize,
    pub partials: usize,
    pub doubles: usize,
    pub cg_iterations: usize,
}

/// Most PCG iterations before falling back to an f64 factorisation.
const MAX_CG: usize = 12;
/// The same with the partial factor, whose iterations cost a sparse solve instead of two dense
/// triangular ones.
const MAX_CG_PARTIAL: usize = 50;
/// The time of one PCG step (a pass over the rows: M times a vector) in flops of the blocked
/// f32 Cholesky, per row. Measured at n = 100 (4,950 variables, 161,700 rows, 2 cores): a step
/// takes 0.7 ms and a factorisation 0.27 s, about 390 steps, which is nv³/3 / (650 · rows).
/// The ratio only decides when the diagonal preconditioner is abandoned: it changes the time
/// and the solution's last digits (within the tolerance), never the objective.
const ROW_PASS_FLOPS: f64 = 650.0;
/// The diagonal preconditioner is tried only when a solve may take at least this many steps
/// (half a factorisation's worth): below, as for complete collections of n ≤ 45, factorising is
/// cheap anyway.
const MIN_JACOBI_STEPS: usize = 20;
/// Newton systems are solved until the x-weighted residual is this fraction of μ.
const RESIDUAL_OVER_MU: f64 = 1e-4;

/// max_i |r_i x_i|: the error a residual r of the normal equations puts into the
/// complementarity equations X dz + Z dx = r_xz.
fn weighted_norm(r: &[f64], x: &[f64]) -> f64 {
    r.iter().zip(x).fold(0.0, |m, (r, x)| m.max((r * x).abs()))
}

impl Normal {
    /// # Errors
    /// [`Error::Lp`] when M is dense and its two copies (f64 and f32) would need more than
    /// `dense_limit` bytes.
    fn new(lp: &Scaled, options: &IpmOptions) -> Result<Self> {
        let (allow_sparse, dense_limit) = (options.allow_sparse, options.dense_limit_bytes);
        let (nv, m) = (lp.w.len(), lp.rows.len());
        let par = Par::rayon(rayon::current_num_threads().max(1));
        let sparse = if allow_sparse {
            SparseNormal::worth_it(lp, par)
        } else {
            None
        };
        let dense = if sparse.is_some() { 0 } else { nv };
        let bytes = (dense * dense) as f64 * 12.0;
        if bytes > dense_limit {
            return Err(Error::Lp(format!(
                "the LP has {nv} variables (one per pair of shapes with a map) and its dense \
                 normal equations would need {:.1} GB, over the {:.0} GB this solver allows; \
                 match fewer pairs with --neighbors K (e.g. 20)",
                bytes / 1e9,
                dense_limit / 1e9
            )));
        }
        // A dense f32 factorisation takes nv³/3 flops; a PCG step one pass over the rows.
        let jacobi_budget = if dense > 0 {
            let flops = (dense as f64).powi(3) / 3.0;
            (flops / (m as f64 * ROW_PASS_FLOPS)) as usize
        } else {
            0
        };
        let req = llt::factor::cholesky_in_place_scratch::<f64>(dense, par, Default::default())
            .or(llt::solve::solve_in_place_scratch::<f64>(dense, 1, par));
        Ok(Normal {
            l64: Mat::new(),
            l32: Mat::new(),
            scale: vec![0.0; nv],
            try_single: sparse.is_none(),
            try_partial: sparse.is_none() && options.allow_partial,
            partial: None,
            kept_rows: Vec::new(),
            kept_d: Vec::new(),
            kept_diag: Vec::new(),
            sparse,
            mode: Factor::Double,
            try_jacobi: options.allow_jacobi && jacobi_budget / 2 >= MIN_JACOBI_STEPS,
            jacobi_budget,
            cg_at_factor: 0,
            par,
            mem: MemBuffer::new(req),
            r: vec![0.0; nv],
            p: vec![0.0; nv],
            q: vec![0.0; nv],
            z32: vec![0.0; nv],
            rows: vec![0.0; m],
            singles: 0,
            jacobis: 0,
            partials: 0,
            doubles: 0,
            cg_iterations: 0,
        })
    }

    /// Factorises M = AᵀDA + diag, or what preconditions it: only its diagonal while PCG
    /// with it stays cheaper than factorising (an iteration that needed more than half of
    /// [`Normal::jacobi_budget`] steps ends that phase, since M only gets worse conditioned);
    /// then the partial matrix of its dominant rows once there are few enough
    /// ([`Normal::factor_partial`]); else M in f32 (of the Jacobi-scaled M, assembled directly
    /// in f32) while that is accurate enough for PCG to converge quickly; else M in f64.
    /// Pivots that round-off drives to (near) zero are replaced by a huge value, which sets
    /// that component of the solution to about zero — the usual safeguard of interior-point
    /// codes near the optimum, where `M` is very ill-conditioned; refinement or PCG against
    /// the true `M` repairs the rest.
    fn factor(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> Result<()> {
        if self.mode == Factor::Jacobi
            && self.cg_iterations - self.cg_at_factor > self.jacobi_budget / 2
        {
            self.try_jacobi = false;
        }
        self.cg_at_factor = self.cg_iterations;
        if self.try_jacobi {
            self.unit_diagonal_scale(lp, d, diag);
            self.mode = Factor::Jacobi;
            self.jacobis += 1;
            return Ok(());
        }
        if self.try_partial && self.factor_partial(lp, d, diag) {
            self.mode = Factor::Partial;
            self.partials += 1;
            return Ok(());
        }
        if self.try_single {
            if self.factor_single(lp, d, diag) {
                self.mode = Factor::Single;
                self.singles += 1;
                return Ok(());
            }
            self.try_single = false;
        }
        self.factor_double(lp, d, diag)
    }

    /// Factorises the part of M that the dominant rows make: late in the iteration the row
    /// weights d = y/s spread over many orders of magnitude, M is too ill-conditioned for an
    /// f32 factor, and it is dominated by the few rows near activity (about one per variable
    /// at the optimum, which is a vertex). Rows whose weight is at least
    /// [`PARTIAL_ROW_SHARE`] of the diagonal of one of their edges are kept; the others' weight
    /// moves onto the diagonal, so the partial matrix has M's diagonal and differs from M only
    /// by small couplings that PCG corrects. Measured at n = 100 (4,950 variables, 161,700
    /// rows), late in the iteration: about 5,000 rows hold more than 10⁻⁴ of an edge's
    /// diagonal, and their factor fills 16% of a dense triangle. False when more than
    /// [`PARTIAL_MAX_ROWS_PER_VARIABLE`] rows per variable stay (early on, nearly all), or the
    /// factor would fill in more than [`PARTIAL_MAX_FILL`] or breaks down.
    fn factor_partial(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> bool {
        let nv = diag.len();
        self.kept_diag.resize(nv, 0.0);
        lp.m_diagonal(d, diag, &mut self.kept_diag);
        self.kept_rows.clear();
        self.kept_d.clear();
        for (&d, r) in d.iter().zip(&lp.rows) {
            if r.iter()
                .any(|&e| d >= PARTIAL_ROW_SHARE * self.kept_diag[e as usize])
            {
                self.kept_rows.push(*r);
                self.kept_d.push(d);
            }
        }
        if self.kept_rows.len() > PARTIAL_MAX_ROWS_PER_VARIABLE * nv {
            return false;
        }
        for (&d, r) in self.kept_d.iter().zip(&self.kept_rows) {
            for &e in r {
                self.kept_diag[e as usize] -= d;
            }
        }
        let Some(mut partial) =
            SparseNormal::build(nv, &self.kept_rows, PARTIAL_MAX_FILL, self.par)
        else {
            return false;
        };
        let ok = partial
            .factor(&self.kept_rows, &self.kept_d, &self.kept_diag, self.par)
            .is_ok();
        self.partial = Some(partial);
        ok
    }

    /// Sets `scale` to S = diag(M)^(-1/2).
    fn unit_diagonal_scale(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) {
        lp.m_diagonal(d, diag, &mut self.scale);
        for v in &mut self.scale {
            *v = 1.0 / v.sqrt();
        }
    }

    /// Assembles S M S in f32 (unit diagonal; off-diagonal entries d_γ s_a s_b, one term each
    /// for a complete graph) and factorises it; false when a pivot breaks down.
    fn factor_single(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> bool {
        let nv = diag.len();
        self.unit_diagonal_scale(lp, d, diag);
        if self.l32.nrows() != nv {
            self.l32 = Mat::zeros(nv, nv);
        }
        for j in 0..nv {
            let col = self.l32.col_as_slice_mut(j);
            col[j..].fill(0.0);
            col[j] = 1.0;
        }
        for (&d, r) in d.iter().zip(&lp.rows) {
            let [a, b, c] = r.map(|e| e as usize);
            let (sa, sb, sc) = (d * self.scale[a], self.scale[b], self.scale[c]);
            let col = self.l32.col_as_slice_mut(a);
            col[b] += (sa * sb) as f32;
            col[c] += (sa * sc) as f32;
            self.l32.col_as_slice_mut(b)[c] += (d * sb * sc) as f32;
        }
        let regularization = LltRegularization {
            dynamic_regularization_delta: 1e8f32,
            dynamic_regularization_epsilon: 1e-6f32,
        };
        llt::factor::cholesky_in_place(
            self.l32.as_mut(),
            regularization,
            self.par,
            MemStack::new(&mut self.mem),
            Default::default(),
        )
        .is_ok()
            && (0..nv).all(|j| {
                let p = self.l32[(j, j)];
                p.is_finite() && p > 0.0
            })
    }

    /// Assembles M in f64 (lower triangle) and factorises it in place.
    fn factor_double(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> Result<()> {
        if let Some(sparse) = &mut self.sparse {
            sparse.factor(&lp.rows, d, diag, self.par)?;
            self.mode = Factor::Double;
            self.doubles += 1;
            return Ok(());
        }
        let nv = diag.len();
        if self.l64.nrows() != nv {
            self.l64 = Mat::zeros(nv, nv);
        }
        for j in 0..nv {
            let col = self.l64.col_as_slice_mut(j);
            col[j..].fill(0.0);
            col[j] = diag[j];
        }
        for (&d, r) in d.iter().zip(&lp.rows) {
            let [a, b, c] = r.map(|e| e as usize);
            let col = self.l64.col_as_slice_mut(a);
            col[a] += d;
            col[b] += d;
            col[c] += d;
            let col = self.l64.col_as_slice_mut(b);
            col[b] += d;
            col[c] += d;
            self.l64.col_as_slice_mut(c)[c] += d;
        }
        let max_diag = (0..nv).map(|j| self.l64[(j, j)]).fold(0.0, f64::max);
        let regularization = LltRegularization {
            dynamic_regularization_delta: 1e64 * max_diag.max(1.0),
            dynamic_regularization_epsilon: 1e-30 * max_diag,
        };
        llt::factor::cholesky_in_place(
            self.l64.as_mut(),
            regularization,
            self.par,
            MemStack::new(&mut self.mem),
            Default::default(),
        )
        .map_err(|e| Error::Lp(format!("normal equations: {e:?}")))?;
        self.mode = Factor::Double;
        self.doubles += 1;
        Ok(())
    }

    /// out = M v, from the rows (exact, whatever the factor holds).
    fn mul(&mut self, lp: &Scaled, d: &[f64], diag: &[f64], v: &[f64], out: &mut [f64]) {
        lp.mul(v, &mut self.rows);
        for (t, &d) in self.rows.iter_mut().zip(d) {
            *t *= d;
        }
        lp.mul_t(&self.rows, out);
        for ((o, &g), &v) in out.iter_mut().zip(diag).zip(v) {
            *o += g * v;
        }
    }

    /// v ← L⁻ᵀ L⁻¹ v with the f64 factor.
    fn solve_double(&mut self, v: &mut [f64]) {
        if let Some(sparse) = &mut self.sparse {
            sparse.solve(v, Par::Seq);
            return;
        }
        let n = v.len();
        llt::solve::solve_in_place_with_conj(
            self.l64.as_ref(),
            Conj::No,
            MatMut::from_column_major_slice_mut(v, n, 1),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
    }

    /// out = S (L₃₂ L₃₂ᵀ)⁻¹ S v: the preconditioner of [`Factor::Single`] mode. S v is scaled to
    /// a unit maximum before rounding to f32 (and back after), so tiny residuals late in CG
    /// neither underflow nor lose digits. In [`Factor::Partial`] mode: the partial matrix's
    /// inverse applied to v. In [`Factor::Jacobi`] mode: S² v.
    fn precondition(&mut self, v: &[f64], out: &mut [f64]) {
        if self.mode == Factor::Jacobi {
            for i in 0..v.len() {
                out[i] = v[i] * self.scale[i] * self.scale[i];
            }
            return;
        }
        if self.mode == Factor::Partial {
            out.copy_from_slice(v);
            let partial = self
                .partial
                .as_mut()
                .expect("partial factor in Partial mode");
            partial.solve(out, Par::Seq);
            return;
        }
        let n = v.len();
        let size = v
            .iter()
            .zip(&self.scale)
            .fold(0.0f64, |m, (v, s)| m.max((v * s).abs()));
        if size == 0.0 || !size.is_finite() {
            out.fill(0.0);
            return;
        }
        for i in 0..n {
            self.z32[i] = (v[i] * self.scale[i] / size) as f32;
        }
        llt::solve::solve_in_place_with_conj(
            self.l32.as_ref(),
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut self.z32, n, 1),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
        for i in 0..n {
            out[i] = self.z32[i] as f64 * self.scale[i] * size;
        }
    }

    /// Solves M v = rhs until the residual, weighted by x, is at most `target`: the direction's
    /// error then lands in the complementarity equations only (see [`direction`]), where an
    /// error well below μ does not slow the iteration. In f64 mode: the factor's solution plus
    /// up to two refinement steps. In f32 mode: PCG from v = 0; when it has not converged
    /// after [`MAX_CG`] steps, M is factorised in f64 after all (and f32 is not tried again in
    /// this solve of the LP, since M only gets worse conditioned). In partial mode the same
    /// with up to [`MAX_CG_PARTIAL`] steps, and the partial matrix is tried again next
    /// iteration. In Jacobi mode PCG with the diagonal; when it has not converged, this
    /// iteration's M is factorised as [`Normal::factor`] would without the diagonal phase,
    /// which is over.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &mut self,
        lp: &Scaled,
        d: &[f64],
        diag: &[f64],
        rhs: &[f64],
        x: &[f64],
        target: f64,
        v: &mut [f64],
    ) -> Result<()> {
        match self.mode {
            Factor::Jacobi => {
                if self.pcg(lp, d, diag, rhs, x, target, v) {
                    return Ok(());
                }
                // Too ill-conditioned for the diagonal, and only getting worse: factorise this
                // iteration's M, and the next ones'.
                self.try_jacobi = false;
                self.factor(lp, d, diag)?;
                return self.solve(lp, d, diag, rhs, x, target, v);
            }
            Factor::Single | Factor::Partial => {
                if self.pcg(lp, d, diag, rhs, x, target, v) {
                    return Ok(());
                }
                // A failed f32 factor only gets worse as M's conditioning does; the partial
                // matrix gets better as fewer rows stay near activity, so it is tried again.
                if self.mode == Factor::Single {
                    self.try_single = false;
                }
                self.factor_double(lp, d, diag)?;
            }
            Factor::Double => {}
        }
        v.copy_from_slice(rhs);
        self.solve_double(v);
        let mut r = std::mem::take(&mut self.r);
        for _ in 0..2 {
            self.mul(lp, d, diag, v, &mut r);
            for (r, &b) in r.iter_mut().zip(rhs) {
                *r = b - *r;
            }
            if weighted_norm(&r, x) <= target {
                break;
            }
            self.solve_double(&mut r);
            for (v, &r) in v.iter_mut().zip(&r) {
                *v += r;
            }
        }
        self.r = r;
        Ok(())
    }

    /// Preconditioned conjugate gradients from v = 0; true when the x-weighted residual
    /// reached `target` within the mode's step limit ([`MAX_CG`], [`MAX_CG_PARTIAL`], or half
    /// of [`Normal::jacobi_budget`]).
    #[allow(clippy::too_many_arguments)]
    fn pcg(
        &mut self,
        lp: &Scaled,
        d: &[f64],
        diag: &[f64],
        rhs: &[f64],
        x: &[f64],
        target: f64,
        v: &mut [f64],
    ) -> bool {
        let mut r = std::mem::take(&mut self.r);
        let mut p = std::mem::take(&mut self.p);
        let mut q = std::mem::take(&mut self.q);
        v.fill(0.0);
        r.copy_from_slice(rhs);
        let mut converged = weighted_norm(&r, x) <= target;
        if !converged {
            // The preconditioned residual lives in q until p is formed.
            self.precondition(&r, &mut q);
            p.copy_from_slice(&q);
            let mut rz = dot(&r, &q);
            let most = match self.mode {
                Factor::Partial => MAX_CG_PARTIAL,
                Factor::Jacobi => self.jacobi_budget / 2,
                _ => MAX_CG,
            };
            for _ in 0..most {
                self.cg_iterations += 1;
                self.mul(lp, d, diag, &p, &mut q);
                let alpha = rz / dot(&p, &q);
                if !(alpha.is_finite() && alpha > 0.0) {
                    // Breakdown (a residual at round-off level): let f64 take over.
                    break;
                }
                for i in 0..v.len() {
                    v[i] += alpha * p[i];
                    r[i] -= alpha * q[i];
                }
                if weighted_norm(&r, x) <= target {
                    converged = true;
                    break;
                }
                self.precondition(&r, &mut q);
                let rz_next = dot(&r, &q);
                let beta = rz_next / rz;
                rz = rz_next;
                for i in 0..p.len() {
                    p[i] = q[i] + beta * p[i];
                }
            }
        }
        self.r = r;
        self.p = p;
        self.q = q;
        converged
    }
}

/// A row joins the partial matrix of [`Normal::factor_partial`] when its weight is at least
/// this share of the diagonal of one of its edges. Larger shares keep fewer rows but make a
/// weaker preconditioner; on the 4th LP of the n = 100 scale run (24 iterations), partial and
/// dense f64 iterations were 13 and 9 at 10⁻³, 12 and 7 at 10⁻⁴, 10 and 3 at 10⁻⁵, 10 and 0 at
/// 10⁻⁶ and 10⁻⁷, the last with the fewest CG steps.
const PARTIAL_ROW_SHARE: f64 = 1e-7;
/// The partial matrix is tried only while it keeps at most this many rows per variable.
const PARTIAL_MAX_ROWS_PER_VARIABLE: usize = 4;
/// Most fill of the partial matrix's factor, as a share of a dense lower triangle.
const PARTIAL_MAX_FILL: f64 = 0.4;

/// Fewest variables for which a sparse factorisation of M is considered: below, the dense one
/// takes milliseconds anyway.
const SPARSE_MIN_VARIABLES: usize = 1000;
/// A sparse factorisation is used when its factor holds at most this fraction of the entries
/// of a dense lower triangle. A complete map graph fills in almost completely (M couples every
/// two edges that share a shape); a k-nearest-neighbour graph keeps M local.
const SPARSE_MAX_FILL: f64 = 0.15;
/// M itself must be at least this sparse for the fill to be worth analysing: a complete graph
/// of n shapes has about 4/n of its entries (4% at n = 100), a 20-nearest-neighbour graph of
/// 1,300 shapes 0.3%.
const SPARSE_MAX_DENSITY: f64 = 0.02;

/// M = AᵀDA + diag as a sparse matrix with a fixed pattern (two edges are coupled when they
/// share a triangle), its symbolic Cholesky factorisation (fill-reducing AMD order, computed
/// once per solve) and the numeric factor of the current iteration.
struct SparseNormal {
    /// Lower triangle of M in compressed columns: column pointers and row indices.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// M's values on that pattern.
    values: Vec<f64>,
    /// Where each edge's diagonal entry, and each LP row's three off-diagonal entries
    /// (b, a), (c, a), (c, b), sit in `values`.
    diagonal: Vec<usize>,
    couplings: Vec<[usize; 3]>,
    symbolic: SymbolicCholesky<usize>,
    factor: Vec<f64>,
    mem: MemBuffer,
}

/// The entries of the lower triangles of M (the pattern of AᵀDA + diag for `rows` over `nv`
/// variables) and of its AMD-ordered Cholesky factor: what a sparse factorisation needs,
/// whether or not [`SparseNormal::worth_it`] would take it. `None` when the symbolic
/// factorisation fails.
pub(crate) fn normal_fill(nv: usize, rows: &[[u32; 3]]) -> Option<(usize, usize)> {
    let mut below: Vec<Vec<usize>> = (0..nv).map(|e| vec![e]).collect();
    for &[a, b, c] in rows {
        let (a, b, c) = (a as usize, b as usize, c as usize);
        below[a].push(b);
        below[a].push(c);
        below[b].push(c);
    }
    let mut col_ptr = Vec::with_capacity(nv + 1);
    let mut row_idx = Vec::new();
    col_ptr.push(0);
    for mut column in below {
        column.sort_unstable();
        column.dedup();
        row_idx.extend(column);
        col_ptr.push(row_idx.len());
    }
    let pattern = SymbolicSparseColMatRef::new_checked(nv, nv, &col_ptr, None, &row_idx);
    let symbolic = factorize_symbolic_cholesky(
        pattern,
        Side::Lower,
        SymmetricOrdering::Amd,
        Default::default(),
    )
    .ok()?;
    Some((row_idx.len(), symbolic.len_val()))
}

impl SparseNormal {
    /// The sparse structure of `lp`'s M, when it has enough variables, is sparse itself and
    /// its factor fills in little enough ([`SPARSE_MIN_VARIABLES`], [`SPARSE_MAX_DENSITY`],
    /// [`SPARSE_MAX_FILL`]).
    fn worth_it(lp: &Scaled, par: Par) -> Option<SparseNormal> {
        let nv = lp.w.len();
        if nv < SPARSE_MIN_VARIABLES {
            return None;
        }
        Self::build(nv, &lp.rows, SPARSE_MAX_FILL, par)
    }

    /// The sparse structure of AᵀDA + diag for these rows over `nv` variables, when M has at
    /// most [`SPARSE_MAX_DENSITY`] of a dense triangle's entries and its factor at most
    /// `max_fill`.
    fn build(nv: usize, rows: &[[u32; 3]], max_fill: f64, par: Par) -> Option<SparseNormal> {
        let mut below: Vec<Vec<usize>> = (0..nv).map(|e| vec![e]).collect();
        for &[a, b, c] in rows {
            let (a, b, c) = (a as usize, b as usize, c as usize);
            below[a].push(b);
            below[a].push(c);
            below[b].push(c);
        }
        let mut col_ptr = Vec::with_capacity(nv + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for mut column in below {
            column.sort_unstable();
            column.dedup();
            row_idx.extend(column);
            col_ptr.push(row_idx.len());
        }
        let dense_lower = nv as f64 * (nv as f64 + 1.0) / 2.0;
        if row_idx.len() as f64 > SPARSE_MAX_DENSITY * dense_lower {
            return None;
        }
        let pattern = SymbolicSparseColMatRef::new_checked(nv, nv, &col_ptr, None, &row_idx);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .ok()?;
        if symbolic.len_val() as f64 > max_fill * dense_lower {
            return None;
        }
        let position = |row: usize, col: usize| {
            let column = &row_idx[col_ptr[col]..col_ptr[col + 1]];
            col_ptr[col] + column.binary_search(&row).expect("entry of the pattern")
        };
        let diagonal = (0..nv).map(|e| position(e, e)).collect();
        let couplings = rows
            .iter()
            .map(|r| {
                let [a, b, c] = r.map(|e| e as usize);
                [position(b, a), position(c, a), position(c, b)]
            })
            .collect();
        let req = symbolic
            .factorize_numeric_llt_scratch::<f64>(par, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, par));
        Some(SparseNormal {
            values: vec![0.0; row_idx.len()],
            factor: vec![0.0; symbolic.len_val()],
            mem: MemBuffer::new(req),
            col_ptr,
            row_idx,
            diagonal,
            couplings,
            symbolic,
        })
    }

    /// Assembles M from the row weights `d` and the diagonal `diag`, and factorises it, with
    /// the dense path's safeguard for pivots that round-off drives to zero.
    fn factor(&mut self, rows: &[[u32; 3]], d: &[f64], diag: &[f64], par: Par) -> Result<()> {
        self.values.fill(0.0);
        for (e, &g) in diag.iter().enumerate() {
            self.values[self.diagonal[e]] = g;
        }
        for ((&d, r), coupling) in d.iter().zip(rows).zip(&self.couplings) {
            for &e in r {
                self.values[self.diagonal[e as usize]] += d;
            }
            for &p in coupling {
                self.values[p] += d;
            }
        }
        let max_diag = self
            .diagonal
            .iter()
            .map(|&p| self.values[p])
            .fold(0.0, f64::max);
        let regularization = LltRegularization {
            dynamic_regularization_delta: 1e64 * max_diag.max(1.0),
            dynamic_regularization_epsilon: 1e-30 * max_diag,
        };
        let nv = diag.len();
        let pattern =
            SymbolicSparseColMatRef::new_checked(nv, nv, &self.col_ptr, None, &self.row_idx);
        self.symbolic
            .factorize_numeric_llt(
                &mut self.factor,
                SparseColMatRef::new(pattern, &self.values),
                Side::Lower,
                regularization,
                par,
                MemStack::new(&mut self.mem),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|e| Error::Lp(format!("normal equations (sparse): {e:?}")))
    }

    /// v ← M⁻¹ v with the current factor.
    fn solve(&mut self, v: &mut [f64], par: Par) {
        let n = v.len();
        LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(v, n, 1),
            par,
            MemStack::new(&mut self.mem),
        );
    }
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
        if feasible && (gap <= options.tolerance || stalled) {
            return Ok(IpmSolution {
                x: k.x.iter().map(|x| x * b_scale).collect(),
                y: k.y.iter().map(|y| y * w_scale).collect(),
                iterations: iteration,
                sparse: normal.sparse.is_some(),
                partials: normal.partials,
                jacobis: normal.jacobis,
            });
        }
        // Normal matrix.
        for r in 0..m {
            k.d[r] = k.y[r] / k.s[r];
        }
        for e in 0..nv {
            k.diag[e] = k.z[e] / k.x[e];
        }
        normal.factor(&lp, &k.d, &k.diag)?;

        // Predictor: the affine-scaling direction.
        for e in 0..nv {
            k.rxz[e] = -k.x[e] * k.z[e];
        }
        for r in 0..m {
            k.rsy[r] = -k.s[r] * k.y[r];
        }
        direction(&lp, &mut k, &mut normal, mu, false)?;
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
        direction(&lp, &mut k, &mut normal, mu, true)?;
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
            direction(&lp, &mut k, &mut normal, mu, true)?;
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
    }
    Err(Error::Lp(format!(
        "interior point: no convergence in {} iterations",
        options.max_iterations
    )))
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
        let mut sums = vec![0.0; n * width];
        for (r, c) in &rows {
            for &e in r {
                sums[e] += c;
            }
        }
        (sums.iter().map(|s| 1.0 / s).collect(), rows)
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
        let objective = |x: &[f64]| w.iter().zip(x).map(|(w, x)| w * x).sum::<f64>();
        let (a, b) = (objective(&sparse.x), objective(&dense.x));
        assert!(((a - b) / b).abs() < 1e-8, "{a} vs {b}");
        for (r, c) in &rows {
            let lhs: f64 = r.iter().map(|&e| sparse.x[e]).sum();
            assert!(lhs >= c - 1e-7, "row {r:?}: {lhs} < {c}");
        }
    }

    #[test]
    fn sparse_factorisation_gives_the_same_bits_on_one_or_two_threads() {
        let (w, rows) = ring(250, 5, 3);
        let (one, two) = (on_threads(1, &w, &rows), on_threads(2, &w, &rows));
        assert!(one.sparse);
        assert!(same_bits(&one.x, &two.x));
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
        let mut sums = vec![0.0; n * n];
        for (r, c) in &rows {
            for &e in r {
                sums[e] += c;
            }
        }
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
        assert!(message.contains("--neighbors"), "{message}");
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
