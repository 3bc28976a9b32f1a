//! Linear solves `K x = b` of the (symmetric indefinite) saddle-point
//! tangent with faer's LU factorisations:
//!
//! * [`LinearSolver::DenseLu`]: dense partial-pivoting LU `P K = L U`
//!   (verification meshes; `O(n^3)`);
//! * [`LinearSolver::SparseLu`]: sparse LU with partial (row) pivoting after a
//!   fill-reducing column ordering (faer's `SymbolicLu` / `Lu`). The pattern
//!   (compressed-column structure, triplet order) and the symbolic
//!   factorisation are computed once per [`LinearSystemSolver`] and reused
//!   while the triplet index sequence is unchanged (it is, for one problem).

use faer::prelude::*;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::assembly::Tangent;
use crate::error::ShellError;

/// Which factorisation solves the Newton systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolver {
    /// Dense partial-pivoting LU.
    DenseLu,
    /// Sparse LU with partial pivoting, symbolic factorisation reused (default).
    #[default]
    SparseLu,
}

/// Cached sparse structure: pattern, triplet order and symbolic LU.
#[derive(Debug, Clone)]
struct SparsePattern {
    rows: Vec<usize>,
    cols: Vec<usize>,
    symbolic: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    lu: SymbolicLu<usize>,
}

/// A linear solver with its reusable state.
#[derive(Debug, Clone, Default)]
pub struct LinearSystemSolver {
    /// The factorisation used.
    pub kind: LinearSolver,
    pattern: Option<SparsePattern>,
    /// Symbolic factorisations computed so far.
    pub symbolic_factorisations: usize,
}

fn lin_err(reason: String) -> ShellError {
    ShellError::LinearSolve { reason }
}

fn finite(x: Vec<f64>) -> Result<Vec<f64>, ShellError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(x)
    } else {
        Err(lin_err("singular tangent (non-finite solution)".into()))
    }
}

/// Solves `K x = b` with a dense partial-pivoting LU; fails on non-finite output.
pub fn solve_dense(k: &Mat<f64>, b: &[f64]) -> Result<Vec<f64>, ShellError> {
    let n = b.len();
    if k.nrows() != n || k.ncols() != n {
        return Err(lin_err(format!(
            "matrix {}x{} vs right-hand side {n}",
            k.nrows(),
            k.ncols()
        )));
    }
    let rhs = Col::<f64>::from_fn(n, |i| b[i]);
    let x = k.partial_piv_lu().solve(&rhs);
    finite((0..n).map(|i| x[i]).collect())
}

impl LinearSystemSolver {
    /// A solver of the given kind with an empty cache.
    pub fn new(kind: LinearSolver) -> Self {
        Self {
            kind,
            pattern: None,
            symbolic_factorisations: 0,
        }
    }

    /// Solves `K x = b`.
    pub fn solve(&mut self, k: &Tangent, b: &[f64]) -> Result<Vec<f64>, ShellError> {
        if b.len() != k.size {
            return Err(lin_err(format!(
                "matrix {0}x{0} vs right-hand side {1}",
                k.size,
                b.len()
            )));
        }
        match self.kind {
            LinearSolver::DenseLu => solve_dense(&k.to_dense(), b),
            LinearSolver::SparseLu => self.solve_sparse(k, b),
        }
    }

