//! Fourier-harmonic tangent of the axisymmetric Q9/P1 element (issue 19).
//!
//! About an axisymmetric state (`r(R, Z)`, `z(R, Z)`, `theta = Theta`) the
//! second variation of the 3D energy decouples into harmonics. Harmonic `n`
//! perturbs the displacement (components on the current cylindrical basis)
//! and the element pressure as
//!
//! `du = a cos(n theta) e_r + b cos(n theta) e_z + c sin(n theta) e_theta`,
//! `dp = q cos(n theta)`,
//!
//! with `a, b, c, q` fields of `(R, Z)` interpolated like the displacements
//! and pressures of the element. Its gradient `dF` has the amplitudes
//! (rows `r, z, theta`, columns `R, Z, Theta`, `N` a shape function)
//!
//! | dof | `dF_rR, dF_rZ` | `dF_zR, dF_zZ` | `dF_tR, dF_tZ` | `dF_rT` | `dF_zT` | `dF_tT` |
//! |---|---|---|---|---|---|---|
//! | `a` | `N_R, N_Z` | | | `-n N/R` | | `N/R` |
//! | `b` | | `N_R, N_Z` | | | `-n N/R` | |
//! | `c` | | | `N_R, N_Z` | `-N/R` | | `n N/R` |
//!
//! the entries `rR, rZ, zR, zZ, tT` multiplying `cos(n theta)`, the others
//! `sin(n theta)`. The base `F` and cofactor vanish on the sine entries and
//! the isotropic tangent couples no cosine entry with a sine entry, so the
//! integral over `theta` keeps `pi` (`n >= 1`; `2 pi` for `n = 0`) times the
//! amplitudes' quadratic form:
//!
//! `K_n = w int dF^T A dF`, `K_n,up = -w int (cof F : dF) N^p`, `w = pi R dR dZ`
//!
//! (`A` the mixed tangent at the state's pressure, with the dilatation
//! penalty). For `n = 0` the `(a, b)` block is the axisymmetric tangent of
//! [`super::q9p1::evaluate`] and `c` is the decoupled torsion.

use super::q9p1::gauss_points;
use crate::error::ShellError;
use crate::material::Material;
use crate::tensor::cofactor;

/// Displacement dofs of one element per harmonic: `(a, b, c)` at 9 nodes.
pub const HARMONIC_DOFS: usize = 27;
/// Pressure dofs of one element.
pub const PRESSURE_DOFS: usize = super::q9p1::PRESSURE_DOFS;

/// The harmonic-`n` tangent blocks of one element.
#[derive(Debug, Clone)]
pub struct HarmonicOutput {
    /// `d^2 E / d(a, b, c) d(a, b, c)`, dof `3 node + component`.
    pub k_uu: [[f64; HARMONIC_DOFS]; HARMONIC_DOFS],
    /// `d^2 E / d(a, b, c) dq`.
    pub k_up: [[f64; PRESSURE_DOFS]; HARMONIC_DOFS],
}

/// `int_0^{2 pi} cos^2(n theta) d theta`: `pi`, and `2 pi` for `n = 0`.
pub fn theta_weight(n: usize) -> f64 {
    if n == 0 {
        2.0 * std::f64::consts::PI
    } else {
        std::f64::consts::PI
    }
}

/// The amplitude matrix `dF` (flattened `3 i + J`) of dof `k` (0: `a`,
/// 1: `b`, 2: `c`) of a node with shape value `nv`, gradient `dn`, at
/// reference radius `radius`.
pub fn gradient_amplitude(k: usize, nv: f64, dn: [f64; 2], radius: f64, n: usize) -> [f64; 9] {
    let nf = n as f64;
    let mut g = [0.0; 9];
    match k {
        0 => {
            g[0] = dn[0];
            g[1] = dn[1];
            g[2] = -nf * nv / radius;
            g[8] = nv / radius;
        }
        1 => {
            g[3] = dn[0];
            g[4] = dn[1];
            g[5] = -nf * nv / radius;
        }
        _ => {
            g[6] = dn[0];
            g[7] = dn[1];
            g[2] = -nv / radius;
            g[8] = nf * nv / radius;
        }
    }
    g
}

