//! Problem 2 of the paper: the linear program that infers each map's cost from its triangles.
//!
//! minimize Σ_e w_e c_e subject to c_ij + c_jk + c_ki ≥ C_γ for every triangle γ with
//! C_γ > 0, and c_e ≥ 0, where w_e = 1 / Σ_{γ ∋ e} C_γ. An edge in no inconsistent triangle has
//! infinite weight, so its cost is fixed at 0 and it is not a variable; triangles with C_γ = 0
//! are implied by c ≥ 0 and left out.
//!
//! With DTW maps nearly every triangle is inconsistent, so the LP has about n³/6 rows, but
//! only a few per edge are tight at the optimum. [`LpOptions::generation`] can solve it by
//! constraint generation: start from the [`ROWS_PER_EDGE`] costliest triangles of every edge,
//! solve, add for every edge the rows the current costs violate most, and repeat until no row
//! is violated. The last relaxation's optimum then satisfies every row, so it is an optimum of
//! the full LP, with the same objective.
//!
//! The default backend, [`LpSolver::Native`], is a dedicated interior-point method (`ipm.rs`
//! beside this file) whose work per iteration is at most one Cholesky factorisation of an
//! edges × edges matrix plus O(rows) passes (the first iterations need none): the rows' count
//! barely matters, so all rows are solved at once. The general backends go through good_lp,
//! and [`write_mps`] writes the LP for any other solver.

mod ipm;

use super::cycles::TriangleCost;
use crate::{Error, PairTable, Result};
use good_lp::{
    variable, Constraint, Expression, ProblemVariables, Solution, SolverModel, Variable,
};
use std::collections::HashMap;

/// How many of the most violated rows per edge each round of constraint generation adds.
pub const ROWS_PER_EDGE: usize = 2;

/// Which LP solver solves Problem 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum LpSolver {
    /// The crate's own interior-point method for this covering LP (`ipm.rs`): Mehrotra's
    /// predictor–corrector on the edge-space normal equations, factorised by dense Cholesky.
    /// The default: 4× faster than Clarabel at 50 shapes and ~25× at 100, same optimum.
    #[default]
    Native,
    /// Clarabel through good_lp: pure-Rust interior point on the full KKT system.
    Clarabel,
    /// microlp: pure-Rust simplex; returns a vertex of the optimal face; slow past ~30 shapes.
    Microlp,
    /// HiGHS (cargo feature `highs`; needs cmake and a C++ compiler to build).
    #[cfg(feature = "highs")]
    Highs,
}

impl LpSolver {
    /// The solver's name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            LpSolver::Native => "native",
            LpSolver::Clarabel => "clarabel",
            LpSolver::Microlp => "microlp",
            #[cfg(feature = "highs")]
            LpSolver::Highs => "highs",
        }
    }
}

/// How Problem 2 is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct LpOptions {
    /// The backend.
    ///
    /// Default value: [`LpSolver::Native`].
    pub solver: LpSolver,
    /// Solve by constraint generation rather than with every row at once (same optimum).
    /// Measured on DTW maps of MPEG-7 outlines it pays off with microlp (n = 50: 25 s instead
    /// of 58 s) but not with Clarabel or the native solver, whose cost grows with the
    /// variables, not the rows (Clarabel at n = 50: 4.5 s instead of 2.7 s; the native solver
    /// repeats a whole interior-point solve per round).
    ///
    /// Default value: false.
    pub generation: bool,
}

impl LpOptions {
    /// Sets [`LpOptions::solver`].
    pub fn with_solver(mut self, value: LpSolver) -> Self {
        self.solver = value;
        self
    }

    /// Sets [`LpOptions::generation`].
    pub fn with_generation(mut self, value: bool) -> Self {
        self.generation = value;
        self
    }
}

/// The optimum of Problem 2.
#[derive(Debug, Clone, PartialEq)]
pub struct LpSolution {
    /// c_e for each variable edge {i, j}, under both `(i, j)` and `(j, i)`; an edge that is
    /// no variable (in no inconsistent triangle) is fixed at 0 and absent ([`LpSolution::cost`]).
    pub costs: PairTable<f64>,
    /// Σ w_e c_e at the optimum.
    pub objective: f64,
    /// Number of triangle constraints of the full LP (triangles with C_γ > 0).
    pub constraints: usize,
    /// Number of those rows the solver was given (fewer with constraint generation).
    pub rows_solved: usize,
    /// Number of variables (edges in at least one inconsistent triangle).
    pub variables: usize,
}

impl LpSolution {
    /// c_e for the edge {i, j}: its value at the optimum, 0 for an edge that is no variable.
    pub fn cost(&self, i: usize, j: usize) -> f64 {
        self.costs.get(i, j).copied().unwrap_or(0.0)
    }
}

