//! The continuum kink theory against the array model (spec section 5).
//!
//! Measured with the stand-in landscape (N = 500, beta = 0, L_t = 28 mm,
//! kink-consistent k fit): for E_in/E_min between about 1.3 and 2.4 the
//! discrete speed is 1.5-3 % above the exactly solved continuum speed and
//! the width within 5 %. Closer to E_min the widths agree to 0.4 % but the
//! speed, which varies like sqrt(E_in/E_min - 1) there, deviates by 10 % to
//! 200 %: E_in/E_min = 1.001 still launches a 45 shells/s kink. This test
//! pins the regime where the theory holds and the deviation where it does
//! not.
//!
//! The kink with the exact air spring (`theory::NonlinearKink`, no fitted
//! k or k_s) removes most of that deviation, and with the lattice's rest
//! energy (`theory::lattice_rest_kink`) the speeds agree to 0.3 % down to
//! E_in = E_min (docs/model.md).
#![allow(clippy::unwrap_used)]

use shellwave::studies::kink_point;

#[test]
fn speed_and_width_match_the_continuum_away_from_e_min() {
    for f in [60.0, 90.0] {
        let p = kink_point("builtin:paper-standin", 0.028, f, 0.0, 500).unwrap();
        let ratio = p.E_in_J / p.E_min_J;
        let (c, ct) = (p.c_discrete.unwrap(), p.c_theory.unwrap());
        let (w, wt) = (p.w_discrete.unwrap(), p.w_theory.unwrap());
        println!("f = {f}: E_in/E_min = {ratio:.3}, c = {c:.2} vs {ct:.2}, w = {w:.3} vs {wt:.3}");
        assert!(
            ratio > 1.3,
            "this drive rate should be well above E_min ({ratio})"
        );
        assert!((c / ct - 1.0).abs() < 0.03, "speed {c} vs continuum {ct}");
        assert!((w / wt - 1.0).abs() < 0.05, "width {w} vs continuum {wt}");
        let (cn, cl) = (p.c_nonlinear.unwrap(), p.c_lattice.unwrap());
        println!(
            "f = {f}: exact gas {:+.3} %, lattice {:+.3} %",
            100.0 * (c / cn - 1.0),
            100.0 * (c / cl - 1.0)
        );
        assert!((c / cn - 1.0).abs() < 0.01, "speed {c} vs exact gas {cn}");
        assert!((c / cl - 1.0).abs() < 0.01, "speed {c} vs lattice {cl}");
    }
}

#[test]
fn near_e_min_the_deviation_is_measured_not_hidden() {
    let p = kink_point("builtin:paper-standin", 0.028, 18.0, 0.0, 500).unwrap();
    let ratio = p.E_in_J / p.E_min_J;
    let c = p.c_discrete.unwrap();
    // the continuum speed exists (E_in > E_min) but is well below the
    // discrete one: the discrete array's threshold energy is lower
    let ct = p.c_theory.unwrap();
    println!("f = 18: E_in/E_min = {ratio:.4}, c = {c:.2} vs continuum {ct:.2}");
    assert!(ratio > 1.0 && ratio < 1.05);
    assert!(c > 1.1 * ct, "expected the documented deviation near E_min");
    // the width still agrees: the profile is the continuum tanh
    let (w, wt) = (p.w_discrete.unwrap(), p.w_theory.unwrap());
    assert!((w / wt - 1.0).abs() < 0.05, "width {w} vs {wt}");
    // the exact-gas kink is within 3 % here, with the lattice's rest
    // energy within 0.3 % (measured -0.22 %)
    let (cn, cl) = (p.c_nonlinear.unwrap(), p.c_lattice.unwrap());
    println!(
        "exact gas {cn:.2} ({:+.3} %), lattice {cl:.2} ({:+.3} %)",
        100.0 * (c / cn - 1.0),
        100.0 * (c / cl - 1.0)
    );
    assert!((c / cn - 1.0).abs() < 0.03, "speed {c} vs exact gas {cn}");
    assert!((c / cl - 1.0).abs() < 0.003, "speed {c} vs lattice {cl}");
}

/// At E_in within 0.1 % of E_min even the exact-gas continuum is 7 % slow:
/// the lattice kink at rest carries 0.1 % less energy (about
/// E_min / (30 w0^2)), and near E_min that fixes the speed. With the
/// lattice's rest energy the deviation is 0.2 %.
#[test]
fn at_e_min_the_lattice_rest_energy_decides_the_speed() {
    let p = kink_point("builtin:paper-standin", 0.028, 8.0, 0.0, 500).unwrap();
    let ratio = p.E_in_J / p.E_min_J;
    let c = p.c_discrete.unwrap();
    let (cn, cl) = (p.c_nonlinear.unwrap(), p.c_lattice.unwrap());
    println!(
        "f = 8: E_in/E_min = {ratio:.4}, c = {c:.2}, exact gas {cn:.2}, lattice {cl:.2} ({:+.3} %)",
        100.0 * (c / cl - 1.0)
    );
    assert!(ratio < 1.002);
    assert!(c / cn - 1.0 > 0.03, "the documented deviation: {c} vs {cn}");
    assert!((c / cl - 1.0).abs() < 0.003, "speed {c} vs lattice {cl}");
    let (el, en) = (p.E_min_lattice_J.unwrap(), p.E_min_nonlinear_J.unwrap());
    assert!(el < en && en < p.E_min_J, "{el} {en} {}", p.E_min_J);
}
