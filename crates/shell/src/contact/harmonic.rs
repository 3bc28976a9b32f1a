//! The harmonic-`n` second variation of the contact penalties
//! ([`crate::harmonics`]): each node a ring, perturbed by
//! `(a cos, b cos, c sin)(n theta)` on `(e_r, e_z, e_theta)` (`n = 0`: `c`
//! a torsion, `u_theta = c`).
//!
//! **Plates** (rigid, axisymmetric). A ring node at `(r, z)` stores
//! `A phi(R, Z)`, `phi = k/2 g^2`, with `R = |(r + a cos, c sin)|` to second
//! order `r + a cos + c^2 sin^2 / (2 r)`. The mean over `theta` of the second
//! variation is
//!
//! `A [w (a, b) (k (dg dg^T + g d2g)) (a, b)^T + w k g g_r c^2 / r]`,
//!
//! `w = 1/2` for `n >= 1` (the mean of `cos^2` and `sin^2`), 1 for `n = 0`:
//! the plate's hoop term is its pressure `k g` acting on the ring's
//! widening under `c`.
//!
//! **Surfaces** (node to segment, both perturbed). The penalty of a slave
//! ring is `A psi(g)`, `g` the signed distance in 3D from the slave point
//! at angle `theta` to the perturbed master surface of revolution. Its
//! second variation is `A [psi''(g) dg dg^T + psi'(g) d2g]`. Every
//! second-order term is a product of two first-order quantities of the
//! form `cos(n theta) (...)` or `sin(n theta) (...)`, so its mean over
//! `theta` is the mean of its values at `theta = 0` and `theta = pi / (2 n)`.
//! There:
//! * `dg` at `theta = 0` is the meridional gap gradient of
//!   [`SurfaceContact::gap_gradient`] on `(a, b)`; at `pi / (2 n)` it
//!   vanishes (the slave moves along `e_theta`, the master's normal tilts
//!   only toward `e_theta`);
//! * `d2g` at both angles comes from second differences of the exact 3D
//!   gap ([`gap_3d`]: the closest point `(xi, phi)` on the perturbed master
//!   segment by Gauss-Newton, the normal `X_xi x X_phi`). The second
//!   differences are of the smooth gap, not of the penalty, so their
//!   step does not have to resolve the standoff; `psi'` (the contact
//!   pressure) multiplies them, and `psi''` only the exact gradient.
//!
//! A rigid translation of the pair leaves the 3D gap unchanged, so the
//! `n = 1` translation `(a, b, c) = (1, 0, -1)` on all four nodes is a null
//! vector of `d2g` (checked in the tests).

use super::plate::PlateContact;
use super::SurfaceContact;
use crate::element::shape::lagrange2;

/// Harmonic dofs of one node: `(a, b, c)`.
pub const NODE_DOFS: usize = 3;

/// The weight of `cos^2` (and of `sin^2`) in the mean over `theta`.
fn mean_weight(n: usize) -> f64 {
    if n == 0 {
        1.0
    } else {
        0.5
    }
}

/// The plate penalty's harmonic-`n` block of a node at `x = (r, z)`
/// (current) with tributary area `area`, over its `(a, b, c)` (module doc).
pub fn plate_node_harmonic(
    contact: &PlateContact,
    x: [f64; 2],
    area: f64,
    n: usize,
) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    let w = mean_weight(n);
    let k = contact.stiffness * area;
    for plate in &contact.plates {
        let Some((g, dg, d2g)) = plate.penetration(x) else {
            continue;
        };
        for i in 0..2 {
            for j in 0..2 {
                out[i][j] += w * k * (dg[i] * dg[j] + g * d2g[i][j]);
            }
        }
        if x[0] > 0.0 {
            out[2][2] += w * k * g * dg[0] / x[0];
        }
    }
    out
}

/// Angular factors `(cos-type, sin-type)` of harmonic `n` at `phi` and
/// their derivatives: `n = 0` makes `c` a torsion (both 1).
fn angular(n: usize, phi: f64) -> (f64, f64, f64, f64) {
    if n == 0 {
        (1.0, 1.0, 0.0, 0.0)
    } else {
        let nf = n as f64;
        let (s, c) = (nf * phi).sin_cos();
        (c, s, -nf * s, nf * c)
    }
}

