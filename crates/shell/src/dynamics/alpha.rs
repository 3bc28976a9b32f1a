//! Implicit time integration by the generalized-alpha method (Chung and
//! Hulbert 1993) in the form of Arnold and Bruls (2007), which evaluates
//! every force and every constraint at the new time level: the mixed u/p
//! element keeps its element pressures, the cavity and chamber pressures
//! and the control multiplier as unknowns of `t_{n+1}`. With `G` the static
//! residual of [`Problem::evaluate`] (internal forces minus follower loads
//! and multiplier forces, and the constraints), one step solves
//!
//! `M a_{n+1}^true + C v_{n+1} + G_u(x_{n+1}) = 0`,  `G_c(x_{n+1}) = 0`,
//!
//! with the displacements `u`, the velocities `v`, the true accelerations
//! `ud` and the algorithmic accelerations `a` related by
//!
//! `u_{n+1} = u_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1})`,
//! `v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1})`,
//! `(1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) ud_{n+1} + alpha_f ud_n`,
//!
//! `alpha_m = (2 rho_inf - 1)/(rho_inf + 1)`, `alpha_f = rho_inf/(rho_inf + 1)`,
//! `gamma = 1/2 + alpha_f - alpha_m`, `beta = (gamma + 1/2)^2 / 4`:
//! second order, unconditionally stable, with spectral radius `rho_inf` at
//! infinite frequency. `rho_inf = 1` is the trapezoidal rule
//! (`alpha_m = alpha_f = 1/2`, `a = ud`), which conserves the energy of a
//! linear system exactly. Newton ([`crate::solver::solve`], with its line
//! search) solves each step for `x_{n+1}`; the tangent adds
//! `(1 - alpha_m)/((1 - alpha_f) beta h^2) M + gamma/(beta h) C` to the
//! displacement block.
//!
//! **Damping** `C = alpha M + beta_K K_0`, `K_0` the displacement block of
//! the tangent at the start ([`Damping`]).
//!
//! **Step control** ([`Integrator::advance`]): the local error of the
//! displacements is estimated as `h^2 |beta - 1/6| |ud_{n+1} - ud_n|`
//! (Zienkiewicz and Xie 1991), measured in the max norm against
//! `tolerance` times the mesh length scale. A step whose Newton fails, or
//! whose estimate exceeds one, is rejected and retried with a shorter step;
//! the rejections are counted, never hidden.

use serde::{Deserialize, Serialize};

use super::mass::{MassMatrix, SparseRows};
use crate::assembly::{Evaluation, Problem, State};
use crate::error::ShellError;
use crate::material::Material;
use crate::solver::{
    solve_traced, LinearSystemSolver, NewtonFailure, NewtonInfo, NewtonParams, NonlinearSystem,
};

/// The four parameters of the generalized-alpha method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coefficients {
    /// Weight of the old algorithmic acceleration.
    pub alpha_m: f64,
    /// Weight of the old true acceleration.
    pub alpha_f: f64,
    /// Newmark beta.
    pub beta: f64,
    /// Newmark gamma.
    pub gamma: f64,
}

impl Coefficients {
    /// Chung and Hulbert's optimal set for the spectral radius `rho_inf`
    /// in `[0, 1]`.
    pub fn chung_hulbert(rho_inf: f64) -> Result<Self, ShellError> {
        if !(0.0..=1.0).contains(&rho_inf) {
            return Err(ShellError::InvalidInput(format!(
                "rho_inf = {rho_inf} must lie in [0, 1]"
            )));
        }
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        Ok(Self {
            alpha_m,
            alpha_f,
            beta: 0.25 * (gamma + 0.5) * (gamma + 0.5),
            gamma,
        })
    }
}

/// Rayleigh damping `C = mass M + stiffness K_0`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Damping {
    /// `alpha` (1/s), >= 0.
    pub mass: f64,
    /// `beta_K` (s), >= 0.
    pub stiffness: f64,
}

