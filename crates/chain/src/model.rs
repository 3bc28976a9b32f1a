//! The array's equations of motion (spec section 4) as an ODE system.
//!
//! For every integrated shell `s` (mass `m`, damping `beta`):
//! `m u_s'' + beta u_s' + U_s'(u_s) = F_s`, `F_s = c_s (dp_s - dp_{s+1})`,
//! or with the path-consistent mass `M(u)` of the table
//! ([`MassModel::Path`]) `M u'' + M' u'^2 / 2 + beta u' + U' = F`, the
//! Lagrangian equation of `T = M(u) u'^2 / 2` (kinetic energy `T` then),
//! with `c_s = A` (paper coupling) or `c_s = dV_s'(u_s)` (work coupling),
//! and tube pressures from [`crate::gas`]. The state is
//! `y = [u of the free shells, v of the free shells, D, W, N]` where the
//! last three are quadratures (excluded from error control):
//! * `D' = sum beta v^2` — dissipated energy,
//! * `W'` — power of the drive: `dp_in dV'(u) v` through the driven tube,
//!   or `dp dV'(u_p) u_p'` of the prescribed shell on its enclosed neighbour
//!   (with a drive table, `dp dX/dt` of its swept volume `X(s, p)`, solved
//!   implicitly with the tube's pressure at every evaluation),
//! * `N' = sum v_s (c_s - dV_s'(u_s)) (dp_s - dp_{s+1})` — work of the paper
//!   coupling beyond the potential (0 for the work coupling).
//!
//! Then `E + D - W - N` is constant, with `E` = kinetic + shell + gas energy
//! of the integrated system ([`Model::energy`]).

use crate::gas;
use crate::layout::{Layout, TubeKind};
use crate::params::{Coupling, Direction, Excitation, MassModel, Scenario};
use landscape::{DriveTable, ForceVolume, Landscape, Law};
use std::sync::Arc;

/// Number of quadrature components appended to the state.
pub const N_QUAD: usize = 3;

/// Immutable description of the array, shared by right-hand side and
/// observers.
#[derive(Debug, Clone)]
pub struct Model {
    /// shells and tubes
    pub layout: Layout,
    /// per shell
    pub landscapes: Vec<Arc<Landscape>>,
    /// per shell, kg
    pub mass: Vec<f64>,
    /// per shell, kg/s
    pub damping: Vec<f64>,
    /// per shell, 1/kg
    pub inv_mass: Vec<f64>,
    /// the distinct laws (by instance) and the shells that use each: the
    /// right-hand side runs one monomorphic loop per group, so one special
    /// shell (a tunable one) does not send the whole array down a
    /// per-shell dispatch
    pub groups: Vec<LawGroup>,
    /// per shell: initial displacement u^0
    pub u0: Vec<f64>,
    /// per shell: dV(u^0)
    pub dv0: Vec<f64>,
    /// per shell: U(u^0)
    pub energy0: Vec<f64>,
    /// tube area
    pub area: f64,
    /// tube volume V0
    pub v0: f64,
    /// p_atm
    pub p_atm: f64,
    /// coupling
    pub coupling: Coupling,
    /// launch end
    pub direction: Direction,
    /// drive
    pub excitation: Excitation,
    /// constant or path-consistent mass
    pub mass_model: MassModel,
    /// the driven shell's `X(s, p)` ([`Scenario::drive_table`])
    pub drive_table: Option<Arc<DriveTable>>,
}

/// Shells sharing one landscape instance.
#[derive(Debug, Clone)]
pub struct LawGroup {
    /// the landscape
    pub landscape: Arc<Landscape>,
    /// its shells, as ascending runs of consecutive indices (one run for a
    /// homogeneous array: the loops stay over contiguous slices)
    pub shells: Vec<std::ops::Range<usize>>,
}

