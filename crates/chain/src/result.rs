//! Result records of an array simulation (serialisable; plots read these).

use crate::params::{Coupling, Direction, Excitation};
use serde::Serialize;

/// Energy budget at one instant (see [`crate::model`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EnergyRecord {
    /// time, s
    pub t: f64,
    /// kinetic energy of the integrated shells, J
    pub kinetic_j: f64,
    /// shell energy above the initial state, J
    pub shell_j: f64,
    /// gas energy of enclosed tubes, J
    pub gas_j: f64,
    /// kinetic + shell + gas, J
    pub total_j: f64,
    /// dissipated so far, J
    pub dissipated_j: f64,
    /// work done by the drive so far, J
    pub drive_work_j: f64,
    /// work of the paper coupling beyond the potential, J
    pub nonconservative_j: f64,
    /// `total - total(0) + dissipated - drive - nonconservative`, J
    pub balance_j: f64,
}

/// Energy at the end and the worst balance error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergySummary {
    /// whether the budget was tracked
    pub tracked: bool,
    /// total work of the drive, J
    #[serde(rename = "input_J")]
    pub input_j: f64,
    /// total dissipation, J
    #[serde(rename = "dissipated_J")]
    pub dissipated_j: f64,
    /// work of the paper coupling beyond the potential, J
    #[serde(rename = "nonconservative_J")]
    pub nonconservative_j: f64,
    /// system energy at the end minus at the start, J
    #[serde(rename = "final_J")]
    pub final_j: f64,
    /// kinetic part at the end, J
    #[serde(rename = "kinetic_J")]
    pub kinetic_j: f64,
    /// shell part at the end, J
    #[serde(rename = "shell_J")]
    pub shell_j: f64,
    /// gas part at the end, J
    #[serde(rename = "gas_J")]
    pub gas_j: f64,
    /// max |balance| / max(|input|, max energy): should be at tolerance level
    pub balance_error: f64,
}

/// Work counts and time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// right-hand-side calls
    pub rhs_evaluations: usize,
    /// accepted steps
    pub accepted_steps: usize,
    /// rejected steps
    pub rejected_steps: usize,
    /// steps in which dense output was built
    pub dense_evaluations: usize,
    /// wall time of the integration, s
    pub wall_s: f64,
}

/// The full state at one instant, with its energy split the way the
/// continuum model counts it (spec section 5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    /// time, s
    pub t: f64,
    /// u of every shell, m
    pub u: Vec<f64>,
    /// u' of every shell, m/s
    pub v: Vec<f64>,
    /// kinetic energy of the integrated shells, J
    pub kinetic_j: f64,
    /// shell energy above the initial state, J
    pub shell_j: f64,
    /// gas energy of the enclosed tubes, J
    pub gas_j: f64,
    /// interaction energy: the potential of the coupling force, J — the gas
    /// energy for the work coupling, `A/dV'(u^0)` times it for the paper
    /// coupling (exact when dV is linear in u)
    pub interaction_j: f64,
    /// per shell: `m v^2/2 + U(u) - U(u^0)` (0 for the prescribed shell), J
    pub shell_energy_j: Vec<f64>,
    /// per tube 0..=N: interaction energy (0 unless enclosed), J
    pub tube_interaction_j: Vec<f64>,
}

impl Snapshot {
    /// kinetic + shell + interaction: the pulse energy `E_in` once the wave
    /// has left the driven end.
    pub fn pulse_energy(&self) -> f64 {
        self.kinetic_j + self.shell_j + self.interaction_j
    }

    /// Energy in the shells `lo..=hi` and the tubes between and around them
    /// (tubes `lo..=hi+1`): the energy a localised pulse carries, without
    /// the radiation it left behind or sent ahead.
    pub fn energy_between(&self, lo: usize, hi: usize) -> f64 {
        let n = self.shell_energy_j.len();
        if n == 0 {
            return 0.0;
        }
        let hi = hi.min(n - 1);
        let lo = lo.min(hi);
        let shells: f64 = self.shell_energy_j[lo..=hi].iter().sum();
        let tubes: f64 = self.tube_interaction_j[lo..=(hi + 1).min(n)].iter().sum();
        shells + tubes
    }
}

/// Pole displacements on a uniform time grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeSeries {
    /// times, s
    pub t: Vec<f64>,
    /// `u[shell][k]`, m
    pub u: Vec<Vec<f64>>,
}

/// Everything a simulation reports.
#[derive(Debug, Clone, Serialize)]
pub struct ChainResult {
    /// number of shells
    pub n: usize,
    /// launch end
    pub direction: Direction,
    /// coupling
    pub coupling: Coupling,
    /// constant or path-consistent mass
    pub mass_model: crate::params::MassModel,
    /// the driven shell's drive table (its label), if any
    pub drive_table: Option<String>,
    /// drive
    pub excitation: Excitation,
    /// landscapes used (labels)
    pub landscapes: Vec<String>,
    /// per shell: index into `landscapes`
    pub landscape_of_shell: Vec<usize>,
    /// whether any landscape is an analytic stand-in
    pub stand_in: bool,
    /// H of each shell, m
    pub half_travel_m: Vec<f64>,
    /// first crossing of the midpoint, per shell (None: never)
    pub arrival_times_s: Vec<Option<f64>>,
    /// shells reached in order from the launch end
    pub arrived_in_order: usize,
    /// shells that ended in the other basin
    pub switched: usize,
    /// per shell: ended in the other basin
    pub switched_flags: Vec<bool>,
    /// if the wave died: number of shells it reached in order
    pub stopped_after: Option<usize>,
    /// `1/|t_{j+1} - t_j|` for j = 1..N-1, shells/s
    pub velocity_shells_per_s: Vec<Option<f64>>,
    /// the same times the pitch, m/s
    pub velocity_m_per_s: Vec<Option<f64>>,
    /// u_j(t_end), m
    pub final_u_m: Vec<f64>,
    /// u_j'(t_end), m/s
    pub final_v_m_per_s: Vec<f64>,
    /// energy budget
    pub energy: EnergySummary,
    /// budget over time (thinned to at most 20 000 records)
    pub energy_history: Vec<EnergyRecord>,
    /// time series on the output grid, if requested
    pub series: Option<TimeSeries>,
    /// states at the requested snapshot times
    pub snapshots: Vec<Snapshot>,
    /// largest excursion outside a landscape table, m
    pub max_outside_table_m: f64,
    /// largest excursion of the driven shell's tube pressure beyond its
    /// drive table's pressure range (Pa; 0: inside, or no drive table)
    pub max_outside_drive_pa: f64,
    /// work counts
    pub stats: Stats,
    /// end time
    pub t_end_s: f64,
    /// things the user should know
    pub warnings: Vec<String>,
}
