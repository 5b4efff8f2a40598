//! No factor: conjugate gradients preconditioned by M's diagonal, while M is well conditioned
//! (the first iterations, where the row weights are nearly uniform).
#![allow(clippy::needless_range_loop)]

use super::{Normal, Scaled};
impl Normal {
    /// Sets `scale` to S = diag(M)^(-1/2).
    pub(super) fn unit_diagonal_scale(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) {
        lp.m_diagonal(d, diag, &mut self.scale);
        for v in &mut self.scale {
            *v = 1.0 / v.sqrt();
        }
    }

    /// S² v: the preconditioner of [`super::Factor::Jacobi`] mode.
    pub(super) fn precondition_jacobi(&mut self, v: &[f64], out: &mut [f64]) {
        for i in 0..v.len() {
            out[i] = v[i] * self.scale[i] * self.scale[i];
        }
    }
}
