//! Volume enclosed by a boundary curve of revolution, spec section 3.
//!
//! For a curve `(r(s), z(s))` made of quadratic 3-node segments,
//!
//! `V = int pi r^2 dz = sum_seg int_{-1}^{1} pi r(s)^2 z'(s) ds`,
//!
//! the volume between the surface of revolution, the axis and the planes
//! through the curve's ends (exact for the discretised curve; the integrand
//! is a degree-5 polynomial, integrated exactly by 3-point Gauss). Positive
//! when `z` increases along the curve. Derivatives, per segment, local
//! order `(r_0, z_0, r_1, z_1, r_2, z_2)`:
//! `dV/dr_i = int 2 pi r L_i z'`, `dV/dz_i = int pi r^2 L_i'`,
//! `d^2V/dr_i dr_j = int 2 pi L_i L_j z'`, `d^2V/dr_i dz_j = int 2 pi r L_i L_j'`,
//! `d^2V/dz_i dz_j = 0`.

use std::f64::consts::PI;

use crate::element::quadrature::gauss3;
use crate::element::shape::lagrange2;

/// Volume, gradient and Hessian of one quadratic segment.
#[derive(Debug, Clone)]
pub struct SegmentVolume {
    /// Segment contribution to `V`.
    pub volume: f64,
    /// `dV/d(r_0, z_0, r_1, z_1, r_2, z_2)`.
    pub gradient: [f64; 6],
    /// Hessian in the same order.
    pub hessian: [[f64; 6]; 6],
}

/// Volume contribution of a quadratic segment with current nodes `x`.
pub fn segment_volume(x: &[[f64; 2]; 3]) -> SegmentVolume {
    let mut out = SegmentVolume {
        volume: 0.0,
        gradient: [0.0; 6],
        hessian: [[0.0; 6]; 6],
    };
    for (s, w) in gauss3() {
        let (l, dl) = lagrange2(s);
        let r: f64 = (0..3).map(|i| l[i] * x[i][0]).sum();
        let dz: f64 = (0..3).map(|i| dl[i] * x[i][1]).sum();
        out.volume += w * PI * r * r * dz;
        for i in 0..3 {
            out.gradient[2 * i] += w * 2.0 * PI * r * l[i] * dz;
            out.gradient[2 * i + 1] += w * PI * r * r * dl[i];
            for j in 0..3 {
                out.hessian[2 * i][2 * j] += w * 2.0 * PI * l[i] * l[j] * dz;
                let c = w * 2.0 * PI * r * l[i] * dl[j];
                out.hessian[2 * i][2 * j + 1] += c;
                out.hessian[2 * j + 1][2 * i] += c;
            }
        }
    }
    out
}