/// The shells grouped by landscape instance ([`Arc::ptr_eq`]), in order of
/// first appearance.
fn law_groups(landscapes: &[Arc<Landscape>]) -> Vec<LawGroup> {
    let mut groups: Vec<LawGroup> = Vec::new();
    for (s, l) in landscapes.iter().enumerate() {
        match groups.iter_mut().find(|g| Arc::ptr_eq(&g.landscape, l)) {
            Some(g) => match g.shells.last_mut() {
                Some(run) if run.end == s => run.end += 1,
                _ => g.shells.push(s..s + 1),
            },
            None => groups.push(LawGroup {
                landscape: l.clone(),
                shells: std::iter::once(s..s + 1).collect(),
            }),
        }
    }
    groups
}

/// Scratch buffers for one evaluation of the forces.
#[derive(Debug, Clone)]
pub struct Scratch {
    /// displacement of every shell
    pub u: Vec<f64>,
    /// velocity of every shell (prescribed: analytic)
    pub v: Vec<f64>,
    /// U'(u_s)
    pub force: Vec<f64>,
    /// dV(u_s) - dV(u^0_s)
    pub dv: Vec<f64>,
    /// dV'(u_s)
    pub dv_slope: Vec<f64>,
    /// gauge pressure of tubes 0..=N
    pub dp: Vec<f64>,
    /// volume of tubes 0..=N (enclosed ones)
    pub volume: Vec<f64>,
    /// M(u_s) (path mass; the constant mass otherwise)
    pub mass: Vec<f64>,
    /// M'(u_s) (path mass; 0 otherwise)
    pub mass_slope: Vec<f64>,
    /// d(dV_p)/dt of the prescribed shell (its power on the tube it
    /// compresses is that tube's pressure times this)
    pub prescribed_rate: f64,
    /// with a drive table: the driven shell's swept volume X at the last
    /// evaluation (the next solve's start) and the pressure it saw
    pub drive_x: f64,
    /// the compressed tube's pressure at the last drive-table solve, Pa
    pub drive_p: f64,
}

impl Scratch {
    /// Buffers for `n` shells.
    pub fn new(n: usize) -> Self {
        Scratch {
            u: vec![0.0; n],
            v: vec![0.0; n],
            force: vec![0.0; n],
            dv: vec![0.0; n],
            dv_slope: vec![0.0; n],
            dp: vec![0.0; n + 1],
            volume: vec![0.0; n + 1],
            mass: vec![0.0; n],
            mass_slope: vec![0.0; n],
            prescribed_rate: 0.0,
            drive_x: 0.0,
            drive_p: 0.0,
        }
    }
}

/// Energy of the integrated system at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct EnergyParts {
    /// sum m v^2 / 2 over the integrated shells, J
    pub kinetic: f64,
    /// sum U(u) - U(u^0) over the integrated shells, J
    pub shell: f64,
    /// gas energy of the enclosed tubes, J
    pub gas: f64,
}

impl EnergyParts {
    /// kinetic + shell + gas
    pub fn total(&self) -> f64 {
        self.kinetic + self.shell + self.gas
    }
}

impl Model {
    /// Build from a validated scenario.
    pub fn new(sc: &Scenario) -> Self {
        let n = sc.shells.len();
        let layout = Layout::new(n, sc.direction, &sc.excitation, sc.outlet);
        let landscapes: Vec<Arc<Landscape>> =
            sc.shells.iter().map(|s| s.landscape.clone()).collect();
        let u0: Vec<f64> = landscapes
            .iter()
            .map(|l| match sc.direction {
                Direction::Forward => l.stable_states().0,
                Direction::Backward => l.stable_states().1,
            })
            .collect();
        let dv0 = landscapes
            .iter()
            .zip(&u0)
            .map(|(l, &u)| l.swept_volume(u))
            .collect();
        let energy0 = landscapes
            .iter()
            .zip(&u0)
            .map(|(l, &u)| l.energy(u))
            .collect();
        Model {
            layout,
            groups: law_groups(&landscapes),
            inv_mass: sc.shells.iter().map(|s| 1.0 / s.mass).collect(),
            mass: sc.shells.iter().map(|s| s.mass).collect(),
            damping: sc.shells.iter().map(|s| s.damping).collect(),
            landscapes,
            u0,
            dv0,
            energy0,
            area: sc.tubes.area(),
            v0: sc.tubes.volume(),
            p_atm: sc.tubes.p_atm,
            coupling: sc.coupling,
            direction: sc.direction,
            excitation: sc.excitation,
            mass_model: sc.mass_model,
            drive_table: sc.drive_table.clone(),
        }
    }

