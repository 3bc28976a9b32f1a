//! Verification cases (spec section 7), run by `shellwave verify`.
//!
//! * [`sphere_case`], [`sphere_convergence`]: the thick-walled
//!   incompressible neo-Hookean sphere under volume-controlled inflation
//!   against the closed form [`ThickSphere`],
//!   `p = mu [f(b/B) - f(a/A)]`, `f(l) = 2/l + 1/(2 l^4)`, before and after
//!   the pressure maximum, the peak pressure, and the observed
//!   mesh-convergence rate.
//! * [`material_fd_check`], [`element_fd_check`], [`assembly_fd_check`]:
//!   central finite differences of the stress and tangent of the material,
//!   of the residual and tangent of one Q9/P1 element (off the axis and
//!   touching it), and of the global residual and tangent of the
//!   volume-controlled problem (cavity terms included).
//! * [`patch_test`]: a homogeneous isochoric stretch on a patch of
//!   distorted straight-edged elements touching the axis is reproduced
//!   exactly (interior nodal forces vanish to round-off).
//! * [`newton_quadratic_check`]: Newton's iterates near a solution satisfy
//!   `e_(k+1) <= C e_k^2`; the observed order is reported.
//! * [`sphere_path`]: the dimensional pressure-volume path of a full
//!   sphere (support of `shellwave shell --kind sphere`).
//!
//! [`run_report`] / [`run_all`] run every case and compare each measured
//! quantity with its bound ([`VerificationCase`]). Errors are reported as
//! failed cases, never as panics. Finite-difference "relative errors" are
//! `max |analytic - fd| / max |analytic|` over each block of entries (the
//! largest over blocks and samples).
//!
//! The sphere model is the meridional quarter annulus
//! ([`spherical_shell_quarter`]) with `u_r = 0` on the axis and `u_z = 0`
//! on the equatorial plane: its solid of revolution is a hemisphere, so its
//! cavity volume change and energy are half the full sphere's.

use std::time::Instant;

pub mod harmonic;

use serde::{Deserialize, Serialize};

use crate::assembly::{Problem, State};
use crate::continuation::volume::solve_volume_controlled_observed;
use crate::continuation::{solve_volume_controlled, VolumeControlParams};
use crate::element::q9p1::{self, DISPLACEMENT_DOFS, PRESSURE_DOFS};
use crate::error::ShellError;
use crate::material::{Material, NeoHookean};
use crate::mesh::sphere::spherical_shell_quarter;
use crate::reference::ThickSphere;
use crate::stability::StabilityAnalyser;
use crate::tensor::Mat3;

/// Tolerance on the relative sphere pressure errors (acceptance: 0.5%).
pub const SPHERE_TOLERANCE: f64 = 5e-3;
/// Tolerance on finite-difference relative errors.
pub const FD_TOLERANCE: f64 = 1e-6;
/// Tolerance of the patch test (relative interior residual).
pub const PATCH_TOLERANCE: f64 = 1e-10;
/// Lowest accepted observed mesh-convergence rate of the sphere pressure
/// (Q9/P1: the pressure, an energy derivative, converges like the energy,
/// `O(h^4)`).
pub const MIN_CONVERGENCE_RATE: f64 = 3.0;
/// Lowest accepted observed order of Newton's method.
pub const MIN_NEWTON_ORDER: f64 = 1.8;
/// Largest accepted `|G_(k+1)| / |G_k|^2` in the asymptotic iterations.
pub const MAX_NEWTON_CONSTANT: f64 = 10.0;
/// The inner stretches of a sphere case run from 1 to
/// `1 + SPHERE_RANGE (a_peak/A - 1)`.
pub const SPHERE_RANGE: f64 = 1.6;
/// Number of equal stretch steps of a sphere case (a cluster of
/// [`PEAK_CLUSTER`] + 1 points is added around the exact peak).
pub const SPHERE_STEPS: usize = 24;
/// Sub-intervals of the point cluster around the peak (one coarse step
/// either side of the exact maximum), where the FE peak is located by a
/// parabola through the three highest-lying samples.
pub const PEAK_CLUSTER: usize = 16;

/// Fixed-seed pseudo-random numbers (reproducible checks, no dependency).
#[derive(Debug, Clone)]
struct Rng(u64);

impl Rng {
    /// Uniform in `[-1, 1)`.
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Largest absolute difference over largest reference magnitude; NaN if any
/// entry is not finite.
#[derive(Debug, Clone, Copy, Default)]
struct ErrorAcc {
    diff: f64,
    reference: f64,
    bad: bool,
}

impl ErrorAcc {
    fn add(&mut self, analytic: f64, approx: f64) {
        if !(analytic.is_finite() && approx.is_finite()) {
            self.bad = true;
        }
        self.diff = self.diff.max((analytic - approx).abs());
        self.reference = self.reference.max(analytic.abs());
    }

    fn relative(&self) -> f64 {
        if self.bad {
            f64::NAN
        } else {
            self.diff / self.reference.max(f64::MIN_POSITIVE)
        }
    }
}

/// NaN-propagating maximum.
fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

// ---------------------------------------------------------------------------
// Thick sphere

/// One sample of a sphere case: FE and closed-form pressure at the inner
/// stretch given by the FE cavity volume.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SphereCurvePoint {
    /// Inner stretch `a/A` (from the cavity volume, exact for the mesh).
    pub stretch: f64,
    /// FE cavity pressure `p/mu`.
    pub p_fe: f64,
    /// Closed-form pressure `p/mu`.
    pub p_exact: f64,
    /// `|p_fe - p_exact| / |p_exact|`.
    pub rel_error: f64,
    /// Newton iterations of this point.
    pub newton_iterations: usize,
}

/// Result of [`sphere_case`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphereCaseResult {
    /// `B/A`.
    pub ratio: f64,
    /// Elements through the wall.
    pub n_radial: usize,
    /// Elements along the quarter meridian.
    pub n_angular: usize,
    /// Samples with `a` below the exact peak stretch.
    pub points_before_peak: usize,
    /// Samples with `a` above it.
    pub points_after_peak: usize,
    /// Largest relative pressure error before the peak.
    pub max_error_before_peak: f64,
    /// Largest relative pressure error after the peak.
    pub max_error_after_peak: f64,
    /// Exact stretch `a/A` of the pressure maximum.
    pub peak_stretch_exact: f64,
    /// FE stretch of the pressure maximum (parabola through the highest samples).
    pub peak_stretch_fe: f64,
    /// Exact peak pressure `p_max/mu`.
    pub peak_pressure_exact: f64,
    /// FE peak pressure `p_max/mu`.
    pub peak_pressure_fe: f64,
    /// `|p_max,fe - p_max| / p_max`.
    pub peak_error: f64,
    /// Newton iterations over the whole path.
    pub newton_iterations: usize,
    /// Most Newton iterations of one point.
    pub max_newton_iterations: usize,
    /// Wall time (s).
    pub wall_s: f64,
    /// The samples.
    pub curve: Vec<SphereCurvePoint>,
}

/// Vertex `(x, y)` of the parabola through three points.
fn parabola_vertex(p: [(f64, f64); 3]) -> Option<(f64, f64)> {
    let [(x0, y0), (x1, y1), (x2, y2)] = p;
    let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    let c = y1 - a * x1 * x1 - b * x1;
    let x = -b / (2.0 * a);
    let y = c - b * b / (4.0 * a);
    (a < 0.0 && x.is_finite() && y.is_finite()).then_some((x, y))
}

