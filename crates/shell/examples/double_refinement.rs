//! U_b of the array's double shell under mesh refinement: the full path
//! analysis on the default mesh (32 x 4 per half), then the up state and
//! the barrier's saddle transferred to finer meshes and re-solved there
//! by Newton (`shell::analysis::barrier_on_mesh`).
//!
//! `cargo run --release -p shell --example double_refinement [-- 64,8 48,6 ...]`

use shell::analysis::{analyse_double, barrier_on_mesh, AnalysisParams};
use shell::mesh::shell::ShellMeshParams;
use shell::shells::{DoubleShell, DoubleShellParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let meshes: Vec<[usize; 2]> = {
        let args: Vec<String> = std::env::args().skip(1).collect();
        if args.is_empty() {
            vec![[32, 8], [48, 6], [64, 4], [64, 8]]
        } else {
            args.iter()
                .map(|a| {
                    let v: Vec<usize> = a.split(',').filter_map(|x| x.parse().ok()).collect();
                    [
                        v.first().copied().unwrap_or(32),
                        v.get(1).copied().unwrap_or(4),
                    ]
                })
                .collect()
        }
    };
    let params = DoubleShellParams::default();
    let mut coarse = DoubleShell::new(params)?;
    let clock = std::time::Instant::now();
    let a = analyse_double(&mut coarse, &AnalysisParams::default())?;
    let (Some(up), Some(saddle), Some(ub)) = (
        a.up_state.clone(),
        a.analysis.saddle_state.clone(),
        a.analysis.energy_barrier_j,
    ) else {
        return Err("no barrier on the default mesh".into());
    };
    println!(
        "{:>8} {:>8} {:>10} {:>12} {:>12} {:>10} {:>6} {:>6} {:>8}",
        "mesh", "unknowns", "H_d mm", "U_up mJ", "U_b mJ", "dU_b %", "i_up", "i_sad", "s"
    );
    println!(
        "{:>8} {:>8} {:>10.4} {:>12.5} {:>12.5} {:>10} {:>6} {:>6} {:>8.1}",
        "32x4",
        a.analysis.unknowns,
        a.half_travel_m * 1e3,
        a.stable_energy_j * 1e3,
        ub * 1e3,
        "(path)",
        "-",
        "-",
        clock.elapsed().as_secs_f64()
    );
    // each mesh starts from the last one that converged (sorted by size)
    let mut meshes = meshes;
    meshes.sort_by_key(|m| m[0] * m[1]);
    let mut source = (coarse, up, saddle);
    for m in meshes {
        let clock = std::time::Instant::now();
        let mut p = params;
        p.mesh = ShellMeshParams {
            n_along: m[0],
            n_through: m[1],
            ..params.mesh
        };
        let mut fine = DoubleShell::new(p)?;
        match barrier_on_mesh(
            &mut fine,
            &source.0,
            &source.1,
            &source.2,
            &Default::default(),
        ) {
            Ok((b, up_f, saddle_f)) => {
                println!(
                    "{:>8} {:>8} {:>10.4} {:>12.5} {:>12.5} {:>+10.3} {:>6} {:>6} {:>8.1}",
                    format!("{}x{}", m[0], m[1]),
                    b.unknowns,
                    b.half_travel_m * 1e3,
                    b.stable_energy_j * 1e3,
                    b.energy_barrier_j * 1e3,
                    100.0 * (b.energy_barrier_j / ub - 1.0),
                    b.stable_index,
                    b.saddle_index,
                    clock.elapsed().as_secs_f64()
                );
                source = (fine, up_f, saddle_f);
            }
            Err(e) => println!("{:>8} failed: {e}", format!("{}x{}", m[0], m[1])),
        }
    }
    Ok(())
}
