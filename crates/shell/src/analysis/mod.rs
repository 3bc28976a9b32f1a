//! Path analysis of a single shell (spec sections 3 and 3.1): branches,
//! snaps, stationary states, bistability, and the energy landscape.
//!
//! Procedure ([`analyse_single`]):
//! 1. **Inverted state** ([`find_inverted_state`]): relaxation at zero
//!    cavity pressure ([`crate::solver::relax()`]) from the mirrored initial
//!    guess ([`SingleShell::inverted_guess`]). If it comes back to the
//!    natural state (pole within `H/10` of 0), the shell has no inverted
//!    state at `p = 0`: monostable. If it fails (for thick shells the
//!    mirrored shape is badly distorted and the flow slides into crease
//!    modes at the clamp corner), continuation in the thickness: the
//!    inverted state of a thin shell of the same `H`, then Newton at
//!    `p = 0` on shells of growing `T` up to the target; where that branch
//!    ends (a fold in `T`, or a corner element collapsing, said in the
//!    note) the shell is monostable at the target.
//! 2. **Branches** by volume control with adaptive steps, each traced to
//!    its volume limit point ([`trace_volume_legs`] without landing):
//!    the natural branch deflated (N-) and inflated (N+), the inverted
//!    branch inflated (I+) and deflated (I-).
//! 3. **Snaps**: at the limit point of N- the shell jumps, at fixed
//!    volume, to the inverted branch (the reference-model finding of spec
//!    section 3); the landing is Newton at the volume just past the limit
//!    from the I-branch state nearest in volume; if the other branch does
//!    not reach that volume, the snap is landed by relaxation at fixed
//!    volume from the limit state. Likewise from the limit of I+ back to N.
//! 4. **Stationary states** at `p = 0`: the natural and inverted states,
//!    and every sign change of `p` along the branches, refined by Newton
//!    under zero prescribed pressure; each classified by its index (the
//!    number of negative eigenvalues of the tangent under pressure
//!    control, [`crate::stability`]): 0 = stable, 1 = saddle.
//! 5. **Landscape** (`landscape`): the natural branch from the natural
//!    state up to its `p = 0` saddle (volume-controlled equilibria: the
//!    study's pressure-loaded path), then the pole-controlled path at zero
//!    pressure from that saddle down to the inverted state (constrained
//!    minima of `U` at fixed pole displacement; [`SingleShell::pole_problem`]).
//!    Both pass through the same saddle, so `U(u)` and `dV(u)` are
//!    continuous and monotone in `u` over the whole travel, with the barrier
//!    at a genuine stationary point. This is NOT the minimum energy path
//!    through the lowest saddle (the reference model found that one about
//!    20 % lower, off the pressure-loaded path); `saddles` lists every
//!    saddle found.
//!
//! Signs: `u_pole` is the FE pole displacement (negative downward) and `dV`
//! the cavity volume change (negative on deflation) in [`PathRecord`] and
//! [`LandscapePoint`]; [`ShellAnalysis::landscape_csv`] converts to the
//! array convention (pole travel toward the inverted state and the volume
//! the shell expels, both positive).

use serde::{Deserialize, Serialize};

pub mod double;
pub mod driven;
pub mod harmonic;
pub mod inverted;
mod landscape;
mod mep;
pub mod tunable;

pub use double::{
    analyse_double, analyse_double_observed, barrier_on_mesh, barriers_on_meshes,
    DoubleShellAnalysis, MeshBarrier,
};
pub use harmonic::{HarmonicInstability, Loading, NonAxisymmetricOnset};
pub use inverted::{
    find_inverted_state, inverted_state_by_thickness, InvertedSearch, InvertedStateSearch,
};
pub use tunable::{analyse_tunable, TunableShellAnalysis};

use crate::assembly::{Problem, State};
use crate::constraints::RimSupport;
use crate::continuation::snap::{trace_volume_legs, SnapPathParams, VolumePath};
use crate::continuation::volume::extrapolate;
use crate::error::ShellError;
use crate::material::NeoHookean;
use crate::shells::SingleShell;
use crate::solver::{newton, relax, NewtonParams, RelaxParams};
use crate::stability::{free_modes, state_stability, StabilityAnalyser};

/// Which equilibrium branch a point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Branch {
    /// Connected to the as-fabricated state.
    Natural,
    /// Connected to the inverted state.
    Inverted,
}

/// Saddles whose energies differ by less than this fraction of the barrier
/// are the same barrier (a double shell's two mirror-image saddles agree to
/// 1e-16): the minimum energy path then runs through the one nearest the
/// natural state, so that the choice does not hang on round-off.
pub const SADDLE_TIE_TOLERANCE: f64 = 1e-9;

/// One point of the published-style inflation/deflation path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathRecord {
    /// Order along the experiment: 0 deflation from the natural state, 1
    /// inflation back, 2 deflation to zero volume change.
    pub leg: usize,
    /// Branch.
    pub branch: Branch,
    /// Cavity volume change from the as-fabricated cavity (m^3).
    pub dv_m3: f64,
    /// Cavity pressure (Pa).
    pub p_pa: f64,
    /// Pole displacement (m, FE sign: negative downward).
    pub u_pole_m: f64,
    /// Strain energy (J).
    pub energy_j: f64,
    /// Stable under volume control (the experiment's loading), when classified.
    pub stable: Option<bool>,
    /// The shell arrives here by a snap from the previous point.
    pub snap: bool,
    /// The lowest harmonic `n >= 1` with a negative mode here (mesh-scale
    /// modes included; [`harmonic`]), when checked; `None` also where all
    /// are stable.
    #[serde(default)]
    pub unstable_harmonic: Option<usize>,
}

/// Kind of a stationary state at `p = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StationaryKind {
    /// Index 0: a stable state.
    Minimum,
    /// Index 1: a transition state.
    Saddle,
    /// Index 2 or more.
    HigherSaddle,
}

/// A stationary state of the unloaded shell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationaryState {
    /// Pole displacement (m).
    pub u_pole_m: f64,
    /// Cavity volume change (m^3).
    pub dv_m3: f64,
    /// Strain energy (J).
    pub energy_j: f64,
    /// Negative eigenvalues of the tangent under pressure control.
    pub index: usize,
    /// Zero eigenvalues (within the tolerance of [`crate::stability`]).
    pub zero: usize,
    /// Classification from the global index (negative modes that are not
    /// mesh-scale; [`crate::stability::free_modes`]), when the modes were
    /// computed; otherwise from `index`.
    pub kind: StationaryKind,
    /// Negative modes that are global (participation ratio >=
    /// [`crate::stability::LOCAL_MODE_PARTICIPATION`]), when computed.
    pub global_index: Option<usize>,
    /// The negative and zero modes (eigenvalue, participation ratio,
    /// mesh-scale or not), when computed.
    pub modes: Vec<crate::stability::Mode>,
    /// Where it was found.
    pub source: String,
    /// The unstable harmonics `n >= 1` ([`harmonic`]), when checked (empty:
    /// stable to every harmonic checked).
    #[serde(default)]
    pub unstable_harmonics: Option<Vec<HarmonicInstability>>,
    /// For a saddle, when its harmonics were checked and classified: it is
    /// a saddle of the 3D problem (no global mode of any `n >= 1` is
    /// unstable). `false`: the 3D barrier is lower.
    #[serde(default)]
    pub saddle_3d: Option<bool>,
}

