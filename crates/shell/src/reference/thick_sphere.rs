//! Thick-walled incompressible neo-Hookean sphere under internal pressure,
//! spec section 7. Inner/outer radii `A, B -> a, b` with
//! `b^3 - B^3 = a^3 - A^3` and
//!
//! `p = mu [ f(b/B) - f(a/A) ]`,  `f(l) = 2/l + 1/(2 l^4)`.
//!
//! **Radial motion.** Incompressibility leaves one degree of freedom: every
//! sphere `R` moves to `r^3 = R^3 + a^3 - A^3`, with radial velocity
//! `v = a^2 a' / r^2`. The radial momentum balance
//! `rho (dv/dt + v dv/dr) = d sigma_rr/dr + 2 (sigma_rr - sigma_tt)/r`,
//! integrated from `a` to `b` with `sigma_rr(a) = -p_in`,
//! `sigma_rr(b) = -p_out`, gives (with `dv/dt = (a^2 a'' + 2 a a'^2)/r^2`
//! and `v dv/dr = -2 a^4 a'^2 / r^5`)
//!
//! `p_in - p_out = rho [a a'' (1 - a/b) + a'^2 (3/2 - 2 a/b + a^4/(2 b^4))] + p(a)`,
//!
//! `p(a)` the static pressure above ([`ThickSphere::radial_acceleration`]).
//! Its energy integral: the kinetic energy
//! `T = 1/2 rho int 4 pi r^2 v^2 dr = 2 pi rho a^4 a'^2 (1/a - 1/b)`
//! ([`ThickSphere::kinetic_energy`]) plus the strain energy
//! `W = 4 pi int R^2 w(r/R) dR`, `w(l) = mu/2 (2 l^2 + l^-4 - 3)`
//! ([`ThickSphere::strain_energy`]), minus the work of a constant pressure
//! difference `dp (4/3 pi)(a^3 - A^3)`, is constant along every motion.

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

    /// `a''` of the radial motion at inner radius `a` and velocity `a'`
    /// under the pressure difference `dp = p_in - p_out`, for the density
    /// `rho` (module docs).
    pub fn radial_acceleration(&self, a: f64, a_dot: f64, dp: f64, rho: f64) -> f64 {
        let b = self.deformed_outer(a);
        let q = a / b;
        let convective = 1.5 - 2.0 * q + 0.5 * q.powi(4);
        (dp - self.pressure(a) - rho * a_dot * a_dot * convective) / (rho * a * (1.0 - q))
    }

    /// Kinetic energy of the radial motion, `2 pi rho a^4 a'^2 (1/a - 1/b)`.
    pub fn kinetic_energy(&self, a: f64, a_dot: f64, rho: f64) -> f64 {
        let b = self.deformed_outer(a);
        2.0 * std::f64::consts::PI * rho * a.powi(4) * a_dot * a_dot * (1.0 / a - 1.0 / b)
    }

    /// Strain energy at inner radius `a`: `4 pi int_A^B R^2 w(r/R) dR` by
    /// composite Simpson on 2000 intervals (the integrand is smooth).
    pub fn strain_energy(&self, a: f64) -> f64 {
        let (lo, hi) = (self.inner, self.outer);
        let shift = a.powi(3) - lo.powi(3);
        let mu = self.shear_modulus;
        let density = |rr: f64| {
            let l = (rr.powi(3) + shift).cbrt() / rr;
            rr * rr * 0.5 * mu * (2.0 * l * l + l.powi(-4) - 3.0)
        };
        let n = 2000;
        let h = (hi - lo) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| {
                let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                w * density(lo + h * i as f64)
            })
            .sum();
        4.0 * std::f64::consts::PI * h / 3.0 * (density(lo) + density(hi) + inner)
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

    #[test]
    fn strain_energy_is_the_work_of_the_static_pressure() {
        // dW/da = p(a) 4 pi a^2, checked by central differences
        let s = ThickSphere {
            inner: 1.0,
            outer: 1.5,
            shear_modulus: 2.0,
        };
        for a in [1.05, 1.3, 1.8] {
            let h = 1e-5;
            let dw = (s.strain_energy(a + h) - s.strain_energy(a - h)) / (2.0 * h);
            let work = s.pressure(a) * 4.0 * std::f64::consts::PI * a * a;
            assert!((dw / work - 1.0).abs() < 1e-7, "a = {a}: {dw} vs {work}");
        }
        assert!(s.strain_energy(1.0).abs() < 1e-15);
    }

    #[test]
    fn the_radial_ode_conserves_its_energy_integral() {
        // d/dt (T + W - dp dV) = a' (dT/da' a'' + dT/da a' + (p - dp) 4 pi a^2)
        // must vanish with a'' from the momentum balance
        let s = ThickSphere {
            inner: 1.0,
            outer: 1.5,
            shear_modulus: 1.0,
        };
        let (rho, dp) = (1.3, 0.4);
        let e = |a: f64, ad: f64| {
            s.kinetic_energy(a, ad, rho) + s.strain_energy(a) - dp * s.volume_change(a)
        };
        for (a, ad) in [(1.02, 0.3), (1.2, -0.7), (1.6, 1.1)] {
            let add = s.radial_acceleration(a, ad, dp, rho);
            let dt = 1e-6;
            // a short Taylor step of the motion
            let (a1, ad1) = (a + dt * ad + 0.5 * dt * dt * add, ad + dt * add);
            let (a0, ad0) = (a - dt * ad + 0.5 * dt * dt * add, ad - dt * add);
            let rate = (e(a1, ad1) - e(a0, ad0)) / (2.0 * dt);
            // against the power of the pressure, the size of a wrong term
            let power = (dp * 4.0 * std::f64::consts::PI * a * a * ad).abs();
            assert!(rate.abs() < 1e-7 * power, "dE/dt = {rate} at a = {a}");
        }
    }
}
