//! The theory for the stand-in quartic shell and for a 121-point CSV table
//! sampled from it; prints the numbers (`cargo test -p theory -- --nocapture`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use approx::assert_relative_eq;
use landscape::{Interpolation, Landscape, TableData};
use theory::{
    fit_k, fit_ks, summary, AirSpring, Coupling, FitRange, KinkModel, TheoryError, P_ATM,
};

const SPEC: &str = "quartic:ks=250,h=0.015,a=1.1e-3";
const M: f64 = 0.03;
const R: f64 = 0.0254;
const L_T: f64 = 0.028;

fn quartic() -> Landscape {
    Landscape::from_spec(SPEC, None, Interpolation::Spline).unwrap()
}

/// 121-point table over [-H/2, 5H/2] written to CSV and read back.
fn table() -> Landscape {
    let q = quartic();
    let csv = q.sample(-0.0075, 0.0375, 121).to_csv_string();
    let data = TableData::from_csv_str(&csv, "stand-in table").unwrap();
    assert_eq!(data.u.len(), 121);
    Landscape::from_table(data, Interpolation::Spline, "stand-in table").unwrap()
}

fn air() -> AirSpring {
    AirSpring::tube(R, L_T, P_ATM, Coupling::Paper).unwrap()
}

#[test]
fn stand_in_numbers() {
    let l = quartic();
    let kf = fit_k(&l, &air(), FitRange::default()).unwrap();
    assert_relative_eq!(kf.k_lin, 1.1e-3 * P_ATM / L_T, max_relative = 1e-12);
    assert_relative_eq!(kf.k_lin, 3980.6, max_relative = 1e-4);
    let ksf = fit_ks(&l).unwrap();
    let km = KinkModel::new(kf.k, ksf.ks, M, l.half_travel()).unwrap();
    let e_in = 2.0 * km.e_min();
    let c = km.speed(e_in).unwrap();
    let beta = 0.1;
    // an explicit +-H range: the symmetric fit above
    let s = summary(
        &l,
        &air(),
        M,
        FitRange::with_delta_max(l.half_travel()),
        Some(e_in),
        Some(beta),
        false,
    )
    .unwrap();
    // no range: the kink-consistent fit over the compression side
    let kink = theory::fit_k_kink(&l, &air(), ksf.ks).unwrap();
    let d = summary(&l, &air(), M, FitRange::default(), None, None, false).unwrap();
    assert_eq!(d.k_N_per_m, kink.k);
    let w0 = (2.0 * kink.k / ksf.ks).sqrt();
    assert_relative_eq!(
        kink.delta_max,
        2.0 * l.half_travel() * (0.5 / w0).tanh(),
        max_relative = 1e-9
    );
    assert!(
        kink.k > kink.k_lin && kink.k < kf.k,
        "compression stiffens the gas: {}",
        kink.k
    );
    println!(
        "  kink-consistent k = {:.3} N/m over [0, {:.3} mm]",
        kink.k,
        kink.delta_max * 1e3
    );
    println!("stand-in {SPEC}, m = {M} kg, R = {R} m, L_t = {L_T} m, paper coupling");
    println!(
        "  k fit (+-H) = {:.3} N/m, k_lin = {:.3} N/m, rms rel {:.4}",
        kf.k, kf.k_lin, kf.rms_relative
    );
    for frac in [0.5, 0.2] {
        let f = fit_k(&l, &air(), FitRange::with_delta_max(frac * 0.015)).unwrap();
        println!("  k fit (+-{frac} H) = {:.3} N/m", f.k);
    }
    let work = fit_k(
        &l,
        &AirSpring::tube(R, L_T, P_ATM, Coupling::Work).unwrap(),
        FitRange::default(),
    )
    .unwrap();
    println!(
        "  k fit work coupling = {:.3} N/m (k_lin {:.3})",
        work.k, work.k_lin
    );
    println!(
        "  ks fit = {:.6} N/m (rms rel {:e})",
        ksf.ks, ksf.rms_relative
    );
    println!(
        "  c0 = {:.4}, cs = {:.4} shells/s, w0 = {:.4} shells, E_min = {:.6e} J",
        km.c0(),
        km.cs(),
        km.width_at_rest(),
        km.e_min()
    );
    println!(
        "  E_in = 2 E_min: c = {:.4}, c_small = {:.4}, w = {:.4}",
        c,
        km.speed_small_c(e_in).unwrap(),
        km.width(c).unwrap()
    );
    println!(
        "  beta = {beta}: E_damped = {:.6e} J (published {:.6e}), N_stop = {:.4} (closed {:.4}), \
         N_stop_small_c = {:.4}",
        km.e_damped(c, beta).unwrap(),
        km.e_damped_published(c, beta).unwrap(),
        km.n_stop(e_in, beta).unwrap(),
        km.n_stop_closed_form(e_in, beta).unwrap(),
        km.n_stop_small_c(e_in, beta).unwrap()
    );
    let rec = km.recursion(e_in, beta, 100_000).unwrap();
    println!("  recursion: {} shells", rec.len());

    assert_eq!(s.k_N_per_m, kf.k);
    assert_eq!(s.ks_N_per_m, ksf.ks);
    assert_eq!(s.c_shells_per_s, Some(c));
    assert_relative_eq!(c, 0.75f64.sqrt() * km.c0(), max_relative = 1e-12);
    assert_relative_eq!(
        s.w_shells.unwrap(),
        0.5 * km.width_at_rest(),
        max_relative = 1e-10
    );
    assert_eq!(s.beta_kg_per_s, Some(beta));
    assert!(!s.no_wave && s.message.is_none());
    assert_relative_eq!(
        s.N_stop.unwrap(),
        km.n_stop_closed_form(e_in, beta).unwrap(),
        max_relative = 1e-10
    );
    assert_eq!(s.H_m, 0.015);
    assert_eq!(s.m_kg, M);
}

