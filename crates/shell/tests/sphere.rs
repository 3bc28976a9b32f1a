//! Verification: thick-walled incompressible neo-Hookean sphere under
//! volume-controlled internal inflation against the closed form of spec
//! section 7, `p = mu [f(b/B) - f(a/A)]`, `f(l) = 2/l + 1/(2 l^4)`,
//! through and past the pressure maximum.
//!
//! Model: meridional quarter annulus, `u_r = 0` on the axis, `u_z = 0` on the
//! equatorial symmetry plane; the modelled cavity is half the sphere's.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::mesh::sphere::spherical_shell_quarter;
use shell::reference::ThickSphere;
use shell::solver::LinearSolver;
use shell::{solve_volume_controlled, NeoHookean, PathPoint, Problem, VolumeControlParams};

struct Run {
    /// (a/A, p_fe, p_exact)
    points: Vec<(f64, f64, f64)>,
    path: Vec<PathPoint>,
}

/// Traces inflation for `B/A = ratio` at the inner radii `radii` (units of A).
fn run(ratio: f64, n_radial: usize, n_angular: usize, radii: &[f64]) -> Run {
    run_with(ratio, n_radial, n_angular, radii, LinearSolver::default())
}

fn run_with(
    ratio: f64,
    n_radial: usize,
    n_angular: usize,
    radii: &[f64],
    solver: LinearSolver,
) -> Run {
    let mu = 1.0;
    let sphere = ThickSphere {
        inner: 1.0,
        outer: ratio,
        shear_modulus: mu,
    };
    let mesh = spherical_shell_quarter(1.0, ratio, n_radial, n_angular).unwrap();
    let problem = Problem::new(
        mesh,
        NeoHookean::new(mu),
        &[("axis", 0), ("symmetry", 1)],
        "inner",
    )
    .unwrap();
    let dvs: Vec<f64> = radii
        .iter()
        .map(|&a| 0.5 * sphere.volume_change(a))
        .collect();
    let mut params = VolumeControlParams::default();
    params.newton.linear_solver = solver;
    let (path, _) = solve_volume_controlled(&problem, &dvs, &params).unwrap();
    let points = path
        .iter()
        .map(|pt| {
            let a = sphere.inner_radius(2.0 * pt.volume_change);
            (a, pt.pressure, sphere.pressure(a))
        })
        .collect();
    Run { points, path }
}

/// Peak of the parabola through the largest sample and its neighbours.
fn parabola_peak(points: &[(f64, f64, f64)]) -> f64 {
    let k = (1..points.len() - 1)
        .max_by(|&i, &j| points[i].1.total_cmp(&points[j].1))
        .unwrap();
    let (x0, y0) = (points[k - 1].0, points[k - 1].1);
    let (x1, y1) = (points[k].0, points[k].1);
    let (x2, y2) = (points[k + 1].0, points[k + 1].1);
    // Lagrange parabola, vertex value
    let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    let c = y1 - a * x1 * x1 - b * x1;
    c - b * b / (4.0 * a)
}

fn radii_through_peak(ratio: f64) -> Vec<f64> {
    let (a_peak, _) = ThickSphere {
        inner: 1.0,
        outer: ratio,
        shear_modulus: 1.0,
    }
    .peak();
    let top = 1.0 + 1.6 * (a_peak - 1.0);
    let n = 24;
    (1..=n)
        .map(|i| 1.0 + (top - 1.0) * i as f64 / n as f64)
        .collect()
}

/// `tol`: the largest relative pressure error along the path; `peak_tol`:
/// the error of the pressure maximum.
fn check(ratio: f64, n_radial: usize, n_angular: usize, tol: f64, peak_tol: f64) -> (f64, f64) {
    let radii = radii_through_peak(ratio);
    let r = run(ratio, n_radial, n_angular, &radii);
    let sphere = ThickSphere {
        inner: 1.0,
        outer: ratio,
        shear_modulus: 1.0,
    };
    let (a_peak, p_peak) = sphere.peak();
    let mut worst: f64 = 0.0;
    let (mut before, mut after) = (0, 0);
    for &(a, pf, pe) in &r.points {
        let err = (pf - pe).abs() / pe.abs();
        worst = worst.max(err);
        if a < a_peak {
            before += 1
        } else {
            after += 1
        }
    }
    let peak_err = (parabola_peak(&r.points) - p_peak).abs() / p_peak;
    println!(
        "B/A = {ratio}: {n_radial}x{n_angular} elements, {} points ({before} before / {after} after the peak at a/A = {a_peak:.4}), \
         max rel. pressure error {worst:.3e}, peak p/mu = {p_peak:.5} error {peak_err:.3e}, Newton iterations {:?}",
        r.points.len(),
        r.path.iter().map(|p| p.newton.iterations).collect::<Vec<_>>()
    );
    assert!(before >= 3 && after >= 3);
    // work count pinned: at most 4 Newton iterations per volume step
    let total: usize = r.path.iter().map(|p| p.newton.iterations).sum();
    assert!(total <= 4 * r.path.len(), "{total} Newton iterations");
    assert!(worst < tol, "pressure error {worst:e}");
    assert!(peak_err < peak_tol, "peak error {peak_err:e}");
    (worst, peak_err)
}

