//! Fitted constants of the continuum model: the air-spring stiffness `k`
//! and the shell stiffness `k_s` (spec sections 3.3, 4 and 5).
//!
//! # The nonlinear interaction force (spec section 4)
//! The tube between shells `i` and `i+1` holds, at relative pole positions
//! `u_i`, `u_{i+1}`, the volume
//!
//! ```text
//! V = V0 + dV(u_{i+1}) - dV(u_i)                          [m^3]
//! ```
//!
//! (a shell moving toward `+x` sweeps volume out of the tube on its right).
//! Isothermal ideal gas (Boyle), gauge pressure
//!
//! ```text
//! dp = p_atm (V0 / V - 1)                                 [Pa]
//! ```
//!
//! The tube lies to the right of shell `i`, so it pushes shell `i` toward
//! `-x` when compressed: the force on shell `i` from this tube is
//!
//! ```text
//! F_i = -c(u_i) dp                                        [N]
//! ```
//!
//! with the force factor `c = A = pi R^2` ([`Coupling::Paper`], the published
//! model) or `c = dV'(u_i)` ([`Coupling::Work`], the work-conjugate coupling).
//! We call `-F_i` the *restoring force*: it is positive when `delta = u_i -
//! u_{i+1} > 0` (shell `i` ahead of its right neighbour compresses the tube,
//! which pushes it back). For a linear swept volume `dV = a u` it depends on
//! `delta` only:
//!
//! ```text
//! -F(delta) = c p_atm a delta / (V0 - a delta)
//!           = k_lin delta / (1 - a delta / V0),   k_lin = c a p_atm / V0   [N/m]
//! ```
//!
//! For [`Coupling::Paper`] and `V0 = A L_t`, `k_lin = a p_atm / L_t`.
//! The gas stiffens under compression and softens under expansion.
//!
//! ## Sampling a general landscape
//! With a nonlinear `dV(u)` (tables) the force depends on the pair, not only
//! on `delta`. For each `delta` we place the pair symmetrically about a mean
//! position, `u_i = u_bar + delta/2`, `u_{i+1} = u_bar - delta/2`, and
//! average `-F_i` over `u_bar` uniformly in `[u_a + |delta|/2, u_b -
//! |delta|/2]`: every pair with both shells between the stable states,
//! which is where the shells of a kink are. That requires `|delta| <= 2H`.
//! The averages and the fit use composite Simpson weights, so they
//! approximate the continuous least-squares problem (independent of the
//! grid to `O(h^4)`).
//!
//! # The least-squares `k`
//! Slope through the origin of the restoring force against `delta`,
//! minimising `integral (-F(delta) - k delta)^2 d delta` over `[-d, d]`:
//!
//! ```text
//! k = integral -F(delta) delta d delta / integral delta^2 d delta      [N/m]
//! ```
//!
//! For the linear `dV` this is, with `r0 = a d / V0`,
//! `k = k_lin 3 (atanh r0 - r0) / r0^3 = k_lin (1 + 3 r0^2/5 + 3 r0^4/7 + ...)`
//! (the odd part of `1/(1 - r)` cancels on the symmetric range).
//!
//! [`FitRange::default`] (`d = H`, symmetric): across a tanh kink of width
//! `w` shells the steepest neighbour difference is `max |du/dx~| = H/w`, so
//! `+-H` covers every kink at least one shell wide. But a kink front only
//! ever compresses its tubes (`delta >= 0` in either direction of travel),
//! and wide kinks (`w ~ 5`) only reach `delta <~ H/w`. [`fit_k_kink`] fits
//! exactly that range, `[0, 2H tanh(1/(2 w0))]`, self-consistently; it is
//! what [`crate::summary`] uses unless a range is given. Measured against
//! the array (N = 500, stand-in landscape): kink widths agree to 0.4 %
//! near `E_min` with it and to 1.5 % with `+-H`; speeds at
//! `E_in/E_min ~ 1.17` to 2 % instead of 3.4 %.
//!
//! # The quartic `k_s`
//! Linear least squares in `(k_s, C)` of
//!
//! ```text
//! U(u) ~ k_s phi(u) + C,   phi(u) = (u - u_a)^2 ((u - u_a)/H - 2)^2 / 4   [J]
//! ```
//!
//! over `[u_a, u_b]` (Simpson-weighted). The quartic has minima at `u_a`,
//! `u_a + 2H`, barrier `k_s H^2 / 4` at `u_a + H` and curvature `2 k_s` at
//! the minima; [`KsFit`] also reports the `k_s` implied by the barrier and by
//! the curvature for comparison.

