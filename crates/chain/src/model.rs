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
    /// no integrated shell is damped (the ledger's `D' = sum beta v^2` is
    /// then 0, and the right-hand side does not sum it)
    pub undamped: bool,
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
    /// the ledger's per-shell terms `beta v^2` (of the integrated shells)
    pub ledger_d: Vec<f64>,
    /// the ledger's per-shell terms `v (A - dV') (dp_left - dp_right)`
    pub ledger_w: Vec<f64>,
    /// per integrated shell: its kinetic energy ([`Model::energy`])
    pub kinetic_terms: Vec<f64>,
    /// per integrated shell: `U(u) - U(u^0)` ([`Model::energy`])
    pub shell_terms: Vec<f64>,
    /// d(dV_p)/dt of the prescribed shell (its power on the tube it
    /// compresses is that tube's pressure times this)
    pub prescribed_rate: f64,
    /// with a drive table: the driven shell's swept volume X at the last
    /// evaluation (the next solve's start)
    pub drive_x: f64,
    /// the largest excursion of the compressed tube's pressure beyond the
    /// drive table's pressure range over the evaluations (Pa; 0: inside),
    /// where the table was extrapolated linearly
    pub drive_outside_pa: f64,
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
            ledger_d: vec![0.0; n],
            ledger_w: vec![0.0; n],
            kinetic_terms: vec![0.0; n],
            shell_terms: vec![0.0; n],
            prescribed_rate: 0.0,
            drive_x: 0.0,
            drive_outside_pa: 0.0,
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
        let undamped = layout.free.iter().all(|&s| sc.shells[s].damping == 0.0);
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
            undamped,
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
        let (p_lo, p_hi) = table.pressure_range();
        sc.drive_outside_pa = sc.drive_outside_pa.max((p_lo - dp).max(dp - p_hi));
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
        self.evaluate_impl::<true, true>(t, y, dp_in, sc)
    }

    /// [`Model::evaluate`] for the right-hand side: the integrated shells'
    /// `u`, `v` are read from `y` and copied into the scratch only where
    /// something after the force loop reads them there (the path mass, a
    /// drive table, a pressure drive's power); the forces, volumes and
    /// pressures are the same bit for bit.
    #[inline]
    pub fn evaluate_rhs(&self, t: f64, y: &[f64], dp_in: f64, sc: &mut Scratch) -> Option<usize> {
        let needs_state = self.mass_model == MassModel::Path
            || self.drive_table.is_some()
            || matches!(self.excitation, Excitation::Pressure { .. });
        if needs_state {
            self.evaluate_impl::<true, true>(t, y, dp_in, sc)
        } else {
            self.evaluate_impl::<true, false>(t, y, dp_in, sc)
        }
    }

    /// What [`Model::energy`] needs of [`Model::evaluate`]: every shell's
    /// `u`, `v`, `dV` (and path mass) and the tube volumes, the same values
    /// bit for bit, without the quartic's force or the tube pressures (their
    /// divisions are most of an evaluation); the force and pressure
    /// buffers are left stale.
    #[inline]
    pub fn evaluate_energy_state(&self, t: f64, y: &[f64], sc: &mut Scratch) {
        let _ = self.evaluate_impl::<false, true>(t, y, 0.0, sc);
    }

    #[inline(always)]
    fn evaluate_impl<const FORCES: bool, const STATE: bool>(
        &self,
        t: f64,
        y: &[f64],
        dp_in: f64,
        sc: &mut Scratch,
    ) -> Option<usize> {
        self.load_prescribed(t, sc);
        let path_mass = self.mass_model == MassModel::Path;
        for g in &self.groups {
            for run in &g.shells {
                let run = run.clone();
                // the run's integrated shells (their u, v come from y, copied
                // within the loops that use them) and its prescribed shell
                let free = self.free_part(&run);
                let prescribed = self.layout.prescribed.filter(|p| run.contains(p));
                match g.landscape.law() {
                    Law::Quartic(q) => {
                        let law = |u: f64| ForceVolume {
                            force: if FORCES { q.force(u) } else { 0.0 },
                            dv: q.a * u,
                            dv_slope: q.a,
                        };
                        self.fill::<STATE, _>(free, y, sc, law);
                        if let Some(p) = prescribed {
                            self.fill_one(p, sc, law);
                        }
                    }
                    Law::Table(tab) if path_mass && tab.has_mass() => {
                        // one table look-up for force, volume and mass
                        self.copy_state(free, y, sc);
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
                    Law::Table(tab) => {
                        let law = |u: f64| {
                            let (force, dv, dv_slope) = tab.force_and_volume(u);
                            ForceVolume {
                                force,
                                dv,
                                dv_slope,
                            }
                        };
                        self.fill::<STATE, _>(free, y, sc, law);
                        if let Some(p) = prescribed {
                            self.fill_one(p, sc, law);
                        }
                    }
                    _ => {
                        let law = |u: f64| g.landscape.force_volume(u);
                        self.fill::<STATE, _>(free, y, sc, law);
                        if let Some(p) = prescribed {
                            self.fill_one(p, sc, law);
                        }
                    }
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
        if FORCES {
            self.tube_pressures(dp_in, sc)
        } else {
            self.tube_volumes(sc);
            None
        }
    }

    /// The enclosed tubes' volumes alone (see [`Model::tube_pressures`]).
    #[inline(always)]
    fn tube_volumes(&self, sc: &mut Scratch) {
        let n = self.layout.n;
        let v0 = self.v0;
        if n >= 2 {
            let right = &sc.dv[1..n];
            let left = &sc.dv[..n - 1];
            let volume = &mut sc.volume[1..n];
            for ((vol, &r), &l) in volume.iter_mut().zip(right).zip(left) {
                *vol = v0 + r - l;
            }
        }
        for tube in [0, n] {
            if self.layout.tubes[tube] == TubeKind::Enclosed {
                let right = if tube < n { sc.dv[tube] } else { 0.0 };
                let left = if tube >= 1 { sc.dv[tube - 1] } else { 0.0 };
                sc.volume[tube] = v0 + right - left;
            }
        }
    }

    /// The integrated shells of `run` (a range within the contiguous
    /// `first_free..first_free + n_free()`).
    #[inline(always)]
    fn free_part(&self, run: &std::ops::Range<usize>) -> std::ops::Range<usize> {
        let first = self.layout.first_free;
        let end = first + self.layout.n_free();
        let a = run.start.max(first);
        let b = run.end.min(end).max(a);
        a..b
    }

    /// The shells' part of [`Model::evaluate`] for the consecutive
    /// integrated shells `run` of one law `law(u)`: `U'`, `dV`, `dV'` from
    /// the `u` in `y` and, with `STATE`, `u`, `v` from `y` into the scratch
    /// (monomorphised, over contiguous slices: no per-shell dispatch or
    /// bounds checks, the copies ride along in the same loop).
    #[inline(always)]
    fn fill<const STATE: bool, F: Fn(f64) -> ForceVolume>(
        &self,
        run: std::ops::Range<usize>,
        y: &[f64],
        sc: &mut Scratch,
        law: F,
    ) {
        let nf = self.layout.n_free();
        let first = self.layout.first_free;
        let (a, b) = (run.start - first, run.end - first);
        let yu = &y[a..b];
        let yv = &y[nf + a..nf + b];
        let dv0 = &self.dv0[run.clone()];
        let u = &mut sc.u[run.clone()];
        let v = &mut sc.v[run.clone()];
        let force = &mut sc.force[run.clone()];
        let dv = &mut sc.dv[run.clone()];
        let slope = &mut sc.dv_slope[run];
        let len = yu.len();
        let (yv, dv0, v, force, dv, slope) = (
            &yv[..len],
            &dv0[..len],
            &mut v[..len],
            &mut force[..len],
            &mut dv[..len],
            &mut slope[..len],
        );
        let u = &mut u[..len];
        for i in 0..len {
            let uu = yu[i];
            if STATE {
                u[i] = uu;
                v[i] = yv[i];
            }
            let fv = law(uu);
            force[i] = fv.force;
            dv[i] = fv.dv - dv0[i];
            slope[i] = fv.dv_slope;
        }
    }

    /// [`Model::fill`] for the prescribed shell `p` (its `u`, `v` already
    /// in the scratch).
    #[inline(always)]
    fn fill_one<F: Fn(f64) -> ForceVolume>(&self, p: usize, sc: &mut Scratch, law: F) {
        let fv = law(sc.u[p]);
        sc.force[p] = fv.force;
        sc.dv[p] = fv.dv - self.dv0[p];
        sc.dv_slope[p] = fv.dv_slope;
    }

    /// `u`, `v` of the integrated shells `run` from `y` into the scratch.
    #[inline(always)]
    fn copy_state(&self, run: std::ops::Range<usize>, y: &[f64], sc: &mut Scratch) {
        let nf = self.layout.n_free();
        let first = self.layout.first_free;
        let (a, b) = (run.start - first, run.end - first);
        sc.u[run.clone()].copy_from_slice(&y[a..b]);
        sc.v[run].copy_from_slice(&y[nf + a..nf + b]);
    }

    /// The prescribed shell's `u`, `v` at `t` into the scratch.
    #[inline(always)]
    fn load_prescribed(&self, t: f64, sc: &mut Scratch) {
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
        // interior tubes are always enclosed: one branch-free pass over
        // contiguous slices (it vectorises), counting collapsed tubes, and
        // only when there is one a second pass to name the last of them
        if n >= 2 {
            let right = &sc.dv[1..n];
            let left = &sc.dv[..n - 1];
            let volume = &mut sc.volume[1..n];
            let dp = &mut sc.dp[1..n];
            let mut n_collapsed = 0usize;
            for (((vol, p), &r), &l) in volume.iter_mut().zip(dp.iter_mut()).zip(right).zip(left) {
                let v = v0 + r - l;
                *vol = v;
                n_collapsed += usize::from(v <= 0.0);
                *p = gas::gauge_pressure(p_atm, v0, v);
            }
            if n_collapsed > 0 {
                collapsed = volume.iter().rposition(|&v| v <= 0.0).map(|k| k + 1);
            }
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

    /// Energy of the integrated system (after [`Model::evaluate`] or
    /// [`Model::evaluate_energy_state`]; the scratch's per-shell energy
    /// buffers are overwritten).
    ///
    /// The per-shell terms are computed law group by law group (one
    /// monomorphic loop each, which vectorises), then summed shell by shell
    /// in ascending order, as a single loop over the shells would.
    pub fn energy(&self, sc: &mut Scratch) -> EnergyParts {
        let mut e = EnergyParts::default();
        let nf = self.layout.n_free();
        let first = self.layout.first_free;
        // A shell at exactly its initial u adds U(u^0) - U(u^0) = +0 and a
        // tube at exactly V0 adds p_atm (V0 ln 1 + 0) = +0 (the wave's
        // precursor decays to below the rounding of V0 ahead of it): adding
        // +0 leaves a sum as it is (its terms are never -0), so those are
        // skipped, with their logarithms.
        for g in &self.groups {
            for run in &g.shells {
                let free = self.free_part(run);
                let u = &sc.u[free.clone()];
                let u0 = &self.u0[free.clone()];
                let e0 = &self.energy0[free.clone()];
                let out = &mut sc.shell_terms[free.start - first..free.end - first];
                let len = u.len();
                let (u0, e0, out) = (&u0[..len], &e0[..len], &mut out[..len]);
                match g.landscape.law() {
                    Law::Quartic(q) => {
                        for k in 0..len {
                            let x = u[k];
                            out[k] = if x != u0[k] { q.energy(x) - e0[k] } else { 0.0 };
                        }
                    }
                    _ => {
                        for k in 0..len {
                            let x = u[k];
                            out[k] = if x != u0[k] {
                                g.landscape.energy(x) - e0[k]
                            } else {
                                0.0
                            };
                        }
                    }
                }
            }
        }
        {
            let v = &sc.v[first..first + nf];
            let out = &mut sc.kinetic_terms[..nf];
            let mass = match self.mass_model {
                MassModel::Constant => &self.mass[first..first + nf],
                MassModel::Path => &sc.mass[first..first + nf],
            };
            for k in 0..nf {
                out[k] = 0.5 * mass[k] * v[k] * v[k];
            }
        }
        for (&kt, &st) in sc.kinetic_terms[..nf].iter().zip(&sc.shell_terms[..nf]) {
            e.kinetic += kt;
            e.shell += st;
        }
        for (tube, kind) in self.layout.tubes.iter().enumerate() {
            let v = sc.volume[tube];
            if *kind == TubeKind::Enclosed && v != self.v0 {
                e.gas += gas::energy(self.p_atm, self.v0, v);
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
        if let Some(tube) = m.evaluate_rhs(t, y, self.dp_in, sc) {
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
        // the integrated shells' velocities, straight from the state
        let v = &y[nf..2 * nf];
        let du = &mut du[..nf];
        let force = &sc.force[first..first + nf];
        let slope = &sc.dv_slope[first..first + nf];
        let left = &sc.dp[first..first + nf];
        let right = &sc.dp[first + 1..first + nf + 1];
        let damping = &m.damping[first..first + nf];
        let inv_mass = &m.inv_mass[first..first + nf];
        let mass = &sc.mass[first..first + nf];
        let mass_slope = &sc.mass_slope[first..first + nf];
        let dv = &mut dv[..nf];
        let rates = Rates {
            v,
            left,
            right,
            damping,
            slope,
        };
        let terms = (&mut sc.ledger_d[..nf], &mut sc.ledger_w[..nf]);
        let quad_on = self.quadratures;
        // u' = v, the accelerations and (with the ledger) its per-shell
        // terms: one element-wise loop over equal-length slices per variant
        // (it vectorises); the terms are summed after, in lanes
        let a = m.area;
        match (m.coupling, m.mass_model, quad_on) {
            (Coupling::Paper, MassModel::Constant, true) => {
                let law = |k: usize, dpd: f64, vk: f64| {
                    (a * dpd - damping[k] * vk - force[k]) * inv_mass[k]
                };
                if m.undamped {
                    rates.fill::<false, true>(du, dv, terms, a, law)
                } else {
                    rates.fill::<true, true>(du, dv, terms, a, law)
                }
            }
            (Coupling::Paper, MassModel::Constant, false) => {
                rates.fill::<false, false>(du, dv, terms, a, |k, dpd, vk| {
                    (a * dpd - damping[k] * vk - force[k]) * inv_mass[k]
                })
            }
            (Coupling::Work, MassModel::Constant, q) => {
                let law = |k: usize, dpd: f64, vk: f64| {
                    (slope[k] * dpd - damping[k] * vk - force[k]) * inv_mass[k]
                };
                if q {
                    rates.fill::<true, false>(du, dv, terms, a, law)
                } else {
                    rates.fill::<false, false>(du, dv, terms, a, law)
                }
            }
            // M u'' = F - beta u' - U' - M' u'^2 / 2
            (Coupling::Paper, MassModel::Path, q) => {
                let law = |k: usize, dpd: f64, vk: f64| {
                    (a * dpd - (damping[k] + 0.5 * mass_slope[k] * vk) * vk - force[k]) / mass[k]
                };
                if q {
                    rates.fill::<true, true>(du, dv, terms, a, law)
                } else {
                    rates.fill::<false, false>(du, dv, terms, a, law)
                }
            }
            (Coupling::Work, MassModel::Path, q) => {
                let law = |k: usize, dpd: f64, vk: f64| {
                    (slope[k] * dpd - (damping[k] + 0.5 * mass_slope[k] * vk) * vk - force[k])
                        / mass[k]
                };
                if q {
                    rates.fill::<true, false>(du, dv, terms, a, law)
                } else {
                    rates.fill::<false, false>(du, dv, terms, a, law)
                }
            }
        }
        if quad_on {
            // D' = sum beta v^2; N' = sum v (A - dV') dp (paper coupling;
            // 0 for the work coupling)
            // (undamped: every term is beta v^2 = +0 for finite v, and a
            // non-finite v makes v' non-finite as well, so the step is
            // rejected whatever D' is)
            quad[0] = if m.undamped
                && m.mass_model == MassModel::Constant
                && m.coupling == Coupling::Paper
            {
                0.0
            } else {
                lane_sum(&sc.ledger_d[..nf])
            };
            quad[1] = m.drive_power(sc);
            quad[2] = match m.coupling {
                Coupling::Paper => lane_sum(&sc.ledger_w[..nf]),
                Coupling::Work => 0.0,
            };
        } else {
            quad.iter_mut().for_each(|q| *q = 0.0);
        }
    }
}

/// The integrated shells' slices that enter `u'`, `v'` and the ledger.
struct Rates<'a> {
    v: &'a [f64],
    left: &'a [f64],
    right: &'a [f64],
    damping: &'a [f64],
    slope: &'a [f64],
}

impl Rates<'_> {
    /// `du = v`, `dv[k] = accel(k, dp_k - dp_{k+1}, v_k)` and the ledger's
    /// terms: with `DAMPED` `beta_k v_k^2` (into `terms.0`), with `NC`
    /// `v_k (c - dV'_k) (dp_k - dp_{k+1})` (into `terms.1`).
    #[inline(always)]
    fn fill<const DAMPED: bool, const NC: bool>(
        &self,
        du: &mut [f64],
        dv: &mut [f64],
        terms: (&mut [f64], &mut [f64]),
        c: f64,
        accel: impl Fn(usize, f64, f64) -> f64,
    ) {
        let n = self.v.len();
        let (v, left, right) = (self.v, &self.left[..n], &self.right[..n]);
        let (damping, slope) = (&self.damping[..n], &self.slope[..n]);
        let (du, dv) = (&mut du[..n], &mut dv[..n]);
        let (td, tw) = (&mut terms.0[..n], &mut terms.1[..n]);
        for k in 0..n {
            let vk = v[k];
            let dpd = left[k] - right[k];
            du[k] = vk;
            dv[k] = accel(k, dpd, vk);
            if DAMPED {
                td[k] = damping[k] * vk * vk;
            }
            if NC {
                tw[k] = vk * (c - slope[k]) * dpd;
            }
        }
    }
}

/// Lanes of the ledger's sums (independent partial sums: the additions
/// pipeline and vectorise instead of waiting on one another).
const LANES: usize = 8;

/// `sum x_k` in [`LANES`] fixed lanes (lane `l` takes the terms
/// `k = l mod LANES` of the whole chunks, the lanes are added pairwise, then
/// the remaining terms in order): the same value on every machine,
/// independent of the vector width the compiler picks.
#[inline(always)]
fn lane_sum(x: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    let chunks = x.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for (a, &t) in acc.iter_mut().zip(c) {
            *a += t;
        }
    }
    let mut s = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
    for &t in rest {
        s += t;
    }
    s
}
