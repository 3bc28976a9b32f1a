//! The path-consistent mass of the array's double shell (issue 20): along
//! its volume-controlled natural branch and along its pole-controlled path,
//! `M_u = dx^T M dx / du^2` (twice the shell's kinetic energy per unit pole
//! speed squared if it moved along the path) (`M` the consistent mass, the
//! density making the whole shell, flange included, weigh 30 g as in the
//! chain), and `M_V = dx^T M dx / dV^2`, per unit rate of swept volume.
//! The 1-DOF chain puts a constant 30 g at the pole.
//!
//! `cargo run --release -p shell --example path_mass -- [N_ALONG,N_THROUGH] [OUT.csv]`

use shell::continuation::pole::trace_displacement_controlled;
use shell::continuation::DisplacementControlParams;
use shell::dynamics::mass::{reference_volume, MassMatrix};
use shell::shells::double::double_names;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::solver::newton;
use shell::{NeoHookean, Problem, State};
use std::io::Write;

/// `(dx^T M dx)` between two states, over the free displacement dofs.
fn kinetic(problem: &Problem<NeoHookean>, m: &MassMatrix, a: &State, b: &State) -> f64 {
    let (xa, xb) = (
        problem.free_displacement_vector(a),
        problem.free_displacement_vector(b),
    );
    let dx: Vec<f64> = xb.iter().zip(&xa).map(|(p, q)| p - q).collect();
    m.inner(&dx, &dx)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mesh: Vec<usize> = args
        .get(1)
        .map_or("32,4", |s| s.as_str())
        .split(',')
        .map(|s| s.parse())
        .collect::<Result<_, _>>()?;
    let out = args.get(2).cloned();
    let mut p = DoubleShellParams::default();
    p.mesh.n_along = mesh[0];
    p.mesh.n_through = mesh[1];
    let mut s = DoubleShell::new(p)?;
    let (up, down, _) = s.stable_states(&Default::default())?;
    let problem = s.problem.clone();
    let density = 0.030 / reference_volume(&problem.mesh)?;
    let m = MassMatrix::consistent(&problem, density)?;
    println!(
        "double shell {}x{}: density {density:.1} kg/m^3 (30 g), axially moving mass {:.2} g",
        mesh[0],
        mesh[1],
        m.axial_mass(&problem) * 1e3
    );
    let pole = |st: &State| -s.pole_displacement(st);
    let v0 = problem.cavity_volume(&up);
    let mut rows: Vec<(String, f64, f64, f64, f64, f64)> = Vec::new();
    // (1) the volume-controlled natural branch, 0.25 ml steps to its limit
    let mut prev = up.clone();
    let mut k = 1;
    loop {
        let target = v0 - 0.25e-6 * k as f64;
        let Ok((st, _, _)) = newton(&problem, &prev, target, &Default::default()) else {
            break;
        };
        let (du, dv) = (
            pole(&st) - pole(&prev),
            problem.cavity_volume(&prev) - target,
        );
        let t = kinetic(&problem, &m, &prev, &st);
        rows.push((
            "volume".into(),
            0.5 * (pole(&st) + pole(&prev)),
            v0 - 0.5 * (problem.cavity_volume(&prev) + target),
            t / (du * du),
            t / (dv * dv),
            st.cavity_pressure,
        ));
        prev = st;
        k += 1;
        if k > 200 {
            break;
        }
    }
    // (2) the pole-controlled path from the down state to the up state
    let pc = s.problem.clone().with_surface_mean_displacement_control(
        double_names::POLE_CAP,
        double_names::BOND_CURVE,
        1,
    )?;
    let (wa, wb) = (pc.controlled_value(&down), pc.controlled_value(&up));
    let params = DisplacementControlParams::for_span((wb - wa).abs());
    let path = trace_displacement_controlled(&pc, &down, wa, wb, &params)?;
    for w in path.states.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let du = pole(b) - pole(a);
        let dv = problem.cavity_volume(a) - problem.cavity_volume(b);
        let t = kinetic(&problem, &m, a, b);
        rows.push((
            "pole".into(),
            0.5 * (pole(a) + pole(b)),
            v0 - 0.5 * (problem.cavity_volume(a) + problem.cavity_volume(b)),
            t / (du * du),
            t / (dv * dv),
            0.0,
        ));
    }
    if let Some(why) = &path.stopped {
        println!("pole path stopped: {why}");
    }
    println!("path    u (mm)   dV (ml)   M_u (g)    M_V (kg/m^6)   p (Pa)");
    for r in &rows {
        println!(
            "{:6} {:8.3} {:9.3} {:9.2} {:14.4e} {:9.1}",
            r.0,
            r.1 * 1e3,
            r.2 * 1e6,
            r.3 * 1e3,
            r.4,
            r.5
        );
    }
    if let Some(path) = out {
        let mut f = std::fs::File::create(&path)?;
        writeln!(f, "path,u_pole_m,dV_m3,M_u_kg,M_V_kg_per_m6,p_Pa")?;
        for r in &rows {
            writeln!(
                f,
                "{},{:.9e},{:.9e},{:.6e},{:.6e},{:.4}",
                r.0, r.1, r.2, r.3, r.4, r.5
            )?;
        }
        println!("wrote {path}");
    }
    Ok(())
}
