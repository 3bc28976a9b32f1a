//! The right-hand side `y' = f(t, y)` of an ODE system.

/// A system of first-order ODEs `y' = f(t, y)` of fixed dimension.
///
/// `rhs` takes `&mut self` so that systems may keep scratch buffers or count calls.
pub trait OdeSystem {
    /// Number of components of `y`.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dydt` (both slices have length [`dim`](OdeSystem::dim)).
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    fn dim(&self) -> usize {
        (**self).dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        (**self).rhs(t, y, dydt);
    }
}

/// Wraps a closure `FnMut(t, y, dydt)` as an [`OdeSystem`].
///
/// ```
/// use ode::{FnSystem, OdeSystem};
/// let mut decay = FnSystem::new(1, |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0]);
/// let mut dy = [0.0];
/// decay.rhs(0.0, &[2.0], &mut dy);
/// assert_eq!(dy[0], -2.0);
/// ```
#[derive(Debug, Clone)]
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// A system of dimension `dim` whose right-hand side is `f(t, y, dydt)`.
    pub fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        (self.f)(t, y, dydt);
    }
}
