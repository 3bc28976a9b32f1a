//! Diagnostic: the water injection into cavity 2 of a tunable shell traced
//! in fixed small steps from the dry natural state (Newton at zero outer
//! pressure at each, the step halved on failure), printing the pole
//! height, the cavity pressures, the largest contact pressure and the
//! stability index along the way.
//!
//! `cargo run --release -p shell --example tunable_inject -- PREFILL2_ml STEP_ml`
//! (`KAPPA=10`: the double shell with the dilatation penalty, in units of
//! its shear modulus)

use shell::shells::tunable::{TunableShell, TunableShellParams};
use shell::solver::{newton, NewtonParams};
use shell::stability::state_stability;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|x| x.parse().ok())
        .collect();
    let total = a.first().copied().unwrap_or(20.0) * 1e-6;
    let step = a.get(1).copied().unwrap_or(0.25) * 1e-6;
    let clock = std::time::Instant::now();
    let mut tp = TunableShellParams::default();
    if let Some(k) = std::env::var("KAPPA").ok().and_then(|k| k.parse().ok()) {
        tp.double.dilatation_penalty = k;
    }
    let mut t = TunableShell::new(tp)?;
    let (dry, it) = t.natural_state(&NewtonParams::default())?;
    println!(
        "dry natural state: {it} iterations, {:.1} s, pole {:.3} mm",
        clock.elapsed().as_secs_f64(),
        t.pole_height(&dry) * 1e3
    );
    let params = NewtonParams {
        max_iterations: 60,
        stagnation_check: false,
        levenberg_marquardt: true,
        ..NewtonParams::default()
    };
    let base = t.problem.clone().with_pressure_control();
    let mut state = dry;
    let mut w = 0.0_f64;
    let mut dw = step;
    while w < total {
        let next = (w + dw).min(total);
        let mut p = base.clone();
        p.set_sealed_water(1, next)?;
        match newton(&p, &state, 0.0, &params) {
            Ok((s, _, info)) => {
                t.fill([0.0, next])?;
                let pr = t.cavity_pressures(&s);
                let index = state_stability(&p, &s, 0.0)
                    .map(|st| st.free.negative.to_string())
                    .unwrap_or_else(|e| format!("({e})"));
                println!(
                    "W {:7.4} ml: pole {:8.4} mm, p1 {:8.1} Pa, p2 {:8.1} Pa, contact {:8.1} Pa, U {:.5} mJ, {} it, index {}",
                    next * 1e6,
                    t.pole_height(&s) * 1e3,
                    pr[0],
                    pr[1],
                    t.contact_pressure(&s),
                    t.energy(&s)? * 1e3,
                    info.iterations,
                    index
                );
                state = s;
                w = next;
                dw = step.min(2.0 * dw);
                if total - w < 1e-6 * step {
                    break;
                }
            }
            Err(e) => {
                println!("W {:7.4} ml: failed ({e})", next * 1e6);
                dw *= 0.5;
                if dw < 1e-4 * step {
                    println!("stalled at {:.4} ml", w * 1e6);
                    break;
                }
            }
        }
    }
    println!("{:.1} s", clock.elapsed().as_secs_f64());
    Ok(())
}
