//! The rim resting on a rigid base ([`shell::RimSupport::RimOnBase`]):
//! the penalty's residual and tangent against finite differences, the
//! rim kept on the base under suction (where the free rim of
//! `OuterEdgeClamped` sags through it) with a negligible penetration, and
//! lifting off under pressure. Coarse mesh (16 x 2).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::mesh::shell::{names, ShellMeshParams};
use shell::solver::{newton, NewtonParams};
use shell::{RimSupport, SingleShell, SingleShellParams, State};

fn shell(support: RimSupport) -> SingleShell {
    SingleShell::new(SingleShellParams {
        mesh: ShellMeshParams {
            n_along: 16,
            n_through: 2,
            ..ShellMeshParams::default()
        },
        support,
        ..SingleShellParams::default()
    })
    .unwrap()
}

/// Lowest and highest `z` of the rim's bottom face (m).
fn rim_bottom_range(s: &SingleShell, st: &State) -> (f64, f64) {
    let mesh = &s.problem.mesh;
    mesh.node_set(names::RIM_BOTTOM)
        .iter()
        .map(|&n| mesh.nodes[n][1] + st.displacement[n][1])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
            (lo.min(z), hi.max(z))
        })
}

#[test]
fn the_contact_penalty_matches_finite_differences() {
    let s = shell(RimSupport::RimOnBase);
    let p = &s.problem;
    let contact = p.base_contact().unwrap();
    assert!(contact.nodes.len() > 4 && contact.weights.iter().all(|&w| w >= 0.0));
    let n = p.unknowns();
    // a small displacement that pushes some rim nodes below the base and
    // lifts others, none of them at z = 0 exactly
    let dx: Vec<f64> = (0..n)
        .map(|i| 2e-5 * ((i as f64) * 0.77 + 0.3).sin())
        .collect();
    let st = p.update(&p.reference_state(), &dx, 1.0);
    let (lo, hi) = rim_bottom_range(&s, &st);
    assert!(lo < -1e-6 && hi > 1e-6, "rim between {lo} and {hi}");
    let target = p.cavity_volume(&st);
    let ev = p.evaluate(&st, target, true).unwrap();
    let k = ev.tangent.unwrap().to_dense();
    // only the rim's z dofs carry the penalty; check their rows and columns
    let h = 1e-10;
    let mut checked = 0;
    for &node in &contact.nodes {
        let Some(j) = (0..n).find(|&j| {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let moved = p.update(&st, &e, 1.0);
            (moved.displacement[node][1] - st.displacement[node][1]).abs() > 0.5
        }) else {
            continue; // the clamped edge
        };
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let gp = p.evaluate(&p.update(&st, &e, h), target, false).unwrap();
        let gm = p.evaluate(&p.update(&st, &e, -h), target, false).unwrap();
        let scale = k[(j, j)].abs().max(1.0);
        for i in 0..n {
            let fd = (gp.residual[i] - gm.residual[i]) / (2.0 * h);
            assert!(
                (fd - k[(i, j)]).abs() < 1e-5 * scale,
                "K({i},{j}) = {} vs fd {fd}",
                k[(i, j)]
            );
        }
        // G_j = dE/du_j - p dV/du_j (volume control, the multiplier fixed)
        let fd_g =
            (gp.energy - gm.energy - st.cavity_pressure * (gp.volume - gm.volume)) / (2.0 * h);
        assert!(
            (fd_g - ev.residual[j]).abs() < 1e-4 + 1e-5 * ev.residual[j].abs(),
            "G({j}) = {} vs fd {fd_g}",
            ev.residual[j]
        );
        checked += 1;
    }
    assert!(checked > 4, "checked {checked} rim dofs");
}

#[test]
fn the_rim_stays_on_the_base_under_suction_and_lifts_under_pressure() {
    let on_base = shell(RimSupport::RimOnBase);
    let free = shell(RimSupport::OuterEdgeClamped);
    let t = on_base.params.profile.thickness;
    let solve = |s: &SingleShell, dv: f64| {
        let p = &s.problem;
        let mut st = p.reference_state();
        let v0 = p.cavity_volume(&st);
        // a few load steps
        for k in 1..=8 {
            let (next, _, _) =
                newton(p, &st, v0 + dv * k as f64 / 8.0, &NewtonParams::default()).unwrap();
            st = next;
        }
        st
    };
    // suction: the free rim sags through the base plane, the resting rim does not
    let dv = -2e-6;
    let (lo_free, _) = rim_bottom_range(&free, &solve(&free, dv));
    let st = solve(&on_base, dv);
    let (lo, _) = rim_bottom_range(&on_base, &st);
    assert!(lo_free < -1e-4, "free rim lowest z {lo_free}");
    assert!(st.cavity_pressure < 0.0);
    // the penalty's effect: a ten times stiffer base changes the pressure
    // by a negligible amount, and the penetration stays far below T
    let pen = on_base.problem.base_penetration(&st);
    assert!(pen < 1e-4 * t, "penetration {pen} m");
    assert!(lo > -1e-4 * t, "resting rim lowest z {lo}");
    let k = on_base.problem.base_contact().unwrap().stiffness;
    let mut stiffer = on_base.clone();
    stiffer.problem = stiffer
        .problem
        .clone()
        .with_base_contact(names::RIM_BOTTOM, names::CAVITY_WITH_RIM, 10.0 * k)
        .unwrap();
    let st10 = solve(&stiffer, dv);
    let rel = (st10.cavity_pressure / st.cavity_pressure - 1.0).abs();
    println!(
        "p = {:.4} Pa (k), {:.4} Pa (10 k); penetration {pen:.3e} m, {:.3e} m",
        st.cavity_pressure,
        st10.cavity_pressure,
        stiffer.problem.base_penetration(&st10)
    );
    assert!(
        rel < 1e-4,
        "pressure changes by {rel} with a 10x stiffer base"
    );
    // pressure: the rim lifts off the base (no pull back)
    let st = solve(&on_base, 2e-6);
    let (_, hi) = rim_bottom_range(&on_base, &st);
    assert!(st.cavity_pressure > 0.0);
    assert!(hi > 1e-5, "the rim does not lift: highest z {hi}");
    assert_eq!(on_base.problem.base_penetration(&st), 0.0);
}
