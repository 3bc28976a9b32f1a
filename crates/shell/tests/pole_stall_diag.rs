//! Diagnostic of the pole-control stall (run with --ignored, release).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::continuation::trace_displacement_controlled;
use shell::solver::LinearSystemSolver;
use shell::{DisplacementControlParams, SingleShell, SingleShellParams};

#[test]
#[ignore]
fn stall_newton_history() {
    let shell = SingleShell::new(SingleShellParams::default()).unwrap();
    let problem = shell.pole_problem().unwrap();
    let params = DisplacementControlParams::for_span(30e-3);
    let path =
        trace_displacement_controlled(&problem, &problem.reference_state(), 0.0, -30e-3, &params)
            .unwrap();
    let st = path.states.last().unwrap().clone();
    let w0 = path.points.last().unwrap().displacement;
    let target = w0 - 2e-6;
    println!("from w = {w0:e} to {target:e}");
    let mut linear = LinearSystemSolver::new(params.newton.linear_solver);
    for (e, name) in [(0usize, "e0"), (1, "e1"), (4, "e4?")] {
        let conn = problem.mesh.elements[e];
        println!("{name}:");
        for &n in conn.iter() {
            let x = problem.mesh.nodes[n];
            let u = st.displacement[n];
            println!(
                "  node {n}: X = ({:.4}, {:.4}) mm, x = ({:.4}, {:.4}) mm",
                x[0] * 1e3,
                x[1] * 1e3,
                (x[0] + u[0]) * 1e3,
                (x[1] + u[1]) * 1e3
            );
        }
        println!("  p = {:?}", st.element_pressure[e]);
    }
    let mut state = st;
    let nf = problem.free_displacements();
    for it in 0..8 {
        let ev = problem.evaluate(&state, target, true).unwrap();
        let norm = problem.residual_norm(&ev.residual);
        let (imax, gmax) = ev
            .residual
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap();
        let disp: f64 = ev.residual[..nf].iter().map(|g| g * g).sum::<f64>().sqrt();
        let pres: f64 = ev.residual[nf..ev.residual.len() - 1]
            .iter()
            .map(|g| g * g)
            .sum::<f64>()
            .sqrt();
        println!(
            "it {it}: norm {norm:e}, |G_u| {disp:e}, |G_p| {pres:e}, G_c {:e}, max at {imax} ({gmax:e})",
            ev.residual.last().unwrap()
        );
        let k = ev.tangent.as_ref().unwrap();
        let rhs: Vec<f64> = ev.residual.iter().map(|g| -g).collect();
        let dx = linear.solve(k, &rhs).unwrap();
        let dmax = dx[..nf].iter().fold(0.0f64, |a, b| a.max(b.abs()));
        println!("   |dx_u|max {dmax:e}");
        let mut alpha = 1.0;
        let mut acc = None;
        for _ in 0..14 {
            let trial = problem.update(&state, &dx, alpha);
            match problem.evaluate(&trial, target, false) {
                Ok(t) => {
                    let tn = problem.residual_norm(&t.residual);
                    println!("   alpha {alpha:e}: {tn:e}");
                    if tn <= (1.0 - 1e-4 * alpha) * norm && acc.is_none() {
                        acc = Some(trial);
                        break;
                    }
                }
                Err(e) => println!("   alpha {alpha:e}: {e}"),
            }
            alpha *= 0.5;
        }
        match acc {
            Some(s) => state = s,
            None => {
                println!("line search failed");
                break;
            }
        }
    }
}

/// Where the inertia first changes on the pole push, and what the mode looks like.
#[test]
#[ignore]
fn first_inertia_change() {
    use shell::stability::{participation_ratio, restricted_eigen, scaled_dense_tangent};
    let shell = SingleShell::new(SingleShellParams::default()).unwrap();
    let problem = shell.pole_problem().unwrap();
    let mut params = DisplacementControlParams::for_span(5e-3);
    params.max_step = 0.1e-3;
    params.initial_step = 0.1e-3;
    let path = shell.trace_pole(-4.6e-3, &params, false).unwrap();
    let raw =
        trace_displacement_controlled(&problem, &problem.reference_state(), 0.0, -4.6e-3, &params)
            .unwrap();
    let mut shown = 0;
    for (p, st) in path.points.iter().zip(&raw.states) {
        let s = shell::stability::state_stability(&problem, st, p.pole_displacement).unwrap();
        if p.pole_displacement > -3.4e-3 {
            continue;
        }
        println!(
            "w {:8.4} mm F {:8.5} N U {:9.6} mJ dV {:8.5} ml  neg {}/{} free {}/{}",
            p.pole_displacement * 1e3,
            p.pole_force,
            p.energy * 1e3,
            p.volume_change * 1e6,
            s.controlled.negative,
            s.controlled.zero,
            s.free.negative,
            s.free.zero
        );
        if (s.controlled.negative > 0 || p.pole_displacement < -3.682e-3) && shown < 1 {
            shown += 1;
            let a = scaled_dense_tangent(&problem, st, p.pole_displacement).unwrap();
            let m = 3 * problem.mesh.elements.len() + 1;
            let (vals, modes) = restricted_eigen(&a, m).unwrap();
            for c in 0..3 {
                let v: Vec<f64> = (0..modes.nrows()).map(|i| modes[(i, c)]).collect();
                let imax = (0..v.len())
                    .max_by(|&i, &j| v[i].abs().total_cmp(&v[j].abs()))
                    .unwrap();
                let node = (0..problem.mesh.nodes.len())
                    .flat_map(|n| (0..2).map(move |k| (n, k)))
                    .find(|&(n, k)| problem.equation(n, k) == Some(imax));
                let x = node.map(|(n, _)| problem.mesh.nodes[n]);
                println!(
                    "   lambda_{c} = {:e}, PR = {:.3}, peak {node:?} at X = {x:?}",
                    vals[c],
                    participation_ratio(&v)
                );
            }
        }
    }
    println!("stopped: {:?}", path.stopped);
}
