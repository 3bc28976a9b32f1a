//! Analytic landscapes: the symmetric quartic and its biased variant.
//!
//! Quartic (spec section 3.3):
//! `U(u) = k_s/4 u^2 (u/H - 2)^2`, `U'(u) = k_s u (u/H - 1)(u/H - 2)`,
//! minima at `u = 0` and `u = 2H`, barrier `k_s H^2 / 4` at `u = H`,
//! with a linear swept volume `dV(u) = a u`.
//!
//! Biased (tunable shell stand-in): `U_b(u) = U(u) + delta * s(u / 2H)` with
//! the quintic smooth step `s(x) = x^3 (10 - 15 x + 6 x^2)` on `[0, 1]`
//! (0 below, 1 above). `s'` and `s''` vanish at both ends, so the stable
//! states stay exactly at `0` and `2H`, `U''` there is unchanged and the
//! force stays C1 everywhere. `delta = -release` for
//! [`Polarity::Forward`] (the `0 -> 2H` transition releases `release`),
//! `delta = +release` for [`Polarity::Backward`].

use crate::LandscapeError;
use serde::{Deserialize, Serialize};

/// `U = k_s/4 u^2 (u/H - 2)^2`, `dV = a u`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quartic {
    /// k_s, N/m
    pub ks: f64,
    /// H, m (half the pole travel)
    pub h: f64,
    /// a = dV/du, m^2
    pub a: f64,
}

impl Quartic {
    /// Checked constructor.
    pub fn new(ks: f64, h: f64, a: f64) -> Result<Self, LandscapeError> {
        positive("ks", ks)?;
        positive("h", h)?;
        positive("a", a)?;
        Ok(Quartic { ks, h, a })
    }

    /// U(u), J.
    #[inline]
    pub fn energy(&self, u: f64) -> f64 {
        let x = u / self.h - 2.0;
        0.25 * self.ks * u * u * x * x
    }

    /// U'(u), N.
    #[inline]
    pub fn force(&self, u: f64) -> f64 {
        let x = u / self.h;
        self.ks * u * (x - 1.0) * (x - 2.0)
    }

    /// U''(u), N/m.
    #[inline]
    pub fn stiffness(&self, u: f64) -> f64 {
        let x = u / self.h;
        self.ks * (3.0 * x * x - 6.0 * x + 2.0)
    }

    /// Energy barrier k_s H^2 / 4.
    pub fn barrier(&self) -> f64 {
        0.25 * self.ks * self.h * self.h
    }
}

/// Which transition of a biased shell releases energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Polarity {
    /// `U(2H) < U(0)`: helps a forward wave (0 -> 2H).
    Forward,
    /// `U(0) < U(2H)`: helps a backward wave (2H -> 0).
    Backward,
}

impl Polarity {
    /// Parse `forward|backward` (also `+`/`-`, `left`/`right` as the side the
    /// helped wave comes from).
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "forward" | "+" | "+1" | "left" => Some(Polarity::Forward),
            "backward" | "-" | "-1" | "right" => Some(Polarity::Backward),
            _ => None,
        }
    }
}

/// Quartic plus a smooth energy step of size `release`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Biased {
    /// the symmetric part
    pub base: Quartic,
    /// energy released by the helped transition, J (>= 0)
    pub release: f64,
    /// which transition releases it
    pub polarity: Polarity,
}

/// Quintic smooth step and its first two derivatives (in x).
#[inline]
fn smooth_step(x: f64) -> (f64, f64, f64) {
    if x <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if x >= 1.0 {
        (1.0, 0.0, 0.0)
    } else {
        let x2 = x * x;
        (
            x2 * x * (10.0 - 15.0 * x + 6.0 * x2),
            30.0 * x2 * (1.0 - x) * (1.0 - x),
            60.0 * x * (1.0 - x) * (1.0 - 2.0 * x),
        )
    }
}

impl Biased {
    /// Checked constructor (`release` finite and >= 0).
    pub fn new(base: Quartic, release: f64, polarity: Polarity) -> Result<Self, LandscapeError> {
        if !release.is_finite() || release < 0.0 {
            return Err(LandscapeError::InvalidParameter {
                name: "release",
                value: release,
                why: "must be a finite energy >= 0 (the polarity sets the direction)",
            });
        }
        // Always bistable: with x = u/2H, U'(x) = x (1-x) g(x)/(2H) where
        // g(x) = 8 k_s H^2 (1 - 2x) - 30 delta x (1 - x) is quadratic with
        // g(0) > 0 > g(1), so it has exactly one root in (0, 1): one barrier,
        // whatever the release (tested).
        let b = Biased {
            base,
            release,
            polarity,
        };
        Ok(b)
    }

