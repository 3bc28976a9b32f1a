//! Inner curves of single shells: the cubic dome of spec 1.1
//! ([`ShellProfile`]) or a dome given by the user as points of its inner
//! (cavity-side) meridian ([`MeridianTable`]), both behind [`InnerCurve`].
//!
//! A user's meridian is a graph `z = h(r)` on `0 <= r <= R`, given at
//! points `r_0 = 0 < r_1 < ... < r_n = R`. It is interpolated by the cubic
//! spline with zero slope at both ends (`h'(0) = 0`: the pole lies on the
//! axis without a cone point; `h'(R) = 0`: the dome meets the flat rim
//! tangentially, as the cubic does), shifted so that the foot is at
//! `z = 0`. Its pole height `H = h(0)` and foot radius `R` replace the
//! profile's. The band of thickness `T` along the normal on the +z side is
//! a valid solid while `T` stays below the smallest radius of curvature on
//! the concave side, `min (1 + h'^2)^{3/2} / h''` over `h'' > 0` (the same
//! rule as the cubic's `R^2 / (6 H)`), checked on a fine sampling.

use crate::element::quadrature::gauss3;

use super::ShellProfile;

/// Composite 3-point Gauss panels of [`InnerCurve::arc_length`].
const ARC_PANELS: usize = 64;

/// Samples per spline interval of the curvature check.
const CURVATURE_SAMPLES: usize = 40;

/// The inner curve of a dome, `z = h(r)` on `[0, R]`, flat (`h = 0`)
/// beyond.
pub trait InnerCurve {
    /// Foot radius `R`.
    fn foot_radius(&self) -> f64;
    /// `h(r)` (0 for `r >= R`).
    fn height(&self, r: f64) -> f64;
    /// `h'(r)` (0 for `r >= R`).
    fn slope(&self, r: f64) -> f64;

    /// Unit normal `(-h', 1) / sqrt(1 + h'^2)` on the +z side.
    fn normal(&self, r: f64) -> [f64; 2] {
        let d = self.slope(r);
        let s = (1.0 + d * d).sqrt();
        [-d / s, 1.0 / s]
    }

    /// Point at fraction `t` of the thickness `thickness` above the inner
    /// point of abscissa `r`: `(r, h(r)) + t T n(r)`.
    fn band_point(&self, r: f64, t: f64, thickness: f64) -> [f64; 2] {
        let n = self.normal(r);
        [
            r + t * thickness * n[0],
            self.height(r) + t * thickness * n[1],
        ]
    }

    /// Arc length from the pole to the inner point of abscissa `r`
    /// (composite Gauss over the dome, straight beyond `R`).
    fn arc_length(&self, r: f64) -> f64 {
        let big_r = self.foot_radius();
        let rd = r.min(big_r).max(0.0);
        let mut s = 0.0;
        let w = rd / ARC_PANELS as f64;
        for k in 0..ARC_PANELS {
            let a = k as f64 * w;
            for (x, g) in gauss3() {
                let d = self.slope(a + 0.5 * w * (x + 1.0));
                s += 0.5 * w * g * (1.0 + d * d).sqrt();
            }
        }
        s + (r - big_r).max(0.0)
    }

    /// Abscissa of the inner point at arc length `s` from the pole
    /// (Newton on [`Self::arc_length`], kept in `[0, R]`).
    fn abscissa_at_arc_length(&self, s: f64) -> f64 {
        let big_r = self.foot_radius();
        let dome = self.arc_length(big_r);
        if s >= dome {
            return big_r + (s - dome);
        }
        if s <= 0.0 {
            return 0.0;
        }
        let mut r = s / dome * big_r;
        for _ in 0..50 {
            let d = self.slope(r);
            let step = (self.arc_length(r) - s) / (1.0 + d * d).sqrt();
            r = (r - step).clamp(0.0, big_r);
            if step.abs() <= 1e-15 * big_r {
                break;
            }
        }
        r
    }
}

impl InnerCurve for ShellProfile {
    fn foot_radius(&self) -> f64 {
        self.radius
    }
    fn height(&self, r: f64) -> f64 {
        self.inner_height(r)
    }
    fn slope(&self, r: f64) -> f64 {
        self.inner_slope(r)
    }
}