/// One point of an energy landscape (FE signs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LandscapePoint {
    /// Pole displacement (m).
    pub u_pole_m: f64,
    /// Strain energy (J).
    pub energy_j: f64,
    /// Cavity volume change (m^3).
    pub dv_m3: f64,
    /// Cavity pressure (Pa; zero on the pole-controlled part).
    pub p_pa: f64,
    /// Path-consistent mass `M_u = dx^T M dx / du_pole^2` here (kg), when
    /// computed ([`AnalysisParams::shell_mass_kg`]).
    #[serde(default)]
    pub mass_kg: Option<f64>,
}

/// Settings of [`analyse_single`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AnalysisParams {
    /// Deepest deflation, as a multiple of the inverted state's volume
    /// change (default 1.25; for a monostable shell, of `-2 V_cavity`).
    pub deflation_factor: f64,
    /// Largest inflation, as a multiple of the cavity volume (default 0.3).
    pub inflation_factor: f64,
    /// Classify the stability of every path point (default true).
    pub classify_path: bool,
    /// Compute the minimum energy path by relaxation from the lowest saddle.
    pub mep: bool,
    /// Compute the negative modes of the stationary states and classify
    /// them as global or mesh-scale (default true; dense, about a second
    /// per state with a negative eigenvalue).
    pub modes: bool,
    /// Check the harmonics `1..=harmonics` at every path point and
    /// stationary state ([`harmonic`]; 0, the default: not checked;
    /// `shellwave shell` checks 12). About the path's own time again on
    /// two cores.
    #[serde(default = "default_harmonics")]
    pub harmonics: usize,
    /// With [`Self::harmonics`]: check every path point too (default
    /// true); `false`: the stationary states only (a few seconds).
    #[serde(default = "default_true")]
    pub harmonics_along_path: bool,
    /// The whole shell's mass (kg): when given, the minimum energy path
    /// carries its path-consistent mass `M_u` ([`LandscapePoint::mass_kg`]),
    /// the density making the whole mesh weigh this.
    #[serde(default)]
    pub shell_mass_kg: Option<f64>,
    /// The deepest deflation of the branches, as the volume expelled from
    /// the natural state (m^3, positive): where given, it replaces
    /// [`Self::deflation_factor`]. The pressure-loaded landscape follows
    /// the inverted branch this far (issue 20 (iv): a table that reaches
    /// the volumes an inlet pulse inflates the shell to).
    #[serde(default)]
    pub deflation_reach_m3: Option<f64>,
    /// Newton settings.
    pub newton: NewtonParams,
}

fn default_harmonics() -> usize {
    0
}

fn default_true() -> bool {
    true
}

impl Default for AnalysisParams {
    fn default() -> Self {
        Self {
            deflation_factor: 1.25,
            inflation_factor: 0.3,
            classify_path: true,
            mep: true,
            modes: true,
            harmonics: default_harmonics(),
            harmonics_along_path: true,
            shell_mass_kg: None,
            deflation_reach_m3: None,
            newton: NewtonParams::default(),
        }
    }
}

/// Everything [`analyse_single`] finds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShellAnalysis {
    /// Rim support used.
    pub support: RimSupport,
    /// Unknowns of the problem.
    pub unknowns: usize,
    /// Elements.
    pub elements: usize,
    /// The inflation/deflation path in the order of the experiment.
    pub path: Vec<PathRecord>,
    /// Stationary states at `p = 0` (natural first).
    pub stationary: Vec<StationaryState>,
    /// Bistable: a stable inverted state exists besides the natural one.
    pub bistable: bool,
    /// How the search for the inverted state ended (`failed`: the
    /// classification is undetermined, `bistable` is then false).
    pub inverted_search: InvertedSearch,
    /// Stable states' pole displacements (m).
    pub stable_states_m: Vec<f64>,
    /// Energy barrier `U_b` (J): lowest saddle found between the states
    /// minus the natural state's energy; `None` if monostable or no saddle.
    pub energy_barrier_j: Option<f64>,
    /// Energy release `U_r = U(inverted) - U(natural)` (J).
    pub energy_release_j: Option<f64>,
    /// Inflation limit pressure `p_i,max` (Pa): maximum along the inflated
    /// inverted branch before it snaps back (natural branch if monostable).
    pub p_max_pa: Option<f64>,
    /// Deflation limit pressure `p_d,min` (Pa): minimum along the deflated
    /// natural branch before it snaps.
    pub p_min_pa: Option<f64>,
    /// `U_b / (mu R H T)`.
    pub barrier_normalised: Option<f64>,
    /// `U_r / (mu R H T)`.
    pub release_normalised: Option<f64>,
    /// The landscape from the natural to the inverted state (module doc).
    pub landscape: Vec<LandscapePoint>,
    /// The minimum energy path through the lowest saddle, if computed.
    pub mep: Vec<LandscapePoint>,
    /// Converged continuation steps.
    pub steps: usize,
    /// Newton iterations (relaxation steps included).
    pub newton_iterations: usize,
    /// Observations (a branch that ended early, a fallback used, ...).
    pub notes: Vec<String>,
    /// Wall time of each phase (label, s).
    pub timings: Vec<(String, f64)>,
    /// The harmonics checked at every path point and stationary state
    /// (empty: none; [`AnalysisParams::harmonics`]).
    #[serde(default)]
    pub harmonics_checked: Vec<usize>,
    /// The first point of the experiment's (volume-controlled) path where a
    /// global mode of some `n >= 1` is unstable ([`harmonic`]), if any.
    #[serde(default)]
    pub first_nonaxisymmetric_instability: Option<NonAxisymmetricOnset>,
    /// Every onset found: the first global one under volume and under
    /// pressure control, the first point unstable to mesh-scale modes only.
    #[serde(default)]
    pub harmonic_onsets: Vec<NonAxisymmetricOnset>,
    /// The barrier's saddle is a saddle of the 3D problem (stable to every
    /// harmonic checked), when checked; `false`: the 3D barrier is lower
    /// than `energy_barrier_j`.
    #[serde(default)]
    pub barrier_saddle_3d: Option<bool>,
    /// The mode of [`Self::first_nonaxisymmetric_instability`] and the state
    /// it is a mode of (for drawing); not serialised.
    #[serde(skip)]
    pub first_instability_mode: Option<(State, crate::harmonics::HarmonicMode)>,
    /// The lowest saddle's state (the barrier's), for restarts on other
    /// meshes ([`crate::shells::DoubleShell::transfer`]); not serialised.
    #[serde(skip)]
    pub saddle_state: Option<State>,
}

