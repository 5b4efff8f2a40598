//! M = AᵀDA + diag as a sparse matrix, factorised by faer's supernodal sparse Cholesky: for the
//! normal equations of sparse map graphs, and for the partial matrix of the dominant rows.

use super::Scaled;
use crate::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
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

/// From this many variables on, a nested-dissection order (multilevel bisection, feral-metis)
/// is computed beside AMD and the one whose factor takes fewer flops is used. On the first LP
/// of 10,400 warped MPEG-7 outlines (138,159 variables) AMD's factor takes 1.95 · 10¹¹ flops
/// and nested dissection's 1.20 · 10¹¹, a factorisation 6.2 s against 3.3 s; at 34,889
/// variables 1.45 · 10¹⁰ against 0.66 · 10¹⁰. Below, AMD alone: the order is computed once
/// per solve, and a smaller LP's solution keeps the last bits it has always had.
pub(crate) const NESTED_DISSECTION_MIN_VARIABLES: usize = 50_000;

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
    let (symbolic, _) =
        fill_reducing_symbolic(nv, &col_ptr, &row_idx, NESTED_DISSECTION_MIN_VARIABLES)?;
    Some((row_idx.len(), symbolic.len_val()))
}

/// The symbolic Cholesky factorisation of the lower pattern `col_ptr`, `row_idx` in AMD
/// order, or from `nd_from` variables on (by default [`NESTED_DISSECTION_MIN_VARIABLES`]) in
/// whichever of AMD and nested dissection needs fewer flops ([`factor_flops`]; AMD on a tie),
/// and whether that is nested dissection. Deterministic: both orders depend on the pattern
/// alone (feral-metis with its fixed seed).
fn fill_reducing_symbolic(
    nv: usize,
    col_ptr: &[usize],
    row_idx: &[usize],
    nd_from: usize,
) -> Option<(SymbolicCholesky<usize>, bool)> {
    let pattern = SymbolicSparseColMatRef::new_checked(nv, nv, col_ptr, None, row_idx);
    let amd = factorize_symbolic_cholesky(
        pattern,
        Side::Lower,
        SymmetricOrdering::Amd,
        Default::default(),
    )
    .ok()?;
    if nv < nd_from {
        return Some((amd, false));
    }
    let Some(forward) = nested_dissection(nv, col_ptr, row_idx) else {
        return Some((amd, false));
    };
    let mut inverse = vec![0; nv];
    for (new, &old) in forward.iter().enumerate() {
        inverse[old] = new;
    }
    let order = PermRef::new_checked(&forward, &inverse, nv);
    let nd = factorize_symbolic_cholesky(
        pattern,
        Side::Lower,
        SymmetricOrdering::Custom(order),
        Default::default(),
    )
    .ok();
    match nd {
        Some(nd) if factor_flops(&nd) < factor_flops(&amd) => Some((nd, true)),
        _ => Some((amd, false)),
    }
}

/// A nested-dissection order (new position → variable) of the graph whose lower triangle is
/// `col_ptr`, `row_idx` (diagonal included), from feral-metis; `None` when it fails or the
/// pattern is too large for its 32-bit indices.
fn nested_dissection(nv: usize, col_ptr: &[usize], row_idx: &[usize]) -> Option<Vec<usize>> {
    // feral-metis takes the full symmetric pattern without the diagonal.
    let mut degree = vec![0usize; nv];
    for col in 0..nv {
        for &row in &row_idx[col_ptr[col]..col_ptr[col + 1]] {
            if row != col {
                degree[row] += 1;
                degree[col] += 1;
            }
        }
    }
    let mut full_ptr = Vec::with_capacity(nv + 1);
    full_ptr.push(0i32);
    for &d in &degree {
        let next = *full_ptr.last().expect("starts with 0") as usize + d;
        full_ptr.push(i32::try_from(next).ok()?);
    }
    let mut fill: Vec<usize> = full_ptr[..nv].iter().map(|&p| p as usize).collect();
    let mut full_idx = vec![0i32; *full_ptr.last().expect("n + 1 entries") as usize];
    for col in 0..nv {
        for &row in &row_idx[col_ptr[col]..col_ptr[col + 1]] {
            if row != col {
                full_idx[fill[col]] = row as i32;
                fill[col] += 1;
                full_idx[fill[row]] = col as i32;
                fill[row] += 1;
            }
        }
    }
    for col in 0..nv {
        full_idx[full_ptr[col] as usize..full_ptr[col + 1] as usize].sort_unstable();
    }
    let pattern = feral_metis::CscPattern::new(nv, &full_ptr, &full_idx)?;
    let order = feral_metis::metis_order(&pattern).ok()?;
    let order: Vec<usize> = order.into_iter().map(|v| v as usize).collect();
    // A permutation of the variables, or nothing.
    let mut seen = vec![false; nv];
    let valid = order.len() == nv
        && order
            .iter()
            .all(|&v| v < nv && !std::mem::replace(&mut seen[v], true));
    valid.then_some(order)
}

/// The flops of a numeric factorisation with `symbolic`: Σ c², c each column's entry count
/// (supernodal; the simplicial factor of a small matrix counts its entries instead).
fn factor_flops(symbolic: &SymbolicCholesky<usize>) -> f64 {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => (0..s.n_supernodes())
            .map(|k| {
                let width = s.supernode_end()[k] - s.supernode_begin()[k];
                let below = s.supernode(k).pattern().len();
                (0..width)
                    .map(|c| ((width - c + below) as f64).powi(2))
                    .sum::<f64>()
            })
            .sum(),
        SymbolicCholeskyRaw::Simplicial(_) => symbolic.len_val() as f64,
    }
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
    /// Whether the factor is in nested-dissection order (else AMD).
    pub(super) nested_dissection: bool,
}

impl SparseNormal {
    /// The sparse structure of `lp`'s M, when it has enough variables, is sparse itself and
    /// its factor fills in little enough ([`SPARSE_MIN_VARIABLES`], [`SPARSE_MAX_DENSITY`],
    /// [`SPARSE_MAX_FILL`]); nested dissection is weighed against AMD from `nd_from`
    /// variables on.
    pub(super) fn worth_it(lp: &Scaled, nd_from: usize, par: Par) -> Option<SparseNormal> {
        let nv = lp.w.len();
        if nv < SPARSE_MIN_VARIABLES {
            return None;
        }
        Self::build(nv, &lp.rows, SPARSE_MAX_FILL, nd_from, par)
    }

    /// The sparse structure of AᵀDA + diag for these rows over `nv` variables, when M has at
    /// most [`SPARSE_MAX_DENSITY`] of a dense triangle's entries and its factor at most
    /// `max_fill` (ordered as [`fill_reducing_symbolic`] with `nd_from`).
    pub(super) fn build(
        nv: usize,
        rows: &[[u32; 3]],
        max_fill: f64,
        nd_from: usize,
        par: Par,
    ) -> Option<SparseNormal> {
        let (col_ptr, row_idx) = lower_pattern(nv, rows);
        let dense_lower = nv as f64 * (nv as f64 + 1.0) / 2.0;
        if row_idx.len() as f64 > SPARSE_MAX_DENSITY * dense_lower {
            return None;
        }
        let (symbolic, nested_dissection) =
            fill_reducing_symbolic(nv, &col_ptr, &row_idx, nd_from)?;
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
            nested_dissection,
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