/// Inner stretches of a sphere case: [`SPHERE_STEPS`] equal steps from 1 to
/// `1 + SPHERE_RANGE (a_peak - 1)` plus a cluster of [`PEAK_CLUSTER`]
/// sub-steps over one coarse step either side of the exact peak.
fn sphere_stretches(a_peak: f64) -> Vec<f64> {
    let top = 1.0 + SPHERE_RANGE * (a_peak - 1.0);
    let h = (top - 1.0) / SPHERE_STEPS as f64;
    let mut a: Vec<f64> = (1..=SPHERE_STEPS)
        .map(|i| 1.0 + h * i as f64)
        .chain((0..=PEAK_CLUSTER).map(|j| a_peak - h + 2.0 * h * j as f64 / PEAK_CLUSTER as f64))
        .collect();
    a.sort_by(f64::total_cmp);
    a.dedup_by(|x, y| (*x - *y).abs() < 1e-3 * h);
    a
}

fn sphere_problem(
    inner: f64,
    outer: f64,
    mu: f64,
    n_radial: usize,
    n_angular: usize,
) -> Result<Problem<NeoHookean>, ShellError> {
    let mesh = spherical_shell_quarter(inner, outer, n_radial, n_angular)?;
    Problem::new(
        mesh,
        NeoHookean::new(mu),
        &[("axis", 0), ("symmetry", 1)],
        "inner",
    )
}

/// Thick sphere `A = 1`, `B = ratio`, `mu = 1` on an `n_radial x n_angular`
/// quarter mesh, inflated under volume control through the pressure
/// maximum ([`SPHERE_RANGE`], [`SPHERE_STEPS`], [`PEAK_CLUSTER`]), compared
/// with the closed form at the FE cavity volumes.
pub fn sphere_case(
    ratio: f64,
    n_radial: usize,
    n_angular: usize,
) -> Result<SphereCaseResult, ShellError> {
    let t0 = Instant::now();
    if !(ratio.is_finite() && ratio > 1.0) {
        return Err(ShellError::InvalidInput(format!(
            "sphere case needs B/A > 1, got {ratio}"
        )));
    }
    let sphere = ThickSphere {
        inner: 1.0,
        outer: ratio,
        shear_modulus: 1.0,
    };
    let (a_peak, p_peak) = sphere.peak();
    let stretches = sphere_stretches(a_peak);
    let problem = sphere_problem(1.0, ratio, 1.0, n_radial, n_angular)?;
    // the quarter model's cavity is half the sphere's
    let dvs: Vec<f64> = stretches
        .iter()
        .map(|&a| 0.5 * sphere.volume_change(a))
        .collect();
    let (path, _) = solve_volume_controlled(&problem, &dvs, &VolumeControlParams::default())?;
    let curve: Vec<SphereCurvePoint> = path
        .iter()
        .map(|pt| {
            let a = sphere.inner_radius(2.0 * pt.volume_change);
            let p_exact = sphere.pressure(a);
            SphereCurvePoint {
                stretch: a,
                p_fe: pt.pressure,
                p_exact,
                rel_error: (pt.pressure - p_exact).abs() / p_exact.abs(),
                newton_iterations: pt.newton.iterations,
            }
        })
        .collect();
    let (mut before, mut after) = (0, 0);
    let (mut e_before, mut e_after) = (0.0_f64, 0.0_f64);
    for c in &curve {
        if c.stretch < a_peak {
            before += 1;
            e_before = nan_max(e_before, c.rel_error);
        } else {
            after += 1;
            e_after = nan_max(e_after, c.rel_error);
        }
    }
    let k = (0..curve.len())
        .max_by(|&i, &j| curve[i].p_fe.total_cmp(&curve[j].p_fe))
        .filter(|&k| k > 0 && k + 1 < curve.len())
        .ok_or_else(|| {
            ShellError::InvalidInput(format!(
                "sphere B/A = {ratio}: the FE pressure maximum is not bracketed by the samples"
            ))
        })?;
    let (a_fe, p_fe) = parabola_vertex([
        (curve[k - 1].stretch, curve[k - 1].p_fe),
        (curve[k].stretch, curve[k].p_fe),
        (curve[k + 1].stretch, curve[k + 1].p_fe),
    ])
    .ok_or_else(|| {
        ShellError::InvalidInput(format!(
            "sphere B/A = {ratio}: no parabolic maximum through the highest samples"
        ))
    })?;
    Ok(SphereCaseResult {
        ratio,
        n_radial,
        n_angular,
        points_before_peak: before,
        points_after_peak: after,
        max_error_before_peak: e_before,
        max_error_after_peak: e_after,
        peak_stretch_exact: a_peak,
        peak_stretch_fe: a_fe,
        peak_pressure_exact: p_peak,
        peak_pressure_fe: p_fe,
        peak_error: (p_fe - p_peak).abs() / p_peak,
        newton_iterations: curve.iter().map(|c| c.newton_iterations).sum(),
        max_newton_iterations: curve.iter().map(|c| c.newton_iterations).max().unwrap_or(0),
        wall_s: t0.elapsed().as_secs_f64(),
        curve,
    })
}

/// Result of [`sphere_convergence`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceResult {
    /// `B/A`.
    pub ratio: f64,
    /// Meshes `[n_radial, n_angular]`, coarse to fine.
    pub meshes: Vec<[usize; 2]>,
    /// Largest relative pressure error over the path (before and after the peak).
    pub max_errors: Vec<f64>,
    /// Relative peak-pressure errors.
    pub peak_errors: Vec<f64>,
    /// Observed rates of `max_errors`, `ln(e_i / e_(i+1)) / ln(h_i / h_(i+1))`
    /// with `h ~ 1/sqrt(n_radial n_angular)` (`log2(e_h / e_(h/2))` for halvings).
    pub rates: Vec<f64>,
    /// Observed rates of `peak_errors`.
    pub peak_rates: Vec<f64>,
    /// The rate between the two finest meshes (NaN with fewer than two meshes).
    pub observed_rate: f64,
    /// Wall time (s).
    pub wall_s: f64,
}

fn observed_rates(errors: &[f64], h: &[f64]) -> Vec<f64> {
    errors
        .windows(2)
        .zip(h.windows(2))
        .map(|(e, h)| (e[0] / e[1]).ln() / (h[0] / h[1]).ln())
        .collect()
}

