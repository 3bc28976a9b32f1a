//! Diagnostic: a double shell deflated from its up state by volume
//! control in fixed steps (Newton with the Levenberg-Marquardt fallback);
//! a step that fails is reported and skipped, the next volume starting
//! from the last converged state. Prints p, pole, U and the index under
//! volume control (mesh-scale modes included) at every volume: where the
//! compressed pole surface's crease modes stall the path tracer.
//!
//! `cargo run --release -p shell --example double_march -- H_mm T_mm STEP_ml END_ml`
//! (defaults: 17.5 2.5 0.2 -14, the thick shell of the continuum comparison)

use shell::shells::{DoubleShell, DoubleShellParams};
use shell::solver::{newton, NewtonParams};
use shell::stability::state_stability;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|x| x.parse().ok())
        .collect();
    let arg = |i: usize, d: f64| a.get(i).copied().unwrap_or(d);
    let mut p = DoubleShellParams::default();
    p.profile.height = arg(0, 17.5) * 1e-3;
    p.profile.thickness = arg(1, 2.5) * 1e-3;
    let (step, end) = (arg(2, 0.2) * 1e-6, arg(3, -14.0) * 1e-6);
    let mut d = DoubleShell::new(p)?;
    let (up, _, _) = d.stable_states(&NewtonParams::default())?;
    let v0 = d.problem.cavity_volume(&up);
    let np = NewtonParams {
        levenberg_marquardt: true,
        max_iterations: 80,
        stagnation_check: false,
        ..NewtonParams::default()
    };
    let mut guess = up;
    let mut dv = 0.0;
    while dv > end {
        dv -= step;
        match newton(&d.problem, &guess, v0 + dv, &np) {
            Ok((s, ev, info)) => {
                let index = state_stability(&d.problem, &s, v0 + dv)?.free.negative;
                println!(
                    "{:8.3} ml: p {:9.1} Pa, pole {:8.3} mm, U {:9.4} mJ, {} iterations, index {}",
                    dv * 1e6,
                    s.cavity_pressure,
                    d.pole_displacement(&s) * 1e3,
                    ev.energy * 1e3,
                    info.iterations,
                    index
                );
                guess = s;
            }
            Err(e) => println!("{:8.3} ml: failed: {e}", dv * 1e6),
        }
    }
    Ok(())
}
