//! Non-axisymmetric stability of an analysis's states (issue 19): the
//! harmonics `n = 1..=n_max` ([`crate::harmonics`]) at every point of the
//! experiment's path and at every stationary state, the unstable modes
//! classified as global or mesh-scale.
//!
//! For `n >= 1` the first variation of every volume vanishes, so `K_n` is
//! the same under volume and under pressure control at the same state: the
//! two loadings differ only in which states they reach. The volume path is
//! the experiment's (snaps landed); the pressure path is the part of it
//! that pressure control reaches, the points stable at `n = 0` with the
//! pressure held.
//!
//! Along a path the modes of harmonic `n` are computed where its count of
//! negative modes rises (a new mode appears), and their classification is
//! kept while the count stays; a path point is unstable to `n` in the 3D
//! sense when one of those modes is global.

use serde::{Deserialize, Serialize};

use super::{Branch, PathRecord};
use crate::assembly::{Problem, State};
use crate::error::ShellError;
use crate::harmonics::{harmonic_modes, HarmonicMode, HarmonicScanner};
use crate::material::NeoHookean;

/// The loading a path is followed under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Loading {
    /// Cavity volume prescribed (the experiment's syringe, the array's air).
    Volume,
    /// Cavity pressure prescribed.
    Pressure,
}

/// An unstable harmonic of a state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicInstability {
    /// The harmonic.
    pub n: usize,
    /// Its negative modes (sparse inertia of `K_n`).
    pub negative: usize,
    /// Of those, the global ones (participation ratio at least
    /// [`crate::stability::LOCAL_MODE_PARTICIPATION`]), when the modes were
    /// computed.
    pub global: Option<usize>,
    /// The largest participation ratio among them, when computed.
    pub participation: Option<f64>,
}

/// Where a path first goes unstable to a harmonic `n >= 1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NonAxisymmetricOnset {
    /// The harmonic (the lowest unstable one at that point).
    pub n: usize,
    /// Cavity volume change (m^3).
    pub dv_m3: f64,
    /// Cavity pressure (Pa).
    #[serde(rename = "p_Pa")]
    pub p_pa: f64,
    /// Pole displacement (m, FE sign).
    pub u_pole_m: f64,
    /// The loading.
    pub path: Loading,
    /// The branch the point lies on.
    pub branch: Branch,
    /// Its leg of the experiment ([`PathRecord::leg`]).
    pub leg: usize,
    /// Participation ratio of the mode.
    pub participation: f64,
    /// The mode is mesh-scale (a crease-like or spurious mode), not global.
    pub mesh_scale: bool,
}

/// Negative modes asked of [`harmonic_modes`] at most (the global one is
/// among the lowest few where a harmonic first goes unstable).
const MODES_PER_HARMONIC: usize = 4;

/// The unstable harmonics of one state, with their modes classified when
/// `modes` is set, and the lowest global mode found.
pub(crate) fn state_harmonics(
    problem: &Problem<NeoHookean>,
    state: &State,
    target: f64,
    n_max: usize,
    modes: bool,
    scanner: &mut HarmonicScanner,
) -> Result<(Vec<HarmonicInstability>, Option<HarmonicMode>), ShellError> {
    let mut out = Vec::new();
    let mut first_global: Option<HarmonicMode> = None;
    for (n, inertia) in scanner.scan(problem, state, target, n_max)? {
        if inertia.negative == 0 {
            continue;
        }
        let (global, participation) = if modes {
            let found = harmonic_modes(
                problem,
                state,
                target,
                n,
                inertia.negative.min(MODES_PER_HARMONIC),
            )?;
            let global = found.iter().filter(|m| !m.local).count();
            let best = found
                .iter()
                .map(|m| m.participation)
                .fold(0.0_f64, f64::max);
            if first_global.is_none() {
                first_global = found.into_iter().find(|m| !m.local);
            }
            (Some(global), Some(best))
        } else {
            (None, None)
        };
        out.push(HarmonicInstability {
            n,
            negative: inertia.negative,
            global,
            participation,
        });
    }
    Ok((out, first_global))
}