/// [`sphere_case`] on each of `meshes` (`(n_radial, n_angular)`, coarse to
/// fine) and the observed convergence rates of the errors.
pub fn sphere_convergence(
    ratio: f64,
    meshes: &[(usize, usize)],
) -> Result<ConvergenceResult, ShellError> {
    let t0 = Instant::now();
    let mut max_errors = Vec::with_capacity(meshes.len());
    let mut peak_errors = Vec::with_capacity(meshes.len());
    for &(nr, na) in meshes {
        let c = sphere_case(ratio, nr, na)?;
        max_errors.push(nan_max(c.max_error_before_peak, c.max_error_after_peak));
        peak_errors.push(c.peak_error);
    }
    let h: Vec<f64> = meshes
        .iter()
        .map(|&(nr, na)| 1.0 / ((nr * na) as f64).sqrt())
        .collect();
    let rates = observed_rates(&max_errors, &h);
    Ok(ConvergenceResult {
        ratio,
        meshes: meshes.iter().map(|&(a, b)| [a, b]).collect(),
        observed_rate: rates.last().copied().unwrap_or(f64::NAN),
        peak_rates: observed_rates(&peak_errors, &h),
        rates,
        max_errors,
        peak_errors,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

// ---------------------------------------------------------------------------
// Finite-difference checks

/// Result of a finite-difference check of a first derivative (gradient) and
/// a second derivative (Hessian) against central differences.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FdResult {
    /// What was checked.
    pub name: String,
    /// Relative error of the analytic gradient vs FD of the energy.
    pub gradient_error: f64,
    /// Relative error of the analytic Hessian vs FD of the gradient.
    pub hessian_error: f64,
    /// Sample states checked.
    pub samples: usize,
    /// Central-difference step.
    pub step: f64,
}

/// Neo-Hookean mixed stress `dPi/dF` against central differences of
/// `Pi(F, p) = W(F) - p (J - 1)` and the mixed tangent against central
/// differences of the stress, at random `F` (axisymmetric structure and
/// general) and pressures.
pub fn material_fd_check() -> FdResult {
    let m = NeoHookean::new(1.7);
    let h = 1e-6;
    let mut rng = Rng(0x5eed_0001);
    let (mut es, mut et) = (0.0_f64, 0.0_f64);
    let mut samples = 0;
    for sample in 0..8 {
        let mut f: Mat3 = crate::tensor::IDENTITY;
        for i in 0..3 {
            for j in 0..3 {
                f[i][j] += 0.3 * rng.uniform();
            }
        }
        if sample % 2 == 0 {
            // axisymmetric structure [[., ., 0], [., ., 0], [0, 0, r/R]]
            f[0][2] = 0.0;
            f[1][2] = 0.0;
            f[2][0] = 0.0;
            f[2][1] = 0.0;
        }
        let p = 1.7 * (1.0 + 1.5 * rng.uniform());
        let s = m.mixed_first_piola(&f, p);
        let a = m.mixed_tangent(&f, p);
        let (mut acc_s, mut acc_t) = (ErrorAcc::default(), ErrorAcc::default());
        for k in 0..3 {
            for l in 0..3 {
                let (mut fp, mut fm) = (f, f);
                fp[k][l] += h;
                fm[k][l] -= h;
                let fd = (m.mixed_energy(&fp, p) - m.mixed_energy(&fm, p)) / (2.0 * h);
                acc_s.add(s[k][l], fd);
                let (sp, sm) = (m.mixed_first_piola(&fp, p), m.mixed_first_piola(&fm, p));
                for i in 0..3 {
                    for j in 0..3 {
                        acc_t.add(a[3 * i + j][3 * k + l], (sp[i][j] - sm[i][j]) / (2.0 * h));
                    }
                }
            }
        }
        es = nan_max(es, acc_s.relative());
        et = nan_max(et, acc_t.relative());
        samples += 1;
    }
    FdResult {
        name: "neo-Hookean material".into(),
        gradient_error: es,
        hessian_error: et,
        samples,
        step: h,
    }
}

/// A curved, distorted, randomly perturbed element; `r0 = 0` puts its
/// `xi = -1` edge on the axis.
fn fd_element_geometry(r0: f64, rng: &mut Rng) -> [[f64; 2]; 9] {
    let mut x = crate::element::distorted_element(r0);
    for (a, xa) in x.iter_mut().enumerate() {
        // node a = i + 3 j: the axis edge is i = 0
        if !(r0 == 0.0 && a % 3 == 0) {
            xa[0] += 0.03 * rng.uniform();
        }
        xa[1] += 0.03 * rng.uniform();
    }
    x
}

/// Q9/P1 element residual (`dE_e/du`, `dE_e/dp`) against central
/// differences of the element energy, and the element tangent (`K_uu`,
/// `K_up`) against central differences of the residual, on a randomly
/// deformed element (`touching_axis`: with an edge on the axis, whose
/// nodes keep `u_r = 0`, their `u_r` not differentiated).
pub fn element_fd_check(touching_axis: bool) -> Result<FdResult, ShellError> {
    let m = NeoHookean::new(1.3);
    let h = 1e-6;
    let mut rng = Rng(if touching_axis {
        0x5eed_0003
    } else {
        0x5eed_0002
    });
    let r0 = if touching_axis { 0.0 } else { 0.7 };
    let (mut eg, mut eh) = (0.0_f64, 0.0_f64);
    let samples = 3;
    for _ in 0..samples {
        let x = fd_element_geometry(r0, &mut rng);
        let mut u = [[0.0; 2]; 9];
        for (a, ua) in u.iter_mut().enumerate() {
            *ua = [0.06 * rng.uniform(), 0.06 * rng.uniform()];
            if touching_axis && a % 3 == 0 {
                ua[0] = 0.0;
            }
        }
        let p = [
            1.3 * (1.0 + 0.5 * rng.uniform()),
            0.3 * rng.uniform(),
            0.3 * rng.uniform(),
        ];
        let out = q9p1::evaluate(&m, &x, &u, &p, 0, true)?;
        let (mut g_u, mut g_p) = (ErrorAcc::default(), ErrorAcc::default());
        let (mut k_uu, mut k_up) = (ErrorAcc::default(), ErrorAcc::default());
        for d in 0..DISPLACEMENT_DOFS {
            if touching_axis && (d / 2) % 3 == 0 && d % 2 == 0 {
                continue; // u_r = 0 on the axis
            }
            let (mut up, mut um) = (u, u);
            up[d / 2][d % 2] += h;
            um[d / 2][d % 2] -= h;
            let ep = q9p1::evaluate(&m, &x, &up, &p, 0, false)?;
            let em = q9p1::evaluate(&m, &x, &um, &p, 0, false)?;
            g_u.add(out.residual_u[d], (ep.energy - em.energy) / (2.0 * h));
            for d2 in 0..DISPLACEMENT_DOFS {
                let fd = (ep.residual_u[d2] - em.residual_u[d2]) / (2.0 * h);
                k_uu.add(out.k_uu[d2][d], fd);
            }
            for q in 0..PRESSURE_DOFS {
                let fd = (ep.residual_p[q] - em.residual_p[q]) / (2.0 * h);
                k_up.add(out.k_up[d][q], fd);
            }
        }
        for q in 0..PRESSURE_DOFS {
            let (mut pp, mut pm) = (p, p);
            pp[q] += h;
            pm[q] -= h;
            let ep = q9p1::evaluate(&m, &x, &u, &pp, 0, false)?;
            let em = q9p1::evaluate(&m, &x, &u, &pm, 0, false)?;
            g_p.add(out.residual_p[q], (ep.energy - em.energy) / (2.0 * h));
            for d in 0..DISPLACEMENT_DOFS {
                if touching_axis && (d / 2) % 3 == 0 && d % 2 == 0 {
                    continue;
                }
                k_up.add(
                    out.k_up[d][q],
                    (ep.residual_u[d] - em.residual_u[d]) / (2.0 * h),
                );
            }
        }
        eg = nan_max(eg, nan_max(g_u.relative(), g_p.relative()));
        eh = nan_max(eh, nan_max(k_uu.relative(), k_up.relative()));
    }
    Ok(FdResult {
        name: if touching_axis {
            "Q9/P1 element touching the axis".into()
        } else {
            "Q9/P1 element off the axis".into()
        },
        gradient_error: eg,
        hessian_error: eh,
        samples,
        step: h,
    })
}

/// Global residual `G` of the volume-controlled quarter sphere (`B/A = 1.5`,
/// 2x2 elements) against central differences of the Lagrangian
/// `L = E - P (V - V*)`, and the global tangent `K` against central
/// differences of `G`, at a random state.
pub fn assembly_fd_check() -> Result<FdResult, ShellError> {
    let p = sphere_problem(1.0, 1.5, 1.0, 2, 2)?;
    let n = p.unknowns();
    let mut rng = Rng(0x5eed_0004);
    let dx: Vec<f64> = (0..n).map(|_| 0.03 * rng.uniform()).collect();
    let s = p.update(&p.reference_state(), &dx, 1.0);
    let target = p.cavity_volume(&s) + 0.05;
    let ev = p.evaluate(&s, target, true)?;
    let k = ev
        .tangent
        .as_ref()
        .ok_or_else(|| ShellError::InvalidInput("tangent missing".into()))?
        .to_dense();
    let h = 1e-6;
    let lagrangian = |st: &State| -> Result<f64, ShellError> {
        let e = p.evaluate(st, target, false)?;
        Ok(e.energy - st.cavity_pressure * (e.volume - target))
    };
    let (mut acc_g, mut acc_k) = (ErrorAcc::default(), ErrorAcc::default());
    let mut e = vec![0.0; n];
    for j in 0..n {
        e[j] = 1.0;
        let (sp, sm) = (p.update(&s, &e, h), p.update(&s, &e, -h));
        e[j] = 0.0;
        acc_g.add(
            ev.residual[j],
            (lagrangian(&sp)? - lagrangian(&sm)?) / (2.0 * h),
        );
        let gp = p.evaluate(&sp, target, false)?.residual;
        let gm = p.evaluate(&sm, target, false)?.residual;
        for i in 0..n {
            acc_k.add(k[(i, j)], (gp[i] - gm[i]) / (2.0 * h));
        }
    }
    Ok(FdResult {
        name: "global assembly, volume control (quarter sphere 2x2)".into(),
        gradient_error: acc_g.relative(),
        hessian_error: acc_k.relative(),
        samples: 1,
        step: h,
    })
}

// ---------------------------------------------------------------------------
// Patch test

/// Result of [`patch_test`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PatchTestResult {
    /// Largest interior nodal force over the largest boundary nodal force.
    pub interior_residual: f64,
    /// Largest incompressibility residual `|int (J - 1) N^p dV|` over the
    /// patch volume.
    pub incompressibility_residual: f64,
    /// Elements of the patch.
    pub elements: usize,
    /// Stretch `lambda` of the deformation `r = lambda R`, `z = Z / lambda^2`.
    pub stretch: f64,
}

/// Patch test: the homogeneous isochoric stretch `r = lambda R`,
/// `z = Z / lambda^2` with a uniform pressure on a 2x2 patch of distorted
/// straight-edged Q9 elements on `[0, 1]^2` (touching the axis) is an
/// exact solution: the nodal forces of every node off the boundary (and the
/// axial forces on the axis) vanish and `J = 1`. With straight edges the
/// integrands are polynomials integrated exactly by 3x3 Gauss, so the
/// residual is round-off.
pub fn patch_test() -> Result<PatchTestResult, ShellError> {
    let mu = 1.0;
    let lambda = 1.2;
    // any uniform pressure is in equilibrium
    let pressure = 0.4 * mu;

    // 3x3 vertex grid, interior vertex and edge vertices moved along the edges
    let mut v = [[[0.0; 2]; 3]; 3];
    for (j, row) in v.iter_mut().enumerate() {
        for (i, x) in row.iter_mut().enumerate() {
            *x = [0.5 * i as f64, 0.5 * j as f64];
        }
    }
    v[1][1] = [0.58, 0.43]; // interior vertex
    v[0][1][0] = 0.45; // bottom edge
    v[2][1][0] = 0.55; // top edge
    v[1][0][1] = 0.6; // axis edge (R = 0)
    v[1][2][1] = 0.38; // outer edge

    // 5x5 nodes: bilinear interpolation of the vertices inside each element
    let mut nodes = [[[0.0; 2]; 5]; 5];
    for ej in 0..2 {
        for ei in 0..2 {
            let c = [v[ej][ei], v[ej][ei + 1], v[ej + 1][ei], v[ej + 1][ei + 1]];
            for lj in 0..3 {
                for li in 0..3 {
                    let (s, t) = (0.5 * li as f64, 0.5 * lj as f64);
                    let mut x = [0.0; 2];
                    for k in 0..2 {
                        x[k] = (1.0 - s) * (1.0 - t) * c[0][k]
                            + s * (1.0 - t) * c[1][k]
                            + (1.0 - s) * t * c[2][k]
                            + s * t * c[3][k];
                    }
                    nodes[2 * ej + lj][2 * ei + li] = x;
                }
            }
        }
    }
    let m = NeoHookean::new(mu);
    let mut force = [[[0.0; 2]; 5]; 5];
    let mut incompressibility = 0.0_f64;
    let mut volume = 0.0;
    for ej in 0..2 {
        for ei in 0..2 {
            let mut x = [[0.0; 2]; 9];
            let mut u = [[0.0; 2]; 9];
            for lj in 0..3 {
                for li in 0..3 {
                    let xr = nodes[2 * ej + lj][2 * ei + li];
                    x[li + 3 * lj] = xr;
                    u[li + 3 * lj] = [(lambda - 1.0) * xr[0], (lambda.powi(-2) - 1.0) * xr[1]];
                }
            }
            let out = q9p1::evaluate(&m, &x, &u, &[pressure, 0.0, 0.0], 2 * ej + ei, false)?;
            for lj in 0..3 {
                for li in 0..3 {
                    for k in 0..2 {
                        force[2 * ej + lj][2 * ei + li][k] += out.residual_u[2 * (li + 3 * lj) + k];
                    }
                }
            }
            for r in out.residual_p {
                incompressibility = nan_max(incompressibility, r.abs());
            }
            volume += out.deformed_volume;
        }
    }
    let (mut interior, mut boundary) = (ErrorAcc::default(), 0.0_f64);
    for j in 0..5 {
        for i in 0..5 {
            for k in 0..2 {
                let f = force[j][i][k];
                // off the boundary, or the axial force on the axis
                let inside = j > 0 && j < 4 && (i > 0 || k == 1) && i < 4;
                if inside {
                    interior.add(f, 0.0);
                } else {
                    boundary = nan_max(boundary, f.abs());
                }
            }
        }
    }
    Ok(PatchTestResult {
        interior_residual: if interior.bad {
            f64::NAN
        } else {
            interior.reference / boundary.max(f64::MIN_POSITIVE)
        },
        incompressibility_residual: incompressibility / volume,
        elements: 4,
        stretch: lambda,
    })
}

// ---------------------------------------------------------------------------
// Newton

/// Result of [`newton_quadratic_check`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NewtonCheckResult {
    /// The case.
    pub case: String,
    /// Normalised residual norms `e_k` of the iterates.
    pub residual_norms: Vec<f64>,
    /// Line-search step lengths.
    pub step_lengths: Vec<f64>,
    /// Observed order `ln(e_(k+1)/e_k) / ln(e_k/e_(k-1))` of the last
    /// triple of full steps above round-off.
    pub observed_order: f64,
    /// Largest `e_(k+1) / e_k^2` over the asymptotic full steps
    /// (`e_k < 1e-2`, `e_(k+1)` above round-off).
    pub quadratic_constant: f64,
}