use crate::error::positive;
use crate::numerics::simpson;
use crate::TheoryError;
use landscape::Landscape;
use serde::{Deserialize, Serialize};

/// Standard atmospheric pressure, Pa.
pub const P_ATM: f64 = 101_325.0;

/// Force factor of the tube coupling (spec section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// `F = A dp`, `A = pi R^2`: the published model (default).
    #[default]
    Paper,
    /// `F = dV'(u) dp`: work-conjugate, derivable from the gas energy.
    Work,
}

/// The air in one tube segment between two shells.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirSpring {
    /// tube cross-section `A = pi R^2`, m^2
    pub area: f64,
    /// tube volume at rest `V0 = A L_t`, m^3
    pub v0: f64,
    /// ambient (absolute) pressure, Pa
    pub p_atm: f64,
    /// force factor: `A` (paper) or `dV'(u)` (work)
    pub coupling: Coupling,
}

impl AirSpring {
    /// A circular tube of inner radius `radius` (m) and segment length
    /// `length` (m) at `p_atm` (Pa): `A = pi R^2`, `V0 = A L_t`.
    pub fn tube(
        radius: f64,
        length: f64,
        p_atm: f64,
        coupling: Coupling,
    ) -> Result<Self, TheoryError> {
        let radius = positive("radius", radius)?;
        let length = positive("length", length)?;
        let area = std::f64::consts::PI * radius * radius;
        let air = AirSpring {
            area,
            v0: area * length,
            p_atm,
            coupling,
        };
        air.validate()?;
        Ok(air)
    }

    /// Check that every field is finite and positive.
    pub fn validate(&self) -> Result<(), TheoryError> {
        positive("area", self.area)?;
        positive("v0", self.v0)?;
        positive("p_atm", self.p_atm)?;
        Ok(())
    }

    /// Gauge pressure `dp = p_atm (V0/V - 1)` (Pa) of the tube between shells
    /// at `u_left` and `u_right`, with `V = V0 + dV(u_right) - dV(u_left)`.
    pub fn gauge_pressure(
        &self,
        landscape: &Landscape,
        u_left: f64,
        u_right: f64,
    ) -> Result<f64, TheoryError> {
        let v = self.v0 + landscape.swept_volume(u_right) - landscape.swept_volume(u_left);
        if v.is_nan() || v <= 0.0 {
            return Err(TheoryError::TubeCollapsed {
                delta: u_left - u_right,
                volume: v,
            });
        }
        Ok(gas::gauge_pressure(self.p_atm, self.v0, v))
    }

    /// Force factor `c` (m^2) on a shell at `u`: `A` or `dV'(u)`.
    pub fn force_factor(&self, landscape: &Landscape, u: f64) -> f64 {
        match self.coupling {
            Coupling::Paper => self.area,
            Coupling::Work => landscape.swept_volume_slope(u),
        }
    }

    /// Restoring force `-F_i = c(u_i) dp` (N) on shell `i` at `u_left` from
    /// the tube to its right, whose other end is shell `i+1` at `u_right`.
    /// Positive when `u_left > u_right` (tube compressed, shell `i` pushed
    /// toward `-x`).
    pub fn restoring_force(
        &self,
        landscape: &Landscape,
        u_left: f64,
        u_right: f64,
    ) -> Result<f64, TheoryError> {
        Ok(self.force_factor(landscape, u_left)
            * self.gauge_pressure(landscape, u_left, u_right)?)
    }

    /// Linearised stiffness at `u`: `k_lin = c(u) dV'(u) p_atm / V0` (N/m).
    pub fn linear_stiffness(&self, landscape: &Landscape, u: f64) -> f64 {
        self.force_factor(landscape, u) * landscape.swept_volume_slope(u) * self.p_atm / self.v0
    }
}

/// Range and resolution of the `k` fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FitRange {
    /// half-width `d` of the fitted range `delta in [-d, d]`, m; `None`
    /// means `H` (half the travel, see the module docs)
    pub delta_max: Option<f64>,
    /// number of `delta` samples (odd; Simpson)
    pub n_delta: usize,
    /// number of mean positions `u_bar` averaged per `delta` (odd; Simpson)
    pub n_mean: usize,
    /// fit over `[0, d]` only: the compression side, the only one a kink
    /// front meets (ahead of it `u_i > u_{i+1}` in either direction)
    #[serde(default)]
    pub one_sided: bool,
}

impl Default for FitRange {
    fn default() -> Self {
        FitRange {
            delta_max: None,
            n_delta: 201,
            n_mean: 41,
            one_sided: false,
        }
    }
}