/// The cosine dome `h = H (1 + cos(pi r / R)) / 2` (zero slope at pole
/// and foot; smallest concave-side radius of curvature `2 R^2 / (pi^2 H)`
/// at the foot): a smooth dome that is not the cubic, the reference of the
/// meridian tests and verification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosineDome {
    /// Foot radius `R`.
    pub radius: f64,
    /// Pole height `H`.
    pub height: f64,
}

impl InnerCurve for CosineDome {
    fn foot_radius(&self) -> f64 {
        self.radius
    }
    fn height(&self, r: f64) -> f64 {
        if r >= self.radius {
            return 0.0;
        }
        0.5 * self.height * (1.0 + (std::f64::consts::PI * r / self.radius).cos())
    }
    fn slope(&self, r: f64) -> f64 {
        if r >= self.radius {
            return 0.0;
        }
        let k = std::f64::consts::PI / self.radius;
        -0.5 * self.height * k * (k * r).sin()
    }
}

/// Why a user's meridian was refused.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MeridianError {
    /// Fewer than 3 points.
    #[error("meridian: {0} points given, at least 3 are needed (pole, one inside, foot)")]
    TooFewPoints(usize),
    /// A coordinate is NaN or infinite.
    #[error("meridian: point {index} ({r}, {z}) is not finite")]
    NotFinite {
        /// 0-based point index.
        index: usize,
        /// `r`.
        r: f64,
        /// `z`.
        z: f64,
    },
    /// The first point is not on the axis.
    #[error("meridian: the first point must be the pole on the axis, r = 0 (got r = {0})")]
    PoleOffAxis(f64),
    /// `r` does not increase.
    #[error(
        "meridian: r must increase strictly from the pole to the foot (point {index}: r = {r} \
         after {previous}); give the dome as a graph z(r)"
    )]
    NotIncreasing {
        /// 0-based point index.
        index: usize,
        /// its `r`.
        r: f64,
        /// the previous `r`.
        previous: f64,
    },
    /// The pole is not above the foot.
    #[error("meridian: the pole must lie above the foot (H = z_pole - z_foot = {0})")]
    NotADome(f64),
    /// The thickness is too large for the curve's curvature.
    #[error(
        "meridian: thickness T = {thickness} must be below the smallest radius of curvature on \
         the concave side, {limit} at r = {at} (the offset band self-intersects)"
    )]
    SelfIntersecting {
        /// The thickness.
        thickness: f64,
        /// The smallest concave-side radius of curvature.
        limit: f64,
        /// Where.
        at: f64,
    },
}