/// Round-off floor of the normalised residual norm.
const NEWTON_FLOOR: f64 = 1e-13;

/// One large volume step of the `B/A = 2` sphere (2x2 elements) from the
/// reference state to `a = 1.5 A`, Newton tolerance `1e-14`: the observed
/// order and quadratic constant of the final iterations.
pub fn newton_quadratic_check() -> Result<NewtonCheckResult, ShellError> {
    let sphere = ThickSphere {
        inner: 1.0,
        outer: 2.0,
        shear_modulus: 1.0,
    };
    let problem = sphere_problem(1.0, 2.0, 1.0, 2, 2)?;
    let mut params = VolumeControlParams::default();
    params.newton.tolerance = 1e-14;
    params.newton.max_iterations = 40;
    let (path, _) = solve_volume_controlled(&problem, &[0.5 * sphere.volume_change(1.5)], &params)
        .or_else(|_| {
            // round-off may keep the last iterate just above 1e-14
            params.newton.tolerance = 1e-13;
            solve_volume_controlled(&problem, &[0.5 * sphere.volume_change(1.5)], &params)
        })?;
    let info = path
        .first()
        .map(|p| p.newton.clone())
        .ok_or_else(|| ShellError::InvalidInput("no Newton record".into()))?;
    let e = &info.residual_norms;
    let full = |k: usize| info.step_lengths.get(k).is_some_and(|&a| a == 1.0);
    let mut order = f64::NAN;
    for k in 1..e.len().saturating_sub(1) {
        if e[k + 1] > NEWTON_FLOOR && e[k] < 1e-1 && full(k) && full(k - 1) {
            order = (e[k + 1] / e[k]).ln() / (e[k] / e[k - 1]).ln();
        }
    }
    let mut constant = f64::NAN;
    for k in 0..e.len().saturating_sub(1) {
        if e[k] < 1e-2 && e[k + 1] > NEWTON_FLOOR && full(k) {
            let c = e[k + 1] / (e[k] * e[k]);
            constant = if constant.is_nan() {
                c
            } else {
                constant.max(c)
            };
        }
    }
    Ok(NewtonCheckResult {
        case: "sphere B/A = 2, 2x2 elements, one volume step to a = 1.5 A".into(),
        residual_norms: info.residual_norms,
        step_lengths: info.step_lengths,
        observed_order: order,
        quadratic_constant: constant,
    })
}