/// Problem 2 in index form: variables are the edges in some inconsistent triangle.
struct Problem2 {
    /// Objective weight w_e per variable.
    weights: Vec<f64>,
    /// The three variables and the right-hand side C_γ of each inconsistent triangle.
    rows: Vec<([usize; 3], f64)>,
}

/// The most variables for which a failed native solve falls back to Clarabel: its KKT system
/// grows with the rows: at 138,000 variables it had not finished after 20 minutes.
const CLARABEL_FALLBACK_MAX: usize = 5_000;

impl Problem2 {
    /// The LP for the triangle costs `triangles`, and the edge `(i, j)`, i < j, of each
    /// variable, in increasing order.
    ///
    /// Memory grows with the triangles and their edges, never with the square of the shapes.
    fn new(triangles: &[TriangleCost]) -> (Problem2, Vec<(usize, usize)>) {
        let edges_of = |t: &TriangleCost| {
            let [i, j, k] = t.shapes;
            [(i, j), (j, k), (i, k)].map(|(a, b)| (a.min(b), a.max(b)))
        };
        // Each edge's sum of C_γ, added in triangle order.
        let mut weight_sum: HashMap<(usize, usize), f64> = HashMap::new();
        for t in triangles {
            for e in edges_of(t) {
                *weight_sum.entry(e).or_insert(0.0) += t.cost;
            }
        }
        let mut edge_of: Vec<(usize, usize)> = weight_sum
            .iter()
            .filter(|&(_, &sum)| sum > 0.0)
            .map(|(&e, _)| e)
            .collect();
        edge_of.sort_unstable();
        let var_of: HashMap<(usize, usize), usize> =
            edge_of.iter().enumerate().map(|(v, &e)| (e, v)).collect();
        let weights = edge_of.iter().map(|e| 1.0 / weight_sum[e]).collect();
        let rows = triangles
            .iter()
            .filter(|t| t.cost > 0.0)
            .map(|t| (edges_of(t).map(|e| var_of[&e]), t.cost))
            .collect();
        (Problem2 { weights, rows }, edge_of)
    }

    /// Solves the LP restricted to `rows` (indices into `self.rows`); values per variable.
    fn solve(&self, rows: &[usize], solver: LpSolver) -> Result<Vec<f64>> {
        if solver == LpSolver::Native {
            let selected: Vec<([usize; 3], f64)> = rows.iter().map(|&r| self.rows[r]).collect();
            // The interior point stops only at a certified optimum; should its Newton systems
            // break down early (not seen on DTW instances, but possible on degenerate tiny
            // ones), Clarabel solves the same rows instead, where it can in reasonable time.
            return match ipm::solve(&self.weights, &selected, &ipm::IpmOptions::default()) {
                Ok(solution) => Ok(solution.x),
                Err(_) if self.weights.len() <= CLARABEL_FALLBACK_MAX => {
                    self.solve(rows, LpSolver::Clarabel)
                }
                Err(error) => Err(error),
            };
        }
        let mut vars = ProblemVariables::new();
        let x: Vec<Variable> = self
            .weights
            .iter()
            .map(|_| vars.add(variable().min(0.0)))
            .collect();
        let objective: Expression = self.weights.iter().zip(&x).map(|(&w, &v)| w * v).sum();
        let unsolved = vars.minimise(objective);
        let constraints = rows.iter().map(|&r| {
            let ([a, b, c], rhs) = self.rows[r];
            (x[a] + x[b] + x[c]).geq(rhs)
        });
        match solver {
            LpSolver::Native => unreachable!("solved above"),
            LpSolver::Clarabel => solve_model(unsolved.using(good_lp::clarabel), constraints, &x),
            LpSolver::Microlp => solve_model(unsolved.using(good_lp::microlp), constraints, &x),
            #[cfg(feature = "highs")]
            LpSolver::Highs => solve_model(
                unsolved.using(good_lp::highs).set_option("solver", "ipm"),
                constraints,
                &x,
            ),
        }
    }

    /// Rows not yet `taken` that `values` violate: for each variable, the [`ROWS_PER_EDGE`]
    /// most violated rows through it, in increasing row order.
    fn most_violated(&self, values: &[f64], taken: &[bool], tolerance: f64) -> Vec<usize> {
        let mut best: Vec<Vec<(f64, usize)>> = vec![Vec::new(); self.weights.len()];
        for (r, &(vars, rhs)) in self.rows.iter().enumerate() {
            if taken[r] {
                continue;
            }
            let violation = rhs - vars.iter().map(|&v| values[v]).sum::<f64>();
            if violation <= tolerance {
                continue;
            }
            for v in vars {
                let list = &mut best[v];
                list.push((violation, r));
                if list.len() > ROWS_PER_EDGE {
                    list.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
                    list.truncate(ROWS_PER_EDGE);
                }
            }
        }
        let mut rows: Vec<usize> = best.into_iter().flatten().map(|(_, r)| r).collect();
        rows.sort_unstable();
        rows.dedup();
        rows
    }
}

