//! The phi^4 (Klein-Gordon) kink of the continuum model (spec section 5).
//!
//! # Model
//! Positions in shells, `x~ = x / L_t`; speeds in shells/s. With the linear
//! air spring `k` (N/m), the quartic shell `U(u) = k_s/4 u^2 (u/H - 2)^2`
//! (N/m, m) and the mass `m` (kg), the continuum limit of the chain is
//!
//! ```text
//! u_tt + U'(u)/m - c0^2 u_x~x~ = 0,   c0 = sqrt(k/m),   c_s = sqrt(k_s/m)
//! ```
//!
//! # Travelling kink
//! ```text
//! u = H [1 + tanh(s)],   s = (x~ - c t) / w,   w = sqrt(2 (c0^2 - c^2)) / c_s   [shells]
//! ```
//!
//! (the `1 - tanh` kink is its mirror image and carries the same energy).
//! Proof: with `v = u - H = H tanh s`, `U = k_s/(4H^2) (v^2 - H^2)^2`, so
//! `U'(u) = (k_s/H^2) v (v^2 - H^2)`; and `v_ss = -2 v (1 - v^2/H^2)`.
//! A travelling wave satisfies `(c0^2 - c^2) u_x~x~ = U'(u)/m`, i.e.
//! `(c0^2 - c^2) 2 v (v^2 - H^2)/(w^2 H^2) = c_s^2 v (v^2 - H^2)/H^2`,
//! which fixes `w^2 = 2 (c0^2 - c^2)/c_s^2`. Kinks exist for `0 <= c < c0`.
//!
//! # Energy
//! ```text
//! E(c) = integral [ m u_t^2/2 + k u_x~^2/2 + U(u) - C ] dx~
//!      = H^2 [ 2 (k + m c^2) / (3 w) + w k_s / 3 ]                  [J]
//! ```
//!
//! using `u_x~ = (H/w) sech^2 s`, `u_t = -c u_x~`, `U - C = (k_s H^2/4)
//! sech^4 s` and `integral sech^4 s ds = 4/3`.
//!
//! **Monotonicity.** Substituting `m c^2 = k - k_s w^2 / 2` (from the width
//! relation) gives `k + m c^2 = 2k - k_s w^2/2` and the two `w k_s/3` terms
//! cancel:
//!
//! ```text
//! E(c) = 4 k H^2 / (3 w(c)) = E_min / sqrt(1 - c^2/c0^2),
//! E_min = E(0) = (2 sqrt 2 / 3) H^2 sqrt(k_s k)
//! ```
//!
//! (`w(0) = sqrt 2 c0 / c_s`). Since `w(c)` decreases strictly on
//! `[0, c0)`, `E(c)` increases strictly from `E_min` to `+infinity`: for
//! every `E_in >= E_min` there is exactly one speed, and no kink carries
//! less than `E_min`. The energy is that of a Lorentz-contracted kink,
//! and the inverse is in closed form, `c = c0 sqrt(1 - (E_min/E_in)^2)`
//! ([`KinkModel::speed_closed_form`]). [`KinkModel::speed`] does not use
//! it: it solves the spec's `E(c) = E_in` by a bracketing root finder, and
//! the tests check the two against each other.
//!
//! **Small c.** `E/E_min = 1 + c^2/(2 c0^2) + O(c^4)`, so
//! `c ~ sqrt 2 c0 sqrt(E_in/E_min - 1)`, with relative error
//! `~ 3 c^2/(8 c0^2)` (it overestimates; at `E_in = 2 E_min` it gives
//! `sqrt 2 c0`, faster than `c0`, while the exact speed is `(sqrt 3/2) c0`).

use crate::error::{non_negative, positive};
use crate::numerics::brent;
use crate::TheoryError;
use serde::{Deserialize, Serialize};

/// Constants of the continuum kink. Construct with [`KinkModel::new`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KinkModel {
    /// air-spring stiffness `k`, N/m
    pub k: f64,
    /// quartic shell stiffness `k_s`, N/m
    pub ks: f64,
    /// shell mass `m`, kg
    pub m: f64,
    /// half the pole travel `H`, m
    pub h: f64,
}

impl KinkModel {
    /// Checked constructor: every field finite and `> 0`.
    pub fn new(k: f64, ks: f64, m: f64, h: f64) -> Result<Self, TheoryError> {
        Ok(KinkModel {
            k: positive("k", k)?,
            ks: positive("ks", ks)?,
            m: positive("m", m)?,
            h: positive("h", h)?,
        })
    }

    /// Speed of linear waves `c0 = sqrt(k/m)`, shells/s.
    pub fn c0(&self) -> f64 {
        (self.k / self.m).sqrt()
    }

    /// `c_s = sqrt(k_s/m)`, shells/s (1/s per shell; the quartic's curvature
    /// at a minimum is `2 k_s`, so one shell oscillates at `sqrt 2 c_s` rad/s).
    pub fn cs(&self) -> f64 {
        (self.ks / self.m).sqrt()
    }

