//! Time integration of the FE array ([`FeArray`]) under its drive, with
//! the energy ledger, the arrival times and the chain's observables.
//!
//! **Drives.** A rectangular pulse sets the driven tube's pressure (left
//! continuous: `dp` for `start < t <= start + duration`); its edges are
//! breakpoints where the step ends and the accelerations restart
//! consistently with the new load. A prescribed pole motion
//! `u(t) = H_d [1 +- tanh(f (t - t0))]` drives the first (last) shell's
//! pole cap through the problem's mean-displacement control.
//!
//! **Ledger.** `T + (U - U_0) + D - W = 0` up to the time discretisation:
//! `T = v^T M v / 2`; `U` the strain energy of every shell plus the gas
//! energy of every closed tube; `D` the damping work
//! ([`Integrator::dissipated`]); `W` the drive's work, `p dV` of the
//! driven face for a pulse, the trapezoid of `F dC` of the pole force for
//! a prescribed motion. The balance error is reported relative to the
//! largest `|W|`.

use std::time::Instant;

use chain::{Direction, Excitation};
use serde::{Deserialize, Serialize};
use shell::dynamics::{Damping, DynamicsParams, Integrator, MassMatrix, Motion};
use shell::solver::newton;
use shell::State;

use crate::build::FeArray;
use crate::error::ArrayError;

/// Settings of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunParams {
    /// End time (s).
    pub t_end: f64,
    /// Time integration.
    pub dynamics: DynamicsParams,
    /// Damping `C = alpha M + beta_K K_0`.
    pub damping: Damping,
}

impl RunParams {
    /// The defaults for `array`: `alpha = beta / m` with the study's
    /// `beta` = 2.5 kg/s and the array's shell mass, so that a rigid motion
    /// of a shell's mass feels the study's damping.
    pub fn study(array: &FeArray, t_end: f64) -> Self {
        Self {
            t_end,
            dynamics: DynamicsParams::default(),
            damping: Damping {
                mass: 2.5 / array.shell_mass,
                stiffness: 0.0,
            },
        }
    }
}

/// The energy ledger at one time (J).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Ledger {
    /// Kinetic energy.
    pub kinetic: f64,
    /// Strain energy of the shells plus gas energy of the closed tubes,
    /// relative to the start.
    pub potential: f64,
    /// Work dissipated by the damping.
    pub dissipated: f64,
    /// Work done by the drive.
    pub input: f64,
}

impl Ledger {
    /// `T + U + D - W`: zero but for the time discretisation.
    pub fn residual(&self) -> f64 {
        self.kinetic + self.potential + self.dissipated - self.input
    }
}

/// One recorded time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Time (s).
    pub t: f64,
    /// Each shell's `u` (m).
    pub u: Vec<f64>,
    /// Each tube's gauge pressure (Pa).
    pub pressure: Vec<f64>,
    /// The ledger.
    pub ledger: Ledger,
    /// The step that reached it (s).
    pub h: f64,
}

/// Receives the run as it goes.
pub trait Observer {
    /// After every accepted step (and once at the start); `switched` is the
    /// number of shells past their midpoint now. An error stops the run.
    fn record(&mut self, record: &Record, state: &State, switched: usize) -> Result<(), String>;
    /// Polled every step: `true` stops the run (Ctrl-C).
    fn interrupted(&self) -> bool {
        false
    }
}

/// An observer that keeps nothing.
pub struct Silent;

impl Observer for Silent {
    fn record(&mut self, _: &Record, _: &State, _: usize) -> Result<(), String> {
        Ok(())
    }
}

/// Per shell, at the end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShellOutcome {
    /// Final `u` (m).
    pub final_u_m: f64,
    /// Largest `|volume swept|` into the tube below (m^3).
    pub max_swept_volume_m3: f64,
}

