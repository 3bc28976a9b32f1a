//! Stability against non-axisymmetric modes (issue 19): the harmonic
//! tangents `K_n` ([`shell::harmonics`]) on the two classical cases of the
//! issue.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::analysis::analyse_double;
use shell::harmonics::{harmonic_inertia, harmonic_modes, harmonic_scan, harmonic_tangent};
use shell::mesh::sphere::spherical_shell_quarter;
use shell::reference::ThickSphere;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::solver::ldlt::SparseLblt;
use shell::solver::newton;
use shell::stability::restricted_eigen;
use shell::verification::harmonic::{thin_sphere, thin_sphere_critical};
use shell::{AnalysisParams, NeoHookean, Problem};

#[test]
fn a_thick_sphere_stays_stable_for_every_harmonic_up_to_its_pressure_maximum() {
    // B/A = 1.5 under volume-controlled inflation (Haughton and Ogden 1978:
    // the first bifurcation comes after the pressure maximum); quarter
    // model, modes symmetric about the equator
    let sphere = ThickSphere {
        inner: 1.0,
        outer: 1.5,
        shear_modulus: 1.0,
    };
    let (a_peak, _) = sphere.peak();
    let mesh = spherical_shell_quarter(1.0, 1.5, 3, 12).unwrap();
    let p = Problem::new(
        mesh,
        NeoHookean::new(1.0),
        &[("axis", 0), ("symmetry", 1)],
        "inner",
    )
    .unwrap();
    let v0 = p.cavity_volume(&p.reference_state());
    let mut state = p.reference_state();
    for k in 1..=6 {
        let a = 1.0 + (a_peak - 1.0) * 0.95 * k as f64 / 6.0;
        let target = v0 + 0.5 * sphere.volume_change(a);
        let (s, _, _) = newton(&p, &state, target, &Default::default()).unwrap();
        state = s;
        let scan = harmonic_scan(&p, &state, target, 12).unwrap();
        let negatives: Vec<(usize, usize, usize)> =
            scan.iter().map(|(n, i)| (*n, i.negative, i.zero)).collect();
        eprintln!("a/A = {a:.4}: (n, negative, zero) {negatives:?}");
        // n = 1 holds the rigid translation across the axis: one zero mode
        // (counted zero or, at round-off, on either side) and no other
        for (n, i) in &scan {
            let allowed = usize::from(*n == 1);
            assert!(
                i.negative <= allowed && i.negative + i.zero <= allowed.max(1),
                "a/A = {a}: harmonic {n} has {} negative modes",
                i.negative
            );
        }
    }
}

#[test]
fn a_thin_sphere_buckles_at_the_classical_pressure_in_every_harmonic() {
    // T/R = 0.02 (R the mid-surface radius), external follower pressure on
    // the outer surface: p_cr = 4 mu (T/R)^2 for an incompressible sphere,
    // the mode degenerate in n up to l_cr ~ 12. Measured: +2.98 % for n = 2,
    // 4 and 8 alike (the degeneracy, to 1e-4), on 1 x 64 as on 1 x 128 and
    // 2 x 64 (+2.86 %); at T/R = 0.01, +1.89 %: the thin-shell formula's
    // error at finite thickness, not the mesh's
    let (p, p_cr) = thin_sphere().unwrap();
    for n in [0, 2, 4, 8] {
        let pc = thin_sphere_critical(&p, n, 0.5 * p_cr, 1.5 * p_cr).unwrap();
        eprintln!(
            "n = {n}: critical external pressure {pc:.6e} mu, classical {p_cr:.6e} ({:+.2} %)",
            100.0 * (pc / p_cr - 1.0)
        );
        assert!(
            (pc / p_cr - 1.0).abs() < 0.03,
            "n = {n}: {pc} against {p_cr}"
        );
    }
}

#[test]
fn the_unstable_harmonic_modes_match_the_dense_eigenproblem() {
    // the thin sphere above its classical pressure: harmonic 4 has a few
    // negative modes; the subspace iteration on the sparse factor must find
    // the inertia's count, the dense restricted eigenvalues and a global
    // (not mesh-scale) shape
    let (p, p_cr) = thin_sphere().unwrap();
    let p_ext = 1.1 * p_cr;
    let (s, _, _) = newton(&p, &p.reference_state(), -p_ext, &Default::default()).unwrap();
    let n = 4;
    let inertia = harmonic_inertia(&p, &s, -p_ext, n, &mut SparseLblt::default()).unwrap();
    assert!(inertia.negative > 0, "harmonic {n} stable at 1.1 p_cr");
    let modes = harmonic_modes(&p, &s, -p_ext, n, inertia.negative).unwrap();
    assert_eq!(modes.len(), inertia.negative);
    let (k, n_free) = harmonic_tangent(&p, &s, -p_ext, n).unwrap();
    let mut dense = faer::Mat::<f64>::zeros(k.size, k.size);
    for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
        dense[(i, j)] += v;
    }
    let (values, _) = restricted_eigen(&dense, k.size - n_free).unwrap();
    for (m, lam) in modes.iter().zip(&values) {
        eprintln!(
            "n = {n}: subspace {:.9e}, dense {lam:.9e}, residual {:.1e}, participation {:.3}",
            m.eigenvalue, m.residual, m.participation
        );
        assert!(
            (m.eigenvalue - lam).abs() < 1e-6 * lam.abs(),
            "{} vs {lam}",
            m.eigenvalue
        );
        assert!(m.residual < 1e-5, "residual {}", m.residual);
        assert!(!m.local, "participation {}", m.participation);
    }
}

#[test]
fn the_array_shell_tilts_before_its_pressure_limit_and_its_saddle_is_not_a_3d_saddle() {
    // the array's double shell (H = 15 mm, T = 2 mm per half) on 16 x 2:
    // the volume path goes unstable to the global n = 1 mode just before
    // the pressure minimum (within 1 % in p; -5.68 ml against -6.00 ml on
    // 0.04 ml steps, example harmonic_limit) and stays so through the
    // saddle; the stable states are stable to every n <= 12
    let mut p = DoubleShellParams::default();
    p.mesh.n_along = 16;
    p.mesh.n_through = 2;
    let mut shell = DoubleShell::new(p).unwrap();
    let params = AnalysisParams {
        mep: false,
        harmonics: 12,
        ..AnalysisParams::default()
    };
    let a = analyse_double(&mut shell, &params).unwrap().analysis;
    assert_eq!(a.harmonics_checked, (1..=12).collect::<Vec<_>>());
    let first = a.first_nonaxisymmetric_instability.expect("an instability");
    eprintln!("{first:?}; p_min {:?}", a.p_min_pa);
    assert_eq!(first.n, 1);
    assert!(!first.mesh_scale && first.participation > 0.1);
    assert_eq!(first.leg, 0);
    let p_min = a.p_min_pa.unwrap();
    assert!(
        (first.p_pa / p_min - 1.0).abs() < 0.01,
        "{} vs {p_min}",
        first.p_pa
    );
    assert_eq!(a.barrier_saddle_3d, Some(false));
    for s in &a.stationary {
        let h = s.unstable_harmonics.as_ref().unwrap();
        match s.kind {
            shell::analysis::StationaryKind::Minimum => assert!(h.is_empty(), "{h:?}"),
            _ => assert!(h.iter().any(|x| x.n == 1 && x.global == Some(1)), "{h:?}"),
        }
    }
}