/// A dome's inner meridian given at points, interpolated by the clamped
/// cubic spline (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct MeridianTable {
    r: Vec<f64>,
    z: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl MeridianTable {
    /// The spline through `points` `(r, z)`, pole first; `z` is shifted so
    /// that the foot (last point) is at 0.
    pub fn new(points: &[[f64; 2]]) -> Result<Self, MeridianError> {
        if points.len() < 3 {
            return Err(MeridianError::TooFewPoints(points.len()));
        }
        for (index, p) in points.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(MeridianError::NotFinite {
                    index,
                    r: p[0],
                    z: p[1],
                });
            }
        }
        if points[0][0] != 0.0 {
            return Err(MeridianError::PoleOffAxis(points[0][0]));
        }
        for (index, w) in points.windows(2).enumerate() {
            if w[1][0] <= w[0][0] {
                return Err(MeridianError::NotIncreasing {
                    index: index + 1,
                    r: w[1][0],
                    previous: w[0][0],
                });
            }
        }
        let foot = points[points.len() - 1][1];
        let r: Vec<f64> = points.iter().map(|p| p[0]).collect();
        let z: Vec<f64> = points.iter().map(|p| p[1] - foot).collect();
        if z[0] <= 0.0 {
            return Err(MeridianError::NotADome(z[0]));
        }
        let m = clamped_second_derivatives(&r, &z);
        Ok(Self { r, z, m })
    }

    /// Samples `curve` at `n + 1` points uniform in `r` (a table of a
    /// known dome, for tests and comparisons).
    pub fn sampled(curve: &dyn InnerCurve, n: usize) -> Result<Self, MeridianError> {
        let big_r = curve.foot_radius();
        let pts: Vec<[f64; 2]> = (0..=n)
            .map(|i| {
                let r = big_r * i as f64 / n.max(1) as f64;
                [r, curve.height(r)]
            })
            .collect();
        Self::new(&pts)
    }

    /// Pole height `H`.
    pub fn pole_height(&self) -> f64 {
        self.z[0]
    }

    /// The points (after the shift of the foot to `z = 0`).
    pub fn points(&self) -> Vec<[f64; 2]> {
        self.r.iter().zip(&self.z).map(|(&r, &z)| [r, z]).collect()
    }

    /// `h''(r)` on `[0, R]` (the spline's one-sided value at the foot), 0 beyond.
    pub fn curvature_term(&self, r: f64) -> f64 {
        let n = self.r.len();
        if r == self.r[n - 1] {
            return self.m[n - 1];
        }
        match self.interval(r) {
            None => 0.0,
            Some((k, t, _)) => self.m[k] * (1.0 - t) + self.m[k + 1] * t,
        }
    }

    /// The smallest radius of curvature on the concave side (`h'' > 0`)
    /// and where it is; `None` if the curve is nowhere concave up.
    pub fn smallest_concave_radius(&self) -> Option<(f64, f64)> {
        let mut best: Option<(f64, f64)> = None;
        for k in 0..self.r.len() - 1 {
            for s in 0..=CURVATURE_SAMPLES {
                let r =
                    self.r[k] + (self.r[k + 1] - self.r[k]) * s as f64 / CURVATURE_SAMPLES as f64;
                let c = self.curvature_term(r);
                if c > 0.0 {
                    let d = self.slope(r);
                    let rho = (1.0 + d * d).powf(1.5) / c;
                    if best.is_none_or(|b| rho < b.0) {
                        best = Some((rho, r));
                    }
                }
            }
        }
        best
    }

    /// Refuses a thickness whose band self-intersects (module doc).
    pub fn check_thickness(&self, thickness: f64) -> Result<(), MeridianError> {
        if let Some((limit, at)) = self.smallest_concave_radius() {
            if thickness >= limit {
                return Err(MeridianError::SelfIntersecting {
                    thickness,
                    limit,
                    at,
                });
            }
        }
        Ok(())
    }

    /// `(interval k, t in [0, 1], width)` of `r` inside the dome.
    fn interval(&self, r: f64) -> Option<(usize, f64, f64)> {
        let n = self.r.len();
        if r >= self.r[n - 1] || r < 0.0 {
            return None;
        }
        let k = match self.r.partition_point(|&x| x <= r) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let h = self.r[k + 1] - self.r[k];
        Some((k, (r - self.r[k]) / h, h))
    }
}

impl InnerCurve for MeridianTable {
    fn foot_radius(&self) -> f64 {
        self.r[self.r.len() - 1]
    }

    fn height(&self, r: f64) -> f64 {
        let Some((k, t, h)) = self.interval(r) else {
            return if r < 0.0 { self.z[0] } else { 0.0 };
        };
        let (a, b) = (1.0 - t, t);
        a * self.z[k]
            + b * self.z[k + 1]
            + h * h / 6.0 * ((a * a * a - a) * self.m[k] + (b * b * b - b) * self.m[k + 1])
    }

    fn slope(&self, r: f64) -> f64 {
        let Some((k, t, h)) = self.interval(r) else {
            return 0.0;
        };
        let (a, b) = (1.0 - t, t);
        (self.z[k + 1] - self.z[k]) / h
            + h / 6.0 * ((1.0 - 3.0 * a * a) * self.m[k] + (3.0 * b * b - 1.0) * self.m[k + 1])
    }
}

