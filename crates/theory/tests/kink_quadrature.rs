//! The closed forms of the kink checked against a numerically built tanh
//! kink: derivatives by 5-point finite differences of the profile, energy
//! by the landscape crate's quartic, integrals by adaptive Gauss-Kronrod.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use approx::assert_relative_eq;
use landscape::{Interpolation, Landscape};
use theory::numerics::integrate;
use theory::KinkModel;

const H: f64 = 0.015;
const M: f64 = 0.03;
const K: f64 = 4193.0;
const KS: f64 = 250.0;

fn quartic() -> Landscape {
    Landscape::from_spec(
        "quartic:ks=250,h=0.015,a=1.1e-3",
        None,
        Interpolation::Spline,
    )
    .unwrap()
}

fn model() -> KinkModel {
    KinkModel::new(K, KS, M, H).unwrap()
}

/// The kink profile `u(x~, t) = H [1 + tanh((x~ - c t)/w)]`.
fn profile(c: f64, w: f64) -> impl Fn(f64, f64) -> f64 {
    move |x: f64, t: f64| H * (1.0 + ((x - c * t) / w).tanh())
}

/// 5-point first derivative.
fn d1(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x - 2.0 * h) - 8.0 * f(x - h) + 8.0 * f(x + h) - f(x + 2.0 * h)) / (12.0 * h)
}

/// 5-point second derivative.
fn d2(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (-f(x - 2.0 * h) + 16.0 * f(x - h) - 30.0 * f(x) + 16.0 * f(x + h) - f(x + 2.0 * h))
        / (12.0 * h * h)
}

#[test]
fn kink_energy_matches_quadrature() {
    let km = model();
    let land = quartic();
    let c0 = km.c0();
    for b in [0.0, 0.2, 0.5, 0.8, 0.95] {
        let c = b * c0;
        let w = km.width(c).unwrap();
        let u = profile(c, w);
        let t = 0.37;
        let centre = c * t;
        // finite-difference steps: in x~ a fraction of w, in t the matching time
        let hx = 2e-3 * w;
        let ht = if c > 0.0 { hx / c } else { 1e-6 };
        let density = |x: f64| {
            let ux = d1(|x| u(x, t), x, hx);
            let ut = d1(|s| u(x, s), t, ht);
            0.5 * M * ut * ut + 0.5 * K * ux * ux + land.energy(u(x, t))
        };
        let span = 40.0 * w;
        let q = integrate(density, centre - span, centre + span, 1e-13, 0.0, 2000).unwrap();
        let e = km.energy(c).unwrap();
        assert_relative_eq!(q.value, e, max_relative = 1e-10);
    }
}

#[test]
fn tanh_kink_solves_the_continuum_equation() {
    let km = model();
    let land = quartic();
    let c0 = km.c0();
    for b in [0.0, 0.3, 0.7, 0.9] {
        let c = b * c0;
        let w = km.width(c).unwrap();
        let u = profile(c, w);
        let t = 0.1;
        let hx = 1e-2 * w;
        let ht = if c > 0.0 { hx / c } else { 1e-5 };
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in -40..=40 {
            let x = c * t + 0.1 * w * i as f64;
            let utt = d2(|s| u(x, s), t, ht);
            let uxx = d2(|y| u(y, t), x, hx);
            let force = land.force(u(x, t)) / M;
            let residual = utt + force - c0 * c0 * uxx;
            worst = worst.max(residual.abs());
            scale = scale.max(force.abs()).max((c0 * c0 * uxx).abs());
        }
        assert!(worst < 1e-7 * scale, "c/c0 = {b}: {worst:e} vs {scale:e}");
        // a wrong width leaves a residual of order the terms themselves
        let uw = profile(c, 1.1 * w);
        let x = c * t + 0.5 * w;
        let r =
            d2(|s| uw(x, s), t, ht) + land.force(uw(x, t)) / M - c0 * c0 * d2(|y| uw(y, t), x, hx);
        assert!(r.abs() > 1e-2 * scale);
    }
}

#[test]
fn dissipated_energy_matches_quadrature_and_not_the_published_form() {
    let km = model();
    let beta = 0.1;
    for b in [0.1, 0.5, 0.9] {
        let c = b * km.c0();
        let w = km.width(c).unwrap();
        let u = profile(c, w);
        let x = 3.0;
        let ht = 2e-3 * w / c;
        let power = |t: f64| {
            let ut = d1(|s| u(x, s), t, ht);
            beta * ut * ut
        };
        let (t_pass, span) = (x / c, 40.0 * w / c);
        let q = integrate(power, t_pass - span, t_pass + span, 1e-13, 0.0, 2000).unwrap();
        let ours = km.e_damped(c, beta).unwrap();
        assert_relative_eq!(q.value, ours, max_relative = 1e-10);
        assert_relative_eq!(
            km.e_damped_published(c, beta).unwrap() / q.value,
            3.0,
            max_relative = 1e-10
        );
    }
}

#[test]
fn energy_is_increasing_and_emin_is_its_value_at_rest() {
    let km = model();
    assert_relative_eq!(km.energy(0.0).unwrap(), km.e_min(), max_relative = 1e-15);
    let n = 1000;
    let mut prev = 0.0;
    for i in 0..n {
        let c = km.c0() * i as f64 / n as f64;
        let s = km.energy_slope(c).unwrap();
        assert!(s >= 0.0);
        let e = km.energy(c).unwrap();
        assert!(e >= prev);
        prev = e;
    }
}