    fn check_speed(&self, c: f64) -> Result<f64, TheoryError> {
        let c0 = self.c0();
        if c.is_finite() && (0.0..c0).contains(&c) {
            Ok(c)
        } else {
            Err(TheoryError::SpeedOutOfRange { c, c0 })
        }
    }

    /// Kink width `w(c) = sqrt(2 (c0^2 - c^2)) / c_s`, shells, for a speed
    /// magnitude `0 <= c < c0`; [`TheoryError::SpeedOutOfRange`] otherwise.
    pub fn width(&self, c: f64) -> Result<f64, TheoryError> {
        let c = self.check_speed(c)?;
        let c0 = self.c0();
        // (c0 - c)(c0 + c) keeps precision near c0
        Ok((2.0 * (c0 - c) * (c0 + c)).sqrt() / self.cs())
    }

    /// Width of the standing kink `w(0) = sqrt 2 c0 / c_s`, shells.
    pub fn width_at_rest(&self) -> f64 {
        2f64.sqrt() * self.c0() / self.cs()
    }

    /// Energy carried by a kink of speed `c` (spec section 5, corrected):
    /// `E(c) = H^2 [2 (k + m c^2)/(3 w) + w k_s/3]`, J.
    pub fn energy(&self, c: f64) -> Result<f64, TheoryError> {
        let w = self.width(c)?;
        let h2 = self.h * self.h;
        Ok(h2 * (2.0 * (self.k + self.m * c * c) / (3.0 * w) + w * self.ks / 3.0))
    }

    /// `dE/dc` (J s/shell) by differentiating the formula of
    /// [`energy`](Self::energy) with `dw/dc = -2c/(c_s^2 w)`:
    /// `dE/dc = H^2 [4 m c/(3w) - (2 (k + m c^2)/(3 w^2) - k_s/3) dw/dc]`.
    pub fn energy_slope(&self, c: f64) -> Result<f64, TheoryError> {
        let w = self.width(c)?;
        let dw = -2.0 * c / (self.cs().powi(2) * w);
        let h2 = self.h * self.h;
        Ok(h2
            * (4.0 * self.m * c / (3.0 * w)
                - (2.0 * (self.k + self.m * c * c) / (3.0 * w * w) - self.ks / 3.0) * dw))
    }

    /// Least energy of a kink, `E_min = E(0) = (2 sqrt 2 / 3) H^2 sqrt(k_s k)`, J.
    pub fn e_min(&self) -> f64 {
        2.0 * 2f64.sqrt() / 3.0 * self.h * self.h * (self.ks * self.k).sqrt()
    }

    fn check_energy(&self, e_in: f64) -> Result<f64, TheoryError> {
        let e_in = non_negative("e_in", e_in)?;
        let e_min = self.e_min();
        if e_in < e_min {
            return Err(TheoryError::BelowEmin { e_in, e_min });
        }
        Ok(e_in)
    }

    /// Speed of the kink that carries `e_in` (J): the root of `E(c) = E_in`
    /// on `[0, c0)` (unique, see the module docs), found by Brent's
    /// bracketing method to about machine precision in `c` (near `c = 0`
    /// the root is flat, `E - E_min ~ c^2`, and `c` is resolved to
    /// `~ c0 sqrt(eps E_min / (E_in - E_min))` relative).
    /// [`TheoryError::BelowEmin`] when `E_in < E_min`,
    /// [`TheoryError::EnergyTooLarge`] when `c` cannot be told from `c0`.
    pub fn speed(&self, e_in: f64) -> Result<f64, TheoryError> {
        let e_in = self.check_energy(e_in)?;
        let e_min = self.e_min();
        if e_in == e_min {
            return Ok(0.0);
        }
        let c0 = self.c0();
        // bracket: E(hi) > E_in with hi = c0 (1 - 2^-j)
        let mut hi = 0.5 * c0;
        let mut gap = 0.5;
        loop {
            if self.energy(hi)? > e_in {
                break;
            }
            gap *= 0.5;
            let next = c0 * (1.0 - gap);
            if next >= c0 || next <= hi {
                return Err(TheoryError::EnergyTooLarge {
                    e_in,
                    ratio: e_in / e_min,
                });
            }
            hi = next;
        }
        let f = |c: f64| match self.energy(c) {
            Ok(e) => e - e_in,
            Err(_) => f64::NAN,
        };
        brent(f, 0.0, hi, 0.0)
    }

    /// Closed-form inverse of `E(c)`: `c = c0 sqrt(1 - (E_min/E_in)^2)`
    /// (shells/s), from `E = E_min / sqrt(1 - c^2/c0^2)` (module docs).
    pub fn speed_closed_form(&self, e_in: f64) -> Result<f64, TheoryError> {
        let e_in = self.check_energy(e_in)?;
        let r = self.e_min() / e_in;
        Ok(self.c0() * ((1.0 - r) * (1.0 + r)).sqrt())
    }

