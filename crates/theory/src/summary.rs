//! One call from a landscape and a tube to every continuum-theory number.
//!
//! [`summary`] fits `k` ([`fit_k`]) and `k_s` ([`fit_ks`]), builds the
//! [`KinkModel`] and, given an input energy and a damping, evaluates the
//! kink speed, width, dissipation and stopping distance. The result is a
//! flat, serde-serialisable [`TheorySummary`] whose field names carry their
//! units.
//!
//! # Symmetry
//! The kink theory assumes symmetric shells (`U(u_b) = U(u_a)`). A
//! landscape whose energy release `|U(u_b) - U(u_a)|` exceeds `1e-4` of its
//! barrier ([`SYMMETRY_TOLERANCE`]; FE tables of symmetric shells carry the
//! solver's asymmetry: 9e-6 of the barrier for `builtin:paper-double`,
//! whose two minimum-energy-path halves settle 0.2 uJ apart) is refused with [`TheoryError::Asymmetric`] unless
//! `allow_asymmetric` is set; then the symmetric quartic is fitted anyway
//! (the release is reported in `release_J`) and the numbers are an
//! approximation whose quality the caller must judge.
//!
//! # The kink with the exact air spring
//! Besides the fitted linear model, the summary evaluates
//! [`crate::NonlinearKink`] (the isothermal gas and the landscape itself):
//! `E_min_nonlinear_J`, `c_max_nonlinear_shells_per_s` and, at `E_in`,
//! `c_nonlinear_shells_per_s` and `w_nonlinear_shells`. They are
//! independent of `no_wave`, which refers to the linear `E_min`: near
//! `E_min` the two models disagree on whether a kink exists.
//!
//! # Values that do not apply
//! Every optional quantity is `None` when its input is missing. When
//! `E_in < E_min` no kink is launched: `no_wave = true`, `message` says why,
//! and the speed, width, dissipation and `N_stop` are `None` (never NaN).
//! For `beta = 0` the wave never stops: `N_stop` and `N_stop_small_c` are
//! `Some(f64::INFINITY)` and `message` says so (JSON has no infinity:
//! `serde_json` writes it as `null`; TOML writes `inf`).

use crate::error::{non_negative, positive};
use crate::fit::{fit_k, fit_k_kink, fit_ks, AirSpring, Coupling, FitRange};
use crate::kink::KinkModel;
use crate::nonlinear::predict;
use crate::TheoryError;
use landscape::Landscape;
use serde::{Deserialize, Serialize};

/// Largest `|U(u_b) - U(u_a)| / barrier` accepted as symmetric.
pub const SYMMETRY_TOLERANCE: f64 = 1e-4;

