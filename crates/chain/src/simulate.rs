//! Running a scenario: validation, integration in segments, observers.
//!
//! A rectangular pressure pulse makes the right-hand side jump at its edges,
//! so the integration restarts there (spec section 4). Arrival times are
//! events `u_s - (u_a + u_b)/2 = 0` in the wave's direction located on the
//! dense output; the first crossing of each shell is its arrival time, and a
//! prescribed shell arrives at exactly `t0`.

use crate::error::{invalid, ChainError};
use crate::model::{ChainSystem, EnergyParts, Model, Scratch, N_QUAD};
use crate::params::{Direction, Excitation, Scenario};
use crate::result::{ChainResult, EnergyRecord, EnergySummary, Snapshot, Stats, TimeSeries};
use ode::{Control, Dop853, EventFunctions, EventHit, Observer, Options, StepView};
use std::sync::Arc;
use std::time::Instant;

/// Largest number of energy records kept (older ones are thinned).
const MAX_ENERGY_RECORDS: usize = 20_000;

/// Fraction of the drive's input above which the paper coupling's
/// non-conservative work is warned about (issue 23).
pub const NONCONSERVATIVE_WARNING: f64 = 0.1;

fn check_positive(name: &str, v: f64) -> Result<(), ChainError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, v, "must be a finite number > 0"))
    }
}

/// Check a scenario before running it.
pub fn validate(sc: &Scenario) -> Result<(), ChainError> {
    let n = sc.shells.len();
    if n == 0 {
        return Err(invalid("n", 0, "the array needs at least one shell"));
    }
    if matches!(sc.excitation, Excitation::Tanh { .. }) && n < 2 {
        return Err(invalid(
            "n",
            n,
            "a prescribed-displacement drive needs at least 2 shells (the first is driven)",
        ));
    }
    if sc.drive_table.is_some() && !matches!(sc.excitation, Excitation::Tanh { .. }) {
        return Err(invalid(
            "drive_table",
            "given",
            "a drive table describes the shell of the tanh drive: it needs excite = tanh",
        ));
    }
    for (i, s) in sc.shells.iter().enumerate() {
        check_positive(&format!("m (shell {})", i + 1), s.mass)?;
        if !(s.damping.is_finite() && s.damping >= 0.0) {
            return Err(invalid(
                &format!("beta (shell {})", i + 1),
                s.damping,
                "must be a finite number >= 0",
            ));
        }
    }
    if sc.mass_model == crate::params::MassModel::Path {
        if let Some(i) = sc.shells.iter().position(|s| !s.landscape.has_path_mass()) {
            return Err(invalid(
                "mass_model",
                "path",
                &format!(
                    "shell {}'s landscape '{}' has no M_kg column (the path-consistent mass)",
                    i + 1,
                    sc.shells[i].landscape.label
                ),
            ));
        }
    }
    check_positive("r", sc.tubes.radius)?;
    check_positive("lt", sc.tubes.length)?;
    check_positive("p_atm", sc.tubes.p_atm)?;
    check_positive("pitch", sc.tubes.pitch)?;
    check_positive("t_end", sc.solver.t_end)?;
    check_positive("rtol", sc.solver.rtol)?;
    check_positive("atol", sc.solver.atol)?;
    if let Some(dt) = sc.solver.dt_out {
        check_positive("dt_out", dt)?;
        if sc.solver.t_end / dt > 1e7 {
            return Err(invalid("dt_out", dt, "more than 1e7 output points"));
        }
    }
    match sc.excitation {
        Excitation::Tanh { f, t0 } => {
            check_positive("f", f)?;
            if !t0.is_finite() {
                return Err(invalid("t0", t0, "must be finite"));
            }
        }
        Excitation::Pressure {
            dp,
            start,
            duration,
        } => {
            if !dp.is_finite() {
                return Err(invalid("dp", dp, "must be finite"));
            }
            if !(start.is_finite() && start >= 0.0) {
                return Err(invalid("pulse_start", start, "must be a finite time >= 0"));
            }
            check_positive("pulse", duration)?;
        }
        Excitation::None => {}
    }
    if let Some(init) = &sc.initial {
        if init.u.len() != n || init.v.len() != n {
            return Err(invalid(
                "initial",
                format!("{} u, {} v", init.u.len(), init.v.len()),
                "needs one displacement and one velocity per shell",
            ));
        }
        if init.u.iter().chain(&init.v).any(|x| !x.is_finite()) {
            return Err(invalid(
                "initial",
                "non-finite",
                "all values must be finite",
            ));
        }
    }
    Ok(())
}