/// The part of a Gauss point's harmonic tangent that does not depend on
/// `n`: geometry, shape functions, the mixed tangent and the cofactor.
#[derive(Debug, Clone)]
pub struct HarmonicPoint {
    /// Quadrature weight times the reference radius (`theta` excluded).
    pub weight: f64,
    /// Reference radius.
    pub radius: f64,
    /// Shape values.
    pub n: [f64; 9],
    /// Shape gradients in `(R, Z)`.
    pub dnx: [[f64; 2]; 9],
    /// Pressure basis.
    pub pressure_basis: [f64; PRESSURE_DOFS],
    /// Mixed tangent at the point's pressure (flattened `3 i + J`).
    pub a4: [[f64; 9]; 9],
    /// Cofactor of `F`.
    pub cof: [[f64; 3]; 3],
}

/// The `n`-independent data of the Gauss points of one element at the
/// axisymmetric state `(u, p)`.
pub fn harmonic_points<M: Material>(
    material: &M,
    x_ref: &[[f64; 2]; 9],
    u: &[[f64; 2]; 9],
    p: &[f64; PRESSURE_DOFS],
    element: usize,
) -> Result<Vec<HarmonicPoint>, ShellError> {
    Ok(gauss_points(x_ref, u, element)?
        .into_iter()
        .map(|gp| {
            let pn = gp.pressure_basis;
            let pressure = p[0] + p[1] * pn[1] + p[2] * pn[2];
            HarmonicPoint {
                weight: gp.weight * gp.radius,
                radius: gp.radius,
                n: gp.n,
                dnx: gp.dnx,
                pressure_basis: pn,
                a4: material.mixed_tangent(&gp.f, pressure),
                cof: cofactor(&gp.f),
            }
        })
        .collect())
}

/// The nonzero entries of [`gradient_amplitude`] (at most 4): flattened
/// index and value.
fn sparse_amplitude(k: usize, nv: f64, dn: [f64; 2], radius: f64, n: usize) -> [(usize, f64); 4] {
    let nf = n as f64;
    match k {
        0 => [
            (0, dn[0]),
            (1, dn[1]),
            (2, -nf * nv / radius),
            (8, nv / radius),
        ],
        1 => [(3, dn[0]), (4, dn[1]), (5, -nf * nv / radius), (5, 0.0)],
        _ => [
            (6, dn[0]),
            (7, dn[1]),
            (2, -nv / radius),
            (8, nf * nv / radius),
        ],
    }
}

/// The harmonic-`n` tangent of one element from its [`harmonic_points`].
pub fn harmonic_tangent_at(points: &[HarmonicPoint], n: usize) -> HarmonicOutput {
    let mut out = HarmonicOutput {
        k_uu: [[0.0; HARMONIC_DOFS]; HARMONIC_DOFS],
        k_up: [[0.0; PRESSURE_DOFS]; HARMONIC_DOFS],
    };
    let theta = theta_weight(n);
    for gp in points {
        let w = gp.weight * theta;
        let pn = gp.pressure_basis;
        let b: [[(usize, f64); 4]; HARMONIC_DOFS] = std::array::from_fn(|d| {
            let node = d / 3;
            sparse_amplitude(d % 3, gp.n[node], gp.dnx[node], gp.radius, n)
        });
        for (d, bd) in b.iter().enumerate() {
            let c: f64 = bd.iter().map(|&(ij, v)| gp.cof[ij / 3][ij % 3] * v).sum();
            for q in 0..PRESSURE_DOFS {
                out.k_up[d][q] -= w * c * pn[q];
            }
        }
        for d1 in 0..HARMONIC_DOFS {
            let mut t = [0.0; 9];
            for &(ij, v) in &b[d1] {
                if v != 0.0 {
                    let row = &gp.a4[ij];
                    for kl in 0..9 {
                        t[kl] += w * v * row[kl];
                    }
                }
            }
            for d2 in d1..HARMONIC_DOFS {
                out.k_uu[d1][d2] += b[d2].iter().map(|&(kl, v)| t[kl] * v).sum::<f64>();
            }
        }
    }
    for d1 in 0..HARMONIC_DOFS {
        for d2 in 0..d1 {
            out.k_uu[d1][d2] = out.k_uu[d2][d1];
        }
    }
    out
}

