//! Benchmarks of the array simulator (issue: foundation).
//!
//! * `n10`: the published N = 10 forward case (tanh drive, beta = 2.5 kg/s,
//!   t in [0, 1 s], rtol 1e-9, atol 1e-12) on the stand-in quartic;
//! * `n500_quartic` / `n500_table`: N = 500, beta = 0, t in [0, 1.5 s],
//!   rtol 1e-9, atol 1e-12, with the quartic and with the same quartic
//!   tabulated at 521 nodes over [-H/2, 5H/2] (cubic-spline interpolation).
//!
//! * `n500_table_path_mass`: `n500_table` with a mass column `M_kg` equal
//!   to the constant 30 g, integrated with the path-consistent mass
//!   (`MassModel::Path`): the same trajectory and steps, so the ratio to
//!   `n500_table` is the cost of the position-dependent mass in the
//!   right-hand side (issue 20: at most 1.3).
//!
//! * `n500_quartic_one_special` / `n500_table_one_special`: `n500_quartic`
//!   and `n500_table` with shell 250's landscape a separate instance of the
//!   same law (so the same trajectory and steps): an array with one special
//!   shell, as with a tunable one; the ratio to the homogeneous case is the
//!   cost of the second law group (issue 24: within 10 %).
//!
//! * `peer_n500` / `peer_n10` (issue 22): the cases of the Fortran DOP853
//!   peer (`scripts/peer/compare_fortran.py`): the quartic ks = 247.7 N/m,
//!   h = 15 mm, a = 1.101e-3 m^2; N = 500, beta = 0, t in [0, 1.5 s] and
//!   N = 10, beta = 2.5 kg/s, t in [0, 1 s]; rtol 1e-9, atol 1e-12, arrival
//!   events on, with the energy ledger (the CLI's default) and without
//!   (`_no_energy`).
//!
//! The same problems are solved with scipy by
//! `scripts/peer/compare_scipy.py`, which prints the side-by-side figures.
//! Energy tracking is off here (but in `peer_*`), as in the scipy peer.

use chain::testing::{published, standin_quartic};
use chain::{simulate, Direction, MassModel, Scenario};
use criterion::{criterion_group, criterion_main, Criterion};
use landscape::{Interpolation, Landscape, Law, Quartic};
use std::hint::black_box;
use std::sync::Arc;

fn table_landscape() -> Arc<Landscape> {
    let q = standin_quartic();
    let h = q.half_travel();
    let data = q.sample(-0.5 * h, 2.5 * h, 521);
    match Landscape::from_table(data, Interpolation::Spline, "quartic table (521 nodes)") {
        Ok(l) => Arc::new(l),
        Err(e) => panic!("table: {e}"),
    }
}

fn table_with_constant_mass() -> Arc<Landscape> {
    let q = standin_quartic();
    let h = q.half_travel();
    let mut data = q.sample(-0.5 * h, 2.5 * h, 521);
    data.mass = Some(vec![0.03; data.u.len()]);
    match Landscape::from_table(data, Interpolation::Spline, "quartic table, M = 30 g") {
        Ok(l) => Arc::new(l),
        Err(e) => panic!("table: {e}"),
    }
}

/// The Fortran peer's quartic (issue 22).
fn peer_quartic() -> Arc<Landscape> {
    let q = Quartic {
        ks: 247.7,
        h: 0.015,
        a: 1.101e-3,
    };
    match Landscape::new(Law::Quartic(q), "quartic:ks=247.7N/m,h=15mm,a=1.101e-3m2") {
        Ok(l) => Arc::new(l),
        Err(e) => panic!("peer quartic: {e}"),
    }
}

/// The peer's case: `n` shells, damping `beta`, t in [0, `t_end`], with or
/// without the energy ledger.
fn peer_case(n: usize, beta: f64, t_end: f64, energy: bool) -> Scenario {
    let mut sc = published(n, peer_quartic(), Direction::Forward);
    for s in &mut sc.shells {
        s.damping = beta;
    }
    sc.solver.t_end = t_end;
    sc.solver.energy = energy;
    sc
}

fn n500(land: Arc<Landscape>) -> Scenario {
    let mut sc = published(500, land, Direction::Forward);
    for s in &mut sc.shells {
        s.damping = 0.0;
    }
    sc.solver.t_end = 1.5;
    sc.solver.energy = false;
    sc
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("chain");
    g.sample_size(20);
    let mut n10 = published(10, standin_quartic(), Direction::Forward);
    n10.solver.energy = false;
    g.bench_function("n10", |b| b.iter(|| simulate(black_box(&n10))));
    g.sample_size(10);
    let q = n500(standin_quartic());
    g.bench_function("n500_quartic", |b| b.iter(|| simulate(black_box(&q))));
    let t = n500(table_landscape());
    g.bench_function("n500_table", |b| b.iter(|| simulate(black_box(&t))));
    for (name, land) in [
        ("n500_quartic_one_special", standin_quartic()),
        ("n500_table_one_special", table_landscape()),
    ] {
        let mut one = n500(land.clone());
        one.shells[250].landscape = Arc::new((*land).clone());
        g.bench_function(name, |b| b.iter(|| simulate(black_box(&one))));
    }
    let mut pm = n500(table_with_constant_mass());
    pm.mass_model = MassModel::Path;
    g.bench_function("n500_table_path_mass", |b| {
        b.iter(|| simulate(black_box(&pm)))
    });
    g.sample_size(20);
    for (name, n, beta, t_end) in [("peer_n10", 10, 2.5, 1.0), ("peer_n500", 500, 0.0, 1.5)] {
        for energy in [true, false] {
            let sc = peer_case(n, beta, t_end, energy);
            let label = if energy {
                name.to_string()
            } else {
                format!("{name}_no_energy")
            };
            g.bench_function(label, |b| b.iter(|| simulate(black_box(&sc))));
        }
    }
    g.finish();
}

criterion_group!(chain_benches, benches);
criterion_main!(chain_benches);
