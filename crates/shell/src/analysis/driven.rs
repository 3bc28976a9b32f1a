//! The shell of a kinematic drive: its pole held on a prescribed path
//! while the air it compresses pushes back (issue 20's second degree of
//! freedom, for the one shell where the pole is not free).
//!
//! A tanh drive prescribes the pole of the first shell of an array. A
//! 1-DOF shell then sweeps its table's `dV(u)`, the volume of the
//! unloaded shell at that pole, into the neighbour tube: 16.9 ml over the
//! whole travel of the array's double shell. The FE shell, its pole held,
//! is pushed back on its flanks by the tube's pressure and sweeps 8.6 ml
//! (docs/fe-array.md). This module samples what the FE shell does: for
//! every cavity pressure `p` of a grid and every pole position `w` from
//! the start state to the other stable state, the equilibrium with the
//! mean `u_z` of the exact pole cap held at `w`
//! ([`Problem::with_cap_mean_displacement_control`]) and the dead cavity
//! load `p` ([`Problem::with_cavity_load`]): the swept volume `X(w, p)`,
//! the strain energy and the force on the cap.
//!
//! Conventions (the array's): `s` is the pole travel from the start state
//! toward the other one, positive; `p` the gauge pressure of the air the
//! shell compresses (on its cavity side), positive when it pushes the
//! shell back; `X` the volume the shell expels into that air.

use serde::{Deserialize, Serialize};

use crate::assembly::{Problem, State};
use crate::error::ShellError;
use crate::material::NeoHookean;
use crate::solver::{newton_with, LinearSystemSolver, NewtonParams};

/// Cavity pressures sampled by default (Pa): the array's tanh drive raises
/// the tube it compresses to about 7 kPa.
pub const DEFAULT_PRESSURES: [f64; 10] =
    [0.0, 1e3, 2.5e3, 5e3, 7.5e3, 10e3, 12.5e3, 15e3, 20e3, 25e3];

/// Pole steps sampled by default between the two stable states.
pub const DEFAULT_STEPS: usize = 100;

/// One sampled equilibrium of the driven shell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DrivenPoint {
    /// Pole travel from the start state (m, positive toward the other state).
    pub travel_m: f64,
    /// Gauge pressure of the compressed air on the cavity side (Pa).
    pub pressure_pa: f64,
    /// Volume expelled into that air (m^3).
    pub swept_m3: f64,
    /// Strain energy (J).
    pub energy_j: f64,
    /// Force on the pole cap that holds it (N, along the travel).
    pub cap_force_n: f64,
    /// Reached by a snap from the previous travel: no equilibrium near the
    /// previous one, landed by relaxation at this pole.
    pub snapped: bool,
}

/// The sampled table: `points[k * travels.len() + i]` at `pressures[k]`,
/// `travels[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DrivenTable {
    /// The pole travels (m), from 0 to the other stable state's.
    pub travels: Vec<f64>,
    /// The cavity pressures (Pa).
    pub pressures: Vec<f64>,
    /// The equilibria, pressure-major.
    pub points: Vec<DrivenPoint>,
    /// Newton iterations spent.
    pub newton_iterations: usize,
}

