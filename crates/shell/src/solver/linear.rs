//! Linear solves `K x = b` of the (symmetric indefinite) saddle-point
//! tangent with faer's LU factorisations:
//!
//! * [`LinearSolver::DenseLu`]: dense partial-pivoting LU `P K = L U`
//!   (verification meshes; `O(n^3)`);
//! * [`LinearSolver::SparseLblt`] (default): the tangent is symmetric, so
//!   the sparse symmetric indefinite `P K P^T = L B L^T` of
//!   [`crate::solver::ldlt`] (supernodal Bunch-Kaufman, KKT-aware AMD
//!   ordering), about 1.6 to 1.9 times faster than the LU below on the
//!   shells (`benches/newton.rs`). It pivots only within supernodes, so
//!   every solution is checked by its backward error
//!   `max|K x - b| / max(|K| |x| + |b|)` against [`LBLT_BACKWARD_ERROR`];
//!   a factorisation that fails, or a solution that fails the check, is
//!   redone by the LU ([`LinearSystemSolver::lu_fallbacks`] counts them);
//! * [`LinearSolver::SparseLu`]: sparse LU with partial (row) pivoting after a
//!   fill-reducing column ordering (COLAMD), on faer's **supernodal** path,
//!   forced: for our FE matrices faer's automatic choice picks its
//!   simplicial LU, which took 45 % of a Newton iteration on the default
//!   single shell (issue 26). Per [`LinearSystemSolver`], computed once and
//!   reused while the triplet index sequence is unchanged (it is, for one
//!   problem): the compressed-column pattern, the slot of every triplet in
//!   its values (so that each solve scatters the triplets straight into the
//!   values, with no sort), the symbolic factorisation, and the numeric
//!   factorisation's storage and workspace.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::prelude::*;
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{Pair, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Mat, Par};
use serde::{Deserialize, Serialize};

use crate::assembly::Tangent;
use crate::error::ShellError;

/// Which factorisation solves the Newton systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolver {
    /// Dense partial-pivoting LU.
    DenseLu,
    /// Sparse supernodal LU with partial pivoting, pattern, symbolic
    /// factorisation and storage reused.
    SparseLu,
    /// Sparse symmetric indefinite LBLT, checked by its backward error,
    /// the LU where it fails (default).
    #[default]
    SparseLblt,
}

/// Largest backward error `max_i |K x - b|_i / max_i (|K| |x| + |b|)_i` of
/// an LBLT solution before the LU redoes it. Partial-pivoting LU reaches
/// about 1e-16 on these tangents; 1e-10 leaves a Newton step exact to far
/// below Newton's own tolerance.
pub const LBLT_BACKWARD_ERROR: f64 = 1e-10;

/// Cached sparse structure: pattern, triplet slots, symbolic LU, and the
/// numeric factorisation's storage.
struct SparsePattern {
    rows: Vec<usize>,
    cols: Vec<usize>,
    symbolic: SymbolicSparseColMat<usize>,
    /// `slots[k]`: where triplet `k` lands in the compressed-column values.
    slots: Vec<usize>,
    values: Vec<f64>,
    lu: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    workspace: MemBuffer,
}

impl std::fmt::Debug for SparsePattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparsePattern")
            .field("size", &self.symbolic.nrows())
            .field("triplets", &self.rows.len())
            .field("nonzeros", &self.values.len())
            .finish()
    }
}

/// A linear solver with its reusable state. Cloning it clones the solver
/// kind, not the cache (the clone computes its own pattern on first use).
#[derive(Debug, Default)]
pub struct LinearSystemSolver {
    /// The factorisation used.
    pub kind: LinearSolver,
    pattern: Option<SparsePattern>,
    lblt: Option<crate::solver::ldlt::SparseLblt>,
    /// Symbolic factorisations computed so far (LU patterns).
    pub symbolic_factorisations: usize,
    /// Solves the LBLT could not do within [`LBLT_BACKWARD_ERROR`], redone
    /// by the LU.
    pub lu_fallbacks: usize,
}

/// Backward error `max_i |K x - b|_i / max_i (|K| |x| + |b|)_i` of `x`.
pub fn backward_error(k: &Tangent, x: &[f64], b: &[f64]) -> f64 {
    let mut r: Vec<f64> = b.iter().map(|v| -v).collect();
    let mut scale: Vec<f64> = b.iter().map(|v| v.abs()).collect();
    for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
        r[i] += v * x[j];
        scale[i] += (v * x[j]).abs();
    }
    let num = r.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let den = scale.iter().fold(0.0_f64, |a, v| a.max(*v));
    if den > 0.0 {
        num / den
    } else {
        num
    }
}