/// Second variation of the enclosed volume for the harmonic-`n`
/// perturbation `a cos(n t) e_r + b cos(n t) e_z + c sin(n t) e_t` of a
/// segment (issue 19; [`crate::element::harmonic`]), local order
/// `(a_0, b_0, c_0, a_1, ...)`. With the volume as the integral of the
/// 2-form `rho^2/2 dphi ^ dz` over the surface, expanding `rho`, `phi`, `z`
/// to second order and integrating over `theta` gives `d^2V = Theta int
/// x^T S x ds`, `x = (a, b, c, a', b', c')`, `Theta` = `pi` (`2 pi` at
/// `n = 0`), and the nonzero entries of the symmetric `S`
///
/// `S_aa = S_cc = z'`, `S_ac = n z'`, `S_ab' = r`, `S_cb' = S_bc' = n r / 2`,
/// `S_bc = -n r' / 2`.
///
/// At `n = 0` the `(a, b)` block is [`segment_volume`]'s Hessian; for
/// `n >= 1` the first variation of the volume vanishes.
pub fn segment_volume_harmonic(x: &[[f64; 2]; 3], n: usize) -> [[f64; 9]; 9] {
    let theta = crate::element::harmonic::theta_weight(n);
    let nf = n as f64;
    let mut h = [[0.0; 9]; 9];
    for (s, w) in gauss3() {
        let (l, dl) = lagrange2(s);
        let r: f64 = (0..3).map(|i| l[i] * x[i][0]).sum();
        let dr: f64 = (0..3).map(|i| dl[i] * x[i][0]).sum();
        let dz: f64 = (0..3).map(|i| dl[i] * x[i][1]).sum();
        // S in the order (a, b, c, a', b', c')
        let mut sm = [[0.0; 6]; 6];
        let mut set = |i: usize, j: usize, v: f64| {
            sm[i][j] += v;
            if i != j {
                sm[j][i] += v;
            }
        };
        set(0, 0, dz);
        set(2, 2, dz);
        set(0, 2, nf * dz);
        set(0, 4, r);
        set(2, 4, 0.5 * nf * r);
        set(1, 5, 0.5 * nf * r);
        set(1, 2, -0.5 * nf * dr);
        // x = B q: dof 3 node + k -> (value l, derivative dl) of field k
        for p in 0..9 {
            let (np, kp) = (p / 3, p % 3);
            let bp = [(kp, l[np]), (kp + 3, dl[np])];
            for q in 0..9 {
                let (nq, kq) = (q / 3, q % 3);
                let bq = [(kq, l[nq]), (kq + 3, dl[nq])];
                let mut v = 0.0;
                for &(i, vi) in &bp {
                    for &(j, vj) in &bq {
                        v += vi * sm[i][j] * vj;
                    }
                }
                h[p][q] += w * theta * v;
            }
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frustum_volume_is_exact() {
        // straight segment from (2, 0) to (1, 3): frustum pi h (R1^2 + R1 R2 + R2^2)/3
        let v = segment_volume(&[[2.0, 0.0], [1.5, 1.5], [1.0, 3.0]]).volume;
        assert!((v - PI * 3.0 * (4.0 + 2.0 + 1.0) / 3.0).abs() < 1e-12);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let x = [[1.0, 0.1], [0.8, 0.6], [0.2, 1.05]];
        let v = segment_volume(&x);
        let h = 1e-6;
        for d in 0..6 {
            let (mut xp, mut xm) = (x, x);
            xp[d / 2][d % 2] += h;
            xm[d / 2][d % 2] -= h;
            let (vp, vm) = (segment_volume(&xp), segment_volume(&xm));
            assert!(((vp.volume - vm.volume) / (2.0 * h) - v.gradient[d]).abs() < 1e-8);
            for e in 0..6 {
                let fd = (vp.gradient[e] - vm.gradient[e]) / (2.0 * h);
                assert!((fd - v.hessian[e][d]).abs() < 1e-7, "hessian {e},{d}");
            }
        }
    }

    #[test]
    fn harmonic_n_zero_is_the_axisymmetric_hessian() {
        let x = [[1.0, 0.1], [0.8, 0.6], [0.2, 1.05]];
        let axi = segment_volume(&x);
        let h = segment_volume_harmonic(&x, 0);
        for d1 in 0..6 {
            for d2 in 0..6 {
                let (i, j) = (3 * (d1 / 2) + d1 % 2, 3 * (d2 / 2) + d2 % 2);
                assert!((h[i][j] - axi.hessian[d1][d2]).abs() < 1e-12);
            }
        }
    }

    /// Volume enclosed by the perturbed surface of revolution of `curve`
    /// (segments from the pole on the axis to a fixed foot) and the plane
    /// of the foot, `1/3 int x . n dA` (the plane adds a constant), by
    /// 5-point Gauss along each segment and the trapezoidal rule on `m`
    /// points in `theta`.
    fn volume_3d(curve: &[[[f64; 2]; 3]], dq: &[[f64; 3]], n: usize, eps: f64) -> f64 {
        let gauss5 = [
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
            (0.0, 0.568_888_888_888_888_9),
            (0.538_469_310_105_683, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let m = 4 * n + 8;
        let nf = n as f64;
        let mut v = 0.0;
        for (k, seg) in curve.iter().enumerate() {
            let q = &dq[2 * k..2 * k + 3];
            for &(s, w) in &gauss5 {
                let (l, dl) = lagrange2(s);
                let f = |vals: &dyn Fn(usize) -> f64, sh: &[f64; 3]| -> f64 {
                    (0..3).map(|i| sh[i] * vals(i)).sum()
                };
                let (r, z) = (f(&|i| seg[i][0], &l), f(&|i| seg[i][1], &l));
                let (rs, zs) = (f(&|i| seg[i][0], &dl), f(&|i| seg[i][1], &dl));
                let (a, b, c) = (
                    f(&|i| q[i][0], &l),
                    f(&|i| q[i][1], &l),
                    f(&|i| q[i][2], &l),
                );
                let (as_, bs, cs) = (
                    f(&|i| q[i][0], &dl),
                    f(&|i| q[i][1], &dl),
                    f(&|i| q[i][2], &dl),
                );
                for j in 0..m {
                    let t = 2.0 * PI * j as f64 / m as f64;
                    let (cn, sn) = ((nf * t).cos(), (nf * t).sin());
                    let (er, et) = ([t.cos(), t.sin(), 0.0], [-t.sin(), t.cos(), 0.0]);
                    let comb = |kr: f64, kt: f64, kz: f64| -> [f64; 3] {
                        [kr * er[0] + kt * et[0], kr * er[1] + kt * et[1], kz]
                    };
                    let x = comb(r + eps * a * cn, eps * c * sn, z + eps * b * cn);
                    let xs = comb(rs + eps * as_ * cn, eps * cs * sn, zs + eps * bs * cn);
                    let xt = comb(
                        -eps * a * nf * sn - eps * c * sn,
                        r + eps * a * cn + eps * c * nf * cn,
                        -eps * b * nf * sn,
                    );
                    let cr = [
                        xs[1] * xt[2] - xs[2] * xt[1],
                        xs[2] * xt[0] - xs[0] * xt[2],
                        xs[0] * xt[1] - xs[1] * xt[0],
                    ];
                    v += w * (2.0 * PI / m as f64) * (x[0] * cr[0] + x[1] * cr[1] + x[2] * cr[2])
                        / 3.0;
                }
            }
        }
        v
    }

    #[test]
    fn harmonic_hessian_is_the_second_difference_of_the_3d_volume() {
        // a cap of two segments from the pole (on the axis) to a fixed foot
        let curve = [
            [[0.0, 1.0], [0.3, 0.97], [0.55, 0.88]],
            [[0.55, 0.88], [0.8, 0.6], [1.0, 0.1]],
        ];
        let flat = |v: &[[f64; 2]; 3]| -> f64 { segment_volume(v).volume };
        for n in [1, 2, 5] {
            let mut dq: Vec<[f64; 3]> = (0..5)
                .map(|i| {
                    let s = i as f64;
                    [
                        0.2 * (1.1 * s + 0.3).sin(),
                        0.15 * (0.7 * s).cos(),
                        0.1 * (1.9 * s).sin(),
                    ]
                })
                .collect();
            // regular on the axis, fixed at the foot
            dq[0][1] = 0.0;
            if n == 1 {
                dq[0][2] = -dq[0][0];
            } else {
                dq[0] = [0.0; 3];
            }
            dq[4] = [0.0; 3];
            let mut quad = 0.0;
            for (k, seg) in curve.iter().enumerate() {
                let h = segment_volume_harmonic(seg, n);
                let q: Vec<f64> = dq[2 * k..2 * k + 3].iter().flatten().copied().collect();
                for i in 0..9 {
                    for j in 0..9 {
                        quad += q[i] * h[i][j] * q[j];
                    }
                }
            }
            let v0 = volume_3d(&curve, &dq, n, 0.0);
            // the orientation: the 3D volume (with the foot's plane) and
            // the segments' int pi r^2 dz differ by a constant and a sign
            let axi: f64 = curve.iter().map(flat).sum();
            let sign = if axi * v0 >= 0.0 { 1.0 } else { -1.0 };
            // the volume is a cubic polynomial in eps: the second difference
            // is exact for any step, and a large one keeps round-off out
            let h = 0.05;
            let fd = sign
                * (volume_3d(&curve, &dq, n, h) - 2.0 * v0 + volume_3d(&curve, &dq, n, -h))
                / (h * h);
            let first = (volume_3d(&curve, &dq, n, h) - volume_3d(&curve, &dq, n, -h)) / (2.0 * h);
            assert!(first.abs() < 1e-9, "n = {n}: first variation {first:e}");
            assert!(
                (fd - quad).abs() < 1e-6 * quad.abs(),
                "n = {n}: second difference {fd:e}, quadratic form {quad:e}"
            );
        }
    }
}
