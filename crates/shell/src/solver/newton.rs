//! Newton's method with a backtracking line search on the merit
//! `phi = |G|^2 / 2` (the Newton direction `K dx = -G` is a descent
//! direction of `phi` for any nonsingular `K`, saddle points included).
//! Accept `alpha` when `|G(x + alpha dx)| <= (1 - c alpha) |G(x)|` (Armijo,
//! `c = 1e-4`); a step that inverts an element counts as a failure and is halved.
//! Divergence detection: after four iterations, two iterations that do not
//! halve the residual stop Newton (`stagnation_check`).

use serde::{Deserialize, Serialize};

use super::linear::{LinearSolver, LinearSystemSolver};
use super::system::{NonlinearSystem, Static};
use crate::assembly::{Evaluation, Problem, State};
use crate::error::ShellError;
use crate::material::Material;

/// Armijo constant of the line search.
const ARMIJO: f64 = 1e-4;

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonParams {
    /// Maximal iterations (default 30).
    pub max_iterations: usize,
    /// Tolerance on the normalised residual norm [`Problem::residual_norm`] (default 1e-10).
    pub tolerance: f64,
    /// Maximal number of step halvings in the line search (default 12).
    pub max_halvings: usize,
    /// Factorisation of the Newton systems (default sparse LU).
    #[serde(default)]
    pub linear_solver: LinearSolver,
    /// Stop early when two iterations fail to halve the residual (after
    /// four iterations; default true): no solution is near.
    #[serde(default)]
    pub stagnation_check: bool,
    /// When the line search fails, try Levenberg-Marquardt steps
    /// `(K + mu M) dx = -G` (`M` the lumped metric of the displacements,
    /// constraint rows untouched; `mu` raised tenfold until the residual
    /// falls, up to [`LM_TRIES`] times). Near a bifurcation, where a mode
    /// of `K` (often mesh-scale) is nearly singular, the plain Newton step
    /// is huge along it; the shift damps it while the iteration still
    /// converges to the equilibrium (`mu` has no effect on the solution).
    /// Default false.
    #[serde(default)]
    pub levenberg_marquardt: bool,
}

/// Levenberg-Marquardt shifts tried per iteration.
pub const LM_TRIES: usize = 8;

impl Default for NewtonParams {
    fn default() -> Self {
        Self {
            max_iterations: 30,
            tolerance: 1e-10,
            max_halvings: 12,
            linear_solver: LinearSolver::default(),
            stagnation_check: true,
            levenberg_marquardt: false,
        }
    }
}

/// What Newton did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NewtonInfo {
    /// Iterations (linear solves) taken.
    pub iterations: usize,
    /// Normalised residual norm before each iteration and at the end.
    pub residual_norms: Vec<f64>,
    /// Line-search step length of each iteration.
    pub step_lengths: Vec<f64>,
}

/// Solves `G(x) = 0` of `problem` at the prescribed value `target` of its
/// control from `start`. On failure the error's `reason` says why; `step`
/// is filled with 0 and set by the caller.
pub fn newton<M: Material>(
    problem: &Problem<M>,
    start: &State,
    target: f64,
    params: &NewtonParams,
) -> Result<(State, Evaluation, NewtonInfo), ShellError> {
    let mut linear = LinearSystemSolver::new(params.linear_solver);
    newton_with(problem, start, target, params, &mut linear)
}

/// [`newton()`] with a caller-owned linear solver (its symbolic
/// factorisation is reused across calls; `params.linear_solver` is ignored).
pub fn newton_with<M: Material>(
    problem: &Problem<M>,
    start: &State,
    target: f64,
    params: &NewtonParams,
    linear: &mut LinearSystemSolver,
) -> Result<(State, Evaluation, NewtonInfo), ShellError> {
    solve(&Static { problem, target }, start, params, linear)
}

/// Newton's method with line search (module doc) on any
/// [`NonlinearSystem`]: the one Newton of continuation, relaxation
/// landings and the time steps of the dynamics.
pub fn solve<S: NonlinearSystem + ?Sized>(
    system: &S,
    start: &State,
    params: &NewtonParams,
    linear: &mut LinearSystemSolver,
) -> Result<(State, Evaluation, NewtonInfo), ShellError> {
    solve_traced(system, start, params, linear).map_err(|f| f.error)
}

/// A failed [`solve`]: why, and the last iterate with its residual (the
/// start's, if the first evaluation failed there is no residual), so that
/// a caller can say where the imbalance sits.
#[derive(Debug, Clone)]
pub struct NewtonFailure {
    /// Why.
    pub error: ShellError,
    /// The last accepted iterate.
    pub state: State,
    /// Its residual (empty when it could not be evaluated).
    pub residual: Vec<f64>,
}

impl NewtonFailure {
    /// The unknown with the largest `|residual|` among the first `n`
    /// (the displacement rows, say), and that residual.
    pub fn worst(&self, n: usize) -> Option<(usize, f64)> {
        self.residual
            .iter()
            .take(n)
            .copied()
            .enumerate()
            .filter(|(_, g)| g.is_finite())
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    }
}

