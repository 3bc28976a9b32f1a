#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The tunable shell of spec 1.3 on a coarse mesh: without water its two
//! stable states are mirror images with equal energies (a symmetric
//! landscape); water in cavity 2, the side the natural state bulges into,
//! raises the natural state's energy above the inverted one's (the
//! inversion releases energy); the surfaces never overlap by more than the
//! contact penalty allows.

use shell::mesh::shell::ShellMeshParams;
use shell::shells::{TunableShell, TunableShellParams};
use shell::solver::NewtonParams;

fn coarse(prefill2: f64) -> TunableShellParams {
    let mut p = TunableShellParams::default();
    p.double.mesh = ShellMeshParams {
        n_along: 12,
        n_through: 2,
        grading: 0.0,
        ..ShellMeshParams::default()
    };
    p.prefill = [0.0, prefill2];
    p
}

#[test]
fn empty_cavities_give_mirror_states_and_water_biases_them() {
    let mut t = TunableShell::new(coarse(0.0)).unwrap();
    let (nat, inv, _) = t.stable_states(&NewtonParams::default()).unwrap();
    let (e_nat, e_inv) = (t.energy(&nat).unwrap(), t.energy(&inv).unwrap());
    assert!((e_nat - e_inv).abs() < 1e-9 * e_nat, "{e_nat} vs {e_inv}");
    let (h_nat, h_inv) = (t.pole_height(&nat), t.pole_height(&inv));
    assert!(h_nat > 0.5 * t.params.double.profile.height, "pole {h_nat}");
    assert!((h_nat + h_inv).abs() < 1e-9, "{h_nat} vs {h_inv}");
    let p = t.cavity_pressures(&nat);
    // the natural state compresses the air above it and expands the air below
    assert!(p[1] > 0.0 && p[0] < 0.0, "{p:?}");
    for s in [&nat, &inv] {
        assert!(t.penetration(s, 1e-7).is_none());
    }
    // 5 ml of water in cavity 2
    let mut w = TunableShell::new(coarse(5e-6)).unwrap();
    let (nat5, inv5, _) = w.stable_states(&NewtonParams::default()).unwrap();
    let (e_nat5, e_inv5) = (w.energy(&nat5).unwrap(), w.energy(&inv5).unwrap());
    assert!(e_nat5 > e_nat, "water raises the natural state's energy");
    assert!(
        e_nat5 - e_inv5 > 0.1 * (e_nat5 - e_nat),
        "the inversion releases energy"
    );
    let v2 = w.problem.sealed_volume(1, &nat5);
    let sealed = w.problem.sealed_cavities()[1].air_volume;
    assert!(v2 > sealed, "the water inflates cavity 2: {v2} vs {sealed}");
    for s in [&nat5, &inv5] {
        assert!(w.penetration(s, 1e-7).is_none());
    }
}

#[test]
fn the_outer_cap_tilts_under_suction_before_the_double_shell_moves() {
    // the empty stack (12 x 2), volume drawn from the outer cavity: stable
    // to n = 1, 2 at the natural state, unstable to n = 1 (the soft outer
    // cap tilting; contacts in the harmonic tangents) by -3.5 ml, while
    // the double shell's pole has moved by under 2 mm (docs/fe.md: from
    // -2.46 ml, 0.57 of the pressure minimum, on the default mesh)
    let mut t = TunableShell::new(coarse(0.0)).unwrap();
    let (nat, _, _) = t.stable_states(&NewtonParams::default()).unwrap();
    let p = &t.problem;
    let v0 = p.cavity_volume(&nat);
    let scan =
        |s: &shell::State, target: f64| shell::harmonics::harmonic_scan(p, s, target, 2).unwrap();
    assert!(scan(&nat, v0).iter().all(|(_, i)| i.negative == 0));
    // volume steps from the natural state, halved where Newton fails
    let target = v0 - 3.5e-6;
    let (mut state, mut v, mut dv) = (nat.clone(), v0, -0.1e-6);
    let mut onset = None;
    while v > target {
        let next = (v + dv).max(target);
        match shell::solver::newton(p, &state, next, &NewtonParams::default()) {
            Ok((s, _, _)) => {
                state = s;
                v = next;
                if onset.is_none() && scan(&state, v)[0].1.negative > 0 {
                    onset = Some(v - v0);
                }
            }
            Err(e) => {
                dv *= 0.5;
                assert!(dv.abs() > 1e-10, "stuck at {v}: {e}");
            }
        }
    }
    assert!(
        state.cavity_pressure < 0.0,
        "suction: {}",
        state.cavity_pressure
    );
    let moved = (t.pole_height(&state) - t.pole_height(&nat)).abs();
    assert!(moved < 2e-3, "the double shell's pole moved {moved}");
    let inertia = scan(&state, target);
    assert!(inertia[0].1.negative >= 1, "n = 1: {:?}", inertia[0]);
    let onset = onset.expect("an onset");
    eprintln!("n = 1 from dV = {:.3} ml", onset * 1e6);
    assert!(onset < -1.5e-6, "n = 1 from {onset}");
}
