//! Benchmarks of the single-shell FE analysis (issue: single-shell FE).
//!
//! * `path_default_mesh`: the fabricated shell (R 25.4, H 15, T 2, S 20 mm,
//!   mu 83 kPa, clamped rim) on the default 32 x 4 mesh: inverted state,
//!   the four branches to their volume limits, landed snaps, stationary
//!   states with their index (no MEP, no per-point stability) — the work
//!   behind one point of `shellwave map`;
//! * `mep_default_mesh`: the same plus the minimum energy path and the
//!   stability of every path point (`shellwave shell`'s default);
//! * `stability_default_mesh`: one sparse LBLT inertia classification.
//!
//! One core (criterion runs single-threaded; faer is built without rayon).

use criterion::{criterion_group, criterion_main, Criterion};
use shell::stability::state_stability;
use shell::{analyse_single, AnalysisParams, SingleShell, SingleShellParams};
use std::hint::black_box;

fn shell() -> SingleShell {
    match SingleShell::new(SingleShellParams::default()) {
        Ok(s) => s,
        Err(e) => panic!("set-up: {e}"),
    }
}

fn bench(c: &mut Criterion) {
    let s = shell();
    let mut g = c.benchmark_group("single_shell");
    g.sample_size(10);
    g.bench_function("path_default_mesh", |b| {
        let p = AnalysisParams {
            mep: false,
            classify_path: false,
            ..AnalysisParams::default()
        };
        b.iter(|| black_box(analyse_single(&s, &p).map(|a| a.steps)))
    });
    g.bench_function("mep_default_mesh", |b| {
        let p = AnalysisParams::default();
        b.iter(|| black_box(analyse_single(&s, &p).map(|a| a.mep.len())))
    });
    g.bench_function("stability_default_mesh", |b| {
        let st = s.problem.reference_state();
        let v = s.problem.cavity_volume(&st);
        b.iter(|| black_box(state_stability(&s.problem, &st, v).map(|x| x.free.negative)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