/// [`solve`], keeping the last iterate on failure ([`NewtonFailure`]).
pub fn solve_traced<S: NonlinearSystem + ?Sized>(
    system: &S,
    start: &State,
    params: &NewtonParams,
    linear: &mut LinearSystemSolver,
) -> Result<(State, Evaluation, NewtonInfo), Box<NewtonFailure>> {
    let target = system.target();
    let failure = |reason: String, state: &State, residual: &[f64]| {
        Box::new(NewtonFailure {
            error: ShellError::NoConvergence {
                step: 0,
                target,
                reason,
            },
            state: state.clone(),
            residual: residual.to_vec(),
        })
    };
    let broken = |error: ShellError, state: &State, residual: &[f64]| {
        Box::new(NewtonFailure {
            error,
            state: state.clone(),
            residual: residual.to_vec(),
        })
    };
    let mut state = start.clone();
    let mut ev = system
        .evaluate(&state, true)
        .map_err(|e| broken(e, start, &[]))?;
    let mut norm = system.residual_norm(&ev.residual);
    let mut info = NewtonInfo {
        iterations: 0,
        residual_norms: vec![norm],
        step_lengths: vec![],
    };
    while norm > params.tolerance {
        if info.iterations >= params.max_iterations {
            return Err(failure(
                format!(
                    "{} iterations, residual {norm:e} > {:e}",
                    info.iterations, params.tolerance
                ),
                &state,
                &ev.residual,
            ));
        }
        // divergence detection: Newton near a regular solution gains
        // digits every iteration; two iterations that do not halve the
        // residual (after the first few) mean there is no solution nearby
        let k_it = info.iterations;
        if params.stagnation_check && k_it >= 4 {
            let r = &info.residual_norms;
            if r[k_it] > 0.5 * r[k_it - 2] {
                return Err(failure(
                    format!(
                        "stagnating: residual {:e} after {k_it} iterations (was {:e} two \
                         iterations before)",
                        r[k_it],
                        r[k_it - 2]
                    ),
                    &state,
                    &ev.residual,
                ));
            }
        }
        let Some(k) = ev.tangent.as_ref() else {
            return Err(failure("tangent missing".into(), &state, &ev.residual));
        };
        let rhs: Vec<f64> = ev.residual.iter().map(|g| -g).collect();
        let dx = match linear.solve(k, &rhs) {
            Ok(dx) => dx,
            Err(e) => {
                return Err(failure(
                    format!("iteration {}: {e}", info.iterations),
                    &state,
                    &ev.residual,
                ))
            }
        };
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..=params.max_halvings {
            let trial = system.update(&state, &dx, alpha);
            // the full step is usually accepted: assemble its tangent at
            // once; shorter trials get the residual only
            if let Ok(tev) = system.evaluate(&trial, alpha == 1.0) {
                let tn = system.residual_norm(&tev.residual);
                if tn.is_finite() && tn <= (1.0 - ARMIJO * alpha) * norm {
                    accepted = Some((trial, tev, tn));
                    break;
                }
            }
            alpha *= 0.5;
        }
        let accepted = match accepted {
            Some((t, tev, tn)) if tev.tangent.is_none() => {
                let full = system
                    .evaluate(&t, true)
                    .map_err(|e| broken(e, &state, &ev.residual))?;
                Some((t, full, tn))
            }
            other => other,
        };
        let accepted = match accepted {
            None if params.levenberg_marquardt => {
                levenberg_marquardt_step(system, &state, &ev, norm, params.linear_solver)
                    .map_err(|e| broken(e, &state, &ev.residual))?
            }
            other => other,
        };
        let Some((s, e, n)) = accepted else {
            return Err(failure(
                format!(
                    "line search failed at iteration {} (residual {norm:e})",
                    info.iterations
                ),
                &state,
                &ev.residual,
            ));
        };
        state = s;
        ev = e;
        norm = n;
        info.iterations += 1;
        info.residual_norms.push(norm);
        info.step_lengths.push(alpha);
    }
    Ok((state, ev, info))
}

/// One Levenberg-Marquardt step ([`NewtonParams::levenberg_marquardt`]):
/// the first shift `mu = 1e-6 mean(diag K_uu) / mean(M)`, `10^k` times
/// that for `k < LM_TRIES`, whose full step lowers the residual. `None`
/// when none does, or the system has no metric.
fn levenberg_marquardt_step<S: NonlinearSystem + ?Sized>(
    system: &S,
    state: &State,
    ev: &Evaluation,
    norm: f64,
    solver: LinearSolver,
) -> Result<Option<(State, Evaluation, f64)>, ShellError> {
    // its own solver: the shifted pattern differs from Newton's
    let mut linear = LinearSystemSolver::new(solver);
    let (Some(k), Some(metric)) = (ev.tangent.as_ref(), system.metric()) else {
        return Ok(None);
    };
    let n_free = metric.len();
    let mut diag = 0.0;
    for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
        if i == j && i < n_free {
            diag += v.abs();
        }
    }
    let mean_m = metric.iter().sum::<f64>() / n_free.max(1) as f64;
    let mut mu = 1e-6 * (diag / n_free.max(1) as f64) / mean_m.max(f64::MIN_POSITIVE);
    let rhs: Vec<f64> = ev.residual.iter().map(|g| -g).collect();
    for _ in 0..LM_TRIES {
        let mut shifted = k.clone();
        for (i, &m) in metric.iter().enumerate() {
            shifted.rows.push(i);
            shifted.cols.push(i);
            shifted.values.push(mu * m);
        }
        if let Ok(dx) = linear.solve(&shifted, &rhs) {
            let trial = system.update(state, &dx, 1.0);
            if let Ok(tev) = system.evaluate(&trial, true) {
                let tn = system.residual_norm(&tev.residual);
                if tn.is_finite() && tn < norm {
                    return Ok(Some((trial, tev, tn)));
                }
            }
        }
        mu *= 10.0;
    }
    Ok(None)
}