impl ShellAnalysis {
    /// The landscape as CSV in the schema the array model reads
    /// (`u_pole_m, U_J, dV_m3, p_Pa`; [`landscape`'s table format]), in the
    /// array convention: `u_pole_m` = downward pole travel from the
    /// natural state, `dV_m3` = volume expelled from the cavity, `p_Pa` =
    /// cavity pressure. `meta` lines are written as `# key: value`.
    ///
    /// [`landscape`'s table format]: https://docs.rs/landscape
    pub fn landscape_csv(&self, meta: &[(String, String)]) -> String {
        let mut s = String::new();
        for (k, v) in meta {
            s.push_str(&format!("# {k}: {v}\n"));
        }
        // the path mass only where every point has one
        let with_mass =
            !self.landscape.is_empty() && self.landscape.iter().all(|p| p.mass_kg.is_some());
        s.push_str(if with_mass {
            "u_pole_m,U_J,dV_m3,p_Pa,M_kg\n"
        } else {
            "u_pole_m,U_J,dV_m3,p_Pa\n"
        });
        for p in &self.landscape {
            s.push_str(&format!(
                "{:.12e},{:.12e},{:.12e},{:.6e}",
                -p.u_pole_m, p.energy_j, -p.dv_m3, p.p_pa
            ));
            if let (true, Some(m)) = (with_mass, p.mass_kg) {
                s.push_str(&format!(",{m:.6e}"));
            }
            s.push('\n');
        }
        s
    }
}

fn kind_of(index: usize) -> StationaryKind {
    match index {
        0 => StationaryKind::Minimum,
        1 => StationaryKind::Saddle,
        _ => StationaryKind::HigherSaddle,
    }
}

/// Linear interpolation of two states.
fn lerp(a: &State, b: &State, t: f64) -> State {
    extrapolate(b, a, -t)
}

/// The unstable mode of a saddle `state` of `problem` (pressure control),
/// by inverse iteration `K y = M x` on the constraint null space (KKT
/// solves; `M` the lumped volume metric) from the displacement difference
/// `b - a`, as a nodal displacement field with unit largest pole-cap
/// component change measured by `pole`; `None` unless the Rayleigh
/// quotient comes out negative.
fn unstable_mode<M: crate::material::Material>(
    problem: &crate::assembly::Problem<M>,
    state: &State,
    a: &State,
    b: &State,
    pole: impl Fn(&State) -> f64,
) -> Option<Vec<[f64; 2]>> {
    let n = problem.unknowns();
    let n_free = problem.free_displacements();
    let nodes = problem.mesh.nodes.len();
    let metric = problem.lumped_metric();
    let (xa, xb) = (
        problem.free_displacement_vector(a),
        problem.free_displacement_vector(b),
    );
    let mut x: Vec<f64> = xb.iter().zip(&xa).map(|(p, q)| p - q).collect();
    let ev = problem.evaluate(state, 0.0, true).ok()?;
    let k = ev.tangent?;
    let mut solver = crate::solver::LinearSystemSolver::new(Default::default());
    let mut rayleigh = 0.0;
    for _ in 0..8 {
        let mut rhs = vec![0.0; n];
        for i in 0..n_free {
            rhs[i] = metric[i] * x[i];
        }
        let y = solver.solve(&k, &rhs).ok()?;
        let ymy: f64 = (0..n_free).map(|i| metric[i] * y[i] * y[i]).sum();
        let ymx: f64 = (0..n_free).map(|i| metric[i] * y[i] * x[i]).sum();
        if ymy.is_nan() || ymy <= 0.0 {
            return None;
        }
        rayleigh = ymx / ymy;
        let norm = ymy.sqrt();
        x = y[..n_free].iter().map(|v| v / norm).collect();
    }
    if rayleigh.is_nan() || rayleigh >= 0.0 {
        return None;
    }
    let mut mode = vec![[0.0; 2]; nodes];
    for (node, m) in mode.iter_mut().enumerate() {
        for c in 0..2 {
            if let Some(eq) = problem.equation(node, c) {
                m[c] = x[eq];
            }
        }
    }
    // pole change per unit of the mode (the monitor may carry an offset)
    let mut probe = state.clone();
    for (p, m) in probe.displacement.iter_mut().zip(&mode) {
        p[0] += m[0];
        p[1] += m[1];
    }
    let dw = pole(&probe) - pole(state);
    if dw.abs() < f64::MIN_POSITIVE {
        return None;
    }
    mode.iter_mut().for_each(|m| {
        m[0] /= dw;
        m[1] /= dw;
    });
    Some(mode)
}

/// A traced branch in absolute volume changes.
struct TracedBranch {
    branch: Branch,
    path: VolumePath,
    /// Volume change of the branch's start from the as-fabricated cavity.
    offset: f64,
}

impl TracedBranch {
    fn dv(&self, i: usize) -> f64 {
        self.offset + self.path.points[i].volume_change
    }
    /// Index range up to (and including) the limit point or the end.
    fn len(&self) -> usize {
        self.path
            .limit_point
            .map_or(self.path.points.len(), |i| i + 1)
    }
}