/// One element's harmonic tangents for every `n` at once. The amplitudes
/// are affine in `n` (`dF = B0 + n B1`: `n` enters only `dF_rT`, `dF_zT`
/// and `dF_tT`), so `K_n / theta_n = K0 + n K1 + n^2 K2` and
/// `K_n,up / theta_n = U0 + n U1`, each part integrated once.
#[derive(Debug, Clone)]
pub struct HarmonicParts {
    k: [[[f64; HARMONIC_DOFS]; HARMONIC_DOFS]; 3],
    up: [[[f64; PRESSURE_DOFS]; HARMONIC_DOFS]; 2],
}

impl HarmonicParts {
    /// The parts from the element's [`harmonic_points`].
    pub fn new(points: &[HarmonicPoint]) -> Self {
        let mut k = [[[0.0; HARMONIC_DOFS]; HARMONIC_DOFS]; 3];
        let mut up = [[[0.0; PRESSURE_DOFS]; HARMONIC_DOFS]; 2];
        for gp in points {
            let w = gp.weight;
            let pn = gp.pressure_basis;
            // B0 (n = 0) and the single entry of B1 of every dof
            let b0: [[(usize, f64); 4]; HARMONIC_DOFS] = std::array::from_fn(|d| {
                let node = d / 3;
                sparse_amplitude(d % 3, gp.n[node], gp.dnx[node], gp.radius, 0)
            });
            let b1: [(usize, f64); HARMONIC_DOFS] = std::array::from_fn(|d| {
                let v = gp.n[d / 3] / gp.radius;
                match d % 3 {
                    0 => (2, -v),
                    1 => (5, -v),
                    _ => (8, v),
                }
            });
            for d in 0..HARMONIC_DOFS {
                let c0: f64 = b0[d]
                    .iter()
                    .map(|&(ij, v)| gp.cof[ij / 3][ij % 3] * v)
                    .sum();
                let (ij, v) = b1[d];
                let c1 = gp.cof[ij / 3][ij % 3] * v;
                for q in 0..PRESSURE_DOFS {
                    up[0][d][q] -= w * c0 * pn[q];
                    up[1][d][q] -= w * c1 * pn[q];
                }
            }
            for d1 in 0..HARMONIC_DOFS {
                let mut t0 = [0.0; 9];
                for &(ij, v) in &b0[d1] {
                    if v != 0.0 {
                        for (t, a) in t0.iter_mut().zip(&gp.a4[ij]) {
                            *t += w * v * a;
                        }
                    }
                }
                let (ij1, v1) = b1[d1];
                let t1: [f64; 9] = std::array::from_fn(|kl| w * v1 * gp.a4[ij1][kl]);
                for d2 in d1..HARMONIC_DOFS {
                    let (kl1, u1) = b1[d2];
                    let mut s00 = 0.0;
                    let mut s10 = 0.0;
                    for &(kl, u) in &b0[d2] {
                        s00 += t0[kl] * u;
                        s10 += t1[kl] * u;
                    }
                    k[0][d1][d2] += s00;
                    k[1][d1][d2] += t0[kl1] * u1 + s10;
                    k[2][d1][d2] += t1[kl1] * u1;
                }
            }
        }
        for part in &mut k {
            for d1 in 0..HARMONIC_DOFS {
                for d2 in 0..d1 {
                    part[d1][d2] = part[d2][d1];
                }
            }
        }
        Self { k, up }
    }

