//! One Newton iteration of the FE core, split into its parts (issue 26):
//! * `assembly`: residual and tangent (`Problem::evaluate` with the tangent);
//! * `factorisation`: the default sparse factorisation, the symmetric
//!   indefinite LBLT (`LinearSystemSolver::factorize`);
//! * `factorisation_and_solve`: factorisation, one solve and its
//!   backward-error check (the solve is the difference of the two);
//! * `lu_factorisation`, `lu_factorisation_and_solve`: the same with the
//!   supernodal LU (the fallback, and the default before);
//! * `iteration`: assembly, factorisation and solve, as Newton does it.
//!
//! On a deformed state of the fabricated single shell (default 32 x 4 mesh,
//! deflated by 4 ml under volume control) and of the array's double shell
//! (default 32 x 4 per half, its up state deflated by 2 ml). One core: faer
//! is built without rayon.

use criterion::{criterion_group, criterion_main, Criterion};
use shell::continuation::{solve_volume_controlled, VolumeControlParams};
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::solver::{LinearSolver, LinearSystemSolver, NewtonParams};
use shell::{NeoHookean, Problem, SingleShell, SingleShellParams, State};
use std::hint::black_box;

fn single_state() -> (Problem<NeoHookean>, State, f64) {
    let s = match SingleShell::new(SingleShellParams::default()) {
        Ok(s) => s,
        Err(e) => panic!("set-up: {e}"),
    };
    let (path, state) = match solve_volume_controlled(
        &s.problem,
        &[-1e-6, -2e-6, -3e-6, -4e-6],
        &VolumeControlParams::default(),
    ) {
        Ok(r) => r,
        Err(e) => panic!("deflation: {e}"),
    };
    let v = path.last().map_or(0.0, |p| p.volume);
    (s.problem, state, v)
}

fn double_state() -> (Problem<NeoHookean>, State, f64) {
    let mut d = match DoubleShell::new(DoubleShellParams::default()) {
        Ok(d) => d,
        Err(e) => panic!("set-up: {e}"),
    };
    let up = match d.stable_states(&NewtonParams::default()) {
        Ok((up, _, _)) => up,
        Err(e) => panic!("stable states: {e}"),
    };
    let v = d.problem.cavity_volume(&up) - 2e-6;
    (d.problem, up, v)
}

fn bench_case(
    c: &mut Criterion,
    name: &str,
    (problem, state, v): (Problem<NeoHookean>, State, f64),
) {
    let ev = match problem.evaluate(&state, v, true) {
        Ok(e) => e,
        Err(e) => panic!("evaluate: {e}"),
    };
    let Some(k) = ev.tangent.as_ref() else {
        panic!("no tangent")
    };
    // the default solver (LBLT, LU fallback) and the LU, side by side
    let mut linear = LinearSystemSolver::new(LinearSolver::default());
    let mut lu = LinearSystemSolver::new(LinearSolver::SparseLu);
    let mut g = c.benchmark_group(format!("newton_{name}"));
    g.sample_size(30);
    g.bench_function("assembly", |b| {
        b.iter(|| black_box(problem.evaluate(&state, v, true).map(|e| e.energy)))
    });
    g.bench_function("factorisation", |b| {
        b.iter(|| black_box(linear.factorize(k).is_ok()))
    });
    g.bench_function("factorisation_and_solve", |b| {
        b.iter(|| black_box(linear.solve(k, &ev.residual).map(|x| x[0])))
    });
    g.bench_function("lu_factorisation", |b| {
        b.iter(|| black_box(lu.factorize(k).is_ok()))
    });
    g.bench_function("lu_factorisation_and_solve", |b| {
        b.iter(|| black_box(lu.solve(k, &ev.residual).map(|x| x[0])))
    });
    g.bench_function("iteration", |b| {
        b.iter(|| {
            let e = problem.evaluate(&state, v, true).ok()?;
            let k = e.tangent.as_ref()?;
            black_box(linear.solve(k, &e.residual).ok().map(|x| x[0]))
        })
    });
    g.finish();
    println!("{name}: {} unknowns", problem.unknowns());
}

fn bench(c: &mut Criterion) {
    bench_case(c, "single_shell", single_state());
    bench_case(c, "double_shell", double_state());
}

criterion_group!(benches, bench);
criterion_main!(benches);
