//! Analyse the array's double shell on a given mesh and print what was found:
//! `cargo run --release -p shell --example double_shell -- [N_ALONG N_THROUGH [GRADING]]`
//! (`PATHDUMP=1` also prints the path).
use shell::analysis::{analyse_double, AnalysisParams};
use shell::shells::{DoubleShell, DoubleShellParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let t0 = std::time::Instant::now();
    let mut params = DoubleShellParams::default();
    if let Some(a) = std::env::args().nth(1) {
        params.mesh.n_along = a.parse()?;
    }
    if let Some(a) = std::env::args().nth(2) {
        params.mesh.n_through = a.parse()?;
    }
    if let Some(a) = std::env::args().nth(3) {
        params.mesh.grading = a.parse()?;
    }
    let mut d = DoubleShell::new(params)?;
    let a = analyse_double(&mut d, &AnalysisParams::default())?;
    let s = &a.analysis;
    println!(
        "H_d {:.4} mm flat U {:.4} mJ res {:.2e} idx {} stable U {:.4} mJ asym {:.2e} J {:.2e} m",
        a.half_travel_m * 1e3,
        a.flat_energy_j * 1e3,
        a.flat_residual,
        a.flat_index,
        a.stable_energy_j * 1e3,
        a.stable_energy_asymmetry_j,
        a.pole_asymmetry_m
    );
    println!(
        "bistable {} Ub {:?} Ur {:?} pmax {:?} pmin {:?} steps {} mep {} land {}",
        s.bistable,
        s.energy_barrier_j,
        s.energy_release_j,
        s.p_max_pa,
        s.p_min_pa,
        s.steps,
        s.mep.len(),
        s.landscape.len()
    );
    for st in &s.stationary {
        println!(
            "  {:.3} mm U {:.4} mJ dV {:.3} ml idx {} global {:?} {:?} {}",
            st.u_pole_m * 1e3,
            st.energy_j * 1e3,
            st.dv_m3 * 1e6,
            st.index,
            st.global_index,
            st.kind,
            st.source
        );
    }
    for n in &s.notes {
        println!("  note: {n}");
    }
    if std::env::var("PATHDUMP").is_ok() {
        for r in &s.path {
            println!(
                "  leg {} {:?} dV {:.4} ml p {:.2} Pa u {:.3} mm U {:.4} mJ st {:?} snap {}",
                r.leg,
                r.branch,
                r.dv_m3 * 1e6,
                r.p_pa,
                r.u_pole_m * 1e3,
                r.energy_j * 1e3,
                r.stable,
                r.snap
            );
        }
    }
    println!("timings {:?}", s.timings);
    println!("total {:.1}s", t0.elapsed().as_secs_f64());
    Ok(())
}
