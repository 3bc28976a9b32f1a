//! A launched kink in a long undamped array: its energy, speed and width
//! for several drive rates f (the discrete side of spec section 5).
//!
//! `cargo run --release -p chain --example kink`

use chain::measure::{front_speed, front_width};
use chain::testing::{published, standin_quartic};
use chain::{simulate, Coupling, Direction, Excitation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = 500;
    for coupling in [Coupling::Paper, Coupling::Work] {
        println!("{coupling:?} coupling");
        println!("   f(1/s)   E_in(mJ)  E_all(mJ)  c(shells/s)   w(shells)  fit_rms");
        for f in [10.0, 20.0, 43.4, 80.0, 150.0] {
            let mut sc = published(n, standin_quartic(), Direction::Forward);
            sc.coupling = coupling;
            for s in &mut sc.shells {
                s.damping = 0.0;
            }
            let t0 = 0.05 + 6.0 / f;
            sc.excitation = Excitation::Tanh { f, t0 };
            sc.solver.t_end = t0 + 1.0;
            sc.solver.energy = false;
            let t_snap = t0 + 0.6;
            sc.solver.snapshots = vec![t0 + 10.0 / f, t_snap];
            let r = simulate(&sc)?;
            let e_all = r.snapshots[1].pulse_energy();
            let reached = r.arrived_in_order;
            let (c, _) =
                front_speed(&r.arrival_times_s, reached / 3..2 * reached / 3).ok_or("no speed")?;
            let h = r.half_travel_m[0];
            let fit = front_width(&r.snapshots[1].u, 0.0, h, Direction::Forward).ok_or("no fit")?;
            let half = (8.0 * fit.width).ceil() as usize + 2;
            let c_idx = fit.centre.round() as usize;
            let e_in = r.snapshots[1].energy_between(c_idx.saturating_sub(half), c_idx + half);
            println!(
                "{f:9.1} {:10.4} {:10.4} {c:13.2} {:11.3} {:8.1e}",
                e_in * 1e3,
                e_all * 1e3,
                fit.width,
                fit.rms_rel
            );
        }
    }
    Ok(())
}