    /// The harmonic-`n` tangent.
    pub fn tangent(&self, n: usize) -> HarmonicOutput {
        let theta = theta_weight(n);
        let nf = n as f64;
        let (c1, c2) = (theta * nf, theta * nf * nf);
        let mut out = HarmonicOutput {
            k_uu: [[0.0; HARMONIC_DOFS]; HARMONIC_DOFS],
            k_up: [[0.0; PRESSURE_DOFS]; HARMONIC_DOFS],
        };
        for d1 in 0..HARMONIC_DOFS {
            for d2 in 0..HARMONIC_DOFS {
                out.k_uu[d1][d2] =
                    theta * self.k[0][d1][d2] + c1 * self.k[1][d1][d2] + c2 * self.k[2][d1][d2];
            }
            for q in 0..PRESSURE_DOFS {
                out.k_up[d1][q] = theta * self.up[0][d1][q] + c1 * self.up[1][d1][q];
            }
        }
        out
    }
}

/// The harmonic-`n` tangent of one element at the axisymmetric state
/// `(u, p)` (module docs): [`harmonic_tangent_at`] of [`harmonic_points`].
pub fn harmonic_tangent<M: Material>(
    material: &M,
    x_ref: &[[f64; 2]; 9],
    u: &[[f64; 2]; 9],
    p: &[f64; PRESSURE_DOFS],
    n: usize,
    element: usize,
) -> Result<HarmonicOutput, ShellError> {
    Ok(harmonic_tangent_at(
        &harmonic_points(material, x_ref, u, p, element)?,
        n,
    ))
}

use super::distorted_element as geometry;

/// The state of the harmonic checks on [`geometry`].
fn base_state(on_axis: bool) -> ([[f64; 2]; 9], [f64; 3]) {
    (super::distorted_displacements(on_axis), [1.3, -0.2, 0.15])
}

/// The 3D mixed energy of the element at the base state plus `eps`
/// times the harmonic perturbation `(dq, dp)`, by the trapezoidal rule in
/// `theta` on `m` points (exact for the trigonometric polynomials of
/// the second variation when `m > 4 n`).
#[allow(clippy::too_many_arguments)]
fn energy_3d(
    mat: &crate::material::NeoHookean,
    x: &[[f64; 2]; 9],
    u: &[[f64; 2]; 9],
    p: &[f64; 3],
    n: usize,
    dq: &[f64; HARMONIC_DOFS],
    dp: &[f64; 3],
    eps: f64,
) -> Result<f64, ShellError> {
    let m = 4 * n + 8;
    let mut e = 0.0;
    for gp in gauss_points(x, u, 0)? {
        let pn = gp.pressure_basis;
        for k in 0..m {
            let th = 2.0 * std::f64::consts::PI * k as f64 / m as f64;
            let (c, s) = ((n as f64 * th).cos(), (n as f64 * th).sin());
            let mut f = gp.f;
            for d in 0..HARMONIC_DOFS {
                let g = gradient_amplitude(d % 3, gp.n[d / 3], gp.dnx[d / 3], gp.radius, n);
                for ij in 0..9 {
                    let cosine = matches!(ij, 0 | 1 | 3 | 4 | 8);
                    // the sine amplitudes of a c dof carry sin; at n = 0
                    // the torsion c is uniform in theta
                    let factor = if n == 0 {
                        if d % 3 == 2 {
                            1.0
                        } else if cosine {
                            c
                        } else {
                            s
                        }
                    } else if cosine {
                        c
                    } else {
                        s
                    };
                    f[ij / 3][ij % 3] += eps * dq[d] * g[ij] * factor;
                }
            }
            let pressure = (0..3)
                .map(|q| (p[q] + eps * dp[q] * c) * pn[q])
                .sum::<f64>();
            e += gp.weight
                * gp.radius
                * (2.0 * std::f64::consts::PI / m as f64)
                * mat.mixed_energy(&f, pressure);
        }
    }
    Ok(e)
}

