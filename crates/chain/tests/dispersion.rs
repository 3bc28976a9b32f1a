//! Small-amplitude motion follows the linearised chain
//! `m u_j'' + U''(0) u_j - k (u_{j+1} - 2 u_j + u_{j-1}) = 0`
//! (spec section 4: the air acts as a restoring spring), with
//! `k = c a p_atm / V0`, `c = A` (paper) or `a` (work coupling), `a = dV'`.
#![allow(clippy::unwrap_used)]

use chain::testing::{published, standin_quartic};
use chain::{simulate, Coupling, Direction, Excitation, InitialState, Outlet, P_ATM};
use std::f64::consts::PI;

/// Time of the first downward zero crossing of shell `j` (a quarter period
/// for a standing mode started at rest), by cubic interpolation of the
/// output grid.
fn quarter_period(t: &[f64], u: &[f64]) -> f64 {
    let k = (1..u.len())
        .find(|&k| u[k - 1] > 0.0 && u[k] <= 0.0)
        .unwrap();
    // secant refinement on a local cubic through 4 points
    let (i0, i1) = (k.saturating_sub(2), (k + 1).min(u.len() - 1));
    let ts = &t[i0..=i1];
    let us = &u[i0..=i1];
    let lag = |x: f64| -> f64 {
        (0..ts.len())
            .map(|a| {
                let mut w = us[a];
                for b in 0..ts.len() {
                    if b != a {
                        w *= (x - ts[b]) / (ts[a] - ts[b]);
                    }
                }
                w
            })
            .sum()
    };
    let (mut lo, mut hi) = (t[k - 1], t[k]);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if lag(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn measured_omega(
    n: usize,
    coupling: Coupling,
    outlet: Outlet,
    mode: &dyn Fn(usize) -> f64,
    probe: usize,
) -> f64 {
    let mut sc = published(n, standin_quartic(), Direction::Forward);
    sc.coupling = coupling;
    sc.outlet = outlet;
    sc.excitation = Excitation::None;
    for s in &mut sc.shells {
        s.damping = 0.0;
    }
    let eps = 1e-7; // m: deep in the linear regime (H = 15 mm)
    sc.initial = Some(InitialState {
        u: (0..n).map(|j| eps * mode(j)).collect(),
        v: vec![0.0; n],
    });
    sc.solver.t_end = 0.02;
    sc.solver.dt_out = Some(2e-5);
    sc.solver.rtol = 1e-11;
    sc.solver.atol = 1e-18;
    let r = simulate(&sc).unwrap();
    let s = r.series.unwrap();
    PI / 2.0 / quarter_period(&s.t, &s.u[probe])
}

#[test]
fn standing_modes_follow_the_linear_dispersion_relation() {
    let (ks, a, m) = (250.0, 1.1e-3, 0.03);
    let area = PI * 0.0254f64.powi(2);
    let v0 = area * 0.028;
    let n = 16;
    for coupling in [Coupling::Paper, Coupling::Work] {
        let c = match coupling {
            Coupling::Paper => area,
            Coupling::Work => a,
        };
        let k = c * a * P_ATM / v0;
        // sealed ends: both end tubes are closed air springs, the modes are
        // sin(j q pi/(N+1)) with omega^2 = (U''(0) + 4 k sin^2(q pi/(2(N+1))))/m
        for q in [1usize, 5, 12] {
            let qn = q as f64 * PI / (n + 1) as f64;
            let mode = move |j: usize| ((j + 1) as f64 * qn).sin();
            let probe = (0..n)
                .max_by(|&x, &y| mode(x).abs().total_cmp(&mode(y).abs()))
                .unwrap();
            let probe = if mode(probe) > 0.0 {
                probe
            } else {
                (0..n).find(|&j| mode(j) > 0.5).unwrap()
            };
            let w = measured_omega(n, coupling, Outlet::Sealed, &mode, probe);
            let w_theory = ((2.0 * ks + 4.0 * k * (qn / 2.0).sin().powi(2)) / m).sqrt();
            let rel = (w - w_theory).abs() / w_theory;
            assert!(
                rel < 1e-5,
                "{coupling:?} q={q}: omega {w} vs {w_theory} ({rel:e})"
            );
        }
        // vented ends: free ends, modes cos((j+1/2) q pi/N),
        // omega^2 = (U''(0) + 4 k sin^2(q pi/(2N)))/m
        let q = 3usize;
        let qn = q as f64 * PI / n as f64;
        let mode = move |j: usize| ((j as f64 + 0.5) * qn).cos();
        let w = measured_omega(n, coupling, Outlet::Vented, &mode, 0);
        let w_theory = ((2.0 * ks + 4.0 * k * (qn / 2.0).sin().powi(2)) / m).sqrt();
        let rel = (w - w_theory).abs() / w_theory;
        assert!(
            rel < 1e-5,
            "{coupling:?} vented: omega {w} vs {w_theory} ({rel:e})"
        );
        // the coupling restores: a higher wavenumber oscillates faster
        assert!(k > 0.0);
    }
}
