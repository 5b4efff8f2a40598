//! M = AᵀDA + diag as a sparse matrix, factorised by faer's supernodal sparse Cholesky: for the
//! normal equations of sparse map graphs, and for the partial matrix of the dominant rows.

use super::Scaled;
use crate::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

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

/// The lower triangle of M's pattern (AᵀDA + diag for `rows` over `nv` variables) in
/// compressed columns: column pointers and sorted row indices.
fn lower_pattern(nv: usize, rows: &[[u32; 3]]) -> (Vec<usize>, Vec<usize>) {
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
    (col_ptr, row_idx)
}

/// The entries of the lower triangles of M (the pattern of AᵀDA + diag for `rows` over `nv`
/// variables) and of its AMD-ordered Cholesky factor: what a sparse factorisation needs,
/// whether or not [`SparseNormal::worth_it`] would take it. `None` when the symbolic
/// factorisation fails.
pub(crate) fn normal_fill(nv: usize, rows: &[[u32; 3]]) -> Option<(usize, usize)> {
    let (col_ptr, row_idx) = lower_pattern(nv, rows);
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

/// M = AᵀDA + diag as a sparse matrix with a fixed pattern (two edges are coupled when they
/// share a triangle), its symbolic Cholesky factorisation (fill-reducing AMD order, computed
/// once per solve) and the numeric factor of the current iteration.
pub(super) struct SparseNormal {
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

impl SparseNormal {
    /// The sparse structure of `lp`'s M, when it has enough variables, is sparse itself and
    /// its factor fills in little enough ([`SPARSE_MIN_VARIABLES`], [`SPARSE_MAX_DENSITY`],
    /// [`SPARSE_MAX_FILL`]).
    pub(super) fn worth_it(lp: &Scaled, par: Par) -> Option<SparseNormal> {
        let nv = lp.w.len();
        if nv < SPARSE_MIN_VARIABLES {
            return None;
        }
        Self::build(nv, &lp.rows, SPARSE_MAX_FILL, par)
    }

    /// The sparse structure of AᵀDA + diag for these rows over `nv` variables, when M has at
    /// most [`SPARSE_MAX_DENSITY`] of a dense triangle's entries and its factor at most
    /// `max_fill`.
    pub(super) fn build(
        nv: usize,
        rows: &[[u32; 3]],
        max_fill: f64,
        par: Par,
    ) -> Option<SparseNormal> {
        let (col_ptr, row_idx) = lower_pattern(nv, rows);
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
    pub(super) fn factor(
        &mut self,
        rows: &[[u32; 3]],
        d: &[f64],
        diag: &[f64],
        par: Par,
    ) -> Result<()> {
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
    pub(super) fn solve(&mut self, v: &mut [f64], par: Par) {
        let n = v.len();
        LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(v, n, 1),
            par,
            MemStack::new(&mut self.mem),
        );
    }
}
