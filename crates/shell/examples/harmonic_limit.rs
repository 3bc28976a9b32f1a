//! Where harmonic 1 goes unstable on a double shell's deflated natural
//! branch, against its pressure minimum (issue 19): volume-controlled
//! Newton steps of `STEP_ML` from the up state, each with the cavity
//! pressure, the axisymmetric count with the pressure held (n = 0) and the
//! count of harmonic 1.
//!
//! `cargo run --release -p shell --example harmonic_limit -- [N_ALONG,N_THROUGH] [FROM_ML] [TO_ML] [STEP_ML]`

use shell::harmonics::harmonic_inertia;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::solver::ldlt::SparseLblt;
use shell::solver::newton;
use shell::stability::state_stability;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mesh: Vec<usize> = args
        .get(1)
        .map_or("32,4", |s| s.as_str())
        .split(',')
        .map(|s| s.parse())
        .collect::<Result<_, _>>()?;
    let num = |i: usize, d: f64| -> Result<f64, std::num::ParseFloatError> {
        args.get(i).map_or(Ok(d), |s| s.parse())
    };
    let (from, to, step) = (num(2, -5.0)?, num(3, -7.0)?, num(4, 0.05)?);
    let mut p = DoubleShellParams::default();
    p.mesh.n_along = mesh[0];
    p.mesh.n_through = mesh[1];
    let mut s = DoubleShell::new(p)?;
    let (up, _, _) = s.stable_states(&Default::default())?;
    let problem = &s.problem;
    let v0 = problem.cavity_volume(&up);
    let mut state = up;
    let mut lblt = SparseLblt::default();
    // approach `from` in steps of 0.3 ml, then walk to `to` in `step`
    let mut dv = 0.0;
    while dv > from {
        dv = (dv - 0.3).max(from);
        state = newton(problem, &state, v0 + dv * 1e-6, &Default::default())?.0;
    }
    println!("dV (ml)   p (Pa)      n=0 negative (p held)  n=1 negative");
    let n_steps = ((from - to) / step).round() as usize;
    for k in 0..=n_steps {
        let dv = from - step * k as f64;
        let target = v0 + dv * 1e-6;
        state = newton(problem, &state, target, &Default::default())?.0;
        let n0 = state_stability(problem, &state, target)?.free.negative;
        let n1 = harmonic_inertia(problem, &state, target, 1, &mut lblt)?.negative;
        println!("{dv:8.3}  {:10.3}  {n0:3}  {n1:3}", state.cavity_pressure);
    }
    Ok(())
}
