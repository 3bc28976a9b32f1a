//! The single-shell meridian, spec section 1.1.
//!
//! Inner (cavity-side) curve, `rho = r / R`:
//!
//! `h(r) = H (1 + 2 rho^3 - 3 rho^2)` for `0 <= r <= R`, `h = 0` for `R <= r <= R + S`,
//!
//! with `h' = 6 H (rho^2 - rho) / R`, `h'' = 6 H (2 rho - 1) / R^2`. The solid is
//! the band between the inner curve and its offset by `T` along the unit
//! normal on the convex (+z) side, `n = (-h', 1) / sqrt(1 + h'^2)`; on the rim
//! it is `0 <= z <= T`. The offset is a valid solid while `T` is below the
//! smallest radius of curvature on the concave side, `R^2 / (6 H)` at the foot
//! `r = R` (where `h''` is largest and `h' = 0`).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::InnerCurve;

/// Invalid profile parameters, naming the parameter.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ShellProfileError {
    /// A parameter is NaN or infinite.
    #[error("shell profile: {name} = {value} is not finite")]
    NotFinite {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter is out of range.
    #[error("shell profile: {name} = {value} must be {requirement}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The offset band self-intersects at the foot.
    #[error(
        "shell profile: thickness T = {thickness} must be below the radius of curvature \
         R^2/(6H) = {limit} of the inner curve at the foot r = R (the offset band self-intersects)"
    )]
    SelfIntersecting {
        /// The thickness `T`.
        thickness: f64,
        /// `R^2 / (6 H)`.
        limit: f64,
    },
}

/// Dome radius `R`, height `H`, thickness `T`, rim width `S` (one length unit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShellProfile {
    /// Dome base radius `R`.
    pub radius: f64,
    /// Dome height `H` (inner pole height).
    pub height: f64,
    /// Wall thickness `T`.
    pub thickness: f64,
    /// Rim width `S`.
    pub rim: f64,
}

impl ShellProfile {
    /// The fabricated shell of spec 1.1, in metres: R = 25.4 mm, H = 15 mm,
    /// T = 2 mm, S = 20 mm.
    pub fn fabricated() -> Self {
        Self {
            radius: 25.4e-3,
            height: 15e-3,
            thickness: 2e-3,
            rim: 20e-3,
        }
    }

    /// Checks the parameters: all finite, `R > 0`, `H > 0`, `T > 0`, `S >= 0`,
    /// `T < R^2 / (6 H)`.
    pub fn validate(&self) -> Result<(), ShellProfileError> {
        self.validate_lengths()?;
        let limit = self.foot_curvature_radius();
        if self.thickness >= limit {
            return Err(ShellProfileError::SelfIntersecting {
                thickness: self.thickness,
                limit,
            });
        }
        Ok(())
    }

    /// Checks the lengths alone (all finite, `R > 0`, `H > 0`, `T > 0`,
    /// `S >= 0`), not the cubic's self-intersection limit: for a dome of
    /// another shape ([`super::MeridianTable::check_thickness`]).
    pub fn validate_lengths(&self) -> Result<(), ShellProfileError> {
        for (name, value) in [
            ("R", self.radius),
            ("H", self.height),
            ("T", self.thickness),
            ("S", self.rim),
        ] {
            if !value.is_finite() {
                return Err(ShellProfileError::NotFinite { name, value });
            }
        }
        for (name, value, ok, requirement) in [
            ("R", self.radius, self.radius > 0.0, "positive"),
            ("H", self.height, self.height > 0.0, "positive"),
            ("T", self.thickness, self.thickness > 0.0, "positive"),
            ("S", self.rim, self.rim >= 0.0, "non-negative"),
        ] {
            if !ok {
                return Err(ShellProfileError::OutOfRange {
                    name,
                    value,
                    requirement,
                });
            }
        }
        Ok(())
    }

    /// Validated constructor.
    pub fn new(
        radius: f64,
        height: f64,
        thickness: f64,
        rim: f64,
    ) -> Result<Self, ShellProfileError> {
        let p = Self {
            radius,
            height,
            thickness,
            rim,
        };
        p.validate()?;
        Ok(p)
    }

    /// `R^2 / (6 H)`, the radius of curvature of `h` at the foot `r = R`.
    pub fn foot_curvature_radius(&self) -> f64 {
        self.radius * self.radius / (6.0 * self.height)
    }

    /// Inner height `h(r)` (0 on the rim and beyond).
    pub fn inner_height(&self, r: f64) -> f64 {
        if r >= self.radius {
            return 0.0;
        }
        let x = r / self.radius;
        self.height * (1.0 + 2.0 * x * x * x - 3.0 * x * x)
    }

    /// Slope `h'(r)`.
    pub fn inner_slope(&self, r: f64) -> f64 {
        if r >= self.radius {
            return 0.0;
        }
        let x = r / self.radius;
        6.0 * self.height * (x * x - x) / self.radius
    }

    /// Point `(r, h(r))` of the inner curve.
    pub fn inner_point(&self, r: f64) -> [f64; 2] {
        [r, self.inner_height(r)]
    }

    /// Unit normal `(-h', 1) / sqrt(1 + h'^2)` on the convex (+z) side.
    pub fn normal(&self, r: f64) -> [f64; 2] {
        let d = self.inner_slope(r);
        let s = (1.0 + d * d).sqrt();
        [-d / s, 1.0 / s]
    }

    /// Point at fraction `t in [0, 1]` of the thickness above the inner
    /// point of abscissa `r`: `(r, h(r)) + t T n(r)` (`t = 1`: outer curve).
    pub fn band_point(&self, r: f64, t: f64) -> [f64; 2] {
        let [x, z] = self.inner_point(r);
        let n = self.normal(r);
        [x + t * self.thickness * n[0], z + t * self.thickness * n[1]]
    }