#[test]
fn table_agrees_with_the_quartic() {
    let (q, t) = (quartic(), table());
    let kq = fit_k(&q, &air(), FitRange::default()).unwrap();
    let kt = fit_k(&t, &air(), FitRange::default()).unwrap();
    assert_relative_eq!(kt.k, kq.k, max_relative = 1e-6);
    assert_relative_eq!(kt.k_lin, kq.k_lin, max_relative = 1e-6);
    let sq = fit_ks(&q).unwrap();
    let st = fit_ks(&t).unwrap();
    assert_relative_eq!(st.ks, sq.ks, max_relative = 1e-6);
    assert!(st.rms_relative < 1e-6, "{}", st.rms_relative);
    println!(
        "table: k = {:.6} N/m (quartic {:.6}), ks = {:.6} N/m, release {:e} J",
        kt.k,
        kq.k,
        st.ks,
        t.energy_difference()
    );
    let e_in = 0.5;
    let a = summary(
        &q,
        &air(),
        M,
        FitRange::default(),
        Some(e_in),
        Some(0.1),
        false,
    )
    .unwrap();
    let b = summary(
        &t,
        &air(),
        M,
        FitRange::default(),
        Some(e_in),
        Some(0.1),
        false,
    )
    .unwrap();
    for (x, y) in [
        (a.c0_shells_per_s, b.c0_shells_per_s),
        (a.E_min_J, b.E_min_J),
        (a.c_shells_per_s.unwrap(), b.c_shells_per_s.unwrap()),
        (a.w_shells.unwrap(), b.w_shells.unwrap()),
        (a.N_stop.unwrap(), b.N_stop.unwrap()),
    ] {
        assert_relative_eq!(x, y, max_relative = 1e-5);
    }
    // work coupling with a tabulated dV: still close to the analytic value
    let work = AirSpring::tube(R, L_T, P_ATM, Coupling::Work).unwrap();
    let wq = fit_k(&q, &work, FitRange::default()).unwrap();
    let wt = fit_k(&t, &work, FitRange::default()).unwrap();
    assert_relative_eq!(wt.k, wq.k, max_relative = 1e-6);
}

#[test]
fn summary_without_energy_or_below_emin() {
    let l = quartic();
    let s = summary(&l, &air(), M, FitRange::default(), None, None, false).unwrap();
    assert!(s.E_in_J.is_none() && s.c_shells_per_s.is_none() && s.N_stop.is_none());
    assert!(!s.no_wave);
    let low = 0.5 * s.E_min_J;
    let s = summary(
        &l,
        &air(),
        M,
        FitRange::default(),
        Some(low),
        Some(0.1),
        false,
    )
    .unwrap();
    assert!(s.no_wave);
    assert!(s.message.as_deref().unwrap().contains("no wave"));
    assert!(s.c_shells_per_s.is_none() && s.w_shells.is_none());
    assert!(s.E_damped_J.is_none() && s.N_stop.is_none());
    assert_eq!(s.beta_kg_per_s, Some(0.1));
    // undamped
    let s = summary(
        &l,
        &air(),
        M,
        FitRange::default(),
        Some(0.5),
        Some(0.0),
        false,
    )
    .unwrap();
    assert_eq!(s.N_stop, Some(f64::INFINITY));
    assert_eq!(s.N_stop_small_c, Some(f64::INFINITY));
    assert_eq!(s.E_damped_J, Some(0.0));
    assert!(s.message.as_deref().unwrap().contains("never stops"));
    // bad inputs
    for (m, e, b, name) in [
        (0.0, None, None, "m"),
        (M, Some(-1.0), None, "e_in"),
        (M, Some(0.5), Some(-0.1), "beta"),
    ] {
        let err = summary(&l, &air(), m, FitRange::default(), e, b, false).unwrap_err();
        assert!(
            matches!(err, TheoryError::InvalidParameter { name: n, .. } if n == name),
            "{err}"
        );
    }
}

#[test]
fn biased_landscape_needs_allow_asymmetric() {
    let l = Landscape::from_spec(
        "biased:ks=250,h=0.015,a=1.1e-3,release=1mJ,polarity=forward",
        None,
        Interpolation::Spline,
    )
    .unwrap();
    let err = summary(&l, &air(), M, FitRange::default(), None, None, false).unwrap_err();
    match &err {
        TheoryError::Asymmetric { release, barrier } => {
            assert_relative_eq!(*release, -1e-3, max_relative = 1e-9);
            assert!(*barrier > 0.0);
        }
        other => panic!("{other}"),
    }
    assert!(err.to_string().contains("allow_asymmetric"));
    let s = summary(&l, &air(), M, FitRange::default(), None, None, true).unwrap();
    assert_relative_eq!(s.release_J, -1e-3, max_relative = 1e-9);
    assert!(s.ks_N_per_m > 0.0);
}
