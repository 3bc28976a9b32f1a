//! Pseudo-arc-length continuation in the cavity volume: the prescribed
//! volume `lambda` becomes an unknown and the path is parametrised by its
//! arc length `s` in the scaled space of (free displacements / `L`,
//! `lambda / V_s`), so the trace passes volume limit points (folds in
//! `dV`, where volume control has no solution beyond) as well as pressure
//! maxima, and follows the unstable branches between them.
//!
//! Extended system (Keller): `G(x; lambda) = 0` ([`Problem::evaluate`]
//! under volume control, `dG/dlambda = e_last`) plus the arc-length
//! equation `t_u . (u - u_k) / L^2 + t_l (lambda - lambda_k) / V_s^2 = ds`
//! with the unit tangent `(t_u, t_l)` of the last step. Newton on it by
//! bordering: two solves with the (symmetric, indefinite) tangent `K`,
//! `K z1 = -G`, `K z2 = -e_last`, then `d lambda` from the arc-length row.
//! Steps adapt (grow after fast convergence, halve on failure). The
//! inertia of `K` at each point ([`crate::stability`]) tells a stable
//! from an unstable stretch; a change of the controlled index between two
//! points brackets a limit or bifurcation point, which is reported.

use serde::{Deserialize, Serialize};

use crate::assembly::{Control, Problem, State};
use crate::error::ShellError;
use crate::material::Material;
use crate::solver::{LinearSystemSolver, NewtonParams};
use crate::stability::StabilityAnalyser;

/// Settings of [`trace_arc_length`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArcLengthParams {
    /// Newton settings (tolerance on the normalised residual).
    pub newton: NewtonParams,
    /// Volume scale `V_s` of the arc-length metric (m^3).
    pub volume_scale: f64,
    /// First step `ds` (dimensionless).
    pub initial_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Smallest step; a failure below it ends the trace.
    pub min_step: f64,
    /// Steps to take.
    pub max_steps: usize,
    /// Classify every point by its inertia (sparse LBLT).
    pub classify: bool,
}

impl ArcLengthParams {
    /// Defaults for a volume scale `v` (e.g. the cavity volume): steps
    /// 0.01 .. 0.05 of the scaled arc length.
    pub fn for_volume(v: f64) -> Self {
        Self {
            newton: NewtonParams::default(),
            volume_scale: v.abs(),
            initial_step: 0.01,
            max_step: 0.05,
            min_step: 1e-5,
            max_steps: 400,
            classify: true,
        }
    }
}

/// One point of an arc-length path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArcPoint {
    /// Arc length from the start.
    pub s: f64,
    /// Cavity volume change from the start (m^3).
    pub volume_change: f64,
    /// Cavity pressure (Pa).
    pub pressure: f64,
    /// Elastic energy (J).
    pub energy: f64,
    /// Negative eigenvalues under volume control, if classified.
    pub controlled_index: Option<usize>,
    /// Newton iterations.
    pub iterations: usize,
}

/// A traced arc-length path.
#[derive(Debug, Clone)]
pub struct ArcPath {
    /// Points in order.
    pub points: Vec<ArcPoint>,
    /// Their states.
    pub states: Vec<State>,
    /// Indices `i` where the controlled index changes between point `i-1`
    /// and `i` (a limit or bifurcation point lies between them).
    pub index_changes: Vec<usize>,
    /// Why the trace ended early.
    pub stopped: Option<String>,
}

/// Scaled inner product on the free displacements and the volume.
fn arc_dot(nu: usize, l: f64, vs: f64, a: &[f64], la: f64, b: &[f64], lb: f64) -> f64 {
    let du: f64 = a[..nu].iter().zip(&b[..nu]).map(|(x, y)| x * y).sum();
    du / (l * l) + la * lb / (vs * vs)
}