/// Adds `constraints` to a backend's model, solves it, and reads the values of `x`.
fn solve_model<M: SolverModel>(
    model: M,
    constraints: impl IntoIterator<Item = Constraint>,
    x: &[Variable],
) -> Result<Vec<f64>> {
    let solution = model
        .with_all(constraints)
        .solve()
        .map_err(|e| Error::Lp(e.to_string()))?;
    Ok(x.iter().map(|&v| solution.value(v)).collect())
}

/// Writes Problem 2 for the triangle costs `triangles` in free MPS, the format
/// every LP solver reads, so that its optimum can be checked independently: variable `c_I_J`
/// is the cost of the edge {I, J} (I < J, shape indices in the run's order), row `t_I_J_K`
/// the triangle's constraint, numbers in shortest round-trip form. The objective Σ w_e c_e is
/// the one `iterations.csv` reports as `lp_objective`.
///
/// # Errors
/// Whatever `out` returns.
pub fn write_mps(triangles: &[TriangleCost], out: &mut dyn std::io::Write) -> std::io::Result<()> {
    let (problem, edge_of) = Problem2::new(triangles);
    let column = |v: usize| format!("c_{}_{}", edge_of[v].0, edge_of[v].1);
    // The rows of `problem`, in its order: the triangles that cost something.
    let row_names: Vec<String> = triangles
        .iter()
        .filter(|t| t.cost > 0.0)
        .map(|t| format!("t_{}_{}_{}", t.shapes[0], t.shapes[1], t.shapes[2]))
        .collect();
    let mut rows_of: Vec<Vec<usize>> = vec![Vec::new(); problem.weights.len()];
    for (r, (vars, _)) in problem.rows.iter().enumerate() {
        for &v in vars {
            rows_of[v].push(r);
        }
    }
    writeln!(out, "NAME problem2\nROWS\n N obj")?;
    for name in &row_names {
        writeln!(out, " G {name}")?;
    }
    writeln!(out, "COLUMNS")?;
    for (v, rows) in rows_of.iter().enumerate() {
        let name = column(v);
        writeln!(out, " {name} obj {}", problem.weights[v])?;
        for &r in rows {
            writeln!(out, " {name} {} 1", row_names[r])?;
        }
    }
    writeln!(out, "RHS")?;
    for (name, (_, rhs)) in row_names.iter().zip(&problem.rows) {
        writeln!(out, " rhs {name} {rhs}")?;
    }
    writeln!(out, "ENDATA")
}

/// What the native solver's sparse factorisation of Problem 2 needs ([`normal_fill`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NormalFill {
    /// Variables: edges in at least one inconsistent triangle.
    pub variables: usize,
    /// Rows: inconsistent triangles.
    pub rows: usize,
    /// Entries of the lower triangle of the normal matrix M (one per pair of edges that share
    /// a triangle, and the diagonal).
    pub matrix_entries: usize,
    /// Entries of the lower triangle of M's Cholesky factor in the fill-reducing (AMD) order
    /// the solver uses: 8 bytes each in f64.
    pub factor_entries: usize,
}

/// The size of Problem 2's normal matrix and of its sparse Cholesky factor for the triangle
/// costs `triangles`, from a symbolic factorisation alone (nothing is solved): the memory a
/// sparse interior-point iteration needs, for any size of collection. `None` when the
/// symbolic factorisation fails.
///
/// # Complexity
/// O(rows) to build the pattern, then the AMD ordering and symbolic factorisation, about
/// O(factor entries).
pub fn normal_fill(triangles: &[TriangleCost]) -> Option<NormalFill> {
    let (problem, _) = Problem2::new(triangles);
    let rows: Vec<[u32; 3]> = problem
        .rows
        .iter()
        .map(|(r, _)| {
            let mut r = r.map(|e| e as u32);
            r.sort_unstable();
            r
        })
        .collect();
    let (matrix_entries, factor_entries) = ipm::normal_fill(problem.weights.len(), &rows)?;
    Some(NormalFill {
        variables: problem.weights.len(),
        rows: rows.len(),
        matrix_entries,
        factor_entries,
    })
}