/// Arrival events: `u_k - level_k` for each integrated shell.
struct Arrivals {
    level: Vec<f64>,
    direction: ode::Direction,
}

impl EventFunctions for Arrivals {
    fn count(&self) -> usize {
        self.level.len()
    }
    fn eval(&mut self, k: usize, _t: f64, y: &[f64]) -> f64 {
        y[k] - self.level[k]
    }
    fn direction(&self, _k: usize) -> ode::Direction {
        self.direction
    }
    fn terminal(&self, _k: usize) -> bool {
        false
    }
    fn component(&self, k: usize) -> Option<(usize, f64)> {
        // g_k = y[k] - level_k: lets the locator refine on one component
        Some((k, self.level[k]))
    }
}

/// Records energy, time series, arrivals and excursions.
struct Recorder<'a> {
    model: &'a Model,
    scratch: Scratch,
    dp_in: f64,
    track_energy: bool,
    e0: f64,
    records: Vec<EnergyRecord>,
    stride: usize,
    step_count: usize,
    max_abs_balance: f64,
    max_energy: f64,
    last: Option<EnergyRecord>,
    grid_times: Vec<f64>,
    next_grid: usize,
    series_t: Vec<f64>,
    series_u: Vec<Vec<f64>>,
    buf: Vec<f64>,
    arrivals: Vec<Option<f64>>,
    max_outside: f64,
    /// the driven shell's tube pressure beyond its drive table's range
    /// (Pa), from the right-hand side's evaluations
    max_outside_drive_pa: f64,
    nonfinite_event: bool,
    snapshot_times: Vec<f64>,
    next_snapshot: usize,
    snapshots: Vec<Snapshot>,
}

impl<'a> Recorder<'a> {
    fn record_state(&mut self, t: f64, y: &[f64]) -> EnergyRecord {
        self.model.evaluate_energy_state(t, y, &mut self.scratch);
        let parts: EnergyParts = self.model.energy(&mut self.scratch);
        let nq = y.len() - N_QUAD;
        let (d, w, nc) = (y[nq], y[nq + 1], y[nq + 2]);
        let total = parts.total();
        EnergyRecord {
            t,
            kinetic_j: parts.kinetic,
            shell_j: parts.shell,
            gas_j: parts.gas,
            total_j: total,
            dissipated_j: d,
            drive_work_j: w,
            nonconservative_j: nc,
            balance_j: total - self.e0 + d - w - nc,
        }
    }

    fn push_energy(&mut self, rec: EnergyRecord) {
        self.max_abs_balance = self.max_abs_balance.max(rec.balance_j.abs());
        self.max_energy = self.max_energy.max(rec.total_j.abs());
        if self.step_count.is_multiple_of(self.stride) {
            if self.records.len() >= MAX_ENERGY_RECORDS {
                let mut keep = false;
                self.records.retain(|_| {
                    keep = !keep;
                    keep
                });
                self.stride *= 2;
            }
            self.records.push(rec);
        }
        self.step_count += 1;
        self.last = Some(rec);
    }

    fn sample_grid(&mut self, t: f64, y: &[f64]) {
        for (k, &s) in self.model.layout.free.iter().enumerate() {
            self.series_u[s].push(y[k]);
        }
        if let Some(p) = self.model.layout.prescribed {
            self.series_u[p].push(self.model.prescribed_motion(p, t).0);
        }
        self.series_t.push(t);
    }

    fn take_snapshot(&mut self, t: f64, y: &[f64]) {
        let m = self.model;
        m.evaluate(t, y, self.dp_in, &mut self.scratch);
        let parts = m.energy(&mut self.scratch);
        let s0 = m.layout.first_free.min(m.n() - 1);
        let a_ref = m.landscapes[s0].swept_volume_slope(m.u0[s0]);
        let factor = match m.coupling {
            crate::params::Coupling::Work => 1.0,
            crate::params::Coupling::Paper => m.area / a_ref,
        };
        let sc = &self.scratch;
        let mut shell_energy = vec![0.0; m.n()];
        for &s in &m.layout.free {
            shell_energy[s] = m.kinetic(sc, s) + m.landscapes[s].energy(sc.u[s]) - m.energy0[s];
        }
        let tube_interaction = m
            .layout
            .tubes
            .iter()
            .enumerate()
            .map(|(t, kind)| match kind {
                crate::layout::TubeKind::Enclosed => {
                    factor * crate::gas::energy(m.p_atm, m.v0, sc.volume[t])
                }
                _ => 0.0,
            })
            .collect();
        self.snapshots.push(Snapshot {
            t,
            u: sc.u.clone(),
            v: sc.v.clone(),
            kinetic_j: parts.kinetic,
            shell_j: parts.shell,
            gas_j: parts.gas,
            interaction_j: factor * parts.gas,
            shell_energy_j: shell_energy,
            tube_interaction_j: tube_interaction,
        });
    }