/// Traces from the equilibrium `start` (volume control, converged at its
/// own volume) with the initial direction of growing (`direction > 0`) or
/// shrinking volume, for up to `params.max_steps` steps or until the
/// volume change leaves `[dv_lo, dv_hi]`. `problem` must be under volume
/// control.
pub fn trace_arc_length<M: Material>(
    problem: &Problem<M>,
    start: &State,
    direction: f64,
    dv_lo: f64,
    dv_hi: f64,
    params: &ArcLengthParams,
) -> Result<ArcPath, ShellError> {
    if *problem.control() != Control::Volume {
        return Err(ShellError::InvalidInput(
            "arc-length continuation needs a problem under volume control".into(),
        ));
    }
    let p = params;
    if !(p.volume_scale > 0.0 && p.min_step > 0.0 && p.initial_step >= p.min_step) {
        return Err(ShellError::InvalidInput(format!(
            "arc length needs a positive volume scale ({:e}) and 0 < min step <= initial step",
            p.volume_scale
        )));
    }
    let n = problem.unknowns();
    let nu = problem.free_displacements();
    let l = problem.mesh.length_scale();
    let vs = p.volume_scale;
    let v0 = problem.cavity_volume(start);
    let mut linear = LinearSystemSolver::new(p.newton.linear_solver);
    let mut analyser = StabilityAnalyser::default();
    let classify = |a: &mut StabilityAnalyser, s: &State, v: f64| -> Option<usize> {
        if !p.classify {
            return None;
        }
        a.classify(problem, s, v)
            .ok()
            .map(|st| st.controlled.negative)
    };
    // free displacements in the unknown ordering, padded to all unknowns
    let to_vec = |s: &State| -> Vec<f64> {
        let mut x = problem.free_displacement_vector(s);
        x.resize(n, 0.0);
        x
    };
    let ev0 = problem.evaluate(start, v0, false)?;
    let mut points = vec![ArcPoint {
        s: 0.0,
        volume_change: 0.0,
        pressure: start.cavity_pressure,
        energy: ev0.energy,
        controlled_index: classify(&mut analyser, start, v0),
        iterations: 0,
    }];
    let mut states = vec![start.clone()];
    let mut index_changes = Vec::new();
    let mut stopped = None;
    // initial tangent: the volume-control direction dx/dlambda = K^-1 e_last
    let mut lambda = v0;
    let tangent0 = {
        let ev = problem.evaluate(start, v0, true)?;
        let k = ev
            .tangent
            .ok_or_else(|| ShellError::InvalidInput("tangent missing".into()))?;
        let mut e = vec![0.0; n];
        e[n - 1] = -1.0;
        let z = linear.solve(&k, &e)?;
        let norm = arc_dot(nu, l, vs, &z, 1.0, &z, 1.0).sqrt();
        let sgn = direction.signum();
        (
            z.iter().map(|v| sgn * v / norm).collect::<Vec<f64>>(),
            sgn / norm,
        )
    };
    let (mut t_x, mut t_l) = tangent0;
    let mut ds = p.initial_step;
    let mut s_total = 0.0;
    while points.len() <= p.max_steps {
        let last = &states[states.len() - 1];
        // predictor
        let pred = problem.update(last, &t_x, ds);
        let lambda_pred = lambda + ds * t_l;
        let mut x = pred;
        let mut lam = lambda_pred;
        let x_last = to_vec(last);
        let mut converged = None;
        for it in 0..p.newton.max_iterations {
            let ev = match problem.evaluate(&x, lam, true) {
                Ok(e) => e,
                Err(_) => break,
            };
            let xv = to_vec(&x);
            let dxv: Vec<f64> = xv.iter().zip(&x_last).map(|(a, b)| a - b).collect();
            let r_arc = arc_dot(nu, l, vs, &t_x, t_l, &dxv, lam - lambda) - ds;
            let norm = problem.residual_norm(&ev.residual);
            if norm <= p.newton.tolerance && r_arc.abs() <= 1e-9 * ds.max(1e-12) {
                converged = Some((x.clone(), ev, it));
                break;
            }
            let Some(k) = ev.tangent.as_ref() else { break };
            let rhs: Vec<f64> = ev.residual.iter().map(|g| -g).collect();
            let Ok(z1) = linear.solve(k, &rhs) else { break };
            let mut e = vec![0.0; n];
            e[n - 1] = -1.0;
            let Ok(z2) = linear.solve(k, &e) else { break };
            let denom = arc_dot(nu, l, vs, &t_x, t_l, &z2, 1.0);
            if denom.abs() < f64::MIN_POSITIVE {
                break;
            }
            let dlam = (-r_arc - arc_dot(nu, l, vs, &t_x, 0.0, &z1, 0.0)) / denom;
            let dx: Vec<f64> = z1.iter().zip(&z2).map(|(a, b)| a + b * dlam).collect();
            x = problem.update(&x, &dx, 1.0);
            lam += dlam;
        }
        match converged {
            Some((s_new, ev, it)) => {
                let xv = to_vec(&s_new);
                let mut dxv: Vec<f64> = xv.iter().zip(&x_last).map(|(a, b)| a - b).collect();
                // element pressures and P follow by difference of states
                for (e, (a, b)) in s_new
                    .element_pressure
                    .iter()
                    .zip(&last.element_pressure)
                    .enumerate()
                {
                    for q in 0..3 {
                        dxv[nu + 3 * e + q] = a[q] - b[q];
                    }
                }
                dxv[n - 1] = s_new.cavity_pressure - last.cavity_pressure;
                let dl = lam - lambda;
                let norm = arc_dot(nu, l, vs, &dxv, dl, &dxv, dl).sqrt();
                if norm > 0.0 {
                    t_x = dxv.iter().map(|v| v / norm).collect();
                    t_l = dl / norm;
                }
                s_total += ds;
                lambda = lam;
                let idx = classify(&mut analyser, &s_new, lam);
                if let (Some(a), Some(b)) = (points[points.len() - 1].controlled_index, idx) {
                    if a != b {
                        index_changes.push(points.len());
                    }
                }
                points.push(ArcPoint {
                    s: s_total,
                    volume_change: ev.volume - v0,
                    pressure: s_new.cavity_pressure,
                    energy: ev.energy,
                    controlled_index: idx,
                    iterations: it,
                });
                states.push(s_new);
                if it <= 3 {
                    ds = (ds * 1.5).min(p.max_step);
                }
                let dv = lambda - v0;
                if dv < dv_lo || dv > dv_hi {
                    break;
                }
            }
            None => {
                ds *= 0.5;
                if ds < p.min_step {
                    stopped = Some(format!(
                        "arc-length step below {:e} at dV = {:e} m^3",
                        p.min_step,
                        lambda - v0
                    ));
                    break;
                }
            }
        }
    }
    Ok(ArcPath {
        points,
        states,
        index_changes,
        stopped,
    })
}
