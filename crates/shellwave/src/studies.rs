//! Numerical studies that compare the array model with the continuum kink
//! theory (spec section 5). Each study produces serialisable records; the
//! figures plot them, and the sweeps store them.

use crate::sweep::SweepRecord;
use anyhow::{anyhow, Result};
use chain::measure::{front_speed, front_width};
use chain::testing::published;
use chain::{simulate, Direction, Excitation};
use landscape::{Interpolation, Landscape};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use theory::{AirSpring, KinkModel, NonlinearKink};

/// One launched kink in a long undamped (or lightly damped) array, with
/// the theory's prediction for the measured input energy.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KinkPoint {
    /// sweep key
    pub key: String,
    /// landscape spec
    pub landscape: String,
    /// tube length, m
    pub lt_m: f64,
    /// tanh drive rate, 1/s
    pub f_per_s: f64,
    /// damping, kg/s
    pub beta_kg_per_s: f64,
    /// number of shells
    pub n: usize,
    /// energy of the pulse once it has left the driven end, J
    pub E_in_J: f64,
    /// where the front was (shell index, 0-based) when E_in was measured
    pub front_at_e_in: f64,
    /// continuum E_min, J
    pub E_min_J: f64,
    /// measured speed (steady part), shells/s
    pub c_discrete: Option<f64>,
    /// measured tanh width, shells
    pub w_discrete: Option<f64>,
    /// exact continuum speed at E_in, shells/s
    pub c_theory: Option<f64>,
    /// small-c expansion, shells/s
    pub c_small_c: Option<f64>,
    /// continuum width at c_theory, shells
    pub w_theory: Option<f64>,
    /// `E_min` of the kink with the exact air spring (no fit), J
    #[serde(default)]
    pub E_min_nonlinear_J: Option<f64>,
    /// its speed at E_in, shells/s ([`theory::NonlinearKink`])
    #[serde(default)]
    pub c_nonlinear: Option<f64>,
    /// its slope width at that speed, shells
    #[serde(default)]
    pub w_nonlinear: Option<f64>,
    /// the lattice kink at rest's energy ([`theory::lattice_rest_kink`]), J
    #[serde(default)]
    pub E_min_lattice_J: Option<f64>,
    /// the exact-gas speed at `E_in` with the lattice's rest energy
    /// (`E(c)` scaled by `E_min_lattice / E_min_nonlinear`), shells/s
    #[serde(default)]
    pub c_lattice: Option<f64>,
    /// exact-gas continuum N_stop at E_in (damped runs), shells
    #[serde(default)]
    pub n_stop_nonlinear: Option<f64>,
    /// the same with the lattice's rest energy, shells
    #[serde(default)]
    pub n_stop_lattice: Option<f64>,
    /// shells switched in the discrete model
    pub switched: usize,
    /// shells reached in order (the discrete N_stop when the wave dies)
    pub reached: usize,
    /// continuum N_stop at E_in (damped runs), shells
    pub n_stop_theory: Option<f64>,
    /// continuum c0, shells/s
    pub c0: f64,
}

impl SweepRecord for KinkPoint {
    fn key(&self) -> String {
        self.key.clone()
    }
}

/// Continuum model of a landscape in a tube of length `lt` (paper coupling,
/// R = 25.4 mm, m from the landscape or 30 g, the kink-consistent k fit).
pub fn kink_model(land: &Landscape, lt: f64) -> Result<KinkModel> {
    let air = tube(lt)?;
    let ks = theory::fit_ks(land)?;
    let kf = theory::fit_k_kink(land, &air, ks.ks)?;
    Ok(KinkModel::new(
        kf.k,
        ks.ks,
        land.mass.unwrap_or(0.03),
        land.half_travel(),
    )?)
}

/// The array's tube of length `lt` (R = 25.4 mm, paper coupling).
pub fn tube(lt: f64) -> Result<AirSpring> {
    Ok(AirSpring::tube(
        0.0254,
        lt,
        chain::P_ATM,
        theory::Coupling::Paper,
    )?)
}

