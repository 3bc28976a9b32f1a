//! The tanh-driven shell of an array (issue 20): the array's double shell
//! with its pole cap (the exact cap `r <= T` of the bond surface, the FE
//! array's pole coordinate) held on its way from the up to the down state
//! while a dead cavity pressure `p` pushes back, as the air of the tube it
//! compresses does. Prints the volume it sweeps at the end of its travel
//! for every `p`, and with `OUT.csv` writes the whole table
//! (`landscape::DriveTable`'s format).
//!
//! `cargo run --release -p shell --example driven_shell -- [N_ALONG,N_THROUGH] [OUT.csv]`

use shell::analysis::driven::{sample_driven_shell, DEFAULT_PRESSURES, DEFAULT_STEPS};
use shell::shells::double::double_names;
use shell::shells::{DoubleShell, DoubleShellParams};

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
    let newton = Default::default();
    let (up, down, _) = s.stable_states(&newton)?;
    let clock = std::time::Instant::now();
    let table = sample_driven_shell(
        &s.problem,
        &up,
        &down,
        (double_names::BOND_CURVE, p.profile.thickness),
        &DEFAULT_PRESSURES,
        DEFAULT_STEPS,
        &newton,
    )?;
    println!(
        "{} x {}: {} equilibria, {} Newton iterations, {:.1} s",
        mesh[0],
        mesh[1],
        table.points.len(),
        table.newton_iterations,
        clock.elapsed().as_secs_f64()
    );
    let n = table.travels.len();
    for (k, &pk) in table.pressures.iter().enumerate() {
        let row = &table.points[k * n..(k + 1) * n];
        let at = |i: usize| row[i].swept_m3 * 1e6;
        println!(
            "p = {:6.1} kPa: swept at s = 0, H/2, H, 3H/2, 2H: {:6.2} {:6.2} {:6.2} {:6.2} {:6.2} ml; cap force at 2H {:.3} N",
            pk * 1e-3,
            at(0),
            at(n / 4),
            at(n / 2),
            at(3 * n / 4),
            at(n - 1),
            row[n - 1].cap_force_n
        );
    }
    if let Some(path) = out {
        let meta = vec![
            (
                "source".to_string(),
                "shellwave FE, the array's double shell with its pole cap held (exact cap r <= T of the bond surface) under a dead cavity pressure".to_string(),
            ),
            (
                "command".to_string(),
                format!(
                    "cargo run --release -p shell --example driven_shell -- {},{} {path}",
                    mesh[0], mesh[1]
                ),
            ),
            (
                "convention".to_string(),
                "s_m = pole travel from the start state; p_Pa = gauge pressure of the air the shell compresses; dV_m3 = volume expelled into it; F_N = force on the cap".to_string(),
            ),
        ];
        std::fs::write(&path, table.csv(&meta))?;
        println!("wrote {path}");
    }
    Ok(())
}
