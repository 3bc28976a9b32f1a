//! Relaxation to a nearby minimum by pseudo-transient continuation: the
//! gradient flow `M du/dt = -dL/du` of the displacements (constraints
//! enforced at every step: incompressibility through the element pressures,
//! and the control constraint of the [`Problem`]) integrated with implicit
//! Euler steps, linearised once per step,
//!
//! `[[K_uu + M / dt, B^T], [B, 0]] dx = -G`,
//!
//! with `M` the lumped volume metric of the nodes ([`Mesh::lumped_volumes`],
//! so the flow does not depend on the mesh). A step is accepted when it
//! inverts no element, lowers the exact-penalty merit
//! `E (- P* V under a prescribed pressure P*) + sum_i nu_i |c_i|` over the
//! constraint residuals `c_i` with weights `nu_i = 2 |lambda_i|` (twice the
//! larger multiplier of the two states: the step is a descent direction
//! of this merit even while a constraint, such as a new volume, is still
//! being met) and moves the
//! monitored scalar (for example the pole displacement) by at most
//! `max_monitor_step`; then `dt` grows by `max_growth`. Otherwise the step
//! is halved up to four times (a rough start far from the constraints needs
//! partial constraint corrections), and then retried with `dt` times `shrink` (defaults: growth 1.3, shrink 0.5,
//! the fewest solves on the fabricated shell's minimum energy path). At small `dt` a step is a short move down the
//! energy; as `dt` grows the steps become Newton steps, which converge
//! quadratically to the minimum the flow reached (the merit test keeps a
//! large step from climbing back to a saddle, where `K + M / dt` would be
//! indefinite).
//!
//! Uses:
//! * landing a snap: at a volume limit point, relax at a volume a little
//!   past it (volume control) from the limit state;
//! * stable states: relax at zero cavity pressure ([`Control::Pressure`])
//!   from a guess;
//! * the minimum energy path: relax at zero pressure from a saddle nudged
//!   toward either side, recording every step (the implicit-Euler
//!   trajectory of the gradient flow, which starts along the unstable mode
//!   and follows the valley down to the minimum).
//!
//! [`Mesh::lumped_volumes`]: crate::mesh::Mesh::lumped_volumes
//! [`Control::Pressure`]: crate::assembly::Control::Pressure

use serde::{Deserialize, Serialize};

use super::linear::LinearSystemSolver;
use super::newton::NewtonParams;
use crate::assembly::{Control, Problem, State};
use crate::error::ShellError;
use crate::material::Material;

/// Step halvings along a rejected step before `dt` is reduced.
const MAX_BACKTRACKS: usize = 4;

/// Relaxation settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RelaxParams {
    /// Tolerance (normalised residual, [`Problem::residual_norm`]) and the
    /// linear solver; `max_iterations` is unused.
    pub newton: NewtonParams,
    /// First pseudo time step as a multiple of the natural time scale
    /// `mean(M) / mean(diag K)` (default 1e-2: the first steps move
    /// along the stiffest modes only).
    pub initial_dt: f64,
    /// Growth of `dt` after an accepted step (default 1.3).
    pub max_growth: f64,
    /// Reduction of `dt` after a rejected step (default 0.5).
    pub shrink: f64,
    /// Most steps (default 2000).
    pub max_steps: usize,
    /// Largest change of the monitored scalar in one step (`None`: no limit).
    pub max_monitor_step: Option<f64>,
}

impl Default for RelaxParams {
    fn default() -> Self {
        Self {
            newton: NewtonParams::default(),
            initial_dt: 1e-2,
            max_growth: 1.3,
            shrink: 0.5,
            max_steps: 2000,
            max_monitor_step: None,
        }
    }
}

/// The trials a relaxation rejected, by cause (for its error message).
#[derive(Debug, Default)]
struct Rejected {
    /// Failed evaluations (an inverted element) or a residual not finite.
    evaluations: usize,
    /// Trials that raised the merit.
    merit: usize,
    /// Trials that moved the monitor too far.
    monitor: usize,
    /// The error of the last failed evaluation.
    last_failure: Option<ShellError>,
}

impl std::fmt::Display for Rejected {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "trials rejected: {} failed evaluations, {} merit rises, {} monitor steps",
            self.evaluations, self.merit, self.monitor
        )?;
        if let Some(e) = &self.last_failure {
            write!(f, "; last failure: {e}")?;
        }
        Ok(())
    }
}

/// One accepted step of a relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RelaxPoint {
    /// The monitored scalar.
    pub monitor: f64,
    /// Elastic energy.
    pub energy: f64,
    /// Cavity volume.
    pub volume: f64,
    /// The control multiplier (cavity pressure under volume control).
    pub multiplier: f64,
    /// Normalised residual norm.
    pub residual: f64,
}

/// A finished relaxation.
#[derive(Debug, Clone)]
pub struct Relaxation {
    /// The converged state.
    pub state: State,
    /// Every accepted step, the start first.
    pub points: Vec<RelaxPoint>,
    /// The states of the points, if recorded.
    pub states: Vec<State>,
    /// Linear solves.
    pub solves: usize,
    /// Rejected steps.
    pub rejections: usize,
}