    /// Point of the outer curve above the inner point of abscissa `r`.
    pub fn outer_point(&self, r: f64) -> [f64; 2] {
        self.band_point(r, 1.0)
    }

    /// Arc length of the inner curve from the pole to the point of abscissa `r`,
    /// `s(r) = int_0^r sqrt(1 + h'^2) dr` (composite Gauss, exact to round-off
    /// for smooth integrands at this panel count).
    pub fn inner_arc_length(&self, r: f64) -> f64 {
        InnerCurve::arc_length(self, r)
    }

    /// Total inner arc length from the pole to the rim edge.
    pub fn total_arc_length(&self) -> f64 {
        self.inner_arc_length(self.radius + self.rim)
    }

    /// Abscissa `r` of the inner point at arc length `s` from the pole
    /// (bisection then Newton on [`Self::inner_arc_length`]).
    pub fn abscissa_at_arc_length(&self, s: f64) -> f64 {
        InnerCurve::abscissa_at_arc_length(self, s)
    }

    /// Undeformed cavity volume `int_0^R 2 pi r h(r) dr = 0.3 pi H R^2`.
    pub fn cavity_volume(&self) -> f64 {
        0.3 * PI * self.height * self.radius * self.radius
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    fn shell() -> ShellProfile {
        ShellProfile::new(25.4, 15.0, 2.0, 20.0).unwrap()
    }

    #[test]
    fn inner_curve_end_conditions() {
        let p = shell();
        assert!((p.inner_height(0.0) - 15.0).abs() < 1e-14);
        assert!(p.inner_height(25.4).abs() < 1e-14);
        assert!(p.inner_slope(0.0).abs() < 1e-14 && p.inner_slope(25.4).abs() < 1e-14);
        assert_eq!(p.outer_point(0.0), [0.0, 17.0]);
        assert!((p.outer_point(25.4)[1] - 2.0).abs() < 1e-14);
        assert_eq!(p.outer_point(30.0), [30.0, 2.0]);
    }

    #[test]
    fn slope_matches_finite_differences_and_normal_is_unit() {
        let p = shell();
        for &r in &[1.0, 7.0, 12.7, 20.0, 25.0] {
            let fd = (p.inner_height(r + 1e-6) - p.inner_height(r - 1e-6)) / 2e-6;
            assert!((fd - p.inner_slope(r)).abs() < 1e-7);
            let n = p.normal(r);
            assert!((n[0] * n[0] + n[1] * n[1] - 1.0).abs() < 1e-14);
            assert!((n[0] + n[1] * p.inner_slope(r)).abs() < 1e-14, "normal");
            let o = p.outer_point(r);
            let i = p.inner_point(r);
            assert!(((o[0] - i[0]).hypot(o[1] - i[1]) - 2.0).abs() < 1e-13);
        }
    }

    #[test]
    fn foot_curvature_radius_is_the_smallest_concave_radius() {
        let p = shell();
        let (rr, hh) = (p.radius, p.height);
        let mut min_radius = f64::INFINITY;
        for k in 1..=2000 {
            let r = rr * k as f64 / 2000.0;
            let d = p.inner_slope(r);
            let curv = 6.0 * hh * (2.0 * r / rr - 1.0) / (rr * rr);
            if curv > 0.0 {
                min_radius = min_radius.min((1.0 + d * d).powf(1.5) / curv);
            }
        }
        let limit = p.foot_curvature_radius();
        assert!(min_radius >= limit * (1.0 - 1e-9));
        assert!(min_radius < limit * 1.001);
    }

    #[test]
    fn arc_length_matches_chord_sum_and_inverts() {
        let p = shell();
        let n = 200_000;
        let mut chord = 0.0;
        for k in 0..n {
            let (a, b) = (
                p.inner_point(25.4 * k as f64 / n as f64),
                p.inner_point(25.4 * (k + 1) as f64 / n as f64),
            );
            chord += (b[0] - a[0]).hypot(b[1] - a[1]);
        }
        assert!((p.inner_arc_length(25.4) - chord).abs() < 1e-7);
        assert!((p.total_arc_length() - chord - 20.0).abs() < 1e-7);
        for &r in &[0.0, 3.0, 12.0, 25.4, 31.0] {
            let s = p.inner_arc_length(r);
            assert!((p.abscissa_at_arc_length(s) - r).abs() < 1e-10, "r = {r}");
        }
    }

    #[test]
    fn invalid_input_names_the_parameter() {
        let msg = |e: ShellProfileError| e.to_string();
        let e = ShellProfile::new(25.4, 15.0, 7.2, 20.0).unwrap_err();
        assert!(matches!(e, ShellProfileError::SelfIntersecting { .. }));
        assert!(msg(e).contains("T = 7.2"));
        assert!(ShellProfile::new(25.4, 15.0, 7.1, 20.0).is_ok());
        assert!(msg(ShellProfile::new(25.4, 15.0, 0.0, 20.0).unwrap_err()).contains("T = 0"));
        assert!(msg(ShellProfile::new(25.4, -1.0, 2.0, 20.0).unwrap_err()).contains("H = -1"));
        assert!(msg(ShellProfile::new(25.4, 15.0, 2.0, -1.0).unwrap_err()).contains("S = -1"));
        assert!(msg(ShellProfile::new(f64::NAN, 15.0, 2.0, 1.0).unwrap_err()).contains("R = NaN"));
        assert!(msg(ShellProfile::new(0.0, 15.0, 2.0, 1.0).unwrap_err()).contains("R = 0"));
        // the spec's thick, tall example self-intersects
        assert!(ShellProfile::new(25.4, 0.78 * 25.4, 0.24 * 25.4, 20.0).is_err());
    }
}