/// The kink with the exact air spring of a landscape in a tube of length
/// `lt` ([`kink_model`]'s tube and mass).
pub fn nonlinear_kink(land: &Landscape, lt: f64) -> Result<NonlinearKink<'_>> {
    Ok(NonlinearKink::new(
        land,
        &tube(lt)?,
        land.mass.unwrap_or(0.03),
    )?)
}

/// Launch a kink with the tanh drive at rate `f` into `n` shells and
/// measure it. `beta = 0`: speed and width in the steady part; `beta > 0`:
/// how far it gets.
pub fn kink_point(spec: &str, lt: f64, f: f64, beta: f64, n: usize) -> Result<KinkPoint> {
    let land = Arc::new(Landscape::from_spec(spec, None, Interpolation::Spline)?);
    let model = kink_model(&land, lt)?;
    let mut sc = published(n, land.clone(), Direction::Forward);
    sc.tubes.length = lt;
    sc.tubes.pitch = lt;
    for s in &mut sc.shells {
        s.damping = beta;
        s.mass = land.mass.unwrap_or(0.03);
    }
    let t0 = 0.02 + 5.0 / f;
    sc.excitation = Excitation::Tanh { f, t0 };
    // long enough to cross ~60% of the array at the slowest plausible speed
    let c_guess = (0.5 * f * 4.0).clamp(20.0, model.c0());
    let travel = 0.6 * n as f64 / c_guess;
    sc.solver.t_end = t0 + travel.min(8.0);
    sc.solver.energy = false;
    let t_e = t0 + 8.0 / f;
    let snaps: Vec<f64> = (1..=12).map(|i| t0 + i as f64 * travel / 12.0).collect();
    sc.solver.snapshots = std::iter::once(t_e).chain(snaps).collect();
    let r = simulate(&sc)?;
    let h = land.half_travel();
    let (ua, _) = land.stable_states();
    // the pulse energy: the localised energy around the front soon after it
    // has left the driven end (at t0 + 8/f the drive has finished)
    let first = &r.snapshots[0];
    let fit0 = front_width(&first.u, ua, h, Direction::Forward);
    let e_in = match fit0 {
        Some(fit) => {
            let half = (8.0 * fit.width).ceil() as usize + 3;
            let c = fit.centre.max(0.0).round() as usize;
            first.energy_between(c.saturating_sub(half), c + half)
        }
        None => first.pulse_energy(),
    };
    let reached = r.arrived_in_order;
    let c_discrete =
        front_speed(&r.arrival_times_s, reached / 3..(2 * reached) / 3 + 1).map(|x| x.0);
    // width: median over the snapshots whose front is well inside the array
    // (away from the driven end and from the far end)
    let mut widths: Vec<f64> = r
        .snapshots
        .iter()
        .skip(1)
        .filter_map(|s| front_width(&s.u, ua, h, Direction::Forward))
        .filter(|fit| fit.centre > 0.2 * n as f64 && fit.centre < 0.8 * n as f64)
        .map(|fit| fit.width)
        .collect();
    widths.sort_by(f64::total_cmp);
    let w_discrete = (!widths.is_empty()).then(|| widths[widths.len() / 2]);
    let c_theory = model.speed(e_in).ok();
    let exact = theory::nonlinear::predict(
        &land,
        &tube(lt)?,
        land.mass.unwrap_or(0.03),
        Some(e_in),
        (beta > 0.0).then_some(beta),
    )
    .ok();
    Ok(KinkPoint {
        key: format!("{spec}|lt={lt}|f={f}|beta={beta}|n={n}"),
        landscape: spec.to_string(),
        lt_m: lt,
        f_per_s: f,
        beta_kg_per_s: beta,
        n,
        E_in_J: e_in,
        front_at_e_in: fit0.map(|f| f.centre).unwrap_or(0.0),
        E_min_J: model.e_min(),
        c_discrete: if beta == 0.0 { c_discrete } else { None },
        w_discrete: if beta == 0.0 { w_discrete } else { None },
        c_theory,
        c_small_c: model.speed_small_c(e_in).ok(),
        w_theory: c_theory.and_then(|c| model.width(c).ok()),
        E_min_nonlinear_J: exact.as_ref().map(|x| x.e_min),
        E_min_lattice_J: exact.as_ref().and_then(|x| x.e_lattice),
        c_lattice: exact.as_ref().and_then(|x| x.c_lattice),
        c_nonlinear: exact.as_ref().and_then(|x| x.at.map(|a| a.0)),
        w_nonlinear: exact.as_ref().and_then(|x| x.at.map(|a| a.1)),
        n_stop_nonlinear: exact.as_ref().and_then(|x| x.n_stop),
        n_stop_lattice: exact.as_ref().and_then(|x| x.n_stop_lattice),
        switched: r.switched,
        reached,
        n_stop_theory: if beta > 0.0 {
            model.n_stop(e_in, beta).ok()
        } else {
            None
        },
        c0: model.c0(),
    })
}

