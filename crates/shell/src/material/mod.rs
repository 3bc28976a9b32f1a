//! Constitutive laws for incompressible solids in mixed displacement/pressure form.
//!
//! A material supplies the isochoric-agnostic strain energy `W(F)`, its first
//! Piola stress `dW/dF` and tangent `d^2W/dF^2`. The mixed (Lagrangian) energy
//! density enforcing incompressibility with a pressure multiplier `p` is
//!
//! `Pi(F, p) = W(F) - p (J - 1)`,  `J = det F`,
//!
//! so that `dPi/dF = dW/dF - p cof F` (first Piola stress, Cauchy stress
//! `sigma = J^{-1} P F^T`, with `p` the hydrostatic pressure, positive in
//! compression) and `dPi/dp = -(J - 1)`. Spec section 2.

pub mod neo_hookean;

pub use neo_hookean::NeoHookean;

use crate::tensor::{cofactor, determinant, determinant_hessian, Mat3, Tangent};

/// A hyperelastic law `W(F)`, used with an incompressibility multiplier.
pub trait Material {
    /// Strain energy density per unit reference volume `W(F)`.
    fn strain_energy(&self, f: &Mat3) -> f64;
    /// First Piola stress `P = dW/dF`.
    fn first_piola(&self, f: &Mat3) -> Mat3;
    /// Tangent `A_iJkL = d^2 W / dF_iJ dF_kL`.
    fn tangent(&self, f: &Mat3) -> Tangent;
    /// The multiplier `p_0` that makes the reference state stress free,
    /// `dW/dF(I) = p_0 I` (for neo-Hookean, `p_0 = mu`); also the stress scale.
    fn reference_pressure(&self) -> f64;

    /// Modulus `kappa` (Pa) of the consistent dilatation penalty
    /// `kappa/2 (J - 1)^2` added to the mixed energy (default 0).
    ///
    /// The penalty vanishes wherever `J = 1`, so it changes no solution of
    /// the continuum problem; it is the nonlinear analogue of grad-div
    /// stabilisation. With discontinuous pressures the element enforces
    /// `J = 1` only against its pressure basis, and under compression
    /// (`p > 0`) the term `-p d^2J` makes the dilatations it leaves free
    /// spurious negative modes: the Q9/P1 block of
    /// `examples/pressure_spaces.rs` goes unstable at the stretch 0.845
    /// (equibiaxial) and 0.764 (plane strain) on every mesh, where the
    /// continuum is stable down to 0.666 and 0.544 (Biot). With
    /// `kappa = 10 mu` it stays stable down to 0.650 and 0.525
    /// (`tests/compressed_block.rs`).
    fn dilatation_penalty(&self) -> f64 {
        0.0
    }

    /// Mixed energy density `Pi(F, p) = W(F) - p (J - 1) + kappa/2 (J - 1)^2`.
    fn mixed_energy(&self, f: &Mat3, p: f64) -> f64 {
        let dj = determinant(f) - 1.0;
        self.strain_energy(f) - p * dj + 0.5 * self.dilatation_penalty() * dj * dj
    }

    /// Mixed first Piola stress `dPi/dF = dW/dF - (p - kappa (J - 1)) cof F`.
    fn mixed_first_piola(&self, f: &Mat3, p: f64) -> Mat3 {
        let p_eff = p - self.dilatation_penalty() * (determinant(f) - 1.0);
        let mut s = self.first_piola(f);
        let c = cofactor(f);
        for i in 0..3 {
            for j in 0..3 {
                s[i][j] -= p_eff * c[i][j];
            }
        }
        s
    }

    /// Mixed tangent `d^2 Pi / dF dF = d^2W/dF^2 - (p - kappa (J - 1))
    /// d^2J/dF^2 + kappa cof F (x) cof F` (the coupling
    /// `d^2 Pi / dF dp = -cof F`).
    fn mixed_tangent(&self, f: &Mat3, p: f64) -> Tangent {
        let kappa = self.dilatation_penalty();
        let p_eff = p - kappa * (determinant(f) - 1.0);
        let mut a = self.tangent(f);
        let h = determinant_hessian(f);
        for (ar, hr) in a.iter_mut().zip(h.iter()) {
            for (x, y) in ar.iter_mut().zip(hr.iter()) {
                *x -= p_eff * y;
            }
        }
        if kappa != 0.0 {
            let c = cofactor(f);
            for ij in 0..9 {
                for kl in 0..9 {
                    a[ij][kl] += kappa * c[ij / 3][ij % 3] * c[kl / 3][kl % 3];
                }
            }
        }
        a
    }
}

/// Finite-difference checks shared by every material law:
/// stress against energy and tangent against stress, mixed form included.
#[cfg(test)]
pub(crate) mod checks {
    use super::Material;
    use crate::tensor::Mat3;

    /// Asserts `P = dPi/dF` and `A = dP/dF` by central differences at `(f, p)`.
    pub fn check_material<M: Material>(m: &M, f: &Mat3, p: f64, scale: f64) {
        let h = 1e-6;
        let s = m.mixed_first_piola(f, p);
        let a = m.mixed_tangent(f, p);
        for k in 0..3 {
            for l in 0..3 {
                let (mut fp, mut fm) = (*f, *f);
                fp[k][l] += h;
                fm[k][l] -= h;
                let fd = (m.mixed_energy(&fp, p) - m.mixed_energy(&fm, p)) / (2.0 * h);
                assert!(
                    (fd - s[k][l]).abs() <= 1e-7 * scale,
                    "stress ({k},{l}): {} vs fd {}",
                    s[k][l],
                    fd
                );
                let (sp, sm) = (m.mixed_first_piola(&fp, p), m.mixed_first_piola(&fm, p));
                for i in 0..3 {
                    for j in 0..3 {
                        let fd = (sp[i][j] - sm[i][j]) / (2.0 * h);
                        let an = a[3 * i + j][3 * k + l];
                        assert!(
                            (fd - an).abs() <= 1e-7 * scale,
                            "tangent ({i}{j},{k}{l}): {an} vs fd {fd}"
                        );
                    }
                }
            }
        }
    }
}
