//! Late in the iteration: the sparse f64 factor of the dominant rows' part of M preconditions
//! conjugate gradients against the exact M.

use super::{Normal, Scaled, SparseNormal};
use faer::Par;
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

impl Normal {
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
    pub(super) fn factor_partial(&mut self, lp: &Scaled, d: &[f64], diag: &[f64]) -> bool {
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
            SparseNormal::build(nv, &self.kept_rows, PARTIAL_MAX_FILL, usize::MAX, self.par)
        else {
            return false;
        };
        let ok = partial
            .factor(&self.kept_rows, &self.kept_d, &self.kept_diag, self.par)
            .is_ok();
        self.partial = Some(partial);
        ok
    }

    /// The partial matrix's inverse applied to v: the preconditioner of [`super::Factor::Partial`]
    /// mode.
    pub(super) fn precondition_partial(&mut self, v: &[f64], out: &mut [f64]) {
        out.copy_from_slice(v);
        let partial = self
            .partial
            .as_mut()
            .expect("partial factor in Partial mode");
        partial.solve(out, Par::Seq);
    }
}
