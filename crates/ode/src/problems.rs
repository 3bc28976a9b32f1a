//! Reference problems with known solutions or published reference values, shared by tests and
//! benchmarks, and a checker that runs one and returns its scaled error.
//!
//! The error of a run is measured as `max_i |y_i - ref_i| / (atol_i + rtol |ref_i|)`, so that
//! a value of order 1 means "accurate to the requested tolerance".
#![allow(clippy::excessive_precision)]

use crate::{Dop853, NoEvents, NoObserver, OdeError, OdeSystem, Options, Stats};

/// A problem with a known value `y(t_end)`.
pub trait ReferenceProblem: OdeSystem {
    /// Short name.
    fn name(&self) -> &'static str;
    /// Initial time.
    fn t0(&self) -> f64;
    /// Initial state.
    fn y0(&self) -> Vec<f64>;
    /// Final time.
    fn t_end(&self) -> f64;
    /// Exact or published reference value of `y(t_end)`.
    fn reference(&self) -> Vec<f64>;
}

/// Result of [`check`].
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// `max_i |y_i - ref_i| / (atol_i + rtol |ref_i|)`.
    pub error: f64,
    /// Computed `y(t_end)`.
    pub y: Vec<f64>,
    /// Work done.
    pub stats: Stats,
}

/// `max_i |y_i - ref_i| / (atol_i + rtol |ref_i|)` with the tolerances of `options`.
pub fn normalised_error(y: &[f64], reference: &[f64], options: &Options) -> f64 {
    y.iter()
        .zip(reference)
        .enumerate()
        .map(|(i, (y, r))| (y - r).abs() / (options.atol_of(i) + options.rtol * r.abs()))
        .fold(0.0, f64::max)
}

/// Integrates `problem` from `t0` to `t_end` with `options` and compares with its reference.
pub fn check<P: ReferenceProblem>(
    problem: &mut P,
    options: Options,
) -> Result<CheckReport, OdeError> {
    let mut y = problem.y0();
    let (t0, t1) = (problem.t0(), problem.t_end());
    let mut solver = Dop853::new(y.len(), options)?;
    let outcome = solver.integrate(problem, t0, &mut y, t1, &mut NoEvents, &mut NoObserver)?;
    let error = normalised_error(&y, &problem.reference(), solver.options());
    Ok(CheckReport {
        error,
        y,
        stats: outcome.stats,
    })
}

/// The Arenstorf orbit (restricted three-body problem), Hairer–Nørsett–Wanner I, eq. (0.1),
/// p. 129: a periodic orbit with `y(T) = y(0)`.
///
/// State `(x, y, x', y')`; the RHS counts its calls.
#[derive(Debug, Clone, Default)]
pub struct Arenstorf {
    /// Number of RHS calls so far.
    pub calls: usize,
}

impl Arenstorf {
    /// Mass ratio `mu`.
    pub const MU: f64 = 0.012277471;
    /// Initial state.
    pub const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
    /// Period of the orbit.
    pub const PERIOD: f64 = 17.0652165601579625588917206249;
}

impl OdeSystem for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        self.calls += 1;
        let mu = Self::MU;
        let mup = 1.0 - mu;
        let r1 = (y[0] + mu) * (y[0] + mu) + y[1] * y[1];
        let r2 = (y[0] - mup) * (y[0] - mup) + y[1] * y[1];
        let d1 = r1 * r1.sqrt();
        let d2 = r2 * r2.sqrt();
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
        dy[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
    }
}

impl ReferenceProblem for Arenstorf {
    fn name(&self) -> &'static str {
        "arenstorf"
    }
    fn t0(&self) -> f64 {
        0.0
    }
    fn y0(&self) -> Vec<f64> {
        Self::Y0.to_vec()
    }
    fn t_end(&self) -> f64 {
        Self::PERIOD
    }
    fn reference(&self) -> Vec<f64> {
        Self::Y0.to_vec()
    }
}

/// Van der Pol's equation `y1' = y2`, `y2' = ((1 - y1²) y2 - y1) / eps` (Hairer's scaling, as
/// in his driver `dr_dop853.f`).
#[derive(Debug, Clone)]
pub struct VanDerPol {
    /// Stiffness parameter.
    pub eps: f64,
}

impl VanDerPol {
    /// Output of Hairer's driver `dr_dop853.f` (eps = 1e-3, y0 = (2, 0), t in [0, 2],
    /// rtol = atol = 1e-9, initial step 1e-6, dense output at every step), as printed by the
    /// Fortran code (log `fortran_dop853_van_der_pol.txt` of the `russell` project):
    /// `y(2) = (1.763234540172087, -0.8356886819301910)`, 1469 steps, 1348 accepted,
    /// 121 rejected, NFCN = 21553.
    pub const HAIRER_DRIVER_Y_END: [f64; 2] = [1.763234540172087E+00, -8.356886819301910E-01];
}

impl Default for VanDerPol {
    fn default() -> Self {
        Self { eps: 1e-3 }
    }
}

impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
    }
}

/// Harmonic oscillator `q' = p`, `p' = -ω² q` (a linear system `y' = A y`), exact solution
/// `q = q0 cos ωt + (p0/ω) sin ωt`. With `y0 = (0, 1)` and `ω = 1`, `q(t) = sin t`, whose zeros
/// `kπ` make it the event test problem.
#[derive(Debug, Clone)]
pub struct HarmonicOscillator {
    /// Angular frequency.
    pub omega: f64,
    /// Initial state `(q0, p0)`.
    pub y0: [f64; 2],
    /// Final time used by [`ReferenceProblem`].
    pub t_end: f64,
}

