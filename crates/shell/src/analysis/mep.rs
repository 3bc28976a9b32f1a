//! The minimum energy path of a shell analysis: relaxation at zero
//! pressure from the lowest saddle, nudged both ways along its unstable
//! mode (or along the branch it was found on), each half kept where it
//! moves the pole monotonically away from the saddle.

use super::{LandscapePoint, StationaryState};
use crate::assembly::{Problem, State};
use crate::error::ShellError;
use crate::material::NeoHookean;
use crate::solver::{relax, RelaxParams};

/// The saddle the path descends from: its state and record, and the two
/// branch states `a`, `b` it was found between.
pub(super) struct Saddle<'a> {
    pub state: &'a State,
    pub stationary: &'a StationaryState,
    pub a: &'a State,
    pub b: &'a State,
}

/// What the descent found.
pub(super) struct Descent {
    /// The path's points, sorted along the pole (decreasing `u_pole_m`).
    pub points: Vec<LandscapePoint>,
    /// The states its halves end at (natural side, inverted side).
    pub ends: (Option<State>, Option<State>),
    /// `(pole, state)` of its points, when the path mass is wanted.
    pub pool: Vec<(f64, State)>,
    /// Linear solves spent.
    pub solves: usize,
    /// What happened, for the analysis's notes.
    pub notes: Vec<String>,
}

/// Descends from `saddle` under `pressure_problem` (zero pressure), with
/// the relaxation settings `relax_params` (the pole's step limited to
/// `h / 50`); `v_ref` the natural cavity volume; with `want_mass` the
/// relaxation keeps its states for the path mass.
#[allow(clippy::too_many_arguments)]
pub(super) fn descend(
    pressure_problem: &Problem<NeoHookean>,
    saddle: Saddle<'_>,
    monitor: &dyn Fn(&State) -> f64,
    relax_params: RelaxParams,
    h: f64,
    v_ref: f64,
    want_mass: bool,
) -> Descent {
    let Saddle {
        state: ss,
        stationary: sst,
        a,
        b,
    } = saddle;
    let mut mep = Vec::new();
    let mut mep_ends: (Option<State>, Option<State>) = (None, None);
    let mut mep_pool: Vec<(f64, State)> = Vec::new();
    let mut notes = Vec::new();
    let mut solves = 0;
    let mode = super::unstable_mode(pressure_problem, ss, a, b, monitor);
    if mode.is_none() {
        notes.push(
            "inverse iteration found no unstable mode at the saddle: nudged along \
             the branch instead"
                .into(),
        );
    }
    let (wa, wb) = (monitor(a), monitor(b));
    let along: Vec<[f64; 2]> = a
        .displacement
        .iter()
        .zip(&b.displacement)
        .map(|(ya, yb)| {
            let d = wb - wa;
            if d.abs() > 0.0 {
                [(yb[0] - ya[0]) / d, (yb[1] - ya[1]) / d]
            } else {
                [0.0; 2]
            }
        })
        .collect();
    let direction = mode.unwrap_or(along);
    let mut rp = relax_params;
    rp.max_monitor_step = Some(h / 50.0);
    let mut halves = Vec::new();
    for sign in [1.0, -1.0] {
        // nudge the pole by 1 % of H along the mode; should the
        // descent's step collapse, once more from 3 % with
        // steps ten times shorter
        let mut outcome = Err(ShellError::InvalidInput("not tried".into()));
        for (nudge, dt) in [(0.01, 1.0), (0.03, 0.1)] {
            let mut start = ss.clone();
            for (x, d) in start.displacement.iter_mut().zip(&direction) {
                for k in 0..2 {
                    x[k] += sign * nudge * h * d[k];
                }
            }
            start.cavity_pressure = 0.0;
            let mut rpt = rp;
            rpt.initial_dt *= dt;
            rpt.max_monitor_step = rp.max_monitor_step.map(|m| m * dt.max(0.3));
            outcome = relax(pressure_problem, &start, 0.0, &rpt, monitor, want_mass);
            match &outcome {
                Ok(_) => break,
                Err(e) => notes.push(format!(
                    "MEP half ({sign}) from a nudge of {:.0} % of H: {e}",
                    100.0 * nudge
                )),
            }
        }
        match outcome {
            Ok(r) => {
                solves += r.solves;
                notes.push(format!(
                    "MEP half ({sign}): {} steps, {} rejected, ends at pole {:.3} mm",
                    r.points.len(),
                    r.rejections,
                    monitor(&r.state) * 1e3
                ));
                halves.push((r.points, r.state, r.states));
            }
            Err(e) => notes.push(format!("MEP descent failed: {e}")),
        }
    }
    {
        if want_mass {
            mep_pool.push((sst.u_pole_m, ss.clone()));
        }
        mep.push(LandscapePoint {
            u_pole_m: sst.u_pole_m,
            energy_j: sst.energy_j,
            dv_m3: sst.dv_m3,
            p_pa: 0.0,
            mass_kg: None,
        });
        for (half, end, states) in halves {
            // keep the points that move the pole monotonically
            // away from the saddle (the descent may wander back
            // and forth along soft modes near the minimum), up
            // to the pole of the state the descent ends at,
            // then that state (an overshoot past it is dropped:
            // the continuation beyond starts from that state)
            let Some(last) = half.last().copied() else {
                continue;
            };
            let dir = (last.monitor - sst.u_pole_m).signum();
            let mut reached = sst.u_pole_m;
            let point = |p: &crate::solver::RelaxPoint| LandscapePoint {
                u_pole_m: p.monitor,
                energy_j: p.energy,
                dv_m3: p.volume - v_ref,
                p_pa: 0.0,
                mass_kg: None,
            };
            for (k, p) in half.iter().enumerate() {
                let ahead = (p.monitor - reached) * dir > 1e-9 * h;
                let before_end = (last.monitor - p.monitor) * dir > 1e-9 * h;
                if ahead && before_end {
                    reached = p.monitor;
                    mep.push(point(p));
                    if let Some(st) = states.get(k) {
                        mep_pool.push((p.monitor, st.clone()));
                    }
                }
            }
            mep.push(point(&last));
            if let Some(st) = states.last() {
                mep_pool.push((last.monitor, st.clone()));
            }
            if dir > 0.0 {
                mep_ends.0 = Some(end);
            } else {
                mep_ends.1 = Some(end);
            }
        }
    }
    mep.sort_by(|x, y| y.u_pole_m.total_cmp(&x.u_pole_m));
    Descent {
        points: mep,
        ends: mep_ends,
        pool: mep_pool,
        solves,
        notes,
    }
}