/// Second derivatives of the cubic spline through `(x, y)` with zero
/// first derivative at both ends (tridiagonal system, Thomas algorithm).
fn clamped_second_derivatives(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    // rows: h_{k-1} m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_k m_{k+1} = rhs_k
    let mut sub = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut sup = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    // end rows from s'(x_0) = 0 and s'(x_n) = 0
    diag[0] = 2.0 * h[0];
    sup[0] = h[0];
    rhs[0] = 6.0 * (y[1] - y[0]) / h[0];
    for k in 1..n - 1 {
        sub[k] = h[k - 1];
        diag[k] = 2.0 * (h[k - 1] + h[k]);
        sup[k] = h[k];
        rhs[k] = 6.0 * ((y[k + 1] - y[k]) / h[k] - (y[k] - y[k - 1]) / h[k - 1]);
    }
    sub[n - 1] = h[n - 2];
    diag[n - 1] = 2.0 * h[n - 2];
    rhs[n - 1] = -6.0 * (y[n - 1] - y[n - 2]) / h[n - 2];
    for k in 1..n {
        let w = sub[k] / diag[k - 1];
        diag[k] -= w * sup[k - 1];
        rhs[k] -= w * rhs[k - 1];
    }
    let mut m = vec![0.0; n];
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for k in (0..n - 1).rev() {
        m[k] = (rhs[k] - sup[k] * m[k + 1]) / diag[k];
    }
    m
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_spline_reproduces_the_cubic_dome_exactly() {
        // h(r) = H (1 + 2 rho^3 - 3 rho^2) has h'(0) = h'(R) = 0: the
        // clamped spline through any of its samples is the cubic itself
        let p = ShellProfile::fabricated();
        let t = MeridianTable::sampled(&p, 7).unwrap();
        for i in 0..=100 {
            let r = p.radius * i as f64 / 100.0;
            assert_relative_eq!(t.height(r), p.inner_height(r), epsilon = 1e-15);
            assert_relative_eq!(t.slope(r), p.inner_slope(r), epsilon = 1e-13);
        }
        assert_relative_eq!(t.pole_height(), p.height, epsilon = 1e-15);
        assert_relative_eq!(t.foot_radius(), p.radius);
        // the concave-side radius of curvature is the cubic's R^2/(6H), at the foot
        let (rho, at) = t.smallest_concave_radius().unwrap();
        assert_relative_eq!(rho, p.foot_curvature_radius(), max_relative = 1e-12);
        assert_relative_eq!(at, p.radius, max_relative = 1e-12);
        assert_relative_eq!(
            t.arc_length(p.radius),
            p.inner_arc_length(p.radius),
            max_relative = 1e-14
        );
    }

    #[test]
    fn a_smooth_dome_converges_at_fourth_order() {
        let cosine = CosineDome {
            radius: 1.0,
            height: 1.0,
        };
        let err = |n: usize| {
            let t = MeridianTable::sampled(&cosine, n).unwrap();
            (0..=997)
                .map(|i| {
                    let r = i as f64 / 997.0;
                    (t.height(r) - cosine.height(r)).abs()
                })
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (err(10), err(20));
        let rate = (e1 / e2).log2();
        assert!(e2 < 1e-5, "error {e2}");
        assert!((rate - 4.0).abs() < 0.3, "observed rate {rate}");
        // the slope is continuous across knots and matches finite differences
        let t = MeridianTable::sampled(&cosine, 10).unwrap();
        for r in [0.05, 0.1, 0.33, 0.7, 0.95] {
            let d = 1e-7;
            let fd = (t.height(r + d) - t.height(r - d)) / (2.0 * d);
            assert_relative_eq!(t.slope(r), fd, epsilon = 1e-7);
        }
    }

    #[test]
    fn bad_meridians_are_refused_with_the_reason() {
        let e = MeridianTable::new(&[[0.0, 1.0], [1.0, 0.0]]).unwrap_err();
        assert_eq!(e, MeridianError::TooFewPoints(2));
        let e = MeridianTable::new(&[[0.1, 1.0], [0.5, 0.5], [1.0, 0.0]]).unwrap_err();
        assert!(matches!(e, MeridianError::PoleOffAxis(_)), "{e}");
        let e = MeridianTable::new(&[[0.0, 1.0], [0.5, 0.5], [0.5, 0.2], [1.0, 0.0]]).unwrap_err();
        assert!(e.to_string().contains("increase strictly"), "{e}");
        let e = MeridianTable::new(&[[0.0, 0.0], [0.5, 0.5], [1.0, 0.0]]).unwrap_err();
        assert!(matches!(e, MeridianError::NotADome(_)), "{e}");
        let e = MeridianTable::new(&[[0.0, f64::NAN], [0.5, 0.5], [1.0, 0.0]]).unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
        let p = ShellProfile::fabricated();
        let t = MeridianTable::sampled(&p, 8).unwrap();
        assert!(t.check_thickness(p.thickness).is_ok());
        let e = t
            .check_thickness(p.foot_curvature_radius() * 1.01)
            .unwrap_err();
        assert!(e.to_string().contains("self-intersects"), "{e}");
    }
}
