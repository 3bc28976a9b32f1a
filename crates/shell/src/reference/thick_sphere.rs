//! Thick-walled incompressible neo-Hookean sphere under internal pressure,
//! spec section 7. Inner/outer radii `A, B -> a, b` with
//! `b^3 - B^3 = a^3 - A^3` and
//!
//! `p = mu [ f(b/B) - f(a/A) ]`,  `f(l) = 2/l + 1/(2 l^4)`.

use serde::{Deserialize, Serialize};

/// Geometry and modulus of the sphere.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThickSphere {
    /// Inner radius `A`.
    pub inner: f64,
    /// Outer radius `B`.
    pub outer: f64,
    /// Shear modulus `mu`.
    pub shear_modulus: f64,
}

fn f(l: f64) -> f64 {
    2.0 / l + 0.5 / l.powi(4)
}

impl ThickSphere {
    /// Deformed outer radius `b = (B^3 + a^3 - A^3)^(1/3)`.
    pub fn deformed_outer(&self, a: f64) -> f64 {
        (self.outer.powi(3) + a.powi(3) - self.inner.powi(3)).cbrt()
    }

    /// Cavity pressure at deformed inner radius `a`.
    pub fn pressure(&self, a: f64) -> f64 {
        let b = self.deformed_outer(a);
        self.shear_modulus * (f(b / self.outer) - f(a / self.inner))
    }

    /// Cavity volume change `4/3 pi (a^3 - A^3)`.
    pub fn volume_change(&self, a: f64) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * (a.powi(3) - self.inner.powi(3))
    }

    /// Inner radius for a cavity volume change `dv`.
    pub fn inner_radius(&self, dv: f64) -> f64 {
        (self.inner.powi(3) + 3.0 * dv / (4.0 * std::f64::consts::PI)).cbrt()
    }

    /// The pressure maximum `(a, p_max)`, by golden-section search on
    /// `A < a < 10 A` (the curve rises, peaks once, then decays).
    pub fn peak(&self) -> (f64, f64) {
        let g = 0.5 * (5.0_f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (self.inner, 10.0 * self.inner);
        for _ in 0..200 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if self.pressure(x1) < self.pressure(x2) {
                lo = x1;
            } else {
                hi = x2;
            }
        }
        let a = 0.5 * (lo + hi);
        (a, self.pressure(a))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_limit_peak_is_at_seventh_root() {
        // thin sphere: p ~ 2 mu (H/A) (l^-1 - l^-7), maximal at l = 7^(1/6)
        let s = ThickSphere {
            inner: 1.0,
            outer: 1.0001,
            shear_modulus: 1.0,
        };
        let (a, _) = s.peak();
        assert!((a - 7.0_f64.powf(1.0 / 6.0)).abs() < 1e-3);
        assert!(s.pressure(1.0).abs() < 1e-14);
    }
}