/// The ledger's summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnergySummary {
    /// Work done by the drive (J).
    #[serde(rename = "input_J")]
    pub input_j: f64,
    /// Work dissipated (J).
    #[serde(rename = "dissipated_J")]
    pub dissipated_j: f64,
    /// Kinetic plus potential at the end (J).
    #[serde(rename = "final_J")]
    pub final_j: f64,
    /// Largest `|T + U + D - W|` over the run, relative to the largest `|W|`.
    pub balance_error: f64,
}

/// What a run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// `"fe"`.
    pub model: String,
    /// Number of shells.
    pub n: usize,
    /// `"double"` or `"single"`.
    #[serde(default)]
    pub kind: String,
    /// Shells in the other basin at the end (pole past its midpoint).
    pub switched: usize,
    /// First time each shell's `u` crossed `H_d` toward the other state
    /// (s; `None`: not reached). A prescribed shell arrives at `t0`.
    pub arrival_times_s: Vec<Option<f64>>,
    /// `1 / (t_{j+1} - t_j)` between successive reached shells, in the
    /// wave's order (shells/s).
    pub velocity_shells_per_s: Vec<f64>,
    /// The ledger.
    pub energy: EnergySummary,
    /// Unknowns of the array problem.
    pub dofs: usize,
    /// Accepted time steps.
    pub time_steps: usize,
    /// Rejected tries.
    pub rejected_steps: usize,
    /// Newton iterations, rejected tries included.
    pub newton_iterations: usize,
    /// Wall time (s).
    pub wall_s: f64,
    /// Simulated time reached (s).
    pub t_reached: f64,
    /// Why the run stopped before `t_end`, if it did.
    pub stopped: Option<String>,
    /// Per shell.
    pub shells: Vec<ShellOutcome>,
    /// Density (kg/m^3).
    pub density_kg_m3: f64,
    /// Mass of one whole shell (kg).
    pub shell_mass_kg: f64,
    /// The mass that moves: a rigid axial motion of one shell's free nodes (kg).
    pub moving_mass_kg: f64,
    /// `H_d` (m).
    pub half_travel_m: f64,
    /// One shell's lowest angular frequency, alone (rad/s).
    pub shell_omega_rad_s: f64,
    /// The damping ratio that mode gets: `alpha / (2 omega) + beta_K omega / 2`.
    pub shell_damping_ratio: f64,
}

/// The drive as a function of time: the control value of the problem.
struct Drive {
    excitation: Excitation,
    sign: f64,
    half_travel: f64,
    /// Pole coordinate of the midpoint between the two states (m).
    midpoint: f64,
}

impl Drive {
    fn value(&self, t: f64) -> f64 {
        match self.excitation {
            Excitation::Pressure {
                dp,
                start,
                duration,
            } => {
                if t > start && t <= start + duration {
                    dp
                } else {
                    0.0
                }
            }
            Excitation::Tanh { f, t0 } => {
                self.midpoint + self.sign * self.half_travel * (f * (t - t0)).tanh()
            }
            Excitation::None => 0.0,
        }
    }
    /// The value just after `t` (the new load at a pulse edge).
    fn after(&self, t: f64) -> f64 {
        match self.excitation {
            Excitation::Pressure {
                dp,
                start,
                duration,
            } => {
                if t >= start && t < start + duration {
                    dp
                } else {
                    0.0
                }
            }
            _ => self.value(t),
        }
    }
    fn breakpoints(&self) -> Vec<f64> {
        match self.excitation {
            Excitation::Pressure {
                start, duration, ..
            } => vec![start, start + duration],
            _ => vec![],
        }
    }
}