// ---------------------------------------------------------------------------
// Dimensional sphere path

/// One point of [`sphere_path`] (full sphere, SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpherePathPoint {
    /// Cavity volume change of the full sphere (m^3).
    pub dv_m3: f64,
    /// FE cavity pressure (Pa).
    #[serde(rename = "p_Pa")]
    pub p_pa: f64,
    /// Closed-form pressure at the same cavity volume (Pa).
    #[serde(rename = "p_exact_Pa")]
    pub p_exact_pa: f64,
    /// Inner stretch `a/A` from the cavity volume.
    pub inner_stretch: f64,
    /// Axial displacement of the inner pole (m); `a - A` for the exact solution.
    pub u_pole_m: f64,
    /// Strain energy of the full sphere (J).
    #[serde(rename = "U_J")]
    pub u_j: f64,
    /// Stable under the prescribed volume (no negative or zero eigenvalue
    /// of the constrained tangent; axisymmetric, equatorially symmetric modes).
    pub stable: bool,
    /// Stable with the pressure held fixed instead (lost past the maximum).
    pub stable_pressure_control: bool,
    /// Newton iterations of this point.
    pub newton_iterations: usize,
}

/// Default mesh of [`sphere_path`]: `n_radial = clamp(ceil(4 (B/A - 1)), 2, 16)`,
/// `n_angular = 4` (under 0.1% pressure error through the maximum for
/// `B/A <= 2`, see [`sphere_case`]).
pub fn default_sphere_mesh(inner_radius: f64, outer_radius: f64) -> (usize, usize) {
    let ratio = outer_radius / inner_radius;
    let nr = if ratio.is_finite() {
        (4.0 * (ratio - 1.0)).ceil().clamp(2.0, 16.0) as usize
    } else {
        2
    };
    (nr, 4)
}

/// [`sphere_path_with_mesh`] on [`default_sphere_mesh`].
pub fn sphere_path(
    inner_radius: f64,
    outer_radius: f64,
    mu: f64,
    dv_max: f64,
    steps: usize,
) -> Result<Vec<SpherePathPoint>, ShellError> {
    let (nr, na) = default_sphere_mesh(inner_radius, outer_radius);
    sphere_path_with_mesh(inner_radius, outer_radius, mu, dv_max, steps, nr, na)
}

/// Volume-controlled inflation of a full thick sphere (radii in m, `mu` in
/// Pa) to the cavity volume change `dv_max` (m^3, full sphere) in `steps`
/// equal steps, the reference state included as the first point. Solved
/// on the quarter model ([`spherical_shell_quarter`], `n_radial x
/// n_angular`), whose cavity volume change and energy are half the
/// sphere's: both are doubled. Stability from the inertia of the tangent
/// ([`StabilityAnalyser`]).
pub fn sphere_path_with_mesh(
    inner_radius: f64,
    outer_radius: f64,
    mu: f64,
    dv_max: f64,
    steps: usize,
    n_radial: usize,
    n_angular: usize,
) -> Result<Vec<SpherePathPoint>, ShellError> {
    if !(mu.is_finite() && mu > 0.0) {
        return Err(ShellError::InvalidInput(format!(
            "shear modulus must be positive, got {mu}"
        )));
    }
    if !(inner_radius.is_finite() && outer_radius.is_finite()) {
        return Err(ShellError::InvalidInput(format!(
            "sphere radii must be finite (inner {inner_radius}, outer {outer_radius})"
        )));
    }
    let sphere = ThickSphere {
        inner: inner_radius,
        outer: outer_radius,
        shear_modulus: mu,
    };
    let cavity = 4.0 / 3.0 * std::f64::consts::PI * inner_radius.powi(3);
    if !(dv_max.is_finite() && dv_max > -cavity) {
        return Err(ShellError::InvalidInput(format!(
            "volume change {dv_max:e} m^3 must be finite and above -{cavity:e} m^3 (the cavity)"
        )));
    }
    if steps == 0 {
        return Err(ShellError::InvalidInput("at least one step".into()));
    }
    let problem = sphere_problem(inner_radius, outer_radius, mu, n_radial, n_angular)?;
    let pole = problem
        .mesh
        .node_set("inner")
        .iter()
        .copied()
        .find(|n| problem.mesh.node_set("axis").contains(n))
        .ok_or_else(|| ShellError::InvalidInput("sphere mesh has no inner pole".into()))?;
    let dvs: Vec<f64> = (0..=steps)
        .map(|k| 0.5 * dv_max * k as f64 / steps as f64)
        .collect();
    let mut analyser = StabilityAnalyser::default();
    let mut extra = Vec::with_capacity(dvs.len());
    let (path, _) = solve_volume_controlled_observed(
        &problem,
        &dvs,
        &VolumeControlParams::default(),
        |state| {
            let volume = problem.cavity_volume(state);
            extra.push((
                state.displacement[pole][1],
                analyser.classify(&problem, state, volume),
            ));
        },
    )?;
    path.iter()
        .zip(extra)
        .map(|(pt, (u_pole, stability))| {
            let stability = stability?;
            let dv = 2.0 * pt.volume_change;
            let a = sphere.inner_radius(dv);
            Ok(SpherePathPoint {
                dv_m3: dv,
                p_pa: pt.pressure,
                p_exact_pa: sphere.pressure(a),
                inner_stretch: a / inner_radius,
                u_pole_m: u_pole,
                u_j: 2.0 * pt.energy,
                stable: stability.stable_controlled(),
                stable_pressure_control: stability.stable_free(),
                newton_iterations: pt.newton.iterations,
            })
        })
        .collect()
}

// ---------------------------------------------------------------------------
// The table

/// How a measured value is compared with its tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// Passes when `value <= tolerance` (errors).
    AtMost,
    /// Passes when `value >= tolerance` (rates, orders).
    AtLeast,
}

