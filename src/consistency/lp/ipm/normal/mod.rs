//! The normal equations M dx = r of each interior-point iteration, M = AᵀDA + X⁻¹Z, and how
//! they are solved: [`Normal::factor`] picks a strategy per iteration (its files beside this
//! one), [`Normal::solve`] solves with it, by refinement or by preconditioned conjugate
//! gradients against the exact M.

mod double;
mod jacobi;
mod partial;
mod single;

use super::sparse::SparseNormal;
use super::{dot, IpmOptions, Scaled};
use crate::{Error, Result};
use faer::dyn_stack::MemBuffer;
use faer::linalg::cholesky::llt;
use faer::{Mat, Par};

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
pub(super) struct Normal {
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
    pub(super) sparse: Option<SparseNormal>,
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
pub(super) const RESIDUAL_OVER_MU: f64 = 1e-4;

/// max_i |r_i x_i|: the error a residual r of the normal equations puts into the
/// complementarity equations X dz + Z dx = r_xz.
fn weighted_norm(r: &[f64], x: &[f64]) -> f64 {
    r.iter().zip(x).fold(0.0, |m, (r, x)| m.max((r * x).abs()))
}

impl Normal {
    /// # Errors
    /// [`Error::Lp`] when M is dense and its two copies (f64 and f32) would need more than
    /// `dense_limit` bytes.
    pub(super) fn new(lp: &Scaled, options: &IpmOptions) -> Result<Self> {
        let (allow_sparse, dense_limit) = (options.allow_sparse, options.dense_limit_bytes);
        let (nv, m) = (lp.w.len(), lp.rows.len());
        let par = Par::rayon(rayon::current_num_threads().max(1));
        let sparse = if allow_sparse {
            SparseNormal::worth_it(lp, options.nested_dissection_from, par)
        } else {
            None
        };
        let dense = if sparse.is_some() { 0 } else { nv };
        let bytes = (dense * dense) as f64 * 12.0;
        if bytes > dense_limit {
            return Err(Error::Lp(format!(
                "the LP has {nv} variables (one per pair of shapes with a map) and its dense \
                 normal equations would need {:.1} GB, over the {:.0} GB this solver allows; \
                 match fewer pairs: a sparse map graph (RunOptions::neighbors, e.g. 20)",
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
    pub(super) fn factor(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> Result<()> {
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

    /// The preconditioner of the current mode applied to `v`: see each strategy's
    /// `precondition_*`.
    fn precondition(&mut self, v: &[f64], out: &mut [f64]) {
        match self.mode {
            Factor::Jacobi => self.precondition_jacobi(v, out),
            Factor::Partial => self.precondition_partial(v, out),
            Factor::Single => self.precondition_single(v, out),
            Factor::Double => unreachable!("PCG runs only in the preconditioned modes"),
        }
    }

    /// Solves M v = rhs until the residual, weighted by x, is at most `target`: the direction's
    /// error then lands in the complementarity equations only (see [`super::direction`]), where an
    /// error well below μ does not slow the iteration. In f64 mode: the factor's solution plus
    /// up to two refinement steps. In f32 mode: PCG from v = 0; when it has not converged
    /// after [`MAX_CG`] steps, M is factorised in f64 after all (and f32 is not tried again in
    /// this solve of the LP, since M only gets worse conditioned). In partial mode the same
    /// with up to [`MAX_CG_PARTIAL`] steps, and the partial matrix is tried again next
    /// iteration. In Jacobi mode PCG with the diagonal; when it has not converged, this
    /// iteration's M is factorised as [`Normal::factor`] would without the diagonal phase,
    /// which is over.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve(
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