    #[inline]
    fn delta(&self) -> f64 {
        match self.polarity {
            Polarity::Forward => -self.release,
            Polarity::Backward => self.release,
        }
    }

    /// U(u), J.
    #[inline]
    pub fn energy(&self, u: f64) -> f64 {
        let (s, _, _) = smooth_step(u / (2.0 * self.base.h));
        self.base.energy(u) + self.delta() * s
    }

    /// U'(u), N.
    #[inline]
    pub fn force(&self, u: f64) -> f64 {
        let inv = 1.0 / (2.0 * self.base.h);
        let (_, ds, _) = smooth_step(u * inv);
        self.base.force(u) + self.delta() * ds * inv
    }

    /// U''(u), N/m.
    #[inline]
    pub fn stiffness(&self, u: f64) -> f64 {
        let inv = 1.0 / (2.0 * self.base.h);
        let (_, _, d2s) = smooth_step(u * inv);
        self.base.stiffness(u) + self.delta() * d2s * inv * inv
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, LandscapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(LandscapeError::InvalidParameter {
            name,
            value,
            why: "must be a finite number > 0",
        })
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    fn fd(f: impl Fn(f64) -> f64, u: f64, h: f64) -> f64 {
        (f(u - 2.0 * h) - 8.0 * f(u - h) + 8.0 * f(u + h) - f(u + 2.0 * h)) / (12.0 * h)
    }

    #[test]
    fn quartic_derivatives_match_finite_differences() {
        let q = Quartic::new(250.0, 0.015, 1.1e-3).unwrap();
        for k in 0..41 {
            let u = -0.01 + 0.05 * k as f64 / 40.0;
            assert_relative_eq!(q.force(u), fd(|u| q.energy(u), u, 1e-6), epsilon = 1e-8);
            assert_relative_eq!(q.stiffness(u), fd(|u| q.force(u), u, 1e-6), epsilon = 1e-6);
        }
        assert_relative_eq!(q.energy(q.h), q.barrier(), max_relative = 1e-14);
        assert_eq!(q.force(0.0), 0.0);
        assert_relative_eq!(q.force(2.0 * q.h), 0.0, epsilon = 1e-12);
        assert_relative_eq!(q.stiffness(0.0), 2.0 * q.ks);
    }

    #[test]
    fn biased_keeps_stable_states_and_releases_energy() {
        let q = Quartic::new(250.0, 0.015, 1.1e-3).unwrap();
        for pol in [Polarity::Forward, Polarity::Backward] {
            let b = Biased::new(q, 0.005, pol).unwrap();
            assert_eq!(b.force(0.0), 0.0);
            assert_relative_eq!(b.force(2.0 * q.h), 0.0, epsilon = 1e-12);
            assert_relative_eq!(b.stiffness(0.0), 2.0 * q.ks, max_relative = 1e-12);
            let release = b.energy(0.0) - b.energy(2.0 * q.h);
            match pol {
                Polarity::Forward => assert_relative_eq!(release, 0.005, max_relative = 1e-12),
                Polarity::Backward => assert_relative_eq!(release, -0.005, max_relative = 1e-12),
            }
            for k in 0..61 {
                let u = -0.005 + 0.04 * k as f64 / 60.0;
                assert_relative_eq!(b.force(u), fd(|u| b.energy(u), u, 1e-6), epsilon = 1e-8);
                assert_relative_eq!(b.stiffness(u), fd(|u| b.force(u), u, 1e-6), epsilon = 1e-5);
            }
        }
    }

    #[test]
    fn any_release_keeps_one_barrier_and_bad_ones_are_refused() {
        let q = Quartic::new(250.0, 0.015, 1.1e-3).unwrap();
        for factor in [0.1, 1.0, 10.0, 1000.0] {
            let b = Biased::new(q, factor * q.barrier(), Polarity::Forward).unwrap();
            let n = 20_000;
            let changes = (1..n)
                .filter(|&i| {
                    let u0 = 2.0 * q.h * i as f64 / n as f64;
                    let u1 = 2.0 * q.h * (i + 1) as f64 / n as f64;
                    i + 1 < n && b.force(u0).signum() != b.force(u1).signum()
                })
                .count();
            assert_eq!(changes, 1, "release {factor} x barrier");
            assert!(b.stiffness(0.0) > 0.0 && b.stiffness(2.0 * q.h) > 0.0);
        }
        assert!(Biased::new(q, -1.0, Polarity::Forward).is_err());
        assert!(Biased::new(q, f64::NAN, Polarity::Forward).is_err());
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = Quartic::new(-1.0, 0.015, 1e-3).unwrap_err();
        assert!(e.to_string().contains("'ks'"), "{e}");
        assert!(Quartic::new(1.0, f64::NAN, 1e-3).is_err());
        assert!(Quartic::new(1.0, 0.01, 0.0).is_err());
    }
}