/// The check of the module's tangent against the 3D energy (issue 19):
/// on a distorted, curved element off and on the axis, for `n = 1, 2, 5`,
/// the second difference of the element's 3D mixed energy (trapezoidal in
/// `theta` on `4 n + 8` points, exact for the second variation's
/// trigonometric polynomials) along a harmonic perturbation of the
/// displacements and pressures against the quadratic form of `K_n`: the
/// largest relative difference.
pub fn second_difference_error() -> Result<f64, ShellError> {
    let mat = crate::material::NeoHookean::new(1.0);
    let mut worst = 0.0_f64;
    for (r0, on_axis) in [(0.3, false), (0.0, true)] {
        let x = geometry(r0);
        let (u, p) = base_state(on_axis);
        for n in [1, 2, 5] {
            let k = harmonic_tangent(&mat, &x, &u, &p, n, 0)?;
            let mut dq: [f64; HARMONIC_DOFS] =
                std::array::from_fn(|d| 0.3 * ((d as f64) * 1.7 + 0.4).sin());
            if on_axis {
                // regular on the axis: n = 1 moves the axis laterally
                // (b = 0, a = -c), n >= 2 not at all
                for a in (0..9).filter(|a| a % 3 == 0) {
                    dq[3 * a + 1] = 0.0;
                    if n == 1 {
                        dq[3 * a + 2] = -dq[3 * a];
                    } else {
                        dq[3 * a] = 0.0;
                        dq[3 * a + 2] = 0.0;
                    }
                }
            }
            let dp = [0.2, -0.1, 0.05];
            let mut quad = 0.0;
            for i in 0..HARMONIC_DOFS {
                for j in 0..HARMONIC_DOFS {
                    quad += dq[i] * k.k_uu[i][j] * dq[j];
                }
                for q in 0..PRESSURE_DOFS {
                    quad += 2.0 * dq[i] * k.k_up[i][q] * dp[q];
                }
            }
            let h = 1e-4;
            let e = |eps: f64| energy_3d(&mat, &x, &u, &p, n, &dq, &dp, eps);
            let fd = (e(h)? - 2.0 * e(0.0)? + e(-h)?) / (h * h);
            worst = worst.max((fd - quad).abs() / quad.abs());
        }
    }
    Ok(worst)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::material::NeoHookean;

    #[test]
    fn the_parts_in_n_give_every_harmonic_tangent() {
        let mat = NeoHookean::new(1.0);
        for on_axis in [false, true] {
            let x = geometry(if on_axis { 0.0 } else { 0.4 });
            let (u, p) = base_state(on_axis);
            let points = harmonic_points(&mat, &x, &u, &p, 0).unwrap();
            let parts = HarmonicParts::new(&points);
            for n in 0..=7 {
                let direct = harmonic_tangent_at(&points, n);
                let fast = parts.tangent(n);
                let scale = direct
                    .k_uu
                    .iter()
                    .flatten()
                    .fold(0.0_f64, |m, v| m.max(v.abs()));
                for d1 in 0..HARMONIC_DOFS {
                    for d2 in 0..HARMONIC_DOFS {
                        let e = (direct.k_uu[d1][d2] - fast.k_uu[d1][d2]).abs();
                        assert!(e < 1e-12 * scale, "n = {n} ({d1}, {d2}): {e}");
                    }
                    for q in 0..PRESSURE_DOFS {
                        let e = (direct.k_up[d1][q] - fast.k_up[d1][q]).abs();
                        assert!(e < 1e-12 * scale, "n = {n} up ({d1}, {q}): {e}");
                    }
                }
            }
        }
    }

    #[test]
    fn second_difference_of_the_3d_energy_is_the_harmonic_quadratic_form() {
        let rel = second_difference_error().unwrap();
        assert!(rel < 1e-6, "largest relative difference {rel:e}");
    }

    #[test]
    fn the_amplitudes_are_the_cartesian_gradient_of_the_harmonic_field() {
        // du = a cos(n t) e_r + b cos(n t) e_z + c sin(n t) e_t with
        // polynomial a, b, c, differentiated numerically in Cartesian
        // coordinates and rotated onto the cylindrical bases
        let fields = |r: f64, z: f64| -> [(f64, [f64; 2]); 3] {
            [
                (0.3 * r * r + 0.2 * z, [0.6 * r, 0.2]),
                (-0.1 * r + 0.4 * z * z, [-0.1, 0.8 * z]),
                (0.25 * r * z + 0.05, [0.25 * z, 0.25 * r]),
            ]
        };
        let disp = |x: [f64; 3], n: f64| -> [f64; 3] {
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            let t = x[1].atan2(x[0]);
            let f = fields(r, x[2]);
            let (ur, uz, ut) = (
                f[0].0 * (n * t).cos(),
                f[1].0 * (n * t).cos(),
                f[2].0 * (n * t).sin(),
            );
            [ur * t.cos() - ut * t.sin(), ur * t.sin() + ut * t.cos(), uz]
        };
        for n in [0_usize, 1, 3] {
            let (r, t, z): (f64, f64, f64) = (0.7, 0.4, 0.3);
            let x = [r * t.cos(), r * t.sin(), z];
            let h = 1e-6;
            let mut g = [[0.0; 3]; 3]; // d U_i / d X_j, Cartesian
            for j in 0..3 {
                let (mut xp, mut xm) = (x, x);
                xp[j] += h;
                xm[j] -= h;
                let (up, um) = (disp(xp, n as f64), disp(xm, n as f64));
                for i in 0..3 {
                    g[i][j] = (up[i] - um[i]) / (2.0 * h);
                }
            }
            // bases: rows r, z, theta; columns R, Z, Theta
            let e = [
                [t.cos(), t.sin(), 0.0],
                [0.0, 0.0, 1.0],
                [-t.sin(), t.cos(), 0.0],
            ];
            let mut cyl = [0.0; 9];
            for i in 0..3 {
                for jj in 0..3 {
                    cyl[3 * i + jj] = (0..3)
                        .map(|a| (0..3).map(|b| e[i][a] * g[a][b] * e[jj][b]).sum::<f64>())
                        .sum();
                }
            }
            let f = fields(r, z);
            let (c, s) = ((n as f64 * t).cos(), (n as f64 * t).sin());
            let mut formula = [0.0; 9];
            for (k, fk) in f.iter().enumerate() {
                let amp = gradient_amplitude(k, fk.0, fk.1, r, n);
                for ij in 0..9 {
                    let cosine = matches!(ij, 0 | 1 | 3 | 4 | 8);
                    let factor = if n == 0 && k == 2 {
                        0.0 // sin(0) = 0: no torsion field in this check
                    } else if cosine {
                        c
                    } else {
                        s
                    };
                    formula[ij] += amp[ij] * factor;
                }
            }
            for ij in 0..9 {
                assert!(
                    (cyl[ij] - formula[ij]).abs() < 1e-8,
                    "n = {n}, component {ij}: {} vs {}",
                    cyl[ij],
                    formula[ij]
                );
            }
        }
    }

    #[test]
    fn n_zero_is_the_axisymmetric_tangent() {
        let mat = NeoHookean::new(1.0);
        for r0 in [0.3, 0.0] {
            let x = geometry(r0);
            let (u, p) = base_state(r0 == 0.0);
            let axi = super::super::q9p1::evaluate(&mat, &x, &u, &p, 0, true).unwrap();
            let h = harmonic_tangent(&mat, &x, &u, &p, 0, 0).unwrap();
            let scale = axi
                .k_uu
                .iter()
                .flatten()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
            for d1 in 0..18 {
                let i = 3 * (d1 / 2) + d1 % 2;
                for d2 in 0..18 {
                    let j = 3 * (d2 / 2) + d2 % 2;
                    assert!((h.k_uu[i][j] - axi.k_uu[d1][d2]).abs() < 1e-12 * scale);
                }
                for q in 0..3 {
                    assert!((h.k_up[i][q] - axi.k_up[d1][q]).abs() < 1e-12 * scale);
                }
                // the torsion c decouples from (a, b)
                for c in (0..9).map(|a| 3 * a + 2) {
                    assert!(h.k_uu[i][c].abs() < 1e-12 * scale);
                }
            }
        }
    }
}