impl Clone for LinearSystemSolver {
    fn clone(&self) -> Self {
        Self::new(self.kind)
    }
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

impl SparsePattern {
    /// The pattern of `k`'s triplets, their slots and the (supernodal)
    /// symbolic factorisation.
    fn new(k: &Tangent) -> Result<Self, ShellError> {
        let n = k.size;
        let pairs: Vec<Pair<usize, usize>> = k
            .rows
            .iter()
            .zip(&k.cols)
            .map(|(&row, &col)| Pair { row, col })
            .collect();
        let (symbolic, _) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
            .map_err(|e| lin_err(format!("sparse pattern: {e:?}")))?;
        let (col_ptr, row_idx) = (symbolic.col_ptr(), symbolic.row_idx());
        let slots = pairs
            .iter()
            .map(|p| {
                let (start, end) = (col_ptr[p.col], col_ptr[p.col + 1]);
                row_idx[start..end]
                    .binary_search(&p.row)
                    .map(|i| start + i)
                    .map_err(|_| lin_err("sparse pattern: a triplet has no slot".into()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let lu = factorize_symbolic_lu(
            symbolic.as_ref(),
            LuSymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .map_err(|e| lin_err(format!("symbolic LU: {e:?}")))?;
        let req = StackReq::any_of(&[
            lu.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
            lu.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let workspace =
            MemBuffer::try_new(req).map_err(|_| lin_err("sparse LU workspace".into()))?;
        Ok(Self {
            rows: k.rows.clone(),
            cols: k.cols.clone(),
            values: vec![0.0; row_idx.len()],
            symbolic,
            slots,
            lu,
            numeric: NumericLu::new(),
            workspace,
        })
    }

    fn fits(&self, k: &Tangent) -> bool {
        self.symbolic.nrows() == k.size && self.rows == k.rows && self.cols == k.cols
    }

    /// Scatters `k`'s values (duplicates summed), factorises, and solves
    /// for `b` if one is given (faer's numeric factors borrow their storage,
    /// so each solve follows its own factorisation).
    fn factorize_and_solve(
        &mut self,
        k: &Tangent,
        b: Option<&[f64]>,
    ) -> Result<Option<Vec<f64>>, ShellError> {
        self.values.fill(0.0);
        for (&slot, &v) in self.slots.iter().zip(&k.values) {
            self.values[slot] += v;
        }
        let a = SparseColMatRef::new(self.symbolic.as_ref(), &self.values);
        let lu = self
            .lu
            .factorize_numeric_lu(
                &mut self.numeric,
                a,
                Par::Seq,
                MemStack::new(&mut self.workspace),
                Default::default(),
            )
            .map_err(|e| lin_err(format!("sparse LU: {e:?}")))?;
        let Some(b) = b else { return Ok(None) };
        let mut x = Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
        lu.solve_in_place_with_conj(
            Conj::No,
            x.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.workspace),
        );
        finite((0..b.len()).map(|i| x[(i, 0)]).collect()).map(Some)
    }
}

impl LinearSystemSolver {
    /// A solver of the given kind with an empty cache.
    pub fn new(kind: LinearSolver) -> Self {
        Self {
            kind,
            pattern: None,
            lblt: None,
            symbolic_factorisations: 0,
            lu_fallbacks: 0,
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
            LinearSolver::SparseLblt => match self.solve_lblt(k, b) {
                Some(x) => Ok(x),
                None => {
                    self.lu_fallbacks += 1;
                    self.solve_sparse(k, b)
                }
            },
        }
    }

    /// The LBLT solution if it factorises and passes the backward-error check.
    fn solve_lblt(&mut self, k: &Tangent, b: &[f64]) -> Option<Vec<f64>> {
        let lblt = self.lblt.get_or_insert_with(Default::default);
        lblt.factorize(k).ok()?;
        let x = lblt.solve(b).ok()?;
        (backward_error(k, &x, b) <= LBLT_BACKWARD_ERROR).then_some(x)
    }

    /// The sparse pattern for `k`'s triplets, computed when they change.
    fn pattern_for(&mut self, k: &Tangent) -> Result<&mut SparsePattern, ShellError> {
        if !self.pattern.as_ref().is_some_and(|p| p.fits(k)) {
            self.pattern = Some(SparsePattern::new(k)?);
            self.symbolic_factorisations += 1;
        }
        self.pattern
            .as_mut()
            .ok_or_else(|| lin_err("sparse pattern missing".into()))
    }

    fn solve_sparse(&mut self, k: &Tangent, b: &[f64]) -> Result<Vec<f64>, ShellError> {
        self.pattern_for(k)?
            .factorize_and_solve(k, Some(b))?
            .ok_or_else(|| lin_err("no solution".into()))
    }

    /// Only the numeric factorisation of `k` (sparse: on the cached
    /// pattern; dense: a partial-pivoting LU), for benchmarks that time it
    /// apart from the solve.
    pub fn factorize(&mut self, k: &Tangent) -> Result<(), ShellError> {
        match self.kind {
            LinearSolver::DenseLu => {
                let _ = k.to_dense().partial_piv_lu();
                Ok(())
            }
            LinearSolver::SparseLu => self
                .pattern_for(k)?
                .factorize_and_solve(k, None)
                .map(|_| ()),
            LinearSolver::SparseLblt => self
                .lblt
                .get_or_insert_with(Default::default)
                .factorize(k)
                .map(|_| ()),
        }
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

    #[test]
    fn lblt_agrees_with_lu_and_falls_back_where_it_cannot_solve() {
        for (n, m) in [(6, 2), (40, 10), (200, 60)] {
            let k = saddle(n, m, 11 + n as u64);
            let b: Vec<f64> = (0..n + m).map(|i| (i as f64 * 0.61).cos()).collect();
            let mut lblt = LinearSystemSolver::new(LinearSolver::SparseLblt);
            let mut lu = LinearSystemSolver::new(LinearSolver::SparseLu);
            let (xl, xu) = (lblt.solve(&k, &b).unwrap(), lu.solve(&k, &b).unwrap());
            let scale = xu.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
            for (a, c) in xl.iter().zip(&xu) {
                assert!((a - c).abs() <= 1e3 * f64::EPSILON * (n + m) as f64 * scale);
            }
            assert!(backward_error(&k, &xl, &b) < 1e-14, "n = {n}");
            assert_eq!(lblt.lu_fallbacks, 0);
            // a non-symmetric matrix: the LBLT reads one triangle, its
            // solution fails the backward-error check, and the LU redoes it
            let mut skew = k.clone();
            skew.rows.push(0);
            skew.cols.push(n + m - 1);
            skew.values.push(0.5);
            let x = lblt.solve(&skew, &b).unwrap();
            assert_eq!(lblt.lu_fallbacks, 1, "n = {n}");
            assert!(backward_error(&skew, &x, &b) < 1e-14, "n = {n}");
        }
    }
}