impl FitRange {
    /// The default resolution over `[-delta_max, delta_max]` (m).
    pub fn with_delta_max(delta_max: f64) -> Self {
        FitRange {
            delta_max: Some(delta_max),
            ..Default::default()
        }
    }
}

/// One sample of the interaction force.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceSample {
    /// `delta = u_i - u_{i+1}`, m
    pub delta: f64,
    /// restoring force `-F_i`, averaged over the mean position, N
    pub force: f64,
    /// least value over the mean positions, N
    pub force_min: f64,
    /// greatest value over the mean positions, N
    pub force_max: f64,
    /// the fitted line `k delta`, N
    pub linear: f64,
}

/// Result of [`fit_k`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KFit {
    /// least-squares air-spring stiffness, N/m
    pub k: f64,
    /// linearised `c a p_atm / V0` at the stable state `u_a`, N/m
    pub k_lin: f64,
    /// RMS relative residual `sqrt(int (-F - k delta)^2 / int F^2)`
    pub rms_relative: f64,
    /// the half-width used, m
    pub delta_max: f64,
    /// coupling used
    pub coupling: Coupling,
    /// samples for plotting
    pub samples: Vec<ForceSample>,
}

/// Least-squares slope `k` (N/m) of the restoring force against the
/// relative displacement `delta = u_i - u_{i+1}` over `[-d, d]`; see the
/// module docs for the formula, the sampling and the default range.
pub fn fit_k(landscape: &Landscape, air: &AirSpring, range: FitRange) -> Result<KFit, TheoryError> {
    air.validate()?;
    let (ua, ub) = landscape.stable_states();
    let h = landscape.half_travel();
    positive("H", h)?;
    let d = match range.delta_max {
        Some(d) => positive("delta_max", d)?,
        None => h,
    };
    if d > 2.0 * h * (1.0 + 1e-12) {
        return Err(TheoryError::FitRangeTooLarge {
            delta_max: d,
            limit: 2.0 * h,
        });
    }
    let d = d.min(2.0 * h);
    let (deltas, wd) = if range.one_sided {
        simpson(0.0, d, range.n_delta)
    } else {
        simpson(-d, d, range.n_delta)
    };
    let mut samples = Vec::with_capacity(deltas.len());
    let (mut num, mut den) = (0.0, 0.0);
    for (&delta, &w) in deltas.iter().zip(&wd) {
        let half = 0.5 * delta.abs();
        let (lo, hi) = (ua + half, (ub - half).max(ua + half));
        let (bars, wb) = simpson(lo, hi, range.n_mean);
        let (mut sum, mut wsum) = (0.0, 0.0);
        let (mut fmin, mut fmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for (&bar, &wbar) in bars.iter().zip(&wb) {
            let f = air.restoring_force(landscape, bar + 0.5 * delta, bar - 0.5 * delta)?;
            sum += wbar * f;
            wsum += wbar;
            fmin = fmin.min(f);
            fmax = fmax.max(f);
        }
        // degenerate interval (|delta| = 2H): all points coincide
        let f = if wsum > 0.0 {
            sum / wsum
        } else {
            air.restoring_force(landscape, lo + 0.5 * delta, lo - 0.5 * delta)?
        };
        num += w * f * delta;
        den += w * delta * delta;
        samples.push(ForceSample {
            delta,
            force: f,
            force_min: fmin.min(f),
            force_max: fmax.max(f),
            linear: 0.0,
        });
    }
    let k = num / den;
    if !(k.is_finite() && k > 0.0) {
        return Err(TheoryError::BadFit {
            what: "k",
            value: k,
            why: "the air spring must be restoring (k > 0)",
        });
    }
    let (mut r2, mut f2) = (0.0, 0.0);
    for (s, &w) in samples.iter_mut().zip(&wd) {
        s.linear = k * s.delta;
        r2 += w * (s.force - s.linear).powi(2);
        f2 += w * s.force * s.force;
    }
    Ok(KFit {
        k,
        k_lin: air.linear_stiffness(landscape, ua),
        rms_relative: (r2 / f2).sqrt(),
        delta_max: d,
        coupling: air.coupling,
        samples,
    })
}

/// `k` fitted over the range a kink front actually meets: the compression
/// side `delta in [0, d]` with `d = 2 H tanh(1/(2 w0))`, the largest
/// neighbour difference of the standing tanh kink of width
/// `w0 = sqrt(2 k / k_s)` (spec section 5), iterated to a fixed point in
/// `k` from `k_lin`. `ks` is the quartic stiffness of the landscape.
pub fn fit_k_kink(landscape: &Landscape, air: &AirSpring, ks: f64) -> Result<KFit, TheoryError> {
    let ks = positive("ks", ks)?;
    let (ua, _) = landscape.stable_states();
    let h = landscape.half_travel();
    let mut k = air.linear_stiffness(landscape, ua);
    let mut last = None;
    for _ in 0..50 {
        let w0 = (2.0 * k / ks).sqrt();
        let d = 2.0 * h * (0.5 / w0).tanh();
        let fit = fit_k(
            landscape,
            air,
            FitRange {
                delta_max: Some(d),
                one_sided: true,
                ..FitRange::default()
            },
        )?;
        let done = (fit.k - k).abs() <= 1e-12 * k;
        k = fit.k;
        last = Some(fit);
        if done {
            break;
        }
    }
    last.ok_or_else(|| TheoryError::NoConvergence {
        what: "kink-consistent k fit",
        why: "no iteration ran".into(),
    })
}

/// One sample of the quartic fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnergySample {
    /// pole displacement, m
    pub u: f64,
    /// landscape energy `U(u)`, J
    pub energy: f64,
    /// fitted quartic `k_s phi(u) + C`, J
    pub quartic: f64,
}