/// Receives results while an analysis runs, so that a caller can show
/// progress and write each result at once: what was found survives a
/// later failure or a stopped run. Every method has an empty default.
pub trait AnalysisObserver: Sync {
    /// A phase ended (labels as in [`ShellAnalysis::timings`]), after
    /// `seconds`.
    fn phase(&self, _label: &str, _seconds: f64) {}
    /// A branch was traced from its start state: its points as path
    /// records (`leg` 0, `snap` false, `stable` unknown).
    fn branch(&self, _branch: Branch, _points: &[PathRecord]) {}
    /// The experiment's path is assembled (its stability not yet
    /// classified).
    fn path(&self, _path: &[PathRecord]) {}
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl AnalysisObserver for NoObserver {}

/// Analyses a single shell (module doc). Fails on an invalid set-up or
/// when the natural branch cannot be started; later failures are noted
/// and the analysis keeps what it has.
pub fn analyse_single(
    shell: &SingleShell,
    params: &AnalysisParams,
) -> Result<ShellAnalysis, ShellError> {
    analyse_single_observed(shell, params, &NoObserver)
}

/// [`analyse_single`], reporting to `observer` as it goes.
pub fn analyse_single_observed(
    shell: &SingleShell,
    params: &AnalysisParams,
    observer: &dyn AnalysisObserver,
) -> Result<ShellAnalysis, ShellError> {
    let profile = shell.params.profile;
    let clock = std::time::Instant::now();
    let mut search = find_inverted_state(shell, params);
    if let Some(st) = &search.state {
        let overlap = shell.plate_overlap(st);
        if overlap > 0.0 {
            search.notes.push(format!(
                "the inverted state lies {:.4} mm inside a clamping plate at the clamp corner \
                 (nothing keeps the dome out of the plates with this support; \
                 --support clamped-plates does)",
                overlap * 1e3
            ));
        }
    }
    let w_inverted = search.state.as_ref().map(|s| shell.pole_displacement(s));
    let saddle_fallback = || saddle_by_pole_control(shell, w_inverted, &params.newton);
    let case = Case {
        problem: &shell.problem,
        natural: shell.problem.reference_state(),
        monitor: &|s: &State| shell.pole_displacement(s),
        height: profile.height,
        volume_scale: None,
        mu_rht: shell.params.shear_modulus * profile.radius * profile.height * profile.thickness,
        support: shell.params.support,
        wide_jumps: false,
        natural_source: "as fabricated",
        inverted_source: "inverted state (from the mirrored shape)",
        saddle_fallback: Some(&saddle_fallback),
        observer,
    };
    let timings = vec![("inverted state".to_string(), clock.elapsed().as_secs_f64())];
    observer.phase("inverted state", clock.elapsed().as_secs_f64());
    analyse_case(&case, search, params, timings)
}

/// The saddle of a single shell whose branches give none (for example
/// with the rim free to move, where the saddles lie off the
/// volume-controlled branches): the pole-controlled path at zero cavity
/// pressure ([`SingleShell::pole_problem`]) from the natural state toward
/// the inverted one (`w_inverted`, stopped 2 % short of it) follows the
/// constrained minima `E(w) = min { U : u_pole = w }`, whose slope is the
/// pole force; where the force changes sign at the highest `E`, the
/// constrained minimum is a stationary point of `U` (the path's mountain
/// pass). That state is the guess, polished by Newton at `p = 0`.
fn saddle_by_pole_control(
    shell: &SingleShell,
    w_inverted: Option<f64>,
    newton_params: &NewtonParams,
) -> Result<(State, String), ShellError> {
    let Some(w_inv) = w_inverted else {
        return Err(ShellError::InvalidInput(
            "no inverted state to trace the pole toward".into(),
        ));
    };
    let pp = shell.pole_problem()?;
    let mut dp = crate::continuation::pole::DisplacementControlParams::for_span(w_inv);
    dp.newton = *newton_params;
    let path = crate::continuation::pole::trace_displacement_controlled(
        &pp,
        &pp.reference_state(),
        0.0,
        0.98 * w_inv,
        &dp,
    )?;
    let pts = &path.points;
    let mut best: Option<(usize, f64)> = None;
    for i in 2..pts.len() {
        let (a, b) = (pts[i - 1].force, pts[i].force);
        if a != 0.0 && b != 0.0 && a.signum() != b.signum() {
            // the state of the pair nearer to the zero of the force
            let k = if a.abs() < b.abs() { i - 1 } else { i };
            let e = pts[k].energy;
            if best.is_none_or(|(_, be)| e > be) {
                best = Some((k, e));
            }
        }
    }
    let Some((k, _)) = best else {
        return Err(ShellError::NotFound {
            what: "the inverted state on the pole-controlled path".into(),
            reason: format!(
                "the pole force does not change sign on the path to {:.3} mm ({} points, \
                 target {:.3} mm){}",
                pts.last().map_or(0.0, |p| p.displacement) * 1e3,
                pts.len(),
                w_inv * 1e3,
                path.stopped
                    .as_ref()
                    .map_or(String::new(), |e| format!(" (it stopped: {e})"))
            ),
        });
    };
    let mut guess = path.states[k].clone();
    guess.cavity_pressure = 0.0;
    Ok((
        guess,
        format!(
            "the zero of the pole force on the pole-controlled path (u_pole = {:.3} mm)",
            pts[k].displacement * 1e3
        ),
    ))
}

/// What [`analyse_case`] needs to know about a shell.
pub(crate) struct Case<'a> {
    /// The volume-controlled problem.
    pub problem: &'a Problem<NeoHookean>,
    /// The natural stable state at `p = 0` (the path starts there; `dV`
    /// and, through `monitor`, `u_pole` are measured from it).
    pub natural: State,
    /// Pole displacement (zero at `natural`).
    pub monitor: &'a dyn Fn(&State) -> f64,
    /// Height scale `H` (tolerances, steps).
    pub height: f64,
    /// Volume scale of the steps and extents of the branches (`None`: the
    /// natural state's cavity volume; a tunable shell's outer cavity is
    /// nearly empty there).
    pub volume_scale: Option<f64>,
    /// `mu R H T` (normalisation).
    pub mu_rht: f64,
    /// Support (reported).
    pub support: RimSupport,
    /// [`SnapPathParams::wide_jumps`] for the branches and the path:
    /// `true` for double and tunable shells, whose branches cross wide
    /// stretches of crease modes.
    pub wide_jumps: bool,
    /// Labels of the two states in [`StationaryState::source`].
    pub natural_source: &'static str,
    pub inverted_source: &'static str,
    /// Called when the branches give no saddle between the two stable
    /// states: a guess of the saddle (Newton at `p = 0` polishes it), and
    /// how it was found.
    pub saddle_fallback: Option<SaddleFallback<'a>>,
    /// Told of each result as it is found.
    pub observer: &'a dyn AnalysisObserver,
}

/// See [`Case::saddle_fallback`].
pub(crate) type SaddleFallback<'a> = &'a dyn Fn() -> Result<(State, String), ShellError>;

