//! Diagnostic: a tunable shell (cavities empty) driven from its natural
//! state by displacement control of the double shell's pole cap, with and
//! without the contact between the double shell and the caps; prints the
//! pole force and the energy along the way and where the trace stops.
//!
//! `cargo run --release -p shell --example tunable_pole -- [contact: 1 or 0]`

use shell::continuation::pole::{trace_displacement_controlled, DisplacementControlParams};
use shell::shells::double::double_names;
use shell::shells::tunable::{TunableShell, TunableShellParams};
use shell::solver::NewtonParams;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let contact = std::env::args().nth(1).is_none_or(|a| a != "0");
    let mut t = TunableShell::new(TunableShellParams::default())?;
    let np = NewtonParams::default();
    let (natural, _) = t.natural_state(&np)?;
    let mut problem = t.problem.clone();
    if !contact {
        problem = problem.without_surface_contacts();
    }
    let pp = problem.with_surface_mean_displacement_control(
        double_names::POLE_CAP,
        double_names::BOND_CURVE,
        1,
    )?;
    let w0 = pp.controlled_value(&natural);
    let mut dp = DisplacementControlParams::for_span(2.0 * w0.abs());
    dp.newton = NewtonParams {
        levenberg_marquardt: true,
        max_iterations: 60,
        stagnation_check: false,
        ..np
    };
    let clock = std::time::Instant::now();
    let path = trace_displacement_controlled(&pp, &natural, w0, -0.98 * w0, &dp)?;
    println!(
        "contact {contact}: {} points in {:.1} s, stopped: {:?}",
        path.points.len(),
        clock.elapsed().as_secs_f64(),
        path.stopped.as_ref().map(|e| e.to_string())
    );
    for pt in &path.points {
        println!(
            "{:9.4} mm  F {:11.4e}  U {:9.4} mJ  it {}",
            pt.displacement * 1e3,
            pt.force,
            pt.energy * 1e3,
            pt.newton.iterations
        );
    }
    Ok(())
}
