//! Axisymmetric Q9/P1 element for the mixed incompressible energy.
//!
//! Reference coordinates `X = (R, Z)`, current `x = (r, z) = X + u`, with
//! `u = sum_a N_a u_a`. Deformation gradient (order r, z, theta)
//!
//! `F = [[dr/dR, dr/dZ, 0], [dz/dR, dz/dZ, 0], [0, 0, r/R]]`.
//!
//! Pressure (discontinuous, 3 dofs): `p = p_0 + p_1 xi + p_2 eta` in the
//! parent coordinates. Element energy with 3x3 Gauss quadrature and the
//! reference volume element `dV = 2 pi R dR dZ`:
//!
//! `E_e = int_e [ W(F) - p (J - 1) ] 2 pi R dA`.
//!
//! Outputs the gradient of `E_e` with respect to the nodal displacements
//! (18, ordered `u_r,0, u_z,0, u_r,1, ...`) and the pressures (3), and the
//! Hessian blocks `K_uu`, `K_up` (`K_pp = 0`). Gauss points lie strictly inside
//! the element, so `R > 0` there even for elements touching the axis; the
//! nodes on the axis must carry `u_r = 0` (imposed by the assembly).

use super::quadrature::gauss3;
use super::shape::q9;
use crate::error::ShellError;
use crate::material::Material;
use crate::tensor::{cofactor, determinant, Mat3};

/// Number of displacement dofs of one element.
pub const DISPLACEMENT_DOFS: usize = 18;
/// Number of (discontinuous) pressure dofs of one element.
pub const PRESSURE_DOFS: usize = 3;

/// Energy, gradient and Hessian blocks of one element.
#[derive(Debug, Clone)]
pub struct ElementOutput {
    /// `E_e`.
    pub energy: f64,
    /// `dE_e/du`.
    pub residual_u: [f64; DISPLACEMENT_DOFS],
    /// `dE_e/dp = -int (J - 1) N^p dV`.
    pub residual_p: [f64; PRESSURE_DOFS],
    /// `d^2 E_e / du du`.
    pub k_uu: [[f64; DISPLACEMENT_DOFS]; DISPLACEMENT_DOFS],
    /// `d^2 E_e / du dp = -int (cof F : dF/du) N^p dV`.
    pub k_up: [[f64; PRESSURE_DOFS]; DISPLACEMENT_DOFS],
    /// Deformed volume `int J dV` of the element.
    pub deformed_volume: f64,
}

/// Nonzero entries `(i, J, value)` of `dF/du_(a,k)`; at most three.
/// The components `(i, J)` of the axisymmetric `F` that the displacements
/// move: `F_rR, F_rZ, F_zR, F_zZ, F_tt` (the others are 0, or 1 on the
/// diagonal, whatever the displacements).
const ACTIVE: [(usize, usize); 5] = [(0, 0), (0, 1), (1, 0), (1, 1), (2, 2)];

#[inline(always)]
fn dot5(a: &[f64; 5], b: &[f64; 5]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4]
}

