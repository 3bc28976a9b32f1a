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
    println!("H_d = {hd:e} m on 16 x 2");
    // regression pin (14.6240 mm on the default 32 x 4 mesh)
    assert!((hd - 14.4789e-3).abs() < 0.0001e-3, "H_d = {hd}");
    assert!(hd < h);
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

#[test]
fn states_transfer_between_meshes() {
    let mut d = DoubleShell::new(coarse()).unwrap();
    let (up, _, _) = d.stable_states(&NewtonParams::default()).unwrap();
    // onto the same mesh: the identity
    let same = d.transfer(&d, &up).unwrap();
    for (a, b) in same.displacement.iter().zip(&up.displacement) {
        assert!((a[0] - b[0]).abs() < 1e-14 && (a[1] - b[1]).abs() < 1e-14);
    }
    for (a, b) in same.element_pressure.iter().zip(&up.element_pressure) {
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-9 * a[0].abs().max(1.0));
        }
    }
    // onto a finer mesh (1.5 x in each direction): a guess from which
    // Newton at p = 0 lands on the up state there, close to the coarse one
    let mut p = coarse();
    p.mesh.n_along = 24;
    p.mesh.n_through = 3;
    let fine = DoubleShell::new(p).unwrap();
    let guess = fine.transfer(&d, &up).unwrap();
    // the pole node sits at a node of both meshes: interpolated exactly
    let at = |m: &DoubleShell, st: &shell::State, n: usize| {
        let (x, u) = (m.problem.mesh.nodes[n], st.displacement[n]);
        [x[0] + u[0], x[1] + u[1]]
    };
    let (pf, pc) = (at(&fine, &guess, 0), at(&d, &up, 0));
    assert!(
        (pf[1] - pc[1]).abs() < 1e-12 && pf[0].abs() < 1e-15,
        "{pf:?} vs {pc:?}"
    );
    // the cap means differ with the cap's nodes (radius T, whole segments)
    let (hg, hu) = (fine.pole_height(&guess), d.pole_height(&up));
    assert!((hg - hu).abs() < 0.01 * hu, "{hg} vs {hu}");
    let pressure = fine.problem.clone().with_pressure_control();
    let (s, ev, info) = shell::solver::newton(&pressure, &guess, 0.0, &NewtonParams::default())
        .expect("Newton from the transferred state");
    assert!(info.iterations <= 12, "{} iterations", info.iterations);
    let e_coarse = d.energy(&up).unwrap();
    assert!(
        (ev.energy / e_coarse - 1.0).abs() < 0.02,
        "{} vs {e_coarse}",
        ev.energy
    );
    assert!((fine.pole_height(&s) / d.half_travel() - 1.0).abs() < 0.01);
    // a state that is not of the source mesh is refused
    assert!(d.transfer(&fine, &up).is_err(), "state of the wrong mesh");
}

#[test]
fn thickness_continuation_finds_the_up_state_of_bent_guesses() {
    // a shell whose bent guesses work: the continuation from T/2 lands on
    // the same up state
    let mut p = coarse();
    p.profile.thickness = 2.5e-3;
    let mut a = DoubleShell::new(p).unwrap();
    let (up_a, _, _) = a.stable_states(&NewtonParams::default()).unwrap();
    let mut b = DoubleShell::new(p).unwrap();
    let (up_b, down_b, _) = b
        .stable_states_by_thickness(&NewtonParams::default())
        .unwrap();
    let (ea, eb) = (a.energy(&up_a).unwrap(), b.energy(&up_b).unwrap());
    assert!((ea - eb).abs() < 1e-9 * ea, "{ea} vs {eb}");
    assert!((a.half_travel() - b.half_travel()).abs() < 1e-9);
    assert!((b.pole_height(&down_b) + b.half_travel()).abs() < 1e-9);
}

/// The formulation tag comes from the material actually used: a double
/// shell computed with and without the dilatation penalty carries "k10" and
/// "k0", and their stable states differ (the penalty changes the discrete
/// solution).
#[test]
fn formulation_tags_follow_the_material_used() {
    let mut with = DoubleShell::new(coarse()).unwrap();
    let mut without = DoubleShell::new(DoubleShellParams {
        dilatation_penalty: 0.0,
        ..coarse()
    })
    .unwrap();
    assert_eq!(with.params.material().formulation_tag(), "k10");
    assert_eq!(without.params.material().formulation_tag(), "k0");
    assert_eq!(with.problem.material.formulation_tag(), "k10");
    assert_eq!(without.problem.material.formulation_tag(), "k0");
    let (a, _, _) = with.stable_states(&NewtonParams::default()).unwrap();
    let (b, _, _) = without.stable_states(&NewtonParams::default()).unwrap();
    let (ea, eb) = (with.energy(&a).unwrap(), without.energy(&b).unwrap());
    assert!((ea - eb).abs() > 1e-6 * ea, "{ea} vs {eb}");
    let single = shell::SingleShellParams::default();
    assert_eq!(single.material().formulation_tag(), "k10");
}