/// Result of [`fit_ks`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KsFit {
    /// least-squares `k_s`, N/m
    pub ks: f64,
    /// fitted constant `C`, J
    pub offset: f64,
    /// `H` used, m
    pub h: f64,
    /// RMS residual over `[u_a, u_b]` divided by the barrier `U(barrier) - U(u_a)`
    pub rms_relative: f64,
    /// `4 U_b / H^2`: the `k_s` whose quartic has the landscape's barrier, N/m
    pub ks_from_barrier: f64,
    /// `(U''(u_a) + U''(u_b)) / 4`: the `k_s` whose quartic has the
    /// landscape's mean curvature at the minima, N/m
    pub ks_from_curvature: f64,
    /// samples for plotting
    pub samples: Vec<EnergySample>,
}

/// Number of samples of the quartic fit.
pub const KS_FIT_POINTS: usize = 401;

/// Least-squares quartic `U ~ k_s/4 (u-u_a)^2 ((u-u_a)/H - 2)^2 + C` over
/// `[u_a, u_b]`, linear in `(k_s, C)` (see the module docs).
pub fn fit_ks(landscape: &Landscape) -> Result<KsFit, TheoryError> {
    let (ua, ub) = landscape.stable_states();
    let h = positive("H", landscape.half_travel())?;
    let phi = |u: f64| {
        let x = u - ua;
        let y = x / h - 2.0;
        0.25 * x * x * y * y
    };
    let (us, ws) = simpson(ua, ub, KS_FIT_POINTS);
    // normal equations of min sum w (ks phi + C - U)^2
    let (mut spp, mut sp, mut s1, mut spu, mut su) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&u, &w) in us.iter().zip(&ws) {
        let (p, e) = (phi(u), landscape.energy(u));
        spp += w * p * p;
        sp += w * p;
        s1 += w;
        spu += w * p * e;
        su += w * e;
    }
    let det = spp * s1 - sp * sp;
    let ks = (spu * s1 - sp * su) / det;
    let offset = (spp * su - sp * spu) / det;
    if !(ks.is_finite() && ks > 0.0) {
        return Err(TheoryError::BadFit {
            what: "k_s",
            value: ks,
            why: "the fitted quartic must be bistable (k_s > 0)",
        });
    }
    let barrier = landscape.barrier_energy();
    let mut r2 = 0.0;
    let samples: Vec<EnergySample> = us
        .iter()
        .zip(&ws)
        .map(|(&u, &w)| {
            let energy = landscape.energy(u);
            let quartic = ks * phi(u) + offset;
            r2 += w * (energy - quartic).powi(2);
            EnergySample { u, energy, quartic }
        })
        .collect();
    Ok(KsFit {
        ks,
        offset,
        h,
        rms_relative: (r2 / s1).sqrt() / barrier,
        ks_from_barrier: 4.0 * barrier / (h * h),
        ks_from_curvature: 0.25 * (landscape.stiffness(ua) + landscape.stiffness(ub)),
        samples,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;
    use landscape::Interpolation;

    fn stand_in() -> Landscape {
        Landscape::from_spec(
            "quartic:ks=250,h=0.015,a=1.1e-3",
            None,
            Interpolation::Spline,
        )
        .unwrap()
    }

    fn air(coupling: Coupling) -> AirSpring {
        AirSpring::tube(0.0254, 0.028, P_ATM, coupling).unwrap()
    }

    #[test]
    fn interaction_force_has_the_restoring_sign_and_linear_limit() {
        let l = stand_in();
        let a = air(Coupling::Paper);
        // shell i ahead of i+1 compresses the tube between them
        assert!(a.gauge_pressure(&l, 0.02, 0.01).unwrap() > 0.0);
        let f = a.restoring_force(&l, 0.02, 0.01).unwrap();
        let delta: f64 = 0.01;
        let exact = a.area * P_ATM * 1.1e-3 * delta / (a.v0 - 1.1e-3 * delta);
        assert_relative_eq!(f, exact, max_relative = 1e-12);
        // small delta: the linear stiffness a p_atm / L_t
        let eps = 1e-9;
        let k = a.restoring_force(&l, 0.01 + eps, 0.01).unwrap() / eps;
        assert_relative_eq!(k, 1.1e-3 * P_ATM / 0.028, max_relative = 1e-6);
        assert_relative_eq!(a.linear_stiffness(&l, 0.0), 1.1e-3 * P_ATM / 0.028);
        // a far too large delta collapses the tube
        assert!(matches!(
            a.gauge_pressure(&l, 0.1, 0.0),
            Err(TheoryError::TubeCollapsed { .. })
        ));
    }

    #[test]
    fn fitted_k_matches_the_closed_form_for_a_linear_volume() {
        let l = stand_in();
        for coupling in [Coupling::Paper, Coupling::Work] {
            let a = air(coupling);
            let fit = fit_k(&l, &a, FitRange::default()).unwrap();
            let r0 = 1.1e-3 * 0.015 / a.v0;
            let expect = fit.k_lin * 3.0 * (r0.atanh() - r0) / r0.powi(3);
            assert_relative_eq!(fit.k, expect, max_relative = 1e-8);
            assert_eq!(fit.delta_max, 0.015);
            assert_eq!(fit.samples.len(), 201);
            // the gas stiffens under compression and softens under expansion: the
            // even part of the force is far from a line (~22 % RMS over +-H)
            assert!(
                fit.rms_relative > 0.1 && fit.rms_relative < 0.3,
                "{}",
                fit.rms_relative
            );
            // linear dV: the force does not depend on the mean position
            for s in &fit.samples {
                let spread = s.force_max - s.force_min;
                assert!(spread <= 1e-12 * s.force.abs() + 1e-9, "{s:?}");
            }
        }
        let paper = fit_k(&l, &air(Coupling::Paper), FitRange::default()).unwrap();
        let work = fit_k(&l, &air(Coupling::Work), FitRange::default()).unwrap();
        assert_relative_eq!(
            work.k / paper.k,
            1.1e-3 / air(Coupling::Paper).area,
            max_relative = 1e-12
        );
        // a small range approaches k_lin
        let small = fit_k(&l, &air(Coupling::Paper), FitRange::with_delta_max(1e-5)).unwrap();
        assert_relative_eq!(small.k, small.k_lin, max_relative = 1e-6);
    }

    #[test]
    fn fit_range_is_validated() {
        let l = stand_in();
        let a = air(Coupling::Paper);
        assert!(matches!(
            fit_k(&l, &a, FitRange::with_delta_max(0.031)),
            Err(TheoryError::FitRangeTooLarge { .. })
        ));
        assert!(matches!(
            fit_k(&l, &a, FitRange::with_delta_max(-1.0)),
            Err(TheoryError::InvalidParameter {
                name: "delta_max",
                ..
            })
        ));
        // the full travel is allowed (the |delta| = 2H end is one pair)
        assert!(fit_k(&l, &a, FitRange::with_delta_max(0.03)).is_ok());
        let bad = AirSpring { p_atm: 0.0, ..a };
        assert!(matches!(
            fit_k(&l, &bad, FitRange::default()),
            Err(TheoryError::InvalidParameter { name: "p_atm", .. })
        ));
        assert!(AirSpring::tube(f64::NAN, 0.028, P_ATM, Coupling::Paper).is_err());
    }

    #[test]
    fn quartic_fit_recovers_the_quartic() {
        let fit = fit_ks(&stand_in()).unwrap();
        assert_relative_eq!(fit.ks, 250.0, max_relative = 1e-12);
        assert!(fit.offset.abs() < 1e-14, "{}", fit.offset);
        assert!(fit.rms_relative < 1e-12);
        assert_relative_eq!(fit.ks_from_barrier, 250.0, max_relative = 1e-12);
        assert_relative_eq!(fit.ks_from_curvature, 250.0, max_relative = 1e-12);
        assert_eq!(fit.samples.len(), KS_FIT_POINTS);
    }
}