/// Check a finite-or-missing value for output.
pub fn finite(x: Option<f64>) -> Result<f64> {
    x.filter(|v| v.is_finite())
        .ok_or_else(|| anyhow!("value missing"))
}

/// Velocity along a short damped array: discrete and continuum.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DampedRun {
    /// tanh drive rate, 1/s
    pub f_per_s: f64,
    /// pulse energy when the front passes shell 2, J
    pub E_in_J: f64,
    /// continuum E_min, J
    pub E_min_J: f64,
    /// (position of the pair midpoint in shells from the launch end, 1-based,
    /// discrete velocity in shells/s)
    pub discrete: Vec<(f64, f64)>,
    /// (position, continuum speed with dissipation) from shell 2 on
    pub continuum: Vec<(f64, f64)>,
}

/// Item 12: the published N = 10 array (beta = 2.5 kg/s) driven at the
/// given tanh rates. E_in is the pulse energy of the whole array when the
/// front crosses shell 2; the continuum speed c(x) starts there.
pub fn damped_short_array(rates: &[f64]) -> Result<Vec<DampedRun>> {
    let land = Arc::new(Landscape::from_spec(
        "builtin:paper-standin",
        None,
        Interpolation::Spline,
    )?);
    let model = kink_model(&land, 0.028)?;
    let beta = 2.5;
    let mut out = Vec::new();
    for &f in rates {
        let mut sc = published(10, land.clone(), Direction::Forward);
        let t0 = 0.02 + 5.0 / f;
        sc.excitation = Excitation::Tanh { f, t0 };
        sc.solver.t_end = t0 + 0.5;
        sc.solver.energy = false;
        let first = simulate(&sc)?;
        let t2 = first.arrival_times_s[1]
            .ok_or_else(|| anyhow!("f = {f}: the wave never reached shell 2"))?;
        sc.solver.snapshots = vec![t2];
        let r = simulate(&sc)?;
        let e_in = r.snapshots.first().map(|s| s.pulse_energy()).unwrap_or(0.0);
        let discrete = r
            .velocity_shells_per_s
            .iter()
            .enumerate()
            .skip(1)
            .filter_map(|(j, v)| v.map(|v| (j as f64 + 1.5, v)))
            .collect();
        let positions: Vec<f64> = (0..=80).map(|i| i as f64 * 0.1).collect();
        let continuum = positions
            .iter()
            .map(|&x| {
                (
                    2.0 + x,
                    model.speed_at_position(e_in, beta, x).unwrap_or(f64::NAN),
                )
            })
            .collect();
        out.push(DampedRun {
            f_per_s: f,
            E_in_J: e_in,
            E_min_J: model.e_min(),
            discrete,
            continuum,
        });
    }
    Ok(out)
}
