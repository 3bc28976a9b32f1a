//! The checks of the harmonic tangents (issue 19) for `shellwave verify`:
//! the element and the contact penalties against the 3D energy, the classical buckling of a thin
//! sphere, the stability of a thick sphere, and `n = 0` against the
//! axisymmetric classification along the single shell's path.

use super::{Bound, VerificationCase};
use crate::assembly::Problem;
use crate::error::ShellError;
use crate::harmonics::{harmonic_inertia, HarmonicScanner};
use crate::material::NeoHookean;
use crate::mesh::sphere::spherical_shell_quarter;
use crate::reference::ThickSphere;
use crate::shells::{SingleShell, SingleShellParams};
use crate::solver::ldlt::SparseLblt;
use crate::solver::newton;
use crate::stability::state_stability;

/// Bound of the thin sphere's critical pressures against `4 mu (T/R)^2`.
pub const THIN_SPHERE_TOLERANCE: f64 = 0.03;

/// The thin sphere's harmonics checked (degenerate up to `l_cr ~ 12`).
pub const THIN_SPHERE_HARMONICS: [usize; 4] = [0, 2, 4, 8];

fn case(
    name: &str,
    quantity: &str,
    bound: Bound,
    tolerance: f64,
    run: impl FnOnce() -> Result<(f64, String), ShellError>,
) -> VerificationCase {
    match run() {
        Ok((value, detail)) => {
            VerificationCase::new(name, quantity, value, bound, tolerance, None, detail)
        }
        Err(e) => VerificationCase::error(name, quantity, bound, tolerance, &e),
    }
}