/// Steps 2 to 7 of the module doc from the natural state and the outcome
/// of the search for the inverted one.
pub(crate) fn analyse_case(
    case: &Case<'_>,
    search: InvertedStateSearch,
    params: &AnalysisParams,
    mut timings: Vec<(String, f64)>,
) -> Result<ShellAnalysis, ShellError> {
    let problem = case.problem;
    let monitor = case.monitor;
    let reference = case.natural.clone();
    let v_ref = problem.cavity_volume(&reference);
    // steps and extents: the case's own scale, else the natural cavity's
    let v_scale = case.volume_scale.unwrap_or(v_ref);
    let h = case.height;
    let mut notes = Vec::new();
    let mut newton_iterations = 0;
    let pressure_problem = problem.clone().with_pressure_control();
    let relax_params = RelaxParams {
        newton: params.newton,
        ..RelaxParams::default()
    };

    let observer = case.observer;
    let mut clock = std::time::Instant::now();
    let mut lap = |label: &str, timings: &mut Vec<(String, f64)>| {
        let dt = clock.elapsed().as_secs_f64();
        timings.push((label.to_string(), dt));
        observer.phase(label, dt);
        clock = std::time::Instant::now();
    };
    newton_iterations += search.solves;
    notes.extend(search.notes);
    let inverted_verdict = search.verdict;
    let inverted = search.state;
    let dv_inverted = inverted.as_ref().map(|s| problem.cavity_volume(s) - v_ref);

    // 2. branches
    let mut snap = SnapPathParams::for_scales(v_scale, h);
    snap.newton = params.newton;
    snap.wide_jumps = case.wide_jumps;
    // a step that needs more is better halved
    snap.newton.max_iterations = snap.newton.max_iterations.min(12);
    snap.land_snaps = false;
    let dv_min = match (params.deflation_reach_m3, dv_inverted) {
        (Some(reach), _) => -reach.abs(),
        (None, Some(dv)) => params.deflation_factor * dv,
        (None, None) => -2.0 * params.deflation_factor * v_scale,
    };
    let dv_max = params.inflation_factor * v_scale;
    let trace = |start: &State, offset: f64, end: f64, branch: Branch, land: bool| {
        let mut sp = snap;
        sp.land_snaps = land;
        trace_volume_legs(problem, start, &[end - offset], &sp, monitor).map(|path| {
            let b = TracedBranch {
                branch,
                path,
                offset,
            };
            let records: Vec<PathRecord> = (0..b.path.points.len())
                .map(|i| {
                    let p = b.path.points[i];
                    PathRecord {
                        leg: 0,
                        branch,
                        dv_m3: b.dv(i),
                        p_pa: p.pressure,
                        u_pole_m: p.monitor,
                        energy_j: p.energy,
                        stable: None,
                        snap: false,
                        unstable_harmonic: None,
                    }
                })
                .collect();
            observer.branch(branch, &records);
            b
        })
    };
    let n_minus = trace(&reference, 0.0, dv_min, Branch::Natural, inverted.is_none())?;
    let n_plus = trace(&reference, 0.0, dv_max, Branch::Natural, false)?;
    let (i_plus, i_minus) = match (&inverted, dv_inverted) {
        (Some(s), Some(dv)) => (
            Some(trace(s, dv, dv_max, Branch::Inverted, false)?),
            Some(trace(s, dv, dv_min, Branch::Inverted, false)?),
        ),
        _ => (None, None),
    };
    for b in [
        Some(&n_minus),
        Some(&n_plus),
        i_plus.as_ref(),
        i_minus.as_ref(),
    ]
    .into_iter()
    .flatten()
    {
        newton_iterations += b.path.points.iter().map(|p| p.iterations).sum::<usize>();
        if let Some(e) = &b.path.stopped {
            notes.push(format!("{:?} branch ended early: {e}", b.branch));
        }
        if b.path.jumps > 0 {
            notes.push(format!(
                "{:?} branch: stepped over {} singular point(s) where p(dV) goes on smoothly \
                 (bifurcations, not volume limits)",
                b.branch, b.path.jumps
            ));
        }
    }

    lap("branches", &mut timings);
    // 3. the experiment's path with snaps landed
    let mut path = Vec::new();
    let mut path_states: Vec<State> = Vec::new();
    let push = |path: &mut Vec<PathRecord>,
                states: &mut Vec<State>,
                b: &TracedBranch,
                i: usize,
                leg: usize,
                snap: bool| {
        let p = b.path.points[i];
        path.push(PathRecord {
            leg,
            branch: b.branch,
            dv_m3: b.dv(i),
            p_pa: p.pressure,
            u_pole_m: p.monitor,
            energy_j: p.energy,
            stable: None,
            snap,
            unstable_harmonic: None,
        });
        states.push(b.path.states[i].clone());
    };
    // land at volume dv (absolute) on a branch (states of both of its
    // halves), Newton from the nearest state in volume: the snap's record
    let land = |candidates: &[&TracedBranch],
                dv: f64,
                leg: usize,
                branch: Branch|
     -> Option<(PathRecord, State)> {
        let mut best: Option<(&State, f64)> = None;
        for b in candidates {
            for i in 0..b.len() {
                let d = (b.dv(i) - dv).abs();
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((&b.path.states[i], d));
                }
            }
        }
        let (start, dist) = best?;
        if dist > 0.05 * v_scale {
            return None;
        }
        let (s, ev, _) = newton(problem, start, v_ref + dv, &params.newton).ok()?;
        let record = PathRecord {
            leg,
            branch,
            dv_m3: ev.volume - v_ref,
            p_pa: s.cavity_pressure,
            u_pole_m: monitor(&s),
            energy_j: ev.energy,
            stable: None,
            snap: true,
            unstable_harmonic: None,
        };
        Some((record, s))
    };
    for i in 0..n_minus.len() {
        push(&mut path, &mut path_states, &n_minus, i, 0, false);
    }
    let inverted_halves: Vec<&TracedBranch> = [i_plus.as_ref(), i_minus.as_ref()]
        .into_iter()
        .flatten()
        .collect();
    let natural_halves = [&n_minus, &n_plus];
    if let (Some(lim), Some(ip), Some(im)) = (n_minus.path.limit_point, &i_plus, &i_minus) {
        let dv_land = n_minus.dv(lim) - snap.overshoot;
        match land(&inverted_halves, dv_land, 0, Branch::Inverted) {
            Some((r, s)) => {
                path.push(r);
                path_states.push(s);
            }
            None => notes.push(format!(
                "the inverted branch does not reach the snap volume {:.4} ml",
                dv_land * 1e6
            )),
        }
        // down the inverted branch: I+ points below the landing, then I-
        let mut down: Vec<usize> = (0..ip.len()).filter(|&i| ip.dv(i) < dv_land).collect();
        down.reverse();
        for i in down {
            push(&mut path, &mut path_states, ip, i, 0, false);
        }
        for i in 1..im.len() {
            push(&mut path, &mut path_states, im, i, 0, false);
        }
        // inflate back: I- reversed, I+ to its limit, snap to N
        for i in (1..im.len()).rev() {
            push(&mut path, &mut path_states, im, i, 1, false);
        }
        for i in 0..ip.len() {
            push(&mut path, &mut path_states, ip, i, 1, false);
        }
        if let Some(lim_i) = ip.path.limit_point {
            let dv_back = ip.dv(lim_i) + snap.overshoot;
            match land(&natural_halves, dv_back, 1, Branch::Natural) {
                Some((r, s)) => {
                    path.push(r);
                    path_states.push(s);
                    let mut up: Vec<usize> = (0..n_minus.len())
                        .filter(|&i| n_minus.dv(i) > dv_back)
                        .collect();
                    up.reverse();
                    for i in up {
                        push(&mut path, &mut path_states, &n_minus, i, 1, false);
                    }
                }
                None => notes.push(format!(
                    "the natural branch does not reach the snap-back volume {:.4} ml",
                    dv_back * 1e6
                )),
            }
        }
    } else if n_minus.path.limit_point.is_some() {
        notes.push("the natural branch has a volume limit point but no inverted branch".into());
    }
    if path.last().is_some_and(|r| r.leg >= 1) || inverted.is_none() {
        for i in 1..n_plus.len() {
            push(&mut path, &mut path_states, &n_plus, i, 1, false);
        }
        for i in (0..n_plus.len().saturating_sub(1)).rev() {
            push(&mut path, &mut path_states, &n_plus, i, 2, false);
        }
    }

    observer.path(&path);
    lap("snaps", &mut timings);
    // 4. stationary states
    let n_harmonics = params.harmonics;
    let mut stationary = Vec::new();
    let classify = |s: &State, source: String| -> Result<StationaryState, ShellError> {
        let v = problem.cavity_volume(s);
        let st = state_stability(problem, s, v)?;
        let ev = problem.evaluate(s, v, false)?;
        // modes only where something is negative (a second per state)
        let (modes, global_index) = if params.modes && st.free.negative + st.free.zero > 0 {
            let modes = free_modes(problem, s, v)?;
            let global = modes
                .iter()
                .filter(|m| !m.local && m.eigenvalue < 0.0)
                .count();
            (modes, Some(global))
        } else if params.modes {
            (Vec::new(), Some(0))
        } else {
            (Vec::new(), None)
        };
        let kind = kind_of(global_index.unwrap_or(st.free.negative));
        let unstable_harmonics = if n_harmonics > 0 {
            let mut scanner = crate::harmonics::HarmonicScanner::default();
            let (h, _) =
                harmonic::state_harmonics(problem, s, v, n_harmonics, params.modes, &mut scanner)?;
            Some(h)
        } else {
            None
        };
        let saddle_3d = match (&unstable_harmonics, kind) {
            (Some(h), StationaryKind::Saddle) if params.modes => {
                Some(h.iter().all(|x| x.global == Some(0)))
            }
            _ => None,
        };
        Ok(StationaryState {
            u_pole_m: monitor(s),
            dv_m3: v - v_ref,
            energy_j: ev.energy,
            index: st.free.negative,
            zero: st.free.zero,
            kind,
            global_index,
            modes,
            source,
            unstable_harmonics,
            saddle_3d,
        })
    };
    stationary.push(classify(&reference, case.natural_source.into())?);
    if let Some(s) = &inverted {
        stationary.push(classify(s, case.inverted_source.into())?);
    }
    // (refined state, its index in `stationary`, the bracketing states)
    let mut saddle_states: Vec<(State, usize, State, State)> = Vec::new();
    for b in [
        Some(&n_minus),
        i_plus.as_ref(),
        i_minus.as_ref(),
        Some(&n_plus),
    ]
    .into_iter()
    .flatten()
    {
        // sign changes of p, and a crossing just past the branch's end (a
        // trace that stalled a few steps before p = 0: the last two points
        // heading for zero within two of their steps)
        let mut crossings: Vec<(usize, usize, f64)> = Vec::new();
        let n_b = b.len();
        for i in 1..n_b {
            let (p0, p1) = (b.path.points[i - 1].pressure, b.path.points[i].pressure);
            if (p0 * p1).is_nan() || p0 * p1 >= 0.0 {
                continue;
            }
            crossings.push((i - 1, i, p0 / (p0 - p1)));
        }
        if n_b >= 5 && b.path.limit_point.is_some() {
            // the secant over the last regular steps (the stall's own
            // steps are tiny): from up to three points back
            let last = n_b - 1;
            let first = (last - 3..last)
                .max_by(|&x, &y| {
                    let d = |k: usize| (b.dv(k) - b.dv(last)).abs();
                    d(x).total_cmp(&d(y))
                })
                .unwrap_or(last - 1);
            let (p0, p1) = (b.path.points[first].pressure, b.path.points[last].pressure);
            let peak = b.path.points[..n_b]
                .iter()
                .map(|q| q.pressure.abs())
                .fold(0.0_f64, f64::max);
            if p0 * p1 > 0.0 && p1.abs() < p0.abs() && p1.abs() < 0.1 * peak {
                let t = p0 / (p0 - p1);
                if t <= 3.0 {
                    crossings.push((first, last, t));
                }
            }
        }
        for (i0, i, t) in crossings {
            let guess = lerp(&b.path.states[i0], &b.path.states[i], t);
            // from the interpolated state, else from the nearer end
            let near = if t < 0.5 { i0 } else { i };
            let mut lm = params.newton;
            lm.levenberg_marquardt = true;
            let refined = newton(&pressure_problem, &guess, 0.0, &params.newton)
                .or_else(|_| newton(&pressure_problem, &guess, 0.0, &lm))
                .or_else(|_| newton(&pressure_problem, &b.path.states[near], 0.0, &lm));
            match refined {
                Ok((s, _, info)) => {
                    newton_iterations += info.iterations;
                    let w = monitor(&s);
                    let dup = stationary
                        .iter()
                        .any(|q: &StationaryState| (q.u_pole_m - w).abs() < 1e-3 * h);
                    if !dup {
                        let st = classify(&s, format!("p = 0 on the {:?} branch", b.branch))?;
                        stationary.push(st);
                        saddle_states.push((
                            s,
                            stationary.len() - 1,
                            b.path.states[i0].clone(),
                            b.path.states[i].clone(),
                        ));
                    }
                }
                Err(e) => notes.push(format!(
                    "refining a p = 0 crossing on the {:?} branch failed: {e}",
                    b.branch
                )),
            }
        }
    }

    // 4b. no saddle between the stable states on any branch: the case's
    // fallback guess (double shells: continuation in the thickness)
    if let (Some(inv), Some(fallback)) = (&inverted, case.saddle_fallback) {
        let ui = monitor(inv);
        let found = stationary
            .iter()
            .skip(2)
            .any(|q| q.kind == StationaryKind::Saddle && q.u_pole_m < 0.0 && q.u_pole_m > ui);
        if !found {
            let mut lm = params.newton;
            lm.levenberg_marquardt = true;
            lm.stagnation_check = false;
            lm.max_iterations = lm.max_iterations.max(60);
            let mut plain = lm;
            plain.levenberg_marquardt = false;
            let polished = fallback().and_then(|(guess, how)| {
                newton(&pressure_problem, &guess, 0.0, &plain)
                    .or_else(|_| newton(&pressure_problem, &guess, 0.0, &lm))
                    .map(|(s, _, info)| (s, how, info))
            });
            match polished {
                Ok((sd, how, info)) => {
                    newton_iterations += info.iterations;
                    let w = monitor(&sd);
                    if w < 0.0
                        && w > ui
                        && !stationary.iter().any(|q| (q.u_pole_m - w).abs() < 1e-3 * h)
                    {
                        let st = classify(&sd, format!("p = 0, {how}"))?;
                        notes.push(format!(
                            "no saddle on the branches: {how} gives a stationary state at \
                             u_pole = {:.3} mm of index {} ({:?})",
                            w * 1e3,
                            st.index,
                            st.kind
                        ));
                        stationary.push(st);
                        saddle_states.push((
                            sd,
                            stationary.len() - 1,
                            reference.clone(),
                            inv.clone(),
                        ));
                    } else {
                        notes.push(format!(
                            "no saddle on the branches; {how} gives a state at u_pole = {:.3} mm, \
                             not between the stable states",
                            w * 1e3
                        ));
                    }
                }
                Err(e) => notes.push(format!(
                    "no saddle on the branches; the fallback failed: {e}"
                )),
            }
        }
    }

    lap("stationary states", &mut timings);
    // 5. bistability, barrier, release
    let natural = stationary[0].clone();
    let inverted_state = stationary
        .get(1)
        .filter(|s| inverted.is_some() && s.kind == StationaryKind::Minimum)
        .cloned();
    let bistable = natural.kind == StationaryKind::Minimum && inverted_state.is_some();
    if inverted.is_some() && inverted_state.is_none() {
        notes.push(format!(
            "the relaxed inverted state has index {} (not a minimum)",
            stationary.get(1).map_or(0, |s| s.index)
        ));
    }
    let saddle = inverted_state.as_ref().and_then(|inv| {
        let between: Vec<(usize, &StationaryState)> = stationary
            .iter()
            .enumerate()
            .filter(|(_, s)| {
                s.kind == StationaryKind::Saddle
                    && s.u_pole_m < natural.u_pole_m
                    && s.u_pole_m > inv.u_pole_m
            })
            .collect();
        let lowest = between
            .iter()
            .map(|(_, s)| s.energy_j)
            .fold(f64::INFINITY, f64::min);
        // saddles of equal energy (a double shell's mirror pair): the one
        // nearest the natural state, whatever the round-off
        let tie = SADDLE_TIE_TOLERANCE * (lowest - natural.energy_j).abs();
        between
            .into_iter()
            .filter(|(_, s)| s.energy_j <= lowest + tie)
            .max_by(|a, b| a.1.u_pole_m.total_cmp(&b.1.u_pole_m))
            .map(|(i, s)| (i, s.clone()))
    });
    let mu_rht = case.mu_rht;
    let energy_barrier_j = saddle.as_ref().map(|(_, s)| s.energy_j - natural.energy_j);
    let energy_release_j = inverted_state
        .as_ref()
        .map(|s| s.energy_j - natural.energy_j);

    // limit pressures
    let p_min_pa = n_minus.path.points[..n_minus.len()]
        .iter()
        .map(|p| p.pressure)
        .reduce(f64::min);
    let p_max_pa = match &i_plus {
        Some(ip) => ip.path.points[..ip.len()]
            .iter()
            .map(|p| p.pressure)
            .reduce(f64::max),
        None => n_plus.path.points[..n_plus.len()]
            .iter()
            .map(|p| p.pressure)
            .reduce(f64::max),
    };

    // 6. the study's landscape: the deflation leg (natural branch to its
    // volume limit, the snap bridged by a straight line in (u, U, dV), the
    // inverted branch down to the inverted state)
    let mut landscape = inverted_state
        .as_ref()
        .map_or_else(Vec::new, |inv| landscape::pressure_loaded(&path, inv, h));
    lap("landscape", &mut timings);
    // 7. minimum energy path: relaxation at p = 0 from the lowest saddle
    // nudged both ways along the branch it was found on
    let mut mep = Vec::new();
    // the states the two halves of the minimum energy path end at
    // (natural side, inverted side)
    let mut mep_ends: (Option<State>, Option<State>) = (None, None);
    // the states of the minimum energy path's points, for its path mass
    let want_mass = params.mep && params.shell_mass_kg.is_some();
    let mut mep_pool: Vec<(f64, State)> = Vec::new();
    if params.mep {
        if let Some((si, sst)) = &saddle {
            if let Some((ss, _, a, b)) = saddle_states.iter().find(|(_, k, _, _)| k == si) {
                let d = mep::descend(
                    &pressure_problem,
                    mep::Saddle {
                        state: ss,
                        stationary: sst,
                        a,
                        b,
                    },
                    monitor,
                    relax_params,
                    h,
                    v_ref,
                    want_mass,
                );
                newton_iterations += d.solves;
                notes.extend(d.notes);
                mep = d.points;
                mep_ends = d.ends;
                mep_pool = d.pool;
            }
        }
    }

    lap("minimum energy path", &mut timings);
    // both landscapes continue past the two minima along the volume-
    // controlled branches (inflated natural branch above the natural state,
    // deflated inverted branch below the inverted state), so that each
    // minimum is interior to the table the array model reads
    let beyond_natural: Vec<LandscapePoint> = (1..n_plus.len())
        .rev()
        .map(|i| {
            let p = n_plus.path.points[i];
            LandscapePoint {
                u_pole_m: p.monitor,
                energy_j: p.energy,
                dv_m3: n_plus.dv(i),
                p_pa: p.pressure,
                mass_kg: None,
            }
        })
        .collect();
    let beyond_inverted: Vec<LandscapePoint> = i_minus
        .as_ref()
        .map(|im| {
            (1..im.len())
                .map(|i| {
                    let p = im.path.points[i];
                    LandscapePoint {
                        u_pole_m: p.monitor,
                        energy_j: p.energy,
                        dv_m3: im.dv(i),
                        p_pa: p.pressure,
                        mass_kg: None,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    if !landscape.is_empty() {
        let mut ext = beyond_natural.clone();
        ext.append(&mut landscape);
        ext.extend(beyond_inverted.iter().copied());
        landscape = ext;
    }
    // the pressure-loaded landscape's path mass, from the states of its
    // points (the snap's bridge is the straight line between the states at
    // its two ends, and its mass theirs)
    if let (Some(m), false) = (params.shell_mass_kg, landscape.is_empty()) {
        let mut pool: Vec<(f64, State)> = Vec::new();
        for (r, st) in path
            .iter()
            .zip(&path_states)
            .take_while(|(r, _)| r.leg == 0)
        {
            pool.push((r.u_pole_m, st.clone()));
        }
        for i in 1..n_plus.len() {
            pool.push((n_plus.path.points[i].monitor, n_plus.path.states[i].clone()));
        }
        if let Some(im) = &i_minus {
            for i in 0..im.len() {
                pool.push((im.path.points[i].monitor, im.path.states[i].clone()));
            }
            if let (Some(inv), Some(first)) = (&inverted_state, im.path.states.first()) {
                pool.push((inv.u_pole_m, first.clone()));
            }
        }
        match landscape::path_mass(problem, &mut landscape, &pool, m, h) {
            Ok(found) => {
                notes.push(format!(
                    "path mass of the pressure-loaded landscape at {found} of {} points \
                     (the snap's bridge interpolated)",
                    landscape.len()
                ));
                landscape::fill_mass_linearly(&mut landscape);
            }
            Err(e) => notes.push(format!(
                "path mass of the loaded landscape not computed: {e}"
            )),
        }
    }
    // the minimum energy path continues from the states its halves end at
    // (where the descent settles: the stationary minima, or, when those
    // carry a mesh-scale negative mode, a nearby lower equilibrium; the
    // branches of the stationary states would then not join the path
    // continuously), by a short volume-controlled trace beyond each
    if !mep.is_empty() {
        let mut sp = snap;
        sp.land_snaps = false;
        // far enough for the shells of an array to overshoot their stable
        // states without leaving the table: up to half the cavity volume,
        // kept up to a pole travel of H/4 beyond the end state
        let reach = 0.5 * v_scale.abs();
        let beyond = |end: &Option<State>, dir: f64| match end {
            Some(end) => landscape::trace_beyond(
                problem,
                end,
                dir * reach,
                &sp,
                monitor,
                (v_ref, h),
                want_mass,
            ),
            None => (Vec::new(), Vec::new()),
        };
        let (mut ext, pool_above) = beyond(&mep_ends.0, 1.0);
        mep_pool.extend(pool_above);
        if ext.is_empty() {
            ext = beyond_natural.clone();
            if want_mass {
                mep_pool.extend(
                    (1..n_plus.len())
                        .map(|i| (n_plus.path.points[i].monitor, n_plus.path.states[i].clone())),
                );
            }
        }
        ext.reverse();
        ext.sort_by(|x, y| y.u_pole_m.total_cmp(&x.u_pole_m));
        let top = mep.first().map_or(f64::INFINITY, |p| p.u_pole_m);
        ext.retain(|p| p.u_pole_m > top);
        let (mut below, pool_below) = beyond(&mep_ends.1, -1.0);
        mep_pool.extend(pool_below);
        if below.is_empty() {
            below = beyond_inverted.clone();
            if let (true, Some(im)) = (want_mass, i_minus.as_ref()) {
                mep_pool.extend(
                    (1..im.len()).map(|i| (im.path.points[i].monitor, im.path.states[i].clone())),
                );
            }
        }
        let bottom = mep.last().map_or(f64::NEG_INFINITY, |p| p.u_pole_m);
        below.retain(|p| p.u_pole_m < bottom);
        below.sort_by(|x, y| y.u_pole_m.total_cmp(&x.u_pole_m));
        ext.append(&mut mep);
        ext.extend(below);
        mep = ext;
    }

    if want_mass {
        if let Some(m) = params.shell_mass_kg {
            match landscape::path_mass(problem, &mut mep, &mep_pool, m, h) {
                Ok(found) => notes.push(format!(
                    "path mass of the minimum energy path at {found} of {} points",
                    mep.len()
                )),
                Err(e) => notes.push(format!("path mass not computed: {e}")),
            }
        }
    }
    lap("extension", &mut timings);
    // stability of the path points under volume control
    let mut pressure_stable: Vec<Option<bool>> = Vec::new();
    if params.classify_path {
        // one analyser: the symbolic factorisation is shared by all points
        let mut analyser = StabilityAnalyser::default();
        for (r, s) in path.iter_mut().zip(&path_states) {
            let v = v_ref + r.dv_m3;
            let st = analyser.classify(problem, s, v).ok();
            r.stable = st.map(|st| st.stable_controlled());
            pressure_stable.push(st.map(|st| st.stable_free()));
        }
    }

    lap("path stability", &mut timings);
    // stability of the path points against the harmonics n >= 1
    let mut harmonic_onsets = Vec::new();
    let mut first_instability_mode = None;
    if n_harmonics > 0 && params.harmonics_along_path {
        let found = harmonic::path_harmonics(
            problem,
            &path,
            &path_states,
            v_ref,
            &pressure_stable,
            n_harmonics,
        )?;
        for (r, lowest) in path.iter_mut().zip(&found.lowest) {
            r.unstable_harmonic = *lowest;
        }
        if found.failures > 0 {
            notes.push(format!(
                "harmonics: {} path point(s) could not be factorised and were skipped",
                found.failures
            ));
        }
        harmonic_onsets = found.onsets;
        first_instability_mode = found.first_mode;
        lap("harmonics", &mut timings);
    }
    if n_harmonics > 0 && !params.harmonics_along_path {
        notes.push("harmonics checked at the stationary states only, not along the path".into());
    }
    let first_nonaxisymmetric_instability = harmonic_onsets
        .iter()
        .find(|o| o.path == Loading::Volume && !o.mesh_scale)
        .copied();
    let barrier_saddle_3d = saddle.as_ref().and_then(|(_, s)| s.saddle_3d);
    let steps = [
        Some(&n_minus),
        Some(&n_plus),
        i_plus.as_ref(),
        i_minus.as_ref(),
    ]
    .into_iter()
    .flatten()
    .map(|b| b.path.points.len())
    .sum();
    let stable_states_m = stationary
        .iter()
        .filter(|s| s.kind == StationaryKind::Minimum)
        .map(|s| s.u_pole_m)
        .collect();
    let saddle_state = saddle.as_ref().and_then(|(si, _)| {
        saddle_states
            .iter()
            .find(|(_, k, _, _)| k == si)
            .map(|(s, ..)| s.clone())
    });
    Ok(ShellAnalysis {
        support: case.support,
        unknowns: problem.unknowns(),
        elements: problem.mesh.elements.len(),
        path,
        stationary,
        bistable,
        inverted_search: inverted_verdict,
        stable_states_m,
        energy_barrier_j,
        energy_release_j,
        p_max_pa,
        p_min_pa,
        barrier_normalised: energy_barrier_j.map(|u| u / mu_rht),
        release_normalised: energy_release_j.map(|u| u / mu_rht),
        landscape,
        mep,
        steps,
        newton_iterations,
        notes,
        timings,
        saddle_state,
        harmonics_checked: (1..=n_harmonics).collect(),
        first_nonaxisymmetric_instability,
        harmonic_onsets,
        barrier_saddle_3d,
        first_instability_mode,
    })
}
