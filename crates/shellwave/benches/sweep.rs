//! The N_stop sweep behind figure 13 (5 beta x 12 drive rates, N = 500),
//! run in parallel without a result file (every point computed).
//! Issue target: under 2 minutes on the 2-core machine.

use criterion::{criterion_group, criterion_main, Criterion};
use rayon::prelude::*;
use shellwave::figures::{NSTOP_BETAS, NSTOP_RATES};
use shellwave::studies::kink_point;

fn nstop_sweep() -> usize {
    let points: Vec<(f64, f64)> = NSTOP_BETAS
        .iter()
        .flat_map(|&b| NSTOP_RATES.iter().map(move |&f| (b, f)))
        .collect();
    points
        .par_iter()
        .filter_map(|&(b, f)| kink_point("builtin:paper-standin", 0.028, f, b, 500).ok())
        .map(|p| p.reached)
        .sum()
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("nstop_5x12_n500", |b| b.iter(nstop_sweep));
    g.finish();
}

criterion_group!(sweep_benches, benches);
criterion_main!(sweep_benches);
