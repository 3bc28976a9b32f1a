//! Incompressible neo-Hookean solid, spec section 2:
//!
//! `W(F) = mu/2 (I1 - 3)`, `I1 = tr(F^T F)`, with `J = 1` enforced by the
//! pressure multiplier of [`Material::mixed_energy`]:
//! `P = mu F - p cof F`, `A_iJkL = mu d_ik d_JL - p d^2J/dF_iJ dF_kL`.

use serde::{Deserialize, Serialize};

use super::Material;
use crate::tensor::{Mat3, Tangent};

/// Incompressible neo-Hookean law with shear modulus `mu` (Pa).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NeoHookean {
    /// Shear modulus `mu` (Pa); 83 kPa for Elite Double 8.
    pub shear_modulus: f64,
    /// The dilatation penalty [`Material::dilatation_penalty`] in units of
    /// `mu` ([`DILATATION_PENALTY`] by default; 0 in files written before
    /// it existed, whose results were computed without it).
    #[serde(default)]
    pub dilatation_penalty: f64,
}

/// Default dilatation penalty, in units of the shear modulus: enough to
/// keep the Q9/P1 element free of spurious modes down to the continuum's
/// surface-instability stretches (`tests/compressed_block.rs`: 0.650
/// equibiaxial against 0.666, 0.525 in plane strain against 0.544), and
/// small against the locking regime.
pub const DILATATION_PENALTY: f64 = 10.0;

impl NeoHookean {
    /// A neo-Hookean law with shear modulus `mu`.
    pub fn new(shear_modulus: f64) -> Self {
        Self {
            shear_modulus,
            dilatation_penalty: DILATATION_PENALTY,
        }
    }

    /// The tag of the discrete formulation this law gives
    /// ([`crate::formulation_tag_for`] of its own penalty: "k10", "k0").
    pub fn formulation_tag(&self) -> String {
        crate::formulation_tag_for(self.dilatation_penalty)
    }

    /// The law without the dilatation penalty (the plain mixed form).
    pub fn without_penalty(shear_modulus: f64) -> Self {
        Self {
            shear_modulus,
            dilatation_penalty: 0.0,
        }
    }
}

impl Material for NeoHookean {
    fn strain_energy(&self, f: &Mat3) -> f64 {
        let i1: f64 = f.iter().flatten().map(|x| x * x).sum();
        0.5 * self.shear_modulus * (i1 - 3.0)
    }

    fn first_piola(&self, f: &Mat3) -> Mat3 {
        let mut p = *f;
        for x in p.iter_mut().flatten() {
            *x *= self.shear_modulus;
        }
        p
    }

    fn reference_pressure(&self) -> f64 {
        self.shear_modulus
    }

    fn dilatation_penalty(&self) -> f64 {
        self.dilatation_penalty * self.shear_modulus
    }

    fn tangent(&self, _f: &Mat3) -> Tangent {
        let mut a = [[0.0; 9]; 9];
        for (k, row) in a.iter_mut().enumerate() {
            row[k] = self.shear_modulus;
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::checks::check_material;

    #[test]
    fn undeformed_state_is_stress_free_at_p_equal_mu() {
        // With W = mu/2 (I1 - 3), the reference state carries P = mu I - p I: p = mu.
        let m = NeoHookean::new(2.0);
        let s = m.mixed_first_piola(&crate::tensor::IDENTITY, 2.0);
        assert!(s.iter().flatten().all(|x| x.abs() < 1e-14));
    }

    #[test]
    fn stress_and_tangent_match_finite_differences() {
        let m = NeoHookean::new(1.7);
        // axisymmetric structure: [[dr/dR, dr/dZ, 0], [dz/dR, dz/dZ, 0], [0, 0, r/R]]
        let f_axi = [[1.3, 0.2, 0.0], [-0.15, 0.8, 0.0], [0.0, 0.0, 1.1]];
        let f_gen = [[1.2, 0.3, -0.1], [0.2, 0.9, 0.15], [-0.05, 0.1, 1.1]];
        for f in [f_axi, f_gen] {
            for p in [0.0, 1.7, -3.1] {
                check_material(&m, &f, p, 10.0);
                check_material(&NeoHookean::without_penalty(1.7), &f, p, 10.0);
            }
        }
    }
}
