//! Mixed precision: an f32 Cholesky factor of the Jacobi-scaled M preconditions conjugate
//! gradients in f64, while the iterate is far enough from the optimum for it to be accurate.
#![allow(clippy::needless_range_loop)]

use super::{Normal, Scaled};
use faer::dyn_stack::MemStack;
use faer::linalg::cholesky::llt;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::{Conj, Mat, MatMut, Par};
impl Normal {
    /// Assembles S M S in f32 (unit diagonal; off-diagonal entries d_γ s_a s_b, one term each
    /// for a complete graph) and factorises it; false when a pivot breaks down.
    pub(super) fn factor_single(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> bool {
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

    /// out = S (L₃₂ L₃₂ᵀ)⁻¹ S v: the preconditioner of [`super::Factor::Single`] mode. S v is scaled to
    /// a unit maximum before rounding to f32 (and back after), so tiny residuals late in CG
    /// neither underflow nor lose digits.
    pub(super) fn precondition_single(&mut self, v: &[f64], out: &mut [f64]) {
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
}