    /// Number of shells.
    pub fn n(&self) -> usize {
        self.layout.n
    }

    /// Dimension of the ODE state (including quadratures).
    pub fn dim(&self) -> usize {
        2 * self.layout.n_free() + N_QUAD
    }

    /// Displacement and velocity of the prescribed shell at `t`.
    #[inline]
    pub fn prescribed_motion(&self, s: usize, t: f64) -> (f64, f64) {
        match self.excitation {
            Excitation::Tanh { f, t0 } => {
                let l = &self.landscapes[s];
                let (ua, _) = l.stable_states();
                // the landscape's travel (a drive table's pole travel is
                // mapped onto it, [`Model::drive_travel`])
                let h = l.half_travel();
                let th = (f * (t - t0)).tanh();
                let dth = f * (1.0 - th * th);
                match self.direction {
                    Direction::Forward => (ua + h * (1.0 + th), h * dth),
                    Direction::Backward => (ua + h * (1.0 - th), -h * dth),
                }
            }
            _ => (self.u0[s], 0.0),
        }
    }

    /// With a drive table: the driven shell's pole travel `s` (the table's
    /// coordinate) and its rate at the prescribed shell's `(u, v)`; the
    /// landscape's travel `u_b - u_a` maps linearly onto the table's.
    #[inline]
    pub fn drive_travel(&self, table: &DriveTable, p: usize, u: f64, v: f64) -> (f64, f64) {
        let (ua, ub) = self.landscapes[p].stable_states();
        let scale = table.travel() / (ub - ua);
        match self.direction {
            Direction::Forward => ((u - ua) * scale, v * scale),
            Direction::Backward => ((ub - u) * scale, -v * scale),
        }
    }

    /// The driven shell's swept volume with a drive table (after the
    /// shells' part of [`Model::evaluate`], before the tube pressures):
    /// `X = X(s, p(V))` with `V = c - X` the volume of the tube it
    /// compresses, solved by Newton from the last evaluation's `X`. Sets
    /// `dv[p]` and [`Scratch::prescribed_rate`].
    #[inline]
    fn solve_drive(&self, table: &DriveTable, p: usize, sc: &mut Scratch) {
        let n = self.layout.n;
        let (s, s_dot) = self.drive_travel(table, p, sc.u[p], sc.v[p]);
        // the compressed tube, the rest of its volume and that rest's rate
        let (tube, rest, rest_rate) = match self.direction {
            Direction::Forward => {
                let (d, r) = if p + 1 < n {
                    (sc.dv[p + 1], sc.dv_slope[p + 1] * sc.v[p + 1])
                } else {
                    (0.0, 0.0)
                };
                (p + 1, self.v0 + d, r)
            }
            Direction::Backward => {
                let (d, r) = if p >= 1 {
                    (sc.dv[p - 1], sc.dv_slope[p - 1] * sc.v[p - 1])
                } else {
                    (0.0, 0.0)
                };
                (p, self.v0 - d, -r)
            }
        };
        let enclosed = self.layout.tubes[tube] == TubeKind::Enclosed;
        let (p_atm, v0) = (self.p_atm, self.v0);
        let mut x = sc.drive_x;
        let mut dp = 0.0;
        let mut slope = 0.0;
        let mut vol = table.swept(s, 0.0);
        for _ in 0..50 {
            let v = rest - x;
            if enclosed && v > 0.0 {
                dp = gas::gauge_pressure(p_atm, v0, v);
                slope = -p_atm * v0 / (v * v);
            } else {
                dp = 0.0;
                slope = 0.0;
            }
            vol = table.swept(s, dp);
            // F(x) = x - X(s, p(rest - x)), F' = 1 + X_p p'(V)
            let step = (x - vol.swept) / (1.0 + vol.d_pressure * slope);
            x -= step;
            if step.abs() <= 1e-15 * (1e-6 + x.abs()) {
                break;
            }
        }
        sc.drive_x = x;
        sc.drive_p = dp;
        // dX/dt = (X_s s' + X_p p' rest') / (1 + X_p p')
        let x_dot = (vol.d_travel * s_dot + vol.d_pressure * slope * rest_rate)
            / (1.0 + vol.d_pressure * slope);
        match self.direction {
            Direction::Forward => {
                sc.dv[p] = x;
                sc.prescribed_rate = x_dot;
            }
            Direction::Backward => {
                sc.dv[p] = -x;
                sc.prescribed_rate = -x_dot;
            }
        }
    }

