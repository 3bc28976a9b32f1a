//! Displacement control with adaptive steps: the problem carries
//! [`Control::MeanDisplacement`] (e.g. the mean vertical displacement of
//! the pole cap, no cavity load), and the prescribed value `w` is advanced
//! from the start state toward `w_end`. Each step starts Newton from a
//! secant predictor through the last two converged states (then, if that
//! fails, from the last converged state itself; the element pressures are
//! part of the state, so a restart resets them to the converged values).
//! The step grows by `growth` after a step that took at most
//! `fast_iterations` Newton iterations, is halved on failure, and the trace
//! stops with [`ShellError::NoConvergence`] (naming the step and `w`) when
//! it would fall below `min_step`; the points converged so far are kept.

use serde::{Deserialize, Serialize};

use super::volume::extrapolate;
use crate::assembly::{Control, Problem, State};
use crate::error::ShellError;
use crate::material::Material;
use crate::solver::{newton_with, LinearSystemSolver, NewtonInfo, NewtonParams};

/// Adaptive displacement-control settings (lengths in the mesh unit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DisplacementControlParams {
    /// Newton settings.
    pub newton: NewtonParams,
    /// First step size `|dw|`.
    pub initial_step: f64,
    /// Largest step size.
    pub max_step: f64,
    /// Smallest step size; a failure below it ends the trace.
    pub min_step: f64,
    /// Step growth factor after a fast step (default 1.5).
    pub growth: f64,
    /// A step converged within this many iterations is fast (default 4).
    pub fast_iterations: usize,
    /// Most converged steps (default 1000).
    pub max_steps: usize,
}

impl DisplacementControlParams {
    /// Defaults scaled to a travel `span` (initial step span / 50, maximal
    /// span / 20, minimal span / 1e5).
    pub fn for_span(span: f64) -> Self {
        let s = span.abs();
        Self {
            newton: NewtonParams::default(),
            initial_step: s / 50.0,
            max_step: s / 20.0,
            min_step: s * 1e-5,
            growth: 1.5,
            fast_iterations: 4,
            max_steps: 1000,
        }
    }
}

/// One converged point of a displacement-controlled path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlledPoint {
    /// Prescribed (and attained) mean displacement `w`.
    pub displacement: f64,
    /// Multiplier: the force on the controlled node set (conjugate to `w`).
    pub force: f64,
    /// Elastic energy.
    pub energy: f64,
    /// Cavity volume `V`.
    pub volume: f64,
    /// Newton record.
    pub newton: NewtonInfo,
}

/// A traced displacement-controlled path.
#[derive(Debug, Clone)]
pub struct ControlledPath {
    /// Converged points in order, the start point first.
    pub points: Vec<ControlledPoint>,
    /// The states of the points.
    pub states: Vec<State>,
    /// Why the trace ended before `w_end` (`None`: reached it).
    pub stopped: Option<ShellError>,
}

/// Traces from `start` (converged for `w_start`, e.g. the reference state
/// at `w = 0`) to `w_end`. Errors only on an invalid set-up or when the
/// start does not converge; a later failure ends the trace (`stopped`).
pub fn trace_displacement_controlled<M: Material>(
    problem: &Problem<M>,
    start: &State,
    w_start: f64,
    w_end: f64,
    params: &DisplacementControlParams,
) -> Result<ControlledPath, ShellError> {
    if !matches!(problem.control(), Control::MeanDisplacement { .. }) {
        return Err(ShellError::InvalidInput(
            "displacement control needs a problem with Control::MeanDisplacement".into(),
        ));
    }
    let p = params;
    let valid = p.min_step > 0.0
        && p.initial_step >= p.min_step
        && p.max_step >= p.initial_step
        && p.growth >= 1.0;
    if !valid {
        return Err(ShellError::InvalidInput(format!(
            "step sizes need 0 < min {} <= initial {} <= max {} and growth {} >= 1",
            p.min_step, p.initial_step, p.max_step, p.growth
        )));
    }
    let mut linear = LinearSystemSolver::new(p.newton.linear_solver);
    let (s0, ev0, info0) = newton_with(problem, start, w_start, &p.newton, &mut linear)?;
    let dir = if w_end >= w_start { 1.0 } else { -1.0 };
    let mut points = vec![ControlledPoint {
        displacement: problem.controlled_value(&s0),
        force: s0.cavity_pressure,
        energy: ev0.energy,
        volume: ev0.volume,
        newton: info0,
    }];
    let mut states = vec![s0];
    let mut w = w_start;
    let mut h = p.initial_step;
    let mut stopped = None;
    while dir * (w_end - w) > 0.0 && points.len() <= p.max_steps {
        let w_next = if dir * (w_end - (w + dir * h)) < 0.0 {
            w_end
        } else {
            w + dir * h
        };
        let last = &states[states.len() - 1];
        let guess = if states.len() >= 2 {
            let w_prev = points[points.len() - 2].displacement;
            let dw = w - w_prev;
            if dw.abs() > 0.0 {
                extrapolate(&states[states.len() - 2], last, (w_next - w) / dw)
            } else {
                last.clone()
            }
        } else {
            last.clone()
        };
        let attempt = newton_with(problem, &guess, w_next, &p.newton, &mut linear)
            .or_else(|_| newton_with(problem, last, w_next, &p.newton, &mut linear));
        match attempt {
            Ok((s, ev, info)) => {
                if info.iterations <= p.fast_iterations {
                    h = (h * p.growth).min(p.max_step);
                }
                points.push(ControlledPoint {
                    displacement: problem.controlled_value(&s),
                    force: s.cavity_pressure,
                    energy: ev.energy,
                    volume: ev.volume,
                    newton: info,
                });
                states.push(s);
                w = w_next;
            }
            Err(e) => {
                h *= 0.5;
                if h < p.min_step {
                    let reason = match e {
                        ShellError::NoConvergence { reason, .. } => reason,
                        other => other.to_string(),
                    };
                    stopped = Some(ShellError::NoConvergence {
                        step: points.len(),
                        target: w_next,
                        reason: format!(
                            "displacement control from w = {w:e} toward {w_next:e}: step below \
                             the minimum {:e} ({reason})",
                            p.min_step
                        ),
                    });
                    break;
                }
            }
        }
    }
    Ok(ControlledPath {
        points,
        states,
        stopped,
    })
}