#[test]
fn sphere_ratio_1_1() {
    // achieved 6.7e-5 and 1.2e-6
    check(1.1, 2, 4, 1.5e-4, 3e-6);
}

#[test]
fn sphere_ratio_1_5() {
    // achieved 2.7e-4 and 6.4e-6
    check(1.5, 3, 4, 5e-4, 1.5e-5);
}

#[test]
fn sphere_ratio_2() {
    // achieved 8.0e-4 and 1.3e-5
    check(2.0, 4, 4, 1.6e-3, 3e-5);
}

/// Error of the pressure at `a = 1.4 A` (B/A = 2) on meshes `n x n`.
fn error_at(n: usize) -> f64 {
    let r = run(2.0, n, n, &[1.1, 1.2, 1.3, 1.4]);
    let &(_, pf, pe) = r.points.last().unwrap();
    (pf - pe).abs() / pe
}

#[test]
fn mesh_convergence_rate_is_measured() {
    let sizes = [1, 2, 4];
    let errors: Vec<f64> = sizes.iter().map(|&n| error_at(n)).collect();
    let rates: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("B/A = 2, a = 1.4 A: meshes {sizes:?} (n x n), rel. errors {errors:?}, observed rates {rates:.2?}");
    assert!(
        errors.windows(2).all(|e| e[1] < e[0]),
        "error must decrease with refinement"
    );
    // Q9 displacements: fourth order in the pressure here (measured 5.3
    // and 4.4 on 1 -> 2 -> 4)
    assert!(rates.iter().all(|&r| r > 3.8), "rates {rates:?}");
}

#[test]
fn newton_converges_quadratically() {
    // one large volume step from the reference state, B/A = 2, a = 1.5 A
    let mu = 1.0;
    let sphere = ThickSphere {
        inner: 1.0,
        outer: 2.0,
        shear_modulus: mu,
    };
    let mesh = spherical_shell_quarter(1.0, 2.0, 2, 2).unwrap();
    let problem = Problem::new(
        mesh,
        NeoHookean::new(mu),
        &[("axis", 0), ("symmetry", 1)],
        "inner",
    )
    .unwrap();
    let mut params = VolumeControlParams::default();
    params.newton.tolerance = 1e-13;
    let (path, _) =
        solve_volume_controlled(&problem, &[0.5 * sphere.volume_change(1.5)], &params).unwrap();
    let norms = &path[0].newton.residual_norms;
    let ratios: Vec<f64> = norms.windows(2).map(|w| w[1] / (w[0] * w[0])).collect();
    println!(
        "residual norms {norms:?}; |G_k+1| / |G_k|^2 = {ratios:?}; steps {:?}",
        path[0].newton.step_lengths
    );
    // the asymptotic iterations (|G| < 1e-2, above round-off) are quadratic
    let asymptotic: Vec<f64> = norms
        .windows(2)
        .filter(|w| w[0] < 1e-2 && w[1] > 1e-14)
        .map(|w| w[1] / (w[0] * w[0]))
        .collect();
    assert!(!asymptotic.is_empty());
    assert!(
        asymptotic.iter().all(|&c| c < 10.0),
        "not quadratic: {asymptotic:?}"
    );
}

#[test]
fn dense_lu_sparse_lu_and_lblt_give_the_same_path() {
    let radii = radii_through_peak(2.0);
    let t0 = std::time::Instant::now();
    let dense = run_with(2.0, 4, 4, &radii, LinearSolver::DenseLu);
    let t1 = std::time::Instant::now();
    let sparse = run_with(2.0, 4, 4, &radii, LinearSolver::SparseLu);
    let t2 = std::time::Instant::now();
    let lblt = run_with(2.0, 4, 4, &radii, LinearSolver::SparseLblt);
    println!(
        "B/A = 2, 4x4, {} points: dense {:?}, sparse LU {:?}",
        radii.len(),
        t1 - t0,
        t2 - t1
    );
    for other in [&sparse, &lblt] {
        for (d, s) in dense.path.iter().zip(&other.path) {
            assert!((d.pressure - s.pressure).abs() <= 1e-10 * d.pressure.abs());
            assert!((d.energy - s.energy).abs() <= 1e-10 * d.energy.abs());
            assert!((d.volume - s.volume).abs() <= 1e-12 * d.volume.abs());
            assert_eq!(d.newton.iterations, s.newton.iterations);
        }
    }
}
