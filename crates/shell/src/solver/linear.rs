//! Dense linear solves with faer's partial-pivoting LU (`P K = L U`).
//! Suitable for the small saddle-point systems of the verification meshes;
//! a sparse factorisation is the next step for production meshes.

use faer::prelude::*;
use faer::Mat;

use crate::error::ShellError;

/// Solves `K x = b` with a partial-pivoting LU; fails on non-finite output.
pub fn solve_dense(k: &Mat<f64>, b: &[f64]) -> Result<Vec<f64>, ShellError> {
    let n = b.len();
    if k.nrows() != n || k.ncols() != n {
        return Err(ShellError::LinearSolve {
            reason: format!("matrix {}x{} vs right-hand side {n}", k.nrows(), k.ncols()),
        });
    }
    let rhs = Col::<f64>::from_fn(n, |i| b[i]);
    let x = k.partial_piv_lu().solve(&rhs);
    let out: Vec<f64> = (0..n).map(|i| x[i]).collect();
    if out.iter().all(|v| v.is_finite()) {
        Ok(out)
    } else {
        Err(ShellError::LinearSolve {
            reason: "singular tangent (non-finite solution)".into(),
        })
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
}