/// Settings of the time integration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicsParams {
    /// Spectral radius at infinite frequency (default 1: trapezoidal).
    pub rho_inf: f64,
    /// Local error tolerance of the displacements, times the mesh length
    /// scale (default 1e-6).
    pub tolerance: f64,
    /// First step (s, default 1e-6).
    pub dt_initial: f64,
    /// Longest step (s, default 1e-3).
    pub dt_max: f64,
    /// Shortest step before the run gives up (s, default 1e-12).
    pub dt_min: f64,
    /// Newton settings of each step.
    pub newton: NewtonParams,
}

impl Default for DynamicsParams {
    fn default() -> Self {
        Self {
            rho_inf: 1.0,
            tolerance: 1e-6,
            dt_initial: 1e-6,
            dt_max: 1e-3,
            dt_min: 1e-12,
            newton: NewtonParams {
                max_iterations: 12,
                ..NewtonParams::default()
            },
        }
    }
}

impl DynamicsParams {
    /// Checks the settings, naming the first bad one.
    pub fn validate(&self) -> Result<(), ShellError> {
        Coefficients::chung_hulbert(self.rho_inf)?;
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ShellError::InvalidInput(format!(
                    "{name} = {v} must be positive"
                )))
            }
        };
        positive("tolerance", self.tolerance)?;
        positive("dt_initial", self.dt_initial)?;
        positive("dt_max", self.dt_max)?;
        positive("dt_min", self.dt_min)?;
        Ok(())
    }
}

/// The state of motion at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Time (s).
    pub time: f64,
    /// Displacements, pressures and multipliers.
    pub state: State,
    /// Velocities of the free displacements.
    pub velocity: Vec<f64>,
    /// True accelerations of the free displacements.
    pub acceleration: Vec<f64>,
    /// Algorithmic accelerations `a`.
    pub algorithmic: Vec<f64>,
}

/// The system of one time step, solved by Newton.
struct TimeStep<'a, M> {
    problem: &'a Problem<M>,
    integrator: &'a Integrator<M>,
    prev: &'a Motion,
    h: f64,
    target: f64,
    /// `u_n + h v_n + h^2 (1/2 - beta) a_n`.
    predictor: Vec<f64>,
}

impl<M: Material> TimeStep<'_, M> {
    /// `(a_{n+1}, ud_{n+1}, v_{n+1})` for the free displacements `u`.
    fn kinematics(&self, u: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let c = &self.integrator.coefficients;
        let h = self.h;
        let p = self.prev;
        let a: Vec<f64> = u
            .iter()
            .zip(&self.predictor)
            .map(|(u, pr)| (u - pr) / (c.beta * h * h))
            .collect();
        let ud = a
            .iter()
            .zip(&p.algorithmic)
            .zip(&p.acceleration)
            .map(|((a1, a0), ud0)| {
                ((1.0 - c.alpha_m) * a1 + c.alpha_m * a0 - c.alpha_f * ud0) / (1.0 - c.alpha_f)
            })
            .collect();
        let v = a
            .iter()
            .zip(&p.algorithmic)
            .zip(&p.velocity)
            .map(|((a1, a0), v0)| v0 + h * ((1.0 - c.gamma) * a0 + c.gamma * a1))
            .collect();
        (a, ud, v)
    }
}

impl<M: Material> NonlinearSystem for TimeStep<'_, M> {
    fn evaluate(&self, state: &State, with_tangent: bool) -> Result<Evaluation, ShellError> {
        let it = self.integrator;
        let extra = it.mass.matrix.triplets.values.len()
            + it.stiffness_block
                .as_ref()
                .map_or(0, |k0| k0.triplets.values.len());
        let mut ev = self
            .problem
            .evaluate_reserving(state, self.target, with_tangent, extra)?;
        let u = self.problem.free_displacement_vector(state);
        let (_, ud, v) = self.kinematics(&u);
        let inertia = it.mass.apply(&ud);
        let damping = it.damping_force(&v);
        for (i, g) in ev.residual.iter_mut().take(u.len()).enumerate() {
            *g += inertia[i] + damping[i];
        }
        if let Some(k) = ev.tangent.as_mut() {
            let c = &it.coefficients;
            let h = self.h;
            let ca = (1.0 - c.alpha_m) / ((1.0 - c.alpha_f) * c.beta * h * h);
            let cv = c.gamma / (c.beta * h);
            let m = &it.mass.matrix.triplets;
            let fm = ca + cv * it.damping.mass;
            for ((&i, &j), &val) in m.rows.iter().zip(&m.cols).zip(&m.values) {
                k.push(i, j, fm * val);
            }
            if let Some(k0) = &it.stiffness_block {
                let t = &k0.triplets;
                for ((&i, &j), &val) in t.rows.iter().zip(&t.cols).zip(&t.values) {
                    k.push(i, j, cv * it.damping.stiffness * val);
                }
            }
        }
        Ok(ev)
    }
    fn update(&self, state: &State, dx: &[f64], alpha: f64) -> State {
        self.problem.update(state, dx, alpha)
    }
    fn residual_norm(&self, residual: &[f64]) -> f64 {
        self.problem.residual_norm(residual)
    }
    fn target(&self) -> f64 {
        self.target
    }
}

