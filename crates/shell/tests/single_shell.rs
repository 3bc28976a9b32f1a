//! The fabricated single shell (spec 1.1: R = 25.4, H = 15, T = 2, S = 20 mm,
//! mu = 83 kPa, clamped rim) under a small volume-controlled inflation and
//! deflation (|dV| <= 2 ml, 10 steps each way, no snap-through). Checks
//! the work identity `U = int p d(dV)` (trapezoid rule) along both paths.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::continuation::VolumeControlParams;
use shell::{RimSupport, SingleShell, SingleShellParams, SingleShellPath};

fn trace(sign: f64) -> SingleShellPath {
    let shell = SingleShell::new(SingleShellParams::default()).unwrap();
    let dvs: Vec<f64> = (1..=10).map(|k| sign * 0.2e-6 * k as f64).collect();
    let t = std::time::Instant::now();
    let path = shell
        .trace_volume(&dvs, &VolumeControlParams::default())
        .unwrap();
    println!(
        "{} ({} unknowns), {}: {:?}",
        if sign > 0.0 { "inflation" } else { "deflation" },
        path.unknowns,
        path.support,
        t.elapsed()
    );
    println!("dV [ml]   p [Pa]   u_pole [mm]   U [mJ]   Newton");
    for p in &path.points {
        println!(
            "{:7.3} {:10.3} {:10.5} {:12.6e} {}",
            p.volume_change * 1e6,
            p.pressure,
            p.pole_displacement * 1e3,
            p.energy * 1e3,
            p.newton_iterations
        );
    }
    path
}

/// Trapezoid rule over the whole path within 0.5 % of the final `U`, and
/// composite Simpson (equal volume steps) within 1e-4 of `U` at every
/// second point (p(dV) is visibly curved, so the trapezoid rule alone is
/// O(h^2)-inexact on the first steps: 0.8 % on the first 0.2 ml).
fn check_work_identity(path: &SingleShellPath) {
    assert_eq!(path.support, RimSupport::ClampedRim);
    let pts = &path.points;
    let trapezoid: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (w[0].pressure + w[1].pressure) * (w[1].volume_change - w[0].volume_change))
        .sum();
    let u_end = pts[pts.len() - 1].energy;
    let rel = (trapezoid - u_end).abs() / u_end;
    println!("trapezoid int p dV = {trapezoid:e} J, U = {u_end:e} J, rel. difference {rel:.2e}");
    assert!(rel <= 5e-3, "trapezoid {trapezoid:e} vs U {u_end:e}");
    let mut simpson = 0.0;
    for k in (2..pts.len()).step_by(2) {
        let (a, b, c) = (&pts[k - 2], &pts[k - 1], &pts[k]);
        simpson += (c.volume_change - a.volume_change) / 6.0
            * (a.pressure + 4.0 * b.pressure + c.pressure);
        let rel = (simpson - c.energy).abs() / c.energy;
        assert!(
            rel <= 1e-4,
            "point {k}: Simpson {simpson:e} vs U {:e} ({rel:e})",
            c.energy
        );
    }
    // pinned work count: at most 3 Newton iterations per volume step
    let total: usize = pts.iter().map(|p| p.newton_iterations).sum();
    assert!(total <= 3 * (pts.len() - 1), "{total} Newton iterations");
}

#[test]
fn small_inflation_obeys_work_identity() {
    let path = trace(1.0);
    check_work_identity(&path);
    let last = path.points.last().unwrap();
    assert!(last.pressure > 0.0 && last.pole_displacement > 0.0);
}

#[test]
fn small_deflation_obeys_work_identity() {
    let path = trace(-1.0);
    check_work_identity(&path);
    let last = path.points.last().unwrap();
    assert!(last.pressure < 0.0 && last.pole_displacement < 0.0);
}
