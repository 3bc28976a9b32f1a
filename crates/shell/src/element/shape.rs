//! Lagrange shape functions of the 9-node quadrilateral (Q9).
//!
//! Local node `a = i + 3 j` sits at `(xi, eta) = (i - 1, j - 1)`, `i, j in {0, 1, 2}`,
//! and `N_a(xi, eta) = L_i(xi) L_j(eta)` with the 1D quadratic Lagrange
//! polynomials `L_0 = xi (xi - 1)/2`, `L_1 = 1 - xi^2`, `L_2 = xi (xi + 1)/2`.
//! Local edges (3 nodes each, ordered along the edge): `eta = -1`: 0, 1, 2;
//! `xi = +1`: 2, 5, 8; `eta = +1`: 6, 7, 8; `xi = -1`: 0, 3, 6.

/// 1D quadratic Lagrange values and derivatives at `s`.
pub fn lagrange2(s: f64) -> ([f64; 3], [f64; 3]) {
    (
        [0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)],
        [s - 0.5, -2.0 * s, s + 0.5],
    )
}

/// Q9 shape function values `N_a` and parent derivatives `[dN_a/dxi, dN_a/deta]`.
pub fn q9(xi: f64, eta: f64) -> ([f64; 9], [[f64; 2]; 9]) {
    let (lx, dx) = lagrange2(xi);
    let (ly, dy) = lagrange2(eta);
    let mut n = [0.0; 9];
    let mut dn = [[0.0; 2]; 9];
    for j in 0..3 {
        for i in 0..3 {
            n[i + 3 * j] = lx[i] * ly[j];
            dn[i + 3 * j] = [dx[i] * ly[j], lx[i] * dy[j]];
        }
    }
    (n, dn)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_of_unity_and_kronecker_property() {
        let (n, dn) = q9(0.3, -0.7);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(dn.iter().map(|d| d[0]).sum::<f64>().abs() < 1e-14);
        for a in 0..9 {
            let (na, _) = q9((a % 3) as f64 - 1.0, (a / 3) as f64 - 1.0);
            for (b, v) in na.iter().enumerate() {
                assert!((v - if a == b { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
    }
}
