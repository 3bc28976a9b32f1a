//! The lowest free vibration about an equilibrium: the smallest `omega^2`
//! of `K x = omega^2 M x` on the constraint manifold (the mixed element's
//! pressures and every multiplier of the tangent are constraints without
//! mass), by inverse iteration with the saddle-point tangent:
//! `[[K_uu, B^T], [B, D]] y = [M x_u; 0]`, `omega^2 = (x M y)/(y M y)`.

use super::mass::MassMatrix;
use crate::assembly::{Problem, State};
use crate::error::ShellError;
use crate::material::Material;
use crate::solver::LinearSystemSolver;

/// A vibration mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// `omega^2` (1/s^2; negative at an unstable equilibrium).
    pub omega_squared: f64,
    /// The mode in the unknown ordering, `x_u^T M x_u = 1`.
    pub shape: Vec<f64>,
    /// Inverse iterations taken.
    pub iterations: usize,
}

impl Mode {
    /// Angular frequency (rad/s; NaN when unstable).
    pub fn omega(&self) -> f64 {
        self.omega_squared.sqrt()
    }
}

/// The mode of smallest `|omega^2|` of `problem` at `state` (its control at
/// `target`), converged to a relative change of `omega^2` below 1e-12 or
/// after 200 iterations.
pub fn lowest_mode<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
    mass: &MassMatrix,
) -> Result<Mode, ShellError> {
    let ev = problem.evaluate(state, target, true)?;
    let k = ev
        .tangent
        .ok_or_else(|| ShellError::InvalidInput("lowest mode: no tangent".into()))?;
    let n = problem.unknowns();
    let nu = mass.size();
    let mut linear = LinearSystemSolver::new(Default::default());
    let mut x: Vec<f64> = (0..nu)
        .map(|i| 1.0 + 0.1 * ((i as f64) * 0.7).sin())
        .collect();
    let norm = mass.inner(&x, &x).sqrt();
    x.iter_mut().for_each(|v| *v /= norm);
    let mut omega2 = f64::NAN;
    let mut full = vec![0.0; n];
    for it in 1..=200 {
        let mut rhs = vec![0.0; n];
        rhs[..nu].copy_from_slice(&mass.apply(&x));
        let y = linear.solve(&k, &rhs)?;
        let yu = &y[..nu];
        let (xmy, ymy) = (mass.inner(&x, yu), mass.inner(yu, yu));
        let next = xmy / ymy;
        let s = ymy.sqrt();
        x = yu.iter().map(|v| v / s).collect();
        full = y.iter().map(|v| v / s).collect();
        if (next - omega2).abs() <= 1e-12 * next.abs() {
            return Ok(Mode {
                omega_squared: next,
                shape: full,
                iterations: it,
            });
        }
        omega2 = next;
    }
    Ok(Mode {
        omega_squared: omega2,
        shape: full,
        iterations: 200,
    })
}