/// Runs `array` under its drive to `run.t_end`. Set-up failures are
/// errors; a failure during the run (Newton, touching shells, the
/// observer, an interrupt) ends it with [`Outcome::stopped`] set and
/// everything up to there kept.
pub fn simulate(
    array: &FeArray,
    run: &RunParams,
    observer: &mut dyn Observer,
) -> Result<Outcome, ArrayError> {
    let clock = Instant::now();
    if !(run.t_end.is_finite() && run.t_end > 0.0) {
        return Err(ArrayError::Input(format!(
            "t_end = {} s must be positive",
            run.t_end
        )));
    }
    let p = &array.problem;
    let n = array.params.n;
    let backward = array.params.direction == Direction::Backward;
    let drive = Drive {
        excitation: array.params.excitation,
        sign: if backward { -1.0 } else { 1.0 },
        half_travel: array.half_travel,
        midpoint: array.pole_down + array.half_travel,
    };
    let mass = MassMatrix::consistent(p, array.density)?;
    let moving_mass = mass.axial_mass(p) / n as f64;
    let ev0 = p.evaluate(&array.initial, drive.value(0.0), true)?;
    let mut integrator = Integrator::new(p, mass, run.damping, ev0.tangent.as_ref(), run.dynamics)?;
    // the start: at rest, the control met at t = 0
    let start = match array.params.excitation {
        Excitation::Tanh { .. } => {
            newton(p, &array.initial, drive.value(0.0), &run.dynamics.newton)?.0
        }
        _ => array.initial.clone(),
    };
    let mut motion = integrator.at_rest(p, start, 0.0, drive.after(0.0))?;
    let mut ev = p.evaluate(&motion.state, drive.value(0.0), false)?;
    let u0 = ev.energy;
    let mut ledger = Ledger::default();
    let mut max_input: f64 = 0.0;
    let mut max_residual: f64 = 0.0;
    let sign0: Vec<f64> = (0..n)
        .map(|j| array.from_midpoint(j, &motion.state).signum())
        .collect();
    let mut arrivals: Vec<Option<f64>> = vec![None; n];
    if let (Some(k), Excitation::Tanh { t0, .. }) = (array.prescribed, array.params.excitation) {
        arrivals[k] = Some(t0);
    }
    let mut max_swept = vec![0.0_f64; n];
    let mut steps = 0;
    let mut rejected = 0;
    let mut iterations = 0;
    let mut h = run.dynamics.dt_initial;
    let mut breaks = drive.breakpoints();
    breaks.retain(|&b| b > 0.0);
    let record = |m: &Motion, ledger: Ledger, h: f64| Record {
        t: m.time,
        u: (0..n).map(|j| array.u(j, &m.state)).collect(),
        pressure: array.tube_pressures(&m.state, drive.value(m.time)),
        ledger,
        h,
    };
    let past = |j: usize, s: &State| array.from_midpoint(j, s) * sign0[j] < 0.0;
    let count = |s: &State| (0..n).filter(|&j| past(j, s)).count();
    let mut stopped = observer
        .record(&record(&motion, ledger, 0.0), &motion.state, 0)
        .err();
    while stopped.is_none() && motion.time < run.t_end * (1.0 - 1e-12) {
        if observer.interrupted() {
            stopped = Some("interrupted".into());
            break;
        }
        let next_break = breaks
            .iter()
            .copied()
            .find(|&b| b > motion.time * (1.0 + 1e-12))
            .unwrap_or(f64::INFINITY);
        let limit = (run.t_end.min(next_break) - motion.time).max(0.0);
        let step = match integrator.advance(p, &motion, h, limit, &|t| drive.value(t)) {
            Ok(s) => s,
            Err(e) => {
                stopped = Some(format!(
                    "time step from t = {:.6e} s failed: {e}{}",
                    motion.time,
                    integrator
                        .last_failure()
                        .and_then(|f| array.where_out_of_balance(f))
                        .unwrap_or_default()
                ));
                break;
            }
        };
        steps += 1;
        rejected += step.rejected;
        iterations += step.newton_iterations;
        // the ledger
        ledger.dissipated += integrator.dissipated(p, &motion, &step.motion);
        ledger.input += match array.params.excitation {
            Excitation::Pressure { .. } => {
                drive.value(step.motion.time) * (step.evaluation.volume - ev.volume)
            }
            Excitation::Tanh { .. } => {
                0.5 * (motion.state.cavity_pressure + step.motion.state.cavity_pressure)
                    * (drive.value(step.motion.time) - drive.value(motion.time))
            }
            Excitation::None => 0.0,
        };
        ledger.kinetic = integrator.kinetic_energy(&step.motion);
        ledger.potential = step.evaluation.energy - u0;
        max_input = max_input.max(ledger.input.abs());
        max_residual = max_residual.max(ledger.residual().abs());
        // arrivals: the pole height crossing zero toward the other state
        for (j, arrival) in arrivals.iter_mut().enumerate() {
            if arrival.is_some() {
                continue;
            }
            let (a, b) = (
                array.from_midpoint(j, &motion.state) * sign0[j],
                array.from_midpoint(j, &step.motion.state) * sign0[j],
            );
            if a > 0.0 && b <= 0.0 {
                *arrival = Some(motion.time + (step.motion.time - motion.time) * a / (a - b));
            }
        }
        for (j, m) in max_swept.iter_mut().enumerate() {
            *m = m.max(array.swept_volume(j, &step.motion.state).abs());
        }
        motion = step.motion;
        ev = step.evaluation;
        h = step.h_next;
        if let Some((j, g)) = array
            .gaps(&motion.state)
            .iter()
            .enumerate()
            .find(|(_, g)| **g <= 0.0)
        {
            stopped = Some(format!(
                "shells {} and {} touch across tube {} (gap {g:.3e} m) at t = {:.6e} s: the \
                 tube is too short",
                j + 1,
                j + 2,
                j + 1,
                motion.time
            ));
        }
        let switched = count(&motion.state);
        if let Err(e) = observer.record(&record(&motion, ledger, step.h), &motion.state, switched) {
            stopped = Some(format!("writing the records failed: {e}"));
        }
        // a pulse edge: restart the accelerations under the new load
        if breaks
            .iter()
            .any(|&b| (b - motion.time).abs() <= 1e-12 * b.max(1.0))
        {
            match integrator.with_consistent_acceleration(
                p,
                motion.clone(),
                drive.after(motion.time),
            ) {
                Ok(m) => motion = m,
                Err(e) => stopped = Some(format!("restart at a pulse edge failed: {e}")),
            }
            h = run.dynamics.dt_initial;
        }
    }
    let order: Vec<usize> = if backward {
        (0..n).rev().collect()
    } else {
        (0..n).collect()
    };
    let mut velocity = Vec::new();
    for w in order.windows(2) {
        match (arrivals[w[0]], arrivals[w[1]]) {
            (Some(a), Some(b)) if b > a => velocity.push(1.0 / (b - a)),
            _ => break,
        }
    }
    let omega = array.shell_omega;
    Ok(Outcome {
        model: "fe".into(),
        n,
        kind: array.params.shell.kind().into(),
        switched: count(&motion.state),
        arrival_times_s: arrivals,
        velocity_shells_per_s: velocity,
        energy: EnergySummary {
            input_j: ledger.input,
            dissipated_j: ledger.dissipated,
            final_j: ledger.kinetic + ledger.potential,
            balance_error: if max_input > 0.0 {
                max_residual / max_input
            } else {
                max_residual
            },
        },
        dofs: p.unknowns(),
        time_steps: steps,
        rejected_steps: rejected,
        newton_iterations: iterations,
        wall_s: clock.elapsed().as_secs_f64(),
        t_reached: motion.time,
        stopped,
        shells: (0..n)
            .map(|j| ShellOutcome {
                final_u_m: array.u(j, &motion.state),
                max_swept_volume_m3: max_swept[j],
            })
            .collect(),
        density_kg_m3: array.density,
        shell_mass_kg: array.shell_mass,
        moving_mass_kg: moving_mass,
        half_travel_m: array.half_travel,
        shell_omega_rad_s: omega,
        shell_damping_ratio: run.damping.mass / (2.0 * omega) + run.damping.stiffness * omega / 2.0,
    })
}