/// Evaluates one element. `x_ref` are the nodal reference coordinates,
/// `u` the nodal displacements, `p` the pressure coefficients; `element`
/// only labels errors.
pub fn evaluate<M: Material>(
    material: &M,
    x_ref: &[[f64; 2]; 9],
    u: &[[f64; 2]; 9],
    p: &[f64; PRESSURE_DOFS],
    element: usize,
    with_tangent: bool,
) -> Result<ElementOutput, ShellError> {
    let mut out = ElementOutput {
        energy: 0.0,
        residual_u: [0.0; DISPLACEMENT_DOFS],
        residual_p: [0.0; PRESSURE_DOFS],
        k_uu: [[0.0; DISPLACEMENT_DOFS]; DISPLACEMENT_DOFS],
        k_up: [[0.0; PRESSURE_DOFS]; DISPLACEMENT_DOFS],
        deformed_volume: 0.0,
    };
    for gp in gauss_points(x_ref, u, element)? {
        let GaussPoint {
            f,
            n,
            dnx,
            radius,
            weight,
            pressure_basis: pn,
        } = gp;
        let jdet = determinant(&f);
        if f[2][2] <= 0.0 || f[0][0] * f[1][1] - f[0][1] * f[1][0] <= 0.0 {
            return Err(ShellError::InvertedElement {
                element,
                jacobian: jdet,
            });
        }
        let pressure = p[0] + p[1] * pn[1] + p[2] * pn[2];
        let w = weight * 2.0 * std::f64::consts::PI * radius;
        out.energy += w * material.mixed_energy(&f, pressure);
        out.deformed_volume += w * jdet;
        let stress = material.mixed_first_piola(&f, pressure);
        let cof = cofactor(&f);
        // dF/du_d on the five components of F a displacement moves
        // (rz-plane and hoop, `ACTIVE`): u_r of node a moves F_rR,
        // F_rZ and F_tt (= r / R), u_z moves F_zR and F_zZ
        let b: [[f64; 5]; DISPLACEMENT_DOFS] = std::array::from_fn(|d| {
            let a = d / 2;
            if d % 2 == 0 {
                [dnx[a][0], dnx[a][1], 0.0, 0.0, n[a] / radius]
            } else {
                [0.0, 0.0, dnx[a][0], dnx[a][1], 0.0]
            }
        });
        let on = |m: &Mat3| -> [f64; 5] { std::array::from_fn(|c| m[ACTIVE[c].0][ACTIVE[c].1]) };
        let (stress5, cof5) = (on(&stress), on(&cof));
        for q in 0..PRESSURE_DOFS {
            out.residual_p[q] -= w * (jdet - 1.0) * pn[q];
        }
        for (d, bd) in b.iter().enumerate() {
            out.residual_u[d] += w * dot5(&stress5, bd);
            let c = dot5(&cof5, bd);
            for q in 0..PRESSURE_DOFS {
                out.k_up[d][q] -= w * c * pn[q];
            }
        }
        if with_tangent {
            let a4 = material.mixed_tangent(&f, pressure);
            let a5: [[f64; 5]; 5] = std::array::from_fn(|i| {
                let ii = 3 * ACTIVE[i].0 + ACTIVE[i].1;
                std::array::from_fn(|j| a4[ii][3 * ACTIVE[j].0 + ACTIVE[j].1])
            });
            for d1 in 0..DISPLACEMENT_DOFS {
                // t = w A : dF/du_d1
                let t: [f64; 5] = std::array::from_fn(|i| w * dot5(&a5[i], &b[d1]));
                for d2 in d1..DISPLACEMENT_DOFS {
                    out.k_uu[d1][d2] += dot5(&t, &b[d2]);
                }
            }
        }
    }
    if with_tangent {
        for d1 in 0..DISPLACEMENT_DOFS {
            for d2 in 0..d1 {
                out.k_uu[d1][d2] = out.k_uu[d2][d1];
            }
        }
    }
    Ok(out)
}

/// The deformation gradient at one Gauss point, with the shape values,
/// their reference gradients, the reference radius, the weight `dR dZ`
/// and the pressure basis `(1, xi, eta)`.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct GaussPoint {
    pub f: Mat3,
    pub n: [f64; 9],
    pub dnx: [[f64; 2]; 9],
    pub radius: f64,
    pub weight: f64,
    pub pressure_basis: [f64; 3],
}