/// Solves Problem 2 for `n` shapes and the triangle costs `triangles`.
///
/// # Errors
/// [`Error::Lp`] when the backend fails (the LP itself is always feasible and bounded).
///
/// # Complexity
/// At most n(n − 1)/2 variables and one row, of three nonzeros, per inconsistent triangle;
/// with generation, a few rounds over a working set of a few rows per edge.
pub fn solve_problem2(
    n: usize,
    triangles: &[TriangleCost],
    options: &LpOptions,
) -> Result<LpSolution> {
    let (problem, edge_of) = Problem2::new(triangles);
    let mut solution = LpSolution {
        costs: PairTable::new(n),
        objective: 0.0,
        constraints: problem.rows.len(),
        rows_solved: 0,
        variables: edge_of.len(),
    };
    if problem.rows.is_empty() {
        return Ok(solution);
    }
    let (values, rows_solved) = if options.generation {
        let tolerance = 1e-9 * problem.rows.iter().map(|r| r.1).fold(0.0, f64::max);
        let mut taken = vec![false; problem.rows.len()];
        let mut values = vec![0.0; problem.weights.len()];
        let mut working = Vec::new();
        loop {
            let new_rows = problem.most_violated(&values, &taken, tolerance);
            if new_rows.is_empty() {
                break (values, working.len());
            }
            for &r in &new_rows {
                taken[r] = true;
            }
            working.extend(new_rows);
            working.sort_unstable();
            values = problem.solve(&working, options.solver)?;
        }
    } else {
        let all: Vec<usize> = (0..problem.rows.len()).collect();
        (problem.solve(&all, options.solver)?, all.len())
    };
    solution.rows_solved = rows_solved;
    for (v, &(i, j)) in edge_of.iter().enumerate() {
        // Solvers may return tiny negative values within their feasibility tolerance.
        let value = values[v].max(0.0);
        solution.costs.insert(i, j, value);
        solution.costs.insert(j, i, value);
        solution.objective += problem.weights[v] * value;
    }
    Ok(solution)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(i: usize, j: usize, k: usize, cost: f64) -> TriangleCost {
        TriangleCost {
            shapes: [i, j, k],
            cost,
        }
    }

    fn every_variant() -> Vec<LpOptions> {
        let mut v = Vec::new();
        for solver in [LpSolver::Native, LpSolver::Clarabel, LpSolver::Microlp] {
            for generation in [false, true] {
                v.push(LpOptions { solver, generation });
            }
        }
        v
    }

    /// Four shapes whose edge {0,1} is bad: both triangles through it cost 0.2, the others 0.
    fn one_bad_edge() -> [TriangleCost; 4] {
        [
            tri(0, 1, 2, 0.2),
            tri(0, 1, 3, 0.2),
            tri(0, 2, 3, 0.0),
            tri(1, 2, 3, 0.0),
        ]
    }

    #[test]
    fn one_bad_edge_among_four_shapes() {
        let t = one_bad_edge();
        for options in every_variant() {
            let s = solve_problem2(4, &t, &options).unwrap();
            assert_eq!(s.constraints, 2);
            // Variables: {0,1}, {0,2}, {1,2}, {0,3}, {1,3}.
            assert_eq!(s.variables, 5);
            assert!(
                (s.cost(0, 1) - 0.2).abs() < 1e-6,
                "{options:?}: {:?}",
                s.costs
            );
            assert!((s.cost(1, 0) - 0.2).abs() < 1e-6);
            assert!(s.cost(0, 2).abs() < 1e-6 && s.cost(3, 2).abs() < 1e-6);
            // w_{01} = 1/0.4, so the objective is 0.2 / 0.4.
            assert!((s.objective - 0.5).abs() < 1e-7);
        }
    }

    #[test]
    fn mps_lists_the_lp_by_columns() {
        let mut text = Vec::new();
        write_mps(&one_bad_edge(), &mut text).unwrap();
        // w_{01} = 1 / (0.2 + 0.2), every other edge of a costly triangle 1 / 0.2; the
        // triangles that cost nothing are no rows.
        let expected = "NAME problem2\nROWS\n N obj\n G t_0_1_2\n G t_0_1_3\nCOLUMNS\n\
            \x20c_0_1 obj 2.5\n c_0_1 t_0_1_2 1\n c_0_1 t_0_1_3 1\n\
            \x20c_0_2 obj 5\n c_0_2 t_0_1_2 1\n\
            \x20c_0_3 obj 5\n c_0_3 t_0_1_3 1\n\
            \x20c_1_2 obj 5\n c_1_2 t_0_1_2 1\n\
            \x20c_1_3 obj 5\n c_1_3 t_0_1_3 1\n\
            RHS\n rhs t_0_1_2 0.2\n rhs t_0_1_3 0.2\nENDATA\n";
        assert_eq!(String::from_utf8(text).unwrap(), expected);
    }

    #[test]
    fn consistent_collection_has_an_empty_lp() {
        let t = [tri(0, 1, 2, 0.0)];
        let s = solve_problem2(3, &t, &LpOptions::default()).unwrap();
        assert_eq!((s.constraints, s.variables, s.objective), (0, 0, 0.0));
        assert!(s.costs.values().all(|&c| c == 0.0));
    }
}
