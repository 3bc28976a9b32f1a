//! The study's continuum numbers (issue 20): which landscape, fit range and
//! swept-volume convention give its `c0 = 364.44` and `c_s = 90.87` shells/s
//! (`k = m c0^2 = 3984.5 N/m`, `k_s = m c_s^2 = 247.7 N/m`, `m = 30 g`).
//!
//! `cargo run --release -p theory --example continuum_numbers`
//!
//! Prints `k`, `c0` for each candidate convention of the air-spring fit and
//! `k_s`, `c_s` for each candidate quartic fit, on the project's FE tables
//! (and on linear swept volumes), each against the study. Marks: `==` within
//! 0.05 % of the study's speed, `~` within 2 %. Rows marked
//! "solved" were solved for the study's number: they say what it would take,
//! not what a convention gives. docs/model.md, "The study's continuum numbers
//! (issue 20)", reads the table.
//!
//! Pair conventions of the `k` fit (relative displacement `delta = u_i -
//! u_{i+1} >= 0`, restoring force `c dp`, `c = A = pi R^2` for the paper
//! coupling):
//! * *averaged*: [`fit_k`] / [`fit_k_kink`], the pair placed symmetrically
//!   about a mean position and the force averaged over every mean position
//!   between the stable states (the project's default);
//! * *anchored*: the neighbour `i+1` rests in its stable state `u_a`, shell
//!   `i` is at `u_a + delta` (one curve `F(delta)`, the force a kink front's
//!   first tube feels); the same least squares through the origin with
//!   Simpson weights;
//! * *both tubes*: the force on shell `i` from the tubes on both sides, both
//!   neighbours displaced by `-delta` (linearised: `2 k delta`, so the fit
//!   gives `2 k`; the table prints half of it, the per-tube `k`).

use landscape::{Interpolation, Landscape, Law, Quartic, TableData};
use std::error::Error;
use std::path::Path;
use theory::numerics::{brent, simpson};
use theory::{fit_k, fit_k_kink, fit_ks, AirSpring, Coupling, FitRange, TheoryError, P_ATM};

/// Shell mass, kg (spec sections 1.2 and 4).
const M: f64 = 0.03;
/// Tube inner radius, m.
const R: f64 = 0.0254;
/// Tube segment length, m.
const L_T: f64 = 0.028;
/// The study's `c0`, shells/s.
const C0_STUDY: f64 = 364.44;
/// The study's `c_s`, shells/s.
const CS_STUDY: f64 = 90.87;
/// The study's nominal half travel (single-shell H), m.
const H_NOMINAL: f64 = 0.015;
/// Samples of the anchored fits (odd, Simpson).
const N_ANCHORED: usize = 2001;

/// How the neighbour pair of the `k` fit is placed.
#[derive(Clone, Copy)]
enum Pair {
    /// neighbour at `u_a`, shell at `u_a + delta`, force from one tube
    Anchored,
    /// neighbours at `u_a`, shell at `u_a + delta`, force from both tubes, halved
    AnchoredBoth,
    /// as `Anchored`, with the gas linearised: `dp = p_atm (V0 - V) / V0`
    AnchoredLinearGas,
}

/// Least-squares slope through the origin of the anchored restoring force
/// over `delta in [0, d]` (N/m).
fn fit_anchored(land: &Landscape, air: &AirSpring, d: f64, pair: Pair) -> Result<f64, TheoryError> {
    let (ua, _) = land.stable_states();
    let (deltas, w) = simpson(0.0, d, N_ANCHORED);
    let (mut num, mut den) = (0.0, 0.0);
    for (&delta, &wi) in deltas.iter().zip(&w) {
        let u = ua + delta;
        let f = match pair {
            Pair::Anchored => air.restoring_force(land, u, ua)?,
            Pair::AnchoredBoth => {
                let right = air.gauge_pressure(land, u, ua)?;
                let left = air.gauge_pressure(land, ua, u)?;
                0.5 * air.force_factor(land, u) * (right - left)
            }
            Pair::AnchoredLinearGas => {
                let dv = land.swept_volume(u) - land.swept_volume(ua);
                air.force_factor(land, u) * air.p_atm * dv / air.v0
            }
        };
        num += wi * f * delta;
        den += wi * delta * delta;
    }
    Ok(num / den)
}