/// What [`path_harmonics`] finds.
#[derive(Debug, Default)]
pub(crate) struct PathHarmonics {
    /// Per path point, the lowest harmonic with a negative mode (mesh-scale
    /// ones included).
    pub lowest: Vec<Option<usize>>,
    /// The first global instability under volume and under pressure
    /// control, and the first point unstable only to mesh-scale modes.
    pub onsets: Vec<NonAxisymmetricOnset>,
    /// The first global mode along the volume path, at its point's state.
    pub first_mode: Option<(State, HarmonicMode)>,
    /// Path points with a harmonic the tangents could not be factorised
    /// for (skipped).
    pub failures: usize,
}

/// The harmonics `1..=n_max` along the experiment's path (`path` and its
/// `states`; `pressure_stable[i]`: point `i` is stable at `n = 0` with the
/// pressure held, when classified).
pub(crate) fn path_harmonics(
    problem: &Problem<NeoHookean>,
    path: &[PathRecord],
    states: &[State],
    v_ref: f64,
    pressure_stable: &[Option<bool>],
    n_max: usize,
) -> Result<PathHarmonics, ShellError> {
    let mut scanner = HarmonicScanner::default();
    let mut out = PathHarmonics::default();
    // per n: the count the modes were last computed at, and the
    // participation of the best global mode among them (None: all local)
    let mut classified = vec![0usize; n_max + 1];
    let mut global: Vec<Option<f64>> = vec![None; n_max + 1];
    let mut local_best = vec![0.0_f64; n_max + 1];
    let (mut volume, mut pressure, mut mesh) = (false, false, false);
    for (i, (r, s)) in path.iter().zip(states).enumerate() {
        let target = v_ref + r.dv_m3;
        let scan = match scanner.scan(problem, s, target, n_max) {
            Ok(x) => x,
            Err(_) => {
                out.failures += 1;
                out.lowest.push(None);
                continue;
            }
        };
        out.lowest
            .push(scan.iter().find(|(_, c)| c.negative > 0).map(|(n, _)| *n));
        let mut mode_here: Option<HarmonicMode> = None;
        for (n, c) in &scan {
            let n = *n;
            if c.negative == 0 {
                classified[n] = 0;
                global[n] = None;
                continue;
            }
            if c.negative > classified[n] {
                let found =
                    harmonic_modes(problem, s, target, n, c.negative.min(MODES_PER_HARMONIC))?;
                classified[n] = c.negative;
                let best_global = found
                    .iter()
                    .filter(|m| !m.local)
                    .max_by(|a, b| a.participation.total_cmp(&b.participation));
                global[n] = best_global.map(|m| m.participation);
                local_best[n] = found
                    .iter()
                    .map(|m| m.participation)
                    .fold(0.0_f64, f64::max);
                if mode_here.is_none() {
                    mode_here = best_global.cloned();
                }
            }
        }
        let onset =
            |n: usize, participation: f64, path: Loading, mesh_scale: bool| NonAxisymmetricOnset {
                n,
                dv_m3: r.dv_m3,
                p_pa: r.p_pa,
                u_pole_m: r.u_pole_m,
                path,
                branch: r.branch,
                leg: r.leg,
                participation,
                mesh_scale,
            };
        let lowest_global = (1..=n_max).find_map(|n| global[n].map(|p| (n, p)));
        if let Some((n, part)) = lowest_global {
            if !volume {
                volume = true;
                out.onsets.push(onset(n, part, Loading::Volume, false));
                if out.first_mode.is_none() {
                    let mode = match mode_here.filter(|m| m.n == n) {
                        Some(m) => Some(m),
                        None => harmonic_modes(problem, s, target, n, MODES_PER_HARMONIC)?
                            .into_iter()
                            .find(|m| !m.local),
                    };
                    out.first_mode = mode.map(|m| (s.clone(), m));
                }
            }
            if !pressure && pressure_stable.get(i).copied().flatten() == Some(true) {
                pressure = true;
                out.onsets.push(onset(n, part, Loading::Pressure, false));
            }
        } else if !mesh {
            if let Some(n) = (1..=n_max).find(|&n| classified[n] > 0) {
                mesh = true;
                out.onsets
                    .push(onset(n, local_best[n], Loading::Volume, true));
            }
        }
    }
    Ok(out)
}
