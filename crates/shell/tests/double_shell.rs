#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The double shell of spec 1.2 on a coarse mesh: the glued flat state is
//! an equilibrium, the two stable states are mirror images with equal
//! energies, and the up state is a dome of about the single shell's height.

use shell::mesh::shell::ShellMeshParams;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::solver::NewtonParams;

fn coarse() -> DoubleShellParams {
    DoubleShellParams {
        mesh: ShellMeshParams {
            n_along: 16,
            n_through: 2,
            grading: 0.0,
            ..ShellMeshParams::default()
        },
        ..DoubleShellParams::default()
    }
}

#[test]
fn flat_state_is_an_equilibrium_and_the_stable_states_are_mirror_images() {
    let mut d = DoubleShell::new(coarse()).unwrap();
    let pressure = d.problem.clone().with_pressure_control();
    let flat = pressure.evaluate(&d.flat_state, 0.0, false).unwrap();
    // each half's flattening reaction cancels its mirror's at the bond
    assert!(pressure.residual_norm(&flat.residual) < 1e-8);
    assert!(flat.energy > 0.0, "the glued body is prestressed");
    let (up, down, _) = d.stable_states(&NewtonParams::default()).unwrap();
    let h = d.params.profile.height;
    let hd = d.half_travel();
    assert!(hd > 0.8 * h && hd < 1.05 * h, "H_d = {hd}");
    assert!((d.pole_height(&down) + hd).abs() < 1e-9 * h);
    let (eu, ed) = (d.energy(&up).unwrap(), d.energy(&down).unwrap());
    assert!((eu - ed).abs() < 1e-12 * eu, "U_up {eu}, U_down {ed}");
    // both are equilibria at p = 0, below the flat state
    for s in [&up, &down] {
        let ev = pressure.evaluate(s, 0.0, false).unwrap();
        assert!(pressure.residual_norm(&ev.residual) < 1e-8);
        assert!(ev.energy < flat.energy);
    }
}

#[test]
fn bad_input_is_refused() {
    let mut p = coarse();
    p.shear_modulus = -1.0;
    assert!(DoubleShell::new(p).is_err());
}