impl Bound {
    /// `"<="` or `">="`.
    pub fn symbol(self) -> &'static str {
        match self {
            Bound::AtMost => "<=",
            Bound::AtLeast => ">=",
        }
    }
}

/// One row of the verification table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerificationCase {
    /// The case.
    pub name: String,
    /// The measured quantity.
    pub quantity: String,
    /// Its value (NaN, serialised as `null`, when the case failed to run).
    pub value: f64,
    /// The bound it is compared with.
    pub tolerance: f64,
    /// Whether `value` must stay below or above `tolerance`.
    pub bound: Bound,
    /// `value` within the bound (false for NaN).
    pub passed: bool,
    /// Observed mesh-convergence rate, where one applies (sphere rows: the
    /// rate between the two finest meshes of the ratio's convergence study,
    /// [`convergence_meshes`]).
    pub rate: Option<f64>,
    /// Mesh, samples, the failure's message.
    pub detail: String,
}

impl VerificationCase {
    pub(crate) fn new(
        name: &str,
        quantity: &str,
        value: f64,
        bound: Bound,
        tolerance: f64,
        rate: Option<f64>,
        detail: String,
    ) -> Self {
        let passed = match bound {
            Bound::AtMost => value <= tolerance,
            Bound::AtLeast => value >= tolerance,
        };
        Self {
            name: name.into(),
            quantity: quantity.into(),
            value,
            tolerance,
            bound,
            passed,
            rate,
            detail,
        }
    }

    pub(crate) fn error(
        name: &str,
        quantity: &str,
        bound: Bound,
        tolerance: f64,
        e: &ShellError,
    ) -> Self {
        Self::new(
            name,
            quantity,
            f64::NAN,
            bound,
            tolerance,
            None,
            format!("error: {e}"),
        )
    }
}

/// Everything [`run_report`] measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerificationReport {
    /// Coarser meshes.
    pub quick: bool,
    /// Every case passed.
    pub passed: bool,
    /// The table.
    pub cases: Vec<VerificationCase>,
    /// Sphere cases at the table's meshes.
    pub sphere: Vec<SphereCaseResult>,
    /// Sphere mesh-convergence studies.
    pub convergence: Vec<ConvergenceResult>,
    /// Finite-difference checks (material, elements, assembly).
    pub finite_differences: Vec<FdResult>,
    /// The patch test.
    pub patch: Option<PatchTestResult>,
    /// The Newton check.
    pub newton: Option<NewtonCheckResult>,
    /// Wall time of all cases (s).
    pub wall_s: f64,
}

/// Sphere ratios `B/A` of the table and their meshes `(n_radial, n_angular)`
/// (full; `quick`: coarser). The quick `B/A = 2` sphere has 3 radial
/// elements: on 2 (each half the wall) the dilatation penalty's share of the
/// discretisation error takes the pressure error before the peak to 1.1 %,
/// over the 0.5 % of [`SPHERE_TOLERANCE`] (it converges at the rate 3.8).
pub fn sphere_meshes(quick: bool) -> [(f64, usize, usize); 3] {
    if quick {
        [(1.1, 1, 2), (1.5, 2, 2), (2.0, 3, 2)]
    } else {
        [(1.1, 2, 4), (1.5, 3, 4), (2.0, 4, 4)]
    }
}

/// Meshes of the convergence studies: `n x n`, `n = 1, 2, 4` (and 8 unless `quick`).
pub fn convergence_meshes(quick: bool) -> Vec<(usize, usize)> {
    let top = if quick { 4 } else { 8 };
    std::iter::successors(Some(1), |n| Some(2 * n))
        .take_while(|&n| n <= top)
        .map(|n| (n, n))
        .collect()
}

fn fd_cases(cases: &mut Vec<VerificationCase>, r: &Result<FdResult, ShellError>, name: &str) {
    let (qg, qh) = if name.starts_with("material") {
        ("stress vs FD of energy", "tangent vs FD of stress")
    } else if name.starts_with("assembly") {
        ("residual vs FD of Lagrangian", "tangent vs FD of residual")
    } else {
        ("residual vs FD of energy", "tangent vs FD of residual")
    };
    match r {
        Ok(r) => {
            let detail = format!("{}, {} samples, h = {:e}", r.name, r.samples, r.step);
            cases.push(VerificationCase::new(
                name,
                qg,
                r.gradient_error,
                Bound::AtMost,
                FD_TOLERANCE,
                None,
                detail.clone(),
            ));
            cases.push(VerificationCase::new(
                name,
                qh,
                r.hessian_error,
                Bound::AtMost,
                FD_TOLERANCE,
                None,
                detail,
            ));
        }
        Err(e) => {
            cases.push(VerificationCase::error(
                name,
                qg,
                Bound::AtMost,
                FD_TOLERANCE,
                e,
            ));
            cases.push(VerificationCase::error(
                name,
                qh,
                Bound::AtMost,
                FD_TOLERANCE,
                e,
            ));
        }
    }
}

/// Runs every verification case (`quick`: coarser meshes, see
/// [`sphere_meshes`], [`convergence_meshes`]).
/// A dome given as points of its meridian ([`crate::profile::MeridianTable`]):
/// the spline's observed convergence rate on a cosine dome (expected 4),
/// and the analysis of the fabricated shell from 7 samples of its cubic
/// (reproduced exactly by the clamped spline) against the built-in cubic.
fn meridian_cases(cases: &mut Vec<VerificationCase>) {
    use crate::profile::{CosineDome, InnerCurve, MeridianTable, ShellProfile};
    let cosine = CosineDome {
        radius: 1.0,
        height: 1.0,
    };
    let name = "user meridian";
    let err = |n: usize| -> Result<f64, ShellError> {
        let t = MeridianTable::sampled(&cosine, n)
            .map_err(|e| ShellError::InvalidInput(e.to_string()))?;
        Ok((0..=997)
            .map(|i| {
                let r = i as f64 / 997.0;
                (t.height(r) - cosine.height(r)).abs()
            })
            .fold(0.0, f64::max))
    };
    let q = "spline rate on a cosine dome (10 -> 20 intervals)";
    match (err(10), err(20)) {
        (Ok(e1), Ok(e2)) => cases.push(VerificationCase::new(
            name,
            q,
            (e1 / e2).log2(),
            Bound::AtLeast,
            3.7,
            None,
            format!(
                "max |h - h_exact| {e1:.2e} -> {e2:.2e} (clamped cubic spline, expected rate 4)"
            ),
        )),
        (Err(e), _) | (_, Err(e)) => {
            cases.push(VerificationCase::error(name, q, Bound::AtLeast, 3.7, &e))
        }
    }
    let q = "|U_r(sampled cubic) / U_r(cubic) - 1|";
    let run = || -> Result<(f64, f64), ShellError> {
        let p = crate::shells::SingleShellParams {
            mesh: crate::mesh::shell::ShellMeshParams {
                n_along: 12,
                n_through: 2,
                ..Default::default()
            },
            ..Default::default()
        };
        let quick = crate::analysis::AnalysisParams {
            mep: false,
            classify_path: false,
            ..Default::default()
        };
        let table = MeridianTable::sampled(&ShellProfile::fabricated(), 6)
            .map_err(|e| ShellError::InvalidInput(e.to_string()))?;
        let a = crate::analysis::analyse_single(&crate::shells::SingleShell::new(p)?, &quick)?;
        let b = crate::analysis::analyse_single(
            &crate::shells::SingleShell::with_meridian(p, std::sync::Arc::new(table))?,
            &quick,
        )?;
        Ok((
            a.energy_release_j.unwrap_or(f64::NAN),
            b.energy_release_j.unwrap_or(f64::NAN),
        ))
    };
    match run() {
        Ok((a, b)) => cases.push(VerificationCase::new(
            name,
            q,
            (b / a - 1.0).abs(),
            Bound::AtMost,
            1e-9,
            None,
            format!(
                "fabricated shell, 12x2, 7 samples of the cubic: U_r {:.9} mJ vs {:.9} mJ",
                b * 1e3,
                a * 1e3
            ),
        )),
        Err(e) => cases.push(VerificationCase::error(name, q, Bound::AtMost, 1e-9, &e)),
    }
}

