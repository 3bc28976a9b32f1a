//! Scratch exploration: the full single-shell analysis.
#![allow(clippy::unwrap_used, clippy::expect_used)]
use shell::{analyse_single, AnalysisParams, SingleShell, SingleShellParams};

fn main() {
    let shell = SingleShell::new(SingleShellParams::default()).unwrap();
    let t = std::time::Instant::now();
    let params = AnalysisParams { classify_path: std::env::args().any(|a| a == "--classify"), mep: std::env::var("MEP").is_err(), ..Default::default() };
    let a = analyse_single(&shell, &params).unwrap();
    println!("{:?}", t.elapsed());
    for s in &a.stationary { println!("{s:?}"); }
    println!("bistable {} Ub {:?} Ur {:?} pmax {:?} pmin {:?} steps {} newton {}", a.bistable, a.energy_barrier_j, a.energy_release_j, a.p_max_pa, a.p_min_pa, a.steps, a.newton_iterations);
    for n in &a.notes { println!("note: {n}"); }
    for r in &a.path { println!("{} {:?} {:9.4} {:9.3} {:9.4} {:9.5} {:?} {}", r.leg, r.branch, r.dv_m3*1e6, r.p_pa, r.u_pole_m*1e3, r.energy_j*1e3, r.stable, if r.snap {"SNAP"} else {""}); }
    println!("mep");
    for p in &a.mep { println!("  {:9.4} {:9.5} {:9.4}", p.u_pole_m*1e3, p.energy_j*1e3, p.dv_m3*1e6); }
    println!("landscape");
    for p in &a.landscape { println!("  {:9.4} {:9.5} {:9.4}", p.u_pole_m*1e3, p.energy_j*1e3, p.dv_m3*1e6); }
}