/// Samples the driven shell: `problem` (any control; its cavity curve is
/// the side the shell expels into), its two stable states `start` and
/// `end`, and the pole cap `(curve, radius)`. The travel runs from the cap
/// mean of `start` to that of `end` in `steps` equal steps. For every
/// pressure both stable states are loaded (continuation in `p` at their
/// poles) and the branch from each is marched toward the other, a step
/// whose Newton fails halved up to 6 times. The table follows the branch
/// from `start` as far as it goes and then the one from `end`: the held
/// shell snaps there at fixed pole (the point is marked `snapped`).
pub fn sample_driven_shell(
    problem: &Problem<NeoHookean>,
    start: &State,
    end: &State,
    cap: (&str, f64),
    pressures: &[f64],
    steps: usize,
    newton: &NewtonParams,
) -> Result<DrivenTable, ShellError> {
    if steps < 2 {
        return Err(ShellError::InvalidInput(format!(
            "the driven shell needs at least 2 pole steps, not {steps}"
        )));
    }
    if pressures.is_empty() || pressures.iter().any(|p| !p.is_finite()) {
        return Err(ShellError::InvalidInput(
            "the driven shell needs a list of finite pressures".into(),
        ));
    }
    let controlled = problem
        .clone()
        .with_cap_mean_displacement_control(cap.0, cap.1, 1)?;
    let w0 = controlled.controlled_value(start);
    let w1 = controlled.controlled_value(end);
    let dir = (w1 - w0).signum();
    let span = (w1 - w0).abs();
    let travels: Vec<f64> = (0..=steps)
        .map(|i| span * i as f64 / steps as f64)
        .collect();
    let v_start = problem.cavity_volume(start);
    let mut linear = LinearSystemSolver::new(newton.linear_solver);
    let patient = NewtonParams {
        max_iterations: newton.max_iterations.max(60),
        stagnation_check: false,
        levenberg_marquardt: true,
        ..*newton
    };
    let mut iterations = 0;
    // Newton at pole travel `s` from `guess`, plain and then damped
    let mut solve = |problem: &Problem<NeoHookean>, guess: &State, s: f64| {
        let target = w0 + dir * s;
        let r = newton_with(problem, guess, target, newton, &mut linear)
            .or_else(|_| newton_with(problem, guess, target, &patient, &mut linear));
        r.map(|(st, _, info)| {
            iterations += info.iterations;
            st
        })
    };
    let mut points = Vec::with_capacity(pressures.len() * travels.len());
    for &p in pressures {
        let loaded = controlled.clone().with_cavity_load(p);
        // both stable states under the load, by continuation in the
        // pressure at their own poles
        let mut ends = Vec::new();
        for (state, s_end) in [(start, 0.0), (end, span)] {
            let mut state = state.clone();
            let (mut p_at, mut dp, mut halvings) = (0.0, p, 0);
            while p_at != p {
                let next = if (p - p_at).abs() <= dp.abs() {
                    p
                } else {
                    p_at + dp
                };
                match solve(&controlled.clone().with_cavity_load(next), &state, s_end) {
                    Ok(st) => {
                        state = st;
                        p_at = next;
                    }
                    Err(e) if halvings < 8 => {
                        let _ = e;
                        halvings += 1;
                        dp *= 0.5;
                    }
                    Err(e) => {
                        return Err(ShellError::Stalled {
                            what: format!(
                                "the driven shell's stable state at travel {:.3} mm loaded to p = {p:.0} Pa",
                                s_end * 1e3
                            ),
                            reason: format!("reached {p_at:.0} Pa: {e}"),
                        })
                    }
                }
            }
            ends.push(state);
        }
        // the branch from each end, as far as it goes (steps halved up to
        // six times between two travels of the grid)
        let mut march = |from: &State, order: &mut dyn Iterator<Item = usize>| {
            let mut states: Vec<Option<State>> = vec![None; travels.len()];
            let mut state = from.clone();
            let mut at: Option<f64> = None;
            for i in order {
                let s = travels[i];
                let Some(a) = at else {
                    states[i] = Some(state.clone());
                    at = Some(s);
                    continue;
                };
                let (mut pos, mut step, mut halvings) = (a, s - a, 0);
                while pos != s {
                    let next = if (s - pos).abs() <= step.abs() {
                        s
                    } else {
                        pos + step
                    };
                    match solve(&loaded, &state, next) {
                        Ok(st) => {
                            state = st;
                            pos = next;
                        }
                        Err(_) if halvings < 6 => {
                            halvings += 1;
                            step *= 0.5;
                        }
                        Err(_) => return states,
                    }
                }
                states[i] = Some(state.clone());
                at = Some(s);
            }
            states
        };
        let forward = march(&ends[0], &mut (0..travels.len()));
        let backward = march(&ends[1], &mut (0..travels.len()).rev());
        // the drive follows the branch from the start as far as it goes,
        // then snaps onto the branch from the other end
        let mut snapped = false;
        for (i, &s) in travels.iter().enumerate() {
            let (state, jump) = match (&forward[i], &backward[i], snapped) {
                (Some(f), _, false) => (f, false),
                (_, Some(b), _) => (b, !snapped),
                _ => {
                    return Err(ShellError::Stalled {
                        what: format!("the driven shell at p = {p:.0} Pa"),
                        reason: format!(
                            "neither the branch from the start nor the one from the other state \
                             reaches the pole travel {:.3} mm",
                            s * 1e3
                        ),
                    })
                }
            };
            snapped |= jump;
            let ev = loaded.evaluate(state, w0 + dir * s, false)?;
            points.push(DrivenPoint {
                travel_m: s,
                pressure_pa: p,
                swept_m3: -(ev.volume - v_start),
                energy_j: ev.energy,
                cap_force_n: dir * state.cavity_pressure,
                snapped: jump,
            });
        }
    }
    Ok(DrivenTable {
        travels,
        pressures: pressures.to_vec(),
        points,
        newton_iterations: iterations,
    })
}

impl DrivenTable {
    /// The CSV the chain reads (`landscape::DriveTable`): metadata lines
    /// `# key: value`, then `s_m,p_Pa,dV_m3,U_J,F_N` pressure-major.
    pub fn csv(&self, meta: &[(String, String)]) -> String {
        let mut out = String::new();
        for (k, v) in meta {
            out.push_str(&format!("# {k}: {v}\n"));
        }
        out.push_str("s_m,p_Pa,dV_m3,U_J,F_N,snapped\n");
        for q in &self.points {
            out.push_str(&format!(
                "{:.9e},{:.6e},{:.12e},{:.12e},{:.6e},{}\n",
                q.travel_m, q.pressure_pa, q.swept_m3, q.energy_j, q.cap_force_n, q.snapped
            ));
        }
        out
    }
}