    /// Fill `sc` (all shells' u, v, U', dV, dV' and all tube pressures) from
    /// the state `y` at time `t`, with inlet pressure `dp_in`. Returns the
    /// index of a collapsed tube, if any.
    #[inline]
    pub fn evaluate(&self, t: f64, y: &[f64], dp_in: f64, sc: &mut Scratch) -> Option<usize> {
        self.load_state(t, y, sc);
        let path_mass = self.mass_model == MassModel::Path;
        for g in &self.groups {
            for run in &g.shells {
                let run = run.clone();
                match g.landscape.law() {
                    Law::Quartic(q) => self.fill(run.clone(), sc, |u| ForceVolume {
                        force: q.force(u),
                        dv: q.a * u,
                        dv_slope: q.a,
                    }),
                    Law::Table(tab) if path_mass && tab.has_mass() => {
                        // one table look-up for force, volume and mass
                        for s in run {
                            let [f, v, v1, m, dm] = tab.force_volume_mass(sc.u[s]);
                            sc.force[s] = f;
                            sc.dv[s] = v - self.dv0[s];
                            sc.dv_slope[s] = v1;
                            sc.mass[s] = m;
                            sc.mass_slope[s] = dm;
                        }
                        continue;
                    }
                    Law::Table(tab) => self.fill(run.clone(), sc, |u| {
                        let (force, dv, dv_slope) = tab.force_and_volume(u);
                        ForceVolume {
                            force,
                            dv,
                            dv_slope,
                        }
                    }),
                    _ => self.fill(run.clone(), sc, |u| g.landscape.force_volume(u)),
                }
                if path_mass {
                    for s in run {
                        let (m, dm) = g
                            .landscape
                            .path_mass(sc.u[s])
                            .unwrap_or((self.mass[s], 0.0));
                        sc.mass[s] = m;
                        sc.mass_slope[s] = dm;
                    }
                }
            }
        }
        if let Some(p) = self.layout.prescribed {
            match &self.drive_table {
                Some(table) => self.solve_drive(table, p, sc),
                None => sc.prescribed_rate = sc.dv_slope[p] * sc.v[p],
            }
        }
        self.tube_pressures(dp_in, sc)
    }

    /// The shells' part of [`Model::evaluate`] for the consecutive shells
    /// `run` of one law `law(u)` (monomorphised, over contiguous slices: no
    /// per-shell dispatch or bounds checks).
    #[inline(always)]
    fn fill<F: Fn(f64) -> ForceVolume>(
        &self,
        run: std::ops::Range<usize>,
        sc: &mut Scratch,
        law: F,
    ) {
        let u = &sc.u[run.clone()];
        let dv0 = &self.dv0[run.clone()];
        let force = &mut sc.force[run.clone()];
        let dv = &mut sc.dv[run.clone()];
        let slope = &mut sc.dv_slope[run];
        for ((((f, d), sl), &uu), &d0) in force
            .iter_mut()
            .zip(dv.iter_mut())
            .zip(slope.iter_mut())
            .zip(u)
            .zip(dv0)
        {
            let fv = law(uu);
            *f = fv.force;
            *d = fv.dv - d0;
            *sl = fv.dv_slope;
        }
    }

    /// The free shells' `u, v` from `y` and the prescribed shell's motion.
    #[inline(always)]
    fn load_state(&self, t: f64, y: &[f64], sc: &mut Scratch) {
        let nf = self.layout.n_free();
        let first = self.layout.first_free;
        sc.u[first..first + nf].copy_from_slice(&y[..nf]);
        sc.v[first..first + nf].copy_from_slice(&y[nf..2 * nf]);
        if let Some(p) = self.layout.prescribed {
            let (u, v) = self.prescribed_motion(p, t);
            sc.u[p] = u;
            sc.v[p] = v;
        }
    }