/// The clamp corner as smooth contact ([`crate::RimSupport::RoundedPlates`],
/// docs/fe.md "The clamp corner"): the inverted state of H = 15 mm,
/// T = 4.2 mm (T/R = 0.1653) exists on every mesh, and its pole converges.
/// Meshes 32 x 4 and 48 x 6 (and 64 x 8 unless `quick`); the case is the
/// pole change between the two finest, against 0.3 mm (it is 0.146 mm
/// from 32 x 4 to 48 x 6 and 0.082 mm from 48 x 6 to 64 x 8).
fn clamp_corner_cases(cases: &mut Vec<VerificationCase>, quick: bool) {
    use crate::mesh::shell::ShellMeshParams;
    let name = "clamp corner (rounded plates)";
    let q = "T/R = 0.1653 inverted pole change, two finest meshes (mm)";
    let meshes: &[(usize, usize)] = if quick {
        &[(32, 4), (48, 6)]
    } else {
        &[(32, 4), (48, 6), (64, 8)]
    };
    let run = || -> Result<Vec<f64>, ShellError> {
        let mut poles = Vec::new();
        for &(n_along, n_through) in meshes {
            let s = crate::shells::SingleShell::new(crate::shells::SingleShellParams {
                profile: crate::profile::ShellProfile::new(25.4e-3, 15e-3, 4.2e-3, 20e-3)
                    .map_err(|e| ShellError::InvalidInput(e.to_string()))?,
                mesh: ShellMeshParams {
                    n_along,
                    n_through,
                    ..ShellMeshParams::default()
                },
                support: crate::RimSupport::RoundedPlates,
                ..Default::default()
            })?;
            let r = crate::analysis::find_inverted_state(&s, &Default::default());
            let state = r.state.ok_or_else(|| {
                ShellError::InvalidInput(format!(
                    "no inverted state on {n_along} x {n_through}: {}",
                    r.notes.join("; ")
                ))
            })?;
            poles.push(s.pole_displacement(&state));
        }
        Ok(poles)
    };
    match run() {
        Ok(poles) => {
            let n = poles.len();
            let change = (poles[n - 1] - poles[n - 2]).abs() * 1e3;
            cases.push(VerificationCase::new(
                name,
                q,
                change,
                Bound::AtMost,
                0.3,
                None,
                format!(
                    "H 15 mm, T 4.2 mm, inverted pole {} mm on {}",
                    poles
                        .iter()
                        .map(|p| format!("{:.3}", p * 1e3))
                        .collect::<Vec<_>>()
                        .join(", "),
                    meshes
                        .iter()
                        .map(|(a, b)| format!("{a}x{b}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ))
        }
        Err(e) => cases.push(VerificationCase::error(name, q, Bound::AtMost, 0.3, &e)),
    }
}

pub fn run_report(quick: bool) -> VerificationReport {
    let t0 = Instant::now();
    let mut cases = Vec::new();
    let mut sphere = Vec::new();
    let mut convergence = Vec::new();
    let conv_meshes = convergence_meshes(quick);
    for (ratio, nr, na) in sphere_meshes(quick) {
        let name = format!("sphere B/A = {ratio}");
        let conv = sphere_convergence(ratio, &conv_meshes);
        let (rate, peak_rate) = match &conv {
            Ok(c) => (Some(c.observed_rate), c.peak_rates.last().copied()),
            Err(_) => (None, None),
        };
        let qb = "max rel. p error before peak";
        let qa = "max rel. p error after peak";
        let qp = "rel. peak pressure error";
        match sphere_case(ratio, nr, na) {
            Ok(c) => {
                let detail = format!(
                    "{nr}x{na} elements, {} + {} points around the peak at a/A = {:.4}, \
                     p_max/mu = {:.6} (FE {:.6} at a/A = {:.4}), {} Newton iterations (<= {} per point), {:.3} s",
                    c.points_before_peak,
                    c.points_after_peak,
                    c.peak_stretch_exact,
                    c.peak_pressure_exact,
                    c.peak_pressure_fe,
                    c.peak_stretch_fe,
                    c.newton_iterations,
                    c.max_newton_iterations,
                    c.wall_s
                );
                let few = c.points_before_peak < 3 || c.points_after_peak < 3;
                let mut before = VerificationCase::new(
                    &name,
                    qb,
                    c.max_error_before_peak,
                    Bound::AtMost,
                    SPHERE_TOLERANCE,
                    rate,
                    detail.clone(),
                );
                let mut after = VerificationCase::new(
                    &name,
                    qa,
                    c.max_error_after_peak,
                    Bound::AtMost,
                    SPHERE_TOLERANCE,
                    rate,
                    detail.clone(),
                );
                if few {
                    for case in [&mut before, &mut after] {
                        case.passed = false;
                        case.detail
                            .push_str("; fewer than 3 points on a side of the peak");
                    }
                }
                cases.push(before);
                cases.push(after);
                cases.push(VerificationCase::new(
                    &name,
                    qp,
                    c.peak_error,
                    Bound::AtMost,
                    SPHERE_TOLERANCE,
                    peak_rate,
                    detail,
                ));
                sphere.push(c);
            }
            Err(e) => {
                for q in [qb, qa, qp] {
                    cases.push(VerificationCase::error(
                        &name,
                        q,
                        Bound::AtMost,
                        SPHERE_TOLERANCE,
                        &e,
                    ));
                }
            }
        }
        let qc = "observed rate of max p error";
        match conv {
            Ok(c) => {
                let detail = format!(
                    "meshes {}: max errors {}, rates {}",
                    c.meshes
                        .iter()
                        .map(|m| format!("{}x{}", m[0], m[1]))
                        .collect::<Vec<_>>()
                        .join(", "),
                    c.max_errors
                        .iter()
                        .map(|e| format!("{e:.2e}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    c.rates
                        .iter()
                        .map(|r| format!("{r:.2}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                );
                cases.push(VerificationCase::new(
                    &format!("{name} convergence"),
                    qc,
                    c.observed_rate,
                    Bound::AtLeast,
                    MIN_CONVERGENCE_RATE,
                    Some(c.observed_rate),
                    detail,
                ));
                convergence.push(c);
            }
            Err(e) => cases.push(VerificationCase::error(
                &format!("{name} convergence"),
                qc,
                Bound::AtLeast,
                MIN_CONVERGENCE_RATE,
                &e,
            )),
        }
    }

    let mut fd = Vec::new();
    for (name, r) in [
        ("material FD", Ok(material_fd_check())),
        ("element FD, off axis", element_fd_check(false)),
        ("element FD, on axis", element_fd_check(true)),
        ("assembly FD", assembly_fd_check()),
    ] {
        fd_cases(&mut cases, &r, name);
        if let Ok(r) = r {
            fd.push(r);
        }
    }

    meridian_cases(&mut cases);
    clamp_corner_cases(&mut cases, quick);

    let name = "patch test";
    let (qi, qj) = (
        "interior force / max boundary force",
        "incompressibility residual",
    );
    let patch = match patch_test() {
        Ok(p) => {
            let detail = format!(
                "r = {} R, z = Z / {}^2 on {} distorted straight-edged elements touching the axis",
                p.stretch, p.stretch, p.elements
            );
            cases.push(VerificationCase::new(
                name,
                qi,
                p.interior_residual,
                Bound::AtMost,
                PATCH_TOLERANCE,
                None,
                detail.clone(),
            ));
            cases.push(VerificationCase::new(
                name,
                qj,
                p.incompressibility_residual,
                Bound::AtMost,
                PATCH_TOLERANCE,
                None,
                detail,
            ));
            Some(p)
        }
        Err(e) => {
            cases.push(VerificationCase::error(
                name,
                qi,
                Bound::AtMost,
                PATCH_TOLERANCE,
                &e,
            ));
            cases.push(VerificationCase::error(
                name,
                qj,
                Bound::AtMost,
                PATCH_TOLERANCE,
                &e,
            ));
            None
        }
    };

    let name = "Newton";
    let (qo, qc) = ("observed order", "max |G_k+1| / |G_k|^2");
    let newton = match newton_quadratic_check() {
        Ok(n) => {
            let detail = format!(
                "{}: |G| = {}",
                n.case,
                n.residual_norms
                    .iter()
                    .map(|e| format!("{e:.1e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            cases.push(VerificationCase::new(
                name,
                qo,
                n.observed_order,
                Bound::AtLeast,
                MIN_NEWTON_ORDER,
                None,
                detail.clone(),
            ));
            cases.push(VerificationCase::new(
                name,
                qc,
                n.quadratic_constant,
                Bound::AtMost,
                MAX_NEWTON_CONSTANT,
                None,
                detail,
            ));
            Some(n)
        }
        Err(e) => {
            cases.push(VerificationCase::error(
                name,
                qo,
                Bound::AtLeast,
                MIN_NEWTON_ORDER,
                &e,
            ));
            cases.push(VerificationCase::error(
                name,
                qc,
                Bound::AtMost,
                MAX_NEWTON_CONSTANT,
                &e,
            ));
            None
        }
    };

    cases.extend(harmonic::harmonic_cases(quick));

    VerificationReport {
        quick,
        passed: cases.iter().all(|c| c.passed),
        cases,
        sphere,
        convergence,
        finite_differences: fd,
        patch,
        newton,
        wall_s: t0.elapsed().as_secs_f64(),
    }
}

/// The verification table ([`run_report`] without the details).
pub fn run_all(quick: bool) -> Vec<VerificationCase> {
    run_report(quick).cases
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn finite_difference_checks_pass() {
        let m = material_fd_check();
        assert!(m.gradient_error < FD_TOLERANCE, "{m:?}");
        assert!(m.hessian_error < FD_TOLERANCE, "{m:?}");
        for axis in [false, true] {
            let e = element_fd_check(axis).unwrap();
            assert!(e.gradient_error < FD_TOLERANCE, "{e:?}");
            assert!(e.hessian_error < FD_TOLERANCE, "{e:?}");
        }
        let a = assembly_fd_check().unwrap();
        assert!(a.gradient_error < FD_TOLERANCE, "{a:?}");
        assert!(a.hessian_error < FD_TOLERANCE, "{a:?}");
    }

    #[test]
    fn a_wrong_derivative_is_caught() {
        let mut acc = ErrorAcc::default();
        acc.add(1.0, 1.0 + 1e-3);
        acc.add(2.0, 2.0);
        assert!((acc.relative() - 5e-4).abs() < 1e-12);
        acc.add(f64::NAN, 0.0);
        assert!(acc.relative().is_nan());
        let c = VerificationCase::new("x", "y", f64::NAN, Bound::AtMost, 1.0, None, String::new());
        assert!(!c.passed);
    }

    #[test]
    fn patch_test_is_exact() {
        let p = patch_test().unwrap();
        assert!(p.interior_residual < PATCH_TOLERANCE, "{p:?}");
        assert!(p.incompressibility_residual < PATCH_TOLERANCE, "{p:?}");
    }

    #[test]
    fn newton_is_quadratic() {
        let n = newton_quadratic_check().unwrap();
        assert!(n.observed_order >= MIN_NEWTON_ORDER, "{n:?}");
        assert!(n.quadratic_constant <= MAX_NEWTON_CONSTANT, "{n:?}");
    }

    #[test]
    fn parabola_vertex_is_exact_for_a_parabola() {
        let f = |x: f64| 2.0 - 3.0 * (x - 0.4) * (x - 0.4);
        let (x, y) = parabola_vertex([(0.1, f(0.1)), (0.3, f(0.3)), (0.7, f(0.7))]).unwrap();
        assert!((x - 0.4).abs() < 1e-12 && (y - 2.0).abs() < 1e-12);
        assert!(parabola_vertex([(0.0, 0.0), (1.0, 1.0), (2.0, 4.0)]).is_none());
    }

    #[test]
    fn sphere_path_is_dimensional_and_passes_the_maximum() {
        // A = 10 mm, B = 15 mm, mu = 83 kPa, up to a = 2 A
        let (a, b, mu) = (0.01, 0.015, 83e3);
        let dv = 4.0 / 3.0 * std::f64::consts::PI * (8.0 - 1.0) * a * a * a;
        let path = sphere_path(a, b, mu, dv, 20).unwrap();
        for pt in &path {
            println!(
                "dV {:.4e} m^3  p {:.2} Pa (exact {:.2})  u_pole {:.4e} m  U {:.4e} J  stable {} / {}",
                pt.dv_m3, pt.p_pa, pt.p_exact_pa, pt.u_pole_m, pt.u_j, pt.stable, pt.stable_pressure_control
            );
        }
        assert_eq!(path.len(), 21);
        assert_eq!(path[0].p_pa, 0.0);
        assert!((path[20].dv_m3 - dv).abs() < 1e-9 * dv);
        assert!((path[20].inner_stretch - 2.0).abs() < 1e-9);
        for pt in &path[1..] {
            assert!(
                (pt.p_pa - pt.p_exact_pa).abs() < 2e-3 * pt.p_exact_pa,
                "{pt:?}"
            );
            let u = (pt.inner_stretch - 1.0) * a;
            assert!((pt.u_pole_m - u).abs() < 2e-3 * u, "{pt:?}");
            assert!(pt.u_j > 0.0 && pt.stable);
        }
        // p rises then falls: the maximum lies inside, pressure control
        // stability is lost past it
        let k = (0..path.len())
            .max_by(|&i, &j| path[i].p_pa.total_cmp(&path[j].p_pa))
            .unwrap();
        assert!(k > 2 && k < 18, "peak at {k}");
        assert!(path[1].stable_pressure_control);
        assert!(!path[20].stable_pressure_control);
        // energy = int p dV (trapezoid)
        let w: f64 = path
            .windows(2)
            .map(|s| 0.5 * (s[0].p_pa + s[1].p_pa) * (s[1].dv_m3 - s[0].dv_m3))
            .sum();
        assert!(
            (w - path[20].u_j).abs() < 1e-2 * w,
            "{w} vs {}",
            path[20].u_j
        );
        assert!(sphere_path(a, b, mu, dv, 0).is_err());
        assert!(sphere_path(b, a, mu, dv, 4).is_err());
        assert!(sphere_path(a, b, -1.0, dv, 4).is_err());
        assert!(sphere_path(a, b, mu, -1.0, 4).is_err());
    }
}