/// Relaxes `start` for the control value `target` of `problem`.
/// `monitor` is evaluated on every accepted state; `record` keeps the
/// states. Fails with [`ShellError::NoConvergence`] when `max_steps` are
/// used up or `dt` collapses.
pub fn relax<M: Material>(
    problem: &Problem<M>,
    start: &State,
    target: f64,
    params: &RelaxParams,
    monitor: impl Fn(&State) -> f64,
    record: bool,
) -> Result<Relaxation, ShellError> {
    let fail = |reason: String| ShellError::NoConvergence {
        step: 0,
        target,
        reason: format!("relaxation: {reason}"),
    };
    let n_free = problem.free_displacements();
    let metric = problem.lumped_metric();
    let mean_m = metric.iter().sum::<f64>() / n_free.max(1) as f64;
    let mut linear = LinearSystemSolver::new(params.newton.linear_solver);
    let mut state = start.clone();
    let mut ev = problem.evaluate(&state, target, true)?;
    let mut norm = problem.residual_norm(&ev.residual);
    let point = |s: &State, e: &crate::assembly::Evaluation, r: f64| RelaxPoint {
        monitor: monitor(s),
        energy: e.energy,
        volume: e.volume,
        multiplier: s.cavity_pressure,
        residual: r,
    };
    let mut points = vec![point(&state, &ev, norm)];
    let mut states = if record { vec![state.clone()] } else { vec![] };
    // natural time scale mean(M) / mean(diag K_uu)
    let dt0 = {
        let k = ev
            .tangent
            .as_ref()
            .ok_or_else(|| fail("tangent missing".into()))?;
        let mut diag = 0.0;
        for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
            if i == j && i < n_free {
                diag += v;
            }
        }
        let mean_k = (diag / n_free.max(1) as f64).abs().max(f64::MIN_POSITIVE);
        mean_m / mean_k
    };
    let mut dt = params.initial_dt * dt0;
    let mut solves = 0;
    let mut steps = 0;
    let mut rejections = 0;
    let mut rejected = Rejected::default();
    let prescribed_pressure = matches!(problem.control(), Control::Pressure);
    let n = problem.unknowns();
    // constraint rows: the element pressures, and the control row unless
    // the pressure is prescribed (then the row only pins P)
    let constraint_rows = n_free..if prescribed_pressure { n - 1 } else { n };
    let multipliers = |s: &State| -> Vec<f64> {
        let mut v: Vec<f64> = s.element_pressure.iter().flatten().copied().collect();
        v.push(s.cavity_pressure);
        v
    };
    // exact-penalty merit E (- P* V) + sum_i nu_i |c_i|, nu_i = 2 max |lambda_i|
    let merit = |e: &crate::assembly::Evaluation, nu: &[f64]| {
        let base = if prescribed_pressure {
            e.energy - target * e.volume
        } else {
            e.energy
        };
        base + constraint_rows
            .clone()
            .zip(nu)
            .map(|(i, w)| w * e.residual[i].abs())
            .sum::<f64>()
    };
    let l = problem.mesh.length_scale();
    let energy_scale = problem.material.reference_pressure().abs() * l * l * l;
    while norm > params.newton.tolerance {
        if steps >= params.max_steps {
            return Err(fail(format!(
                "{steps} steps, residual {norm:e} > {:e}",
                params.newton.tolerance
            )));
        }
        let mut k = ev
            .tangent
            .clone()
            .ok_or_else(|| fail("tangent missing".into()))?;
        for (i, &m) in metric.iter().enumerate() {
            k.rows.push(i);
            k.cols.push(i);
            k.values.push(m / dt);
        }
        let rhs: Vec<f64> = ev.residual.iter().map(|g| -g).collect();
        let dx = linear.solve(&k, &rhs);
        solves += 1;
        let try_accept = |t: State, rejected: &mut Rejected| {
            let e = match problem.evaluate(&t, target, false) {
                Ok(e) => e,
                Err(err) => {
                    rejected.evaluations += 1;
                    rejected.last_failure = Some(err);
                    return None;
                }
            };
            let r = problem.residual_norm(&e.residual);
            if !r.is_finite() {
                rejected.evaluations += 1;
                return None;
            }
            let (la, lb) = (multipliers(&state), multipliers(&t));
            let nu: Vec<f64> = la
                .iter()
                .zip(&lb)
                .map(|(a, b)| 2.0 * a.abs().max(b.abs()))
                .collect();
            if merit(&e, &nu) > merit(&ev, &nu) + 1e-13 * energy_scale {
                rejected.merit += 1;
                return None;
            }
            if let Some(limit) = params.max_monitor_step {
                let m0 = points.last().map_or(0.0, |p| p.monitor);
                if (monitor(&t) - m0).abs() > limit {
                    rejected.monitor += 1;
                    return None;
                }
            }
            Some((t, r))
        };
        // backtrack along the step before shrinking dt: far from the
        // constraint manifold (a rough initial guess) the linearised
        // constraint correction alone can raise the merit at any dt
        let mut accepted = None;
        let mut full_step = true;
        if let Ok(dx) = &dx {
            let mut alpha = 1.0;
            for _ in 0..MAX_BACKTRACKS {
                if let Some(ok) = try_accept(problem.update(&state, dx, alpha), &mut rejected) {
                    accepted = Some(ok);
                    break;
                }
                alpha *= 0.5;
                full_step = false;
            }
        }
        let accepted = match accepted {
            Some((t, r)) => match problem.evaluate(&t, target, true) {
                Ok(e) => Some((t, e, r)),
                Err(_) => None,
            },
            None => None,
        };
        match accepted {
            Some((t, e, r)) => {
                if full_step {
                    dt *= params.max_growth;
                }
                state = t;
                ev = e;
                norm = r;
                points.push(point(&state, &ev, norm));
                if record {
                    states.push(state.clone());
                }
                steps += 1;
            }
            None => {
                rejections += 1;
                dt *= params.shrink;
                if dt < 1e-12 * dt0 {
                    let at = points.last().map_or(f64::NAN, |p| p.monitor);
                    return Err(fail(format!(
                        "pseudo time step collapsed after {steps} steps (residual {norm:e}, \
                         monitor {at:e}; {rejected})"
                    )));
                }
            }
        }
    }
    Ok(Relaxation {
        state,
        points,
        states,
        solves,
        rejections,
    })
}