/// Every continuum-theory number for one landscape and tube (SI units and
/// shells; the field names say which).
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TheorySummary {
    /// landscape label (spec string)
    pub landscape: String,
    /// true when the landscape is an analytic stand-in for an FE result
    pub stand_in: bool,
    /// tube coupling used for the `k` fit
    pub coupling: Coupling,
    /// upper end of the `k` fit range, m (the range is `[0, d]` for the
    /// default kink-consistent fit, `[-d, d]` for an explicit symmetric one)
    pub fit_delta_max_m: f64,
    /// least-squares air-spring stiffness `k`, N/m
    pub k_N_per_m: f64,
    /// linearised `c a p_atm / V0` at the stable state, N/m
    pub k_lin_N_per_m: f64,
    /// RMS relative residual of the `k` fit
    pub k_fit_rms_relative: f64,
    /// least-squares quartic `k_s`, N/m
    pub ks_N_per_m: f64,
    /// RMS residual of the quartic fit over the barrier
    pub ks_fit_rms_relative: f64,
    /// `U(u_b) - U(u_a)`, J (0 for symmetric shells)
    pub release_J: f64,
    /// `c0 = sqrt(k/m)`, shells/s
    pub c0_shells_per_s: f64,
    /// `c_s = sqrt(k_s/m)`, shells/s
    pub cs_shells_per_s: f64,
    /// width of the standing kink `sqrt 2 c0 / c_s`, shells
    pub w0_shells: f64,
    /// least kink energy `(2 sqrt 2/3) H^2 sqrt(k_s k)`, J
    pub E_min_J: f64,
    /// half the pole travel `H`, m
    pub H_m: f64,
    /// shell mass, kg
    pub m_kg: f64,
    /// input energy, J
    pub E_in_J: Option<f64>,
    /// true when `E_in < E_min`: no kink
    pub no_wave: bool,
    /// why a value is missing or infinite
    pub message: Option<String>,
    /// exact kink speed `c(E_in)`, shells/s
    pub c_shells_per_s: Option<f64>,
    /// small-c expansion `sqrt 2 c0 sqrt(E_in/E_min - 1)`, shells/s
    pub c_small_c_shells_per_s: Option<f64>,
    /// kink width `w(c(E_in))`, shells
    pub w_shells: Option<f64>,
    /// damping coefficient, kg/s
    pub beta_kg_per_s: Option<f64>,
    /// least kink energy with the exact (isothermal) air spring and the
    /// landscape itself, no fit ([`crate::NonlinearKink`]), J; `None` if that
    /// model fails (`message` says why)
    pub E_min_nonlinear_J: Option<f64>,
    /// fastest kink of that model, `min_u sqrt(k_lin(u)/m)`, shells/s
    pub c_max_nonlinear_shells_per_s: Option<f64>,
    /// its kink speed at `E_in`, shells/s (`None` below its `E_min`)
    pub c_nonlinear_shells_per_s: Option<f64>,
    /// its slope width `H / max q` at that speed, shells
    pub w_nonlinear_shells: Option<f64>,
    /// least kink energy of the discrete array (the lattice kink at rest,
    /// [`crate::lattice_rest_kink`]), J
    pub E_min_lattice_J: Option<f64>,
    /// the exact-gas kink's speed with its energy scaled by
    /// `E_min_lattice / E_min_nonlinear` (the lattice's rest energy, the
    /// continuum's dependence on speed), shells/s
    pub c_lattice_shells_per_s: Option<f64>,
    /// `N_stop` of the exact-gas kink ([`crate::NonlinearKink::n_stop`]), shells
    pub N_stop_nonlinear: Option<f64>,
    /// the same with the lattice's rest energy, shells
    pub N_stop_lattice: Option<f64>,
    /// `E_damped(c(E_in)) = (4/3) beta c H^2 / w`, J per shell
    pub E_damped_J: Option<f64>,
    /// the published `4 beta c H^2 / w` (3x `E_damped_J`), for comparison, J
    pub E_damped_published_J: Option<f64>,
    /// shells switched before the wave stops (continuum, by quadrature);
    /// infinite for `beta = 0`
    pub N_stop: Option<f64>,
    /// small-c closed form `m c_small / beta`; infinite for `beta = 0`
    pub N_stop_small_c: Option<f64>,
}