    fn track_excursion(&mut self, y: &[f64]) {
        for (k, &s) in self.model.layout.free.iter().enumerate() {
            if let Some((lo, hi)) = self.model.landscapes[s].table_range() {
                let u = y[k];
                let out = (lo - u).max(u - hi);
                if out > self.max_outside {
                    self.max_outside = out;
                }
            }
        }
    }
}

impl Observer for Recorder<'_> {
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        let t = step.t();
        while self.next_grid < self.grid_times.len() && self.grid_times[self.next_grid] <= t {
            let tg = self.grid_times[self.next_grid];
            let mut buf = std::mem::take(&mut self.buf);
            step.dense().eval(tg, &mut buf);
            self.sample_grid(tg, &buf);
            self.buf = buf;
            self.next_grid += 1;
        }
        while self.next_snapshot < self.snapshot_times.len()
            && self.snapshot_times[self.next_snapshot] <= t
        {
            let ts = self.snapshot_times[self.next_snapshot];
            let mut buf = std::mem::take(&mut self.buf);
            step.dense().eval(ts, &mut buf);
            self.take_snapshot(ts, &buf);
            self.buf = buf;
            self.next_snapshot += 1;
        }
        let y = step.y();
        if self.track_energy {
            let rec = self.record_state(t, y);
            self.push_energy(rec);
        }
        self.track_excursion(y);
        Control::Continue
    }

    fn on_event_state(&mut self, hit: &EventHit, _state: &mut ode::EventState<'_>) -> Control {
        if !hit.t.is_finite() {
            self.nonfinite_event = true;
            return Control::Continue;
        }
        let s = self.model.layout.free[hit.index];
        if self.arrivals[s].is_none() {
            self.arrivals[s] = Some(hit.t);
        }
        Control::Continue
    }
}

/// Integration segments `(t_start, t_end, inlet pressure)`.
fn segments(sc: &Scenario) -> Vec<(f64, f64, f64)> {
    let t_end = sc.solver.t_end;
    match sc.excitation {
        Excitation::Pressure {
            dp,
            start,
            duration,
        } => {
            let edges = [0.0, start.min(t_end), (start + duration).min(t_end), t_end];
            let press = [0.0, dp, 0.0];
            (0..3)
                .filter(|&i| edges[i + 1] > edges[i])
                .map(|i| (edges[i], edges[i + 1], press[i]))
                .collect()
        }
        _ => vec![(0.0, t_end, 0.0)],
    }
}