    /// Small-`c/c0` expansion `c ~ sqrt 2 c0 sqrt(E_in/E_min - 1)`
    /// (shells/s). Valid for `E_in/E_min - 1 << 1`; it can exceed `c0`
    /// (for `E_in > 1.5 E_min`), which the exact speed never does.
    pub fn speed_small_c(&self, e_in: f64) -> Result<f64, TheoryError> {
        let e_in = self.check_energy(e_in)?;
        Ok(2f64.sqrt() * self.c0() * (e_in / self.e_min() - 1.0).sqrt())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    fn model() -> KinkModel {
        KinkModel::new(4000.0, 250.0, 0.03, 0.015).unwrap()
    }

    #[test]
    fn constructor_names_the_bad_field() {
        for (args, name) in [
            ((0.0, 1.0, 1.0, 1.0), "k"),
            ((1.0, -1.0, 1.0, 1.0), "ks"),
            ((1.0, 1.0, f64::NAN, 1.0), "m"),
            ((1.0, 1.0, 1.0, f64::INFINITY), "h"),
        ] {
            let e = KinkModel::new(args.0, args.1, args.2, args.3).unwrap_err();
            assert!(
                matches!(e, TheoryError::InvalidParameter { name: n, .. } if n == name),
                "{e}"
            );
            assert!(e.to_string().contains(&format!("'{name}'")), "{e}");
        }
    }

    #[test]
    fn width_and_energy_reject_speeds_outside_the_range() {
        let km = model();
        let c0 = km.c0();
        for c in [c0, 1.1 * c0, -1.0, f64::NAN] {
            assert!(matches!(
                km.width(c),
                Err(TheoryError::SpeedOutOfRange { .. })
            ));
            assert!(km.energy(c).is_err());
        }
        assert_relative_eq!(km.width(0.0).unwrap(), km.width_at_rest());
    }

    #[test]
    fn emin_is_the_energy_at_rest_and_energy_is_lorentzian() {
        let km = model();
        assert_relative_eq!(km.energy(0.0).unwrap(), km.e_min(), max_relative = 1e-14);
        let c0 = km.c0();
        let mut last = 0.0;
        for i in 0..100 {
            let c = c0 * i as f64 / 100.0;
            let e = km.energy(c).unwrap();
            assert!(e > last);
            last = e;
            let b = c / c0;
            assert_relative_eq!(e, km.e_min() / (1.0 - b * b).sqrt(), max_relative = 1e-13);
            assert_relative_eq!(
                e,
                4.0 * km.k * km.h * km.h / (3.0 * km.width(c).unwrap()),
                max_relative = 1e-13
            );
        }
    }

    #[test]
    fn energy_slope_matches_finite_differences() {
        let km = model();
        for b in [0.05, 0.3, 0.7, 0.95] {
            let c = b * km.c0();
            // step small against both c and the distance to c0 (E ~ 1/sqrt(1 - b^2))
            let dc = 1e-4 * c.min(km.c0() - c);
            let fd = (km.energy(c + dc).unwrap() - km.energy(c - dc).unwrap()) / (2.0 * dc);
            assert_relative_eq!(km.energy_slope(c).unwrap(), fd, max_relative = 1e-7);
        }
        assert_eq!(km.energy_slope(0.0).unwrap(), 0.0);
    }

    #[test]
    fn speed_inverts_energy() {
        let km = model();
        let c0 = km.c0();
        for b in [1e-3, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999_999] {
            let c = b * c0;
            let e = km.energy(c).unwrap();
            let back = km.speed(e).unwrap();
            let tol = if b < 0.05 { 1e-7 } else { 1e-12 };
            assert_relative_eq!(back, c, max_relative = tol);
            assert_relative_eq!(km.speed_closed_form(e).unwrap(), c, max_relative = tol);
        }
        assert_eq!(km.speed(km.e_min()).unwrap(), 0.0);
        let e = km.speed(0.5 * km.e_min()).unwrap_err();
        assert!(matches!(e, TheoryError::BelowEmin { .. }), "{e}");
        assert!(e.to_string().contains("no wave"), "{e}");
        assert!(matches!(
            km.speed(1e30 * km.e_min()),
            Err(TheoryError::EnergyTooLarge { .. })
        ));
        assert!(km.speed(f64::NAN).is_err());
    }

    #[test]
    fn small_c_expansion_converges_quadratically() {
        let km = model();
        let c0 = km.c0();
        let mut last_ratio = None;
        for b in [0.2, 0.1, 0.05, 0.025, 0.0125] {
            let e = km.energy(b * c0).unwrap();
            let rel = km.speed_small_c(e).unwrap() / km.speed(e).unwrap() - 1.0;
            assert!(rel > 0.0);
            // leading term 3 b^2 / 8
            assert_relative_eq!(rel / (b * b), 3.0 / 8.0, max_relative = 0.1);
            if let Some(prev) = last_ratio {
                // halving c divides the error by ~4
                let q: f64 = prev / rel;
                assert!((q - 4.0).abs() < 0.2, "{q}");
            }
            last_ratio = Some(rel);
        }
        // at 2 E_min the expansion exceeds c0
        let e2 = 2.0 * km.e_min();
        assert_relative_eq!(km.speed_small_c(e2).unwrap(), 2f64.sqrt() * c0);
        assert_relative_eq!(
            km.speed(e2).unwrap(),
            0.75f64.sqrt() * c0,
            max_relative = 1e-12
        );
    }
}