impl HarmonicOscillator {
    /// `q(t) = sin t` on `[0, t_end]`.
    pub fn sine(t_end: f64) -> Self {
        Self {
            omega: 1.0,
            y0: [0.0, 1.0],
            t_end,
        }
    }

    /// Exact solution at `t` (from `t0 = 0`).
    pub fn exact(&self, t: f64) -> [f64; 2] {
        let w = self.omega;
        let (s, c) = (w * t).sin_cos();
        let [q0, p0] = self.y0;
        [q0 * c + p0 / w * s, -q0 * w * s + p0 * c]
    }
}

impl OdeSystem for HarmonicOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -self.omega * self.omega * y[0];
    }
}

impl ReferenceProblem for HarmonicOscillator {
    fn name(&self) -> &'static str {
        "harmonic"
    }
    fn t0(&self) -> f64 {
        0.0
    }
    fn y0(&self) -> Vec<f64> {
        self.y0.to_vec()
    }
    fn t_end(&self) -> f64 {
        self.t_end
    }
    fn reference(&self) -> Vec<f64> {
        self.exact(self.t_end).to_vec()
    }
}

/// Ballistic drop `x' = v`, `v' = -g` from height `x0` at rest: ground contact (`x = 0`,
/// falling) at `t = sqrt(2 x0 / g)`. The solution is a quadratic, so DOP853 is exact up to
/// rounding.
#[derive(Debug, Clone)]
pub struct Ballistic {
    /// Gravitational acceleration.
    pub g: f64,
    /// Initial height.
    pub x0: f64,
}

impl Ballistic {
    /// Time of ground contact.
    pub fn impact_time(&self) -> f64 {
        (2.0 * self.x0 / self.g).sqrt()
    }

    /// Exact state `(x, v)` at `t`.
    pub fn exact(&self, t: f64) -> [f64; 2] {
        [self.x0 - 0.5 * self.g * t * t, -self.g * t]
    }
}

impl OdeSystem for Ballistic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -self.g;
    }
}

/// The Pleiades problem (seven bodies in the plane, masses `m_i = i`), Hairer–Nørsett–Wanner I,
/// Sect. II.10, p. 245; problem PLEI of the Test Set for IVP Solvers (F. Mazzia and
/// C. Magherini, release 2.4, University of Bari,
/// <https://archimede.dm.uniba.it/~testset/report/plei.pdf>).
///
/// State `(x_1..x_7, y_1..y_7, x'_1..x'_7, y'_1..y'_7)` on `[0, 3]`.
#[derive(Debug, Clone, Default)]
pub struct Pleiades;

impl Pleiades {
    /// Initial state from the test set.
    pub const Y0: [f64; 28] = [
        3.0, 3.0, -1.0, -3.0, 2.0, -2.0, 2.0, // x
        3.0, -3.0, 2.0, 0.0, 0.0, -4.0, 4.0, // y
        0.0, 0.0, 0.0, 0.0, 0.0, 1.75, -1.5, // x'
        0.0, 0.0, 0.0, -1.25, 1.0, 0.0, 0.0, // y'
    ];

    /// Reference solution at `t = 3` published with the Bari test set (16 digits; the same
    /// digits appear in IVPTestSuite.jl's `plei.jl`).
    pub const REFERENCE: [f64; 28] = [
        0.3706139143970502,
        0.3237284092057233e1,
        -0.3222559032418324e1,
        0.6597091455775310,
        0.3425581707156584,
        0.1562172101400631e1,
        -0.7003092922212495,
        -0.3943437585517392e1,
        -0.3271380973972550e1,
        0.5225081843456543e1,
        -0.2590612434977470e1,
        0.1198213693392275e1,
        -0.2429682344935824,
        0.1091449240428980e1,
        0.3417003806314313e1,
        0.1354584501625501e1,
        -0.2590065597810775e1,
        0.2025053734714242e1,
        -0.1155815100160448e1,
        -0.8072988170223021,
        0.5952396354208710,
        -0.3741244961234010e1,
        0.3773459685750630,
        0.9386858869551073,
        0.3667922227200571,
        -0.3474046353808490,
        0.2344915448180937e1,
        -0.1947020434263292e1,
    ];
}

impl OdeSystem for Pleiades {
    fn dim(&self) -> usize {
        28
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let (pos, vel) = y.split_at(14);
        let (x, yy) = pos.split_at(7);
        dy[..14].copy_from_slice(vel);
        for i in 0..7 {
            let mut ax = 0.0;
            let mut ay = 0.0;
            for j in 0..7 {
                if j != i {
                    let dx = x[j] - x[i];
                    let dyy = yy[j] - yy[i];
                    let r2 = dx * dx + dyy * dyy;
                    let r3 = r2 * r2.sqrt();
                    let m = (j + 1) as f64;
                    ax += m * dx / r3;
                    ay += m * dyy / r3;
                }
            }
            dy[14 + i] = ax;
            dy[21 + i] = ay;
        }
    }
}

impl ReferenceProblem for Pleiades {
    fn name(&self) -> &'static str {
        "pleiades"
    }
    fn t0(&self) -> f64 {
        0.0
    }
    fn y0(&self) -> Vec<f64> {
        Self::Y0.to_vec()
    }
    fn t_end(&self) -> f64 {
        3.0
    }
    fn reference(&self) -> Vec<f64> {
        Self::REFERENCE.to_vec()
    }
}