/// The averaged fit (as [`fit_k`]) of the force from both tubes, halved:
/// shell `i` at `u_bar + delta/2`, both neighbours at `u_bar - delta/2`,
/// over `delta in [0, d]`.
fn fit_averaged_both(land: &Landscape, air: &AirSpring, d: f64) -> Result<f64, TheoryError> {
    let (ua, ub) = land.stable_states();
    let range = FitRange::default();
    let (deltas, wd) = simpson(0.0, d, range.n_delta);
    let (mut num, mut den) = (0.0, 0.0);
    for (&delta, &w) in deltas.iter().zip(&wd) {
        let half = 0.5 * delta;
        let (bars, wb) = simpson(ua + half, (ub - half).max(ua + half), range.n_mean);
        let (mut sum, mut wsum) = (0.0, 0.0);
        for (&bar, &wbar) in bars.iter().zip(&wb) {
            let (u, un) = (bar + half, bar - half);
            let right = air.gauge_pressure(land, u, un)?;
            let left = air.gauge_pressure(land, un, u)?;
            sum += wbar * 0.5 * air.force_factor(land, u) * (right - left);
            wsum += wbar;
        }
        let f = if wsum > 0.0 { sum / wsum } else { 0.0 };
        num += w * f * delta;
        den += w * delta * delta;
    }
    Ok(num / den)
}

/// Least squares of `U ~ k_s/4 x^2 (x/h - 2)^2 + C`, `x = u - u_a`, over
/// `[u_a, u_a + span]`; with `offset = Some(C)` the constant is fixed.
fn quartic_ls(land: &Landscape, h: f64, span: f64, offset: Option<f64>) -> f64 {
    let (ua, _) = land.stable_states();
    let (us, ws) = simpson(ua, ua + span, 401);
    let (mut spp, mut sp, mut s1, mut spu, mut su) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&u, &w) in us.iter().zip(&ws) {
        let x = u - ua;
        let p = 0.25 * x * x * (x / h - 2.0).powi(2);
        let e = land.energy(u) - offset.unwrap_or(0.0);
        spp += w * p * p;
        sp += w * p;
        s1 += w;
        spu += w * p * e;
        su += w * e;
    }
    match offset {
        Some(_) => spu / spp,
        None => (spu * s1 - sp * su) / (spp * s1 - sp * sp),
    }
}

/// Least squares of the force `U' ~ k_s x (x/H - 1)(x/H - 2)` over `[u_a, u_b]`.
fn quartic_force_ls(land: &Landscape) -> f64 {
    let (ua, ub) = land.stable_states();
    let h = land.half_travel();
    let (us, ws) = simpson(ua, ub, 401);
    let (mut gg, mut gf) = (0.0, 0.0);
    for (&u, &w) in us.iter().zip(&ws) {
        let x = u - ua;
        let g = x * (x / h - 1.0) * (x / h - 2.0);
        gg += w * g * g;
        gf += w * g * land.force(u);
    }
    gf / gg
}

/// The table behind a tabulated landscape.
fn table_data(land: &Landscape) -> Result<TableData, Box<dyn Error>> {
    match land.law() {
        Law::Table(t) => Ok(t.data().clone()),
        _ => Err(format!("{} is not a table", land.label).into()),
    }
}

/// The same table with its swept volume scaled by `s`.
fn scaled_volume(land: &Landscape, s: f64) -> Result<Landscape, Box<dyn Error>> {
    let mut data = table_data(land)?;
    data.dv.iter_mut().for_each(|v| *v *= s);
    Ok(Landscape::from_table(
        data,
        Interpolation::Spline,
        &format!("{} (dV x {s:.4})", land.label),
    )?)
}

/// The same table in the volume coordinate `s = u_a + 2H (dV - dV(u_a)) /
/// (dV(u_b) - dV(u_a))` (needs a strictly increasing `dV`).
fn volume_coordinate(land: &Landscape) -> Result<Landscape, Box<dyn Error>> {
    let (ua, ub) = land.stable_states();
    let h = land.half_travel();
    let (va, vb) = (land.swept_volume(ua), land.swept_volume(ub));
    let mut data = table_data(land)?;
    data.u = data
        .dv
        .iter()
        .map(|&v| ua + 2.0 * h * (v - va) / (vb - va))
        .collect();
    data.pressure = None;
    data.mass = None;
    Ok(Landscape::from_table(
        data,
        Interpolation::Spline,
        &format!("{} (volume coordinate)", land.label),
    )?)
}

/// A quartic landscape with the linear swept volume `dV = a u`.
fn linear_volume(ks: f64, h: f64, a: f64) -> Result<Landscape, Box<dyn Error>> {
    let label = format!("quartic:ks={ks:.1},h={h:e},a={a:.4e}");
    Ok(Landscape::new(
        Law::Quartic(Quartic::new(ks, h, a)?),
        label,
    )?)
}

