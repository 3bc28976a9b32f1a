//! Small dense 3x3 tensors used by the constitutive laws and the element.
//!
//! Index convention (axisymmetric): 0 = r, 1 = z, 2 = theta (hoop).
//! A second-order tensor is `Mat3 = [[f64; 3]; 3]` with `a[i][J]`;
//! a fourth-order tangent `dP_iJ / dF_kL` is stored as `Tangent[3 i + J][3 k + L]`.

/// Second-order tensor, `a[i][j]`.
pub type Mat3 = [[f64; 3]; 3];

/// Fourth-order tensor `A_iJkL` stored as a 9x9 matrix, row `3 i + J`, column `3 k + L`.
pub type Tangent = [[f64; 9]; 9];

/// The identity tensor.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Determinant `J = det F`.
pub fn determinant(f: &Mat3) -> f64 {
    f[0][0] * (f[1][1] * f[2][2] - f[1][2] * f[2][1])
        - f[0][1] * (f[1][0] * f[2][2] - f[1][2] * f[2][0])
        + f[0][2] * (f[1][0] * f[2][1] - f[1][1] * f[2][0])
}

/// Cofactor `cof F = dJ/dF = J F^{-T}`, valid also for singular `F`.
pub fn cofactor(f: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for (j, cij) in row.iter_mut().enumerate() {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            *cij = f[i1][j1] * f[i2][j2] - f[i1][j2] * f[i2][j1];
        }
    }
    c
}

/// Double contraction `a : b = a_iJ b_iJ`.
pub fn contract(a: &Mat3, b: &Mat3) -> f64 {
    let mut s = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            s += a[i][j] * b[i][j];
        }
    }
    s
}

/// Levi-Civita symbol `e_ijk`.
fn levi_civita(i: usize, j: usize, k: usize) -> f64 {
    match (i, j, k) {
        (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1.0,
        (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1.0,
        _ => 0.0,
    }
}

/// Second derivative of the determinant,
/// `d^2 J / dF_iJ dF_kL = e_ikm e_JLn F_mn`.
/// Only `i != k`, `J != L` contribute, each with the single `m = 3 - i - k`,
/// `n = 3 - J - L`: 36 nonzero entries.
pub fn determinant_hessian(f: &Mat3) -> Tangent {
    let mut h = [[0.0; 9]; 9];
    for i in 0..3 {
        for k in (0..3).filter(|&k| k != i) {
            let m = 3 - i - k;
            let e1 = levi_civita(i, k, m);
            for jj in 0..3 {
                for ll in (0..3).filter(|&ll| ll != jj) {
                    let n = 3 - jj - ll;
                    h[3 * i + jj][3 * k + ll] = e1 * levi_civita(jj, ll, n) * f[m][n];
                }
            }
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample() -> Mat3 {
        [[1.2, 0.3, -0.1], [0.2, 0.9, 0.15], [-0.05, 0.1, 1.1]]
    }

    #[test]
    fn cofactor_is_derivative_of_determinant() {
        let f = sample();
        let c = cofactor(&f);
        let h = 1e-6;
        for i in 0..3 {
            for j in 0..3 {
                let (mut fp, mut fm) = (f, f);
                fp[i][j] += h;
                fm[i][j] -= h;
                let fd = (determinant(&fp) - determinant(&fm)) / (2.0 * h);
                assert_relative_eq!(c[i][j], fd, epsilon = 1e-9);
            }
        }
    }

    #[test]
    fn determinant_hessian_is_derivative_of_cofactor() {
        let f = sample();
        let hess = determinant_hessian(&f);
        let h = 1e-6;
        for k in 0..3 {
            for l in 0..3 {
                let (mut fp, mut fm) = (f, f);
                fp[k][l] += h;
                fm[k][l] -= h;
                let (cp, cm) = (cofactor(&fp), cofactor(&fm));
                for i in 0..3 {
                    for j in 0..3 {
                        let fd = (cp[i][j] - cm[i][j]) / (2.0 * h);
                        assert_relative_eq!(hess[3 * i + j][3 * k + l], fd, epsilon = 1e-8);
                    }
                }
            }
        }
    }
}