    fn solve_sparse(&mut self, k: &Tangent, b: &[f64]) -> Result<Vec<f64>, ShellError> {
        let n = k.size;
        let reusable = self
            .pattern
            .as_ref()
            .is_some_and(|p| p.symbolic.nrows() == n && p.rows == k.rows && p.cols == k.cols);
        if !reusable {
            let pairs: Vec<Pair<usize, usize>> = k
                .rows
                .iter()
                .zip(&k.cols)
                .map(|(&row, &col)| Pair { row, col })
                .collect();
            let (symbolic, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
                .map_err(|e| lin_err(format!("sparse pattern: {e:?}")))?;
            let lu = SymbolicLu::try_new(symbolic.as_ref())
                .map_err(|e| lin_err(format!("symbolic LU: {e:?}")))?;
            self.symbolic_factorisations += 1;
            self.pattern = Some(SparsePattern {
                rows: k.rows.clone(),
                cols: k.cols.clone(),
                symbolic,
                argsort,
                lu,
            });
        }
        let p = self
            .pattern
            .as_ref()
            .ok_or_else(|| lin_err("sparse pattern missing".into()))?;
        let a = SparseColMat::new_from_argsort(p.symbolic.clone(), &p.argsort, &k.values)
            .map_err(|e| lin_err(format!("sparse values: {e:?}")))?;
        let lu = Lu::try_new_with_symbolic(p.lu.clone(), a.as_ref())
            .map_err(|e| lin_err(format!("sparse LU: {e}")))?;
        let rhs = Col::<f64>::from_fn(n, |i| b[i]);
        let x = lu.solve(&rhs);
        finite((0..n).map(|i| x[i]).collect())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn solves_a_saddle_point_system() {
        // [[2, 1], [1, 0]] x = [3, 1] -> x = [1, 1]
        let k = Mat::from_fn(2, 2, |i, j| [[2.0, 1.0], [1.0, 0.0]][i][j]);
        let x = solve_dense(&k, &[3.0, 1.0]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14);
    }

    /// Seeded indefinite saddle-point triplets `[[A, B], [B^T, 0]]` with duplicates.
    fn saddle(n: usize, m: usize, seed: u64) -> Tangent {
        let mut state = seed;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut t = Tangent {
            size: n + m,
            rows: vec![],
            cols: vec![],
            values: vec![],
        };
        let push = |t: &mut Tangent, i, j, v| {
            t.rows.push(i);
            t.cols.push(j);
            t.values.push(v);
        };
        for i in 0..n {
            push(&mut t, i, i, 4.0 + rnd());
            push(&mut t, i, i, 1.0); // duplicate, summed
            if i + 1 < n {
                let v = rnd();
                push(&mut t, i, i + 1, v);
                push(&mut t, i + 1, i, v);
            }
        }
        for q in 0..m {
            for i in [2 * q, 2 * q + 1, (5 * q + 3) % n] {
                let v = 1.0 + rnd();
                push(&mut t, i, n + q, v);
                push(&mut t, n + q, i, v);
            }
        }
        t
    }

    #[test]
    fn sparse_and_dense_lu_agree_and_symbolic_is_reused() {
        for (n, m) in [(6, 2), (40, 10), (200, 60)] {
            let mut k = saddle(n, m, 7 + n as u64);
            let b: Vec<f64> = (0..n + m).map(|i| (i as f64 * 0.37).sin()).collect();
            let mut sparse = LinearSystemSolver::new(LinearSolver::SparseLu);
            for round in 0..2 {
                let xd = LinearSystemSolver::new(LinearSolver::DenseLu)
                    .solve(&k, &b)
                    .unwrap();
                let xs = sparse.solve(&k, &b).unwrap();
                let scale = xd.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
                let err = xd
                    .iter()
                    .zip(&xs)
                    .fold(0.0_f64, |a, (d, s)| a.max((d - s).abs()));
                assert!(
                    err <= 1e3 * f64::EPSILON * (n + m) as f64 * scale,
                    "n = {n}, round {round}: {err:e}"
                );
                // residual of the sparse solution
                let kd = k.to_dense();
                for i in 0..n + m {
                    let r: f64 = (0..n + m).map(|j| kd[(i, j)] * xs[j]).sum::<f64>() - b[i];
                    assert!(r.abs() < 1e-10 * scale);
                }
                for v in k.values.iter_mut() {
                    *v *= 1.5; // same pattern, new values
                }
            }
            assert_eq!(sparse.symbolic_factorisations, 1);
        }
    }
}