/// One accepted step.
#[derive(Debug, Clone)]
pub struct Step {
    /// The motion at the end of the step.
    pub motion: Motion,
    /// The static evaluation there (energy, volume, residual).
    pub evaluation: Evaluation,
    /// The step length taken (s).
    pub h: f64,
    /// The step proposed next (s).
    pub h_next: f64,
    /// Newton iterations of the accepted try and of the rejected ones.
    pub newton_iterations: usize,
    /// Tries rejected before this one (Newton failed, or the error was too large).
    pub rejected: usize,
    /// The error estimate of the accepted try (<= 1).
    pub error: f64,
}

/// A generalized-alpha integrator for one [`Problem`] (which may hold
/// many shells): mass, damping, coefficients and the reused linear solver.
pub struct Integrator<M> {
    /// Settings.
    pub params: DynamicsParams,
    /// The method's coefficients (from `params.rho_inf`).
    pub coefficients: Coefficients,
    /// Mass matrix.
    pub mass: MassMatrix,
    /// Damping.
    pub damping: Damping,
    stiffness_block: Option<SparseRows>,
    linear: LinearSystemSolver,
    length_scale: f64,
    last_failure: Option<Box<NewtonFailure>>,
    _material: std::marker::PhantomData<M>,
}

impl<M: Material> Integrator<M> {
    /// Sets up the integration of `problem` with mass `mass` and damping
    /// `damping`; `k0`, the tangent at the start, is needed only when
    /// `damping.stiffness > 0`.
    pub fn new(
        problem: &Problem<M>,
        mass: MassMatrix,
        damping: Damping,
        k0: Option<&crate::assembly::Tangent>,
        params: DynamicsParams,
    ) -> Result<Self, ShellError> {
        params.validate()?;
        if !(damping.mass.is_finite() && damping.mass >= 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "mass-proportional damping alpha = {} 1/s must not be negative",
                damping.mass
            )));
        }
        if !(damping.stiffness.is_finite() && damping.stiffness >= 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "stiffness-proportional damping beta_K = {} s must not be negative",
                damping.stiffness
            )));
        }
        if mass.size() != problem.free_displacements() {
            return Err(ShellError::InvalidInput(format!(
                "mass matrix of {} dofs for a problem of {}",
                mass.size(),
                problem.free_displacements()
            )));
        }
        let stiffness_block = match (damping.stiffness > 0.0, k0) {
            (false, _) => None,
            (true, Some(k)) => Some(SparseRows::leading_block(k, mass.size())),
            (true, None) => {
                return Err(ShellError::InvalidInput(
                    "stiffness-proportional damping needs the initial tangent".into(),
                ))
            }
        };
        Ok(Self {
            coefficients: Coefficients::chung_hulbert(params.rho_inf)?,
            linear: LinearSystemSolver::new(params.newton.linear_solver),
            length_scale: problem.mesh.length_scale(),
            last_failure: None,
            params,
            mass,
            damping,
            stiffness_block,
            _material: std::marker::PhantomData,
        })
    }

    /// The motion at rest in `state` at `time` (control value `target`),
    /// with its consistent acceleration ([`Self::with_consistent_acceleration`]).
    pub fn at_rest(
        &self,
        problem: &Problem<M>,
        state: State,
        time: f64,
        target: f64,
    ) -> Result<Motion, ShellError> {
        let n = self.mass.size();
        let motion = Motion {
            time,
            state,
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            algorithmic: vec![0.0; n],
        };
        self.with_consistent_acceleration(problem, motion, target)
    }

    /// `motion` with the acceleration its forces give, and the algorithmic
    /// acceleration restarted at it: `M ud + C v + G_u = 0` with the
    /// constraints' linearisation holding (`[[M, B^T], [B, D]] [ud; dl] =
    /// [-(G_u + C v); 0]`, the tangent's constraint blocks `B`, `D`; the
    /// curvature term `dB/dt v` of the constraints is left out, exact at
    /// rest). Starting at rest, or restarting after a jump of the load
    /// (the edges of a pressure pulse), with `ud = 0` instead leaves an
    /// undamped oscillation of the accelerations at the step frequency
    /// under the trapezoidal rule, which the error control then chases
    /// down to ever shorter steps.
    pub fn with_consistent_acceleration(
        &self,
        problem: &Problem<M>,
        mut motion: Motion,
        target: f64,
    ) -> Result<Motion, ShellError> {
        let nu = self.mass.size();
        let ev = problem.evaluate(&motion.state, target, true)?;
        let k = ev.tangent.ok_or_else(|| {
            ShellError::InvalidInput("consistent acceleration: no tangent".into())
        })?;
        let mut a = crate::assembly::Tangent {
            size: k.size,
            rows: Vec::with_capacity(k.rows.len()),
            cols: Vec::with_capacity(k.rows.len()),
            values: Vec::with_capacity(k.rows.len()),
        };
        for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
            if !(i < nu && j < nu) {
                a.push(i, j, v);
            }
        }
        let m = &self.mass.matrix.triplets;
        for ((&i, &j), &v) in m.rows.iter().zip(&m.cols).zip(&m.values) {
            a.push(i, j, v);
        }
        let cv = self.damping_force(&motion.velocity);
        let mut rhs = vec![0.0; k.size];
        for i in 0..nu {
            rhs[i] = -(ev.residual[i] + cv[i]);
        }
        let mut linear = LinearSystemSolver::new(self.params.newton.linear_solver);
        let x = linear.solve(&a, &rhs)?;
        motion.acceleration = x[..nu].to_vec();
        motion.algorithmic = motion.acceleration.clone();
        Ok(motion)
    }

    /// `C v`.
    pub fn damping_force(&self, v: &[f64]) -> Vec<f64> {
        let mut f: Vec<f64> = if self.damping.mass > 0.0 {
            self.mass
                .apply(v)
                .iter()
                .map(|x| self.damping.mass * x)
                .collect()
        } else {
            vec![0.0; v.len()]
        };
        if let Some(k0) = &self.stiffness_block {
            for (fi, ki) in f.iter_mut().zip(k0.apply(v)) {
                *fi += self.damping.stiffness * ki;
            }
        }
        f
    }

    /// Kinetic energy `v^T M v / 2`.
    pub fn kinetic_energy(&self, motion: &Motion) -> f64 {
        0.5 * self.mass.inner(&motion.velocity, &motion.velocity)
    }

    /// Work dissipated by the damping over a step, `du^T C (v_0 + v_1)/2`
    /// (exact for the trapezoidal rule's discrete energy balance).
    pub fn dissipated<P: Material>(&self, problem: &Problem<P>, from: &Motion, to: &Motion) -> f64 {
        let u0 = problem.free_displacement_vector(&from.state);
        let u1 = problem.free_displacement_vector(&to.state);
        let vm: Vec<f64> = from
            .velocity
            .iter()
            .zip(&to.velocity)
            .map(|(a, b)| 0.5 * (a + b))
            .collect();
        let cv = self.damping_force(&vm);
        u1.iter()
            .zip(&u0)
            .zip(&cv)
            .map(|((a, b), c)| (a - b) * c)
            .sum()
    }

    /// One step of length `h` from `prev` with the control at `target`
    /// (its value at `prev.time + h`), no error control.
    pub fn step(
        &mut self,
        problem: &Problem<M>,
        prev: &Motion,
        h: f64,
        target: f64,
    ) -> Result<(Motion, Evaluation, NewtonInfo, f64), ShellError> {
        let c = self.coefficients;
        let u0 = problem.free_displacement_vector(&prev.state);
        let predictor: Vec<f64> = (0..u0.len())
            .map(|i| u0[i] + h * prev.velocity[i] + h * h * (0.5 - c.beta) * prev.algorithmic[i])
            .collect();
        // start Newton from a_{n+1} = a_n
        let mut dx = vec![0.0; problem.unknowns()];
        for i in 0..u0.len() {
            dx[i] = predictor[i] + h * h * c.beta * prev.algorithmic[i] - u0[i];
        }
        let start = problem.update(&prev.state, &dx, 1.0);
        let mut linear = std::mem::replace(
            &mut self.linear,
            LinearSystemSolver::new(self.params.newton.linear_solver),
        );
        let result = {
            let system = TimeStep {
                problem,
                integrator: self,
                prev,
                h,
                target,
                predictor,
            };
            solve_traced(&system, &start, &self.params.newton, &mut linear).map(|(s, ev, info)| {
                let u = problem.free_displacement_vector(&s);
                let (a, ud, v) = system.kinematics(&u);
                (s, ev, info, a, ud, v)
            })
        };
        self.linear = linear;
        let (state, mut ev, info, a, ud, v) = match result {
            Ok(r) => r,
            Err(failure) => {
                let error = failure.error.clone();
                self.last_failure = Some(failure);
                return Err(error);
            }
        };
        // the evaluation returned carries the inertia terms in its
        // residual; report the static one (energy and volume are static)
        ev.tangent = None;
        let error = (h * h * (c.beta - 1.0 / 6.0).abs())
            * ud.iter()
                .zip(&prev.acceleration)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
            / (self.params.tolerance * self.length_scale);
        Ok((
            Motion {
                time: prev.time + h,
                state,
                velocity: v,
                acceleration: ud,
                algorithmic: a,
            },
            ev,
            info,
            error,
        ))
    }

    /// The last failed Newton solve of a step (its iterate and residual,
    /// the inertia terms included): where a run that could not go on was
    /// out of balance.
    pub fn last_failure(&self) -> Option<&NewtonFailure> {
        self.last_failure.as_deref()
    }

    /// One accepted step from `prev`, of at most `h_try` and `h_limit`
    /// (the time left to the next breakpoint), with the control value
    /// `target(t)`: tries, rejects and shortens until the error estimate
    /// is at most one. Fails when the step falls below `dt_min`, with the
    /// last failure's message.
    pub fn advance(
        &mut self,
        problem: &Problem<M>,
        prev: &Motion,
        h_try: f64,
        h_limit: f64,
        target: &dyn Fn(f64) -> f64,
    ) -> Result<Step, ShellError> {
        let p = self.params;
        let mut h = h_try.min(p.dt_max).min(h_limit);
        let mut rejected = 0;
        let mut iterations = 0;
        let mut last_failure: Option<ShellError> = None;
        loop {
            if h.is_nan() || h < p.dt_min {
                return Err(ShellError::NoConvergence {
                    step: rejected,
                    target: prev.time,
                    reason: format!(
                        "time step fell below {:e} s at t = {:.6e} s after {rejected} rejected \
                         tries (last failure: {})",
                        p.dt_min,
                        prev.time,
                        last_failure.map_or("error estimate too large".into(), |e| e.to_string())
                    ),
                });
            }
            match self.step(problem, prev, h, target(prev.time + h)) {
                Ok((motion, evaluation, info, error)) => {
                    iterations += info.iterations;
                    let factor = if error > 0.0 {
                        (0.9 * error.powf(-1.0 / 3.0)).clamp(0.2, 2.0)
                    } else {
                        2.0
                    };
                    if error <= 1.0 {
                        return Ok(Step {
                            motion,
                            evaluation,
                            h,
                            h_next: (h * factor).min(p.dt_max),
                            newton_iterations: iterations,
                            rejected,
                            error,
                        });
                    }
                    rejected += 1;
                    h *= factor.min(0.9);
                }
                Err(e) => {
                    last_failure = Some(e);
                    iterations += p.newton.max_iterations;
                    rejected += 1;
                    h *= 0.25;
                }
            }
        }
    }
}
