//! Harmonic stability along a shell's pole-controlled path (issue 19):
//! for every point of the path between the two stable states, the number
//! of unstable modes of each harmonic n = 1..N_MAX, and at the stable
//! states themselves (cavity pressure zero).
//!
//! `cargo run --release -p shell --example harmonic_path -- [double|single] [N_ALONG,N_THROUGH] [N_MAX]`

use shell::continuation::pole::trace_displacement_controlled;
use shell::continuation::DisplacementControlParams;
use shell::harmonics::{harmonic_modes, harmonic_scan};
use shell::mesh::shell::names;
use shell::shells::double::double_names;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::{NeoHookean, Problem, SingleShell, SingleShellParams, State};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map_or("double", |s| s.as_str()).to_string();
    let mesh: Vec<usize> = args
        .get(2)
        .map_or("32,4", |s| s.as_str())
        .split(',')
        .map(|s| s.parse())
        .collect::<Result<_, _>>()?;
    let n_max: usize = args.get(3).map_or(Ok(12), |s| s.parse())?;
    let t0 = std::time::Instant::now();
    // (pressure-controlled problem, pole-controlled problem, start, end, pole of a state)
    let (free, pole, a, b): (Problem<NeoHookean>, Problem<NeoHookean>, State, State) =
        if kind == "single" {
            let mut p = SingleShellParams::default();
            p.mesh.n_along = mesh[0];
            p.mesh.n_through = mesh[1];
            let s = SingleShell::new(p)?;
            let inv = shell::analysis::find_inverted_state(&s, &Default::default())
                .state
                .ok_or("no inverted state")?;
            (
                s.problem.clone().with_pressure_control(),
                s.problem.clone().with_surface_mean_displacement_control(
                    names::POLE_CAP,
                    names::CAVITY,
                    1,
                )?,
                s.problem.reference_state(),
                inv,
            )
        } else {
            let mut p = DoubleShellParams::default();
            p.mesh.n_along = mesh[0];
            p.mesh.n_through = mesh[1];
            let mut s = DoubleShell::new(p)?;
            let (up, down, _) = s.stable_states(&Default::default())?;
            (
                s.problem.clone().with_pressure_control(),
                s.problem.clone().with_surface_mean_displacement_control(
                    double_names::POLE_CAP,
                    double_names::BOND_CURVE,
                    1,
                )?,
                down,
                up,
            )
        };
    let w = |s: &State| pole.controlled_value(s);
    let (wa, wb) = (w(&a), w(&b));
    println!(
        "{kind} shell, mesh {}x{}, harmonics 1..={n_max}; pole from {:.4} to {:.4} mm",
        mesh[0],
        mesh[1],
        wa * 1e3,
        wb * 1e3
    );
    for (label, s) in [("start state", &a), ("end state", &b)] {
        let scan = harmonic_scan(&free, s, 0.0, n_max)?;
        let neg: Vec<usize> = scan.iter().map(|(_, i)| i.negative).collect();
        let zero: Vec<usize> = scan.iter().map(|(_, i)| i.zero).collect();
        println!("{label}: negative per n {neg:?}, zero {zero:?}");
    }
    let params = DisplacementControlParams::for_span((wb - wa).abs());
    let path = trace_displacement_controlled(&pole, &a, wa, wb, &params)?;
    println!("pole (mm)  force (N)  U (mJ)  negative modes per n = 1..{n_max}");
    let mut first: Option<(usize, f64)> = None;
    let mut seen = vec![false; n_max + 1];
    let mut shapes = Vec::new();
    for (pt, s) in path.points.iter().zip(&path.states) {
        let scan = harmonic_scan(&pole, s, pt.displacement, n_max)?;
        let neg: Vec<usize> = scan.iter().map(|(_, i)| i.negative).collect();
        for (n, i) in &scan {
            if i.negative > 0 && !seen[*n] {
                seen[*n] = true;
                for m in harmonic_modes(&pole, s, pt.displacement, *n, i.negative)? {
                    shapes.push(format!(
                        "  n = {n} from pole {:.4} mm: eigenvalue {:.3e}, participation {:.4} ({}), residual {:.1e}",
                        pt.displacement * 1e3,
                        m.eigenvalue,
                        m.participation,
                        if m.local { "mesh-scale" } else { "global" },
                        m.residual
                    ));
                }
            }
        }
        if first.is_none() {
            if let Some(k) = neg.iter().position(|&c| c > 0) {
                first = Some((k + 1, pt.displacement));
            }
        }
        println!(
            "{:9.4} {:10.5} {:8.4}  {neg:?}",
            pt.displacement * 1e3,
            pt.force,
            pt.energy * 1e3
        );
    }
    println!("the modes where each harmonic first goes unstable:");
    for line in &shapes {
        println!("{line}");
    }
    match first {
        Some((n, w)) => println!(
            "first non-axisymmetric instability: n = {n} at pole {:.4} mm",
            w * 1e3
        ),
        None => println!("no harmonic 1..={n_max} unstable along the path"),
    }
    if let Some(why) = &path.stopped {
        println!("path stopped: {why}");
    }
    println!(
        "{} points, {:.1} s",
        path.points.len(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
