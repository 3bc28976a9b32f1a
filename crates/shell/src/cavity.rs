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
}