/// The external pressure (units of mu) at which harmonic `n` of the thin
/// sphere `problem` first loses stability, by bisection between `lo`
/// (stable) and `hi` (unstable).
pub fn thin_sphere_critical(
    problem: &Problem<NeoHookean>,
    n: usize,
    mut lo: f64,
    mut hi: f64,
) -> Result<f64, ShellError> {
    let mut lblt = SparseLblt::default();
    let mut unstable = |p_ext: f64| -> Result<bool, ShellError> {
        let (s, _, _) = newton(
            problem,
            &problem.reference_state(),
            -p_ext,
            &Default::default(),
        )?;
        let negative = if n == 0 {
            state_stability(problem, &s, -p_ext)?.free.negative
        } else {
            harmonic_inertia(problem, &s, -p_ext, n, &mut lblt)?.negative
        };
        Ok(negative > 0)
    };
    if unstable(lo)? || !unstable(hi)? {
        return Err(ShellError::InvalidInput(format!(
            "harmonic {n}: the critical pressure is not between {lo} and {hi} mu"
        )));
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if unstable(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo < 1e-4 * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The thin sphere `T/R = 0.02` (mid-surface radius 1) under an external
/// follower pressure on its outer surface, quarter model `1 x 64`.
pub fn thin_sphere() -> Result<(Problem<NeoHookean>, f64), ShellError> {
    let (inner, outer) = (0.99, 1.01);
    let mesh = spherical_shell_quarter(inner, outer, 1, 64)?;
    let p = Problem::new(
        mesh,
        NeoHookean::new(1.0),
        &[("axis", 0), ("symmetry", 1)],
        "outer",
    )?
    .with_pressure_control();
    let t_over_r = (outer - inner) / (0.5 * (outer + inner));
    Ok((p, 4.0 * t_over_r * t_over_r))
}

/// The harmonic cases of `shellwave verify`.
pub fn harmonic_cases(quick: bool) -> Vec<VerificationCase> {
    let mut cases = Vec::new();
    cases.push(case(
        "harmonic element, n = 1, 2, 5, on and off the axis",
        "max rel. error of K_n against the 3D energy's second difference",
        Bound::AtMost,
        super::FD_TOLERANCE,
        || {
            let e = crate::element::harmonic::second_difference_error()?;
            Ok((
                e,
                "distorted curved Q9/P1 element, theta trapezoidal on 4 n + 8 points, h = 1e-4"
                    .into(),
            ))
        },
    ));
    cases.push(case(
        "harmonic contact penalties (plates n = 0, 1, 3; surfaces n = 1, 2, 5)",
        "max rel. error against the 3D energy's second difference; |K t| / |K| of a translation",
        Bound::AtMost,
        super::FD_TOLERANCE,
        || {
            let e = crate::contact::harmonic::second_difference_error();
            let t = crate::contact::harmonic::translation_residual();
            Ok((
                e.max(t),
                format!(
                    "mean over 4 n + 4 angles of the ring's penalty, h = 2e-4 and 1e-4 \
                     extrapolated: {e:.1e}; the n = 1 rigid translation of a surface pair: {t:.1e}"
                ),
            ))
        },
    ));
    cases.push(case(
        "thin sphere T/R = 0.02, external pressure, n = 0, 2, 4, 8",
        "max |p_cr / (4 mu (T/R)^2) - 1|",
        Bound::AtMost,
        THIN_SPHERE_TOLERANCE,
        || {
            let (p, p_cl) = thin_sphere()?;
            let mut worst = 0.0_f64;
            let mut parts = Vec::new();
            for n in THIN_SPHERE_HARMONICS {
                let pc = thin_sphere_critical(&p, n, 0.5 * p_cl, 1.5 * p_cl)?;
                worst = worst.max((pc / p_cl - 1.0).abs());
                parts.push(format!("n = {n}: {:+.2} %", 100.0 * (pc / p_cl - 1.0)));
            }
            Ok((
                worst,
                format!(
                    "1 x 64 quarter sphere, follower pressure; {} (the thin-shell formula's \
                     finite-thickness error: +1.89 % at T/R = 0.01)",
                    parts.join(", ")
                ),
            ))
        },
    ));
    cases.push(case(
        "thick sphere B/A = 1.5, n = 1..12, to 0.95 of the pressure peak",
        "unstable harmonic modes (beyond n = 1's rigid translation)",
        Bound::AtMost,
        0.0,
        || {
            let sphere = ThickSphere {
                inner: 1.0,
                outer: 1.5,
                shear_modulus: 1.0,
            };
            let (a_peak, _) = sphere.peak();
            let mesh = spherical_shell_quarter(1.0, 1.5, 3, 12)?;
            let p = Problem::new(
                mesh,
                NeoHookean::new(1.0),
                &[("axis", 0), ("symmetry", 1)],
                "inner",
            )?;
            let v0 = p.cavity_volume(&p.reference_state());
            let mut state = p.reference_state();
            let mut scanner = HarmonicScanner::default();
            let mut extra = 0usize;
            let steps = if quick { 3 } else { 6 };
            for k in 1..=steps {
                let a = 1.0 + (a_peak - 1.0) * 0.95 * k as f64 / steps as f64;
                let target = v0 + 0.5 * sphere.volume_change(a);
                state = newton(&p, &state, target, &Default::default())?.0;
                for (n, i) in scanner.scan(&p, &state, target, 12)? {
                    // n = 1: the translation across the axis, zero to round-off
                    let allowed = usize::from(n == 1);
                    extra += i.negative.saturating_sub(allowed);
                }
            }
            Ok((
                extra as f64,
                format!(
                    "3 x 12 quarter sphere, volume-controlled inflation, {steps} states to a/A = \
                     {:.4} (Haughton and Ogden 1978: the first bifurcation comes after the peak)",
                    1.0 + (a_peak - 1.0) * 0.95
                ),
            ))
        },
    ));
    cases.push(case(
        "harmonic n = 0 along the single shell's branches",
        "points where n = 0's negative count differs from the axisymmetric one",
        Bound::AtMost,
        0.0,
        || {
            let mut params = SingleShellParams::default();
            if quick {
                params.mesh.n_along = 16;
                params.mesh.n_through = 2;
            }
            let shell = SingleShell::new(params)?;
            let p = &shell.problem;
            let mut lblt = SparseLblt::default();
            let (mut points, mut differ, mut unstable) = (0usize, 0usize, 0usize);
            // both branches in 0.5 ml steps until the volume-controlled
            // Newton stops: the natural one deflated (past the pressure
            // minimum, toward the volume limit), the inverted one inflated
            let inverted = crate::analysis::find_inverted_state(&shell, &Default::default())
                .state
                .ok_or_else(|| ShellError::InvalidInput("no inverted state".into()))?;
            for (start, sign) in [(p.reference_state(), -1.0), (inverted, 1.0)] {
                let v_start = p.cavity_volume(&start);
                let mut state = start;
                for k in 1..=40 {
                    let target = v_start + sign * 0.5e-6 * k as f64;
                    let Ok((s, _, _)) = newton(p, &state, target, &Default::default()) else {
                        break;
                    };
                    state = s;
                    let axi = state_stability(p, &state, target)?.free.negative;
                    let h0 = harmonic_inertia(p, &state, target, 0, &mut lblt)?.negative;
                    points += 1;
                    differ += usize::from(axi != h0);
                    unstable += usize::from(axi > 0);
                }
            }
            if points < 5 {
                return Err(ShellError::InvalidInput(format!(
                    "the deflation stopped after {points} points"
                )));
            }
            Ok((
                differ as f64,
                format!(
                    "default single shell, {} x {} mesh: {points} volume-controlled points \
                     (0.5 ml apart; the natural branch deflated, the inverted one inflated), \
                     {unstable} of them unstable with the pressure held",
                    params.mesh.n_along, params.mesh.n_through
                ),
            ))
        },
    ));
    cases
}
