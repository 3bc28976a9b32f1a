//! Typed parameters of an array simulation, one struct per concern, SI units.

use landscape::Landscape;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Atmospheric pressure, Pa.
pub const P_ATM: f64 = 101_325.0;

/// How tube pressures act on a shell (spec section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// `F_j = A (dp_{j-1} - dp_j)`, `A = pi R^2`: the published model.
    /// Not derivable from a potential unless `dV'(u) = A`.
    #[default]
    Paper,
    /// `F_j = dV'(u_j) (dp_{j-1} - dp_j)`: work-conjugate, conserves energy.
    Work,
}

/// The mass each shell carries (issue 20).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MassModel {
    /// The constant `m` at the pole (the published model).
    #[default]
    Constant,
    /// The path-consistent `M(u)` of the landscape table (`M_kg`):
    /// `(M u')' - M' u'^2 / 2 + beta u' + U'(u) = F`.
    Path,
}

impl MassModel {
    /// Name in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Constant => "constant",
            Self::Path => "path",
        }
    }
}

/// Far end of the array.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outlet {
    /// kept at atmospheric pressure (dp = 0)
    #[default]
    Vented,
    /// closed: the end tube obeys Boyle's law
    Sealed,
}

/// Which end the wave is launched from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// from the left (shell 1): shells start at `u_a` and switch to `u_b`
    #[default]
    Forward,
    /// from the right (shell N): shells start at `u_b` and switch to `u_a`
    Backward,
}

/// What drives the array.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Excitation {
    /// Prescribed displacement of the first (forward) or last (backward)
    /// shell: `u(t) = u_a + H [1 +- tanh(f (t - t0))]`.
    Tanh {
        /// steepness f, 1/s
        f: f64,
        /// centre time t0, s
        t0: f64,
    },
    /// Rectangular gauge-pressure pulse in the inlet tube.
    Pressure {
        /// amplitude, Pa
        dp: f64,
        /// start, s
        start: f64,
        /// duration, s
        duration: f64,
    },
    /// No drive (initial conditions only; both ends behave as the outlet).
    None,
}

/// One shell of the array.
#[derive(Debug, Clone)]
pub struct Shell {
    /// its landscape
    pub landscape: Arc<Landscape>,
    /// mass, kg
    pub mass: f64,
    /// viscous damping beta, kg/s
    pub damping: f64,
}

/// Geometry and gas of the array.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tubes {
    /// inner radius R of the tube, m
    pub radius: f64,
    /// length L_t of each tube segment, m
    pub length: f64,
    /// atmospheric pressure, Pa
    pub p_atm: f64,
    /// shell-to-shell pitch used to convert shells/s into m/s, m
    /// (default: L_t)
    pub pitch: f64,
}

impl Tubes {
    /// Cross-section A = pi R^2.
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }
    /// Volume of one segment V0 = A L_t.
    pub fn volume(&self) -> f64 {
        self.area() * self.length
    }
}

/// Integration settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solver {
    /// end time, s
    pub t_end: f64,
    /// relative tolerance
    pub rtol: f64,
    /// absolute tolerance (m and m/s alike)
    pub atol: f64,
    /// spacing of the uniform output grid, s (None: no time series)
    pub dt_out: Option<f64>,
    /// track the energy budget at every step
    pub energy: bool,
    /// times at which the full state (u, v of every shell) and its energy
    /// are recorded ([`crate::result::Snapshot`]), s
    pub snapshots: Vec<f64>,
    /// step limit
    pub max_steps: usize,
}

impl Default for Solver {
    fn default() -> Self {
        Solver {
            t_end: 1.0,
            rtol: 1e-9,
            atol: 1e-12,
            dt_out: None,
            energy: true,
            snapshots: Vec::new(),
            max_steps: 50_000_000,
        }
    }
}

/// Optional initial state (tests, studies): displacements and velocities of
/// every shell; the prescribed shell's entries are ignored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InitialState {
    /// u_j(0), m
    pub u: Vec<f64>,
    /// u_j'(0), m/s
    pub v: Vec<f64>,
}

/// Everything that defines one array simulation.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// the shells, j = 1..N in order
    pub shells: Vec<Shell>,
    /// tubes and gas
    pub tubes: Tubes,
    /// coupling law
    pub coupling: Coupling,
    /// far end
    pub outlet: Outlet,
    /// launch end
    pub direction: Direction,
    /// drive
    pub excitation: Excitation,
    /// integration
    pub solver: Solver,
    /// state at t = 0 if not the rest state
    pub initial: Option<InitialState>,
    /// how a double shell's table is read by shells that start in its
    /// second stable state
    pub orientation: Orientation,
    /// constant or path-consistent mass
    pub mass_model: MassModel,
    /// The kinematically driven shell's second degree of freedom: its
    /// swept volume `X(s, p)` at pole travel `s` under the pressure `p` of
    /// the tube it compresses ([`landscape::DriveTable`], sampled from FE).
    /// `None`: the driven shell sweeps its landscape's `dV(u)` (the 1-DOF
    /// shell). Only with the tanh drive.
    pub drive_table: Option<Arc<landscape::DriveTable>>,
}

/// How a landscape whose two minima are equal but whose barrier is off
/// the midpoint (a double shell's minimum energy path through one of its
/// two mirror-image saddles, [`Landscape::needs_orientation`]) is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Orientation {
    /// From the state each shell starts in (the default): the table
    /// describes the transition away from its first stable state, so the
    /// shells of a backward wave, which start in the second one, read it
    /// mirrored ([`Landscape::mirrored`]). A backward wave is then the
    /// exact mirror image of the forward one.
    #[default]
    InitialState,
    /// As tabulated, whatever state the shells start in.
    AsTabulated,
}

impl Scenario {
    /// The scenario with every shell's landscape oriented
    /// ([`Orientation`]): mirrored for shells that start in the second
    /// stable state of a landscape that needs it. Unchanged otherwise.
    pub fn oriented(&self) -> Result<Scenario, landscape::LandscapeError> {
        let mut out = self.clone();
        if self.orientation == Orientation::AsTabulated || self.direction == Direction::Forward {
            return Ok(out);
        }
        // one mirror per distinct landscape
        let mut done: Vec<(*const Landscape, Arc<Landscape>)> = Vec::new();
        for shell in &mut out.shells {
            if !shell.landscape.needs_orientation() {
                continue;
            }
            let key = Arc::as_ptr(&shell.landscape);
            let mirrored = match done.iter().find(|(k, _)| *k == key) {
                Some((_, m)) => m.clone(),
                None => {
                    let m = Arc::new(shell.landscape.mirrored()?);
                    done.push((key, m.clone()));
                    m
                }
            };
            shell.landscape = mirrored;
        }
        Ok(out)
    }
}