    /// Tube volumes and gauge pressures from the shells' swept volumes
    /// (after the shells' part of [`Model::evaluate`]); the index of a
    /// collapsed tube, if any.
    #[inline(always)]
    fn tube_pressures(&self, dp_in: f64, sc: &mut Scratch) -> Option<usize> {
        let n = self.layout.n;
        let (p_atm, v0) = (self.p_atm, self.v0);
        let mut collapsed = None;
        // interior tubes are always enclosed
        for tube in 1..n {
            let v = v0 + sc.dv[tube] - sc.dv[tube - 1];
            sc.volume[tube] = v;
            if v <= 0.0 {
                collapsed = Some(tube);
            }
            sc.dp[tube] = gas::gauge_pressure(p_atm, v0, v);
        }
        for tube in [0, n] {
            sc.dp[tube] = match self.layout.tubes[tube] {
                TubeKind::Enclosed => {
                    let right = if tube < n { sc.dv[tube] } else { 0.0 };
                    let left = if tube >= 1 { sc.dv[tube - 1] } else { 0.0 };
                    let v = v0 + right - left;
                    sc.volume[tube] = v;
                    if v <= 0.0 {
                        collapsed = Some(tube);
                    }
                    gas::gauge_pressure(p_atm, v0, v)
                }
                TubeKind::Vented | TubeKind::Unused => 0.0,
                TubeKind::Driven => dp_in,
            };
        }
        collapsed
    }

    /// Force factor `c_s` of the coupling.
    #[inline]
    pub fn coupling_factor(&self, sc: &Scratch, s: usize) -> f64 {
        match self.coupling {
            Coupling::Paper => self.area,
            Coupling::Work => sc.dv_slope[s],
        }
    }

    /// Kinetic energy of shell `s` (after [`Model::evaluate`]):
    /// `m v^2 / 2`, or `M(u) v^2 / 2` with the path mass.
    #[inline]
    pub fn kinetic(&self, sc: &Scratch, s: usize) -> f64 {
        let m = match self.mass_model {
            MassModel::Constant => self.mass[s],
            MassModel::Path => sc.mass[s],
        };
        0.5 * m * sc.v[s] * sc.v[s]
    }

    /// Energy of the integrated system (after [`Model::evaluate`]).
    pub fn energy(&self, sc: &Scratch) -> EnergyParts {
        let mut e = EnergyParts::default();
        for &s in &self.layout.free {
            e.kinetic += self.kinetic(sc, s);
            e.shell += self.landscapes[s].energy(sc.u[s]) - self.energy0[s];
        }
        for (tube, kind) in self.layout.tubes.iter().enumerate() {
            if *kind == TubeKind::Enclosed {
                e.gas += gas::energy(self.p_atm, self.v0, sc.volume[tube]);
            }
        }
        e
    }

    /// Power delivered by the drive (after [`Model::evaluate`]).
    #[inline]
    pub fn drive_power(&self, sc: &Scratch) -> f64 {
        let n = self.layout.n;
        match (self.excitation, self.layout.prescribed) {
            (Excitation::Tanh { .. }, Some(p)) => {
                // the prescribed shell compresses its enclosed neighbour tube
                match self.direction {
                    // tube p+1 = V0 + dV(u_{p+1}) - dV(u_p): dE/dt = dp dV' u_p'
                    Direction::Forward
                        if p < n && self.layout.tubes[p + 1] == TubeKind::Enclosed =>
                    {
                        sc.dp[p + 1] * sc.prescribed_rate
                    }
                    // tube p = V0 + dV(u_p) - dV(u_{p-1}): dE/dt = -dp dV' u_p'
                    Direction::Backward if self.layout.tubes[p] == TubeKind::Enclosed => {
                        -sc.dp[p] * sc.prescribed_rate
                    }
                    _ => 0.0,
                }
            }
            (Excitation::Pressure { .. }, _) => match self.direction {
                Direction::Forward => sc.dp[0] * sc.dv_slope[0] * sc.v[0],
                Direction::Backward => -sc.dp[n] * sc.dv_slope[n - 1] * sc.v[n - 1],
            },
            _ => 0.0,
        }
    }
}

