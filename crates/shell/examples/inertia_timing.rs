//! Wall time of the stability classification of one state of the default
//! single shell: dense eigenvalues (`state_stability_dense`) vs the sparse
//! LBLT (`state_stability`, a fresh analyser: symbolic analysis included;
//! and a reused `StabilityAnalyser`: numeric factorisations only).
//! Run with `cargo run --release -p shell --example inertia_timing`.

use std::time::Instant;

use shell::continuation::volume::solve_volume_controlled_observed;
use shell::continuation::VolumeControlParams;
use shell::stability::{state_stability, state_stability_dense, StabilityAnalyser};
use shell::{ShellError, SingleShell, SingleShellParams};

fn main() -> Result<(), ShellError> {
    let shell = SingleShell::new(SingleShellParams::default())?;
    let problem = &shell.problem;
    let v0 = problem.cavity_volume(&problem.reference_state());
    let dv = 1e-6;
    let mut state = None;
    solve_volume_controlled_observed(
        problem,
        &[0.5e-6, dv],
        &VolumeControlParams::default(),
        |s| state = Some(s.clone()),
    )?;
    let state = state.ok_or_else(|| ShellError::InvalidInput("no converged state".into()))?;
    let target = v0 + dv;
    println!(
        "default single shell, {} unknowns, state dV = {} ml",
        problem.unknowns(),
        dv * 1e6
    );

    let t = Instant::now();
    let k = problem.evaluate(&state, target, true)?;
    let t_eval = t.elapsed().as_secs_f64();
    let nnz = k.tangent.map(|t| t.values.len()).unwrap_or(0);
    println!("tangent evaluation: {:.4} s ({nnz} triplets)", t_eval);

    let t = Instant::now();
    let dense = state_stability_dense(problem, &state, target)?;
    let t_dense = t.elapsed().as_secs_f64();
    println!("dense  state_stability_dense: {t_dense:.4} s  {dense:?}");

    let t = Instant::now();
    let sparse = state_stability(problem, &state, target)?;
    let t_sparse = t.elapsed().as_secs_f64();
    println!("sparse state_stability (fresh): {t_sparse:.4} s  {sparse:?}");

    let mut analyser = StabilityAnalyser::default();
    analyser.classify(problem, &state, target)?;
    let reps = 20;
    let t = Instant::now();
    for _ in 0..reps {
        analyser.classify(problem, &state, target)?;
    }
    let t_reuse = t.elapsed().as_secs_f64() / reps as f64;
    println!(
        "sparse StabilityAnalyser (reused, incl. tangent evaluation): {t_reuse:.4} s per state, {} symbolic analyses",
        analyser.symbolic_factorisations()
    );
    if let Some(s) = analyser.controlled.stats() {
        println!("controlled LBLT: {s:?}");
    }
    println!(
        "agree: {}; dense / sparse (fresh) = {:.0}x, dense / sparse (reused) = {:.0}x",
        dense == sparse,
        t_dense / t_sparse,
        t_dense / t_reuse
    );
    Ok(())
}