/// The 3 x 3 Gauss points of an element at the displacement `u`.
pub(crate) fn gauss_points(
    x_ref: &[[f64; 2]; 9],
    u: &[[f64; 2]; 9],
    element: usize,
) -> Result<[GaussPoint; 9], ShellError> {
    let rule = gauss3();
    let mut out = [GaussPoint::default(); 9];
    let mut k = 0;
    for &(eta, wy) in &rule {
        for &(xi, wx) in &rule {
            let (n, dn) = q9(xi, eta);
            let mut jac = [[0.0; 2]; 2];
            let mut radius = 0.0;
            for a in 0..9 {
                radius += n[a] * x_ref[a][0];
                for i in 0..2 {
                    for j in 0..2 {
                        jac[i][j] += x_ref[a][i] * dn[a][j];
                    }
                }
            }
            let det_j = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            if det_j <= 0.0 || radius <= 0.0 {
                return Err(ShellError::InvalidElement {
                    element,
                    reason: format!(
                        "reference Jacobian {det_j:e}, radius {radius:e} at a Gauss point"
                    ),
                });
            }
            let inv = [
                [jac[1][1] / det_j, -jac[0][1] / det_j],
                [-jac[1][0] / det_j, jac[0][0] / det_j],
            ];
            let mut dnx = [[0.0; 2]; 9];
            for a in 0..9 {
                for jj in 0..2 {
                    dnx[a][jj] = dn[a][0] * inv[0][jj] + dn[a][1] * inv[1][jj];
                }
            }
            let mut f: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]];
            let mut r_cur = 0.0;
            for a in 0..9 {
                r_cur += n[a] * (x_ref[a][0] + u[a][0]);
                for i in 0..2 {
                    for jj in 0..2 {
                        f[i][jj] += u[a][i] * dnx[a][jj];
                    }
                }
            }
            f[2][2] = r_cur / radius;
            out[k] = GaussPoint {
                f,
                n,
                dnx,
                radius,
                weight: wx * wy * det_j,
                pressure_basis: [1.0, xi, eta],
            };
            k += 1;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::material::NeoHookean;

    use crate::element::distorted_element as geometry;

    fn state(on_axis: bool) -> ([[f64; 2]; 9], [f64; 3]) {
        (
            crate::element::distorted_displacements(on_axis),
            [1.1, -0.3, 0.2],
        )
    }

    fn check(r0: f64) {
        let m = NeoHookean::new(1.3);
        let x = geometry(r0);
        let (u, p) = state(r0 == 0.0);
        let out = evaluate(&m, &x, &u, &p, 0, true).unwrap();
        let h = 1e-6;
        let pert = |d: usize, du: f64| {
            let mut u2 = u;
            u2[d / 2][d % 2] += du;
            u2
        };
        for d in 0..DISPLACEMENT_DOFS {
            if r0 == 0.0 && (d / 2) % 3 == 0 && d % 2 == 0 {
                continue; // constrained on the axis
            }
            let ep = evaluate(&m, &x, &pert(d, h), &p, 0, true).unwrap();
            let em = evaluate(&m, &x, &pert(d, -h), &p, 0, true).unwrap();
            let fd = (ep.energy - em.energy) / (2.0 * h);
            assert!(
                (fd - out.residual_u[d]).abs() < 1e-7,
                "residual {d}: {} vs {fd}",
                out.residual_u[d]
            );
            for d2 in 0..DISPLACEMENT_DOFS {
                let fd = (ep.residual_u[d2] - em.residual_u[d2]) / (2.0 * h);
                assert!(
                    (fd - out.k_uu[d2][d]).abs() < 1e-6,
                    "k_uu {d2},{d}: {} vs {fd}",
                    out.k_uu[d2][d]
                );
            }
            for q in 0..PRESSURE_DOFS {
                let fd = (ep.residual_p[q] - em.residual_p[q]) / (2.0 * h);
                assert!((fd - out.k_up[d][q]).abs() < 1e-7, "k_up {d},{q}");
            }
        }
        for q in 0..PRESSURE_DOFS {
            let (mut pp, mut pm) = (p, p);
            pp[q] += h;
            pm[q] -= h;
            let ep = evaluate(&m, &x, &u, &pp, 0, false).unwrap();
            let em = evaluate(&m, &x, &u, &pm, 0, false).unwrap();
            let fd = (ep.energy - em.energy) / (2.0 * h);
            assert!((fd - out.residual_p[q]).abs() < 1e-7, "residual_p {q}");
            for d in 0..DISPLACEMENT_DOFS {
                let fd = (ep.residual_u[d] - em.residual_u[d]) / (2.0 * h);
                assert!((fd - out.k_up[d][q]).abs() < 1e-7, "k_pu {d},{q}");
            }
        }
    }

    #[test]
    fn residual_and_tangent_match_finite_differences_away_from_axis() {
        check(0.7);
    }

    #[test]
    fn residual_and_tangent_match_finite_differences_touching_axis() {
        check(0.0);
    }

    #[test]
    fn undeformed_state_with_p_equal_mu_is_in_equilibrium() {
        let m = NeoHookean::new(1.3);
        let out = evaluate(
            &m,
            &geometry(0.0),
            &[[0.0; 2]; 9],
            &[1.3, 0.0, 0.0],
            0,
            false,
        )
        .unwrap();
        assert!(out.residual_u.iter().all(|r| r.abs() < 1e-12));
        assert!(out.residual_p.iter().all(|r| r.abs() < 1e-12));
    }
}