/// The signed 3D gap of the slave ring point at angle `theta` against the
/// master segment, both perturbed by the harmonic-`n` amplitudes `q`
/// (`(a, b, c)` of the slave and the three master nodes) about the
/// meridional positions `x` (slave, then the master's three nodes): the
/// closest point `(xi, phi)` by Gauss-Newton from `(xi0, theta)`, `xi`
/// held at `xi0` when `hold` (a closest point at an end of the master
/// curve), the normal `-side (X_xi x X_phi) / |X_xi x X_phi|` (the
/// meridional normal of [`SurfaceContact`] at `q = 0`).
pub fn gap_3d(
    side: f64,
    x: &[[f64; 2]; 4],
    q: &[f64; 12],
    n: usize,
    theta: f64,
    xi0: f64,
    hold: bool,
) -> f64 {
    let (fc, fs, _, _) = angular(n, theta);
    let (st, ct) = theta.sin_cos();
    let rs = x[0][0] + q[0] * fc;
    let ts = q[2] * fs;
    let p = [rs * ct - ts * st, rs * st + ts * ct, x[0][1] + q[1] * fc];
    // the master point, X_xi and X_phi at (xi, phi)
    let master = |xi: f64, phi: f64| -> ([f64; 3], [f64; 3], [f64; 3]) {
        let (l, dl) = lagrange2(xi);
        let (fc, fs, dfc, dfs) = angular(n, phi);
        let mut v = [0.0; 8]; // r, z, A, B, C and xi-derivatives r', z', (A, B, C)'
        let mut d = [0.0; 5];
        for a in 0..3 {
            let node = x[a + 1];
            let qa = &q[3 * (a + 1)..3 * (a + 2)];
            let vals = [node[0], node[1], qa[0], qa[1], qa[2]];
            for k in 0..5 {
                v[k] += l[a] * vals[k];
                d[k] += dl[a] * vals[k];
            }
        }
        let rho = v[0] + v[2] * fc;
        let tau = v[4] * fs;
        let zeta = v[1] + v[3] * fc;
        let (rho_x, tau_x, zeta_x) = (d[0] + d[2] * fc, d[4] * fs, d[1] + d[3] * fc);
        let (rho_p, tau_p, zeta_p) = (v[2] * dfc, v[4] * dfs, v[3] * dfc);
        let (sp, cp) = phi.sin_cos();
        let cart = |er: f64, et: f64, ez: f64| [er * cp - et * sp, er * sp + et * cp, ez];
        (
            cart(rho, tau, zeta),
            cart(rho_x, tau_x, zeta_x),
            cart(rho_p - tau, rho + tau_p, zeta_p),
        )
    };
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (mut xi, mut phi) = (xi0, theta);
    for _ in 0..30 {
        let (xm, tx, tp) = master(xi, phi);
        let e = [p[0] - xm[0], p[1] - xm[1], p[2] - xm[2]];
        let (dxi, dphi) = if hold {
            (0.0, dot(tp, e) / dot(tp, tp))
        } else {
            let (a11, a12, a22) = (dot(tx, tx), dot(tx, tp), dot(tp, tp));
            let (b1, b2) = (dot(tx, e), dot(tp, e));
            let det = a11 * a22 - a12 * a12;
            ((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det)
        };
        xi += dxi;
        phi += dphi;
        if dxi.abs() < 1e-15 && dphi.abs() < 1e-15 {
            break;
        }
    }
    let (xm, tx, tp) = master(xi, phi);
    let nrm = [
        tx[1] * tp[2] - tx[2] * tp[1],
        tx[2] * tp[0] - tx[0] * tp[2],
        tx[0] * tp[1] - tx[1] * tp[0],
    ];
    let len = dot(nrm, nrm).sqrt().max(f64::MIN_POSITIVE);
    let e = [p[0] - xm[0], p[1] - xm[1], p[2] - xm[2]];
    -side * dot(nrm, e) / len
}

/// `d2g/dq2` at `q = 0` by second differences of [`gap_3d`] with step `h`.
fn gap_hessian(
    side: f64,
    x: &[[f64; 2]; 4],
    n: usize,
    theta: f64,
    xi0: f64,
    hold: bool,
    h: f64,
) -> [[f64; 12]; 12] {
    let g = |q: &[f64; 12]| gap_3d(side, x, q, n, theta, xi0, hold);
    let zero = [0.0; 12];
    let g0 = g(&zero);
    let mut out = [[0.0; 12]; 12];
    let at = |i: usize, si: f64, j: usize, sj: f64| {
        let mut q = zero;
        q[i] += si * h;
        q[j] += sj * h;
        g(&q)
    };
    for i in 0..12 {
        out[i][i] = (at(i, 1.0, i, 0.0) - 2.0 * g0 + at(i, -1.0, i, 0.0)) / (h * h);
        for j in 0..i {
            let v = (at(i, 1.0, j, 1.0) - at(i, 1.0, j, -1.0) - at(i, -1.0, j, 1.0)
                + at(i, -1.0, j, -1.0))
                / (4.0 * h * h);
            out[i][j] = v;
            out[j][i] = v;
        }
    }
    out
}

/// The surface penalty's harmonic-`n` block of one active point (module
/// doc): `coords` the meridional positions of the slave and the master
/// segment's three nodes (`r, z` each), `xi` its closest point (held in 3D
/// where it is an end), `area` the slave's tributary area; over the
/// `(a, b, c)` of the four nodes.
pub fn surface_point_harmonic(
    contact: &SurfaceContact,
    coords: &[f64; 8],
    xi: f64,
    area: f64,
    n: usize,
) -> [[f64; 12]; 12] {
    let x: [[f64; 2]; 4] = std::array::from_fn(|a| [coords[2 * a], coords[2 * a + 1]]);
    let (g, dg) = contact.gap_gradient(coords);
    let stiff = contact.stiffness_density(g);
    let force = contact.force_density(g);
    let scale = coords
        .iter()
        .map(|c| c.abs())
        .fold(0.0_f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let h = 1e-4 * scale;
    let hold = xi.abs() >= 1.0;
    let mut out = [[0.0; 12]; 12];
    let w = mean_weight(n);
    // psi'' dg dg^T: the meridional gradient at theta = 0 (zero at pi/2n)
    let mut grad = [0.0; 12];
    for a in 0..4 {
        grad[3 * a] = dg[2 * a];
        grad[3 * a + 1] = dg[2 * a + 1];
    }
    for i in 0..12 {
        for j in 0..12 {
            out[i][j] += area * w * stiff * grad[i] * grad[j];
        }
    }
    if force != 0.0 {
        let angles: &[f64] = if n == 0 {
            &[0.0]
        } else {
            &[0.0, std::f64::consts::FRAC_PI_2 / n as f64]
        };
        for &theta in angles {
            // steps h and 2h extrapolated (Richardson): the truncation,
            // ~ (n h / R)^2 with one step, falls to O(h^4); the round-off
            // stays ~ eps scale / h^2 against 1 / R
            let s1 = gap_hessian(contact.side, &x, n, theta, xi, hold, h);
            let s2 = gap_hessian(contact.side, &x, n, theta, xi, hold, 2.0 * h);
            for i in 0..12 {
                for j in 0..12 {
                    let s = (4.0 * s1[i][j] - s2[i][j]) / 3.0;
                    out[i][j] += area * w * force * s;
                }
            }
        }
    }
    out
}

/// The test pair of [`second_difference_error`]: a curved master segment
/// running toward `-r` and a slave point behind it, O(1) coordinates.
pub(crate) fn test_pair() -> (SurfaceContact, [f64; 8], f64) {
    let c = SurfaceContact {
        nodes: vec![0],
        weights: vec![1.0],
        master: vec![[1, 2, 3]],
        side: 1.0,
        stiffness: 1e3,
        reach: 1.0,
        smoothing: 0.0,
    };
    let k = [0.43, 0.05, 1.0, 0.1, 0.55, 0.2, 0.0, 0.12];
    let x = [[k[2], k[3]], [k[4], k[5]], [k[6], k[7]]];
    let (xi, _) = super::closest(&x, [k[0], k[1]]);
    (c, k, xi)
}

/// The largest relative error of the blocks against the second difference
/// in the amplitude of the mean over `4 n + 4` angles of the 3D penalty
/// energy ([`second_difference`]), for `n = 0, 1, 3` (plates: a node in the rounded edge and one
/// on the flat face) and `n = 1, 2, 5` (a surface pair; O(1) geometry,
/// where differences of the penalty itself are accurate): a check of the
/// hoop terms and of the two-angle mean (`shellwave verify`).
pub fn second_difference_error() -> f64 {
    let mut worst = 0.0_f64;
    let mut compare = |fd: f64, quad: f64| {
        worst = worst.max((fd - quad).abs() / fd.abs().max(1.0));
    };
    let mean = |m: usize, f: &dyn Fn(f64) -> f64| -> f64 {
        (0..m)
            .map(|j| f(2.0 * std::f64::consts::PI * j as f64 / m as f64))
            .sum::<f64>()
            / m as f64
    };
    // plates
    let contact = PlateContact {
        nodes: vec![0],
        weights: vec![1.0],
        plates: vec![super::plate::PlateEdge {
            edge_radius: 1.0,
            face: 0.0,
            side: -1.0,
            fillet: 0.2,
        }],
        stiffness: 1e3,
    };
    let area = 0.7;
    for x in [[1.12, -0.1], [1.6, -0.03]] {
        for n in [0, 1, 3] {
            let kn = plate_node_harmonic(&contact, x, area, n);
            for d in [[1.0, 0.0, 0.0], [0.3, -0.5, 0.8], [0.0, 0.0, 1.0]] {
                let energy = |eps: f64| -> f64 {
                    mean(4 * n + 4, &|theta| {
                        let (fc, fs, _, _) = angular(n, theta);
                        let rr = (x[0] + eps * d[0] * fc).hypot(eps * d[2] * fs);
                        contact.node_terms([rr, x[1] + eps * d[1] * fc], area).0
                    })
                };
                compare(second_difference(&energy), quadratic(&kn, &d));
            }
        }
    }
    // a surface pair
    let (c, k, xi) = test_pair();
    let x: [[f64; 2]; 4] = std::array::from_fn(|a| [k[2 * a], k[2 * a + 1]]);
    let dirs: [[f64; 12]; 2] = [
        [
            0.3, -0.2, 0.5, 0.1, 0.4, -0.3, -0.2, 0.1, 0.6, 0.5, -0.4, 0.2,
        ],
        [0.0, 0.0, 1.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.7, 0.0, 0.0, 0.3],
    ];
    for n in [1, 2, 5] {
        let kn = surface_point_harmonic(&c, &k, xi, 1.0, n);
        for d in &dirs {
            let energy = |eps: f64| -> f64 {
                let q: [f64; 12] = std::array::from_fn(|i| eps * d[i]);
                mean(4 * n + 4, &|theta| {
                    c.energy_density(gap_3d(c.side, &x, &q, n, theta, xi, false))
                })
            };
            compare(second_difference(&energy), quadratic(&kn, d));
        }
    }
    worst
}

/// `f''(0)` by central second differences at `h = 2e-4` and `1e-4`,
/// extrapolated (Richardson): the truncation error falls to `O(h^4)`
/// while the round-off stays that of the larger steps.
fn second_difference(f: &dyn Fn(f64) -> f64) -> f64 {
    let d = |h: f64| (f(h) - 2.0 * f(0.0) + f(-h)) / (h * h);
    (4.0 * d(1e-4) - d(2e-4)) / 3.0
}

/// `d^T K d`.
fn quadratic<const N: usize>(k: &[[f64; N]; N], d: &[f64; N]) -> f64 {
    (0..N)
        .map(|i| (0..N).map(|j| d[i] * k[i][j] * d[j]).sum::<f64>())
        .sum()
}

/// `|K t| / |K|` for the `n = 1` rigid translation `t = (1, 0, -1)` at
/// every node of the surface pair of [`second_difference_error`]: a rigid
/// translation leaves the gap unchanged.
pub fn translation_residual() -> f64 {
    let (c, k, xi) = test_pair();
    let kn = surface_point_harmonic(&c, &k, xi, 0.8, 1);
    let mut t = [0.0; 12];
    for a in 0..4 {
        t[3 * a] = 1.0;
        t[3 * a + 2] = -1.0;
    }
    let norm = kn
        .iter()
        .flatten()
        .map(|v| v.abs())
        .fold(0.0_f64, f64::max)
        .max(f64::MIN_POSITIVE);
    kn.iter()
        .map(|row| row.iter().zip(&t).map(|(a, b)| a * b).sum::<f64>().abs())
        .fold(0.0_f64, f64::max)
        / norm
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn the_3d_gap_at_zero_amplitude_is_the_meridional_gap() {
        let (c, k, xi) = test_pair();
        let x: [[f64; 2]; 4] = std::array::from_fn(|a| [k[2 * a], k[2 * a + 1]]);
        let (g, _) = c.gap_gradient(&k);
        for n in [0, 1, 3] {
            for theta in [0.0, 0.7] {
                let g3 = gap_3d(c.side, &x, &[0.0; 12], n, theta, xi, false);
                assert!((g3 - g).abs() < 1e-12, "n = {n}: {g3} vs {g}");
            }
        }
    }

    #[test]
    fn the_3d_gap_gradient_at_theta_zero_is_the_meridional_one() {
        let (c, k, xi) = test_pair();
        let x: [[f64; 2]; 4] = std::array::from_fn(|a| [k[2 * a], k[2 * a + 1]]);
        let (_, dg) = c.gap_gradient(&k);
        let h = 1e-6;
        for n in [1, 2] {
            for theta in [0.0, std::f64::consts::FRAC_PI_2 / n as f64] {
                for i in 0..12 {
                    let mut qp = [0.0; 12];
                    let mut qm = [0.0; 12];
                    qp[i] = h;
                    qm[i] = -h;
                    let fd = (gap_3d(c.side, &x, &qp, n, theta, xi, false)
                        - gap_3d(c.side, &x, &qm, n, theta, xi, false))
                        / (2.0 * h);
                    let exact = if theta == 0.0 && i % 3 != 2 {
                        dg[2 * (i / 3) + i % 3]
                    } else {
                        0.0
                    };
                    assert!(
                        (fd - exact).abs() < 1e-8,
                        "n {n} theta {theta} dof {i}: {fd} vs {exact}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_vertical_translation_is_a_null_vector_at_harmonic_zero() {
        // (n = 1's lateral translation: translation_residual)
        let (c, k, xi) = test_pair();
        let k0 = surface_point_harmonic(&c, &k, xi, 0.8, 0);
        let norm = k0.iter().flatten().map(|v| v.abs()).fold(0.0_f64, f64::max);
        let mut t = [0.0; 12];
        for a in 0..4 {
            t[3 * a + 1] = 1.0;
        }
        for row in &k0 {
            let v: f64 = row.iter().zip(&t).map(|(a, b)| a * b).sum();
            assert!(v.abs() < 1e-6 * norm, "K0 t = {v}");
        }
    }

    #[test]
    fn harmonic_zero_is_the_meridional_hessian() {
        // the (a, b) block at n = 0 equals the axisymmetric point Hessian
        // (central differences of the exact 2D gradient), per unit area
        for smoothing in [0.0, 0.2] {
            let (mut c, k, xi) = test_pair();
            c.smoothing = smoothing;
            let (_, _, h2) = c.point_terms(&k, 1.0);
            let k0 = surface_point_harmonic(&c, &k, xi, 1.0, 0);
            let norm = h2.iter().flatten().map(|v| v.abs()).fold(0.0_f64, f64::max);
            for i in 0..8 {
                for j in 0..8 {
                    let v = k0[3 * (i / 2) + i % 2][3 * (j / 2) + j % 2];
                    assert!(
                        (v - h2[i][j]).abs() < 1e-6 * norm,
                        "({i}, {j}): {v} vs {}",
                        h2[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn the_blocks_are_the_second_variation_over_theta() {
        let e = second_difference_error();
        assert!(e < 1e-6, "{e}");
        let t = translation_residual();
        assert!(t < 1e-6, "{t}");
    }
}