/// Mark of a speed against the study's.
fn mark(c: f64, study: f64) -> &'static str {
    let dev = (c / study - 1.0).abs();
    if dev < 5e-4 {
        "=="
    } else if dev < 0.02 {
        "~"
    } else {
        ""
    }
}

fn k_row(dv: &str, pair: &str, range: &str, k: f64, note: &str) {
    let c0 = (k / M).sqrt();
    let line = format!(
        "  {dv:<24} {pair:<36} {range:<22} {k:>8.1} {c0:>8.2} {:>+8.2} % {:<2} {note}",
        100.0 * (c0 / C0_STUDY - 1.0),
        mark(c0, C0_STUDY)
    );
    println!("{}", line.trim_end());
}

fn ks_row(land: &str, fit: &str, ks: f64, note: &str) {
    let cs = (ks / M).sqrt();
    let line = format!(
        "  {land:<24} {fit:<50} {ks:>8.1} {cs:>8.2} {:>+8.2} % {:<2} {note}",
        100.0 * (cs / CS_STUDY - 1.0),
        mark(cs, CS_STUDY)
    );
    println!("{}", line.trim_end());
}

fn main() -> Result<(), Box<dyn Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let spline = Interpolation::Spline;
    let mep = Landscape::from_spec("builtin:paper-double", None, spline)?;
    let loaded = Landscape::from_spec(
        "file:data/fe/double-h15-t4/landscape_loaded.csv",
        Some(&root),
        spline,
    )?;
    let air = AirSpring::tube(R, L_T, P_ATM, Coupling::Paper)?;
    let air_work = AirSpring::tube(R, L_T, P_ATM, Coupling::Work)?;
    let (ua, ub) = mep.stable_states();
    let h = mep.half_travel();
    let dv_total = mep.swept_volume(ub) - mep.swept_volume(ua);
    let k_study = M * C0_STUDY * C0_STUDY;
    let ks_study = M * CS_STUDY * CS_STUDY;
    let ksf = fit_ks(&mep)?;

    println!(
        "The study: c0 = {C0_STUDY} shells/s (k = m c0^2 = {k_study:.1} N/m), c_s = {CS_STUDY} \
         shells/s (k_s = {ks_study:.1} N/m), m = {:.0} g",
        M * 1e3
    );
    println!(
        "Tube: R = {:.1} mm, A = pi R^2 = {:.4e} m^2, L_t = {:.0} mm, V0 = A L_t = {:.4e} m^3, \
         p_atm = {P_ATM} Pa",
        R * 1e3,
        air.area,
        L_T * 1e3,
        air.v0
    );
    println!(
        "FE array shell {}: H_d = {:.3} mm, dV between the stable states {:.2} ml, \
         dV'(u_a) = {:.3} A, chord dV/(2 H_d) = {:.3} A, U_b = {:.2} mJ",
        mep.label,
        h * 1e3,
        dv_total * 1e6,
        mep.swept_volume_slope(ua) / air.area,
        dv_total / (2.0 * h) / air.area,
        mep.barrier_energy() * 1e3
    );
    println!("Marks: == within 0.05 % of the study's speed, ~ within 2 %.");

    println!("\nk, the air spring (paper coupling F = A dp unless stated; k per tube)");
    println!(
        "  {:<24} {:<36} {:<22} {:>8} {:>8} {:>10}",
        "dV(u)", "pair / force", "delta range", "k N/m", "c0", "vs study"
    );
    let kink = fit_k_kink(&mep, &air, ksf.ks)?;
    let d_kink = format!("[0, {:.2} mm] (kink)", kink.delta_max * 1e3);
    let fe = "FE, min. energy path";
    k_row(fe, "averaged, one tube", &d_kink, kink.k, "our default");
    let sym = fit_k(&mep, &air, FitRange::default())?;
    k_row(fe, "averaged, one tube", "[-H_d, H_d]", sym.k, "");
    let full = fit_k(
        &mep,
        &air,
        FitRange {
            delta_max: Some(2.0 * h),
            one_sided: true,
            ..FitRange::default()
        },
    )?;
    k_row(fe, "averaged, one tube", "[0, 2H_d]", full.k, "");
    k_row(
        fe,
        "averaged, both tubes / 2",
        &d_kink,
        fit_averaged_both(&mep, &air, kink.delta_max)?,
        "",
    );
    let kw = fit_k_kink(&mep, &air_work, ksf.ks)?;
    k_row(
        fe,
        "averaged, one tube, work coupling",
        &format!("[0, {:.2} mm] (kink)", kw.delta_max * 1e3),
        kw.k,
        "",
    );
    k_row(
        fe,
        "linearised at u_a: A dV'(u_a) p/V0",
        "0",
        kink.k_lin,
        "",
    );
    for (d, range, note) in [
        (0.010, "[0, 10 mm]", ""),
        (h, "[0, H_d]", ""),
        (2.0 * h, "[0, 2H_d]", "closest fit (spec 5's, at H_d)"),
        (
            2.0 * H_NOMINAL,
            "[0, 30 mm] (2 x 15 mm)",
            "spec 3.5: 3841 N/m",
        ),
    ] {
        let k = fit_anchored(&mep, &air, d, Pair::Anchored)?;
        k_row(fe, "anchored, one tube", range, k, note);
    }
    k_row(
        fe,
        "anchored, both tubes / 2",
        "[0, 2H_d]",
        fit_anchored(&mep, &air, 2.0 * h, Pair::AnchoredBoth)?,
        "",
    );
    k_row(
        fe,
        "anchored, linearised gas",
        "[0, 2H_d]",
        fit_anchored(&mep, &air, 2.0 * h, Pair::AnchoredLinearGas)?,
        "",
    );
    k_row(
        fe,
        "anchored, one tube, work coupling",
        "[0, 2H_d]",
        fit_anchored(&mep, &air_work, 2.0 * h, Pair::Anchored)?,
        "",
    );
    // what it would take on the anchored convention: the range, or more volume
    let d_star = brent(
        |d| {
            fit_anchored(&mep, &air, d, Pair::Anchored)
                .map(|k| k - k_study)
                .unwrap_or(f64::NAN)
        },
        0.015,
        2.0 * h,
        1e-9,
    )?;
    k_row(
        fe,
        "anchored, one tube",
        &format!("[0, {:.2} mm]", d_star * 1e3),
        fit_anchored(&mep, &air, d_star, Pair::Anchored)?,
        "solved: the range",
    );
    let s_star = brent(
        |s| {
            scaled_volume(&mep, s)
                .ok()
                .and_then(|l| fit_anchored(&l, &air, 2.0 * h, Pair::Anchored).ok())
                .map(|k| k - k_study)
                .unwrap_or(f64::NAN)
        },
        0.9,
        1.2,
        1e-9,
    )?;
    let scaled = scaled_volume(&mep, s_star)?;
    k_row(
        &format!("FE x {s_star:.4}"),
        "anchored, one tube",
        "[0, 2H_d]",
        fit_anchored(&scaled, &air, 2.0 * h, Pair::Anchored)?,
        "solved: the swept volume",
    );

    let fl = "FE, pressure-loaded";
    let ksl = fit_ks(&loaded)?;
    let kl = fit_k_kink(&loaded, &air, ksl.ks)?;
    k_row(
        fl,
        "averaged, one tube",
        &format!("[0, {:.2} mm] (kink)", kl.delta_max * 1e3),
        kl.k,
        "",
    );
    k_row(
        fl,
        "anchored, one tube",
        "[0, 2H_d]",
        fit_anchored(&loaded, &air, 2.0 * loaded.half_travel(), Pair::Anchored)?,
        "",
    );

    // linear swept volumes dV = a u (the quartic carries the FE's H_d and k_s)
    let a_study = k_study * L_T / P_ATM;
    // (a piston, a = A, closes the tube at delta = L_t < 2H_d: fitted over [0, H_d])
    for (a, name, d, range) in [
        (air.area, "a = A (piston)", h, "[0, H_d]"),
        (
            dv_total / (2.0 * h),
            "a = dV/(2H_d) (chord)",
            2.0 * h,
            "[0, 2H_d]",
        ),
        (dv_total / h, "a = dV/H_d (2 x chord)", 2.0 * h, "[0, 2H_d]"),
        (dv_total / H_NOMINAL, "a = dV/15 mm", 2.0 * h, "[0, 2H_d]"),
    ] {
        let note = if name == "a = dV/15 mm" {
            "closest linear"
        } else {
            ""
        };
        let lin = linear_volume(ksf.ks, h, a)?;
        let k_lin = air.linear_stiffness(&lin, 0.0);
        k_row(name, "linearised: a p_atm / L_t", "0", k_lin, note);
        let k = fit_anchored(&lin, &air, d, Pair::Anchored)?;
        k_row(name, "anchored, one tube", range, k, "");
    }
    let lin = linear_volume(ksf.ks, h, a_study)?;
    k_row(
        "a = 1.1011e-3 m^2",
        "linearised: a p_atm / L_t",
        "0",
        air.linear_stiffness(&lin, 0.0),
        "a = m c0^2 L_t / p_atm: c0 restated",
    );

    println!("\n  what our default would need:");
    let both = 2.0 * fit_averaged_both(&mep, &air, kink.delta_max)?;
    println!(
        "    k_study / k_default = {:.4} (c0 ratio {:.4}; sqrt 2 = {:.4}); the force from both \
         tubes taken as k (2 k per tube, compression stiffening cancelled): {both:.1} N/m, \
         c0 = {:.2} shells/s ({:+.2} %)",
        k_study / kink.k,
        C0_STUDY / (kink.k / M).sqrt(),
        std::f64::consts::SQRT_2,
        (both / M).sqrt(),
        100.0 * ((both / M).sqrt() / C0_STUDY - 1.0)
    );
    let l_star = brent(
        |lt| {
            AirSpring::tube(R, lt, P_ATM, Coupling::Paper)
                .and_then(|a| fit_k_kink(&mep, &a, ksf.ks))
                .map(|f| f.k - k_study)
                .unwrap_or(f64::NAN)
        },
        0.010,
        L_T,
        1e-9,
    )?;
    println!(
        "    the L_t at which it gives the study's k: {:.2} mm (we use {:.0} mm)",
        l_star * 1e3,
        L_T * 1e3
    );
    for r in [0.020, 0.030] {
        let a = AirSpring::tube(r, L_T, P_ATM, Coupling::Paper)?;
        let k = fit_k_kink(&mep, &a, ksf.ks)?.k;
        println!(
            "    with R = {:.0} mm (A/V0 = 1/L_t either way): k = {k:.1} N/m, c0 = {:.2} shells/s",
            r * 1e3,
            (k / M).sqrt()
        );
    }

    println!("\nk_s, the quartic U ~ k_s/4 x^2 (x/H - 2)^2 + C, x = u - u_a");
    println!(
        "  {:<24} {:<50} {:>8} {:>8} {:>10}",
        "landscape", "fit", "k_s N/m", "c_s", "vs study"
    );
    ks_row(
        fe,
        "least squares over [u_a, u_b], H = H_d",
        ksf.ks,
        "our default",
    );
    ks_row(
        fe,
        "least squares, C = U(u_a) fixed",
        quartic_ls(&mep, h, 2.0 * h, Some(mep.energy(ua))),
        "",
    );
    ks_row(
        fe,
        "least squares over [u_a, u_a + 30 mm], H = 15 mm",
        quartic_ls(&mep, H_NOMINAL, 2.0 * H_NOMINAL, None),
        "closest, from above",
    );
    ks_row(
        fe,
        "least squares of the force U'",
        quartic_force_ls(&mep),
        "",
    );
    ks_row(fe, "barrier: 4 U_b / H_d^2", ksf.ks_from_barrier, "");
    ks_row(
        fe,
        "curvature at the minima: (U''_a + U''_b)/4",
        ksf.ks_from_curvature,
        "",
    );
    let vol = volume_coordinate(&mep)?;
    ks_row(
        "FE, volume coordinate",
        "least squares, u -> dV mapped onto [u_a, u_b]",
        fit_ks(&vol)?.ks,
        "closest, from below",
    );
    ks_row(fl, "least squares over [u_a, u_b]", ksl.ks, "");
    for name in ["double-h12.5-t3", "double-h17.5-t5"] {
        let l = Landscape::from_spec(&format!("builtin:{name}"), None, spline)?;
        let f = fit_ks(&l)?;
        ks_row(
            &format!("FE {name}"),
            &format!(
                "least squares, H = {:.2} mm (another shell)",
                l.half_travel() * 1e3
            ),
            f.ks,
            "",
        );
    }
    println!("\n  what it would take:");
    println!(
        "    barrier of the study's quartic k_s H^2/4: {:.2} mJ at H = H_d, {:.2} mJ at H = 15 mm; \
         our FE U_b = {:.2} mJ ({:.3} of it)",
        0.25 * ks_study * h * h * 1e3,
        0.25 * ks_study * H_NOMINAL * H_NOMINAL * 1e3,
        mep.barrier_energy() * 1e3,
        0.25 * ks_study * h * h / mep.barrier_energy()
    );
    println!(
        "    k_s is linear in U: our landscape scaled by {:.4} (e.g. mu = {:.1} kPa instead of \
         83 kPa) gives the study's k_s",
        ks_study / ksf.ks,
        83.0 * ks_study / ksf.ks
    );
    Ok(())
}
