//! Volume control: for each prescribed cavity volume change `dV_k`, solve
//! `G(x; V* = V_0 + dV_k) = 0` by Newton ([`crate::solver::newton()`]), starting
//! from a secant predictor through the last two converged states (the last
//! state on the first step). A failed step is bisected (up to
//! `max_bisections` times) before giving up. `V_0` is the volume of the
//! discretised reference cavity, so volume changes are exact for the mesh.

use serde::{Deserialize, Serialize};

use crate::assembly::{Problem, State};
use crate::error::ShellError;
use crate::material::Material;
use crate::solver::{newton_with, LinearSystemSolver, NewtonInfo, NewtonParams};

/// Volume-control settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VolumeControlParams {
    /// Newton settings.
    pub newton: NewtonParams,
    /// Bisections of a failed volume step before giving up (default 4).
    pub max_bisections: usize,
}

/// One converged point of the path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathPoint {
    /// Volume change `dV = V - V_0` of the modelled cavity.
    pub volume_change: f64,
    /// Cavity volume `V`.
    pub volume: f64,
    /// Cavity pressure `P` (positive inflates).
    pub pressure: f64,
    /// Elastic energy of the modelled domain.
    pub energy: f64,
    /// Newton record of this point.
    pub newton: NewtonInfo,
}

impl Default for VolumeControlParams {
    fn default() -> Self {
        Self {
            newton: NewtonParams::default(),
            max_bisections: 4,
        }
    }
}

pub(crate) fn extrapolate(s0: &State, s1: &State, t: f64) -> State {
    // s1 + t (s1 - s0), on every field
    let mut s = s1.clone();
    for (a, (x0, x1)) in s
        .displacement
        .iter_mut()
        .zip(s0.displacement.iter().zip(&s1.displacement))
    {
        for k in 0..2 {
            a[k] = x1[k] + t * (x1[k] - x0[k]);
        }
    }
    for (a, (x0, x1)) in s
        .element_pressure
        .iter_mut()
        .zip(s0.element_pressure.iter().zip(&s1.element_pressure))
    {
        for k in 0..3 {
            a[k] = x1[k] + t * (x1[k] - x0[k]);
        }
    }
    s.cavity_pressure = s1.cavity_pressure + t * (s1.cavity_pressure - s0.cavity_pressure);
    s
}

/// Traces the path through the prescribed volume changes `volume_changes`
/// (modelled cavity; for a half model with a symmetry plane, half the full
/// cavity's change). Returns the converged points and the final state.
pub fn solve_volume_controlled<M: Material>(
    problem: &Problem<M>,
    volume_changes: &[f64],
    params: &VolumeControlParams,
) -> Result<(Vec<PathPoint>, State), ShellError> {
    solve_volume_controlled_observed(problem, volume_changes, params, |_| {})
}

/// [`solve_volume_controlled`], calling `observe` with the converged state
/// of every prescribed volume change (in order, once per returned point).
pub fn solve_volume_controlled_observed<M: Material>(
    problem: &Problem<M>,
    volume_changes: &[f64],
    params: &VolumeControlParams,
    mut observe: impl FnMut(&State),
) -> Result<(Vec<PathPoint>, State), ShellError> {
    let mut state = problem.reference_state();
    let v0 = problem.cavity_volume(&state);
    let mut previous: Option<(State, f64)> = None;
    let mut current_dv = 0.0;
    let mut path = Vec::with_capacity(volume_changes.len());
    let mut linear = LinearSystemSolver::new(params.newton.linear_solver);
    for (step, &dv_target) in volume_changes.iter().enumerate() {
        let mut pending = vec![dv_target];
        let mut bisections = 0;
        let mut last_info = None;
        while let Some(&dv) = pending.last() {
            let guess = match &previous {
                Some((s0, dv0)) if (current_dv - dv0).abs() > 0.0 => {
                    extrapolate(s0, &state, (dv - current_dv) / (current_dv - dv0))
                }
                _ => state.clone(),
            };
            let target = v0 + dv;
            let attempt = newton_with(problem, &guess, target, &params.newton, &mut linear)
                .or_else(|_| newton_with(problem, &state, target, &params.newton, &mut linear));
            match attempt {
                Ok((s, ev, info)) => {
                    previous = Some((std::mem::replace(&mut state, s), current_dv));
                    current_dv = dv;
                    pending.pop();
                    last_info = Some((ev, info));
                }
                Err(e) => {
                    if bisections >= params.max_bisections {
                        let reason = match e {
                            ShellError::NoConvergence { reason, .. } => reason,
                            other => other.to_string(),
                        };
                        return Err(ShellError::NoConvergence {
                            step,
                            target,
                            reason,
                        });
                    }
                    bisections += 1;
                    pending.push(0.5 * (current_dv + dv));
                }
            }
        }
        if let Some((ev, info)) = last_info {
            observe(&state);
            path.push(PathPoint {
                volume_change: ev.volume - v0,
                volume: ev.volume,
                pressure: state.cavity_pressure,
                energy: ev.energy,
                newton: info,
            });
        }
    }
    Ok((path, state))
}