/// Simulate one scenario.
pub fn simulate(sc: &Scenario) -> Result<ChainResult, ChainError> {
    validate(sc)?;
    let oriented = sc.oriented()?;
    let sc = &oriented;
    let model = Arc::new(Model::new(sc));
    let n = model.n();
    let nf = model.layout.n_free();
    let dim = model.dim();

    // initial state
    let mut y = vec![0.0; dim];
    for (k, &s) in model.layout.free.iter().enumerate() {
        match &sc.initial {
            Some(init) => {
                y[k] = init.u[s];
                y[nf + k] = init.v[s];
            }
            None => y[k] = model.u0[s],
        }
    }

    let options = Options {
        rtol: sc.solver.rtol,
        atol: sc.solver.atol,
        max_steps: sc.solver.max_steps,
        controlled_dim: Some(2 * nf),
        ..Options::default()
    };
    let mut solver = Dop853::new(dim, options)?;
    let mut system = ChainSystem::new(model.clone());
    system.quadratures = sc.solver.energy;
    let mut events = Arrivals {
        level: model
            .layout
            .free
            .iter()
            .map(|&s| model.landscapes[s].midpoint())
            .collect(),
        direction: match sc.direction {
            Direction::Forward => ode::Direction::Rising,
            Direction::Backward => ode::Direction::Falling,
        },
    };
    let grid_times: Vec<f64> = match sc.solver.dt_out {
        Some(dt) => {
            let m = (sc.solver.t_end / dt).floor() as usize;
            (0..=m).map(|i| i as f64 * dt).collect()
        }
        None => Vec::new(),
    };
    let mut rec = Recorder {
        model: &model,
        scratch: Scratch::new(n),
        dp_in: 0.0,
        track_energy: sc.solver.energy,
        e0: 0.0,
        records: Vec::new(),
        stride: 1,
        step_count: 0,
        max_abs_balance: 0.0,
        max_energy: 0.0,
        last: None,
        grid_times,
        next_grid: 0,
        series_t: Vec::new(),
        series_u: vec![Vec::new(); n],
        buf: vec![0.0; dim],
        arrivals: vec![None; n],
        max_outside: 0.0,
        max_outside_drive_pa: 0.0,
        nonfinite_event: false,
        snapshot_times: {
            let mut t: Vec<f64> = sc
                .solver
                .snapshots
                .iter()
                .copied()
                .filter(|t| t.is_finite() && *t >= 0.0 && *t <= sc.solver.t_end)
                .collect();
            t.sort_by(f64::total_cmp);
            t
        },
        next_snapshot: 0,
        snapshots: Vec::new(),
    };
    while rec.next_snapshot < rec.snapshot_times.len()
        && rec.snapshot_times[rec.next_snapshot] <= 0.0
    {
        rec.take_snapshot(0.0, &y);
        rec.next_snapshot += 1;
    }
    // the state at t = 0
    if rec.track_energy {
        let mut r0 = rec.record_state(0.0, &y);
        rec.e0 = r0.total_j;
        r0.balance_j = 0.0;
        rec.push_energy(r0);
    }
    if rec.next_grid < rec.grid_times.len() && rec.grid_times[0] <= 0.0 {
        rec.sample_grid(0.0, &y);
        rec.next_grid = 1;
    }
    if let (Some(p), Excitation::Tanh { t0, .. }) = (model.layout.prescribed, sc.excitation) {
        rec.arrivals[p] = Some(t0);
    }

    let started = Instant::now();
    for (t_a, t_b, dp_in) in segments(sc) {
        system.dp_in = dp_in;
        rec.dp_in = dp_in;
        system.collapsed = None;
        let res = solver.integrate(&mut system, t_a, &mut y, t_b, &mut events, &mut rec);
        if let Err(e) = res {
            // a trial step that collapsed a tube is rejected and retried
            // smaller; only a failure with a collapse seen is reported so
            return Err(match system.collapsed {
                Some((tube, t)) => ChainError::TubeCollapsed { tube, t },
                None => e.into(),
            });
        }
    }
    let wall_s = started.elapsed().as_secs_f64();
    let st = solver.stats();

    rec.max_outside_drive_pa = system.scratch.drive_outside_pa;
    Ok(finish(sc, &model, &y, rec, wall_s, st))
}

