//! The nonlinear systems `G(x) = 0` that [`crate::solver::solve`] (one
//! Newton with line search) serves: a [`Problem`] under its control at a
//! prescribed value ([`Static`]), the implicit time step of the dynamics
//! ([`crate::dynamics`]), and any system built on them.

use crate::assembly::{Evaluation, Problem, State};
use crate::error::ShellError;
use crate::material::Material;

/// A nonlinear system on [`State`]s: residual, tangent, update and norm.
pub trait NonlinearSystem {
    /// Residual `G` (and tangent `dG/dx`, when asked) at `state`.
    fn evaluate(&self, state: &State, with_tangent: bool) -> Result<Evaluation, ShellError>;
    /// `state + alpha dx` (`dx` in the unknown ordering).
    fn update(&self, state: &State, dx: &[f64], alpha: f64) -> State;
    /// The normalised residual norm Newton's tolerance applies to.
    fn residual_norm(&self, residual: &[f64]) -> f64;
    /// The diagonal metric of the displacement unknowns for
    /// Levenberg-Marquardt steps ([`crate::solver::NewtonParams::levenberg_marquardt`]);
    /// `None`: the system offers none.
    fn metric(&self) -> Option<Vec<f64>> {
        None
    }
    /// The prescribed value, for messages (a volume, a displacement, a
    /// pressure or a time).
    fn target(&self) -> f64;
}

/// A [`Problem`] in equilibrium under its control at the prescribed value
/// `target`: `G = dL/dx` of [`Problem::evaluate`].
#[derive(Debug, Clone, Copy)]
pub struct Static<'a, M> {
    /// The problem.
    pub problem: &'a Problem<M>,
    /// The prescribed value of its control.
    pub target: f64,
}

impl<M: Material> NonlinearSystem for Static<'_, M> {
    fn evaluate(&self, state: &State, with_tangent: bool) -> Result<Evaluation, ShellError> {
        self.problem.evaluate(state, self.target, with_tangent)
    }
    fn update(&self, state: &State, dx: &[f64], alpha: f64) -> State {
        self.problem.update(state, dx, alpha)
    }
    fn residual_norm(&self, residual: &[f64]) -> f64 {
        self.problem.residual_norm(residual)
    }
    fn metric(&self) -> Option<Vec<f64>> {
        Some(self.problem.lumped_metric())
    }
    fn target(&self) -> f64 {
        self.target
    }
}