/// Fit `k` and `k_s`, then evaluate the kink theory (see the module docs).
///
/// * `m` — shell mass, kg;
/// * `fit_range` — range of the `k` fit; with `delta_max = None` the
///   kink-consistent fit [`fit_k_kink`] is used (the default), with a value
///   the symmetric fit over `[-d, d]` (or `[0, d]` if `one_sided`);
/// * `e_in` — input energy, J (optional);
/// * `beta` — damping, kg/s (optional, `>= 0`; used only with `e_in`);
/// * `allow_asymmetric` — accept a biased landscape (module docs).
pub fn summary(
    landscape: &Landscape,
    air: &AirSpring,
    m: f64,
    fit_range: FitRange,
    e_in: Option<f64>,
    beta: Option<f64>,
    allow_asymmetric: bool,
) -> Result<TheorySummary, TheoryError> {
    let m = positive("m", m)?;
    let e_in = e_in.map(|e| positive("e_in", e)).transpose()?;
    let beta = beta.map(|b| non_negative("beta", b)).transpose()?;
    let h = landscape.half_travel();
    let barrier = landscape.barrier_energy();
    if !(h.is_finite() && h > 0.0 && barrier.is_finite() && barrier > 0.0) {
        return Err(TheoryError::NotBistable {
            label: landscape.label.clone(),
            why: format!("half travel H = {h:e} m, barrier {barrier:e} J (both must be > 0)"),
        });
    }
    let release = landscape.energy_difference();
    if !allow_asymmetric && release.abs() > SYMMETRY_TOLERANCE * barrier {
        return Err(TheoryError::Asymmetric { release, barrier });
    }
    let ksf = fit_ks(landscape)?;
    // no explicit range: the kink-consistent fit (compression side, up to
    // the steepest neighbour difference of the standing kink)
    let kf = match fit_range.delta_max {
        None => fit_k_kink(landscape, air, ksf.ks)?,
        Some(_) => fit_k(landscape, air, fit_range)?,
    };
    let model = KinkModel::new(kf.k, ksf.ks, m, h)?;
    let mut s = TheorySummary {
        landscape: landscape.label.clone(),
        stand_in: landscape.stand_in,
        coupling: kf.coupling,
        fit_delta_max_m: kf.delta_max,
        k_N_per_m: kf.k,
        k_lin_N_per_m: kf.k_lin,
        k_fit_rms_relative: kf.rms_relative,
        ks_N_per_m: ksf.ks,
        ks_fit_rms_relative: ksf.rms_relative,
        release_J: release,
        c0_shells_per_s: model.c0(),
        cs_shells_per_s: model.cs(),
        w0_shells: model.width_at_rest(),
        E_min_J: model.e_min(),
        H_m: h,
        m_kg: m,
        E_in_J: e_in,
        no_wave: false,
        message: None,
        c_shells_per_s: None,
        c_small_c_shells_per_s: None,
        w_shells: None,
        E_min_nonlinear_J: None,
        c_max_nonlinear_shells_per_s: None,
        c_nonlinear_shells_per_s: None,
        w_nonlinear_shells: None,
        E_min_lattice_J: None,
        c_lattice_shells_per_s: None,
        N_stop_nonlinear: None,
        N_stop_lattice: None,
        beta_kg_per_s: beta,
        E_damped_J: None,
        E_damped_published_J: None,
        N_stop: None,
        N_stop_small_c: None,
    };
    let mut notes = Vec::new();
    match predict(landscape, air, m, e_in, beta) {
        Ok(nl) => {
            s.E_min_nonlinear_J = Some(nl.e_min);
            s.c_max_nonlinear_shells_per_s = Some(nl.c_max);
            s.E_min_lattice_J = nl.e_lattice;
            s.c_lattice_shells_per_s = nl.c_lattice;
            s.N_stop_nonlinear = nl.n_stop;
            s.N_stop_lattice = nl.n_stop_lattice;
            if let Some((c, w)) = nl.at {
                s.c_nonlinear_shells_per_s = Some(c);
                s.w_nonlinear_shells = Some(w);
            } else if let Some(e_in) = e_in {
                notes.push(format!(
                    "with the exact air spring no kink carries E_in = {e_in:e} J (E_min = {:e} J)",
                    nl.e_min
                ));
            }
            notes.extend(nl.notes);
        }
        Err(e) => notes.push(format!("exact air spring: {e}")),
    }
    let join = |s: &mut TheorySummary, notes: &[String]| {
        if !notes.is_empty() {
            let mut all: Vec<String> = s.message.take().into_iter().collect();
            all.extend(notes.iter().cloned());
            s.message = Some(all.join("; "));
        }
    };
    let Some(e_in) = e_in else {
        join(&mut s, &notes);
        return Ok(s);
    };
    if e_in < model.e_min() {
        s.no_wave = true;
        s.message = Some(format!(
            "no wave: E_in = {e_in:e} J is below E_min = {:e} J, the least energy a kink carries",
            model.e_min()
        ));
        join(&mut s, &notes);
        return Ok(s);
    }
    let c = model.speed(e_in)?;
    s.c_shells_per_s = Some(c);
    s.c_small_c_shells_per_s = Some(model.speed_small_c(e_in)?);
    s.w_shells = Some(model.width(c)?);
    if let Some(beta) = beta {
        s.E_damped_J = Some(model.e_damped(c, beta)?);
        s.E_damped_published_J = Some(model.e_damped_published(c, beta)?);
        s.N_stop = Some(model.n_stop(e_in, beta)?);
        s.N_stop_small_c = Some(model.n_stop_small_c(e_in, beta)?);
        if beta == 0.0 {
            s.message =
                Some("beta = 0: no dissipation, the wave never stops (N_stop = +infinity)".into());
        }
    }
    join(&mut s, &notes);
    Ok(s)
}
