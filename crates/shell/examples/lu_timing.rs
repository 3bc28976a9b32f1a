//! Wall time of dense vs sparse LU on volume-controlled paths: the thick
//! sphere (B/A = 2, 24 volume steps through the pressure peak) and the
//! fabricated single shell (10 steps to dV = 2 ml, clamped rim).
//! Run with `cargo run --release -p shell --example lu_timing`.

use std::time::Instant;

use shell::continuation::VolumeControlParams;
use shell::mesh::sphere::spherical_shell_quarter;
use shell::reference::ThickSphere;
use shell::solver::LinearSolver;
use shell::{
    solve_volume_controlled, NeoHookean, Problem, ShellError, SingleShell, SingleShellParams,
};

fn params(solver: LinearSolver) -> VolumeControlParams {
    let mut p = VolumeControlParams::default();
    p.newton.linear_solver = solver;
    p
}

fn main() -> Result<(), ShellError> {
    let sphere = ThickSphere {
        inner: 1.0,
        outer: 2.0,
        shear_modulus: 1.0,
    };
    let dvs: Vec<f64> = (1..=24)
        .map(|k| 0.5 * sphere.volume_change(1.0 + 1.3 * k as f64 / 24.0))
        .collect();
    for n in [4, 8, 12] {
        let mesh = spherical_shell_quarter(1.0, 2.0, n, n)?;
        let problem = Problem::new(
            mesh,
            NeoHookean::new(1.0),
            &[("axis", 0), ("symmetry", 1)],
            "inner",
        )?;
        for solver in [LinearSolver::DenseLu, LinearSolver::SparseLu] {
            let t = Instant::now();
            let (path, _) = solve_volume_controlled(&problem, &dvs, &params(solver))?;
            let its: usize = path.iter().map(|p| p.newton.iterations).sum();
            println!(
                "sphere {n}x{n} ({} unknowns), {solver:?}: {:.3} s, {its} Newton iterations, final p/mu = {:.12}",
                problem.unknowns(),
                t.elapsed().as_secs_f64(),
                path[path.len() - 1].pressure
            );
        }
    }
    let shell = SingleShell::new(SingleShellParams::default())?;
    let dvs: Vec<f64> = (1..=10).map(|k| 0.2e-6 * k as f64).collect();
    for solver in [LinearSolver::DenseLu, LinearSolver::SparseLu] {
        let t = Instant::now();
        let path = shell.trace_volume(&dvs, &params(solver))?;
        let its: usize = path.points.iter().map(|p| p.newton_iterations).sum();
        let last = path.points[path.points.len() - 1];
        println!(
            "single shell default mesh ({} unknowns), {solver:?}: {:.3} s, {its} Newton iterations, p(2 ml) = {:.9} Pa",
            path.unknowns,
            t.elapsed().as_secs_f64(),
            last.pressure
        );
    }
    Ok(())
}
