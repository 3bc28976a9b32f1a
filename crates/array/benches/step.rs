//! One time step of the FE array (issue 18): a generalized-alpha step of
//! h = 0.1 ms from rest under a 1 kPa inlet pressure, with its Newton
//! iterations (assembly, sparse LBLT, solve), for N = 2 and N = 10 double
//! shells on the default mesh (32 x 4 per half). One core.
//!
//! `cargo bench -p array --bench step`

use array::{ArrayParams, FeArray, RunParams};
use chain::Excitation;
use criterion::{criterion_group, criterion_main, Criterion};
use shell::dynamics::{Integrator, MassMatrix};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("fe_array_step");
    group.sample_size(10);
    for n in [2, 10] {
        let params = ArrayParams {
            n,
            excitation: Excitation::Pressure {
                dp: 1e3,
                start: 0.0,
                duration: 0.1,
            },
            ..ArrayParams::default()
        };
        let array = match FeArray::build(params, &Default::default()) {
            Ok(a) => a,
            Err(e) => panic!("set-up: {e}"),
        };
        let p = &array.problem;
        let run = RunParams::study(&array, 0.1);
        let set_up = || -> Result<_, shell::ShellError> {
            let mass = MassMatrix::consistent(p, array.density)?;
            let ev = p.evaluate(&array.initial, 1e3, true)?;
            let it = Integrator::new(p, mass, run.damping, ev.tangent.as_ref(), run.dynamics)?;
            let rest = it.at_rest(p, array.initial.clone(), 0.0, 1e3)?;
            Ok((it, rest))
        };
        let (mut it, rest) = match set_up() {
            Ok(x) => x,
            Err(e) => panic!("set-up: {e}"),
        };
        let iterations = match it.step(p, &rest, 1e-4, 1e3) {
            Ok((_, _, info, _)) => info.iterations,
            Err(e) => panic!("step: {e}"),
        };
        eprintln!(
            "N = {n}: {} unknowns, {iterations} Newton iterations per step",
            p.unknowns()
        );
        group.bench_function(format!("n{n}"), |b| {
            b.iter(|| black_box(it.step(p, &rest, 1e-4, 1e3).map(|s| s.2.iterations)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