fn finish(
    sc: &Scenario,
    model: &Model,
    y: &[f64],
    mut rec: Recorder<'_>,
    wall_s: f64,
    st: ode::Stats,
) -> ChainResult {
    let n = model.n();
    let nf = model.layout.n_free();
    let mut final_u = vec![0.0; n];
    let mut final_v = vec![0.0; n];
    for (k, &s) in model.layout.free.iter().enumerate() {
        final_u[s] = y[k];
        final_v[s] = y[nf + k];
    }
    if let Some(p) = model.layout.prescribed {
        let (u, v) = model.prescribed_motion(p, sc.solver.t_end);
        final_u[p] = u;
        final_v[p] = v;
    }
    let switched_flags: Vec<bool> = (0..n)
        .map(|s| {
            let b = model.landscapes[s].barrier_position();
            match sc.direction {
                Direction::Forward => final_u[s] > b,
                Direction::Backward => final_u[s] < b,
            }
        })
        .collect();
    let switched = switched_flags.iter().filter(|&&x| x).count();
    let arrivals = rec.arrivals.clone();
    // wave order: shells in the direction of travel
    let order: Vec<usize> = match sc.direction {
        Direction::Forward => (0..n).collect(),
        Direction::Backward => (0..n).rev().collect(),
    };
    let arrived_in_order = order.iter().take_while(|&&s| arrivals[s].is_some()).count();
    let velocity: Vec<Option<f64>> = (0..n.saturating_sub(1))
        .map(|i| match (arrivals[i], arrivals[i + 1]) {
            (Some(a), Some(b)) if (b - a).abs() > 0.0 => Some(1.0 / (b - a).abs()),
            _ => None,
        })
        .collect();
    let pitch = sc.tubes.pitch;
    let energy = {
        let last = rec.last.unwrap_or_default();
        let scale = last
            .drive_work_j
            .abs()
            .max(rec.max_energy)
            .max(f64::MIN_POSITIVE);
        EnergySummary {
            tracked: rec.track_energy,
            input_j: last.drive_work_j,
            dissipated_j: last.dissipated_j,
            nonconservative_j: last.nonconservative_j,
            final_j: last.total_j - rec.e0,
            kinetic_j: last.kinetic_j,
            shell_j: last.shell_j,
            gas_j: last.gas_j,
            balance_error: if rec.track_energy {
                rec.max_abs_balance / scale
            } else {
                f64::NAN
            },
        }
    };
    let labels = unique_labels(model);
    let mut warnings = Vec::new();
    for l in &labels {
        if l.1 {
            warnings.push(format!(
                "landscape {} is an analytic stand-in, not an FE result",
                l.0
            ));
        }
    }
    // the paper coupling is not derived from a potential: say so when the
    // work it does beyond the potential is a sizeable part of the input
    if rec.track_energy
        && sc.coupling == crate::params::Coupling::Paper
        && energy.input_j.abs() > 0.0
        && energy.nonconservative_j.abs() > NONCONSERVATIVE_WARNING * energy.input_j.abs()
    {
        warnings.push(format!(
            "the paper coupling did {:.4} mJ of work beyond the potential, {:.0} % of the \
             drive's input of {:.4} mJ: its forces do not derive from the shells' and the \
             gas's energy; the work coupling (--coupling work) conserves energy, run it to \
             see how the result changes",
            energy.nonconservative_j * 1e3,
            100.0 * energy.nonconservative_j.abs() / energy.input_j.abs(),
            energy.input_j * 1e3
        ));
    }
    if rec.max_outside > 0.0 {
        warnings.push(format!(
            "a shell left its landscape table by up to {:.3} mm: the stiff continuation was used there",
            rec.max_outside * 1e3
        ));
    }
    if rec.max_outside_drive_pa > 0.0 {
        warnings.push(format!(
            "the driven shell's tube pressure left its drive table's range by up to {:.0} Pa: \
             the table was extrapolated linearly there",
            rec.max_outside_drive_pa
        ));
    }
    if arrived_in_order < n {
        let stopped = arrived_in_order; // shells that arrived in order
        warnings.push(format!(
            "the wave did not reach every shell: {stopped} of {n} arrived in order by t = {} s",
            sc.solver.t_end
        ));
    }
    let series = if rec.series_t.is_empty() {
        None
    } else {
        Some(TimeSeries {
            t: rec.series_t,
            u: rec.series_u,
        })
    };
    ChainResult {
        n,
        direction: sc.direction,
        coupling: sc.coupling,
        mass_model: sc.mass_model,
        drive_table: sc.drive_table.as_ref().map(|t| t.label.clone()),
        excitation: sc.excitation,
        landscape_of_shell: model
            .landscapes
            .iter()
            .map(|l| labels.iter().position(|u| u.0 == l.label).unwrap_or(0))
            .collect(),
        stand_in: labels.iter().any(|l| l.1),
        landscapes: labels.into_iter().map(|l| l.0).collect(),
        half_travel_m: model.landscapes.iter().map(|l| l.half_travel()).collect(),
        arrival_times_s: arrivals,
        arrived_in_order,
        switched,
        switched_flags,
        stopped_after: if arrived_in_order < n {
            Some(arrived_in_order)
        } else {
            None
        },
        velocity_shells_per_s: velocity.clone(),
        velocity_m_per_s: velocity.iter().map(|v| v.map(|v| v * pitch)).collect(),
        final_u_m: final_u,
        final_v_m_per_s: final_v,
        energy,
        energy_history: rec.records,
        series,
        snapshots: std::mem::take(&mut rec.snapshots),
        max_outside_table_m: rec.max_outside,
        max_outside_drive_pa: rec.max_outside_drive_pa,
        stats: Stats {
            rhs_evaluations: st.rhs_evaluations,
            accepted_steps: st.accepted_steps,
            rejected_steps: st.rejected_steps,
            dense_evaluations: st.dense_evaluations,
            wall_s,
        },
        t_end_s: sc.solver.t_end,
        warnings,
    }
}

fn unique_labels(model: &Model) -> Vec<(String, bool)> {
    let mut out: Vec<(String, bool)> = Vec::new();
    for l in &model.landscapes {
        if !out.iter().any(|o| o.0 == l.label) {
            out.push((l.label.clone(), l.stand_in));
        }
    }
    out
}
