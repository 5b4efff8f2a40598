//! The f64 Cholesky factor of M (dense, or sparse for sparse map graphs): solve plus
//! iterative refinement.

use super::{Factor, Normal, Scaled};
use crate::{Error, Result};
use faer::dyn_stack::MemStack;
use faer::linalg::cholesky::llt;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::{Conj, Mat, MatMut, Par};
impl Normal {
    /// Assembles M in f64 (lower triangle) and factorises it in place.
    pub(super) fn factor_double(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> Result<()> {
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

    /// v ← L⁻ᵀ L⁻¹ v with the f64 factor.
    pub(super) fn solve_double(&mut self, v: &mut [f64]) {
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
}