/// The right-hand side: [`Model`] plus scratch space and the current inlet
/// pressure (constant within an integration segment).
#[derive(Debug, Clone)]
pub struct ChainSystem {
    /// the model
    pub model: Arc<Model>,
    /// scratch
    pub scratch: Scratch,
    /// inlet gauge pressure in this segment, Pa
    pub dp_in: f64,
    /// first collapse seen: (tube, t)
    pub collapsed: Option<(usize, f64)>,
    /// whether to fill the energy quadratures
    pub quadratures: bool,
}

impl ChainSystem {
    /// System for a model.
    pub fn new(model: Arc<Model>) -> Self {
        let n = model.n();
        ChainSystem {
            model,
            scratch: Scratch::new(n),
            dp_in: 0.0,
            collapsed: None,
            quadratures: true,
        }
    }
}

impl ode::OdeSystem for ChainSystem {
    fn dim(&self) -> usize {
        self.model.dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let m = &*self.model;
        let sc = &mut self.scratch;
        if let Some(tube) = m.evaluate(t, y, self.dp_in, sc) {
            if self.collapsed.is_none() {
                self.collapsed = Some((tube, t));
            }
            dydt.iter_mut().for_each(|d| *d = f64::NAN);
            return;
        }
        let nf = m.layout.n_free();
        let first = m.layout.first_free;
        let (du, rest) = dydt.split_at_mut(nf);
        let (dv, quad) = rest.split_at_mut(nf);
        du.copy_from_slice(&y[nf..2 * nf]);
        let mut diss = 0.0;
        let mut nc = 0.0;
        let v = &sc.v[first..first + nf];
        let force = &sc.force[first..first + nf];
        let slope = &sc.dv_slope[first..first + nf];
        let left = &sc.dp[first..first + nf];
        let right = &sc.dp[first + 1..first + nf + 1];
        let damping = &m.damping[first..first + nf];
        let inv_mass = &m.inv_mass[first..first + nf];
        match (m.coupling, m.mass_model) {
            (Coupling::Paper, MassModel::Constant) => {
                let a = m.area;
                for k in 0..nf {
                    let dpd = left[k] - right[k];
                    dv[k] = (a * dpd - damping[k] * v[k] - force[k]) * inv_mass[k];
                    diss += damping[k] * v[k] * v[k];
                    nc += v[k] * (a - slope[k]) * dpd;
                }
            }
            (Coupling::Work, MassModel::Constant) => {
                for k in 0..nf {
                    let dpd = left[k] - right[k];
                    dv[k] = (slope[k] * dpd - damping[k] * v[k] - force[k]) * inv_mass[k];
                    diss += damping[k] * v[k] * v[k];
                }
            }
            // M u'' = F - beta u' - U' - M' u'^2 / 2
            (Coupling::Paper, MassModel::Path) => {
                let a = m.area;
                let mass = &sc.mass[first..first + nf];
                let mass_slope = &sc.mass_slope[first..first + nf];
                for k in 0..nf {
                    let dpd = left[k] - right[k];
                    let vk = v[k];
                    dv[k] = (a * dpd - (damping[k] + 0.5 * mass_slope[k] * vk) * vk - force[k])
                        / mass[k];
                    diss += damping[k] * vk * vk;
                    nc += vk * (a - slope[k]) * dpd;
                }
            }
            (Coupling::Work, MassModel::Path) => {
                let mass = &sc.mass[first..first + nf];
                let mass_slope = &sc.mass_slope[first..first + nf];
                for k in 0..nf {
                    let dpd = left[k] - right[k];
                    let vk = v[k];
                    dv[k] =
                        (slope[k] * dpd - (damping[k] + 0.5 * mass_slope[k] * vk) * vk - force[k])
                            / mass[k];
                    diss += damping[k] * vk * vk;
                }
            }
        }
        if self.quadratures {
            quad[0] = diss;
            quad[1] = m.drive_power(sc);
            quad[2] = nc;
        } else {
            quad.iter_mut().for_each(|q| *q = 0.0);
        }
    }
}
